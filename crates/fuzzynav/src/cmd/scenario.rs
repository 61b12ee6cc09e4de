//! `fuzzynav check` and `fuzzynav draw` (being built: see their issue).

/// Arguments of `check`.
#[derive(clap::Args)]
pub struct CheckArgs {}

/// Arguments of `draw`.
#[derive(clap::Args)]
pub struct DrawArgs {}

/// Validate a scenario.
pub fn check(_args: CheckArgs) -> anyhow::Result<()> {
    anyhow::bail!("`check` is not built yet")
}

/// Draw a scenario.
pub fn draw(_args: DrawArgs) -> anyhow::Result<()> {
    anyhow::bail!("`draw` is not built yet")
}
