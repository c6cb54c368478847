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
            .join("../../../tasks")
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
    // the move there uses the callee's `destination`, which carries the free variable
    let drive = reqs[0]
        .1
        .iter()
        .find(|a| a.node_id == "bring/s_move_b")
        .unwrap();
    assert_eq!(drive.location.term, "destination");
    assert_eq!(drive.location.free_variable.as_deref(), Some("location_B"));
    assert_eq!(drive.location.value, json!("yumi_cell"));
    assert!(explain(&traces).starts_with("50 execution path(s), 50 complete"));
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

#[test]
fn study_glue_attaches_the_piece_at_the_cell_and_shipping_takes_it_along() {
    let lib = lib("study");
    let kb = common::study_kb();
    let glue = unfold(&lib, "glue_object").unwrap();
    let a = args(&[
        ("object", json!("cube_1")),
        ("direction", json!("left")),
        ("grid_x", json!(-1)),
        ("grid_y", json!(0)),
    ]);
    let traces = simulate(&glue, &a, &BTreeMap::new(), &kb, &SimOptions::default()).unwrap();
    assert_eq!(traces.len(), 1);
    let t = &traces[0];
    assert_eq!(t.end, TraceEnd::Done);
    // transport segment, then the joining robot after the turnover
    let reqs = t.requirements();
    assert_eq!(reqs.len(), 2, "{}", t.label());
    assert_eq!(reqs[1].1[0].skill, "glue");
    assert_eq!(reqs[1].1[0].inputs.get("grid_x"), Some(&json!(-1)));
    let mut world = skillmesh_taskmodel::Overlay::new(&kb);
    for e in &t.effects {
        skillmesh_taskmodel::KbWorld::apply(&mut world, e).unwrap();
    }
    assert_eq!(
        world.property("cube_1", "attached_to"),
        Some(json!("workpiece_1"))
    );
    assert_eq!(
        world.property("workpiece_1", "last_added"),
        Some(json!("cube_1"))
    );
    assert_eq!(world.property("cube_1", "joined_by"), Some(json!("glue")));
    // ship the workpiece in the changed world: the glued cube travels with it
    let ship = unfold(&lib, "ship_workpiece").unwrap();
    let traces = simulate(
        &ship,
        &BTreeMap::new(),
        &BTreeMap::new(),
        &world,
        &SimOptions::default(),
    )
    .unwrap();
    let mut w2 = skillmesh_taskmodel::Overlay::new(&world);
    for e in &traces[0].effects {
        skillmesh_taskmodel::KbWorld::apply(&mut w2, e).unwrap();
    }
    assert_eq!(location_of(&w2, "cube_1").as_deref(), Some("shipping"));
    assert_eq!(location_of(&w2, "start_piece").as_deref(), Some("shipping"));
    assert_eq!(
        location_of(&kb, "start_piece").as_deref(),
        Some("workbench")
    );
}

#[test]
fn bring_delivers_to_the_worker_location_from_the_call_context() {
    let lib = lib("mrk40");
    let kb = common::mrk40_kb();
    let task = unfold(&lib, "bring_object").unwrap();
    let mut opts = SimOptions::default();
    opts.run
        .context
        .insert("worker_location".into(), json!("kuka_cell"));
    let traces = simulate(
        &task,
        &args(&[("object", json!("crystalclear_45mm"))]),
        &BTreeMap::new(),
        &kb,
        &opts,
    )
    .unwrap();
    for t in &traces {
        let place = t.actions.last().unwrap();
        assert_eq!(
            (place.skill.as_str(), place.location.value.clone()),
            ("grab", json!("kuka_cell"))
        );
    }
    // without context: the workbench
    let traces = simulate(
        &task,
        &args(&[("object", json!("crystalclear_45mm"))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert_eq!(
        traces[0].actions.last().unwrap().location.value,
        json!("workbench")
    );
}

/// Algorithm 1 of the thesis: a segment's actions aggregated to capability → locations.
fn robot_requirement(
    acts: &[&skillmesh_taskmodel::RobotAction],
) -> BTreeMap<String, std::collections::BTreeSet<String>> {
    let mut rr: BTreeMap<String, std::collections::BTreeSet<String>> = BTreeMap::new();
    for a in acts {
        rr.entry(a.skill.clone())
            .or_default()
            .insert(a.location.value.as_str().unwrap().to_string());
    }
    rr
}

#[test]
fn move_object_yields_the_five_variants_of_section_7_4() {
    let lib = lib("mrk40");
    let kb = common::mrk40_kb();
    let task = unfold(&lib, "move_object").unwrap();
    let a = args(&[
        ("object", json!("edelgold_b_minus")),
        ("destination", json!("yumi_cell")),
    ]);
    let traces = simulate(&task, &a, &BTreeMap::new(), &kb, &SimOptions::default()).unwrap();
    let mut got: Vec<Vec<String>> = traces
        .iter()
        .map(|t| {
            t.requirements()
                .iter()
                .map(|(_, acts)| {
                    robot_requirement(acts)
                        .iter()
                        .map(|(c, ls)| {
                            format!(
                                "{c}{{{}}}",
                                ls.iter().cloned().collect::<Vec<_>>().join(",")
                            )
                        })
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .collect()
        })
        .collect();
    got.sort();
    // the library's own aggregation agrees
    for t in &traces {
        for ((_, acts), (_, rr)) in t.requirements().iter().zip(t.robot_requirements()) {
            let mine = robot_requirement(acts);
            assert_eq!(rr.0, mine);
        }
    }
    let s = |x: &[&str]| x.iter().map(|y| y.to_string()).collect::<Vec<_>>();
    let mut want = vec![
        s(&["grab{storage,yumi_cell} move{storage,yumi_cell} store{storage}"]),
        s(&[
            "grab{storage}",
            "move{storage,yumi_cell} store{storage}",
            "grab{yumi_cell}",
        ]),
        s(&[
            "grab{storage}",
            "move{storage,yumi_cell} store{storage}",
            "grab{yumi_cell} move{yumi_cell}",
        ]),
        s(&[
            "grab{storage} move{storage}",
            "move{storage,yumi_cell} store{storage}",
            "grab{yumi_cell}",
        ]),
        s(&[
            "grab{storage} move{storage}",
            "move{storage,yumi_cell} store{storage}",
            "grab{yumi_cell} move{yumi_cell}",
        ]),
    ];
    want.sort();
    assert_eq!(got, want);
    // the object is already there: no selector is reached, one path without robots
    let a = args(&[
        ("object", json!("edelgold_b_minus")),
        ("destination", json!("storage")),
    ]);
    let traces = simulate(&task, &a, &BTreeMap::new(), &kb, &SimOptions::default()).unwrap();
    assert_eq!(traces.len(), 1);
    assert!(traces[0].actions.is_empty() && traces[0].choices.is_empty());
}
