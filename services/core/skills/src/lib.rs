//! skillmesh-skills: the skill model of the thesis (§4.2, Definitions 1–9, Algorithm 1),
//! task requirements from execution paths (§6.2.3), skill matching (§6.3.1), the cost
//! metric (§6.3.2) and the search for the cheapest assignment, plus a synthetic bench.
//! Pure logic: no IO, no threads.

pub mod bench;
pub mod cost;
pub mod error;
mod index;
pub mod matching;
pub mod oracle;
pub mod requirement;
pub mod rng;
pub mod robot;
pub mod satisfy;
pub mod search;
pub mod segments;
pub mod term;

pub use cost::{robot_values, CostBreakdown, CostModel, CostWeights, RobotCost, ValueBreakdown};
pub use error::SkillsError;
pub use index::{Fleet, RemovedRobot};
pub use matching::{
    candidate_assignments, candidate_collections, Assignment, CollectionCandidate, Enumeration,
};
pub use oracle::{accept_all, ActionCheck, PerActionEstimator, Query, RuntimeEstimator};
pub use requirement::{
    aggregate, RobotCollection, RobotRequirement, SimpleRequirement, TaskRequirement,
};
pub use robot::{robots_from_yaml, Robot};
pub use satisfy::{collection_satisfies, satisfying_bindings, skill_satisfies, skillset_satisfies};
pub use search::{
    exhaustive, exhaustive_alternatives, search, search_alternatives, Alternative,
    AlternativeSummary, AlternativesOutcome, Candidate, ExhaustiveOptions, Matcher, Rejection,
    SearchOptions, SearchOutcome, SearchStats,
};
pub use segments::{segment_groupings, task_requirement, SegmentGrouping};
pub use skillmesh_proto::{Skill, SkillSet};
pub use term::{Binding, Domains, LocationTerm};
