//! Processing of the pilot's input parameters (thesis ch. 5 §4.3).
//!
//! The tracing rule base sees the path through two numbers: **D**, the
//! perpendicular distance of the robot centre from the current path
//! segment's line, in centimetres clipped to ±40, positive when the robot is
//! *left* of the path; and **A**, the robot's heading minus the segment's
//! direction, in degrees in (−180, 180], positive when the robot is rotated
//! *counter-clockwise* from the path. These are DESIGN.md's signs (the
//! thesis text's). Appendix C's `getangleA` computes A = path angle −
//! direction of motion in the PC screen's y-down frame, where angles grow
//! clockwise: flipped to our y-up frame that is heading − path, the same A
//! and the same sign. It differs in one thing: it takes the direction of
//! the last motion (from the previous position), which a robot turning on
//! the spot does not have; we take the estimated heading. Its
//! `LeftorRight_disD` likewise puts the right-hand point at
//! (−sin, +cos)·W/2, which is the right in a y-down frame: the same D.
//!
//! The thesis finds left/right by comparing the path distance of two
//! points half a robot width either side of the centre (Xl, Yl / Xr, Yr);
//! the sign of the cross product used here is the same test without the
//! detour.
//!
//! The avoidance and weight rule bases see the raw 8-bit sonar readings
//! (high = near) unconverted, as the thesis insists: **DF** (front),
//! **DL** (left), **DR** (right) and **DF2**, which is the *same front
//! reading* given to a second fuzzy variable with its own sets, used only
//! for the avoidance speed (appendix C passes the controller only the
//! front, left and right readings; appendix B draws DF2's sets apart).

use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_hal::{PodMount, PodReading};

use crate::odometry::wrap_angle;

/// D is clipped to this many centimetres either side (appendix C).
pub const D_CLIP_CM: f64 = 40.0;

/// The tracing inputs: where the robot is relative to the path segment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathInputs {
    /// Heading relative to the segment, degrees in (−180, 180]; + is CCW.
    pub a_deg: f64,
    /// Signed distance from the segment's line, cm, clipped to ±40;
    /// + is left of the path.
    pub d_cm: f64,
    /// The unclipped signed distance, metres (for logs and statistics).
    pub offset_m: f64,
}

/// Compute A and D for `pose` against the segment `from → to`.
///
/// A degenerate segment (`from == to`) has no direction; A is then taken
/// against the direction from the robot to the point, and D is zero.
pub fn path_inputs(pose: Pose, from: Vec2, to: Vec2) -> PathInputs {
    let (dx, dy) = (to.x - from.x, to.y - from.y);
    let len = dx.hypot(dy);
    if len == 0.0 {
        let bearing = (to.y - pose.y).atan2(to.x - pose.x);
        return PathInputs {
            a_deg: wrap_angle(pose.theta - bearing).to_degrees(),
            d_cm: 0.0,
            offset_m: 0.0,
        };
    }
    let ang = dy.atan2(dx);
    // Cross product of the segment direction with (robot − from): > 0 when
    // the robot is on the left of the directed segment.
    let offset = (dx * (pose.y - from.y) - dy * (pose.x - from.x)) / len;
    PathInputs {
        a_deg: wrap_angle(pose.theta - ang).to_degrees(),
        d_cm: (offset * 100.0).clamp(-D_CLIP_CM, D_CLIP_CM),
        offset_m: offset,
    }
}

/// The avoidance / weight inputs: raw sonar readings (0…255, high = near).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SonarInputs {
    /// Front reading.
    pub df: f64,
    /// Left reading.
    pub dl: f64,
    /// Right reading.
    pub dr: f64,
    /// The front reading again, for the avoidance speed rules.
    pub df2: f64,
}

/// Which side of the robot a pod looks to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Within ±25° of straight ahead.
    Front,
    /// Looking left (25°…150°).
    Left,
    /// Looking right (−150°…−25°).
    Right,
    /// Looking backwards: not used by the pilot.
    Rear,
}

/// Half-width of the sector a pod must look into to count as "front"
/// (less than 30° so that side pods at ±30° count as sides, more than
/// 22.5° so that a 16-pod ring has one front pod).
const FRONT_SECTOR_DEG: f64 = 25.0;
const SIDE_SECTOR_END_DEG: f64 = 150.0;

impl Side {
    /// The side a pod looking in `direction` (radians, CCW from forward)
    /// belongs to.
    pub fn of(direction: f64) -> Side {
        let d = wrap_angle(direction).to_degrees();
        if d.abs() < FRONT_SECTOR_DEG {
            Side::Front
        } else if (FRONT_SECTOR_DEG..=SIDE_SECTOR_END_DEG).contains(&d) {
            Side::Left
        } else if (-SIDE_SECTOR_END_DEG..=-FRONT_SECTOR_DEG).contains(&d) {
            Side::Right
        } else {
            Side::Rear
        }
    }
}

/// How the pods' readings map onto DF, DL and DR.
///
/// For the Tag robot (left, front, right pods) each variable is simply its
/// pod's reading. For a ring of sonars each variable is the *highest*
/// (nearest) reading of the pods in its sector, which keeps the rule bases'
/// meaning ("how close is the nearest thing ahead / to the left / right").
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SonarLayout {
    sides: Vec<Side>,
}

impl SonarLayout {
    /// Classify each mounted pod by the way it looks.
    pub fn new(mounts: &[PodMount]) -> SonarLayout {
        SonarLayout {
            sides: mounts.iter().map(|m| Side::of(m.direction)).collect(),
        }
    }

    /// Number of pods the layout expects.
    pub fn len(&self) -> usize {
        self.sides.len()
    }

    /// Whether there are no pods at all.
    pub fn is_empty(&self) -> bool {
        self.sides.is_empty()
    }

    /// Whether every sector the pilot needs has at least one pod.
    pub fn covers_front_left_right(&self) -> bool {
        [Side::Front, Side::Left, Side::Right]
            .iter()
            .all(|s| self.sides.contains(s))
    }

    /// Whether an infrared detector on the left / on the right sees
    /// something.
    pub fn infrared_sides(&self, readings: &[PodReading]) -> (bool, bool) {
        let (mut l, mut r) = (false, false);
        for (side, p) in self.sides.iter().zip(readings) {
            match side {
                Side::Left => l |= p.infrared,
                Side::Right => r |= p.infrared,
                _ => {}
            }
        }
        (l, r)
    }

    /// Turn one read of every pod (in mount order) into the pilot's inputs.
    /// A sector without a pod reads 0 (nothing seen).
    pub fn inputs(&self, readings: &[PodReading]) -> SonarInputs {
        let (mut df, mut dl, mut dr) = (0u8, 0u8, 0u8);
        for (side, r) in self.sides.iter().zip(readings) {
            let near = fused_reading(r);
            match side {
                Side::Front => df = df.max(near),
                Side::Left => dl = dl.max(near),
                Side::Right => dr = dr.max(near),
                Side::Rear => {}
            }
        }
        SonarInputs {
            df: f64::from(df),
            dl: f64::from(dl),
            dr: f64::from(dr),
            df2: f64::from(df),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn left_of_path_is_positive_d() {
        let p = path_inputs(Pose::new(1.0, 0.1, 0.0), v(0.0, 0.0), v(2.0, 0.0));
        assert!((p.d_cm - 10.0).abs() < 1e-9);
        assert!(p.a_deg.abs() < 1e-12);
        let p = path_inputs(Pose::new(1.0, -0.1, 0.0), v(0.0, 0.0), v(2.0, 0.0));
        assert!((p.d_cm + 10.0).abs() < 1e-9);
    }

    #[test]
    fn d_is_clipped_to_40_cm_but_offset_is_not() {
        let p = path_inputs(Pose::new(1.0, 2.0, 0.0), v(0.0, 0.0), v(2.0, 0.0));
        assert_eq!(p.d_cm, 40.0);
        assert!((p.offset_m - 2.0).abs() < 1e-12);
    }

    #[test]
    fn sides_follow_the_segment_direction() {
        // Path going north: a robot east of it (x > 0) is on its right.
        let p = path_inputs(Pose::new(0.2, 1.0, FRAC_PI_2), v(0.0, 0.0), v(0.0, 3.0));
        assert!((p.d_cm + 20.0).abs() < 1e-9);
        assert!(p.a_deg.abs() < 1e-9);
    }

    #[test]
    fn counter_clockwise_rotation_is_positive_a() {
        let p = path_inputs(Pose::new(0.0, 0.0, 0.5), v(0.0, 0.0), v(1.0, 0.0));
        assert!((p.a_deg - 0.5f64.to_degrees()).abs() < 1e-9);
        // Path heading ~179°, robot heading ~−179°: only 2° apart, CCW.
        let p = path_inputs(
            Pose::new(0.0, 0.0, (-179f64).to_radians()),
            v(0.0, 0.0),
            v(-1.0, 1f64.to_radians().tan()),
        );
        assert!((p.a_deg - 2.0).abs() < 1e-6, "{}", p.a_deg);
    }

    #[test]
    fn infrared_contact_reads_as_saturated_sonar() {
        let quiet = PodReading {
            sonar: 6,
            infrared: true,
            tactile: false,
        };
        assert_eq!(fused_reading(&quiet), 255);
        assert_eq!(
            fused_reading(&PodReading {
                infrared: false,
                ..quiet
            }),
            6
        );
    }

    #[test]
    fn echo_hold_bridges_a_lost_echo_and_takes_a_nearer_one_at_once() {
        let r = |s| PodReading {
            sonar: s,
            ..Default::default()
        };
        let mut hold = EchoHold::new(25.0);
        let mut read = [r(255)];
        hold.apply(&mut read);
        assert_eq!(read[0].sonar, 255);
        let mut read = [r(6)];
        hold.apply(&mut read);
        assert_eq!(read[0].sonar, 230);
        let mut read = [r(250)];
        hold.apply(&mut read);
        assert_eq!(read[0].sonar, 250);
        // Off: raw readings pass through.
        let mut raw = EchoHold::new(f64::INFINITY);
        let mut read = [r(255)];
        raw.apply(&mut read);
        let mut read = [r(6)];
        raw.apply(&mut read);
        assert_eq!(read[0].sonar, 6);
    }

    #[test]
    fn an_infrared_contact_is_held_like_an_echo() {
        // Read raw, a lost infrared contact dropped the reading from 255 to
        // the far floor in one cycle and handed the robot back to the path
        // follower while it was pivoting next to the obstacle.
        let mut hold = EchoHold::new(25.0);
        let mut read = [PodReading {
            sonar: 6,
            infrared: true,
            tactile: false,
        }];
        hold.apply(&mut read);
        assert_eq!(fused_reading(&read[0]), 255);
        let mut read = [PodReading {
            sonar: 6,
            ..Default::default()
        }];
        hold.apply(&mut read);
        assert_eq!(fused_reading(&read[0]), 230);
    }

    #[test]
    fn tag_pods_map_to_df_dl_dr_and_df2_is_the_front_reading() {
        let mount = |dir: f64| PodMount {
            x: 0.1,
            y: 0.0,
            direction: dir,
            beam_width: 0.5,
            max_range: 2.0,
        };
        let layout = SonarLayout::new(&[mount(FRAC_PI_2), mount(0.0), mount(-FRAC_PI_2)]);
        assert!(layout.covers_front_left_right());
        let r = |s| PodReading {
            sonar: s,
            ..Default::default()
        };
        let inputs = layout.inputs(&[r(10), r(200), r(90)]);
        assert_eq!(
            inputs,
            SonarInputs {
                df: 200.0,
                dl: 10.0,
                dr: 90.0,
                df2: 200.0
            }
        );
    }
}

/// A pod's reading for the pilot: the sonar's, or 255 ("within 0.62 m")
/// when the pod's infrared detector sees something.
///
/// The thesis's pilot uses the sonars only; its conclusions recommend
/// fusing sonar with infrared. The infrared detector has a short range
/// (about 0.35 m) but no specular blind spot: a box turned 45° to the beam
/// can return no sonar echo at all, while the infrared still sees it.
pub fn fused_reading(r: &PodReading) -> u8 {
    if r.infrared {
        u8::MAX
    } else {
        r.sonar
    }
}

/// Default fall of a held sonar reading per control cycle, raw counts.
///
/// 25 counts per 200 ms: a saturated reading (255) falls below the side
/// sets' "Near" (120) in about a second.
pub const DEFAULT_ECHO_HOLD_FALL: f64 = 25.0;

/// Echo hold: each pod's reading (sonar fused with infrared, see
/// [`fused_reading`]) is the larger of what it hears now and what it held
/// last cycle less a fixed fall.
///
/// Not in the thesis, which feeds the raw readings straight in. In
/// simulation (and on any real sonar) an obstacle does not vanish when one
/// echo is lost: a face struck obliquely reflects the ping away
/// (specular reflection, thesis ch. 4 §3.1.2), and an obstacle leaving the
/// front beam is unseen for a moment before a side beam picks it up. Read
/// raw, each such gap drops K and hands the robot back to the path
/// follower, which turns it into the obstacle it was going round. Holding
/// the reading for about a second bridges those gaps; a new, nearer echo is
/// taken at once.
#[derive(Debug, Clone, PartialEq)]
pub struct EchoHold {
    fall: f64,
    held: Vec<f64>,
}

impl EchoHold {
    /// A hold whose readings fall by `fall` counts per cycle (0 holds
    /// forever; `f64::INFINITY` turns the hold off).
    pub fn new(fall: f64) -> EchoHold {
        EchoHold {
            fall: if fall.is_nan() {
                DEFAULT_ECHO_HOLD_FALL
            } else {
                fall.max(0.0)
            },
            held: Vec::new(),
        }
    }

    /// Fold in one read of every pod (in mount order), in place.
    pub fn apply(&mut self, readings: &mut [PodReading]) {
        if self.held.len() != readings.len() {
            self.held = vec![0.0; readings.len()];
        }
        for (h, r) in self.held.iter_mut().zip(readings.iter_mut()) {
            // The fused reading is held, so an infrared contact (255) fades
            // like a sonar echo instead of vanishing the cycle it is lost.
            let now = f64::from(fused_reading(r));
            *h = now.max(*h - self.fall);
            r.sonar = h.round().clamp(0.0, 255.0) as u8;
        }
    }

    /// Forget what was held.
    pub fn reset(&mut self) {
        self.held.clear();
    }
}

impl Default for EchoHold {
    fn default() -> Self {
        EchoHold::new(DEFAULT_ECHO_HOLD_FALL)
    }
}
