//! The execution queue against real adapter processes over Zenoh (issue 5): jobs reach
//! the KB, parallel branches overlap, modelled failures take their transitions, robot and
//! executor crashes are survived, the Python adapter plugs in, and jobs can be paused,
//! resumed, cancelled and re-planned when the world changes.
//!
//! Meshes are started one at a time (a lock), so the 2-core machine is not swamped.

use skillmesh_bus::Bus;
use skillmesh_integration_tests::*;
use skillmesh_proto::executor::{
    ControlAction, JobControl, JobEvent, JobEventKind, JobState, JobView, NodeState, SubmitReply,
    SubmitRequest,
};
use skillmesh_proto::kb::{Change, ChangeSet, ConceptDef, InstanceDef, LocationSpec};
use skillmesh_proto::planner::{Plan, PlanReply, PlanRequest};
use skillmesh_proto::robot::{
    CancelRequest, CommandLog, CommandReply, CommandState, InjectFailure, InjectReply, RobotState,
};
use skillmesh_proto::service::UpdateReply;
use skillmesh_proto::{keys, Empty, TaskCall};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use uuid::Uuid;

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");
static ONE_MESH_AT_A_TIME: tokio::sync::Mutex<()> = tokio::sync::Mutex::const_new(());
const LONG: Duration = Duration::from_secs(60);

fn location(view: &serde_json::Value) -> String {
    view["properties"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "location")
        .and_then(|p| p["value"].as_str())
        .unwrap_or_default()
        .to_string()
}

fn kb_location(mesh: &Mesh, id: &str) -> String {
    location(&mesh.cli_json(&["kb", "show", id, "--json"]))
}

async fn plan(bus: &Bus, call: &str) -> Plan {
    let req = PlanRequest {
        call: TaskCall::parse(call).unwrap(),
        exclude_robots: vec![],
        exhaustive: false,
        reserve: false,
        explain: false,
    };
    match bus
        .query::<_, PlanReply>(keys::PLANNER_PLAN, &req, LONG)
        .await
        .unwrap()
    {
        PlanReply::Planned { plan, .. } => *plan,
        PlanReply::Refused { refusal } => panic!("{call} refused: {refusal:?}"),
    }
}

async fn submit(bus: &Bus, plan: Plan) -> Uuid {
    let r: SubmitReply = bus
        .query(keys::EXECUTOR_SUBMIT, &SubmitRequest { plan }, LONG)
        .await
        .unwrap();
    r.job_id
}

async fn control(bus: &Bus, job: Uuid, action: ControlAction) -> Result<JobView, String> {
    bus.query::<_, JobView>(
        keys::EXECUTOR_CONTROL,
        &JobControl {
            job_id: job,
            action,
        },
        Duration::from_secs(10),
    )
    .await
    .map_err(|e| e.to_string())
}

async fn kb_update(bus: &Bus, changes: Vec<Change>) {
    let _: UpdateReply = bus
        .query(
            keys::KB_UPDATE,
            &ChangeSet {
                expected_revision: None,
                changes,
            },
            Duration::from_secs(10),
        )
        .await
        .unwrap();
}

/// Every job event seen on the bus, with the moment it arrived here.
#[derive(Clone)]
struct Events(Arc<Mutex<Vec<(Instant, JobEvent)>>>);

impl Events {
    async fn follow(bus: &Bus) -> Events {
        let sub = bus
            .subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY)
            .await
            .unwrap();
        let all = Arc::new(Mutex::new(Vec::new()));
        let a = all.clone();
        tokio::spawn(async move {
            while let Some(i) = sub.recv().await {
                if let Ok(ev) = i.msg {
                    a.lock().unwrap().push((Instant::now(), ev));
                }
            }
        });
        Events(all)
    }

    fn of(&self, job: Uuid) -> Vec<(Instant, JobEvent)> {
        let mut v: Vec<_> = self
            .0
            .lock()
            .unwrap()
            .iter()
            .filter(|(_, e)| e.job_id == job)
            .cloned()
            .collect();
        v.sort_by_key(|(_, e)| e.seq);
        v.dedup_by_key(|(_, e)| e.seq);
        v
    }

    /// Waits for the first event of `job` matching `f` (after `after_seq`).
    async fn wait(
        &self,
        job: Uuid,
        what: &str,
        f: impl Fn(&JobEvent) -> bool,
    ) -> (Instant, JobEvent) {
        let start = Instant::now();
        loop {
            if let Some(hit) = self.of(job).into_iter().find(|(_, e)| f(e)) {
                return hit;
            }
            if start.elapsed() > Duration::from_secs(90) {
                panic!("job {job}: no {what}; events: {:#?}", self.kinds(job));
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    }

    async fn end(&self, job: Uuid) -> (JobState, Option<String>) {
        let (_, e) = self
            .wait(
                job,
                "final job state",
                |e| matches!(&e.kind, JobEventKind::Job { state, .. } if state.is_final()),
            )
            .await;
        match e.kind {
            JobEventKind::Job { state, reason } => (state, reason),
            _ => unreachable!(),
        }
    }

    fn kinds(&self, job: Uuid) -> Vec<JobEventKind> {
        self.of(job).into_iter().map(|(_, e)| e.kind).collect()
    }

    /// (seq, node, state, robot, outcome, command) of every node event.
    /// The job's first re-planning or failure (how it reacts to losing a robot).
    async fn reaction(&self, job: Uuid) -> (Instant, JobEvent) {
        self.wait(job, "re-planning or failing", |e| {
            matches!(
                e.kind,
                JobEventKind::Job {
                    state: JobState::Replanning | JobState::Failed,
                    ..
                }
            )
        })
        .await
    }

    fn nodes(&self, job: Uuid) -> Vec<NodeEv> {
        self.of(job)
            .into_iter()
            .filter_map(|(_, e)| match e.kind {
                JobEventKind::Node {
                    node_id,
                    state,
                    robot,
                    outcome,
                    command_id,
                    ..
                } => Some(NodeEv {
                    seq: e.seq,
                    node: node_id,
                    state,
                    robot,
                    outcome,
                    command: command_id,
                }),
                _ => None,
            })
            .collect()
    }

    fn says(&self, job: Uuid) -> Vec<String> {
        self.kinds(job)
            .into_iter()
            .filter_map(|k| match k {
                JobEventKind::Say { text } => Some(text),
                _ => None,
            })
            .collect()
    }
}

#[derive(Clone, Debug)]
#[allow(dead_code)]
struct NodeEv {
    seq: u64,
    node: String,
    state: NodeState,
    robot: Option<String>,
    outcome: Option<String>,
    command: Option<Uuid>,
}

fn is_node(e: &JobEvent, state: NodeState) -> bool {
    matches!(&e.kind, JobEventKind::Node { state: s, .. } if *s == state)
}

/// The pid of a process of this mesh whose command line holds every one of `words`.
fn mesh_pid(mesh: &Mesh, words: &[&str]) -> Option<u32> {
    for entry in std::fs::read_dir("/proc").ok()?.flatten() {
        let Ok(pid) = entry.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(raw) = std::fs::read(entry.path().join("cmdline")) else {
            continue;
        };
        let args: Vec<String> = raw
            .split(|b| *b == 0)
            .map(|a| String::from_utf8_lossy(a).to_string())
            .collect();
        let has = |w: &str| args.iter().any(|a| a == w);
        if has(&mesh.endpoint) && words.iter().all(|w| has(w)) {
            return Some(pid);
        }
    }
    None
}

fn kill9(pid: u32) {
    let ok = std::process::Command::new("kill")
        .args(["-9", &pid.to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill -9 {pid}");
}

async fn command_log(bus: &Bus, robot: &str) -> Vec<Uuid> {
    let log: CommandLog = bus
        .query(&keys::robot_log(robot), &Empty {}, Duration::from_secs(10))
        .await
        .unwrap();
    log.executed
}

/// Two node intervals (running → finished/failed) of different robots overlap.
fn overlapping_branches(nodes: &[NodeEv]) -> Option<(String, String)> {
    let mut spans: BTreeMap<String, (u64, u64, String)> = BTreeMap::new();
    for n in nodes {
        match n.state {
            NodeState::Running => {
                spans.entry(n.node.clone()).or_insert((
                    n.seq,
                    u64::MAX,
                    n.robot.clone().unwrap_or_default(),
                ));
            }
            NodeState::Finished | NodeState::Failed => {
                if let Some(s) = spans.get_mut(&n.node) {
                    s.1 = s.1.min(n.seq);
                }
            }
            _ => {}
        }
    }
    let v: Vec<_> = spans.into_iter().collect();
    for (i, (a, (a0, a1, ra))) in v.iter().enumerate() {
        for (b, (b0, b1, rb)) in &v[i + 1..] {
            if ra != rb && a0 < b1 && b0 < a1 {
                return Some((a.clone(), b.clone()));
            }
        }
    }
    None
}

#[tokio::test(flavor = "multi_thread")]
async fn jobs_reach_the_kb_run_branches_in_parallel_follow_modelled_failures_and_obey_control() {
    let _one = ONE_MESH_AT_A_TIME.lock().await;
    let t0 = Instant::now();
    let mesh = Mesh::start(Path::new(BIN), "exec-jobs", "mrk40", 50.0);
    let bus = mesh.bus().await;
    let events = Events::follow(&bus).await;

    // 1. bring_object through the CLI leaves the housing at the workbench.
    assert_eq!(kb_location(&mesh, "edelgold_b_minus"), "storage");
    let out = mesh.cli(&["run", "bring_object(object=edelgold_b_minus)", "--json"]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains(r#""state":"succeeded""#), "{text}");
    assert_eq!(kb_location(&mesh, "edelgold_b_minus"), "workbench");
    eprintln!("[1] bring_object done at {:?}", t0.elapsed());

    // 2. The cooperative plan (mobipick_1 out of service): its parallel branches overlap.
    // Planned and submitted in one request (`planner/submit`, the dialogue's way): the
    // reply names the job, whose robots are the plan's, and leaves the graph out.
    mesh.cli_json(&["kb", "set", "mobipick_1", "in_service", "false", "--json"]);
    let req = PlanRequest {
        call: TaskCall::parse("move_object(object=crystalclear_45mm, destination=workbench)")
            .unwrap(),
        exclude_robots: vec![],
        exhaustive: false,
        reserve: true,
        explain: false,
    };
    let (p, job) = match bus
        .query::<_, PlanReply>(keys::PLANNER_SUBMIT, &req, LONG)
        .await
        .unwrap()
    {
        PlanReply::Planned {
            plan,
            job_id: Some(job),
        } => (*plan, job),
        other => panic!("planner/submit did not submit: {other:?}"),
    };
    assert_eq!(
        p.selector_choices.get("how").map(String::as_str),
        Some("cooperative"),
        "{:?}",
        p.selector_choices
    );
    assert!(p.graph.is_null(), "the submitted plan's graph came back");
    let view: JobView = bus
        .query(&keys::executor_job(&job.to_string()), &Empty {}, LONG)
        .await
        .unwrap();
    assert_eq!(view.robots, p.chosen.robots, "{view:?}");
    let (state, reason) = events.end(job).await;
    assert_eq!(state, JobState::Succeeded, "{reason:?}");
    let nodes = events.nodes(job);
    let overlap = overlapping_branches(&nodes);
    assert!(overlap.is_some(), "no two robots ran at once: {nodes:#?}");
    eprintln!("[2] parallel branches overlapped: {overlap:?}");
    assert_eq!(kb_location(&mesh, "crystalclear_45mm"), "workbench");
    mesh.cli_json(&["kb", "set", "mobipick_1", "in_service", "true", "--json"]);

    // 3. An injected navigation_error on the first move takes the modelled transition: the
    // move node fails with `navigation_error`, its exception node (`… could not reach …`)
    // is caught by bring_object's `on_exception: failed`, which tells the worker, and the job
    // ends as that task defines (its end node: succeeded) with the object left in place.
    let p = plan(&bus, "bring_object(object=berger_classic)").await;
    let first = p
        .actions
        .iter()
        .find(|a| a.skill == "move")
        .expect("a move in the plan")
        .clone();
    let injected: InjectReply = bus
        .query(
            &keys::robot_inject(&first.robot),
            &InjectFailure {
                outcome: "navigation_error".into(),
                count: 1,
                probability: 0.0,
                replace: true,
            },
            Duration::from_secs(10),
        )
        .await
        .unwrap();
    assert_eq!(injected.pending_failures, 1);
    let job = submit(&bus, p).await;
    let (state, reason) = events.end(job).await;
    let nodes = events.nodes(job);
    let failed = nodes
        .iter()
        .find(|n| n.state == NodeState::Failed && n.outcome.as_deref() == Some("navigation_error"))
        .unwrap_or_else(|| panic!("no node failed with navigation_error: {nodes:#?}"));
    assert_eq!(failed.robot.as_deref(), Some(first.robot.as_str()));
    let says = events.says(job);
    assert!(
        says.iter()
            .any(|s| s.contains("could not bring") && s.contains("could not reach")),
        "the caught navigation exception is told: {says:?}"
    );
    assert_eq!(
        state,
        JobState::Succeeded,
        "bring_object ends at `nothing`: {reason:?}"
    );
    assert_eq!(kb_location(&mesh, "berger_classic"), "storage");
    eprintln!(
        "[3] navigation_error on {} took {} → {says:?}",
        first.robot, failed.node
    );

    // 7a. Pause stops new commands until resume; the job then completes.
    let p = plan(&bus, "bring_object(object=crystalclear_40mm)").await;
    let job = submit(&bus, p).await;
    events
        .wait(job, "a running node", |e| is_node(e, NodeState::Running))
        .await;
    let v = control(&bus, job, ControlAction::Pause).await.unwrap();
    assert_eq!(v.state, JobState::Paused);
    let (_, paused) = events
        .wait(job, "paused", |e| {
            matches!(
                e.kind,
                JobEventKind::Job {
                    state: JobState::Paused,
                    ..
                }
            )
        })
        .await;
    // Let whatever ran at the pause end; nothing new may start while paused.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let started_while_paused: Vec<NodeEv> = events
        .nodes(job)
        .into_iter()
        .filter(|n| n.seq > paused.seq && n.state == NodeState::Running)
        .collect();
    let before_pause: BTreeSet<Uuid> = events
        .nodes(job)
        .iter()
        .filter(|n| n.seq < paused.seq)
        .filter_map(|n| n.command)
        .collect();
    assert!(
        started_while_paused
            .iter()
            .all(|n| n.command.is_some_and(|c| before_pause.contains(&c))),
        "commands started while paused: {started_while_paused:#?}"
    );
    assert!(
        events
            .nodes(job)
            .iter()
            .any(|n| n.seq > paused.seq && n.state == NodeState::Paused),
        "nodes not started yet show as paused (Fig. 105)"
    );
    let v = control(&bus, job, ControlAction::Resume).await.unwrap();
    assert_ne!(v.state, JobState::Paused);
    let (state, reason) = events.end(job).await;
    assert_eq!(state, JobState::Succeeded, "{reason:?}");
    assert_eq!(kb_location(&mesh, "crystalclear_40mm"), "workbench");

    // 7b. Cancel ends a job; an ended job refuses control.
    let p = plan(&bus, "bring_object(object=brown_leather_band)").await;
    let job = submit(&bus, p).await;
    events
        .wait(job, "a running node", |e| is_node(e, NodeState::Running))
        .await;
    control(&bus, job, ControlAction::Cancel).await.unwrap();
    let (state, _) = events.end(job).await;
    assert_eq!(state, JobState::Cancelled);
    let refused = control(&bus, job, ControlAction::Resume).await;
    assert!(refused.is_err(), "{refused:?}");
    // Let the cancelled job's last command end before the next test moves robots.
    tokio::time::sleep(Duration::from_secs(1)).await;

    // 7b'. Cancelling a job stops its robot mid-command: an inspection made to take
    // 3,000 s (a minute at this speed) ends `cancelled` at the adapter, and the robot is
    // free again.
    let durations = |yumi: serde_json::Value, kuka: serde_json::Value| {
        [("yumi_1", yumi), ("kuka_1", kuka)]
            .into_iter()
            .map(|(id, value)| Change::SetProperty {
                id: id.into(),
                property: "skill_durations_s".into(),
                value,
            })
            .collect::<Vec<_>>()
    };
    kb_update(
        &bus,
        durations(
            serde_json::json!({"glue": 40, "inspect": 3000}),
            serde_json::json!({"inspect": 3000}),
        ),
    )
    .await;
    let p = plan(&bus, "inspect_object(object=edelgold_b_minus)").await;
    let job = submit(&bus, p).await;
    let (_, inspecting) = events
        .wait(job, "the inspection running", |e| {
            matches!(&e.kind, JobEventKind::Node { state: NodeState::Running, skill: Some(s), command_id: Some(_), .. } if s == "inspect")
        })
        .await;
    let JobEventKind::Node {
        robot: Some(robot),
        command_id: Some(command),
        ..
    } = inspecting.kind
    else {
        unreachable!()
    };
    control(&bus, job, ControlAction::Cancel).await.unwrap();
    assert_eq!(events.end(job).await.0, JobState::Cancelled);
    let ended = {
        let start = Instant::now();
        loop {
            let r: CommandReply = bus
                .query(
                    &keys::robot_cancel(&robot),
                    &CancelRequest {
                        robot: robot.clone(),
                        command_id: command,
                        reason: None,
                    },
                    LONG,
                )
                .await
                .unwrap();
            if let CommandState::Done { outcome, message } = r.state {
                break (outcome, message, start.elapsed());
            }
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "{robot} never stopped"
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    };
    assert_eq!(ended.0, "cancelled", "{ended:?}");
    assert_eq!(ended.1.as_deref(), Some("its job was cancelled"));
    let state: RobotState = bus
        .query(&keys::robot_state(&robot), &Empty {}, LONG)
        .await
        .unwrap();
    assert!(!state.busy, "{state:?}");
    assert!(
        ended.2 < Duration::from_secs(30),
        "stopped early: {ended:?}"
    );
    eprintln!("[7b'] {robot} stopped: {ended:?}");
    kb_update(
        &bus,
        durations(
            serde_json::json!({"glue": 40, "inspect": 20}),
            serde_json::json!({"inspect": 25}),
        ),
    )
    .await;

    // 7c. The world changes between planning and execution: the object is moved in the KB
    // after planning; the executor notices before the first robot node and re-plans.
    let p = plan(&bus, "bring_object(object=steel_band)").await;
    assert!(p.actions.iter().any(|a| a.location == "storage"));
    mesh.cli_json(&["kb", "set", "steel_band", "location", "yumi_cell", "--json"]);
    let job = submit(&bus, p).await;
    let (_, replanning) = events
        .wait(job, "replanning", |e| {
            matches!(
                e.kind,
                JobEventKind::Job {
                    state: JobState::Replanning,
                    ..
                }
            )
        })
        .await;
    let (state, reason) = events.end(job).await;
    assert_eq!(state, JobState::Succeeded, "{reason:?}");
    assert_eq!(kb_location(&mesh, "steel_band"), "workbench");
    eprintln!("[7] world change: {:?}", replanning.kind);

    // 7d. ... and also while the job runs: pause, move the object, resume.
    // The pause must come before the band is picked up (a grab that already ran moves it
    // onto the robot, and the KB change would be overwritten); retry until it does.
    let mut attempt = 0;
    let job = loop {
        attempt += 1;
        mesh.cli_json(&["kb", "set", "steel_band", "location", "storage", "--json"]);
        let p = plan(&bus, "bring_object(object=steel_band)").await;
        let job = submit(&bus, p).await;
        events
            .wait(job, "a running node", |e| is_node(e, NodeState::Running))
            .await;
        control(&bus, job, ControlAction::Pause).await.unwrap();
        // Let the events of commands issued before the pause arrive.
        tokio::time::sleep(Duration::from_millis(300)).await;
        let grabbing = events.kinds(job).iter().any(|k| {
            matches!(k, JobEventKind::Node { skill: Some(skill), state: NodeState::Waiting | NodeState::Running | NodeState::Finished, .. } if skill == "grab")
        });
        if !grabbing || attempt == 5 {
            mesh.cli_json(&["kb", "set", "steel_band", "location", "kuka_cell", "--json"]);
            control(&bus, job, ControlAction::Resume).await.unwrap();
            break job;
        }
        control(&bus, job, ControlAction::Resume).await.unwrap();
        let _ = events.end(job).await;
    };
    let (state, reason) = events.end(job).await;
    let replanned: Vec<String> = events
        .kinds(job)
        .into_iter()
        .filter_map(|k| match k {
            JobEventKind::Job {
                state: JobState::Replanning,
                reason,
            } => reason,
            _ => None,
        })
        .collect();
    assert!(
        replanned
            .iter()
            .any(|r| r.contains("steel_band") && r.contains("kuka_cell")),
        "{:#?}",
        events.kinds(job)
    );
    eprintln!("[7] world change mid-job: {replanned:?}");
    assert_eq!(state, JobState::Succeeded, "{reason:?}");
    assert_eq!(kb_location(&mesh, "steel_band"), "workbench");

    // 6. The Python adapter joins the running mesh with a robot of a new type, the only
    // one able to inspect, and runs the inspection.
    kb_update(
        &bus,
        vec![
            Change::AddConcept {
                concept: ConceptDef {
                    name: "PyInspector".into(),
                    parents: vec!["MrkRobot".into(), "InspectSkill".into()],
                    properties: Default::default(),
                    overrides: Default::default(),
                    skills: Default::default(),
                    capability: None,
                    fit: vec![],
                    labels: Default::default(),
                    doc: None,
                },
            },
            Change::AddInstance {
                instance: InstanceDef {
                    id: "inspector_py".into(),
                    concepts: vec!["PyInspector".into()],
                    properties: [
                        ("location".to_string(), serde_json::json!("yumi_cell")),
                        ("in_service".to_string(), serde_json::json!(true)),
                    ]
                    .into_iter()
                    .collect(),
                    labels: Default::default(),
                    skills: [(
                        "inspect".to_string(),
                        LocationSpec::Only(vec!["yumi_cell".into()]),
                    )]
                    .into_iter()
                    .collect(),
                },
            },
            Change::SetProperty {
                id: "yumi_1".into(),
                property: "in_service".into(),
                value: serde_json::json!(false),
            },
            Change::SetProperty {
                id: "kuka_1".into(),
                property: "in_service".into(),
                value: serde_json::json!(false),
            },
        ],
    )
    .await;
    let script = repo().join("services/adapters/python/adapter.py");
    let mut py = Proc::spawn(
        Path::new("python3"),
        "adapter-python",
        &mesh.state_dir,
        &[
            script.to_str().unwrap(),
            "--connect",
            &mesh.endpoint,
            "--robot-id",
            "inspector_py",
            "--robot-type",
            "PyInspector",
            "--location",
            "yumi_cell",
            "--locations",
            "yumi_cell",
            "--skill",
            "inspect=60",
            "--sim-speed",
            "50",
            // An adapter of the per-question protocol: the planner must fall back to it.
            "--no-assess",
        ],
    );
    bus.wait_alive(&keys::robot_alive("inspector_py"), Duration::from_secs(30))
        .await
        .expect("the Python adapter's robot comes alive");
    let p = plan(&bus, "inspect_object(object=edelgold_a_plus)").await;
    assert!(
        p.actions
            .iter()
            .any(|a| a.robot == "inspector_py" && a.skill == "inspect"),
        "{:#?}",
        p.actions
    );
    let job = submit(&bus, p).await;
    let (state, reason) = events.end(job).await;
    let py_nodes: Vec<NodeEv> = events
        .nodes(job)
        .into_iter()
        .filter(|n| n.robot.as_deref() == Some("inspector_py"))
        .collect();
    assert!(
        py_nodes.iter().any(|n| n.state == NodeState::Finished),
        "{py_nodes:#?}; job {state:?} {reason:?}"
    );
    let log = command_log(&bus, "inspector_py").await;
    assert!(py_nodes
        .iter()
        .all(|n| n.command.is_none_or(|c| log.contains(&c))));
    assert_eq!(state, JobState::Succeeded, "{reason:?}");
    eprintln!("[6] python adapter ran {py_nodes:?}");

    // 4'. Killing the only robot able to inspect while it inspects: the job fails, with a
    // reason naming the robot, within 2 s.
    let p = plan(&bus, "inspect_object(object=edelgold_a_plus)").await;
    let job = submit(&bus, p).await;
    events
        .wait(job, "the inspection running", |e| {
            matches!(&e.kind, JobEventKind::Node { state: NodeState::Running, robot: Some(r), .. } if r == "inspector_py")
        })
        .await;
    py.kill9();
    let killed = Instant::now();
    let (at, reaction) = events.reaction(job).await;
    let took = at.duration_since(killed);
    eprintln!(
        "[4'] inspector_py killed; reaction after {took:?}: {:?}",
        reaction.kind
    );
    assert!(took < Duration::from_secs(2), "took {took:?}");
    let (state, reason) = events.end(job).await;
    assert_eq!(state, JobState::Failed, "{reason:?}");
    let reason = reason.unwrap_or_default();
    assert!(reason.contains("inspector_py"), "{reason}");
    eprintln!("[4'] failed with: {reason}");
    eprintln!("mesh A done in {:?}", t0.elapsed());
}

#[tokio::test(flavor = "multi_thread")]
async fn a_killed_executor_resumes_and_a_killed_adapter_is_replanned_around() {
    let _one = ONE_MESH_AT_A_TIME.lock().await;
    let t0 = Instant::now();
    // Slow enough that the command is still running when its adapter is killed.
    let mesh = Mesh::start(Path::new(BIN), "exec-kills", "mrk40", 10.0);
    let bus = mesh.bus().await;
    let events = Events::follow(&bus).await;

    // 5. kill -9 of the executor mid-job: the launcher restarts it, the job completes, and
    // no adapter executed a command twice.
    let p = plan(&bus, "bring_object(object=edelgold_a_plus)").await;
    let robots: BTreeSet<String> = p.actions.iter().map(|a| a.robot.clone()).collect();
    let job = submit(&bus, p).await;
    events
        .wait(job, "a finished node", |e| is_node(e, NodeState::Finished))
        .await;
    events
        .wait(job, "a node running after one finished", |e| {
            is_node(e, NodeState::Running) && e.seq > 4
        })
        .await;
    let pid = mesh_pid(&mesh, &["service", "executor"]).expect("the executor process");
    kill9(pid);
    let killed = Instant::now();
    let (state, reason) = events.end(job).await;
    assert_eq!(state, JobState::Succeeded, "{reason:?}");
    eprintln!(
        "[5] executor killed; job ended {:?} after the kill",
        killed.elapsed()
    );
    assert_ne!(mesh_pid(&mesh, &["service", "executor"]), Some(pid));
    let log = mesh.log("executor");
    assert!(
        log.contains("resuming job"),
        "the restarted executor resumed the job"
    );
    eprintln!(
        "[5] in-flight commands asked about by id after the restart: {}",
        log.matches("asking about a command in flight").count()
    );
    assert_eq!(kb_location(&mesh, "edelgold_a_plus"), "workbench");
    let mut seen = BTreeMap::new();
    for r in &robots {
        for c in command_log(&bus, r).await {
            *seen.entry(c).or_insert(0) += 1;
        }
    }
    let twice: Vec<_> = seen.iter().filter(|(_, n)| **n > 1).collect();
    assert!(twice.is_empty(), "commands executed twice: {twice:?}");
    for n in events.nodes(job) {
        if n.state == NodeState::Finished {
            let c = n.command.unwrap();
            assert_eq!(seen.get(&c), Some(&1), "{} ({c}) in no log", n.node);
        }
    }

    // 4. kill -9 of the adapter of the robot in use: re-planned (or failed) within 2 s.
    let p = plan(&bus, "bring_object(object=berger_classic)").await;
    let job = submit(&bus, p).await;
    // Kill the adapter of a robot while its command is still running: take the first running
    // node whose robot still reports itself busy (a command may end before we get to it).
    let mut after = 0;
    let (robot, st) = loop {
        let (_, running) = events
            .wait(job, "a running node", |e| {
                is_node(e, NodeState::Running) && e.seq > after
            })
            .await;
        after = running.seq;
        let JobEventKind::Node {
            robot: Some(robot), ..
        } = running.kind
        else {
            panic!("{running:?}")
        };
        let st: RobotState = bus
            .query(
                &keys::robot_state(&robot),
                &Empty {},
                Duration::from_secs(10),
            )
            .await
            .unwrap();
        if st.busy {
            break (robot, st);
        }
    };
    let pid = mesh_pid(&mesh, &["sim-robot", &st.robot_type]).expect("the robot's adapter");
    kill9(pid);
    let killed = Instant::now();
    let (at, reaction) = events.reaction(job).await;
    let took = at.duration_since(killed);
    eprintln!(
        "[4] {robot} ({}) killed; reaction after {took:?}: {:?}",
        st.robot_type, reaction.kind
    );
    assert!(took < Duration::from_secs(2), "took {took:?}");
    let (state, reason) = events.end(job).await;
    match state {
        JobState::Succeeded => {
            let after: Vec<NodeEv> = events
                .nodes(job)
                .into_iter()
                .filter(|n| n.seq > reaction.seq && n.state == NodeState::Running)
                .collect();
            assert!(!after.is_empty());
            assert!(
                after
                    .iter()
                    .all(|n| n.robot.as_deref() != Some(robot.as_str())),
                "{after:#?}"
            );
            assert_eq!(kb_location(&mesh, "berger_classic"), "workbench");
        }
        JobState::Failed => assert!(reason.is_some_and(|r| r.contains(&robot))),
        other => panic!("job ended {other:?}: {reason:?}"),
    }
    eprintln!("mesh B done in {:?}", t0.elapsed());
}
