mod common;

use skillmesh_taskmodel::classify::{classify_in, ITax};
use skillmesh_taskmodel::kb::KbView;
use skillmesh_taskmodel::validate::{nlu_template_slots, validate_library, Checks};
use skillmesh_taskmodel::TaskLibrary;
use std::path::PathBuf;

fn tasks_dir(s: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../tasks")
        .join(s)
}

fn check(scenario: &str, kb: &dyn KbView) -> TaskLibrary {
    let lib = TaskLibrary::load_dir(&tasks_dir(scenario)).expect("folder readable");
    let concept = |c: &str| kb.concept_exists(c);
    let checks = Checks {
        concept_exists: &concept,
        template_slots: &nlu_template_slots,
    };
    let problems = validate_library(&lib, &checks);
    let text: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
    assert!(
        problems.is_empty(),
        "{scenario} has problems:\n{}",
        text.join("\n")
    );
    lib
}

#[test]
fn mrk40_library_loads_and_validates() {
    let lib = check("mrk40", &common::mrk40_kb());
    for id in [
        "inspect_object",
        "move_object",
        "ship_object",
        "bring_object",
        "glue_parts",
        "hand_screws",
    ] {
        assert!(lib.get(id).is_some(), "missing task {id}");
    }
    let param = |t: &str| {
        lib.get(t)
            .unwrap()
            .parameters
            .iter()
            .map(|p| p.name.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(param("bring_object"), ["object"]);
    assert_eq!(param("move_object"), ["object", "destination"]);
    assert_eq!(param("inspect_object"), ["object", "aspect"]);
    assert_eq!(param("ship_object"), ["object"]);
    assert_eq!(param("glue_parts"), ["part", "target"]);
    assert_eq!(param("hand_screws"), ["target"]);
    assert!(!lib.get("inspect_object").unwrap().parameters[1].required);
}

#[test]
fn study_library_loads_and_validates() {
    let lib = check("study", &common::study_kb());
    for id in [
        "bring_object",
        "paint_object",
        "glue_object",
        "screw_object",
        "ship_workpiece",
    ] {
        assert!(lib.get(id).is_some(), "missing task {id}");
    }
}

#[test]
fn callable_tasks_have_ten_distinct_templates_per_language() {
    for s in ["mrk40", "study"] {
        let lib = TaskLibrary::load_dir(&tasks_dir(s)).unwrap();
        for t in lib.tasks.values().filter(|t| t.callable) {
            for lang in ["en", "de"] {
                let ts = t.templates.get(lang).cloned().unwrap_or_default();
                let distinct: std::collections::BTreeSet<_> = ts.iter().collect();
                assert!(
                    distinct.len() >= 10,
                    "{s}/{}: {} templates in {lang}",
                    t.id,
                    distinct.len()
                );
            }
        }
    }
}

#[test]
fn itax_classes() {
    let lib = TaskLibrary::load_dir(&tasks_dir("mrk40")).unwrap();
    assert_eq!(classify_in(&lib, "move_object").unwrap(), ITax::CD);
    // subtasks count: ship calls move_object
    assert_eq!(classify_in(&lib, "ship_object").unwrap(), ITax::CD);
}

/// Concept names the task libraries use must exist in the scenario's KB files (top-level keys
/// of `kb/<scenario>/concepts*.yaml`) or among the KB's built-in concepts. Read as plain YAML
/// so this crate does not depend on the ontology crate. Skips when the KB folder is empty.
fn kb_concepts(scenario: &str) -> Option<std::collections::BTreeSet<String>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../kb")
        .join(scenario);
    let mut names: std::collections::BTreeSet<String> = [
        "LocationEntity",
        "ObjectEntity",
        "Object",
        "Location",
        "Zone",
        "Robot",
        "RobotSkill",
        "Interface",
        "GraspableEntity",
        "StorableEntity",
        "ScrewableEntity",
        "GlueableEntity",
        "MagneticEntity",
        "PaintableEntity",
        "InspectableEntity",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut found = false;
    for e in std::fs::read_dir(&dir).ok()? {
        let p = e.ok()?.path();
        let name = p.file_name()?.to_string_lossy().to_string();
        if name.starts_with("concepts") && name.ends_with(".yaml") {
            let v: serde_yaml::Value =
                serde_yaml::from_str(&std::fs::read_to_string(&p).ok()?).ok()?;
            for k in v.as_mapping()?.keys() {
                if let Some(k) = k.as_str() {
                    names.insert(k.to_string());
                    found = true;
                }
            }
        }
    }
    found.then_some(names)
}

#[test]
fn concept_names_match_the_kb_files() {
    for scenario in ["mrk40", "study"] {
        let Some(names) = kb_concepts(scenario) else {
            eprintln!("kb/{scenario} has no concept files yet; skipping");
            continue;
        };
        let lib = TaskLibrary::load_dir(&tasks_dir(scenario)).unwrap();
        let concept = |c: &str| names.contains(c);
        let checks = Checks {
            concept_exists: &concept,
            template_slots: &nlu_template_slots,
        };
        let problems: Vec<String> = validate_library(&lib, &checks)
            .iter()
            .map(|p| p.to_string())
            .collect();
        assert!(
            problems.is_empty(),
            "{scenario} against kb/{scenario}:\n{}",
            problems.join("\n")
        );
    }
}
