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
//! * the front pod sits mid-front and looks straight ahead; the left and
//!   right pods sit on the front corners and look 30° to each side, one
//!   beam width, so the three cones cover the 90° ahead without a gap
//!   (front ±15°, sides 15°…45°) and the lanes straight ahead of the
//!   corners are seen from close by ([`TAG_SIDE_POD_ANGLE_DEG`]);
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
/// degrees: one beam width, so the side cones abut the front one.
///
/// Why (the thesis's figures with the pods are lost): the campaign's
/// collisions were the front corners meeting obstacles no beam covered.
/// With the side pods on the outline at 45° (the first guess) the cones
/// left 15° gaps beside the front cone and nothing looked along the lanes
/// straight ahead of the corners; on the corners looking 41° out (along
/// the diagonal) the gaps were 11°; on the corners looking 30° out there
/// are none. Campaign (docs/benchmarks/nav.md): 94–96 %, 95–97 % and
/// 98–99 % of scenes reached.
pub const TAG_SIDE_POD_ANGLE_DEG: f64 = TAG_BEAM_WIDTH_DEG;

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

/// The Tag robot's three pods — left, front, right — on `footprint`: the
/// front one where the heading leaves it, the side ones on its front
/// corners (where the diagonal of its bounding box leaves it), looking
/// [`TAG_SIDE_POD_ANGLE_DEG`] to each side.
pub fn tag_pods(footprint: &Polygon) -> Vec<SensorPod> {
    let side = TAG_SIDE_POD_ANGLE_DEG.to_radians();
    let bb = footprint.bounding_box();
    let corner = bb.max.y.atan2(bb.max.x);
    [
        ("left", corner, side),
        ("front", 0.0, 0.0),
        ("right", -corner, -side),
    ]
    .into_iter()
    .map(|(name, at, dir)| SensorPod {
        name: name.to_string(),
        position: on_outline(footprint, at),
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
    fn side_pods_sit_on_the_front_corners_and_their_cones_abut_the_front_one() {
        let pods = tag_pods(&tag_footprint());
        let names: Vec<&str> = pods.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["left", "front", "right"]);
        let (l, w) = (TAG_LENGTH / 2.0, TAG_WIDTH / 2.0);
        assert!(pods[0].position.distance(Vec2::new(l, w)) < 1e-9);
        assert!(pods[2].position.distance(Vec2::new(l, -w)) < 1e-9);
        assert!(pods[1].position.distance(Vec2::new(l, 0.0)) < 1e-9);
        assert!((pods[0].direction.to_degrees() - 30.0).abs() < 1e-9);
        assert_eq!(pods[2].direction, -pods[0].direction);
        // The side cones abut the front cone: no gap, no overlap.
        let gap = pods[0].direction - 0.5 * pods[0].beam_width - 0.5 * pods[1].beam_width;
        assert!(gap.abs() < 1e-9);
    }
}
