//! `fuzzynav bench ...` (being built: see its issue).

/// The `bench` subcommands.
#[derive(clap::Subcommand)]
pub enum BenchCommand {
    /// Placeholder until the subcommands exist.
    Todo,
}

/// Run a `bench` subcommand.
pub fn run(_command: BenchCommand) -> anyhow::Result<()> {
    anyhow::bail!("`bench` is not built yet")
}
