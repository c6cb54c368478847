//! End to end against a vehicle we did not write: a real Mosquitto on a free loopback
//! port, the virtual AGV of `vda-5050-lib@1.4.0` (node), and the adapter on a real Zenoh
//! mesh with the `kb/examples/vda5050` KB, driven through the robot command interface
//! the executor uses. Every message the adapter sends is validated against the official
//! schemas.

mod common;

use common::*;
use serde_json::{json, Value};
use skillmesh_adapter_sdk::fake_kb::FakeKb;
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig};
use skillmesh_proto::keys;
use skillmesh_proto::robot::*;
use skillmesh_proto::Empty;
use skillmesh_vda5050::VdaConfig;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};
use uuid::Uuid;

struct Mesh {
    ep: String,
    router: Bus,
    client: Bus,
    _kb: FakeKb,
}

async fn mesh(overrides: &[(&str, &str, Value)]) -> Mesh {
    Mesh::with(kb_views(overrides)).await
}

impl Mesh {
    async fn with(views: Vec<skillmesh_proto::kb::InstanceView>) -> Mesh {
        let ep = free_tcp_endpoint();
        let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
        let client = Bus::open(&BusConfig::client(&ep)).await.unwrap();
        let kb = FakeKb::serve(&router, views).await.unwrap();
        Mesh {
            ep,
            router,
            client,
            _kb: kb,
        }
    }
}

/// The adapter as its own bus client, like its own process.
struct AdapterRun {
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    task: tokio::task::JoinHandle<anyhow::Result<()>>,
    bus: Bus,
}

fn config(broker: &Broker) -> VdaConfig {
    VdaConfig {
        broker: broker.url(),
        keep_alive_s: 1,
        reconnect_min_ms: 50,
        reconnect_max_ms: 500,
        state_timeout_ms: 3000,
        order_accept_timeout_ms: 3000,
        cancel_timeout_ms: 5000,
        publish_wait_ms: 5000,
        shutdown_grace_ms: 200,
        ..VdaConfig::default()
    }
}

impl AdapterRun {
    async fn start(m: &Mesh, config: VdaConfig) -> AdapterRun {
        let bus = Bus::open(&BusConfig::client(&m.ep)).await.unwrap();
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let b = bus.clone();
        let task = tokio::spawn(async move {
            skillmesh_vda5050::run(config, b, async {
                let _ = stopped.await;
            })
            .await
        });
        AdapterRun {
            stop: Some(stop),
            task,
            bus,
        }
    }

    async fn stop(mut self) {
        let _ = self.stop.take().unwrap().send(());
        tokio::time::timeout(Duration::from_secs(10), self.task)
            .await
            .expect("the adapter stops in time")
            .unwrap()
            .expect("the adapter ends without error");
        self.bus.close().await;
    }
}

fn action(skill: &str, location: &str) -> RobotAction {
    RobotAction {
        skill: skill.into(),
        location: location.into(),
        inputs: BTreeMap::new(),
        objects: BTreeMap::new(),
    }
}

fn with_pallet(mut a: RobotAction) -> RobotAction {
    a.inputs.insert("object".into(), json!("pallet_1"));
    a.objects.insert(
        "pallet_1".into(),
        [("weight_g".to_string(), json!(25000))]
            .into_iter()
            .collect(),
    );
    a
}

fn command(robot: &str, action: RobotAction) -> CommandRequest {
    CommandRequest {
        command_id: Uuid::new_v4(),
        robot: robot.into(),
        job_id: Uuid::new_v4(),
        node_id: "n".into(),
        action,
    }
}

struct Outcome {
    outcome: String,
    message: Option<String>,
    took: Duration,
    progress: Vec<f64>,
}

/// Sends a command; returns its subscription to wait on.
async fn send(bus: &Bus, cmd: &CommandRequest) -> skillmesh_bus::Subscription<CommandEvent> {
    let sub = bus
        .subscribe::<CommandEvent>(&keys::robot_outcome(&cmd.robot))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(100)).await;
    let reply: CommandReply = bus
        .query(&keys::robot_command(&cmd.robot), cmd, WAIT)
        .await
        .unwrap();
    assert_eq!(
        reply.state,
        CommandState::Running { progress: 0.0 },
        "accepted: {reply:?}"
    );
    sub
}

async fn wait_done(
    sub: &skillmesh_bus::Subscription<CommandEvent>,
    cmd: &CommandRequest,
    within: Duration,
) -> Outcome {
    let start = Instant::now();
    let mut progress = Vec::new();
    loop {
        let left = within.saturating_sub(start.elapsed());
        let ev = tokio::time::timeout(left, sub.recv())
            .await
            .unwrap_or_else(|_| panic!("no outcome of {} within {within:?}", cmd.action.skill))
            .unwrap()
            .msg
            .unwrap();
        if ev.command_id != cmd.command_id {
            continue;
        }
        match ev.state {
            CommandState::Done { outcome, message } => {
                return Outcome {
                    outcome,
                    message,
                    took: start.elapsed(),
                    progress,
                }
            }
            CommandState::Running { progress: p } => progress.push(p),
            _ => {}
        }
    }
}

async fn run(bus: &Bus, cmd: &CommandRequest, within: Duration) -> Outcome {
    let t = Instant::now();
    let sub = send(bus, cmd).await;
    let mut o = wait_done(&sub, cmd, within).await;
    o.took = t.elapsed();
    o
}

async fn state(bus: &Bus, robot: &str) -> RobotState {
    bus.query(&keys::robot_state(robot), &Empty {}, WAIT)
        .await
        .unwrap()
}

async fn alive(bus: &Bus, robot: &str) -> bool {
    !bus.alive(&keys::robot_alive(robot), Duration::from_millis(300))
        .await
        .unwrap()
        .is_empty()
}

async fn wait_until<F: std::future::Future<Output = bool>>(
    what: &str,
    within: Duration,
    mut f: impl FnMut() -> F,
) {
    let t = Instant::now();
    while !f().await {
        assert!(t.elapsed() < within, "{what}: not within {within:?}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

fn init_tracing() {
    let _ = tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| "skillmesh_vda5050=info".into()),
        )
        .with_test_writer()
        .try_init();
}

#[tokio::test(flavor = "multi_thread")]
async fn a_move_order_reaches_the_vehicle_and_pick_and_drop_complete() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    let agv = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 10.0);
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .expect("amr_1 is served once its vehicle reports");
    assert!(
        !alive(&m.client, "amr_2").await,
        "amr_2's vehicle is not running: not served"
    );
    let s = state(&m.client, "amr_1").await;
    assert_eq!((s.location.as_str(), s.busy), ("storage", false));

    // The planner's questions, answered from the vehicle and the KB's nodes.
    let check: CheckReply = m
        .client
        .query(
            &keys::robot_check("amr_1"),
            &CheckRequest {
                robot: "amr_1".into(),
                action: action("move", "shipping"),
            },
            WAIT,
        )
        .await
        .unwrap();
    assert!(check.ok, "{check:?}");
    let est: EstimateReply = m
        .client
        .query(
            &keys::robot_estimate("amr_1"),
            &EstimateRequest {
                robot: "amr_1".into(),
                from_location: None,
                actions: vec![
                    action("move", "shipping"),
                    with_pallet(action("grab", "shipping")),
                ],
            },
            WAIT,
        )
        .await
        .unwrap();
    // 12.26 m at the KB's 2 m/s (the virtual AGV's factsheet has no physical parameters) + 6 s pick.
    assert!((est.seconds - (12.26 / 2.0 + 6.0)).abs() < 0.5, "{est:?}");

    let mv = command("amr_1", action("move", "shipping"));
    let o = run(&m.client, &mv, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(agv.orders_received(&mv.command_id.to_string()), 1);
    assert!(!o.progress.is_empty(), "progress from the vehicle's state");
    let s = state(&m.client, "amr_1").await;
    assert_eq!(
        s.location, "shipping",
        "location from the vehicle's lastNodeId"
    );
    eprintln!("move storage → shipping over MQTT: {:?}", o.took);

    let grab = command("amr_1", with_pallet(action("grab", "shipping")));
    let o = run(&m.client, &grab, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    // `store` of the pallet the KB now has on amr_1 (a task's grab + store): the vehicle
    // already picked it, so no second `pick` (which it would fail: "load already picked").
    let mut on_robot = with_pallet(action("store", "shipping"));
    on_robot
        .objects
        .get_mut("pallet_1")
        .unwrap()
        .insert("LocationEntity.location".into(), json!("amr_1"));
    let store = command("amr_1", on_robot);
    let o = run(&m.client, &store, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(agv.orders_received(&store.command_id.to_string()), 0);
    let place = command("amr_1", with_pallet(action("place", "storage")));
    let o = run(&m.client, &place, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(state(&m.client, "amr_1").await.location, "storage");
    // Dropping again fails on the vehicle (nothing loaded), in the vehicle's words.
    let again = command("amr_1", with_pallet(action("place", "storage")));
    let o = run(&m.client, &again, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "error");
    let msg = o.message.unwrap_or_default();
    assert!(msg.contains("drop") || msg.contains("load"), "{msg}");

    // Round trip of a command that needs nothing but the vehicle's confirmation: a
    // pick-and-drop order at the node the vehicle stands on, measured three times.
    let mut trips = Vec::new();
    for skill in ["grab", "place", "grab", "place"] {
        let c = command("amr_1", with_pallet(action(skill, "storage")));
        let o = run(&m.client, &c, Duration::from_secs(20)).await;
        assert_eq!(o.outcome, "success", "{skill}: {:?}", o.message);
        trips.push(o.took);
    }
    // A move to where the vehicle stands ends at once without an order.
    let stay = command("amr_1", action("move", "storage"));
    let o = run(&m.client, &stay, Duration::from_secs(5)).await;
    assert_eq!(o.outcome, "success");
    assert_eq!(agv.orders_received(&stay.command_id.to_string()), 0);
    eprintln!(
        "VDA 5050 command round trips (pick/drop of 0.6 s vehicle time at timeLapse 10): {trips:?}"
    );

    let n = observer.assert_sent_messages_validate();
    assert!(n >= 8, "{n} messages validated");
    // What the third-party vehicle sent reads into the adapter's types, and is what the
    // schema describes (a check of the schema plumbing against someone else's messages).
    let v20 = Schemas::load("v2.0");
    let mut read = 0;
    for (topic, msg) in observer.messages.lock().unwrap().iter() {
        let text = msg.to_string();
        match schema_name(topic) {
            Some("state") => {
                serde_json::from_str::<skillmesh_vda5050::wire::State>(&text).unwrap();
            }
            Some("connection") => {
                serde_json::from_str::<skillmesh_vda5050::wire::Connection>(&text).unwrap();
            }
            Some("factsheet") => {
                serde_json::from_str::<skillmesh_vda5050::wire::Factsheet>(&text).unwrap();
            }
            _ => continue,
        }
        v20.assert_valid(schema_name(topic).unwrap(), msg);
        read += 1;
    }
    assert!(read > 5, "{read} vehicle messages read");
    // The instant actions carry the 2.x key, and for this vehicle the 1.4.0 one too.
    for (_, ia) in observer.on("/instantActions") {
        assert!(
            ia.get("actions").is_some() && ia.get("instantActions").is_some(),
            "{ia}"
        );
    }
    adapter.stop().await;
    assert!(
        !alive(&m.client, "amr_1").await,
        "token withdrawn at shutdown"
    );
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn cancel_mid_drive_sends_cancel_order_and_the_command_ends_cancelled() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    // 12.26 m at 2 m/s, time lapse 2: about 3 s of driving.
    let agv = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 2.0);
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let mv = command("amr_1", action("move", "shipping"));
    let sub = send(&m.client, &mv).await;
    let order_id = mv.command_id.to_string();
    wait_until("the vehicle has the order", WAIT, || async {
        agv.orders_received(&order_id) == 1
    })
    .await;
    tokio::time::sleep(Duration::from_millis(800)).await;
    let t = Instant::now();
    let reply: CommandReply = m
        .client
        .query(
            &keys::robot_cancel("amr_1"),
            &CancelRequest {
                robot: "amr_1".into(),
                command_id: mv.command_id,
                reason: Some("job cancelled by the test".into()),
            },
            WAIT,
        )
        .await
        .unwrap();
    assert!(
        matches!(reply.state, CommandState::Running { .. }),
        "{reply:?}"
    );
    let o = wait_done(&sub, &mv, Duration::from_secs(10)).await;
    assert_eq!(o.outcome, "cancelled", "{:?}", o.message);
    assert!(
        t.elapsed() < Duration::from_secs(2),
        "ended {:?} after the cancel",
        t.elapsed()
    );
    assert_eq!(agv.instant_actions_received("cancelOrder"), 1);
    // The vehicle stopped: its state is not driving and its order is over.
    wait_until(
        "the vehicle reports it stopped",
        Duration::from_secs(2),
        || async {
            let states = observer.on("/amr-0001/state");
            let last = &states.last().unwrap().1;
            last["driving"] == false && last["nodeStates"].as_array().is_some_and(|n| n.is_empty())
        },
    )
    .await;
    let states = observer.on("/amr-0001/state");
    let x = states.last().unwrap().1["agvPosition"]["x"]
        .as_f64()
        .unwrap();
    assert!(x > 0.5 && x < 11.5, "stopped between the nodes, at x = {x}");
    let s = state(&m.client, "amr_1").await;
    assert!(!s.busy);
    // The robot is free for the next command, and drives back from where it stopped
    // (between the nodes: an order, not an instant success).
    let back = command("amr_1", action("move", "storage"));
    let o = run(&m.client, &back, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(agv.orders_received(&back.command_id.to_string()), 1);
    observer.assert_sent_messages_validate();
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_killed_vehicle_fails_its_command_and_loses_liveliness() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    // Slow: about 6 s of driving, so the kill lands mid-order.
    let mut agv = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 1.0);
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let mv = command("amr_1", action("move", "shipping"));
    let sub = send(&m.client, &mv).await;
    let order_id = mv.command_id.to_string();
    wait_until("the vehicle has the order", WAIT, || async {
        agv.orders_received(&order_id) == 1
    })
    .await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    let killed = Instant::now();
    agv.kill9();
    let o = wait_done(&sub, &mv, Duration::from_secs(10)).await;
    let after = killed.elapsed();
    assert_eq!(o.outcome, "robot_lost", "{:?}", o.message);
    let msg = o.message.unwrap_or_default();
    assert!(
        msg.contains("CONNECTIONBROKEN") || msg.contains("no state"),
        "the vehicle's fault in words: {msg}"
    );
    // Last will after 1.5 × the 1 s keep-alive, or the 3 s state timeout.
    assert!(
        after < Duration::from_secs(5),
        "failed {after:?} after the kill"
    );
    wait_until("liveliness withdrawn", Duration::from_secs(3), || async {
        !alive(&m.client, "amr_1").await
    })
    .await;
    eprintln!("kill -9 → command failed after {after:?}: {msg}");
    // The vehicle comes back: served again once it reports.
    let agv = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 10.0);
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .expect("served again");
    // The same command id again is not driven again (idempotent across the re-add).
    let reply: CommandReply = m
        .client
        .query(&keys::robot_command("amr_1"), &mv, WAIT)
        .await
        .unwrap();
    let _ = reply;
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert_eq!(
        agv.orders_received(&order_id),
        0,
        "not sent to the new vehicle process"
    );
    observer.assert_sent_messages_validate();
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_broker_restart_mid_order_reconnects_and_completes_without_resending() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let mut broker = Broker::start();
    // About 3 s of driving.
    let agv = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 2.0);
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let mv = command("amr_1", action("move", "shipping"));
    let sub = send(&m.client, &mv).await;
    let order_id = mv.command_id.to_string();
    wait_until("the vehicle has the order", WAIT, || async {
        agv.orders_received(&order_id) == 1
    })
    .await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    tokio::task::block_in_place(|| broker.restart(Duration::from_millis(300)));
    let observer = Observer::start(&broker).await;
    let o = wait_done(&sub, &mv, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(
        agv.orders_received(&order_id),
        1,
        "the order was not sent twice"
    );
    assert!(alive(&m.client, "amr_1").await, "still served");
    // And the next command goes through the new broker session.
    let back = command("amr_1", action("move", "storage"));
    let o = run(&m.client, &back, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(agv.orders_received(&back.command_id.to_string()), 1);
    observer.assert_sent_messages_validate();
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn malformed_and_foreign_messages_are_logged_and_change_nothing() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    let _agv = VirtualAgv::start(&broker, "amr-0002", ("n_shipping", 12.0, 2.5), 10.0);
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_2"), Duration::from_secs(10))
        .await
        .unwrap();
    let base = "uagv/v2/skillmesh-sim/amr-0002";
    let junk: Vec<(String, Vec<u8>)> = vec![
        (format!("{base}/state"), b"not json at all".to_vec()),
        (format!("{base}/state"), br#"{"headerId": 1}"#.to_vec()),
        (format!("{base}/state"), vec![0xff, 0xfe, 0x00]),
        (
            format!("{base}/connection"),
            br#"{"connectionState": "MAYBE"}"#.to_vec(),
        ),
        (format!("{base}/factsheet"), b"[]".to_vec()),
        // A well-formed state whose header names another vehicle.
        (
            format!("{base}/state"),
            serde_json::to_vec(&json!({
                "headerId": 1, "timestamp": "2026-01-01T00:00:00.000Z", "version": "2.0.0",
                "manufacturer": "other", "serialNumber": "x", "orderId": "", "orderUpdateId": 0,
                "lastNodeId": "", "lastNodeSequenceId": 0, "nodeStates": [], "edgeStates": [],
                "driving": false, "actionStates": [], "operatingMode": "MANUAL", "errors": [],
                "batteryState": {"batteryCharge": 1, "charging": false},
                "safetyState": {"eStop": "NONE", "fieldViolation": false}}))
            .unwrap(),
        ),
        ("uagv/v2/acme/unknown-7/state".into(), b"{}".to_vec()),
        (
            "uagv/v2/acme/unknown-7/connection".into(),
            br#"{"connectionState": "OFFLINE"}"#.to_vec(),
        ),
        ("uagv/v2/too/few".into(), b"{}".to_vec()),
    ];
    for (topic, payload) in &junk {
        observer.publish(topic, payload, false).await;
    }
    tokio::time::sleep(Duration::from_millis(600)).await;
    assert!(alive(&m.client, "amr_2").await, "still served");
    let mv = command("amr_2", action("move", "workbench"));
    let o = run(&m.client, &mv, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(state(&m.client, "amr_2").await.location, "workbench");
    // A FATAL error or MANUAL mode from the vehicle itself withdraws it: the other
    // vehicle's MANUAL state above did not.
    observer.assert_sent_messages_validate();
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_fatal_error_of_the_vehicle_fails_the_command_and_withdraws_the_robot() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    // A battery good for 20 m that reports a FATAL batteryLowError below 70 %: the
    // 12.3 m drive to shipping drains it after 6 m.
    let _agv = VirtualAgv::start_with(
        &broker,
        "amr-0001",
        ("n_storage", 0.0, 0.0),
        4.0,
        json!({"batteryMaxReach": 20, "lowBatteryChargeThreshold": 70}),
    );
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let mv = command("amr_1", action("move", "shipping"));
    let o = run(&m.client, &mv, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "robot_lost", "{:?}", o.message);
    let msg = o.message.unwrap_or_default();
    assert!(
        msg.contains("FATAL") && msg.contains("batteryLowError"),
        "{msg}"
    );
    wait_until("liveliness withdrawn", Duration::from_secs(3), || async {
        !alive(&m.client, "amr_1").await
    })
    .await;
    // It stays withdrawn while the vehicle reports the error.
    tokio::time::sleep(Duration::from_millis(700)).await;
    assert!(!alive(&m.client, "amr_1").await);
    observer.assert_sent_messages_validate();
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_restarted_adapter_follows_the_running_order_instead_of_sending_it_again() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    let agv = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 2.0);
    let m = mesh(&[]).await;
    let first = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let mv = command("amr_1", action("move", "shipping"));
    let _sub = send(&m.client, &mv).await;
    let order_id = mv.command_id.to_string();
    wait_until("the vehicle has the order", WAIT, || async {
        agv.orders_received(&order_id) == 1
    })
    .await;
    first.stop().await;
    // The executor, recovering, asks the new adapter process with the same command id.
    let second = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let o = run(&m.client, &mv, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    assert_eq!(
        agv.orders_received(&order_id),
        1,
        "followed, not sent again"
    );
    assert_eq!(state(&m.client, "amr_1").await.location, "shipping");
    observer.assert_sent_messages_validate();
    second.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn the_factsheet_sets_speed_payload_and_manufacturer_actions() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    let factsheet = json!({
        "typeSpecification": {
            "seriesName": "virtual", "agvKinematic": "OMNI", "agvClass": "CARRIER",
            "maxLoadMass": 20, "localizationTypes": ["NATURAL"], "navigationTypes": ["AUTONOMOUS"]},
        "physicalParameters": {
            "speedMin": 0.1, "speedMax": 1.0, "accelerationMax": 1, "decelerationMax": 1,
            "heightMax": 1.5, "width": 0.8, "length": 1.2},
        "protocolFeatures": {
            "optionalParameters": [],
            "agvActions": [
                {"actionType": "pick", "actionScopes": ["NODE"]},
                {"actionType": "drop", "actionScopes": ["NODE"]},
                {"actionType": "noop", "actionScopes": ["INSTANT", "NODE", "EDGE"]}]}
    });
    let agv = VirtualAgv::start_full(
        &broker,
        "amr-0001",
        ("n_storage", 0.0, 0.0),
        10.0,
        json!({ "factsheet": factsheet }),
    );
    // `noop` is a skill the KB grants and the factsheet names; `inspect` maps through
    // `vda_skill_actions`; `paint` maps nowhere.
    let m = Mesh::with(kb_views_with(
        &[
            ("amr_1", "vda_skill_actions", json!({"inspect": "noop"})),
            ("workbench", "vda_map_id", json!("hall2")),
        ],
        &[
            ("amr_1", "noop", &["storage"]),
            ("amr_1", "inspect", &["storage"]),
            ("amr_1", "paint", &["storage"]),
        ],
    ))
    .await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let ask = |a: RobotAction| {
        let bus = m.client.clone();
        async move {
            bus.query::<_, CheckReply>(
                &keys::robot_check("amr_1"),
                &CheckRequest {
                    robot: "amr_1".into(),
                    action: a,
                },
                WAIT,
            )
            .await
            .unwrap()
        }
    };
    // The factsheet arrives after the adapter's factsheetRequest.
    wait_until("the factsheet's payload limit applies", WAIT, || async {
        !ask(with_pallet(action("grab", "storage"))).await.ok
    })
    .await;
    let r = ask(with_pallet(action("grab", "storage"))).await;
    assert!(r.reason.as_deref().unwrap().contains("20000 g"), "{r:?}");
    let r = ask(action("paint", "storage")).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("vda_skill_actions"),
        "{r:?}"
    );
    assert!(ask(action("noop", "storage")).await.ok);
    // A node on another map is out of reach.
    let r = ask(action("move", "workbench")).await;
    assert!(
        !r.ok && r.reason.as_deref().unwrap().contains("hall2"),
        "{r:?}"
    );
    let est: EstimateReply = m
        .client
        .query(
            &keys::robot_estimate("amr_1"),
            &EstimateRequest {
                robot: "amr_1".into(),
                from_location: None,
                actions: vec![action("move", "shipping")],
            },
            WAIT,
        )
        .await
        .unwrap();
    assert!((est.seconds - 12.26).abs() < 0.1, "speedMax 1 m/s: {est:?}");
    for skill in ["noop", "inspect"] {
        let c = command("amr_1", action(skill, "storage"));
        let o = run(&m.client, &c, Duration::from_secs(20)).await;
        assert_eq!(o.outcome, "success", "{skill}: {:?}", o.message);
        assert_eq!(agv.orders_received(&c.command_id.to_string()), 1);
    }
    let orders = observer.on("/amr-0001/order");
    let types: Vec<&str> = orders
        .iter()
        .filter_map(|(_, o)| o["nodes"][0]["actions"][0]["actionType"].as_str())
        .collect();
    assert_eq!(
        types,
        ["noop", "noop"],
        "both skills as the vehicle's noop action"
    );
    assert!(agv.instant_actions_received("factsheetRequest") >= 1);
    observer.assert_sent_messages_validate();
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn two_vehicles_on_one_broker_drive_at_once() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let observer = Observer::start(&broker).await;
    let a = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 5.0);
    let b = VirtualAgv::start(&broker, "amr-0002", ("n_shipping", 12.0, 2.5), 5.0);
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    for r in ["amr_1", "amr_2"] {
        m.client
            .wait_alive(&keys::robot_alive(r), Duration::from_secs(10))
            .await
            .unwrap();
    }
    // They swap places.
    let c1 = command("amr_1", action("move", "shipping"));
    let c2 = command("amr_2", action("move", "storage"));
    let (s1, s2) = (send(&m.client, &c1).await, send(&m.client, &c2).await);
    let (o1, o2) = tokio::join!(
        wait_done(&s1, &c1, Duration::from_secs(20)),
        wait_done(&s2, &c2, Duration::from_secs(20))
    );
    assert_eq!(
        (o1.outcome.as_str(), o2.outcome.as_str()),
        ("success", "success")
    );
    assert_eq!(a.orders_received(&c1.command_id.to_string()), 1);
    assert_eq!(b.orders_received(&c2.command_id.to_string()), 1);
    assert_eq!(
        a.orders_received(&c2.command_id.to_string()),
        0,
        "routed by serial number"
    );
    assert_eq!(state(&m.client, "amr_1").await.location, "shipping");
    assert_eq!(state(&m.client, "amr_2").await.location, "storage");
    observer.assert_sent_messages_validate();
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_silent_vehicle_fails_its_command_after_the_state_timeout_and_returns() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    // A long MQTT keep-alive: frozen, its connection stays up and no last will comes;
    // only the silence of its `state` tells.
    let agv = VirtualAgv::start_full(
        &broker,
        "amr-0001",
        ("n_storage", 0.0, 0.0),
        1.0,
        json!({ "keepAliveS": 60 }),
    );
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let mv = command("amr_1", action("move", "shipping"));
    let sub = send(&m.client, &mv).await;
    let order_id = mv.command_id.to_string();
    wait_until("the vehicle has the order", WAIT, || async {
        agv.orders_received(&order_id) == 1
    })
    .await;
    agv.signal("STOP");
    let frozen = Instant::now();
    let o = wait_done(&sub, &mv, Duration::from_secs(10)).await;
    let after = frozen.elapsed();
    let msg = o.message.unwrap_or_default();
    assert_eq!(o.outcome, "robot_lost", "{msg}");
    assert!(
        msg.contains("no state") && msg.contains("uagv/v2/skillmesh-sim/amr-0001/state"),
        "{msg}"
    );
    // The 3 s timeout, counted from the last state (≤ 0.5 s before the freeze).
    assert!(
        after > Duration::from_millis(2400) && after < Duration::from_secs(5),
        "{after:?}"
    );
    wait_until("liveliness withdrawn", Duration::from_secs(3), || async {
        !alive(&m.client, "amr_1").await
    })
    .await;
    agv.signal("CONT");
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .expect("served again once it reports");
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

/// The adapter's command round trip over MQTT (not run by default):
/// `cargo test -p skillmesh-vda5050 --test virtual_agv -- --ignored --nocapture round_trip`.
/// A pick or drop at the node the vehicle stands on, with the vehicle's own time made
/// negligible (time lapse 1000, 50 ticks/s): Zenoh command → order → vehicle → states →
/// outcome event.
#[tokio::test(flavor = "multi_thread")]
#[ignore]
async fn round_trip() {
    if prerequisites("round trip").is_none() {
        return;
    }
    let broker = Broker::start();
    let agv = VirtualAgv::start_with(
        &broker,
        "amr-0001",
        ("n_storage", 0.0, 0.0),
        1000.0,
        json!({"tickRate": 50}),
    );
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let sub = m
        .client
        .subscribe::<CommandEvent>(&keys::robot_outcome("amr_1"))
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(200)).await;
    let mut trips = Vec::new();
    for i in 0..20 {
        let skill = if i % 2 == 0 { "grab" } else { "place" };
        let c = command("amr_1", with_pallet(action(skill, "storage")));
        let t = Instant::now();
        let _: CommandReply = m
            .client
            .query(&keys::robot_command("amr_1"), &c, WAIT)
            .await
            .unwrap();
        let o = wait_done(&sub, &c, Duration::from_secs(20)).await;
        assert_eq!(o.outcome, "success", "{:?}", o.message);
        trips.push(t.elapsed().as_secs_f64() * 1000.0);
    }
    trips.sort_by(f64::total_cmp);
    println!(
        "{}",
        json!({"vda5050_command_round_trip_ms": {
            "n": trips.len(), "min": trips[0], "median": trips[trips.len() / 2],
            "max": trips[trips.len() - 1]}})
    );
    drop(agv);
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn kb_changes_to_a_vehicle_are_followed_at_run_time() {
    if prerequisites("virtual AGV end-to-end").is_none() {
        return;
    }
    init_tracing();
    let broker = Broker::start();
    let _agv = VirtualAgv::start(&broker, "amr-0001", ("n_storage", 0.0, 0.0), 10.0);
    let m = mesh(&[]).await;
    let adapter = AdapterRun::start(&m, config(&broker)).await;
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .unwrap();
    let set = |value: Value| skillmesh_proto::kb::Change::SetProperty {
        id: "amr_1".into(),
        property: "vda_serial_number".into(),
        value,
    };
    // A setting that is not the identity changes nothing about its service.
    m._kb
        .apply(vec![skillmesh_proto::kb::Change::SetProperty {
            id: "amr_1".into(),
            property: "vda_state_timeout_s".into(),
            value: json!(4),
        }])
        .await
        .unwrap();
    for _ in 0..5 {
        tokio::time::sleep(Duration::from_millis(100)).await;
        assert!(
            alive(&m.client, "amr_1").await,
            "no flapping on a settings change"
        );
    }
    // Another serial number: a vehicle that does not report, so amr_1 is withdrawn…
    m._kb.apply(vec![set(json!("amr-0099"))]).await.unwrap();
    wait_until("withdrawn after the identity change", WAIT, || async {
        !alive(&m.client, "amr_1").await
    })
    .await;
    // …and back: served again, and it drives.
    m._kb.apply(vec![set(json!("amr-0001"))]).await.unwrap();
    m.client
        .wait_alive(&keys::robot_alive("amr_1"), Duration::from_secs(10))
        .await
        .expect("served again");
    let mv = command("amr_1", action("move", "workbench"));
    let o = run(&m.client, &mv, Duration::from_secs(20)).await;
    assert_eq!(o.outcome, "success", "{:?}", o.message);
    // A broken identity is refused with the robot and the property named (in the log),
    // and the robot is not served.
    m._kb.apply(vec![set(json!("a/b"))]).await.unwrap();
    wait_until("withdrawn for a bad identity", WAIT, || async {
        !alive(&m.client, "amr_1").await
    })
    .await;
    // Removed from the KB: not served.
    m._kb
        .apply(vec![skillmesh_proto::kb::Change::RemoveInstance {
            id: "amr_1".into(),
        }])
        .await
        .unwrap();
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert!(!alive(&m.client, "amr_1").await);
    adapter.stop().await;
    m.client.close().await;
    m.router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn without_a_kb_the_adapter_waits_and_still_stops_promptly() {
    init_tracing();
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let bus = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    let cfg = VdaConfig {
        broker: "mqtt://127.0.0.1:9".into(),
        ..VdaConfig::default()
    };
    let b = bus.clone();
    let task = tokio::spawn(async move {
        skillmesh_vda5050::run(cfg, b, async {
            let _ = stopped.await;
        })
        .await
    });
    tokio::time::sleep(Duration::from_millis(1500)).await;
    assert!(!task.is_finished(), "waits for the KB");
    let t = Instant::now();
    let _ = stop.send(());
    tokio::time::timeout(Duration::from_secs(5), task)
        .await
        .expect("stops while the KB is away")
        .unwrap()
        .unwrap();
    assert!(t.elapsed() < Duration::from_secs(3), "{:?}", t.elapsed());
    // A bad config is refused up front, naming the field.
    let bad = VdaConfig {
        broker: "ws://x".into(),
        ..VdaConfig::default()
    };
    let e = skillmesh_vda5050::run(bad, bus.clone(), async {})
        .await
        .unwrap_err()
        .to_string();
    assert!(e.contains("broker") && e.contains("ws"), "{e}");
    bus.close().await;
    router.close().await;
}
