//! The chapter-8 study KB: black pieces only, colours, robots, the snake rule.

mod common;
use serde_json::json;
use skillmesh_ontology::grid::{attach_changes, occupied_cells, snake_cell};
use skillmesh_ontology::{ChangeSet, KnowledgeBase, ValueOrigin};

fn kb() -> KnowledgeBase {
    common::load("study")
}

#[test]
fn pieces_exist_only_in_black_in_the_warehouse() {
    let kb = kb();
    let balls = kb.instances_of("Ball");
    let cubes = kb.instances_of("Cube");
    assert!(balls.len() >= 3 && cubes.len() >= 3);
    for id in balls.iter().chain(&cubes) {
        let c = kb.property(id, "colour").unwrap();
        assert_eq!(c.value, json!("black"), "{id}");
        assert_eq!(
            c.value_from,
            ValueOrigin::Concept("StudyPiece".into()),
            "{id}: the concept's typed default"
        );
        assert_eq!(kb.value(id, "location").unwrap(), &json!("warehouse"));
        for c in [
            "PaintableEntity",
            "GlueableEntity",
            "ScrewableEntity",
            "GraspableEntity",
        ] {
            assert!(kb.isa(id, c), "{id} {c}");
        }
    }
    assert_eq!(kb.value("start_piece", "colour").unwrap(), &json!("grey"));
    for colour in ["red", "green", "blue", "yellow", "black", "grey", "white"] {
        assert!(kb.isa(colour, "Colour"), "{colour}");
    }
    assert_eq!(kb.find_by_label("de", "rot"), vec!["red"]);
}

#[test]
fn robots_cover_warehouse_paint_station_workbench_and_shipping() {
    let kb = kb();
    let t = kb.skillset("transporter_1").unwrap();
    for cap in ["move", "grab", "store"] {
        assert_eq!(t.locations(cap).unwrap().len(), 4, "{cap}");
    }
    let a = kb.skillset("assembler_1").unwrap();
    assert_eq!(
        a.locations("paint").unwrap().iter().collect::<Vec<_>>(),
        vec!["paint_station"]
    );
    assert!(
        a.locations("glue").unwrap().contains("workbench")
            && a.locations("screw").unwrap().contains("workbench")
    );
    assert!(!a.has("move"));
}

#[test]
fn painting_to_an_unknown_colour_is_refused() {
    let mut kb = kb();
    let cs = |v| ChangeSet {
        expected_revision: None,
        changes: vec![skillmesh_ontology::Change::SetProperty {
            id: "ball_1".into(),
            property: "colour".into(),
            value: v,
        }],
    };
    assert!(kb.apply(&cs(json!("red"))).is_ok());
    let errs = kb.apply(&cs(json!("purple"))).unwrap_err();
    assert!(
        errs[0].message.contains("`purple` is not an instance"),
        "{}",
        errs[0]
    );
    let errs = kb.apply(&cs(json!("warehouse"))).unwrap_err();
    assert!(errs[0].message.contains("not a Colour"), "{}", errs[0]);
}

#[test]
fn the_workpiece_grows_like_a_snake() {
    let mut kb = kb();
    let mut attach = |piece: &str, dir: &str| {
        let changes = attach_changes(&kb, "workpiece_1", piece, dir, "glue").unwrap();
        kb.apply(&ChangeSet {
            expected_revision: None,
            changes,
        })
        .unwrap();
        (
            kb.value(piece, "grid_x").unwrap().as_i64().unwrap(),
            kb.value(piece, "grid_y").unwrap().as_i64().unwrap(),
        )
    };
    assert_eq!(attach("ball_1", "right"), (1, 0));
    assert_eq!(attach("cube_1", "top"), (1, 1));
    assert_eq!(attach("ball_2", "left"), (0, 1));
    // Below (0, 1) is the start piece: skipped.
    assert_eq!(attach("cube_2", "bottom"), (0, -1));
    assert_eq!(
        kb.value("workpiece_1", "last_added").unwrap(),
        &json!("cube_2")
    );
    assert_eq!(
        kb.value("cube_2", "location").unwrap(),
        &json!("workpiece_1")
    );
    assert_eq!(kb.location_of("cube_2").as_deref(), Some("workbench"));
    assert_eq!(occupied_cells(&kb, "workpiece_1").unwrap().len(), 5);
    // Right of (0, -1) is free.
    assert_eq!(snake_cell(&kb, "workpiece_1", "right").unwrap(), (1, -1));
    // From (0,-1) going up: (0,0) and (0,1) are taken, (0,2) is free.
    assert_eq!(snake_cell(&kb, "workpiece_1", "top").unwrap(), (0, 2));
    assert!(snake_cell(&kb, "workpiece_1", "nowhere").is_err());
    // Shipping the workpiece takes every attached piece along.
    let ship = skillmesh_ontology::Change::SetProperty {
        id: "workpiece_1".into(),
        property: "location".into(),
        value: json!("shipping"),
    };
    kb.apply(&ChangeSet {
        expected_revision: None,
        changes: vec![ship],
    })
    .unwrap();
    for piece in occupied_cells(&kb, "workpiece_1").unwrap().values() {
        assert_eq!(
            kb.location_of(piece).as_deref(),
            Some("shipping"),
            "{piece}"
        );
    }
}
