//! `fuzzynav campaign` (being built: see its issue).

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct CampaignArgs {}

/// Run the subcommand.
pub fn run(_args: CampaignArgs) -> anyhow::Result<()> {
    anyhow::bail!("`campaign` is not built yet")
}
