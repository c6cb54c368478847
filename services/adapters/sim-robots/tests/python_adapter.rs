//! The Python example adapter (services/adapters/python/adapter.py), run as a child
//! process against a router opened here, driven from the Rust side. This test fails —
//! it does not skip — when `import zenoh` fails: CI installs eclipse-zenoh.

use serde_json::json;
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_proto::keys;
use skillmesh_proto::robot::*;
use skillmesh_proto::{Empty, ErrorCode, ErrorReply};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use uuid::Uuid;

const WAIT: Duration = Duration::from_secs(5);

/// Kills the child if the test fails before it stopped it.
struct Kid(Option<Child>);

impl Drop for Kid {
    fn drop(&mut self) {
        if let Some(c) = self.0.as_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn script() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../python/adapter.py")
}

fn action(skill: &str, location: &str) -> RobotAction {
    RobotAction {
        skill: skill.into(),
        location: location.into(),
        inputs: BTreeMap::new(),
        objects: BTreeMap::new(),
    }
}

fn command(action: RobotAction) -> CommandRequest {
    CommandRequest {
        command_id: Uuid::new_v4(),
        robot: "conveyor_1".into(),
        job_id: Uuid::new_v4(),
        node_id: "ship".into(),
        action,
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn the_python_adapter_serves_a_robot_like_the_sdk() {
    let probe = Command::new("python3")
        .args(["-c", "import zenoh"])
        .output()
        .expect("python3 must be installed");
    assert!(
        probe.status.success(),
        "`import zenoh` failed — install the Python binding: pip install eclipse-zenoh\n{}",
        String::from_utf8_lossy(&probe.stderr)
    );

    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let bus = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    let child = Command::new("python3")
        .arg(script())
        .args([
            "--connect",
            &ep,
            "--robot-id",
            "conveyor_1",
            "--robot-type",
            "Conveyor",
            "--instance",
            "py",
        ])
        .args([
            "--location",
            "shipping",
            "--locations",
            "shipping,storage",
            "--skill",
            "store=4",
            "--skill",
            "place=2",
        ])
        .args([
            "--max-payload-g",
            "500",
            "--sim-speed",
            "20",
            "--exit-on-stdin-eof",
        ])
        .stdin(Stdio::piped())
        .spawn()
        .expect("start adapter.py");
    let mut kid = Kid(Some(child));
    bus.wait_alive(&keys::robot_alive("conveyor_1"), Duration::from_secs(20))
        .await
        .expect("the Python robot's token");
    bus.wait_alive("skillmesh/adapter/Conveyor/py", WAIT)
        .await
        .unwrap();

    // check
    let check = |a: RobotAction| {
        let bus = bus.clone();
        async move {
            bus.query::<_, CheckReply>(
                &keys::robot_check("conveyor_1"),
                &CheckRequest {
                    robot: "conveyor_1".into(),
                    action: a,
                },
                WAIT,
            )
            .await
            .unwrap()
        }
    };
    assert_eq!(
        check(action("store", "shipping")).await,
        CheckReply {
            robot: "conveyor_1".into(),
            ok: true,
            reason: None
        }
    );
    let r = check(action("glue", "shipping")).await;
    assert!(!r.ok && r.reason.unwrap().contains("no `glue` skill"));
    let r = check(action("store", "storage")).await;
    assert!(!r.ok && r.reason.unwrap().contains("stationary"));
    let mut heavy = action("store", "shipping");
    heavy.inputs.insert("object".into(), json!("crate_1"));
    heavy.objects.insert(
        "crate_1".into(),
        [("weight_g".to_string(), json!(800))].into_iter().collect(),
    );
    let r = check(heavy).await;
    assert!(
        !r.ok
            && r.reason.as_deref().unwrap().contains("800 g")
            && r.reason.as_deref().unwrap().contains("500 g"),
        "{r:?}"
    );

    // estimate
    let req = EstimateRequest {
        robot: "conveyor_1".into(),
        from_location: None,
        actions: vec![action("store", "shipping"), action("place", "shipping")],
    };
    let est: EstimateReply = bus
        .query(&keys::robot_estimate("conveyor_1"), &req, WAIT)
        .await
        .unwrap();
    assert_eq!(
        est,
        EstimateReply {
            robot: "conveyor_1".into(),
            seconds: 6.0
        }
    );
    let req = EstimateRequest {
        robot: "conveyor_1".into(),
        from_location: None,
        actions: vec![action("fly", "shipping")],
    };
    let err = bus
        .query::<_, EstimateReply>(&keys::robot_estimate("conveyor_1"), &req, WAIT)
        .await
        .unwrap_err();
    assert_eq!(
        err.remote().unwrap().field.as_deref(),
        Some("actions[0]"),
        "{err}"
    );

    // assess: the planner's batched questions, answered in order like check/estimate
    let req = AssessRequest {
        robot: "conveyor_1".into(),
        checks: vec![action("store", "shipping"), action("fly", "shipping")],
        estimates: vec![
            vec![action("store", "shipping"), action("place", "shipping")],
            vec![action("fly", "shipping")],
        ],
    };
    let rep: AssessReply = bus
        .query(&keys::robot_assess("conveyor_1"), &req, WAIT)
        .await
        .unwrap();
    assert_eq!(rep.robot, "conveyor_1");
    assert!(rep.checks[0].ok, "{rep:?}");
    assert!(
        !rep.checks[1].ok && rep.checks[1].reason.is_some(),
        "{rep:?}"
    );
    assert_eq!(rep.estimates[0].seconds, Some(6.0));
    assert!(
        rep.estimates[1].seconds.is_none() && rep.estimates[1].error.is_some(),
        "{rep:?}"
    );

    // command: running events with progress, then done; busy; duplicate; log; state
    let outcomes = bus
        .subscribe::<CommandEvent>(&keys::robot_outcome("conveyor_1"))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let cmd = command(action("store", "shipping"));
    let start = Instant::now();
    let reply: CommandReply = bus
        .query(&keys::robot_command("conveyor_1"), &cmd, WAIT)
        .await
        .unwrap();
    assert_eq!(
        (reply.duplicate, reply.state.clone()),
        (false, CommandState::Running { progress: 0.0 })
    );
    let busy: CommandReply = bus
        .query(
            &keys::robot_command("conveyor_1"),
            &command(action("place", "shipping")),
            WAIT,
        )
        .await
        .unwrap();
    assert_eq!(
        busy.state,
        CommandState::Rejected {
            reason: format!("busy with {}", cmd.command_id)
        }
    );
    let mut progress = Vec::new();
    let done = loop {
        let ev = tokio::time::timeout(WAIT, outcomes.recv())
            .await
            .unwrap()
            .unwrap()
            .msg
            .unwrap();
        assert_eq!(
            (ev.command_id, ev.job_id, ev.node_id.as_str()),
            (cmd.command_id, cmd.job_id, "ship")
        );
        match ev.state {
            CommandState::Running { progress: p } => progress.push(p),
            other => break other,
        }
    };
    assert_eq!(
        done,
        CommandState::Done {
            outcome: "success".into(),
            message: None
        }
    );
    assert!(
        start.elapsed() >= Duration::from_millis(200),
        "4 s at sim speed 20: {:?}",
        start.elapsed()
    );
    assert_eq!(progress.last(), Some(&1.0));
    let again: CommandReply = bus
        .query(&keys::robot_command("conveyor_1"), &cmd, WAIT)
        .await
        .unwrap();
    assert_eq!((again.duplicate, again.state), (true, done));
    let log: CommandLog = bus
        .query(&keys::robot_log("conveyor_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(
        log,
        CommandLog {
            robot: "conveyor_1".into(),
            executed: vec![cmd.command_id]
        }
    );
    let state: RobotState = bus
        .query(&keys::robot_state("conveyor_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(
        state,
        RobotState {
            robot: "conveyor_1".into(),
            robot_type: "Conveyor".into(),
            location: "shipping".into(),
            busy: false,
            current_command: None,
            commands_executed: 1
        }
    );

    // failure injection
    let inj = InjectFailure {
        outcome: "navigation_error".into(),
        count: 1,
        ..Default::default()
    };
    let r: InjectReply = bus
        .query(&keys::robot_inject("conveyor_1"), &inj, WAIT)
        .await
        .unwrap();
    assert_eq!(
        r,
        InjectReply {
            robot: "conveyor_1".into(),
            pending_failures: 1,
            probability: 0.0
        }
    );
    let failing = command(action("place", "shipping"));
    let _: CommandReply = bus
        .query(&keys::robot_command("conveyor_1"), &failing, WAIT)
        .await
        .unwrap();
    let outcome = loop {
        let ev = tokio::time::timeout(WAIT, outcomes.recv())
            .await
            .unwrap()
            .unwrap()
            .msg
            .unwrap();
        if let CommandState::Done { outcome, .. } = ev.state {
            break outcome;
        }
    };
    assert_eq!(outcome, "navigation_error");

    // malformed requests: structured errors, and the adapter keeps serving
    for name in ["check", "estimate", "command", "state", "inject", "log"] {
        let key = format!("skillmesh/robot/conveyor_1/{name}");
        let replies = bus
            .session()
            .get(key.as_str())
            .payload("{not json")
            .await
            .unwrap();
        let reply = tokio::time::timeout(WAIT, replies.recv_async())
            .await
            .unwrap()
            .unwrap();
        let e: ErrorReply = skillmesh_bus::decode(
            &reply
                .result()
                .expect_err("an error reply")
                .payload()
                .to_bytes(),
        )
        .unwrap();
        assert_eq!(
            (e.code, e.key.as_deref()),
            (ErrorCode::BadRequest, Some(key.as_str())),
            "{name}: {e}"
        );
    }
    let err = bus
        .query::<_, CheckReply>(
            &keys::robot_check("conveyor_1"),
            &json!({"robot": "conveyor_1"}),
            WAIT,
        )
        .await
        .unwrap_err();
    assert_eq!(err.remote().unwrap().field.as_deref(), Some("action"));
    let err = bus
        .query::<_, RobotState>(&keys::robot_state("conveyor_1"), &json!({"v": 9}), WAIT)
        .await
        .unwrap_err();
    assert_eq!(err.remote().unwrap().code, ErrorCode::UnsupportedVersion);
    let _: RobotState = bus
        .query(&keys::robot_state("conveyor_1"), &Empty {}, WAIT)
        .await
        .unwrap();

    // cancel: a running command stops early with outcome `cancelled` and the reason
    let cmd = command(action("store", "shipping"));
    let _: CommandReply = bus
        .query(&keys::robot_command("conveyor_1"), &cmd, WAIT)
        .await
        .unwrap();
    let cancel = CancelRequest {
        robot: "conveyor_1".into(),
        command_id: cmd.command_id,
        reason: Some("its job was cancelled".into()),
    };
    let r: CommandReply = bus
        .query(&keys::robot_cancel("conveyor_1"), &cancel, WAIT)
        .await
        .unwrap();
    assert!(matches!(r.state, CommandState::Running { .. }), "{r:?}");
    let deadline = Instant::now() + Duration::from_secs(10);
    let ended = loop {
        let r: CommandReply = bus
            .query(&keys::robot_cancel("conveyor_1"), &cancel, WAIT)
            .await
            .unwrap();
        if !matches!(r.state, CommandState::Running { .. }) {
            break r.state;
        }
        assert!(Instant::now() < deadline, "the command never stopped");
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    assert_eq!(
        ended,
        CommandState::Done {
            outcome: "cancelled".into(),
            message: Some("its job was cancelled".into())
        }
    );
    let unknown = CancelRequest {
        command_id: Uuid::new_v4(),
        ..cancel
    };
    let err = bus
        .query::<_, CommandReply>(&keys::robot_cancel("conveyor_1"), &unknown, WAIT)
        .await
        .unwrap_err();
    assert_eq!(err.remote().unwrap().code, ErrorCode::NotFound, "{err}");

    // graceful shutdown when its stdin closes: tokens go, the process exits cleanly
    let mut child = kid.0.take().unwrap();
    drop(child.stdin.take());
    let deadline = Instant::now() + Duration::from_secs(10);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(Instant::now() < deadline, "adapter.py did not exit");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert!(status.success(), "{status}");
    assert!(bus
        .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(300))
        .await
        .unwrap()
        .is_empty());
    bus.close().await;
    router.close().await;
}
