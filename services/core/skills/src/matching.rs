//! Finding suitable robots (§6.3.1): every assignment of a robot to each robot requirement
//! (a robot may serve several) together with a variable binding that makes Definition 9
//! hold, and the robot collections they form.
//!
//! Which collections are listed: the set of distinct robots of each such assignment. Every
//! member therefore serves at least one robot requirement; adding idle robots never makes a
//! new candidate. This is not subset-minimality: {MobiPick, Mavic, YuMi} is listed next to
//! {MobiPick, YuMi} because in it Mavic does one transport and MobiPick the other. With
//! Table 4 and "Task Requirements 1" this rule yields exactly the six collections of §7.4
//! (DESIGN.md §5); subset-minimality would yield only the four two-robot ones.

use crate::index::{prepare, Fleet};
use crate::oracle::{ActionCheck, Query};
use crate::requirement::{RobotCollection, TaskRequirement};
use crate::term::{Binding, Domains};
use serde::Serialize;
use std::collections::BTreeMap;

/// One robot per robot requirement (by index) and the binding that makes it work.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct Assignment {
    pub robots: Vec<String>,
    pub binding: Binding,
}

impl Assignment {
    pub fn collection(&self) -> RobotCollection {
        self.robots.iter().cloned().collect()
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CollectionCandidate {
    pub collection: RobotCollection,
    /// The assignments that use exactly these robots.
    pub assignments: Vec<Assignment>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Enumeration {
    pub assignments: Vec<Assignment>,
    /// Assignments dropped because a check rejected one of their (robot, requirement).
    pub rejected: Vec<(Assignment, String)>,
    /// True when `limit` stopped the enumeration.
    pub truncated: bool,
    pub unsatisfiable: Vec<String>,
}

/// Every (assignment, binding) satisfying Definition 9, at most `limit`; with `check`, an
/// assignment one of whose robot requirements is rejected is moved to `rejected` (§7.4:
/// "the check ... would fail ... Thus this assignment is discarded").
pub fn candidate_assignments(
    fleet: &Fleet<'_>,
    tr: &TaskRequirement,
    domains: &Domains,
    check: Option<&dyn ActionCheck>,
    limit: usize,
) -> Enumeration {
    let p = prepare(fleet, tr, domains);
    let mut out = Enumeration {
        assignments: vec![],
        rejected: vec![],
        truncated: false,
        unsatisfiable: p.unsatisfiable.clone(),
    };
    if !p.unsatisfiable.is_empty() {
        return out;
    }
    let mut bind: Vec<Option<u32>> = vec![None; p.vars.len()];
    let mut assign: Vec<u32> = Vec::with_capacity(tr.len());
    let mut visit = |assign: &[u32], bind: &[Option<u32>]| -> bool {
        let binding: Binding = p
            .vars
            .iter()
            .zip(bind)
            .map(|(v, l)| (v.clone(), fleet.locs[l.expect("bound") as usize].clone()))
            .collect();
        let a = Assignment {
            robots: assign
                .iter()
                .map(|&r| fleet.robots[r as usize].id.clone())
                .collect(),
            binding,
        };
        let verdict = check.map_or(Ok(()), |c| {
            (0..assign.len()).try_for_each(|j| {
                let bound: Vec<(&str, &str)> = p.rrs[j]
                    .vars
                    .iter()
                    .map(|&v| {
                        (
                            p.vars[v].as_str(),
                            fleet.locs[bind[v].expect("bound") as usize].as_str(),
                        )
                    })
                    .collect();
                let q = Query {
                    robot: &fleet.robots[assign[j] as usize],
                    index: j,
                    requirement: &tr.requirements()[j],
                    bound: &bound,
                };
                c.check(&q)
                    .map_err(|e| format!("{} for robot requirement #{j}: {e}", q.robot.id))
            })
        });
        match verdict {
            Ok(()) => out.assignments.push(a),
            Err(e) => out.rejected.push((a, e)),
        }
        out.assignments.len() + out.rejected.len() < limit
    };
    let complete = enumerate(&p, 0, &mut bind, &mut assign, &mut visit);
    out.truncated = !complete;
    out
}

/// Called with each complete (assignment, binding); returns false to stop.
type Visitor<'a> = dyn FnMut(&[u32], &[Option<u32>]) -> bool + 'a;

fn enumerate(
    p: &crate::index::Prepared,
    j: usize,
    bind: &mut Vec<Option<u32>>,
    assign: &mut Vec<u32>,
    visit: &mut Visitor<'_>,
) -> bool {
    if j == p.rrs.len() {
        return visit(assign, bind);
    }
    let prr = &p.rrs[j];
    for f in &prr.feasible {
        if prr
            .vars
            .iter()
            .enumerate()
            .any(|(k, &v)| bind[v].is_some_and(|l| !f.allowed[k].contains(l)))
        {
            continue;
        }
        let open: Vec<(usize, usize)> = prr
            .vars
            .iter()
            .enumerate()
            .filter(|(_, &v)| bind[v].is_none())
            .map(|(k, &v)| (k, v))
            .collect();
        assign.push(f.robot);
        let ok = bind_rec(p, f, &open, 0, j, bind, assign, visit);
        assign.pop();
        if !ok {
            return false;
        }
    }
    true
}

#[allow(clippy::too_many_arguments)]
fn bind_rec(
    p: &crate::index::Prepared,
    f: &crate::index::Feasible,
    open: &[(usize, usize)],
    i: usize,
    j: usize,
    bind: &mut Vec<Option<u32>>,
    assign: &mut Vec<u32>,
    visit: &mut Visitor<'_>,
) -> bool {
    if i == open.len() {
        return enumerate(p, j + 1, bind, assign, visit);
    }
    let (k, v) = open[i];
    for l in f.allowed[k].iter() {
        bind[v] = Some(l);
        let ok = bind_rec(p, f, open, i + 1, j, bind, assign, visit);
        bind[v] = None;
        if !ok {
            return false;
        }
    }
    true
}

/// The candidate robot collections (distinct robot sets of the assignments), sorted by
/// size then ids, each with the assignments that form it.
pub fn candidate_collections(assignments: &[Assignment]) -> Vec<CollectionCandidate> {
    let mut by: BTreeMap<(usize, RobotCollection), Vec<Assignment>> = BTreeMap::new();
    for a in assignments {
        let c = a.collection();
        by.entry((c.len(), c)).or_default().push(a.clone());
    }
    by.into_iter()
        .map(|((_, collection), assignments)| CollectionCandidate {
            collection,
            assignments,
        })
        .collect()
}
