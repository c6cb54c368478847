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
    /// The live web dashboard for a shift lead (reads the bus; serves one page over HTTP).
    Dashboard {
        #[arg(long, default_value = "127.0.0.1:8080")]
        listen_http: std::net::SocketAddr,
        /// Task library the job graphs are drawn from.
        #[arg(long, default_value = "tasks/mrk40")]
        tasks: PathBuf,
        /// Offer no pause/resume/cancel.
        #[arg(long)]
        read_only: bool,
        /// Require `Authorization: Bearer TOKEN` (or `?token=TOKEN` once).
        #[arg(long, env = "SKILLMESH_DASHBOARD_TOKEN")]
        http_token: Option<String>,
        /// Require HTTP basic auth, USER:PASSWORD.
        #[arg(long, env = "SKILLMESH_DASHBOARD_BASIC", conflicts_with = "http_token")]
        http_basic: Option<String>,
        /// If --listen-http is taken, listen on a free port (the URL is in the log and the
        /// service info).
        #[arg(long)]
        any_free_port: bool,
        #[command(flatten)]
        bus: ServiceBusArgs,
    },
    /// The VDA 5050 adapter: master control of the KB's AGVs/AMRs over MQTT.
    Vda5050 {
        /// A VdaConfig (JSON; see services/adapters/vda5050/README.md). Without it the
        /// defaults hold (broker mqtt://127.0.0.1:1883, robot type Vda5050Vehicle).
        #[arg(long)]
        config: Option<PathBuf>,
        /// `mqtt://host:port` of the vehicles without a `vda_broker` in the KB; wins over
        /// the config's `broker`.
        #[arg(long, env = "SKILLMESH_VDA_BROKER")]
        broker: Option<String>,
        /// The KB concept whose robots are served; wins over the config's `robot_type`.
        #[arg(long = "type")]
        robot_type: Option<String>,
        #[command(flatten)]
        bus: ServiceBusArgs,
    },
}

/// The adapter's configuration from `--config` (or the defaults), then the flags, then
/// `SKILLMESH_INSTANCE` for the instance name when the file names none.
pub fn vda_config(
    config: Option<&std::path::Path>,
    broker: Option<&str>,
    robot_type: Option<&str>,
) -> anyhow::Result<skillmesh_vda5050::VdaConfig> {
    let mut cfg = match config {
        Some(path) => skillmesh_vda5050::VdaConfig::load(path)?,
        None => skillmesh_vda5050::VdaConfig::default(),
    };
    if let Some(b) = broker {
        cfg.broker = b.to_string();
    }
    if let Some(t) = robot_type {
        cfg.robot_type = t.to_string();
    }
    if cfg.instance.is_none() {
        cfg.instance = std::env::var("SKILLMESH_INSTANCE")
            .ok()
            .filter(|i| !i.trim().is_empty());
    }
    cfg.validate().map_err(|e| match config {
        Some(p) => anyhow::anyhow!("{e} (config {}, flags)", p.display()),
        None => e,
    })?;
    Ok(cfg)
}

pub async fn run(args: ServiceArgs) -> anyhow::Result<ExitCode> {
    init_logging();
    match args.service {
        Service::Kb { kb, state_dir, bus } => {
            let bus_cfg = bus.config();
            let bus = Bus::open(&bus_cfg).await?;
            let _span = tracing::info_span!("kb_service", kb = %kb.display()).entered();
            let result = skillmesh_kb_service::run(
                skillmesh_kb_service::KbServiceConfig {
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
            let cfg = skillmesh_executor_service::ExecutorConfig {
                state_dir,
                compaction: skillmesh_executor_service::commit::Compaction {
                    min_bytes: journal_compact_mib << 20,
                    keep_finished: keep_finished_jobs,
                },
                ..Default::default()
            };
            let result = skillmesh_executor_service::run(cfg, bus.clone(), shutdown_signal()).await;
            bus.close().await;
            result?;
        }
        Service::Nlu { tasks, bus } => {
            let bus = Bus::open(&bus.config()).await?;
            let result = skillmesh_nlu_service::run(
                skillmesh_nlu_service::NluConfig { tasks_dir: tasks },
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
            let cfg = skillmesh_planner_service::PlannerConfig {
                tasks_dir: tasks,
                cost,
                robot_deadline: std::time::Duration::from_secs(1),
            };
            let result = skillmesh_planner_service::run(cfg, bus.clone(), shutdown_signal()).await;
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
        Service::Dashboard {
            listen_http,
            tasks,
            read_only,
            http_token,
            http_basic,
            any_free_port,
            bus,
        } => {
            let auth = match (http_token, http_basic) {
                (Some(t), _) => Some(skillmesh_dashboard_service::HttpAuth::Token(t)),
                (None, Some(b)) => Some(skillmesh_dashboard_service::HttpAuth::basic(&b)?),
                (None, None) => None,
            };
            let bus = Bus::open(&bus.config()).await?;
            let cfg = skillmesh_dashboard_service::DashboardConfig {
                listen_http,
                tasks_dir: tasks,
                allow_control: !read_only,
                auth,
                fallback_to_free_port: any_free_port,
                ..Default::default()
            };
            let result =
                skillmesh_dashboard_service::run(cfg, bus.clone(), shutdown_signal()).await;
            bus.close().await;
            result?;
        }
        Service::Vda5050 {
            config,
            broker,
            robot_type,
            bus,
        } => {
            // Refuse a bad config before joining the bus.
            let cfg = vda_config(config.as_deref(), broker.as_deref(), robot_type.as_deref())?;
            let bus = Bus::open(&bus.config()).await?;
            use tracing::Instrument;
            let span = tracing::info_span!("vda5050", robot_type = %cfg.robot_type);
            tracing::info!(parent: &span, broker = %cfg.broker, "VDA 5050 master control starting");
            let result = skillmesh_vda5050::run(cfg, bus.clone(), shutdown_signal())
                .instrument(span)
                .await;
            bus.close().await;
            result?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vda_flags_win_over_the_config_file() {
        let dir = std::env::temp_dir().join(format!("skillmesh-vda-cfg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("vda5050.json");
        std::fs::write(
            &file,
            r#"{"broker": "mqtt://fleet:1883", "robot_type": "FleetAmr", "instance": "hall-2"}"#,
        )
        .unwrap();
        let c = vda_config(Some(&file), None, None).unwrap();
        assert_eq!(
            (
                c.broker.as_str(),
                c.robot_type.as_str(),
                c.instance.as_deref()
            ),
            ("mqtt://fleet:1883", "FleetAmr", Some("hall-2"))
        );
        let c = vda_config(
            Some(&file),
            Some("mqtt://10.0.0.9:1884"),
            Some("Vda5050Vehicle"),
        )
        .unwrap();
        assert_eq!(
            (c.broker.as_str(), c.robot_type.as_str()),
            ("mqtt://10.0.0.9:1884", "Vda5050Vehicle")
        );
        let e = vda_config(Some(&file), Some("mqtts://x"), None).unwrap_err();
        assert!(e.to_string().contains("broker"), "{e}");
        std::fs::write(&file, r#"{"brokr": "mqtt://fleet:1883"}"#).unwrap();
        let e = vda_config(Some(&file), None, None).unwrap_err();
        assert!(e.to_string().contains("brokr"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
