//! Interoperability: an independent client written in Python with `eclipse-zenoh`, using
//! only the published message shapes, reads the KB and follows a job's events on the bus.

use skillmesh_integration_tests::*;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

#[test]
fn a_python_client_reads_the_kb_and_follows_a_job_on_the_bus() {
    let mesh = Mesh::start(Path::new(BIN), "interop", "mrk40", 50.0);
    let mut py = Command::new("python3")
        .arg(repo().join("integration-tests/python/follow_job.py"))
        .args([&mesh.endpoint, "edelgold_b_minus"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("python3");
    let mut lines = BufReader::new(py.stdout.take().unwrap()).lines();
    let mut seen = Vec::new();
    // Wait until the Python client is subscribed.
    for line in lines.by_ref() {
        let v: serde_json::Value = serde_json::from_str(&line.unwrap()).unwrap();
        let ready = v["ready"] == true;
        seen.push(v);
        if ready {
            break;
        }
    }
    assert!(
        seen.iter()
            .any(|v| v["kb_instance"] == "edelgold_b_minus" && v["v"] == 1),
        "python read the KB: {seen:?}"
    );
    let out = mesh.cli(&["run", "bring_object(object=edelgold_b_minus)", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    for line in lines {
        seen.push(serde_json::from_str(&line.unwrap()).unwrap());
    }
    assert!(
        py.wait().unwrap().success(),
        "python client ended badly: {seen:?}"
    );
    let events: Vec<&serde_json::Value> = seen.iter().filter_map(|v| v.get("event")).collect();
    assert!(
        events
            .iter()
            .any(|e| e["event"] == "node" && e["state"] == "running"),
        "{events:?}"
    );
    assert!(
        events
            .iter()
            .any(|e| e["event"] == "job" && e["state"] == "succeeded"),
        "{events:?}"
    );
    assert!(
        events.iter().all(|e| e["v"] == 1),
        "every event carries the schema version"
    );
}
