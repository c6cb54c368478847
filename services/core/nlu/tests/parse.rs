//! Data-driven parse tests (fixtures/parse_cases.yaml) and model properties.

use std::collections::{BTreeMap, HashMap};

use serde::Deserialize;
use skillmesh_nlu::{CorpusSpec, Lang, Model};

#[derive(Deserialize)]
struct Case {
    spec: String,
    text: String,
    intent: String,
    slots: BTreeMap<String, String>,
    #[serde(default)]
    spans: BTreeMap<String, String>,
    #[serde(default)]
    unassigned: Vec<String>,
}

fn dir() -> &'static str {
    env!("CARGO_MANIFEST_DIR")
}

fn spec(name: &str) -> CorpusSpec {
    CorpusSpec::from_yaml(
        &std::fs::read_to_string(format!("{}/tests/fixtures/{name}", dir())).unwrap(),
    )
    .unwrap()
}

#[test]
fn parse_cases() {
    let cases: Vec<Case> = serde_yaml::from_str(
        &std::fs::read_to_string(format!("{}/tests/fixtures/parse_cases.yaml", dir())).unwrap(),
    )
    .unwrap();
    let mut models: HashMap<String, Model> = HashMap::new();
    let mut failures = vec![];
    for c in &cases {
        let m = models
            .entry(c.spec.clone())
            .or_insert_with(|| Model::train(&spec(&c.spec)).unwrap());
        let p = m.parse(&c.text, None);
        let got: BTreeMap<String, String> = p
            .entities
            .iter()
            .filter_map(|e| e.slot.clone().map(|s| (s, e.value.clone())))
            .collect();
        if p.intent != c.intent || got != c.slots {
            failures.push(format!(
                "{:?}: got {} {got:?}, want {} {:?}",
                c.text, p.intent, c.intent, c.slots
            ));
            continue;
        }
        for (slot, want) in &c.spans {
            let e = p
                .entities
                .iter()
                .find(|e| e.slot.as_deref() == Some(slot))
                .unwrap();
            let by_offsets: String = c.text.chars().skip(e.start).take(e.end - e.start).collect();
            assert_eq!((&e.text, &by_offsets), (want, want), "{}", c.text);
        }
        for v in &c.unassigned {
            assert!(
                p.entities.iter().any(|e| e.slot.is_none() && &e.value == v),
                "{}: no unassigned {v}",
                c.text
            );
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

#[test]
fn language_detection_and_explicit_language() {
    let m = Model::train(&spec("study.yaml")).unwrap();
    assert_eq!(
        m.parse("bitte bring mir eine Kugel", None).language,
        Lang::De
    );
    assert_eq!(m.parse("please bring me a ball", None).language, Lang::En);
    assert_eq!(m.parse("ball", Some(Lang::De)).language, Lang::De);
}

#[test]
fn alternatives_are_sorted_and_probabilities_sum_below_one() {
    let m = Model::train(&spec("study.yaml")).unwrap();
    let p = m.parse("glue or screw the ball", None);
    let mut last = p.confidence;
    let mut sum = p.confidence;
    for a in &p.alternatives {
        assert!(a.confidence <= last + 1e-9);
        last = a.confidence;
        sum += a.confidence;
    }
    assert!(sum <= 1.0 + 1e-6 && p.alternatives.len() == 4);
}

#[test]
fn parse_among_restricts_intents() {
    let m = Model::train(&spec("study.yaml")).unwrap();
    let p = m.parse_among("yes please paint it", None, Some(&["affirm", "deny"]));
    assert!(p.intent == "affirm" || p.intent == "deny");
    assert!(p
        .alternatives
        .iter()
        .all(|a| a.intent == "affirm" || a.intent == "deny" || a.confidence == 0.0));
}

#[test]
fn training_is_deterministic_and_model_round_trips_through_json() {
    let s = spec("study.yaml");
    let a = Model::train(&s).unwrap();
    let b = Model::train(&s).unwrap();
    let text = "Färbe den Würfel blau";
    assert_eq!(a.parse(text, None), b.parse(text, None));
    let json = serde_json::to_string(&a).unwrap();
    let c: Model = serde_json::from_str(&json).unwrap();
    assert_eq!(a.parse(text, None), c.parse(text, None));
    fn assert_send_sync_clone<T: Send + Sync + Clone>(_: &T) {}
    assert_send_sync_clone(&a);
}

#[test]
fn invalid_spec_is_an_error_not_a_panic() {
    let mut s = spec("study.yaml");
    s.intents[0]
        .templates
        .get_mut(&Lang::En)
        .unwrap()
        .push("bring me {thing".into());
    let e = Model::train(&s).unwrap_err().to_string();
    assert!(e.contains("bring_object") && e.contains("column"), "{e}");
}

#[test]
fn confidence_bands_order_correctness_on_generated_variants() {
    // Higher confidence must mean more often right: compare accuracy above/below 0.8 on
    // utterances the model was not trained on (eval sets of both scenarios).
    let mut hi = (0, 0);
    let mut lo = (0, 0);
    for (fx, ev) in [
        ("mrk40.yaml", "tasks/mrk40/eval/nlu.yaml"),
        ("study.yaml", "tasks/study/eval/nlu.yaml"),
    ] {
        let m = Model::train(&spec(fx)).unwrap();
        let cases = skillmesh_nlu::eval::load_cases(
            &std::fs::read_to_string(format!("{}/../../../{ev}", dir())).unwrap(),
        )
        .unwrap();
        for c in cases {
            let p = m.parse(&c.text, None);
            let b = if p.confidence > 0.8 { &mut hi } else { &mut lo };
            b.0 += usize::from(p.intent == c.intent);
            b.1 += 1;
        }
    }
    let acc = |b: (usize, usize)| b.0 as f64 / b.1.max(1) as f64;
    eprintln!("high band {hi:?}, lower bands {lo:?}");
    assert!(acc(hi) > acc(lo), "high {hi:?} vs low {lo:?}");
}

#[test]
fn ambiguous_names_report_the_alternatives() {
    let m = Model::train(&spec("mrk40.yaml")).unwrap();
    let p = m.parse("bring me the EdelGold housing", None);
    assert_eq!(p.intent, "bring_object");
    let e = p
        .entities
        .iter()
        .find(|e| e.slot.as_deref() == Some("object"))
        .expect("object slot");
    let mut all = vec![e.value.clone()];
    all.extend(e.alternatives.iter().cloned());
    all.sort();
    assert_eq!(all, ["edelgold_b_minus", "edelgold_b_plus"]);
    // A complete name is not ambiguous.
    let p = m.parse("bring me the EdelGold B+ housing", None);
    assert!(
        p.entities.iter().all(|e| e.alternatives.is_empty()),
        "{:?}",
        p.entities
    );
}
