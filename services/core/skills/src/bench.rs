//! A synthetic factory and task generator to time the default search against the
//! exhaustive reference (`skillmesh bench plan --json` prints [`run_bench`]'s report).
//! Deterministic for a seed; the only non-determinism is the wall-clock time measured.

use crate::cost::CostModel;
use crate::error::SkillsError;
use crate::index::Fleet;
use crate::oracle::{accept_all, Query, RuntimeEstimator};
use crate::requirement::{RobotRequirement, SimpleRequirement};
use crate::rng::XorShift;
use crate::robot::Robot;
use crate::search::{
    exhaustive_alternatives, search_alternatives, Alternative, ExhaustiveOptions, Matcher,
    SearchOptions,
};
use crate::segments::task_requirement;
use crate::term::{Domains, LocationTerm};
use serde::{Deserialize, Serialize};
use skillmesh_proto::SkillSet;
use std::collections::HashMap;
use std::time::{Duration, Instant};

const STATION_SKILLS: [&str; 5] = ["grab", "inspect", "glue", "screw", "paint"];
const OPERATIONS: [&str; 4] = ["inspect", "glue", "screw", "paint"];

/// `robots` robots over `locations` locations (`loc_0`…), ids `robot_0`…: about 20 % mobile
/// manipulators (move, grab, store), 10 % transporters (move, store), 10 % mobile grabbers
/// (move, grab), 5 % drones (move, grab, store in a small zone), the rest stationary with one
/// or two of grab/inspect/glue/screw/paint. Mobile robots serve a contiguous zone of
/// locations. 3 % are out of service, half have queued work.
pub fn synthetic_factory(robots: usize, locations: usize, seed: u64) -> (Vec<Robot>, Vec<String>) {
    let locations = locations.max(1);
    let mut rng = XorShift::new(seed);
    let locs: Vec<String> = (0..locations).map(|i| format!("loc_{i}")).collect();
    let zone = |rng: &mut XorShift, min_share: f64, max_share: f64| -> Vec<String> {
        let share = min_share + rng.unit() * (max_share - min_share);
        let len = ((locations as f64 * share).ceil() as usize).clamp(1, locations);
        let start = rng.below(locations);
        (0..len)
            .map(|k| locs[(start + k) % locations].clone())
            .collect()
    };
    let fleet = (0..robots)
        .map(|i| {
            let mut s = SkillSet::new();
            let kind = rng.unit();
            let location;
            if kind < 0.45 {
                let (caps, z): (&[&str], Vec<String>) = if kind < 0.20 {
                    (&["move", "grab", "store"], zone(&mut rng, 0.2, 0.6))
                } else if kind < 0.30 {
                    (&["move", "store"], zone(&mut rng, 0.3, 0.8))
                } else if kind < 0.40 {
                    (&["move", "grab"], zone(&mut rng, 0.2, 0.6))
                } else {
                    (&["move", "grab", "store"], zone(&mut rng, 0.1, 0.3))
                };
                for c in caps {
                    s.add(*c, z.iter().cloned());
                }
                location = z[rng.below(z.len())].clone();
            } else {
                location = locs[rng.below(locations)].clone();
                let first = rng.below(STATION_SKILLS.len());
                s.add(STATION_SKILLS[first], [location.clone()]);
                if rng.chance(0.4) {
                    s.add(
                        STATION_SKILLS[rng.below(STATION_SKILLS.len())],
                        [location.clone()],
                    );
                }
            }
            let mut r = Robot::new(format!("robot_{i}"), s, location);
            r.in_service = !rng.chance(0.03);
            r.queued_work_s = if rng.chance(0.5) {
                (rng.unit() * 900.0).round()
            } else {
                0.0
            };
            r
        })
        .collect();
    (fleet, locs)
}

/// Seconds per action by capability × a per-robot speed factor, plus, for mobile robots,
/// 3 s per location step from the robot's position to each location it is used at.
/// Its lower bound (actions without travel) is exact for stationary robots.
pub struct SyntheticEstimator {
    speed: Vec<f64>,
    loc_index: HashMap<String, i64>,
}

impl SyntheticEstimator {
    pub fn new(robots: &[Robot], locations: &[String], seed: u64) -> Self {
        let mut rng = XorShift::new(seed ^ 0x5EED);
        SyntheticEstimator {
            speed: robots.iter().map(|_| 0.7 + 0.8 * rng.unit()).collect(),
            loc_index: locations
                .iter()
                .enumerate()
                .map(|(i, l)| (l.clone(), i as i64))
                .collect(),
        }
    }

    fn speed(&self, robot: &Robot) -> f64 {
        robot
            .id
            .strip_prefix("robot_")
            .and_then(|n| n.parse::<usize>().ok())
            .and_then(|i| self.speed.get(i).copied())
            .unwrap_or(1.0)
    }

    fn action_seconds(&self, robot: &Robot, rr: &RobotRequirement) -> f64 {
        let per = |c: &str| match c {
            "grab" => 8.0,
            "store" => 5.0,
            "move" => 0.0,
            "inspect" => 30.0,
            "glue" => 45.0,
            "screw" => 40.0,
            _ => 60.0,
        };
        self.speed(robot)
            * rr.entries()
                .map(|(c, ls)| per(c) * ls.len() as f64)
                .sum::<f64>()
    }
}

impl RuntimeEstimator for SyntheticEstimator {
    fn estimate(&self, q: &Query<'_>) -> f64 {
        let mut s = self.action_seconds(q.robot, q.requirement);
        if q.robot.mobile {
            let at = self.loc_index.get(&q.robot.location).copied().unwrap_or(0);
            for (_, ls) in q.requirement.entries() {
                for t in ls {
                    if let Some(l) = q.location_of(t).and_then(|l| self.loc_index.get(l)) {
                        s += 3.0 * (l - at).abs() as f64;
                    }
                }
            }
        }
        s
    }

    fn lower_bound(&self, robot: &Robot, _index: usize, requirement: &RobotRequirement) -> f64 {
        self.action_seconds(robot, requirement)
    }
}

/// The five ways of §7.4 to move an object `from` → `to`, as segments (turnovers between).
pub fn move_variant(
    k: usize,
    from: &LocationTerm,
    to: &LocationTerm,
) -> Vec<Vec<SimpleRequirement>> {
    let a = |c: &str, l: &LocationTerm| SimpleRequirement::at(c, l.clone());
    let transport = vec![a("move", from), a("store", from), a("move", to)];
    let load = if k == 2 || k == 3 {
        vec![a("grab", from)]
    } else {
        vec![a("move", from), a("grab", from)]
    };
    let unload = if k == 2 || k == 4 {
        vec![a("grab", to)]
    } else {
        vec![a("move", to), a("grab", to)]
    };
    match k {
        1 => vec![vec![
            a("move", from),
            a("grab", from),
            a("store", from),
            a("move", to),
            a("grab", to),
        ]],
        _ => vec![load, transport, unload],
    }
}

/// A task like §7.4's, generalised: an object at a concrete location is moved to a free
/// location `$station_0`, processed there, moved on to `$station_1`, … and finally to a
/// concrete destination; every move has `variants` (1–5) ways, so there are
/// `variants^transports` alternatives (one per skill-selector combination).
pub fn synthetic_alternatives(
    locations: &[String],
    transports: usize,
    variants: usize,
    seed: u64,
) -> Vec<Alternative> {
    let mut rng = XorShift::new(seed ^ 0xA17);
    let start = LocationTerm::loc(locations[rng.below(locations.len())].clone());
    let end = LocationTerm::loc(locations[rng.below(locations.len())].clone());
    let transports = transports.max(1);
    let variants = variants.clamp(1, 5);
    let ops: Vec<&str> = (0..transports)
        .map(|_| OPERATIONS[rng.below(OPERATIONS.len())])
        .collect();
    let total = variants.pow(transports as u32);
    (0..total)
        .map(|mut combo| {
            let mut segs: Vec<Vec<SimpleRequirement>> = Vec::new();
            let mut from = start.clone();
            let mut label = Vec::new();
            for (t, op) in ops.iter().enumerate() {
                let k = 1 + combo % variants;
                combo /= variants;
                label.push(k.to_string());
                let to = if t + 1 == transports {
                    end.clone()
                } else {
                    LocationTerm::var(format!("station_{t}"))
                };
                segs.extend(move_variant(k, &from, &to));
                if t + 1 < transports {
                    segs.push(vec![SimpleRequirement::at(*op, to.clone())]);
                }
                from = to;
            }
            Alternative {
                label: format!("variants {}", label.join("-")),
                requirement: task_requirement(&segs),
            }
        })
        .collect()
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BenchConfig {
    /// (robots, locations) per row.
    pub sizes: Vec<(usize, usize)>,
    pub seed: u64,
    /// Moves per task (operations at free stations between them).
    pub transports: usize,
    /// Ways per move (1–5, §7.4).
    pub variants: usize,
    /// Combination budget of the exhaustive reference per row (all alternatives together).
    pub exhaustive_cap: u64,
    pub exhaustive_time_limit_ms: u64,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            sizes: vec![
                (4, 3),
                (6, 3),
                (10, 5),
                (50, 10),
                (100, 20),
                (300, 50),
                (1000, 100),
            ],
            seed: 42,
            transports: 2,
            variants: 5,
            exhaustive_cap: 5_000_000,
            exhaustive_time_limit_ms: 2_000,
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct RunReport {
    pub ms: f64,
    pub combinations: u64,
    pub nodes: u64,
    pub pruned: u64,
    pub estimates: u64,
    pub best_cost: Option<f64>,
    pub best_alternative: Option<String>,
    pub stopped_at_cap: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    pub robots: usize,
    pub locations: usize,
    pub alternatives: usize,
    pub max_robot_requirements: usize,
    /// Building the fleet index (once per fleet state, shared by both searches).
    pub fleet_ms: f64,
    pub default: RunReport,
    pub exhaustive: RunReport,
    /// Same optimum cost; `None` when the exhaustive run stopped at its cap (then
    /// `default_not_worse` tells whether the default beat or matched what it enumerated).
    pub same_cost: Option<bool>,
    pub default_not_worse: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    pub config: BenchConfig,
    pub rows: Vec<BenchRow>,
}

fn report(ms: f64, out: &crate::search::AlternativesOutcome) -> RunReport {
    RunReport {
        ms,
        combinations: out.stats.combinations,
        nodes: out.stats.nodes,
        pruned: out.stats.pruned,
        estimates: out.stats.estimates,
        best_cost: out.best.as_ref().map(|c| c.cost.total),
        best_alternative: out.best_label.clone(),
        stopped_at_cap: out.stopped_at_cap,
    }
}

/// Times default vs exhaustive per size; see [`BenchConfig`].
pub fn run_bench(config: &BenchConfig) -> Result<BenchReport, SkillsError> {
    if config.sizes.iter().any(|&(r, l)| r == 0 || l == 0) {
        return Err(SkillsError::InvalidBench {
            field: "sizes".into(),
            problem: "robots and locations must be > 0".into(),
        });
    }
    if !(1..=5).contains(&config.variants) {
        return Err(SkillsError::InvalidBench {
            field: "variants".into(),
            problem: "must be 1 to 5".into(),
        });
    }
    if config.transports == 0 || config.transports > 4 {
        return Err(SkillsError::InvalidBench {
            field: "transports".into(),
            problem: "must be 1 to 4".into(),
        });
    }
    let model = CostModel::default();
    let mut rows = Vec::new();
    for &(nr, nl) in &config.sizes {
        let seed = config.seed ^ ((nr as u64) << 20) ^ nl as u64;
        let (robots, locs) = synthetic_factory(nr, nl, seed);
        let alts = synthetic_alternatives(&locs, config.transports, config.variants, seed);
        let est = SyntheticEstimator::new(&robots, &locs, seed);
        let t = Instant::now();
        let fleet = Fleet::new(&robots, &model)?;
        let fleet_ms = t.elapsed().as_secs_f64() * 1e3;
        let domains = Domains::new();
        let m = Matcher {
            fleet: &fleet,
            estimator: &est,
            check: &accept_all,
            domains: &domains,
        };
        let t = Instant::now();
        let fast = search_alternatives(&m, &alts, &SearchOptions::default());
        let default = report(t.elapsed().as_secs_f64() * 1e3, &fast);
        let t = Instant::now();
        let slow = exhaustive_alternatives(
            &m,
            &alts,
            &ExhaustiveOptions {
                max_combinations: Some(config.exhaustive_cap),
                time_limit: Some(Duration::from_millis(config.exhaustive_time_limit_ms)),
                max_rejections: 10,
            },
        );
        let exhaustive = report(t.elapsed().as_secs_f64() * 1e3, &slow);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
        let same_cost =
            (!slow.stopped_at_cap).then(|| match (default.best_cost, exhaustive.best_cost) {
                (Some(a), Some(b)) => close(a, b),
                (None, None) => true,
                _ => false,
            });
        let default_not_worse = match (default.best_cost, exhaustive.best_cost) {
            (Some(a), Some(b)) => a <= b || close(a, b),
            (_, None) => true,
            (None, Some(_)) => false,
        };
        rows.push(BenchRow {
            robots: nr,
            locations: nl,
            alternatives: alts.len(),
            max_robot_requirements: alts.iter().map(|a| a.requirement.len()).max().unwrap_or(0),
            fleet_ms,
            default,
            exhaustive,
            same_cost,
            default_not_worse,
        });
    }
    Ok(BenchReport {
        config: config.clone(),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factory_is_deterministic_and_mixed() {
        let (a, la) = synthetic_factory(200, 20, 3);
        let (b, _) = synthetic_factory(200, 20, 3);
        assert_eq!(a, b);
        assert_eq!(la.len(), 20);
        let mobile = a.iter().filter(|r| r.mobile).count();
        assert!(mobile > 50 && mobile < 130, "{mobile}");
        assert!(a.iter().any(|r| r.skillset.has("inspect")));
        let (c, _) = synthetic_factory(200, 20, 4);
        assert_ne!(a, c);
    }

    #[test]
    fn alternatives_cover_every_variant_combination() {
        let (_, locs) = synthetic_factory(10, 5, 1);
        let alts = synthetic_alternatives(&locs, 2, 5, 1);
        assert_eq!(alts.len(), 25);
        // Variant 1 both ways: one robot requirement per move plus the operation.
        assert_eq!(alts[0].requirement.len(), 3);
        // Variant 5 both ways: three per move plus the operation.
        assert_eq!(alts[24].requirement.len(), 7);
        let labels: std::collections::BTreeSet<_> = alts.iter().map(|a| &a.label).collect();
        assert_eq!(labels.len(), 25);
        assert_eq!(
            alts[0]
                .requirement
                .variables()
                .into_iter()
                .collect::<Vec<_>>(),
            ["station_0"]
        );
    }

    #[test]
    fn small_bench_rows_agree_with_the_reference() {
        let cfg = BenchConfig {
            sizes: vec![(6, 3), (9, 4)],
            transports: 2,
            variants: 2,
            exhaustive_cap: 5_000_000,
            exhaustive_time_limit_ms: 60_000,
            ..Default::default()
        };
        let r = run_bench(&cfg).unwrap();
        for row in &r.rows {
            assert_eq!(row.same_cost, Some(true), "{row:?}");
            assert!(row.default.combinations <= row.exhaustive.combinations);
        }
        assert!(serde_json::to_string(&r)
            .unwrap()
            .contains("\"same_cost\":true"));
        assert!(run_bench(&BenchConfig {
            variants: 0,
            ..Default::default()
        })
        .is_err());
    }

    /// `cargo test --release -p skillmesh-skills -- --ignored bench`
    #[test]
    #[ignore]
    fn bench_default_grid() {
        let r = run_bench(&BenchConfig::default()).unwrap();
        println!("{}", serde_json::to_string_pretty(&r).unwrap());
        for row in &r.rows {
            assert!(row.default_not_worse, "{row:?}");
            assert_ne!(row.same_cost, Some(false), "{row:?}");
        }
    }
}
