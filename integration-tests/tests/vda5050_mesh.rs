//! VDA 5050 vehicles in the whole mesh (issue 18): `skillmesh up` on
//! `kb/examples/vda5050-mrk40` (the MRK4.0 factory with two VDA 5050 AMRs) starts the
//! simulated adapters and `skillmesh service vda5050`; a real Mosquitto on a free loopback
//! port and two third-party virtual AGVs (`vda-5050-lib@1.4.0`, the adapter crate's
//! `js/virtual_agv.js`) are the fleet. Every test drives `skillmesh run` and watches the
//! vehicles from their own side (the orders and instant actions they received, their state):
//! a pallet brought by an AMR, a job cancelled mid-drive, a vehicle killed mid-order, a
//! broker restarted mid-job.
//!
//! Needs `mosquitto`, `node` and the npm packages (`bash .ci/vda5050-deps.sh`); without
//! them the tests skip with a message, unless `SKILLMESH_VDA_REQUIRE` is set (CI).
//! Meshes are started one at a time (a lock), so the 2-core machine is not swamped.

use serde_json::{json, Value};
use skillmesh_integration_tests::*;
use skillmesh_proto::executor::{ControlAction, JobControl, JobView};
use skillmesh_proto::keys;
use skillmesh_proto::robot::{CommandEvent, CommandState};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");
static ONE_MESH_AT_A_TIME: tokio::sync::Mutex<()> = tokio::sync::Mutex::const_new(());
const KB: &str = "kb/examples/vda5050-mrk40";
/// The virtual AGVs run twice as fast as real time at 1 m/s: 2 m/s as the KB says
/// (`speed_mps`), a pick or drop takes 3 s.
const TIME_LAPSE: f64 = 2.0;

// --- prerequisites -------------------------------------------------------------------

fn js_dir() -> PathBuf {
    repo().join("services/adapters/vda5050/js")
}

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([PathBuf::from("/usr/sbin"), PathBuf::from("/usr/local/sbin")])
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// `None` (the test skips, saying why) only when something is missing and
/// `SKILLMESH_VDA_REQUIRE` is unset; with it set, a missing piece fails the test.
fn prerequisites(what: &str) -> Option<()> {
    let mut missing = Vec::new();
    if on_path("mosquitto").is_none() {
        missing.push("`mosquitto` (apt install mosquitto)".to_string());
    }
    if on_path("node").is_none() {
        missing.push("`node`".to_string());
    }
    let lib = js_dir().join("node_modules/vda-5050-lib/package.json");
    if !lib.is_file() {
        missing.push(format!(
            "vda-5050-lib ({} is missing; run bash .ci/vda5050-deps.sh)",
            lib.display()
        ));
    }
    if missing.is_empty() {
        return Some(());
    }
    let msg = format!("{what}: missing {}", missing.join(", "));
    if std::env::var_os("SKILLMESH_VDA_REQUIRE").is_some() {
        panic!("{msg} (SKILLMESH_VDA_REQUIRE is set, so this test may not skip)");
    }
    eprintln!("SKIPPED {msg}; set SKILLMESH_VDA_REQUIRE=1 to make this a failure");
    None
}

// --- the broker and the vehicles -----------------------------------------------------

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn wait_port(port: u16, open: bool) {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(5) {
        if std::net::TcpStream::connect(("127.0.0.1", port)).is_ok() == open {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!(
        "port {port} did not {}",
        if open { "open" } else { "close" }
    );
}

/// Mosquitto on a free loopback port, no persistence; killed on drop.
struct Broker {
    port: u16,
    dir: PathBuf,
    child: Option<Child>,
}

impl Broker {
    fn start(dir: &Path) -> Broker {
        let port = free_port();
        std::fs::write(
            dir.join("mosquitto.conf"),
            format!("listener {port} 127.0.0.1\nallow_anonymous true\npersistence false\n"),
        )
        .unwrap();
        let mut b = Broker {
            port,
            dir: dir.to_path_buf(),
            child: None,
        };
        b.spawn();
        b
    }

    fn spawn(&mut self) {
        let log = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(self.dir.join("mosquitto.log"))
            .unwrap();
        self.child = Some(
            Command::new(on_path("mosquitto").unwrap())
                .arg("-c")
                .arg(self.dir.join("mosquitto.conf"))
                .stdout(Stdio::null())
                .stderr(log)
                .spawn()
                .expect("starting mosquitto"),
        );
        wait_port(self.port, true);
    }

    fn url(&self) -> String {
        format!("mqtt://127.0.0.1:{}", self.port)
    }

    /// SIGKILL (a crash: no last wills go out) and a new broker on the same port.
    fn restart(&mut self, down_for: Duration) {
        self.kill();
        wait_port(self.port, false);
        std::thread::sleep(down_for);
        self.spawn();
    }

    fn kill(&mut self) {
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

impl Drop for Broker {
    fn drop(&mut self) {
        self.kill();
    }
}

type Lines = Arc<Mutex<Vec<(Instant, Value)>>>;

/// Collects the JSON lines a child prints on stdout, with the moment each arrived.
fn collect_lines(child: &mut Child, name: String) -> Lines {
    let lines: Lines = Arc::new(Mutex::new(Vec::new()));
    let out = child.stdout.take().unwrap();
    let l = lines.clone();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines() {
            let Ok(line) = line else { break };
            match serde_json::from_str::<Value>(&line) {
                Ok(v) => l.lock().unwrap().push((Instant::now(), v)),
                Err(_) => eprintln!("{name}: {line}"),
            }
        }
    });
    lines
}

/// One virtual AGV (vda-5050-lib's `AgvController` + `VirtualAgvAdapter`) as a node
/// process, 1 s MQTT keep-alive (its last will comes 1.5 s after a crash), reporting its
/// own state every 100 ms on stdout.
struct Agv {
    serial: String,
    child: Option<Child>,
    events: Lines,
}

impl Agv {
    fn start(broker: &Broker, serial: &str, at: (&str, f64, f64)) -> Agv {
        let cfg = json!({
            "brokerUrl": broker.url(),
            "manufacturer": "skillmesh-sim",
            "serialNumber": serial,
            "interfaceName": "uagv",
            "keepAliveS": 1,
            "reconnectMs": 200,
            "publishStateIntervalMs": 500,
            "printStateMs": 100,
            "vehicleSpeed": 1,
            "timeLapse": TIME_LAPSE,
            "initialPosition": {"mapId": "local", "x": at.1, "y": at.2, "theta": 0, "lastNodeId": at.0},
        });
        let mut child = Command::new("node")
            .arg(js_dir().join("virtual_agv.js"))
            .arg(cfg.to_string())
            .current_dir(js_dir())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("starting node");
        let events = collect_lines(&mut child, format!("virtual AGV {serial}"));
        let agv = Agv {
            serial: serial.into(),
            child: Some(child),
            events,
        };
        let t = Instant::now();
        while !agv.saw(|e| e["event"] == "started") {
            assert!(
                t.elapsed() < Duration::from_secs(20),
                "virtual AGV {serial} did not start"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        agv
    }

    fn saw(&self, f: impl Fn(&Value) -> bool) -> bool {
        self.events.lock().unwrap().iter().any(|(_, e)| f(e))
    }

    /// The ids of the orders it received, in order, each as often as it came.
    fn orders(&self) -> Vec<String> {
        self.events
            .lock()
            .unwrap()
            .iter()
            .filter(|(_, e)| e["event"] == "order")
            .map(|(_, e)| e["orderId"].as_str().unwrap_or_default().to_string())
            .collect()
    }

    fn instant_actions(&self, action_type: &str) -> usize {
        self.events
            .lock()
            .unwrap()
            .iter()
            .filter(|(_, e)| {
                e["event"] == "instantActions"
                    && e["actions"]
                        .as_array()
                        .is_some_and(|a| a.iter().any(|t| t == action_type))
            })
            .count()
    }

    /// Its latest own state line.
    fn state(&self) -> Value {
        self.events
            .lock()
            .unwrap()
            .iter()
            .rev()
            .find(|(_, e)| e["event"] == "state")
            .map(|(_, e)| e.clone())
            .unwrap_or(Value::Null)
    }

    fn kill9(&mut self) {
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

impl Drop for Agv {
    fn drop(&mut self) {
        self.kill9();
    }
}

// --- the mesh ------------------------------------------------------------------------

/// The KB's AMRs: robot, serial number, where they stand (node, x, y).
const FLEET: [(&str, &str, (&str, f64, f64)); 2] = [
    ("amr_1", "amr-0001", ("storage", 0.0, 0.0)),
    ("amr_2", "amr-0002", ("shipping", 12.0, 2.5)),
];

/// Broker, the two AMRs (amr_1 at storage, amr_2 at shipping, as the KB says) and the
/// mesh. Dropped in reverse: mesh down first, then the vehicles, then the broker.
struct Factory {
    mesh: Mesh,
    agvs: Vec<(String, Agv)>,
    broker: Broker,
}

impl Factory {
    /// `config_file`: the broker goes to the adapter in a VdaConfig file (`--vda-config`),
    /// else as `--vda-broker`.
    fn start(name: &str, config_file: bool) -> Factory {
        let (f, ready) = Factory::start_with(name, config_file, &["amr_1", "amr_2"], &[]);
        assert_eq!(
            ready["vda5050"],
            json!({"vehicles": ["amr_1", "amr_2"], "not_served": []}),
            "{ready}"
        );
        for r in ["amr_1", "amr_2", "mobipick_1", "mir_toolbox_1"] {
            assert!(
                ready["robots"].as_array().unwrap().contains(&json!(r)),
                "{r} not ready: {ready}"
            );
        }
        f
    }

    /// Starts the vehicles of `robots` (of [`FLEET`]) and the mesh with `extra` arguments
    /// for `skillmesh up`; returns the factory and the ready line.
    fn start_with(
        name: &str,
        config_file: bool,
        robots: &[&str],
        extra: &[&str],
    ) -> (Factory, Value) {
        let dir = scratch(name);
        let broker = Broker::start(&dir);
        let agvs = FLEET
            .iter()
            .filter(|(r, _, _)| robots.contains(r))
            .map(|(r, serial, at)| (r.to_string(), Agv::start(&broker, serial, *at)))
            .collect();
        let state_dir = dir.join("mesh");
        std::fs::create_dir_all(&state_dir).unwrap();
        let endpoint = free_tcp_endpoint();
        let mut cmd = Command::new(BIN);
        cmd.args([
            "up",
            "--detach",
            "--json",
            "--kb",
            KB,
            "--tasks",
            "tasks/mrk40",
        ])
        .args(["--listen", &endpoint, "--sim-speed", "10"])
        .arg("--state-dir")
        .arg(&state_dir);
        if config_file {
            let cfg = dir.join("vda5050.json");
            std::fs::write(
                &cfg,
                json!({"broker": broker.url(), "reconnect_max_ms": 1000}).to_string(),
            )
            .unwrap();
            cmd.arg("--vda-config").arg(&cfg);
        } else {
            cmd.args(["--vda-broker", &broker.url()]);
        }
        cmd.args(extra);
        let started = Instant::now();
        let out = cmd
            .current_dir(repo())
            .env_remove("SKILLMESH_CONNECT")
            .env_remove("SKILLMESH_VDA_BROKER")
            .output()
            .unwrap();
        let mesh = Mesh {
            bin: PathBuf::from(BIN),
            endpoint,
            state_dir: state_dir.clone(),
        };
        assert!(
            out.status.success(),
            "mesh did not start: {}{}\nlogs in {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr),
            state_dir.join("logs").display()
        );
        let ready: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
            panic!(
                "ready line is no JSON ({e}): {}",
                String::from_utf8_lossy(&out.stdout)
            )
        });
        eprintln!(
            "[{name}] mesh with VDA 5050 AMRs {robots:?} ready in {:.1} s",
            started.elapsed().as_secs_f64()
        );
        (Factory { mesh, agvs, broker }, ready)
    }

    fn agv(&self, robot: &str) -> &Agv {
        &self.agvs.iter().find(|(r, _)| r == robot).unwrap().1
    }

    fn agv_mut(&mut self, robot: &str) -> &mut Agv {
        &mut self.agvs.iter_mut().find(|(r, _)| r == robot).unwrap().1
    }

    fn kb_set(&self, id: &str, property: &str, value: &str) {
        let out = self.mesh.cli(&["kb", "set", id, property, value]);
        assert!(
            out.status.success(),
            "kb set {id} {property} {value}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }

    fn location(&self, id: &str) -> String {
        self.mesh.kb_location(id)
    }

    /// `skillmesh robots --json`, by robot id.
    fn robots(&self) -> Vec<Value> {
        self.mesh
            .cli_json(&["robots", "--json"])
            .as_array()
            .cloned()
            .unwrap_or_default()
    }
}

/// `skillmesh run CALL --json` in the background; its plan line and job events as they come.
struct Run {
    child: Child,
    lines: Lines,
    started: Instant,
}

impl Run {
    fn start(f: &Factory, call: &str) -> Run {
        let mut child = Command::new(BIN)
            .args(["run", call, "--json", "--connect", &f.mesh.endpoint])
            .env("SKILLMESH_LOG", "warn")
            .env_remove("SKILLMESH_CONNECT")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let lines = collect_lines(&mut child, "skillmesh run".into());
        Run {
            child,
            lines,
            started: Instant::now(),
        }
    }

    fn find(&self, f: impl Fn(&Value) -> bool) -> Option<(Instant, Value)> {
        self.lines
            .lock()
            .unwrap()
            .iter()
            .find(|(_, v)| f(v))
            .cloned()
    }

    fn all(&self, f: impl Fn(&Value) -> bool) -> Vec<Value> {
        self.lines
            .lock()
            .unwrap()
            .iter()
            .filter(|(_, v)| f(v))
            .map(|(_, v)| v.clone())
            .collect()
    }

    async fn wait_for(
        &self,
        what: &str,
        within: Duration,
        f: impl Fn(&Value) -> bool,
    ) -> (Instant, Value) {
        let t = Instant::now();
        loop {
            if let Some(x) = self.find(&f) {
                return x;
            }
            assert!(
                t.elapsed() < within,
                "no {what} within {within:?}; events: {:#?}",
                self.all(|_| true)
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }

    /// Waits for `skillmesh run` to exit; its success.
    async fn finish(&mut self, within: Duration) -> bool {
        let t = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                // Let the reader thread take the last lines.
                tokio::time::sleep(Duration::from_millis(100)).await;
                return status.success();
            }
            if t.elapsed() > within {
                let _ = self.child.kill();
                panic!(
                    "`skillmesh run` did not end within {within:?}; events: {:#?}",
                    self.all(|_| true)
                );
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    fn plan_robots(&self) -> Vec<String> {
        let (_, plan) = self.find(|v| v["type"] == "plan").expect("no plan line");
        plan["robots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_str().unwrap().to_string())
            .collect()
    }

    fn job_state(&self) -> Option<String> {
        self.all(|v| v["event"] == "job")
            .last()
            .map(|v| v["state"].as_str().unwrap_or_default().to_string())
    }

    fn says(&self) -> Vec<String> {
        self.all(|v| v["event"] == "say")
            .iter()
            .map(|v| v["text"].as_str().unwrap_or_default().to_string())
            .collect()
    }

    /// Robot command ids of the job, by robot (each once, in the order they ran).
    fn commands_of(&self, robot: &str) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for v in self.all(|v| v["event"] == "node" && v["robot"] == robot) {
            if let Some(c) = v["command_id"].as_str() {
                if !out.iter().any(|o| o == c) {
                    out.push(c.to_string());
                }
            }
        }
        out
    }
}

impl Drop for Run {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Every command outcome the adapters publish (`skillmesh/robot/*/outcome`): when, command
/// id, outcome, message.
type Outcomes = Arc<Mutex<Vec<(Instant, String, String, String)>>>;

async fn follow_outcomes(bus: &skillmesh_bus::Bus) -> Outcomes {
    let sub = bus
        .subscribe::<CommandEvent>(keys::ROBOT_OUTCOME_ANY)
        .await
        .unwrap();
    let all: Outcomes = Arc::new(Mutex::new(Vec::new()));
    let a = all.clone();
    tokio::spawn(async move {
        while let Some(i) = sub.recv().await {
            if let Ok(CommandEvent {
                command_id,
                state: CommandState::Done { outcome, message },
                ..
            }) = i.msg
            {
                a.lock().unwrap().push((
                    Instant::now(),
                    command_id.to_string(),
                    outcome,
                    message.unwrap_or_default(),
                ));
            }
        }
    });
    all
}

/// How command `id` ended (outcome, message), waiting for it.
async fn outcome_of(outcomes: &Outcomes, id: &str, within: Duration) -> (String, String) {
    let t = Instant::now();
    loop {
        let found = outcomes
            .lock()
            .unwrap()
            .iter()
            .find(|x| x.1 == id)
            .map(|x| (x.2.clone(), x.3.clone()));
        if let Some(x) = found {
            return x;
        }
        assert!(
            t.elapsed() < within,
            "command {id} did not end within {within:?}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

fn running(v: &Value, robot: Option<&str>, skill: &str) -> bool {
    v["event"] == "node"
        && v["state"] == "running"
        && v["skill"] == skill
        && robot.is_none_or(|r| v["robot"] == r)
}

/// No order went to a vehicle twice, and every order it got is a command of this job.
fn assert_orders_once(agv: &Agv, commands: &[String]) {
    let orders = agv.orders();
    for o in &orders {
        assert_eq!(
            orders.iter().filter(|x| *x == o).count(),
            1,
            "{} received order {o} more than once: {orders:?}",
            agv.serial
        );
        assert!(
            commands.contains(o),
            "{} received order {o}, which is no command of the job ({commands:?})",
            agv.serial
        );
    }
}

fn dist(state: &Value, x: f64, y: f64) -> f64 {
    let sx = state["x"].as_f64().unwrap_or(f64::NAN);
    let sy = state["y"].as_f64().unwrap_or(f64::NAN);
    ((sx - x).powi(2) + (sy - y).powi(2)).sqrt()
}

// --- the tests -----------------------------------------------------------------------

/// `skillmesh run 'bring_object(object=pallet_1)'`: only the AMRs can lift the 25 kg pallet
/// (the MRK4.0 robots' checks refuse it); amr_1 stands at storage beside it, picks it
/// (one-node order with `pick`), drives to the workbench (an order storage → workbench)
/// and drops it there. The vehicle's state drives the job; the KB ends right.
#[tokio::test(flavor = "multi_thread")]
async fn an_amr_brings_the_pallet_with_orders_its_state_drives() {
    let Some(()) = prerequisites("an_amr_brings_the_pallet_with_orders_its_state_drives") else {
        return;
    };
    let _one = ONE_MESH_AT_A_TIME.lock().await;
    let f = Factory::start("vda-bring", true);

    // `skillmesh robots` lists the vehicles, served by the VDA 5050 adapter.
    let robots = f.robots();
    for (id, at) in [("amr_1", "storage"), ("amr_2", "shipping")] {
        let r = robots
            .iter()
            .find(|r| r["robot"] == id)
            .unwrap_or_else(|| panic!("`skillmesh robots` does not list {id}: {robots:?}"));
        assert_eq!(r["robot_type"], "Vda5050Vehicle", "{r}");
        assert_eq!(r["location"], at, "{r}");
        assert_eq!(r["busy"], false, "{r}");
    }

    let mut run = Run::start(&f, "bring_object(object=pallet_1)");
    let ok = run.finish(Duration::from_secs(90)).await;
    let took = run.started.elapsed();
    assert!(ok, "bring_object failed: {:#?}", run.all(|_| true));
    assert_eq!(run.plan_robots(), ["amr_1"]);
    assert_eq!(run.job_state().as_deref(), Some("succeeded"));
    assert!(
        run.says().iter().any(|s| s == "Here is pallet one."),
        "{:?}",
        run.says()
    );

    // The orders reached the vehicle, once each: pick at storage, the drive, the drop.
    let agv = f.agv("amr_1");
    let commands = run.commands_of("amr_1");
    assert_orders_once(agv, &commands);
    let orders = agv.orders();
    assert_eq!(orders.len(), 3, "pick, drive, drop: {orders:?}");
    assert!(f.agv("amr_2").orders().is_empty());
    let st = agv.state();
    assert_eq!(st["lastNodeId"], "workbench", "{st}");
    assert_eq!(st["driving"], false, "{st}");
    assert!(dist(&st, 0.0, 5.0) < 0.5, "{st}");

    // The KB: the pallet at the workbench, the AMR there too (from its lastNodeId).
    assert_eq!(f.location("pallet_1"), "workbench");
    assert_eq!(f.location("amr_1"), "workbench");
    let r = f.robots();
    let amr1 = r.iter().find(|r| r["robot"] == "amr_1").unwrap();
    assert_eq!(amr1["location"], "workbench", "{amr1}");
    eprintln!(
        "bring_object by amr_1: {:.1} s from `skillmesh run` to the pallet at the workbench",
        took.as_secs_f64()
    );
}

/// Cancelling the job while the AMR drives to the pallet: the vehicle gets `cancelOrder`
/// and stops between the nodes; the job ends cancelled and nothing moved in the KB.
#[tokio::test(flavor = "multi_thread")]
async fn cancelling_a_job_mid_drive_sends_cancel_order_and_the_vehicle_stops() {
    let Some(()) =
        prerequisites("cancelling_a_job_mid_drive_sends_cancel_order_and_the_vehicle_stops")
    else {
        return;
    };
    let _one = ONE_MESH_AT_A_TIME.lock().await;
    let f = Factory::start("vda-cancel", false);
    // The pallet at the YuMi cell (6, 0): an AMR drives 6 m to it (3 s).
    f.kb_set("pallet_1", "location", "yumi_cell");
    let bus = f.mesh.bus().await;
    let outcomes = follow_outcomes(&bus).await;

    let mut run = Run::start(&f, "bring_object(object=pallet_1)");
    let (_, ev) = run
        .wait_for("drive to the pallet", Duration::from_secs(30), |v| {
            running(v, None, "move")
        })
        .await;
    let robot = ev["robot"].as_str().unwrap().to_string();
    let cmd = ev["command_id"].as_str().unwrap().to_string();
    let job: uuid::Uuid = ev["job_id"].as_str().unwrap().parse().unwrap();
    let start = if robot == "amr_1" {
        (0.0, 0.0)
    } else {
        (12.0, 2.5)
    };
    tokio::time::sleep(Duration::from_millis(700)).await;
    let agv = f.agv(&robot);
    let st = agv.state();
    assert_eq!(
        st["driving"], true,
        "{robot} should drive to yumi_cell: {st}"
    );

    let cancelled_at = Instant::now();
    let view: JobView = bus
        .query(
            keys::EXECUTOR_CONTROL,
            &JobControl {
                job_id: job,
                action: ControlAction::Cancel,
            },
            Duration::from_secs(10),
        )
        .await
        .unwrap();
    eprintln!("cancel answered: {:?}", view.state);
    let ok = run.finish(Duration::from_secs(30)).await;
    assert!(!ok, "a cancelled job's `skillmesh run` exits non-zero");
    assert_eq!(run.job_state().as_deref(), Some("cancelled"));
    // The drive's command ended `cancelled` once the vehicle confirmed cancelOrder.
    let (outcome, message) = outcome_of(&outcomes, &cmd, Duration::from_secs(10)).await;
    assert_eq!(outcome, "cancelled", "{message}");
    let log = f.mesh.log("vda5050");
    assert!(
        log.contains(&format!("the vehicle confirmed cancelOrder of order {cmd}")),
        "the adapter did not see the vehicle confirm cancelOrder:\n{log}"
    );
    assert!(
        agv.instant_actions("cancelOrder") >= 1,
        "{robot} got no cancelOrder"
    );

    // The vehicle stopped between its start and the YuMi cell, and stays there.
    let t = Instant::now();
    while agv.state()["driving"] != false {
        assert!(
            t.elapsed() < Duration::from_secs(5),
            "{robot} still drives: {}",
            agv.state()
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let stopped_in = cancelled_at.elapsed();
    let st = agv.state();
    tokio::time::sleep(Duration::from_millis(1000)).await;
    let later = agv.state();
    assert!(
        dist(&later, st["x"].as_f64().unwrap(), st["y"].as_f64().unwrap()) < 0.01,
        "{robot} moved after stopping: {st} → {later}"
    );
    assert!(
        dist(&later, 6.0, 0.0) > 0.5,
        "{robot} reached yumi_cell anyway: {later}"
    );
    assert!(
        dist(&later, start.0, start.1) > 0.2,
        "{robot} never left: {later}"
    );
    assert_eq!(agv.orders().len(), 1, "{:?}", agv.orders());

    // The KB: the pallet where it was; the AMR at its last node (where it started).
    assert_eq!(f.location("pallet_1"), "yumi_cell");
    assert_eq!(
        f.location(&robot),
        if robot == "amr_1" {
            "storage"
        } else {
            "shipping"
        }
    );
    eprintln!(
        "cancel → {robot} stopped in {:.2} s",
        stopped_in.as_secs_f64()
    );
    bus.close().await;
}

/// `kill -9` of the AMR driving to the pallet: its last will (CONNECTIONBROKEN, 1.5 s after
/// the crash with a 1 s keep-alive) fails the command as `robot_lost`, the vehicle is
/// withdrawn, and the job is re-planned onto the other AMR within 2 s, which brings the
/// pallet.
#[tokio::test(flavor = "multi_thread")]
async fn a_killed_amr_mid_order_is_replaced_by_the_other_within_two_seconds() {
    let Some(()) =
        prerequisites("a_killed_amr_mid_order_is_replaced_by_the_other_within_two_seconds")
    else {
        return;
    };
    let _one = ONE_MESH_AT_A_TIME.lock().await;
    let mut f = Factory::start("vda-kill", false);
    f.kb_set("pallet_1", "location", "yumi_cell");
    let bus = f.mesh.bus().await;
    let outcomes = follow_outcomes(&bus).await;

    let mut run = Run::start(&f, "bring_object(object=pallet_1)");
    let (_, ev) = run
        .wait_for("drive to the pallet", Duration::from_secs(30), |v| {
            running(v, None, "move")
        })
        .await;
    let first = ev["robot"].as_str().unwrap().to_string();
    let other = if first == "amr_1" { "amr_2" } else { "amr_1" };
    let cmd = ev["command_id"].as_str().unwrap().to_string();
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert_eq!(
        f.agv(&first).orders(),
        std::slice::from_ref(&cmd),
        "the drive's order reached {first}"
    );
    let killed = Instant::now();
    f.agv_mut(&first).kill9();

    let (failed_at, failed) = run
        .wait_for(
            "the killed AMR's command failing",
            Duration::from_secs(10),
            |v| v["event"] == "node" && v["command_id"] == cmd.as_str() && v["outcome"].is_string(),
        )
        .await;
    assert_eq!(failed["outcome"], "robot_lost", "{failed}");
    // In the vehicle's words: its last will on the connection topic.
    let (_, message) = outcome_of(&outcomes, &cmd, Duration::from_secs(5)).await;
    assert!(message.contains("CONNECTIONBROKEN"), "{message}");
    let (replanned_at, next) = run
        .wait_for("a command of the other AMR", Duration::from_secs(10), |v| {
            v["event"] == "node" && v["robot"] == other && v["state"] == "running"
        })
        .await;
    let fail_after = failed_at - killed;
    let replan = replanned_at.saturating_duration_since(failed_at);
    eprintln!(
        "kill -9 {first} → command failed after {:.2} s → {other} running `{}` {:.2} s later",
        fail_after.as_secs_f64(),
        next["skill"].as_str().unwrap_or(""),
        replan.as_secs_f64()
    );
    assert!(
        fail_after < Duration::from_secs(5),
        "the failure took {fail_after:?}"
    );
    assert!(
        replan < Duration::from_secs(2),
        "re-planning took {replan:?}"
    );

    let ok = run.finish(Duration::from_secs(90)).await;
    assert!(ok, "the re-planned job failed: {:#?}", run.all(|_| true));
    assert_eq!(run.job_state().as_deref(), Some("succeeded"));
    assert!(
        run.says().iter().any(|s| s == "Here is pallet one."),
        "{:?}",
        run.says()
    );
    assert_eq!(f.location("pallet_1"), "workbench");
    assert_eq!(f.location(other), "workbench");
    let commands = run.commands_of(other);
    assert_orders_once(f.agv(other), &commands);
    assert_eq!(f.agv(other).state()["lastNodeId"], "workbench");

    // The killed vehicle is no longer served: `skillmesh robots` leaves it out.
    let robots = f.robots();
    assert!(
        !robots.iter().any(|r| r["robot"] == first.as_str()),
        "{first} still listed: {robots:?}"
    );
    assert!(robots.iter().any(|r| r["robot"] == other));
    bus.close().await;
}

/// The broker crashes and comes back while the AMR picks the pallet: the adapter and the
/// vehicle reconnect, the job completes, and no order reached the vehicle twice.
#[tokio::test(flavor = "multi_thread")]
async fn a_broker_restart_mid_job_completes_without_an_order_sent_twice() {
    let Some(()) = prerequisites("a_broker_restart_mid_job_completes_without_an_order_sent_twice")
    else {
        return;
    };
    let _one = ONE_MESH_AT_A_TIME.lock().await;
    let mut f = Factory::start("vda-broker", true);

    let mut run = Run::start(&f, "bring_object(object=pallet_1)");
    run.wait_for("the pick", Duration::from_secs(30), |v| {
        running(v, Some("amr_1"), "grab")
    })
    .await;
    tokio::time::sleep(Duration::from_millis(800)).await;
    assert_eq!(
        f.agv("amr_1").orders().len(),
        1,
        "the pick's order went out"
    );
    let restarted = Instant::now();
    tokio::task::block_in_place(|| f.broker.restart(Duration::from_millis(1000)));
    eprintln!("broker down for {:.2} s", restarted.elapsed().as_secs_f64());

    let ok = run.finish(Duration::from_secs(90)).await;
    assert!(
        ok,
        "bring_object failed after the broker restart: {:#?}",
        run.all(|_| true)
    );
    assert_eq!(run.job_state().as_deref(), Some("succeeded"));
    assert_eq!(run.plan_robots(), ["amr_1"], "no re-plan was needed");
    let agv = f.agv("amr_1");
    let commands = run.commands_of("amr_1");
    assert_orders_once(agv, &commands);
    assert_eq!(
        agv.orders().len(),
        3,
        "pick, drive, drop: {:?}",
        agv.orders()
    );
    assert!(
        run.all(|v| v["event"] == "node" && v["outcome"].is_string())
            .iter()
            .all(|v| v["outcome"] == "success"),
        "every command succeeded: {:#?}",
        run.all(|v| v["event"] == "node")
    );
    assert_eq!(f.location("pallet_1"), "workbench");
    assert_eq!(f.location("amr_1"), "workbench");
    let log = f.mesh.log("vda5050");
    assert!(
        log.contains("lost the MQTT broker")
            && log.matches("connected to the MQTT broker").count() >= 2,
        "the adapter logged no reconnect:\n{log}"
    );
    eprintln!(
        "job done {:.1} s after the broker restart",
        restarted.elapsed().as_secs_f64()
    );
}

/// `skillmesh up` does not wait for ever for a vehicle that is off: after `--vda-wait` it
/// is ready, names the silent vehicle, and serves it as soon as it reports.
#[tokio::test(flavor = "multi_thread")]
async fn up_names_a_silent_vehicle_and_serves_it_once_it_reports() {
    let Some(()) = prerequisites("up_names_a_silent_vehicle_and_serves_it_once_it_reports") else {
        return;
    };
    let _one = ONE_MESH_AT_A_TIME.lock().await;
    let (mut f, ready) = Factory::start_with("vda-late", false, &["amr_1"], &["--vda-wait", "2"]);
    assert_eq!(
        ready["vda5050"],
        json!({"vehicles": ["amr_1", "amr_2"], "not_served": ["amr_2"]}),
        "{ready}"
    );
    let listed = ready["robots"].as_array().unwrap();
    assert!(
        listed.contains(&json!("amr_1")) && !listed.contains(&json!("amr_2")),
        "{ready}"
    );
    assert!(!f.robots().iter().any(|r| r["robot"] == "amr_2"));

    let (_, serial, at) = FLEET[1];
    let agv = tokio::task::block_in_place(|| Agv::start(&f.broker, serial, at));
    f.agvs.push(("amr_2".into(), agv));
    let t = Instant::now();
    while !f.robots().iter().any(|r| r["robot"] == "amr_2") {
        assert!(
            t.elapsed() < Duration::from_secs(10),
            "amr_2 reported but is not served: {:?}",
            f.robots()
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    eprintln!(
        "amr_2 served {:.2} s after its vehicle started",
        t.elapsed().as_secs_f64()
    );
}
