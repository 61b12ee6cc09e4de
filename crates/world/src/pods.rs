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
//! * the front pod looks straight ahead; the left and right pods sit on the
//!   front corners and look out along the footprint's diagonal, 40.9° to
//!   each side ([`tag_side_pod_angle`]); each pod sits where a ray from the
//!   robot centre in its looking direction leaves the footprint;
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
/// Direction of the Tag robot's side pods from the heading (assumed),
/// radians: along the footprint's diagonal, so each side pod sits on a
/// front corner, atan(0.13 / 0.15) = 40.9°.
///
/// Why the corners: with 30° beams the side cones then span 25°…56°,
/// leaving 10° between them and the front cone (45° left 15°, where small
/// boxes went unseen until the infrared felt them), while still looking past
/// the corners the robot turns about. A sweep of the angle over 30°…45° on
/// the campaign put 38°…41° best (docs/benchmarks/nav.md); 30° (cones
/// abutting the front one) was the worst, as nothing then looks sideways.
pub fn tag_side_pod_angle() -> f64 {
    (0.5 * TAG_WIDTH).atan2(0.5 * TAG_LENGTH)
}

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
    let side = tag_side_pod_angle();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_pods_sit_on_the_front_corners_looking_along_the_diagonal() {
        let pods = tag_pods(&tag_footprint());
        let names: Vec<&str> = pods.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["left", "front", "right"]);
        let (l, w) = (TAG_LENGTH / 2.0, TAG_WIDTH / 2.0);
        assert!(pods[0].position.distance(Vec2::new(l, w)) < 1e-9);
        assert!(pods[2].position.distance(Vec2::new(l, -w)) < 1e-9);
        assert!(pods[1].position.distance(Vec2::new(l, 0.0)) < 1e-9);
        assert!((pods[0].direction.to_degrees() - 40.914).abs() < 1e-3);
        assert_eq!(pods[2].direction, -pods[0].direction);
        // The side cones leave a gap of about 10° to the front cone.
        let gap = pods[0].direction - 0.5 * pods[0].beam_width - 0.5 * pods[1].beam_width;
        assert!((gap.to_degrees() - 10.9).abs() < 0.1);
    }
}
