//! The reference search: enumerate every binding × every assignment.

use super::memo::{candidate, requirement_vars, Memo, Oracle};
use super::{ExhaustiveOptions, Matcher, SearchOutcome};
use crate::index::{describe, relevant_robots};
use crate::requirement::TaskRequirement;
use crate::satisfy::skillset_satisfies;
use crate::term::Binding;
use std::time::Instant;

/// The reference: every binding of every variable (its domain, or every location) × every
/// assignment of a relevant robot to every robot requirement, each tested with Definition 6
/// per requirement (= Definition 9 for the collection), estimated, checked and priced.
pub fn exhaustive(
    m: &Matcher<'_>,
    tr: &TaskRequirement,
    opts: &ExhaustiveOptions,
) -> SearchOutcome {
    exhaustive_bounded(
        m,
        tr,
        opts,
        f64::INFINITY,
        opts.max_combinations,
        Memo::default(),
    )
    .0
}

pub(super) fn exhaustive_bounded<'t>(
    m: &Matcher<'_>,
    tr: &'t TaskRequirement,
    opts: &ExhaustiveOptions,
    upper_bound: f64,
    max_combinations: Option<u64>,
    memo: Memo<'t>,
) -> (SearchOutcome, Memo<'t>) {
    let fleet = m.fleet;
    let start = Instant::now();
    let vars: Vec<String> = tr.variables().into_iter().map(String::from).collect();
    let (relevant, removed) = relevant_robots(fleet, tr);
    let rr_vars = requirement_vars(tr, &vars);
    let mut o = Oracle::new(m, tr, &vars, rr_vars, opts.max_rejections, memo);
    let choices: Vec<Vec<u32>> = vars
        .iter()
        .map(|v| match m.domains.get(v) {
            Some(d) => d
                .iter()
                .filter_map(|l| fleet.loc_ix.get(l).copied())
                .collect(),
            None => (0..fleet.locs.len() as u32).collect(),
        })
        .collect();
    let n = tr.len();
    let mut best = upper_bound;
    let mut best_candidate = None;
    let mut stopped = false;
    let mut any_satisfying = vec![false; n];
    let empty_choice = vars.is_empty() || choices.iter().all(|c| !c.is_empty());
    let mut bidx = vec![0usize; vars.len()];
    'bindings: while empty_choice && (n == 0 || !relevant.is_empty()) {
        let bvals: Vec<u32> = (0..vars.len()).map(|k| choices[k][bidx[k]]).collect();
        let binding: Binding = vars
            .iter()
            .zip(&bvals)
            .map(|(v, &l)| (v.clone(), fleet.locs[l as usize].clone()))
            .collect();
        let mut aidx = vec![0usize; n];
        loop {
            o.stats.combinations += 1;
            if max_combinations.is_some_and(|cap| o.stats.combinations > cap)
                || (o.stats.combinations.is_multiple_of(4096)
                    && opts.time_limit.is_some_and(|t| start.elapsed() > t))
            {
                o.stats.combinations -= 1;
                stopped = true;
                break 'bindings;
            }
            let assign: Vec<u32> = aidx.iter().map(|&i| relevant[i]).collect();
            let ok = (0..n).all(|j| {
                let s = skillset_satisfies(
                    &fleet.robots[assign[j] as usize].skillset,
                    &tr.requirements()[j],
                    &binding,
                );
                any_satisfying[j] |= s;
                s
            });
            if ok {
                o.stats.satisfying += 1;
                let values: Vec<Vec<u32>> = (0..n)
                    .map(|j| o.rr_vars[j].iter().map(|&v| bvals[v]).collect())
                    .collect();
                let est: Result<Vec<f64>, String> = (0..n)
                    .map(|j| o.estimate(assign[j], j as u32, &values[j]))
                    .collect();
                if let Ok(est) = est {
                    let checks_pass =
                        (0..n).all(|j| o.check(assign[j], j as u32, &values[j]).is_ok());
                    if checks_pass {
                        let cost = o.price(&assign, &est, &binding);
                        if cost.total < best {
                            best = cost.total;
                            best_candidate = Some(candidate(fleet, &assign, binding.clone(), cost));
                        }
                    }
                }
            }
            // next assignment
            let mut k = 0;
            while k < n {
                aidx[k] += 1;
                if aidx[k] < relevant.len() {
                    break;
                }
                aidx[k] = 0;
                k += 1;
            }
            if k == n {
                break;
            }
        }
        let mut k = 0;
        while k < vars.len() {
            bidx[k] += 1;
            if bidx[k] < choices[k].len() {
                break;
            }
            bidx[k] = 0;
            k += 1;
        }
        if k == vars.len() {
            break;
        }
    }
    let unsatisfiable = if stopped || best_candidate.is_some() {
        vec![]
    } else {
        (0..n)
            .filter(|&j| !any_satisfying[j])
            .map(|j| {
                format!(
                    "robot requirement #{j} {}: no in-service robot offers it",
                    describe(&tr.requirements()[j])
                )
            })
            .collect()
    };
    let out = SearchOutcome {
        best: best_candidate,
        stats: o.stats,
        rejected: o.rejected,
        unsatisfiable,
        removed,
        stopped_at_cap: stopped,
    };
    (out, o.memo)
}
