//! Which navigation system a mission runs: the thesis's, exactly, or the
//! improved one (`[navigator] profile` in scenario files, `--profile` on
//! the command line). The settings each profile stands for live with the
//! navigator (`fuzzynav_nav::profile`); this is only the name, so that a
//! scenario can carry it.

use std::fmt;
use std::str::FromStr;

/// A navigation profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Profile {
    /// Hunt's 1998 system and only it: raw sonar into the rule bases, one
    /// family of fuzzy sets per input, the listing's segment switching,
    /// Warren with ε = 0.2 m, the cycle stretched by the radio exchange.
    Thesis,
    /// The improved system (the default): infrared fusion, echo hold,
    /// footprint guard, infrared reflex, map-explained echoes, adaptive
    /// planner margin.
    #[default]
    Fuzzynav,
}

impl Profile {
    /// Both profiles, thesis first.
    pub const ALL: [Profile; 2] = [Profile::Thesis, Profile::Fuzzynav];

    /// The name used in files, on the command line and on the wire.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Thesis => "thesis",
            Profile::Fuzzynav => "fuzzynav",
        }
    }

    /// The profile with exactly this name.
    pub fn from_name(name: &str) -> Option<Profile> {
        Profile::ALL.into_iter().find(|p| p.name() == name)
    }
}

impl fmt::Display for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A profile name that is neither `thesis` nor `fuzzynav`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown profile `{0}` (use thesis or fuzzynav)")]
pub struct UnknownProfile(pub String);

impl FromStr for Profile {
    type Err = UnknownProfile;

    /// Parse a command-line value; surrounding spaces and letter case are
    /// ignored (files use [`Profile::from_name`], which is exact).
    fn from_str(s: &str) -> Result<Self, UnknownProfile> {
        Profile::from_name(&s.trim().to_ascii_lowercase())
            .ok_or_else(|| UnknownProfile(s.to_owned()))
    }
}

/// The `[navigator]` table of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NavigatorSettings {
    /// Which system drives the robot (default [`Profile::Fuzzynav`]).
    pub profile: Profile,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for p in Profile::ALL {
            assert_eq!(Profile::from_name(p.name()), Some(p));
            assert_eq!(p.name().parse::<Profile>().unwrap(), p);
        }
        assert_eq!(" Thesis ".parse::<Profile>().unwrap(), Profile::Thesis);
        assert_eq!(Profile::from_name("Thesis"), None);
        let e = "hunt".parse::<Profile>().unwrap_err();
        assert!(e.to_string().contains("thesis or fuzzynav"), "{e}");
        assert_eq!(Profile::default(), Profile::Fuzzynav);
    }
}
