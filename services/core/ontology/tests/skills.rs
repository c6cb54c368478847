//! Robot skills from concepts (§4.3): built-in and YAML-declared skill concepts,
//! location specs per concept and instance, composition.

use serde_json::json;
use skillmesh_ontology::{KbAnswer, KbQuery, KnowledgeBase};

const CONCEPTS: &str = r#"
WeldSkill:
  parents: [RobotSkill]
Polishing:
  parents: [RobotSkill]
  capability: polish
Welder:
  parents: [Robot, WeldSkill, GrabSkill]
  skills: {weld: [cell_a]}
Cart:
  parents: [Robot, MoveSkill]
  skills: {move: all}
WeldingCart:
  parents: [Welder, Cart, Polishing]
  skills: {weld: all}
"#;

const INSTANCES: &str = r#"
cell_a: {concepts: [Location], properties: {x: 0, y: 0}}
cell_b: {concepts: [Location], properties: {x: 3, y: 4}}
welder_1:
  concepts: [Welder]
  properties: {location: cell_b}
cart_1:
  concepts: [WeldingCart]
  skills: {polish: [cell_a, cell_b]}
  properties: {location: cell_a}
"#;

fn kb() -> KnowledgeBase {
    KnowledgeBase::from_sources(&[("concepts.yaml", CONCEPTS), ("instances.yaml", INSTANCES)])
        .unwrap()
}

#[test]
fn skill_concepts_declared_in_yaml_become_capabilities() {
    let kb = kb();
    assert_eq!(
        kb.capabilities().get("WeldSkill").map(String::as_str),
        Some("weld")
    );
    assert_eq!(
        kb.capabilities().get("Polishing").map(String::as_str),
        Some("polish")
    );
    assert_eq!(
        kb.skill_concept("paint"),
        Some("PaintSkill"),
        "built-ins stay"
    );
    assert_eq!(kb.capabilities().len(), 15);
}

#[test]
fn concept_locations_instance_locations_and_the_robots_own_place() {
    let kb = kb();
    let w = kb.skillset("welder_1").unwrap();
    assert_eq!(
        w.locations("weld").unwrap().iter().collect::<Vec<_>>(),
        vec!["cell_a"]
    );
    // No locations declared for grab: usable where the robot stands.
    assert_eq!(
        w.locations("grab").unwrap().iter().collect::<Vec<_>>(),
        vec!["cell_b"]
    );
    let c = kb.skillset("cart_1").unwrap();
    // The more specific concept (WeldingCart) wins over Welder for weld.
    assert_eq!(c.locations("weld").unwrap().len(), 2);
    assert_eq!(c.locations("move").unwrap().len(), 2);
    assert_eq!(c.locations("polish").unwrap().len(), 2);
    assert_eq!(
        c.locations("grab").unwrap().iter().collect::<Vec<_>>(),
        vec!["cell_a"]
    );
    assert_eq!(c.len(), 4);
    assert!(kb.skillset("cell_a").is_err(), "not a robot");
    assert!(kb.skillset("nobody").is_err());
}

#[test]
fn a_skill_concept_without_a_capability_is_refused() {
    let bad = "Helping:\n  parents: [RobotSkill]\n";
    let errs = KnowledgeBase::from_sources(&[("concepts.yaml", bad)]).unwrap_err();
    assert_eq!(errs[0].to_string(), "concepts.yaml:1: Helping: a skill concept needs `capability:` (or a name ending in `Skill`)");
}

#[test]
fn queries_are_served_through_answer() {
    let kb = kb();
    let q: KbQuery =
        serde_json::from_value(json!({"query": "isa", "id": "cart_1", "concept": "Welder"}))
            .unwrap();
    assert_eq!(kb.answer(&q).unwrap(), KbAnswer::Bool(true));
    let q: KbQuery =
        serde_json::from_value(json!({"query": "instances_of", "concept": "Robot"})).unwrap();
    assert_eq!(
        kb.answer(&q).unwrap(),
        KbAnswer::Ids(vec!["cart_1".into(), "welder_1".into()])
    );
    let q: KbQuery =
        serde_json::from_value(json!({"query": "distance", "from": "welder_1", "to": "cart_1"}))
            .unwrap();
    assert_eq!(kb.answer(&q).unwrap(), KbAnswer::Distance(Some(5.0)));
    let q: KbQuery =
        serde_json::from_value(json!({"query": "skillset", "robot": "welder_1"})).unwrap();
    let KbAnswer::Skillset(s) = kb.answer(&q).unwrap() else {
        panic!("not a skillset")
    };
    assert!(s.has("weld"));
    let q: KbQuery =
        serde_json::from_value(json!({"query": "instances_of", "concept": "Nope"})).unwrap();
    assert!(kb.answer(&q).is_err());
    let q: KbQuery = serde_json::from_value(json!({
        "query": "find", "concepts": ["Robot"], "near": "cell_b",
        "filters": [{"property": "in_service", "op": "eq", "value": true}]
    }))
    .unwrap();
    let KbAnswer::Found(found) = kb.answer(&q).unwrap() else {
        panic!("not found")
    };
    assert_eq!(
        found.iter().map(|f| f.id.as_str()).collect::<Vec<_>>(),
        vec!["welder_1", "cart_1"]
    );
}

#[test]
fn change_sets_have_a_readable_json_form() {
    let text = r#"{"expected_revision": 4, "changes": [
        {"op": "set_property", "id": "edelgold_b_minus", "property": "location", "value": "mobipick_1"},
        {"op": "add_concepts", "id": "edelgold_b_minus", "concepts": ["FinishedWristwatch"]},
        {"op": "remove_instance", "id": "screws_m1_3mm"}
    ]}"#;
    let cs: skillmesh_ontology::ChangeSet = serde_json::from_str(text).unwrap();
    assert_eq!(cs.expected_revision, Some(4));
    assert_eq!(cs.changes.len(), 3);
    assert_eq!(cs.changes[2].target(), "screws_m1_3mm");
}

#[test]
fn fig_50_mobipick_gets_the_skills_of_both_parts() {
    let kb = skillmesh_ontology::load_dir(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../kb/examples/robots"
    ))
    .unwrap();
    let mir = kb.skillset("mir_1").unwrap();
    assert_eq!(mir.capabilities().collect::<Vec<_>>(), vec!["move"]);
    assert_eq!(mir.locations("move").unwrap().len(), 3);
    let mp = kb.skillset("mobipick_1").unwrap();
    assert_eq!(
        mp.capabilities().collect::<Vec<_>>(),
        vec!["grab", "move", "screw"]
    );
    assert!(mp.skills().all(|s| s.locations.len() == 3), "{mp:?}");
}
