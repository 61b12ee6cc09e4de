//! Position estimation: dead reckoning from the track encoders (thesis
//! ch. 5 §4.2, equations I–III).
//!
//! Each control cycle the robot reads how many pulses each track's encoder
//! wheel produced and clears the counters. The counters cannot tell forward
//! from backward, so the direction of each track is taken from the motor
//! command that was driving it, as the thesis robot does. The pose then
//! moves along the arc those two track distances describe:
//!
//! ```text
//!   ΔDr = sr · Rpulses · 2π·r / NUMSEG      ΔDl = sl · Lpulses · 2π·r / NUMSEG
//!   ΔD  = (ΔDr + ΔDl) / 2                   Δθ  = (ΔDr − ΔDl) / W      (eq. 1)
//!   I.   X += (sin(Δθ/2) / (Δθ/2)) · ΔD · cos(θ + Δθ/2)
//!   II.  Y += (sin(Δθ/2) / (Δθ/2)) · ΔD · sin(θ + Δθ/2)
//!   III. θ += Δθ
//! ```
//!
//! With Δθ = 0 the factor is taken as its limit 1 (straight motion), as the
//! robot code's `else` branch does. The heading is kept in (−π, π].
//!
//! The appendix C `updateposn` computes Δθ = (ΔDl − ΔDr)/W (eq. 2's sign)
//! and adds Δθ/2 to the heading (eq. 1's form). That is not a mix-up: the
//! C works in the PC screen's y-down frame, where a clockwise turn on the
//! floor (left track faster) is a *positive* angle, so eq. 2's Δθ is the
//! counter-clockwise-positive Δθ of eq. 1 written in that frame, and the
//! listing is consistent. Flipped to DESIGN.md's y-up frame (y → −y,
//! angles negated) it is exactly the update below: eq. 1, Δθ > 0 a
//! counter-clockwise turn.

use fuzzynav_geom::Pose;
use fuzzynav_hal::{constants, EncoderCounts, MotorCommand};

/// Which way a track is being driven, from the DAC channels that drive it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackDirection {
    /// The forward channel is the stronger one.
    Forward,
    /// The reverse channel is the stronger one.
    Reverse,
}

impl TrackDirection {
    /// The direction a pair of channels commands, or `None` when both are
    /// equal (no drive: the previous direction still holds while the track
    /// coasts to a stop).
    pub fn from_channels(forward: u8, reverse: u8) -> Option<TrackDirection> {
        match forward.cmp(&reverse) {
            std::cmp::Ordering::Greater => Some(TrackDirection::Forward),
            std::cmp::Ordering::Less => Some(TrackDirection::Reverse),
            std::cmp::Ordering::Equal => None,
        }
    }

    fn sign(self) -> f64 {
        match self {
            TrackDirection::Forward => 1.0,
            TrackDirection::Reverse => -1.0,
        }
    }
}

/// Robot geometry the dead reckoning needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdometryConfig {
    /// Distance between the track centre lines, metres (W).
    pub track_separation: f64,
    /// Track travel per encoder pulse, metres (2π·WheelRadius / NUMSEG).
    pub metres_per_pulse: f64,
}

impl Default for OdometryConfig {
    /// The Tag robot: W = 0.205 m, 0.015 m wheel, 3 pulses per revolution.
    fn default() -> Self {
        OdometryConfig {
            track_separation: constants::TRACK_SEPARATION,
            metres_per_pulse: constants::METRES_PER_PULSE,
        }
    }
}

/// The dead-reckoning pose estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Odometry {
    config: OdometryConfig,
    pose: Pose,
    left: TrackDirection,
    right: TrackDirection,
    travelled: f64,
}

impl Odometry {
    /// Start the estimate at `pose` (the start pose the planner was given).
    pub fn new(pose: Pose, config: OdometryConfig) -> Odometry {
        Odometry {
            config,
            pose: Pose::new(pose.x, pose.y, wrap_angle(pose.theta)),
            left: TrackDirection::Forward,
            right: TrackDirection::Forward,
            travelled: 0.0,
        }
    }

    /// The current estimate (x, y in metres, θ in radians, CCW from +x).
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Total distance the robot centre has moved, by the encoders (metres).
    pub fn travelled(&self) -> f64 {
        self.travelled
    }

    /// Reset the estimate to a known pose (e.g. after a new path download).
    pub fn reset(&mut self, pose: Pose) {
        self.pose = Pose::new(pose.x, pose.y, wrap_angle(pose.theta));
    }

    /// Fold in one cycle's pulse counts, taken while `command` drove the
    /// motors, and return the (ΔD, Δθ) the counts gave.
    pub fn update(&mut self, counts: EncoderCounts, command: &MotorCommand) -> (f64, f64) {
        if let Some(d) = TrackDirection::from_channels(command.left_forward, command.left_reverse) {
            self.left = d;
        }
        if let Some(d) = TrackDirection::from_channels(command.right_forward, command.right_reverse)
        {
            self.right = d;
        }
        let dl = self.left.sign() * f64::from(counts.left) * self.config.metres_per_pulse;
        let dr = self.right.sign() * f64::from(counts.right) * self.config.metres_per_pulse;
        self.advance(dl, dr)
    }

    /// Move the estimate by signed track distances `dl`, `dr` (metres):
    /// equations I–III. Returns (ΔD, Δθ).
    pub fn advance(&mut self, dl: f64, dr: f64) -> (f64, f64) {
        let dd = (dr + dl) / 2.0;
        let dtheta = (dr - dl) / self.config.track_separation;
        let Pose { x, y, theta } = self.pose;
        let (x, y) = if dtheta != 0.0 {
            let half = dtheta / 2.0;
            let chord = half.sin() / half * dd;
            (
                x + chord * (theta + half).cos(),
                y + chord * (theta + half).sin(),
            )
        } else {
            (x + dd * theta.cos(), y + dd * theta.sin())
        };
        self.pose = Pose::new(x, y, wrap_angle(theta + dtheta));
        self.travelled += dd.abs();
        (dd, dtheta)
    }
}

/// Wrap an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut w = a.rem_euclid(TAU);
    if w > PI {
        w -= TAU;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn odo() -> Odometry {
        Odometry::new(Pose::new(0.0, 0.0, 0.0), OdometryConfig::default())
    }

    #[test]
    fn equal_pulses_drive_straight_along_the_heading() {
        let mut o = Odometry::new(Pose::new(1.0, 2.0, PI / 2.0), OdometryConfig::default());
        let (dd, dth) = o.update(
            EncoderCounts {
                left: 10,
                right: 10,
            },
            &MotorCommand::forward(0x40, 0x40),
        );
        assert_eq!(dth, 0.0);
        assert!((dd - 10.0 * constants::METRES_PER_PULSE).abs() < 1e-15);
        let p = o.pose();
        assert!((p.x - 1.0).abs() < 1e-12);
        assert!((p.y - 2.0 - dd).abs() < 1e-12);
    }

    #[test]
    fn reverse_command_moves_backwards() {
        let mut o = odo();
        let back = MotorCommand {
            left_reverse: 0x40,
            right_reverse: 0x40,
            ..MotorCommand::STOP
        };
        o.update(EncoderCounts { left: 5, right: 5 }, &back);
        assert!(o.pose().x < 0.0);
        // Coasting with both channels idle keeps the last direction.
        o.update(EncoderCounts { left: 5, right: 5 }, &MotorCommand::STOP);
        assert!((o.pose().x + 10.0 * constants::METRES_PER_PULSE).abs() < 1e-12);
    }

    #[test]
    fn arc_lands_on_the_circle_the_tracks_describe() {
        // Right track faster: a CCW arc. The exact end point of an arc of
        // radius R through angle Δθ from the origin heading +x is
        // (R sin Δθ, R (1 − cos Δθ)).
        let mut o = odo();
        let w = constants::TRACK_SEPARATION;
        let (dl, dr) = (0.3, 0.5);
        o.advance(dl, dr);
        let dth = (dr - dl) / w;
        let r = (dr + dl) / 2.0 / dth;
        let p = o.pose();
        assert!((p.x - r * dth.sin()).abs() < 1e-12);
        assert!((p.y - r * (1.0 - dth.cos())).abs() < 1e-12);
        assert!((p.theta - wrap_angle(dth)).abs() < 1e-12);
    }

    #[test]
    fn left_faster_turns_clockwise() {
        let mut o = odo();
        o.update(
            EncoderCounts { left: 6, right: 3 },
            &MotorCommand::forward(0x50, 0x30),
        );
        assert!(o.pose().theta < 0.0);
        assert!(o.pose().y < 0.0);
    }

    #[test]
    fn spin_in_place_keeps_position() {
        let mut o = odo();
        o.advance(-0.1, 0.1);
        let p = o.pose();
        assert!(p.x.abs() < 1e-15 && p.y.abs() < 1e-15);
        assert!((p.theta - 0.2 / constants::TRACK_SEPARATION).abs() < 1e-12);
    }

    #[test]
    fn many_small_steps_agree_with_one_big_arc() {
        // The arc equations are exact, so splitting an arc changes nothing.
        let mut one = odo();
        one.advance(0.8, 1.2);
        let mut many = odo();
        for _ in 0..100 {
            many.advance(0.008, 0.012);
        }
        let (a, b) = (one.pose(), many.pose());
        assert!((a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9);
        assert!((a.theta - b.theta).abs() < 1e-9);
    }

    #[test]
    fn heading_wraps() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
    }
}
