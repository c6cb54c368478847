//! Simulated MRK4.0 robots on a real loopback mesh, robots from a fake KB serving the
//! resolved `kb/mrk40` instances.

mod common;

use common::*;
use skillmesh_adapter_sdk::fake_kb::FakeKb;
use skillmesh_bus::Bus;
use skillmesh_proto::keys;
use skillmesh_proto::robot::*;
use skillmesh_proto::Empty;
use std::time::{Duration, Instant};

async fn check(bus: &Bus, robot: &str, action: RobotAction) -> CheckReply {
    bus.query(
        &keys::robot_check(robot),
        &CheckRequest {
            robot: robot.into(),
            action,
        },
        WAIT,
    )
    .await
    .unwrap()
}

async fn estimate(bus: &Bus, robot: &str, from: Option<&str>, actions: Vec<RobotAction>) -> f64 {
    let req = EstimateRequest {
        robot: robot.into(),
        from_location: from.map(str::to_string),
        actions,
    };
    bus.query::<_, EstimateReply>(&keys::robot_estimate(robot), &req, WAIT)
        .await
        .unwrap()
        .seconds
}

/// Sends a command and waits for its final outcome; returns it with the real time it took.
async fn run_command(bus: &Bus, cmd: &CommandRequest) -> (String, Option<String>, Duration) {
    let sub = bus
        .subscribe::<CommandEvent>(&keys::robot_outcome(&cmd.robot))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(150)).await;
    let start = Instant::now();
    let reply: CommandReply = bus
        .query(&keys::robot_command(&cmd.robot), cmd, WAIT)
        .await
        .unwrap();
    assert_eq!(
        reply.state,
        CommandState::Running { progress: 0.0 },
        "accepted: {reply:?}"
    );
    loop {
        let ev = tokio::time::timeout(WAIT * 2, sub.recv())
            .await
            .expect("an outcome in time")
            .unwrap()
            .msg
            .unwrap();
        if ev.command_id != cmd.command_id {
            continue;
        }
        if let CommandState::Done { outcome, message } = ev.state {
            return (outcome, message, start.elapsed());
        }
    }
}

async fn state(bus: &Bus, robot: &str) -> RobotState {
    bus.query(&keys::robot_state(robot), &Empty {}, WAIT)
        .await
        .unwrap()
}

#[tokio::test(flavor = "multi_thread")]
async fn every_mrk40_robot_type_is_served_with_its_kb_location() {
    let (ep, router, client) = mesh().await;
    let fx = mrk40();
    let _kb = FakeKb::serve(&router, fx.views.clone()).await.unwrap();
    let types = [
        ("MobiPick", "mobipick_1", "workbench"),
        ("YuMi", "yumi_1", "yumi_cell"),
        ("Mavic2", "mavic_1", "storage"),
        ("Sawyer", "sawyer_1", "shipping"),
        ("KukaArm", "kuka_1", "kuka_cell"),
        ("MiRToolbox", "mir_toolbox_1", "storage"),
        ("BaxterMobile", "baxter_1", "storage"),
    ];
    let mut sims = Vec::new();
    for (t, _, _) in types {
        sims.push(Sim::spawn(&ep, sim_config(t, 0.0)).await);
    }
    for (t, robot, location) in types {
        client
            .wait_alive(&keys::robot_alive(robot), WAIT)
            .await
            .unwrap();
        let s = state(&client, robot).await;
        assert_eq!(
            (s.robot_type.as_str(), s.location.as_str(), s.busy),
            (t, location, false),
            "{robot}"
        );
        assert_eq!(
            client
                .alive(
                    &format!("skillmesh/adapter/{t}/*"),
                    Duration::from_millis(300)
                )
                .await
                .unwrap()
                .len(),
            1,
            "{t}"
        );
    }
    assert_eq!(
        client
            .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(300))
            .await
            .unwrap()
            .len(),
        7,
        "one adapter per type, each robot once"
    );

    // Table 4 as the adapters answer it: who can inspect where.
    let inspect_at = |loc: &'static str| fx.action("inspect", loc, Some("edelgold_b_minus"));
    assert!(check(&client, "yumi_1", inspect_at("yumi_cell")).await.ok);
    assert!(check(&client, "kuka_1", inspect_at("kuka_cell")).await.ok);
    let r = check(&client, "yumi_1", inspect_at("kuka_cell")).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("kuka_cell"),
        "{r:?}"
    );
    let r = check(&client, "sawyer_1", fx.action("move", "storage", None)).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("no `move` skill"),
        "{r:?}"
    );
    for s in sims {
        s.stop().await;
    }
    assert!(
        client
            .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(300))
            .await
            .unwrap()
            .is_empty(),
        "shut down"
    );
    client.close().await;
    router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn the_drone_rejects_the_heavy_housing_and_gold_needs_a_gentle_gripper() {
    let (ep, router, client) = mesh().await;
    let fx = mrk40();
    let _kb = FakeKb::serve(&router, fx.views.clone()).await.unwrap();
    let drone = Sim::spawn(&ep, sim_config("Mavic2", 0.0)).await;
    let sawyer = Sim::spawn(&ep, sim_config("Sawyer", 0.0)).await;
    let mobipick = Sim::spawn(&ep, sim_config("MobiPick", 0.0)).await;
    client
        .wait_alive(&keys::robot_alive("mavic_1"), WAIT)
        .await
        .unwrap();

    for skill in ["grab", "store"] {
        let r = check(
            &client,
            "mavic_1",
            fx.action(skill, "storage", Some("edelgold_b_minus")),
        )
        .await;
        assert!(!r.ok, "{skill}: {r:?}");
        let reason = r.reason.unwrap();
        assert!(
            reason.contains("180 g")
                && reason.contains("100 g")
                && reason.contains("edelgold_b_minus"),
            "{skill}: {reason}"
        );
    }
    // Light enough: the cover glass.
    assert!(
        check(
            &client,
            "mavic_1",
            fx.action("store", "storage", Some("crystalclear_45mm"))
        )
        .await
        .ok
    );
    // Outside the flight zone.
    let r = check(&client, "mavic_1", fx.action("move", "shipping", None)).await;
    assert!(!r.ok && r.reason.unwrap().contains("shipping"));

    // Sawyer lifts 4 kg but has a metal gripper; the gold housing needs textile.
    client
        .wait_alive(&keys::robot_alive("sawyer_1"), WAIT)
        .await
        .unwrap();
    let r = check(
        &client,
        "sawyer_1",
        fx.action("grab", "shipping", Some("edelgold_b_minus")),
    )
    .await;
    let reason = r.reason.expect("refused");
    assert!(
        reason.contains("textile") && reason.contains("gold") && reason.contains("metal"),
        "{reason}"
    );
    assert!(
        check(
            &client,
            "sawyer_1",
            fx.action("grab", "shipping", Some("berger_classic"))
        )
        .await
        .ok,
        "steel is fine"
    );
    client
        .wait_alive(&keys::robot_alive("mobipick_1"), WAIT)
        .await
        .unwrap();
    assert!(
        check(
            &client,
            "mobipick_1",
            fx.action("grab", "storage", Some("edelgold_b_minus"))
        )
        .await
        .ok,
        "textile gripper"
    );

    for s in [drone, sawyer, mobipick] {
        s.stop().await;
    }
    client.close().await;
    router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn storage_capacity_is_enforced_and_freed_by_unloading() {
    let (ep, router, client) = mesh().await;
    let fx = mrk40();
    let _kb = FakeKb::serve(&router, fx.views.clone()).await.unwrap();
    let drone = Sim::spawn(&ep, sim_config("Mavic2", 0.0)).await;
    client
        .wait_alive(&keys::robot_alive("mavic_1"), WAIT)
        .await
        .unwrap();
    let (o, m, _) = run_command(
        &client,
        &command(
            "mavic_1",
            fx.action("store", "storage", Some("crystalclear_45mm")),
        ),
    )
    .await;
    assert_eq!(o, "success", "{m:?}");
    let r = check(
        &client,
        "mavic_1",
        fx.action("store", "storage", Some("crystalclear_40mm")),
    )
    .await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("full (1 of 1"),
        "{r:?}"
    );
    // Refused as a command too, with the same reason, and nothing runs.
    let reply: CommandReply = client
        .query(
            &keys::robot_command("mavic_1"),
            &command(
                "mavic_1",
                fx.action("store", "storage", Some("crystalclear_40mm")),
            ),
            WAIT,
        )
        .await
        .unwrap();
    assert!(
        matches!(&reply.state, CommandState::Rejected { reason } if reason.contains("full")),
        "{reply:?}"
    );
    // Handing the glass over (grab it out at the workbench) frees the place.
    let (o, _, _) = run_command(
        &client,
        &command(
            "mavic_1",
            fx.action("grab", "workbench", Some("crystalclear_45mm")),
        ),
    )
    .await;
    assert_eq!(o, "success");
    assert_eq!(
        state(&client, "mavic_1").await.location,
        "workbench",
        "it flew there to hand over"
    );
    assert!(
        check(
            &client,
            "mavic_1",
            fx.action("store", "workbench", Some("crystalclear_40mm"))
        )
        .await
        .ok
    );
    drone.stop().await;
    client.close().await;
    router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn travel_time_scales_with_distance_and_sim_speed_and_a_move_changes_the_location() {
    let (ep, router, client) = mesh().await;
    let fx = mrk40();
    let _kb = FakeKb::serve(&router, fx.views.clone()).await.unwrap();
    const SPEED: f64 = 40.0;
    let mobipick = Sim::spawn(&ep, sim_config("MobiPick", SPEED)).await;
    let mir = Sim::spawn(&ep, sim_config("MiRToolbox", 0.0)).await;
    client
        .wait_alive(&keys::robot_alive("mobipick_1"), WAIT)
        .await
        .unwrap();
    client
        .wait_alive(&keys::robot_alive("mir_toolbox_1"), WAIT)
        .await
        .unwrap();

    // Estimates are nominal seconds: distance / speed_mps (+ the robot's skill durations).
    let to_storage = estimate(
        &client,
        "mobipick_1",
        None,
        vec![fx.action("move", "storage", None)],
    )
    .await;
    let to_shipping = estimate(
        &client,
        "mobipick_1",
        None,
        vec![fx.action("move", "shipping", None)],
    )
    .await;
    let far = (12.0f64.powi(2) + 2.5f64.powi(2)).sqrt();
    assert!((to_storage - 5.0 / 1.1).abs() < 1e-9, "{to_storage}");
    assert!((to_shipping - far / 1.1).abs() < 1e-9, "{to_shipping}");
    let trip = estimate(
        &client,
        "mobipick_1",
        Some("storage"),
        vec![
            fx.action("grab", "storage", Some("berger_classic")),
            fx.action("store", "storage", Some("berger_classic")),
            fx.action("move", "shipping", None),
        ],
    )
    .await;
    let storage_to_shipping = (12.0f64.powi(2) + 2.5f64.powi(2)).sqrt() / 1.1;
    assert!(
        (trip - (12.0 + 6.0 + storage_to_shipping)).abs() < 1e-9,
        "{trip}"
    );

    // Putting down (`grab` with `mode: place`) takes MobiPick's `place` time, not its grab time.
    let put = estimate(
        &client,
        "mobipick_1",
        Some("storage"),
        vec![fx.place("storage", "berger_classic")],
    )
    .await;
    let pick = estimate(
        &client,
        "mobipick_1",
        Some("storage"),
        vec![fx.action("grab", "storage", Some("berger_classic"))],
    )
    .await;
    assert_eq!((put, pick), (10.0, 12.0));

    // Executed at sim_speed 40: the real time is the nominal time / 40.
    let (o, _, short) = run_command(
        &client,
        &command("mobipick_1", fx.action("move", "storage", None)),
    )
    .await;
    assert_eq!(o, "success");
    assert_eq!(state(&client, "mobipick_1").await.location, "storage");
    let (o, _, long) = run_command(
        &client,
        &command("mobipick_1", fx.action("move", "shipping", None)),
    )
    .await;
    assert_eq!(o, "success");
    let s = state(&client, "mobipick_1").await;
    assert_eq!((s.location.as_str(), s.commands_executed), ("shipping", 2));
    let expect_short = Duration::from_secs_f64(to_storage / SPEED);
    let expect_long = Duration::from_secs_f64(storage_to_shipping / SPEED);
    assert!(
        short >= expect_short && short < expect_short + Duration::from_millis(400),
        "{short:?} vs {expect_short:?}"
    );
    assert!(
        long >= expect_long && long < expect_long + Duration::from_millis(400),
        "{long:?} vs {expect_long:?}"
    );
    assert!(long > short);

    // sim_speed 0: no waiting at all, however far.
    let (o, _, instant) = run_command(
        &client,
        &command("mir_toolbox_1", fx.action("move", "shipping", None)),
    )
    .await;
    assert_eq!(o, "success");
    assert!(instant < Duration::from_millis(150), "{instant:?}");
    assert_eq!(state(&client, "mir_toolbox_1").await.location, "shipping");
    for s in [mobipick, mir] {
        s.stop().await;
    }
    client.close().await;
    router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn configured_and_injected_failures_leave_the_robot_where_it_was() {
    let (ep, router, client) = mesh().await;
    let fx = mrk40();
    let _kb = FakeKb::serve(&router, fx.views.clone()).await.unwrap();
    let mut config = sim_config("BaxterMobile", 0.0);
    config.failures = vec![skillmesh_adapter_sdk::FailureRule {
        robot: Some("baxter_1".into()),
        inject: InjectFailure {
            outcome: "navigation_error".into(),
            count: 1,
            ..Default::default()
        },
    }];
    let baxter = Sim::spawn(&ep, config).await;
    client
        .wait_alive(&keys::robot_alive("baxter_1"), WAIT)
        .await
        .unwrap();
    let (o, m, _) = run_command(
        &client,
        &command("baxter_1", fx.action("move", "shipping", None)),
    )
    .await;
    assert_eq!(o, "navigation_error");
    assert!(m.unwrap().contains("injected"));
    assert_eq!(state(&client, "baxter_1").await.location, "storage");
    let (o, _, _) = run_command(
        &client,
        &command("baxter_1", fx.action("move", "shipping", None)),
    )
    .await;
    assert_eq!(o, "success");

    // Probability 1 through the bus: every command fails until cleared.
    let inj = InjectFailure {
        outcome: "error".into(),
        probability: 1.0,
        replace: true,
        ..Default::default()
    };
    let r: InjectReply = client
        .query(&keys::robot_inject("baxter_1"), &inj, WAIT)
        .await
        .unwrap();
    assert_eq!(r.probability, 1.0);
    for _ in 0..2 {
        let (o, _, _) = run_command(
            &client,
            &command("baxter_1", fx.action("move", "workbench", None)),
        )
        .await;
        assert_eq!(o, "error");
    }
    let clear = InjectFailure {
        replace: true,
        ..Default::default()
    };
    let _: InjectReply = client
        .query(&keys::robot_inject("baxter_1"), &clear, WAIT)
        .await
        .unwrap();
    let (o, _, _) = run_command(
        &client,
        &command("baxter_1", fx.action("move", "workbench", None)),
    )
    .await;
    assert_eq!(o, "success");
    assert_eq!(state(&client, "baxter_1").await.location, "workbench");
    let log: CommandLog = client
        .query(&keys::robot_log("baxter_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(log.executed.len(), 5);
    baxter.stop().await;
    client.close().await;
    router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn robots_given_in_the_config_are_served_without_a_kb_and_bad_configs_are_refused() {
    let (ep, router, client) = mesh().await;
    let mut config = sim_config("Conveyor", 0.0);
    config.robots = vec![
        skillmesh_adapter_sdk::RobotInfo::new("belt_1", "Conveyor", "storage")
            .with_skill("store", &["storage"]),
    ];
    let sim = Sim::spawn(&ep, config).await;
    client
        .wait_alive(&keys::robot_alive("belt_1"), WAIT)
        .await
        .unwrap();
    let r = check(
        &client,
        "belt_1",
        mrk40().action("store", "storage", Some("crystalclear_45mm")),
    )
    .await;
    assert!(r.ok, "{r:?}");
    sim.stop().await;

    let bus = Bus::open(&skillmesh_bus::BusConfig::client(&ep))
        .await
        .unwrap();
    for bad in [
        sim_config("Mavic2", -1.0),
        sim_config("Mavic2", f64::NAN),
        sim_config(" ", 1.0),
    ] {
        let e = skillmesh_sim_robots::run(bad, bus.clone(), async {})
            .await
            .unwrap_err();
        assert!(
            matches!(e, skillmesh_sim_robots::SimError::Config(_)),
            "{e}"
        );
    }
    bus.close().await;
    client.close().await;
    router.close().await;
}
