//! What the matcher asks the robots: "how long would this take?" and "can you do this?".
//! The real answers come from the adapters over the bus (the planner wraps them); tests and
//! the bench use closures. Both are asked per (robot, robot requirement, binding of that
//! requirement's variables) and every answer is memoised by the search.

use crate::requirement::RobotRequirement;
use crate::robot::Robot;
use crate::term::{Binding, LocationTerm};
use std::collections::BTreeMap;

/// One question about one robot serving one robot requirement under a binding.
#[derive(Clone, Copy, Debug)]
pub struct Query<'a> {
    pub robot: &'a Robot,
    /// Index of the robot requirement in its task requirement (the planner maps it back to
    /// the segment's robot actions).
    pub index: usize,
    /// The requirement with variables still in it; resolve with [`Query::location_of`].
    pub requirement: &'a RobotRequirement,
    /// (variable, location) for this requirement's variables, sorted by variable.
    pub bound: &'a [(&'a str, &'a str)],
}

impl<'a> Query<'a> {
    pub fn location_of(&self, term: &'a LocationTerm) -> Option<&'a str> {
        match term {
            LocationTerm::Location(l) => Some(l),
            LocationTerm::Variable(v) => self
                .bound
                .binary_search_by(|(name, _)| (*name).cmp(v.as_str()))
                .ok()
                .map(|i| self.bound[i].1),
        }
    }

    pub fn binding(&self) -> Binding {
        self.bound
            .iter()
            .map(|(v, l)| (v.to_string(), l.to_string()))
            .collect()
    }

    /// The requirement with this query's binding applied.
    pub fn resolved(&self) -> RobotRequirement {
        self.requirement.resolve(&self.binding())
    }
}

/// Runtime estimate in seconds of robot time (queued work is added by the cost model).
pub trait RuntimeEstimator {
    fn estimate(&self, query: &Query<'_>) -> f64;

    /// Why there is no finite estimate for the query (the robot's own words), when known.
    fn why_not(&self, _query: &Query<'_>) -> Option<String> {
        None
    }

    /// A lower bound of `estimate` over every binding of the requirement's variables; the
    /// search prunes with it before variables are bound. Must never exceed an estimate.
    fn lower_bound(&self, _robot: &Robot, _index: usize, _requirement: &RobotRequirement) -> f64 {
        0.0
    }
}

impl<F> RuntimeEstimator for F
where
    F: Fn(&Query<'_>) -> f64,
{
    fn estimate(&self, query: &Query<'_>) -> f64 {
        self(query)
    }
}

/// The adapters' per-action checks: `Err(reason)` excludes this robot for this requirement
/// under this binding; the search goes on without it.
pub trait ActionCheck {
    fn check(&self, query: &Query<'_>) -> Result<(), String>;
}

impl<F> ActionCheck for F
where
    F: Fn(&Query<'_>) -> Result<(), String>,
{
    fn check(&self, query: &Query<'_>) -> Result<(), String> {
        self(query)
    }
}

/// A check that accepts everything (no adapters to ask).
pub fn accept_all(_query: &Query<'_>) -> Result<(), String> {
    Ok(())
}

/// A fixed time per robot action (one per capability and location of the requirement),
/// by capability with a default. Independent of the binding, so its lower bound is exact.
#[derive(Clone, Debug, PartialEq)]
pub struct PerActionEstimator {
    pub per_capability: BTreeMap<String, f64>,
    pub default_s: f64,
}

impl PerActionEstimator {
    pub fn uniform(seconds: f64) -> Self {
        PerActionEstimator {
            per_capability: BTreeMap::new(),
            default_s: seconds,
        }
    }

    fn seconds(&self, requirement: &RobotRequirement) -> f64 {
        requirement
            .entries()
            .map(|(c, ls)| {
                self.per_capability
                    .get(c)
                    .copied()
                    .unwrap_or(self.default_s)
                    * ls.len() as f64
            })
            .sum()
    }
}

impl RuntimeEstimator for PerActionEstimator {
    fn estimate(&self, query: &Query<'_>) -> f64 {
        self.seconds(query.requirement)
    }

    fn lower_bound(&self, _robot: &Robot, _index: usize, requirement: &RobotRequirement) -> f64 {
        self.seconds(requirement)
    }
}
