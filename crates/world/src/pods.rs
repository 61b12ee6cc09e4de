//! The Tag robot's defaults and sensor-pod layouts.
//!
//! The thesis gives the track separation (0.205 m), the top speed
//! (0.28 m/s), three pods (left, front, right; ch. 5 §2) and the sonar's
//! range (tuned to 2 m; table 1), but the figures with the robot's size and
//! the pods' angles are lost. Assumed here, and easy to override in a file:
//!
//! * footprint 0.30 m long × 0.26 m wide (tracks 0.205 m apart plus about
//!   5 cm of track), centred midway between the tracks — its enclosing
//!   radius, 0.198 m, matches the 0.2 m growth (`S_DIST`) of the thesis's
//!   planner code (appendix C);
//! * the front pod looks straight ahead, the left and right pods 45° to
//!   each side; each sits where a ray from the robot centre in its looking
//!   direction leaves the footprint;
//! * sonar beam 30° wide (a Polaroid-class transducer), range 2.0 m,
//!   infrared range 0.35 m (the thesis's infrared only covered the sonar's
//!   blind zone, ch. 5 §5).

use crate::model::SensorPod;
use fuzzynav_geom::{Polygon, Ray, RayCast, Rect, Vec2};

/// Tag robot: distance between the track centre lines, m (ch. 5 §2).
pub const TAG_TRACK_WIDTH: f64 = 0.205;
/// Tag robot: top speed, m/s (ch. 5 §2).
pub const TAG_MAX_SPEED: f64 = 0.28;
/// Tag robot footprint length (assumed), m.
pub const TAG_LENGTH: f64 = 0.30;
/// Tag robot footprint width (assumed), m.
pub const TAG_WIDTH: f64 = 0.26;
/// Sonar beam width (assumed), degrees.
pub const TAG_BEAM_WIDTH_DEG: f64 = 30.0;
/// Sonar range, m (thesis table 1: tuned to 2 m).
pub const TAG_SONAR_RANGE: f64 = 2.0;
/// Infrared range (assumed), m.
pub const TAG_INFRARED_RANGE: f64 = 0.35;
/// Direction of the Tag robot's side pods from the heading (assumed), degrees.
pub const TAG_SIDE_POD_ANGLE_DEG: f64 = 45.0;

/// The Tag robot's footprint (robot frame, centred).
pub fn tag_footprint() -> Polygon {
    let r = Rect::from_center_size(Vec2::ZERO, TAG_LENGTH, TAG_WIDTH).expect("positive size");
    Polygon::from_rect(&r).expect("a rectangle is a valid polygon")
}

/// Where a ray from the robot centre at `direction` leaves the footprint.
pub fn on_outline(footprint: &Polygon, direction: f64) -> Vec2 {
    footprint
        .cast_ray(&Ray::from_angle(Vec2::ZERO, direction), 1e6)
        .map_or(Vec2::ZERO, |h| h.point)
}

/// The Tag robot's three pods — left, front, right — on `footprint`.
pub fn tag_pods(footprint: &Polygon) -> Vec<SensorPod> {
    let side = TAG_SIDE_POD_ANGLE_DEG.to_radians();
    [("left", side), ("front", 0.0), ("right", -side)]
        .into_iter()
        .map(|(name, dir)| SensorPod {
            name: name.to_string(),
            position: on_outline(footprint, dir),
            direction: dir,
            beam_width: TAG_BEAM_WIDTH_DEG.to_radians(),
            range: TAG_SONAR_RANGE,
            infrared_range: TAG_INFRARED_RANGE,
        })
        .collect()
}

/// `n` pods evenly spaced round the footprint, the first looking ahead,
/// numbered counter-clockwise (`ring0` … `ring{n-1}`).
pub fn ring(
    footprint: &Polygon,
    n: usize,
    beam_width: Option<f64>,
    range: Option<f64>,
    infrared_range: Option<f64>,
) -> Vec<SensorPod> {
    (0..n)
        .map(|i| {
            let dir = fuzzynav_geom::normalize_angle(std::f64::consts::TAU * i as f64 / n as f64);
            SensorPod {
                name: format!("ring{i}"),
                position: on_outline(footprint, dir),
                direction: dir,
                beam_width: beam_width.unwrap_or(TAG_BEAM_WIDTH_DEG.to_radians()),
                range: range.unwrap_or(TAG_SONAR_RANGE),
                infrared_range: infrared_range.unwrap_or(TAG_INFRARED_RANGE),
            }
        })
        .collect()
}
