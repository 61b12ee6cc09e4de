//! What the simulator simulates: the true world, the robot's body and the
//! model parameters, resolved and checked.
//!
//! [`SimConfig`] is the simulator's one input. `SimConfig::from_scenario`
//! (in `simulator`) builds it from a scenario file; tests, benchmarks and
//! experiments can also build one directly.

use fuzzynav_geom::{Pose, Shape, Vec2};
use fuzzynav_hal::PodMount;
pub use fuzzynav_world::Repeat;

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
    /// after the last one it stops, loops back to the first, or retraces
    /// its way (the scenario's `repeat`).
    Waypoints {
        /// Way-points, world frame, metres; the first is the start.
        points: Vec<Vec2>,
        /// Speed along the way-points, m/s.
        speed: f64,
        /// What happens after the last way-point.
        repeat: Repeat,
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
    /// Sensor pods, in the order the robot side sees them.
    pub pods: Vec<SimPod>,
}

/// One sensor pod as the simulator needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimPod {
    /// Mount, sonar beam width and maximum sonar range (what the robot
    /// side sees through [`fuzzynav_hal::RobotIo::pod_mounts`]).
    pub mount: PodMount,
    /// Range of the pod's infrared detector, metres.
    pub infrared_range: f64,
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
    /// Spread of the readings at one range, counts: 20 draws them across
    /// table 1's measured band, 0 takes its middle (see [`crate::sonar`]).
    pub spread: f64,
}

impl Default for SonarParams {
    fn default() -> Self {
        SonarParams {
            rays: 5,
            min_range: 0.0,
            specular_angle: 30f64.to_radians(),
            specular: Specular::MultiPath,
            max_bounces: 1,
            crosstalk: 0.0,
            spread: crate::sonar::TABLE_SPREAD,
        }
    }
}

/// Infrared detector parameters (each pod has its own range).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InfraredParams {
    /// Full beam width, radians.
    pub beam_width: f64,
    /// Rays across the beam.
    pub rays: usize,
}

impl Default for InfraredParams {
    fn default() -> Self {
        InfraredParams {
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
    /// Relative standard deviation of each track's target speed, drawn per
    /// step (the motor lag smooths it).
    pub speed_noise: f64,
    /// The D/A card and amplifier.
    pub dac: DacCalibration,
}

impl Default for DriveParams {
    fn default() -> Self {
        DriveParams {
            physics_step: 0.01,
            motor_time_constant: 0.15,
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
    /// Arena boundary (a simple polygon, world frame).
    pub arena: Vec<Vec2>,
    /// Whether the arena's edges are walls.
    pub walls: bool,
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

/// Convert the scenario's pods (the world crate's defaults: the Tag robot's
/// left, front and right pods, or a ring) into the simulator's.
pub fn pods_from_world(pods: &[fuzzynav_world::SensorPod]) -> Vec<SimPod> {
    pods.iter()
        .map(|p| SimPod {
            mount: PodMount {
                x: p.position.x,
                y: p.position.y,
                direction: p.direction,
                beam_width: p.beam_width,
                max_range: p.range,
            },
            infrared_range: p.infrared_range,
        })
        .collect()
}

fn bad(name: &'static str, value: f64, expected: impl Into<String>) -> SimError {
    SimError::Setting {
        name,
        value,
        expected: expected.into(),
    }
}

impl SimConfig {
    /// Check every parameter for physical sense.
    pub fn validate(&self) -> Result<(), SimError> {
        let d = &self.drive;
        let finite_pos = |v: f64| v.is_finite() && v > 0.0;
        let finite_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        // The scenario's bounds, so a config built in code is held to what
        // a file is.
        if !fuzzynav_world::physics_step_ok(d.physics_step) {
            use fuzzynav_world::{MAX_PHYSICS_STEP, MIN_PHYSICS_STEP};
            return Err(bad(
                "physics_step",
                d.physics_step,
                format!("a step in [{MIN_PHYSICS_STEP}, {MAX_PHYSICS_STEP}] s"),
            ));
        }
        if !finite_nonneg(d.motor_time_constant) {
            return Err(bad("motor_time_constant", d.motor_time_constant, "≥ 0 s"));
        }
        if !(finite_nonneg(d.slip) && d.slip < 1.0) {
            return Err(bad("slip", d.slip, "a fraction in [0, 1)"));
        }
        if !finite_nonneg(d.slip_noise) || d.slip_noise > 0.5 {
            return Err(bad(
                "slip_noise",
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
        if !(finite_nonneg(s.specular_angle) && s.specular_angle <= std::f64::consts::FRAC_PI_2) {
            return Err(bad(
                "specular_angle",
                s.specular_angle.to_degrees(),
                "an angle in [0, 90]°",
            ));
        }
        if !finite_nonneg(s.spread) {
            return Err(bad("sonar_noise", s.spread, "≥ 0 counts"));
        }
        if s.max_bounces > 8 {
            return Err(bad("sonar_bounces", s.max_bounces as f64, "0 … 8"));
        }
        if !(finite_nonneg(s.crosstalk) && s.crosstalk <= 1.0) {
            return Err(bad(
                "crosstalk_probability",
                s.crosstalk,
                "a probability in [0, 1]",
            ));
        }
        let ir = &self.infrared;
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
        for (index, pod) in r.pods.iter().enumerate() {
            let p = &pod.mount;
            let ok = finite_nonneg(pod.infrared_range)
                && p.x.is_finite()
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

impl RobotBody {
    /// The Tag robot at `start`, as a scenario file's defaults describe it
    /// (`fuzzynav_world::pods`: 0.30 m × 0.26 m footprint, W = 0.205 m,
    /// left, front and right pods).
    pub fn tag(start: Pose) -> RobotBody {
        let footprint = fuzzynav_world::pods::tag_footprint();
        let pods = pods_from_world(&fuzzynav_world::pods::tag_pods(&footprint));
        RobotBody {
            start,
            footprint: Shape::Polygon(footprint),
            track_width: fuzzynav_hal::constants::TRACK_SEPARATION,
            pods,
        }
    }

    /// The same body with a ring of `n` evenly spaced pods round the
    /// footprint instead of the Tag robot's three.
    pub fn with_ring(mut self, n: usize) -> RobotBody {
        let fp = match &self.footprint {
            Shape::Polygon(p) => p.clone(),
            other => other.to_polygon(1e-3),
        };
        self.pods = pods_from_world(&fuzzynav_world::pods::ring(&fp, n, None, None, None));
        self
    }
}

impl SimConfig {
    /// A world of `arena` walls holding `robot`, no obstacles, default
    /// models.
    pub fn new(arena: Vec<Vec2>, robot: RobotBody) -> SimConfig {
        SimConfig {
            arena,
            walls: true,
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

impl SimConfig {
    /// The simulated world of a scenario: its arena and walls, known,
    /// unmapped and moving obstacles, robot and pods, and its `[sim]`
    /// settings.
    pub fn from_scenario(scenario: &fuzzynav_world::Scenario) -> SimConfig {
        let st = &scenario.sim;
        let arena = SimConfig::rectangle(scenario.arena.width, scenario.arena.height);
        let obstacles = scenario
            .known
            .iter()
            .map(|o| (o, Mapping::Known))
            .chain(scenario.unmapped.iter().map(|o| (o, Mapping::Unmapped)))
            .map(|(o, mapping)| StaticObstacle {
                shape: o.shape.clone(),
                mapping,
            })
            .collect();
        let moving = scenario
            .moving
            .iter()
            .map(|m| MovingObstacle {
                shape: m.shape.clone(),
                path: match &m.motion {
                    fuzzynav_world::Motion::Constant { velocity } => {
                        MovingPath::Velocity(*velocity)
                    }
                    fuzzynav_world::Motion::Waypoints {
                        points,
                        speed,
                        repeat,
                    } => MovingPath::Waypoints {
                        // The world's way-points are visited by the shape's
                        // centroid, starting from where it is at t = 0.
                        points: std::iter::once(m.shape.centroid())
                            .chain(points.iter().copied())
                            .collect(),
                        speed: *speed,
                        repeat: *repeat,
                    },
                },
            })
            .collect();
        let r = &scenario.robot;
        SimConfig {
            arena,
            walls: scenario.arena.walls,
            obstacles,
            moving,
            robot: RobotBody {
                start: r.start,
                footprint: Shape::Polygon(r.footprint.clone()),
                track_width: r.track_width,
                pods: pods_from_world(&r.pods),
            },
            drive: DriveParams {
                physics_step: st.physics_step,
                motor_time_constant: st.motor_time_constant,
                slip: st.slip,
                slip_noise: st.slip_noise,
                speed_noise: st.speed_noise,
                dac: DacCalibration {
                    volts_at_stop: st.dac_volts_at_stop,
                    volts_at_full: st.dac_volts_at_full,
                    ..DacCalibration::TAG
                },
            },
            sonar: SonarParams {
                rays: st.sonar_rays,
                min_range: st.sonar_min_range,
                specular_angle: st.specular_angle,
                specular: match st.specular {
                    fuzzynav_world::SpecularMode::Multipath => Specular::MultiPath,
                    fuzzynav_world::SpecularMode::Lost => Specular::Lost,
                },
                max_bounces: st.sonar_bounces,
                crosstalk: if st.crosstalk {
                    st.crosstalk_probability
                } else {
                    0.0
                },
                spread: st.sonar_noise,
            },
            infrared: InfraredParams {
                beam_width: st.infrared_beam_width,
                rays: st.infrared_rays,
            },
            grid_cell: st.grid_cell,
        }
    }
}
