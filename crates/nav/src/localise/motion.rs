//! The motion model of the map matcher: a cycle's odometry (ΔD, Δθ of
//! eqs. I–III) with noise drawn per particle.
//!
//! What the noise stands for (thesis ch. 3 §2: dead reckoning "is prone
//! to" wheel slippage and "the finite resolution inherent in" the
//! encoders): the Tag robot's encoders give 3 pulses a revolution, so a
//! track's travel is known to ±1.6 cm per cycle and the heading in steps
//! of 8.8° (the remainder carries over, so this error does not grow);
//! tracks slip on the floor, most when turning (a skid-steered vehicle
//! turns *by* slipping), and that error does grow. Each cycle a particle
//! moves by ΔD and Δθ plus zero-mean Gaussian draws whose spread grows
//! with the distance and the turn.

use fuzzynav_geom::Pose;
use rand::Rng;

use crate::odometry::wrap_angle;

/// Spread of the odometry's error per cycle (standard deviations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionNoise {
    /// Of ΔD, as a fraction of |ΔD|.
    pub distance_fraction: f64,
    /// Of ΔD, metres, in any cycle that moved.
    pub distance_floor: f64,
    /// Of Δθ, as a fraction of |Δθ|.
    pub turn_fraction: f64,
    /// Of Δθ, radians per metre of |ΔD|.
    pub turn_per_metre: f64,
    /// Of Δθ, radians, in any cycle that moved.
    pub turn_floor: f64,
}

impl Default for MotionNoise {
    fn default() -> Self {
        MotionNoise {
            distance_fraction: 0.08,
            distance_floor: 0.004,
            turn_fraction: 0.1,
            turn_per_metre: 0.2,
            turn_floor: 0.006,
        }
    }
}

impl MotionNoise {
    /// `pose` moved by (ΔD, Δθ) with this noise drawn from `rng`.
    pub fn sample(&self, rng: &mut impl Rng, pose: Pose, dd: f64, dtheta: f64) -> Pose {
        let sd = self.distance_fraction * dd.abs() + self.distance_floor;
        let st =
            self.turn_fraction * dtheta.abs() + self.turn_per_metre * dd.abs() + self.turn_floor;
        let d = dd + sd * gauss(rng);
        let t = dtheta + st * gauss(rng);
        arc(pose, d, t)
    }

    /// The name and value of the first negative or non-finite spread.
    pub fn check(&self) -> Result<(), (&'static str, f64)> {
        for (name, v) in [
            ("motion.distance_fraction", self.distance_fraction),
            ("motion.distance_floor", self.distance_floor),
            ("motion.turn_fraction", self.turn_fraction),
            ("motion.turn_per_metre", self.turn_per_metre),
            ("motion.turn_floor", self.turn_floor),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err((name, v));
            }
        }
        Ok(())
    }
}

/// `pose` moved along the arc of length `dd` turning by `dtheta`
/// (eqs. I–III).
pub fn arc(pose: Pose, dd: f64, dtheta: f64) -> Pose {
    let half = 0.5 * dtheta;
    let chord = if half != 0.0 {
        half.sin() / half * dd
    } else {
        dd
    };
    let (s, c) = (pose.theta + half).sin_cos();
    Pose::new(
        pose.x + chord * c,
        pose.y + chord * s,
        wrap_angle(pose.theta + dtheta),
    )
}

/// A standard normal draw (Box–Muller).
pub fn gauss(rng: &mut impl Rng) -> f64 {
    let u1: f64 = rng.gen::<f64>().max(1e-300);
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::odometry::{Odometry, OdometryConfig};
    use rand::SeedableRng;

    #[test]
    fn the_arc_is_the_odometrys() {
        let start = Pose::new(1.0, 2.0, 0.3);
        let mut o = Odometry::new(start, OdometryConfig::default());
        let (dd, dt) = o.advance(0.05, 0.09);
        let p = arc(start, dd, dt);
        let q = o.pose();
        assert!((p.x - q.x).abs() < 1e-12 && (p.y - q.y).abs() < 1e-12);
        assert!((p.theta - q.theta).abs() < 1e-12);
    }

    #[test]
    fn the_noise_is_centred_and_grows_with_the_distance() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let m = MotionNoise::default();
        let n = 4000;
        let ends: Vec<Pose> = (0..n)
            .map(|_| m.sample(&mut rng, Pose::new(0.0, 0.0, 0.0), 0.05, 0.0))
            .collect();
        let mean = ends.iter().map(|p| p.x).sum::<f64>() / n as f64;
        assert!((mean - 0.05).abs() < 1e-3, "{mean}");
        let sd = (ends.iter().map(|p| (p.x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        let want = m.distance_fraction * 0.05 + m.distance_floor;
        assert!((sd - want).abs() < 0.1 * want, "{sd} vs {want}");
        let bad = MotionNoise {
            turn_floor: -1.0,
            ..m
        };
        assert_eq!(bad.check(), Err(("motion.turn_floor", -1.0)));
    }
}
