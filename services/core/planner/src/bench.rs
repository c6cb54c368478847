//! `skillmesh bench plan`: the §7.4 call in-process, and the synthetic factories of the
//! skills crate (default search vs the exhaustive reference).
//!
//! The §7.4 figures time [`prepare`] + [`decide`] with answers computed beforehand from
//! the KB the way the simulated adapters compute them ([`local_answers`]): in the service
//! those answers are bus round trips, which this benchmark leaves out on purpose.

use crate::decide::{decide, DecideOptions};
use crate::local::local_answers;
use crate::pipeline::{fleet_from_kb, prepare, prepare_cached, PathCache};
use serde::Serialize;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::TaskCall;
use skillmesh_skills::bench::{run_bench, BenchConfig, BenchReport};
use skillmesh_skills::CostModel;
use skillmesh_taskmodel::TaskLibrary;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

#[derive(Clone, Debug, Serialize)]
pub struct Timing {
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
}

fn timing(mut ms: Vec<f64>) -> Timing {
    ms.sort_by(f64::total_cmp);
    Timing {
        median_ms: ms.get(ms.len() / 2).copied().unwrap_or(0.0),
        min_ms: ms.first().copied().unwrap_or(0.0),
        max_ms: ms.last().copied().unwrap_or(0.0),
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct CallReport {
    pub call: String,
    pub runs: usize,
    pub answers: &'static str,
    pub combinations: usize,
    pub simulated_paths: usize,
    /// Simulations that found those paths (free variables simulated symbolically).
    pub simulation_runs: usize,
    pub questions: usize,
    /// Initialize, unfold, simulate, requirements (nothing cached).
    pub prepare: Timing,
    /// The same with the simulation reused from the planner's cache (same call, same KB
    /// revision, same robots in service): what a re-plan costs.
    pub prepare_cached: Timing,
    /// prepare (cached) + decide.
    pub plan_cached: Timing,
    /// prepare with the unfolded task reused but the simulation not (what the service does
    /// after a KB change the simulation asked about, e.g. the object moved) + decide.
    pub plan_resimulated: Timing,
    /// prepare + decide after a robot moved (a new KB revision the simulation never asked
    /// about: its reads are checked and it is reused), what most re-plans of a busy mesh cost.
    pub plan_after_robot_moved: Timing,
    /// Match, check, cost, assign without listing every combination's candidates.
    pub decide: Timing,
    /// prepare + decide: the plan.
    pub plan: Timing,
    /// decide with the full explanation (candidates and rejections of every combination).
    pub decide_explained: Timing,
    pub chosen: Vec<String>,
    pub cost: f64,
    pub combinations_considered: u64,
    pub exhaustive_ms: f64,
    pub exhaustive_cost: Option<f64>,
    pub exhaustive_combinations: u64,
    pub same_cost: Option<bool>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PlanBenchReport {
    pub mrk40: CallReport,
    pub synthetic: BenchReport,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Times `call` `runs` times (median), once exhaustively, and the synthetic grid.
pub fn run_plan_bench(
    kb: &KnowledgeBase,
    lib: &TaskLibrary,
    call: &str,
    runs: usize,
    synthetic: &BenchConfig,
) -> Result<PlanBenchReport, String> {
    let tc = TaskCall::parse(call).map_err(|e| format!("`{call}`: {e}"))?;
    let model = CostModel::default();
    let fleet = || fleet_from_kb(kb, &BTreeMap::new(), &BTreeMap::new());
    let first = prepare(&tc, kb, lib, fleet()).map_err(|r| r.message)?;
    let answers = local_answers(&first, kb);
    let quiet = DecideOptions {
        explain: false,
        ..Default::default()
    };
    let reference = decide(&first, &answers, &model, &quiet).map_err(|r| r.message)?;
    let runs = runs.max(1);
    let (mut prep, mut dec, mut total, mut explained) = (vec![], vec![], vec![], vec![]);
    for _ in 0..runs {
        let f = fleet();
        let t = Instant::now();
        let p = prepare(&tc, kb, lib, f).map_err(|r| r.message)?;
        let prepared_ms = ms(t);
        let t = Instant::now();
        let plan = decide(&p, &answers, &model, &quiet).map_err(|r| r.message)?;
        let decided_ms = ms(t);
        if plan.chosen.cost.total != reference.chosen.cost.total {
            return Err("the plan changed between runs".into());
        }
        prep.push(prepared_ms);
        dec.push(decided_ms);
        total.push(prepared_ms + decided_ms);
    }
    let mut cache = PathCache::default();
    let (mut warm, mut warm_total) = (vec![], vec![]);
    for i in 0..=runs {
        let f = fleet();
        let t = Instant::now();
        let p = prepare_cached(&tc, kb, lib, f, Some(&mut cache)).map_err(|r| r.message)?;
        let prepared_ms = ms(t);
        let t = Instant::now();
        decide(&p, &answers, &model, &quiet).map_err(|r| r.message)?;
        let decided_ms = ms(t);
        if i > 0 {
            warm.push(prepared_ms);
            warm_total.push(prepared_ms + decided_ms);
        }
    }
    let mut revised = vec![];
    for _ in 0..runs {
        cache.forget_simulations();
        let f = fleet();
        let t = Instant::now();
        let p = prepare_cached(&tc, kb, lib, f, Some(&mut cache)).map_err(|r| r.message)?;
        decide(&p, &answers, &model, &quiet).map_err(|r| r.message)?;
        revised.push(ms(t));
    }
    let mut robot_moved = vec![];
    let mut moving = kb.clone();
    let robot = kb
        .robots()
        .into_iter()
        .find(|r| kb.property(r, "location").is_ok())
        .ok_or("no robot with a location to move")?;
    let places: Vec<String> = kb.locations().into_iter().take(2).collect();
    for i in 0..runs {
        let change = skillmesh_proto::kb::ChangeSet {
            expected_revision: None,
            changes: vec![skillmesh_proto::kb::Change::SetProperty {
                id: robot.clone(),
                property: "location".into(),
                value: places[i % places.len()].clone().into(),
            }],
        };
        moving.apply(&change).map_err(|e| format!("{e:?}"))?;
        let f = fleet_from_kb(&moving, &BTreeMap::new(), &BTreeMap::new());
        let t = Instant::now();
        let p = prepare_cached(&tc, &moving, lib, f, Some(&mut cache)).map_err(|r| r.message)?;
        decide(&p, &answers, &model, &quiet).map_err(|r| r.message)?;
        robot_moved.push(ms(t));
    }
    if cache.revalidated < runs as u64 {
        return Err(format!(
            "a robot's move undid the simulation ({} of {runs} reused)",
            cache.revalidated
        ));
    }
    for _ in 0..runs.clamp(1, 20) {
        let t = Instant::now();
        decide(&first, &answers, &model, &DecideOptions::default()).map_err(|r| r.message)?;
        explained.push(ms(t));
    }
    let t = Instant::now();
    let slow = decide(
        &first,
        &answers,
        &model,
        &DecideOptions {
            exhaustive: true,
            explain: false,
            exhaustive_time_limit: Duration::from_secs(30),
            ..Default::default()
        },
    );
    let exhaustive_ms = ms(t);
    let exhaustive_cost = slow.as_ref().ok().map(|p| p.chosen.cost.total);
    let q = first.questions();
    let mrk40 = CallReport {
        call: call.to_string(),
        runs,
        answers: "local: computed from KB data the way the simulated adapters compute them (travel by distance and speed, skill durations; payload, carry limit, gripper checks)",
        combinations: first.combinations.len(),
        simulated_paths: first.traces_total,
        simulation_runs: first.simulation_runs,
        questions: q.checks.len() + q.estimates.len(),
        prepare: timing(prep),
        prepare_cached: timing(warm),
        plan_cached: timing(warm_total),
        plan_resimulated: timing(revised),
        plan_after_robot_moved: timing(robot_moved),
        decide: timing(dec),
        plan: timing(total),
        decide_explained: timing(explained),
        chosen: reference.chosen.robots.clone(),
        cost: reference.chosen.cost.total,
        combinations_considered: reference.combinations_considered,
        exhaustive_ms,
        exhaustive_cost,
        exhaustive_combinations: slow.as_ref().map_or(0, |p| p.combinations_considered),
        same_cost: exhaustive_cost.map(|c| {
            (c - reference.chosen.cost.total).abs() <= 1e-9 * c.abs().max(1.0)
        }),
    };
    let synthetic = run_bench(synthetic).map_err(|e| e.to_string())?;
    Ok(PlanBenchReport { mrk40, synthetic })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bench_reports_the_74_call_and_agreeing_synthetic_rows() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..");
        let kb = skillmesh_ontology::load_dir(root.join("kb/mrk40")).unwrap();
        let lib = TaskLibrary::load_dir(&root.join("tasks/mrk40")).unwrap();
        let cfg = BenchConfig {
            sizes: vec![(6, 3)],
            variants: 2,
            exhaustive_time_limit_ms: 60_000,
            ..Default::default()
        };
        let r =
            run_plan_bench(&kb, &lib, "bring_object(object=edelgold_b_minus)", 2, &cfg).unwrap();
        assert_eq!(r.mrk40.runs, 2);
        assert!(r.mrk40.plan.median_ms >= r.mrk40.decide.min_ms);
        assert_eq!(r.mrk40.same_cost, Some(true));
        assert_eq!(r.synthetic.rows[0].same_cost, Some(true));
        assert!(run_plan_bench(&kb, &lib, "nonsense(", 1, &cfg).is_err());
    }
}
