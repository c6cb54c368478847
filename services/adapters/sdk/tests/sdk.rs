//! The SDK on real Zenoh sessions on loopback (router + clients, multicast off).

mod common;

use common::*;
use serde_json::json;
use skillmesh_adapter_sdk::{Adapter, AdapterConfig, FailureRule, Point, RobotInfo, Site};
use skillmesh_bus::Bus;
use skillmesh_proto::robot::*;
use skillmesh_proto::{keys, Empty, ErrorCode, ErrorReply};
use std::sync::atomic::Ordering;
use std::time::Duration;
use uuid::Uuid;

fn mobipick(id: &str) -> RobotInfo {
    RobotInfo::new(id, "TestBot", "storage")
        .with_skill("move", &["storage", "workbench"])
        .with_skill("grab", &["storage", "workbench"])
        .with_property("max_payload", json!(100))
}

async fn adapter(bus: &Bus, robots: &[&str]) -> Adapter<TestDriver> {
    adapter_with(bus, AdapterConfig::new("TestBot"), robots).await
}

async fn adapter_with(bus: &Bus, config: AdapterConfig, robots: &[&str]) -> Adapter<TestDriver> {
    let a = Adapter::start(bus.clone(), config, TestDriver::default())
        .await
        .unwrap();
    let mut site = Site::default();
    site.locations
        .insert("storage".into(), Point { x: 0.0, y: 0.0 });
    site.locations
        .insert("workbench".into(), Point { x: 6.0, y: 8.0 });
    a.set_site(site);
    for r in robots {
        a.add_robot(mobipick(r)).await.unwrap();
    }
    a
}

async fn send(bus: &Bus, cmd: &CommandRequest) -> CommandReply {
    bus.query(&keys::robot_command(&cmd.robot), cmd, WAIT)
        .await
        .unwrap()
}

/// A robot's command events, once the router knows the subscription.
async fn outcomes_of(bus: &Bus, robot: &str) -> skillmesh_bus::Subscription<CommandEvent> {
    let sub = bus
        .subscribe::<CommandEvent>(&keys::robot_outcome(robot))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;
    sub
}

async fn gone(bus: &Bus, key: &str) -> bool {
    bus.alive(key, Duration::from_millis(200))
        .await
        .unwrap()
        .is_empty()
}

#[tokio::test(flavor = "multi_thread")]
async fn tokens_appear_per_robot_and_disappear_on_remove_and_shutdown() {
    let (router, abus, client) = mesh().await;
    let config = AdapterConfig::new("TestBot");
    let adapter_key = keys::adapter_alive("TestBot", &config.instance);
    let a = adapter_with(&abus, config, &["bot_1", "bot_2"]).await;
    client.wait_alive(&adapter_key, WAIT).await.unwrap();
    eventually("both robot tokens", || async {
        client
            .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(200))
            .await
            .unwrap()
            .len()
            == 2
    })
    .await;
    assert_eq!(
        client
            .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(300))
            .await
            .unwrap(),
        vec![keys::robot_alive("bot_1"), keys::robot_alive("bot_2")]
    );

    assert!(a.remove_robot("bot_1").await);
    assert!(
        !a.remove_robot("bot_1").await,
        "removing twice reports it was not served"
    );
    eventually("bot_1 token gone", || {
        gone(&client, "skillmesh/robot/bot_1/alive")
    })
    .await;
    assert!(
        !gone(&client, "skillmesh/robot/bot_2/alive").await,
        "the other robot stays"
    );
    let err = client
        .query::<_, RobotState>(
            &keys::robot_state("bot_1"),
            &Empty {},
            Duration::from_millis(400),
        )
        .await;
    assert!(err.is_err(), "a removed robot no longer answers");

    a.shutdown().await;
    eventually("every robot token gone", || {
        gone(&client, keys::ROBOT_ALIVE_ANY)
    })
    .await;
    eventually("adapter token gone", || gone(&client, &adapter_key)).await;
    assert!(
        a.add_robot(mobipick("bot_3")).await.is_err(),
        "no robots after shutdown"
    );
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn check_and_estimate_answer_with_reasons() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let check = |act: RobotAction| {
        let client = client.clone();
        async move {
            client
                .query::<_, CheckReply>(
                    &keys::robot_check("bot_1"),
                    &CheckRequest {
                        robot: "bot_1".into(),
                        action: act,
                    },
                    WAIT,
                )
                .await
                .unwrap()
        }
    };
    assert_eq!(
        check(action("move", "workbench")).await,
        CheckReply {
            robot: "bot_1".into(),
            ok: true,
            reason: None
        }
    );
    let r = check(action("glue", "workbench")).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("no `glue` skill"),
        "{r:?}"
    );
    let r = check(action("move", "shipping")).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("shipping"),
        "{r:?}"
    );
    let mut heavy = action("grab", "storage");
    heavy.inputs.insert("object".into(), json!("housing_1"));
    heavy.objects.insert(
        "housing_1".into(),
        [("weight".to_string(), json!(180))].into_iter().collect(),
    );
    let r = check(heavy).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("180"),
        "the driver's reason: {r:?}"
    );

    // Estimate: 2 s per action plus 1 s per metre; storage→workbench is 10 m.
    let est = |from: Option<&str>, acts: Vec<RobotAction>| {
        let client = client.clone();
        let req = EstimateRequest {
            robot: "bot_1".into(),
            from_location: from.map(str::to_string),
            actions: acts,
        };
        async move {
            client
                .query::<_, EstimateReply>(&keys::robot_estimate("bot_1"), &req, WAIT)
                .await
        }
    };
    assert_eq!(
        est(None, vec![action("move", "workbench")])
            .await
            .unwrap()
            .seconds,
        12.0
    );
    assert_eq!(
        est(
            Some("workbench"),
            vec![action("move", "workbench"), action("move", "storage")]
        )
        .await
        .unwrap()
        .seconds,
        14.0
    );
    let err = est(
        None,
        vec![action("move", "workbench"), action("glue", "storage")],
    )
    .await
    .unwrap_err();
    assert_eq!(
        err.remote().unwrap().field.as_deref(),
        Some("actions[1]"),
        "{err}"
    );

    // `assess` batches the same questions and answers each as check/estimate would.
    let heavy = {
        let mut h = action("grab", "storage");
        h.inputs.insert("object".into(), json!("housing_1"));
        h.objects.insert(
            "housing_1".into(),
            [("weight".to_string(), json!(180))].into_iter().collect(),
        );
        h
    };
    let checks = vec![
        action("move", "workbench"),
        action("glue", "workbench"),
        heavy,
    ];
    let estimates = vec![
        vec![action("move", "workbench")],
        vec![action("move", "workbench"), action("glue", "storage")],
    ];
    let rep = client
        .query::<_, AssessReply>(
            &keys::robot_assess("bot_1"),
            &AssessRequest {
                robot: "bot_1".into(),
                checks: checks.clone(),
                estimates: estimates.clone(),
            },
            WAIT,
        )
        .await
        .unwrap();
    assert_eq!(rep.checks.len(), 3);
    for (c, a) in rep.checks.iter().zip(checks) {
        assert_eq!(c, &check(a).await, "assess answers like check");
    }
    assert_eq!(rep.estimates[0].seconds, Some(12.0));
    assert!(
        rep.estimates[1].seconds.is_none()
            && rep.estimates[1].error.as_deref().unwrap().contains("glue"),
        "an estimate the robot cannot give says why: {:?}",
        rep.estimates[1]
    );

    // A request naming another robot is refused by field.
    let err = client
        .query::<_, CheckReply>(
            &keys::robot_check("bot_1"),
            &CheckRequest {
                robot: "bot_9".into(),
                action: action("move", "storage"),
            },
            WAIT,
        )
        .await
        .unwrap_err();
    assert_eq!(err.remote().unwrap().code, ErrorCode::Invalid);
    assert_eq!(err.remote().unwrap().field.as_deref(), Some("robot"));

    // Out of service: every check fails with that reason.
    a.update_robot("bot_1", |r| r.in_service = false).await;
    let r = check(action("move", "workbench")).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("out of service"),
        "{r:?}"
    );
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_command_runs_reports_progress_and_its_outcome_moves_the_robot() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let outcomes = client
        .subscribe::<CommandEvent>(&keys::robot_outcome("bot_1"))
        .await
        .unwrap();
    let states = client
        .subscribe::<RobotState>(&keys::robot_state("bot_1"))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(300)).await;

    let cmd = command("bot_1", action("move", "workbench"));
    let reply = send(&client, &cmd).await;
    assert_eq!(reply.state, CommandState::Running { progress: 0.0 });
    assert!(!reply.duplicate);

    let mut progress = Vec::new();
    let done = loop {
        let ev = next(&outcomes).await;
        assert_eq!(
            (ev.command_id, ev.job_id, ev.node_id.as_str()),
            (cmd.command_id, cmd.job_id, "n1")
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
    assert_eq!(progress.first(), Some(&0.0));
    assert_eq!(progress.last(), Some(&1.0));
    assert!(
        progress.windows(2).all(|w| w[0] < w[1]),
        "progress rises: {progress:?}"
    );

    // Published state: busy at storage, then free at the workbench.
    // (The state published when the robot was added may still arrive first.)
    let mut first = next(&states).await;
    if !first.busy && first.commands_executed == 0 {
        first = next(&states).await;
    }
    assert!(
        first.busy && first.location == "storage" && first.current_command == Some(cmd.command_id),
        "{first:?}"
    );
    let last = next(&states).await;
    assert_eq!(
        last,
        RobotState {
            robot: "bot_1".into(),
            robot_type: "TestBot".into(),
            location: "workbench".into(),
            busy: false,
            current_command: None,
            commands_executed: 1
        }
    );
    let queried: RobotState = client
        .query(&keys::robot_state("bot_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(queried, last);
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn the_same_command_id_twice_runs_once_and_a_second_command_while_busy_is_rejected() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let cmd = command("bot_1", slow(action("move", "workbench"), 400));
    assert!(!send(&client, &cmd).await.duplicate);
    let again = send(&client, &cmd).await;
    assert!(again.duplicate, "same id while running");
    assert!(
        matches!(again.state, CommandState::Running { .. }),
        "{again:?}"
    );

    let other = command("bot_1", action("move", "storage"));
    let busy = send(&client, &other).await;
    assert_eq!(
        busy.state,
        CommandState::Rejected {
            reason: format!("busy with {}", cmd.command_id)
        }
    );
    assert!(!busy.duplicate);

    eventually("the command finishes", || async {
        !a.state("bot_1").unwrap().busy
    })
    .await;
    let after = send(&client, &cmd).await;
    assert_eq!(
        (after.duplicate, after.state),
        (
            true,
            CommandState::Done {
                outcome: "success".into(),
                message: None
            }
        )
    );
    // The rejected id was never started, so once the robot is free it can run.
    let retried = send(&client, &other).await;
    assert_eq!(
        (retried.duplicate, retried.state),
        (false, CommandState::Running { progress: 0.0 })
    );
    eventually("the retry finishes", || async {
        !a.state("bot_1").unwrap().busy
    })
    .await;

    let log: CommandLog = client
        .query(&keys::robot_log("bot_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(log.executed, vec![cmd.command_id, other.command_id]);
    assert_eq!(
        a.driver().executions.load(Ordering::SeqCst),
        2,
        "the duplicate never reached the driver"
    );
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn an_injected_navigation_error_is_the_next_outcome_only() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let outcomes = outcomes_of(&client, "bot_1").await;
    let inj = InjectFailure {
        outcome: "navigation_error".into(),
        count: 1,
        ..Default::default()
    };
    let r: InjectReply = client
        .query(&keys::robot_inject("bot_1"), &inj, WAIT)
        .await
        .unwrap();
    assert_eq!((r.pending_failures, r.probability), (1, 0.0));
    let bad = InjectFailure {
        outcome: "error".into(),
        probability: 2.0,
        ..Default::default()
    };
    let err = client
        .query::<_, InjectReply>(&keys::robot_inject("bot_1"), &bad, WAIT)
        .await
        .unwrap_err();
    assert_eq!(err.remote().unwrap().field.as_deref(), Some("probability"));

    async fn final_outcome(sub: &skillmesh_bus::Subscription<CommandEvent>) -> String {
        loop {
            if let CommandState::Done { outcome, .. } = next(sub).await.state {
                return outcome;
            }
        }
    }
    send(&client, &command("bot_1", action("move", "workbench"))).await;
    assert_eq!(final_outcome(&outcomes).await, "navigation_error");
    assert_eq!(
        a.state("bot_1").unwrap().location,
        "storage",
        "a failed move does not arrive"
    );
    eventually("free", || async { !a.state("bot_1").unwrap().busy }).await;
    send(&client, &command("bot_1", action("move", "workbench"))).await;
    assert_eq!(final_outcome(&outcomes).await, "success");
    assert_eq!(a.state("bot_1").unwrap().commands_executed, 2);
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn configured_failures_apply_to_their_robots() {
    let (router, abus, client) = mesh().await;
    let mut config = AdapterConfig::new("TestBot");
    config.failures = vec![FailureRule {
        robot: Some("bot_2".into()),
        inject: InjectFailure {
            outcome: "error".into(),
            count: 3,
            ..Default::default()
        },
    }];
    let a = adapter_with(&abus, config, &["bot_1", "bot_2"]).await;
    let r1: InjectReply = client
        .query(
            &keys::robot_inject("bot_1"),
            &InjectFailure::default(),
            WAIT,
        )
        .await
        .unwrap();
    let r2: InjectReply = client
        .query(
            &keys::robot_inject("bot_2"),
            &InjectFailure::default(),
            WAIT,
        )
        .await
        .unwrap();
    assert_eq!((r1.pending_failures, r2.pending_failures), (0, 3));
    a.shutdown().await;

    let mut bad = AdapterConfig::new("TestBot");
    bad.failures = vec![FailureRule {
        robot: None,
        inject: InjectFailure {
            outcome: "".into(),
            count: 1,
            ..Default::default()
        },
    }];
    assert!(Adapter::start(abus.clone(), bad, TestDriver::default())
        .await
        .is_err());
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn malformed_json_gets_bad_request_on_every_queryable_and_serving_goes_on() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let all = [
        keys::robot_check("bot_1"),
        keys::robot_estimate("bot_1"),
        keys::robot_assess("bot_1"),
        keys::robot_cancel("bot_1"),
        keys::robot_command("bot_1"),
        keys::robot_state("bot_1"),
        keys::robot_inject("bot_1"),
        keys::robot_log("bot_1"),
    ];
    // Wait until the queryables are discovered.
    let _: RobotState = client
        .query(&keys::robot_state("bot_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    for key in &all {
        for payload in ["{not json", "[1, 2"] {
            let replies = client
                .session()
                .get(key.as_str())
                .payload(payload)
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
            assert_eq!(e.code, ErrorCode::BadRequest, "{key}: {e}");
            assert_eq!(e.key.as_deref(), Some(key.as_str()));
        }
    }
    // Well-formed JSON of the wrong shape is a bad request too, naming the problem.
    for key in &all[..3] {
        let err = client
            .query::<_, serde_json::Value>(key, &json!({"robot": 5}), WAIT)
            .await
            .unwrap_err();
        assert_eq!(err.remote().unwrap().code, ErrorCode::BadRequest, "{key}");
    }
    let reply = send(&client, &command("bot_1", action("move", "workbench"))).await;
    assert_eq!(
        reply.state,
        CommandState::Running { progress: 0.0 },
        "still serving"
    );
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_robot_added_at_run_time_answers() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let _: RobotState = client
        .query(&keys::robot_state("bot_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    let late = RobotInfo::new("late_1", "TestBot", "workbench").with_skill("move", &["storage"]);
    a.add_robot(late.clone()).await.unwrap();
    assert!(matches!(
        a.add_robot(late).await,
        Err(skillmesh_adapter_sdk::AdapterError::DuplicateRobot(_))
    ));
    client
        .wait_alive(&keys::robot_alive("late_1"), WAIT)
        .await
        .unwrap();
    let s: RobotState = client
        .query(&keys::robot_state("late_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(
        (s.location.as_str(), s.robot_type.as_str()),
        ("workbench", "TestBot")
    );
    let c: CheckReply = client
        .query(
            &keys::robot_check("late_1"),
            &CheckRequest {
                robot: "late_1".into(),
                action: action("move", "storage"),
            },
            WAIT,
        )
        .await
        .unwrap();
    assert!(c.ok);
    let cmd = command("late_1", action("move", "storage"));
    send(&client, &cmd).await;
    eventually("late_1 arrives", || async {
        a.state("late_1").unwrap().location == "storage"
    })
    .await;
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn shutdown_aborts_a_long_command_publishes_its_outcome_and_refuses_new_ones() {
    let (router, abus, client) = mesh().await;
    let mut config = AdapterConfig::new("TestBot");
    config.shutdown_grace = Duration::from_millis(200);
    let a = adapter_with(&abus, config, &["bot_1"]).await;
    let outcomes = outcomes_of(&client, "bot_1").await;
    let cmd = command("bot_1", slow(action("move", "workbench"), 20_000));
    send(&client, &cmd).await;
    let start = std::time::Instant::now();
    let stopping = {
        let a = a.clone();
        tokio::spawn(async move { a.shutdown().await })
    };
    tokio::time::sleep(Duration::from_millis(50)).await;
    let refused = send(&client, &command("bot_1", action("move", "storage"))).await;
    assert_eq!(
        refused.state,
        CommandState::Rejected {
            reason: "the adapter is shutting down".into()
        }
    );
    stopping.await.unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(3),
        "shutdown does not wait for the 20 s command"
    );
    let done = loop {
        if let CommandState::Done { outcome, .. } = next(&outcomes).await.state {
            break outcome;
        }
    };
    assert_eq!(done, "error");
    assert!(a.state("bot_1").is_none(), "no robot served after shutdown");
    eventually("token gone", || gone(&client, keys::ROBOT_ALIVE_ANY)).await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn concurrent_sends_of_one_command_id_start_it_once() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let _: RobotState = client
        .query(&keys::robot_state("bot_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    let cmd = command("bot_1", slow(action("move", "workbench"), 300));
    let sends: Vec<_> = (0..6)
        .map(|_| {
            let client = client.clone();
            let cmd = cmd.clone();
            tokio::spawn(async move { send(&client, &cmd).await })
        })
        .collect();
    let mut fresh = 0;
    for s in sends {
        let r = s.await.unwrap();
        assert!(
            matches!(r.state, CommandState::Running { .. }),
            "never rejected as busy with itself: {r:?}"
        );
        fresh += usize::from(!r.duplicate);
    }
    assert_eq!(fresh, 1, "exactly one send started it");
    eventually("done", || async { !a.state("bot_1").unwrap().busy }).await;
    assert_eq!(a.driver().executions.load(Ordering::SeqCst), 1);
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn removing_a_busy_robot_aborts_its_command_with_an_outcome() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let outcomes = outcomes_of(&client, "bot_1").await;
    let cmd = command("bot_1", slow(action("move", "workbench"), 20_000));
    send(&client, &cmd).await;
    tokio::time::sleep(Duration::from_millis(100)).await;
    assert!(a.remove_robot("bot_1").await);
    let outcome = loop {
        let ev = next(&outcomes).await;
        if let CommandState::Done { outcome, .. } = ev.state {
            assert_eq!(ev.command_id, cmd.command_id);
            break outcome;
        }
    };
    assert_eq!(outcome, "error");
    a.shutdown().await;
    close([client, abus, router]).await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_cancelled_command_stops_early_and_frees_the_robot() {
    let (router, abus, client) = mesh().await;
    let a = adapter(&abus, &["bot_1"]).await;
    let outcomes = outcomes_of(&client, "bot_1").await;
    let cancel = |id: Uuid| {
        let client = client.clone();
        async move {
            client
                .query::<_, CommandReply>(
                    &keys::robot_cancel("bot_1"),
                    &CancelRequest {
                        robot: "bot_1".into(),
                        command_id: id,
                        reason: Some("its job was cancelled".into()),
                    },
                    WAIT,
                )
                .await
        }
    };
    // Unknown commands are named as such.
    let err = cancel(Uuid::new_v4()).await.unwrap_err();
    assert_eq!(err.remote().unwrap().code, ErrorCode::NotFound, "{err}");

    // A 20 s move, cancelled at once: it ends `cancelled` with the reason, long before.
    let mut long = action("move", "workbench");
    long.inputs.insert("ms".into(), json!(20_000));
    let cmd = command("bot_1", long);
    let started = std::time::Instant::now();
    assert!(matches!(
        send(&client, &cmd).await.state,
        CommandState::Running { .. }
    ));
    let r = cancel(cmd.command_id).await.unwrap();
    assert!(matches!(r.state, CommandState::Running { .. }), "{r:?}");
    let done = loop {
        let ev = next(&outcomes).await;
        if let CommandState::Done { .. } = ev.state {
            break ev.state;
        }
    };
    assert_eq!(
        done,
        CommandState::Done {
            outcome: "cancelled".into(),
            message: Some("its job was cancelled".into())
        }
    );
    assert!(started.elapsed() < Duration::from_secs(10), "stopped early");
    // The robot did not get there, and takes the next command.
    let state: RobotState = client
        .query(&keys::robot_state("bot_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert!(!state.busy && state.location == "storage", "{state:?}");
    // Cancelling it again answers how it ended, and changes nothing.
    assert_eq!(cancel(cmd.command_id).await.unwrap().state, done);
    let next_cmd = command("bot_1", action("move", "workbench"));
    assert!(matches!(
        send(&client, &next_cmd).await.state,
        CommandState::Running { .. }
    ));
    a.shutdown().await;
    close([client, abus, router]).await;
}
