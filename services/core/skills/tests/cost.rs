//! The cost metric of §6.3.2: value components, runtime with queued work, products, sums.

use skillmesh_skills::*;

fn sset(skills: &[(&str, &[&str])]) -> SkillSet {
    let mut s = SkillSet::new();
    for (c, ls) in skills {
        s.add(*c, ls.iter().map(|l| l.to_string()));
    }
    s
}

fn fixture(b_location: &str) -> (Vec<Robot>, CostModel, TaskRequirement) {
    let mut a = Robot::new("a", sset(&[("grab", &["x"]), ("move", &["x", "y"])]), "x");
    a.queued_work_s = 10.0;
    let b = Robot::new("b", sset(&[("grab", &["y"])]), b_location);
    let model = CostModel {
        usage: [("grab".to_string(), 4.0), ("move".to_string(), 2.0)].into(),
        ..Default::default()
    };
    let at = |l: &str| aggregate(&[SimpleRequirement::at("grab", LocationTerm::loc(l))]);
    (vec![a, b], model, TaskRequirement(vec![at("x"), at("y")]))
}

#[test]
fn values_follow_skills_uniqueness_and_usage() {
    let (robots, model, _) = fixture("y");
    let v = robot_values(&robots, &model);
    // a: 2 skills x .25; unique 1/2 (grab) + 1/1 (move); usage 4/4 + 2/4, x .5.
    assert!((v[0].skills - 0.5).abs() < 1e-12);
    assert!((v[0].unique - 1.5).abs() < 1e-12);
    assert!((v[0].frequent - 0.75).abs() < 1e-12);
    assert!((v[0].total - 3.75).abs() < 1e-12);
    assert!((v[1].total - (1.0 + 0.25 + 0.5 + 0.5)).abs() < 1e-12);
}

#[test]
fn breakdown_multiplies_runtime_with_value_and_sums() {
    let (robots, model, tr) = fixture("y");
    let fleet = Fleet::new(&robots, &model).unwrap();
    let est = PerActionEstimator::uniform(5.0);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let c = search(&m, &tr, &SearchOptions::default()).best.unwrap();
    assert_eq!(c.assignment, vec!["a".to_string(), "b".to_string()]);
    let a = &c.cost.robots[0];
    assert_eq!((a.estimated_s, a.queued_s, a.runtime_s), (5.0, 10.0, 15.0));
    assert!((a.cost - 15.0 * 3.75).abs() < 1e-12);
    assert_eq!(a.value.location, 0.0);
    let b = &c.cost.robots[1];
    assert!((b.cost - 5.0 * 2.25).abs() < 1e-12);
    assert!((c.cost.total - 67.5).abs() < 1e-12);
}

#[test]
fn a_robot_away_from_its_places_costs_the_location_weight_more() {
    let (robots, model, tr) = fixture("z");
    let fleet = Fleet::new(&robots, &model).unwrap();
    let est = PerActionEstimator::uniform(5.0);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let c = search(&m, &tr, &SearchOptions::default()).best.unwrap();
    let b = &c.cost.robots[1];
    assert!((b.value.location - 0.05).abs() < 1e-12);
    assert!((b.cost - 5.0 * 2.30).abs() < 1e-12);
    assert!((c.cost.total - 67.75).abs() < 1e-12);
}

#[test]
fn queued_work_can_make_reuse_cheaper() {
    // b has a long queue: a does both requirements once b's queue outweighs a's extra time.
    let (mut robots, model, _) = fixture("y");
    robots[0].skillset.add("grab", ["y".to_string()]);
    robots[1].queued_work_s = 1000.0;
    let fleet = Fleet::new(&robots, &model).unwrap();
    let at = |l: &str| aggregate(&[SimpleRequirement::at("grab", LocationTerm::loc(l))]);
    let tr = TaskRequirement(vec![at("x"), at("y")]);
    let est = PerActionEstimator::uniform(5.0);
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let c = search(&m, &tr, &SearchOptions::default()).best.unwrap();
    assert_eq!(c.assignment, vec!["a".to_string(), "a".to_string()]);
    assert_eq!(c.cost.robots.len(), 1);
    assert_eq!(c.cost.robots[0].requirements, vec![0, 1]);
    assert_eq!(c.cost.robots[0].runtime_s, 20.0);
}

#[test]
fn weights_deserialize_with_defaults_and_are_validated() {
    let w: CostWeights = serde_yaml::from_str("unique: 2.5").unwrap();
    assert_eq!(w.unique, 2.5);
    assert_eq!(w.base, CostWeights::default().base);
    assert!(
        serde_yaml::from_str::<CostWeights>("uniq: 1").is_err(),
        "unknown fields are typos"
    );
    let m: CostModel = serde_yaml::from_str("weights: {location: -1}").unwrap();
    let err = m.validate().unwrap_err().to_string();
    assert!(err.contains("location") && err.contains("-1"), "{err}");
    let m: CostModel = serde_yaml::from_str("usage: {grab: .nan}").unwrap();
    assert!(Fleet::new(&[], &m).is_err());
}

#[test]
fn usage_counts_grow_with_assigned_tasks() {
    let (_, mut model, tr) = fixture("y");
    model.record_usage(&tr);
    assert_eq!(model.usage["grab"], 6.0);
}

#[test]
fn an_invalid_estimate_rejects_the_robot_not_the_search() {
    let (robots, model, tr) = fixture("y");
    let fleet = Fleet::new(&robots, &model).unwrap();
    let est = |q: &Query<'_>| if q.robot.id == "b" { f64::NAN } else { 1.0 };
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &Domains::new(),
    };
    let out = search(&m, &tr, &SearchOptions::default());
    assert!(out.best.is_none(), "only b can grab at y");
    assert!(out
        .rejected
        .iter()
        .any(|r| r.robot == "b" && r.reason.contains("NaN")));
}

#[test]
fn robots_yaml_errors_name_the_robot_and_field() {
    let bad = "robots:\n  - {id: r1, location: a, skillset: {grab: [a]}}\n  - {id: r1, location: b, skillset: {}}\n";
    let e = robots_from_yaml("f.yaml", bad).unwrap_err().to_string();
    assert!(
        e.contains("f.yaml") && e.contains("#1") && e.contains("`id`") && e.contains("duplicate"),
        "{e}"
    );
    let bad = "robots:\n  - {id: r1, location: a, skillset: {grab: []}}\n";
    let e = robots_from_yaml("f.yaml", bad).unwrap_err().to_string();
    assert!(e.contains("skillset.grab"), "{e}");
    let bad = "robots:\n  - {id: r1, location: a, skilset: {}}\n";
    let e = robots_from_yaml("f.yaml", bad).unwrap_err().to_string();
    assert!(e.contains("line 2"), "{e}");
    let ok = robots_from_yaml(
        "f.yaml",
        "robots:\n  - {id: r1, location: a, skillset: {move: [a]}, queued_work_s: 3}\n",
    )
    .unwrap();
    assert!(ok[0].mobile && ok[0].in_service && ok[0].queued_work_s == 3.0);
}
