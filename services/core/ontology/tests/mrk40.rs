//! The MRK4.0 KB (thesis chapter 7): skillsets equal Table 4, interface checks, find.

mod common;
use serde_json::json;
use skillmesh_ontology::{FilterOp, FindQuery, KnowledgeBase, PropertyFilter};
use std::collections::{BTreeMap, BTreeSet};

fn kb() -> KnowledgeBase {
    common::load("mrk40")
}

/// DESIGN.md §5 Table 4 (thesis Table 4), locations by their thesis number.
type Row = (&'static str, &'static [(&'static str, &'static [i64])]);
const TABLE_4: &[Row] = &[
    (
        "mobipick_1",
        &[
            ("grab", &[1, 2, 3, 4, 5]),
            ("move", &[1, 2, 3, 4, 5]),
            ("store", &[1, 2, 3, 4, 5]),
        ],
    ),
    ("yumi_1", &[("glue", &[2]), ("inspect", &[2])]),
    (
        "mavic_1",
        &[
            ("grab", &[1, 2, 3, 4]),
            ("move", &[1, 2, 3, 4]),
            ("store", &[1, 2, 3, 4]),
        ],
    ),
    ("sawyer_1", &[("grab", &[5])]),
    ("kuka_1", &[("inspect", &[3])]),
    (
        "mir_toolbox_1",
        &[("move", &[1, 2, 3, 4, 5]), ("store", &[1, 2, 3, 4, 5])],
    ),
    (
        "baxter_1",
        &[("grab", &[1, 2, 3, 4, 5]), ("move", &[1, 2, 3, 4, 5])],
    ),
];

#[test]
fn skillsets_of_the_seven_robots_equal_table_4() {
    let kb = kb();
    let by_number: BTreeMap<i64, String> = kb
        .locations()
        .into_iter()
        .map(|l| (kb.value(&l, "number").unwrap().as_i64().unwrap(), l))
        .collect();
    assert_eq!(by_number.len(), 5);
    assert_eq!(kb.robots().len(), TABLE_4.len());
    for (robot, skills) in TABLE_4 {
        let got = kb.skillset(robot).unwrap();
        let want: BTreeMap<String, BTreeSet<String>> = skills
            .iter()
            .map(|(c, nums)| {
                (
                    c.to_string(),
                    nums.iter().map(|n| by_number[n].clone()).collect(),
                )
            })
            .collect();
        assert_eq!(got.0, want, "skillset of {robot}");
    }
}

#[test]
fn mobipick_gains_store_by_composition() {
    let kb = kb();
    // Neither part has store; the composition does (Fig. 79).
    assert!(kb.isa("MiR200", "MoveSkill") && !kb.isa("MiR200", "StoreSkill"));
    assert!(kb.isa("URArm", "GrabSkill") && !kb.isa("URArm", "StoreSkill"));
    assert!(kb.isa("mobipick_1", "StoreSkill"));
    assert!(kb.isa("mobipick_1", "MiR200") && kb.isa("mobipick_1", "URArm"));
    // Properties come from both parts.
    assert_eq!(kb.value("mobipick_1", "speed_mps").unwrap(), &json!(1.1));
    assert_eq!(
        kb.value("mobipick_1", "gripper").unwrap(),
        &json!("textile")
    );
    assert_eq!(
        kb.value("baxter_1", "vendor").unwrap(),
        &json!("Rethink Robotics / Dataspeed")
    );
    assert_eq!(kb.skill_concept("store"), Some("StoreSkill"));
    assert_eq!(
        kb.capabilities().get("MoveSkill").map(String::as_str),
        Some("move")
    );
}

#[test]
fn components_and_labels() {
    let kb = kb();
    for id in [
        "edelgold_b_minus",
        "edelgold_a_plus",
        "berger_classic",
        "precise_clock_a3",
        "precise_clock_b2",
        "crystalclear_45mm",
        "crystalclear_40mm",
        "brown_leather_band",
        "black_leather_band",
        "steel_band",
    ] {
        assert_eq!(kb.value(id, "location").unwrap(), &json!("storage"), "{id}");
        assert!(kb.value(id, "weight_g").unwrap().is_number(), "{id}");
        assert!(
            kb.labels(id).unwrap().contains_key("en") && kb.labels(id).unwrap().contains_key("de"),
            "{id}"
        );
    }
    assert_eq!(kb.display_label("edelgold_b_minus", "en"), "EdelGold B-");
    assert_eq!(
        kb.find_by_label("en", "edelgold b minus"),
        vec!["edelgold_b_minus"]
    );
    assert_eq!(
        kb.value("edelgold_b_minus", "manufacturer").unwrap(),
        &json!("Edelmeier")
    );
    assert!(
        kb.isa("edelgold_b_minus", "GlueableEntity") && kb.isa("edelgold_b_minus", "GoldFinish")
    );
    assert!(!kb.isa("berger_classic", "GlueableEntity"));
    assert_eq!(
        kb.value("edelgold_b_minus", "required_gripper").unwrap(),
        &json!("textile")
    );
    assert!(kb.property("berger_classic", "required_gripper").is_err());
    assert!(kb.concept("FinishedWristwatch").is_some());
    // The drone cannot carry a housing.
    let limit = kb
        .value("mavic_1", "carry_limit_g")
        .unwrap()
        .as_f64()
        .unwrap();
    assert!(
        kb.value("edelgold_b_minus", "weight_g")
            .unwrap()
            .as_f64()
            .unwrap()
            > limit
    );
}

#[test]
fn interface_checks_decide_what_fits() {
    let kb = kb();
    assert!(kb.fits("crystalclear_45mm", "edelgold_b_minus").unwrap());
    assert!(!kb.fits("crystalclear_40mm", "edelgold_b_minus").unwrap());
    assert!(kb.fits("precise_clock_a3", "edelgold_b_minus").unwrap());
    // Same size, but Berger housings cannot be glued and B2 is glued only.
    let r = kb.fit_report("precise_clock_b2", "berger_classic").unwrap();
    assert!(!r.fits);
    assert!(
        r.checks
            .iter()
            .any(|c| !c.ok && c.left.ends_with("hc_joining")),
        "{r:?}"
    );
    assert!(kb.fits("precise_clock_b2", "edelgold_a_plus").unwrap());
    assert!(kb.fits("brown_leather_band", "edelgold_b_minus").unwrap());
    assert!(!kb.fits("black_leather_band", "edelgold_b_minus").unwrap());
    // Screws: diameter must match, length must not exceed the hole depth.
    assert_eq!(
        kb.fitting("edelgold_b_minus", "WatchScrew").unwrap(),
        vec!["screws_m1_3mm"]
    );
    assert_eq!(
        kb.fitting("berger_classic", "WatchScrew").unwrap(),
        vec!["screws_m1_2_3mm"]
    );
    let long = kb.fit_report("screws_m1_5mm", "edelgold_b_minus").unwrap();
    assert!(!long.fits);
    let failed: Vec<_> = long.checks.iter().filter(|c| !c.ok).collect();
    assert_eq!(failed.len(), 1, "{long:?}");
    assert!(
        failed[0].left.contains("screw_length_mm") && failed[0].right.contains("hole_depth_mm")
    );
    // Argument order does not matter.
    assert!(!kb.fits("edelgold_b_minus", "screws_m1_5mm").unwrap());
    // Nothing says whether a screw fits a cover glass.
    assert!(kb.fits("screws_m1_3mm", "crystalclear_45mm").is_err());
}

#[test]
fn find_sorts_nearest_first_with_ties_by_id() {
    let kb = kb();
    let q = FindQuery {
        concepts: vec!["Robot".into()],
        filters: vec![PropertyFilter {
            property: "in_service".into(),
            op: FilterOp::Eq,
            value: json!(true),
        }],
        near: Some("yumi_cell".into()),
        limit: None,
    };
    let found = kb.find(&q).unwrap();
    let ids: Vec<&str> = found.iter().map(|f| f.id.as_str()).collect();
    // yumi at 0 m; storage robots (baxter, mavic, mir) at 6 m tie → by id; kuka 5 m...
    assert_eq!(ids[0], "yumi_1");
    assert_eq!(found[0].distance_m, Some(0.0));
    let d: Vec<f64> = found.iter().map(|f| f.distance_m.unwrap()).collect();
    assert!(d.windows(2).all(|w| w[0] <= w[1]), "{d:?}");
    let at_storage: Vec<&str> = found
        .iter()
        .filter(|f| f.distance_m == Some(6.0))
        .map(|f| f.id.as_str())
        .collect();
    assert_eq!(at_storage, vec!["baxter_1", "mavic_1", "mir_toolbox_1"]);
    // Property filters: cover glasses of 45 mm.
    let q = FindQuery {
        concepts: vec!["CoverGlass".into()],
        filters: vec![PropertyFilter {
            property: "glass_diameter_mm".into(),
            op: FilterOp::Ge,
            value: json!(42),
        }],
        near: Some("workbench".into()),
        limit: Some(5),
    };
    let ids: Vec<String> = kb.find(&q).unwrap().into_iter().map(|f| f.id).collect();
    assert_eq!(ids, vec!["crystalclear_45mm"]);
    assert!(kb
        .find(&FindQuery {
            concepts: vec!["Nope".into()],
            ..Default::default()
        })
        .is_err());
}

#[test]
fn every_instance_of_the_scenarios_has_english_and_german_labels() {
    for folder in ["mrk40", "study", "examples/screws"] {
        let kb = common::load(folder);
        for id in kb.instance_ids() {
            let labels = kb.labels(id).unwrap();
            for lang in ["en", "de"] {
                assert!(
                    labels.get(lang).is_some_and(|l| !l.is_empty()),
                    "{folder}/{id} has no {lang} label"
                );
            }
        }
    }
}
