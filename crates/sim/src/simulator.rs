//! The simulated Tag robot: physics stepping, collisions and the
//! [`RobotIo`] implementation.

use std::time::Duration;

use fuzzynav_geom::{Pose, Shape, Vec2};
use fuzzynav_hal::{EncoderCounts, HalError, MotorCommand, PodMount, PodReading, RobotIo};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::config::{Mapping, MovingPath, Repeat, SimConfig};
use crate::drive::{arc_step, wrap_angle};
use crate::encoder::Encoder;
use crate::error::SimError;
use crate::geo::{self, P};
use crate::log::{SimLog, StepRecord};
use crate::motor::{track_speed_at_voltage, Motor};
use crate::scene::{Motion, ObstacleId, ObstacleKind, Outline, Placed, Scene};
use crate::sensors::PodRays;

/// How far out (m) a clearance query looks; also the most free travel one
/// query can grant.
const LOOKAHEAD: f64 = 0.5;
/// A contact ends once the gap has opened beyond this, metres.
const RELEASE_GAP: f64 = 1e-3;
/// Bisection steps locating the moment of contact within a physics step
/// (2⁻¹² of a step's travel: well under a micrometre).
const CONTACT_BISECTIONS: usize = 12;

/// One collision: the robot's footprint met an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Collision {
    /// Simulated time of contact, seconds.
    pub time: f64,
    /// True pose at contact.
    pub x: f64,
    /// True pose at contact (north), metres.
    pub y: f64,
    /// True heading at contact, radians.
    pub theta: f64,
    /// What was hit.
    pub obstacle: ObstacleId,
    /// Point of the obstacle nearest the robot at contact, world frame.
    pub point: [f64; 2],
    /// The pod whose tactile sensor fired (the one facing the contact).
    pub pod: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Contact {
    obstacle: ObstacleId,
    pod: Option<usize>,
}

/// The robot's footprint in its own frame.
#[derive(Debug, Clone)]
enum Footprint {
    Polygon(Vec<P>),
    Circle { offset: P, radius: f64 },
}

/// The simulated Tag robot in its true world.
///
/// Build it with [`Simulator::new`] from a scenario or
/// [`Simulator::from_config`]; drive it through [`RobotIo`]. The inherent
/// methods below that report the truth (pose, collisions, obstacle
/// positions) are for logs, figures and tests — robot-side software must
/// see the robot only through [`RobotIo`].
#[derive(Debug, Clone)]
pub struct Simulator {
    pub(crate) config: SimConfig,
    pub(crate) scene: Scene,
    footprint: Footprint,
    /// Radius of a circle about the reference point containing the footprint.
    radius: f64,
    fp_world: Vec<P>,
    pub(crate) pose: Pose,
    t_ns: u64,
    step_ns: u64,
    full_decay: f64,
    motors: [Motor; 2],
    encoders: [Encoder; 2],
    pulses_total: [u64; 2],
    command: MotorCommand,
    target: [f64; 2],
    /// Guaranteed obstacle-free travel from the current pose, metres.
    free: f64,
    /// Clearance at the current pose, metres — exact while in contact
    /// (every step then computes it), a lower bound otherwise.
    gap: f64,
    contact: Option<Contact>,
    collisions: Vec<Collision>,
    pub(crate) rays: PodRays,
    /// Scratch queue of specular sonar rays to follow (reused per read).
    pub(crate) bounce_queue: Vec<(P, P, f64)>,
    mounts: Vec<PodMount>,
    pub(crate) last_readings: Vec<PodReading>,
    motion_rng: ChaCha8Rng,
    pub(crate) sensor_rng: ChaCha8Rng,
    log: Option<SimLog>,
    logged_collisions: usize,
    /// Scenario ids of the known, unmapped and moving obstacles (empty when
    /// built from a bare configuration).
    names: [Vec<String>; 3],
}

fn outline_of(shape: &Shape) -> Outline {
    match shape {
        Shape::Circle(c) => Outline::Circle {
            centre: c.center,
            radius: c.radius,
        },
        other => Outline::Polygon(other.to_polygon(1e-3).vertices().to_vec()),
    }
}

fn motion_of(path: &MovingPath) -> Motion {
    match path {
        MovingPath::Velocity(v) => Motion::Velocity(*v),
        MovingPath::Waypoints {
            points,
            speed,
            repeat,
        } => {
            let first = points[0];
            let mut route: Vec<P> = points.clone();
            match repeat {
                Repeat::Stop => {}
                Repeat::Loop => route.push(first),
                Repeat::Reverse => route.extend(points.iter().rev().skip(1)),
            }
            let mut knots = vec![(0.0, P::ZERO)];
            let mut t = 0.0;
            for w in route.windows(2) {
                let leg = (w[1] - w[0]).length();
                if leg > 0.0 {
                    t += leg / speed;
                    knots.push((t, w[1] - first));
                }
            }
            Motion::Knots {
                knots,
                periodic: *repeat != Repeat::Stop && t > 0.0,
            }
        }
    }
}

impl Simulator {
    /// A simulator of `scenario`'s true world, its random processes (sonar
    /// spread, slip and speed noise, cross-talk) seeded with `seed`.
    pub fn new(scenario: &fuzzynav_world::Scenario, seed: u64) -> Result<Simulator, SimError> {
        let mut sim = Simulator::from_config(SimConfig::from_scenario(scenario), seed)?;
        let ids = |v: &[fuzzynav_world::Obstacle]| v.iter().map(|o| o.id.clone()).collect();
        sim.names = [
            ids(&scenario.known),
            ids(&scenario.unmapped),
            scenario.moving.iter().map(|m| m.id.clone()).collect(),
        ];
        Ok(sim)
    }

    /// A simulator of `config`, its random processes seeded with `seed`.
    pub fn from_config(config: SimConfig, seed: u64) -> Result<Simulator, SimError> {
        config.validate()?;
        let statics: Vec<(Outline, ObstacleId)> = {
            let (mut known, mut unmapped) = (0, 0);
            config
                .obstacles
                .iter()
                .map(|o| {
                    let id = match o.mapping {
                        Mapping::Known => {
                            known += 1;
                            ObstacleId {
                                kind: ObstacleKind::Known,
                                index: known - 1,
                            }
                        }
                        Mapping::Unmapped => {
                            unmapped += 1;
                            ObstacleId {
                                kind: ObstacleKind::Unmapped,
                                index: unmapped - 1,
                            }
                        }
                    };
                    (outline_of(&o.shape), id)
                })
                .collect()
        };
        let moving: Vec<(Outline, Motion)> = config
            .moving
            .iter()
            .map(|m| (outline_of(&m.shape), motion_of(&m.path)))
            .collect();
        let walls: &[P] = if config.walls { &config.arena } else { &[] };
        let mut scene = Scene::new(walls, &config.arena, &statics, &moving, config.grid_cell);
        scene.set_time(0.0);

        let footprint = match &config.robot.footprint {
            Shape::Circle(c) => Footprint::Circle {
                offset: c.center,
                radius: c.radius,
            },
            other => Footprint::Polygon(other.to_polygon(1e-3).vertices().to_vec()),
        };
        let radius = match &footprint {
            Footprint::Polygon(v) => v.iter().map(|p| p.length()).fold(0.0, f64::max),
            Footprint::Circle { offset, radius } => offset.length() + radius,
        };
        let contains_origin = match &footprint {
            Footprint::Polygon(v) => geo::point_in_polygon(P::ZERO, v),
            Footprint::Circle { offset, radius } => offset.length() < *radius,
        };
        if !contains_origin || !radius.is_finite() {
            return Err(SimError::Footprint(format!("{:?}", config.robot.footprint)));
        }
        let start = config.robot.start;
        if !geo::point_in_polygon(start.position(), &config.arena) {
            return Err(SimError::StartOutsideArena);
        }
        if let Some(id) = scene.inside_static_polygon(start.position()) {
            return Err(SimError::StartInCollision(id));
        }

        let step_ns = (config.drive.physics_step * 1e9).round().max(1.0) as u64;
        let motor = Motor::new(config.drive.motor_time_constant);
        let full_decay = motor.decay(step_ns as f64 * 1e-9);
        let mounts: Vec<PodMount> = config.robot.pods.iter().map(|p| p.mount).collect();
        let rays = PodRays::new(&mounts, &config.sonar, &config.infrared);
        let n_pods = config.robot.pods.len();
        let mut motion_rng = ChaCha8Rng::seed_from_u64(seed);
        motion_rng.set_stream(1);
        let mut sensor_rng = ChaCha8Rng::seed_from_u64(seed);
        sensor_rng.set_stream(2);
        let mut sim = Simulator {
            config,
            scene,
            footprint,
            radius,
            fp_world: Vec::new(),
            pose: Pose::new(start.x, start.y, wrap_angle(start.theta)),
            t_ns: 0,
            step_ns,
            full_decay,
            motors: [motor; 2],
            encoders: [Encoder::new(); 2],
            pulses_total: [0; 2],
            command: MotorCommand::STOP,
            target: [0.0; 2],
            free: 0.0,
            gap: 0.0,
            contact: None,
            collisions: Vec::new(),
            rays,
            bounce_queue: Vec::with_capacity(64),
            mounts,
            last_readings: vec![PodReading::default(); n_pods],
            motion_rng,
            sensor_rng,
            log: None,
            logged_collisions: 0,
            names: Default::default(),
        };
        let pose = sim.pose;
        let c = sim.clearance_at(pose);
        if c.distance <= 0.0 {
            let id = c.nearest.map(|n| n.0).unwrap_or(ObstacleId {
                kind: ObstacleKind::Wall,
                index: 0,
            });
            return Err(SimError::StartInCollision(id));
        }
        sim.free = c.distance;
        sim.gap = c.distance;
        Ok(sim)
    }

    /// Start recording one [`StepRecord`] per [`RobotIo::wait`] call.
    pub fn enable_log(&mut self) {
        if self.log.is_none() {
            self.log = Some(SimLog::new(self.config.robot.pods.len()));
            self.logged_collisions = self.collisions.len();
        }
    }

    /// The per-step log, if enabled.
    pub fn log(&self) -> Option<&SimLog> {
        self.log.as_ref()
    }

    /// Take the log out (recording continues into a fresh one).
    pub fn take_log(&mut self) -> Option<SimLog> {
        let n = self.config.robot.pods.len();
        self.log
            .as_mut()
            .map(|l| std::mem::replace(l, SimLog::new(n)))
    }

    /// The configuration being simulated.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Ground truth: the robot's true pose (heading wrapped to (−π, π]).
    pub fn true_pose(&self) -> Pose {
        self.pose
    }

    /// Ground truth: simulated time, seconds.
    pub fn time(&self) -> f64 {
        self.t_ns as f64 * 1e-9
    }

    /// Ground truth: every collision so far, in order.
    pub fn collisions(&self) -> &[Collision] {
        &self.collisions
    }

    /// Ground truth: the current track speeds (left, right), m/s.
    pub fn track_speeds(&self) -> (f64, f64) {
        (self.motors[0].speed(), self.motors[1].speed())
    }

    /// Ground truth: total encoder pulses (left, right) since the start,
    /// whatever the robot side has read and cleared.
    pub fn total_pulses(&self) -> (u64, u64) {
        (self.pulses_total[0], self.pulses_total[1])
    }

    /// A readable name for an obstacle: its id in the scenario file, or
    /// `wall south` / `east` / `north` / `west` for a rectangular arena's
    /// walls (else the [`ObstacleId`] itself, e.g. `known[2]`).
    pub fn obstacle_name(&self, id: ObstacleId) -> String {
        let list = match id.kind {
            ObstacleKind::Known => Some(&self.names[0]),
            ObstacleKind::Unmapped => Some(&self.names[1]),
            ObstacleKind::Moving => Some(&self.names[2]),
            ObstacleKind::Wall => None,
        };
        if let Some(name) = list.and_then(|l| l.get(id.index)) {
            return name.clone();
        }
        if id.kind == ObstacleKind::Wall && self.config.arena.len() == 4 && id.index < 4 {
            return format!("wall {}", ["south", "east", "north", "west"][id.index]);
        }
        id.to_string()
    }

    /// Ground truth: the footprint's outline at the true pose, world frame
    /// (for figures; a circular footprint is given as a polygon).
    pub fn true_footprint(&self) -> Vec<Vec2> {
        let (s, c) = self.pose.theta.sin_cos();
        let at = self.pose.position();
        match &self.footprint {
            Footprint::Polygon(v) => v.iter().map(|p| at + rot(*p, c, s)).collect(),
            Footprint::Circle { offset, radius } => {
                let centre = at + rot(*offset, c, s);
                (0..32)
                    .map(|k| {
                        centre + Vec2::from_angle(k as f64 * std::f64::consts::TAU / 32.0) * *radius
                    })
                    .collect()
            }
        }
    }

    /// Is the robot touching something now?
    pub fn in_contact(&self) -> Option<ObstacleId> {
        self.contact.map(|c| c.obstacle)
    }

    /// Ground truth: the moving obstacles' outlines at time `t` seconds (for
    /// figures; does not change the simulation).
    pub fn moving_obstacles_at(&self, t: f64) -> Vec<Shape> {
        self.config
            .moving
            .iter()
            .map(|m| m.shape.translated(motion_of(&m.path).offset(t)))
            .collect()
    }

    /// Experiment hook (the thesis's motor test): drive the tracks at
    /// `left` and `right` volts (signed: negative reverses) as a bench
    /// supply would, bypassing the DAC until the next
    /// [`RobotIo::write_motors`].
    pub fn drive_voltages(&mut self, left: f64, right: f64) {
        let speed = |v: f64| v.signum() * track_speed_at_voltage(v.abs());
        self.target = [speed(left), speed(right)];
    }

    /// The footprint placed at `pose`, written into `fp_world`.
    fn place(&mut self, pose: Pose) -> (P, f64) {
        let (s, c) = pose.theta.sin_cos();
        let at = pose.position();
        match &self.footprint {
            Footprint::Polygon(v) => {
                self.fp_world.clear();
                self.fp_world.extend(v.iter().map(|p| at + rot(*p, c, s)));
                (at, 0.0)
            }
            Footprint::Circle { offset, radius } => (at + rot(*offset, c, s), *radius),
        }
    }

    fn clearance_at(&mut self, pose: Pose) -> crate::scene::Clearance {
        let (centre, r) = self.place(pose);
        let placed = match self.footprint {
            Footprint::Polygon(_) => Placed::Polygon(&self.fp_world),
            Footprint::Circle { .. } => Placed::Circle(centre, r),
        };
        self.scene
            .clearance(placed, pose.position(), self.radius, LOOKAHEAD)
    }

    fn gauss(&mut self) -> f64 {
        // Box–Muller; one draw per call keeps the stream simple to reason about.
        let u1: f64 = self.motion_rng.gen::<f64>().max(1e-300);
        let u2: f64 = self.motion_rng.gen();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    fn pose_after(&self, left: f64, right: f64) -> (Pose, f64) {
        let st = arc_step(self.pose.theta, left, right, self.config.robot.track_width);
        let pose = Pose::new(
            self.pose.x + st.dx,
            self.pose.y + st.dy,
            self.pose.theta + st.dtheta,
        );
        let bound = (st.dx * st.dx + st.dy * st.dy).sqrt() + self.radius * st.dtheta.abs();
        (pose, bound)
    }

    /// Advance the physics by `h_ns` nanoseconds (at most one step).
    fn physics_step(&mut self, h_ns: u64) {
        let h = h_ns as f64 * 1e-9;
        let t_end = self.t_ns + h_ns;
        if self.scene.moving_count() > 0 {
            self.scene.set_time(t_end as f64 * 1e-9);
        }
        let decay = if h_ns == self.step_ns {
            self.full_decay
        } else {
            self.motors[0].decay(h)
        };
        let d = self.config.drive;
        let mut travel = [0.0; 2];
        let mut ground = [0.0; 2];
        for i in 0..2 {
            let mut target = self.target[i];
            if d.speed_noise > 0.0 {
                target *= 1.0 + d.speed_noise * self.gauss();
            }
            travel[i] = self.motors[i].advance(target, h, decay);
            let mut slip = d.slip;
            if d.slip_noise > 0.0 {
                slip += d.slip_noise * self.gauss();
            }
            ground[i] = travel[i] * (1.0 - slip.clamp(0.0, 0.99));
        }
        let (candidate, bound) = self.pose_after(ground[0], ground[1]);
        let approach = self.scene.moving_max_speed() * h;
        let fraction = if self.contact.is_none() && self.free >= bound + approach {
            self.free -= bound + approach;
            self.pose = Pose::new(candidate.x, candidate.y, wrap_angle(candidate.theta));
            1.0
        } else {
            let c = self.clearance_at(candidate);
            if c.distance > 0.0 {
                self.free = c.distance;
                self.gap = c.distance;
                if c.distance > RELEASE_GAP {
                    self.contact = None;
                }
                self.pose = Pose::new(candidate.x, candidate.y, wrap_angle(candidate.theta));
                1.0
            } else {
                self.block(ground, c.nearest, t_end)
            }
        };
        for ((enc, total), d) in self
            .encoders
            .iter_mut()
            .zip(&mut self.pulses_total)
            .zip(travel)
        {
            let before = enc.count();
            enc.travel(d * fraction);
            *total += u64::from(enc.count().saturating_sub(before));
        }
        self.t_ns = t_end;
    }

    /// The step would overlap an obstacle: move to the last free fraction
    /// of it, stop the tracks, fire the tactile sensor and count the
    /// collision (or, already touching, scrape along if possible). Returns
    /// the fraction of the step's track travel made.
    fn block(&mut self, ground: [f64; 2], nearest: Option<(ObstacleId, P)>, t_end: u64) -> f64 {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let mut hit = nearest;
        // Already pressed against it (the gap is known while in contact):
        // any progress would be below the release gap, so stay put.
        let start_gap = if self.contact.is_some() {
            self.gap
        } else {
            self.clearance_at(self.pose).distance
        };
        let mut best_pose = self.pose;
        let mut best_gap = start_gap;
        if start_gap > RELEASE_GAP || (self.contact.is_none() && start_gap > 0.0) {
            for _ in 0..CONTACT_BISECTIONS {
                let mid = 0.5 * (lo + hi);
                let (p, _) = self.pose_after(ground[0] * mid, ground[1] * mid);
                let c = self.clearance_at(p);
                if c.distance > 0.0 {
                    lo = mid;
                    best_pose = p;
                    best_gap = c.distance;
                } else {
                    hi = mid;
                    hit = c.nearest.or(hit);
                }
            }
        }
        self.gap = best_gap;
        self.pose = Pose::new(best_pose.x, best_pose.y, wrap_angle(best_pose.theta));
        self.free = 0.0;
        let was_touching = self.contact.is_some();
        // Already touching before this step: the robot may scrape along the
        // obstacle — the rest of the step as a translation along the
        // obstacle's surface (its part into the obstacle removed), or else as
        // a pure turn, if that is free (the tracks slip; the encoders count
        // their full travel). The first touch always stops the robot.
        let mut scraped = false;
        if was_touching {
            let rest = 1.0 - lo;
            let st = arc_step(
                self.pose.theta,
                ground[0] * rest,
                ground[1] * rest,
                self.config.robot.track_width,
            );
            // Slide: the translation less its part into the obstacle.
            let mut d = Vec2::new(st.dx, st.dy);
            if let Some((_, point)) = hit {
                if let Some(n) = (self.pose.position() - point).normalized() {
                    let into = d.dot(n);
                    if into < 0.0 {
                        d -= n * into;
                    }
                }
            }
            let slide = Pose::new(self.pose.x + d.x, self.pose.y + d.y, self.pose.theta);
            let turn = Pose::new(self.pose.x, self.pose.y, self.pose.theta + st.dtheta);
            for cand in [slide, turn] {
                if cand == self.pose {
                    continue;
                }
                let c = self.clearance_at(cand);
                if c.distance > 0.0 {
                    self.pose = Pose::new(cand.x, cand.y, wrap_angle(cand.theta));
                    self.gap = c.distance;
                    scraped = true;
                    break;
                }
            }
        }
        if !scraped {
            self.motors[0].halt();
            self.motors[1].halt();
        }
        let (obstacle, point) = hit.unwrap_or((
            ObstacleId {
                kind: ObstacleKind::Wall,
                index: 0,
            },
            self.pose.position(),
        ));
        let pod = self.pod_facing(point);
        let is_new = self.contact.is_none_or(|c| c.obstacle != obstacle);
        self.contact = Some(Contact { obstacle, pod });
        if is_new {
            // A contact with a new obstacle stops the robot, scraping or not.
            if scraped {
                self.motors[0].halt();
                self.motors[1].halt();
            }
            self.collisions.push(Collision {
                time: t_end as f64 * 1e-9,
                x: self.pose.x,
                y: self.pose.y,
                theta: self.pose.theta,
                obstacle,
                point: [point.x, point.y],
                pod,
            });
        }
        if scraped {
            1.0
        } else {
            lo
        }
    }

    /// The pod whose looking direction is nearest the bearing of `point`.
    fn pod_facing(&self, point: P) -> Option<usize> {
        let local = self.pose.inverse_transform_point(point);
        let bearing = local.y.atan2(local.x);
        self.config
            .robot
            .pods
            .iter()
            .enumerate()
            .map(|(i, p)| (i, wrap_angle(bearing - p.mount.direction).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    pub(crate) fn tactile(&self, pod: usize) -> bool {
        self.contact.is_some_and(|c| c.pod == Some(pod))
    }

    fn record(&mut self) {
        let Some(log) = self.log.as_mut() else {
            return;
        };
        let new = self.collisions.len() - self.logged_collisions;
        log.collisions
            .extend_from_slice(&self.collisions[self.logged_collisions..]);
        self.logged_collisions = self.collisions.len();
        log.records.push(StepRecord {
            time: self.t_ns as f64 * 1e-9,
            x: self.pose.x,
            y: self.pose.y,
            theta: self.pose.theta,
            left_speed: self.motors[0].speed(),
            right_speed: self.motors[1].speed(),
            motors: [
                self.command.left_forward,
                self.command.left_reverse,
                self.command.right_forward,
                self.command.right_reverse,
            ],
            pulses: [self.pulses_total[0], self.pulses_total[1]],
            new_collisions: new,
            total_collisions: self.collisions.len(),
            contact: self.contact.map(|c| c.obstacle),
            pods: self.last_readings.clone(),
        });
    }
}

#[inline]
fn rot(p: P, c: f64, s: f64) -> P {
    Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

impl RobotIo for Simulator {
    fn pod_mounts(&self) -> &[PodMount] {
        &self.mounts
    }

    fn read_pod(&mut self, index: usize) -> Result<PodReading, HalError> {
        let count = self.config.robot.pods.len();
        if index >= count {
            return Err(HalError::NoSuchPod { index, count });
        }
        let reading = self.sense_pod(index);
        self.last_readings[index] = reading;
        Ok(reading)
    }

    fn read_and_clear_encoders(&mut self) -> Result<EncoderCounts, HalError> {
        Ok(EncoderCounts {
            left: self.encoders[0].read_and_clear(),
            right: self.encoders[1].read_and_clear(),
        })
    }

    fn write_motors(&mut self, command: MotorCommand) -> Result<(), HalError> {
        self.command = command;
        let (l, r) = self.config.drive.dac.target_speeds(&command);
        self.target = [l, r];
        Ok(())
    }

    fn now(&self) -> Duration {
        Duration::from_nanos(self.t_ns)
    }

    fn wait(&mut self, duration: Duration) -> Result<(), HalError> {
        let mut left = u64::try_from(duration.as_nanos()).unwrap_or(u64::MAX);
        while left > 0 {
            let h = left.min(self.step_ns);
            self.physics_step(h);
            left -= h;
        }
        self.record();
        Ok(())
    }
}
