//! Change sets (atomic, validated like loading, revisioned), snapshots, copies.

mod common;
use serde_json::json;
use skillmesh_ontology::{
    Change, ChangeSet, ConceptDef, InstanceDef, KbSnapshot, KnowledgeBase, LocationSpec,
};

fn kb() -> KnowledgeBase {
    common::load("mrk40")
}

fn set(changes: Vec<Change>) -> ChangeSet {
    ChangeSet {
        expected_revision: None,
        changes,
    }
}

fn set_prop(id: &str, property: &str, value: serde_json::Value) -> Change {
    Change::SetProperty {
        id: id.into(),
        property: property.into(),
        value,
    }
}

#[test]
fn a_bad_change_leaves_the_kb_and_its_revision_unchanged() {
    let mut kb = kb();
    let before = kb.snapshot();
    let errs = kb
        .apply(&set(vec![
            set_prop("edelgold_b_minus", "location", json!("workbench")),
            set_prop("edelgold_b_minus", "weight_g", json!("heavy")),
        ]))
        .unwrap_err();
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert_eq!(errs[0].index, Some(1));
    assert_eq!(errs[0].id, "edelgold_b_minus");
    assert_eq!(errs[0].field.as_deref(), Some("properties.weight_g"));
    assert!(errs[0].message.contains("expected number"), "{}", errs[0]);
    assert_eq!(kb.revision(), 0);
    assert_eq!(
        kb.value("edelgold_b_minus", "location").unwrap(),
        &json!("storage")
    );
    assert_eq!(kb.snapshot(), before);
    // The good change alone goes through.
    assert_eq!(
        kb.apply(&set(vec![set_prop(
            "edelgold_b_minus",
            "location",
            json!("workbench")
        )])),
        Ok(1)
    );
    assert_eq!(
        kb.value("edelgold_b_minus", "location").unwrap(),
        &json!("workbench")
    );
    assert_eq!(
        kb.property("edelgold_b_minus", "location")
            .unwrap()
            .declared_by
            .as_deref(),
        Some("LocationEntity")
    );
}

#[test]
fn expected_revision_must_match() {
    let mut kb = kb();
    let mut cs = set(vec![set_prop("mobipick_1", "in_service", json!(false))]);
    cs.expected_revision = Some(3);
    let errs = kb.apply(&cs).unwrap_err();
    assert_eq!(errs[0].index, None);
    assert!(errs[0].message.contains("revision conflict"), "{}", errs[0]);
    assert_eq!(kb.value("mobipick_1", "in_service").unwrap(), &json!(true));
    cs.expected_revision = Some(0);
    assert_eq!(kb.apply(&cs), Ok(1));
    assert!(
        kb.apply(&cs).is_err(),
        "same expected revision again is stale"
    );
    assert_eq!(
        kb.apply(&ChangeSet::default()),
        Ok(1),
        "an empty set changes nothing"
    );
}

#[test]
fn a_housing_becomes_a_finished_wristwatch_and_back() {
    let mut kb = kb();
    let add = Change::AddConcepts {
        id: "edelgold_b_minus".into(),
        concepts: vec!["FinishedWristwatch".into()],
    };
    kb.apply(&set(vec![add])).unwrap();
    assert!(
        kb.isa("edelgold_b_minus", "FinishedWristwatch")
            && kb.isa("edelgold_b_minus", "ObjectEntity")
    );
    assert_eq!(
        kb.instances_of("FinishedWristwatch"),
        vec!["edelgold_b_minus"]
    );
    let rm = Change::RemoveConcepts {
        id: "edelgold_b_minus".into(),
        concepts: vec!["FinishedWristwatch".into()],
    };
    kb.apply(&set(vec![rm.clone()])).unwrap();
    assert!(kb.instances_of("FinishedWristwatch").is_empty());
    let errs = kb.apply(&set(vec![rm])).unwrap_err();
    assert_eq!(
        (errs[0].index, errs[0].field.as_deref()),
        (Some(0), Some("concepts"))
    );
}

#[test]
fn errors_name_the_change_the_id_and_the_field() {
    let mut kb = kb();
    let errs = kb
        .apply(&set(vec![
            set_prop("nothing_here", "location", json!("storage")),
            Change::AddInstance {
                instance: InstanceDef {
                    id: "w1".into(),
                    concepts: vec!["Wristwatch".into()],
                    ..Default::default()
                },
            },
        ]))
        .unwrap_err();
    assert_eq!(errs[0].index, Some(0));
    assert_eq!(errs[0].id, "nothing_here");
    // Structural errors stop before validation; fix the first to see the second.
    let errs = kb
        .apply(&set(vec![Change::AddInstance {
            instance: InstanceDef {
                id: "w1".into(),
                concepts: vec!["Wristwatch".into()],
                ..Default::default()
            },
        }]))
        .unwrap_err();
    assert_eq!(
        (errs[0].index, errs[0].id.as_str(), errs[0].field.as_deref()),
        (Some(0), "w1", Some("concepts"))
    );
    assert!(errs[0].message.contains("unknown concept `Wristwatch`"));
    // Removing something still referenced blames the removal.
    let errs = kb
        .apply(&set(vec![
            set_prop("mobipick_1", "in_service", json!(false)),
            Change::RemoveInstance {
                id: "storage".into(),
            },
        ]))
        .unwrap_err();
    assert!(errs.iter().all(|e| e.index == Some(1)), "{errs:#?}");
    assert!(errs
        .iter()
        .any(|e| e.id == "edelgold_b_minus" && e.field.as_deref() == Some("properties.location")));
    assert_eq!(kb.revision(), 0);
}

#[test]
fn tbox_changes_at_run_time_and_new_locations_reach_skillsets() {
    let mut kb = kb();
    let concept = ConceptDef {
        name: "Wristwatch".into(),
        parents: vec!["FinishedWristwatch".into()],
        ..Default::default()
    };
    let watch = InstanceDef {
        id: "watch_1".into(),
        concepts: vec!["Wristwatch".into()],
        properties: [("location".to_string(), json!("mobipick_1"))].into(),
        labels: [("en".to_string(), vec!["my watch".to_string()])].into(),
        ..Default::default()
    };
    let bay = InstanceDef {
        id: "bay_6".into(),
        concepts: vec!["Location".into()],
        properties: [
            ("x".to_string(), json!(20.0)),
            ("y".to_string(), json!(0.0)),
        ]
        .into(),
        ..Default::default()
    };
    let rev = kb
        .apply(&set(vec![
            Change::AddConcept { concept },
            Change::AddInstance { instance: watch },
            Change::AddInstance { instance: bay },
        ]))
        .unwrap();
    assert_eq!(rev, 1);
    assert!(kb.isa("watch_1", "FinishedWristwatch"));
    // Carried by MobiPick: the watch is where the robot is.
    assert_eq!(kb.location_of("watch_1").as_deref(), Some("workbench"));
    assert_eq!(kb.position("watch_1"), kb.position("workbench"));
    // "all locations" now includes the new bay; stationary skills do not.
    assert!(kb
        .skillset("mobipick_1")
        .unwrap()
        .locations("move")
        .unwrap()
        .contains("bay_6"));
    assert!(!kb
        .skillset("mavic_1")
        .unwrap()
        .locations("move")
        .unwrap()
        .contains("bay_6"));
    assert_eq!(
        kb.skillset("sawyer_1")
            .unwrap()
            .locations("grab")
            .unwrap()
            .len(),
        1
    );
    // Moving Sawyer moves its default (location-bound) skill.
    kb.apply(&set(vec![set_prop("sawyer_1", "location", json!("bay_6"))]))
        .unwrap();
    assert!(kb
        .skillset("sawyer_1")
        .unwrap()
        .locations("grab")
        .unwrap()
        .contains("bay_6"));
    // The drone's zone is data: widen it and the drone's skills follow.
    kb.apply(&set(vec![set_prop(
        "drone_zone",
        "locations",
        json!(["storage", "shipping"]),
    )]))
    .unwrap();
    let moves = kb
        .skillset("mavic_1")
        .unwrap()
        .locations("move")
        .unwrap()
        .clone();
    assert_eq!(
        moves.into_iter().collect::<Vec<_>>(),
        vec!["shipping", "storage"]
    );
    // A zone may list only locations.
    let errs = kb
        .apply(&set(vec![set_prop(
            "drone_zone",
            "locations",
            json!(["mobipick_1"]),
        )]))
        .unwrap_err();
    assert!(errs[0].message.contains("not a Location"), "{}", errs[0]);
}

#[test]
fn robot_instances_narrow_skills_and_refuse_unknown_locations() {
    let mut kb = kb();
    let narrow = InstanceDef {
        id: "mobipick_2".into(),
        concepts: vec!["MobiPick".into()],
        skills: [(
            "grab".to_string(),
            LocationSpec::Only(vec!["storage".into()]),
        )]
        .into(),
        properties: [("location".to_string(), json!("storage"))].into(),
        ..Default::default()
    };
    kb.apply(&set(vec![Change::AddInstance { instance: narrow }]))
        .unwrap();
    let s = kb.skillset("mobipick_2").unwrap();
    assert_eq!(s.locations("grab").unwrap().len(), 1);
    assert_eq!(s.locations("move").unwrap().len(), 5);
    let bad = InstanceDef {
        id: "mobipick_3".into(),
        concepts: vec!["MobiPick".into()],
        skills: [("grab".to_string(), LocationSpec::Only(vec!["mars".into()]))].into(),
        ..Default::default()
    };
    let errs = kb
        .apply(&set(vec![Change::AddInstance { instance: bad }]))
        .unwrap_err();
    assert_eq!(errs[0].field.as_deref(), Some("skills.grab"));
    assert!(errs[0].message.contains("unknown location `mars`"));
}

#[test]
fn copies_are_independent() {
    let kb = kb();
    let mut copy = kb.clone();
    copy.apply(&set(vec![set_prop(
        "edelgold_b_minus",
        "location",
        json!("mobipick_1"),
    )]))
    .unwrap();
    assert_eq!(
        kb.value("edelgold_b_minus", "location").unwrap(),
        &json!("storage")
    );
    assert_eq!(
        copy.value("edelgold_b_minus", "location").unwrap(),
        &json!("mobipick_1")
    );
    assert_eq!((kb.revision(), copy.revision()), (0, 1));
}

#[test]
fn snapshot_round_trips_through_json() {
    let mut kb = kb();
    kb.apply(&set(vec![set_prop(
        "crystalclear_45mm",
        "location",
        json!("yumi_cell"),
    )]))
    .unwrap();
    let snap = kb.snapshot();
    assert_eq!(snap.revision, 1);
    assert!(
        snap.concepts.iter().all(|c| !kb.is_builtin(&c.name)),
        "built-ins are implied"
    );
    let text = serde_json::to_string(&snap).unwrap();
    let back: KbSnapshot = serde_json::from_str(&text).unwrap();
    let kb2 = KnowledgeBase::from_snapshot(&back).unwrap();
    assert_eq!(kb2.snapshot(), snap);
    assert_eq!(kb2.revision(), 1);
    for id in kb.instance_ids() {
        assert_eq!(
            kb2.instance_view(id).unwrap(),
            kb.instance_view(id).unwrap(),
            "{id}"
        );
    }
    for robot in kb.robots() {
        assert_eq!(kb2.skillset(&robot).unwrap(), kb.skillset(&robot).unwrap());
    }
    // A broken snapshot is refused with the problem named.
    let mut broken = snap.clone();
    broken.instances[0].concepts = vec!["NoSuchConcept".into()];
    let errs = KnowledgeBase::from_snapshot(&broken).unwrap_err();
    assert!(
        errs[0]
            .to_string()
            .contains("unknown concept `NoSuchConcept`"),
        "{}",
        errs[0]
    );
}

#[test]
fn a_burst_applied_through_a_revision_equals_its_change_sets_one_by_one() {
    let sets = vec![
        set(vec![set_prop(
            "edelgold_b_minus",
            "location",
            json!("mobipick_1"),
        )]),
        set(vec![set_prop("mobipick_1", "location", json!("workbench"))]),
        set(vec![]),
        set(vec![set_prop(
            "edelgold_b_minus",
            "location",
            json!("workbench"),
        )]),
    ];
    let mut one_by_one = kb();
    for s in &sets {
        one_by_one.apply(s).unwrap();
    }
    let start = kb();
    let all = set(sets.iter().flat_map(|s| s.changes.clone()).collect());
    // The KB of record counted the empty set too: revisions are the mirror's to take.
    let burst = start.applied_through(&all, 4).unwrap();
    assert_eq!(burst.revision(), 4);
    assert_eq!(burst.snapshot().instances, one_by_one.snapshot().instances);
    assert_eq!(
        burst.location_of("edelgold_b_minus"),
        one_by_one.location_of("edelgold_b_minus")
    );
    assert_eq!(start.revision(), 0, "the KB it started from is untouched");
    assert_eq!(
        start.value("edelgold_b_minus", "location").unwrap(),
        &json!("storage")
    );
    // A revision that is not newer is refused.
    let one = set(vec![set_prop("mobipick_1", "location", json!("storage"))]);
    assert!(burst.applied_through(&one, 4).is_err());
    // A bad change in a burst is refused as a whole.
    let bad = set(vec![
        set_prop("mobipick_1", "location", json!("storage")),
        set_prop("edelgold_b_minus", "weight_g", json!("heavy")),
    ]);
    assert!(burst.applied_through(&bad, 6).is_err());
    // An empty burst only moves the revision.
    let empty = burst.applied_through(&set(vec![]), 5).unwrap();
    assert_eq!(empty.revision(), 5);
    assert_eq!(empty.snapshot().instances, burst.snapshot().instances);
}

#[test]
fn incremental_applies_agree_with_a_full_rebuild() {
    let mut kb = kb();
    let steps = vec![
        vec![set_prop(
            "edelgold_b_minus",
            "location",
            json!("mobipick_1"),
        )],
        vec![set_prop("mobipick_1", "location", json!("yumi_cell"))],
        vec![Change::AddConcepts {
            id: "edelgold_b_minus".into(),
            concepts: vec!["FinishedWristwatch".into()],
        }],
        vec![Change::RemoveInstance {
            id: "screws_m1_5mm".into(),
        }],
        vec![set_prop("drone_zone", "locations", json!(["storage"]))],
        vec![Change::RemoveProperty {
            id: "sawyer_1".into(),
            property: "in_service".into(),
        }],
    ];
    for (n, changes) in steps.into_iter().enumerate() {
        kb.apply(&set(changes))
            .unwrap_or_else(|e| panic!("step {n}: {e:?}"));
        let full = KnowledgeBase::from_snapshot(&kb.snapshot()).unwrap();
        for id in kb.instance_ids() {
            assert_eq!(
                kb.instance_view(id).unwrap(),
                full.instance_view(id).unwrap(),
                "step {n}: {id}"
            );
        }
        for c in ["Robot", "WatchComponent", "FinishedWristwatch", "Location"] {
            assert_eq!(kb.instances_of(c), full.instances_of(c), "step {n}: {c}");
        }
    }
    assert!(kb.instance("screws_m1_5mm").is_none());
    assert_eq!(
        kb.skillset("mavic_1")
            .unwrap()
            .locations("grab")
            .unwrap()
            .len(),
        1
    );
}

#[test]
fn every_problem_of_a_change_set_is_reported() {
    let mut kb = kb();
    let errs = kb
        .apply(&set(vec![
            set_prop("edelgold_b_minus", "weight_g", json!("heavy")),
            set_prop("crystalclear_45mm", "location", json!("the_moon")),
            Change::AddConcept {
                concept: ConceptDef {
                    name: "Gadget".into(),
                    parents: vec!["Gizmo".into()],
                    ..Default::default()
                },
            },
        ]))
        .unwrap_err();
    let mut got: Vec<(Option<usize>, String, Option<String>)> = errs
        .iter()
        .map(|e| (e.index, e.id.clone(), e.field.clone()))
        .collect();
    got.sort();
    assert_eq!(
        got,
        vec![
            (
                Some(0),
                "edelgold_b_minus".into(),
                Some("properties.weight_g".into())
            ),
            (
                Some(1),
                "crystalclear_45mm".into(),
                Some("properties.location".into())
            ),
            (Some(2), "Gadget".into(), Some("parents".into())),
        ],
        "{errs:#?}"
    );
    assert_eq!(kb.revision(), 0);
    assert!(kb.concept("Gadget").is_none());
}
