//! `skillmesh service NAME ...`: run one service in this process until SIGTERM/Ctrl-C.

use crate::args::{init_logging, shutdown_signal, ServiceBusArgs};
use clap::{Args, Subcommand};
use skillmesh_bus::Bus;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct ServiceArgs {
    #[command(subcommand)]
    service: Service,
}

#[derive(Subcommand)]
enum Service {
    /// The knowledge-base service.
    Kb {
        /// Folder with concepts.yaml, instances.yaml, ...
        #[arg(long, default_value = "kb/mrk40")]
        kb: PathBuf,
        /// Where the journal of acknowledged changes is kept.
        #[arg(long, default_value = "state/kb")]
        state_dir: PathBuf,
        #[command(flatten)]
        bus: ServiceBusArgs,
    },
}

pub async fn run(args: ServiceArgs) -> anyhow::Result<ExitCode> {
    init_logging();
    match args.service {
        Service::Kb { kb, state_dir, bus } => {
            let bus_cfg = bus.config();
            let bus = Bus::open(&bus_cfg).await?;
            let _span = tracing::info_span!("kb_service", kb = %kb.display()).entered();
            let result = skillmesh_kb::run(skillmesh_kb::KbServiceConfig { kb_dir: kb, state_dir }, bus.clone(), shutdown_signal()).await;
            bus.close().await;
            result?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
