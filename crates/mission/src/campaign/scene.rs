//! The campaign's random scenes: a room with known obstacles, start on the
//! west side heading east (as in all the thesis's runs), goal on the east
//! side, and unmapped obstacles put on the planned path with a passage
//! round them. Each scene is a pure function of its seed.

/// Smallest gap between an unmapped obstacle and anything else (other
/// obstacles, walls), metres: the passage the pilot needs to go round it on
/// its sonars alone.
pub const UNMAPPED_PASSAGE: f64 = 1.0;
/// Smallest gap between two known obstacles, and between a known obstacle
/// and a wall, metres. The planner would happily use narrower gaps (it
/// needs twice the robot radius plus margins); a three-sonar pilot, whose
/// side pods saturate within 0.62 m, threads them unreliably.
pub const KNOWN_GAP: f64 = 0.9;

/// The random scene of campaign seed `seed`: a room with known obstacles,
/// start on the west side (heading east, as in all the thesis's runs), goal
/// on the east side, and unmapped obstacles put on the planned path with a
/// passage round them. Deterministic: the same seed gives the same scene.
pub fn scene(seed: u64) -> anyhow::Result<fuzzynav_world::Scenario> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_f022_7a11_0001);
    for attempt in 0..200 {
        if let Some(s) = try_scene(seed, attempt, &mut rng)? {
            return Ok(s);
        }
    }
    anyhow::bail!("campaign seed {seed}: no valid scene in 200 attempts")
}

/// One obstacle of a generated scene, as it is written into the scenario.
#[derive(Clone)]
pub(super) enum Piece {
    Rect {
        c: [f64; 2],
        size: [f64; 2],
        angle: f64,
    },
    Circle {
        c: [f64; 2],
        r: f64,
    },
}

impl Piece {
    pub(super) fn toml(&self) -> String {
        match self {
            Piece::Rect { c, size, angle } => format!(
                "rectangle = {{ center = [{:.3}, {:.3}], size = [{:.3}, {:.3}], angle = {:.1} }}",
                c[0], c[1], size[0], size[1], angle
            ),
            Piece::Circle { c, r } => {
                format!(
                    "circle = {{ center = [{:.3}, {:.3}], radius = {:.3} }}",
                    c[0], c[1], r
                )
            }
        }
    }
    pub(super) fn shape(&self) -> fuzzynav_geom::Shape {
        use fuzzynav_geom::{Circle, Polygon, Shape, Vec2};
        match self {
            Piece::Circle { c, r } => {
                Shape::Circle(Circle::new(Vec2::new(c[0], c[1]), *r).expect("r > 0"))
            }
            Piece::Rect { c, size, angle } => {
                let (hw, hh) = (size[0] / 2.0, size[1] / 2.0);
                let a = angle.to_radians();
                let pts: Vec<Vec2> = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
                    .iter()
                    .map(|&(x, y)| Vec2::new(c[0], c[1]) + Vec2::new(x, y).rotated(a))
                    .collect();
                Shape::Polygon(Polygon::new(pts).expect("a rectangle"))
            }
        }
    }
}

pub(super) fn shape_gap(a: &fuzzynav_geom::Shape, b: &fuzzynav_geom::Shape) -> f64 {
    use fuzzynav_geom::ShapeQuery;
    let pa = a.to_polygon(1e-3);
    let pb = b.to_polygon(1e-3);
    let ab = pa
        .vertices()
        .iter()
        .map(|&v| b.distance_to_point(v))
        .fold(f64::INFINITY, f64::min);
    let ba = pb
        .vertices()
        .iter()
        .map(|&v| a.distance_to_point(v))
        .fold(f64::INFINITY, f64::min);
    ab.min(ba)
}

pub(super) fn wall_gap(shape: &fuzzynav_geom::Shape, w: f64, h: f64) -> f64 {
    let bb = fuzzynav_geom::ShapeQuery::bounding_box(shape);
    bb.min.x.min(bb.min.y).min(w - bb.max.x).min(h - bb.max.y)
}

pub(super) fn random_piece(rng: &mut impl rand::Rng, c: [f64; 2], small: bool) -> Piece {
    if rng.gen_bool(0.35) {
        let r = if small {
            rng.gen_range(0.1..0.25)
        } else {
            rng.gen_range(0.15..0.45)
        };
        Piece::Circle { c, r }
    } else {
        let (lo, hi) = if small { (0.2, 0.5) } else { (0.3, 1.4) };
        Piece::Rect {
            c,
            size: [rng.gen_range(lo..hi), rng.gen_range(lo..hi)],
            angle: rng.gen_range(0.0..90.0),
        }
    }
}

fn scene_text(
    seed: u64,
    w: f64,
    h: f64,
    start: [f64; 2],
    goal: [f64; 2],
    known: &[Piece],
    unmapped: &[Piece],
) -> String {
    // TOML integers are i64: the simulator's seed is the campaign seed's
    // low 63 bits (every u64 campaign seed still names one scene).
    let sim_seed = seed & i64::MAX as u64;
    let mut t = format!(
        "name = \"campaign-{seed}\"\n\
         description = \"Random room of campaign seed {seed} (fuzzynav run --campaign-seed {seed})\"\n\
         seed = {sim_seed}\n\
         goal = [{:.3}, {:.3}]\n\n\
         [arena]\nwidth = {w:.2}\nheight = {h:.2}\n\n\
         [robot]\nstart = {{ x = {:.3}, y = {:.3}, heading = 0 }}\n\n\
         [planner]\nname = \"visibility\"\nmargin = 0.1\n",
        goal[0], goal[1], start[0], start[1]
    );
    for (i, k) in known.iter().enumerate() {
        t += &format!("\n[[known]]\nid = \"k{i}\"\n{}\n", k.toml());
    }
    for (i, u) in unmapped.iter().enumerate() {
        t += &format!("\n[[unmapped]]\nid = \"u{i}\"\n{}\n", u.toml());
    }
    t
}

fn try_scene(
    seed: u64,
    attempt: u32,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> anyhow::Result<Option<fuzzynav_world::Scenario>> {
    use fuzzynav_geom::Vec2;
    use rand::Rng;
    let w = rng.gen_range(7.0..10.0f64);
    let h = rng.gen_range(5.0..7.5f64);
    let start = [1.0, rng.gen_range(1.0..h - 1.0)];
    let goal = [w - 1.0, rng.gen_range(1.0..h - 1.0)];
    let n_known = rng.gen_range(1..=6);
    let mut known: Vec<Piece> = Vec::new();
    for _ in 0..60 {
        if known.len() >= n_known {
            break;
        }
        let c = [rng.gen_range(1.0..w - 1.0), rng.gen_range(0.8..h - 0.8)];
        let p = random_piece(rng, c, false);
        let shape = p.shape();
        let clear_of = |q: [f64; 2]| {
            fuzzynav_geom::ShapeQuery::distance_to_point(&shape, Vec2::new(q[0], q[1])) > 0.9
        };
        if !clear_of(start) || !clear_of(goal) || wall_gap(&shape, w, h) < KNOWN_GAP {
            continue;
        }
        if known
            .iter()
            .any(|k| shape_gap(&k.shape(), &shape) < KNOWN_GAP)
        {
            continue;
        }
        known.push(p);
    }
    let text = scene_text(seed, w, h, start, goal, &known, &[]);
    let Ok(base) = fuzzynav_world::Scenario::from_toml_str(&text, "campaign") else {
        return Ok(None);
    };
    let Ok(space) = crate::plan_space(&base) else {
        return Ok(None);
    };
    let Ok(path) = crate::setup::shortest_path(&base, &space) else {
        return Ok(None);
    };
    let length = crate::path_length(&path);
    // Unmapped obstacles on the path, at least 1.8 m from start and goal and
    // 2.5 m apart along it.
    let n_unmapped = rng.gen_range(1..=2);
    let mut unmapped: Vec<Piece> = Vec::new();
    let mut used: Vec<f64> = Vec::new();
    for _ in 0..40 {
        if unmapped.len() >= n_unmapped || length < 4.0 {
            break;
        }
        let s = rng.gen_range(1.8..length - 1.8);
        if used.iter().any(|&u| (u - s).abs() < 2.5) {
            continue;
        }
        let on = crate::point_at(&path, s);
        let off = rng.gen_range(-0.15..0.15);
        let dir = crate::direction_at(&path, s);
        let c = on + dir.perp() * off;
        let p = random_piece(rng, [c.x, c.y], true);
        let shape = p.shape();
        if wall_gap(&shape, w, h) < UNMAPPED_PASSAGE {
            continue;
        }
        if known
            .iter()
            .chain(unmapped.iter())
            .any(|k| shape_gap(&k.shape(), &shape) < UNMAPPED_PASSAGE)
        {
            continue;
        }
        let clear_of = |q: [f64; 2]| {
            fuzzynav_geom::ShapeQuery::distance_to_point(&shape, Vec2::new(q[0], q[1])) > 1.0
        };
        if !clear_of(start) || !clear_of(goal) {
            continue;
        }
        used.push(s);
        unmapped.push(p);
    }
    if unmapped.is_empty() {
        return Ok(None);
    }
    let _ = attempt;
    let text = scene_text(seed, w, h, start, goal, &known, &unmapped);
    match fuzzynav_world::Scenario::from_toml_str(&text, &format!("campaign scene {seed}")) {
        Ok(s) => Ok(Some(s)),
        Err(_) => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_u64_seed_names_a_valid_scene() {
        // Seeds past i64::MAX gave "no valid scene": the scenario's TOML
        // seed cannot hold them.
        for seed in [0, 1, i64::MAX as u64, i64::MAX as u64 + 1, u64::MAX] {
            let s = scene(seed).unwrap_or_else(|e| panic!("seed {seed}: {e:#}"));
            assert_eq!(s.name, format!("campaign-{seed}"));
            assert!(!s.unmapped.is_empty(), "seed {seed}");
        }
        assert_eq!(
            scene(u64::MAX).unwrap().seed,
            scene(i64::MAX as u64).unwrap().seed
        );
    }
}
