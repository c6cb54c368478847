//! Every inheritance rule of §4.1 on the screw example (Figs. 42/43/51).

mod common;
use serde_json::json;
use skillmesh_ontology::{Change, ChangeSet, ValueOrigin};

fn kb() -> skillmesh_ontology::KnowledgeBase {
    common::load("examples/screws")
}

#[test]
fn isa_is_transitive_over_multiple_parents() {
    let kb = kb();
    for c in [
        "Metal_screw",
        "Screw",
        "ObjectEntity",
        "Object",
        "LocationEntity",
        "ScrewableEntity",
        "MagneticEntity",
    ] {
        assert!(kb.isa("MScrew_4mm", c), "MScrew_4mm should be a {c}");
    }
    assert!(kb.isa("WScrew_M6", "Screw"));
    assert!(
        !kb.isa("WScrew_M6", "ScrewableEntity"),
        "Fig. 42: only the metal screw is screwable"
    );
    assert!(!kb.isa("WScrew_M6", "MagneticEntity"));
    assert!(!kb.isa("WScrew_M6", "Cube"));
    // Concepts too.
    assert!(kb.isa("Wood_screw", "LocationEntity"));
    assert!(!kb.isa("Screw", "Wood_screw"));
    assert_eq!(
        kb.instances_of("Screw"),
        vec!["MScrew_4mm", "TCube_10", "WScrew_M6"]
    );
    assert_eq!(kb.instances_of("ScrewableEntity"), vec!["MScrew_4mm"]);
    assert_eq!(kb.instances_of("Cube"), vec!["TCube_10"]);
}

#[test]
fn override_on_a_child_concept_sets_the_inherited_value() {
    let kb = kb();
    let t = kb.property("WScrew_M6", "type").unwrap();
    assert_eq!(t.value, json!("wood"));
    assert_eq!(t.declared_by.as_deref(), Some("Screw"));
    assert_eq!(t.value_from, ValueOrigin::Concept("Wood_screw".into()));
    assert_eq!(kb.value("MScrew_4mm", "type").unwrap(), &json!("metal"));
    // A qualified override (`Screw.type`) on a two-parent concept.
    assert_eq!(kb.value("TCube_10", "type").unwrap(), &json!("machine"));
    // The concept itself shows the placeholder and the override.
    let screw = kb.concept_view("Screw").unwrap();
    let ty = screw.properties.iter().find(|p| p.name == "type").unwrap();
    assert!(ty.value.is_null());
    let wood = kb.concept_view("Wood_screw").unwrap();
    assert_eq!(
        wood.properties
            .iter()
            .find(|p| p.name == "type")
            .unwrap()
            .value,
        json!("wood")
    );
}

#[test]
fn same_named_properties_from_different_parents_are_kept_apart() {
    let kb = kb();
    let dims: Vec<_> = kb
        .properties("TCube_10")
        .unwrap()
        .iter()
        .filter(|p| p.name == "dimension")
        .collect();
    assert_eq!(dims.len(), 2);
    assert_eq!(
        kb.value("TCube_10", "Screw.dimension").unwrap(),
        &json!("M4")
    );
    assert_eq!(
        kb.value("TCube_10", "Cube.dimension").unwrap(),
        &json!("10mm")
    );
    let err = kb
        .property("TCube_10", "dimension")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("ambiguous")
            && err.contains("Cube.dimension")
            && err.contains("Screw.dimension"),
        "{err}"
    );
    // Unambiguous plain names still resolve; qualifiers work for any ancestor.
    assert_eq!(kb.value("TCube_10", "head").unwrap(), &json!("hex"));
    assert_eq!(kb.value("MScrew_4mm", "dimension").unwrap(), &json!("4mm"));
    assert_eq!(
        kb.value("MScrew_4mm", "Object.location").unwrap(),
        &json!("box4")
    );
    assert!(
        kb.property("MScrew_4mm", "Cube.dimension").is_err(),
        "not a Cube"
    );
}

#[test]
fn setting_an_ambiguous_property_is_refused_naming_the_candidates() {
    let mut kb = kb();
    let set = ChangeSet {
        expected_revision: None,
        changes: vec![Change::SetProperty {
            id: "TCube_10".into(),
            property: "dimension".into(),
            value: json!("M5"),
        }],
    };
    let errs = kb.apply(&set).unwrap_err();
    assert_eq!(errs.len(), 1);
    assert_eq!(errs[0].index, Some(0));
    assert_eq!(errs[0].id, "TCube_10");
    assert_eq!(errs[0].field.as_deref(), Some("properties.dimension"));
    assert!(
        errs[0].message.contains("Cube.dimension, Screw.dimension"),
        "{}",
        errs[0].message
    );
}

#[test]
fn instances_may_add_properties_no_concept_declares() {
    let kb = kb();
    let torque = kb.property("MScrew_4mm", "torque").unwrap();
    assert_eq!(torque.value, json!("8Nm"));
    assert_eq!(torque.declared_by, None);
    assert_eq!(torque.value_from, ValueOrigin::Instance);
    let magnetic = kb.property("MScrew_4mm", "magnetic").unwrap();
    assert_eq!(magnetic.declared_by.as_deref(), Some("Metal_screw"));
    assert_eq!(magnetic.value_from, ValueOrigin::Instance);
    assert!(
        kb.property("WScrew_M6", "magnetic").is_err(),
        "wood screws have no magnetic slot"
    );
}

#[test]
fn views_list_ancestors_labels_and_origins() {
    let kb = kb();
    let v = kb.instance_view("MScrew_4mm").unwrap();
    assert_eq!(v.concepts, vec!["Metal_screw"]);
    assert!(v.ancestors.contains(&"MagneticEntity".to_string()));
    assert_eq!(v.labels["de"][0], "Metallschraube 4mm");
    assert!(v.skillset.is_none());
    let c = kb.concept_view("Threaded_cube").unwrap();
    for a in ["Screw", "Cube", "ObjectEntity", "LocationEntity"] {
        assert!(c.ancestors.contains(&a.to_string()), "{a}");
    }
    assert_eq!(c.instances, vec!["TCube_10"]);
    assert!(kb.concept_view("LocationEntity").unwrap().builtin);
    assert!(!c.builtin);
}
