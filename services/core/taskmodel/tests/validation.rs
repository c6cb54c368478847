//! Data-driven validation tests: every file under fixtures/invalid declares the problems it
//! must produce (`# expect: <text>` lines); the fixture library itself must be clean.
mod common;

use skillmesh_taskmodel::validate::{nlu_template_slots, validate_library, Checks};
use skillmesh_taskmodel::{Problem, TaskLibrary};
use std::path::PathBuf;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn concepts(c: &str) -> bool {
    ["Location", "Ball", "GraspableEntity"].contains(&c)
}

fn validate(lib: &TaskLibrary) -> Vec<Problem> {
    let checks = Checks {
        concept_exists: &concepts,
        template_slots: &nlu_template_slots,
    };
    validate_library(lib, &checks)
}

fn fixture_library(extra: Option<(&str, &str)>) -> TaskLibrary {
    let dir = fixtures().join("lib");
    let mut files = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() && p.file_name().unwrap() != "skills.yaml" {
            files.push((
                p.file_name().unwrap().to_string_lossy().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            ));
        }
    }
    if let Some((n, t)) = extra {
        files.push((n.to_string(), t.to_string()));
    }
    let skills = std::fs::read_to_string(dir.join("skills.yaml")).unwrap();
    let refs: Vec<(&str, &str)> = files
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    TaskLibrary::from_sources(Some(("skills.yaml", &skills)), &refs)
}

#[test]
fn fixture_library_is_valid() {
    let lib = fixture_library(None);
    let p = validate(&lib);
    assert!(
        p.is_empty(),
        "{}",
        p.iter()
            .map(|p| p.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert_eq!(lib.tasks.len(), 9);
}

#[test]
fn load_dir_equals_from_sources_and_ignores_subfolders() {
    let lib = TaskLibrary::load_dir(&fixtures().join("lib")).unwrap();
    assert_eq!(lib.tasks.len(), 9);
    assert!(lib.load_problems.is_empty());
    let missing = TaskLibrary::load_dir(&fixtures().join("no_such_dir"));
    assert!(missing
        .unwrap_err()
        .to_string()
        .contains("cannot read folder"));
    // the invalid folder has no skills.yaml: reported, not a panic
    let lib = TaskLibrary::load_dir(&fixtures().join("invalid")).unwrap();
    assert!(lib
        .load_problems
        .iter()
        .any(|p| p.message.contains("missing skills.yaml")));
}

#[test]
fn every_invalid_fixture_reports_all_its_problems() {
    let mut checked = 0;
    let mut unexpected = Vec::new();
    for e in std::fs::read_dir(fixtures().join("invalid")).unwrap() {
        let path = e.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        let expects: Vec<String> = text
            .lines()
            .filter_map(|l| l.strip_prefix("# expect: "))
            .map(|l| format!("{name}: {l}"))
            .collect();
        assert!(!expects.is_empty(), "{name} declares no expectations");
        let lib = fixture_library(Some((&name, &text)));
        let got: Vec<String> = validate(&lib)
            .iter()
            .filter(|p| p.file == name)
            .map(|p| p.to_string())
            .collect();
        for want in &expects {
            assert!(
                got.iter().any(|g| g.starts_with(want.as_str())),
                "{name}: expected `{want}` among:\n{}",
                got.join("\n")
            );
        }
        // nothing unexpected either: every problem is one we asked for
        unexpected.extend(
            got.iter()
                .filter(|g| !expects.iter().any(|w| g.starts_with(w.as_str())))
                .cloned(),
        );
        checked += 1;
    }
    assert!(
        unexpected.is_empty(),
        "unexpected problems:\n{}",
        unexpected.join("\n")
    );
    assert!(checked >= 12);
}

#[test]
fn a_bad_skill_file_is_reported() {
    let skills = "skills:\n  zap:\n    outcomes: []\n    effects:\n      boom:\n        - {instance: victim, set: hp}\n";
    let lib = TaskLibrary::from_sources(Some(("skills.yaml", skills)), &[]);
    let msgs: Vec<String> = lib.load_problems.iter().map(|p| p.to_string()).collect();
    let all = msgs.join("\n");
    assert!(all.contains("skill `zap`: declares no outcomes"), "{all}");
    assert!(
        all.contains("effects for undeclared outcome `boom`"),
        "{all}"
    );
    assert!(all.contains("`set` and `value` go together"), "{all}");
    assert!(all.contains("reads `victim`"), "{all}");
}

#[test]
fn yaml_errors_name_the_file() {
    let lib = TaskLibrary::from_sources(
        None,
        &[
            ("broken.yaml", "id: [unclosed"),
            ("nodes.yaml", "id: x\nnodes: 3\n"),
        ],
    );
    let msgs: Vec<String> = lib.load_problems.iter().map(|p| p.to_string()).collect();
    assert!(
        msgs.iter().any(|m| m.starts_with("broken.yaml: ")),
        "{msgs:?}"
    );
    assert!(
        msgs.iter()
            .any(|m| m == "nodes.yaml: `nodes` must be a list"),
        "{msgs:?}"
    );
}

#[test]
fn duplicate_task_ids_are_reported() {
    let t =
        "id: same\nnodes:\n  - {id: start, type: entry, next: done}\n  - {id: done, type: end}\n";
    let lib = TaskLibrary::from_sources(None, &[("a.yaml", t), ("b.yaml", t)]);
    assert!(lib
        .load_problems
        .iter()
        .any(|p| p.file == "b.yaml" && p.message.contains("already defined in a.yaml")));
}
