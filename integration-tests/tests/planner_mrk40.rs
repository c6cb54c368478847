//! The planner over the bus with the simulated adapters running (thesis §7.4, DESIGN.md §5):
//! `skillmesh plan 'inspect_object(object=edelgold_b_minus)'` yields the move variants per
//! call multiplied, exactly the six candidate collections for the single-robot legs, the
//! drone's rejection by its own check, a chosen plan with its cost; the cooperative variant
//! without MobiPick; refusals for a wrong type, an object elsewhere and an impossible task;
//! default search and exhaustive agree.

use serde_json::Value;
use skillmesh_integration_tests::*;
use std::collections::BTreeSet;
use std::path::Path;
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");
const INSPECT: &str = "inspect_object(object=edelgold_b_minus)";
/// One mesh at a time: the machine is small.
static ONE_MESH: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// `plan CALL --json` (plan or refusal) and whether it succeeded.
fn plan(mesh: &Mesh, call: &str, extra: &[&str]) -> (Value, bool) {
    let mut args = vec!["plan", call, "--json"];
    args.extend(extra);
    let out = mesh.cli(&args);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "`plan {call}` printed no JSON ({e}): {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (v, out.status.success())
}

/// Plans until `accept` holds (the planner's KB mirror follows `kb set` shortly after).
fn plan_until(mesh: &Mesh, call: &str, accept: impl Fn(&Value, bool) -> bool) -> (Value, bool) {
    let start = Instant::now();
    loop {
        let (v, ok) = plan(mesh, call, &[]);
        if accept(&v, ok) || start.elapsed() > Duration::from_secs(30) {
            return (v, ok);
        }
        std::thread::sleep(Duration::from_millis(300));
    }
}

fn kb_set(mesh: &Mesh, id: &str, key: &str, value: &str) {
    mesh.cli_json(&["kb", "set", id, key, value, "--json"]);
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

fn robots(plan: &Value) -> Vec<String> {
    strings(&plan["chosen"]["robots"])
}

#[test]
fn section_7_4_inspect_edelgold_over_the_bus() {
    let _one = ONE_MESH.lock().unwrap_or_else(|e| e.into_inner());
    let mesh = Mesh::start(Path::new(BIN), "planner-mrk40", "mrk40", 50.0);
    let (p, ok) = plan(&mesh, INSPECT, &[]);
    assert!(ok, "{p:#}");

    // Combinations: 5 ways to move per call × 2 calls, location_B symbolic.
    let reqs = p["requirements"].as_array().unwrap();
    assert_eq!(reqs.len(), 25, "{:#}", p["explanation"]);
    for r in reqs {
        let c = r["choices"].as_object().unwrap();
        assert!(
            c.contains_key("bring/how") && c.contains_key("back/how"),
            "{r:#}"
        );
        assert!(
            c.keys().any(|k| k.starts_with("turnover ")),
            "turnovers are labelled: {r:#}"
        );
    }
    let explanation = strings(&p["explanation"]).join("\n");
    assert!(
        explanation.contains("25 task-requirement combination(s) = 5 × 5"),
        "{explanation}"
    );
    assert!(
        explanation.contains("location_B ∈ {kuka_cell, yumi_cell}"),
        "{explanation}"
    );

    // The combination with one robot per transport leg: exactly the six collections.
    let single = reqs
        .iter()
        .find(|r| {
            r["choices"]["bring/how"] == "single_robot"
                && r["choices"]["back/how"] == "single_robot"
        })
        .expect("single-robot legs");
    let label = single["label"].as_str().unwrap();
    let set = p["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| label.starts_with(&format!("{} ", c["combination"].as_str().unwrap())))
        .unwrap();
    let got: BTreeSet<BTreeSet<String>> = set["collections"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| strings(c).into_iter().collect())
        .collect();
    let want: BTreeSet<BTreeSet<String>> = [
        &["mobipick_1", "yumi_1"][..],
        &["mobipick_1", "kuka_1"],
        &["mavic_1", "kuka_1"],
        &["mavic_1", "yumi_1"],
        &["mobipick_1", "mavic_1", "kuka_1"],
        &["mobipick_1", "mavic_1", "yumi_1"],
    ]
    .iter()
    .map(|c| c.iter().map(|s| s.to_string()).collect())
    .collect();
    assert_eq!(got, want);

    // The drone's own adapter refuses the heavy housing.
    let drone: Vec<&Value> = p["rejected"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| {
            r["stage"] == "check"
                && r["combination"]
                    .as_str()
                    .unwrap()
                    .split(' ')
                    .any(|id| label.starts_with(&format!("{id} ")))
        })
        .collect();
    assert_eq!(drone.len(), 4, "{drone:#?}");
    for r in &drone {
        assert!(strings(&r["candidate"]).contains(&"mavic_1".to_string()));
        let reason = r["reason"].as_str().unwrap();
        assert!(
            reason.contains("mavic_1") && reason.contains("180 g"),
            "{reason}"
        );
    }

    // The chosen plan: robots on every robot node, location_B bound, cost = Σ runtime × value.
    let chosen = &p["chosen"];
    assert!(!robots(&p).contains(&"mavic_1".to_string()));
    let inspector = chosen["assignment"]["inspect"].as_str().unwrap();
    let place = chosen["bindings"]["location_B"].as_str().unwrap();
    assert_eq!(
        place,
        if inspector == "yumi_1" {
            "yumi_cell"
        } else {
            "kuka_cell"
        }
    );
    for a in p["actions"].as_array().unwrap() {
        assert_eq!(
            chosen["assignment"][a["node_id"].as_str().unwrap()],
            a["robot"]
        );
    }
    let parts: f64 = chosen["cost"]["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let c = r["cost"].as_f64().unwrap();
            let expect = r["runtime_s"].as_f64().unwrap() * r["value"].as_f64().unwrap();
            assert!((c - expect).abs() < 1e-6, "{r:#}");
            c
        })
        .sum();
    let total = chosen["cost"]["total"].as_f64().unwrap();
    assert!(total > 0.0 && (parts - total).abs() < 1e-6);

    // --explain tells the stages in words.
    let out = mesh.cli(&["plan", INSPECT, "--explain"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for stage in [
        "initialize:",
        "simulate:",
        "requirements:",
        "match:",
        "check:",
        "assign:",
        "rejected",
    ] {
        assert!(text.contains(stage), "{stage} in {text}");
    }

    // Default search and exhaustive agree (calls whose enumeration fits a debug build).
    for call in [
        "bring_object(object=edelgold_b_minus)",
        "move_object(object=crystalclear_45mm, destination=kuka_cell)",
    ] {
        let (fast, ok1) = plan(&mesh, call, &[]);
        let (slow, ok2) = plan(&mesh, call, &["--exhaustive"]);
        assert!(ok1 && ok2, "{fast:#} {slow:#}");
        let (a, b) = (
            fast["chosen"]["cost"]["total"].as_f64().unwrap(),
            slow["chosen"]["cost"]["total"].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 1e-9 * b.max(1.0), "{call}: {a} vs {b}");
        assert!(
            fast["combinations_considered"].as_u64() <= slow["combinations_considered"].as_u64()
        );
    }

    // Without MobiPick: the cooperative variant, never cheaper.
    kb_set(&mesh, "mobipick_1", "in_service", "false");
    let (coop, ok) = plan_until(&mesh, INSPECT, |v, ok| {
        ok && !robots(v).contains(&"mobipick_1".to_string())
    });
    assert!(
        ok && !robots(&coop).contains(&"mobipick_1".to_string()),
        "{coop:#}"
    );
    let choices = coop["selector_choices"].as_object().unwrap();
    assert!(choices.values().any(|v| v == "cooperative"), "{choices:?}");
    let grab = coop["actions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["skill"] == "grab")
        .unwrap();
    let store = coop["actions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["skill"] == "store")
        .unwrap();
    assert_ne!(
        grab["robot"], store["robot"],
        "one robot grabs, another transports"
    );
    assert!(coop["chosen"]["cost"]["total"].as_f64().unwrap() + 1e-9 >= total);
    kb_set(&mesh, "mobipick_1", "in_service", "true");
}

#[test]
fn refusals_name_the_cause_in_both_languages_with_data_to_act_on() {
    let _one = ONE_MESH.lock().unwrap_or_else(|e| e.into_inner());
    let mesh = Mesh::start(Path::new(BIN), "planner-refusals", "mrk40", 50.0);

    // A wrong parameter type: the storage is no graspable object.
    let (r, ok) = plan(&mesh, "bring_object(object=storage)", &[]);
    assert!(!ok);
    assert_eq!(
        (r["stage"].as_str(), r["cause"].as_str()),
        (Some("initialize"), Some("wrong_type")),
        "{r:#}"
    );
    assert_eq!(r["parameter"], "object");
    assert_eq!(r["data"]["expected"], "GraspableEntity");
    assert!(
        r["messages"]["de"].as_str().unwrap().contains("Lager"),
        "{r:#}"
    );

    // The object is not where the worker says.
    kb_set(&mesh, "edelgold_b_minus", "location", "workbench");
    let (r, ok) = plan_until(
        &mesh,
        "bring_from(object=edelgold_b_minus, from=storage)",
        |v, _| v["cause"] == "not_at_location",
    );
    assert!(!ok, "{r:#}");
    assert_eq!(
        r["message"],
        "The EdelGold B- is not in the storage, it is at the workbench."
    );
    assert!(
        r["messages"]["de"].as_str().unwrap().contains("Werkbank"),
        "{r:#}"
    );
    assert_eq!(r["parameter"], "from");
    assert_eq!(r["data"]["object"], "edelgold_b_minus");
    assert_eq!(r["data"]["expected"], "storage");
    assert_eq!(r["data"]["actual"], "workbench");
    kb_set(&mesh, "edelgold_b_minus", "location", "storage");

    // A task no robot collection can do: nobody left to inspect.
    kb_set(&mesh, "yumi_1", "in_service", "false");
    kb_set(&mesh, "kuka_1", "in_service", "false");
    let (r, ok) = plan_until(&mesh, INSPECT, |v, _| v["cause"] == "no_robot");
    assert!(!ok, "{r:#}");
    assert_eq!(r["cause"], "no_robot", "{r:#}");
    let msg = r["message"].as_str().unwrap();
    assert!(
        msg.contains("inspect") && msg.contains("yumi_1") && msg.contains("kuka_1"),
        "{msg}"
    );
    assert!(
        r["messages"]["de"]
            .as_str()
            .unwrap()
            .starts_with("Kein Roboter"),
        "{r:#}"
    );
    kb_set(&mesh, "yumi_1", "in_service", "true");
    kb_set(&mesh, "kuka_1", "in_service", "true");
    let (p, ok) = plan_until(&mesh, INSPECT, |_, ok| ok);
    assert!(ok, "plans again once the inspectors are back: {p:#}");
}
