//! `planning_gaps` over the real MRK4.0 KB: nothing missing there, and each removed fact a
//! planner needs is named with its instance and property.

use skillmesh_proto::kb::{Change, ChangeSet};
use skillmesh_world::planning_gaps;
use std::path::Path;

fn mrk40() -> skillmesh_ontology::KnowledgeBase {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../kb/mrk40");
    skillmesh_ontology::fs::load_dir(&dir).expect("kb/mrk40 loads")
}

fn remove(kb: &mut skillmesh_ontology::KnowledgeBase, id: &str, property: &str) {
    kb.apply(&ChangeSet {
        expected_revision: None,
        changes: vec![Change::RemoveProperty {
            id: id.into(),
            property: property.into(),
        }],
    })
    .expect("the property can be removed");
}

#[test]
fn a_complete_kb_has_no_gaps() {
    assert_eq!(planning_gaps(&mrk40()), Vec::<String>::new());
}

#[test]
fn a_place_without_coordinates_and_a_robot_without_location_are_named() {
    let mut kb = mrk40();
    remove(&mut kb, "shipping", "x");
    let robot = kb.robots()[0].clone();
    remove(&mut kb, &robot, "location");
    let gaps = planning_gaps(&kb);
    assert_eq!(gaps.len(), 2, "{gaps:#?}");
    assert!(gaps
        .iter()
        .any(|g| g.starts_with("place `shipping`") && g.contains("`x`/`y`")));
    assert!(gaps
        .iter()
        .any(|g| g.starts_with(&format!("robot `{robot}`")) && g.contains("`location`")));
}
