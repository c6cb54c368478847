//! Satisfaction predicates (Definitions 4, 6, 9), with variables resolved by a binding.
//! These are the plain reference forms; the search uses an indexed equivalent and the
//! exhaustive reference search uses these directly, so the two cross-check each other.

use crate::requirement::{RobotRequirement, SimpleRequirement, TaskRequirement};
use crate::term::{Binding, Domains};
use skillmesh_proto::{Skill, SkillSet};
use std::collections::BTreeSet;

/// Definition 4: skill `(c_s, l_s)` satisfies `(c, l_r)` iff `c = c_s` and `l_r ⊆ l_s`.
/// A variable counts as its bound location; an unbound variable is never satisfied.
pub fn skill_satisfies(skill: &Skill, requirement: &SimpleRequirement, binding: &Binding) -> bool {
    skill.capability == requirement.capability
        && locations_cover(&skill.locations, requirement, binding)
}

fn locations_cover(
    offered: &BTreeSet<String>,
    requirement: &SimpleRequirement,
    binding: &Binding,
) -> bool {
    requirement
        .locations
        .iter()
        .all(|t| t.resolve(binding).is_some_and(|l| offered.contains(l)))
}

/// Definition 6: every simple requirement of `rr` is satisfied by some skill of the set.
/// A skillset holds each capability once, so "some skill" is the skill of that capability.
pub fn skillset_satisfies(skillset: &SkillSet, rr: &RobotRequirement, binding: &Binding) -> bool {
    rr.requirements().all(|sr| {
        skillset
            .locations(&sr.capability)
            .is_some_and(|offered| locations_cover(offered, &sr, binding))
    })
}

/// Definition 9: every robot requirement is satisfied by at least one skillset of the
/// collection, all under the same binding. (The thesis's formula reads "sset satisfies tr";
/// it means the robot requirement `rr`.)
pub fn collection_satisfies(
    collection: &[&SkillSet],
    tr: &TaskRequirement,
    binding: &Binding,
) -> bool {
    tr.requirements().iter().all(|rr| {
        collection
            .iter()
            .any(|s| skillset_satisfies(s, rr, binding))
    })
}

/// All bindings of the task requirement's variables under which `collection` satisfies it
/// (Definition 9 with variables), at most `limit`. A variable may take any location in its
/// domain, or, without one, any location the collection offers for a capability.
pub fn satisfying_bindings(
    collection: &[&SkillSet],
    tr: &TaskRequirement,
    domains: &Domains,
    limit: usize,
) -> Vec<Binding> {
    let offered: BTreeSet<String> = collection
        .iter()
        .flat_map(|s| s.0.values().flatten().cloned())
        .collect();
    let vars: Vec<&str> = tr.variables().into_iter().collect();
    let choices: Vec<Vec<String>> = vars
        .iter()
        .map(|v| match domains.get(*v) {
            Some(d) => d.iter().filter(|l| offered.contains(*l)).cloned().collect(),
            None => offered.iter().cloned().collect(),
        })
        .collect();
    let mut out = Vec::new();
    let mut binding = Binding::new();
    bindings_rec(&vars, &choices, 0, &mut binding, &mut |b| {
        if collection_satisfies(collection, tr, b) {
            out.push(b.clone());
        }
        out.len() < limit
    });
    out
}

/// Calls `visit` with every full binding; stops when `visit` returns false.
pub(crate) fn bindings_rec(
    vars: &[&str],
    choices: &[Vec<String>],
    depth: usize,
    binding: &mut Binding,
    visit: &mut dyn FnMut(&Binding) -> bool,
) -> bool {
    if depth == vars.len() {
        return visit(binding);
    }
    for value in &choices[depth] {
        binding.insert(vars[depth].to_string(), value.clone());
        if !bindings_rec(vars, choices, depth + 1, binding, visit) {
            return false;
        }
    }
    binding.remove(vars[depth]);
    true
}
