//! Graphviz drawing: golden files (regenerate with UPDATE_GOLDEN=1) and, when Graphviz is
//! installed, a check that `dot -Tsvg` accepts the output.
mod common;

use serde_json::json;
use skillmesh_taskmodel::{to_dot, unfold, Completion, Run, RunOptions, Step, TaskLibrary};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn golden(name: &str, got: &str) {
    let path = fixtures().join("golden").join(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, got).unwrap();
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("missing {}; run with UPDATE_GOLDEN=1", path.display()));
    assert_eq!(got, want, "{name} differs from the golden file");
}

fn drawings() -> Vec<(&'static str, String)> {
    let lib = TaskLibrary::load_dir(&fixtures().join("lib")).unwrap();
    let plain = to_dot(lib.get("together").unwrap(), None);
    let task = unfold(&lib, "together").unwrap();
    let a: BTreeMap<_, _> = [
        ("a".to_string(), json!("ball")),
        ("b".to_string(), json!("cube")),
    ]
    .into();
    let b: BTreeMap<_, _> = [("spot".to_string(), json!("dock"))].into();
    let mut run = Run::new(task.clone(), a, b, RunOptions::default()).unwrap();
    run.choose("how", "both_at_once").unwrap();
    let kb = common::FakeKb::default();
    let Step::Robot { actions } = run.step(&kb) else {
        panic!()
    };
    run.complete(actions[0].action_id, Completion::outcome("success"))
        .unwrap();
    let _ = run.step(&kb);
    let state = to_dot(&task, Some(&run));
    vec![("together.dot", plain), ("together_run.dot", state)]
}

#[test]
fn dot_golden() {
    for (name, got) in drawings() {
        golden(name, &got);
    }
}

#[test]
fn dot_shows_types_clusters_and_state() {
    let d = drawings();
    let plain = &d[0].1;
    assert!(plain.contains("subgraph \"cluster_"));
    assert!(plain.contains("shape=hexagon")); // selector
    assert!(plain.contains("shape=parallelogram")); // parallel
    assert!(plain.contains("shape=invtriangle")); // turnover
    assert!(plain.contains("\"how::join\""));
    let state = &d[1].1;
    assert!(
        state.contains(
            "\"o1\" [label=\"o1\\npaint @ spot\", shape=box, style=filled, fillcolor=gray85"
        ),
        "disabled alternative"
    );
    assert!(
        state.contains(
            "\"l1\" [label=\"l1\\npaint @ spot\", shape=box, style=filled, fillcolor=palegreen"
        ),
        "finished"
    );
    assert!(
        state.contains(
            "\"r1\" [label=\"r1\\npaint @ spot\", shape=box, style=filled, fillcolor=gold"
        ),
        "running"
    );
}

#[test]
fn dot_renders_with_graphviz_when_installed() {
    let Ok(_) = std::process::Command::new("dot").arg("-V").output() else {
        eprintln!("graphviz not installed; skipping");
        return;
    };
    let mrk = TaskLibrary::load_dir(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../tasks/mrk40"),
    )
    .unwrap();
    let mut all = drawings();
    all.push((
        "ship_object",
        to_dot(&unfold(&mrk, "ship_object").unwrap(), None),
    ));
    for (name, text) in all {
        use std::io::Write;
        let mut child = std::process::Command::new("dot")
            .arg("-Tsvg")
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(text.as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("<svg"));
    }
}
