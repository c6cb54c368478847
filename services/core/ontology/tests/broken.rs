//! Every folder under kb/fixtures/broken proves one load error: its
//! `expected.txt` holds `file:line: key: message-start`, and loading must yield
//! exactly that one error.

mod common;
use skillmesh_ontology::{load_dir, KnowledgeBase, LoadError};
use std::path::Path;

fn base(file: &str) -> &str {
    Path::new(file)
        .file_name()
        .and_then(|f| f.to_str())
        .unwrap_or(file)
}

#[test]
fn each_broken_fixture_yields_its_message_at_its_line() {
    let root = common::kb_path("fixtures/broken");
    let mut cases: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    cases.sort();
    assert!(cases.len() >= 15, "fixtures missing: {cases:?}");
    for case in cases {
        let name = case.file_name().unwrap().to_string_lossy().to_string();
        let expected = std::fs::read_to_string(case.join("expected.txt"))
            .unwrap_or_else(|_| panic!("{name}: expected.txt missing"));
        let expected = expected.trim();
        // expected.txt is not YAML, so load_dir ignores it.
        let errs = match load_dir(&case) {
            Ok(_) => panic!("{name}: loaded although broken"),
            Err(e) => e,
        };
        let shown: Vec<String> = errs
            .iter()
            .map(|e| {
                LoadError {
                    file: base(&e.file).to_string(),
                    ..e.clone()
                }
                .to_string()
            })
            .collect();
        assert_eq!(shown.len(), 1, "{name}: expected one error, got {shown:#?}");
        assert!(
            shown[0].starts_with(expected),
            "{name}:\n  expected: {expected}\n  got:      {}",
            shown[0]
        );
    }
}

#[test]
fn every_problem_is_reported_not_just_the_first() {
    let concepts = "Part:\n  parents: [Object, Objekt]\nBox:\n  parents: [Part]\n  properties:\n    n: {type: integer}\n";
    let instances = "b1:\n  concepts: [Box]\n  properties:\n    n: 2.5\nb2:\n  concepts: [Crate]\nb3:\n  concepts: [Box]\n  properties:\n    location: nowhere\n";
    let errs =
        KnowledgeBase::from_sources(&[("concepts.yaml", concepts), ("instances.yaml", instances)])
            .unwrap_err();
    let shown: Vec<String> = errs.iter().map(|e| e.to_string()).collect();
    assert_eq!(
        shown,
        vec![
            "concepts.yaml:2: Part.parents: unknown parent concept `Objekt`",
            "instances.yaml:4: b1.properties.n: expected integer, got number 2.5",
            "instances.yaml:6: b2.concepts: unknown concept `Crate`",
            "instances.yaml:10: b3.properties.location: `nowhere` is not an instance",
        ],
        "{shown:#?}"
    );
}

#[test]
fn files_that_are_neither_concepts_nor_instances_need_sections() {
    let ok = "concepts:\n  Part:\n    parents: [Object]\ninstances:\n  p1:\n    concepts: [Part]\n";
    let kb = KnowledgeBase::from_sources(&[("site.yaml", ok)]).unwrap();
    assert!(kb.isa("p1", "Object"));
    let errs =
        KnowledgeBase::from_sources(&[("site.yaml", "Part:\n  parents: [Object]\n")]).unwrap_err();
    assert_eq!(errs[0].line, 1);
    assert!(errs[0].message.contains("unknown section"));
}

#[test]
fn missing_folder_is_an_error_not_a_panic() {
    let errs = load_dir(common::kb_path("fixtures/does_not_exist")).unwrap_err();
    assert_eq!(errs.len(), 1);
    assert!(errs[0].file.contains("does_not_exist"));
}
