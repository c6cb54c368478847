//! Shared by the VDA 5050 tests: the official JSON schemas (from the npm package
//! `vda-5050-cli`), a real Mosquitto on a free loopback port, the third-party virtual
//! AGV of `vda-5050-lib@1.4.0` as a node process, an MQTT observer, and the adapter on a
//! real Zenoh mesh with the `kb/examples/vda5050` KB.
#![allow(dead_code)]

use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

pub const WAIT: Duration = Duration::from_secs(5);

pub fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn js_dir() -> PathBuf {
    crate_dir().join("js")
}

pub fn schema_dir() -> PathBuf {
    js_dir().join("node_modules/vda-5050-cli/schema")
}

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain([PathBuf::from("/usr/sbin"), PathBuf::from("/usr/local/sbin")])
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

pub fn mosquitto_bin() -> Option<PathBuf> {
    on_path("mosquitto")
}

/// What the end-to-end tests need; `None` (the test skips, saying why) only when it is
/// missing and `SKILLMESH_VDA_REQUIRE` is not set — CI sets it, so there they fail.
pub fn prerequisites(what: &str) -> Option<()> {
    let mut missing = Vec::new();
    if mosquitto_bin().is_none() {
        missing.push("`mosquitto` (apt install mosquitto)".to_string());
    }
    if on_path("node").is_none() {
        missing.push("`node`".to_string());
    }
    if !js_dir()
        .join("node_modules/vda-5050-lib/package.json")
        .is_file()
    {
        missing.push(format!(
            "vda-5050-lib in {} (bash .ci/vda5050-deps.sh)",
            js_dir().join("node_modules").display()
        ));
    }
    if !schema_dir().is_dir() {
        missing.push(format!(
            "the VDA 5050 schemas of vda-5050-cli in {} (bash .ci/vda5050-deps.sh)",
            schema_dir().display()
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

// --- schemas ------------------------------------------------------------------------

/// Validators of one protocol version, by message: `order`, `instant-actions`, `state`,
/// `connection`, `factsheet`.
pub struct Schemas {
    pub version: String,
    validators: BTreeMap<String, jsonschema::Validator>,
}

fn read_json(p: &Path) -> Value {
    let text = std::fs::read_to_string(p)
        .unwrap_or_else(|e| panic!("reading schema {}: {e}", p.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("schema {}: {e}", p.display()))
}

impl Schemas {
    /// `dir` is `v2.0` or `v2.1` under the package's `schema/`.
    pub fn load(dir: &str) -> Schemas {
        let base = schema_dir().join(dir);
        let common = read_json(&base.join("common.schema.json"));
        let common_id = common["$id"]
            .as_str()
            .expect("common schema has an $id")
            .to_string();
        let mut validators = BTreeMap::new();
        for name in [
            "order",
            "instant-actions",
            "state",
            "connection",
            "factsheet",
        ] {
            let schema = read_json(&base.join(format!("{name}.schema.json")));
            let v = jsonschema::options()
                .with_draft(jsonschema::Draft::Draft7)
                // `timestamp` is a `date-time`: checked, not just a string.
                .should_validate_formats(true)
                .with_resource(
                    common_id.clone(),
                    jsonschema::Resource::from_contents(common.clone()).unwrap(),
                )
                .build(&schema)
                .unwrap_or_else(|e| panic!("compiling {dir}/{name}: {e}"));
            validators.insert(name.to_string(), v);
        }
        Schemas {
            version: dir.to_string(),
            validators,
        }
    }

    /// Every violation of `msg` against schema `name`, as text.
    pub fn errors(&self, name: &str, msg: &Value) -> Vec<String> {
        self.validators[name]
            .iter_errors(msg)
            .map(|e| format!("{} at {}", e, e.instance_path))
            .collect()
    }

    pub fn assert_valid(&self, name: &str, msg: &Value) {
        let errs = self.errors(name, msg);
        assert!(
            errs.is_empty(),
            "{} {name} message does not validate: {errs:?}\n{msg:#}",
            self.version
        );
    }
}

/// The schema of a message on `topic` (`…/order` → `order`).
pub fn schema_name(topic: &str) -> Option<&'static str> {
    match topic.rsplit('/').next()? {
        "order" => Some("order"),
        "instantActions" => Some("instant-actions"),
        "state" => Some("state"),
        "connection" => Some("connection"),
        "factsheet" => Some("factsheet"),
        _ => None,
    }
}

// --- processes ----------------------------------------------------------------------

pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn wait_port(port: u16, up: bool, within: Duration) {
    let t = Instant::now();
    while t.elapsed() < within {
        let open = std::net::TcpStream::connect(("127.0.0.1", port)).is_ok();
        if open == up {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!(
        "port {port} did not become {}",
        if up { "open" } else { "closed" }
    );
}

/// A Mosquitto broker on a free loopback port, no persistence; killed on drop.
pub struct Broker {
    pub port: u16,
    dir: PathBuf,
    child: Option<Child>,
}

impl Broker {
    pub fn start() -> Broker {
        let port = free_port();
        let dir =
            std::env::temp_dir().join(format!("skillmesh-vda-mosq-{}-{port}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("mosquitto.conf"),
            format!("listener {port} 127.0.0.1\nallow_anonymous true\npersistence false\n"),
        )
        .unwrap();
        let mut b = Broker {
            port,
            dir,
            child: None,
        };
        b.spawn();
        b
    }

    fn spawn(&mut self) {
        let log = std::fs::File::create(self.dir.join("mosquitto.log")).unwrap();
        let child = Command::new(mosquitto_bin().expect("mosquitto"))
            .arg("-c")
            .arg(self.dir.join("mosquitto.conf"))
            .stdout(Stdio::null())
            .stderr(log)
            .spawn()
            .expect("starting mosquitto");
        self.child = Some(child);
        wait_port(self.port, true, WAIT);
    }

    pub fn url(&self) -> String {
        format!("mqtt://127.0.0.1:{}", self.port)
    }

    /// Kills the broker (SIGKILL: a crash, no goodbyes) and starts it again on the same port.
    pub fn restart(&mut self, down_for: Duration) {
        self.kill();
        wait_port(self.port, false, WAIT);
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
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The virtual AGV of vda-5050-lib as a node process; its JSON event lines are collected.
pub struct VirtualAgv {
    pub serial: String,
    child: Child,
    pub events: Arc<Mutex<Vec<Value>>>,
}

impl VirtualAgv {
    /// `at`: (nodeId, x, y) it starts on, map `local`.
    pub fn start(
        broker: &Broker,
        serial: &str,
        at: (&str, f64, f64),
        time_lapse: f64,
    ) -> VirtualAgv {
        Self::start_with(broker, serial, at, time_lapse, json!({}))
    }

    /// `adapter`: more `VirtualAgvAdapterOptions` of vda-5050-lib.
    pub fn start_with(
        broker: &Broker,
        serial: &str,
        at: (&str, f64, f64),
        time_lapse: f64,
        adapter: Value,
    ) -> VirtualAgv {
        Self::start_full(
            broker,
            serial,
            at,
            time_lapse,
            json!({ "adapter": adapter }),
        )
    }

    /// `extra` overrides the script's configuration: `adapter` (more
    /// VirtualAgvAdapterOptions), `factsheet` (what it reports, headerless), `keepAliveS`.
    pub fn start_full(
        broker: &Broker,
        serial: &str,
        at: (&str, f64, f64),
        time_lapse: f64,
        extra: Value,
    ) -> VirtualAgv {
        let mut cfg = json!({
            "brokerUrl": broker.url(),
            "manufacturer": "skillmesh-sim",
            "serialNumber": serial,
            "interfaceName": "uagv",
            "keepAliveS": 1,
            "reconnectMs": 200,
            "publishStateIntervalMs": 500,
            "vehicleSpeed": 2,
            "timeLapse": time_lapse,
            "initialPosition": {"mapId": "local", "x": at.1, "y": at.2, "theta": 0, "lastNodeId": at.0},
        });
        if let Some(o) = extra.as_object() {
            for (k, v) in o {
                cfg[k] = v.clone();
            }
        }
        let mut child = Command::new("node")
            .arg(js_dir().join("virtual_agv.js"))
            .arg(cfg.to_string())
            .current_dir(js_dir())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("starting node");
        let events = Arc::new(Mutex::new(Vec::new()));
        let out = child.stdout.take().unwrap();
        let ev = events.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines() {
                let Ok(line) = line else { break };
                match serde_json::from_str::<Value>(&line) {
                    Ok(v) => ev.lock().unwrap().push(v),
                    Err(_) => eprintln!("virtual AGV: {line}"),
                }
            }
        });
        let agv = VirtualAgv {
            serial: serial.to_string(),
            child,
            events,
        };
        let t = Instant::now();
        while !agv.saw(|e| e["event"] == "started") {
            assert!(
                t.elapsed() < Duration::from_secs(15),
                "virtual AGV {serial} did not start"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        agv
    }

    pub fn saw(&self, f: impl Fn(&Value) -> bool) -> bool {
        self.events.lock().unwrap().iter().any(f)
    }

    /// How many times the vehicle received order `order_id`.
    pub fn orders_received(&self, order_id: &str) -> usize {
        self.events
            .lock()
            .unwrap()
            .iter()
            .filter(|e| e["event"] == "order" && e["orderId"] == order_id)
            .count()
    }

    pub fn instant_actions_received(&self, action_type: &str) -> usize {
        self.events
            .lock()
            .unwrap()
            .iter()
            .filter(|e| {
                e["event"] == "instantActions"
                    && e["actions"]
                        .as_array()
                        .is_some_and(|a| a.iter().any(|t| t == action_type))
            })
            .count()
    }

    /// Sends a signal (`STOP`, `CONT`) with kill(1).
    pub fn signal(&self, sig: &str) {
        let ok = Command::new("kill")
            .arg(format!("-{sig}"))
            .arg(self.child.id().to_string())
            .status()
            .expect("kill(1)")
            .success();
        assert!(ok, "kill -{sig} {}", self.child.id());
    }

    pub fn kill9(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for VirtualAgv {
    fn drop(&mut self) {
        self.kill9();
    }
}

/// Every MQTT message under `uagv/#`, with topic, as JSON (non-JSON kept as a string);
/// resubscribes after a broker restart.
pub struct Observer {
    pub messages: Arc<Mutex<Vec<(String, Value)>>>,
    pub client: rumqttc::AsyncClient,
    task: tokio::task::JoinHandle<()>,
}

impl Observer {
    pub async fn start(broker: &Broker) -> Observer {
        let mut opts = rumqttc::MqttOptions::new(
            format!("observer-{}", uuid::Uuid::new_v4().simple()),
            "127.0.0.1",
            broker.port,
        );
        opts.set_keep_alive(Duration::from_secs(2));
        let (client, mut events) = rumqttc::AsyncClient::new(opts, 64);
        let messages = Arc::new(Mutex::new(Vec::new()));
        let m = messages.clone();
        let c = client.clone();
        let (ready_tx, ready_rx) = tokio::sync::oneshot::channel();
        let mut ready = Some(ready_tx);
        let task = tokio::spawn(async move {
            loop {
                match events.poll().await {
                    Ok(rumqttc::Event::Incoming(rumqttc::Packet::ConnAck(_))) => {
                        let _ = c.try_subscribe("uagv/#", rumqttc::QoS::AtLeastOnce);
                    }
                    Ok(rumqttc::Event::Incoming(rumqttc::Packet::SubAck(_))) => {
                        if let Some(r) = ready.take() {
                            let _ = r.send(());
                        }
                    }
                    Ok(rumqttc::Event::Incoming(rumqttc::Packet::Publish(p))) => {
                        let v = serde_json::from_slice(&p.payload).unwrap_or_else(|_| {
                            Value::String(String::from_utf8_lossy(&p.payload).into_owned())
                        });
                        m.lock().unwrap().push((p.topic.clone(), v));
                    }
                    Ok(_) => {}
                    Err(_) => tokio::time::sleep(Duration::from_millis(50)).await,
                }
            }
        });
        tokio::time::timeout(WAIT, ready_rx).await.unwrap().unwrap();
        Observer {
            messages,
            client,
            task,
        }
    }

    pub fn on(&self, suffix: &str) -> Vec<(String, Value)> {
        self.messages
            .lock()
            .unwrap()
            .iter()
            .filter(|(t, _)| t.ends_with(suffix))
            .cloned()
            .collect()
    }

    /// Publishes raw bytes (malformed and foreign-message tests).
    pub async fn publish(&self, topic: &str, payload: &[u8], retain: bool) {
        self.client
            .publish(topic, rumqttc::QoS::AtLeastOnce, retain, payload.to_vec())
            .await
            .unwrap();
    }

    /// Validates every message the adapter sent (`order`, `instantActions`) against
    /// the schema of its header's version; returns how many there were.
    pub fn assert_sent_messages_validate(&self) -> usize {
        let v20 = Schemas::load("v2.0");
        let v21 = Schemas::load("v2.1");
        let mut n = 0;
        for (topic, msg) in self.messages.lock().unwrap().iter() {
            let name = match schema_name(topic) {
                Some(n @ ("order" | "instant-actions")) => n,
                _ => continue,
            };
            let schemas = if msg["version"]
                .as_str()
                .is_some_and(|v| v.starts_with("2.1"))
            {
                &v21
            } else {
                &v20
            };
            schemas.assert_valid(name, msg);
            n += 1;
        }
        n
    }
}

impl Drop for Observer {
    fn drop(&mut self) {
        self.task.abort();
    }
}

// --- KB and mesh --------------------------------------------------------------------

/// The instance views of `kb/examples/vda5050`, with property overrides per instance.
pub fn kb_views(overrides: &[(&str, &str, Value)]) -> Vec<skillmesh_proto::kb::InstanceView> {
    kb_views_with(overrides, &[])
}

/// … and extra skills (instance, capability, locations).
pub fn kb_views_with(
    overrides: &[(&str, &str, Value)],
    skills: &[(&str, &str, &[&str])],
) -> Vec<skillmesh_proto::kb::InstanceView> {
    let dir = crate_dir().join("../../../kb/examples/vda5050");
    let kb = skillmesh_ontology::load_dir(&dir)
        .unwrap_or_else(|e| panic!("kb/examples/vda5050 does not load: {e:?}"));
    let mut ids: Vec<String> = kb.instance_ids().map(str::to_string).collect();
    ids.sort();
    ids.into_iter()
        .map(|id| {
            let mut v = kb.instance_view(&id).unwrap();
            for (inst, cap, locs) in skills {
                if *inst == id {
                    v.skillset
                        .get_or_insert_with(skillmesh_proto::SkillSet::new)
                        .add(*cap, locs.iter().map(|l| l.to_string()));
                }
            }
            for (inst, prop, val) in overrides {
                if *inst == id {
                    v.properties.retain(|p| p.name != *prop);
                    v.properties.push(skillmesh_proto::kb::ResolvedProperty {
                        name: prop.to_string(),
                        declared_by: None,
                        value_from: skillmesh_proto::kb::ValueOrigin::Instance,
                        value: val.clone(),
                        value_type: skillmesh_proto::kb::ValueType::Any,
                    });
                }
            }
            v
        })
        .collect()
}
