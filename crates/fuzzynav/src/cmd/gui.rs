//! `fuzzynav gui` (being built: see its issue).

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct GuiArgs {}

/// Run the subcommand.
pub fn run(_args: GuiArgs) -> anyhow::Result<()> {
    anyhow::bail!("`gui` is not built yet")
}
