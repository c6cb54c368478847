//! Test harness: spawn real `skillmesh` processes on free loopback ports, multicast
//! off, with their logs kept in a per-test folder for post-mortems.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

pub use skillmesh_bus::free_tcp_endpoint;

/// The repository root (for `kb/` and `tasks/`).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("skillmesh-it-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A running child process, killed (SIGKILL) when dropped.
pub struct Proc {
    pub name: String,
    child: Option<Child>,
    pub log: PathBuf,
}

impl Proc {
    /// Starts `bin args...`; stdout and stderr go to `<dir>/<name>.log`.
    pub fn spawn(bin: &Path, name: &str, dir: &Path, args: &[&str]) -> Proc {
        let log = dir.join(format!("{name}.log"));
        let out = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&log)
            .unwrap();
        let child = Command::new(bin)
            .args(args)
            .env("SKILLMESH_LOG", "info,zenoh=warn")
            .env_remove("SKILLMESH_CONNECT")
            .stdin(Stdio::null())
            .stdout(out.try_clone().unwrap())
            .stderr(out)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", bin.display()));
        Proc {
            name: name.to_string(),
            child: Some(child),
            log,
        }
    }

    pub fn pid(&self) -> u32 {
        self.child.as_ref().map(|c| c.id()).unwrap_or(0)
    }

    /// `kill -9`: no chance to flush or say goodbye.
    pub fn kill9(&mut self) {
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }

    /// SIGTERM and wait for a clean exit; returns the exit status code.
    pub fn terminate(&mut self, within: Duration) -> Option<i32> {
        let mut c = self.child.take()?;
        unsafe_kill(c.id(), "TERM");
        let start = std::time::Instant::now();
        while start.elapsed() < within {
            if let Ok(Some(status)) = c.try_wait() {
                return status.code();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = c.kill();
        let _ = c.wait();
        None
    }

    pub fn log_text(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }
}

fn unsafe_kill(pid: u32, signal: &str) {
    let _ = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(pid.to_string())
        .status();
}

impl Drop for Proc {
    fn drop(&mut self) {
        self.kill9();
    }
}

/// Runs `bin args...` to completion (a CLI call) with a deadline. Output is drained while
/// the child runs, so a large `--json` answer cannot fill the pipe and stall it.
pub fn run_cli(bin: &Path, args: &[&str]) -> Output {
    let child = Command::new(bin)
        .args(args)
        .env("SKILLMESH_LOG", "warn")
        .env_remove("SKILLMESH_CONNECT")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(Duration::from_secs(90)) {
        Ok(out) => out.unwrap(),
        Err(_) => {
            unsafe_kill(pid, "KILL");
            panic!("`skillmesh {}` did not finish within 90 s", args.join(" "));
        }
    }
}

/// Runs a CLI call and parses its stdout as JSON, failing with its stderr otherwise.
pub fn cli_json(bin: &Path, args: &[&str]) -> serde_json::Value {
    let out = run_cli(bin, args);
    assert!(
        out.status.success(),
        "`skillmesh {}` failed ({}): {}{}",
        args.join(" "),
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "`skillmesh {}` printed no JSON ({e}): {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// A client session of the test itself on `endpoint`.
pub async fn client(endpoint: &str) -> skillmesh_bus::Bus {
    skillmesh_bus::Bus::open(&skillmesh_bus::BusConfig::client(endpoint))
        .await
        .unwrap()
}

/// Waits until a service named `name` holds its liveliness token.
pub async fn wait_service(bus: &skillmesh_bus::Bus, name: &str, within: Duration) {
    let key = skillmesh_proto::keys::service_alive(name, "*");
    bus.wait_alive(&key, within)
        .await
        .unwrap_or_else(|e| panic!("service {name} did not come up: {e}"));
}

/// A whole mesh started with `skillmesh up --detach` on a free port, in its own state
/// folder; stopped with `skillmesh down` when dropped. Every service is its own process.
pub struct Mesh {
    pub bin: PathBuf,
    pub endpoint: String,
    pub state_dir: PathBuf,
}

impl Mesh {
    /// Starts `scenario` (`mrk40` or `study`) with simulated robots `sim_speed` times
    /// faster than real time, and waits until every service and robot is ready.
    pub fn start(bin: &Path, name: &str, scenario: &str, sim_speed: f64) -> Mesh {
        let state_dir = scratch(name);
        let endpoint = free_tcp_endpoint();
        let out = Command::new(bin)
            .args([
                "up",
                "--detach",
                "--scenario",
                scenario,
                "--listen",
                &endpoint,
                "--sim-speed",
                &sim_speed.to_string(),
            ])
            .arg("--state-dir")
            .arg(&state_dir)
            .current_dir(repo())
            .env_remove("SKILLMESH_CONNECT")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "mesh did not start: {}{}\nlogs in {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr),
            state_dir.join("logs").display()
        );
        Mesh {
            bin: bin.to_path_buf(),
            endpoint,
            state_dir,
        }
    }

    /// Runs a client command against this mesh (`--connect` is added).
    pub fn cli(&self, args: &[&str]) -> Output {
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--connect", &self.endpoint]);
        run_cli(&self.bin, &all)
    }

    /// Runs a client command and parses its JSON output (`--connect` is added).
    pub fn cli_json(&self, args: &[&str]) -> serde_json::Value {
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--connect", &self.endpoint]);
        cli_json(&self.bin, &all)
    }

    /// `skillmesh chat --json --session S` fed with `lines`; returns every JSON line it printed
    /// and whether it exited successfully.
    pub fn chat(
        &self,
        session: &str,
        lang: Option<&str>,
        lines: &[&str],
    ) -> (Vec<serde_json::Value>, bool) {
        chat(&self.bin, &self.endpoint, session, lang, lines)
    }

    /// A client session of the test itself on this mesh.
    pub async fn bus(&self) -> skillmesh_bus::Bus {
        client(&self.endpoint).await
    }

    /// The text of one service's log (for assertions and post-mortems).
    pub fn log(&self, service: &str) -> String {
        std::fs::read_to_string(self.state_dir.join("logs").join(format!("{service}.log")))
            .unwrap_or_default()
    }
}

impl Drop for Mesh {
    fn drop(&mut self) {
        let _ = Command::new(&self.bin)
            .arg("down")
            .arg("--state-dir")
            .arg(&self.state_dir)
            .output();
    }
}

/// `skillmesh chat --json --session S --connect ENDPOINT` fed with `lines`; returns every
/// JSON line it printed and whether it exited successfully.
pub fn chat(
    bin: &Path,
    endpoint: &str,
    session: &str,
    lang: Option<&str>,
    lines: &[&str],
) -> (Vec<serde_json::Value>, bool) {
    use std::io::Write;
    let mut args = vec![
        "chat",
        "--json",
        "--session",
        session,
        "--connect",
        endpoint,
    ];
    if let Some(l) = lang {
        args.extend(["--lang", l]);
    }
    let mut child = Command::new(bin)
        .args(&args)
        .env("SKILLMESH_LOG", "warn")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    {
        let mut stdin = child.stdin.take().unwrap();
        for l in lines {
            writeln!(stdin, "{l}").unwrap();
        }
    }
    let out = child.wait_with_output().unwrap();
    let events = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect();
    (events, out.status.success())
}

/// A property's value in an `InstanceView` as `skillmesh kb show --json` prints it, by its
/// plain name (`location`); `Null` when the instance has no such property.
pub fn property(view: &serde_json::Value, name: &str) -> serde_json::Value {
    view["properties"]
        .as_array()
        .and_then(|ps| ps.iter().find(|p| p["name"] == name))
        .map(|p| p["value"].clone())
        .unwrap_or(serde_json::Value::Null)
}

/// The `location` of an instance view, as text.
pub fn location_of(view: &serde_json::Value) -> String {
    property(view, "location")
        .as_str()
        .unwrap_or_default()
        .to_string()
}

impl Mesh {
    /// Where the KB says instance `id` is.
    pub fn kb_location(&self, id: &str) -> String {
        location_of(&self.cli_json(&["kb", "show", id, "--json"]))
    }

    /// The ids of the instances of `concept` at `place`, as `skillmesh kb find` lists them.
    pub fn instances_at(&self, concept: &str, place: &str) -> Vec<String> {
        let found = self.cli_json(&[
            "kb",
            "find",
            concept,
            "--where",
            &format!("location={place}"),
            "--json",
        ]);
        found
            .as_array()
            .unwrap_or_else(|| panic!("`kb find {concept}` did not list: {found}"))
            .iter()
            .filter_map(|f| f["id"].as_str().map(str::to_string))
            .collect()
    }
}
