//! Edge cases of the YAML format, property resolution and queries.

use serde_json::json;
use skillmesh_ontology::{
    Change, ChangeSet, FilterOp, FindQuery, KnowledgeBase, PropertyFilter, ValueOrigin, ValueType,
};

const CONCEPTS: &str = r#"
Part:
  parents: [Object, GraspableEntity]
  labels: {en: part, de: Teil}
  properties:
    weight_g: {type: number, unit: g, default: 10}
    tags: {type: list, items: string}
    home: {type: ref, concept: Location}
    note: null
Heavy:
  parents: [Part]
  override: {weight_g: 500}
Mover:
  parents: [Robot, MoveSkill, GrabSkill]
  skills: {move: zone_1, grab: all}
"#;

const INSTANCES: &str = r#"
a: {concepts: [Location], properties: {x: 0, y: 0}}
b: {concepts: [Location], properties: {x: 10, y: 0}}
c: {concepts: [Location], properties: {x: 20, y: 0}}
zone_1: {concepts: [Zone], properties: {locations: [a, b]}}
p1:
  concepts: [Part]
  labels: {en: [first part, part one]}
  properties: {location: a, home: a, tags: [red, small]}
p2:
  concepts: [Heavy]
  properties: {location: c, tags: [blue]}
p3:
  concepts: [Part]
  properties: {location: m1}
m1:
  concepts: [Mover]
  properties: {location: b}
"#;

fn kb() -> KnowledgeBase {
    KnowledgeBase::from_sources(&[("concepts.yaml", CONCEPTS), ("instances.yaml", INSTANCES)])
        .unwrap()
}

fn one(change: Change) -> ChangeSet {
    ChangeSet {
        expected_revision: None,
        changes: vec![change],
    }
}

#[test]
fn declaration_forms_and_single_name_shorthands() {
    let kb = kb();
    let c = kb.concept("Part").unwrap();
    assert_eq!(c.properties["weight_g"].value_type, ValueType::Number);
    assert_eq!(c.properties["weight_g"].unit.as_deref(), Some("g"));
    assert_eq!(c.properties["tags"].items, Some(ValueType::String));
    assert_eq!(c.properties["home"].concept.as_deref(), Some("Location"));
    assert_eq!(c.properties["note"].value_type, ValueType::Any);
    assert_eq!(c.labels["en"], vec!["part"]);
    // A zone as a single name.
    let s = kb.skillset("m1").unwrap();
    assert_eq!(
        s.locations("move").unwrap().iter().collect::<Vec<_>>(),
        vec!["a", "b"]
    );
    assert_eq!(s.locations("grab").unwrap().len(), 3);
}

#[test]
fn defaults_overrides_and_removing_an_instance_value() {
    let mut kb = kb();
    let w = kb.property("p1", "weight_g").unwrap();
    assert_eq!(
        (w.value.clone(), w.value_from.clone()),
        (json!(10), ValueOrigin::Concept("Part".into()))
    );
    assert_eq!(kb.value("p2", "weight_g").unwrap(), &json!(500));
    kb.apply(&one(Change::SetProperty {
        id: "p2".into(),
        property: "weight_g".into(),
        value: json!(750),
    }))
    .unwrap();
    assert_eq!(
        kb.property("p2", "weight_g").unwrap().value_from,
        ValueOrigin::Instance
    );
    kb.apply(&one(Change::RemoveProperty {
        id: "p2".into(),
        property: "weight_g".into(),
    }))
    .unwrap();
    let w = kb.property("p2", "weight_g").unwrap();
    assert_eq!(
        (w.value.clone(), w.value_from.clone()),
        (json!(500), ValueOrigin::Concept("Heavy".into()))
    );
    let errs = kb
        .apply(&one(Change::RemoveProperty {
            id: "p2".into(),
            property: "weight_g".into(),
        }))
        .unwrap_err();
    assert_eq!(errs[0].field.as_deref(), Some("properties.weight_g"));
}

#[test]
fn diamonds_share_one_slot() {
    let kb = kb();
    let locs: Vec<_> = kb
        .properties("m1")
        .unwrap()
        .iter()
        .filter(|p| p.name == "location")
        .collect();
    assert_eq!(locs.len(), 1, "Robot and LocationEntity: one `location`");
    assert_eq!(locs[0].declared_by.as_deref(), Some("LocationEntity"));
}

#[test]
fn typed_references_and_lists_are_checked_on_change() {
    let mut kb = kb();
    let set = |p: &str, v| {
        one(Change::SetProperty {
            id: "p1".into(),
            property: p.into(),
            value: v,
        })
    };
    let e = kb.apply(&set("home", json!("p2"))).unwrap_err();
    assert!(e[0].message.contains("`p2` is not a Location"), "{}", e[0]);
    let e = kb.apply(&set("tags", json!(["red", 3]))).unwrap_err();
    assert!(e[0].message.contains("list of string"), "{}", e[0]);
    let e = kb.apply(&set("Cube.size", json!(1))).unwrap_err();
    assert!(e[0].message.contains("`Cube` is not a concept"), "{}", e[0]);
    assert_eq!(
        e[0].to_string(),
        "change #0: p1.properties.Cube.size: `Cube` is not a concept of this entity"
    );
    // Null is always allowed: the value becomes unassigned.
    kb.apply(&set("home", json!(null))).unwrap();
    assert!(kb.value("p1", "home").unwrap().is_null());
}

#[test]
fn labels_can_be_replaced_and_must_not_be_empty() {
    let mut kb = kb();
    let labels = [
        ("en".to_string(), vec!["the first part".to_string()]),
        ("de".to_string(), vec!["erstes Teil".to_string()]),
    ];
    kb.apply(&one(Change::SetLabels {
        id: "p1".into(),
        labels: labels.into(),
    }))
    .unwrap();
    assert_eq!(kb.display_label("p1", "de"), "erstes Teil");
    assert_eq!(
        kb.display_label("p1", "fr"),
        "the first part",
        "falls back to English"
    );
    assert_eq!(kb.display_label("p3", "en"), "p3", "falls back to the id");
    let e = kb
        .apply(&one(Change::SetLabels {
            id: "p1".into(),
            labels: [("en".to_string(), vec![" ".to_string()])].into(),
        }))
        .unwrap_err();
    assert_eq!(e[0].field.as_deref(), Some("labels.en"));
}

#[test]
fn find_filters_and_carried_objects() {
    let kb = kb();
    let find = |filters: Vec<PropertyFilter>| -> Vec<String> {
        let q = FindQuery {
            concepts: vec!["Part".into()],
            filters,
            near: Some("a".into()),
            limit: None,
        };
        kb.find(&q).unwrap().into_iter().map(|f| f.id).collect()
    };
    let f = |property: &str, op, value| PropertyFilter {
        property: property.into(),
        op,
        value,
    };
    // p3 is on the robot m1 at b (10 m), p2 at c (20 m).
    assert_eq!(find(vec![]), vec!["p1", "p3", "p2"]);
    assert_eq!(
        find(vec![f("tags", FilterOp::Contains, json!("red"))]),
        vec!["p1"]
    );
    assert_eq!(
        find(vec![f("tags", FilterOp::Missing, json!(null))]),
        vec!["p3"]
    );
    assert_eq!(
        find(vec![f("home", FilterOp::Exists, json!(null))]),
        vec!["p1"]
    );
    assert_eq!(
        find(vec![f("weight_g", FilterOp::Gt, json!(100))]),
        vec!["p2"]
    );
    assert_eq!(
        find(vec![f("weight_g", FilterOp::Ne, json!(10))]),
        vec!["p2"]
    );
    assert_eq!(
        find(vec![f("nonexistent", FilterOp::Eq, json!(1))]),
        Vec::<String>::new()
    );
    assert_eq!(
        kb.nearest(&["Part"], &[], "c").unwrap().as_deref(),
        Some("p2")
    );
    assert_eq!(kb.location_of("p3").as_deref(), Some("b"));
    assert_eq!(kb.distance("p3", "p2"), Some(10.0));
}

#[test]
fn instance_ids_may_not_contain_key_expression_characters() {
    let errs =
        KnowledgeBase::from_sources(&[("instances.yaml", "bad id:\n  concepts: [Location]\n")])
            .unwrap_err();
    assert_eq!(errs[0].line, 1);
    assert!(errs[0].message.contains("whitespace"), "{}", errs[0]);
    let errs = KnowledgeBase::from_sources(&[("instances.yaml", "a/b:\n  concepts: [Location]\n")])
        .unwrap_err();
    assert!(errs[0].message.contains('/'), "{}", errs[0]);
}

#[test]
fn unknown_declared_types_are_reported_where_written() {
    let src = "Part:\n  parents: [Object]\n  properties:\n    size: {type: colour}\n";
    let errs = KnowledgeBase::from_sources(&[("concepts.yaml", src)]).unwrap_err();
    assert_eq!(
        errs[0].to_string(),
        "concepts.yaml:4: Part.properties.size.type: unknown type \"colour\""
    );
}

#[test]
fn a_redeclared_location_shadows_the_inherited_one_for_positions() {
    let concepts = "Shelf:\n  parents: [Object]\n  properties:\n    location: {type: ref, concept: Location}\n";
    let instances = "a: {concepts: [Location], properties: {x: 1, y: 2}}\nbox: {concepts: [Shelf], properties: {Shelf.location: a}}\n";
    let kb =
        KnowledgeBase::from_sources(&[("concepts.yaml", concepts), ("instances.yaml", instances)])
            .unwrap();
    assert_eq!(
        kb.properties("box")
            .unwrap()
            .iter()
            .filter(|p| p.name == "location")
            .count(),
        2
    );
    assert_eq!(
        kb.value("box", "location").unwrap(),
        &json!("a"),
        "the child's declaration shadows"
    );
    assert_eq!(kb.position("box"), Some((1.0, 2.0)));
}

#[test]
fn aliases_cannot_be_redefined() {
    let errs =
        KnowledgeBase::from_sources(&[("concepts.yaml", "Object:\n  parents: []\n")]).unwrap_err();
    assert!(errs[0].message.contains("built-in"), "{}", errs[0]);
}

#[test]
fn the_kb_can_be_shared_between_threads() {
    fn assert_send_sync<T: Send + Sync + Clone>() {}
    assert_send_sync::<KnowledgeBase>();
}
