mod common;

use serde_json::{json, Value};
use skillmesh_taskmodel::kb::{location_of, KbView};
use skillmesh_taskmodel::simulate::{
    explain, free_variable_uses, simulate, simulate_all, SimOptions, TraceEnd,
};
use skillmesh_taskmodel::{unfold, TaskLibrary};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn lib(s: &str) -> TaskLibrary {
    TaskLibrary::load_dir(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../tasks")
            .join(s),
    )
    .unwrap()
}

fn args(pairs: &[(&str, Value)]) -> BTreeMap<String, Value> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect()
}

#[test]
fn inspect_edelgold_paths() {
    let lib = lib("mrk40");
    let kb = common::mrk40_kb();
    let task = unfold(&lib, "inspect_object").unwrap();
    let uses = free_variable_uses(&task);
    assert_eq!(uses.len(), 1);
    assert_eq!(uses[0].name, "location_B");
    assert!(
        uses[0]
            .constrained_by
            .iter()
            .any(|(n, s)| n == "inspect" && s == "inspect"),
        "{uses:?}"
    );
    let bindings: Vec<BTreeMap<String, Value>> = ["yumi_cell", "kuka_cell"]
        .iter()
        .map(|l| args(&[("location_B", json!(l))]))
        .collect();
    let traces = simulate_all(
        &task,
        &args(&[("object", json!("edelgold_b_minus"))]),
        &bindings,
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    println!("{}", explain(&traces));
    assert_eq!(traces.len(), 2 * 5 * 5);
    assert!(traces.iter().all(|t| t.end == TraceEnd::Done));
    // the single-robot variant both ways: three segments (move there | inspect | move back)
    let t = traces
        .iter()
        .find(|t| {
            t.choices.get("bring/how").map(String::as_str) == Some("single_robot")
                && t.choices.get("back/how").map(String::as_str) == Some("single_robot")
        })
        .unwrap();
    let reqs = t.requirements();
    assert_eq!(reqs.len(), 3, "{}", t.label());
    let inspect = reqs[1].1[0];
    assert_eq!(inspect.skill, "inspect");
    assert_eq!(inspect.location.term, "location_B");
    assert_eq!(
        inspect.location.free_variable.as_deref(),
        Some("location_B")
    );
    // move back to where it was: storage
    let last = reqs[2].1.last().unwrap();
    assert_eq!(last.location.value, json!("storage"));
    // the KB stays untouched
    assert_eq!(
        kb.property("edelgold_b_minus", "location"),
        Some(json!("storage"))
    );
}

#[test]
fn ship_gold_watch_inspects_first_and_ends_at_shipping() {
    let lib = lib("mrk40");
    let kb = common::mrk40_kb();
    let task = unfold(&lib, "ship_object").unwrap();
    let fv = &task.free_variables;
    assert_eq!(fv.len(), 1);
    assert_eq!(fv[0].name, "inspect/location_B");
    let b = args(&[("inspect/location_B", json!("kuka_cell"))]);
    let traces = simulate(
        &task,
        &args(&[("object", json!("watch_1"))]),
        &b,
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert!(!traces.is_empty());
    for t in &traces {
        assert_eq!(t.end, TraceEnd::Done, "{}", t.label());
        assert!(t.actions.iter().any(|a| a.skill == "inspect"));
        let last_place = t.actions.iter().rev().find(|a| a.skill == "grab").unwrap();
        assert_eq!(last_place.location.value, json!("shipping"));
        assert!(
            t.said.last().unwrap().contains("shipping table"),
            "{:?}",
            t.said
        );
    }
    // watch without gold finish: no inspection
    let traces = simulate(
        &task,
        &args(&[("object", json!("watch_2"))]),
        &b,
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert!(traces
        .iter()
        .all(|t| !t.actions.iter().any(|a| a.skill == "inspect")));
    // a housing is not a finished wristwatch
    let err = simulate(
        &task,
        &args(&[("object", json!("edelgold_b_minus"))]),
        &b,
        &kb,
        &SimOptions::default(),
    )
    .unwrap_err();
    assert!(err.contains("FinishedWristwatch"), "{err}");
}

#[test]
fn glue_brings_both_parts_in_parallel_and_the_glass_follows_the_housing() {
    let lib = lib("mrk40");
    let kb = common::mrk40_kb();
    let task = unfold(&lib, "glue_parts").unwrap();
    let a = args(&[
        ("part", json!("crystalclear_45mm")),
        ("target", json!("berger_classic")),
    ]);
    // Berger housing has no glass diameter: fits() cannot tell → error trace
    let traces = simulate(&task, &a, &BTreeMap::new(), &kb, &SimOptions::default()).unwrap();
    assert!(
        matches!(&traces[0].end, TraceEnd::Error { message } if message.contains("cannot tell")),
        "{:?}",
        traces[0].end
    );
    let a = args(&[
        ("part", json!("crystalclear_45mm")),
        ("target", json!("edelgold_b_minus")),
    ]);
    let traces = simulate(&task, &a, &BTreeMap::new(), &kb, &SimOptions::default()).unwrap();
    assert!(traces.iter().all(|t| t.end == TraceEnd::Done));
    let t = &traces[0];
    let glue = t.actions.iter().position(|a| a.skill == "glue").unwrap();
    assert_eq!(t.actions[glue].location.value, json!("yumi_cell"));
    // after gluing, only the housing is moved back, and the glass's location follows it
    let mut world = skillmesh_taskmodel::Overlay::new(&kb);
    for e in &t.effects {
        skillmesh_taskmodel::KbWorld::apply(&mut world, e).unwrap();
    }
    assert_eq!(
        location_of(&world, "crystalclear_45mm").as_deref(),
        Some("workbench")
    );
    assert_eq!(
        location_of(&world, "edelgold_b_minus").as_deref(),
        Some("workbench")
    );
    assert_eq!(
        location_of(&kb, "crystalclear_45mm").as_deref(),
        Some("storage")
    );
    // a 40 mm glass does not fit the 45 mm housing
    let a = args(&[
        ("part", json!("crystalclear_40mm")),
        ("target", json!("edelgold_b_minus")),
    ]);
    let traces = simulate(&task, &a, &BTreeMap::new(), &kb, &SimOptions::default()).unwrap();
    assert!(traces
        .iter()
        .all(|t| t.actions.is_empty() && t.said[0].contains("does not fit")));
}

#[test]
fn hand_screws_finds_the_fitting_ones() {
    let lib = lib("mrk40");
    let kb = common::mrk40_kb();
    let task = unfold(&lib, "hand_screws").unwrap();
    let traces = simulate(
        &task,
        &args(&[("target", json!("edelgold_b_minus"))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    let t = &traces[0];
    assert_eq!(t.end, TraceEnd::Done);
    // 5 mm screws are longer than the 3.5 mm hole; 3 mm ones fit
    assert!(t
        .actions
        .iter()
        .any(|a| a.inputs.get("object") == Some(&json!("screws_m1_3mm"))));
    assert!(t
        .actions
        .iter()
        .all(|a| a.inputs.get("object") != Some(&json!("screws_m1_5mm"))));
    // without a workpiece the task asks
    let traces = simulate(
        &task,
        &BTreeMap::new(),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert!(traces[0].actions.is_empty() && traces[0].said[0].contains("Which workpiece"));
}

#[test]
fn bring_reports_empty_stock() {
    let lib = lib("mrk40");
    let kb = common::mrk40_kb().instance("gone_band", &["Band"], json!({}));
    let task = unfold(&lib, "bring_object").unwrap();
    let traces = simulate(
        &task,
        &args(&[("object", json!("gone_band"))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert_eq!(traces.len(), 1);
    assert!(traces[0].said[0].contains("out of stock"));
    let traces = simulate(
        &task,
        &args(&[("object", json!("crystalclear_45mm"))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert_eq!(traces.len(), 5, "{}", explain(&traces));
}

#[test]
fn study_paint_changes_colour_on_the_copy_only() {
    let lib = lib("study");
    let kb = common::study_kb();
    let task = unfold(&lib, "paint_object").unwrap();
    let traces = simulate(
        &task,
        &args(&[("object", json!("ball_1")), ("colour", json!("red"))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert_eq!(traces.len(), 1);
    assert!(traces[0].effects.iter().any(|e| matches!(e, skillmesh_taskmodel::Effect::SetProperty { instance, property, value } if instance == "ball_1" && property == "colour" && value == "red")));
    assert_eq!(kb.property("ball_1", "colour"), Some(json!("black")));
    let err = simulate(
        &task,
        &args(&[("object", json!("ball_1")), ("colour", json!("mauve"))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap_err();
    assert!(err.contains("mauve"), "{err}");
}
