//! An animated GIF of a run, rendered by the program itself: the scene,
//! moving obstacles where they are at each moment, the robot's trail and
//! footprint, the sonar cones of its three pilot inputs (as long as the
//! echo they report), and K, S, V in the caption.
//!
//! Each frame is a scene figure (the same drawing as `draw` and the run
//! figure) rasterised with the embedded font, so a replay looks the same on
//! every machine and needs no video tools.

use anyhow::Context;
use fuzzynav_figure::scene::{styles, Layer, SceneFigure, Style};
use fuzzynav_geom::Vec2;
use fuzzynav_nav::Mode;

use crate::Mission;

/// How a replay is drawn.
#[derive(Debug, Clone)]
pub struct GifOptions {
    /// Largest side of a frame, pixels.
    pub max_side_px: f64,
    /// Control cycles per frame (5 = one frame per simulated second).
    pub every: usize,
    /// Time each frame shows, hundredths of a second (20 = five times real
    /// time at one frame per simulated second).
    pub delay_cs: u16,
    /// Most frames; longer runs take cycles farther apart.
    pub max_frames: usize,
}

impl Default for GifOptions {
    fn default() -> Self {
        GifOptions {
            max_side_px: 560.0,
            every: 5,
            delay_cs: 20,
            max_frames: 300,
        }
    }
}

/// The GIF bytes of `mission`'s recorded run (after `run_to_end`).
pub fn replay_gif(mission: &Mission, options: &GifOptions) -> anyhow::Result<Vec<u8>> {
    let rows = mission.rows();
    anyhow::ensure!(!rows.is_empty(), "the run has no recorded cycle to replay");
    let scenario = mission.scenario();
    // The still scene: everything but the moving obstacles, drawn per frame.
    let mut still = scenario.clone();
    still.moving.clear();
    let side = scenario.arena.width.max(scenario.arena.height);
    let scale = options.max_side_px / side.max(1e-9);
    let indices = frame_indices(rows.len(), options.every, options.max_frames);
    let size = |w: u32, h: u32| -> anyhow::Result<(u16, u16)> {
        Ok((
            u16::try_from(w).context("frame too wide for a GIF")?,
            u16::try_from(h).context("frame too tall for a GIF")?,
        ))
    };
    let (w0, h0, _) = fuzzynav_figure::save::render_rgba(&frame_svg(mission, &still, 0, scale))?;
    let (w, h) = size(w0, h0)?;
    let mut out = Vec::new();
    {
        let mut encoder = gif::Encoder::new(&mut out, w, h, &[]).context("cannot start the GIF")?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .context("cannot set the GIF to loop")?;
        for (n, &i) in indices.iter().enumerate() {
            let svg = frame_svg(mission, &still, i, scale);
            let (fw, fh, mut rgba) = fuzzynav_figure::save::render_rgba(&svg)?;
            anyhow::ensure!((fw, fh) == (w0, h0), "frames of a replay differ in size");
            let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 20);
            // The last frame stays ten times as long before the loop.
            frame.delay = if n + 1 == indices.len() {
                options.delay_cs.saturating_mul(10)
            } else {
                options.delay_cs
            };
            encoder
                .write_frame(&frame)
                .context("cannot write a GIF frame")?;
        }
    }
    Ok(out)
}

/// The recorded cycles a replay of `rows` cycles shows: every `every`-th
/// (farther apart when that makes more than `max_frames`), and the last.
pub(crate) fn frame_indices(rows: usize, every: usize, max_frames: usize) -> Vec<usize> {
    if rows == 0 {
        return Vec::new();
    }
    let every = every.max(1).max(rows.div_ceil(max_frames.max(1)));
    let mut indices: Vec<usize> = (0..rows).step_by(every).collect();
    if indices.last() != Some(&(rows - 1)) {
        indices.push(rows - 1);
    }
    indices
}

/// Frame `i` (a recorded cycle) as SVG: `still` is the scenario without its
/// moving obstacles, which are drawn where they are at the cycle's time.
fn frame_svg(mission: &Mission, still: &fuzzynav_world::Scenario, i: usize, scale: f64) -> String {
    let rows = mission.rows();
    let scenario = mission.scenario();
    let row = &rows[i];
    let t = row.report.time.as_secs_f64();
    let p = &row.report.pilot;
    let mode = match row.report.mode {
        Mode::Tracing => "tracing",
        Mode::Avoiding => "avoiding",
        Mode::Arrived => "arrived",
    };
    let mut f = SceneFigure::of_scenario(still, None)
        .with_scale(scale)
        .with_subtitle(&format!(
            "t = {t:.1} s · {mode} · K {:.2} · S {:+.0} · V {:.0}",
            p.k, p.s, p.v
        ));
    f.add_path(mission.path(), &styles::path());
    for m in &scenario.moving {
        f.add_shape(Layer::Moving, &m.shape_at(t), &styles::moving());
    }
    let trail: Vec<Vec2> = rows[..=i].iter().map(|r| r.truth.position()).collect();
    if trail.len() > 1 {
        f.add_polyline(Layer::Robot, &trail, &Style::line("#e67e22", 2.0));
    }
    let pods = &scenario.robot.pods;
    for cone in crate::beams::beams(pods, &row.report.sonar)
        .iter()
        .filter_map(|b| b.cone(&row.truth))
    {
        f.add_polygon(
            Layer::Robot,
            &cone,
            &Style::filled("#2e86de", "#2e86de", 0.5).with_opacity(0.25),
        );
    }
    f.add_robot(&row.truth, &scenario.robot.footprint, &styles::robot());
    f.to_svg()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{load_pilot, MissionOptions};
    use fuzzynav_world::Scenario;

    #[test]
    fn a_replay_is_a_looping_gif_with_a_frame_per_second_and_moving_obstacles_move() {
        let text = "goal = [5.0, 1.5]\n[arena]\nwidth = 6.0\nheight = 3.0\n\
             [robot]\nstart = { x = 1.0, y = 1.5, heading = 0 }\n[planner]\nname = \"visibility\"\n\
             [[moving]]\nid = \"walker\"\ncircle = { center = [0.5, 2.7], radius = 0.15 }\n\
             waypoints = [[5.5, 2.7]]\nspeed = 0.2\n";
        let s = Scenario::from_toml_str(text, "t.toml").unwrap();
        let mut m = Mission::new(
            &s,
            "t",
            load_pilot(None).unwrap(),
            MissionOptions::default(),
        )
        .unwrap();
        m.run_to_end(|_| {}).unwrap();
        let gif = replay_gif(&m, &GifOptions::default()).unwrap();
        assert_eq!(&gif[..6], b"GIF89a");
        let mut decoder = gif::DecodeOptions::new();
        decoder.set_color_output(gif::ColorOutput::RGBA);
        let mut d = decoder.read_info(gif.as_slice()).unwrap();
        let mut frames = 0;
        while d.read_next_frame().unwrap().is_some() {
            frames += 1;
        }
        let expected = m.rows().len().div_ceil(5);
        assert!(
            frames >= expected && frames <= expected + 1,
            "{frames} frames for {} cycles",
            m.rows().len()
        );
        // The walker is drawn where it is: its layer differs between the
        // first and the last frame.
        let mut still = m.scenario().clone();
        still.moving.clear();
        let layer = |svg: String| {
            let at = svg.find(r#"<g id="Moving""#).expect("a moving layer");
            svg[at..at + svg[at..].find("</g>").unwrap()].to_string()
        };
        let first = layer(frame_svg(&m, &still, 0, 80.0));
        let last = layer(frame_svg(&m, &still, m.rows().len() - 1, 80.0));
        assert_ne!(first, last);
    }
}
