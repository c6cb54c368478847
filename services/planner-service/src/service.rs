//! Bus wiring: `skillmesh/planner/plan` — prepare, ask the adapters, decide.
//!
//! Robots whose adapter is not alive on the bus are unavailable before anything is asked;
//! an adapter that does not answer a question in time leaves that answer missing (the robot
//! is then unavailable for it). The executor's queued work per robot enters the cost. Skill
//! usage ("highly used skills", §6.3.2) grows from executed robot actions (the executor's
//! job events), starting from the configured seed; planning alone does not change it.

use skillmesh_bus::{announce, Bus, BusError};
use skillmesh_kb_mirror::KbMirror;
use skillmesh_planner::answers::Answers;
use skillmesh_planner::decide::{decide, DecideOptions};
use skillmesh_planner::pipeline::{fleet_from_kb, prepare_cached, set_queued, PathCache, Prepared};
use skillmesh_proto::executor::{
    JobEvent, JobEventKind, NodeState, QueueReply, SubmitReply, SubmitRequest,
};
use skillmesh_proto::planner::{PlanReply, PlanRequest};
use skillmesh_proto::robot::{
    AssessReply, AssessRequest, CheckReply, CheckRequest, EstimateReply, EstimateRequest,
    RobotAction,
};
use skillmesh_proto::{keys, Empty, ErrorCode, ErrorReply};
use skillmesh_skills::CostModel;
use skillmesh_taskmodel::TaskLibrary;
use std::collections::{BTreeMap, BTreeSet};
use std::future::Future;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::task::JoinSet;

/// How long the executor may take to accept a plan the planner submits (as the dialogue
/// would give it).
const SUBMIT_DEADLINE: Duration = Duration::from_secs(10);

#[derive(Clone, Debug)]
pub struct PlannerConfig {
    pub tasks_dir: PathBuf,
    /// Cost weights and seeded skill usage (YAML/JSON of `skillmesh_skills::CostModel`).
    pub cost: CostModel,
    /// How long an adapter may take to answer a check or an estimate.
    pub robot_deadline: Duration,
}

struct Planner {
    bus: Bus,
    kb: KbMirror,
    lib: TaskLibrary,
    cost: Mutex<CostModel>,
    /// Simulations by their inputs (a re-plan of the same call on the same KB reuses it).
    paths: Mutex<PathCache>,
    cfg: PlannerConfig,
    plans: Mutex<u64>,
    /// One plan at a time, so that each plan sees the work the previous one took on.
    turn: tokio::sync::Mutex<()>,
    /// Robots whose adapters hold their liveliness token (followed, not asked per plan).
    alive: skillmesh_bus::AliveSet,
    /// Work promised by recent plans that the executor's queue may not show yet (the
    /// dialogue submits right after planning): robot → seconds, with when it was planned.
    promised: Mutex<Vec<Promise>>,
    /// Robots whose adapters answer `check`/`estimate` but not `assess`.
    per_question: Arc<Mutex<BTreeSet<String>>>,
}

/// A plan's work per robot (seconds), with when it was planned and the plan's id.
type Promise = (std::time::Instant, uuid::Uuid, BTreeMap<String, f64>);

/// How long a plan's work counts as promised before the executor's queue must show it.
const PROMISE_TTL: Duration = Duration::from_secs(5);

enum Reply {
    Check((usize, u32), Result<(), String>),
    Estimate((usize, u32), f64),
    /// The robot gave no estimate, and why.
    NoEstimate((usize, u32), String),
}

/// One robot's share of a plan's questions.
#[derive(Default)]
struct RobotQuestions {
    checks: Vec<u32>,
    estimates: Vec<u32>,
}

/// How long a robot's adapter may take to show it answers `assess` before the planner
/// falls back to one `check`/`estimate` query per question (adapters that predate it).
const ASSESS_PROBE: Duration = Duration::from_millis(250);

/// Asks every robot its questions concurrently, one `assess` round trip per robot (or one
/// query per question for robots in `per_question`, whose adapters do not serve `assess`).
/// A robot that does not answer (or answers with an error) is left without an answer and
/// so unavailable for that question.
pub async fn ask_robots(
    bus: &Bus,
    p: &Prepared,
    deadline: Duration,
    per_question: &Arc<Mutex<BTreeSet<String>>>,
) -> Answers {
    let q = p.questions();
    let mut by_robot: BTreeMap<usize, RobotQuestions> = BTreeMap::new();
    for &(r, a) in &q.checks {
        by_robot.entry(r).or_default().checks.push(a);
    }
    for &(r, s) in &q.estimates {
        by_robot.entry(r).or_default().estimates.push(s);
    }
    let mut set: JoinSet<Vec<Reply>> = JoinSet::new();
    for (r, rq) in by_robot {
        let robot = p.robots[r].id.clone();
        let checks: Vec<RobotAction> = rq
            .checks
            .iter()
            .map(|&a| p.table.actions[a as usize].clone())
            .collect();
        let estimates: Vec<Vec<RobotAction>> = rq
            .estimates
            .iter()
            .map(|&s| p.table.segment_actions(s).cloned().collect())
            .collect();
        let bus = bus.clone();
        let legacy = per_question.clone();
        let span = tracing::debug_span!("assess", robot = %robot);
        set.spawn(tracing::Instrument::instrument(
            async move {
                let req = AssessRequest {
                    robot: robot.clone(),
                    checks,
                    estimates,
                };
                if lock(&legacy).contains(&robot) {
                    return one_by_one(&bus, r, &robot, &rq, req, deadline).await;
                }
                match bus
                    .query::<_, AssessReply>(
                        &keys::robot_assess(&robot),
                        &req,
                        deadline.min(ASSESS_PROBE),
                    )
                    .await
                {
                    Ok(rep) => return assessed(r, &rq, rep),
                    // The adapter itself refused the request: it serves `assess`.
                    Err(BusError::Remote { error, .. }) if error.code != ErrorCode::Internal => {
                        tracing::debug!(robot = %robot, "assess refused: {error}");
                        return vec![];
                    }
                    // No answer (or a timeout): perhaps an adapter without `assess`.
                    Err(e) => tracing::debug!(robot = %robot, "no assess answer: {e}"),
                }
                let replies = one_by_one(&bus, r, &robot, &rq, req, deadline).await;
                if !replies.is_empty() {
                    tracing::info!(robot = %robot, "the adapter does not serve `assess`; asking it one question at a time");
                    lock(&legacy).insert(robot);
                }
                replies
            },
            span,
        ));
    }
    let mut answers = Answers::default();
    while let Some(done) = set.join_next().await {
        match done {
            Ok(replies) => {
                for reply in replies {
                    match reply {
                        Reply::Check(k, v) => {
                            answers.checks.insert(k, v);
                        }
                        Reply::Estimate(k, v) => {
                            answers.estimates.insert(k, v);
                        }
                        Reply::NoEstimate(k, why) => {
                            answers.estimate_errors.insert(k, why);
                        }
                    }
                }
            }
            Err(e) => tracing::warn!("a robot question task failed: {e}"),
        }
    }
    answers
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn verdict(c: CheckReply) -> Result<(), String> {
    if c.ok {
        Ok(())
    } else {
        Err(c.reason.unwrap_or_else(|| "declined".into()))
    }
}

/// The answers of an `assess` reply; a reply of the wrong shape answers nothing.
fn assessed(r: usize, rq: &RobotQuestions, rep: AssessReply) -> Vec<Reply> {
    if rep.checks.len() != rq.checks.len() || rep.estimates.len() != rq.estimates.len() {
        tracing::warn!(robot = %rep.robot, "assess reply of the wrong shape: {} checks and {} estimates for {} and {}", rep.checks.len(), rep.estimates.len(), rq.checks.len(), rq.estimates.len());
        return vec![];
    }
    let mut out = Vec::with_capacity(rq.checks.len() + rq.estimates.len());
    for (&a, c) in rq.checks.iter().zip(rep.checks) {
        out.push(Reply::Check((r, a), verdict(c)));
    }
    for (&s, e) in rq.estimates.iter().zip(rep.estimates) {
        match e.seconds {
            Some(secs) if secs.is_finite() && secs >= 0.0 => {
                out.push(Reply::Estimate((r, s), secs))
            }
            _ => {
                let why = e.error.unwrap_or_else(|| "no estimate given".into());
                tracing::debug!(robot = %rep.robot, "no estimate: {why}");
                out.push(Reply::NoEstimate((r, s), why));
            }
        }
    }
    out
}

/// The per-question protocol: one `check` query per action and one `estimate` per
/// segment, concurrently.
async fn one_by_one(
    bus: &Bus,
    r: usize,
    robot: &str,
    rq: &RobotQuestions,
    req: AssessRequest,
    deadline: Duration,
) -> Vec<Reply> {
    let mut set: JoinSet<Option<Reply>> = JoinSet::new();
    for (&a, action) in rq.checks.iter().zip(req.checks) {
        let (bus, robot) = (bus.clone(), robot.to_string());
        set.spawn(async move {
            let req = CheckRequest {
                robot: robot.clone(),
                action,
            };
            match bus
                .query::<_, CheckReply>(&keys::robot_check(&robot), &req, deadline)
                .await
            {
                Ok(rep) => Some(Reply::Check((r, a), verdict(rep))),
                Err(e) => {
                    tracing::debug!(robot = %robot, "no check answer: {e}");
                    None
                }
            }
        });
    }
    for (&s, actions) in rq.estimates.iter().zip(req.estimates) {
        let (bus, robot) = (bus.clone(), robot.to_string());
        set.spawn(async move {
            let req = EstimateRequest {
                robot: robot.clone(),
                from_location: None,
                actions,
            };
            match bus
                .query::<_, EstimateReply>(&keys::robot_estimate(&robot), &req, deadline)
                .await
            {
                Ok(rep) if rep.seconds.is_finite() && rep.seconds >= 0.0 => {
                    Some(Reply::Estimate((r, s), rep.seconds))
                }
                Ok(rep) => {
                    tracing::debug!(robot = %robot, "unusable estimate {}", rep.seconds);
                    Some(Reply::NoEstimate(
                        (r, s),
                        format!("it estimated {} s", rep.seconds),
                    ))
                }
                Err(BusError::Remote { error, .. }) => {
                    tracing::debug!(robot = %robot, "no estimate: {error}");
                    Some(Reply::NoEstimate((r, s), error.message))
                }
                Err(e) => {
                    tracing::debug!(robot = %robot, "no estimate: {e}");
                    None
                }
            }
        });
    }
    let mut out = vec![];
    while let Some(done) = set.join_next().await {
        if let Ok(Some(reply)) = done {
            out.push(reply);
        }
    }
    out
}

impl Planner {
    /// [`Planner::plan`], then, when asked, hands the plan to the executor (outside the
    /// planning turn: the next plan need not wait for this submit).
    async fn plan_and_submit(&self, req: PlanRequest, submit: bool) -> PlanReply {
        let reply = self.plan(req).await;
        if !submit {
            return reply;
        }
        let PlanReply::Planned { mut plan, .. } = reply else {
            return reply;
        };
        let t = std::time::Instant::now();
        let submitted = self
            .bus
            .query::<_, SubmitReply>(
                keys::EXECUTOR_SUBMIT,
                &SubmitRequest {
                    plan: (*plan).clone(),
                },
                SUBMIT_DEADLINE,
            )
            .await;
        match submitted {
            Ok(r) => {
                tracing::info!(job = %r.job_id, plan = %plan.plan_id, submit_ms = t.elapsed().as_secs_f64() * 1e3, "submitted");
                plan.graph = Arc::new(serde_json::Value::Null);
                PlanReply::Planned {
                    plan,
                    job_id: Some(r.job_id),
                }
            }
            Err(e) => {
                // The caller submits itself (and hears the executor's reason there).
                tracing::warn!(plan = %plan.plan_id, "could not submit the plan: {e}");
                PlanReply::Planned { plan, job_id: None }
            }
        }
    }

    async fn plan(&self, req: PlanRequest) -> PlanReply {
        let _turn = self.turn.lock().await;
        let t0 = std::time::Instant::now();
        let ms = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e3;
        let kb = self.kb.current();
        // The executor's queue only enters the cost: fetch it while preparing and asking.
        let queue = {
            let bus = self.bus.clone();
            tokio::spawn(async move {
                bus.query::<_, QueueReply>(
                    keys::EXECUTOR_QUEUE,
                    &Empty {},
                    Duration::from_millis(300),
                )
                .await
                .unwrap_or_default()
            })
        };
        let alive = self.alive.keys();
        let mut exclude: BTreeMap<String, String> = req
            .exclude_robots
            .iter()
            .map(|r| (r.clone(), "excluded by the request".to_string()))
            .collect();
        for r in kb.robots() {
            if !alive.contains(&keys::robot_alive(&r)) {
                exclude
                    .entry(r)
                    .or_insert_with(|| "no adapter on the bus".to_string());
            }
        }
        let fleet = fleet_from_kb(&kb, &exclude, &BTreeMap::new());
        let t1 = std::time::Instant::now();
        let prepared = match prepare_cached(
            &req.call,
            &kb,
            &self.lib,
            fleet,
            Some(&mut self.paths.lock().unwrap_or_else(|e| e.into_inner())),
        ) {
            Ok(p) => p,
            Err(refusal) => {
                tracing::info!(task = %req.call.task, stage = ?refusal.stage, "refused: {}", refusal.message);
                return PlanReply::Refused { refusal };
            }
        };
        let prepare_ms = ms(t1);
        let t2 = std::time::Instant::now();
        let answers = ask_robots(
            &self.bus,
            &prepared,
            self.cfg.robot_deadline,
            &self.per_question,
        )
        .await;
        let ask_ms = ms(t2);
        let t3 = std::time::Instant::now();
        let queue = queue.await.unwrap_or_default();
        let queue_ms = ms(t3);
        let mut queued = queue.queued_s;
        {
            let mut promised = lock(&self.promised);
            promised
                .retain(|(at, plan, _)| at.elapsed() < PROMISE_TTL && !queue.plans.contains(plan));
            for (_, _, work) in promised.iter() {
                for (robot, secs) in work {
                    *queued.entry(robot.clone()).or_default() += secs;
                }
            }
        }
        let mut prepared = prepared;
        set_queued(&mut prepared.robots, &queued);
        let model = self.cost.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let opts = DecideOptions {
            exhaustive: req.exhaustive,
            explain: req.explain,
            ..Default::default()
        };
        match decide(&prepared, &answers, &model, &opts) {
            Ok(plan) => {
                *self.plans.lock().unwrap_or_else(|e| e.into_inner()) += 1;
                let mut work: BTreeMap<String, f64> = BTreeMap::new();
                for a in &plan.actions {
                    *work.entry(a.robot.clone()).or_default() += a.estimate_s;
                }
                if req.reserve {
                    self.promised
                        .lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .push((std::time::Instant::now(), plan.plan_id, work));
                }
                tracing::info!(task = %req.call.task, robots = ?plan.chosen.robots, cost = plan.chosen.cost.total, queue_ms, prepare_ms, ask_ms, questions = answers.checks.len() + answers.estimates.len(), total_ms = ms(t0), "planned");
                PlanReply::Planned {
                    job_id: None,
                    plan: Box::new(plan),
                }
            }
            Err(refusal) => {
                tracing::info!(task = %req.call.task, stage = ?refusal.stage, "refused: {}", refusal.message);
                PlanReply::Refused { refusal }
            }
        }
    }
}

/// Counts every robot action the executor finished as one use of its skill.
fn record_executed(cost: &Mutex<CostModel>, ev: &JobEvent) {
    if let JobEventKind::Node {
        state: NodeState::Finished,
        skill: Some(skill),
        ..
    } = &ev.kind
    {
        *cost
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .usage
            .entry(skill.clone())
            .or_default() += 1.0;
    }
}

/// Runs the planner until `shutdown` resolves.
pub async fn run(
    cfg: PlannerConfig,
    bus: Bus,
    shutdown: impl Future<Output = ()>,
) -> anyhow::Result<()> {
    let lib = TaskLibrary::load_dir(&cfg.tasks_dir)
        .map_err(|p| anyhow::anyhow!("tasks {} do not load:\n{p}", cfg.tasks_dir.display()))?;
    cfg.cost
        .validate()
        .map_err(|e| anyhow::anyhow!("cost model: {e}"))?;
    let paths = PathCache::unfolded(&lib);
    tracing::info!(
        tasks = paths.tasks_unfolded(),
        "tasks unfolded ahead of the first plan"
    );
    let kb = KbMirror::connect(&bus, Duration::from_secs(30)).await?;
    // A robot whose adapter (re)joins is asked with `assess` again: it may be a new one.
    let per_question: Arc<Mutex<BTreeSet<String>>> = Arc::default();
    let rejoined = per_question.clone();
    let planner = Arc::new(Planner {
        bus: bus.clone(),
        kb,
        lib,
        cost: Mutex::new(cfg.cost.clone()),
        paths: Mutex::new(paths),
        cfg,
        plans: Mutex::new(0),
        turn: tokio::sync::Mutex::new(()),
        alive: {
            let alive =
                skillmesh_bus::AliveSet::follow(&bus, keys::ROBOT_ALIVE_ANY, move |key, alive| {
                    if alive {
                        if let Some(robot) = keys::robot_id_of(key) {
                            lock(&rejoined).remove(robot);
                        }
                    }
                })
                .await?;
            // The tokens already alive arrive as history; give them a moment before serving.
            let since = std::time::Instant::now();
            while alive.keys().is_empty() && since.elapsed() < Duration::from_secs(1) {
                tokio::time::sleep(Duration::from_millis(20)).await;
            }
            alive
        },
        promised: Mutex::new(Vec::new()),
        per_question,
    });
    let events = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let p = planner.clone();
    let usage = tokio::spawn(async move {
        while let Some(incoming) = events.recv().await {
            if let Ok(ev) = incoming.msg {
                record_executed(&p.cost, &ev);
            }
        }
    });
    let mut served = Vec::new();
    for (key, submit) in [(keys::PLANNER_PLAN, false), (keys::PLANNER_SUBMIT, true)] {
        let p = planner.clone();
        served.push(
            bus.serve(key, move |_ctx, req: PlanRequest| {
                let p = p.clone();
                let span = tracing::info_span!("plan", task = %req.call.task, session = req.call.session.as_deref().unwrap_or(""), submit);
                tracing::Instrument::instrument(
                    async move { Ok::<_, ErrorReply>(p.plan_and_submit(req, submit).await) },
                    span,
                )
            })
            .await?,
        );
    }
    let p = planner.clone();
    let _presence = announce(&bus, "planner", move || {
        let mut m = serde_json::Map::new();
        m.insert(
            "plans".into(),
            (*p.plans.lock().unwrap_or_else(|e| e.into_inner())).into(),
        );
        m.insert("tasks".into(), p.lib.tasks.len().into());
        m
    })
    .await?;
    shutdown.await;
    usage.abort();
    tracing::info!("planner stopping");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_finished_robot_actions_count_as_usage() {
        let cost = Mutex::new(CostModel::default());
        let ev = |state, skill: Option<&str>| JobEvent {
            job_id: uuid::Uuid::nil(),
            seq: 0,
            session: None,
            kind: JobEventKind::Node {
                node_id: "n".into(),
                state,
                robot: Some("r".into()),
                skill: skill.map(String::from),
                outcome: None,
                command_id: None,
            },
        };
        record_executed(&cost, &ev(NodeState::Running, Some("grab")));
        record_executed(&cost, &ev(NodeState::Finished, Some("grab")));
        record_executed(&cost, &ev(NodeState::Finished, Some("grab")));
        record_executed(&cost, &ev(NodeState::Failed, Some("move")));
        record_executed(&cost, &ev(NodeState::Finished, None));
        let usage = cost.into_inner().unwrap().usage;
        assert_eq!(usage.get("grab"), Some(&2.0));
        assert_eq!(usage.get("move"), None);
    }
}
