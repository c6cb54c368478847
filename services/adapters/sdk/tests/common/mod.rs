//! Shared test fixtures: a loopback mesh and a small driver whose behaviour the tests
//! can steer through action inputs.
#![allow(dead_code)]

use serde_json::json;
use skillmesh_adapter_sdk::{outcomes, Execution, Outcome, RobotCtx, RobotDriver};
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig, Subscription};
use skillmesh_proto::robot::{CommandRequest, RobotAction};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;
use uuid::Uuid;

pub const WAIT: Duration = Duration::from_secs(5);

/// A router and two clients: one for the adapter, one for the test's own requests.
pub async fn mesh() -> (Bus, Bus, Bus) {
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let a = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    let b = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    (router, a, b)
}

pub async fn close(buses: impl IntoIterator<Item = Bus>) {
    for b in buses {
        b.close().await;
    }
}

/// Test driver: `grab` refuses objects heavier than the robot's `max_payload`;
/// an action runs for `inputs.ms` milliseconds (default 50) in 5 progress steps;
/// `move` ends at its location; every action is estimated at `2 s` plus 1 s per
/// metre when the site knows both places.
#[derive(Default)]
pub struct TestDriver {
    pub executions: Arc<AtomicUsize>,
}

impl RobotDriver for TestDriver {
    async fn check(&self, robot: &RobotCtx, action: &RobotAction) -> Result<(), String> {
        if action.skill == "grab" {
            let object = action
                .inputs
                .get("object")
                .and_then(|v| v.as_str())
                .unwrap_or("");
            let weight = action
                .objects
                .get(object)
                .and_then(|p| p.get("weight"))
                .and_then(|w| w.as_f64())
                .unwrap_or(0.0);
            let limit = robot.robot.number("max_payload").unwrap_or(f64::INFINITY);
            if weight > limit {
                return Err(format!(
                    "{object} weighs {weight} g, {} carries {limit} g",
                    robot.robot.id
                ));
            }
        }
        Ok(())
    }

    async fn estimate(
        &self,
        robot: &RobotCtx,
        from: &str,
        actions: &[RobotAction],
    ) -> Result<f64, String> {
        let mut at = from.to_string();
        let mut total = 0.0;
        for a in actions {
            total += 2.0 + robot.site.distance(&at, &a.location).unwrap_or(0.0);
            at = a.location.clone();
        }
        Ok(total)
    }

    async fn execute(
        &self,
        _robot: &RobotCtx,
        command: &CommandRequest,
        run: Execution,
    ) -> Outcome {
        self.executions.fetch_add(1, Ordering::SeqCst);
        let ms = command
            .action
            .inputs
            .get("ms")
            .and_then(|v| v.as_u64())
            .unwrap_or(50);
        for step in 1..=5 {
            if !run.sleep(Duration::from_millis(ms / 5)).await {
                return Outcome::failed(outcomes::ERROR, "aborted");
            }
            run.progress(step as f64 / 5.0);
        }
        let out = Outcome::success();
        if command.action.skill == "move" {
            out.at(command.action.location.clone())
        } else {
            out
        }
    }
}

pub fn action(skill: &str, location: &str) -> RobotAction {
    RobotAction {
        skill: skill.into(),
        location: location.into(),
        inputs: BTreeMap::new(),
        objects: BTreeMap::new(),
    }
}

pub fn slow(mut a: RobotAction, ms: u64) -> RobotAction {
    a.inputs.insert("ms".into(), json!(ms));
    a
}

pub fn command(robot: &str, action: RobotAction) -> CommandRequest {
    CommandRequest {
        command_id: Uuid::new_v4(),
        robot: robot.into(),
        job_id: Uuid::new_v4(),
        node_id: "n1".into(),
        action,
    }
}

/// The next decoded sample within `WAIT`.
pub async fn next<T: serde::de::DeserializeOwned>(sub: &Subscription<T>) -> T {
    tokio::time::timeout(WAIT, sub.recv())
        .await
        .expect("a sample in time")
        .expect("session open")
        .msg
        .expect("well-formed")
}

/// Polls `cond` until it holds or `WAIT` passes.
pub async fn eventually<F, Fut>(what: &str, mut cond: F)
where
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = bool>,
{
    let start = std::time::Instant::now();
    while start.elapsed() < WAIT {
        if cond().await {
            return;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    panic!("timed out waiting for: {what}");
}
