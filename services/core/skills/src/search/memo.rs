//! Memoised questions to the estimator and the checks, and the exact price of a candidate.

use super::{Candidate, Matcher, Rejection, SearchStats};
use crate::cost::{CostBreakdown, RobotCost, ValueBreakdown};
use crate::index::Fleet;
use crate::oracle::Query;
use crate::requirement::{RobotRequirement, TaskRequirement};
use crate::term::{Binding, LocationTerm};
use foldhash::HashMap;
use smallvec::SmallVec;

/// (robot, requirement content id, packed values of the requirement's variables).
type Key = (u32, u32, u64);

/// Memoised answers of the estimator and the checks, keyed by (robot, requirement content,
/// values of the requirement's variables). Shared by all alternatives of one call: the
/// alternatives of a task repeat the same segments, and every answer may be a bus round
/// trip. So a question is asked once per call for equal requirement content, with the
/// `index` of the first requirement that had it.
#[derive(Default)]
pub(super) struct Memo<'t> {
    /// Content ids by the requirements themselves (borrowed: building this per search
    /// must not copy every requirement).
    pub(super) contents: HashMap<&'t RobotRequirement, u32>,
    estimates: HashMap<Key, Result<f64, String>>,
    checks: HashMap<Key, Result<(), String>>,
    /// Value tuples too long to pack into a u64 get an id here.
    long_values: HashMap<Vec<u32>, u64>,
}

impl Memo<'_> {
    /// Packs location indices (all < `n`) into one number: mixed radix when it fits, an
    /// interned id (top bit set) otherwise. Injective either way.
    fn pack(&mut self, values: &[u32], n: usize) -> u64 {
        let radix = n as u64 + 1;
        let mut packed: u64 = 1;
        for &v in values {
            match packed
                .checked_mul(radix)
                .and_then(|p| p.checked_add(v as u64))
            {
                Some(p) if p < 1 << 63 => packed = p,
                _ => {
                    let next = self.long_values.len() as u64 | 1 << 63;
                    return *self.long_values.entry(values.to_vec()).or_insert(next);
                }
            }
        }
        packed
    }
}

/// `'t`: the task requirements (the memo outlives one search); `'m`: the rest.
pub(super) struct Oracle<'m, 't> {
    pub(super) m: &'m Matcher<'m>,
    pub(super) tr: &'t TaskRequirement,
    pub(super) vars: &'m [String],
    pub(super) rr_vars: Vec<Vec<usize>>,
    /// Content id per requirement index.
    pub(super) content: Vec<u32>,
    pub(super) memo: Memo<'t>,
    pub(super) stats: SearchStats,
    pub(super) rejected: Vec<Rejection>,
    pub(super) max_rejections: usize,
}

impl<'m, 't> Oracle<'m, 't> {
    /// `rr_vars`: per requirement, the indices into `vars` of its variables, sorted
    /// ([`requirement_vars`]).
    pub(super) fn new(
        m: &'m Matcher<'m>,
        tr: &'t TaskRequirement,
        vars: &'m [String],
        rr_vars: Vec<Vec<usize>>,
        max_rejections: usize,
        mut memo: Memo<'t>,
    ) -> Self {
        let content = tr
            .requirements()
            .iter()
            .map(|rr| {
                let next = memo.contents.len() as u32;
                *memo.contents.entry(rr).or_insert(next)
            })
            .collect();
        Oracle {
            m,
            tr,
            vars,
            rr_vars,
            content,
            memo,
            stats: SearchStats::default(),
            rejected: Vec::new(),
            max_rejections,
        }
    }

    pub(super) fn with_query<T>(
        &self,
        robot: u32,
        rr: u32,
        values: &[u32],
        f: impl FnOnce(&Query<'_>) -> T,
    ) -> T {
        let locs = &self.m.fleet.locs;
        let bound: SmallVec<[(&str, &str); 4]> = self.rr_vars[rr as usize]
            .iter()
            .zip(values)
            .map(|(&v, &l)| (self.vars[v].as_str(), locs[l as usize].as_str()))
            .collect();
        let q = Query {
            robot: &self.m.fleet.robots[robot as usize],
            index: rr as usize,
            requirement: &self.tr.requirements()[rr as usize],
            bound: &bound,
        };
        f(&q)
    }

    pub(super) fn reject(&mut self, robot: u32, rr: u32, values: &[u32], reason: String) {
        self.stats.rejections += 1;
        if self.rejected.len() < self.max_rejections {
            let binding = self.with_query(robot, rr, values, |q| q.binding());
            self.rejected.push(Rejection {
                robot: self.m.fleet.robots[robot as usize].id.clone(),
                requirement: rr as usize,
                binding,
                reason,
            });
        }
    }

    pub(super) fn key(&mut self, robot: u32, rr: u32, values: &[u32]) -> Key {
        let packed = self.memo.pack(values, self.m.fleet.locs.len());
        (robot, self.content[rr as usize], packed)
    }

    pub(super) fn estimate(&mut self, robot: u32, rr: u32, values: &[u32]) -> Result<f64, String> {
        let key = self.key(robot, rr, values);
        if let Some(r) = self.memo.estimates.get(&key) {
            return r.clone();
        }
        self.stats.estimates += 1;
        let s = self.with_query(robot, rr, values, |q| self.m.estimator.estimate(q));
        let r = if s.is_finite() && s >= 0.0 {
            Ok(s)
        } else {
            let reason = self
                .with_query(robot, rr, values, |q| self.m.estimator.why_not(q))
                .unwrap_or_else(|| format!("runtime estimate {s} is not a finite number >= 0"));
            self.reject(robot, rr, values, reason.clone());
            Err(reason)
        };
        self.memo.estimates.insert(key, r.clone());
        r
    }

    pub(super) fn known_failed(&self, robot: u32, rr: u32, values: &[u32]) -> bool {
        let radix = self.m.fleet.locs.len() as u64 + 1;
        let mut packed: u64 = 1;
        for &v in values {
            match packed
                .checked_mul(radix)
                .and_then(|p| p.checked_add(v as u64))
            {
                Some(p) if p < 1 << 63 => packed = p,
                _ => {
                    return match self.memo.long_values.get(values) {
                        Some(&id) => matches!(
                            self.memo
                                .checks
                                .get(&(robot, self.content[rr as usize], id)),
                            Some(Err(_))
                        ),
                        None => false,
                    };
                }
            }
        }
        matches!(
            self.memo
                .checks
                .get(&(robot, self.content[rr as usize], packed)),
            Some(Err(_))
        )
    }

    pub(super) fn check(&mut self, robot: u32, rr: u32, values: &[u32]) -> Result<(), String> {
        let key = self.key(robot, rr, values);
        if let Some(r) = self.memo.checks.get(&key) {
            return r.clone();
        }
        self.stats.checks += 1;
        let r = self.with_query(robot, rr, values, |q| self.m.check.check(q));
        if let Err(reason) = &r {
            self.reject(robot, rr, values, reason.clone());
        }
        self.memo.checks.insert(key, r.clone());
        r
    }

    /// Whether the check passes (memoised like [`Self::check`], without copying its reason).
    pub(super) fn check_passes(&mut self, robot: u32, rr: u32, values: &[u32]) -> bool {
        let key = self.key(robot, rr, values);
        match self.memo.checks.get(&key) {
            Some(r) => r.is_ok(),
            None => self.check(robot, rr, values).is_ok(),
        }
    }

    /// Prices a complete candidate; `est[j]` is the estimate for requirement `j`.
    pub(super) fn price(&self, assign: &[u32], est: &[f64], binding: &Binding) -> CostBreakdown {
        price(self.m.fleet, self.tr, assign, est, binding)
    }
}

/// Per requirement of `tr`, the indices into `vars` (sorted) of its variables, sorted.
pub(super) fn requirement_vars(tr: &TaskRequirement, vars: &[String]) -> Vec<Vec<usize>> {
    tr.requirements()
        .iter()
        .map(|rr| {
            rr.variables()
                .iter()
                .map(|v| vars.binary_search_by(|x| x.as_str().cmp(v)).expect("var"))
                .collect()
        })
        .collect()
}

/// One robot of a candidate: seconds estimated for its requirements and the location part
/// of its value (0 when it works where it stands). Both [`price_total`] and [`price`] go
/// through here, in the same order, so a candidate's total is bit for bit the same.
fn robot_share<'t>(
    fleet: &Fleet<'_>,
    tr: &'t TaskRequirement,
    assign: &[u32],
    est: &[f64],
    r: u32,
    resolve: &impl Fn(&'t LocationTerm) -> Option<&'t str>,
) -> (f64, ValueBreakdown, f64, f64) {
    let robot = &fleet.robots[r as usize];
    let mut estimated_s = 0.0;
    let mut at_a_used_location = false;
    for (j, _) in assign.iter().enumerate().filter(|(_, &a)| a == r) {
        estimated_s += est[j];
        at_a_used_location = at_a_used_location
            || tr.requirements()[j]
                .entries()
                .flat_map(|(_, ls)| ls.iter())
                .any(|t| resolve(t) == Some(robot.location.as_str()));
    }
    let location = if at_a_used_location {
        0.0
    } else {
        fleet.location_weight
    };
    let value = fleet.values[r as usize].with_location(location);
    let runtime_s = estimated_s + robot.queued_work_s;
    let cost = runtime_s * value.total;
    (estimated_s, value, runtime_s, cost)
}

/// The robots of an assignment, each once, in order of first use.
fn distinct(assign: &[u32]) -> impl Iterator<Item = u32> + '_ {
    assign
        .iter()
        .enumerate()
        .filter(|(i, r)| !assign[..*i].contains(r))
        .map(|(_, &r)| r)
}

/// The total of [`price`] without building the breakdown: the search compares it with
/// the best so far at every leaf.
pub(crate) fn price_total<'t>(
    fleet: &Fleet<'_>,
    tr: &'t TaskRequirement,
    assign: &[u32],
    est: &[f64],
    resolve: impl Fn(&'t LocationTerm) -> Option<&'t str>,
) -> f64 {
    distinct(assign)
        .map(|r| robot_share(fleet, tr, assign, est, r, &resolve).3)
        .fold(0.0, |a, c| a + c)
}

/// The exact cost of a candidate (shared by both searches so equal candidates cost equal).
pub(crate) fn price(
    fleet: &Fleet<'_>,
    tr: &TaskRequirement,
    assign: &[u32],
    est: &[f64],
    binding: &Binding,
) -> CostBreakdown {
    let mut robots = Vec::new();
    let mut total = 0.0;
    for r in distinct(assign) {
        let (estimated_s, value, runtime_s, cost) =
            robot_share(fleet, tr, assign, est, r, &|t| t.resolve(binding));
        total += cost;
        let robot = &fleet.robots[r as usize];
        robots.push(RobotCost {
            robot: robot.id.clone(),
            requirements: (0..assign.len()).filter(|&j| assign[j] == r).collect(),
            value,
            estimated_s,
            queued_s: robot.queued_work_s,
            runtime_s,
            cost,
        });
    }
    CostBreakdown { robots, total }
}

pub(super) fn candidate(
    fleet: &Fleet<'_>,
    assign: &[u32],
    binding: Binding,
    cost: CostBreakdown,
) -> Candidate {
    let assignment: Vec<String> = assign
        .iter()
        .map(|&r| fleet.robots[r as usize].id.clone())
        .collect();
    let collection = assignment.iter().cloned().collect();
    Candidate {
        assignment,
        binding,
        collection,
        cost,
    }
}
