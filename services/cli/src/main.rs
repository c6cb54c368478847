//! `skillmesh`: one binary whose subcommands start any service as its own process
//! (`skillmesh service kb ...`) and give the worker and the operator their tools.
//! Keeping one binary keeps builds and deployment cheap on small machines.

/// mimalloc for every service and tool of the binary (see Cargo.toml for why).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod args;
mod bench_cmd;
mod bench_dialogue;
mod bench_e2e;
mod bench_exec;
mod bench_mesh;
mod bench_nlu;
mod bench_plan;
mod bench_voice;
mod chat_cmd;
mod exec_cmd;
mod kb_cmd;
mod nlu_cmd;
mod output;
mod router_cmd;
mod service_cmd;
mod status_cmd;
mod tasks_cmd;
mod up;
mod voice_cmd;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "skillmesh",
    version,
    about = "Hand work to a fleet of robots by speaking or typing"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Start one service in this process (the launcher runs each service this way).
    Service(service_cmd::ServiceArgs),
    /// Check, inspect and change the knowledge base.
    #[command(subcommand)]
    Kb(kb_cmd::KbCommand),
    /// Services and robots alive, KB revision, NLU model version, jobs.
    Status(status_cmd::StatusArgs),
    /// Follow the bus traffic under skillmesh/** (or KEYEXPR), decoded.
    Watch(status_cmd::WatchArgs),
    /// Validate and draw task libraries.
    #[command(subcommand)]
    Tasks(tasks_cmd::TasksCommand),
    /// Start the whole mesh on this host (embedded router, every service a process).
    Up(up::UpArgs),
    /// Stop a mesh started with `up --detach`.
    Down(up::DownArgs),
    /// Plan a task call: the cheapest feasible robot plan, or why there is none.
    Plan(exec_cmd::PlanArgs),
    /// Plan, submit and follow a task call to its end (exit 0 only on success).
    Run(exec_cmd::RunArgs),
    /// The executor's jobs.
    Jobs(exec_cmd::ListArgs),
    /// One job with its nodes.
    Job(exec_cmd::JobArgs),
    /// Robots whose adapters are alive, with their state.
    Robots(exec_cmd::ListArgs),
    /// Parse utterances, export training data, evaluate the NLU.
    #[command(subcommand)]
    Nlu(nlu_cmd::NluCommand),
    /// Benchmarks printing JSON (use a release build).
    #[command(subcommand)]
    Bench(bench_cmd::BenchCommand),
    /// Recognize a WAV file: transcript and confidence.
    Listen(voice_cmd::ListenArgs),
    /// The worker's console: talk to the dialogue manager.
    Chat(chat_cmd::ChatArgs),
    /// A Zenoh router for one factory host (zenohd without plugins).
    Router(router_cmd::RouterArgs),
}

fn main() -> std::process::ExitCode {
    // Die quietly on a closed pipe (`skillmesh watch | head`), like other Unix tools.
    // SAFETY: setting a signal disposition to the default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .expect("tokio runtime");
    let result = runtime.block_on(async move {
        match cli.command {
            Command::Service(a) => service_cmd::run(a).await,
            Command::Kb(c) => kb_cmd::run(c).await,
            Command::Tasks(c) => tasks_cmd::run(c),
            Command::Status(a) => status_cmd::status(a).await,
            Command::Watch(a) => status_cmd::watch(a).await,
            Command::Up(a) => up::up(a).await,
            Command::Down(a) => up::down(a).await,
            Command::Plan(a) => exec_cmd::plan(a).await,
            Command::Run(a) => exec_cmd::run(a).await,
            Command::Jobs(a) => exec_cmd::jobs(a).await,
            Command::Job(a) => exec_cmd::job(a).await,
            Command::Robots(a) => exec_cmd::robots(a).await,
            Command::Router(a) => router_cmd::run(a).await,
            Command::Chat(a) => chat_cmd::run(a).await,
            Command::Listen(a) => voice_cmd::listen(a).await,
            Command::Bench(c) => bench_cmd::run(c).await,
            Command::Nlu(c) => nlu_cmd::run(c).await,
        }
    });
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
