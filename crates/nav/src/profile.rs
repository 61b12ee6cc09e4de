//! What each navigation profile switches on: every difference between the
//! thesis's system ([`Profile::Thesis`]) and the improved one
//! ([`Profile::Fuzzynav`]) is one named field of [`ProfileSettings`], and
//! [`ProfileSettings::navigator_config`] / [`ProfileSettings::apply_to_planner`]
//! are the only places they take effect. `docs/pilot.md` lists each with
//! its reason and measured effect.

use std::time::Duration;

use fuzzynav_hal::constants;
use fuzzynav_link::Rounding;
use fuzzynav_world::PlannerSettings;
pub use fuzzynav_world::Profile;

use crate::expected::MapEchoConfig;
use crate::guard::GuardConfig;
use crate::input::DEFAULT_ECHO_HOLD_FALL;
use crate::localise::LocaliseConfig;
use crate::navigator::{NavigatorConfig, SegmentSwitching};
use crate::reflex::DEFAULT_INFRARED_REFLEX;

/// Warren's push-out distance in the thesis's planner code (`S_DIST`).
pub const THESIS_EPSILON: f64 = 0.2;
/// The thesis's radio modems, bit/s.
pub const THESIS_BIT_RATE: u32 = 1200;

/// Every setting in which the two profiles differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileSettings {
    /// The profile these settings are.
    pub profile: Profile,
    /// A pod whose infrared detector sees something reads 255 to the rule
    /// bases ([`crate::input::fused_reading`]).
    pub infrared_fusion: bool,
    /// Each reading is held and falls 25 counts a cycle
    /// ([`crate::input::EchoHold`]).
    pub echo_hold: bool,
    /// The footprint guard and remembered contacts ([`crate::guard`]).
    pub guard: bool,
    /// The infrared reflex ([`crate::reflex`]).
    pub infrared_reflex: bool,
    /// Echoes the downloaded map explains are not shown to the pilot
    /// ([`crate::expected`]).
    pub map_echoes: bool,
    /// Re-planning round blockages may be asked for (`--replan`).
    pub replanning: bool,
    /// The rule bases: `controllers/thesis/` (one family of sets per
    /// input, shared by all rule bases) or `controllers/` (weight.fcl's
    /// side sets moved, see its header).
    pub shared_sets: bool,
    /// When the navigator moves on to the next segment.
    pub segment_switching: SegmentSwitching,
    /// The cycle lasts 200 ms plus the robot's sensor reply on the
    /// 1200 bit/s link (`get_pkt(); delay(200);`), not 200 ms.
    pub link_exchange: bool,
    /// Whether the planner's margin gives way in narrow passages
    /// (`planner.adaptive_margin`); `None` keeps the scenario's (default on).
    pub adaptive_margin: Option<bool>,
    /// Warren's ε, metres; `None` keeps the scenario's (default 0.1 m).
    pub warren_epsilon: Option<f64>,
    /// Path points to decimetres on the link.
    pub path_rounding: Rounding,
    /// Whether a mission may push its planned path clear of the obstacles
    /// where there is room (`fuzzynav_mission::setup::PATH_CLEARANCE`; the
    /// thesis plans the shortest path and drives it).
    pub path_clearance: bool,
    /// Map matching: the navigator and re-planning use the dead reckoning
    /// corrected against the downloaded map ([`crate::localise`]).
    pub map_matching: bool,
}

impl ProfileSettings {
    /// The settings of `profile`.
    pub fn of(profile: Profile) -> ProfileSettings {
        match profile {
            Profile::Fuzzynav => ProfileSettings {
                profile,
                infrared_fusion: true,
                echo_hold: true,
                guard: true,
                infrared_reflex: true,
                map_echoes: true,
                replanning: true,
                shared_sets: false,
                segment_switching: SegmentSwitching::Projection,
                link_exchange: false,
                adaptive_margin: None,
                warren_epsilon: None,
                path_rounding: Rounding::Round,
                path_clearance: true,
                // Off until it stops costing goal accuracy where the map says
                // little (docs/localisation.md); `--map-matching` turns it on.
                map_matching: false,
            },
            Profile::Thesis => ProfileSettings {
                profile,
                infrared_fusion: false,
                echo_hold: false,
                guard: false,
                infrared_reflex: false,
                map_echoes: false,
                replanning: false,
                shared_sets: true,
                segment_switching: SegmentSwitching::Listing,
                link_exchange: true,
                adaptive_margin: Some(false),
                warren_epsilon: Some(THESIS_EPSILON),
                path_rounding: Rounding::Truncate,
                path_clearance: false,
                map_matching: false,
            },
        }
    }

    /// The navigator's settings: the defaults with this profile's
    /// switches applied (robot-specific fields, such as the track width,
    /// are the caller's).
    pub fn navigator_config(&self) -> NavigatorConfig {
        let base = NavigatorConfig::default();
        NavigatorConfig {
            infrared_fusion: self.infrared_fusion,
            echo_hold_fall: if self.echo_hold {
                DEFAULT_ECHO_HOLD_FALL
            } else {
                f64::INFINITY
            },
            guard: self.guard.then(GuardConfig::default),
            infrared_reflex: self.infrared_reflex.then_some(DEFAULT_INFRARED_REFLEX),
            map_echoes: self.map_echoes.then(MapEchoConfig::default),
            segment_switching: self.segment_switching,
            cycle: self.cycle(),
            localise: self.map_matching.then(LocaliseConfig::default),
            ..base
        }
    }

    /// The control cycle: 200 ms, plus the sensor reply at 1200 bit/s
    /// when [`ProfileSettings::link_exchange`] is on (≈ 367 ms).
    pub fn cycle(&self) -> Duration {
        let mut s = constants::CONTROL_PERIOD;
        if self.link_exchange {
            s += fuzzynav_link::v1::sensor_reply_time(THESIS_BIT_RATE);
        }
        Duration::from_secs_f64(s)
    }

    /// The planner settings this profile imposes on a scenario's (the
    /// thesis profile replaces the scenario's own values of these, and
    /// plans the shortest path).
    pub fn apply_to_planner(&self, planner: &mut PlannerSettings) {
        if let Some(a) = self.adaptive_margin {
            planner.adaptive_margin = a;
        }
        if let Some(e) = self.warren_epsilon {
            planner.epsilon = e;
            planner.merge_gap = e;
        }
        if !self.path_clearance {
            planner.options.insert("clearance".to_string(), 0.0);
        }
    }

    /// These settings with the one named `name` (as in
    /// [`ProfileSettings::rows`]) taken from `other`: one difference
    /// switched, to measure what it does. `None` for an unknown name.
    pub fn with_setting_of(&self, name: &str, other: &ProfileSettings) -> Option<ProfileSettings> {
        let mut s = *self;
        match name {
            "infrared_fusion" => s.infrared_fusion = other.infrared_fusion,
            "echo_hold" => s.echo_hold = other.echo_hold,
            "guard" => s.guard = other.guard,
            "infrared_reflex" => s.infrared_reflex = other.infrared_reflex,
            "map_echoes" => s.map_echoes = other.map_echoes,
            "replanning" => s.replanning = other.replanning,
            "controllers" => s.shared_sets = other.shared_sets,
            "segment_switching" => s.segment_switching = other.segment_switching,
            "cycle" => s.link_exchange = other.link_exchange,
            "adaptive_margin" => s.adaptive_margin = other.adaptive_margin,
            "warren_epsilon" => s.warren_epsilon = other.warren_epsilon,
            "path_rounding" => s.path_rounding = other.path_rounding,
            "path_clearance" => s.path_clearance = other.path_clearance,
            "map_matching" => s.map_matching = other.map_matching,
            _ => return None,
        }
        Some(s)
    }

    /// Each setting's name and value, in the order of the table in
    /// `docs/pilot.md` (for printing and for checking the table).
    pub fn rows(&self) -> Vec<(&'static str, String)> {
        let on = |b: bool| if b { "on" } else { "off" }.to_string();
        vec![
            ("infrared_fusion", on(self.infrared_fusion)),
            ("echo_hold", on(self.echo_hold)),
            ("guard", on(self.guard)),
            ("infrared_reflex", on(self.infrared_reflex)),
            ("map_echoes", on(self.map_echoes)),
            ("replanning", on(self.replanning)),
            (
                "controllers",
                if self.shared_sets {
                    "controllers/thesis/"
                } else {
                    "controllers/"
                }
                .to_string(),
            ),
            (
                "segment_switching",
                self.segment_switching.name().to_string(),
            ),
            (
                "cycle",
                format!("{:.0} ms", self.cycle().as_secs_f64() * 1000.0),
            ),
            (
                "adaptive_margin",
                match self.adaptive_margin {
                    Some(a) => on(a),
                    None => "scenario's (on)".to_string(),
                },
            ),
            (
                "warren_epsilon",
                match self.warren_epsilon {
                    Some(e) => format!("{e} m"),
                    None => "scenario's (0.1 m)".to_string(),
                },
            ),
            (
                "path_rounding",
                match self.path_rounding {
                    Rounding::Round => "round",
                    Rounding::Truncate => "truncate",
                }
                .to_string(),
            ),
            (
                "path_clearance",
                if self.path_clearance {
                    "0.1 m where there is room (not Warren's)"
                } else {
                    "off"
                }
                .to_string(),
            ),
            ("map_matching", on(self.map_matching)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fuzzynav_profile_is_the_navigator_default() {
        let c = ProfileSettings::of(Profile::Fuzzynav).navigator_config();
        assert_eq!(c, NavigatorConfig::default());
    }

    #[test]
    fn the_thesis_profile_has_every_addition_off() {
        let s = ProfileSettings::of(Profile::Thesis);
        let c = s.navigator_config();
        assert!(!c.infrared_fusion);
        assert_eq!(c.echo_hold_fall, f64::INFINITY);
        assert_eq!(c.guard, None);
        assert_eq!(c.infrared_reflex, None);
        assert_eq!(c.map_echoes, None);
        assert_eq!(c.localise, None, "the thesis never matches its map");
        assert_eq!(c.segment_switching, SegmentSwitching::Listing);
        // 200 ms + 20 bytes × 10 bits at 1200 bit/s.
        assert!((c.cycle.as_secs_f64() - (0.2 + 200.0 / 1200.0)).abs() < 1e-9);
        let mut p = PlannerSettings::new(fuzzynav_world::PlannerKind::Warren);
        s.apply_to_planner(&mut p);
        assert!(!p.adaptive_margin);
        assert_eq!(p.epsilon, 0.2);
        // The shortest path, never pushed clear.
        assert_eq!(p.options.get("clearance"), Some(&0.0));
        assert_eq!(s.path_rounding, Rounding::Truncate);
        assert!(!s.replanning && s.shared_sets);
    }

    #[test]
    fn the_two_profiles_differ_in_every_named_setting() {
        let t = ProfileSettings::of(Profile::Thesis).rows();
        let f = ProfileSettings::of(Profile::Fuzzynav).rows();
        assert_eq!(t.len(), f.len());
        for (a, b) in t.iter().zip(&f) {
            assert_eq!(a.0, b.0);
            if a.0 == "map_matching" {
                // Off in both until it stops costing goal accuracy
                // (docs/localisation.md); `--map-matching` turns it on.
                assert_eq!((a.1.as_str(), b.1.as_str()), ("off", "off"));
                continue;
            }
            assert_ne!(a.1, b.1, "{} is the same in both profiles", a.0);
        }
    }

    #[test]
    fn each_named_setting_switches_exactly_one_row() {
        let t = ProfileSettings::of(Profile::Thesis);
        let f = ProfileSettings::of(Profile::Fuzzynav);
        let rows = f.rows();
        for (i, (name, _)) in rows.iter().enumerate() {
            let one = f.with_setting_of(name, &t).unwrap().rows();
            for (j, (row, value)) in one.iter().enumerate() {
                let expected = if i == j { &t.rows()[j].1 } else { &rows[j].1 };
                assert_eq!(value, expected, "switching {name} changed {row}");
            }
        }
        assert_eq!(f.with_setting_of("no such setting", &t), None);
    }

    #[test]
    fn every_setting_is_in_the_table_of_docs_pilot_md() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/pilot.md");
        let doc = std::fs::read_to_string(path).unwrap();
        for (name, _) in ProfileSettings::of(Profile::Thesis).rows() {
            assert!(
                doc.contains(&format!("| `{name}` |")),
                "docs/pilot.md has no row for `{name}`"
            );
        }
    }
}
