//! Configuration of one simulated adapter process.

use serde::{Deserialize, Serialize};
use skillmesh_adapter_sdk::{FailureRule, RobotInfo, Site};
use std::collections::BTreeMap;
use std::time::Duration;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SimConfig {
    /// The KB robot concept to serve (`MobiPick`, `Mavic2`, `YuMi`...).
    pub robot_type: String,
    /// Simulated time runs this many times faster than real time; 0 or infinity means
    /// no waiting at all (benchmarks).
    #[serde(default = "one")]
    pub sim_speed: f64,
    /// Names the adapter process in its liveliness token; random when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instance: Option<String>,
    /// Seed of probabilistic failure injection.
    #[serde(default)]
    pub seed: u64,
    /// Failures planned from the start (the bus command `/inject` adds more).
    #[serde(default)]
    pub failures: Vec<FailureRule>,
    #[serde(default)]
    pub defaults: SimDefaults,
    /// Serve exactly these robots instead of the KB's (demos and tests without a KB).
    #[serde(default)]
    pub robots: Vec<RobotInfo>,
    /// The site for `robots`; ignored when the robots come from the KB.
    #[serde(default)]
    pub site: Site,
    /// How long one KB query may take.
    #[serde(default = "kb_deadline_ms")]
    pub kb_deadline_ms: u64,
    /// How long shutdown lets running commands finish before aborting them.
    #[serde(default = "grace_ms")]
    pub shutdown_grace_ms: u64,
}

fn one() -> f64 {
    1.0
}
fn kb_deadline_ms() -> u64 {
    3000
}
fn grace_ms() -> u64 {
    2000
}

impl SimConfig {
    pub fn new(robot_type: impl Into<String>) -> Self {
        Self {
            robot_type: robot_type.into(),
            sim_speed: 1.0,
            instance: None,
            seed: 0,
            failures: Vec::new(),
            defaults: SimDefaults::default(),
            robots: Vec::new(),
            site: Site::default(),
            kb_deadline_ms: kb_deadline_ms(),
            shutdown_grace_ms: grace_ms(),
        }
    }

    pub fn kb_deadline(&self) -> Duration {
        Duration::from_millis(self.kb_deadline_ms)
    }
}

/// Used where a robot's KB properties say nothing.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SimDefaults {
    /// m/s for a robot with the `move` skill but no `speed_mps`.
    #[serde(default = "speed")]
    pub speed_mps: f64,
    /// Seconds per command by capability; `move` adds to the travel time.
    #[serde(default = "durations")]
    pub skill_durations_s: BTreeMap<String, f64>,
    /// Seconds of a capability in neither the robot's table nor `skill_durations_s`.
    #[serde(default = "other")]
    pub other_skill_s: f64,
}

fn speed() -> f64 {
    1.0
}
fn other() -> f64 {
    10.0
}
fn durations() -> BTreeMap<String, f64> {
    [
        ("move", 0.0),
        ("grab", 10.0),
        ("store", 5.0),
        ("place", 8.0),
        ("glue", 30.0),
        ("inspect", 20.0),
        ("paint", 15.0),
        ("screw", 20.0),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

impl Default for SimDefaults {
    fn default() -> Self {
        Self {
            speed_mps: speed(),
            skill_durations_s: durations(),
            other_skill_s: other(),
        }
    }
}

/// Maps simulated seconds to real waiting.
#[derive(Clone, Copy, Debug)]
pub struct SimClock {
    pub sim_speed: f64,
}

impl SimClock {
    /// Real time `sim_seconds` of robot time take; zero when waiting is off.
    pub fn real(&self, sim_seconds: f64) -> Duration {
        let waits = self.sim_speed.is_finite()
            && self.sim_speed > 0.0
            && sim_seconds.is_finite()
            && sim_seconds > 0.0;
        if !waits {
            return Duration::ZERO;
        }
        Duration::from_secs_f64(sim_seconds / self.sim_speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sim_speed_scales_and_zero_or_infinity_means_no_wait() {
        assert_eq!(
            SimClock { sim_speed: 10.0 }.real(5.0),
            Duration::from_millis(500)
        );
        assert_eq!(SimClock { sim_speed: 0.0 }.real(5.0), Duration::ZERO);
        assert_eq!(
            SimClock {
                sim_speed: f64::INFINITY
            }
            .real(5.0),
            Duration::ZERO
        );
        assert_eq!(
            SimClock {
                sim_speed: f64::NAN
            }
            .real(5.0),
            Duration::ZERO
        );
        assert_eq!(SimClock { sim_speed: 1.0 }.real(-1.0), Duration::ZERO);
    }

    #[test]
    fn a_minimal_config_reads_with_defaults() {
        let c: SimConfig =
            serde_json::from_str(r#"{"robot_type": "Mavic2", "sim_speed": 50}"#).unwrap();
        assert_eq!((c.sim_speed, c.kb_deadline_ms), (50.0, 3000));
        assert_eq!(c.defaults.skill_durations_s["grab"], 10.0);
        assert!(
            serde_json::from_str::<SimConfig>(r#"{"sim_speed": 50}"#).is_err(),
            "robot_type is required"
        );
    }
}
