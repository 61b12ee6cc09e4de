//! Map matching (beyond the thesis, its conclusions' next step after the
//! local map): Monte Carlo localisation of the robot against the
//! downloaded map, correcting the drift of the dead reckoning.
//!
//! A cloud of pose hypotheses (particles) follows the odometry of eqs.
//! I–III, each moved with its own draw of the track-slip and encoder
//! noise ([`motion`]); each cycle the pods' readings weigh them by how
//! well the map explains what the sonars heard and the infrared detectors
//! saw from there ([`sensor`], read through a distance field precomputed
//! from the map, [`field`]); when the weights have collapsed onto a few
//! the cloud is resampled. A particle filter — as AMCL does — rather than
//! a Kalman filter because three forward pods see little: the estimate is
//! often ambiguous (a corridor tells the robot how far it is from the
//! walls but not how far along it is), and a cloud says so where a single
//! Gaussian would be confidently wrong.
//!
//! **Honesty.** The cloud's spread is the estimate's covariance
//! ([`Estimate::covariance`]). The pose the robot uses follows the cloud
//! only along the directions the cloud has pinned down: the correction
//! from the dead-reckoned pose is split along the principal axes of the
//! cloud's position covariance, applied on an axis whose spread is below
//! [`LocaliseConfig::confident_spread`] and dropped on the others, and
//! the heading likewise. So on open floor, where the map says nothing and
//! the cloud diffuses, the robot drives on its odometry
//! ([`PoseSource::Odometry`]); in a corridor it is corrected across the
//! corridor only ([`PoseSource::Partial`]); near corners and obstacles
//! fully ([`PoseSource::Map`]).
//!
//! Everything here sees only the encoder counts, the pods' readings, the
//! pods' mounts and the downloaded map — never the simulator — and every
//! draw comes from a ChaCha8 generator seeded by [`LocaliseConfig::seed`],
//! so a run is the same bit for bit.
//!
//! ```
//! use fuzzynav_geom::{Pose, Rect, Vec2};
//! use fuzzynav_nav::guard::KnownMap;
//! use fuzzynav_nav::localise::{LocaliseConfig, Localiser, PoseSource};
//!
//! let walls = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(6.0, 4.0)).unwrap();
//! let map = KnownMap::new([], Some(walls));
//! let start = Pose::new(1.0, 2.0, 0.0);
//! let mut loc = Localiser::new(&map, start, LocaliseConfig::default()).unwrap();
//! loc.predict(0.05, 0.0);
//! let e = loc.estimate();
//! assert!((e.pose.x - 1.05).abs() < 0.02 && e.source != PoseSource::Odometry);
//! ```

pub mod field;
pub mod motion;
pub mod sensor;

use std::sync::Arc;

use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_hal::{PodMount, PodReading};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::guard::KnownMap;
use crate::odometry::wrap_angle;
use field::DistanceField;
use motion::MotionNoise;
use sensor::SensorModel;

/// Settings of the map matcher ([`crate::NavigatorConfig::localise`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocaliseConfig {
    /// Particles in the cloud.
    pub particles: usize,
    /// Seed of the filter's random draws.
    pub seed: u64,
    /// Spread of the cloud at the start, metres (x and y) …
    pub initial_spread: f64,
    /// … and radians (heading).
    pub initial_heading_spread: f64,
    /// Side of the distance field's cells, metres.
    pub cell: f64,
    /// The odometry's noise, per cycle.
    pub motion: MotionNoise,
    /// The pods' sensor model.
    pub sensor: SensorModel,
    /// Each cycle's log-likelihood is scaled by this (< 1: the readings
    /// of successive cycles are far from independent — the same wall,
    /// heard again — and taking each at full weight would make the cloud
    /// collapse faster than the evidence allows).
    pub temper: f64,
    /// Resample when the effective number of particles falls below this
    /// fraction of the cloud.
    pub resample_below: f64,
    /// A principal axis of the cloud whose standard deviation is below
    /// this, metres, is pinned down by the map: the pose follows the cloud
    /// along it.
    pub confident_spread: f64,
    /// The heading follows the cloud's when its standard deviation is
    /// below this, radians.
    pub confident_heading: f64,
    /// Weigh the readings while the pilot is in avoidance mode too (off:
    /// dead reckoning only while it goes round an obstacle the map does
    /// not hold, which the pods then hear more than anything the map
    /// holds). On by default: off, the blocked corridor (`--replan`,
    /// seeds 1–10) reached 6 of 10, against 10 of 10 on — the cloud that
    /// drifts while the robot scrapes along the closure is pulled back by
    /// the walls it also hears.
    pub weigh_while_avoiding: bool,
    /// A robot standing still weighs its readings every this many cycles
    /// (0: never, the default). The same readings heard again are little
    /// new evidence; meant for a robot the footprint guard has stopped
    /// because its estimate put it against a wall, but measured it did
    /// not free one (`long` seed 11) and on the blocked corridor
    /// (`--replan`, seeds 1–10) it turned one arrival into a collision
    /// (9 of 10 reached, against 10 of 10 without).
    pub still_every: u32,
}

impl Default for LocaliseConfig {
    fn default() -> Self {
        LocaliseConfig {
            particles: 200,
            seed: 0x10ca_115e,
            initial_spread: 0.03,
            initial_heading_spread: 0.03,
            cell: 0.03,
            motion: MotionNoise::default(),
            sensor: SensorModel::default(),
            temper: 0.5,
            resample_below: 0.5,
            confident_spread: 0.12,
            confident_heading: 8f64.to_radians(),
            weigh_while_avoiding: true,
            still_every: 0,
        }
    }
}

/// Where the pose the robot uses came from this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PoseSource {
    /// The cloud has pinned down both position axes and the heading.
    Map,
    /// The cloud has pinned down some of them (a corridor: across it, not
    /// along it); the rest is dead reckoning.
    Partial,
    /// The map says nothing here: dead reckoning since the last fix.
    Odometry,
}

impl PoseSource {
    /// Lower-case name, as in `trajectory.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            PoseSource::Map => "map",
            PoseSource::Partial => "partial",
            PoseSource::Odometry => "odometry",
        }
    }
}

/// Covariance of the cloud: x, y in m², θ in rad², and their cross terms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Covariance {
    /// Var(x).
    pub xx: f64,
    /// Cov(x, y).
    pub xy: f64,
    /// Var(y).
    pub yy: f64,
    /// Var(θ).
    pub tt: f64,
    /// Cov(x, θ).
    pub xt: f64,
    /// Cov(y, θ).
    pub yt: f64,
}

impl Covariance {
    /// The position ellipse: standard deviations along the two principal
    /// axes (largest first) and the angle of the first, radians.
    pub fn ellipse(&self) -> (f64, f64, f64) {
        let tr = 0.5 * (self.xx + self.yy);
        let det = self.xx * self.yy - self.xy * self.xy;
        let disc = (tr * tr - det).max(0.0).sqrt();
        let (l1, l2) = (tr + disc, (tr - disc).max(0.0));
        let angle = 0.5 * (2.0 * self.xy).atan2(self.xx - self.yy);
        (l1.max(0.0).sqrt(), l2.sqrt(), angle)
    }
}

/// One cycle's result of the map matcher (telemetry: `trajectory.csv`,
/// the GUI's ellipse, the mission log).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The pose the robot uses (see the module docs).
    pub pose: Pose,
    /// The cloud's weighted mean.
    pub mean: Pose,
    /// The cloud's covariance.
    pub covariance: Covariance,
    /// Where [`Estimate::pose`] came from.
    pub source: PoseSource,
    /// The odometry alone, from the start pose, as the robot would believe
    /// without map matching (the same encoder counts, eqs. I–III).
    pub odometry: Pose,
    /// Whether this cycle's readings told the particles apart (the map
    /// said something here).
    pub informed: bool,
}

/// Why the map matcher cannot start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LocaliseError {
    /// The map holds nothing to match against.
    #[error("map matching needs a map: the downloaded map is empty")]
    EmptyMap,
    /// A setting is out of range.
    #[error("map matching setting `{name}` is {value}; it must be {expected}")]
    Setting {
        /// The setting's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
}

/// The map matcher: the cloud, the map's distance field, and the pose it
/// reports.
#[derive(Debug, Clone)]
pub struct Localiser {
    config: LocaliseConfig,
    field: Arc<DistanceField>,
    particles: Vec<Pose>,
    weights: Vec<f64>,
    scratch: Vec<Pose>,
    rng: ChaCha8Rng,
    pose: Pose,
    odometry: Pose,
    last: Estimate,
    still: u32,
}

impl Localiser {
    /// A matcher on `map` for a robot starting at `start`.
    pub fn new(
        map: &KnownMap,
        start: Pose,
        config: LocaliseConfig,
    ) -> Result<Localiser, LocaliseError> {
        config.validate()?;
        let field = DistanceField::new(map, config.cell).ok_or(LocaliseError::EmptyMap)?;
        let mut l = Localiser {
            config,
            field: Arc::new(field),
            particles: Vec::new(),
            weights: Vec::new(),
            scratch: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(config.seed),
            pose: start,
            odometry: start,
            last: Estimate {
                pose: start,
                mean: start,
                covariance: Covariance::default(),
                source: PoseSource::Map,
                odometry: start,
                informed: false,
            },
            still: 0,
        };
        l.reset(start);
        Ok(l)
    }

    /// Start the cloud afresh round `pose` (the initial spread), keeping
    /// the odometry-only pose as it is.
    pub fn reset(&mut self, pose: Pose) {
        let n = self.config.particles;
        let (s, h) = (
            self.config.initial_spread,
            self.config.initial_heading_spread,
        );
        self.particles.clear();
        for _ in 0..n {
            let (gx, gy, gt) = (
                motion::gauss(&mut self.rng),
                motion::gauss(&mut self.rng),
                motion::gauss(&mut self.rng),
            );
            self.particles.push(Pose::new(
                pose.x + s * gx,
                pose.y + s * gy,
                wrap_angle(pose.theta + h * gt),
            ));
        }
        self.weights = vec![1.0 / n as f64; n];
        self.pose = Pose::new(pose.x, pose.y, wrap_angle(pose.theta));
        self.summarise(false);
    }

    /// The settings in use.
    pub fn config(&self) -> &LocaliseConfig {
        &self.config
    }

    /// The cloud (for figures and tests).
    pub fn particles(&self) -> &[Pose] {
        &self.particles
    }

    /// The distance field of the map.
    pub fn field(&self) -> &DistanceField {
        &self.field
    }

    /// The latest estimate.
    pub fn estimate(&self) -> Estimate {
        self.last
    }

    /// Move everything by one cycle's odometry, (ΔD, Δθ) as
    /// [`crate::odometry::Odometry::update`] returns them: the reported
    /// pose and the odometry-only pose exactly by eqs. I–III, each
    /// particle with its own noise. A cycle without motion moves nothing
    /// and adds no noise.
    pub fn predict(&mut self, dd: f64, dtheta: f64) {
        if dd == 0.0 && dtheta == 0.0 {
            self.still = self.still.saturating_add(1);
            return;
        }
        self.still = 0;
        self.pose = motion::arc(self.pose, dd, dtheta);
        self.odometry = motion::arc(self.odometry, dd, dtheta);
        let noise = self.config.motion;
        for p in &mut self.particles {
            *p = noise.sample(&mut self.rng, *p, dd, dtheta);
        }
        self.summarise(false);
    }

    /// Whether a robot standing still is due to weigh its readings again
    /// ([`LocaliseConfig::still_every`]).
    pub fn still_due(&self) -> bool {
        let every = self.config.still_every;
        every > 0 && self.still > 0 && self.still % every == 0
    }

    /// Weigh the cloud by one cycle's pod `readings` (pods as `mounts`),
    /// resample if it has collapsed, and move the reported pose along the
    /// axes the cloud pins down. Call after [`Localiser::predict`] in a
    /// cycle the robot moved (a standing robot hears the same thing again,
    /// which is no new evidence: [`Localiser::correct`] then changes
    /// nothing unless `moved`).
    pub fn correct(
        &mut self,
        mounts: &[PodMount],
        readings: &[PodReading],
        moved: bool,
    ) -> Estimate {
        if !moved || mounts.is_empty() {
            return self.last;
        }
        let model = self.config.sensor;
        let temper = self.config.temper;
        // What the map explains from where the robot believes it is.
        let usable: Vec<_> = mounts
            .iter()
            .zip(readings)
            .map(|(m, r)| model.usable(&model.expected(&self.field, self.pose, m), r))
            .collect();
        let mut logs: Vec<f64> = self
            .particles
            .iter()
            .map(|&p| temper * model.log_likelihood(&self.field, p, mounts, readings, &usable))
            .collect();
        let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        for l in &mut logs {
            *l = (*l - top).exp();
        }
        // How unequal this cycle's evidence is on its own.
        let (s, s2) = logs
            .iter()
            .fold((0.0, 0.0), |(a, b), &l| (a + l, b + l * l));
        let n = self.particles.len() as f64;
        let informed = s * s / (s2 * n) < 0.98;
        for (w, l) in self.weights.iter_mut().zip(&logs) {
            *w *= l;
        }
        let total: f64 = self.weights.iter().sum();
        if !(total.is_finite() && total > 0.0) {
            self.weights.fill(1.0 / n);
        } else {
            self.weights.iter_mut().for_each(|w| *w /= total);
        }
        let n_eff = 1.0 / self.weights.iter().map(|w| w * w).sum::<f64>();
        if n_eff < self.config.resample_below * n {
            self.resample();
        }
        self.summarise(informed);
        self.follow_cloud();
        self.last.pose = self.pose;
        self.last
    }

    /// Low-variance (systematic) resampling.
    fn resample(&mut self) {
        let n = self.particles.len();
        let step = 1.0 / n as f64;
        let mut u = self.rng.gen::<f64>() * step;
        let mut c = self.weights[0];
        let mut i = 0;
        self.scratch.clear();
        for _ in 0..n {
            while u > c && i + 1 < n {
                i += 1;
                c += self.weights[i];
            }
            self.scratch.push(self.particles[i]);
            u += step;
        }
        std::mem::swap(&mut self.particles, &mut self.scratch);
        self.weights.fill(step);
    }

    /// The cloud's mean and covariance into `self.last`.
    fn summarise(&mut self, informed: bool) {
        let (mut mx, mut my, mut ms, mut mc) = (0.0, 0.0, 0.0, 0.0);
        for (p, w) in self.particles.iter().zip(&self.weights) {
            mx += w * p.x;
            my += w * p.y;
            ms += w * p.theta.sin();
            mc += w * p.theta.cos();
        }
        let mt = ms.atan2(mc);
        let mut c = Covariance::default();
        for (p, w) in self.particles.iter().zip(&self.weights) {
            let (dx, dy, dt) = (p.x - mx, p.y - my, wrap_angle(p.theta - mt));
            c.xx += w * dx * dx;
            c.xy += w * dx * dy;
            c.yy += w * dy * dy;
            c.tt += w * dt * dt;
            c.xt += w * dx * dt;
            c.yt += w * dy * dt;
        }
        let mean = Pose::new(mx, my, mt);
        let (s1, s2, _) = c.ellipse();
        let limit = self.config.confident_spread;
        let heading_ok = c.tt.sqrt() < self.config.confident_heading;
        let source = match (s1 < limit, s2 < limit, heading_ok) {
            (true, true, true) => PoseSource::Map,
            (false, false, false) => PoseSource::Odometry,
            _ => PoseSource::Partial,
        };
        self.last = Estimate {
            pose: self.pose,
            mean,
            covariance: c,
            source,
            odometry: self.odometry,
            informed,
        };
    }

    /// Move the reported pose to the cloud's mean along the axes the cloud
    /// pins down (see the module docs).
    fn follow_cloud(&mut self) {
        let e = self.last;
        let (s1, s2, angle) = e.covariance.ellipse();
        let limit = self.config.confident_spread;
        let d = e.mean.position() - self.pose.position();
        let a1 = Vec2::from_angle(angle);
        let a2 = a1.perp();
        let mut p = self.pose.position();
        if s1 < limit {
            p += a1 * d.dot(a1);
        }
        if s2 < limit {
            p += a2 * d.dot(a2);
        }
        let theta = if e.covariance.tt.sqrt() < self.config.confident_heading {
            e.mean.theta
        } else {
            self.pose.theta
        };
        self.pose = Pose::new(p.x, p.y, theta);
    }
}

impl LocaliseConfig {
    /// Check every setting; the first out of range is the error.
    pub fn validate(&self) -> Result<(), LocaliseError> {
        check(self)
    }
}

fn check(c: &LocaliseConfig) -> Result<(), LocaliseError> {
    let bad = |name, value: f64, expected| {
        Err(LocaliseError::Setting {
            name,
            value,
            expected,
        })
    };
    if !(1..=100_000).contains(&c.particles) {
        return bad("particles", c.particles as f64, "1 … 100000");
    }
    let nonneg = |v: f64| v.is_finite() && v >= 0.0;
    let pos = |v: f64| v.is_finite() && v > 0.0;
    if !nonneg(c.initial_spread) || !nonneg(c.initial_heading_spread) {
        return bad("initial_spread", c.initial_spread, "≥ 0");
    }
    if !pos(c.cell) || c.cell > 0.5 {
        return bad("cell", c.cell, "in (0, 0.5] m");
    }
    if !(pos(c.temper) && c.temper <= 1.0) {
        return bad("temper", c.temper, "in (0, 1]");
    }
    if !(nonneg(c.resample_below) && c.resample_below <= 1.0) {
        return bad("resample_below", c.resample_below, "in [0, 1]");
    }
    if !pos(c.confident_spread) || !pos(c.confident_heading) {
        return bad("confident_spread", c.confident_spread, "> 0");
    }
    let s = &c.sensor;
    if !pos(s.sigma_counts) || !pos(s.short) || !pos(s.miss) || !pos(s.infrared_mismatch) {
        return bad("sensor", s.sigma_counts, "positive likelihoods and spread");
    }
    c.motion
        .check()
        .map_err(|(name, value)| LocaliseError::Setting {
            name,
            value,
            expected: "≥ 0",
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_geom::{Rect, Shape};

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    /// The Tag robot's pods: left and right at the front corners looking
    /// 30° out, front on the axis; 30° beams, 2 m range.
    fn pods() -> Vec<PodMount> {
        let m = |y: f64, d: f64| PodMount {
            x: 0.15,
            y,
            direction: d.to_radians(),
            beam_width: 30f64.to_radians(),
            max_range: 2.0,
        };
        vec![m(0.13, 30.0), m(0.0, 0.0), m(-0.13, -30.0)]
    }

    /// The readings a noise-free robot at `truth` gets on `map`: table 1's
    /// middle for the nearest echoing surface, the floor for none (the
    /// sensor model's own expectation, so the test checks the filter, not
    /// the model).
    fn readings(field: &DistanceField, truth: Pose) -> Vec<PodReading> {
        let m = SensorModel::default();
        pods()
            .iter()
            .map(|p| {
                let e = m.expected(field, truth, p);
                PodReading {
                    sonar: e.sonar.round() as u8,
                    infrared: e.infrared == Some(true),
                    tactile: false,
                }
            })
            .collect()
    }

    /// A room with a pillar and a box: corners and faces all round.
    fn room() -> KnownMap {
        let walls = Rect::new(v(0.0, 0.0), v(4.0, 3.0)).unwrap();
        let a = Shape::Rect(Rect::new(v(2.6, 0.0), v(4.0, 1.0)).unwrap());
        let b = Shape::Rect(Rect::new(v(0.0, 2.2), v(1.2, 3.0)).unwrap());
        KnownMap::new([&a, &b], Some(walls))
    }

    /// Drive a circle of radius 0.8 m round (2, 1.5) for `cycles` cycles,
    /// the robot's odometry starting `offset` off the truth; returns the
    /// matcher and the true pose at the end.
    fn drive(map: &KnownMap, offset: Pose, cycles: usize, seed: u64) -> (Localiser, Pose) {
        let config = LocaliseConfig {
            seed,
            initial_spread: 0.1,
            initial_heading_spread: 0.1,
            ..LocaliseConfig::default()
        };
        let mut truth = Pose::new(2.0, 0.7, 0.0);
        let believed = Pose::new(truth.x + offset.x, truth.y + offset.y, offset.theta);
        let mut loc = Localiser::new(map, believed, config).unwrap();
        let field = loc.field.clone();
        let (dd, dt) = (0.05, 0.05 / 0.8);
        for _ in 0..cycles {
            truth = motion::arc(truth, dd, dt);
            loc.predict(dd, dt);
            loc.correct(&pods(), &readings(&field, truth), true);
        }
        (loc, truth)
    }

    #[test]
    fn the_cloud_converges_on_a_known_map_from_a_small_initial_error() {
        let map = room();
        let offset = Pose::new(0.12, -0.1, 0.1);
        let (loc, truth) = drive(&map, offset, 160, 3);
        let e = loc.estimate();
        let err = e.pose.position().distance(truth.position());
        assert!(err < 0.06, "{err} m off: {e:?} vs {truth:?}");
        assert!(wrap_angle(e.pose.theta - truth.theta).abs() < 0.08);
        // The odometry alone keeps its starting error.
        assert!(e.odometry.position().distance(truth.position()) > 0.12);
        let (s1, _, _) = e.covariance.ellipse();
        assert!(s1 < 0.12, "{:?}", e.covariance);
    }

    #[test]
    fn in_an_open_field_it_stays_with_the_odometry_and_says_so() {
        // One far-off pillar: the pods never hear it.
        let far = Shape::Rect(Rect::new(v(50.0, 50.0), v(51.0, 51.0)).unwrap());
        let map = KnownMap::new([&far], None);
        let (loc, truth) = drive(&map, Pose::new(0.0, 0.0, 0.0), 300, 5);
        let e = loc.estimate();
        assert!(!e.informed);
        assert_eq!(e.source, PoseSource::Odometry, "{:?}", e.covariance);
        let (s1, s2, _) = e.covariance.ellipse();
        assert!(s2 > 0.12 && s1 > s2, "a large spread: {s1} {s2}");
        // The pose used is the dead reckoning, to the last bit of drift
        // the cloud had while it was still tight.
        assert!(e.pose.position().distance(e.odometry.position()) < 0.05);
        assert!(e.odometry.position().distance(truth.position()) < 1e-9);
    }

    #[test]
    fn a_kidnapped_robot_is_not_found_again() {
        // A known limit (docs/localisation.md): no random particles are
        // injected, so a robot far from where its cloud is stays lost.
        let map = room();
        // Turned 86° (a robot picked up and put down facing elsewhere):
        // lost for good.
        let (loc, truth) = drive(&map, Pose::new(0.0, 0.0, 1.5), 160, 3);
        let err = loc.estimate().pose.position().distance(truth.position());
        assert!(err > 0.5, "found again: {err} m");
        // Moved 0.5 m: the cloud's tail reaches the truth and it recovers.
        let (loc, truth) = drive(&map, Pose::new(0.5, 0.0, 0.0), 160, 3);
        let err = loc.estimate().pose.position().distance(truth.position());
        assert!(err < 0.05, "{err} m");
    }

    #[test]
    fn the_same_seed_gives_the_same_cloud_and_another_seed_another() {
        let map = room();
        let offset = Pose::new(0.05, 0.05, 0.05);
        let (a, _) = drive(&map, offset, 40, 11);
        let (b, _) = drive(&map, offset, 40, 11);
        let (c, _) = drive(&map, offset, 40, 12);
        assert_eq!(a.particles(), b.particles());
        assert_eq!(a.estimate(), b.estimate());
        assert_ne!(a.particles(), c.particles());
    }

    #[test]
    fn bad_settings_and_an_empty_map_are_refused() {
        let start = Pose::new(0.0, 0.0, 0.0);
        let err = Localiser::new(&KnownMap::default(), start, LocaliseConfig::default());
        assert_eq!(err.unwrap_err(), LocaliseError::EmptyMap);
        let bad = LocaliseConfig {
            particles: 0,
            ..LocaliseConfig::default()
        };
        let e = Localiser::new(&room(), start, bad).unwrap_err();
        assert!(e.to_string().contains("particles"), "{e}");
    }

    #[test]
    fn the_ellipse_has_the_covariances_axes() {
        let c = Covariance {
            xx: 0.04,
            yy: 0.01,
            ..Covariance::default()
        };
        let (a, b, t) = c.ellipse();
        assert!((a - 0.2).abs() < 1e-12 && (b - 0.1).abs() < 1e-12 && t.abs() < 1e-12);
        let c = Covariance {
            xx: 0.01,
            yy: 0.04,
            ..Covariance::default()
        };
        assert!((c.ellipse().2.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
