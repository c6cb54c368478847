//! The symbolic simulation of free variables against the per-binding reference: the same
//! execution paths (combinations, traces, failures) on `tasks/mrk40` with the object at every
//! place of `kb/mrk40`, and on the fixture tasks of `tests/symbolic/`, each of which looks at
//! its free variable in one of the ways the symbolic run has to notice.

#![allow(clippy::result_large_err)]

use serde_json::{json, Value};
use skillmesh_ontology::KnowledgeBase;
use skillmesh_planner::fleet_from_kb;
use skillmesh_planner::paths::{domains_of, paths_by, Exploration, Paths};
use skillmesh_proto::TaskCall;
use skillmesh_taskmodel::TaskLibrary;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

fn kb() -> KnowledgeBase {
    skillmesh_ontology::load_dir(repo().join("kb/mrk40")).expect("kb/mrk40 loads")
}

/// `tasks/mrk40` plus the fixture tasks, in a scratch folder.
fn library_with_fixtures() -> (TaskLibrary, Vec<(String, usize)>) {
    let dir = std::env::temp_dir().join(format!("skillmesh-symbolic-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let copy_yaml = |from: &Path| {
        for e in std::fs::read_dir(from).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "yaml") {
                std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
            }
        }
    };
    copy_yaml(&repo().join("tasks/mrk40"));
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/symbolic");
    copy_yaml(&fixtures);
    let mut expected = Vec::new();
    for e in std::fs::read_dir(&fixtures).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "yaml") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let line = |key: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(key))
                .map(|v| v.trim().trim_matches('"').to_string())
                .unwrap_or_default()
        };
        let description = line("description:");
        let runs = description
            .strip_prefix("runs: ")
            .and_then(|r| r.split_whitespace().next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("{}: description must start with `runs: N`", p.display()));
        expected.push((line("id:"), runs));
    }
    expected.sort();
    let lib = TaskLibrary::load_dir(&dir).expect("fixture tasks load");
    let _ = std::fs::remove_dir_all(&dir);
    (lib, expected)
}

fn explore(kb: &KnowledgeBase, lib: &TaskLibrary, call: &str, how: Exploration) -> Paths {
    let call = TaskCall::parse(call).unwrap();
    let task = Arc::new(skillmesh_taskmodel::unfold(lib, &call.task).unwrap());
    let fleet = fleet_from_kb(kb, &BTreeMap::new(), &BTreeMap::new());
    let variables = domains_of(&task, kb, &fleet.robots).unwrap();
    let args: BTreeMap<String, Value> = call.args.clone().into_iter().collect();
    paths_by(&call, &task, &args, kb, variables, how)
        .unwrap_or_else(|r| panic!("{call:?}: {}", r.message))
}

/// Everything a plan is made from, in a comparable form.
fn content(p: &Paths) -> String {
    format!(
        "{:#?}\n{:?}\n{:?}\n{} {} {:?}",
        p.combinations, p.variables, p.failures, p.bindings, p.traces, p.why
    )
}

/// Both ways agree; returns the simulations the symbolic way took.
fn same_paths(kb: &KnowledgeBase, lib: &TaskLibrary, call: &str) -> usize {
    let symbolic = explore(kb, lib, call, Exploration::Symbolic);
    let reference = explore(kb, lib, call, Exploration::PerBinding);
    assert_eq!(
        content(&symbolic),
        content(&reference),
        "{call}: symbolic and per-binding simulation differ"
    );
    assert_eq!(reference.simulation_runs, reference.bindings);
    symbolic.simulation_runs
}

fn move_to(kb: &mut KnowledgeBase, id: &str, place: &str) {
    let cs: skillmesh_proto::kb::ChangeSet = serde_json::from_value(json!({
        "changes": [{"op": "set_property", "id": id, "property": "location", "value": place}]
    }))
    .unwrap();
    kb.apply(&cs).unwrap();
}

#[test]
fn inspecting_any_object_anywhere_gives_the_paths_of_the_per_binding_simulation() {
    let lib = TaskLibrary::load_dir(&repo().join("tasks/mrk40")).unwrap();
    let mut kb = kb();
    let objects = kb.instances_of("GraspableEntity");
    let places = kb.instances_of("Location");
    assert!(objects.len() >= 5 && places.len() >= 5);
    let mut fewer = 0;
    for object in &objects {
        let home = kb
            .property(object, "location")
            .ok()
            .and_then(|p| p.value.as_str().map(str::to_string));
        for place in &places {
            move_to(&mut kb, object, place);
            let call = format!("inspect_object(object={object})");
            let symbolic = explore(&kb, &lib, &call, Exploration::Symbolic);
            let runs = same_paths(&kb, &lib, &call);
            assert!(runs <= symbolic.bindings + 1);
            if runs < symbolic.bindings {
                fewer += 1;
            }
        }
        if let Some(h) = home {
            move_to(&mut kb, object, &h);
        }
    }
    assert!(
        fewer > 0,
        "the symbolic simulation never saved a run: it is not working"
    );
}

#[test]
fn the_object_where_the_inspection_happens_is_split_off() {
    let lib = TaskLibrary::load_dir(&repo().join("tasks/mrk40")).unwrap();
    let mut kb = kb();
    let call = "inspect_object(object=edelgold_b_minus)";
    let p = explore(&kb, &lib, call, Exploration::Symbolic);
    let (_, domain) = &p.variables[0];
    assert!(domain.len() >= 2, "{domain:?}");
    assert_eq!(
        same_paths(&kb, &lib, call),
        1,
        "§7.4 needs one symbolic run"
    );
    // Where the object already is, `move_object` does nothing: that place is simulated apart,
    // the symbolic run stands for the others.
    move_to(&mut kb, "edelgold_b_minus", &domain[0]);
    assert_eq!(same_paths(&kb, &lib, call), 2);
}

#[test]
fn fixture_tasks_give_the_same_paths_with_the_runs_they_name() {
    let (lib, expected) = library_with_fixtures();
    assert!(expected.len() >= 6);
    let kb = kb();
    for (task, runs) in expected {
        let call = format!("{task}(object=edelgold_b_minus)");
        assert_eq!(same_paths(&kb, &lib, &call), runs, "{task}");
    }
}
