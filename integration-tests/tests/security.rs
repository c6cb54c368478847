//! The secured deployment of `deploy/secure/` as real processes on loopback: a router
//! with user/password authentication and access control, the KB, NLU, dialogue,
//! planner, executor and adapters logged in with their own users. Allowed users get the
//! mesh working end to end (an operator runs a job, a worker has one done by talking to
//! the dialogue manager); a client without credentials cannot join; a worker's
//! credentials can read but can neither command a robot, nor change the KB, nor pose as
//! a robot.
//!
//! ACL denials are silent drops in Zenoh, so every denial is asserted as the absence
//! of an effect within a deadline, next to a positive control that shows the same
//! request does take effect for the user allowed to make it.

use skillmesh_bus::zenoh::bytes::Encoding;
use skillmesh_bus::{encode, Bus, BusConfig};
use skillmesh_integration_tests::*;
use skillmesh_proto::robot::{CommandLog, CommandReply, CommandRequest, RobotAction};
use skillmesh_proto::{keys, Empty};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

/// What the shipped files say, replaced per test (a template change that drops one of
/// these strings fails the test instead of silently testing something else).
const ROUTER_LISTEN: &str = "tcp/0.0.0.0:7447";
const USERS_FILE: &str = "/etc/skillmesh/secure/users.txt";
const CLIENT_CONNECT: &str = "tcp/127.0.0.1:7447";

fn secure_dir() -> PathBuf {
    repo().join("deploy/secure")
}

fn replace_checked(text: &str, from: &str, to: &str, file: &Path) -> String {
    assert!(
        text.contains(from),
        "{} no longer contains `{from}`; update this test with the template",
        file.display()
    );
    text.replace(from, to)
}

/// The secured router and client configs of `deploy/secure/`, on endpoint `ep`.
struct SecureConfigs {
    dir: PathBuf,
}

impl SecureConfigs {
    fn write(dir: &Path, ep: &str) -> SecureConfigs {
        let src = secure_dir().join("router.json5");
        let text = std::fs::read_to_string(&src).unwrap();
        let text = replace_checked(&text, ROUTER_LISTEN, ep, &src);
        let users = secure_dir().join("users.txt");
        let text = replace_checked(&text, USERS_FILE, users.to_str().unwrap(), &src);
        std::fs::write(dir.join("router.json5"), text).unwrap();
        for entry in std::fs::read_dir(secure_dir().join("clients")).unwrap() {
            let path = entry.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            let text = replace_checked(&text, CLIENT_CONNECT, ep, &path);
            std::fs::write(dir.join(path.file_name().unwrap()), text).unwrap();
        }
        // A client that knows the router but has no credentials, and one with a wrong password.
        std::fs::write(
            dir.join("anonymous.json5"),
            format!(
                r#"{{ mode: "client", connect: {{ endpoints: ["{ep}"], timeout_ms: 3000 }},
                     scouting: {{ multicast: {{ enabled: false }} }} }}"#
            ),
        )
        .unwrap();
        let worker = std::fs::read_to_string(dir.join("worker.json5")).unwrap();
        let wrong = replace_checked(
            &worker,
            "change-me-worker",
            "not-the-password",
            &dir.join("worker.json5"),
        );
        std::fs::write(dir.join("wrong-password.json5"), wrong).unwrap();
        SecureConfigs {
            dir: dir.to_path_buf(),
        }
    }

    fn router(&self) -> PathBuf {
        self.dir.join("router.json5")
    }

    /// The client config of a user (`kb`, `executor`, `adapter`, `worker`, ...).
    fn client(&self, user: &str) -> PathBuf {
        self.dir.join(format!("{user}.json5"))
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Waits until something accepts TCP connections on `ep` (`tcp/host:port`).
fn wait_listening(ep: &str, within: Duration) {
    let addr = ep.strip_prefix("tcp/").unwrap();
    let start = Instant::now();
    while std::net::TcpStream::connect(addr).is_err() {
        assert!(start.elapsed() < within, "nothing listens on {ep}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

async fn open_as(config: &Path) -> Result<Bus, skillmesh_bus::BusError> {
    let mut cfg = BusConfig::client("unused").with_connect_timeout(3000);
    cfg.config_file = Some(config.to_path_buf());
    Bus::open(&cfg).await
}

fn inspect_command(id: uuid::Uuid) -> CommandRequest {
    CommandRequest {
        command_id: id,
        robot: "yumi_1".into(),
        job_id: uuid::Uuid::new_v4(),
        node_id: "security_test".into(),
        action: RobotAction {
            skill: "inspect".into(),
            location: "yumi_cell".into(),
            inputs: BTreeMap::from([("object".to_string(), "crystalclear_45mm".into())]),
            objects: BTreeMap::new(),
        },
    }
}

/// Sends `req` as a raw query and collects every reply, successful or not, that
/// arrives within `timeout`.
async fn raw_command(bus: &Bus, req: &CommandRequest, timeout: Duration) -> usize {
    raw_query(bus, &keys::robot_command(&req.robot), req, timeout).await
}

/// How many replies, successful or not, a raw query of `msg` on `key` gets in `timeout`
/// (none when the router drops it).
async fn raw_query<T: serde::Serialize>(bus: &Bus, key: &str, msg: &T, timeout: Duration) -> usize {
    let replies = bus
        .session()
        .get(key)
        .payload(encode(msg))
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

async fn command_log(bus: &Bus) -> CommandLog {
    bus.query(
        &keys::robot_log("yumi_1"),
        &Empty {},
        Duration::from_secs(5),
    )
    .await
    .unwrap()
}

/// `skillmesh chat --json` with `utterances` on stdin; the console must exit 0 within a
/// minute. Returns its JSON lines. (stdout is drained while it runs: no pipe can fill.)
fn chat(bin: &Path, config: &Path, utterances: &[&str]) -> Vec<serde_json::Value> {
    use std::io::{Read, Write};
    use std::process::{Command, Stdio};
    let mut child = Command::new(bin)
        .args(["chat", "--json", "--zenoh-config", s(config)])
        .env("SKILLMESH_LOG", "warn")
        .env_remove("SKILLMESH_CONNECT")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    for u in utterances {
        writeln!(stdin, "{u}").unwrap();
    }
    drop(stdin);
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        stdout.read_to_string(&mut text).unwrap();
        text
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("`skillmesh chat` did not end within 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let text = reader.join().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(
        status.success(),
        "`skillmesh chat` failed ({status}): {text}{err}"
    );
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[tokio::test(flavor = "multi_thread")]
async fn secured_mesh_works_for_its_users_and_refuses_everyone_else() {
    let t0 = Instant::now();
    let dir = scratch("security");
    let ep = free_tcp_endpoint();
    let cfg = SecureConfigs::write(&dir, &ep);
    let bin = Path::new(BIN);
    let kb_dir = repo().join("kb/mrk40");
    let tasks_dir = repo().join("tasks/mrk40");

    let _router = Proc::spawn(
        bin,
        "router",
        &dir,
        &["router", "--config", s(&cfg.router())],
    );
    wait_listening(&ep, Duration::from_secs(20));
    let state = dir.join("state");
    let _kb = Proc::spawn(
        bin,
        "kb",
        &dir,
        &[
            "service",
            "kb",
            "--kb",
            s(&kb_dir),
            "--state-dir",
            s(&state.join("kb")),
            "--zenoh-config",
            s(&cfg.client("kb")),
        ],
    );
    let _planner = Proc::spawn(
        bin,
        "planner",
        &dir,
        &[
            "service",
            "planner",
            "--tasks",
            s(&tasks_dir),
            "--zenoh-config",
            s(&cfg.client("planner")),
        ],
    );
    let _executor = Proc::spawn(
        bin,
        "executor",
        &dir,
        &[
            "service",
            "executor",
            "--state-dir",
            s(&state.join("executor")),
            "--zenoh-config",
            s(&cfg.client("executor")),
        ],
    );
    let _nlu = Proc::spawn(
        bin,
        "nlu",
        &dir,
        &[
            "service",
            "nlu",
            "--tasks",
            s(&tasks_dir),
            "--zenoh-config",
            s(&cfg.client("nlu")),
        ],
    );
    let _dialogue = Proc::spawn(
        bin,
        "dialogue",
        &dir,
        &[
            "service",
            "dialogue",
            "--tasks",
            s(&tasks_dir),
            "--zenoh-config",
            s(&cfg.client("dialogue")),
        ],
    );
    // YuMi for the command checks; the robots bring_object is planned with in MRK4.0.
    let mut adapters = Vec::new();
    for t in [
        "YuMi",
        "MobiPick",
        "BaxterMobile",
        "MiRToolbox",
        "Mavic2",
        "Sawyer",
    ] {
        adapters.push(Proc::spawn(
            bin,
            &format!("sim-{t}"),
            &dir,
            &[
                "service",
                "sim-robot",
                "--type",
                t,
                "--sim-speed",
                "0",
                "--zenoh-config",
                s(&cfg.client("adapter")),
            ],
        ));
    }

    // The operator (a person with job rights) sees every service and robot come up.
    let operator = open_as(&cfg.client("operator")).await.unwrap();
    for service in ["kb", "planner", "executor", "nlu", "dialogue"] {
        wait_service(&operator, service, Duration::from_secs(30)).await;
    }
    for robot in ["yumi_1", "mobipick_1", "baxter_1", "mir_toolbox_1"] {
        operator
            .wait_alive(&keys::robot_alive(robot), Duration::from_secs(30))
            .await
            .unwrap_or_else(|e| panic!("robot {robot} not on the secured bus: {e}"));
    }
    eprintln!("secured mesh up after {:?}", t0.elapsed());

    // --- a worker reads: robots and the KB ----------------------------------------------
    let worker_cfg = cfg.client("worker");
    let robots = cli_json(bin, &["robots", "--json", "--zenoh-config", s(&worker_cfg)]);
    let ids: Vec<&str> = robots
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|r| r["robot"].as_str())
        .collect();
    assert!(ids.contains(&"yumi_1"), "worker sees {ids:?}");
    assert!(
        robots
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r.get("error").is_none()),
        "the worker may read robot states: {robots}"
    );
    let glass = cli_json(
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
    assert_eq!(glass["id"], "crystalclear_45mm");
    let old_location = location_of(&glass);
    let old_revision = glass["revision"].as_u64().unwrap();
    assert!(!old_location.is_empty(), "{glass}");

    // --- no credentials, wrong password: no session at all ------------------------------
    for args in [
        vec!["robots", "--json", "--connect", ep.as_str()],
        vec![
            "robots",
            "--json",
            "--zenoh-config",
            s(&cfg.client("anonymous")),
        ],
        vec![
            "robots",
            "--json",
            "--zenoh-config",
            s(&cfg.client("wrong-password")),
        ],
        vec![
            "kb",
            "set",
            "crystalclear_45mm",
            "location",
            "shipping",
            "--connect",
            ep.as_str(),
        ],
    ] {
        let out = run_cli(bin, &args);
        assert!(
            !out.status.success(),
            "`skillmesh {}` must not get onto the secured bus: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(
            stderr(&out).contains("cannot join the bus"),
            "`skillmesh {}`: {}",
            args.join(" "),
            stderr(&out)
        );
    }
    for name in ["anonymous", "wrong-password"] {
        assert!(
            open_as(&cfg.client(name)).await.is_err(),
            "a {name} session must be refused"
        );
    }

    // --- a worker cannot change the KB; the executor can (positive control) -------------
    let new_location = if old_location == "shipping" {
        "storage"
    } else {
        "shipping"
    };
    let started = Instant::now();
    let denied = run_cli(
        bin,
        &[
            "kb",
            "set",
            "crystalclear_45mm",
            "location",
            new_location,
            "--json",
            "--zenoh-config",
            s(&worker_cfg),
        ],
    );
    assert!(
        !denied.status.success(),
        "a worker changed the KB: {}",
        String::from_utf8_lossy(&denied.stdout)
    );
    assert!(stderr(&denied).contains("no answer"), "{}", stderr(&denied));
    eprintln!(
        "worker's kb set dropped (failed after {:?})",
        started.elapsed()
    );
    let after = cli_json(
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
    assert_eq!(location_of(&after), old_location);
    assert_eq!(after["revision"].as_u64().unwrap(), old_revision);
    let allowed = cli_json(
        bin,
        &[
            "kb",
            "set",
            "crystalclear_45mm",
            "location",
            new_location,
            "--json",
            "--zenoh-config",
            s(&cfg.client("executor")),
        ],
    );
    assert_eq!(allowed["revision"].as_u64().unwrap(), old_revision + 1);
    let after = cli_json(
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
    assert_eq!(location_of(&after), new_location);

    // --- a worker cannot command a robot ------------------------------------------------
    let worker = open_as(&worker_cfg).await.unwrap();
    assert!(
        command_log(&operator).await.executed.is_empty(),
        "nobody commanded yumi_1 yet"
    );
    let forbidden = uuid::Uuid::new_v4();
    let replies = raw_command(&worker, &inspect_command(forbidden), Duration::from_secs(3)).await;
    assert_eq!(
        replies, 0,
        "the worker's command reached yumi_1's adapter (it answered)"
    );
    let watch = Instant::now();
    while watch.elapsed() < Duration::from_secs(2) {
        let log = command_log(&operator).await;
        assert!(
            log.executed.is_empty(),
            "yumi_1 executed {:?} for a worker",
            log.executed
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    // The same request with the executor's credentials is answered and executed.
    let as_executor = open_as(&cfg.client("executor")).await.unwrap();
    let permitted = uuid::Uuid::new_v4();
    // Idempotent by id: sending it again answers the command's state.
    let send_permitted = || async {
        as_executor
            .query::<_, CommandReply>(
                &keys::robot_command("yumi_1"),
                &inspect_command(permitted),
                Duration::from_secs(5),
            )
            .await
            .unwrap()
    };
    let reply = send_permitted().await;
    assert_eq!(reply.command_id, permitted);
    assert!(
        !matches!(
            reply.state,
            skillmesh_proto::robot::CommandState::Rejected { .. }
        ),
        "positive control: yumi_1 must accept the executor's command: {reply:?}"
    );
    // ... and a worker cannot stop it either: the cancel is dropped by the router.
    let cancel = skillmesh_proto::robot::CancelRequest {
        robot: "yumi_1".into(),
        command_id: permitted,
        reason: Some("a worker tried".into()),
    };
    let answered = raw_query(
        &worker,
        &keys::robot_cancel("yumi_1"),
        &cancel,
        Duration::from_secs(2),
    )
    .await;
    assert_eq!(answered, 0, "the worker's cancel reached yumi_1's adapter");
    // Planning is open to a worker, planning *and submitting* is not.
    let submit = skillmesh_proto::planner::PlanRequest {
        call: skillmesh_proto::TaskCall::parse("bring_object(object=edelgold_a_plus)").unwrap(),
        exclude_robots: vec![],
        exhaustive: false,
        reserve: true,
        explain: false,
    };
    let answered = raw_query(
        &worker,
        keys::PLANNER_SUBMIT,
        &submit,
        Duration::from_secs(2),
    )
    .await;
    assert_eq!(
        answered, 0,
        "the worker's plan-and-submit reached the planner"
    );
    let watch = Instant::now();
    loop {
        let log = command_log(&operator).await;
        if log.executed.contains(&permitted) {
            assert!(!log.executed.contains(&forbidden), "{log:?}");
            break;
        }
        assert!(
            watch.elapsed() < Duration::from_secs(10),
            "the executor's command never reached yumi_1's log: {log:?}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    // It ran to its end (asking again with its id answers how it ended).
    let again = send_permitted().await;
    assert!(
        matches!(&again.state, skillmesh_proto::robot::CommandState::Done { outcome, .. } if outcome == "success"),
        "{again:?}"
    );
    as_executor.close().await;

    // --- a worker cannot pose as a robot -------------------------------------------------
    let _fake = worker
        .token(&keys::robot_alive("intruder_1"))
        .await
        .unwrap();
    let watch = Instant::now();
    while watch.elapsed() < Duration::from_millis(1500) {
        let alive = operator
            .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(300))
            .await
            .unwrap();
        assert!(alive.contains(&keys::robot_alive("yumi_1")), "{alive:?}");
        assert!(
            !alive.contains(&keys::robot_alive("intruder_1")),
            "a worker's liveliness token passed as a robot: {alive:?}"
        );
    }
    worker.close().await;

    // --- the whole secured mesh runs a job: executor → adapters, executor → KB ----------
    let started = Instant::now();
    let out = run_cli(
        bin,
        &[
            "run",
            "bring_object(object=edelgold_a_plus)",
            "--json",
            "--zenoh-config",
            s(&cfg.client("operator")),
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "bring_object failed on the secured mesh: {stdout}{}",
        stderr(&out)
    );
    let last: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(last["state"], "succeeded", "{stdout}");
    eprintln!(
        "bring_object on the secured mesh took {:?}",
        started.elapsed()
    );
    let housing = cli_json(
        bin,
        &[
            "kb",
            "show",
            "edelgold_a_plus",
            "--json",
            "--zenoh-config",
            s(&worker_cfg),
        ],
    );
    assert_eq!(
        location_of(&housing),
        "workbench",
        "the executor's KB effects of the job must pass the ACL: {housing}"
    );

    // --- a worker talks to the dialogue manager, which gets the job done ----------------
    let started = Instant::now();
    let lines = chat(bin, &worker_cfg, &["bring me the EdelGold B minus", "yes"]);
    let said = |kind: &str| {
        lines
            .iter()
            .any(|l| l["type"] == "system" && l["kind"] == kind)
    };
    // ("yes" answers a confirmation if the NLU is unsure; otherwise it is a no-op.)
    assert!(said("announce") && said("done"), "{lines:#?}");
    assert!(
        lines
            .iter()
            .any(|l| l["type"] == "job" && l["state"] == "succeeded"),
        "{lines:#?}"
    );
    eprintln!(
        "worker's chat job on the secured mesh took {:?}",
        started.elapsed()
    );
    let housing = cli_json(
        bin,
        &[
            "kb",
            "show",
            "edelgold_b_minus",
            "--json",
            "--zenoh-config",
            s(&worker_cfg),
        ],
    );
    assert_eq!(location_of(&housing), "workbench", "{housing}");
    // The planner's own submit passes the ACL (the dialogue would fall back silently).
    let reply: skillmesh_proto::planner::PlanReply = operator
        .query(
            keys::PLANNER_SUBMIT,
            &skillmesh_proto::planner::PlanRequest {
                call: skillmesh_proto::TaskCall::parse(
                    "move_object(object=edelgold_b_minus, destination=storage)",
                )
                .unwrap(),
                exclude_robots: vec![],
                exhaustive: false,
                reserve: true,
                explain: false,
            },
            Duration::from_secs(30),
        )
        .await
        .unwrap();
    assert!(
        matches!(
            reply,
            skillmesh_proto::planner::PlanReply::Planned {
                job_id: Some(_),
                ..
            }
        ),
        "the planner could not submit on the secured mesh: {reply:?}"
    );
    operator.close().await;
    eprintln!("security test done in {:?}", t0.elapsed());
}

/// Every config under deploy/ is one Zenoh 1.10 accepts, and the secure set is
/// consistent: each client's user/password is in the router's dictionary, and each
/// user named by the ACL can log in.
#[test]
fn deploy_configs_parse_and_secure_users_match_the_dictionary() {
    let mut files = Vec::new();
    let mut stack = vec![repo().join("deploy")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "json5") {
                files.push(p);
            }
        }
    }
    assert!(
        files.len() >= 10,
        "expected the deploy configs, found {files:?}"
    );
    for f in &files {
        skillmesh_bus::zenoh::Config::from_file(f)
            .unwrap_or_else(|e| panic!("{}: not a valid Zenoh config: {e}", f.display()));
    }

    let dict: BTreeMap<String, String> = std::fs::read_to_string(secure_dir().join("users.txt"))
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let (u, p) = l.split_once(':').expect("user:password");
            (u.trim().to_string(), p.trim().to_string())
        })
        .collect();
    let get = |c: &skillmesh_bus::zenoh::Config, k: &str| -> String {
        serde_json::from_str::<serde_json::Value>(&c.get_json(k).unwrap())
            .unwrap()
            .as_str()
            .unwrap_or_default()
            .to_string()
    };
    let mut clients = 0;
    for e in std::fs::read_dir(secure_dir().join("clients"))
        .unwrap()
        .flatten()
    {
        let c = skillmesh_bus::zenoh::Config::from_file(e.path()).unwrap();
        let user = get(&c, "transport/auth/usrpwd/user");
        let password = get(&c, "transport/auth/usrpwd/password");
        assert_eq!(
            dict.get(&user),
            Some(&password),
            "{}: user `{user}` is not in users.txt with that password",
            e.path().display()
        );
        clients += 1;
    }
    assert!(clients >= 8, "a client config per service and person");

    // Host A's and host B's routers, plain and TLS, share one access control: the same
    // rules and policies, the subjects by username (secure) or certificate CN (TLS).
    let acl_of = |path: PathBuf| -> serde_json::Value {
        let c = skillmesh_bus::zenoh::Config::from_file(&path).unwrap();
        serde_json::from_str(&c.get_json("access_control").unwrap()).unwrap()
    };
    let acl = acl_of(secure_dir().join("router.json5"));
    assert_eq!(acl["enabled"], true);
    assert_eq!(acl["default_permission"], "deny");
    let names = |acl: &serde_json::Value, field: &str| -> Vec<(String, serde_json::Value)> {
        acl["subjects"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| (s["id"].as_str().unwrap().to_string(), s[field].clone()))
            .collect()
    };
    for (file, field) in [
        (secure_dir().join("router-host-b.json5"), "usernames"),
        (repo().join("deploy/tls/router.json5"), "cert_common_names"),
        (
            repo().join("deploy/tls/router-host-b.json5"),
            "cert_common_names",
        ),
    ] {
        let other = acl_of(file.clone());
        for part in ["enabled", "default_permission", "rules", "policies"] {
            assert_eq!(
                other[part],
                acl[part],
                "{}: `{part}` differs from secure/router.json5",
                file.display()
            );
        }
        assert_eq!(
            names(&other, field),
            names(&acl, "usernames"),
            "{}: subjects",
            file.display()
        );
    }
    for subject in acl["subjects"].as_array().unwrap() {
        for user in subject["usernames"].as_array().into_iter().flatten() {
            let user = user.as_str().unwrap();
            assert!(
                dict.contains_key(user),
                "ACL subject {} names `{user}`, who is not in users.txt",
                subject["id"]
            );
        }
    }
    // Only the executor's subject holds the robot-command rule, only the executor and
    // the dialogue manager the KB-update rule, only adapters the robot-serving rule.
    let holders = |rule: &str| -> Vec<serde_json::Value> {
        acl["policies"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["rules"].as_array().unwrap().iter().any(|r| r == rule))
            .map(|p| p["subjects"].clone())
            .collect()
    };
    assert_eq!(
        holders("robot-command"),
        vec![serde_json::json!(["executor"])]
    );
    assert_eq!(
        holders("kb-update"),
        vec![serde_json::json!(["executor", "dialogue"])]
    );
    assert_eq!(
        holders("serve-robots"),
        vec![serde_json::json!(["adapters"])]
    );
}
