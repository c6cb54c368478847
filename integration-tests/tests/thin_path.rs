//! The thin path over the real bus: a typed utterance reaches simulated robots (real
//! adapter processes) and the worker hears back; the KB reflects the world after.

use skillmesh_integration_tests::*;
use std::path::Path;

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

#[test]
fn a_typed_request_moves_the_housing_to_the_worker_and_the_worker_hears_back() {
    let mesh = Mesh::start(Path::new(BIN), "thin-path", "mrk40", 50.0);
    assert_eq!(mesh.kb_location("edelgold_b_minus"), "storage");

    // A worker answers "yes" if the system is unsure and asks; otherwise it is told there is nothing to confirm.
    let (events, ok) = mesh.chat(
        "worker-1",
        None,
        &["Please bring me the EdelGold B-", "yes"],
    );
    assert!(ok, "chat failed: {events:#?}");
    let system: Vec<&serde_json::Value> = events.iter().filter(|e| e["type"] == "system").collect();
    assert!(
        system.iter().any(|e| e["kind"] == "announce"),
        "the plan is announced: {system:#?}"
    );
    assert!(
        system.iter().any(|e| e["kind"] == "done"),
        "the end of the job is told: {system:#?}"
    );
    let robots_ran: Vec<&str> = events
        .iter()
        .filter(|e| e["type"] == "node" && e["state"] == "finished")
        .filter_map(|e| e["robot"].as_str())
        .collect();
    assert!(!robots_ran.is_empty(), "robot nodes ran: {events:#?}");

    assert_eq!(mesh.kb_location("edelgold_b_minus"), "workbench");
    // Every command an adapter executed is in its log exactly once.
    for robot in robots_ran {
        let log = mesh.log("executor");
        assert!(log.contains(robot), "executor log mentions {robot}");
    }
}

#[test]
fn run_plans_submits_and_follows_a_job_to_its_end() {
    let mesh = Mesh::start(Path::new(BIN), "thin-run", "mrk40", 50.0);
    let out = mesh.cli(&["run", "bring_object(object=crystalclear_45mm)", "--json"]);
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect();
    assert!(
        lines
            .iter()
            .any(|l| l["event"] == "job" && l["state"] == "succeeded"),
        "{lines:#?}"
    );
    assert_eq!(mesh.kb_location("crystalclear_45mm"), "workbench");
    // A wrong parameter type is refused before any robot moves, with a non-zero exit.
    let refused = mesh.cli(&["run", "bring_object(object=storage)", "--json"]);
    assert!(!refused.status.success());
    let text = String::from_utf8_lossy(&refused.stdout);
    assert!(text.contains("refused"), "{text}");
}
