//! The planner on the MRK4.0 scenario (kb/mrk40, tasks/mrk40) with in-process answers
//! computed from the KB the way the simulated adapters compute them.

#![allow(clippy::result_large_err)]

use serde_json::Value;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_planner::local::local_answers;
use skillmesh_planner::{decide, fleet_from_kb, prepare, DecideOptions, Prepared};
use skillmesh_proto::planner::{Plan, Refusal, Stage};
use skillmesh_proto::TaskCall;
use skillmesh_skills::CostModel;
use skillmesh_taskmodel::TaskLibrary;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

fn kb() -> KnowledgeBase {
    skillmesh_ontology::load_dir(repo().join("kb/mrk40")).expect("kb/mrk40 loads")
}

fn lib() -> TaskLibrary {
    TaskLibrary::load_dir(&repo().join("tasks/mrk40")).expect("tasks/mrk40 load")
}

fn call(text: &str) -> TaskCall {
    TaskCall::parse(text).unwrap()
}

fn set(kb: &mut KnowledgeBase, id: &str, key: &str, value: Value) {
    let cs: skillmesh_proto::kb::ChangeSet = serde_json::from_value(serde_json::json!({
        "changes": [{"op": "set_property", "id": id, "property": key, "value": value}]
    }))
    .unwrap();
    kb.apply(&cs).unwrap();
}

fn prepared(kb: &KnowledgeBase, lib: &TaskLibrary, text: &str) -> Result<Prepared, Refusal> {
    let fleet = fleet_from_kb(kb, &BTreeMap::new(), &BTreeMap::new());
    prepare(&call(text), kb, lib, fleet)
}

fn plan_with(
    kb: &KnowledgeBase,
    lib: &TaskLibrary,
    text: &str,
    exhaustive: bool,
) -> Result<Plan, Refusal> {
    let p = prepared(kb, lib, text)?;
    let a = local_answers(&p, kb);
    decide(
        &p,
        &a,
        &CostModel::default(),
        &DecideOptions {
            exhaustive,
            ..Default::default()
        },
    )
}

fn ids(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

#[test]
fn inspect_yields_move_variants_squared_combinations_with_location_b_symbolic() {
    let (kb, lib) = (kb(), lib());
    // The ways to move, from move_object on its own.
    let mv = prepared(
        &kb,
        &lib,
        "move_object(object=edelgold_b_minus, destination=yumi_cell)",
    )
    .unwrap();
    let ways = mv.combinations.len();
    assert_eq!(
        ways, 5,
        "single robot, or cooperative × 2 loads × 2 unloads"
    );
    let p = prepared(&kb, &lib, "inspect_object(object=edelgold_b_minus)").unwrap();
    assert_eq!(p.combinations.len(), ways * ways, "{:#?}", p.why);
    assert_eq!(
        p.variables,
        vec![("location_B".to_string(), ids(&["kuka_cell", "yumi_cell"]))]
    );
    assert_eq!(p.traces_total, ways * ways * 2);
    for c in &p.combinations {
        assert_eq!(
            c.traces.len(),
            2,
            "{} is one combination for both bindings",
            c.label
        );
        assert!(c.requirement.variables().contains("location_B"));
    }
    assert!(p.why.iter().any(|w| w.contains("5 × 5")), "{:#?}", p.why);
}

#[test]
fn single_robot_legs_have_exactly_the_six_candidate_collections_and_the_drone_is_rejected() {
    let (kb, lib) = (kb(), lib());
    let plan = plan_with(&kb, &lib, "inspect_object(object=edelgold_b_minus)", false).unwrap();
    let single = plan
        .requirements
        .iter()
        .find(|r| {
            r.choices.get("bring/how").map(String::as_str) == Some("single_robot")
                && r.choices.get("back/how").map(String::as_str) == Some("single_robot")
        })
        .expect("the single-robot combination");
    assert_eq!(single.robot_requirements.len(), 3, "{single:?}");
    assert!(
        single.robot_requirements[2].contains("$location_B"),
        "{single:?}"
    );
    let id = single.label.split(' ').next().unwrap();
    let cands = plan
        .candidates
        .iter()
        .find(|c| c.combination == id)
        .unwrap();
    let got: BTreeSet<BTreeSet<String>> = cands
        .collections
        .iter()
        .map(|c| c.iter().cloned().collect())
        .collect();
    let want: BTreeSet<BTreeSet<String>> = [
        vec!["mobipick_1", "yumi_1"],
        vec!["mobipick_1", "kuka_1"],
        vec!["mavic_1", "kuka_1"],
        vec!["mavic_1", "yumi_1"],
        vec!["mobipick_1", "mavic_1", "kuka_1"],
        vec!["mobipick_1", "mavic_1", "yumi_1"],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .collect();
    assert_eq!(got, want);
    let drone: Vec<_> = plan
        .rejected
        .iter()
        .filter(|r| {
            r.stage == Stage::Check
                && r.combination
                    .split(' ')
                    .any(|id| single.label.starts_with(&format!("{id} ")))
        })
        .collect();
    assert_eq!(
        drone.len(),
        4,
        "every collection with the drone: {drone:#?}"
    );
    for r in &drone {
        assert!(r.candidate.contains(&"mavic_1".to_string()));
        assert!(
            r.reason.contains("mavic_1") && r.reason.contains("weighs"),
            "{}",
            r.reason
        );
    }
    assert!(!plan.chosen.robots.contains(&"mavic_1".to_string()));
    assert!(plan.chosen.cost.total > 0.0);
    let inspector = &plan.chosen.assignment["inspect"];
    assert_eq!(
        plan.chosen.bindings["location_B"],
        if inspector == "yumi_1" {
            "yumi_cell"
        } else {
            "kuka_cell"
        }
    );
}

#[test]
fn default_search_and_exhaustive_agree_on_the_mrk40_calls() {
    let (mut kb, lib) = (kb(), lib());
    // The exhaustive reference enumerates robots^requirements per binding: with all seven
    // robots that is 7^7 × 2 per combination of inspect_object, too slow for a debug test.
    set(&mut kb, "sawyer_1", "in_service", Value::Bool(false));
    set(&mut kb, "kuka_1", "in_service", Value::Bool(false));
    for text in [
        "inspect_object(object=edelgold_b_minus)",
        "bring_object(object=edelgold_b_minus)",
        "bring_object(object=crystalclear_45mm)",
        "move_object(object=edelgold_b_minus, destination=shipping)",
        "move_object(object=edelgold_a_plus, destination=kuka_cell)",
    ] {
        let fast = plan_with(&kb, &lib, text, false).unwrap_or_else(|r| panic!("{text}: {r:?}"));
        let slow = plan_with(&kb, &lib, text, true).unwrap();
        let close = (fast.chosen.cost.total - slow.chosen.cost.total).abs()
            <= 1e-9 * slow.chosen.cost.total.max(1.0);
        assert!(
            close,
            "{text}: default {} vs exhaustive {}",
            fast.chosen.cost.total, slow.chosen.cost.total
        );
        assert!(
            fast.combinations_considered <= slow.combinations_considered,
            "{text}"
        );
    }
}

#[test]
fn without_mobipick_the_housing_is_moved_cooperatively_and_never_cheaper() {
    let (mut kb, lib) = (kb(), lib());
    let with = plan_with(&kb, &lib, "inspect_object(object=edelgold_b_minus)", false).unwrap();
    set(&mut kb, "mobipick_1", "in_service", Value::Bool(false));
    let without = plan_with(&kb, &lib, "inspect_object(object=edelgold_b_minus)", false).unwrap();
    assert!(!without.chosen.robots.contains(&"mobipick_1".to_string()));
    assert!(!without
        .chosen
        .assignment
        .values()
        .any(|r| r == "mobipick_1"));
    assert!(
        without
            .selector_choices
            .values()
            .any(|v| v == "cooperative"),
        "{:?}",
        without.selector_choices
    );
    // The robot that grabs at the storage is not the one that stores (transports) it.
    let by_node = |suffix: &str| {
        without
            .actions
            .iter()
            .find(|a| a.node_id.starts_with("bring/") && a.skill == suffix)
            .map(|a| a.robot.clone())
    };
    assert_ne!(by_node("grab"), by_node("store"), "{:#?}", without.actions);
    assert!(without.chosen.cost.total + 1e-9 >= with.chosen.cost.total);
    assert!(without
        .rejected
        .iter()
        .any(|r| r.candidate == ["mobipick_1"] && r.reason.contains("out of service")));
}

#[test]
fn a_wrong_parameter_type_is_refused_with_the_parameter_in_both_languages() {
    let (kb, lib) = (kb(), lib());
    let r = prepared(&kb, &lib, "bring_object(object=storage)")
        .err()
        .expect("refused");
    assert_eq!(r.stage, Stage::Initialize);
    assert_eq!(r.cause, "wrong_type");
    assert_eq!(r.parameter.as_deref(), Some("object"));
    assert_eq!(r.data["value"], "storage");
    assert_eq!(r.data["expected"], "GraspableEntity");
    assert!(r.message.contains("storage"), "{}", r.message);
    assert!(r.messages["de"].contains("Lager"), "{:?}", r.messages);
    let r = prepared(&kb, &lib, "bring_object(object=no_such_thing)")
        .err()
        .unwrap();
    assert_eq!(
        (r.cause.as_str(), r.parameter.as_deref()),
        ("not_found", Some("object"))
    );
    let r = prepared(&kb, &lib, "bring_object(thing=edelgold_b_minus)")
        .err()
        .unwrap();
    assert_eq!(r.cause, "unknown_parameter");
    let r = prepared(
        &kb,
        &lib,
        "inspect_object(object=edelgold_b_minus, aspect=colour)",
    )
    .err()
    .unwrap();
    assert_eq!(
        (r.cause.as_str(), r.parameter.as_deref()),
        ("wrong_type", Some("aspect"))
    );
    let r = prepared(&kb, &lib, "move_object(object=edelgold_b_minus)")
        .err()
        .unwrap();
    assert_eq!(
        (r.cause.as_str(), r.parameter.as_deref()),
        ("missing_parameter", Some("destination"))
    );
    assert_eq!(r.messages["de"], "Wohin soll es gebracht werden?");
    let r = prepared(&kb, &lib, "no_such_task()").err().unwrap();
    assert_eq!(r.cause, "unknown_task");
}

#[test]
fn an_object_that_is_not_where_the_worker_says_is_refused_with_where_it_is() {
    let (mut kb, lib) = (kb(), lib());
    set(
        &mut kb,
        "edelgold_b_minus",
        "location",
        Value::from("workbench"),
    );
    let r = prepared(
        &kb,
        &lib,
        "bring_from(object=edelgold_b_minus, from=storage)",
    )
    .err()
    .expect("refused");
    assert_eq!(r.stage, Stage::Simulate);
    assert_eq!(r.cause, "not_at_location");
    assert_eq!(
        r.message,
        "The EdelGold B- is not in the storage, it is at the workbench."
    );
    assert!(
        r.messages["de"].contains("Lager") && r.messages["de"].contains("Werkbank"),
        "{:?}",
        r.messages
    );
    assert_eq!(r.parameter.as_deref(), Some("from"));
    assert_eq!(r.data["object"], "edelgold_b_minus");
    assert_eq!(r.data["expected"], "storage");
    assert_eq!(r.data["actual"], "workbench");
    // Where it really is, the same call plans.
    let plan = plan_with(
        &kb,
        &lib,
        "bring_from(object=edelgold_b_minus, from=workbench)",
        false,
    );
    assert!(
        plan.is_ok()
            || plan
                .as_ref()
                .err()
                .is_some_and(|r| r.stage != Stage::Simulate),
        "{plan:?}"
    );
    set(
        &mut kb,
        "edelgold_b_minus",
        "location",
        Value::from("storage"),
    );
    assert!(plan_with(
        &kb,
        &lib,
        "bring_from(object=edelgold_b_minus, from=storage)",
        false
    )
    .is_ok());
}

#[test]
fn a_task_no_robot_collection_can_do_is_refused_naming_the_skill_and_the_robots() {
    let (mut kb, lib) = (kb(), lib());
    set(&mut kb, "yumi_1", "in_service", Value::Bool(false));
    set(&mut kb, "kuka_1", "in_service", Value::Bool(false));
    let r = prepared(&kb, &lib, "inspect_object(object=edelgold_b_minus)")
        .err()
        .expect("refused");
    assert_eq!(r.cause, "no_robot");
    assert!(r.message.contains("inspect"), "{}", r.message);
    assert!(
        r.message.contains("kuka_1") && r.message.contains("yumi_1"),
        "{}",
        r.message
    );
    assert!(
        r.messages["de"].contains("Kein Roboter"),
        "{:?}",
        r.messages
    );
    assert_eq!(
        r.data["unavailable"],
        serde_json::json!(["kuka_1", "yumi_1"])
    );
    // Every robot that could carry declines: refused at the check stage.
    let (kb, lib) = (self::kb(), self::lib());
    let p = prepared(&kb, &lib, "inspect_object(object=edelgold_b_minus)").unwrap();
    let mut a = local_answers(&p, &kb);
    for v in a.checks.values_mut() {
        *v = Err("too busy".into());
    }
    let r = decide(&p, &a, &CostModel::default(), &DecideOptions::default())
        .err()
        .unwrap();
    assert_eq!((r.stage, r.cause.as_str()), (Stage::Check, "rejected"));
    assert!(r.message.contains("too busy"));
}

#[test]
fn a_robot_whose_adapter_does_not_answer_is_unavailable_and_nothing_crashes() {
    let (kb, lib) = (kb(), lib());
    let p = prepared(&kb, &lib, "inspect_object(object=edelgold_b_minus)").unwrap();
    let full = local_answers(&p, &kb);
    let best = decide(&p, &full, &CostModel::default(), &DecideOptions::default()).unwrap();
    for silent in &best.chosen.robots {
        let r = p.robot_ix[silent];
        let mut a = full.clone();
        a.checks.retain(|k, _| k.0 != r);
        a.estimates.retain(|k, _| k.0 != r);
        match decide(&p, &a, &CostModel::default(), &DecideOptions::default()) {
            Ok(plan) => assert!(
                !plan.chosen.robots.contains(silent),
                "{silent} did not answer"
            ),
            Err(refusal) => assert!(refusal.stage == Stage::Check || refusal.stage == Stage::Match),
        }
    }
    // Nobody answers: a refusal, not a panic.
    let r = decide(
        &p,
        &Default::default(),
        &CostModel::default(),
        &DecideOptions::default(),
    )
    .err()
    .unwrap();
    assert!(r.message.contains("did not answer"), "{}", r.message);
}

#[test]
fn queued_work_enters_the_cost() {
    let (kb, lib) = (kb(), lib());
    let fleet = fleet_from_kb(&kb, &BTreeMap::new(), &BTreeMap::new());
    let text = "bring_object(object=edelgold_b_minus)";
    let p = prepare(&call(text), &kb, &lib, fleet).unwrap();
    let a = local_answers(&p, &kb);
    let idle = decide(&p, &a, &CostModel::default(), &DecideOptions::default()).unwrap();
    let busy_robot = idle.chosen.robots[0].clone();
    let queued: BTreeMap<String, f64> = [(busy_robot.clone(), 3600.0)].into();
    let fleet = fleet_from_kb(&kb, &BTreeMap::new(), &queued);
    let p = prepare(&call(text), &kb, &lib, fleet).unwrap();
    let busy = decide(&p, &a, &CostModel::default(), &DecideOptions::default()).unwrap();
    match busy
        .chosen
        .cost
        .robots
        .iter()
        .find(|r| r.robot == busy_robot)
    {
        Some(r) => assert_eq!(r.queued_s, 3600.0),
        None => assert!(busy.chosen.cost.total >= idle.chosen.cost.total),
    }
    assert!(busy.chosen.cost.total > idle.chosen.cost.total);
}

#[test]
fn the_simulation_is_reused_only_while_its_inputs_are_unchanged() {
    use skillmesh_planner::{prepare_cached, PathCache};
    let (mut kb, lib) = (kb(), lib());
    let mut cache = PathCache::default();
    let fleet = |kb: &KnowledgeBase| fleet_from_kb(kb, &BTreeMap::new(), &BTreeMap::new());
    let c = call("inspect_object(object=edelgold_b_minus)");
    let a = prepare_cached(&c, &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    let b = prepare_cached(&c, &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    assert!(std::sync::Arc::ptr_eq(&a.sim, &b.sim));
    assert_eq!((cache.hits, cache.misses), (1, 1));
    // Another worker's session asks the same: the task never reads the session.
    let mut other = c.clone();
    other.session = Some("another-worker".into());
    let o = prepare_cached(&other, &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    assert!(std::sync::Arc::ptr_eq(&a.sim, &o.sim));
    assert_eq!((cache.hits, cache.misses), (2, 1));
    // Other arguments, another KB revision, fewer places to inspect: simulated again.
    prepare_cached(
        &call("inspect_object(object=edelgold_b_minus, aspect=dents)"),
        &kb,
        &lib,
        fleet(&kb),
        Some(&mut cache),
    )
    .unwrap();
    set(&mut kb, "kuka_1", "in_service", Value::Bool(false));
    let d = prepare_cached(&c, &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    assert_eq!(cache.misses, 3);
    // bring_object reads the worker's place: another place is another simulation.
    let bring = |at: &str| {
        let mut b = call("bring_object(object=edelgold_a_plus)");
        b.worker_location = Some(at.into());
        b
    };
    let w = prepare_cached(&bring("workbench"), &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    let s = prepare_cached(&bring("shipping"), &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    assert!(!std::sync::Arc::ptr_eq(&w.sim, &s.sim));
    assert_eq!(cache.misses, 5);
    assert_eq!(
        d.variables,
        vec![("location_B".to_string(), ids(&["yumi_cell"]))]
    );
    assert!(!std::sync::Arc::ptr_eq(&a.sim, &d.sim));
    // A robot driving elsewhere is a new KB revision the simulation never asked about: reused.
    let robot = kb.robots().into_iter().find(|r| r != "kuka_1").unwrap();
    set(
        &mut kb,
        &robot,
        "location",
        Value::String("shipping".into()),
    );
    let e = prepare_cached(&c, &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    assert!(std::sync::Arc::ptr_eq(&d.sim, &e.sim));
    assert_eq!((cache.misses, cache.revalidated), (5, 1));
    // The object itself moving changes what the simulation read: simulated again.
    set(
        &mut kb,
        "edelgold_b_minus",
        "location",
        Value::String("workbench".into()),
    );
    let f = prepare_cached(&c, &kb, &lib, fleet(&kb), Some(&mut cache)).unwrap();
    assert!(!std::sync::Arc::ptr_eq(&e.sim, &f.sim));
    assert_eq!((cache.misses, cache.revalidated), (6, 1));
    let fresh = prepare(&c, &kb, &lib, fleet(&kb)).unwrap();
    assert_eq!(
        format!("{:?}", fresh.combinations),
        format!("{:?}", f.combinations)
    );
}
