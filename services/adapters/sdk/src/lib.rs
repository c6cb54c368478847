//! skillmesh-adapter-sdk: the robot adapter SDK (thesis §6.4.2, Fig. 68).
//!
//! A robot type implements [`RobotDriver`] — "can you do this?", "how long?", "do it" —
//! and the SDK does all bus work for every robot it serves: one liveliness token per
//! robot (`skillmesh/robot/{id}/alive`), the queryables `check`, `estimate`, `command`,
//! `state`, `inject` and `log`, progress and outcome events, state events, the
//! adapter-process token, one command at a time per robot, idempotent command ids,
//! failure injection and graceful shutdown. [`kb`] finds the robots of a type in the
//! knowledge base and follows its change events, so robots added at run time are
//! served without a restart.
//!
//! ```text
//! struct Conveyor;
//! impl RobotDriver for Conveyor {
//!     async fn check(&self, r: &RobotCtx, a: &RobotAction) -> Result<(), String> { ... }
//!     async fn estimate(&self, r: &RobotCtx, from: &str, a: &[RobotAction]) -> Result<f64, String> { ... }
//!     async fn execute(&self, r: &RobotCtx, c: &CommandRequest, run: Execution) -> Outcome { ... }
//! }
//! let adapter = Adapter::start(bus, AdapterConfig::new("Conveyor"), Conveyor).await?;
//! follow_kb(&adapter, "Conveyor", Duration::from_secs(3), shutdown).await?; // until shutdown
//! adapter.shutdown().await;                                                 // graceful
//! ```
//!
//! A shutdown signal is any `Future<Output = ()>`; [`CancellationToken`] is re-exported
//! for callers that want one (`token.cancelled_owned()`).

mod adapter;
mod driver;
mod failure;
pub mod fake_kb;
pub mod kb;
mod robot;

pub use adapter::{Adapter, AdapterConfig, AdapterError, FailureRule};
pub use driver::{outcomes, Execution, Outcome, RobotCtx, RobotDriver};
pub use failure::FailurePlan;
pub use kb::{follow_kb, KbClient, KbError};
pub use robot::{number, Point, RobotInfo, Site, UNKNOWN_LOCATION};
pub use tokio_util::sync::CancellationToken;
