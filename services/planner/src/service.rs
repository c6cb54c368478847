//! Bus wiring: `skillmesh/planner/plan` — prepare, ask the adapters, decide.

use crate::pipeline::{decide, fleet_from_kb, prepare, Answers, CheckKey, EstimateKey, Prepared};
use skillmesh_bus::{announce, Bus};
use skillmesh_kb_client::KbMirror;
use skillmesh_proto::executor::QueueReply;
use skillmesh_proto::planner::{PlanReply, PlanRequest};
use skillmesh_proto::robot::{CheckReply, CheckRequest, EstimateReply, EstimateRequest};
use skillmesh_proto::{keys, Empty, ErrorReply};
use skillmesh_skills::CostModel;
use skillmesh_taskmodel::TaskLibrary;
use std::collections::BTreeMap;
use std::future::Future;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::task::JoinSet;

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
    cfg: PlannerConfig,
    plans: Mutex<u64>,
}

/// Asks every adapter question concurrently; a robot that does not answer is simply
/// left without an answer (and so unavailable for that action).
pub async fn ask_robots(bus: &Bus, p: &Prepared, deadline: Duration) -> Answers {
    let (checks, estimates) = p.questions();
    let mut set: JoinSet<
        Result<
            (
                Option<(CheckKey, Result<(), String>)>,
                Option<(EstimateKey, f64)>,
            ),
            (),
        >,
    > = JoinSet::new();
    for k in checks {
        let Some(action) = p.actions.get(&k.action).cloned() else {
            continue;
        };
        let bus = bus.clone();
        set.spawn(async move {
            let req = CheckRequest {
                robot: k.robot.clone(),
                action,
            };
            match bus
                .query::<_, CheckReply>(&keys::robot_check(&k.robot), &req, deadline)
                .await
            {
                Ok(r) => Ok((
                    Some((
                        k,
                        if r.ok {
                            Ok(())
                        } else {
                            Err(r.reason.unwrap_or_else(|| "declined".into()))
                        },
                    )),
                    None,
                )),
                Err(e) => {
                    tracing::debug!(robot = %k.robot, "no check answer: {e}");
                    Err(())
                }
            }
        });
    }
    for k in estimates {
        let actions: Vec<_> = k
            .actions
            .iter()
            .filter_map(|a| p.actions.get(a).cloned())
            .collect();
        let bus = bus.clone();
        set.spawn(async move {
            let req = EstimateRequest {
                robot: k.robot.clone(),
                from_location: None,
                actions,
            };
            match bus
                .query::<_, EstimateReply>(&keys::robot_estimate(&k.robot), &req, deadline)
                .await
            {
                Ok(r) => Ok((None, Some((k, r.seconds)))),
                Err(_) => Err(()),
            }
        });
    }
    let mut answers = Answers::default();
    while let Some(done) = set.join_next().await {
        if let Ok(Ok((c, e))) = done {
            if let Some((k, v)) = c {
                answers.checks.insert(k, v);
            }
            if let Some((k, v)) = e {
                answers.estimates.insert(k, v);
            }
        }
    }
    answers
}

impl Planner {
    async fn plan(&self, req: PlanRequest) -> PlanReply {
        let kb = self.kb.current();
        let queued: BTreeMap<String, f64> = self
            .bus
            .query::<_, QueueReply>(keys::EXECUTOR_QUEUE, &Empty {}, Duration::from_millis(300))
            .await
            .map(|q| q.queued_s)
            .unwrap_or_default();
        // A robot whose adapter is not on the bus cannot be planned.
        let alive = self
            .bus
            .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(500))
            .await
            .unwrap_or_default();
        let mut exclude = req.exclude_robots.clone();
        for r in kb.robots() {
            if !alive.contains(&keys::robot_alive(&r)) {
                exclude.push(r);
            }
        }
        let robots = fleet_from_kb(&kb, &exclude, &queued);
        let prepared = match prepare(&req.call, &kb, &self.lib, robots) {
            Ok(p) => p,
            Err(refusal) => return PlanReply::Refused { refusal },
        };
        let answers = ask_robots(&self.bus, &prepared, self.cfg.robot_deadline).await;
        let model = self.cost.lock().unwrap().clone();
        match decide(&prepared, &answers, &model, req.exhaustive) {
            Ok(plan) => {
                if let Some(c) = prepared
                    .combinations
                    .iter()
                    .find(|c| c.label == plan.chosen.combination)
                {
                    self.cost.lock().unwrap().record_usage(&c.requirement);
                }
                *self.plans.lock().unwrap() += 1;
                tracing::info!(task = %req.call.task, robots = ?plan.chosen.robots, cost = plan.chosen.cost.total, ms = plan.planning_ms, "planned");
                PlanReply::Planned {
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
    let kb = KbMirror::connect(&bus, Duration::from_secs(30)).await?;
    let planner = Arc::new(Planner {
        bus: bus.clone(),
        kb,
        lib,
        cost: Mutex::new(cfg.cost.clone()),
        cfg,
        plans: Mutex::new(0),
    });
    let p = planner.clone();
    let _plan = bus
        .serve(keys::PLANNER_PLAN, move |_ctx, req: PlanRequest| {
            let p = p.clone();
            let span = tracing::info_span!("plan", task = %req.call.task, session = req.call.session.as_deref().unwrap_or(""));
            async move {
                let _e = span.enter();
                Ok::<_, ErrorReply>(p.plan(req).await)
            }
        })
        .await?;
    let p = planner.clone();
    let _presence = announce(&bus, "planner", move || {
        let mut m = serde_json::Map::new();
        m.insert("plans".into(), (*p.plans.lock().unwrap()).into());
        m.insert("tasks".into(), p.lib.tasks.len().into());
        m
    })
    .await?;
    shutdown.await;
    tracing::info!("planner stopping");
    Ok(())
}
