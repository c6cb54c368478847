//! One search over the alternatives of a task (one task requirement per combination of
//! skill-selector choices), sharing the bound and the robots' answers.

use super::bnb::search_memo;
use super::exhaustive::exhaustive_bounded;
use super::memo::Memo;
use super::{
    Candidate, ExhaustiveOptions, Matcher, Rejection, SearchOptions, SearchOutcome, SearchStats,
};
use crate::requirement::TaskRequirement;
use serde::Serialize;
use std::time::{Duration, Instant};

/// A task requirement for one combination of skill-selector choices.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Alternative {
    pub label: String,
    pub requirement: TaskRequirement,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlternativeSummary {
    pub label: String,
    /// The best cost found in this alternative that beat the bound at the time (None when
    /// nothing did or it is infeasible).
    pub best_cost: Option<f64>,
    pub stats: SearchStats,
    pub unsatisfiable: Vec<String>,
    pub rejected: Vec<Rejection>,
    pub stopped_at_cap: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlternativesOutcome {
    pub best_label: Option<String>,
    pub best: Option<Candidate>,
    pub per_alternative: Vec<AlternativeSummary>,
    pub stats: SearchStats,
    pub stopped_at_cap: bool,
}

fn summarize(label: &str, out: &SearchOutcome) -> AlternativeSummary {
    AlternativeSummary {
        label: label.to_string(),
        best_cost: out.best.as_ref().map(|c| c.cost.total),
        stats: out.stats.clone(),
        unsatisfiable: out.unsatisfiable.clone(),
        rejected: out.rejected.clone(),
        stopped_at_cap: out.stopped_at_cap,
    }
}

/// The cheapest candidate over all alternatives; each alternative is searched only for
/// candidates cheaper than the best so far (the bound is shared). Ties keep the earlier.
/// Estimates and checks are asked once per (robot, requirement content, binding) for the
/// whole call, so the estimator and the check must answer by content (not by `index`).
pub fn search_alternatives(
    m: &Matcher<'_>,
    alternatives: &[Alternative],
    opts: &SearchOptions,
) -> AlternativesOutcome {
    let mut bound = opts.upper_bound;
    let mut out = AlternativesOutcome {
        best_label: None,
        best: None,
        per_alternative: vec![],
        stats: SearchStats::default(),
        stopped_at_cap: false,
    };
    let mut memo = Memo::default();
    for alt in alternatives {
        let o = SearchOptions {
            upper_bound: bound,
            ..opts.clone()
        };
        let (r, back) = search_memo(m, &alt.requirement, &o, memo);
        memo = back;
        out.stats.add(&r.stats);
        out.per_alternative.push(summarize(&alt.label, &r));
        if let Some(c) = r.best {
            bound = c.cost.total;
            out.best_label = Some(alt.label.clone());
            out.best = Some(c);
        }
    }
    out
}

/// The reference over alternatives: each enumerated exhaustively; `max_combinations` is
/// the budget for all of them together.
pub fn exhaustive_alternatives(
    m: &Matcher<'_>,
    alternatives: &[Alternative],
    opts: &ExhaustiveOptions,
) -> AlternativesOutcome {
    let mut out = AlternativesOutcome {
        best_label: None,
        best: None,
        per_alternative: vec![],
        stats: SearchStats::default(),
        stopped_at_cap: false,
    };
    let mut bound = f64::INFINITY;
    let started = Instant::now();
    let mut memo = Memo::default();
    for alt in alternatives {
        let left = opts
            .max_combinations
            .map(|c| c.saturating_sub(out.stats.combinations));
        let time_left = opts.time_limit.map(|t| t.saturating_sub(started.elapsed()));
        if left == Some(0) || time_left == Some(Duration::ZERO) {
            out.stopped_at_cap = true;
            break;
        }
        let o = ExhaustiveOptions {
            time_limit: time_left,
            ..opts.clone()
        };
        let (r, back) = exhaustive_bounded(m, &alt.requirement, &o, bound, left, memo);
        memo = back;
        out.stats.add(&r.stats);
        out.stopped_at_cap |= r.stopped_at_cap;
        out.per_alternative.push(summarize(&alt.label, &r));
        if let Some(c) = r.best {
            bound = c.cost.total;
            out.best_label = Some(alt.label.clone());
            out.best = Some(c);
        }
    }
    out
}
