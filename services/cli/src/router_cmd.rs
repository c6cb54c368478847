//! `skillmesh router`: a Zenoh router in its own process — what `zenohd` is to a factory
//! host, without its plugins. Takes a standard Zenoh config file (ACL, user/password,
//! TLS, connections to other hosts' routers), or just endpoints.

use crate::args::{init_logging, shutdown_signal};
use clap::Args;
use skillmesh_bus::{Bus, BusConfig};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args, Clone, Debug)]
pub struct RouterArgs {
    /// A Zenoh config file (mode router); wins over --listen/--connect.
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    pub listen: String,
    /// Other hosts' routers to connect to (repeatable).
    #[arg(long)]
    pub connect: Vec<String>,
}

pub async fn run(a: RouterArgs) -> anyhow::Result<ExitCode> {
    init_logging();
    let mut cfg = BusConfig::router(&a.listen);
    cfg.connect = a.connect.clone();
    cfg.config_file = a.config.clone();
    let bus = Bus::open(&cfg).await?;
    tracing::info!(listen = %a.listen, config = ?a.config, "router running");
    eprintln!(
        "skillmesh router ready ({})",
        a.config
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or(a.listen.clone())
    );
    shutdown_signal().await;
    bus.close().await;
    Ok(ExitCode::SUCCESS)
}
