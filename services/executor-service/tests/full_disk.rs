//! The executor on a full disk, in-process with a KB service and an adapter, each on its
//! own Zenoh session on a loopback router. While the job journal cannot be written:
//! submits are refused with a structured error naming the journal and start nothing; a
//! running job sends no command that is not journaled (its dispatch is held and says so,
//! whether the failed write was a finished command's or the next command's own), and
//! pause/resume are not acknowledged. Once the disk has room again the held job goes on
//! and new submits are accepted; after a restart exactly the acknowledged jobs are there.
//! A KB that cannot journal a command's effects holds the job the same way; a job
//! cancelled while held never sends its command and stays cancelled after a restart.

use skillmesh_adapter_sdk::{
    Adapter, AdapterConfig, Execution, Outcome, RobotCtx, RobotDriver, RobotInfo,
};
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig, Subscription};
use skillmesh_executor_service::ExecutorConfig;
use skillmesh_journal::faults::{self, Fault};
use skillmesh_proto::executor::{
    ControlAction, JobControl, JobEvent, JobEventKind, JobList, JobState, JobView, SubmitReply,
    SubmitRequest,
};
use skillmesh_proto::planner::{Chosen, CostBreakdown, Plan, PlannedAction};
use skillmesh_proto::robot::{CommandRequest, RobotAction};
use skillmesh_proto::{keys, Empty, ErrorCode, ErrorReply, TaskCall};
use skillmesh_taskmodel::TaskLibrary;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::{watch, Semaphore};
use uuid::Uuid;

const WAIT: Duration = Duration::from_secs(20);

/// A robot whose commands end (with success) only when the test releases them; it
/// records the node of every command it receives.
#[derive(Clone)]
struct Gate {
    received: Arc<Mutex<Vec<String>>>,
    release: Arc<Semaphore>,
}

impl Default for Gate {
    fn default() -> Self {
        Gate {
            received: Default::default(),
            release: Arc::new(Semaphore::new(0)),
        }
    }
}

impl RobotDriver for Gate {
    async fn check(&self, _r: &RobotCtx, _a: &RobotAction) -> Result<(), String> {
        Ok(())
    }
    async fn estimate(&self, _r: &RobotCtx, _f: &str, _a: &[RobotAction]) -> Result<f64, String> {
        Ok(100.0)
    }
    async fn execute(&self, _r: &RobotCtx, c: &CommandRequest, run: Execution) -> Outcome {
        self.received.lock().unwrap().push(c.node_id.clone());
        tokio::select! {
            p = self.release.acquire() => {
                p.unwrap().forget();
                Outcome::success()
            }
            _ = run.cancelled() => Outcome::failed("error", "aborted"),
        }
    }
}

impl Gate {
    fn received(&self) -> Vec<String> {
        self.received.lock().unwrap().clone()
    }
    async fn wait_received(&self, n: usize) -> Vec<String> {
        for _ in 0..200 {
            let r = self.received();
            if r.len() >= n {
                return r;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        panic!("the robot got {:?}, not {n} commands", self.received());
    }
}

const SKILLS: &str = r#"
skills:
  move:
    outcomes: [success, error]
  park:
    outcomes: [success, error]
    effects:
      success:
        - {instance: robot, set: location, value: location}
"#;

/// Two robot nodes one after the other (`a`, `b`); with `say_first`, a speech node
/// before them (so the first command is not journaled with the job's first record).
fn plan(id: &str, say_first: bool, robot: &str) -> Plan {
    plan_with(id, say_first, robot, "move")
}

/// [`plan`] with another skill on both robot nodes.
fn plan_with(id: &str, say_first: bool, robot: &str, skill: &str) -> Plan {
    let first = if say_first { "hello" } else { "a" };
    let text = format!(
        "id: {id}\ndescription: t\ncallable: true\nnodes:\n  - {{id: start, type: entry, next: {first}}}\n  - {{id: hello, type: say, text: {{en: \"hello\"}}, next: a}}\n  - {{id: a, type: robot, skill: {skill}, location: \"'storage'\", on: {{success: b, error: done}}}}\n  - {{id: b, type: robot, skill: {skill}, location: \"'storage'\", on: {{success: done, error: done}}}}\n  - {{id: done, type: end}}\n"
    );
    let lib = TaskLibrary::from_sources(Some(("s.yaml", SKILLS)), &[("t.yaml", &text)]);
    assert!(lib.load_problems.is_empty(), "{:?}", lib.load_problems);
    let graph = skillmesh_taskmodel::unfold(&lib, id).unwrap();
    let action = |node: &str| PlannedAction {
        node_id: node.into(),
        robot: robot.into(),
        skill: skill.into(),
        location: "storage".into(),
        inputs: Default::default(),
        estimate_s: 100.0,
    };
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
            assignment: ["a", "b"]
                .into_iter()
                .map(|n| (n.to_string(), robot.to_string()))
                .collect(),
            bindings: Default::default(),
            cost: CostBreakdown {
                total: 0.0,
                robots: vec![],
            },
        },
        actions: vec![action("a"), action("b")],
        selector_choices: Default::default(),
        requirements: vec![],
        candidates: vec![],
        rejected: vec![],
        explanation: vec![],
        combinations_considered: 0,
        planning_ms: 0.0,
    }
}

async fn submit(bus: &Bus, plan: Plan) -> Result<Uuid, ErrorReply> {
    bus.query::<_, SubmitReply>(keys::EXECUTOR_SUBMIT, &SubmitRequest { plan }, WAIT)
        .await
        .map(|r| r.job_id)
        .map_err(|e| e.remote().cloned().unwrap_or_else(|| panic!("{e}")))
}

async fn control(bus: &Bus, job_id: Uuid, action: ControlAction) -> Result<JobView, ErrorReply> {
    bus.query::<_, JobView>(keys::EXECUTOR_CONTROL, &JobControl { job_id, action }, WAIT)
        .await
        .map_err(|e| e.remote().cloned().unwrap_or_else(|| panic!("{e}")))
}

async fn jobs(bus: &Bus) -> Vec<JobView> {
    bus.query::<_, JobList>(keys::EXECUTOR_JOBS, &Empty {}, WAIT)
        .await
        .unwrap()
        .jobs
}

async fn view(bus: &Bus, id: Uuid) -> JobView {
    bus.query(&keys::executor_job(&id.to_string()), &Empty {}, WAIT)
        .await
        .unwrap()
}

/// Reads job events until one of job `id` matches.
async fn wait_event(
    events: &Subscription<JobEvent>,
    id: Uuid,
    what: &str,
    matches: impl Fn(&JobEventKind) -> bool,
) -> JobEventKind {
    loop {
        let i = tokio::time::timeout(WAIT, events.recv())
            .await
            .unwrap_or_else(|_| panic!("no event: {what}"))
            .unwrap();
        let Ok(ev) = i.msg else { continue };
        if ev.job_id == id && matches(&ev.kind) {
            return ev.kind;
        }
    }
}

fn log_says(text: &'static str) -> impl Fn(&JobEventKind) -> bool {
    move |k| matches!(k, JobEventKind::Log { text: t } if t.contains(text))
}

fn ended(k: &JobEventKind) -> bool {
    matches!(k, JobEventKind::Job { state, .. } if state.is_final())
}

/// The refusal of a submit or control while the journal cannot be written.
fn assert_journal_error(reply: &ErrorReply, dir: &Path, what: &str) {
    assert_eq!(reply.code, ErrorCode::Internal, "{reply}");
    assert!(
        reply.message.contains(what)
            && reply.message.contains("executor-journal.jsonl")
            && reply
                .details
                .iter()
                .any(|d| d.contains(&*dir.to_string_lossy())),
        "{reply:?}"
    );
}

type Running = (
    watch::Sender<bool>,
    tokio::task::JoinHandle<anyhow::Result<()>>,
);

async fn start_executor(ep: &str, state_dir: &Path) -> Running {
    let cfg = ExecutorConfig {
        state_dir: state_dir.to_path_buf(),
        planner_deadline: Duration::from_millis(300),
        ..Default::default()
    };
    let bus = Bus::open(&BusConfig::client(ep)).await.unwrap();
    let (stop, mut stopped) = watch::channel(false);
    let task = tokio::spawn(async move {
        let r = skillmesh_executor_service::run(cfg, bus.clone(), async move {
            let _ = stopped.wait_for(|s| *s).await;
        })
        .await;
        bus.close().await;
        r
    });
    (stop, task)
}

async fn stop(r: Running) {
    let _ = r.0.send(true);
    tokio::time::timeout(Duration::from_secs(10), r.1)
        .await
        .expect("the service stops")
        .unwrap()
        .unwrap();
}

#[tokio::test(flavor = "multi_thread")]
async fn a_full_disk_refuses_submits_holds_dispatch_and_recovers() {
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let open = || async { Bus::open(&BusConfig::client(&ep)).await.unwrap() };
    let dir: PathBuf = std::env::temp_dir().join(format!("executor-disk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let exec_dir = dir.join("executor");

    let kb_cfg = skillmesh_kb_service::KbServiceConfig {
        kb_dir: Path::new(env!("CARGO_MANIFEST_DIR")).join("../../kb/mrk40"),
        state_dir: dir.join("kb"),
    };
    let (kb_stop, mut kb_stopped) = watch::channel(false);
    let kb_bus = open().await;
    let kb_task = tokio::spawn(async move {
        skillmesh_kb_service::run(kb_cfg, kb_bus, async move {
            let _ = kb_stopped.wait_for(|s| *s).await;
        })
        .await
    });
    let gate = Gate::default();
    let adapter = Adapter::start(open().await, AdapterConfig::new("Gate"), gate.clone())
        .await
        .unwrap();
    for id in ["gate_1", "gate_2"] {
        adapter
            .add_robot(RobotInfo::new(id, "Gate", "storage").with_skill("move", &["storage"]))
            .await
            .unwrap();
    }
    // A robot the KB knows, so that its skill's effect (its location) applies.
    adapter
        .add_robot(RobotInfo::new("mavic_1", "Gate", "storage").with_skill("park", &["storage"]))
        .await
        .unwrap();
    let bus = open().await;
    bus.wait_alive(&keys::robot_alive("gate_2"), Duration::from_secs(10))
        .await
        .unwrap();
    let exec = start_executor(&ep, &exec_dir).await;
    bus.wait_alive(
        &keys::service_alive("executor", "*"),
        Duration::from_secs(30),
    )
    .await
    .unwrap();
    let events = bus
        .subscribe::<JobEvent>(keys::EXECUTOR_EVENTS_ANY)
        .await
        .unwrap();

    // 1. The disk is full (or fsync fails): a submit is refused, nothing starts.
    for fault in [Fault::DiskFull, Fault::SyncFails] {
        let full = faults::inject(&exec_dir, fault);
        let refused = submit(&bus, plan("two", false, "gate_1"))
            .await
            .expect_err("refused while the journal cannot be written");
        assert_journal_error(&refused, &exec_dir, "job not accepted");
        if fault == Fault::DiskFull {
            assert!(refused.message.contains("No space left"), "{refused}");
        }
        drop(full);
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert!(jobs(&bus).await.is_empty(), "no job was started");
    assert!(gate.received().is_empty(), "no command was sent");

    // 2. Room again: accepted. The disk fills while its first command runs: the
    // command's end cannot be journaled, so the next command is held.
    let job1 = submit(&bus, plan("two", false, "gate_1")).await.unwrap();
    assert_eq!(gate.wait_received(1).await, ["a"]);
    let full = faults::inject(&exec_dir, Fault::DiskFull);
    gate.release.add_permits(1);
    wait_event(&events, job1, "dispatch held", log_says("dispatch held")).await;
    let v = view(&bus, job1).await;
    assert_eq!(v.state, JobState::Running);
    let reason = v.reason.unwrap_or_default();
    assert!(
        reason.contains("dispatch held") && reason.contains("executor-journal.jsonl"),
        "{reason}"
    );
    // The service keeps running: it answers, and refuses what it cannot journal.
    let refused = submit(&bus, plan("two", false, "gate_2"))
        .await
        .unwrap_err();
    assert_journal_error(&refused, &exec_dir, "job not accepted");
    let refused = control(&bus, job1, ControlAction::Pause).await.unwrap_err();
    assert_journal_error(&refused, &exec_dir, "not journaled");
    tokio::time::sleep(Duration::from_millis(800)).await;
    assert_eq!(gate.received(), ["a"], "nothing sent while held");
    assert_eq!(jobs(&bus).await.len(), 1);

    // Room again: the held record is written (the job paused, as asked in memory).
    drop(full);
    wait_event(
        &events,
        job1,
        "dispatch resumes",
        log_says("dispatch resumes"),
    )
    .await;
    let v = control(&bus, job1, ControlAction::Resume).await.unwrap();
    assert_eq!(v.state, JobState::Running);
    assert_eq!(gate.wait_received(2).await, ["a", "b"]);
    gate.release.add_permits(1);
    let end = wait_event(&events, job1, "job 1 ends", ended).await;
    assert!(
        matches!(
            end,
            JobEventKind::Job {
                state: JobState::Succeeded,
                ..
            }
        ),
        "{end:?}"
    );

    // 3. The disk fills right after a submit is journaled: the job's first command
    // (after a speech node, so not in that record) is held until it can be journaled.
    let full = faults::inject_after(&exec_dir, Fault::DiskFull, 1);
    let job2 = submit(&bus, plan("say", true, "gate_2")).await.unwrap();
    wait_event(&events, job2, "dispatch held", log_says("dispatch held")).await;
    tokio::time::sleep(Duration::from_millis(800)).await;
    assert_eq!(gate.received().len(), 2, "nothing sent while held");
    drop(full);
    assert_eq!(gate.wait_received(3).await[2], "a");
    gate.release.add_permits(2);
    let end = wait_event(&events, job2, "job 2 ends", ended).await;
    assert!(
        matches!(
            end,
            JobEventKind::Job {
                state: JobState::Succeeded,
                ..
            }
        ),
        "{end:?}"
    );
    assert_eq!(gate.received().len(), 4);

    // 4. The KB's disk is full when a command's effects are to be written: the job waits
    // (the KB would not show what the robot did) and goes on once the KB takes them.
    let kb_full = faults::inject(&dir.join("kb"), Fault::DiskFull);
    let job3 = submit(&bus, plan_with("fx", false, "mavic_1", "park"))
        .await
        .unwrap();
    assert_eq!(gate.wait_received(5).await[4], "a");
    gate.release.add_permits(1);
    wait_event(&events, job3, "KB held", log_says("not in the KB yet")).await;
    tokio::time::sleep(Duration::from_millis(800)).await;
    assert_eq!(
        gate.received().len(),
        5,
        "nothing sent while the KB is behind"
    );
    drop(kb_full);
    wait_event(
        &events,
        job3,
        "KB took",
        log_says("the KB took the effects"),
    )
    .await;
    assert_eq!(gate.wait_received(6).await[5], "b");
    gate.release.add_permits(1);
    let end = wait_event(&events, job3, "job 3 ends", ended).await;
    assert!(
        matches!(
            end,
            JobEventKind::Job {
                state: JobState::Succeeded,
                ..
            }
        ),
        "{end:?}"
    );

    // 5. A job cancelled while its dispatch is held: the cancel is not acknowledged
    // (not journaled) but holds; its command is never sent, and its end is written once
    // the disk has room, so a restart does not resume it.
    let full = faults::inject_after(&exec_dir, Fault::DiskFull, 1);
    let job4 = submit(&bus, plan("say", true, "gate_2")).await.unwrap();
    wait_event(&events, job4, "dispatch held", log_says("dispatch held")).await;
    let refused = control(&bus, job4, ControlAction::Cancel)
        .await
        .unwrap_err();
    assert_journal_error(&refused, &exec_dir, "not journaled");
    assert_eq!(view(&bus, job4).await.state, JobState::Cancelled);
    drop(full);
    wait_event(
        &events,
        job4,
        "end written",
        log_says("journal is written again"),
    )
    .await;
    assert_eq!(gate.received().len(), 6, "the held command was never sent");

    // 6. After a restart: exactly the accepted jobs, ended, and no command again.
    stop(exec).await;
    let exec = start_executor(&ep, &exec_dir).await;
    let mut listed = vec![];
    for _ in 0..100 {
        listed = bus
            .query::<_, JobList>(keys::EXECUTOR_JOBS, &Empty {}, WAIT)
            .await
            .map(|l| l.jobs)
            .unwrap_or_default();
        if !listed.is_empty() {
            break;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let mut got: Vec<(Uuid, JobState)> = listed.iter().map(|j| (j.job_id, j.state)).collect();
    got.sort_by_key(|(id, _)| *id);
    let mut want = vec![
        (job1, JobState::Succeeded),
        (job2, JobState::Succeeded),
        (job3, JobState::Succeeded),
        (job4, JobState::Cancelled),
    ];
    want.sort_by_key(|(id, _)| *id);
    assert_eq!(got, want);
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert_eq!(gate.received().len(), 6, "no command sent twice");

    stop(exec).await;
    adapter.shutdown().await;
    let _ = kb_stop.send(true);
    let _ = tokio::time::timeout(Duration::from_secs(5), kb_task).await;
    bus.close().await;
    router.close().await;
    let _ = std::fs::remove_dir_all(&dir);
}
