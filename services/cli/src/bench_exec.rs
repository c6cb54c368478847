//! `skillmesh bench exec`: robot commands per second through one executor, and dispatch
//! latency (plan submitted → first command at an adapter).
//!
//! Everything runs in this process but talks over Zenoh on loopback TCP, each component
//! with its own session, as a client of an embedded router: the KB service (mrk40 KB,
//! only for the executor's mirror), one executor journaling (fsynced, group commit) to a
//! temporary folder, and simulated adapters with zero durations (`sim_speed` 0) serving
//! the benchmark's robots. Plans are built here (a task of `commands` sequential `ping`
//! robot nodes, one robot per job), so the planner is not part of what is measured.

use serde_json::json;
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_proto::executor::{JobEvent, JobEventKind, SubmitReply, SubmitRequest};
use skillmesh_proto::planner::{Chosen, CostBreakdown, Plan, PlannedAction};
use skillmesh_proto::robot::{CommandEvent, CommandLog, CommandState};
use skillmesh_proto::{keys, Empty, TaskCall};
use skillmesh_sim_robots::{RobotInfo, SimConfig, Site};
use skillmesh_taskmodel::TaskLibrary;
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::watch;
use uuid::Uuid;

#[derive(clap::Args)]
pub struct Args {
    /// Print JSON (the only form of this benchmark's report).
    #[arg(long)]
    pub json: bool,
    /// Simulated robots (one job per robot runs at once in the throughput phase).
    #[arg(long, default_value_t = 100)]
    pub robots: usize,
    /// Adapter sessions the robots are spread over.
    #[arg(long, default_value_t = 4)]
    pub adapters: usize,
    /// Robot commands per job in the throughput phase.
    #[arg(long, default_value_t = 20)]
    pub commands: usize,
    /// Jobs submitted one after the other (on an idle executor) for the latency figures.
    #[arg(long, default_value_t = 300)]
    pub latency_jobs: usize,
    /// Where the executor's journal is fsynced (default: a fresh folder under the system
    /// temp dir, i.e. the disk; e.g. `/dev/shm/x` to see the cost without the disk).
    #[arg(long)]
    pub journal_dir: Option<std::path::PathBuf>,
}

const SKILLS: &str = r#"
skills:
  ping:
    description: A zero-length robot command (benchmark).
    outcomes: [success, error]
"#;

const LOCATION: &str = "storage";

/// A task of `n` sequential `ping` nodes at the storage.
fn task_yaml(n: usize) -> String {
    let mut s = format!(
        "id: bench_ping\ndescription: benchmark\ncallable: true\nnodes:\n  - id: start\n    type: entry\n    next: {}\n",
        if n == 0 { "done".to_string() } else { "p0".to_string() }
    );
    for i in 0..n {
        let next = if i + 1 == n {
            "done".to_string()
        } else {
            format!("p{}", i + 1)
        };
        s.push_str(&format!(
            "  - {{id: p{i}, type: robot, skill: ping, location: \"'{LOCATION}'\", on: {{success: {next}, error: done}}}}\n"
        ));
    }
    s.push_str("  - {id: done, type: end}\n");
    s
}

fn graph(n: usize) -> anyhow::Result<serde_json::Value> {
    let yaml = task_yaml(n);
    let lib = TaskLibrary::from_sources(
        Some(("bench_skills.yaml", SKILLS)),
        &[("bench.yaml", &yaml)],
    );
    if !lib.load_problems.is_empty() {
        anyhow::bail!("benchmark task: {:?}", lib.load_problems);
    }
    let g = skillmesh_taskmodel::unfold(&lib, "bench_ping")
        .map_err(|p| anyhow::anyhow!("benchmark task does not unfold: {p:?}"))?;
    Ok(serde_json::to_value(g)?)
}

fn plan_for(graph: &serde_json::Value, n: usize, robot: &str) -> Plan {
    let node = |i: usize| format!("p{i}");
    Plan {
        plan_id: Uuid::new_v4(),
        call: TaskCall {
            task: "bench_ping".into(),
            args: BTreeMap::new(),
            session: None,
            worker_location: None,
            lang: None,
        },
        args: BTreeMap::new(),
        graph: std::sync::Arc::new(graph.clone()),
        kb_revision: 0,
        itax: "ID".into(),
        chosen: Chosen {
            combination: "bench".into(),
            robots: vec![robot.to_string()],
            assignment: (0..n).map(|i| (node(i), robot.to_string())).collect(),
            bindings: BTreeMap::new(),
            cost: CostBreakdown {
                total: 0.0,
                robots: vec![],
            },
        },
        actions: (0..n)
            .map(|i| PlannedAction {
                node_id: node(i),
                robot: robot.to_string(),
                skill: "ping".into(),
                location: LOCATION.into(),
                inputs: BTreeMap::new(),
                estimate_s: 0.0,
            })
            .collect(),
        selector_choices: BTreeMap::new(),
        requirements: vec![],
        candidates: vec![],
        rejected: vec![],
        explanation: vec![],
        combinations_considered: 0,
        planning_ms: 0.0,
    }
}

fn percentile(sorted_ms: &[f64], p: f64) -> f64 {
    if sorted_ms.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted_ms.len() as f64 - 1.0) * p).round() as usize;
    sorted_ms[i.min(sorted_ms.len() - 1)]
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// First command event per job, and final job events, as they arrive here.
#[derive(Default)]
struct Seen {
    first_command: HashMap<Uuid, Instant>,
    ended: HashMap<Uuid, (Instant, String)>,
    done_events: u64,
}

pub async fn run(a: Args) -> anyhow::Result<serde_json::Value> {
    anyhow::ensure!(a.robots > 0 && a.adapters > 0, "need robots and adapters");
    let endpoint = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&endpoint)).await?;
    let open = || async { Bus::open(&BusConfig::client(&endpoint)).await };
    let scratch = std::env::temp_dir().join(format!("skillmesh-bench-exec-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    let (stop_tx, stop_rx) = watch::channel(false);
    let stopped = |mut rx: watch::Receiver<bool>| async move {
        let _ = rx.wait_for(|s| *s).await;
    };
    let mut tasks = Vec::new();

    // KB (the executor mirrors it).
    let repo_kb = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../kb/mrk40");
    let kb_dir = if repo_kb.exists() {
        repo_kb
    } else {
        std::path::PathBuf::from("kb/mrk40")
    };
    let kb_cfg = skillmesh_kb_service::KbServiceConfig {
        kb_dir,
        state_dir: scratch.join("kb"),
    };
    let kb_bus = open().await?;
    tasks.push(tokio::spawn({
        let s = stopped(stop_rx.clone());
        async move {
            if let Err(e) = skillmesh_kb_service::run(kb_cfg, kb_bus, s).await {
                eprintln!("bench: kb: {e}");
            }
        }
    }));

    // Adapters: robots bench_0.. spread over `adapters` sessions.
    let site = Site::default();
    for k in 0..a.adapters {
        let mut cfg = SimConfig::new("BenchBot");
        cfg.sim_speed = 0.0;
        cfg.instance = Some(format!("bench{k}"));
        cfg.site = site.clone();
        cfg.robots = (0..a.robots)
            .filter(|i| i % a.adapters == k)
            .map(|i| {
                RobotInfo::new(format!("bench_{i}"), "BenchBot", LOCATION)
                    .with_skill("ping", &[LOCATION])
            })
            .collect();
        if cfg.robots.is_empty() {
            continue;
        }
        let bus = open().await?;
        let s = stopped(stop_rx.clone());
        tasks.push(tokio::spawn(async move {
            if let Err(e) = skillmesh_sim_robots::run(cfg, bus, s).await {
                eprintln!("bench: adapter: {e}");
            }
        }));
    }

    // The executor.
    let journal_dir = a
        .journal_dir
        .clone()
        .map(|d| d.join(format!("bench-exec-{}", std::process::id())))
        .unwrap_or_else(|| scratch.join("executor"));
    let exec_cfg = skillmesh_executor_service::ExecutorConfig {
        state_dir: journal_dir.clone(),
        ..Default::default()
    };
    let exec_bus = open().await?;
    tasks.push(tokio::spawn({
        let s = stopped(stop_rx.clone());
        async move {
            if let Err(e) = skillmesh_executor_service::run(exec_cfg, exec_bus, s).await {
                eprintln!("bench: executor: {e}");
            }
        }
    }));

    // The benchmark's own client session.
    let bus = open().await?;
    bus.wait_alive(
        &keys::service_alive("executor", "*"),
        Duration::from_secs(60),
    )
    .await
    .map_err(|e| anyhow::anyhow!("the executor did not come up: {e}"))?;
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let alive = bus
            .alive(keys::ROBOT_ALIVE_ANY, Duration::from_secs(2))
            .await?;
        if alive.len() >= a.robots {
            break;
        }
        anyhow::ensure!(
            Instant::now() < deadline,
            "only {} of {} robots came up",
            alive.len(),
            a.robots
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    // Let the executor's liveliness view settle.
    tokio::time::sleep(Duration::from_millis(500)).await;

    let seen = Arc::new(Mutex::new(Seen::default()));
    let commands = bus
        .subscribe::<CommandEvent>(keys::ROBOT_OUTCOME_ANY)
        .await?;
    let s = seen.clone();
    tasks.push(tokio::spawn(async move {
        while let Some(i) = commands.recv().await {
            let Ok(ev) = i.msg else { continue };
            let now = Instant::now();
            let mut g = s.lock().unwrap();
            g.first_command.entry(ev.job_id).or_insert(now);
            if matches!(ev.state, CommandState::Done { .. }) {
                g.done_events += 1;
            }
        }
    }));
    let jobs = bus.subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY).await?;
    let s = seen.clone();
    tasks.push(tokio::spawn(async move {
        while let Some(i) = jobs.recv().await {
            let Ok(ev) = i.msg else { continue };
            if let JobEventKind::Job { state, .. } = ev.kind {
                if state.is_final() {
                    s.lock()
                        .unwrap()
                        .ended
                        .insert(ev.job_id, (Instant::now(), format!("{state:?}")));
                }
            }
        }
    }));

    let wait_end = |ids: Vec<Uuid>, within: Duration| {
        let seen = seen.clone();
        async move {
            let start = Instant::now();
            loop {
                {
                    let g = seen.lock().unwrap();
                    if ids.iter().all(|id| g.ended.contains_key(id)) {
                        return Ok(());
                    }
                }
                if start.elapsed() > within {
                    let g = seen.lock().unwrap();
                    let open = ids.iter().filter(|id| !g.ended.contains_key(id)).count();
                    anyhow::bail!("{open} of {} jobs did not end within {within:?}", ids.len());
                }
                tokio::time::sleep(Duration::from_micros(200)).await;
            }
        }
    };

    // Phase 0: the bus alone, a query to an adapter and back (the floor of every hop).
    let mut rtt = Vec::new();
    for i in 0..a.latency_jobs {
        let t = Instant::now();
        let _: skillmesh_proto::robot::RobotState = bus
            .query(
                &keys::robot_state(&format!("bench_{}", i % a.robots)),
                &Empty {},
                Duration::from_secs(10),
            )
            .await?;
        rtt.push(t.elapsed().as_secs_f64() * 1000.0);
    }
    rtt.sort_by(|x, y| x.partial_cmp(y).unwrap());

    // Phase 1: dispatch latency, one single-command job at a time on an idle executor.
    let one = graph(1)?;
    let mut latencies = Vec::new();
    let mut acks = Vec::new();
    let (fsync0, rec0) = skillmesh_executor_service::journal_stats();
    for i in 0..a.latency_jobs {
        let robot = format!("bench_{}", i % a.robots);
        let plan = plan_for(&one, 1, &robot);
        let submitted = Instant::now();
        let r: SubmitReply = bus
            .query(
                keys::EXECUTOR_SUBMIT,
                &SubmitRequest { plan },
                Duration::from_secs(10),
            )
            .await?;
        acks.push(submitted.elapsed().as_secs_f64() * 1000.0);
        wait_end(vec![r.job_id], Duration::from_secs(30)).await?;
        let first = seen.lock().unwrap().first_command.get(&r.job_id).copied();
        let first =
            first.ok_or_else(|| anyhow::anyhow!("job {} ended without a command", r.job_id))?;
        latencies.push(first.duration_since(submitted).as_secs_f64() * 1000.0);
    }
    latencies.sort_by(|x, y| x.partial_cmp(y).unwrap());
    acks.sort_by(|x, y| x.partial_cmp(y).unwrap());
    let (fsync1, rec1) = skillmesh_executor_service::journal_stats();

    // Phase 2: throughput, one job of `commands` commands per robot, all at once.
    let many = graph(a.commands)?;
    let done_before = seen.lock().unwrap().done_events;
    let start = Instant::now();
    let mut ids = Vec::new();
    let submits: Vec<_> = (0..a.robots)
        .map(|i| {
            let bus = bus.clone();
            let plan = plan_for(&many, a.commands, &format!("bench_{i}"));
            tokio::spawn(async move {
                bus.query::<_, SubmitReply>(
                    keys::EXECUTOR_SUBMIT,
                    &SubmitRequest { plan },
                    Duration::from_secs(30),
                )
                .await
            })
        })
        .collect();
    for s in submits {
        ids.push(s.await??.job_id);
    }
    wait_end(ids.clone(), Duration::from_secs(300)).await?;
    let elapsed = start.elapsed().as_secs_f64();
    let (fsync2, rec2) = skillmesh_executor_service::journal_stats();
    let done_events = seen.lock().unwrap().done_events - done_before;
    let failed: Vec<String> = {
        let g = seen.lock().unwrap();
        ids.iter()
            .filter_map(|id| {
                g.ended
                    .get(id)
                    .filter(|(_, s)| s != "Succeeded")
                    .map(|(_, s)| s.clone())
            })
            .collect()
    };
    // What the adapters executed, from their own command logs.
    let mut executed = 0usize;
    let mut duplicates = 0usize;
    for i in 0..a.robots {
        let log: CommandLog = bus
            .query(
                &keys::robot_log(&format!("bench_{i}")),
                &Empty {},
                Duration::from_secs(10),
            )
            .await?;
        let unique: std::collections::HashSet<_> = log.executed.iter().collect();
        duplicates += log.executed.len() - unique.len();
        executed += log.executed.len();
    }
    let throughput_commands = a.robots * a.commands;

    let _ = stop_tx.send(true);
    for t in tasks {
        t.abort();
    }
    bus.close().await;
    router.close().await;
    let _ = std::fs::remove_dir_all(&scratch);
    let _ = std::fs::remove_dir_all(&journal_dir);

    let latency_records = rec1 - rec0;
    let latency_fsyncs = fsync1 - fsync0;
    Ok(json!({
        "benchmark": "exec",
        "build": if cfg!(debug_assertions) { "debug" } else { "release" },
        "transport": "zenoh tcp loopback, every component its own session, one process",
        "journal_dir": journal_dir.display().to_string(),
        "robots": a.robots,
        "adapter_sessions": a.adapters,
        "sim_speed": 0,
        "dispatch_latency": {
            "what": "SubmitRequest sent → first CommandEvent (running) of the job seen from the adapter, single-command jobs one at a time",
            "jobs": latencies.len(),
            "p50_ms": round3(percentile(&latencies, 0.50)),
            "p90_ms": round3(percentile(&latencies, 0.90)),
            "p99_ms": round3(percentile(&latencies, 0.99)),
            "max_ms": round3(latencies.last().copied().unwrap_or(f64::NAN)),
            "submit_acknowledged_p50_ms": round3(percentile(&acks, 0.50)),
            "submit_acknowledged_p99_ms": round3(percentile(&acks, 0.99)),
            "bus_query_round_trip_p50_ms": round3(percentile(&rtt, 0.50)),
            "bus_query_round_trip_p99_ms": round3(percentile(&rtt, 0.99)),
            "journal_fsyncs": latency_fsyncs,
            "journal_records": latency_records,
        },
        "throughput": {
            "jobs": a.robots,
            "commands_per_job": a.commands,
            "commands": throughput_commands,
            "executed_by_adapters": executed - a.latency_jobs,
            "done_events": done_events,
            "duplicate_command_ids": duplicates,
            "jobs_not_succeeded": failed,
            "seconds": round3(elapsed),
            "commands_per_s": round3(throughput_commands as f64 / elapsed),
            "journal_fsyncs": fsync2 - fsync1,
            "journal_records": rec2 - rec1,
            "records_per_fsync": round3((rec2 - rec1) as f64 / (fsync2 - fsync1).max(1) as f64),
        },
        "journal": "fsync (sync_data) before each command is sent and before a job is acknowledged; group commit: one fsync covers every record queued meanwhile",
    }))
}
