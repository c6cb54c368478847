//! Edge cases: empty requirements, unknown locations, limits, domains.

mod common;
use common::*;
use skillmesh_skills::*;

fn matcher_parts() -> (Vec<Robot>, PerActionEstimator) {
    (mrk40_robots(), PerActionEstimator::uniform(10.0))
}

#[test]
fn an_empty_task_requirement_needs_no_robot() {
    let (robots, est) = matcher_parts();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let tr = TaskRequirement::default();
    for out in [
        search(&m, &tr, &SearchOptions::default()),
        exhaustive(&m, &tr, &ExhaustiveOptions::default()),
    ] {
        let c = out.best.expect("trivially solved");
        assert!(c.assignment.is_empty() && c.collection.is_empty());
        assert_eq!(c.cost.total, 0.0);
    }
}

#[test]
fn a_location_no_robot_offers_is_reported_not_panicked() {
    let (robots, est) = matcher_parts();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let tr = TaskRequirement(vec![aggregate(&[SimpleRequirement::at(
        "grab",
        LocationTerm::loc("moon"),
    )])]);
    let out = search(&m, &tr, &SearchOptions::default());
    assert!(out.best.is_none());
    assert_eq!(out.unsatisfiable.len(), 1);
    assert!(
        out.unsatisfiable[0].contains("moon"),
        "{}",
        out.unsatisfiable[0]
    );
    let reference = exhaustive(&m, &tr, &ExhaustiveOptions::default());
    assert!(reference.best.is_none() && reference.unsatisfiable.len() == 1);
    let tr = TaskRequirement(vec![aggregate(&[SimpleRequirement::at(
        "teleport",
        LocationTerm::loc("storage"),
    )])]);
    assert!(search(&m, &tr, &SearchOptions::default()).unsatisfiable[0].contains("teleport"));
}

#[test]
fn domains_restrict_variables_and_unknown_values_are_ignored() {
    let (robots, est) = matcher_parts();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let tr = task_requirement(&case("s7_4_task_requirements_1").segments);
    let domains = dom(&[
        ("Workspace", &["workbench"]),
        ("location_B", &["kuka_cell", "nowhere"]),
    ]);
    let e = candidate_assignments(&fleet, &tr, &domains, None, 100);
    assert_eq!(e.assignments.len(), 4);
    assert!(e
        .assignments
        .iter()
        .all(|a| a.binding["location_B"] == "kuka_cell"));
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &domains,
    };
    let c = search(&m, &tr, &SearchOptions::default()).best.unwrap();
    assert_eq!(c.binding["location_B"], "kuka_cell");
    let none = dom(&[("location_B", &["nowhere"])]);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &none,
    };
    assert!(search(&m, &tr, &SearchOptions::default()).best.is_none());
}

#[test]
fn enumeration_stops_at_its_limit() {
    let (robots, _) = matcher_parts();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let tr = task_requirement(&case("s7_4_task_requirements_1").segments);
    let e = candidate_assignments(&fleet, &tr, &Domains::new(), None, 3);
    assert!(e.truncated);
    assert_eq!(e.assignments.len(), 3);
}

#[test]
fn an_upper_bound_hides_candidates_that_are_not_cheaper() {
    let (robots, est) = matcher_parts();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let tr = task_requirement(&case("s7_4_part_2").segments);
    let best = search(&m, &tr, &SearchOptions::default())
        .best
        .unwrap()
        .cost
        .total;
    let at = search(
        &m,
        &tr,
        &SearchOptions {
            upper_bound: best,
            ..Default::default()
        },
    );
    assert!(at.best.is_none());
    let above = search(
        &m,
        &tr,
        &SearchOptions {
            upper_bound: best * 1.01,
            ..Default::default()
        },
    );
    assert_eq!(above.best.unwrap().cost.total, best);
}

#[test]
fn queries_resolve_variables_of_their_requirement() {
    let (robots, _) = matcher_parts();
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let tr = task_requirement(&case("s7_4_task_requirements_1").segments);
    let seen = std::cell::RefCell::new(Vec::new());
    let est = |q: &Query<'_>| {
        let resolved = q.resolved();
        assert!(
            resolved.variables().is_empty(),
            "fully resolved: {resolved:?}"
        );
        seen.borrow_mut()
            .push((q.robot.id.clone(), q.index, q.binding()));
        1.0
    };
    let domains = dom(&[("Workspace", &["storage"])]);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &domains,
    };
    search(&m, &tr, &SearchOptions::default()).best.unwrap();
    let seen = seen.into_inner();
    assert!(!seen.is_empty());
    // A query carries the binding of its own requirement's variables only.
    for (_, i, b) in &seen {
        if *i == 1 {
            assert_eq!(b.keys().collect::<Vec<_>>(), ["location_B"]);
        } else {
            assert_eq!(b["Workspace"], "storage");
        }
    }
    assert!(seen.iter().any(|(id, i, _)| id == "kuka_1" && *i == 1));
}
