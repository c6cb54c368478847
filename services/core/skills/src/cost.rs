//! The heuristic cost metric of §6.3.2: a robot's value (how precious it is for production)
//! times its runtime for the task (including work already queued), summed over the robots.

use crate::error::SkillsError;
use crate::requirement::TaskRequirement;
use crate::robot::Robot;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};

/// Weights of the robot value. All must be finite and >= 0 (the search's bounds rely on it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostWeights {
    /// Every robot's value starts here, so that no robot is free.
    pub base: f64,
    /// Per skill the robot has ("amount of skills").
    pub per_skill: f64,
    /// Per skill, weighted by 1 / number of in-service robots having it ("unique skills").
    pub unique: f64,
    /// Per skill, weighted by its usage relative to the most used skill ("highly used").
    pub frequent: f64,
    /// Added when the robot is not yet at any location it is used at ("location"); small,
    /// because the position changes during execution.
    pub location: f64,
}

impl Default for CostWeights {
    fn default() -> Self {
        CostWeights {
            base: 1.0,
            per_skill: 0.25,
            unique: 1.0,
            frequent: 0.5,
            location: 0.05,
        }
    }
}

impl CostWeights {
    pub fn validate(&self) -> Result<(), SkillsError> {
        for (field, value) in [
            ("base", self.base),
            ("per_skill", self.per_skill),
            ("unique", self.unique),
            ("frequent", self.frequent),
            ("location", self.location),
        ] {
            if !value.is_finite() || value < 0.0 {
                return Err(SkillsError::InvalidWeight {
                    field: field.into(),
                    value,
                    problem: "must be a finite number >= 0".into(),
                });
            }
        }
        Ok(())
    }
}

/// Weights plus usage counts per capability (seeded by configuration, grown by
/// [`CostModel::record_usage`] as tasks are assigned).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostModel {
    pub weights: CostWeights,
    pub usage: BTreeMap<String, f64>,
}

impl CostModel {
    pub fn validate(&self) -> Result<(), SkillsError> {
        self.weights.validate()?;
        if let Some((c, v)) = self.usage.iter().find(|(_, v)| !v.is_finite() || **v < 0.0) {
            return Err(SkillsError::InvalidUsage {
                capability: c.clone(),
                value: *v,
            });
        }
        Ok(())
    }

    /// Counts one use of every capability of an assigned task requirement.
    pub fn record_usage(&mut self, tr: &TaskRequirement) {
        for rr in tr.requirements() {
            for c in rr.capabilities() {
                *self.usage.entry(c.to_string()).or_default() += 1.0;
            }
        }
    }
}

/// A robot's value and where it comes from; each field is the weighted contribution.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ValueBreakdown {
    pub base: f64,
    pub skills: f64,
    pub unique: f64,
    pub frequent: f64,
    pub location: f64,
    pub total: f64,
}

impl ValueBreakdown {
    /// The same value with the location part set (0 or the location weight).
    pub fn with_location(&self, location: f64) -> ValueBreakdown {
        ValueBreakdown {
            location,
            total: self.static_total() + location,
            ..self.clone()
        }
    }

    /// Everything but the location part; what the search bounds with.
    pub fn static_total(&self) -> f64 {
        self.base + self.skills + self.unique + self.frequent
    }
}

/// The location-independent values of all robots, computed once per fleet (the thesis
/// computes them "once at the beginning", they change only when robots come or go).
/// Uniqueness counts in-service robots only.
pub fn robot_values(robots: &[Robot], model: &CostModel) -> Vec<ValueBreakdown> {
    let w = &model.weights;
    let mut holders: HashMap<&str, usize> = HashMap::new();
    for r in robots.iter().filter(|r| r.in_service) {
        for c in r.skillset.capabilities() {
            *holders.entry(c).or_default() += 1;
        }
    }
    let max_usage = model.usage.values().cloned().fold(0.0_f64, f64::max);
    robots
        .iter()
        .map(|r| {
            let n = r.skillset.len() as f64;
            let unique: f64 = r
                .skillset
                .capabilities()
                .map(|c| 1.0 / holders.get(c).copied().unwrap_or(1).max(1) as f64)
                .sum();
            let frequent: f64 = if max_usage > 0.0 {
                r.skillset
                    .capabilities()
                    .map(|c| model.usage.get(c).copied().unwrap_or(0.0) / max_usage)
                    .sum()
            } else {
                0.0
            };
            let v = ValueBreakdown {
                base: w.base,
                skills: w.per_skill * n,
                unique: w.unique * unique,
                frequent: w.frequent * frequent,
                location: 0.0,
                total: 0.0,
            };
            ValueBreakdown {
                total: v.static_total(),
                ..v
            }
        })
        .collect()
}

/// One robot's share of a candidate's cost.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotCost {
    pub robot: String,
    /// Indices of the robot requirements this robot serves.
    pub requirements: Vec<usize>,
    pub value: ValueBreakdown,
    /// Estimated seconds for this task (sum over its robot requirements).
    pub estimated_s: f64,
    /// Seconds of work already queued.
    pub queued_s: f64,
    /// `estimated_s + queued_s`.
    pub runtime_s: f64,
    /// `runtime_s × value.total`.
    pub cost: f64,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CostBreakdown {
    pub robots: Vec<RobotCost>,
    pub total: f64,
}
