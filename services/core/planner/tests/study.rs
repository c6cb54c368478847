//! The planner on the study scenario (kb/study, tasks/study, thesis chapter 8): the two
//! robots share the work, default search and exhaustive agree.

#![allow(clippy::result_large_err)]

use skillmesh_planner::local::local_answers;
use skillmesh_planner::{decide, fleet_from_kb, prepare, DecideOptions};
use skillmesh_proto::TaskCall;
use skillmesh_skills::CostModel;
use skillmesh_taskmodel::TaskLibrary;
use std::collections::BTreeMap;
use std::path::PathBuf;

#[test]
fn study_tasks_plan_and_both_searches_agree() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../..");
    let kb = skillmesh_ontology::load_dir(root.join("kb/study")).unwrap();
    let lib = TaskLibrary::load_dir(&root.join("tasks/study")).unwrap();
    for text in [
        "bring_object(object=ball_1)",
        "paint_object(object=cube_2, colour=red)",
    ] {
        let fleet = fleet_from_kb(&kb, &BTreeMap::new(), &BTreeMap::new());
        let p = prepare(&TaskCall::parse(text).unwrap(), &kb, &lib, fleet)
            .unwrap_or_else(|r| panic!("{text}: {r:?}"));
        let a = local_answers(&p, &kb);
        let plan = |exhaustive| {
            decide(
                &p,
                &a,
                &CostModel::default(),
                &DecideOptions {
                    exhaustive,
                    ..Default::default()
                },
            )
            .unwrap_or_else(|r| panic!("{text}: {r:?}"))
        };
        let (fast, slow) = (plan(false), plan(true));
        assert!(
            (fast.chosen.cost.total - slow.chosen.cost.total).abs() < 1e-9,
            "{text}"
        );
        assert!(!fast.chosen.robots.is_empty());
        for a in &fast.actions {
            assert_eq!(fast.chosen.assignment[&a.node_id], a.robot);
            let robot = p.robots.iter().find(|r| r.id == a.robot).unwrap();
            assert!(
                robot
                    .skillset
                    .locations(&a.skill)
                    .is_some_and(|l| l.contains(&a.location)),
                "{text}: {} cannot {} at {}",
                a.robot,
                a.skill,
                a.location
            );
        }
    }
}
