//! `skillmesh bench plan|exec|nlu|dialogue|e2e --json`: benchmarks that print JSON figures.
//! Run them from a release build (`cargo run --release -p skillmesh-cli -- bench ...`).

use clap::Subcommand;
use std::process::ExitCode;

#[derive(Subcommand)]
pub enum BenchCommand {
    /// The §7.4 plan in-process, and synthetic factories (default search vs exhaustive).
    Plan(crate::bench_plan::Args),
    /// Robot commands per second through one executor and dispatch latency.
    Exec(crate::bench_exec::Args),
    /// NLU figures per held-out set beside a TF-IDF baseline; training time, parse latency.
    Nlu(crate::bench_nlu::Args),
    /// Scripted worker sessions against a real mesh: first-try and eventual success, wrong runs.
    Dialogue(crate::bench_dialogue::Args),
    /// Speech recognition: WER, command accuracy, rejection, latency.
    Voice(crate::bench_voice::Args),
    /// Utterance on the bus → first robot command at an adapter, all services as processes.
    E2e(crate::bench_e2e::Args),
}

pub async fn run(cmd: BenchCommand) -> anyhow::Result<ExitCode> {
    let report = match cmd {
        BenchCommand::Plan(a) => crate::bench_plan::run(a).await?,
        BenchCommand::Exec(a) => crate::bench_exec::run(a).await?,
        BenchCommand::Nlu(a) => crate::bench_nlu::run(a).await?,
        BenchCommand::Dialogue(a) => crate::bench_dialogue::run(a).await?,
        BenchCommand::E2e(a) => crate::bench_e2e::run(a).await?,
        BenchCommand::Voice(a) => crate::bench_voice::run(a).await?,
    };
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(ExitCode::SUCCESS)
}
