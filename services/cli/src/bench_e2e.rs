//! `skillmesh bench e2e`: how long from an utterance entering the bus to the first robot
//! command reaching an adapter, with every service its own process (the benchmark).
//!
//! The bench starts a mesh (`skillmesh up --detach --sim-speed 0` on a free port, stopped at
//! the end) unless `--mesh` names a running one. Each sample is a fresh session: the bench
//! publishes a `UserUtterance` on `skillmesh/dialogue/{s}/user` and timestamps, on its own
//! clock, what it hears back — the dialogue's announcement (NLU + planning done), the job's
//! first event (submitted), the executor's first node `running` event, and the adapter's
//! first `CommandEvent` `running` on `skillmesh/robot/*/outcome` (the figure). Utterances
//! alternate between bringing the housing to the workbench and returning it to the storage,
//! so the KB stays valid for as many samples as wanted; each job is waited for before the
//! next utterance (not timed).

use serde_json::json;
use skillmesh_bus::{Bus, BusConfig};
use skillmesh_proto::dialogue::{SystemKind, SystemUtterance, UserUtterance};
use skillmesh_proto::executor::{JobEvent, JobEventKind, NodeState};
use skillmesh_proto::keys;
use skillmesh_proto::nlu::{ParseReply, ParseRequest};
use skillmesh_proto::robot::{CommandEvent, CommandState};
use std::collections::HashMap;
use std::time::{Duration, Instant};
use tokio::sync::mpsc;
use uuid::Uuid;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON (the only form of this benchmark's report).
    #[arg(long)]
    pub json: bool,
    /// Timed utterances.
    #[arg(long, default_value_t = 200)]
    pub utterances: usize,
    /// Untimed utterances first (caches, connections, the NLU model).
    #[arg(long, default_value_t = 10)]
    pub warmup: usize,
    /// Use this running mesh (router endpoint, MRK4.0 scenario) instead of starting one.
    #[arg(long)]
    pub mesh: Option<String>,
    /// Give up on one sample after this many seconds.
    #[arg(long, default_value_t = 30)]
    pub sample_timeout: u64,
}

/// Sentences for the two directions; the first one the NLU accepts outright (≥ 0.8, so no
/// confirmation question) is used.
const BRING: [&str; 6] = [
    "Please bring me the EdelGold B-",
    "bring me the EdelGold B-",
    "bring me EdelGold B-",
    "I need the EdelGold B-",
    "hand me the EdelGold B-",
    "Could you bring me the EdelGold B-",
];
const RETURN: [&str; 5] = [
    "Move the EdelGold B- to the storage",
    "move EdelGold B- to storage",
    "Please move the EdelGold B- to the storage",
    "Take the EdelGold B- to the storage",
    "put the EdelGold B- on the storage",
];

enum Heard {
    System(SystemUtterance),
    Job(JobEvent),
    Command(CommandEvent),
}

/// Percentile of sorted values (nearest rank).
fn pct(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

fn summary(mut v: Vec<f64>) -> serde_json::Value {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let mean = if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    };
    let r = |x: f64| (x * 1000.0).round() / 1000.0;
    json!({
        "n": v.len(),
        "p50_ms": r(pct(&v, 50.0)),
        "p90_ms": r(pct(&v, 90.0)),
        "p99_ms": r(pct(&v, 99.0)),
        "max_ms": r(v.last().copied().unwrap_or(f64::NAN)),
        "mean_ms": r(mean),
    })
}

/// The first sentence of `candidates` the NLU reads as `intent` with confidence ≥ 0.8 (no
/// confirmation question); else the best one read as `intent` (its confirmation is answered
/// and the sample is timed from the "yes").
async fn pick(bus: &Bus, candidates: &[&str], intent: &str) -> anyhow::Result<(String, f64)> {
    let mut seen = vec![];
    let mut best: Option<(String, f64)> = None;
    for c in candidates {
        let req = ParseRequest {
            text: c.to_string(),
            lang: Some("en".into()),
            intents: vec![],
        };
        let r: ParseReply = bus
            .query(keys::NLU_PARSE, &req, Duration::from_secs(30))
            .await?;
        if r.intent == intent && r.confidence >= 0.8 {
            return Ok((c.to_string(), r.confidence));
        }
        if r.intent == intent
            && r.confidence >= 0.5
            && best.as_ref().is_none_or(|b| b.1 < r.confidence)
        {
            best = Some((c.to_string(), r.confidence));
        }
        seen.push(format!("{c:?} → {} {:.2}", r.intent, r.confidence));
    }
    best.ok_or_else(|| {
        anyhow::anyhow!("no sentence the NLU reads as {intent}: {}", seen.join("; "))
    })
}

/// The two big queries on the path timed from the bench itself (a round trip each, so two
/// loopback hops plus the work): an NLU parse of the bring sentence and a plan for it.
async fn direct_hops(bus: &Bus, bring: &str) -> serde_json::Value {
    let (mut nlu, mut plan) = (vec![], vec![]);
    for _ in 0..30 {
        let req = ParseRequest {
            text: bring.to_string(),
            lang: Some("en".into()),
            intents: vec![],
        };
        let t = Instant::now();
        if bus
            .query::<_, ParseReply>(keys::NLU_PARSE, &req, Duration::from_secs(10))
            .await
            .is_ok()
        {
            nlu.push(t.elapsed().as_secs_f64() * 1000.0);
        }
        let call = skillmesh_proto::TaskCall {
            task: "bring_object".into(),
            args: [("object".to_string(), json!("edelgold_b_minus"))].into(),
            session: None,
            worker_location: Some("workbench".into()),
            lang: Some("en".into()),
        };
        let req = skillmesh_proto::planner::PlanRequest {
            call,
            exclude_robots: vec![],
            exhaustive: false,
            reserve: false,
            explain: false,
        };
        let t = Instant::now();
        if bus
            .query::<_, skillmesh_proto::planner::PlanReply>(
                keys::PLANNER_PLAN,
                &req,
                Duration::from_secs(10),
            )
            .await
            .is_ok()
        {
            plan.push(t.elapsed().as_secs_f64() * 1000.0);
        }
    }
    let (one, all) = robot_state_floor(bus).await;
    json!({
        "nlu_parse_query": summary(nlu),
        "planner_plan_query": summary(plan),
        "robot_state_query_one": summary(one),
        "robot_state_query_all_concurrently": summary(all),
    })
}

/// The bus floor under the planner's `assess` round trip: a `state` query (answered from
/// the adapter's memory) to one robot, and to every robot at once the way the planner asks.
async fn robot_state_floor(bus: &Bus) -> (Vec<f64>, Vec<f64>) {
    use skillmesh_proto::robot::RobotState;
    use skillmesh_proto::Empty;
    let robots: Vec<String> = match bus
        .query_n::<_, RobotState>(keys::ROBOT_STATE_ANY, &Empty {}, Duration::from_secs(5), 1)
        .await
    {
        Ok(r) => r
            .into_iter()
            .filter_map(|(_, s)| s.ok().map(|s| s.robot))
            .collect(),
        Err(_) => vec![],
    };
    let (mut one, mut all) = (vec![], vec![]);
    let Some(first) = robots.first() else {
        return (one, all);
    };
    let ask = |id: String| {
        let bus = bus.clone();
        async move {
            bus.query::<_, RobotState>(&keys::robot_state(&id), &Empty {}, Duration::from_secs(5))
                .await
                .is_ok()
        }
    };
    for _ in 0..30 {
        let t = Instant::now();
        if ask(first.clone()).await {
            one.push(t.elapsed().as_secs_f64() * 1000.0);
        }
        let t = Instant::now();
        let mut set = tokio::task::JoinSet::new();
        for id in &robots {
            set.spawn(ask(id.clone()));
        }
        let mut ok = true;
        while let Some(r) = set.join_next().await {
            ok &= r.unwrap_or(false);
        }
        if ok {
            all.push(t.elapsed().as_secs_f64() * 1000.0);
        }
    }
    (one, all)
}

/// Times of one sample, in ms after the utterance was published.
#[derive(Default)]
struct Sample {
    announce: Option<f64>,
    job_event: Option<f64>,
    node_running: Option<f64>,
    command_running: Option<f64>,
    job: Option<Uuid>,
    ended: bool,
    refused: Option<String>,
    /// The NLU was unsure; the sample is timed from the "yes".
    confirmed: bool,
}

pub async fn run(a: Args) -> anyhow::Result<serde_json::Value> {
    let (endpoint, _own) = match &a.mesh {
        Some(ep) => (ep.clone(), None),
        None => {
            let m = crate::bench_mesh::OwnMesh::start(
                &crate::bench_mesh::checkout_root(None),
                "mrk40",
                0.0,
            )?;
            (m.endpoint.clone(), Some(m))
        }
    };
    let bus = Bus::open(&BusConfig::client(&endpoint)).await?;
    for s in ["dialogue", "nlu", "planner", "executor", "kb"] {
        bus.wait_alive(&keys::service_alive(s, "*"), Duration::from_secs(60))
            .await
            .map_err(|e| anyhow::anyhow!("service {s} is not up: {e}"))?;
    }
    let (tx, mut rx) = mpsc::unbounded_channel::<(Instant, Heard)>();
    let system = bus
        .subscribe::<SystemUtterance>("skillmesh/dialogue/*/system")
        .await?;
    let jobs = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let outcomes = bus
        .subscribe::<CommandEvent>(keys::ROBOT_OUTCOME_ANY)
        .await?;
    let t = tx.clone();
    tokio::spawn(async move {
        while let Some(i) = system.recv().await {
            if let Ok(m) = i.msg {
                let _ = t.send((Instant::now(), Heard::System(m)));
            }
        }
    });
    let t = tx.clone();
    tokio::spawn(async move {
        while let Some(i) = jobs.recv().await {
            if let Ok(m) = i.msg {
                let _ = t.send((Instant::now(), Heard::Job(m)));
            }
        }
    });
    tokio::spawn(async move {
        while let Some(i) = outcomes.recv().await {
            if let Ok(m) = i.msg {
                let _ = tx.send((Instant::now(), Heard::Command(m)));
            }
        }
    });
    let (bring, bring_conf) = pick(&bus, &BRING, "bring_object").await?;
    let (ret, ret_conf) = pick(&bus, &RETURN, "move_object").await?;
    // Subscriptions need a moment to be known to the router.
    tokio::time::sleep(Duration::from_millis(300)).await;

    let run_id = &Uuid::new_v4().to_string()[..8];
    let mut total = vec![];
    let (mut to_announce, mut to_job, mut to_node) = (vec![], vec![], vec![]);
    let mut failures = vec![];
    let mut confirmed = 0usize;
    // Command events seen before their job was known to be ours.
    let mut commands: HashMap<Uuid, Instant> = HashMap::new();
    let mut nodes: HashMap<Uuid, Instant> = HashMap::new();
    for i in 0..a.warmup + a.utterances {
        let session = format!("bench-{run_id}-{i}");
        let text = if i % 2 == 0 { &bring } else { &ret };
        let u = UserUtterance {
            text: text.clone(),
            lang: Some("en".into()),
            asr_confidence: None,
            worker_location: Some("workbench".into()),
            utterance_id: Some(Uuid::new_v4()),
        };
        let key = keys::dialogue_user(&session);
        let mut t0 = Instant::now();
        bus.publish(&key, &u).await?;
        let ms = |t: Instant, t0: Instant| t.saturating_duration_since(t0).as_secs_f64() * 1000.0;
        let mut s = Sample::default();
        let deadline = t0 + Duration::from_secs(a.sample_timeout);
        while !(s.ended && s.command_running.is_some()) && s.refused.is_none() {
            let left = deadline.saturating_duration_since(Instant::now());
            let Ok(Some((at, heard))) = tokio::time::timeout(left, rx.recv()).await else {
                break;
            };
            match heard {
                Heard::System(m) if m.session == session => match m.kind {
                    SystemKind::Announce => {
                        s.announce.get_or_insert(ms(at, t0));
                    }
                    SystemKind::Done | SystemKind::Failure if m.job_id.is_none() => {
                        s.refused = Some(m.text)
                    }
                    SystemKind::Confirm if !s.confirmed => {
                        // Mid confidence: answer yes and time from the answer.
                        s.confirmed = true;
                        t0 = Instant::now();
                        let yes = UserUtterance {
                            text: "yes".into(),
                            utterance_id: Some(Uuid::new_v4()),
                            ..u.clone()
                        };
                        bus.publish(&key, &yes).await?;
                    }
                    SystemKind::Question | SystemKind::Confirm | SystemKind::Rephrase => {
                        s.refused = Some(m.text)
                    }
                    _ => {}
                },
                Heard::System(_) => {}
                Heard::Job(ev) => {
                    if ev.session.as_deref() != Some(session.as_str()) {
                        continue;
                    }
                    s.job.get_or_insert(ev.job_id);
                    s.job_event.get_or_insert(ms(at, t0));
                    match &ev.kind {
                        JobEventKind::Node {
                            state: NodeState::Running,
                            ..
                        } => {
                            nodes.entry(ev.job_id).or_insert(at);
                        }
                        JobEventKind::Job { state, reason } if state.is_final() => {
                            s.ended = true;
                            if *state != skillmesh_proto::executor::JobState::Succeeded {
                                failures.push(format!("{text:?}: job {state:?} {reason:?}"));
                            }
                        }
                        _ => {}
                    }
                }
                Heard::Command(c) => {
                    if matches!(c.state, CommandState::Running { .. }) {
                        commands.entry(c.job_id).or_insert(at);
                    }
                }
            }
            if let Some(j) = s.job {
                if let Some(t) = commands.get(&j) {
                    s.command_running.get_or_insert(ms(*t, t0));
                }
                if let Some(t) = nodes.get(&j) {
                    s.node_running.get_or_insert(ms(*t, t0));
                }
            }
        }
        if let Some(r) = s.refused {
            failures.push(format!("{text:?}: {r}"));
            continue;
        }
        if !s.ended {
            failures.push(format!("{text:?}: no end within {} s", a.sample_timeout));
        }
        if i < a.warmup {
            continue;
        }
        if s.confirmed {
            confirmed += 1;
        }
        if let Some(c) = s.command_running {
            total.push(c);
        }
        if let Some(x) = s.announce {
            to_announce.push(x);
        }
        if let Some(x) = s.job_event {
            to_job.push(x);
        }
        if let Some(x) = s.node_running {
            to_node.push(x);
        }
        // Let every mirror (planner, dialogue) take in the job's KB effects.
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let hops = direct_hops(&bus, &bring).await;
    bus.close().await;
    Ok(json!({
        "benchmark": "e2e",
        "what": "utterance published on skillmesh/dialogue/{s}/user → first CommandEvent running on skillmesh/robot/*/outcome, every service its own process, sim speed 0",
        "mesh": if a.mesh.is_some() { "given" } else { "started by the bench" },
        "utterances": [ {"text": bring, "confidence": bring_conf}, {"text": ret, "confidence": ret_conf} ],
        "samples": total.len(),
        "samples_confirmed_first": confirmed,
        "warmup": a.warmup,
        "utterance_to_first_command": summary(total),
        "stages": {
            "utterance_to_announce": summary(to_announce),
            "utterance_to_first_job_event": summary(to_job),
            "utterance_to_first_node_running": summary(to_node),
        },
        "hops_measured_directly": hops,
        "failures": failures,
    }))
}
