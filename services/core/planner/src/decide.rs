//! Stages 5–7 (§6.3): match, check, cost, assign — and the account of it: the candidate
//! robot collections per combination (Definition 9, before the checks), the ones the checks
//! ruled out and why, and the chosen plan with its cost.
//!
//! The combinations are searched in order with a shared bound (each only for something
//! cheaper than the best so far), each with its own estimator/check over the collected
//! answers ([`Oracle`]). The default search is the skills crate's branch and bound; the
//! exhaustive mode enumerates every binding × assignment per combination (the reference).

use crate::answers::{Answers, Oracle};
use crate::pipeline::Prepared;
use crate::refusal::{refusal, RefusalExt};
use serde_json::Value;
use skillmesh_proto::planner::{
    CandidateSet, Chosen, CostBreakdown, Plan, PlannedAction, Refusal, Rejection,
    RequirementCombination, RobotCost, Stage,
};
use skillmesh_skills::{
    candidate_assignments, candidate_collections, exhaustive, search, Candidate, CostModel,
    ExhaustiveOptions, Fleet, Matcher, SearchOptions,
};
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// How to decide.
#[derive(Clone, Debug)]
pub struct DecideOptions {
    /// Enumerate everything (the reference) instead of branch and bound.
    pub exhaustive: bool,
    /// Combination budget of the exhaustive mode per combination.
    pub exhaustive_cap: u64,
    /// Time budget of the exhaustive mode for all combinations together.
    pub exhaustive_time_limit: Duration,
    /// Compute the candidate collections and rejections of every combination.
    pub explain: bool,
    /// At most this many (assignment, binding)s are enumerated per combination to list
    /// its candidate collections.
    pub explain_limit: usize,
}

impl Default for DecideOptions {
    fn default() -> Self {
        DecideOptions {
            exhaustive: false,
            exhaustive_cap: 2_000_000,
            exhaustive_time_limit: Duration::from_secs(20),
            explain: true,
            explain_limit: 20_000,
        }
    }
}

/// Candidates and rejections of one combination (Definition 9, then the checks).
fn explain_combination(
    fleet: &Fleet<'_>,
    p: &Prepared,
    ci: usize,
    oracle: &Oracle<'_>,
    limit: usize,
    rejected: &mut Vec<Rejection>,
) -> (CandidateSet, bool) {
    let c = &p.combinations[ci];
    let en = candidate_assignments(fleet, &c.requirement, &c.domains, None, limit);
    let cols = candidate_collections(&en.assignments);
    let mut collections = Vec::new();
    for col in &cols {
        let ids: Vec<String> = col.collection.0.iter().cloned().collect();
        let mut first_reason = None;
        let passes = col.assignments.iter().any(|a| {
            let Some(t) = c
                .traces
                .iter()
                .position(|(b, _)| a.binding.iter().all(|(k, v)| b.get(k) == Some(v)))
            else {
                return false;
            };
            let verdict = a
                .robots
                .iter()
                .enumerate()
                .try_for_each(|(j, r)| oracle.check_trace(r, t, j));
            if let Err(e) = &verdict {
                first_reason.get_or_insert_with(|| e.clone());
            }
            verdict.is_ok()
        });
        if !passes {
            let reason = first_reason.unwrap_or_else(|| "no simulated path for its binding".into());
            // One entry per (collection, reason): the same check fails in many combinations.
            match rejected
                .iter_mut()
                .find(|r| r.stage == Stage::Check && r.candidate == ids && r.reason == reason)
            {
                Some(r) => {
                    r.combination.push(' ');
                    r.combination.push_str(&c.id);
                }
                None => rejected.push(Rejection {
                    candidate: ids.clone(),
                    combination: c.id.clone(),
                    stage: Stage::Check,
                    reason,
                }),
            }
        }
        collections.push(ids);
    }
    (
        CandidateSet {
            combination: c.id.clone(),
            collections,
        },
        en.truncated,
    )
}

fn cost_of(cand: &Candidate) -> CostBreakdown {
    CostBreakdown {
        total: cand.cost.total,
        robots: cand
            .cost
            .robots
            .iter()
            .map(|r| RobotCost {
                robot: r.robot.clone(),
                value: r.value.total,
                value_parts: [
                    ("base", r.value.base),
                    ("skills", r.value.skills),
                    ("unique_skills", r.value.unique),
                    ("frequent_skills", r.value.frequent),
                    ("location", r.value.location),
                ]
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
                runtime_s: r.runtime_s,
                queued_s: r.queued_s,
                cost: r.cost,
            })
            .collect(),
    }
}

/// An admissible bound of a combination's cost: Σ over its robot requirements of the
/// cheapest (static value × smallest estimate) among the robots that answered for it and
/// pass its checks on at least one of its paths (every answer is in already, so a
/// combination only robots the checks rule out could make cheap is skipped unsearched).
fn combination_bound(fleet: &Fleet<'_>, oracle: &Oracle<'_>) -> f64 {
    let n = oracle.combination.requirement.len();
    let paths = oracle.combination.traces.len();
    (0..n)
        .map(|j| {
            fleet
                .robots()
                .iter()
                .enumerate()
                .filter(|(_, r)| r.in_service)
                .filter(|(i, _)| (0..paths).any(|t| oracle.passes(*i, t, j)))
                .map(|(i, r)| {
                    let lb = skillmesh_skills::RuntimeEstimator::lower_bound(
                        oracle,
                        r,
                        j,
                        &oracle.combination.requirement.requirements()[j],
                    );
                    fleet.value(i).static_total() * lb
                })
                .filter(|c| c.is_finite())
                .fold(f64::INFINITY, f64::min)
        })
        .sum::<f64>()
        .max(0.0)
}

/// The refusal when no combination has a feasible candidate.
fn no_plan(unsatisfiable: &[String], check_reasons: &[String]) -> Refusal {
    if let Some(reason) = check_reasons.first() {
        let mut all: Vec<String> = check_reasons.to_vec();
        all.sort();
        all.dedup();
        return refusal(
            Stage::Check,
            "rejected",
            format!("Every robot that could do it declined: {reason}."),
            format!("Alle Roboter, die es könnten, lehnen ab: {reason}."),
        )
        .with_data("reasons", all);
    }
    let detail = unsatisfiable
        .first()
        .cloned()
        .unwrap_or_else(|| "no robot collection satisfies the task requirements".into());
    refusal(
        Stage::Match,
        "no_robot",
        format!("No robot or team of robots can do this: {detail}."),
        format!("Kein Roboter und kein Team von Robotern kann das: {detail}."),
    )
    .with_data("unsatisfiable", unsatisfiable.to_vec())
}

/// Stages 5–7: the cheapest feasible plan over all combinations, or why there is none.
pub fn decide(
    p: &Prepared,
    answers: &Answers,
    model: &CostModel,
    opts: &DecideOptions,
) -> Result<Plan, Refusal> {
    let started = Instant::now();
    let fleet = Fleet::new(&p.robots, model).map_err(|e| {
        refusal(
            Stage::Match,
            "cost_model",
            format!("The cost model is invalid: {e}."),
            format!("Das Kostenmodell ist ungültig: {e}."),
        )
    })?;
    let mut best: Option<(usize, Candidate)> = None;
    let mut rejected = Vec::new();
    let mut candidates = Vec::new();
    let mut considered = 0u64;
    let mut unsatisfiable = Vec::new();
    let mut check_reasons = Vec::new();
    let mut truncated = 0usize;
    let mut capped = false;
    // The default search visits the combinations cheapest bound first, so the shared bound
    // is tight early, and skips those whose bound cannot beat the best found (the bound:
    // every robot requirement at its cheapest robot's static value × smallest estimate,
    // never above a real cost). The exhaustive reference keeps the model's order.
    let mut order: Vec<(f64, usize)> = p
        .combinations
        .iter()
        .enumerate()
        .map(|(ci, c)| {
            let lb = if opts.exhaustive {
                0.0
            } else {
                let oracle = Oracle::new(c, &p.segments[ci], &p.table, answers, &p.robot_ix);
                combination_bound(&fleet, &oracle)
            };
            (lb, ci)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut sets: Vec<Option<CandidateSet>> = vec![None; p.combinations.len()];
    for &(lb, ci) in &order {
        let c = &p.combinations[ci];
        let oracle = Oracle::new(c, &p.segments[ci], &p.table, answers, &p.robot_ix);
        if opts.explain {
            let (set, cut) =
                explain_combination(&fleet, p, ci, &oracle, opts.explain_limit, &mut rejected);
            truncated += usize::from(cut);
            sets[ci] = Some(set);
        }
        if best.as_ref().is_some_and(|(_, b)| lb >= b.cost.total) {
            continue;
        }
        let m = Matcher {
            fleet: &fleet,
            estimator: &oracle,
            check: &oracle,
            domains: &c.domains,
        };
        let bound = best.as_ref().map_or(f64::INFINITY, |(_, b)| b.cost.total);
        let outcome = if opts.exhaustive {
            let left = opts.exhaustive_time_limit.saturating_sub(started.elapsed());
            if left.is_zero() {
                capped = true;
                continue;
            }
            let mut o = exhaustive(
                &m,
                &c.requirement,
                &ExhaustiveOptions {
                    max_combinations: Some(opts.exhaustive_cap),
                    time_limit: Some(left),
                    max_rejections: 100,
                },
            );
            capped |= o.stopped_at_cap;
            // Same tie rule as the shared bound of the default search: earlier wins.
            if o.best.as_ref().is_some_and(|b| b.cost.total >= bound) {
                o.best = None;
            }
            o
        } else {
            search(
                &m,
                &c.requirement,
                &SearchOptions {
                    upper_bound: bound,
                    // Every answer is in `answers` already: checking costs no round trip.
                    eager_checks: true,
                    ..Default::default()
                },
            )
        };
        considered += outcome.stats.combinations;
        unsatisfiable.extend(outcome.unsatisfiable.iter().cloned());
        check_reasons.extend(outcome.rejected.iter().map(|r| r.reason.clone()));
        if let Some(b) = outcome.best {
            // The search only returns something cheaper than the bound; the check keeps the
            // rule explicit (on equal cost the combination earlier in the model wins).
            let better = best.as_ref().is_none_or(|(bi, bb)| {
                b.cost.total < bb.cost.total || (b.cost.total == bb.cost.total && ci < *bi)
            });
            if better {
                best = Some((ci, b));
            }
        }
    }
    candidates.extend(sets.into_iter().flatten());
    let Some((ci, cand)) = best else {
        // The checks' own words first (the search reports a missing estimate as a number).
        let mut reasons: Vec<String> = rejected
            .iter()
            .filter(|r| r.stage == Stage::Check)
            .map(|r| r.reason.clone())
            .collect();
        reasons.extend(check_reasons);
        let mut r = no_plan(&unsatisfiable, &reasons);
        if !p.unavailable.is_empty() {
            r = r.with_data(
                "unavailable",
                serde_json::to_value(&p.unavailable).unwrap_or(Value::Null),
            );
        }
        return Err(r);
    };
    let c = &p.combinations[ci];
    let t = c
        .trace_index(
            &cand
                .binding
                .iter()
                .map(|(k, v)| (k.as_str(), v.as_str()))
                .collect::<Vec<_>>(),
        )
        .ok_or_else(|| {
            refusal(
                Stage::Assign,
                "internal",
                "The chosen binding has no simulated path.",
                "Für die gewählte Belegung gibt es keinen simulierten Pfad.",
            )
        })?;
    let (binding, trace) = &c.traces[t];
    let oracle = Oracle::new(c, &p.segments[ci], &p.table, answers, &p.robot_ix);
    let mut assignment = BTreeMap::new();
    let mut actions = Vec::new();
    for (j, (_, acts)) in trace.requirements().iter().enumerate() {
        let robot = cand.assignment.get(j).cloned().unwrap_or_default();
        let est = p
            .robot_ix
            .get(&robot)
            .and_then(|&r| oracle.segment_estimate(r, t, j))
            .unwrap_or(0.0);
        for a in acts {
            assignment.insert(a.node_id.clone(), robot.clone());
            actions.push(PlannedAction {
                node_id: a.node_id.clone(),
                robot: robot.clone(),
                skill: a.skill.clone(),
                location: crate::paths::location_str(a).into_owned(),
                inputs: a.inputs.clone(),
                estimate_s: est / acts.len().max(1) as f64,
            });
        }
    }
    // Part of the explanation: every combination's robot requirements in words.
    let requirements = p
        .combinations
        .iter()
        .filter(|_| opts.explain)
        .map(|c| RequirementCombination {
            label: c.label.clone(),
            choices: c.choices.clone(),
            robot_requirements: c
                .requirement
                .requirements()
                .iter()
                .map(crate::describe_requirement)
                .collect(),
        })
        .collect();
    for (label, why) in &p.simulation_failures {
        rejected.push(Rejection {
            candidate: vec![],
            combination: label.clone(),
            stage: Stage::Simulate,
            reason: why.clone(),
        });
    }
    for (robot, why) in &p.unavailable {
        rejected.push(Rejection {
            candidate: vec![robot.clone()],
            combination: String::new(),
            stage: Stage::Match,
            reason: format!("{robot} is unavailable: {why}"),
        });
    }
    // Turnovers: who hands over to whom on the chosen path.
    let handovers: Vec<String> = c
        .starts
        .iter()
        .enumerate()
        .skip(1)
        .map(|(j, s)| {
            let (a, b) = (&cand.assignment[j - 1], &cand.assignment[j]);
            if a == b {
                format!("{s}: {b} goes on")
            } else {
                format!("{s}: {a} → {b}")
            }
        })
        .collect();
    let robots: Vec<String> = cand.collection.0.iter().cloned().collect();
    let n_candidates: usize = candidates
        .iter()
        .map(|c: &CandidateSet| c.collections.len())
        .sum();
    let mut explanation = vec![
        format!(
            "initialize: {} with {}",
            p.call.task,
            serde_json::to_string(&p.args).unwrap_or_default()
        ),
        format!(
            "unfold: {} is iTax class {}; {} free-variable binding(s) to simulate",
            p.task.id, p.itax, p.bindings_total
        ),
        format!(
            "simulate: {} execution path(s) from {} simulation(s), {} ruled out by the simulation",
            p.traces_total,
            p.simulation_runs,
            p.simulation_failures.len()
        ),
    ];
    explanation.extend(p.why.iter().map(|w| format!("requirements: {w}")));
    explanation.push(format!(
        "match: {} robot(s) available of {}{}; {} candidate robot collection(s) over all combinations{}; {} (assignment, binding) combination(s) considered by the {} search{}",
        p.robots.iter().filter(|r| r.in_service).count(),
        p.robots.len(),
        if p.unavailable.is_empty() {
            String::new()
        } else {
            format!(
                " (unavailable: {})",
                p.unavailable
                    .iter()
                    .map(|(r, w)| format!("{r}: {w}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        n_candidates,
        if truncated > 0 {
            format!(" (listing cut at {} per combination in {truncated})", opts.explain_limit)
        } else {
            String::new()
        },
        considered,
        if opts.exhaustive { "exhaustive" } else { "branch-and-bound" },
        if capped { ", stopped at its cap" } else { "" }
    ));
    explanation.push(format!(
        "check: {} candidate collection(s) ruled out by the robots' checks ({} distinct with their reasons)",
        rejected
            .iter()
            .filter(|r| r.stage == Stage::Check)
            .map(|r| r.combination.split(' ').count())
            .sum::<usize>(),
        rejected.iter().filter(|r| r.stage == Stage::Check).count()
    ));
    explanation.push(format!(
        "assign: {} via {}; {}; cost {:.1}",
        robots.join(" + "),
        c.label,
        if binding.is_empty() {
            "no free variables".to_string()
        } else {
            binding
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        },
        cand.cost.total
    ));
    if !handovers.is_empty() {
        explanation.push(format!("turnovers: {}", handovers.join("; ")));
    }
    Ok(Plan {
        plan_id: uuid::Uuid::new_v4(),
        call: p.call.clone(),
        args: p.args.clone(),
        graph: p.graph.clone(),
        kb_revision: p.kb_revision,
        itax: p.itax.clone(),
        chosen: Chosen {
            combination: c.label.clone(),
            robots,
            assignment,
            bindings: binding.clone(),
            cost: cost_of(&cand),
        },
        actions,
        selector_choices: trace.choices.clone(),
        requirements,
        candidates,
        rejected,
        explanation,
        combinations_considered: considered,
        planning_ms: started.elapsed().as_secs_f64() * 1000.0,
    })
}
