//! Finding the cheapest robot assignment for a task requirement (§6.3): which robot serves
//! each robot requirement, which locations the variables take, checked with the adapters,
//! priced by the cost metric.
//!
//! [`exhaustive`] is the reference: it enumerates every binding × every assignment over the
//! relevant robots, exactly as the thesis describes, and tests each with Definitions 4/6/9.
//! [`search`] finds the same optimum by depth-first branch and bound:
//! - it only considers robots that can serve a requirement (capability index, location
//!   bitsets) and binds a variable only to locations where robots can use every capability
//!   it appears under (arc consistency across all requirements sharing the variable);
//! - it branches first on requirements with open variables (until bound, their cost is only
//!   known through the estimator's lower bound), among them on the one with fewest options,
//!   and tries options cheapest first;
//! - it cuts a branch when either of two admissible lower bounds reaches the best cost found
//!   (see `Dfs`): exact cost so far + each open requirement's cheapest estimate, or the same
//!   with every robot's fixed charge (value × queued work) spread over the requirements it
//!   could serve. Robot values without the location part are used in both (it is >= 0).
//!
//! Checks are asked lazily, for candidates that would become the new best (or, with
//! [`SearchOptions::eager_checks`], for every option as it is listed); a rejected
//! (robot, requirement, binding) is remembered and skipped from then on. Both searches price
//! a candidate with the same function, so equal candidates cost exactly equal.

mod alternatives;
mod bnb;
mod exhaustive;
mod memo;

pub use alternatives::{
    exhaustive_alternatives, search_alternatives, Alternative, AlternativeSummary,
    AlternativesOutcome,
};
pub use bnb::search;
pub use exhaustive::exhaustive;

use crate::cost::CostBreakdown;
use crate::index::{Fleet, RemovedRobot};
use crate::oracle::{ActionCheck, RuntimeEstimator};
use crate::requirement::RobotCollection;
use crate::term::{Binding, Domains};
use serde::Serialize;
use std::time::Duration;

/// Everything the matcher needs besides the task requirement.
pub struct Matcher<'a> {
    pub fleet: &'a Fleet<'a>,
    pub estimator: &'a dyn RuntimeEstimator,
    pub check: &'a dyn ActionCheck,
    /// Per-variable location domains (variables without one range over all locations).
    pub domains: &'a Domains,
}

/// A solution: who serves which robot requirement, where the variables point, what it costs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// Robot id per robot requirement (by index).
    pub assignment: Vec<String>,
    pub binding: Binding,
    /// The distinct robots (Definition 8).
    pub collection: RobotCollection,
    pub cost: CostBreakdown,
}

/// A robot excluded for one robot requirement under one binding, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rejection {
    pub robot: String,
    pub requirement: usize,
    pub binding: Binding,
    pub reason: String,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SearchStats {
    /// Complete (binding, assignment) combinations looked at.
    pub combinations: u64,
    /// Combinations that satisfy Definition 9 (exhaustive) / complete candidates priced (search).
    pub satisfying: u64,
    /// Search nodes expanded (search only).
    pub nodes: u64,
    /// Branches cut by the bound (search only).
    pub pruned: u64,
    pub estimates: u64,
    pub checks: u64,
    pub rejections: u64,
}

impl SearchStats {
    fn add(&mut self, o: &SearchStats) {
        self.combinations += o.combinations;
        self.satisfying += o.satisfying;
        self.nodes += o.nodes;
        self.pruned += o.pruned;
        self.estimates += o.estimates;
        self.checks += o.checks;
        self.rejections += o.rejections;
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SearchOutcome {
    /// The cheapest candidate that passed every check, if any (and, with an initial bound,
    /// only if cheaper than it).
    pub best: Option<Candidate>,
    pub stats: SearchStats,
    /// Rejections by checks or unusable estimates, up to `max_rejections`.
    pub rejected: Vec<Rejection>,
    /// Requirements no robot can serve (the reason the task is infeasible).
    pub unsatisfiable: Vec<String>,
    pub removed: Vec<RemovedRobot>,
    /// True when the exhaustive search hit its combination or time cap: `best` is then only
    /// the best of what was enumerated.
    pub stopped_at_cap: bool,
}

#[derive(Clone, Debug)]
pub struct SearchOptions {
    /// Only candidates strictly cheaper than this are of interest (shared across
    /// alternatives).
    pub upper_bound: f64,
    pub max_rejections: usize,
    /// When the requirement to branch on has more (robot, values) options than this, branch
    /// on one of its variables' locations instead, so that no option list grows with the
    /// product of several variables' domains.
    pub branch_on_variable_above: usize,
    /// Check every option when it is listed instead of only candidates that would become
    /// the new best. For a caller whose checks are already answered (the planner collects
    /// every answer before it decides): a robot the checks rule out then never takes part
    /// in a bound, so far fewer branches are explored. Same optimum either way.
    pub eager_checks: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            upper_bound: f64::INFINITY,
            max_rejections: 100,
            branch_on_variable_above: 4096,
            eager_checks: false,
        }
    }
}

#[derive(Clone, Debug)]
pub struct ExhaustiveOptions {
    pub max_combinations: Option<u64>,
    pub time_limit: Option<Duration>,
    pub max_rejections: usize,
}

impl Default for ExhaustiveOptions {
    fn default() -> Self {
        ExhaustiveOptions {
            max_combinations: Some(10_000_000),
            time_limit: None,
            max_rejections: 100,
        }
    }
}
