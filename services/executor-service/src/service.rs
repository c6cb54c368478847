//! Bus wiring and the job loop.

use crate::commit::{GroupJournal, JournalLine};
use crate::handlers;
use crate::job::{now_ms, InFlight, Job, JobRecord};
use crate::robots::{Outcome, RobotPool};
use skillmesh_bus::{announce, Bus, BusError, QueryCtx, Served};
use skillmesh_journal::Journal;
use skillmesh_kb_mirror::KbMirror;
use skillmesh_proto::executor::{
    JobEvent, JobEventKind, JobException, JobState, JobView, NodeState, NodeStatus,
};
use skillmesh_proto::kb::ChangeSet;
use skillmesh_proto::planner::{PlanReply, PlanRequest};
use skillmesh_proto::robot::{CommandRequest, RobotAction as WireAction};
use skillmesh_proto::{keys, ErrorReply};
use skillmesh_taskmodel::{Completion, Step};
use skillmesh_world::{action_objects, effects_to_changes, OntologyView};
use std::collections::{BTreeMap, HashMap};
use std::future::Future;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::{mpsc, Notify};
use tracing::Instrument;
use uuid::Uuid;

#[derive(Clone, Debug)]
pub struct ExecutorConfig {
    pub state_dir: PathBuf,
    /// How many times the rest of a job may be re-planned before it fails.
    pub max_replans: u32,
    /// A command may take this many times its estimate (plus `deadline_slack`) before it fails.
    pub deadline_factor: f64,
    pub deadline_slack: Duration,
    /// How long a re-plan may take before the job fails.
    pub planner_deadline: Duration,
    /// When the job journal is compacted and how many finished jobs it keeps.
    pub compaction: crate::commit::Compaction,
}

impl Default for ExecutorConfig {
    fn default() -> Self {
        ExecutorConfig {
            state_dir: "state/executor".into(),
            max_replans: 3,
            deadline_factor: 3.0,
            deadline_slack: Duration::from_secs(15),
            planner_deadline: Duration::from_secs(20),
            compaction: Default::default(),
        }
    }
}

/// What a command's background task reports. Both carry the command id, so a late
/// report of a command from before a re-plan (whose action ids start again) is ignored.
enum Msg {
    Completed {
        action_id: u64,
        command_id: Uuid,
        outcome: Outcome,
    },
    Sent {
        action_id: u64,
        command_id: Uuid,
    },
}

/// What a node event says besides the node and its state.
#[derive(Default)]
struct NodeDetail {
    robot: Option<String>,
    skill: Option<String>,
    outcome: Option<String>,
    command_id: Option<Uuid>,
}

impl NodeDetail {
    /// The detail of a node that has a command: its robot, skill, command id and outcome.
    fn command(f: &InFlight, outcome: Option<String>) -> Self {
        NodeDetail {
            robot: Some(f.robot.clone()),
            skill: Some(f.action.skill.clone()),
            outcome,
            command_id: Some(f.command_id),
        }
    }
}

pub(crate) struct JobHandle {
    pub(crate) job: Arc<Mutex<Job>>,
    pub(crate) wake: Arc<Notify>,
}

/// The running executor: what every job loop and handler shares.
pub(crate) struct Exec {
    bus: Bus,
    kb: KbMirror,
    pub(crate) robots: RobotPool,
    pub(crate) journal: GroupJournal,
    pub(crate) jobs: Mutex<HashMap<Uuid, JobHandle>>,
    pub(crate) graphs: crate::job::GraphCache,
    cfg: ExecutorConfig,
}

impl Exec {
    /// Queues the job's record for the journal (call with `job` locked as `j`, so one
    /// job's records stay in order); await the result before acting on it. The result
    /// also marks the job unsaved (a failed write: its loop holds until a write
    /// succeeds) or saved.
    fn persist(
        &self,
        job: &Arc<Mutex<Job>>,
        j: &mut Job,
    ) -> impl Future<Output = Result<(), String>> {
        let id = j.id;
        j.records_queued += 1;
        let nth = j.records_queued;
        let done = self.journal.queue(j.record());
        let job = job.clone();
        async move {
            let result = done.await;
            let mut j = job.lock().unwrap();
            // One job's records are written in order; a newer record's result wins.
            if nth > j.records_answered {
                j.records_answered = nth;
                j.unsaved = result.is_err();
            }
            if let Err(e) = &result {
                tracing::error!(job = %id, "could not journal the job: {e}");
            }
            result
        }
    }

    /// Holds a job whose journal cannot be written: says so (a log event, and the view's
    /// reason meanwhile), then writes its record again, backing off up to 2 s, until it is
    /// on disk. `until_ended`: give up (`false`) once the job has ended by other hands
    /// (cancelled meanwhile); otherwise wait for the write however long it takes.
    async fn hold_until_journaled(
        &self,
        job: &Arc<Mutex<Job>>,
        problem: &str,
        until_ended: bool,
    ) -> bool {
        let held = format!(
            "dispatch held: {problem}; no command is sent before it is journaled, writing again"
        );
        job.lock().unwrap().held = Some(held.clone());
        tracing::error!("{held}");
        self.publish(job, JobEventKind::Log { text: held }).await;
        let mut delay = Duration::from_millis(100);
        let written = loop {
            tokio::time::sleep(delay).await;
            let saved = {
                let mut j = job.lock().unwrap();
                if until_ended && j.state.is_final() {
                    break false;
                }
                self.persist(job, &mut j)
            };
            if saved.await.is_ok() {
                break true;
            }
            delay = (delay * 2).min(Duration::from_secs(2));
        };
        job.lock().unwrap().held = None;
        if written {
            let text = if job.lock().unwrap().state.is_final() {
                "the journal is written again".to_string()
            } else {
                "the journal is written again; dispatch resumes".to_string()
            };
            tracing::info!("{text}");
            self.publish(job, JobEventKind::Log { text }).await;
        }
        written
    }

    /// [`Self::hold_until_journaled`] if the job's last journal write failed.
    async fn hold_if_unsaved(&self, job: &Arc<Mutex<Job>>, until_ended: bool) -> bool {
        {
            let j = job.lock().unwrap();
            if !j.unsaved || (until_ended && j.state.is_final()) {
                return !j.unsaved;
            }
        }
        let problem = format!(
            "the job's last record could not be written to the job journal {}",
            self.journal.path().display()
        );
        self.hold_until_journaled(job, &problem, until_ended).await
    }

    async fn publish(&self, job: &Arc<Mutex<Job>>, kind: JobEventKind) {
        let ev = {
            let mut j = job.lock().unwrap();
            j.seq += 1;
            JobEvent {
                job_id: j.id,
                seq: j.seq,
                session: j.plan.call.session.clone(),
                kind,
            }
        };
        if let Err(e) = self
            .bus
            .publish(&keys::executor_events(&ev.job_id.to_string()), &ev)
            .await
        {
            tracing::warn!("could not publish job event: {e}");
        }
    }

    async fn set_node(
        &self,
        job: &Arc<Mutex<Job>>,
        node_id: &str,
        state: NodeState,
        detail: NodeDetail,
    ) {
        let NodeDetail {
            robot,
            skill,
            outcome,
            command_id,
        } = detail;
        {
            let mut j = job.lock().unwrap();
            let entry = j.nodes.entry(node_id.to_string()).or_insert(NodeStatus {
                node_id: node_id.to_string(),
                state,
                robot: None,
                skill: None,
            });
            entry.state = state;
            if robot.is_some() {
                entry.robot = robot.clone();
            }
            if skill.is_some() {
                entry.skill = skill.clone();
            }
        }
        self.publish(
            job,
            JobEventKind::Node {
                node_id: node_id.to_string(),
                state,
                robot,
                skill,
                outcome,
                command_id,
            },
        )
        .await;
    }

    /// Sets the job's state, journals it and publishes it. The job loop's changes: a
    /// failed write leaves the job unsaved, and the loop holds before its next step (and
    /// before it ends) until the record is written.
    async fn set_state(&self, job: &Arc<Mutex<Job>>, state: JobState, reason: Option<String>) {
        // Acted on through `Job::unsaved`, see above.
        let _unsaved = self.try_set_state(job, state, reason).await;
    }

    /// [`Self::set_state`], returning whether the change is journaled (`Err`: the change
    /// holds in this process, but is not acknowledged).
    pub(crate) async fn try_set_state(
        &self,
        job: &Arc<Mutex<Job>>,
        state: JobState,
        reason: Option<String>,
    ) -> Result<(), String> {
        let saved = {
            let mut j = job.lock().unwrap();
            if j.state.is_final() {
                // An ended job stays ended (e.g. cancelled while its last step ran).
                return Ok(());
            }
            j.state = state;
            j.reason = reason.clone();
            if state.is_final() {
                j.finished_ms = Some(now_ms());
            }
            self.persist(job, &mut j)
        };
        let saved = saved.await;
        tracing::info!(state = ?state, reason = reason.as_deref().unwrap_or(""), "job state");
        self.publish(job, JobEventKind::Job { state, reason }).await;
        saved
    }

    /// Moves every node in state `from` to `to` (pause and resume), publishing each.
    pub(crate) async fn mark_waiting(&self, job: &Arc<Mutex<Job>>, from: NodeState, to: NodeState) {
        let nodes: Vec<NodeStatus> = job
            .lock()
            .unwrap()
            .nodes
            .values()
            .filter(|n| n.state == from)
            .cloned()
            .collect();
        for n in nodes {
            self.set_node(
                job,
                &n.node_id,
                to,
                NodeDetail {
                    robot: n.robot,
                    skill: n.skill,
                    outcome: None,
                    command_id: None,
                },
            )
            .await;
        }
    }

    /// Sends one command in the background; its outcome comes back on `tx`.
    fn dispatch(
        self: &Arc<Self>,
        job: &Arc<Mutex<Job>>,
        f: InFlight,
        tx: mpsc::UnboundedSender<Msg>,
    ) {
        let deadline = Duration::from_secs_f64(f.estimate_s.max(0.0) * self.cfg.deadline_factor)
            + self.cfg.deadline_slack;
        let req = CommandRequest {
            command_id: f.command_id,
            robot: f.robot.clone(),
            job_id: job.lock().unwrap().id,
            node_id: f.node_id.clone(),
            action: f.action.clone(),
        };
        let me = self.clone();
        let span = tracing::info_span!("command", robot = %f.robot, command = %f.command_id, node = %f.node_id);
        tokio::spawn(
            async move {
                let tx2 = tx.clone();
                let (action_id, command_id) = (f.action_id, f.command_id);
                let outcome = me
                    .robots
                    .execute(req, f.estimate_s, deadline, move || {
                        let _ = tx2.send(Msg::Sent {
                            action_id,
                            command_id,
                        });
                    })
                    .await;
                tracing::info!(outcome = %outcome.outcome, "command ended");
                let _ = tx.send(Msg::Completed {
                    action_id,
                    command_id,
                    outcome,
                });
            }
            .instrument(span),
        );
    }

    /// The job loop: step the interpreter, send commands, feed back outcomes.
    async fn drive(self: Arc<Self>, job: Arc<Mutex<Job>>, wake: Arc<Notify>) {
        let (tx, mut rx) = mpsc::unbounded_channel::<Msg>();
        self.begin(&job, &tx, &mut rx).await;
        loop {
            // Nothing moves on while the journal is behind (a failed write).
            self.hold_if_unsaved(&job, true).await;
            let (state, paused) = {
                let j = job.lock().unwrap();
                (j.state, j.paused)
            };
            if state.is_final() {
                // An ended job's last record must be on disk, or a restart resumes it.
                self.hold_if_unsaved(&job, false).await;
                break;
            }
            if paused {
                // Let running commands end; dispatch nothing new.
                tokio::select! {
                    Some(msg) = rx.recv() => { self.handle_msg(&job, msg, &mut rx).await; }
                    _ = wake.notified() => {}
                }
                continue;
            }
            let step = {
                let kb = self.kb.current();
                let mut j = job.lock().unwrap();
                j.run.step(&OntologyView(&kb))
            };
            self.drop_cancelled(&job).await;
            match step {
                Step::Robot { actions } => {
                    if let Err(reason) = self.issue_all(&job, &actions, &tx).await {
                        self.replan(&job, reason, None, &mut rx).await;
                    }
                }
                Step::Say { text, .. } => self.publish(&job, JobEventKind::Say { text }).await,
                Step::Log { message, node_id } => {
                    tracing::info!(node = %node_id, "{message}");
                    self.publish(&job, JobEventKind::Log { text: message })
                        .await;
                }
                Step::Choose {
                    selector,
                    alternatives,
                } => self.choose(&job, &selector, &alternatives).await,
                Step::Waiting { .. } => {
                    tokio::select! {
                        Some(msg) = rx.recv() => { self.handle_msg(&job, msg, &mut rx).await; }
                        _ = wake.notified() => {}
                    }
                }
                Step::Exception(ctx) => self.raise_exception(&job, ctx).await,
                Step::Done => self.set_state(&job, JobState::Succeeded, None).await,
                Step::Error { message } => {
                    self.set_state(&job, JobState::Failed, Some(message)).await
                }
            }
        }
    }

    /// Starts a new job (sending the commands journaled with it) or resumes a recovered
    /// one (asking about its commands in flight by id, finishing an interrupted re-plan,
    /// and issuing actions whose commands were never journaled).
    async fn begin(
        self: &Arc<Self>,
        job: &Arc<Mutex<Job>>,
        tx: &mpsc::UnboundedSender<Msg>,
        rx: &mut mpsc::UnboundedReceiver<Msg>,
    ) {
        let fresh = job.lock().unwrap().state == JobState::Queued;
        if fresh {
            // Not journaled: a restarted executor resumes a queued job the same way.
            job.lock().unwrap().state = JobState::Running;
            self.publish(
                job,
                JobEventKind::Job {
                    state: JobState::Running,
                    reason: None,
                },
            )
            .await;
        }
        let journaled: Vec<InFlight> = job.lock().unwrap().in_flight.values().cloned().collect();
        if fresh {
            // Commands journaled with the job (see `prime`): send them.
            self.send_all(job, journaled, tx).await;
        } else {
            // Commands in flight when we restarted: ask about them by id (never a new id).
            for f in journaled {
                tracing::info!(command = %f.command_id, robot = %f.robot, "asking about a command in flight before the restart");
                self.dispatch(job, f, tx.clone());
            }
        }
        // Actions the interpreter issued whose commands were never journaled (a crash
        // between the two, or a problem found while priming): they were never sent, so
        // they get their command now.
        let unsent: Vec<skillmesh_taskmodel::RobotAction> = {
            let j = job.lock().unwrap();
            j.run
                .pending()
                .into_iter()
                .filter(|a| !j.in_flight.contains_key(&a.action_id))
                .collect()
        };
        let interrupted = {
            let j = job.lock().unwrap();
            (j.state == JobState::Replanning).then(|| j.reason.clone().unwrap_or_default())
        };
        if let Some(reason) = interrupted {
            // The executor stopped while re-planning: finish that first.
            self.replan(job, reason, None, rx).await;
        } else if !unsent.is_empty() {
            if let Err(reason) = self.issue_all(job, &unsent, tx).await {
                self.replan(job, reason, None, rx).await;
            }
        }
    }

    /// Takes the plan's choice at a skill selector (the first alternative if it made
    /// none); a choice the run refuses fails the job.
    async fn choose(&self, job: &Arc<Mutex<Job>>, selector: &str, alternatives: &[String]) {
        let chosen = {
            let mut j = job.lock().unwrap();
            let choice = j
                .plan
                .selector_choices
                .get(selector)
                .cloned()
                .unwrap_or_else(|| alternatives[0].clone());
            j.run.choose(selector, &choice)
        };
        if let Err(e) = chosen {
            self.set_state(
                job,
                JobState::Failed,
                Some(format!("selector {selector}: {e}")),
            )
            .await;
        }
    }

    /// An exception node was reached: hands the job to a transfer-of-control handler
    /// (§6.4.3) and ends it in `exception`.
    async fn raise_exception(
        &self,
        job: &Arc<Mutex<Job>>,
        ctx: skillmesh_taskmodel::run::ExceptionContext,
    ) {
        let (id, context) = {
            let j = job.lock().unwrap();
            let mut context = BTreeMap::new();
            context.insert("task".to_string(), j.plan.call.to_string().into());
            context.insert(
                "robots".to_string(),
                serde_json::json!(j.plan.chosen.robots),
            );
            context.insert(
                "pending".to_string(),
                serde_json::to_value(&ctx.pending).unwrap_or_default(),
            );
            if let Some(s) = &j.plan.call.session {
                context.insert("session".to_string(), s.clone().into());
            }
            (j.id, context)
        };
        let ex = JobException {
            job_id: id,
            node_id: ctx.node_id.clone(),
            message: ctx.message.clone(),
            context,
        };
        if let Err(e) = self.bus.publish(keys::EXECUTOR_EXCEPTIONS, &ex).await {
            tracing::warn!("could not publish exception: {e}");
        }
        self.set_node(job, &ctx.node_id, NodeState::Failed, NodeDetail::default())
            .await;
        self.set_state(job, JobState::Exception, Some(ctx.message))
            .await;
    }

    /// Actions a handled exception cancelled (their branch was inside the failed call):
    /// forget their commands (a late outcome is ignored) and show their nodes disabled.
    async fn drop_cancelled(&self, job: &Arc<Mutex<Job>>) {
        let dropped: Vec<InFlight> = {
            let mut j = job.lock().unwrap();
            let cancelled = j.run.take_cancelled();
            cancelled
                .iter()
                .filter_map(|a| j.in_flight.remove(&a.action_id))
                .collect()
        };
        for f in dropped {
            tracing::info!(node = %f.node_id, robot = %f.robot, "branch cancelled by a handled exception; its command's outcome will be ignored");
            self.set_node(
                job,
                &f.node_id,
                NodeState::Disabled,
                NodeDetail::command(&f, None),
            )
            .await;
        }
    }

    /// Checks robot actions against the world and the robots, journals their commands
    /// (one record, one fsync for all of them), then sends them.
    async fn issue_all(
        self: &Arc<Self>,
        job: &Arc<Mutex<Job>>,
        actions: &[skillmesh_taskmodel::RobotAction],
        tx: &mpsc::UnboundedSender<Msg>,
    ) -> Result<(), String> {
        let kb = self.kb.current();
        let prepared = {
            let mut j = job.lock().unwrap();
            self.prepare(&mut j, actions, &kb)?
        };
        let saved = {
            let mut j = job.lock().unwrap();
            for f in &prepared {
                j.in_flight.insert(f.action_id, f.clone());
            }
            // Journal before sending: after a crash we ask about these ids instead of
            // sending anew.
            self.persist(job, &mut j)
        };
        if let Err(problem) = saved.await {
            // Not journaled, so not sent: hold until the journal takes the record.
            if !self.hold_until_journaled(job, &problem, true).await {
                // The job ended while held (cancelled): these were never sent.
                let mut j = job.lock().unwrap();
                for f in &prepared {
                    j.in_flight.remove(&f.action_id);
                }
                return Ok(());
            }
        }
        self.send_all(job, prepared, tx).await;
        Ok(())
    }

    /// Sends journaled commands, then tells their nodes are waiting for the robot (the
    /// `running` event follows from the drive loop once the adapter took a command).
    async fn send_all(
        self: &Arc<Self>,
        job: &Arc<Mutex<Job>>,
        commands: Vec<InFlight>,
        tx: &mpsc::UnboundedSender<Msg>,
    ) {
        for f in &commands {
            self.dispatch(job, f.clone(), tx.clone());
        }
        for f in commands {
            self.set_node(
                job,
                &f.node_id,
                NodeState::Waiting,
                NodeDetail::command(&f, None),
            )
            .await;
        }
    }

    /// The commands for robot actions, after checking them against the world and the
    /// robots (`Err`: re-plan, with a robot found gone already excluded).
    fn prepare(
        &self,
        j: &mut Job,
        actions: &[skillmesh_taskmodel::RobotAction],
        kb: &skillmesh_ontology::KnowledgeBase,
    ) -> Result<Vec<InFlight>, String> {
        let mut prepared = Vec::new();
        for a in actions {
            let estimate = j
                .plan
                .actions
                .iter()
                .find(|p| p.node_id == a.node_id)
                .map(|p| p.estimate_s)
                .unwrap_or(30.0);
            let robot = j
                .robot_for(a)
                .ok_or_else(|| format!("the plan puts no robot on node {}", a.node_id))?;
            if let Some(d) = j.deviation(a, kb) {
                return Err(format!("the world changed since planning: {d}"));
            }
            if !self.robots.is_alive(&robot) {
                if !j.excluded.contains(&robot) {
                    j.excluded.push(robot.clone());
                }
                return Err(format!("{robot} is not available"));
            }
            let location = a.location.value.as_str().unwrap_or_default().to_string();
            let action = WireAction {
                skill: a.skill.clone(),
                location,
                inputs: a.inputs.clone(),
                objects: action_objects(kb, &a.inputs),
            };
            prepared.push(InFlight {
                action_id: a.action_id,
                command_id: Uuid::new_v4(),
                robot,
                node_id: a.node_id.clone(),
                action,
                estimate_s: estimate,
            });
        }
        Ok(prepared)
    }

    /// Before a new job is first journaled: runs it up to its first robot commands when
    /// only selector choices lie before them, so the job's first journal line carries
    /// those commands too and one fsync (instead of two) precedes the first command.
    /// Anything else (speech, a deviation, a lost robot) is left to the job loop.
    pub(crate) fn prime(&self, job: &mut Job) {
        let kb = self.kb.current();
        for _ in 0..64 {
            match job.run.step(&OntologyView(&kb)) {
                Step::Choose { selector, .. } => {
                    let Some(choice) = job.plan.selector_choices.get(&selector).cloned() else {
                        return;
                    };
                    if job.run.choose(&selector, &choice).is_err() {
                        return;
                    }
                }
                Step::Robot { actions } => {
                    // On `Err` the actions stay pending without commands; the job loop
                    // issues them (and finds the same problem, and re-plans).
                    if let Ok(prepared) = self.prepare(job, &actions, &kb) {
                        for f in prepared {
                            job.in_flight.insert(f.action_id, f);
                        }
                    }
                    return;
                }
                _ => return,
            }
        }
    }

    /// The in-flight command of `action_id` if it is `command_id` (else a stale report).
    fn current(job: &Arc<Mutex<Job>>, action_id: u64, command_id: Uuid) -> Option<InFlight> {
        job.lock()
            .unwrap()
            .in_flight
            .get(&action_id)
            .filter(|f| f.command_id == command_id)
            .cloned()
    }

    async fn handle_msg(
        self: &Arc<Self>,
        job: &Arc<Mutex<Job>>,
        msg: Msg,
        rx: &mut mpsc::UnboundedReceiver<Msg>,
    ) {
        match msg {
            Msg::Sent {
                action_id,
                command_id,
            } => {
                if let Some(f) = Self::current(job, action_id, command_id) {
                    self.set_node(
                        job,
                        &f.node_id,
                        NodeState::Running,
                        NodeDetail::command(&f, None),
                    )
                    .await;
                }
            }
            Msg::Completed {
                action_id,
                command_id,
                outcome,
            } => {
                if let Some(f) = Self::current(job, action_id, command_id) {
                    self.completed(job, f, outcome, rx).await
                }
            }
        }
    }

    /// Feeds a command's outcome to the interpreter, writes the skill's effects to the KB;
    /// or, when the task does not model what happened, re-plans the rest without the robot.
    async fn completed(
        self: &Arc<Self>,
        job: &Arc<Mutex<Job>>,
        f: InFlight,
        outcome: Outcome,
        rx: &mut mpsc::UnboundedReceiver<Msg>,
    ) {
        let action_id = f.action_id;
        let for_run = job
            .lock()
            .unwrap()
            .outcome_for_run(&f.node_id, &f.action.skill, &outcome);
        let Some(run_outcome) = for_run else {
            // Not modelled by the task: re-plan the rest without this robot.
            job.lock().unwrap().in_flight.remove(&action_id);
            self.set_node(
                job,
                &f.node_id,
                NodeState::Failed,
                NodeDetail::command(&f, Some(outcome.outcome.clone())),
            )
            .await;
            let reason = format!(
                "{} reported `{}`{}",
                f.robot,
                outcome.outcome,
                outcome
                    .message
                    .map(|m| format!(": {m}"))
                    .unwrap_or_default()
            );
            self.replan(job, reason, Some(f.robot.clone()), rx).await;
            return;
        };
        let effects = {
            let mut j = job.lock().unwrap();
            j.run.complete(
                action_id,
                Completion {
                    outcome: run_outcome.clone(),
                    robot: Some(f.robot.clone()),
                    outputs: Default::default(),
                },
            )
        };
        match effects {
            Ok(effects) => {
                if !effects.is_empty() {
                    self.write_effects(job, &f, &effects).await;
                }
                let state = if run_outcome == "success" {
                    NodeState::Finished
                } else {
                    NodeState::Failed
                };
                let saved = {
                    let mut j = job.lock().unwrap();
                    j.in_flight.remove(&action_id);
                    self.persist(job, &mut j)
                };
                // A failed write leaves the job unsaved: the loop holds before its next step.
                let _unsaved = saved.await;
                self.set_node(
                    job,
                    &f.node_id,
                    state,
                    NodeDetail::command(&f, Some(run_outcome)),
                )
                .await;
            }
            Err(e) => {
                job.lock().unwrap().in_flight.remove(&action_id);
                self.set_state(
                    job,
                    JobState::Failed,
                    Some(format!("node {}: {e}", f.node_id)),
                )
                .await;
            }
        }
    }

    /// Writes a finished command's skill effects to the KB. While the KB cannot journal
    /// them (it answers `internal`: its journal cannot be written) the job waits and
    /// tries again, backing off up to 2 s, since its next steps would read a KB that does
    /// not show what the robot did; it stops trying once the job has ended (cancelled). A
    /// change set the KB refuses on its merits, or a KB that does not answer, is logged
    /// and the job goes on, as before.
    async fn write_effects(
        &self,
        job: &Arc<Mutex<Job>>,
        f: &InFlight,
        effects: &[skillmesh_taskmodel::Effect],
    ) {
        let cs = ChangeSet {
            expected_revision: None,
            changes: effects_to_changes(effects),
        };
        let mut delay = Duration::from_millis(100);
        let mut held = false;
        loop {
            let e = match self.kb.update(cs.clone()).await {
                Ok(_) => break,
                Err(e) => e,
            };
            let journal_full = e
                .remote()
                .is_some_and(|r| r.code == skillmesh_proto::ErrorCode::Internal);
            if !journal_full {
                tracing::error!(node = %f.node_id, "could not write the effects of {} to the KB: {e}", f.action.skill);
                break;
            }
            if job.lock().unwrap().state.is_final() {
                tracing::error!(node = %f.node_id, "the job ended before the KB took the effects of {}: {e}", f.action.skill);
                break;
            }
            if !held {
                held = true;
                let text = format!(
                    "dispatch held: the effects of {} at {} are not in the KB yet ({e}); trying again",
                    f.action.skill, f.node_id
                );
                tracing::error!("{text}");
                job.lock().unwrap().held = Some(text.clone());
                self.publish(job, JobEventKind::Log { text }).await;
            }
            tokio::time::sleep(delay).await;
            delay = (delay * 2).min(Duration::from_secs(2));
        }
        if held {
            job.lock().unwrap().held = None;
            let text = format!(
                "the KB took the effects of {} at {}; dispatch resumes",
                f.action.skill, f.node_id
            );
            tracing::info!("{text}");
            self.publish(job, JobEventKind::Log { text }).await;
        }
    }

    /// While re-planning: waits for the job's commands still running (up to 120 s
    /// between outcomes), feeding their outcomes to the run and their effects to the KB;
    /// a robot that failed on its own is excluded from the new plan.
    async fn let_running_end(&self, job: &Arc<Mutex<Job>>, rx: &mut mpsc::UnboundedReceiver<Msg>) {
        while !job.lock().unwrap().in_flight.is_empty() {
            match tokio::time::timeout(Duration::from_secs(120), rx.recv()).await {
                Ok(Some(Msg::Completed {
                    action_id,
                    command_id,
                    outcome,
                })) => {
                    let Some(f) = Self::current(job, action_id, command_id) else {
                        continue;
                    };
                    let effects = {
                        let mut j = job.lock().unwrap();
                        j.in_flight.remove(&action_id);
                        match j.outcome_for_run(&f.node_id, &f.action.skill, &outcome) {
                            Some(out) => j
                                .run
                                .complete(
                                    action_id,
                                    Completion {
                                        outcome: out,
                                        robot: Some(f.robot.clone()),
                                        outputs: Default::default(),
                                    },
                                )
                                .ok(),
                            None => {
                                if outcome.is_fault() && !j.excluded.contains(&f.robot) {
                                    j.excluded.push(f.robot.clone());
                                }
                                None
                            }
                        }
                    };
                    let state = if outcome.outcome == "success" {
                        NodeState::Finished
                    } else {
                        NodeState::Failed
                    };
                    if let Some(effects) = effects.filter(|e| !e.is_empty()) {
                        self.write_effects(job, &f, &effects).await;
                    }
                    self.set_node(
                        job,
                        &f.node_id,
                        state,
                        NodeDetail::command(&f, Some(outcome.outcome.clone())),
                    )
                    .await;
                }
                Ok(Some(Msg::Sent { .. })) => {}
                _ => {
                    tracing::warn!("commands still in flight did not end; re-planning without waiting for them");
                    job.lock().unwrap().in_flight.clear();
                }
            }
        }
    }

    /// Continues the job on a new plan for its rest (or fails it if the plan does not
    /// start).
    async fn adopt(
        &self,
        job: &Arc<Mutex<Job>>,
        plan: skillmesh_proto::planner::Plan,
        reason: &str,
    ) {
        let started = crate::job::start_run_with(&plan, &self.graphs);
        let saved = {
            let mut j = job.lock().unwrap();
            match started {
                Ok(run) => {
                    j.run = run;
                    j.plan = plan;
                    j.plan_dirty = true;
                    j.replans += 1;
                    j.state = if j.paused {
                        JobState::Paused
                    } else {
                        JobState::Running
                    };
                    for a in j.plan.actions.clone() {
                        let n = j.nodes.entry(a.node_id.clone()).or_insert(NodeStatus {
                            node_id: a.node_id.clone(),
                            state: NodeState::Waiting,
                            robot: None,
                            skill: None,
                        });
                        n.robot = Some(a.robot.clone());
                        n.skill = Some(a.skill.clone());
                        if n.state != NodeState::Finished {
                            n.state = NodeState::Waiting;
                        }
                    }
                    tracing::info!(robots = ?j.plan.chosen.robots, "re-planned");
                    Ok(self.persist(job, &mut j))
                }
                Err(e) => Err(e),
            }
        };
        match saved {
            // A failed write leaves the job unsaved: the loop holds before its
            // next step (the new plan goes with the next record that is written).
            Ok(saved) => {
                let _unsaved = saved.await;
            }
            Err(e) => {
                self.set_state(
                    job,
                    JobState::Failed,
                    Some(format!("{reason}; the new plan does not start: {e}")),
                )
                .await;
                return;
            }
        }
        let state = job.lock().unwrap().state;
        self.publish(
            job,
            JobEventKind::Job {
                state,
                reason: Some(format!("re-planned after: {reason}")),
            },
        )
        .await;
    }

    /// Re-plans the rest of the job from the current world, without `exclude`.
    async fn replan(
        self: &Arc<Self>,
        job: &Arc<Mutex<Job>>,
        reason: String,
        exclude: Option<String>,
        rx: &mut mpsc::UnboundedReceiver<Msg>,
    ) {
        tracing::warn!(reason = %reason, "re-planning the rest of the job");
        self.set_state(job, JobState::Replanning, Some(reason.clone()))
            .await;
        // Let commands still running end first, so the KB shows where things are.
        self.let_running_end(job, rx).await;
        let (call, excluded, replans, state) = {
            let mut j = job.lock().unwrap();
            if let Some(r) = exclude {
                if !j.excluded.contains(&r) {
                    j.excluded.push(r);
                }
            }
            (j.plan.call.clone(), j.excluded.clone(), j.replans, j.state)
        };
        if state.is_final() {
            return; // cancelled meanwhile
        }
        if replans >= self.cfg.max_replans {
            self.set_state(
                job,
                JobState::Failed,
                Some(format!("{reason}; gave up after {replans} re-plans")),
            )
            .await;
            return;
        }
        let req = PlanRequest {
            call,
            exclude_robots: excluded,
            exhaustive: false,
            reserve: true,
            explain: false,
        };
        let reply = self
            .bus
            .query::<_, PlanReply>(keys::PLANNER_PLAN, &req, self.cfg.planner_deadline)
            .await;
        if job.lock().unwrap().state.is_final() {
            return; // cancelled while the planner thought
        }
        match reply {
            Ok(PlanReply::Planned { plan, .. }) => self.adopt(job, *plan, &reason).await,
            Ok(PlanReply::Refused { refusal }) => {
                self.set_state(
                    job,
                    JobState::Failed,
                    Some(format!("{reason}; no other way: {}", refusal.message)),
                )
                .await;
            }
            Err(e) => {
                self.set_state(
                    job,
                    JobState::Failed,
                    Some(format!("{reason}; re-planning failed: {e}")),
                )
                .await;
            }
        }
    }
    pub(crate) fn start(self: &Arc<Self>, job: Job) -> Uuid {
        let id = job.id;
        let span = tracing::info_span!("job", job = %id, session = job.plan.call.session.as_deref().unwrap_or(""), task = %job.plan.call.task);
        let job = Arc::new(Mutex::new(job));
        let wake = Arc::new(Notify::new());
        let mut jobs = self.jobs.lock().unwrap();
        forget_old_finished(&mut jobs, self.cfg.compaction.keep_finished);
        jobs.insert(
            id,
            JobHandle {
                job: job.clone(),
                wake: wake.clone(),
            },
        );
        drop(jobs);
        tokio::spawn(self.clone().drive(job, wake).instrument(span));
        id
    }

    pub(crate) fn view(&self, id: &Uuid) -> Option<JobView> {
        self.jobs
            .lock()
            .unwrap()
            .get(id)
            .map(|h| h.job.lock().unwrap().view())
    }
}

/// Keeps the newest `keep` finished jobs in memory (the journal keeps as many): a
/// long-running executor must not grow with every job it ever ran.
fn forget_old_finished(jobs: &mut HashMap<Uuid, JobHandle>, keep: usize) {
    let mut finished: Vec<(u64, Uuid)> = jobs
        .iter()
        .filter_map(|(id, h)| {
            let j = h.job.lock().unwrap();
            j.state
                .is_final()
                .then(|| (j.finished_ms.unwrap_or(j.created_ms), *id))
        })
        .collect();
    if finished.len() <= keep {
        return;
    }
    finished.sort_unstable_by(|a, b| b.cmp(a));
    for (_, id) in finished.into_iter().skip(keep) {
        jobs.remove(&id);
    }
}

fn recover(journal_dir: &std::path::Path) -> anyhow::Result<(Journal, Vec<Job>)> {
    let (journal, rec) = Journal::open::<JournalLine>(journal_dir, "executor-journal")?;
    if rec.truncated_bytes > 0 {
        tracing::warn!(
            bytes = rec.truncated_bytes,
            "cut a torn, unacknowledged write off the job journal"
        );
    }
    if let Some(q) = &rec.quarantined {
        tracing::error!(file = %q.display(), "the job journal had a corrupt line; it and the lines after it were moved aside");
    }
    let mut by_job: BTreeMap<Uuid, Vec<JobRecord>> = BTreeMap::new();
    for r in rec.entries.into_iter().flat_map(JournalLine::into_records) {
        by_job.entry(r.job_id).or_default().push(r);
    }
    let mut jobs = Vec::new();
    for (id, records) in by_job {
        match Job::from_records(&records) {
            Ok(job) => jobs.push(job),
            Err(e) => tracing::error!(job = %id, "journaled job does not restore: {e}"),
        }
    }
    Ok((journal, jobs))
}

/// Serves `key` with `handler`, handing it the executor.
async fn serve<Req, Rep, F, Fut>(
    bus: &Bus,
    exec: &Arc<Exec>,
    key: &str,
    handler: F,
) -> Result<Served, BusError>
where
    Req: serde::de::DeserializeOwned + Send + 'static,
    Rep: serde::Serialize + Send + 'static,
    F: Fn(Arc<Exec>, QueryCtx, Req) -> Fut + Send + Sync + 'static,
    Fut: Future<Output = Result<Rep, ErrorReply>> + Send + 'static,
{
    let exec = exec.clone();
    bus.serve(key, move |ctx, req| handler(exec.clone(), ctx, req))
        .await
}

/// Runs the executor until `shutdown` resolves.
pub async fn run(
    cfg: ExecutorConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    let kb = KbMirror::connect(&bus, Duration::from_secs(30)).await?;
    let robots = RobotPool::start(&bus).await?;
    let (journal, mut recovered) = recover(&cfg.state_dir)?;
    let exec = Arc::new(Exec {
        bus: bus.clone(),
        kb,
        robots,
        journal: {
            // Start from one record per job: the journal is rewritten to the recovered state.
            let current = recovered
                .iter_mut()
                .map(|j| {
                    j.plan_dirty = true;
                    j.record()
                })
                .collect();
            GroupJournal::start(journal, current, cfg.compaction)?
        },
        jobs: Mutex::new(HashMap::new()),
        graphs: Default::default(),
        cfg,
    });
    // Give adapters' liveliness tokens a moment to arrive before resuming jobs.
    tokio::time::sleep(Duration::from_millis(300)).await;
    for job in recovered {
        let state = job.state;
        if state.is_final() {
            let id = job.id;
            let wake = Arc::new(Notify::new());
            exec.jobs.lock().unwrap().insert(
                id,
                JobHandle {
                    job: Arc::new(Mutex::new(job)),
                    wake,
                },
            );
        } else {
            tracing::info!(job = %job.id, state = ?state, in_flight = job.in_flight.len(), "resuming job");
            exec.start(job);
        }
    }

    // One handler per key (`handlers`), each answering with the executor it is given.
    let _submit = serve(&bus, &exec, keys::EXECUTOR_SUBMIT, handlers::submit).await?;
    let _job = serve(&bus, &exec, &keys::executor_job("*"), handlers::job).await?;
    let _jobs = serve(&bus, &exec, keys::EXECUTOR_JOBS, handlers::jobs).await?;
    let _control = serve(&bus, &exec, keys::EXECUTOR_CONTROL, handlers::control).await?;
    let _queue = serve(&bus, &exec, keys::EXECUTOR_QUEUE, handlers::queue).await?;
    let e = exec.clone();
    let _presence = announce(&bus, "executor", move || handlers::presence(&e)).await?;
    shutdown.await;
    tracing::info!("executor stopping");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_newest_finished_jobs_stay_in_memory() {
        let mut jobs: HashMap<Uuid, JobHandle> = HashMap::new();
        let mut ids = vec![];
        for i in 0..5u64 {
            let mut job = Job::new(crate::job::tests::plan()).unwrap();
            job.id = Uuid::new_v4();
            if i > 0 {
                job.state = JobState::Succeeded;
                job.finished_ms = Some(1000 + i);
            }
            ids.push(job.id);
            jobs.insert(
                job.id,
                JobHandle {
                    job: Arc::new(Mutex::new(job)),
                    wake: Arc::new(Notify::new()),
                },
            );
        }
        forget_old_finished(&mut jobs, 2);
        let mut kept: Vec<Uuid> = jobs.keys().copied().collect();
        kept.sort();
        let mut want = vec![ids[0], ids[3], ids[4]];
        want.sort();
        assert_eq!(kept, want, "the running job and the two newest finished");
        forget_old_finished(&mut jobs, 2);
        assert_eq!(jobs.len(), 3, "nothing more to forget");
    }
}
