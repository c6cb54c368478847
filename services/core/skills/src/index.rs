//! Indexes for the search: locations and capabilities interned, skills as location bitsets,
//! robots by capability; per task requirement the robots that can serve each robot
//! requirement and, per variable, the locations where they could.

use crate::cost::{robot_values, CostModel, ValueBreakdown};
use crate::error::SkillsError;
use crate::requirement::{RobotRequirement, TaskRequirement};
use crate::robot::Robot;
use crate::term::{Domains, LocationTerm};
use foldhash::HashMap;
use serde::Serialize;
use smallvec::SmallVec;
use std::collections::BTreeSet;

/// A set of interned locations. Inline up to 128 locations: the search copies and
/// intersects these for every robot of every requirement, and a heap block each time cost
/// more than the set operations.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct LocSet(SmallVec<[u64; 2]>);

impl LocSet {
    pub fn empty(n: usize) -> Self {
        LocSet(smallvec::smallvec![0; n.div_ceil(64)])
    }

    pub fn full(n: usize) -> Self {
        let mut s = Self::empty(n);
        for i in 0..n {
            s.insert(i as u32);
        }
        s
    }

    pub fn insert(&mut self, i: u32) {
        self.0[(i / 64) as usize] |= 1 << (i % 64);
    }

    pub fn contains(&self, i: u32) -> bool {
        self.0
            .get((i / 64) as usize)
            .is_some_and(|w| w & (1 << (i % 64)) != 0)
    }

    pub fn intersect(&mut self, other: &LocSet) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            *a &= b;
        }
    }

    pub fn union(&mut self, other: &LocSet) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            *a |= b;
        }
    }

    pub fn count(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.0.iter().all(|w| *w == 0)
    }

    pub fn iter(&self) -> impl Iterator<Item = u32> + '_ {
        self.0.iter().enumerate().flat_map(|(wi, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let b = w.trailing_zeros();
                w &= w - 1;
                Some(wi as u32 * 64 + b)
            })
        })
    }
}

/// The robots with everything the search needs precomputed once (values, skill bitsets,
/// robots per capability). Build once per fleet state and reuse across task requirements.
pub struct Fleet<'a> {
    pub(crate) robots: &'a [Robot],
    pub(crate) values: Vec<ValueBreakdown>,
    pub(crate) location_weight: f64,
    pub(crate) locs: Vec<String>,
    pub(crate) loc_ix: HashMap<String, u32>,
    pub(crate) cap_ix: HashMap<String, usize>,
    /// Per robot: (capability index, locations), sorted by capability index.
    pub(crate) skills: Vec<Vec<(usize, LocSet)>>,
    /// Per capability: in-service robots having it.
    pub(crate) cap_robots: Vec<Vec<u32>>,
}

impl<'a> Fleet<'a> {
    pub fn new(robots: &'a [Robot], model: &CostModel) -> Result<Self, SkillsError> {
        model.validate()?;
        let mut locs: BTreeSet<&str> = BTreeSet::new();
        let mut caps: BTreeSet<&str> = BTreeSet::new();
        for r in robots {
            for (c, ls) in &r.skillset.0 {
                caps.insert(c);
                locs.extend(ls.iter().map(String::as_str));
            }
        }
        let locs: Vec<String> = locs.into_iter().map(String::from).collect();
        let loc_ix: HashMap<String, u32> = locs
            .iter()
            .enumerate()
            .map(|(i, l)| (l.clone(), i as u32))
            .collect();
        let cap_ix: HashMap<String, usize> = caps
            .iter()
            .enumerate()
            .map(|(i, c)| (c.to_string(), i))
            .collect();
        let mut cap_robots = vec![Vec::new(); cap_ix.len()];
        let skills = robots
            .iter()
            .enumerate()
            .map(|(ri, r)| {
                let mut v: Vec<(usize, LocSet)> = r
                    .skillset
                    .0
                    .iter()
                    .map(|(c, ls)| {
                        let mut set = LocSet::empty(locs.len());
                        for l in ls {
                            set.insert(loc_ix[l]);
                        }
                        (cap_ix[c], set)
                    })
                    .collect();
                v.sort_by_key(|(c, _)| *c);
                if r.in_service {
                    for (c, _) in &v {
                        cap_robots[*c].push(ri as u32);
                    }
                }
                v
            })
            .collect();
        Ok(Fleet {
            robots,
            values: robot_values(robots, model),
            location_weight: model.weights.location,
            locs,
            loc_ix,
            cap_ix,
            skills,
            cap_robots,
        })
    }

    pub fn robots(&self) -> &'a [Robot] {
        self.robots
    }

    /// The location-independent value of robot `i` (index into `robots()`).
    pub fn value(&self, i: usize) -> &ValueBreakdown {
        &self.values[i]
    }

    /// Every location some robot offers a skill at.
    pub fn locations(&self) -> &[String] {
        &self.locs
    }

    pub(crate) fn skill(&self, robot: u32, cap: usize) -> Option<&LocSet> {
        let v = &self.skills[robot as usize];
        v.binary_search_by_key(&cap, |(c, _)| *c)
            .ok()
            .map(|i| &v[i].1)
    }
}

/// Why a robot takes no part in matching a task requirement (§6.3.1 removes robots whose
/// skills are all unneeded; robots out of service are never used).
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RemovedRobot {
    pub robot: String,
    pub reason: String,
}

/// A robot that can serve a robot requirement, with the locations each of the
/// requirement's variables may take for it.
#[derive(Clone, Debug)]
pub(crate) struct Feasible {
    pub robot: u32,
    /// Per variable of the requirement (same order as `PreparedRequirement::vars`).
    pub allowed: SmallVec<[LocSet; 2]>,
}

#[derive(Clone, Debug)]
pub(crate) struct PreparedRequirement {
    /// Global variable indices, sorted (and so sorted by name).
    pub vars: Vec<usize>,
    pub feasible: Vec<Feasible>,
}

/// A task requirement against a fleet, reduced to what the search enumerates.
pub(crate) struct Prepared {
    pub vars: Vec<String>,
    pub rrs: Vec<PreparedRequirement>,
    /// Why requirements cannot be served at all (empty when every one has a robot).
    pub unsatisfiable: Vec<String>,
    pub removed: Vec<RemovedRobot>,
}

pub(crate) fn describe(rr: &RobotRequirement) -> String {
    serde_json::to_string(rr).unwrap_or_default()
}

/// The robots that take part and those removed, with reasons.
pub(crate) fn relevant_robots(
    fleet: &Fleet<'_>,
    tr: &TaskRequirement,
) -> (Vec<u32>, Vec<RemovedRobot>) {
    let needed = tr.capabilities();
    let mut relevant = Vec::new();
    let mut removed = Vec::new();
    for (i, r) in fleet.robots.iter().enumerate() {
        if !r.in_service {
            removed.push(RemovedRobot {
                robot: r.id.clone(),
                reason: "out of service".into(),
            });
        } else if !r.skillset.capabilities().any(|c| needed.contains(c)) {
            removed.push(RemovedRobot {
                robot: r.id.clone(),
                reason: "none of its skills is needed".into(),
            });
        } else {
            relevant.push(i as u32);
        }
    }
    (relevant, removed)
}

pub(crate) fn prepare(fleet: &Fleet<'_>, tr: &TaskRequirement, domains: &Domains) -> Prepared {
    let n = fleet.locs.len();
    // Sorted (from a set), so a variable's index is found by binary search.
    let vars: Vec<String> = tr.variables().into_iter().map(String::from).collect();
    let var_ix = |v: &str| {
        vars.binary_search_by(|x| x.as_str().cmp(v))
            .expect("a variable of the task requirement")
    };
    let mut domain: Vec<LocSet> = vars
        .iter()
        .map(|v| match domains.get(v) {
            Some(d) => {
                let mut s = LocSet::empty(n);
                for l in d {
                    if let Some(&i) = fleet.loc_ix.get(l) {
                        s.insert(i);
                    }
                }
                s
            }
            None => LocSet::full(n),
        })
        .collect();
    let (relevant, removed) = relevant_robots(fleet, tr);
    let mut unsatisfiable = Vec::new();
    let mut rrs: Vec<PreparedRequirement> = tr
        .requirements()
        .iter()
        .map(|rr| {
            let local: Vec<usize> = rr.variables().iter().map(|v| var_ix(v)).collect();
            let pos = |v: &str| {
                local
                    .binary_search(&var_ix(v))
                    .expect("variable of this requirement")
            };
            // Every term must be known; a concrete location no robot offers fails every robot.
            let mut terms: Vec<(usize, Vec<Result<u32, usize>>)> = Vec::new();
            let mut impossible = false;
            for (c, ls) in rr.entries() {
                let Some(&ci) = fleet.cap_ix.get(c) else {
                    impossible = true;
                    break;
                };
                let mut ts = Vec::new();
                for t in ls {
                    match t {
                        LocationTerm::Location(l) => match fleet.loc_ix.get(l) {
                            Some(&li) => ts.push(Ok(li)),
                            None => impossible = true,
                        },
                        LocationTerm::Variable(v) => ts.push(Err(pos(v))),
                    }
                }
                terms.push((ci, ts));
            }
            let mut feasible = Vec::new();
            if !impossible {
                // Start from the robots having the rarest needed capability.
                let pool: &[u32] =
                    match terms.iter().min_by_key(|(c, _)| fleet.cap_robots[*c].len()) {
                        Some((c, _)) => &fleet.cap_robots[*c],
                        None => &relevant,
                    };
                'robots: for &r in pool {
                    let mut allowed: SmallVec<[LocSet; 2]> =
                        local.iter().map(|&v| domain[v].clone()).collect();
                    for (ci, ts) in &terms {
                        let Some(offered) = fleet.skill(r, *ci) else {
                            continue 'robots;
                        };
                        for t in ts {
                            match t {
                                Ok(li) if !offered.contains(*li) => continue 'robots,
                                Ok(_) => {}
                                Err(k) => allowed[*k].intersect(offered),
                            }
                        }
                    }
                    if allowed.iter().any(LocSet::is_empty) {
                        continue;
                    }
                    feasible.push(Feasible { robot: r, allowed });
                }
            }
            PreparedRequirement {
                vars: local,
                feasible,
            }
        })
        .collect();
    // Arc consistency: a variable keeps only values every requirement using it can serve,
    // and a robot keeps only values that survive; repeat until nothing changes.
    loop {
        let mut changed = false;
        for (v, dom) in domain.iter_mut().enumerate() {
            for prr in rrs.iter().filter(|p| p.vars.contains(&v)) {
                let k = prr.vars.binary_search(&v).expect("sorted");
                let mut served = LocSet::empty(n);
                for f in &prr.feasible {
                    served.union(&f.allowed[k]);
                }
                served.intersect(dom);
                if served != *dom {
                    *dom = served;
                    changed = true;
                }
            }
        }
        for prr in rrs.iter_mut() {
            let before = prr.feasible.len();
            let vars = prr.vars.clone();
            prr.feasible.retain_mut(|f| {
                for (k, &v) in vars.iter().enumerate() {
                    f.allowed[k].intersect(&domain[v]);
                }
                !f.allowed.iter().any(LocSet::is_empty)
            });
            changed |= prr.feasible.len() != before;
        }
        if !changed {
            break;
        }
    }
    for (j, prr) in rrs.iter().enumerate() {
        if prr.feasible.is_empty() {
            unsatisfiable.push(format!(
                "robot requirement #{j} {}: no in-service robot offers all of it (with one binding for the whole task)",
                describe(&tr.requirements()[j])
            ));
        }
    }
    if !unsatisfiable.is_empty() {
        for prr in rrs.iter_mut() {
            prr.feasible.clear();
        }
    }
    Prepared {
        vars,
        rrs,
        unsatisfiable,
        removed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locset_spans_several_words() {
        let mut s = LocSet::empty(130);
        for i in [0, 63, 64, 129] {
            s.insert(i);
        }
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![0, 63, 64, 129]);
        assert_eq!(s.count(), 4);
        let mut t = LocSet::full(130);
        assert_eq!(t.count(), 130);
        t.intersect(&s);
        assert_eq!(t, s);
        assert!(!s.contains(65) && s.contains(129) && !s.contains(500));
    }
}
