//! Executing MRK4.0 tasks the way the executor does: fixed selector choices, real robot ids,
//! outcomes from the robots, effects applied to a world, and a journal round trip at every step.
mod common;

use serde_json::{json, Value};
use skillmesh_taskmodel::kb::{location_of, KbWorld, Overlay};
use skillmesh_taskmodel::{unfold, Completion, Effect, Run, RunOptions, Step, TaskLibrary};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn lib() -> TaskLibrary {
    TaskLibrary::load_dir(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../tasks/mrk40"))
        .unwrap()
}

fn map(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// Runs to the end; `outcome` picks each action's outcome and outputs; when `journal` is set
/// the run is serialized and restored before every step.
fn execute(
    mut run: Run,
    world: &mut Overlay,
    journal: bool,
    outcome: &dyn Fn(&skillmesh_taskmodel::RobotAction) -> Completion,
) -> (Vec<String>, Vec<Effect>, Step) {
    let mut said = Vec::new();
    let mut effects = Vec::new();
    loop {
        if journal {
            run = serde_json::from_str(&serde_json::to_string(&run).unwrap()).unwrap();
        }
        match run.step(&*world) {
            Step::Robot { actions } => {
                for a in actions {
                    for e in run.complete(a.action_id, outcome(&a)).unwrap() {
                        world.apply(&e).unwrap();
                        effects.push(e);
                    }
                }
            }
            Step::Say { text, .. } => said.push(text),
            Step::Log { .. } => {}
            end => return (said, effects, end),
        }
    }
}

fn robot_for(a: &skillmesh_taskmodel::RobotAction) -> String {
    if a.skill == "inspect" {
        "kuka_1".into()
    } else {
        "mobipick_1".into()
    }
}

#[test]
fn ship_with_a_defect_tells_the_worker_and_does_not_ship() {
    let kb = common::mrk40_kb();
    let task = unfold(&lib(), "ship_object").unwrap();
    let args: BTreeMap<String, Value> = [("object".to_string(), json!("watch_1"))].into();
    let bind: BTreeMap<String, Value> =
        [("inspect/location_B".to_string(), json!("kuka_cell"))].into();
    let mut run = Run::new(task, args, bind, RunOptions::default()).unwrap();
    run.choose_all(&map(&[
        ("inspect/bring/how", "single_robot"),
        ("inspect/back/how", "single_robot"),
        ("ship/how", "single_robot"),
    ]))
    .unwrap();
    let mut world = Overlay::new(&kb);
    let outcome = |a: &skillmesh_taskmodel::RobotAction| {
        let mut c = Completion {
            outcome: "success".into(),
            robot: Some(robot_for(a)),
            outputs: BTreeMap::new(),
        };
        if a.skill == "inspect" {
            c.outcome = "defect".into();
            c.outputs
                .insert("finding".into(), json!("a scratch on the bezel"));
        }
        c
    };
    let (said, effects, end) = execute(run, &mut world, false, &outcome);
    assert_eq!(end, Step::Done);
    assert_eq!(
        said,
        ["I did not ship finished watch: finished watch has scratches: a scratch on the bezel."]
    );
    // it stays at the inspection place, the defect is recorded, nothing went to shipping
    assert_eq!(location_of(&world, "watch_1").as_deref(), Some("kuka_cell"));
    assert!(effects.contains(&Effect::SetProperty {
        instance: "watch_1".into(),
        property: "defect".into(),
        value: json!("a scratch on the bezel")
    }));
    assert!(effects
        .iter()
        .all(|e| !matches!(e, Effect::SetProperty { value, .. } if value == "shipping")));
    // real robot ids in effects, no placeholders
    assert!(effects.iter().all(|e| !e.instance().starts_with("robot#")));
    assert!(effects.contains(&Effect::SetProperty {
        instance: "mobipick_1".into(),
        property: "location".into(),
        value: json!("kuka_cell")
    }));
}

#[test]
fn journaling_at_every_step_changes_nothing() {
    let kb = common::mrk40_kb();
    let task = unfold(&lib(), "inspect_object").unwrap();
    let args: BTreeMap<String, Value> = [("object".to_string(), json!("edelgold_b_minus"))].into();
    let bind: BTreeMap<String, Value> = [("location_B".to_string(), json!("yumi_cell"))].into();
    let choices = map(&[
        ("bring/how", "cooperative"),
        ("bring/load", "mobile_grabber"),
        ("bring/unload", "mobile_grabber"),
        ("back/how", "single_robot"),
    ]);
    let outcome = |a: &skillmesh_taskmodel::RobotAction| Completion {
        outcome: "success".into(),
        robot: Some(robot_for(a)),
        outputs: BTreeMap::new(),
    };
    let mut results = Vec::new();
    for journal in [false, true] {
        let mut run = Run::new(
            task.clone(),
            args.clone(),
            bind.clone(),
            RunOptions::default(),
        )
        .unwrap();
        run.choose_all(&choices).unwrap();
        let mut world = Overlay::new(&kb);
        let (said, effects, end) = execute(run, &mut world, journal, &outcome);
        assert_eq!(end, Step::Done);
        assert_eq!(
            location_of(&world, "edelgold_b_minus").as_deref(),
            Some("storage")
        );
        results.push((said, effects));
    }
    assert_eq!(results[0], results[1]);
    assert!(results[0].1.len() > 10);
}
