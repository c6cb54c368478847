//! The intent-free recognisers (cancel, status, manual work) must not fire on ordinary
//! requests: every sentence of both NLU evaluation sets, read with intent `none`, must get the
//! plain "say it differently" answer and nothing else.

mod common;

use common::*;
use skillmesh_dialogue::{Action, Lang, Session};
use skillmesh_proto::dialogue::SystemKind;

#[test]
fn requests_of_the_evaluation_sets_are_no_status_cancel_or_manual_report() {
    let mut checked = 0;
    for scenario in ["mrk40", "study"] {
        let w = World::load(scenario);
        let path = repo().join("tasks").join(scenario).join("eval/nlu.yaml");
        let src = std::fs::read_to_string(&path).unwrap();
        let items: Vec<serde_yaml::Value> = serde_yaml::from_str(&src).unwrap();
        for item in items {
            let text = item["text"].as_str().unwrap();
            let lang = item["lang"].as_str().unwrap_or("en");
            let mut s = Session::new("s", Lang::from_code(lang), "workbench");
            let a = s.handle(said(text, parse(text, "none", 0.1, lang, vec![])), &w);
            let ok = matches!(a.as_slice(), [Action::Say(l)] if l.kind == SystemKind::Rephrase);
            assert!(ok, "{}: {text:?} → {a:?}", path.display());
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} sentences");
}

#[test]
fn status_and_cancel_are_recognised_without_an_intent() {
    let w = World::load("mrk40");
    for (text, lang, want) in [
        ("What are you doing?", "en", "Nothing is running"),
        ("what's going on", "en", "Nothing is running"),
        ("Was machst du gerade?", "de", "Gerade läuft nichts"),
        ("Status", "de", "Gerade läuft nichts"),
        ("cancel", "en", "nothing to cancel"),
        ("stop please", "en", "nothing to cancel"),
        ("Abbrechen!", "de", "nichts abzubrechen"),
        ("vergiss es", "de", "nichts abzubrechen"),
    ] {
        let mut s = Session::new("s", None, "workbench");
        let a = s.handle(said(text, parse(text, "none", 0.1, lang, vec![])), &w);
        let lines = says(&a);
        assert_eq!(lines.len(), 1, "{text}: {a:?}");
        assert_eq!(lines[0].kind, SystemKind::Info, "{text}");
        assert!(lines[0].text.contains(want), "{text}: {}", lines[0].text);
    }
}
