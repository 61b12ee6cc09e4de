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
