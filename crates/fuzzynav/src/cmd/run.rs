//! `fuzzynav run` (being built: see its issue).

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct RunArgs {}

/// Run the subcommand.
pub fn run(_args: RunArgs) -> anyhow::Result<()> {
    anyhow::bail!("`run` is not built yet")
}
