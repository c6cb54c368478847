//! Two factory hosts as two routers on different loopback addresses (127.0.0.1 is
//! host A, 127.0.0.2 is host B), configured with `deploy/router/host-a.json5` and
//! `host-b.json5` and the client configs of `deploy/clients/`. The KB, planner and
//! executor are clients of A; the robot adapters are clients of B. The services split
//! over the two routers act as one mesh, and an adapter started later on B is found
//! from A and used. The same split with the secured routers of `deploy/secure/`
//! (`router.json5` on A, `router-host-b.json5` on B): the job still runs across the
//! routers, and a worker on host B still cannot command B's robots or change the KB,
//! not even by claiming host A's router id.

use skillmesh_bus::zenoh::bytes::Encoding;
use skillmesh_bus::{encode, Bus, BusConfig};
use skillmesh_integration_tests::*;
use skillmesh_proto::kb::{Change, ChangeSet};
use skillmesh_proto::robot::{CommandLog, CommandRequest, RobotAction};
use skillmesh_proto::service::UpdateReply;
use skillmesh_proto::{keys, Empty};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

const ROUTER_LISTEN: &str = "tcp/0.0.0.0:7447";
const HOST_A_NAME: &str = "tcp/host-a.factory:7447";
const CLIENT_CONNECT: &str = "tcp/127.0.0.1:7447";

/// A free TCP endpoint on `ip` (a loopback address standing for one host).
fn free_endpoint_on(ip: &str) -> String {
    let l = std::net::TcpListener::bind((ip, 0))
        .unwrap_or_else(|e| panic!("cannot bind {ip} (is 127.0.0.0/8 loopback here?): {e}"));
    format!("tcp/{ip}:{}", l.local_addr().unwrap().port())
}

fn wait_listening(ep: &str, within: Duration) {
    let addr = ep.strip_prefix("tcp/").unwrap();
    let start = Instant::now();
    while std::net::TcpStream::connect(addr).is_err() {
        assert!(start.elapsed() < within, "nothing listens on {ep}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Copies a deploy template into `dir`, replacing each `(from, to)`; a template that
/// no longer contains `from` fails the test.
fn instantiate(template: &str, dir: &Path, name: &str, subst: &[(&str, &str)]) -> PathBuf {
    let src = repo().join("deploy").join(template);
    let mut text =
        std::fs::read_to_string(&src).unwrap_or_else(|e| panic!("{}: {e}", src.display()));
    for (from, to) in subst {
        assert!(
            text.contains(from),
            "{} no longer contains `{from}`; update this test with the template",
            src.display()
        );
        text = text.replace(from, to);
    }
    let out = dir.join(name);
    std::fs::write(&out, text).unwrap();
    out
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn robot_ids(bin: &Path, ep: &str) -> Vec<String> {
    let robots = cli_json(bin, &["robots", "--json", "--connect", ep]);
    robots
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|r| r["robot"].as_str().map(str::to_string))
        .collect()
}

/// `skillmesh run CALL --json --connect EP`: the job must succeed; returns its lines
/// (the plan line first, then the job's events, the final job state last).
fn run_events(bin: &Path, call: &str, ep: &str) -> Vec<serde_json::Value> {
    let out = run_cli(bin, &["run", call, "--json", "--connect", ep]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "`skillmesh run {call}` failed: {stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    assert_eq!(lines[0]["type"], "plan", "{stdout}");
    assert_eq!(lines.last().unwrap()["state"], "succeeded", "{stdout}");
    lines
}

fn start_adapter(bin: &Path, dir: &Path, robot_type: &str, config: &Path) -> Proc {
    Proc::spawn(
        bin,
        &format!("host-b-sim-{robot_type}"),
        dir,
        &[
            "service",
            "sim-robot",
            "--type",
            robot_type,
            "--sim-speed",
            "0",
            "--zenoh-config",
            s(config),
        ],
    )
}

#[tokio::test(flavor = "multi_thread")]
async fn services_split_over_two_routers_act_as_one_mesh() {
    let t0 = Instant::now();
    let dir = scratch("two-hosts");
    let bin = Path::new(BIN);
    let a = free_endpoint_on("127.0.0.1");
    let b = free_endpoint_on("127.0.0.2");

    let router_a = instantiate(
        "router/host-a.json5",
        &dir,
        "router-a.json5",
        &[(ROUTER_LISTEN, &a)],
    );
    let router_b = instantiate(
        "router/host-b.json5",
        &dir,
        "router-b.json5",
        &[(ROUTER_LISTEN, &b), (HOST_A_NAME, &a)],
    );
    let client_a = |service: &str| {
        instantiate(
            &format!("clients/{service}.json5"),
            &dir,
            &format!("host-a-{service}.json5"),
            &[(CLIENT_CONNECT, &a)],
        )
    };
    let kb_cfg = client_a("kb");
    let planner_cfg = client_a("planner");
    let executor_cfg = client_a("executor");
    let adapter_cfg = instantiate(
        "clients/adapter.json5",
        &dir,
        "host-b-adapter.json5",
        &[(CLIENT_CONNECT, &b)],
    );

    // Host B's router first: it keeps trying until host A's router is there.
    let _router_b = Proc::spawn(bin, "router-b", &dir, &["router", "--config", s(&router_b)]);
    wait_listening(&b, Duration::from_secs(20));
    let mut adapters = Vec::new();
    for t in ["MobiPick", "BaxterMobile", "MiRToolbox", "Mavic2", "Sawyer"] {
        adapters.push(start_adapter(bin, &dir, t, &adapter_cfg));
    }
    let _router_a = Proc::spawn(bin, "router-a", &dir, &["router", "--config", s(&router_a)]);
    wait_listening(&a, Duration::from_secs(20));
    let state = dir.join("state");
    let _kb = Proc::spawn(
        bin,
        "host-a-kb",
        &dir,
        &[
            "service",
            "kb",
            "--kb",
            s(&repo().join("kb/mrk40")),
            "--state-dir",
            s(&state.join("kb")),
            "--zenoh-config",
            s(&kb_cfg),
        ],
    );
    let _planner = Proc::spawn(
        bin,
        "host-a-planner",
        &dir,
        &[
            "service",
            "planner",
            "--tasks",
            s(&repo().join("tasks/mrk40")),
            "--zenoh-config",
            s(&planner_cfg),
        ],
    );
    let _executor = Proc::spawn(
        bin,
        "host-a-executor",
        &dir,
        &[
            "service",
            "executor",
            "--state-dir",
            s(&state.join("executor")),
            "--zenoh-config",
            s(&executor_cfg),
        ],
    );

    // Seen from host A: A's services and B's robots.
    let on_a = client(&a).await;
    for service in ["kb", "planner", "executor"] {
        wait_service(&on_a, service, Duration::from_secs(30)).await;
    }
    for robot in [
        "mobipick_1",
        "baxter_1",
        "mir_toolbox_1",
        "mavic_1",
        "sawyer_1",
    ] {
        on_a.wait_alive(
            &skillmesh_proto::keys::robot_alive(robot),
            Duration::from_secs(30),
        )
        .await
        .unwrap_or_else(|e| panic!("{robot} on host B is not seen from host A: {e}"));
    }
    // ...and host A's services from host B.
    let on_b = client(&b).await;
    wait_service(&on_b, "kb", Duration::from_secs(10)).await;
    on_b.close().await;
    eprintln!("two-host mesh up after {:?}", t0.elapsed());

    let ids = robot_ids(bin, &a);
    assert!(
        !ids.contains(&"yumi_1".to_string()),
        "no YuMi adapter yet: {ids:?}"
    );
    assert!(ids.contains(&"mobipick_1".to_string()), "{ids:?}");

    // A job planned and run from host A on robots behind host B.
    let started = Instant::now();
    let lines = run_events(bin, "bring_object(object=edelgold_b_minus)", &a);
    let robots_used: Vec<&str> = lines[0]["robots"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|r| r.as_str())
        .collect();
    assert!(
        !robots_used.is_empty() && robots_used.iter().all(|r| ids.iter().any(|i| i == r)),
        "the job used {robots_used:?}, which must be host B's robots {ids:?}"
    );
    eprintln!("bring_object across two hosts took {:?}", started.elapsed());

    // Nobody can inspect yet: no YuMi (and no Kuka) on the mesh.
    let refused = run_cli(
        bin,
        &[
            "plan",
            "inspect_object(object=crystalclear_45mm)",
            "--json",
            "--connect",
            &a,
        ],
    );
    assert!(
        !refused.status.success(),
        "inspect planned without an inspecting robot: {}",
        String::from_utf8_lossy(&refused.stdout)
    );

    // A YuMi adapter joins host B later: found from host A within a deadline...
    let joined = Instant::now();
    adapters.push(start_adapter(bin, &dir, "YuMi", &adapter_cfg));
    loop {
        let ids = robot_ids(bin, &a);
        if ids.contains(&"yumi_1".to_string()) {
            break;
        }
        assert!(
            joined.elapsed() < Duration::from_secs(30),
            "yumi_1, started later on host B, is not listed from host A: {ids:?}"
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    eprintln!(
        "late YuMi adapter found from host A after {:?}",
        joined.elapsed()
    );

    // ...and used: the inspection now runs, from host A, with yumi_1 on host B.
    // (Human output for `plan`: its JSON is ~140 KB, more than `run_cli` can take, see report.)
    let started = Instant::now();
    let events = run_events(bin, "inspect_object(object=crystalclear_45mm)", &a);
    assert!(
        events[0]["robots"]
            .as_array()
            .is_some_and(|r| r.iter().any(|r| r == "yumi_1")),
        "inspect planned without the late YuMi: {}",
        events[0]
    );
    assert!(
        events
            .iter()
            .any(|e| e["robot"] == "yumi_1" && e["skill"] == "inspect" && e["state"] == "finished"),
        "yumi_1 never finished an inspection: {events:?}"
    );
    eprintln!(
        "inspect_object with the late YuMi took {:?}",
        started.elapsed()
    );
    on_a.close().await;
    eprintln!("two-host test done in {:?}", t0.elapsed());
}

const USERS_FILE: &str = "/etc/skillmesh/secure/users.txt";
const ROUTER_INTERFACE: &str = r#"interfaces: ["eth0"]"#;
/// On loopback, host B reaches host A from 127.0.0.1, an address of `lo`; B's own clients
/// come in on 127.0.0.2, which belongs to no interface here.
const TEST_INTERFACE: &str = r#"interfaces: ["lo"]"#;

async fn open_as(config: &Path) -> Result<Bus, skillmesh_bus::BusError> {
    let mut cfg = BusConfig::client("unused").with_connect_timeout(3000);
    cfg.config_file = Some(config.to_path_buf());
    Bus::open(&cfg).await
}

/// Replies of any kind to a raw command query within `timeout` (0 = dropped by an ACL).
async fn raw_command(bus: &Bus, req: &CommandRequest, timeout: Duration) -> usize {
    let replies = bus
        .session()
        .get(keys::robot_command(&req.robot))
        .payload(encode(req))
        .encoding(Encoding::APPLICATION_JSON)
        .timeout(timeout)
        .await
        .unwrap();
    let mut n = 0;
    while replies.recv_async().await.is_ok() {
        n += 1;
    }
    n
}

fn move_command(robot: &str) -> CommandRequest {
    CommandRequest {
        command_id: uuid::Uuid::new_v4(),
        robot: robot.into(),
        job_id: uuid::Uuid::new_v4(),
        node_id: "two_hosts_security".into(),
        action: RobotAction {
            skill: "move".into(),
            location: "storage".into(),
            inputs: BTreeMap::new(),
            objects: BTreeMap::new(),
        },
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn secured_routers_of_two_hosts_act_as_one_mesh_and_keep_their_acl() {
    let t0 = Instant::now();
    let dir = scratch("two-hosts-secure");
    let bin = Path::new(BIN);
    let a = free_endpoint_on("127.0.0.1");
    let b = free_endpoint_on("127.0.0.2");
    let users = repo().join("deploy/secure/users.txt");
    let users = users.to_str().unwrap();

    let router_a = instantiate(
        "secure/router.json5",
        &dir,
        "router-a.json5",
        &[
            (ROUTER_LISTEN, &a),
            (USERS_FILE, users),
            (ROUTER_INTERFACE, TEST_INTERFACE),
        ],
    );
    let router_b = instantiate(
        "secure/router-host-b.json5",
        &dir,
        "router-b.json5",
        &[
            (CLIENT_CONNECT, &b),
            ("tcp/host-a.factory:7447", &a),
            (USERS_FILE, users),
            (ROUTER_INTERFACE, TEST_INTERFACE),
        ],
    );
    let client = |user: &str, host: &str, ep: &str| {
        instantiate(
            &format!("secure/clients/{user}.json5"),
            &dir,
            &format!("host-{host}-{user}.json5"),
            &[(CLIENT_CONNECT, ep)],
        )
    };

    let _router_a = Proc::spawn(bin, "router-a", &dir, &["router", "--config", s(&router_a)]);
    let _router_b = Proc::spawn(bin, "router-b", &dir, &["router", "--config", s(&router_b)]);
    wait_listening(&a, Duration::from_secs(20));
    wait_listening(&b, Duration::from_secs(20));
    let state = dir.join("state");
    let (kb_cfg, planner_cfg, executor_cfg) = (
        client("kb", "a", &a),
        client("planner", "a", &a),
        client("executor", "a", &a),
    );
    let _kb = Proc::spawn(
        bin,
        "host-a-kb",
        &dir,
        &[
            "service",
            "kb",
            "--kb",
            s(&repo().join("kb/mrk40")),
            "--state-dir",
            s(&state.join("kb")),
            "--zenoh-config",
            s(&kb_cfg),
        ],
    );
    let _planner = Proc::spawn(
        bin,
        "host-a-planner",
        &dir,
        &[
            "service",
            "planner",
            "--tasks",
            s(&repo().join("tasks/mrk40")),
            "--zenoh-config",
            s(&planner_cfg),
        ],
    );
    let _executor = Proc::spawn(
        bin,
        "host-a-executor",
        &dir,
        &[
            "service",
            "executor",
            "--state-dir",
            s(&state.join("executor")),
            "--zenoh-config",
            s(&executor_cfg),
        ],
    );
    let adapter_cfg = client("adapter", "b", &b);
    let _adapters: Vec<Proc> = ["MobiPick", "BaxterMobile", "MiRToolbox", "Mavic2", "Sawyer"]
        .iter()
        .map(|t| start_adapter(bin, &dir, t, &adapter_cfg))
        .collect();

    let operator_cfg = client("operator", "a", &a);
    let operator = open_as(&operator_cfg).await.unwrap();
    for service in ["kb", "planner", "executor"] {
        wait_service(&operator, service, Duration::from_secs(30)).await;
    }
    for robot in ["mobipick_1", "baxter_1", "mir_toolbox_1"] {
        operator
            .wait_alive(&keys::robot_alive(robot), Duration::from_secs(30))
            .await
            .unwrap_or_else(|e| panic!("{robot} on secured host B not seen from A: {e}"));
    }
    eprintln!("secured two-host mesh up after {:?}", t0.elapsed());

    // The executor on A commands B's robots through both ACLs; its KB effects land on A.
    let out = run_cli(
        bin,
        &[
            "run",
            "bring_object(object=edelgold_b_minus)",
            "--json",
            "--zenoh-config",
            s(&operator_cfg),
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "bring_object across secured hosts failed: {stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout
            .lines()
            .last()
            .unwrap()
            .contains(r#""state":"succeeded""#),
        "{stdout}"
    );

    // A worker on host B reads (robots of B, the KB of A)...
    let worker_cfg = client("worker", "b", &b);
    let robots = cli_json(bin, &["robots", "--json", "--zenoh-config", s(&worker_cfg)]);
    assert!(
        robots
            .as_array()
            .unwrap()
            .iter()
            .any(|r| r["robot"] == "mobipick_1" && r.get("error").is_none()),
        "{robots}"
    );
    let shown = cli_json(
        bin,
        &[
            "kb",
            "show",
            "crystalclear_45mm",
            "--json",
            "--zenoh-config",
            s(&worker_cfg),
        ],
    );
    let revision = shown["revision"].as_u64().unwrap();

    // ...but cannot command B's robots, also not with host A's router id, nor change the KB.
    let spoofed_cfg = dir.join("host-b-worker-claiming-router-a.json5");
    let text = std::fs::read_to_string(&worker_cfg).unwrap();
    let text = text.replacen("{\n", "{\n  id: \"a1a1a1a1a1a1a1a1\",\n", 1);
    std::fs::write(&spoofed_cfg, text).unwrap();
    let mut forbidden = Vec::new();
    for cfg in [&worker_cfg, &spoofed_cfg] {
        let Ok(worker) = open_as(cfg).await else {
            eprintln!("{}: refused a session", cfg.display());
            continue; // refused outright (the id is taken): even better
        };
        eprintln!("{}: got a session", cfg.display());
        let cmd = move_command("mobipick_1");
        forbidden.push(cmd.command_id);
        assert_eq!(
            raw_command(&worker, &cmd, Duration::from_secs(2)).await,
            0,
            "{}: a worker's command reached mobipick_1",
            cfg.display()
        );
        let update = worker
            .query::<_, UpdateReply>(
                keys::KB_UPDATE,
                &ChangeSet {
                    expected_revision: None,
                    changes: vec![Change::SetProperty {
                        id: "crystalclear_45mm".into(),
                        property: "location".into(),
                        value: "shipping".into(),
                    }],
                },
                Duration::from_secs(2),
            )
            .await;
        assert!(
            matches!(update, Err(skillmesh_bus::BusError::NoReply { .. })),
            "{}: a worker's KB update was answered: {update:?}",
            cfg.display()
        );
        worker.close().await;
    }
    assert!(!forbidden.is_empty(), "the plain worker must get a session");
    let watch = Instant::now();
    while watch.elapsed() < Duration::from_secs(2) {
        let log: CommandLog = operator
            .query(
                &keys::robot_log("mobipick_1"),
                &Empty {},
                Duration::from_secs(5),
            )
            .await
            .unwrap();
        assert!(
            !log.executed.is_empty(),
            "the job's commands are in the log"
        );
        assert!(
            forbidden.iter().all(|c| !log.executed.contains(c)),
            "mobipick_1 executed a worker's command: {log:?}"
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let shown = cli_json(
        bin,
        &[
            "kb",
            "show",
            "crystalclear_45mm",
            "--json",
            "--zenoh-config",
            s(&operator_cfg),
        ],
    );
    assert_eq!(shown["revision"].as_u64().unwrap(), revision, "{shown}");
    operator.close().await;
    eprintln!("secured two-host test done in {:?}", t0.elapsed());
}
