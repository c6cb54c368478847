//! Arguments shared by every command that joins the bus.

use clap::Args;
use skillmesh_bus::{Bus, BusConfig, Mode};
use std::path::PathBuf;

/// How a client command reaches the mesh.
#[derive(Args, Clone, Debug)]
pub struct ClientArgs {
    /// Router endpoint of the running mesh.
    #[arg(
        long,
        env = "SKILLMESH_CONNECT",
        default_value = "tcp/127.0.0.1:7447",
        global = true
    )]
    pub connect: String,
    /// A Zenoh config file (TLS, user/password, namespace); wins over --connect.
    #[arg(long, env = "SKILLMESH_ZENOH_CONFIG", global = true)]
    pub zenoh_config: Option<PathBuf>,
}

impl ClientArgs {
    pub async fn open(&self) -> anyhow::Result<Bus> {
        let mut cfg = BusConfig::client(&self.connect).with_connect_timeout(3000);
        cfg.config_file = self.zenoh_config.clone();
        Ok(Bus::open(&cfg).await?)
    }
}

/// How a service process joins the bus: as a client of a router (`--connect`, the
/// deployed shape), or as a router itself listening on `--listen` (standalone).
#[derive(Args, Clone, Debug)]
pub struct ServiceBusArgs {
    #[arg(long, env = "SKILLMESH_CONNECT")]
    pub connect: Option<String>,
    #[arg(long)]
    pub listen: Option<String>,
    #[arg(long, env = "SKILLMESH_ZENOH_CONFIG")]
    pub zenoh_config: Option<PathBuf>,
}

impl ServiceBusArgs {
    pub fn config(&self) -> BusConfig {
        let mut cfg = match (&self.listen, &self.connect) {
            (Some(listen), connect) => {
                let mut c = BusConfig::router(listen);
                c.connect = connect.iter().cloned().collect();
                c
            }
            (None, Some(connect)) => BusConfig::client(connect),
            (None, None) => BusConfig::client(skillmesh_bus::DEFAULT_ENDPOINT),
        };
        if cfg.mode == Mode::Router && cfg.connect.is_empty() {
            cfg.connect = Vec::new();
        }
        cfg.config_file = self.zenoh_config.clone();
        cfg
    }
}

/// Logs to stderr through `tracing`; `SKILLMESH_LOG` sets the filter (default `info`),
/// `SKILLMESH_LOG_FORMAT=json` gives one JSON object per line for log collectors.
pub fn init_logging() {
    use tracing_subscriber::EnvFilter;
    let filter = EnvFilter::try_from_env("SKILLMESH_LOG")
        .unwrap_or_else(|_| EnvFilter::new("info,zenoh=warn"));
    let json = std::env::var("SKILLMESH_LOG_FORMAT").is_ok_and(|f| f == "json");
    use std::io::IsTerminal;
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal());
    if json {
        let _ = builder.json().try_init();
    } else {
        let _ = builder.try_init();
    }
}

/// Resolves when the process is asked to stop (Ctrl-C or SIGTERM).
pub async fn shutdown_signal() {
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        .expect("SIGTERM handler");
    tokio::select! {
        _ = tokio::signal::ctrl_c() => {}
        _ = term.recv() => {}
    }
}
