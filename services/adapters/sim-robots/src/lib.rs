//! skillmesh-sim-robots: simulated adapters for every robot type of the KB (MRK4.0:
//! MobiPick, YuMi, Mavic2, Sawyer, KukaArm, MiRToolbox, BaxterMobile; and the study's
//! robots). One [`SimDriver`] serves any type: its behaviour comes from the robots'
//! KB properties (see [`props`]), so a new robot type needs data, not code.

pub mod config;
pub mod driver;
pub mod props;

pub use config::{SimClock, SimConfig, SimDefaults};
pub use driver::{SimDriver, Step};
/// What `SimConfig::robots` and `SimConfig::site` are made of.
pub use skillmesh_adapter_sdk::{Point, RobotInfo, Site};

use skillmesh_adapter_sdk::{follow_kb, Adapter, AdapterConfig, AdapterError, KbError};
use skillmesh_bus::Bus;
use std::future::Future;
use std::time::Duration;

#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error("sim config: {0}")]
    Config(String),
    #[error(transparent)]
    Adapter(#[from] AdapterError),
    #[error(transparent)]
    Kb(#[from] KbError),
}

/// Joins the bus as the simulated adapter of `config.robot_type` without serving any
/// robot yet (tests and tools that add robots themselves).
pub async fn start(config: &SimConfig, bus: Bus) -> Result<Adapter<SimDriver>, SimError> {
    if config.robot_type.trim().is_empty() {
        return Err(SimError::Config("`robot_type` is empty".into()));
    }
    if config.sim_speed.is_nan() || config.sim_speed < 0.0 {
        return Err(SimError::Config(format!(
            "`sim_speed` must be ≥ 0 (0 or infinity: no waiting), got {}",
            config.sim_speed
        )));
    }
    let mut ac = AdapterConfig::new(&config.robot_type);
    if let Some(i) = &config.instance {
        ac.instance = i.clone();
    }
    ac.seed = config.seed;
    ac.failures = config.failures.clone();
    ac.shutdown_grace = Duration::from_millis(config.shutdown_grace_ms);
    let driver = SimDriver::new(
        SimClock {
            sim_speed: config.sim_speed,
        },
        config.defaults.clone(),
    );
    Ok(Adapter::start(bus, ac, driver).await?)
}

/// Serves every robot of `config.robot_type` in the KB (or `config.robots` when given)
/// until `shutdown` completes, following KB changes; then shuts down gracefully.
pub async fn run(
    config: SimConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()> + Send,
) -> Result<(), SimError> {
    let adapter = start(&config, bus).await?;
    let result = if config.robots.is_empty() {
        follow_kb(&adapter, &config.robot_type, config.kb_deadline(), shutdown)
            .await
            .map_err(SimError::from)
    } else {
        adapter.set_site(config.site.clone());
        let mut added = Ok(());
        for r in &config.robots {
            if let Err(e) = adapter.add_robot(r.clone()).await {
                added = Err(SimError::from(e));
                break;
            }
        }
        if added.is_ok() {
            shutdown.await;
        }
        added
    };
    adapter.shutdown().await;
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The CLI spawns `run` on a multi-thread runtime: its future must be `Send`.
    #[allow(dead_code)]
    fn run_is_send(bus: Bus) {
        fn send<T: Send>(_: T) {}
        send(run(SimConfig::new("MobiPick"), bus, async {}));
    }
}
