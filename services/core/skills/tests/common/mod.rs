#![allow(dead_code)]
//! Shared fixtures for the integration tests.

use serde::Deserialize;
use skillmesh_skills::*;

pub fn mrk40_robots() -> Vec<Robot> {
    robots_from_yaml(
        "fixtures/mrk40_robots.yaml",
        include_str!("../../fixtures/mrk40_robots.yaml"),
    )
    .expect("fixture")
}

pub struct Case {
    pub name: String,
    pub source: String,
    pub segments: Vec<Vec<SimpleRequirement>>,
    pub expected: TaskRequirement,
}

#[derive(Deserialize)]
struct RawCase {
    name: String,
    source: String,
    /// `[capability, [locations]]` per action.
    segments: Vec<Vec<(String, Vec<LocationTerm>)>>,
    expected: TaskRequirement,
}

#[derive(Deserialize)]
struct Cases {
    cases: Vec<RawCase>,
}

pub fn thesis_cases() -> Vec<Case> {
    let c: Cases = serde_yaml::from_str(include_str!("../../fixtures/thesis_requirements.yaml"))
        .expect("fixture");
    c.cases
        .into_iter()
        .map(|r| Case {
            name: r.name,
            source: r.source,
            segments: r
                .segments
                .into_iter()
                .map(|s| {
                    s.into_iter()
                        .map(|(c, ls)| SimpleRequirement::new(c, ls))
                        .collect()
                })
                .collect(),
            expected: r.expected,
        })
        .collect()
}

pub fn case(name: &str) -> Case {
    thesis_cases()
        .into_iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no case {name}"))
}

pub fn dom(pairs: &[(&str, &[&str])]) -> Domains {
    pairs
        .iter()
        .map(|(v, ls)| (v.to_string(), ls.iter().map(|l| l.to_string()).collect()))
        .collect()
}

pub fn ids(c: &RobotCollection) -> Vec<&str> {
    c.0.iter().map(String::as_str).collect()
}
