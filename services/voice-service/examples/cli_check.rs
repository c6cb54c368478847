//! The CLI modules of the voice work (`services/cli/src/voice_cmd.rs`, `bench_voice.rs`),
//! compiled and runnable here until the lead wires them into `skillmesh`:
//! `cargo run -p skillmesh-voice --example cli_check -- listen F.wav --json`.
#![allow(dead_code)]

#[path = "../../cli/src/args.rs"]
mod args;
#[path = "../../cli/src/bench_voice.rs"]
mod bench_voice;
#[path = "../../cli/src/voice_cmd.rs"]
mod voice_cmd;

use clap::Parser;

#[derive(Parser)]
enum Cmd {
    Listen(voice_cmd::ListenArgs),
    ServiceVoice(voice_cmd::VoiceServiceArgs),
    BenchVoice(bench_voice::Args),
}

#[tokio::main]
async fn main() -> anyhow::Result<std::process::ExitCode> {
    args::init_logging();
    match Cmd::parse() {
        Cmd::Listen(a) => voice_cmd::listen(a).await,
        Cmd::ServiceVoice(a) => {
            voice_cmd::service(a).await?;
            Ok(std::process::ExitCode::SUCCESS)
        }
        Cmd::BenchVoice(a) => {
            println!(
                "{}",
                serde_json::to_string_pretty(&bench_voice::run(a).await?)?
            );
            Ok(std::process::ExitCode::SUCCESS)
        }
    }
}
