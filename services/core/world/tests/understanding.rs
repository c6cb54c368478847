//! The NLU trained on the real worlds' corpora: unknown names stay unknown, commands no task
//! offers are `none`, and the TF-IDF baseline trains on the same corpus.

use skillmesh_nlu::{Baseline, Model};
use skillmesh_world::corpus_spec;
use std::path::Path;

fn spec(world: &str) -> skillmesh_nlu::CorpusSpec {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..");
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&root.join("tasks").join(world)).unwrap();
    let kb = skillmesh_ontology::fs::load_dir(root.join("kb").join(world)).unwrap();
    corpus_spec(&lib, &kb)
}

fn unknown(m: &Model, text: &str) -> Vec<(String, String)> {
    m.parse(text, None)
        .unknown
        .into_iter()
        .map(|u| (u.slot, u.text))
        .collect()
}

#[test]
fn names_nobody_defined_are_reported_unknown_not_snapped() {
    let m = Model::train(&spec("mrk40")).unwrap();
    // A made-up material before a kind: the kind is not taken for the request.
    let p = m.parse("Bring me the ceramic housing", None);
    assert_eq!(p.intent, "bring_object");
    assert_eq!(
        unknown(&m, "Bring me the ceramic housing"),
        [("object".to_string(), "ceramic housing".to_string())]
    );
    assert!(p.slot("object").is_none(), "{p:?}");
    // A made-up thing.
    assert_eq!(
        unknown(&m, "Bring me the flux capacitor")
            .first()
            .map(|u| u.1.as_str()),
        Some("flux capacitor")
    );
    // A partial name followed by words that are no part of any name.
    assert!(unknown(&m, "Inspect the Precise Clock Q9 for dust")
        .iter()
        .any(|(s, t)| s == "object" && t.contains("Q9")));
    // Known names are not unknown.
    assert!(unknown(&m, "Bring me the EdelGold B-").is_empty());
    assert!(unknown(&m, "Move the steel band to the Kuka cell").is_empty());
}

#[test]
fn unknown_closed_list_values_and_numbered_kinds_are_reported() {
    let m = Model::train(&spec("study")).unwrap();
    assert!(unknown(&m, "Paint the cube purple")
        .contains(&("colour".to_string(), "purple".to_string())));
    assert!(unknown(&m, "Bring me ball 9")
        .iter()
        .any(|(s, t)| s == "object" && t == "ball 9"));
    assert!(unknown(&m, "Paint the cube red").is_empty());
}

#[test]
fn commands_no_task_offers_are_none() {
    let m = Model::train(&spec("mrk40")).unwrap();
    for text in [
        "sand the EdelGold B-",
        "polish the steel band",
        "schleif das Goldgehäuse",
    ] {
        assert_eq!(m.parse(text, None).intent, "none", "{text}");
    }
    assert_eq!(
        m.parse("bring me the EdelGold B-", None).intent,
        "bring_object"
    );
}

#[test]
fn the_baseline_trains_on_the_same_corpus_and_reads_plain_requests() {
    let b = Baseline::train(&spec("mrk40")).unwrap();
    let p = b.parse("please bring me the steel band");
    assert_eq!(p.intent, "bring_object");
    assert_eq!(
        p.entities.get("object").map(String::as_str),
        Some("steel_band")
    );
    assert!(p.confidence > 0.0 && p.confidence <= 1.0);
}
