//! The adapter: serves every robot of one type on the bus through a [`RobotDriver`].

use crate::driver::{outcomes, Execution, Outcome, RobotCtx, RobotDriver};
use crate::failure::FailurePlan;
use crate::robot::{RobotInfo, Site};
use serde::{Deserialize, Serialize};
use skillmesh_bus::zenoh::liveliness::LivelinessToken;
use skillmesh_bus::{Bus, BusError, Served};
use skillmesh_proto::keys;
use skillmesh_proto::robot::{
    AssessEstimate, AssessReply, AssessRequest, CancelRequest, CheckReply, CheckRequest,
    CommandEvent, CommandLog, CommandReply, CommandRequest, CommandState, EstimateReply,
    EstimateRequest, InjectFailure, InjectReply, RobotAction, RobotState,
};
use skillmesh_proto::{Empty, ErrorCode, ErrorReply};
use std::collections::{BTreeMap, HashMap};
use std::future::Future;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, RwLock, Weak};
use std::time::Duration;
use tokio::sync::mpsc;
use tokio::task::AbortHandle;
use tokio_util::sync::CancellationToken;
use tokio_util::task::TaskTracker;
use tracing::Instrument;
use uuid::Uuid;

/// A failure planned from configuration: for one robot, or every robot when `robot` is absent.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FailureRule {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    #[serde(flatten)]
    pub inject: InjectFailure,
}

#[derive(Clone, Debug)]
pub struct AdapterConfig {
    /// The robot concept served (`MobiPick`...); names the adapter token.
    pub robot_type: String,
    /// Names this adapter process in `skillmesh/adapter/{type}/{instance}`.
    pub instance: String,
    /// Seed of the probabilistic failure injection.
    pub seed: u64,
    pub failures: Vec<FailureRule>,
    /// How long shutdown lets running commands finish before aborting them.
    pub shutdown_grace: Duration,
}

impl AdapterConfig {
    pub fn new(robot_type: impl Into<String>) -> Self {
        let uid = Uuid::new_v4().simple().to_string();
        Self {
            robot_type: robot_type.into(),
            instance: uid[..8].to_string(),
            seed: 0,
            failures: Vec::new(),
            shutdown_grace: Duration::from_secs(2),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum AdapterError {
    #[error(transparent)]
    Bus(#[from] BusError),
    #[error("robot `{0}` is already served by this adapter")]
    DuplicateRobot(String),
    #[error("the adapter is shutting down")]
    ShuttingDown,
    #[error("failure rule #{index} (robot {robot:?}): {error}")]
    BadFailureRule {
        index: usize,
        robot: Option<String>,
        error: ErrorReply,
    },
}

/// Serves robots of one type. Cheap to clone; every clone is the same adapter.
pub struct Adapter<D: RobotDriver> {
    inner: Arc<Inner<D>>,
}

impl<D: RobotDriver> Clone for Adapter<D> {
    fn clone(&self) -> Self {
        Self {
            inner: self.inner.clone(),
        }
    }
}

struct Inner<D> {
    bus: Bus,
    config: AdapterConfig,
    driver: Arc<D>,
    robots: Mutex<BTreeMap<String, Arc<RobotEntry>>>,
    site: RwLock<Arc<Site>>,
    closing: AtomicBool,
    abort: CancellationToken,
    tracker: TaskTracker,
    token: tokio::sync::Mutex<Option<LivelinessToken>>,
}

struct RobotEntry {
    id: String,
    data: Mutex<RobotData>,
    /// Serialises command admission, so a duplicate id waits for the first's verdict.
    admission: tokio::sync::Mutex<()>,
    serving: Mutex<Vec<Served>>,
    token: tokio::sync::Mutex<Option<LivelinessToken>>,
    /// Cancelled when the robot is removed or the adapter shuts down.
    cancel: CancellationToken,
}

struct RobotData {
    info: RobotInfo,
    current: Option<Uuid>,
    commands: HashMap<Uuid, CommandState>,
    log: Vec<Uuid>,
    failures: FailurePlan,
    task: Option<AbortHandle>,
    /// The running command's own cancellation (a child of the robot's), and why it was
    /// cancelled once someone asked.
    stop: Option<(Uuid, CancellationToken, Option<String>)>,
}

impl RobotData {
    fn state(&self) -> RobotState {
        RobotState {
            robot: self.info.id.clone(),
            robot_type: self.info.robot_type.clone(),
            location: self.info.location.clone(),
            busy: self.current.is_some(),
            current_command: self.current,
            commands_executed: self.log.len() as u64,
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl<D: RobotDriver> Adapter<D> {
    /// Joins the bus as an adapter of `config.robot_type` (declares the adapter token).
    pub async fn start(bus: Bus, config: AdapterConfig, driver: D) -> Result<Self, AdapterError> {
        for (index, rule) in config.failures.iter().enumerate() {
            FailurePlan::new(0).apply(&rule.inject).map_err(|error| {
                AdapterError::BadFailureRule {
                    index,
                    robot: rule.robot.clone(),
                    error,
                }
            })?;
        }
        let token = bus
            .token(&keys::adapter_alive(&config.robot_type, &config.instance))
            .await?;
        tracing::info!(robot_type = %config.robot_type, instance = %config.instance, "adapter started");
        Ok(Self {
            inner: Arc::new(Inner {
                bus,
                config,
                driver: Arc::new(driver),
                robots: Mutex::new(BTreeMap::new()),
                site: RwLock::new(Arc::new(Site::default())),
                closing: AtomicBool::new(false),
                abort: CancellationToken::new(),
                tracker: TaskTracker::new(),
                token: tokio::sync::Mutex::new(Some(token)),
            }),
        })
    }

    pub fn bus(&self) -> &Bus {
        &self.inner.bus
    }

    pub fn config(&self) -> &AdapterConfig {
        &self.inner.config
    }

    pub fn driver(&self) -> &Arc<D> {
        &self.inner.driver
    }

    pub fn site(&self) -> Arc<Site> {
        self.inner
            .site
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Replaces the locations and zones drivers see (e.g. after a KB change).
    pub fn set_site(&self, site: Site) {
        *self.inner.site.write().unwrap_or_else(|e| e.into_inner()) = Arc::new(site);
    }

    pub fn robot_ids(&self) -> Vec<String> {
        lock(&self.inner.robots).keys().cloned().collect()
    }

    pub fn robot(&self, id: &str) -> Option<RobotInfo> {
        Some(lock(&self.inner.entry(id).ok()?.data).info.clone())
    }

    pub fn state(&self, id: &str) -> Option<RobotState> {
        Some(lock(&self.inner.entry(id).ok()?.data).state())
    }

    pub fn is_closing(&self) -> bool {
        self.inner.closing.load(Ordering::SeqCst)
    }

    /// Starts serving a robot: queryables first, then its liveliness token, so that a
    /// robot seen alive answers at once.
    pub async fn add_robot(&self, info: RobotInfo) -> Result<(), AdapterError> {
        let inner = &self.inner;
        if self.is_closing() {
            return Err(AdapterError::ShuttingDown);
        }
        let id = info.id.clone();
        let mut failures = FailurePlan::new(FailurePlan::seed_for(inner.config.seed, &id));
        for rule in &inner.config.failures {
            if rule.robot.as_deref().is_none_or(|r| r == id) {
                let _ = failures.apply(&rule.inject); // validated in `start`
            }
        }
        let entry = Arc::new(RobotEntry {
            id: id.clone(),
            data: Mutex::new(RobotData {
                info,
                current: None,
                commands: HashMap::new(),
                log: Vec::new(),
                failures,
                task: None,
                stop: None,
            }),
            admission: tokio::sync::Mutex::new(()),
            serving: Mutex::new(Vec::new()),
            token: tokio::sync::Mutex::new(None),
            cancel: inner.abort.child_token(),
        });
        {
            let mut robots = lock(&inner.robots);
            if robots.contains_key(&id) {
                return Err(AdapterError::DuplicateRobot(id));
            }
            robots.insert(id.clone(), entry.clone());
        }
        inner.driver.robot_added(&lock(&entry.data).info);
        match serve_robot(inner, &id).await {
            Ok(served) => *lock(&entry.serving) = served,
            Err(e) => {
                self.remove_robot(&id).await;
                return Err(e.into());
            }
        }
        match inner.bus.token(&keys::robot_alive(&id)).await {
            Ok(t) => *entry.token.lock().await = Some(t),
            Err(e) => {
                self.remove_robot(&id).await;
                return Err(e.into());
            }
        }
        tracing::info!(robot = %id, "serving robot");
        inner.publish_state(&entry).await;
        Ok(())
    }

    /// Stops serving a robot: its token disappears, a running command is aborted.
    pub async fn remove_robot(&self, id: &str) -> bool {
        let Some(entry) = lock(&self.inner.robots).remove(id) else {
            return false;
        };
        entry.cancel.cancel();
        if let Some(t) = entry.token.lock().await.take() {
            if let Err(e) = t.undeclare().await {
                tracing::warn!(robot = %id, "undeclaring the robot token: {e}");
            }
        }
        lock(&entry.serving).clear();
        self.inner.driver.robot_removed(id);
        tracing::info!(robot = %id, "stopped serving robot");
        true
    }

    /// Changes what the adapter knows about a robot (KB property change); publishes its
    /// state when that changed. False when the robot is not served.
    pub async fn update_robot(&self, id: &str, change: impl FnOnce(&mut RobotInfo)) -> bool {
        let Ok(entry) = self.inner.entry(id) else {
            return false;
        };
        let changed_state = {
            let mut d = lock(&entry.data);
            let before = d.state();
            change(&mut d.info);
            d.info.id = id.to_string();
            d.state() != before
        };
        if changed_state {
            self.inner.publish_state(&entry).await;
        }
        true
    }

    /// Graceful shutdown: refuse new commands, let running ones finish within the
    /// grace period, abort the rest (their outcome is still published), then undeclare
    /// every token and queryable.
    pub async fn shutdown(&self) {
        let inner = &self.inner;
        if inner.closing.swap(true, Ordering::SeqCst) {
            return;
        }
        tracing::info!(robot_type = %inner.config.robot_type, "adapter shutting down");
        inner.tracker.close();
        if tokio::time::timeout(inner.config.shutdown_grace, inner.tracker.wait())
            .await
            .is_err()
        {
            inner.abort.cancel();
            if tokio::time::timeout(Duration::from_secs(1), inner.tracker.wait())
                .await
                .is_err()
            {
                for entry in lock(&inner.robots).values() {
                    if let Some(t) = lock(&entry.data).task.take() {
                        t.abort();
                    }
                }
                let _ =
                    tokio::time::timeout(Duration::from_millis(500), inner.tracker.wait()).await;
            }
        }
        for id in self.robot_ids() {
            self.remove_robot(&id).await;
        }
        if let Some(t) = inner.token.lock().await.take() {
            let _ = t.undeclare().await;
        }
    }

    /// Runs until `shutdown` completes, then shuts down gracefully.
    pub async fn run_until(&self, shutdown: impl Future<Output = ()>) {
        shutdown.await;
        self.shutdown().await;
    }
}

/// Declares the queryables of one robot. Handlers hold the adapter weakly, so a
/// dropped adapter does not live on in its own queryables.
async fn serve_robot<D: RobotDriver>(
    inner: &Arc<Inner<D>>,
    id: &str,
) -> Result<Vec<Served>, BusError> {
    let bus = &inner.bus;
    let w = Arc::downgrade(inner);
    let mut served = Vec::new();
    macro_rules! serve {
        ($key:expr, $req:ty, $method:ident) => {{
            let w = w.clone();
            let id = id.to_string();
            served.push(
                bus.serve(&$key, move |_ctx, req: $req| {
                    let w = w.clone();
                    let id = id.clone();
                    async move { upgrade(&w)?.$method(&id, req).await }
                })
                .await?,
            );
        }};
    }
    serve!(keys::robot_check(id), CheckRequest, on_check);
    serve!(keys::robot_estimate(id), EstimateRequest, on_estimate);
    serve!(keys::robot_assess(id), AssessRequest, on_assess);
    serve!(keys::robot_cancel(id), CancelRequest, on_cancel);
    serve!(keys::robot_command(id), CommandRequest, on_command);
    serve!(keys::robot_state(id), Empty, on_state);
    serve!(keys::robot_inject(id), InjectFailure, on_inject);
    serve!(keys::robot_log(id), Empty, on_log);
    Ok(served)
}

fn upgrade<D>(w: &Weak<Inner<D>>) -> Result<Arc<Inner<D>>, ErrorReply> {
    w.upgrade()
        .ok_or_else(|| ErrorReply::new(ErrorCode::Unavailable, "the adapter has shut down"))
}

fn same_robot(id: &str, named: &str) -> Result<(), ErrorReply> {
    if named == id {
        Ok(())
    } else {
        Err(ErrorReply::invalid(format!(
            "request names robot `{named}` but was sent to robot `{id}`"
        ))
        .with_field("robot"))
    }
}

impl<D: RobotDriver> Inner<D> {
    fn entry(&self, id: &str) -> Result<Arc<RobotEntry>, ErrorReply> {
        lock(&self.robots).get(id).cloned().ok_or_else(|| {
            ErrorReply::not_found(format!("robot `{id}` is not served by this adapter"))
                .with_field("robot")
        })
    }

    fn ctx(&self, entry: &RobotEntry) -> RobotCtx {
        RobotCtx {
            robot: lock(&entry.data).info.clone(),
            site: self.site.read().unwrap_or_else(|e| e.into_inner()).clone(),
        }
    }

    /// What the SDK checks for every driver: in service, has the skill, allowed there.
    fn admissible(ctx: &RobotCtx, action: &RobotAction) -> Result<(), String> {
        let r = &ctx.robot;
        if !r.in_service {
            return Err(format!("{} is out of service", r.id));
        }
        if action.skill.trim().is_empty() {
            return Err("the action names no skill".into());
        }
        if let Some(skills) = &r.skillset {
            let Some(locations) = skills.locations(&action.skill) else {
                return Err(format!("{} has no `{}` skill", r.id, action.skill));
            };
            // A skill granted without locations is usable where the robot stands (KB rule).
            let here = locations.is_empty() && action.location == r.location;
            if !here && !ctx.site.covers(locations, &action.location) {
                let at: Vec<&str> = locations.iter().map(String::as_str).collect();
                return Err(format!(
                    "{} cannot {} at `{}`, only at {}",
                    r.id,
                    action.skill,
                    action.location,
                    if at.is_empty() {
                        format!("`{}` where it stands", r.location)
                    } else {
                        at.join(", ")
                    }
                ));
            }
        }
        Ok(())
    }

    async fn verdict(&self, ctx: &RobotCtx, action: &RobotAction) -> Result<(), String> {
        Self::admissible(ctx, action)?;
        self.driver.check(ctx, action).await
    }

    /// The answer to one check of `action` (a `check` query's, or one of an `assess`).
    async fn check_reply(&self, ctx: &RobotCtx, action: &RobotAction) -> CheckReply {
        let verdict = self.verdict(ctx, action).await;
        tracing::debug!(robot = %ctx.robot.id, skill = %action.skill, ok = verdict.is_ok(), "check");
        CheckReply {
            robot: ctx.robot.id.clone(),
            ok: verdict.is_ok(),
            reason: verdict.err(),
        }
    }

    async fn on_check(
        self: Arc<Self>,
        id: &str,
        req: CheckRequest,
    ) -> Result<CheckReply, ErrorReply> {
        same_robot(id, &req.robot)?;
        let ctx = self.ctx(&*self.entry(id)?);
        Ok(self.check_reply(&ctx, &req.action).await)
    }

    async fn on_estimate(
        self: Arc<Self>,
        id: &str,
        req: EstimateRequest,
    ) -> Result<EstimateReply, ErrorReply> {
        same_robot(id, &req.robot)?;
        let ctx = self.ctx(&*self.entry(id)?);
        let seconds = self
            .seconds(&ctx, req.from_location.as_deref(), &req.actions)
            .await?;
        Ok(EstimateReply {
            robot: id.to_string(),
            seconds,
        })
    }

    /// The driver's estimate of `actions` from `from` (the robot's location when absent),
    /// after the SDK's own admissibility rules.
    async fn seconds(
        &self,
        ctx: &RobotCtx,
        from: Option<&str>,
        actions: &[RobotAction],
    ) -> Result<f64, ErrorReply> {
        for (i, a) in actions.iter().enumerate() {
            Self::admissible(ctx, a)
                .map_err(|r| ErrorReply::invalid(r).with_field(format!("actions[{i}]")))?;
        }
        let from = from.unwrap_or(&ctx.robot.location);
        let seconds = self
            .driver
            .estimate(ctx, from, actions)
            .await
            .map_err(ErrorReply::invalid)?;
        if !seconds.is_finite() || seconds < 0.0 {
            return Err(ErrorReply::internal(format!(
                "the driver estimated {seconds} s"
            )));
        }
        Ok(seconds)
    }

    /// The planner's questions for one robot in one round trip: every answer is the one
    /// `check` / `estimate` would give, against one snapshot of the robot's state.
    async fn on_assess(
        self: Arc<Self>,
        id: &str,
        req: AssessRequest,
    ) -> Result<AssessReply, ErrorReply> {
        same_robot(id, &req.robot)?;
        let ctx = self.ctx(&*self.entry(id)?);
        let mut checks = Vec::with_capacity(req.checks.len());
        for action in &req.checks {
            checks.push(self.check_reply(&ctx, action).await);
        }
        let mut estimates = Vec::with_capacity(req.estimates.len());
        for actions in &req.estimates {
            estimates.push(match self.seconds(&ctx, None, actions).await {
                Ok(s) => AssessEstimate {
                    seconds: Some(s),
                    error: None,
                },
                Err(e) => AssessEstimate {
                    seconds: None,
                    error: Some(e.message),
                },
            });
        }
        tracing::debug!(robot = %id, checks = checks.len(), estimates = estimates.len(), "assess");
        Ok(AssessReply {
            robot: id.to_string(),
            checks,
            estimates,
        })
    }

    /// Stops the running command `req.command_id`; its end is published as usual.
    async fn on_cancel(
        self: Arc<Self>,
        id: &str,
        req: CancelRequest,
    ) -> Result<CommandReply, ErrorReply> {
        same_robot(id, &req.robot)?;
        let entry = self.entry(id)?;
        let mut d = lock(&entry.data);
        let Some(state) = d.commands.get(&req.command_id).cloned() else {
            return Err(ErrorReply::not_found(format!(
                "robot `{id}` has no command {}",
                req.command_id
            ))
            .with_field("command_id"));
        };
        if let Some((running, token, why)) = d.stop.as_mut() {
            if *running == req.command_id && !token.is_cancelled() {
                tracing::info!(robot = %id, command = %req.command_id, reason = ?req.reason, "cancelling the running command");
                *why = Some(req.reason.clone().unwrap_or_else(|| "cancelled".into()));
                token.cancel();
            }
        }
        Ok(CommandReply {
            command_id: req.command_id,
            robot: id.to_string(),
            duplicate: false,
            state,
        })
    }

    async fn on_state(self: Arc<Self>, id: &str, _req: Empty) -> Result<RobotState, ErrorReply> {
        Ok(lock(&self.entry(id)?.data).state())
    }

    async fn on_log(self: Arc<Self>, id: &str, _req: Empty) -> Result<CommandLog, ErrorReply> {
        let entry = self.entry(id)?;
        let d = lock(&entry.data);
        Ok(CommandLog {
            robot: id.to_string(),
            executed: d.log.clone(),
        })
    }

    async fn on_inject(
        self: Arc<Self>,
        id: &str,
        req: InjectFailure,
    ) -> Result<InjectReply, ErrorReply> {
        let entry = self.entry(id)?;
        let mut d = lock(&entry.data);
        d.failures.apply(&req)?;
        tracing::info!(robot = %id, outcome = %req.outcome, count = req.count, probability = req.probability, "failure injected");
        Ok(InjectReply {
            robot: id.to_string(),
            pending_failures: d.failures.pending(),
            probability: d.failures.probability(),
        })
    }

    async fn on_command(
        self: Arc<Self>,
        id: &str,
        req: CommandRequest,
    ) -> Result<CommandReply, ErrorReply> {
        same_robot(id, &req.robot)?;
        let entry = self.entry(id)?;
        let span = tracing::info_span!("command", robot = %id, command = %req.command_id, job = %req.job_id, node = %req.node_id);
        let reply = |duplicate, state| CommandReply {
            command_id: req.command_id,
            robot: id.to_string(),
            duplicate,
            state,
        };
        let _admission = entry.admission.lock().await;
        {
            let d = lock(&entry.data);
            if let Some(state) = d.commands.get(&req.command_id) {
                span.in_scope(|| tracing::info!("duplicate command id, not run again"));
                return Ok(reply(true, state.clone()));
            }
            if self.closing.load(Ordering::SeqCst) || entry.cancel.is_cancelled() {
                return Ok(reply(
                    false,
                    CommandState::Rejected {
                        reason: "the adapter is shutting down".into(),
                    },
                ));
            }
            if let Some(current) = d.current {
                return Ok(reply(
                    false,
                    CommandState::Rejected {
                        reason: format!("busy with {current}"),
                    },
                ));
            }
        }
        let ctx = self.ctx(&entry);
        if let Err(reason) = self
            .verdict(&ctx, &req.action)
            .instrument(span.clone())
            .await
        {
            span.in_scope(|| tracing::info!(%reason, "command rejected"));
            return Ok(reply(false, CommandState::Rejected { reason }));
        }
        let failure = {
            let mut d = lock(&entry.data);
            d.current = Some(req.command_id);
            d.commands
                .insert(req.command_id, CommandState::Running { progress: 0.0 });
            d.failures.draw()
        };
        span.in_scope(|| tracing::info!(skill = %req.action.skill, location = %req.action.location, injected = ?failure, "command accepted"));
        self.publish_state(&entry).await;
        let me = self.clone();
        let cmd = req.clone();
        let ctx = self.ctx(&entry);
        self.tracker.spawn(
            me.run_command(entry.clone(), cmd, failure, ctx)
                .instrument(span),
        );
        Ok(reply(false, CommandState::Running { progress: 0.0 }))
    }

    async fn run_command(
        self: Arc<Self>,
        entry: Arc<RobotEntry>,
        cmd: CommandRequest,
        failure: Option<String>,
        ctx: RobotCtx,
    ) {
        let (tx, mut rx) = mpsc::unbounded_channel();
        let stop = entry.cancel.child_token();
        lock(&entry.data).stop = Some((cmd.command_id, stop.clone(), None));
        let run = Execution::new(tx, stop);
        self.publish_event(&cmd, CommandState::Running { progress: 0.0 })
            .await;
        let driver = self.driver.clone();
        let c = cmd.clone();
        let mut task = tokio::spawn(
            async move {
                match failure {
                    Some(outcome) => driver.fail(&ctx, &c, outcome, run).await,
                    None => driver.execute(&ctx, &c, run).await,
                }
            }
            .in_current_span(),
        );
        lock(&entry.data).task = Some(task.abort_handle());
        let mut last = 0.0;
        let result = loop {
            tokio::select! {
                r = &mut task => break r,
                Some(p) = rx.recv() => self.progressed(&entry, &cmd, &mut last, p).await,
            }
        };
        // Progress the driver reported just before it returned still goes out, in order.
        while let Ok(p) = rx.try_recv() {
            self.progressed(&entry, &cmd, &mut last, p).await;
        }
        let cancelled = lock(&entry.data)
            .stop
            .take()
            .filter(|(_, t, _)| t.is_cancelled() && !entry.cancel.is_cancelled())
            .map(|(_, _, why)| why.unwrap_or_else(|| "cancelled".into()));
        let outcome = match result {
            // Whatever the driver made of being stopped, the command was cancelled (unless
            // it had already got to the end: then it succeeded, and says so).
            Ok(o) if cancelled.is_some() && o.outcome != outcomes::SUCCESS => Outcome {
                outcome: outcomes::CANCELLED.into(),
                message: cancelled,
                ..o
            },
            Ok(o) => o,
            Err(e) if e.is_cancelled() => {
                Outcome::failed(outcomes::ERROR, "aborted: the adapter shut down")
            }
            Err(_) => Outcome::failed(outcomes::ERROR, "the robot driver failed (panic)"),
        };
        let done = CommandState::Done {
            outcome: outcome.outcome.clone(),
            message: outcome.message.clone(),
        };
        {
            let mut d = lock(&entry.data);
            d.commands.insert(cmd.command_id, done.clone());
            d.current = None;
            d.task = None;
            d.log.push(cmd.command_id);
            if let Some(loc) = &outcome.location {
                d.info.location = loc.clone();
            }
        }
        tracing::info!(outcome = %outcome.outcome, message = ?outcome.message, "command done");
        // The robot is free before anyone hears it is done, so a next command is accepted.
        self.publish_event(&cmd, done).await;
        self.publish_state(&entry).await;
    }

    /// Records and publishes rising progress (a driver's repeated or falling values are dropped).
    async fn progressed(&self, entry: &RobotEntry, cmd: &CommandRequest, last: &mut f64, p: f64) {
        if p <= *last {
            return;
        }
        *last = p;
        if let Some(s) = lock(&entry.data).commands.get_mut(&cmd.command_id) {
            *s = CommandState::Running { progress: p };
        }
        self.publish_event(cmd, CommandState::Running { progress: p })
            .await;
    }

    async fn publish_event(&self, cmd: &CommandRequest, state: CommandState) {
        let ev = CommandEvent {
            command_id: cmd.command_id,
            robot: cmd.robot.clone(),
            job_id: cmd.job_id,
            node_id: cmd.node_id.clone(),
            state,
        };
        if let Err(e) = self
            .bus
            .publish(&keys::robot_outcome(&cmd.robot), &ev)
            .await
        {
            tracing::warn!(robot = %cmd.robot, "publishing a command event: {e}");
        }
    }

    async fn publish_state(&self, entry: &RobotEntry) {
        let state = lock(&entry.data).state();
        if let Err(e) = self
            .bus
            .publish(&keys::robot_state(&entry.id), &state)
            .await
        {
            tracing::warn!(robot = %entry.id, "publishing robot state: {e}");
        }
    }
}
