//! The pods' sensor model: how likely one cycle's readings are from a
//! supposed pose, given the downloaded map.
//!
//! **Sonar.** Rays are cast across the pod's cone (as the simulator and
//! the real transducer spread their energy) through the map's distance
//! field; a ray that meets a known surface within the specular angle of
//! its normal would return an echo there, one that meets it at a
//! glancing angle would not (thesis ch. 4 §3: the echo is reflected away).
//! The nearest such echo, through table 1, is the reading expected
//! ([`fuzzynav_hal::sonar::TABLE_1`]'s middle; the floor when nothing
//! would echo). The reading heard is compared with it in counts: a
//! Gaussian of [`SensorModel::sigma_counts`] for the echo the map
//! explains, plus a floor for a *nearer* echo (an obstacle the map does
//! not hold — the campaign's unmapped boxes) and one for a *farther* echo
//! (lost to a specular surface or bent by multi-path).
//!
//! **Infrared.** One ray along the pod's axis: a known surface within the
//! detector's range should light it, none should leave it dark; a reading
//! against that expectation is [`SensorModel::infrared_mismatch`] times
//! as likely (near the range's end both are taken as likely).
//!
//! **The body.** A pose whose centre lies inside a known obstacle (or
//! within a few centimetres of one) is where the robot cannot be.

use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_hal::{PodMount, PodReading};

use super::field::DistanceField;
use crate::local_map::reading_band;

/// The reading a pod gives when no echo returns (thesis table 1's floor).
const FLOOR: f64 = 6.0;
/// Width of the infrared range's edge, metres, inside which a surface may
/// or may not light the detector.
const INFRARED_EDGE: f64 = 0.03;

/// Parameters of the sensor model (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorModel {
    /// Rays across each sonar cone (at least 2: its edges).
    pub rays: usize,
    /// Incidence from a surface's normal beyond which its echo is lost,
    /// radians (the simulator's and ch. 4's 30°).
    pub specular_angle: f64,
    /// Spread of a reading about the one expected, counts: table 1's
    /// ±10-count band, plus the range error of a 3 cm grid (≈ 10 counts
    /// on the linear part).
    pub sigma_counts: f64,
    /// Likelihood floor of a reading nearer than expected (relative to a
    /// perfect match, 1).
    pub short: f64,
    /// Likelihood floor of a reading farther than expected.
    pub miss: f64,
    /// Range of the pods' infrared detectors, metres.
    pub infrared_range: f64,
    /// Likelihood of an infrared reading against the map's expectation.
    pub infrared_mismatch: f64,
    /// A centre nearer a known surface than this, metres, is inside it.
    pub body_clearance: f64,
    /// A sonar reading this many counts above (nearer than) the one the
    /// map gives at the current estimate is an obstacle the map does not
    /// hold, and is left out of the cycle's weighing
    /// ([`SensorModel::usable`]); `None` weighs every reading. Off by
    /// default: on the blocked corridor (seeds 1–10) it kept 5 of 10 from
    /// the goal, against 0 without it — once the estimate has drifted,
    /// the readings that would correct it are the ones it leaves out.
    pub unmapped_counts: Option<f64>,
}

impl Default for SensorModel {
    fn default() -> Self {
        SensorModel {
            rays: 5,
            specular_angle: 30f64.to_radians(),
            sigma_counts: 18.0,
            short: 0.15,
            miss: 0.15,
            infrared_range: 0.35,
            infrared_mismatch: 0.2,
            body_clearance: 0.05,
            unmapped_counts: None,
        }
    }
}

/// Which of one pod's readings a cycle's weighing uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Usable {
    /// The sonar reading.
    pub sonar: bool,
    /// The infrared detector.
    pub infrared: bool,
}

impl Usable {
    /// Both readings.
    pub const ALL: Usable = Usable {
        sonar: true,
        infrared: true,
    };
}

/// What the map says a pod should read from one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expected {
    /// The sonar reading expected (fractional counts; 6 for no echo).
    pub sonar: f64,
    /// Whether the map holds a surface the cone would hear at all.
    pub echo: bool,
    /// The infrared detector should see something (`None`: at the edge of
    /// its range, either way).
    pub infrared: Option<bool>,
}

impl SensorModel {
    /// What pod `mount` should read from `pose` on the map `field`.
    pub fn expected(&self, field: &DistanceField, pose: Pose, mount: &PodMount) -> Expected {
        let (s, c) = pose.theta.sin_cos();
        let origin = Vec2::new(
            pose.x + c * mount.x - s * mount.y,
            pose.y + s * mount.x + c * mount.y,
        );
        let heading = pose.theta + mount.direction;
        let n = self.rays.max(2);
        let cos_specular = self.specular_angle.cos();
        let mut nearest: Option<f64> = None;
        for k in 0..n {
            let a = heading - 0.5 * mount.beam_width + mount.beam_width * k as f64 / (n - 1) as f64;
            let dir = Vec2::from_angle(a);
            let limit = nearest.unwrap_or(mount.max_range);
            if let Some((r, normal)) = field.march(origin, dir, limit) {
                if -dir.dot(normal) >= cos_specular && nearest.is_none_or(|n| r < n) {
                    nearest = Some(r);
                }
            }
        }
        let sonar = nearest.map_or(FLOOR, |r| {
            let (lo, hi) = reading_band(r);
            0.5 * (lo + hi)
        });
        let axis = Vec2::from_angle(heading);
        let infrared = match field.march(origin, axis, self.infrared_range + INFRARED_EDGE) {
            Some((r, _)) if r < self.infrared_range - INFRARED_EDGE => Some(true),
            Some(_) => None,
            None => Some(false),
        };
        Expected {
            sonar,
            echo: nearest.is_some(),
            infrared,
        }
    }

    /// Which of a pod's readings the weighing may use, given what the map
    /// gives at the current estimate (`at_estimate`): the sonar unless it
    /// hears something [`SensorModel::unmapped_counts`] nearer than the
    /// map, the infrared unless it sees something where the map has
    /// nothing. Without this, an unmapped obstacle in front of the robot
    /// — which the pilot is then avoiding — is "explained" by the
    /// hypotheses that turn a known wall towards the pods, and the cloud
    /// walks off with them.
    pub fn usable(&self, at_estimate: &Expected, reading: &PodReading) -> Usable {
        Usable {
            sonar: self
                .unmapped_counts
                .is_none_or(|c| f64::from(reading.sonar) - at_estimate.sonar <= c),
            infrared: self.unmapped_counts.is_none()
                || !(reading.infrared && at_estimate.infrared == Some(false)),
        }
    }

    /// Log-likelihood of `reading` where `expected` was expected, of the
    /// readings `usable`.
    pub fn log_likelihood_of(
        &self,
        expected: &Expected,
        reading: &PodReading,
        usable: Usable,
    ) -> f64 {
        let mut l = 0.0;
        if usable.sonar {
            let e = f64::from(reading.sonar) - expected.sonar;
            let hit = (-0.5 * (e / self.sigma_counts).powi(2)).exp();
            let floor = if e > 0.0 { self.short } else { self.miss };
            l += (hit + floor).ln();
        }
        if let (Some(lit), true) = (expected.infrared, usable.infrared) {
            if lit != reading.infrared {
                l += self.infrared_mismatch.ln();
            }
        }
        l
    }

    /// Log-likelihood of one cycle's `readings` (pods as `mounts`) from
    /// `pose`.
    pub fn log_likelihood(
        &self,
        field: &DistanceField,
        pose: Pose,
        mounts: &[PodMount],
        readings: &[PodReading],
        usable: &[Usable],
    ) -> f64 {
        let mut l = 0.0;
        if field.distance(pose.position()) < self.body_clearance {
            l += (0.02f64).ln();
        }
        for ((m, r), u) in mounts.iter().zip(readings).zip(usable) {
            if u.sonar || u.infrared {
                l += self.log_likelihood_of(&self.expected(field, pose, m), r, *u);
            }
        }
        l
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guard::KnownMap;
    use fuzzynav_geom::Rect;

    fn front() -> PodMount {
        PodMount {
            x: 0.15,
            y: 0.0,
            direction: 0.0,
            beam_width: 30f64.to_radians(),
            max_range: 2.0,
        }
    }

    fn corridor() -> DistanceField {
        let walls = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(8.0, 3.0)).unwrap();
        DistanceField::new(&KnownMap::new([], Some(walls)), 0.03).unwrap()
    }

    #[test]
    fn a_wall_ahead_is_expected_at_its_table_1_reading_and_a_glancing_one_not_at_all() {
        let f = corridor();
        let m = SensorModel::default();
        // Facing the end wall, pod 1.0 m from it: table 1 gives ≈ 160.
        let e = m.expected(&f, Pose::new(6.85, 1.5, 0.0), &front());
        let (lo, hi) = reading_band(1.0);
        assert!(e.echo && (e.sonar - 0.5 * (lo + hi)).abs() < 12.0, "{e:?}");
        assert_eq!(e.infrared, Some(false));
        // 0.2 m from it: saturated, and the infrared detector lit.
        let e = m.expected(&f, Pose::new(7.65, 1.5, 0.0), &front());
        assert_eq!(e.sonar, 255.0);
        assert_eq!(e.infrared, Some(true));
        // Along the corridor, 0.4 m from the side wall: the cone meets it
        // at 75° or more from its normal, and hears nothing.
        let e = m.expected(&f, Pose::new(2.0, 0.4, 0.0), &front());
        assert!(!e.echo && e.sonar == FLOOR, "{e:?}");
    }

    #[test]
    fn the_reading_expected_is_the_likeliest_and_a_nearer_one_beats_a_far_miss_by_little() {
        let m = SensorModel {
            unmapped_counts: Some(50.0),
            ..SensorModel::default()
        };
        let e = Expected {
            sonar: 160.0,
            echo: true,
            infrared: Some(false),
        };
        let at = |sonar: u8, infrared: bool| {
            m.log_likelihood_of(
                &e,
                &PodReading {
                    sonar,
                    infrared,
                    tactile: false,
                },
                Usable::ALL,
            )
        };
        assert!(at(160, false) > at(180, false));
        assert!(at(180, false) > at(230, false));
        // Far off in either direction only the floors remain.
        assert!((at(255, false) - m.short.ln()).abs() < 0.01);
        assert!((at(6, false) - m.miss.ln()).abs() < 0.01);
        assert!(at(160, true) < at(160, false) - 1.0);
        // Seen from the estimate, a reading far above the map's is an
        // unmapped obstacle, and an infrared contact where the map has
        // nothing too: neither is weighed.
        let r = |sonar: u8, infrared: bool| PodReading {
            sonar,
            infrared,
            tactile: false,
        };
        assert_eq!(m.usable(&e, &r(170, false)), Usable::ALL);
        assert!(m.usable(&e, &r(6, false)).sonar, "a lost echo counts");
        let u = m.usable(&e, &r(255, true));
        assert!(!u.sonar && !u.infrared);
    }
}
