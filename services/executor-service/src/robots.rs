//! The executor's side of the robots: who is alive, one command per robot at a time
//! (central planning, §6.4.1), outcomes routed back by command id, and the work queued
//! per robot for the planner's cost.

use skillmesh_bus::{AliveSet, Bus};
use skillmesh_proto::keys;
use skillmesh_proto::robot::{
    CancelRequest, CommandEvent, CommandReply, CommandRequest, CommandState,
};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::oneshot;
use uuid::Uuid;

/// Outcome names the executor itself produces when a robot cannot report one.
pub const ROBOT_LOST: &str = "robot_lost";
pub const DEADLINE_MISSED: &str = "deadline_missed";
pub const REJECTED: &str = "rejected";

#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub outcome: String,
    pub message: Option<String>,
}

impl Outcome {
    fn new(outcome: &str, message: impl Into<String>) -> Self {
        Outcome {
            outcome: outcome.into(),
            message: Some(message.into()),
        }
    }
    /// Whether the executor made this outcome up because the robot could not answer.
    pub fn is_fault(&self) -> bool {
        matches!(
            self.outcome.as_str(),
            ROBOT_LOST | DEADLINE_MISSED | REJECTED
        )
    }
}

#[derive(Default)]
struct Shared {
    waiters: HashMap<Uuid, oneshot::Sender<Outcome>>,
    locks: HashMap<String, Arc<tokio::sync::Mutex<()>>>,
    queued: BTreeMap<String, f64>,
}

#[derive(Clone)]
pub struct RobotPool {
    bus: Bus,
    shared: Arc<Mutex<Shared>>,
    alive: AliveSet,
    _tasks: Arc<Vec<tokio::task::JoinHandle<()>>>,
}

impl RobotPool {
    pub async fn start(bus: &Bus) -> anyhow::Result<RobotPool> {
        let shared = Arc::new(Mutex::new(Shared::default()));
        let alive = AliveSet::follow(bus, keys::ROBOT_ALIVE_ANY, |key, up| {
            if let Some(robot) = keys::robot_id_of(key) {
                if up {
                    tracing::info!(robot, "robot adapter alive");
                } else {
                    tracing::warn!(robot, "robot adapter lost its liveliness token");
                }
            }
        })
        .await?;
        let outcomes = bus
            .subscribe::<CommandEvent>(keys::ROBOT_OUTCOME_ANY)
            .await?;
        let s = shared.clone();
        let t2 = tokio::spawn(async move {
            while let Some(incoming) = outcomes.recv().await {
                let Ok(ev) = incoming.msg else { continue };
                if let CommandState::Done { outcome, message } = ev.state {
                    if let Some(tx) = s.lock().unwrap().waiters.remove(&ev.command_id) {
                        let _ = tx.send(Outcome { outcome, message });
                    }
                }
            }
        });
        Ok(RobotPool {
            bus: bus.clone(),
            shared,
            alive,
            _tasks: Arc::new(vec![t2]),
        })
    }

    pub fn is_alive(&self, robot: &str) -> bool {
        self.alive.contains(&keys::robot_alive(robot))
    }

    pub fn alive(&self) -> BTreeSet<String> {
        self.alive
            .keys()
            .iter()
            .filter_map(|k| keys::robot_id_of(k))
            .map(str::to_string)
            .collect()
    }

    /// Estimated seconds of work queued or running per robot.
    pub fn queued(&self) -> BTreeMap<String, f64> {
        self.shared
            .lock()
            .unwrap()
            .queued
            .iter()
            .filter(|(_, s)| **s > 1e-9)
            .map(|(k, v)| (k.clone(), *v))
            .collect()
    }

    fn robot_lock(&self, robot: &str) -> Arc<tokio::sync::Mutex<()>> {
        self.shared
            .lock()
            .unwrap()
            .locks
            .entry(robot.to_string())
            .or_default()
            .clone()
    }

    fn add_queued(&self, robot: &str, s: f64) {
        *self
            .shared
            .lock()
            .unwrap()
            .queued
            .entry(robot.to_string())
            .or_default() += s;
    }

    /// Asks the robot's adapter to stop `command_id` (its end still arrives as the
    /// command's outcome, `cancelled` unless it had already finished).
    pub async fn cancel(
        &self,
        robot: &str,
        command_id: uuid::Uuid,
        reason: &str,
    ) -> Result<CommandReply, skillmesh_bus::BusError> {
        let req = CancelRequest {
            robot: robot.to_string(),
            command_id,
            reason: Some(reason.to_string()),
        };
        self.bus
            .query::<_, CommandReply>(&keys::robot_cancel(robot), &req, Duration::from_secs(2))
            .await
    }

    /// [`RobotPool::cancel`] in the background, logging how it went (the command's end
    /// arrives as its outcome either way).
    pub fn stop(&self, robot: &str, command_id: uuid::Uuid, reason: &'static str) {
        let (pool, robot) = (self.clone(), robot.to_string());
        tokio::spawn(async move {
            match pool.cancel(&robot, command_id, reason).await {
                Ok(r) => {
                    tracing::info!(robot = %robot, command = %command_id, state = ?r.state, "asked the robot to stop: {reason}")
                }
                Err(e) => {
                    tracing::warn!(robot = %robot, command = %command_id, "could not stop the command ({reason}): {e}")
                }
            }
        });
    }

    /// Runs one command to its end: waits for the robot's turn, sends it, waits for the
    /// outcome. A command id already known to the adapter is never executed again — this
    /// is also how in-flight commands are recovered after an executor restart.
    /// `on_sent` is called once the adapter accepted the command (the node is running).
    pub async fn execute(
        &self,
        req: CommandRequest,
        estimate_s: f64,
        deadline: Duration,
        on_sent: impl FnOnce(),
    ) -> Outcome {
        let robot = req.robot.clone();
        self.add_queued(&robot, estimate_s);
        let lock = self.robot_lock(&robot);
        let outcome = {
            let _turn = lock.lock().await;
            self.execute_now(&req, deadline, on_sent).await
        };
        self.add_queued(&robot, -estimate_s);
        outcome
    }

    async fn execute_now(
        &self,
        req: &CommandRequest,
        deadline: Duration,
        on_sent: impl FnOnce(),
    ) -> Outcome {
        let robot = req.robot.as_str();
        let (tx, mut rx) = oneshot::channel();
        self.shared
            .lock()
            .unwrap()
            .waiters
            .insert(req.command_id, tx);
        let cleanup = |pool: &RobotPool| {
            pool.shared.lock().unwrap().waiters.remove(&req.command_id);
        };
        let start = tokio::time::Instant::now();
        // Send (retrying while the robot is busy with a command we do not know of).
        let mut on_sent = Some(on_sent);
        loop {
            if !self.is_alive(robot) && start.elapsed() > Duration::from_millis(500) {
                cleanup(self);
                return Outcome::new(ROBOT_LOST, format!("{robot} is not on the bus"));
            }
            match self
                .bus
                .query::<_, CommandReply>(&keys::robot_command(robot), req, Duration::from_secs(2))
                .await
            {
                Ok(reply) => match reply.state {
                    CommandState::Done { outcome, message } => {
                        cleanup(self);
                        if let Some(f) = on_sent.take() {
                            f();
                        }
                        return Outcome { outcome, message };
                    }
                    CommandState::Running { .. } => break,
                    CommandState::Rejected { reason }
                        if reason.contains("busy") && start.elapsed() < deadline =>
                    {
                        tokio::time::sleep(Duration::from_millis(50)).await;
                    }
                    CommandState::Rejected { reason } => {
                        cleanup(self);
                        return Outcome::new(
                            REJECTED,
                            format!("{robot} refused the command: {reason}"),
                        );
                    }
                },
                Err(e) if start.elapsed() < Duration::from_secs(4) => {
                    tracing::warn!(robot, "command not accepted yet: {e}");
                    tokio::time::sleep(Duration::from_millis(100)).await;
                }
                Err(e) => {
                    cleanup(self);
                    return Outcome::new(
                        ROBOT_LOST,
                        format!("{robot} did not take the command: {e}"),
                    );
                }
            }
        }
        if let Some(f) = on_sent.take() {
            f();
        }
        // Wait for the outcome; watch liveliness; poll the command state now and then in
        // case an outcome sample was missed.
        let mut last_poll = tokio::time::Instant::now();
        loop {
            tokio::select! {
                got = &mut rx => {
                    if let Ok(o) = got { return o; }
                    return Outcome::new(ROBOT_LOST, "outcome channel closed");
                }
                _ = tokio::time::sleep(Duration::from_millis(50)) => {}
            }
            if !self.is_alive(robot) {
                cleanup(self);
                return Outcome::new(
                    ROBOT_LOST,
                    format!("{robot} lost its liveliness token while executing"),
                );
            }
            if start.elapsed() > deadline {
                cleanup(self);
                // Nobody waits for this command any more: stop the robot doing it.
                self.stop(robot, req.command_id, "it missed its deadline");
                return Outcome::new(
                    DEADLINE_MISSED,
                    format!(
                        "{robot} did not finish within {:.1} s",
                        deadline.as_secs_f64()
                    ),
                );
            }
            if last_poll.elapsed() > Duration::from_secs(2) {
                last_poll = tokio::time::Instant::now();
                if let Ok(CommandReply {
                    state: CommandState::Done { outcome, message },
                    ..
                }) = self
                    .bus
                    .query::<_, CommandReply>(
                        &keys::robot_command(robot),
                        req,
                        Duration::from_secs(1),
                    )
                    .await
                {
                    cleanup(self);
                    return Outcome { outcome, message };
                }
            }
        }
    }
}
