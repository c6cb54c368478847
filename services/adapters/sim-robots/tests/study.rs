//! The study scenario's robots (kb/study) on the same generic simulated driver: the
//! system is not hard-wired to the watch factory.

mod common;

use common::*;
use skillmesh_adapter_sdk::fake_kb::FakeKb;
use skillmesh_bus::Bus;
use skillmesh_proto::keys;
use skillmesh_proto::robot::*;
use skillmesh_proto::Empty;
use std::time::Duration;

async fn estimate(
    bus: &Bus,
    robot: &str,
    actions: Vec<RobotAction>,
) -> Result<f64, skillmesh_bus::BusError> {
    let req = EstimateRequest {
        robot: robot.into(),
        from_location: None,
        actions,
    };
    Ok(bus
        .query::<_, EstimateReply>(&keys::robot_estimate(robot), &req, WAIT)
        .await?
        .seconds)
}

async fn done(bus: &Bus, cmd: &CommandRequest) -> String {
    let reply: CommandReply = bus
        .query(&keys::robot_command(&cmd.robot), cmd, WAIT)
        .await
        .unwrap();
    assert!(
        matches!(reply.state, CommandState::Running { .. }),
        "{reply:?}"
    );
    for _ in 0..100 {
        let again: CommandReply = bus
            .query(&keys::robot_command(&cmd.robot), cmd, WAIT)
            .await
            .unwrap();
        if let CommandState::Done { outcome, .. } = again.state {
            return outcome;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    panic!("command did not finish");
}

#[tokio::test(flavor = "multi_thread")]
async fn study_transporter_and_gantry_assembler() {
    let (ep, router, client) = mesh().await;
    let fx = study();
    let _kb = FakeKb::serve(&router, fx.views.clone()).await.unwrap();
    let transporter = Sim::spawn(&ep, sim_config("Transporter", 0.0)).await;
    let assembler = Sim::spawn(&ep, sim_config("PaintAssemblyRobot", 0.0)).await;
    client
        .wait_alive(&keys::robot_alive("transporter_1"), WAIT)
        .await
        .unwrap();
    client
        .wait_alive(&keys::robot_alive("assembler_1"), WAIT)
        .await
        .unwrap();

    // The gantry does not travel (speed 0) but works at both stations its skills name.
    let paint = fx.action("paint", "paint_station", Some("ball_1"));
    assert_eq!(
        estimate(&client, "assembler_1", vec![paint.clone()])
            .await
            .unwrap(),
        15.0
    );
    assert_eq!(
        estimate(
            &client,
            "assembler_1",
            vec![
                paint.clone(),
                fx.action("glue", "workbench", Some("ball_1"))
            ]
        )
        .await
        .unwrap(),
        25.0
    );
    assert!(estimate(
        &client,
        "assembler_1",
        vec![fx.action("paint", "workbench", Some("ball_1"))]
    )
    .await
    .is_err());
    assert_eq!(
        done(&client, &command("assembler_1", paint)).await,
        "success"
    );
    let s: RobotState = client
        .query(&keys::robot_state("assembler_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!(s.location, "workbench", "a gantry stays at its base");

    // The transporter: fetch at the warehouse, drive to the workbench, put down.
    let fetch = vec![
        fx.action("grab", "warehouse", Some("ball_1")),
        fx.action("store", "warehouse", Some("ball_1")),
        fx.action("move", "workbench", None),
        fx.place("workbench", "ball_1"),
    ];
    let expected = 5.0 + 3.0 + (25.0f64 + 16.0).sqrt() + 5.0;
    assert!(
        (estimate(&client, "transporter_1", fetch.clone())
            .await
            .unwrap()
            - expected)
            .abs()
            < 1e-9
    );
    for a in fetch {
        assert_eq!(done(&client, &command("transporter_1", a)).await, "success");
    }
    let s: RobotState = client
        .query(&keys::robot_state("transporter_1"), &Empty {}, WAIT)
        .await
        .unwrap();
    assert_eq!((s.location.as_str(), s.commands_executed), ("workbench", 4));
    for s in [transporter, assembler] {
        s.stop().await;
    }
    client.close().await;
    router.close().await;
}
