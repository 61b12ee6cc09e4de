//! Reflexes (beyond the thesis): small rules the navigator applies to the
//! pilot's steering S before the footprint guard checks the command. Each
//! covers a situation the thesis's rule bases cannot see, and leaves the
//! pilot's command alone everywhere else.
//!
//! * [`infrared_reflex`] — a side pod's infrared detector sees something:
//!   do not steer towards that side. The detectors sit on the front
//!   corners and look 30° out to 0.35 m, so an obstacle is within a
//!   robot's width of that corner; the sonar already reads 255 anywhere
//!   within 0.62 m (table 1), so the rule bases cannot tell it from a wall
//!   0.9 m off on the other side, and the path follower pulls towards the
//!   path behind the obstacle.
//!
//! ```
//! use fuzzynav_nav::reflex::infrared_reflex;
//!
//! // The path follower steers right (S < 0) while the right detector sees
//! // something: held at 30 to the left instead.
//! assert_eq!(infrared_reflex(-50.0, 30.0, false, true), 30.0);
//! ```

use crate::motor::S_MAX;

/// Default least steering away from a side whose infrared detector sees
/// something (`NavigatorConfig::infrared_reflex`): between the avoidance
/// rule base's WeakTurn (20) and MedTurn (50) sets. In the campaign
/// (docs/benchmarks/nav.md, 10 000 scenes) it cuts the collisions by a
/// quarter (62 → 46); 15 and 45 did no better on the scenes it was chosen
/// on.
pub const DEFAULT_INFRARED_REFLEX: f64 = 30.0;

/// The steering `s` with the infrared reflex: at least `least` to the left
/// (S > 0) while only the right detector sees something, at least `least`
/// to the right while only the left one does; unchanged when both or
/// neither do (a corridor, or nothing near).
pub fn infrared_reflex(s: f64, least: f64, left_sees: bool, right_sees: bool) -> f64 {
    let least = least.clamp(0.0, S_MAX);
    match (left_sees, right_sees) {
        (false, true) => s.max(least),
        (true, false) => s.min(-least),
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_infrared_reflex_steers_away_from_the_side_that_sees() {
        assert_eq!(infrared_reflex(-60.0, 30.0, false, true), 30.0);
        assert_eq!(infrared_reflex(70.0, 30.0, false, true), 70.0);
        assert_eq!(infrared_reflex(60.0, 30.0, true, false), -30.0);
        assert_eq!(infrared_reflex(-70.0, 30.0, true, false), -70.0);
        // Both sides or neither: the pilot's own steering.
        assert_eq!(infrared_reflex(-60.0, 30.0, true, true), -60.0);
        assert_eq!(infrared_reflex(-60.0, 30.0, false, false), -60.0);
        // The least steering is kept within the thesis's ±85.
        assert_eq!(infrared_reflex(0.0, 500.0, false, true), 85.0);
    }
}
