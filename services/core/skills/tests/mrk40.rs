//! The MRK4.0 scenario of §7.4 with the Table 4 robots (DESIGN.md §5 errata applied).

mod common;
use common::*;
use skillmesh_skills::*;

fn tr1() -> TaskRequirement {
    task_requirement(&case("s7_4_task_requirements_1").segments)
}

fn collections(
    robots: &[Robot],
    tr: &TaskRequirement,
    domains: &Domains,
    check: Option<&dyn ActionCheck>,
) -> Vec<Vec<String>> {
    let fleet = Fleet::new(robots, &CostModel::default()).unwrap();
    let e = candidate_assignments(&fleet, tr, domains, check, 10_000);
    assert!(!e.truncated);
    candidate_collections(&e.assignments)
        .into_iter()
        .map(|c| c.collection.0.into_iter().collect())
        .collect()
}

fn six() -> Vec<Vec<String>> {
    let mut v: Vec<Vec<String>> = [
        vec!["mobipick_1", "yumi_1"],
        vec!["mobipick_1", "kuka_1"],
        vec!["mavic_1", "kuka_1"],
        vec!["mavic_1", "yumi_1"],
        vec!["mobipick_1", "mavic_1", "kuka_1"],
        vec!["mobipick_1", "mavic_1", "yumi_1"],
    ]
    .into_iter()
    .map(|c| {
        let mut c: Vec<String> = c.into_iter().map(String::from).collect();
        c.sort();
        c
    })
    .collect();
    v.sort_by(|a, b| (a.len(), a).cmp(&(b.len(), b)));
    v
}

/// The drone's check of §7.4: it cannot store (carry) the housing, too heavy.
fn drone_too_weak(q: &Query<'_>) -> Result<(), String> {
    if q.robot.id == "mavic_1" && q.requirement.has("store") {
        Err("the EdelGold B- housing is too heavy for the drone".into())
    } else {
        Ok(())
    }
}

#[test]
fn task_requirements_1_yields_exactly_the_six_collections() {
    let robots = mrk40_robots();
    for workspace in ["workbench", "storage"] {
        let got = collections(&robots, &tr1(), &dom(&[("Workspace", &[workspace])]), None);
        assert_eq!(got, six(), "Workspace = {workspace}");
    }
}

#[test]
fn location_b_is_bound_only_where_inspection_is_offered() {
    let robots = mrk40_robots();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let e = candidate_assignments(
        &fleet,
        &tr1(),
        &dom(&[("Workspace", &["workbench"])]),
        None,
        1000,
    );
    assert_eq!(
        e.assignments.len(),
        8,
        "2 transporters x 2 inspectors x 2 transporters"
    );
    for a in &e.assignments {
        let b = &a.binding["location_B"];
        match a.robots[1].as_str() {
            "yumi_1" => assert_eq!(b, "yumi_cell"),
            "kuka_1" => assert_eq!(b, "kuka_cell"),
            other => panic!("{other} cannot inspect"),
        }
    }
}

#[test]
fn the_drone_cannot_reach_shipping() {
    let robots = mrk40_robots();
    let got = collections(&robots, &tr1(), &dom(&[("Workspace", &["shipping"])]), None);
    assert_eq!(
        got,
        vec![
            vec!["kuka_1".to_string(), "mobipick_1".into()],
            vec!["mobipick_1".into(), "yumi_1".into()]
        ]
    );
}

#[test]
fn the_drones_check_discards_its_assignments() {
    let robots = mrk40_robots();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let check: &dyn ActionCheck = &drone_too_weak;
    let e = candidate_assignments(
        &fleet,
        &tr1(),
        &dom(&[("Workspace", &["workbench"])]),
        Some(check),
        1000,
    );
    assert_eq!(e.assignments.len(), 2);
    assert_eq!(e.rejected.len(), 6);
    assert!(e
        .rejected
        .iter()
        .all(|(a, why)| a.robots.contains(&"mavic_1".to_string()) && why.contains("too heavy")));

    let est = PerActionEstimator::uniform(30.0);
    let domains = dom(&[("Workspace", &["workbench"])]);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &drone_too_weak,
        domains: &domains,
    };
    let best = search(&m, &tr1(), &SearchOptions::default());
    let c = best.best.expect("MobiPick can do it");
    assert!(!c.collection.contains("mavic_1"));
    assert!(c.collection.contains("mobipick_1"));
    assert!(best
        .rejected
        .iter()
        .any(|r| r.robot == "mavic_1" && r.reason.contains("too heavy")));
    let reference = exhaustive(&m, &tr1(), &ExhaustiveOptions::default());
    assert!(!reference.stopped_at_cap);
    assert!((reference.best.unwrap().cost.total - c.cost.total).abs() < 1e-9);
    // Without the check the drone wins: same skills as MobiPick, but already at the workbench.
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &domains,
    };
    let unchecked = search(&m, &tr1(), &SearchOptions::default()).best.unwrap();
    assert!(
        unchecked.collection.contains("mavic_1"),
        "{:?}",
        unchecked.collection
    );
    assert!(unchecked.cost.total < c.cost.total);
}

#[test]
fn robots_out_of_service_are_never_used() {
    let mut robots = mrk40_robots();
    robots
        .iter_mut()
        .find(|r| r.id == "kuka_1")
        .unwrap()
        .in_service = false;
    let got = collections(
        &robots,
        &tr1(),
        &dom(&[("Workspace", &["workbench"])]),
        None,
    );
    assert_eq!(got.len(), 3);
    assert!(got.iter().all(|c| !c.contains(&"kuka_1".to_string())));
    robots
        .iter_mut()
        .find(|r| r.id == "yumi_1")
        .unwrap()
        .in_service = false;
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let est = PerActionEstimator::uniform(1.0);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let out = search(&m, &tr1(), &SearchOptions::default());
    assert!(out.best.is_none());
    assert!(
        out.unsatisfiable
            .iter()
            .any(|u| u.contains("#1") && u.contains("inspect")),
        "{:?}",
        out.unsatisfiable
    );
    assert!(out
        .removed
        .iter()
        .any(|r| r.robot == "kuka_1" && r.reason == "out of service"));
}

#[test]
fn robots_with_only_unneeded_skills_are_removed_first() {
    let robots = mrk40_robots();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let part2 = task_requirement(&case("s7_4_part_2").segments);
    let est = PerActionEstimator::uniform(1.0);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let out = search(&m, &part2, &SearchOptions::default());
    let mut removed: Vec<&str> = out.removed.iter().map(|r| r.robot.as_str()).collect();
    removed.sort();
    assert_eq!(
        removed,
        [
            "baxter_1",
            "mavic_1",
            "mir_toolbox_1",
            "mobipick_1",
            "sawyer_1"
        ]
    );
    // YuMi (glue, inspect) is more valuable than Kuka (inspect): Kuka inspects.
    assert_eq!(out.best.unwrap().assignment, vec!["kuka_1".to_string()]);
}

/// Move variant `k` (1..=5) of §7.4 from `from` to `to`, as segments.
fn move_variant(k: usize, from: &str, to: &str) -> Vec<Vec<SimpleRequirement>> {
    let a = |c: &str, l: &str| SimpleRequirement::at(c, LocationTerm::parse(l).unwrap());
    let load_stationary = vec![a("grab", from)];
    let load_mobile = vec![a("move", from), a("grab", from)];
    let transport = vec![a("move", from), a("store", from), a("move", to)];
    let unload_stationary = vec![a("grab", to)];
    let unload_mobile = vec![a("move", to), a("grab", to)];
    match k {
        1 => vec![vec![
            a("move", from),
            a("grab", from),
            a("store", from),
            a("move", to),
            a("grab", to),
        ]],
        2 => vec![load_stationary, transport, unload_stationary],
        3 => vec![load_stationary, transport, unload_mobile],
        4 => vec![load_mobile, transport, unload_stationary],
        5 => vec![load_mobile, transport, unload_mobile],
        _ => unreachable!(),
    }
}

fn inspect_alternatives(pairs: &[(usize, usize)]) -> Vec<Alternative> {
    pairs
        .iter()
        .map(|&(there, back)| {
            let mut segs = move_variant(there, "$Workspace", "$location_B");
            segs.push(vec![SimpleRequirement::at(
                "inspect",
                LocationTerm::var("location_B"),
            )]);
            segs.extend(move_variant(back, "$location_B", "$Workspace"));
            Alternative {
                label: format!("variant {there} / inspect / variant {back}"),
                requirement: task_requirement(&segs),
            }
        })
        .collect()
}

#[test]
fn variant_1_both_ways_is_task_requirements_1() {
    let alt = &inspect_alternatives(&[(1, 1)])[0];
    assert_eq!(alt.requirement, case("s7_4_task_requirements_1").expected);
    for k in 1..=5 {
        let got = task_requirement(&move_variant(k, "$Workspace", "$location_B"));
        assert_eq!(
            got,
            case(&format!("s7_4_variant_{k}")).expected,
            "variant {k}"
        );
    }
}

#[test]
fn the_cheapest_alternative_is_the_same_for_search_and_exhaustive() {
    let robots = mrk40_robots();
    let model = CostModel {
        usage: [("grab".to_string(), 10.0), ("move".to_string(), 8.0)].into(),
        ..Default::default()
    };
    let fleet = Fleet::new(&robots, &model).unwrap();
    let est = PerActionEstimator {
        per_capability: [("move".to_string(), 40.0)].into(),
        default_s: 12.0,
    };
    let domains = dom(&[("Workspace", &["storage"])]);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &drone_too_weak,
        domains: &domains,
    };
    let alts = inspect_alternatives(&[(1, 1), (2, 1), (1, 3), (4, 1)]);
    let fast = search_alternatives(&m, &alts, &SearchOptions::default());
    let slow = exhaustive_alternatives(&m, &alts, &ExhaustiveOptions::default());
    assert!(!slow.stopped_at_cap);
    let (f, s) = (fast.best.unwrap(), slow.best.unwrap());
    assert!(
        (f.cost.total - s.cost.total).abs() < 1e-9,
        "{} vs {}",
        f.cost.total,
        s.cost.total
    );
    assert!(
        fast.stats.combinations < slow.stats.combinations / 100,
        "{:?} vs {:?}",
        fast.stats,
        slow.stats
    );
    assert_eq!(fast.per_alternative.len(), 4);
    assert!(!f.collection.contains("mavic_1"));
}

#[test]
fn exhaustive_reports_stopping_at_its_cap() {
    let robots = mrk40_robots();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let est = PerActionEstimator::uniform(1.0);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let out = exhaustive(
        &m,
        &tr1(),
        &ExhaustiveOptions {
            max_combinations: Some(100),
            ..Default::default()
        },
    );
    assert!(out.stopped_at_cap);
    assert_eq!(out.stats.combinations, 100);
}

#[test]
fn the_model_yields_five_by_five_alternatives_for_inspect() {
    // §7.4 counts 4 x 1 x 4 = 16 while listing five ways per move: the model (skill selector:
    // one robot, or load {stationary, drive+grab} x transport x unload {stationary,
    // drive+grab}) gives 1 + 2 x 2 = 5 ways per move, so 5 x 1 x 5 = 25 task requirements.
    let pairs: Vec<(usize, usize)> = (1..=5).flat_map(|a| (1..=5).map(move |b| (a, b))).collect();
    let alts = inspect_alternatives(&pairs);
    assert_eq!(alts.len(), 25);
    let distinct: std::collections::HashSet<_> = alts.iter().map(|a| &a.requirement).collect();
    assert_eq!(distinct.len(), 25);

    let robots = mrk40_robots();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let est = PerActionEstimator {
        per_capability: [("move".to_string(), 40.0)].into(),
        default_s: 12.0,
    };
    let domains = dom(&[("Workspace", &["workbench"])]);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &drone_too_weak,
        domains: &domains,
    };
    let shared = search_alternatives(&m, &alts, &SearchOptions::default());
    let each: Vec<Option<f64>> = alts
        .iter()
        .map(|a| {
            search(&m, &a.requirement, &SearchOptions::default())
                .best
                .map(|c| c.cost.total)
        })
        .collect();
    assert!(
        each.iter().all(Option::is_some),
        "with Table 4 every variant is feasible somewhere"
    );
    let min = each.iter().flatten().cloned().fold(f64::INFINITY, f64::min);
    assert!((shared.best.as_ref().unwrap().cost.total - min).abs() < 1e-9);
    // Sharing the bound and the answers asks far fewer questions than 25 separate searches.
    let separate_estimates: u64 = alts
        .iter()
        .map(|a| {
            search(&m, &a.requirement, &SearchOptions::default())
                .stats
                .estimates
        })
        .sum();
    assert!(
        shared.stats.estimates < separate_estimates,
        "{} vs {separate_estimates}",
        shared.stats.estimates
    );
}
