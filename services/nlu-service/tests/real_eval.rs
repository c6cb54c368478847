//! The held-out evaluation sets of both scenarios against the REAL task library and KB (what
//! the running service trains from): the quality aims of the NLU issue must hold.

use skillmesh_nlu::{eval, eval::load_cases, EvalReport, Model};
use skillmesh_world::corpus_spec;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn report(scenario: &str, file: &str) -> EvalReport {
    let r = root();
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&r.join("tasks").join(scenario))
        .unwrap_or_else(|p| panic!("tasks/{scenario}: {p}"));
    let kb = skillmesh_ontology::fs::load_dir(r.join("kb").join(scenario))
        .unwrap_or_else(|e| panic!("kb/{scenario}: {:?}", e.first().map(|e| e.to_string())));
    let spec = corpus_spec(&lib, &kb);
    let model = Model::train(&spec).expect("the real corpus trains");
    let path = r.join("tasks").join(scenario).join("eval").join(file);
    let cases = load_cases(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let rep = eval(&model, &cases);
    eprintln!(
        "{scenario}/{file}: {} sentences, intent {:.1} %, entities {:.1} %, bands {:?}",
        rep.total,
        rep.intent_accuracy * 100.0,
        rep.entity_exact_rate * 100.0,
        rep.bands
            .iter()
            .map(|b| (b.name.as_str(), b.count, b.accuracy))
            .collect::<Vec<_>>()
    );
    for m in &rep.misses {
        eprintln!(
            "  miss: {:?}: {} ({:.2}) {:?} expected {} {:?}",
            m.text,
            m.predicted_intent,
            m.confidence,
            m.predicted_entities,
            m.expected_intent,
            m.expected_entities
        );
    }
    rep
}

/// ≥ 95 % intent accuracy, ≥ 90 % entity exact match, and confident answers more often right
/// than unconfident ones.
fn check(rep: &EvalReport) {
    assert!(
        rep.intent_accuracy >= 0.95,
        "intent accuracy {}",
        rep.intent_accuracy
    );
    assert!(
        rep.entity_exact_rate >= 0.90,
        "entity exact match {}",
        rep.entity_exact_rate
    );
    let high = &rep.bands[0];
    assert!(
        high.count > rep.total / 2,
        "most sentences should be confident: {:?}",
        rep.bands
    );
    let wrong_high = high.count - high.correct;
    let wrong = rep.total - rep.intent_correct;
    assert!(
        wrong == 0 || wrong_high * 2 <= wrong,
        "most wrong intents should have low confidence: {:?}",
        rep.bands
    );
}

#[test]
fn mrk40_held_out_set_meets_the_aims() {
    check(&report("mrk40", "nlu.yaml"));
}

#[test]
fn study_held_out_set_meets_the_aims() {
    check(&report("study", "nlu.yaml"));
}

#[test]
fn mrk40_second_held_out_set_meets_the_aims() {
    check(&report("mrk40", "nlu_unseen.yaml"));
}

#[test]
fn study_second_held_out_set_meets_the_aims() {
    check(&report("study", "nlu_unseen.yaml"));
}
