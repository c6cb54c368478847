//! The task generator and assigner (thesis §6.1–6.3, Fig. 65).
//!
//! Pure stages: [`initialize`] (arguments against types and concepts), [`paths`] (unfold,
//! simulate per free-variable binding on a KB copy, task-requirement combinations with the
//! free variables symbolic), [`pipeline::Prepared::questions`] (what to ask the robots),
//! [`decide`] (match, check, cost, assign, and the explanation). The planner service
//! (`skillmesh-planner-service`) asks the adapters over the bus between the stages;
//! [`local`] answers in-process from the KB for the benchmark ([`bench`]) and tests.

// A refusal is an ordinary answer of the planner (once per call, to be said and acted on);
// boxing it in every signature would only obscure the API.
#![allow(clippy::result_large_err)]

pub mod answers;
pub mod bench;
pub mod decide;
pub mod initialize;
pub mod local;
pub mod paths;
pub mod pipeline;
pub mod refusal;

pub use answers::{Answers, Questions};
pub use decide::{decide, DecideOptions};
pub use pipeline::{
    fleet_from_kb, prepare, prepare_cached, FleetState, PathCache, Prepared, Simulated,
};

/// Text of a robot requirement: `{(grab, {storage, $location_B}), (move, {...})}`.
pub fn describe_requirement(rr: &skillmesh_skills::RobotRequirement) -> String {
    let parts: Vec<String> = rr
        .entries()
        .map(|(c, ls)| {
            format!(
                "({c}, {{{}}})",
                ls.iter()
                    .map(|l| l.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .collect();
    format!("{{{}}}", parts.join(", "))
}
