//! Property tests: on randomized small factories the default search finds exactly the
//! optimum cost of the exhaustive reference, under checks, domains and out-of-service robots.

use skillmesh_skills::rng::XorShift;
use skillmesh_skills::*;
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

const CAPS: [&str; 5] = ["grab", "move", "store", "inspect", "glue"];

fn hash(parts: impl Hash) -> u64 {
    let mut h = DefaultHasher::new();
    parts.hash(&mut h);
    h.finish()
}

fn factory(rng: &mut XorShift) -> (Vec<Robot>, Vec<String>) {
    let nl = 2 + rng.below(4);
    let locs: Vec<String> = (0..nl).map(|i| format!("l{i}")).collect();
    let nr = 2 + rng.below(6);
    let robots = (0..nr)
        .map(|i| {
            let mut s = SkillSet::new();
            for c in CAPS {
                if rng.chance(0.45) {
                    let ls: Vec<String> =
                        locs.iter().filter(|_| rng.chance(0.6)).cloned().collect();
                    if !ls.is_empty() {
                        s.add(c, ls);
                    }
                }
            }
            let mut r = Robot::new(format!("r{i}"), s, locs[rng.below(nl)].clone());
            r.in_service = rng.chance(0.9);
            r.queued_work_s = if rng.chance(0.5) {
                (rng.below(100)) as f64
            } else {
                0.0
            };
            r
        })
        .collect();
    (robots, locs)
}

fn requirement(rng: &mut XorShift, locs: &[String]) -> TaskRequirement {
    let n = 1 + rng.below(4);
    TaskRequirement(
        (0..n)
            .map(|_| {
                let srs: Vec<SimpleRequirement> = (0..1 + rng.below(3))
                    .map(|_| {
                        let t = match rng.below(4) {
                            0 => LocationTerm::var("X"),
                            1 => LocationTerm::var("Y"),
                            _ => LocationTerm::loc(locs[rng.below(locs.len())].clone()),
                        };
                        SimpleRequirement::at(CAPS[rng.below(CAPS.len())], t)
                    })
                    .collect();
                aggregate(&srs)
            })
            .collect(),
    )
}

/// Seconds from a hash of (robot, resolved requirement): deterministic, binding-dependent.
fn estimate(q: &Query<'_>) -> f64 {
    let resolved = q.resolved();
    1.0 + (hash((&q.robot.id, serde_json::to_string(&resolved).unwrap())) % 50) as f64
}

/// Rejects about one (robot, requirement content, binding) in seven (answers depend on the
/// content, not on the index: the contract that lets alternatives share answers).
fn check(q: &Query<'_>) -> Result<(), String> {
    if hash((
        &q.robot.id,
        serde_json::to_string(q.requirement).unwrap(),
        q.binding(),
    ))
    .is_multiple_of(7)
    {
        Err("random adapter refusal".into())
    } else {
        Ok(())
    }
}

fn same(a: &SearchOutcome, b: &SearchOutcome) -> bool {
    match (&a.best, &b.best) {
        (None, None) => true,
        (Some(x), Some(y)) => {
            (x.cost.total - y.cost.total).abs() <= 1e-9 * x.cost.total.abs().max(1.0)
        }
        _ => false,
    }
}

#[test]
fn default_search_equals_exhaustive_on_random_factories() {
    let mut found = 0;
    let mut rejected = 0;
    for seed in 0..300u64 {
        let mut rng = XorShift::new(seed);
        let (robots, locs) = factory(&mut rng);
        let tr = requirement(&mut rng, &locs);
        let mut domains = Domains::new();
        if rng.chance(0.3) {
            domains.insert(
                "X".into(),
                locs.iter().filter(|_| rng.chance(0.5)).cloned().collect(),
            );
        }
        let model = CostModel {
            usage: [
                ("grab".to_string(), rng.below(10) as f64),
                ("move".to_string(), 3.0),
            ]
            .into(),
            ..Default::default()
        };
        let fleet = Fleet::new(&robots, &model).unwrap();
        let m = Matcher {
            fleet: &fleet,
            estimator: &estimate,
            check: &check,
            domains: &domains,
        };
        let fast = search(&m, &tr, &SearchOptions::default());
        let slow = exhaustive(&m, &tr, &ExhaustiveOptions::default());
        assert!(!slow.stopped_at_cap);
        assert!(
            same(&fast, &slow),
            "seed {seed}: {:?} vs {:?}\n{tr:?}",
            fast.best,
            slow.best
        );
        // Branching on variables' locations instead of on options finds the same optimum.
        let by_variable = search(
            &m,
            &tr,
            &SearchOptions {
                branch_on_variable_above: 0,
                ..Default::default()
            },
        );
        assert!(
            same(&by_variable, &slow),
            "seed {seed}, branching on variables"
        );
        // Checking every option as it is listed (the planner's mode) finds it too.
        for branch_on_variable_above in [0, 4096] {
            let eager = search(
                &m,
                &tr,
                &SearchOptions {
                    eager_checks: true,
                    branch_on_variable_above,
                    ..Default::default()
                },
            );
            assert!(
                same(&eager, &slow),
                "seed {seed}, eager checks (branching above {branch_on_variable_above})"
            );
        }
        if let Some(c) = &fast.best {
            found += 1;
            // The winner satisfies Definition 9 under its binding with its own robots.
            let sets: Vec<&SkillSet> = c
                .assignment
                .iter()
                .map(|id| &robots.iter().find(|r| &r.id == id).unwrap().skillset)
                .collect();
            for (j, rr) in tr.requirements().iter().enumerate() {
                assert!(skillset_satisfies(sets[j], rr, &c.binding), "seed {seed}");
            }
            assert!(c
                .assignment
                .iter()
                .all(|id| robots.iter().any(|r| &r.id == id && r.in_service)));
        }
        rejected += (slow.stats.rejections > 0) as usize;
    }
    // The generator must produce both feasible and infeasible cases, and exercise checks.
    assert!(found > 60 && found < 290, "found {found}");
    assert!(rejected > 10, "rejected {rejected}");
}

#[test]
fn alternatives_share_the_bound_and_find_the_overall_optimum() {
    for seed in 1000..1060u64 {
        let mut rng = XorShift::new(seed);
        let (robots, locs) = factory(&mut rng);
        let alts: Vec<Alternative> = (0..3)
            .map(|k| Alternative {
                label: format!("alt{k}"),
                requirement: requirement(&mut rng, &locs),
            })
            .collect();
        let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
        let est = PerActionEstimator::uniform(7.0);
        let m = Matcher {
            fleet: &fleet,
            estimator: &est,
            check: &check,
            domains: &Domains::new(),
        };
        let fast = search_alternatives(&m, &alts, &SearchOptions::default());
        let slow = exhaustive_alternatives(&m, &alts, &ExhaustiveOptions::default());
        let independent: Vec<Option<f64>> = alts
            .iter()
            .map(|a| {
                search(&m, &a.requirement, &SearchOptions::default())
                    .best
                    .map(|c| c.cost.total)
            })
            .collect();
        let min = independent
            .iter()
            .flatten()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        match (&fast.best, &slow.best) {
            (None, None) => assert!(min.is_infinite()),
            (Some(f), Some(s)) => {
                assert!((f.cost.total - s.cost.total).abs() < 1e-9, "seed {seed}");
                assert!((f.cost.total - min).abs() < 1e-9, "seed {seed}");
                let label = fast.best_label.as_ref().unwrap();
                let k: usize = label[3..].parse().unwrap();
                assert!((independent[k].unwrap() - min).abs() < 1e-9);
            }
            _ => panic!("seed {seed}: one found a candidate, the other did not"),
        }
    }
}

#[test]
fn default_search_equals_exhaustive_on_synthetic_factories_with_bounds() {
    use skillmesh_skills::bench::{synthetic_alternatives, synthetic_factory, SyntheticEstimator};
    let mut compared = 0;
    for seed in 0..40u64 {
        if compared == 4 {
            break;
        }
        let (robots, locs) =
            synthetic_factory(6 + (seed as usize % 2), 3 + (seed as usize % 2), seed);
        // Variant 1 or 2 per move, at most five robot requirements per alternative.
        let alts: Vec<Alternative> = synthetic_alternatives(&locs, 2, 2, seed)
            .into_iter()
            .filter(|a| a.requirement.len() <= 5)
            .collect();
        assert_eq!(alts.len(), 3);
        let est = SyntheticEstimator::new(&robots, &locs, seed);
        let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
        let m = Matcher {
            fleet: &fleet,
            estimator: &est,
            check: &check,
            domains: &Domains::new(),
        };
        let fast = search_alternatives(&m, &alts, &SearchOptions::default());
        let slow = exhaustive_alternatives(&m, &alts, &ExhaustiveOptions::default());
        assert!(!slow.stopped_at_cap);
        match (&fast.best, &slow.best) {
            (None, None) => {}
            (Some(f), Some(s)) => {
                compared += 1;
                assert!(
                    (f.cost.total - s.cost.total).abs() < 1e-9,
                    "seed {seed}: {} vs {}",
                    f.cost.total,
                    s.cost.total
                )
            }
            _ => panic!("seed {seed}: one found a candidate, the other did not"),
        }
    }
    assert_eq!(compared, 4, "too few feasible factories");
}
