//! Algorithm 1 and Definitions 4, 6, 9 on the thesis's own examples.

mod common;
use common::*;
use skillmesh_skills::*;
use std::collections::BTreeSet;

fn skill(c: &str, ls: &[&str]) -> Skill {
    Skill {
        capability: c.into(),
        locations: ls.iter().map(|l| l.to_string()).collect(),
    }
}

fn sr(c: &str, ls: &[&str]) -> SimpleRequirement {
    SimpleRequirement::new(c, ls.iter().map(|l| LocationTerm::parse(l).unwrap()))
}

fn sset(skills: &[(&str, &[&str])]) -> SkillSet {
    let mut s = SkillSet::new();
    for (c, ls) in skills {
        s.add(*c, ls.iter().map(|l| l.to_string()));
    }
    s
}

#[test]
fn definition_4_table_of_section_4_2_2() {
    let s = [
        skill("grab", &["location1"]),
        skill("grab", &["location1", "location2"]),
        skill("grab", &["location3"]),
        skill("move", &["location1", "location2", "location3"]),
        skill("move", &["location1", "location3"]),
    ];
    let r = [
        sr("grab", &["location1"]),
        sr("grab", &["location2"]),
        sr("move", &["location1", "location2"]),
    ];
    // The thesis's table: rows r1..r3, columns s1..s5.
    let expected = [
        [true, true, false, false, false],
        [false, true, false, false, false],
        [false, false, false, true, false],
    ];
    for (i, ri) in r.iter().enumerate() {
        for (k, sk) in s.iter().enumerate() {
            assert_eq!(
                skill_satisfies(sk, ri, &Binding::new()),
                expected[i][k],
                "r{} / s{}",
                i + 1,
                k + 1
            );
        }
    }
}

#[test]
fn definition_4_with_variables_needs_a_binding() {
    let s = skill("grab", &["storage", "workbench"]);
    let r = sr("grab", &["storage", "$B"]);
    assert!(
        !skill_satisfies(&s, &r, &Binding::new()),
        "unbound variable"
    );
    let b: Binding = [("B".to_string(), "workbench".to_string())].into();
    assert!(skill_satisfies(&s, &r, &b));
    let b: Binding = [("B".to_string(), "shipping".to_string())].into();
    assert!(!skill_satisfies(&s, &r, &b));
}

#[test]
fn algorithm_1_reproduces_every_thesis_example() {
    let cases = thesis_cases();
    assert!(cases.len() >= 14);
    for c in cases {
        assert_eq!(
            task_requirement(&c.segments),
            c.expected,
            "{} ({})",
            c.name,
            c.source
        );
    }
}

#[test]
fn algorithm_1_merges_capabilities_and_keeps_definition_5() {
    let rr = aggregate(&[
        sr("grab", &["a"]),
        sr("move", &["a"]),
        sr("grab", &["b"]),
        sr("grab", &["a"]),
    ]);
    assert_eq!(rr.len(), 2);
    assert_eq!(rr.locations("grab").unwrap().len(), 2);
    assert_eq!(aggregate(&[]), RobotRequirement::new());
}

#[test]
fn definition_6_skillsets_of_figure_44_against_figure_45() {
    // Fig. 44 robots, Fig. 45 requirement with green = location1, purple = location3.
    let mobipick = sset(&[
        ("grab", &["location1", "location2", "location3"]),
        ("store", &["location1", "location2", "location3"]),
        ("move", &["location1", "location2", "location3"]),
    ]);
    let paintrobo = sset(&[("paint", &["location1"]), ("grab", &["location1"])]);
    let rr = &case("fig45_move_object_one_robot").expected.0[0];
    let b: Binding = [
        ("green".into(), "location1".into()),
        ("purple".into(), "location3".into()),
    ]
    .into();
    assert!(skillset_satisfies(&mobipick, rr, &b));
    assert!(!skillset_satisfies(&paintrobo, rr, &b), "no store, no move");
    let far: Binding = [
        ("green".into(), "location1".into()),
        ("purple".into(), "location4".into()),
    ]
    .into();
    assert!(!skillset_satisfies(&mobipick, rr, &far));
}

#[test]
fn definition_9_figure_46_needs_a_painter_and_one_binding() {
    let mobipick = sset(&[
        ("grab", &["location1", "location2", "location3"]),
        ("store", &["location1", "location2", "location3"]),
        ("move", &["location1", "location2", "location3"]),
    ]);
    let paintrobo = sset(&[("paint", &["location1"]), ("grab", &["location1"])]);
    let tr = case("fig46_bring_blue_object").expected;
    let b: Binding = [
        ("green".into(), "location2".into()),
        ("purple".into(), "location1".into()),
        ("blue".into(), "location3".into()),
    ]
    .into();
    assert!(collection_satisfies(&[&mobipick, &paintrobo], &tr, &b));
    assert!(
        !collection_satisfies(&[&mobipick], &tr, &b),
        "nobody paints"
    );
    // Bindings: purple must be location1 (only painter); green and blue anywhere MobiPick goes.
    let all = satisfying_bindings(&[&mobipick, &paintrobo], &tr, &Domains::new(), 1000);
    assert_eq!(all.len(), 9);
    assert!(all.iter().all(|b| b["purple"] == "location1"));
    let restricted = satisfying_bindings(
        &[&mobipick, &paintrobo],
        &tr,
        &dom(&[("blue", &["location3"])]),
        1000,
    );
    assert_eq!(restricted.len(), 3);
}

#[test]
fn one_binding_for_the_whole_task_requirement() {
    // Each requirement alone is satisfiable, but B would have to be two places at once.
    let a = sset(&[("grab", &["x"])]);
    let b = sset(&[("inspect", &["y"])]);
    let tr = TaskRequirement(vec![
        aggregate(&[sr("grab", &["$B"])]),
        aggregate(&[sr("inspect", &["$B"])]),
    ]);
    assert!(satisfying_bindings(&[&a, &b], &tr, &Domains::new(), 10).is_empty());
    let c = sset(&[("inspect", &["x"])]);
    let found = satisfying_bindings(&[&a, &b, &c], &tr, &Domains::new(), 10);
    assert_eq!(found, vec![[("B".to_string(), "x".to_string())].into()]);

    let robots = vec![Robot::new("a", a, "x"), Robot::new("b", b, "y")];
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let e = candidate_assignments(&fleet, &tr, &Domains::new(), None, 100);
    assert!(e.assignments.is_empty());
    assert!(!e.unsatisfiable.is_empty());
}

#[test]
fn figure_57_selector_paths_are_alternatives() {
    let red = task_requirement(&case("fig57_selector_red").segments);
    let green = task_requirement(&case("fig57_selector_green").segments);
    let robots = vec![
        Robot::new(
            "ab",
            sset(&[("SkillA", &["bench"]), ("SkillB", &["bench"])]),
            "bench",
        ),
        Robot::new("a_only", sset(&[("SkillA", &["bench"])]), "bench"),
        Robot::new(
            "c",
            sset(&[
                ("SkillC", &["bench"]),
                ("SkillD", &["bench"]),
                ("SkillE", &["bench"]),
            ]),
            "bench",
        ),
    ];
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let red_c = candidate_collections(
        &candidate_assignments(&fleet, &red, &Domains::new(), None, 100).assignments,
    );
    let green_c = candidate_collections(
        &candidate_assignments(&fleet, &green, &Domains::new(), None, 100).assignments,
    );
    assert_eq!(
        red_c.iter().map(|c| ids(&c.collection)).collect::<Vec<_>>(),
        vec![vec!["ab"]]
    );
    assert_eq!(
        green_c
            .iter()
            .map(|c| ids(&c.collection))
            .collect::<Vec<_>>(),
        vec![vec!["c"]]
    );
    // Same runtime per action; the two-skill robot is cheaper than the three-skill one.
    let est = PerActionEstimator::uniform(10.0);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let alts = vec![
        Alternative {
            label: "red".into(),
            requirement: red,
        },
        Alternative {
            label: "green".into(),
            requirement: green,
        },
    ];
    let out = search_alternatives(&m, &alts, &SearchOptions::default());
    let ab = fleet.value(0).total * 20.0;
    let c = fleet.value(2).total * 10.0;
    let expect = if ab <= c { "red" } else { "green" };
    assert_eq!(out.best_label.as_deref(), Some(expect));
    assert!((out.best.unwrap().cost.total - ab.min(c)).abs() < 1e-9);
}

#[test]
fn figure_67_paths_match_the_robots_that_can_do_them() {
    let engraver = Robot::new(
        "engraver",
        sset(&[
            ("engrave", &["Location1", "Location2"]),
            ("move", &["Location1", "Location2", "Storage"]),
        ]),
        "Storage",
    );
    let painter = Robot::new(
        "painter",
        sset(&[("paint", &["Location1"]), ("move", &["Storage"])]),
        "Storage",
    );
    let robots = vec![engraver, painter];
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    for (path, who) in [
        ("fig67_red_path", "engraver"),
        ("fig67_green_path", "painter"),
        ("fig67_purple_path", "engraver"),
    ] {
        let tr = task_requirement(&case(path).segments);
        let e = candidate_assignments(&fleet, &tr, &Domains::new(), None, 10);
        assert_eq!(e.assignments.len(), 1, "{path}");
        assert_eq!(e.assignments[0].robots, vec![who.to_string()], "{path}");
    }
}

#[test]
fn merging_at_a_turnover_never_changes_satisfaction() {
    // A skillset satisfies the merge of two segments iff it satisfies both: the reason the
    // finest split plus robot reuse covers every merge choice.
    let mut rng = skillmesh_skills::rng::XorShift::new(7);
    let caps = ["grab", "move", "store"];
    let locs = ["a", "b", "c", "d"];
    let pick = |rng: &mut skillmesh_skills::rng::XorShift| -> Vec<SimpleRequirement> {
        (0..1 + rng.below(3))
            .map(|_| sr(caps[rng.below(3)], &[["a", "b", "c", "$X"][rng.below(4)]]))
            .collect()
    };
    let mut both = 0;
    for _ in 0..400 {
        let s1 = pick(&mut rng);
        let s2 = pick(&mut rng);
        let mut set = SkillSet::new();
        for c in caps {
            if rng.chance(0.8) {
                set.add(
                    c,
                    locs.iter()
                        .filter(|_| rng.chance(0.7))
                        .map(|l| l.to_string()),
                );
            }
        }
        let b: Binding = [("X".to_string(), locs[rng.below(4)].to_string())].into();
        let merged = aggregate(&[s1.clone(), s2.clone()].concat());
        let separately = skillset_satisfies(&set, &aggregate(&s1), &b)
            && skillset_satisfies(&set, &aggregate(&s2), &b);
        assert_eq!(skillset_satisfies(&set, &merged, &b), separately);
        both += separately as usize;
    }
    assert!(
        both > 20 && both < 380,
        "the sample must exercise both outcomes, got {both}"
    );
}

#[test]
fn segment_groupings_list_every_merge_at_turnovers() {
    let c = case("s7_4_task_requirements_1");
    let g = segment_groupings(&c.segments, 10);
    assert_eq!(g.len(), 4, "two turnovers: keep or merge each");
    assert_eq!(g[0].groups, vec![vec![0], vec![1], vec![2]]);
    assert_eq!(g[0].requirement, c.expected);
    let all_in_one = g.iter().find(|x| x.groups.len() == 1).unwrap();
    assert_eq!(
        all_in_one.requirement.0[0]
            .capabilities()
            .collect::<BTreeSet<_>>(),
        ["grab", "inspect", "move", "store"].into()
    );
    assert!(segment_groupings(&c.segments, 2).is_empty(), "over the cap");
}

#[test]
fn empty_segments_need_no_robot() {
    let tr = task_requirement(&[vec![], vec![sr("grab", &["a"])], vec![]]);
    assert_eq!(tr.len(), 1);
}
