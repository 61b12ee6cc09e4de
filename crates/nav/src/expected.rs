//! Expected readings from the known map (beyond the thesis): a pilot that
//! knows its map.
//!
//! The thesis's pilot treats every echo alike: the wall behind the goal,
//! the known cabinet the planned path already passes at the planner's
//! clearance, and the unmapped box on the path all push K up and hand the
//! robot to the avoidance rules. Yet the robot was given the map with the
//! path (thesis ch. 5 §3), and the planner grew every known obstacle by the
//! robot's radius and a margin before it planned: a robot that follows the
//! path will not meet them. So each cycle the navigator ray-casts the known
//! map (obstacles and walls, [`KnownMap::cast_ray`]) from the estimated pose
//! along each pod's cone ([`expected_range`]); an echo that could come from
//! that known surface — not nearer than it by more than a tolerance, by the
//! inverted table 1 ([`crate::local_map::reading_interval`]) — is
//! *explained* ([`explained`]). While the robot follows its path (near the
//! segment and heading along it, [`MapEchoConfig::on_path`]), explained
//! echoes are not obstacles to avoid: the pod reads "nothing" to the rule
//! bases. An echo nearer than the map's surface is something the map does
//! not hold, and counts as ever; so does everything once the robot is off
//! its path (avoiding an unmapped obstacle, say), where the path's
//! clearance no longer protects it from the known world. Echoes are
//! explained only while the footprint guard ([`crate::guard`]) is on: it
//! still checks every command against the known map, so a few centimetres
//! of drift cannot drive the robot into a wall the pilot was told to
//! ignore (with the guard off, as with `--no-guard` or the thesis profile,
//! every echo goes to the pilot).
//!
//! Only the estimated pose, the robot's own pod mounts and the downloaded
//! map are used; nothing here sees the true world.
//!
//! ```
//! use fuzzynav_nav::expected::explained;
//!
//! // A known wall 0.5 m ahead: a saturated echo (≤ 0.62 m) is explained …
//! assert!(explained(255, false, Some(0.5), 0.35, 0.15));
//! // … but with the wall 1.2 m away the same echo is an unmapped obstacle.
//! assert!(!explained(255, false, Some(1.2), 0.35, 0.15));
//! ```

use fuzzynav_geom::{Pose, Ray, Vec2};
use fuzzynav_hal::PodMount;

use crate::guard::KnownMap;
use crate::local_map::reading_interval;

/// Settings of the map-explained echoes ([`crate::NavigatorConfig::map_echoes`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapEchoConfig {
    /// Rays cast across each pod's cone (at least 2: the two edges).
    pub rays: usize,
    /// The cone is widened by this many degrees on each side before it is
    /// cast: the estimated heading moves in steps of 8.8° (3-pulse
    /// encoders, thesis ch. 5 §2), so a known surface at the edge of the
    /// true cone flickers in and out of the estimated one, and each cycle
    /// it is out its echo reads as an unmapped obstacle.
    pub heading_slack_deg: f64,
    /// An echo is explained when the nearest range it is consistent with
    /// is no nearer than the known surface less this much, metres (covers
    /// a few centimetres of odometry drift and the sonar's spread beyond
    /// table 1's bands).
    pub tolerance: f64,
    /// Explained echoes are ignored only while the robot's estimated centre
    /// is within this distance of the segment it traces, metres …
    pub on_path: f64,
    /// … and its heading within this many degrees of the segment's.
    pub on_path_angle_deg: f64,
}

impl Default for MapEchoConfig {
    fn default() -> Self {
        MapEchoConfig {
            rays: 9,
            heading_slack_deg: 10.0,
            tolerance: 0.15,
            on_path: 0.3,
            on_path_angle_deg: 45.0,
        }
    }
}

/// Range (metres, from the pod) of the nearest known surface in pod
/// `mount`'s cone seen from the estimated `pose`, or `None` when the map
/// holds nothing within the pod's range. `rays` rays are cast evenly
/// across the beam widened by `slack` radians on each side, edges
/// included.
pub fn expected_range(
    map: &KnownMap,
    pose: Pose,
    mount: &PodMount,
    rays: usize,
    slack: f64,
) -> Option<f64> {
    let (s, c) = pose.theta.sin_cos();
    let origin = Vec2::new(
        pose.x + c * mount.x - s * mount.y,
        pose.y + s * mount.x + c * mount.y,
    );
    let heading = pose.theta + mount.direction;
    let n = rays.max(2);
    let width = mount.beam_width + 2.0 * slack.max(0.0);
    let mut nearest: Option<f64> = None;
    for k in 0..n {
        let a = heading - 0.5 * width + width * k as f64 / (n - 1) as f64;
        let limit = nearest.unwrap_or(mount.max_range);
        if let Some(d) = map.cast_ray(&Ray::from_angle(origin, a), limit) {
            nearest = Some(nearest.map_or(d, |n: f64| n.min(d)));
        }
    }
    nearest
}

/// Whether a pod's reading is explained by a known surface at `expected`
/// metres (see [`expected_range`]): the sonar's `reading` could come from
/// no nearer than `expected − tolerance` (a reading at the far floor hears
/// nothing and is trivially explained), and an infrared contact
/// (`infrared`, range `infrared_range`) needs the known surface within
/// that range. With no known surface in the cone nothing but silence is
/// explained.
pub fn explained(
    reading: u8,
    infrared: bool,
    expected: Option<f64>,
    infrared_range: f64,
    tolerance: f64,
) -> bool {
    let silent = reading_interval(reading).far >= far_floor();
    let Some(known) = expected else {
        return silent && !infrared;
    };
    let sonar_ok = silent || reading_interval(reading).far + tolerance >= known;
    let infrared_ok = !infrared || known <= infrared_range + tolerance;
    sonar_ok && infrared_ok
}

/// The range beyond which table 1 reads its floor ("nothing heard").
fn far_floor() -> f64 {
    let t = crate::local_map::SONAR_TABLE;
    t[t.len() - 1].0
}

/// Whether the robot follows its path closely enough for the path's
/// clearance to protect it from the known map: `offset_m` (signed distance
/// from the segment) and `a_deg` (heading relative to it) within `config`'s
/// limits.
pub fn on_path(config: &MapEchoConfig, offset_m: f64, a_deg: f64) -> bool {
    offset_m.abs() <= config.on_path && a_deg.abs() <= config.on_path_angle_deg
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_geom::{Circle, Rect, Shape};

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    fn front() -> PodMount {
        PodMount {
            x: 0.15,
            y: 0.0,
            direction: 0.0,
            beam_width: 30f64.to_radians(),
            max_range: 2.0,
        }
    }

    #[test]
    fn the_cone_meets_the_nearest_known_surface_walls_included() {
        let walls = Rect::new(v(0.0, 0.0), v(8.0, 3.0)).unwrap();
        let map = KnownMap::new([], Some(walls));
        // Facing the end wall from 1 m: the pod is 0.15 m ahead of the centre.
        let r = expected_range(&map, Pose::new(7.0, 1.5, 0.0), &front(), 9, 0.0).unwrap();
        assert!((r - 0.85).abs() < 1e-9, "{r}");
        // In the middle of the corridor the walls are out of the 2 m range.
        assert!(expected_range(&map, Pose::new(4.0, 1.5, 0.0), &front(), 9, 0.0).is_none());
        // A known pillar nearer than the wall wins.
        let pillar = Shape::Circle(Circle::new(v(7.5, 1.5), 0.1).unwrap());
        let map = KnownMap::new([&pillar], Some(walls));
        let r = expected_range(&map, Pose::new(7.0, 1.5, 0.0), &front(), 9, 0.0).unwrap();
        assert!((r - 0.25).abs() < 1e-6, "{r}");
        // An edge ray finds what lies off the axis (12° to 28° here) …
        let side = Shape::Rect(Rect::new(v(7.6, 1.6), v(7.7, 1.75)).unwrap());
        let map = KnownMap::new([&side], None);
        assert!(expected_range(&map, Pose::new(7.0, 1.5, 0.0), &front(), 9, 0.0).is_some());
        // … not what lies beyond it (20° to 38°) …
        assert!(expected_range(&map, Pose::new(7.0, 1.4, 0.0), &front(), 9, 0.0).is_none());
        // … unless the cone is widened for the heading's 8.8° steps.
        let slack = 10f64.to_radians();
        assert!(expected_range(&map, Pose::new(7.0, 1.4, 0.0), &front(), 13, slack).is_some());
    }

    #[test]
    fn an_echo_is_explained_only_if_it_is_not_nearer_than_the_map() {
        let t = 0.15;
        // Saturated (≤ 0.62 m): explained by a wall at 0.5 m or 0.7 m …
        assert!(explained(255, false, Some(0.5), 0.35, t));
        assert!(explained(255, false, Some(0.7), 0.35, t));
        // … not by one at 1.0 m: something unmapped stands nearer.
        assert!(!explained(255, false, Some(1.0), 0.35, t));
        // A mid-range echo at the wall's range, or beyond it, is the wall.
        let at = |r: f64| {
            let (lo, hi) = crate::local_map::reading_band(r);
            (0.5 * (lo + hi)).round() as u8
        };
        assert!(explained(at(1.1), false, Some(1.1), 0.35, t));
        assert!(explained(at(1.1), false, Some(0.9), 0.35, t));
        assert!(!explained(at(0.9), false, Some(1.4), 0.35, t));
        // Silence is explained; with nothing known, only silence is.
        assert!(explained(6, false, Some(1.0), 0.35, t));
        assert!(explained(6, false, None, 0.35, t));
        assert!(!explained(200, false, None, 0.35, t));
        // An infrared contact needs the known surface within its range.
        assert!(explained(255, true, Some(0.3), 0.35, t));
        assert!(!explained(255, true, Some(0.6), 0.35, t));
        assert!(!explained(6, true, None, 0.35, t));
    }

    #[test]
    fn on_the_path_means_near_it_and_along_it() {
        let c = MapEchoConfig::default();
        assert!(on_path(&c, 0.1, 10.0));
        assert!(on_path(&c, -0.3, -45.0));
        assert!(!on_path(&c, 0.5, 0.0));
        assert!(!on_path(&c, 0.0, 90.0));
    }
}
