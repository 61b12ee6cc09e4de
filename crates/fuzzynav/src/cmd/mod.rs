//! One module per subcommand (or group of subcommands).

pub mod bench;
pub mod bench_barn;
pub mod bench_link;
pub mod campaign;
pub mod figures;
pub mod fuzzy;
pub mod gui;
pub mod pc;
pub mod plan;
pub mod robot;
pub mod run;
pub mod scenario;

/// `--map-matching` / `--no-map-matching` (clap makes them exclusive) as
/// [`fuzzynav_mission::MissionOptions::map_matching`]: `None` leaves it as
/// the profile has it.
pub(crate) fn map_matching_choice(on: bool, off: bool) -> Option<bool> {
    match (on, off) {
        (true, _) => Some(true),
        (_, true) => Some(false),
        _ => None,
    }
}
