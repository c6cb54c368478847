//! The corpus glue over the real task libraries and KBs: which values each slot gets and
//! what they are called.

use skillmesh_nlu::{CorpusSpec, EntityValue, Lang};
use skillmesh_world::corpus_spec;
use std::path::Path;

fn spec(scenario: &str) -> CorpusSpec {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&root.join("tasks").join(scenario))
        .unwrap_or_else(|p| panic!("tasks/{scenario}: {p}"));
    let kb = skillmesh_ontology::fs::load_dir(root.join("kb").join(scenario))
        .unwrap_or_else(|e| panic!("kb/{scenario}: {:?}", e.first().map(|e| e.to_string())));
    corpus_spec(&lib, &kb)
}

fn value<'a>(spec: &'a CorpusSpec, intent: &str, slot: &str, id: &str) -> Option<&'a EntityValue> {
    spec.intents
        .iter()
        .find(|i| i.name == intent)
        .unwrap_or_else(|| panic!("no intent {intent}"))
        .slot(slot)
        .unwrap_or_else(|| panic!("{intent} has no slot {slot}"))
        .values
        .iter()
        .find(|v| v.id == id)
}

fn names(v: &EntityValue, lang: Lang) -> Vec<String> {
    v.synonyms.get(&lang).cloned().unwrap_or_default()
}

#[test]
fn the_real_corpus_checks() {
    for scenario in ["mrk40", "study"] {
        let s = spec(scenario);
        s.check().unwrap_or_else(|e| panic!("{scenario}: {e}"));
        assert!(
            s.intents.len() >= 5,
            "{scenario}: {} intents",
            s.intents.len()
        );
    }
}

#[test]
fn a_kind_nobody_has_built_yet_is_still_understood() {
    let s = spec("mrk40");
    // No FinishedWristwatch exists at start: the concept itself is a value the dialogue
    // resolves to the workpiece once it is finished.
    let watch = value(&s, "ship_object", "object", "finished_wristwatch")
        .expect("the finished watch is a value of ship_object.object");
    assert!(names(watch, Lang::En).contains(&"finished watch".to_string()));
    assert!(names(watch, Lang::De).contains(&"fertige Uhr".to_string()));
    // Kinds that are no finished watch are not offered for shipping by their kind name.
    assert!(value(&s, "ship_object", "object", "housing").is_none());
}

#[test]
fn kinds_of_graspable_things_are_values_but_template_phrasing_is_not() {
    let s = spec("mrk40");
    let housing = value(&s, "bring_object", "object", "housing").expect("housing");
    assert!(names(housing, Lang::De).contains(&"Gehäuse".to_string()));
    // "screws" is how hand_screws is phrased: no value may be called just that.
    for intent in &s.intents {
        for slot in &intent.slots {
            for v in &slot.values {
                for lang in Lang::ALL {
                    for n in names(v, lang) {
                        let lower = n.to_lowercase();
                        assert!(
                            lower != "screws" && lower != "schrauben",
                            "{}.{}: {} is called {n:?}",
                            intent.name,
                            slot.name,
                            v.id
                        );
                    }
                }
            }
        }
    }
    let study = spec("study");
    for kind in ["ball", "cube"] {
        assert!(
            value(&study, "bring_object", "object", kind).is_some(),
            "study: {kind} is a value of bring_object.object"
        );
    }
}

#[test]
fn instances_are_also_called_by_name_and_kind() {
    let s = spec("mrk40");
    let c2 = value(&s, "bring_object", "object", "silverline_c2").expect("silverline_c2");
    let en = names(c2, Lang::En);
    let de = names(c2, Lang::De);
    assert!(en.contains(&"SilverLine C2".to_string()), "{en:?}");
    assert!(en.contains(&"SilverLine C2 housing".to_string()), "{en:?}");
    assert!(de.contains(&"SilverLine C2 Gehäuse".to_string()), "{de:?}");
    assert!(de.contains(&"Gehäuse SilverLine C2".to_string()), "{de:?}");
    // A label that already names the kind is not doubled ("Edelgold B plus housing housing").
    let b = value(&s, "bring_object", "object", "edelgold_b_plus").expect("edelgold_b_plus");
    assert!(names(b, Lang::En)
        .iter()
        .all(|n| !n.to_lowercase().contains("housing housing")));
    let mut seen = std::collections::BTreeSet::new();
    assert!(
        en.iter().all(|n| seen.insert(n.to_lowercase())),
        "no duplicates: {en:?}"
    );
}

#[test]
fn choice_values_that_are_kb_instances_have_their_labels() {
    let study = spec("study");
    let red = value(&study, "paint_object", "colour", "red").expect("red");
    assert_eq!(names(red, Lang::De), ["rot"]);
    let left = value(&study, "glue_object", "direction", "left").expect("left");
    assert!(names(left, Lang::De).contains(&"links".to_string()));
    let s = spec("mrk40");
    let scratches = value(&s, "inspect_object", "aspect", "scratches").expect("scratches");
    assert!(names(scratches, Lang::De).contains(&"Kratzer".to_string()));
    // Robots are no graspable things.
    assert!(value(&s, "bring_object", "object", "yumi_1").is_none());
}
