//! `skillmesh bench plan`: the §7.4 call in-process (median of many runs of prepare +
//! decide with answers computed from the KB like the simulated adapters), and synthetic
//! factories of 10 to 1,000 robots over 5 to 100 locations, default search vs exhaustive
//! (capped). See `skillmesh_planner::bench`.

use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON (the only form of this benchmark's report).
    #[arg(long)]
    pub json: bool,
    /// Folder holding `tasks/` and `kb/` (default: the source checkout, else `.`).
    #[arg(long)]
    pub root: Option<PathBuf>,
    /// The call to time.
    #[arg(long, default_value = "inspect_object(object=edelgold_b_minus)")]
    pub call: String,
    /// Runs of the call (the report gives the median).
    #[arg(long, default_value_t = 200)]
    pub runs: usize,
    /// Combination budget of the exhaustive reference per synthetic row.
    #[arg(long, default_value_t = 5_000_000)]
    pub exhaustive_cap: u64,
    /// Time cap of the exhaustive reference per synthetic row.
    #[arg(long, default_value_t = 2_000)]
    pub exhaustive_ms: u64,
}

pub async fn run(a: Args) -> anyhow::Result<serde_json::Value> {
    let root = crate::bench_mesh::checkout_root(a.root.as_ref());
    let kb = skillmesh_ontology::load_dir(root.join("kb/mrk40")).map_err(|errs| {
        anyhow::anyhow!(
            "kb/mrk40 does not load:\n{}",
            errs.iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("\n")
        )
    })?;
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&root.join("tasks/mrk40"))
        .map_err(|p| anyhow::anyhow!("tasks/mrk40 do not load:\n{p}"))?;
    let synthetic = skillmesh_skills::bench::BenchConfig {
        sizes: vec![(10, 5), (50, 10), (100, 20), (300, 50), (1000, 100)],
        exhaustive_cap: a.exhaustive_cap,
        exhaustive_time_limit_ms: a.exhaustive_ms,
        ..Default::default()
    };
    let report = tokio::task::spawn_blocking(move || {
        skillmesh_planner::bench::run_plan_bench(&kb, &lib, &a.call, a.runs, &synthetic)
    })
    .await?
    .map_err(|e| anyhow::anyhow!("bench plan: {e}"))?;
    let mut v = serde_json::to_value(&report)?;
    v["build"] = serde_json::json!(if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    });
    Ok(v)
}
