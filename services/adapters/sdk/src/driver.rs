//! The interface a robot type implements; the SDK does everything else.

use crate::robot::{RobotInfo, Site};
use skillmesh_proto::robot::{CommandRequest, RobotAction};
use std::future::Future;
use std::sync::Arc;
use tokio::sync::mpsc;
use tokio_util::sync::CancellationToken;

/// Outcome names the task models use for robot-node transitions (§6.4.3).
pub mod outcomes {
    pub const SUCCESS: &str = "success";
    pub const NAVIGATION_ERROR: &str = "navigation_error";
    pub const ERROR: &str = "error";
    /// Stopped on request (`.../cancel`, e.g. its job was cancelled).
    pub const CANCELLED: &str = "cancelled";
}

/// What a driver sees of a robot when asked something: a snapshot of the robot
/// (with its current location) and of the site.
#[derive(Clone, Debug)]
pub struct RobotCtx {
    pub robot: RobotInfo,
    pub site: Arc<Site>,
}

/// How a command ended: the transition to take, and where the robot is now.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub outcome: String,
    pub message: Option<String>,
    /// The robot's new location, when the command moved it.
    pub location: Option<String>,
}

impl Outcome {
    pub fn success() -> Self {
        Self {
            outcome: outcomes::SUCCESS.into(),
            message: None,
            location: None,
        }
    }
    pub fn failed(outcome: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            outcome: outcome.into(),
            message: Some(message.into()),
            location: None,
        }
    }
    pub fn at(mut self, location: impl Into<String>) -> Self {
        self.location = Some(location.into());
        self
    }
    pub fn with_message(mut self, message: impl Into<String>) -> Self {
        self.message = Some(message.into());
        self
    }
}

/// Handed to a running command: report progress, notice an abort.
pub struct Execution {
    progress: mpsc::UnboundedSender<f64>,
    cancel: CancellationToken,
}

impl Execution {
    pub(crate) fn new(progress: mpsc::UnboundedSender<f64>, cancel: CancellationToken) -> Self {
        Self { progress, cancel }
    }

    /// Reports progress in 0..1; the SDK publishes it as a `Running` event.
    pub fn progress(&self, fraction: f64) {
        let _ = self.progress.send(fraction.clamp(0.0, 1.0));
    }

    /// True once the adapter shuts down or the robot is removed: stop and return an outcome.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.is_cancelled()
    }

    /// Completes when the command should be aborted.
    pub async fn cancelled(&self) {
        self.cancel.cancelled().await
    }

    /// Sleeps for `d`, or returns `false` early when aborted.
    pub async fn sleep(&self, d: std::time::Duration) -> bool {
        tokio::select! {
            _ = tokio::time::sleep(d) => true,
            _ = self.cancel.cancelled() => false,
        }
    }
}

/// One robot type. The SDK has already checked, before calling `check` or `execute`,
/// that the robot is in service, has the skill, and may use it at the action's location
/// (when the robot's skillset is known). Messages in `Err` are told to the worker.
pub trait RobotDriver: Send + Sync + 'static {
    /// "Can you do this action with these parameters here?" — `Err(reason)` if not.
    fn check(
        &self,
        robot: &RobotCtx,
        action: &RobotAction,
    ) -> impl Future<Output = Result<(), String>> + Send;

    /// Nominal seconds (not scaled by any simulation speed) the actions take one after
    /// the other, starting at `from_location`.
    fn estimate(
        &self,
        robot: &RobotCtx,
        from_location: &str,
        actions: &[RobotAction],
    ) -> impl Future<Output = Result<f64, String>> + Send;

    /// Runs the command to its end; report progress through `run`, and return early
    /// with an outcome when `run` is cancelled.
    fn execute(
        &self,
        robot: &RobotCtx,
        command: &CommandRequest,
        run: Execution,
    ) -> impl Future<Output = Outcome> + Send;

    /// Runs a command whose outcome was decided by failure injection. The default ends
    /// at once without moving the robot; a simulator may spend some time first.
    fn fail(
        &self,
        _robot: &RobotCtx,
        _command: &CommandRequest,
        outcome: String,
        _run: Execution,
    ) -> impl Future<Output = Outcome> + Send {
        async move { Outcome::failed(outcome, "injected failure") }
    }

    /// Called when a robot starts or stops being served (drivers with per-robot state).
    fn robot_added(&self, _robot: &RobotInfo) {}
    fn robot_removed(&self, _id: &str) {}
}
