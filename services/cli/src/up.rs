//! `skillmesh up` / `down`: the whole mesh on one host, every service its own process,
//! on an embedded router (no zenohd needed), supervised with restart and back-off.

use crate::args::{init_logging, shutdown_signal};
use clap::Args;
use skillmesh_bus::{Bus, BusConfig};
use skillmesh_proto::keys;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{ExitCode, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;
use tokio::process::{Child, Command};

#[derive(Args, Clone, Debug)]
pub struct UpArgs {
    /// Which scenario's KB and tasks to use by default.
    #[arg(long, default_value = "mrk40")]
    pub scenario: String,
    /// Knowledge-base folder (default kb/<scenario>).
    #[arg(long)]
    pub kb: Option<PathBuf>,
    /// Task folder (default tasks/<scenario>).
    #[arg(long)]
    pub tasks: Option<PathBuf>,
    /// Where the embedded router listens; services and clients connect here.
    #[arg(long, default_value = "tcp/127.0.0.1:7447")]
    pub listen: String,
    /// Journals, logs and the pid file of this mesh.
    #[arg(long, default_value = "state")]
    pub state_dir: PathBuf,
    /// Simulated robots run this many times faster than real time (0 = no waiting).
    #[arg(long, default_value_t = 1.0)]
    pub sim_speed: f64,
    /// Return once the mesh is ready; `skillmesh down` stops it.
    #[arg(long)]
    pub detach: bool,
    /// Without --detach: supervise only, do not open the chat console.
    #[arg(long)]
    pub no_chat: bool,
    /// Print one JSON object for the ready line.
    #[arg(long)]
    pub json: bool,
    /// Config of the VDA 5050 adapter (a VdaConfig, JSON), started when the KB has robots
    /// of its `robot_type` (default `Vda5050Vehicle`).
    #[arg(long)]
    pub vda_config: Option<PathBuf>,
    /// The MQTT broker of the KB's VDA 5050 vehicles (`mqtt://host:port`) that name no
    /// `vda_broker`; wins over the config's `broker`.
    #[arg(long, env = "SKILLMESH_VDA_BROKER")]
    pub vda_broker: Option<String>,
    /// How long readiness waits for the VDA 5050 vehicles to report (s) once everything
    /// else is up; a vehicle still silent then is named, and served when it reports.
    #[arg(long, default_value_t = 15.0)]
    pub vda_wait: f64,
    /// Where the dashboard listens (a free port is taken when this one is in use; the ready
    /// line names the URL).
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub dashboard_http: String,
    /// Start no dashboard.
    #[arg(long)]
    pub no_dashboard: bool,
}

#[derive(Args, Clone, Debug)]
pub struct DownArgs {
    #[arg(long, default_value = "state")]
    pub state_dir: PathBuf,
}

/// A folder given relative to the working directory, else relative to the repository
/// the binary was built from (so `skillmesh up` works from anywhere in a checkout).
fn resolve(path: &Path) -> PathBuf {
    if path.exists() || path.is_absolute() {
        return path.to_path_buf();
    }
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path);
    if repo.exists() {
        repo
    } else {
        path.to_path_buf()
    }
}

/// One supervised service process.
#[derive(Clone, Debug)]
struct ServiceSpec {
    name: String,
    args: Vec<String>,
}

/// The name (log file, `SKILLMESH_INSTANCE`) of the VDA 5050 adapter process.
const VDA_SERVICE: &str = "vda5050";

/// What the mesh consists of for this KB: the services, one simulated adapter process
/// per robot type, and the VDA 5050 adapter when the KB has VDA 5050 vehicles.
fn plan_services(
    a: &UpArgs,
    kb_dir: &Path,
    tasks_dir: &Path,
    robot_types: &[String],
    vda: bool,
) -> Vec<ServiceSpec> {
    let state = a.state_dir.display().to_string();
    let s = |name: &str, args: &[&str]| ServiceSpec {
        name: name.to_string(),
        args: args.iter().map(|s| s.to_string()).collect(),
    };
    let kb = kb_dir.display().to_string();
    let tasks = tasks_dir.display().to_string();
    let mut out = vec![
        s(
            "kb",
            &[
                "service",
                "kb",
                "--kb",
                &kb,
                "--state-dir",
                &format!("{state}/kb"),
            ],
        ),
        s("nlu", &["service", "nlu", "--tasks", &tasks]),
        s("dialogue", &["service", "dialogue", "--tasks", &tasks]),
        s("planner", &["service", "planner", "--tasks", &tasks]),
        s(
            "executor",
            &[
                "service",
                "executor",
                "--state-dir",
                &format!("{state}/executor"),
            ],
        ),
    ];
    if !a.no_dashboard {
        out.push(s(
            "dashboard",
            &[
                "service",
                "dashboard",
                "--tasks",
                &tasks,
                "--listen-http",
                &a.dashboard_http,
                "--any-free-port",
            ],
        ));
    }
    // Speech input where the offline recognizer is installed (Debian pocketsphinx-en-us).
    if skillmesh_voice_service::ModelPaths::en_us().check().is_ok() {
        out.push(s("voice", &["service", "voice"]));
    }
    for t in robot_types {
        out.push(ServiceSpec {
            name: format!("sim-{t}"),
            args: [
                "service",
                "sim-robot",
                "--type",
                t,
                "--sim-speed",
                &a.sim_speed.to_string(),
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        });
    }
    if vda {
        let mut args = vec!["service".to_string(), VDA_SERVICE.to_string()];
        if let Some(c) = &a.vda_config {
            args.extend(["--config".into(), resolve(c).display().to_string()]);
        }
        if let Some(b) = &a.vda_broker {
            args.extend(["--broker".into(), b.clone()]);
        }
        out.push(ServiceSpec {
            name: VDA_SERVICE.into(),
            args,
        });
    }
    out
}

/// The robots of the KB the VDA 5050 adapter serves (instances of its robot type,
/// transitively), and the liveliness key of the adapter process.
fn vda_robots(
    a: &UpArgs,
    kb: &skillmesh_ontology::KnowledgeBase,
) -> anyhow::Result<(String, Vec<String>)> {
    let file = a.vda_config.as_deref().map(resolve);
    let cfg = crate::service_cmd::vda_config(file.as_deref(), a.vda_broker.as_deref(), None)?;
    // The adapter names itself by the config's `instance`, else by the name the
    // supervisor gives it (`SKILLMESH_INSTANCE`).
    let instance = match &file {
        Some(f) => skillmesh_vda5050::VdaConfig::load(f)?.instance,
        None => None,
    }
    .unwrap_or_else(|| VDA_SERVICE.to_string());
    let robots = kb
        .instances_of(&cfg.robot_type)
        .into_iter()
        .filter(|r| kb.isa(r, skillmesh_ontology::builtin::ROBOT))
        .collect();
    Ok((keys::adapter_alive(&cfg.robot_type, &instance), robots))
}

/// Robot types (the concept each robot instance is declared with) and their robots.
fn robot_types(kb: &skillmesh_ontology::KnowledgeBase) -> BTreeMap<String, Vec<String>> {
    let mut types: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for r in kb.robots() {
        if let Some(inst) = kb.instance(&r) {
            if let Some(c) = inst.concepts.first() {
                types.entry(c.clone()).or_default().push(r.clone());
            }
        }
    }
    types
}

/// VDA 5050 vehicles are driven by the VDA 5050 adapter, every other robot by the
/// simulated adapter of its type: (simulated robot types and their robots, the VDA 5050
/// adapter's liveliness key, the vehicles).
#[allow(clippy::type_complexity)]
fn split_robots(
    a: &UpArgs,
    kb: &skillmesh_ontology::KnowledgeBase,
) -> anyhow::Result<(BTreeMap<String, Vec<String>>, String, Vec<String>)> {
    let (vda_token, vehicles) = vda_robots(a, kb)?;
    let mut types = robot_types(kb);
    for rs in types.values_mut() {
        rs.retain(|r| !vehicles.contains(r));
    }
    types.retain(|_, rs| !rs.is_empty());
    Ok((types, vda_token, vehicles))
}

struct Supervisor {
    bin: PathBuf,
    endpoint: String,
    log_dir: PathBuf,
    stopping: Arc<AtomicBool>,
}

impl Supervisor {
    fn spawn(&self, spec: &ServiceSpec) -> std::io::Result<Child> {
        let log = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(self.log_dir.join(format!("{}.log", spec.name)))?;
        Command::new(&self.bin)
            .args(&spec.args)
            .arg("--connect")
            .arg(&self.endpoint)
            .env("SKILLMESH_INSTANCE", &spec.name)
            .stdin(Stdio::null())
            .stdout(log.try_clone()?)
            .stderr(log)
            .kill_on_drop(true)
            .spawn()
    }

    /// Keeps one service running: restarts it with back-off when it exits.
    async fn supervise(
        self: Arc<Self>,
        spec: ServiceSpec,
        mut stop: tokio::sync::watch::Receiver<bool>,
    ) {
        let mut backoff = Duration::from_millis(250);
        loop {
            let started = tokio::time::Instant::now();
            let mut child = match self.spawn(&spec) {
                Ok(c) => c,
                Err(e) => {
                    tracing::error!(service = %spec.name, "cannot start: {e}");
                    return;
                }
            };
            let pid = child.id().unwrap_or(0);
            tracing::debug!(service = %spec.name, pid, "started");
            tokio::select! {
                status = child.wait() => {
                    if self.stopping.load(Ordering::SeqCst) { return; }
                    if started.elapsed() > Duration::from_secs(30) { backoff = Duration::from_millis(250); }
                    tracing::warn!(service = %spec.name, pid, status = ?status.ok(), "service exited; restarting in {} ms", backoff.as_millis());
                    tokio::time::sleep(backoff).await;
                    backoff = (backoff * 2).min(Duration::from_secs(10));
                }
                _ = stop.changed() => {
                    terminate(&mut child, &spec.name).await;
                    return;
                }
            }
        }
    }
}

/// SIGTERM, then SIGKILL after a grace period.
async fn terminate(child: &mut Child, name: &str) {
    if let Some(pid) = child.id() {
        let _ = std::process::Command::new("kill")
            .arg("-TERM")
            .arg(pid.to_string())
            .status();
        if tokio::time::timeout(Duration::from_secs(5), child.wait())
            .await
            .is_err()
        {
            tracing::warn!(service = name, "did not stop within 5 s; killing");
            let _ = child.kill().await;
        }
    }
}

pub async fn up(a: UpArgs) -> anyhow::Result<ExitCode> {
    init_logging();
    let kb_dir = resolve(
        a.kb.as_deref()
            .unwrap_or(Path::new(&format!("kb/{}", a.scenario))),
    );
    let tasks_dir = resolve(
        a.tasks
            .as_deref()
            .unwrap_or(Path::new(&format!("tasks/{}", a.scenario))),
    );
    let kb = skillmesh_ontology::fs::load_dir(&kb_dir).map_err(|errs| {
        anyhow::anyhow!(
            "{} does not load:\n  {}",
            kb_dir.display(),
            errs.iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("\n  ")
        )
    })?;
    let (types, vda_token, vehicles) = split_robots(&a, &kb)?;
    std::fs::create_dir_all(a.state_dir.join("logs"))?;

    if a.detach {
        return detach(&a).await;
    }
    let pid_file = a.state_dir.join("mesh.pid");
    std::fs::write(&pid_file, std::process::id().to_string())?;

    let router = Bus::open(&BusConfig::router(&a.listen)).await?;
    let stopping = Arc::new(AtomicBool::new(false));
    let sup = Arc::new(Supervisor {
        bin: std::env::current_exe()?,
        endpoint: a.listen.clone(),
        log_dir: a.state_dir.join("logs"),
        stopping: stopping.clone(),
    });
    let specs = plan_services(
        &a,
        &kb_dir,
        &tasks_dir,
        &types.keys().cloned().collect::<Vec<_>>(),
        !vehicles.is_empty(),
    );
    let (stop_tx, stop_rx) = tokio::sync::watch::channel(false);
    let mut handles = Vec::new();
    for spec in &specs {
        handles.push(tokio::spawn(
            sup.clone().supervise(spec.clone(), stop_rx.clone()),
        ));
    }

    // Ready once every service, every simulated robot and the VDA 5050 adapter hold their
    // liveliness tokens; then the VDA 5050 vehicles get `--vda-wait` to report (each is
    // served only while its vehicle is healthy, which is the vehicle's business).
    let mut robots: Vec<String> = types.values().flatten().cloned().collect();
    let services: Vec<String> = specs
        .iter()
        .filter(|s| !s.name.starts_with("sim-") && s.name != VDA_SERVICE)
        .map(|s| s.name.clone())
        .collect();
    let adapters: Vec<String> = if vehicles.is_empty() {
        Vec::new()
    } else {
        vec![vda_token]
    };
    let mut ready = wait_ready(
        &router,
        &services,
        &robots,
        &adapters,
        Duration::from_secs(120),
    )
    .await;
    let mut not_served: Vec<String> = Vec::new();
    if ready.is_ok() && !vehicles.is_empty() {
        let wait = Duration::from_secs_f64(a.vda_wait.max(0.0));
        if wait_ready(&router, &[], &vehicles, &[], wait)
            .await
            .is_err()
        {
            let alive = router
                .alive(keys::ROBOT_ALIVE_ANY, Duration::from_millis(300))
                .await
                .unwrap_or_default();
            not_served = vehicles
                .iter()
                .filter(|v| !alive.contains(&keys::robot_alive(v)))
                .cloned()
                .collect();
        }
        robots.extend(vehicles.iter().filter(|v| !not_served.contains(v)).cloned());
    }
    if ready.is_ok() && !adapters.is_empty() {
        // The adapter process must still be there (a bad config ends it).
        ready = wait_ready(&router, &[], &[], &adapters, Duration::from_secs(2)).await;
    }
    match &ready {
        Ok(()) => {
            let dashboard = dashboard_url(&router).await;
            let line = serde_json::json!({
                "ready": true, "endpoint": a.listen, "scenario": a.scenario,
                "services": services, "robots": robots, "dashboard": dashboard,
                "vda5050": if vehicles.is_empty() { serde_json::Value::Null } else {
                    serde_json::json!({"vehicles": vehicles, "not_served": not_served})
                },
                "state_dir": a.state_dir.display().to_string(),
            });
            if a.json {
                println!("{line}");
            } else {
                println!(
                    "skillmesh ready on {}: {} services, {} robots ({}); logs in {}",
                    a.listen,
                    services.len(),
                    robots.len(),
                    a.scenario,
                    a.state_dir.join("logs").display()
                );
                if let Some(url) = &dashboard {
                    println!("dashboard: {url}");
                }
            }
            if !not_served.is_empty() {
                eprintln!(
                    "skillmesh: VDA 5050 vehicles not served yet (no healthy state within {} s): {}; see {}",
                    a.vda_wait,
                    not_served.join(", "),
                    a.state_dir.join("logs").join(format!("{VDA_SERVICE}.log")).display()
                );
            }
            let _ = std::fs::write(a.state_dir.join("mesh.ready"), line.to_string());
        }
        Err(missing) => eprintln!(
            "skillmesh: not everything came up: {missing}; see {}",
            a.state_dir.join("logs").display()
        ),
    }

    if a.no_chat || ready.is_err() {
        shutdown_signal().await;
    } else {
        // The worker's console in the foreground; leaving it (Ctrl-D) or Ctrl-C stops the mesh.
        let chat = crate::chat_cmd::ChatArgs {
            session: None,
            lang: None,
            at: "workbench".into(),
            json: false,
            job_timeout: 600,
            wav: vec![],
            speak: false,
            voice: false,
            client: crate::args::ClientArgs {
                connect: a.listen.clone(),
                zenoh_config: None,
            },
        };
        tokio::select! {
            r = crate::chat_cmd::run(chat) => {
                if let Err(e) = r {
                    eprintln!("skillmesh: chat ended: {e:#}");
                }
            }
            _ = shutdown_signal() => {}
        }
    }
    eprintln!("skillmesh: stopping");
    stopping.store(true, Ordering::SeqCst);
    let _ = stop_tx.send(true);
    for h in handles {
        let _ = h.await;
    }
    let _ = std::fs::remove_file(&pid_file);
    let _ = std::fs::remove_file(a.state_dir.join("mesh.ready"));
    router.close().await;
    Ok(if ready.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Waits until every service, robot and adapter process (full liveliness keys) holds
/// its token; `Err("missing after N s: a, b")` names the missing ones.
/// The dashboard's URL from its service info (it may have taken a free port).
async fn dashboard_url(bus: &Bus) -> Option<String> {
    let info: skillmesh_proto::service::ServiceInfo = bus
        .query(
            &keys::service_info("dashboard", "*"),
            &skillmesh_proto::Empty {},
            Duration::from_secs(5),
        )
        .await
        .ok()?;
    info.details.get("url")?.as_str().map(str::to_string)
}

async fn wait_ready(
    bus: &Bus,
    services: &[String],
    robots: &[String],
    adapters: &[String],
    within: Duration,
) -> Result<(), String> {
    let start = tokio::time::Instant::now();
    loop {
        let alive = bus
            .alive("skillmesh/**", Duration::from_millis(300))
            .await
            .unwrap_or_default();
        let missing: Vec<String> = services
            .iter()
            .filter(|s| {
                !alive
                    .iter()
                    .any(|k| k.starts_with(&format!("skillmesh/service/{s}/")))
            })
            .cloned()
            .chain(
                robots
                    .iter()
                    .filter(|r| !alive.contains(&keys::robot_alive(r)))
                    .cloned(),
            )
            .chain(adapters.iter().filter(|k| !alive.contains(*k)).cloned())
            .collect();
        if missing.is_empty() {
            return Ok(());
        }
        if start.elapsed() > within {
            return Err(format!(
                "missing after {:.0} s: {}",
                within.as_secs_f64(),
                missing.join(", ")
            ));
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// Starts the supervisor in the background and returns once it says ready.
async fn detach(a: &UpArgs) -> anyhow::Result<ExitCode> {
    use std::os::unix::process::CommandExt;
    let ready_file = a.state_dir.join("mesh.ready");
    let _ = std::fs::remove_file(&ready_file);
    let mut args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|x| x != "--detach")
        .collect();
    args.push("--no-chat".into());
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(a.state_dir.join("logs/launcher.log"))?;
    let mut child = std::process::Command::new(std::env::current_exe()?)
        .args(&args)
        .stdin(Stdio::null())
        .stdout(log.try_clone()?)
        .stderr(log)
        .process_group(0)
        .spawn()?;
    let start = std::time::Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(&ready_file) {
            if a.json {
                println!("{text}");
            } else {
                println!(
                    "skillmesh ready on {} (pid {}); stop it with `skillmesh down --state-dir {}`",
                    a.listen,
                    child.id(),
                    a.state_dir.display()
                );
                let ready: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
                if let Some(url) = ready["dashboard"].as_str() {
                    println!("dashboard: {url}");
                }
            }
            return Ok(ExitCode::SUCCESS);
        }
        if let Some(status) = child.try_wait()? {
            anyhow::bail!(
                "the mesh exited before it was ready ({status}); see {}",
                a.state_dir.join("logs/launcher.log").display()
            );
        }
        if start.elapsed() > Duration::from_secs(150) {
            anyhow::bail!(
                "the mesh was not ready within 150 s; see {}",
                a.state_dir.join("logs").display()
            );
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

pub async fn down(a: DownArgs) -> anyhow::Result<ExitCode> {
    let pid_file = a.state_dir.join("mesh.pid");
    let pid = std::fs::read_to_string(&pid_file).map_err(|_| {
        anyhow::anyhow!(
            "no mesh is running with state dir {} (no {})",
            a.state_dir.display(),
            pid_file.display()
        )
    })?;
    let pid = pid.trim().to_string();
    let _ = std::process::Command::new("kill")
        .arg("-TERM")
        .arg(&pid)
        .status();
    let start = std::time::Instant::now();
    while Path::new(&format!("/proc/{pid}")).exists() && start.elapsed() < Duration::from_secs(15) {
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    if Path::new(&format!("/proc/{pid}")).exists() {
        let _ = std::process::Command::new("kill")
            .arg("-KILL")
            .arg(&pid)
            .status();
    }
    let _ = std::fs::remove_file(&pid_file);
    println!("skillmesh stopped (pid {pid})");
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        up: UpArgs,
    }

    fn args(extra: &[&str]) -> UpArgs {
        Cli::parse_from(std::iter::once("up").chain(extra.iter().copied())).up
    }

    fn kb(dir: &str) -> skillmesh_ontology::KnowledgeBase {
        skillmesh_ontology::fs::load_dir(resolve(Path::new(dir))).unwrap()
    }

    fn specs(a: &UpArgs, kb: &skillmesh_ontology::KnowledgeBase) -> Vec<ServiceSpec> {
        let (types, _, vehicles) = split_robots(a, kb).unwrap();
        plan_services(
            a,
            Path::new("kb"),
            Path::new("tasks"),
            &types.keys().cloned().collect::<Vec<_>>(),
            !vehicles.is_empty(),
        )
    }

    #[test]
    fn vda_vehicles_get_the_vda_adapter_and_no_simulated_one() {
        let a = args(&["--vda-broker", "mqtt://10.0.0.5:1884"]);
        let kb = kb("kb/examples/vda5050-mrk40");
        let (types, vda_token, vehicles) = split_robots(&a, &kb).unwrap();
        assert_eq!(vda_token, "skillmesh/adapter/Vda5050Vehicle/vda5050");
        assert_eq!(vehicles, ["amr_1", "amr_2"]);
        assert!(!types.contains_key("VirtualAgv"), "{types:?}");
        assert!(types.contains_key("MobiPick"), "{types:?}");
        let all = specs(&a, &kb);
        let vda: Vec<&ServiceSpec> = all.iter().filter(|s| s.name == VDA_SERVICE).collect();
        assert_eq!(vda.len(), 1);
        assert_eq!(
            vda[0].args,
            ["service", "vda5050", "--broker", "mqtt://10.0.0.5:1884"]
        );
        assert!(!all.iter().any(|s| s.name == "sim-VirtualAgv"));
    }

    #[test]
    fn readiness_waits_for_the_adapter_by_the_configs_instance_name() {
        let dir = std::env::temp_dir().join(format!("skillmesh-up-vda-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("vda5050.json");
        std::fs::write(
            &file,
            r#"{"broker": "mqtt://fleet:1883", "instance": "hall-2"}"#,
        )
        .unwrap();
        let a = args(&["--vda-config", file.to_str().unwrap()]);
        let kb = kb("kb/examples/vda5050-mrk40");
        let (_, token, _) = split_robots(&a, &kb).unwrap();
        assert_eq!(token, "skillmesh/adapter/Vda5050Vehicle/hall-2");
        let vda = specs(&a, &kb)
            .into_iter()
            .find(|s| s.name == VDA_SERVICE)
            .unwrap();
        assert_eq!(
            vda.args,
            ["service", "vda5050", "--config", file.to_str().unwrap()]
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_kb_without_vehicles_starts_no_vda_adapter() {
        let a = args(&[]);
        let kb = kb("kb/mrk40");
        assert!(split_robots(&a, &kb).unwrap().2.is_empty());
        assert!(!specs(&a, &kb).iter().any(|s| s.name == VDA_SERVICE));
    }

    #[test]
    fn a_bad_vda_broker_or_config_is_refused_before_anything_starts() {
        let kb = kb("kb/examples/vda5050-mrk40");
        let e = split_robots(&args(&["--vda-broker", "ws://x"]), &kb).unwrap_err();
        assert!(e.to_string().contains("broker"), "{e}");
        let e = split_robots(&args(&["--vda-config", "/nonexistent/vda.json"]), &kb).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/vda.json"), "{e}");
    }
}
