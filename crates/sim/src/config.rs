//! What the simulator simulates: the true world, the robot's body and the
//! model parameters, resolved and checked.
//!
//! [`SimConfig`] is the simulator's one input. `SimConfig::from_scenario`
//! (in `simulator`) builds it from a scenario file; tests, benchmarks and
//! experiments can also build one directly.

use fuzzynav_geom::{Pose, Shape, Vec2};
use fuzzynav_hal::PodMount;

use crate::error::SimError;
use crate::motor::DacCalibration;

/// Whether the planner knows an obstacle (the simulator treats both alike;
/// the distinction is kept for logs and figures).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mapping {
    /// On the planner's map.
    Known,
    /// Not on the map: only the robot's sensors can find it.
    Unmapped,
}

/// A static obstacle of the true world.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticObstacle {
    /// Its outline, world frame.
    pub shape: Shape,
    /// Known to the planner or not.
    pub mapping: Mapping,
}

/// How a moving obstacle moves (it translates; it does not turn).
#[derive(Debug, Clone, PartialEq)]
pub enum MovingPath {
    /// Constant velocity from its start position, m/s.
    Velocity(Vec2),
    /// Through way-points (positions of the shape's reference point — the
    /// shape as given is at the first way-point) at a constant speed (m/s);
    /// `cyclic`: back to the first way-point and round again, otherwise it
    /// stops at the last one.
    Waypoints {
        /// Way-points, world frame, metres; the first is the start.
        points: Vec<Vec2>,
        /// Speed along the way-points, m/s.
        speed: f64,
        /// Go round again after the last way-point.
        cyclic: bool,
    },
}

/// A moving obstacle of the true world.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingObstacle {
    /// Its outline at time zero, world frame.
    pub shape: Shape,
    /// How it moves.
    pub path: MovingPath,
}

/// The robot's body.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotBody {
    /// True pose at time zero.
    pub start: Pose,
    /// Footprint in the robot frame (x forward, y left, origin midway
    /// between the tracks).
    pub footprint: Shape,
    /// Distance between the track centre lines, metres.
    pub track_width: f64,
    /// Sensor pods (mount, beam width, maximum sonar range), in the order
    /// the robot side sees them.
    pub pods: Vec<PodMount>,
}

/// What a sonar ray does on a surface struck beyond the specular angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Specular {
    /// The echo is reflected away and lost: that ray hears nothing.
    Lost,
    /// The ray reflects like a mirror and may come back from another
    /// surface, so the sonar measures the longer multi-path range.
    MultiPath,
}

/// Sonar model parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarParams {
    /// Rays cast across each pod's beam (evenly spread, edges included).
    pub rays: usize,
    /// Echoes nearer than this are lost in the transducer's ring-down, m.
    pub min_range: f64,
    /// Incidence angle (from the surface normal) beyond which the surface
    /// reflects specularly, radians.
    pub specular_angle: f64,
    /// What a specular reflection does.
    pub specular: Specular,
    /// Reflections a multi-path ray may take before it is given up.
    pub max_bounces: usize,
    /// Chance per read that a pod also hears a neighbouring pod's echo.
    pub crosstalk: f64,
    /// Draw readings across the table-1 band (true) or take its middle.
    pub noise: bool,
}

impl Default for SonarParams {
    fn default() -> Self {
        SonarParams {
            rays: 5,
            min_range: 0.0,
            specular_angle: 60f64.to_radians(),
            specular: Specular::MultiPath,
            max_bounces: 1,
            crosstalk: 0.0,
            noise: true,
        }
    }
}

/// Infrared detector parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InfraredParams {
    /// Detection range, metres.
    pub range: f64,
    /// Full beam width, radians.
    pub beam_width: f64,
    /// Rays across the beam.
    pub rays: usize,
}

impl Default for InfraredParams {
    fn default() -> Self {
        InfraredParams {
            range: 0.30,
            beam_width: 5f64.to_radians(),
            rays: 3,
        }
    }
}

/// Motor, drive and integration parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveParams {
    /// Fixed physics step, seconds.
    pub physics_step: f64,
    /// First-order motor lag time constant, seconds.
    pub motor_time_constant: f64,
    /// Mean fraction of track travel lost to slip on the floor (0 … <1).
    pub slip: f64,
    /// Standard deviation of the slip fraction, drawn per track per step.
    pub slip_noise: f64,
    /// Relative standard deviation of each track's speed, per step.
    pub speed_noise: f64,
    /// The D/A card and amplifier.
    pub dac: DacCalibration,
}

impl Default for DriveParams {
    fn default() -> Self {
        DriveParams {
            physics_step: 0.01,
            motor_time_constant: 0.1,
            slip: 0.0,
            slip_noise: 0.0,
            speed_noise: 0.0,
            dac: DacCalibration::TAG,
        }
    }
}

/// Everything the simulator needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Arena boundary (a simple polygon, world frame); its edges are walls.
    pub arena: Vec<Vec2>,
    /// Static obstacles, known and unmapped.
    pub obstacles: Vec<StaticObstacle>,
    /// Moving obstacles.
    pub moving: Vec<MovingObstacle>,
    /// The robot.
    pub robot: RobotBody,
    /// Motors and drive.
    pub drive: DriveParams,
    /// Sonars.
    pub sonar: SonarParams,
    /// Infrared detectors.
    pub infrared: InfraredParams,
    /// Cell size of the scene's spatial grid, metres.
    pub grid_cell: f64,
}

/// The Tag robot's three pods (left, front, right), thesis ch. 5 §2.1, on a
/// footprint of half-length `half_length` and half-width `half_width`:
/// 30° beams, 2 m range, each at the middle of its side.
pub fn tag_pods(half_length: f64, half_width: f64) -> Vec<PodMount> {
    use std::f64::consts::FRAC_PI_2;
    let pod = |x: f64, y: f64, direction: f64| PodMount {
        x,
        y,
        direction,
        beam_width: 30f64.to_radians(),
        max_range: 2.0,
    };
    vec![
        pod(0.0, half_width, FRAC_PI_2),
        pod(half_length, 0.0, 0.0),
        pod(0.0, -half_width, -FRAC_PI_2),
    ]
}

/// A ring of `n` evenly spaced sonar pods on a circle of `radius` m, the
/// first looking forward, counter-clockwise.
pub fn ring_pods(n: usize, radius: f64) -> Vec<PodMount> {
    (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            PodMount {
                x: radius * a.cos(),
                y: radius * a.sin(),
                direction: a,
                beam_width: 30f64.to_radians(),
                max_range: 2.0,
            }
        })
        .collect()
}

fn bad(name: &'static str, value: f64, expected: &'static str) -> SimError {
    SimError::Setting {
        name,
        value,
        expected,
    }
}

impl SimConfig {
    /// Check every parameter for physical sense.
    pub fn validate(&self) -> Result<(), SimError> {
        let d = &self.drive;
        let finite_pos = |v: f64| v.is_finite() && v > 0.0;
        let finite_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        if !(finite_pos(d.physics_step) && d.physics_step <= 0.2) {
            return Err(bad("physics_step", d.physics_step, "a step in (0, 0.2] s"));
        }
        if !finite_nonneg(d.motor_time_constant) {
            return Err(bad("motor_time_constant", d.motor_time_constant, "≥ 0 s"));
        }
        if !(finite_nonneg(d.slip) && d.slip < 1.0) {
            return Err(bad("track_slip", d.slip, "a fraction in [0, 1)"));
        }
        if !finite_nonneg(d.slip_noise) || d.slip_noise > 0.5 {
            return Err(bad(
                "track_slip_noise",
                d.slip_noise,
                "a standard deviation in [0, 0.5]",
            ));
        }
        if !finite_nonneg(d.speed_noise) || d.speed_noise > 0.5 {
            return Err(bad(
                "speed_noise",
                d.speed_noise,
                "a relative standard deviation in [0, 0.5]",
            ));
        }
        let dac = &d.dac;
        if dac.full_count <= dac.stop_count
            || !(dac.volts_at_stop.is_finite() && dac.volts_at_full.is_finite())
            || dac.volts_at_full <= dac.volts_at_stop
        {
            return Err(SimError::Dac);
        }
        let s = &self.sonar;
        if !(1..=64).contains(&s.rays) {
            return Err(bad("sonar_rays", s.rays as f64, "1 … 64 rays"));
        }
        if !finite_nonneg(s.min_range) {
            return Err(bad("sonar_min_range", s.min_range, "≥ 0 m"));
        }
        if !(finite_pos(s.specular_angle) && s.specular_angle <= std::f64::consts::FRAC_PI_2) {
            return Err(bad(
                "specular_angle",
                s.specular_angle.to_degrees(),
                "an angle in (0, 90]°",
            ));
        }
        if s.max_bounces > 8 {
            return Err(bad("sonar_max_bounces", s.max_bounces as f64, "0 … 8"));
        }
        if !(finite_nonneg(s.crosstalk) && s.crosstalk <= 1.0) {
            return Err(bad(
                "sonar_crosstalk",
                s.crosstalk,
                "a probability in [0, 1]",
            ));
        }
        let ir = &self.infrared;
        if !finite_nonneg(ir.range) {
            return Err(bad("infrared_range", ir.range, "≥ 0 m"));
        }
        if !(finite_pos(ir.beam_width) && ir.beam_width < std::f64::consts::TAU) {
            return Err(bad(
                "infrared_beam_width",
                ir.beam_width.to_degrees(),
                "an angle in (0, 360)°",
            ));
        }
        if !(1..=16).contains(&ir.rays) {
            return Err(bad("infrared_rays", ir.rays as f64, "1 … 16 rays"));
        }
        if !finite_pos(self.grid_cell) {
            return Err(bad("grid_cell", self.grid_cell, "> 0 m"));
        }
        let r = &self.robot;
        if !finite_pos(r.track_width) {
            return Err(bad("track_width", r.track_width, "> 0 m"));
        }
        if !r.start.is_finite() {
            return Err(SimError::StartPose);
        }
        for (index, p) in r.pods.iter().enumerate() {
            let ok = p.x.is_finite()
                && p.y.is_finite()
                && p.direction.is_finite()
                && finite_pos(p.beam_width)
                && p.beam_width < std::f64::consts::TAU
                && finite_pos(p.max_range)
                && p.max_range > s.min_range;
            if !ok {
                return Err(SimError::Pod { index });
            }
        }
        if self.arena.len() < 3 || self.arena.iter().any(|v| !v.is_finite()) {
            return Err(SimError::Arena);
        }
        for (index, m) in self.moving.iter().enumerate() {
            let ok = match &m.path {
                MovingPath::Velocity(v) => v.is_finite(),
                MovingPath::Waypoints { points, speed, .. } => {
                    !points.is_empty() && points.iter().all(|p| p.is_finite()) && finite_pos(*speed)
                }
            };
            if !ok {
                return Err(SimError::MovingPath { index });
            }
        }
        Ok(())
    }
}

/// Assumed length of the Tag robot's footprint, metres (the thesis gives no
/// body dimensions; scenarios may set their own footprint).
pub const TAG_LENGTH: f64 = 0.36;
/// Assumed width of the Tag robot's footprint, metres (tracks 0.205 m apart
/// centre to centre, plus the tracks themselves).
pub const TAG_WIDTH: f64 = 0.28;

impl RobotBody {
    /// The Tag robot at `start`: a [`TAG_LENGTH`] × [`TAG_WIDTH`] rectangle
    /// centred on the reference point, W = 0.205 m, the three pods of
    /// [`tag_pods`].
    pub fn tag(start: Pose) -> RobotBody {
        let (hl, hw) = (0.5 * TAG_LENGTH, 0.5 * TAG_WIDTH);
        let footprint = fuzzynav_geom::Rect::new(Vec2::new(-hl, -hw), Vec2::new(hl, hw))
            .expect("positive constant dimensions");
        RobotBody {
            start,
            footprint: Shape::Rect(footprint),
            track_width: fuzzynav_hal::constants::TRACK_SEPARATION,
            pods: tag_pods(hl, hw),
        }
    }
}

impl SimConfig {
    /// A world of `arena` walls holding `robot`, no obstacles, default
    /// models.
    pub fn new(arena: Vec<Vec2>, robot: RobotBody) -> SimConfig {
        SimConfig {
            arena,
            obstacles: Vec::new(),
            moving: Vec::new(),
            robot,
            drive: DriveParams::default(),
            sonar: SonarParams::default(),
            infrared: InfraredParams::default(),
            grid_cell: 0.5,
        }
    }

    /// A rectangular arena from (0, 0) to (`width`, `height`).
    pub fn rectangle(width: f64, height: f64) -> Vec<Vec2> {
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(width, 0.0),
            Vec2::new(width, height),
            Vec2::new(0.0, height),
        ]
    }
}
