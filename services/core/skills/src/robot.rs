//! The robot as the matcher sees it: skillset plus the current situation (§4.2.1: the
//! skillset lists what is possible in principle, not where the robot is now).

use crate::error::SkillsError;
use serde::{Deserialize, Serialize};
use skillmesh_proto::SkillSet;
use std::collections::BTreeSet;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Robot {
    pub id: String,
    pub skillset: SkillSet,
    /// Where the robot is now.
    pub location: String,
    /// Can drive/fly between locations (has the `move` skill).
    pub mobile: bool,
    /// Robots out of service are never assigned.
    pub in_service: bool,
    /// Seconds of work already queued for this robot; added to its runtime (§6.3.2).
    pub queued_work_s: f64,
}

impl Robot {
    /// An in-service robot without queued work; mobile iff it has `move`.
    pub fn new(id: impl Into<String>, skillset: SkillSet, location: impl Into<String>) -> Self {
        let mobile = skillset.has("move");
        Robot {
            id: id.into(),
            skillset,
            location: location.into(),
            mobile,
            in_service: true,
            queued_work_s: 0.0,
        }
    }
}

/// The YAML form of a robot; `mobile` defaults to "has move", `in_service` to true.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSpec {
    id: String,
    location: String,
    skillset: SkillSet,
    #[serde(default)]
    mobile: Option<bool>,
    #[serde(default = "yes")]
    in_service: bool,
    #[serde(default)]
    queued_work_s: f64,
}

fn yes() -> bool {
    true
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotsFile {
    robots: Vec<RobotSpec>,
}

/// Parses a robots fixture: `robots: [{id, location, skillset: {grab: [..]}, mobile?,
/// in_service?, queued_work_s?}]`. `source_name` names the file in errors.
pub fn robots_from_yaml(source_name: &str, text: &str) -> Result<Vec<Robot>, SkillsError> {
    let file: RobotsFile = serde_yaml::from_str(text).map_err(|e| SkillsError::Yaml {
        source_name: source_name.into(),
        message: e.to_string(),
    })?;
    let mut seen = BTreeSet::new();
    let mut robots = Vec::with_capacity(file.robots.len());
    for (index, spec) in file.robots.into_iter().enumerate() {
        let bad = |field: &str, problem: String| SkillsError::InvalidRobot {
            source_name: source_name.into(),
            index,
            id: spec.id.clone(),
            field: field.into(),
            problem,
        };
        if spec.id.trim().is_empty() {
            return Err(bad("id", "must not be empty".into()));
        }
        if !seen.insert(spec.id.clone()) {
            return Err(bad("id", "duplicate robot id".into()));
        }
        if spec.location.trim().is_empty() {
            return Err(bad("location", "must not be empty".into()));
        }
        if !spec.queued_work_s.is_finite() || spec.queued_work_s < 0.0 {
            return Err(bad(
                "queued_work_s",
                format!("{} is not a finite number >= 0", spec.queued_work_s),
            ));
        }
        if let Some((cap, _)) = spec.skillset.0.iter().find(|(_, l)| l.is_empty()) {
            return Err(bad(
                &format!("skillset.{cap}"),
                "a skill needs at least one location".into(),
            ));
        }
        let mobile = spec.mobile.unwrap_or_else(|| spec.skillset.has("move"));
        robots.push(Robot {
            id: spec.id,
            skillset: spec.skillset,
            location: spec.location,
            mobile,
            in_service: spec.in_service,
            queued_work_s: spec.queued_work_s,
        });
    }
    Ok(robots)
}
