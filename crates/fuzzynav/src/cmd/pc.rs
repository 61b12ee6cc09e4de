//! `fuzzynav pc` (being built: see its issue).

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct PcArgs {}

/// Run the subcommand.
pub fn run(_args: PcArgs) -> anyhow::Result<()> {
    anyhow::bail!("`pc` is not built yet")
}
