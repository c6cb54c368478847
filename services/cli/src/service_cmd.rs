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
    /// The execution queue.
    Executor {
        #[arg(long, default_value = "state/executor")]
        state_dir: PathBuf,
        /// Compact the job journal (one record per job) once it has grown past this many MiB.
        #[arg(long, default_value_t = 64)]
        journal_compact_mib: u64,
        /// Finished jobs kept in the journal when it is compacted (the newest).
        #[arg(long, default_value_t = 1000)]
        keep_finished_jobs: usize,
        #[command(flatten)]
        bus: ServiceBusArgs,
    },
    /// The NLU gateway.
    Nlu {
        #[arg(long, default_value = "tasks/mrk40")]
        tasks: PathBuf,
        #[command(flatten)]
        bus: ServiceBusArgs,
    },
    /// Speech input against the NLU's grammar.
    Voice(crate::voice_cmd::VoiceServiceArgs),
    /// The dialogue manager.
    Dialogue {
        #[arg(long, default_value = "tasks/mrk40")]
        tasks: PathBuf,
        /// Where a worker is when the console does not say.
        #[arg(long, default_value = "workbench")]
        worker_location: String,
        #[command(flatten)]
        bus: ServiceBusArgs,
    },
    /// The task generator and assigner.
    Planner {
        #[arg(long, default_value = "tasks/mrk40")]
        tasks: PathBuf,
        /// Cost weights and seeded skill usage (YAML), see skillmesh_skills::CostModel.
        #[arg(long)]
        cost: Option<PathBuf>,
        #[command(flatten)]
        bus: ServiceBusArgs,
    },
    /// A simulated adapter serving every robot of one robot type in the KB.
    SimRobot {
        /// The KB robot concept (`MobiPick`, `YuMi`, ...).
        #[arg(long = "type")]
        robot_type: String,
        #[arg(long, default_value_t = 1.0)]
        sim_speed: f64,
        /// Seed of probabilistic failure injection.
        #[arg(long, default_value_t = 0)]
        seed: u64,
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
            let result = skillmesh_kb::run(
                skillmesh_kb::KbServiceConfig {
                    kb_dir: kb,
                    state_dir,
                },
                bus.clone(),
                shutdown_signal(),
            )
            .await;
            bus.close().await;
            result?;
        }
        Service::Executor {
            state_dir,
            journal_compact_mib,
            keep_finished_jobs,
            bus,
        } => {
            let bus = Bus::open(&bus.config()).await?;
            let cfg = skillmesh_executor::ExecutorConfig {
                state_dir,
                compaction: skillmesh_executor::commit::Compaction {
                    min_bytes: journal_compact_mib << 20,
                    keep_finished: keep_finished_jobs,
                },
                ..Default::default()
            };
            let result = skillmesh_executor::run(cfg, bus.clone(), shutdown_signal()).await;
            bus.close().await;
            result?;
        }
        Service::Nlu { tasks, bus } => {
            let bus = Bus::open(&bus.config()).await?;
            let result = skillmesh_nlu::run(
                skillmesh_nlu::NluConfig { tasks_dir: tasks },
                bus.clone(),
                shutdown_signal(),
            )
            .await;
            bus.close().await;
            result?;
        }
        Service::Voice(a) => crate::voice_cmd::service(a).await?,
        Service::Dialogue {
            tasks,
            worker_location,
            bus,
        } => {
            let bus = Bus::open(&bus.config()).await?;
            let cfg = skillmesh_dialogue_service::DialogueConfig {
                tasks_dir: tasks,
                default_worker_location: worker_location,
            };
            let result = skillmesh_dialogue_service::run(cfg, bus.clone(), shutdown_signal()).await;
            bus.close().await;
            result?;
        }
        Service::Planner { tasks, cost, bus } => {
            let cost = match cost {
                Some(path) => {
                    let text = std::fs::read_to_string(&path)
                        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
                    serde_yaml::from_str(&text)
                        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?
                }
                None => Default::default(),
            };
            let bus = Bus::open(&bus.config()).await?;
            let cfg = skillmesh_planner::PlannerConfig {
                tasks_dir: tasks,
                cost,
                robot_deadline: std::time::Duration::from_secs(1),
            };
            let result = skillmesh_planner::run(cfg, bus.clone(), shutdown_signal()).await;
            bus.close().await;
            result?;
        }
        Service::SimRobot {
            robot_type,
            sim_speed,
            seed,
            bus,
        } => {
            let bus = Bus::open(&bus.config()).await?;
            let mut cfg = skillmesh_sim_robots::SimConfig::new(&robot_type);
            cfg.sim_speed = sim_speed;
            cfg.seed = seed;
            cfg.instance = std::env::var("SKILLMESH_INSTANCE").ok();
            let _span = tracing::info_span!("sim_robot", robot_type = %robot_type).entered();
            let result = skillmesh_sim_robots::run(cfg, bus.clone(), shutdown_signal()).await;
            bus.close().await;
            result.map_err(|e| anyhow::anyhow!("{e}"))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
