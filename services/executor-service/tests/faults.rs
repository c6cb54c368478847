//! Robot faults the mrk40 mesh cannot stage quickly, against an in-process executor, KB
//! service and adapter, each with its own Zenoh session on a loopback router: a command
//! that misses its deadline (re-planned; with no planner the job fails with the reason),
//! the same fault taken as a transition where the task models it by name, and a robot
//! that refuses its command.

use skillmesh_adapter_sdk::{
    Adapter, AdapterConfig, Execution, Outcome, RobotCtx, RobotDriver, RobotInfo,
};
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_executor_service::ExecutorConfig;
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState, SubmitReply, SubmitRequest};
use skillmesh_proto::planner::{Chosen, CostBreakdown, Plan, PlannedAction};
use skillmesh_proto::robot::{CommandRequest, RobotAction};
use skillmesh_proto::{keys, TaskCall};
use skillmesh_taskmodel::TaskLibrary;
use std::time::Duration;
use tokio::sync::watch;
use uuid::Uuid;

/// A robot whose commands never end by themselves.
struct Stuck;

impl RobotDriver for Stuck {
    async fn check(&self, _r: &RobotCtx, _a: &RobotAction) -> Result<(), String> {
        Ok(())
    }
    async fn estimate(&self, _r: &RobotCtx, _f: &str, _a: &[RobotAction]) -> Result<f64, String> {
        Ok(0.1)
    }
    async fn execute(&self, _r: &RobotCtx, _c: &CommandRequest, run: Execution) -> Outcome {
        run.cancelled().await;
        Outcome::failed("error", "aborted")
    }
}

const SKILLS: &str = r#"
skills:
  move:
    outcomes: [success, error, deadline_missed]
"#;

/// `late` names the fault `deadline_missed` as a transition; `plain` does not.
fn task(id: &str, models_fault: bool) -> String {
    let on = if models_fault {
        "{success: done, error: done, deadline_missed: late}"
    } else {
        "{success: done, error: done}"
    };
    format!(
        "id: {id}\ndescription: t\ncallable: true\nnodes:\n  - {{id: start, type: entry, next: go}}\n  - {{id: go, type: robot, skill: move, location: \"'storage'\", on: {on}}}\n  - {{id: late, type: say, text: {{en: \"the robot is late\"}}, next: done}}\n  - {{id: done, type: end}}\n"
    )
}

fn plan(id: &str, models_fault: bool, robot: &str) -> Plan {
    let text = task(id, models_fault);
    let lib = TaskLibrary::from_sources(Some(("s.yaml", SKILLS)), &[("t.yaml", &text)]);
    assert!(lib.load_problems.is_empty(), "{:?}", lib.load_problems);
    let graph = skillmesh_taskmodel::unfold(&lib, id).unwrap();
    Plan {
        plan_id: Uuid::new_v4(),
        call: TaskCall::parse(&format!("{id}()")).unwrap(),
        args: Default::default(),
        graph: serde_json::to_value(graph).unwrap().into(),
        kb_revision: 0,
        itax: "ID".into(),
        chosen: Chosen {
            combination: "c".into(),
            robots: vec![robot.into()],
            assignment: [("go".to_string(), robot.to_string())]
                .into_iter()
                .collect(),
            bindings: Default::default(),
            cost: CostBreakdown {
                total: 0.0,
                robots: vec![],
            },
        },
        actions: vec![PlannedAction {
            node_id: "go".into(),
            robot: robot.into(),
            skill: "move".into(),
            location: "storage".into(),
            inputs: Default::default(),
            estimate_s: 0.1,
        }],
        selector_choices: Default::default(),
        requirements: vec![],
        candidates: vec![],
        rejected: vec![],
        explanation: vec![],
        combinations_considered: 0,
        planning_ms: 0.0,
    }
}

/// Submits a plan and returns every event of its job up to the final one.
async fn run(bus: &Bus, plan: Plan) -> Vec<JobEventKind> {
    let events = bus
        .subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY)
        .await
        .unwrap();
    let r: SubmitReply = bus
        .query(
            keys::EXECUTOR_SUBMIT,
            &SubmitRequest { plan },
            Duration::from_secs(20),
        )
        .await
        .unwrap();
    let mut out = Vec::new();
    loop {
        let i = tokio::time::timeout(Duration::from_secs(30), events.recv())
            .await
            .expect("the job ends")
            .unwrap();
        let Ok(ev) = i.msg else { continue };
        if ev.job_id != r.job_id {
            continue;
        }
        let end = matches!(&ev.kind, JobEventKind::Job { state, .. } if state.is_final());
        out.push(ev.kind);
        if end {
            return out;
        }
    }
}

fn end(events: &[JobEventKind]) -> (JobState, String) {
    match events.last() {
        Some(JobEventKind::Job { state, reason }) => (*state, reason.clone().unwrap_or_default()),
        other => panic!("{other:?}"),
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn deadlines_refusals_and_modelled_faults() {
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let open = || async { Bus::open(&BusConfig::client(&ep)).await.unwrap() };
    let dir = std::env::temp_dir().join(format!("executor-faults-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (stop, stopped) = watch::channel(false);
    let until = |mut rx: watch::Receiver<bool>| async move {
        let _ = rx.wait_for(|s| *s).await;
    };

    let kb = skillmesh_kb_service::KbServiceConfig {
        kb_dir: std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../kb/mrk40"),
        state_dir: dir.join("kb"),
    };
    let kb_bus = open().await;
    let s = until(stopped.clone());
    let kb_task = tokio::spawn(async move { skillmesh_kb_service::run(kb, kb_bus, s).await });

    let adapter = Adapter::start(open().await, AdapterConfig::new("Stuck"), Stuck)
        .await
        .unwrap();
    adapter
        .add_robot(RobotInfo::new("stuck_1", "Stuck", "storage").with_skill("move", &["storage"]))
        .await
        .unwrap();
    // A fresh robot for the second case (the first one's late command is cancelled, but
    // the cases should not depend on how soon).
    adapter
        .add_robot(RobotInfo::new("stuck_2", "Stuck", "storage").with_skill("move", &["storage"]))
        .await
        .unwrap();
    let mut off = RobotInfo::new("off_1", "Stuck", "storage").with_skill("move", &["storage"]);
    off.in_service = false;
    adapter.add_robot(off).await.unwrap();

    let cfg = ExecutorConfig {
        state_dir: dir.join("executor"),
        max_replans: 3,
        deadline_factor: 1.0,
        deadline_slack: Duration::from_millis(400),
        planner_deadline: Duration::from_millis(300),
        ..Default::default()
    };
    let exec_bus = open().await;
    let s = until(stopped.clone());
    let exec_task =
        tokio::spawn(async move { skillmesh_executor_service::run(cfg, exec_bus, s).await });

    let bus = open().await;
    bus.wait_alive(
        &keys::service_alive("executor", "*"),
        Duration::from_secs(30),
    )
    .await
    .unwrap();
    bus.wait_alive(&keys::robot_alive("off_1"), Duration::from_secs(10))
        .await
        .unwrap();

    // A deadline missed where the task does not model it: re-planned without the robot;
    // there is no planner here, so the job fails and says why.
    let events = run(&bus, plan("plain", false, "stuck_1")).await;
    let (state, reason) = end(&events);
    assert_eq!(state, JobState::Failed, "{events:#?}");
    assert!(
        reason.contains("did not finish within") && reason.contains("re-planning failed"),
        "{reason}"
    );
    assert!(
        events.iter().any(|e| matches!(
            e,
            JobEventKind::Job {
                state: JobState::Replanning,
                ..
            }
        )),
        "{events:#?}"
    );

    // The same fault where the task models it by name: that transition is taken.
    let events = run(&bus, plan("modelled", true, "stuck_2")).await;
    let (state, reason) = end(&events);
    assert_eq!(state, JobState::Succeeded, "{reason}: {events:#?}");
    assert!(events.iter().any(
        |e| matches!(e, JobEventKind::Node { outcome: Some(o), .. } if o == "deadline_missed")
    ));
    assert!(events
        .iter()
        .any(|e| matches!(e, JobEventKind::Say { text } if text.contains("late"))));
    assert!(!events.iter().any(|e| matches!(
        e,
        JobEventKind::Job {
            state: JobState::Replanning,
            ..
        }
    )));

    // A robot out of service refuses: re-planned, and failing here, with its reason.
    let events = run(&bus, plan("plain", false, "off_1")).await;
    let (state, reason) = end(&events);
    assert_eq!(state, JobState::Failed);
    assert!(reason.contains("off_1 refused the command"), "{reason}");

    let _ = stop.send(true);
    adapter.shutdown().await;
    let _ = tokio::time::timeout(Duration::from_secs(5), exec_task).await;
    let _ = tokio::time::timeout(Duration::from_secs(5), kb_task).await;
    router.close().await;
    let _ = std::fs::remove_dir_all(&dir);
}
