//! Load: 20 chat sessions at once, each running jobs, on 50 simulated robots; every job
//! ends and none is lost.

use skillmesh_integration_tests::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");
const NAMES: [&str; 20] = [
    "alpha", "bravo", "charlie", "delta", "echo", "foxtrot", "golf", "hotel", "india", "juliett",
    "kilo", "lima", "mike", "november", "oscar", "papa", "quebec", "romeo", "sierra", "tango",
];

/// The MRK4.0 KB plus 43 more robots (50 in all) and 20 more bands to fetch.
fn load_kb(dir: &Path) -> PathBuf {
    let kb = dir.join("kb");
    std::fs::create_dir_all(&kb).unwrap();
    for entry in std::fs::read_dir(repo().join("kb/mrk40"))
        .unwrap()
        .flatten()
    {
        std::fs::copy(entry.path(), kb.join(entry.file_name())).unwrap();
    }
    let mut y = String::from("instances:\n");
    let fleet = [
        ("MobiPick", "mobipick", 13, "workbench"),
        ("MiRToolbox", "mir_toolbox", 10, "storage"),
        ("BaxterMobile", "baxter", 10, "storage"),
        ("MobiPick", "mobipick_s", 10, "shipping"),
    ];
    for (concept, prefix, n, at) in fleet {
        for i in 0..n {
            writeln!(y, "  {prefix}_load_{i}:\n    concepts: [{concept}]\n    properties: {{location: {at}, in_service: true}}").unwrap();
        }
    }
    for name in NAMES {
        writeln!(
            y,
            "  band_{name}:\n    concepts: [LeatherBand]\n    labels: {{en: [{name} band], de: [{name} Armband]}}\n    properties: {{location: storage, weight_g: 25, colour: brown, lug_width_mm: 20, manufacturer: Berger}}"
        )
        .unwrap();
    }
    std::fs::write(kb.join("zz_load.yaml"), y).unwrap();
    kb
}

#[test]
fn twenty_sessions_at_once_on_fifty_robots_all_jobs_end() {
    let dir = scratch("load");
    let kb = load_kb(&dir);
    let check = run_cli(
        Path::new(BIN),
        &["kb", "check", kb.to_str().unwrap(), "--json"],
    );
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    let robots: u64 = serde_json::from_slice::<serde_json::Value>(&check.stdout).unwrap()["robots"]
        .as_u64()
        .unwrap();
    assert_eq!(robots, 50);

    let state = dir.join("state");
    let ep = free_tcp_endpoint();
    let up = std::process::Command::new(BIN)
        .args(["up", "--detach", "--kb", kb.to_str().unwrap(), "--tasks"])
        .arg(repo().join("tasks/mrk40"))
        .args([
            "--listen",
            &ep,
            "--sim-speed",
            "50",
            "--state-dir",
            state.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        up.status.success(),
        "{}",
        String::from_utf8_lossy(&up.stderr)
    );
    let mesh = Mesh {
        bin: PathBuf::from(BIN),
        endpoint: ep,
        state_dir: state,
    };

    let sessions: Vec<_> = NAMES
        .iter()
        .map(|name| {
            let (bin, ep) = (mesh.bin.clone(), mesh.endpoint.clone());
            let name = name.to_string();
            std::thread::spawn(move || {
                let out = chat(
                    &bin,
                    &ep,
                    &format!("load-{name}"),
                    Some("en"),
                    &[&format!("Please bring me the {name} band"), "yes"],
                );
                (name, out)
            })
        })
        .collect();
    let mut failures = Vec::new();
    let mut jobs = std::collections::BTreeSet::new();
    for s in sessions {
        let (name, (events, ok)) = s.join().unwrap();
        let done = events
            .iter()
            .filter(|e| e["type"] == "job" && e["state"] == "succeeded")
            .count();
        for e in events.iter().filter(|e| e["type"] == "job") {
            jobs.insert(e["job_id"].as_str().unwrap_or_default().to_string());
        }
        if !ok || done != 1 {
            let said: Vec<&str> = events
                .iter()
                .filter(|e| e["type"] == "system")
                .filter_map(|e| e["text"].as_str())
                .collect();
            failures.push(format!("{name}: ok={ok} succeeded={done} said={said:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(jobs.len(), 20, "one job per session, none lost");
    // The executor knows every job and each ended.
    let list = mesh.cli_json(&["jobs", "--json"]);
    let ended = list["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|j| j["state"] == "succeeded")
        .count();
    assert_eq!(ended, 20);
    for name in NAMES {
        assert_eq!(
            mesh.kb_location(&format!("band_{name}")),
            "workbench",
            "band_{name}"
        );
    }
}
