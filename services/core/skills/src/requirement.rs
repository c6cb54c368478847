//! Requirements of tasks on robots (thesis §4.2.2, Definitions 3, 5, 7, 8 and Algorithm 1).

use crate::term::{Binding, LocationTerm};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// Definition 3: one atomic robot action needs capability `capability` at `locations`.
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
pub struct SimpleRequirement {
    pub capability: String,
    pub locations: BTreeSet<LocationTerm>,
}

impl SimpleRequirement {
    pub fn new(
        capability: impl Into<String>,
        locations: impl IntoIterator<Item = LocationTerm>,
    ) -> Self {
        SimpleRequirement {
            capability: capability.into(),
            locations: locations.into_iter().collect(),
        }
    }

    /// The common case of a robot node: one capability used at one location.
    pub fn at(capability: impl Into<String>, location: LocationTerm) -> Self {
        Self::new(capability, [location])
    }
}

/// Definition 5: what one robot must offer; each capability occurs at most once, which the
/// map makes structural. Text form: `{grab: [storage, $location_B], store: [storage]}`.
#[derive(
    Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
#[serde(transparent)]
pub struct RobotRequirement(BTreeMap<String, BTreeSet<LocationTerm>>);

impl RobotRequirement {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a simple requirement, merging locations of a capability already present
    /// (the inner step of Algorithm 1).
    pub fn add(&mut self, requirement: &SimpleRequirement) {
        self.0
            .entry(requirement.capability.clone())
            .or_default()
            .extend(requirement.locations.iter().cloned());
    }

    /// The union of two robot requirements: what one robot needs to serve both.
    pub fn merged(&self, other: &RobotRequirement) -> RobotRequirement {
        let mut out = self.clone();
        for sr in other.requirements() {
            out.add(&sr);
        }
        out
    }

    pub fn locations(&self, capability: &str) -> Option<&BTreeSet<LocationTerm>> {
        self.0.get(capability)
    }

    pub fn has(&self, capability: &str) -> bool {
        self.0.contains_key(capability)
    }

    pub fn capabilities(&self) -> impl Iterator<Item = &str> {
        self.0.keys().map(String::as_str)
    }

    pub fn entries(&self) -> impl Iterator<Item = (&str, &BTreeSet<LocationTerm>)> {
        self.0.iter().map(|(c, l)| (c.as_str(), l))
    }

    /// The simple requirements this robot requirement is made of, one per capability.
    pub fn requirements(&self) -> impl Iterator<Item = SimpleRequirement> + '_ {
        self.0.iter().map(|(c, l)| SimpleRequirement {
            capability: c.clone(),
            locations: l.clone(),
        })
    }

    pub fn variables(&self) -> BTreeSet<&str> {
        self.0
            .values()
            .flatten()
            .filter_map(LocationTerm::variable)
            .collect()
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Replaces bound variables by their locations; unbound variables stay.
    pub fn resolve(&self, binding: &Binding) -> RobotRequirement {
        RobotRequirement(
            self.0
                .iter()
                .map(|(c, ls)| {
                    let resolved = ls
                        .iter()
                        .map(|t| match t.resolve(binding) {
                            Some(l) => LocationTerm::loc(l),
                            None => t.clone(),
                        })
                        .collect();
                    (c.clone(), resolved)
                })
                .collect(),
        )
    }
}

impl FromIterator<SimpleRequirement> for RobotRequirement {
    fn from_iter<I: IntoIterator<Item = SimpleRequirement>>(iter: I) -> Self {
        let mut rr = RobotRequirement::new();
        for sr in iter {
            rr.add(&sr);
        }
        rr
    }
}

/// Algorithm 1: aggregates the simple requirements of a chronological sequence of atomic
/// actions (done by one robot) into a robot requirement. The thesis's pseudo-code
/// `continue`s the inner loop and would then add the duplicate anyway; the intent (and
/// Definition 5) is that a capability seen before only gains the new locations.
pub fn aggregate(simple: &[SimpleRequirement]) -> RobotRequirement {
    simple.iter().cloned().collect()
}

/// Definition 7: one robot requirement per robot that may take part. Several entries may be
/// served by the same robot (Definition 9).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(transparent)]
pub struct TaskRequirement(pub Vec<RobotRequirement>);

impl TaskRequirement {
    pub fn requirements(&self) -> &[RobotRequirement] {
        &self.0
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Every variable of the task requirement, sorted; one binding must serve all of them.
    pub fn variables(&self) -> BTreeSet<&str> {
        self.0.iter().flat_map(|rr| rr.variables()).collect()
    }

    /// Every capability some robot requirement needs.
    pub fn capabilities(&self) -> BTreeSet<&str> {
        self.0.iter().flat_map(|rr| rr.capabilities()).collect()
    }
}

/// Definition 8, by robot id: the distinct robots that together solve a task requirement.
/// (The thesis defines it as a list of skillsets; ids are what it lists in §7.4.)
#[derive(
    Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
#[serde(transparent)]
pub struct RobotCollection(pub BTreeSet<String>);

impl RobotCollection {
    pub fn contains(&self, id: &str) -> bool {
        self.0.contains(id)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl<S: Into<String>> FromIterator<S> for RobotCollection {
    fn from_iter<I: IntoIterator<Item = S>>(iter: I) -> Self {
        RobotCollection(iter.into_iter().map(Into::into).collect())
    }
}
