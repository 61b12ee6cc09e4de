//! `fuzzynav plan` (being built: see its issue).

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct PlanArgs {}

/// Run the subcommand.
pub fn run(_args: PlanArgs) -> anyhow::Result<()> {
    anyhow::bail!("`plan` is not built yet")
}
