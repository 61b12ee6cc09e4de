//! `fuzzynav fuzzy ...` (being built: see its issue).

/// The `fuzzy` subcommands.
#[derive(clap::Subcommand)]
pub enum FuzzyCommand {
    /// Placeholder until the subcommands exist.
    Todo,
}

/// Run a `fuzzy` subcommand.
pub fn run(_command: FuzzyCommand) -> anyhow::Result<()> {
    anyhow::bail!("`fuzzy` is not built yet")
}
