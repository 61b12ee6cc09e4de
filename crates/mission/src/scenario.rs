//! The scenario a run asks for: a file, a campaign scene (of a class, by
//! its seed), or the built-in default. Its own module because it reaches
//! into the campaign's generators, which themselves plan with [`crate::setup`].

use std::path::Path;

use fuzzynav_world::Scenario;

/// The built-in default scenario: thesis fig. 24, an unmapped box on the
/// planned path.
pub const DEFAULT_SCENARIO: &str = include_str!("../scenarios/fig24_unmapped_box.toml");

/// The scenario a run asks for: a file, a campaign scene (its class and
/// scene seed), or the default. Returns the scenario and the name to
/// report it by.
pub fn load_scenario(
    file: Option<&Path>,
    campaign: Option<(crate::campaign::SceneClass, u64)>,
) -> anyhow::Result<(Scenario, String)> {
    use crate::campaign::SceneClass;
    match (file, campaign) {
        (Some(path), _) => {
            let s = Scenario::load(path).map_err(|e| anyhow::anyhow!("{e}"))?;
            let name = s.name.clone();
            Ok((s, name))
        }
        (None, Some((SceneClass::Rooms, seed))) => {
            let s = crate::campaign::scene(seed)?;
            Ok((s, format!("campaign scene {seed}")))
        }
        (None, Some((class, seed))) => {
            let s = crate::campaign::scene_of(class, seed)?;
            Ok((s, format!("campaign {class} scene {seed}")))
        }
        (None, None) => {
            let s = Scenario::from_toml_str(DEFAULT_SCENARIO, "built-in fig24_unmapped_box.toml")
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            let name = s.name.clone();
            Ok((s, name))
        }
    }
}
