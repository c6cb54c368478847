//! `skillmesh bench nlu` (being written).

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON (the only form of this benchmark's report).
    #[arg(long)]
    pub json: bool,
}

pub async fn run(_a: Args) -> anyhow::Result<serde_json::Value> {
    anyhow::bail!("`skillmesh bench nlu` is not built yet")
}
