//! `fuzzynav robot` (being built: see its issue).

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct RobotArgs {}

/// Run the subcommand.
pub fn run(_args: RobotArgs) -> anyhow::Result<()> {
    anyhow::bail!("`robot` is not built yet")
}
