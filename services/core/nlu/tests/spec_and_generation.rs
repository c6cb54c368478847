//! Spec validation (data-driven, fixtures/spec_errors.yaml) and sentence generation.

use std::collections::BTreeSet;

use serde::Deserialize;
use skillmesh_nlu::generate::{generate, GenerateOptions};
use skillmesh_nlu::{CorpusSpec, Lang};

fn dir() -> &'static str {
    env!("CARGO_MANIFEST_DIR")
}

fn spec(name: &str) -> CorpusSpec {
    CorpusSpec::from_yaml(
        &std::fs::read_to_string(format!("{}/tests/fixtures/{name}", dir())).unwrap(),
    )
    .unwrap()
}

#[derive(Deserialize)]
struct ErrCase {
    error: String,
    spec: String,
}

#[test]
fn spec_errors_name_the_problem() {
    let cases: Vec<ErrCase> = serde_yaml::from_str(
        &std::fs::read_to_string(format!("{}/tests/fixtures/spec_errors.yaml", dir())).unwrap(),
    )
    .unwrap();
    for c in cases {
        let s = CorpusSpec::from_yaml(&c.spec)
            .unwrap_or_else(|e| panic!("fixture does not parse: {e}\n{}", c.spec));
        let e = s.check().map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(&c.error), "got '{e}', want '{}'", c.error);
    }
}

#[test]
fn unknown_spec_fields_are_rejected() {
    let e = CorpusSpec::from_yaml("intents:\n  - { name: a, templates: { en: [x] }, slot: [] }\n")
        .unwrap_err();
    assert!(e.to_string().contains("slot"), "{e}");
    assert!(CorpusSpec::from_yaml("intents:\n  - { name: a, templates: { fr: [x] } }\n").is_err());
}

#[test]
fn fixtures_are_valid() {
    for f in ["mrk40.yaml", "study.yaml", "numbers.yaml"] {
        spec(f).check().unwrap_or_else(|e| panic!("{f}: {e}"));
    }
}

#[test]
fn every_synonym_occurs_and_annotations_match_the_text() {
    for f in ["mrk40.yaml", "study.yaml"] {
        let s = spec(f);
        let samples = generate(&s, &GenerateOptions::default()).unwrap();
        let mut seen: BTreeSet<(String, String, String, Lang)> = BTreeSet::new();
        for smp in &samples {
            for a in &smp.entities {
                let surface: String = smp
                    .text
                    .chars()
                    .skip(a.start)
                    .take(a.end - a.start)
                    .collect();
                seen.insert((
                    smp.intent.clone(),
                    a.slot.clone(),
                    surface.clone(),
                    smp.lang,
                ));
                assert!(
                    !surface.is_empty() && surface.trim() == surface,
                    "{f}: bad span in {:?}",
                    smp.text
                );
            }
        }
        for i in &s.intents {
            for slot in &i.slots {
                for v in &slot.values {
                    for (lang, syns) in &v.synonyms {
                        if !i.templates.get(lang).is_some_and(|t| {
                            t.iter().any(|t| t.contains(&format!("{{{}}}", slot.name)))
                        }) {
                            continue;
                        }
                        for syn in syns {
                            assert!(
                                seen.contains(&(
                                    i.name.clone(),
                                    slot.name.clone(),
                                    syn.clone(),
                                    *lang
                                )),
                                "{f}: {}.{} never says {syn:?} ({lang})",
                                i.name,
                                slot.name
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn slots_sharing_an_entity_type_get_different_values() {
    let samples = generate(&spec("mrk40.yaml"), &GenerateOptions::default()).unwrap();
    let glue: Vec<_> = samples
        .iter()
        .filter(|s| s.intent == "glue_parts" && s.entities.len() == 2)
        .collect();
    assert!(glue.len() > 50);
    for s in glue {
        assert_ne!(s.entities[0].value, s.entities[1].value, "{}", s.text);
    }
}

#[test]
fn generation_is_deterministic_and_seeded() {
    let s = spec("study.yaml");
    let a = generate(&s, &GenerateOptions::default()).unwrap();
    let b = generate(&s, &GenerateOptions::default()).unwrap();
    assert_eq!(a, b);
    let mut other = s.clone();
    other.seed = Some(999);
    let c = generate(&other, &GenerateOptions::default()).unwrap();
    assert_ne!(a, c);
}

#[test]
fn references_and_builtins_are_generated() {
    let samples = generate(&spec("study.yaml"), &GenerateOptions::default()).unwrap();
    assert!(samples
        .iter()
        .any(|s| s.entities.iter().any(|a| a.value == "@it")));
    assert!(samples
        .iter()
        .any(|s| s.entities.iter().any(|a| a.value == "@workpiece")));
    for b in ["affirm", "deny", "cancel", "none"] {
        for l in Lang::ALL {
            assert!(
                samples
                    .iter()
                    .filter(|s| s.intent == b && s.lang == l)
                    .count()
                    >= 5,
                "{b} {l}"
            );
        }
    }
    let numbers = generate(&spec("numbers.yaml"), &GenerateOptions::default()).unwrap();
    assert!(numbers.iter().any(|s| s
        .entities
        .iter()
        .any(|a| a.entity == "number" && a.value.parse::<u64>().is_ok())));
}
