//! One simulated driver for every robot type, parameterised by the robots' KB
//! properties: travel time from distance and speed, per-skill durations, payload,
//! gripper, storage capacity and carry limits.

use crate::config::{SimClock, SimDefaults};
use crate::props::{self, gripper_fits, object_of, required_gripper, skill_duration, weight_g};
use skillmesh_adapter_sdk::{outcomes, Execution, Outcome, RobotCtx, RobotDriver, RobotInfo};
use skillmesh_proto::robot::{CommandRequest, RobotAction};
use std::collections::HashMap;
use std::sync::Mutex;

/// Nominal seconds of one action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub travel_s: f64,
    pub work_s: f64,
    /// The robot drives (flies) to the action's location first.
    pub moves: bool,
}

impl Step {
    pub fn total(&self) -> f64 {
        self.travel_s + self.work_s
    }
}

#[derive(Clone, Debug, PartialEq)]
struct Load {
    object: String,
    weight_g: f64,
}

pub struct SimDriver {
    clock: SimClock,
    defaults: SimDefaults,
    /// What each robot carries in its storage (objects it `store`d).
    cargo: Mutex<HashMap<String, Vec<Load>>>,
}

fn fmt_g(g: f64) -> String {
    if g.fract() == 0.0 {
        format!("{g:.0}")
    } else {
        format!("{g:.1}")
    }
}

impl SimDriver {
    pub fn new(clock: SimClock, defaults: SimDefaults) -> Self {
        Self {
            clock,
            defaults,
            cargo: Mutex::new(HashMap::new()),
        }
    }

    fn cargo_lock(&self) -> std::sync::MutexGuard<'_, HashMap<String, Vec<Load>>> {
        self.cargo.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Object ids in a robot's storage.
    pub fn cargo(&self, robot: &str) -> Vec<String> {
        self.cargo_lock()
            .get(robot)
            .map(|c| c.iter().map(|l| l.object.clone()).collect())
            .unwrap_or_default()
    }

    /// m/s of a mobile robot; `None` for a stationary one.
    pub fn speed(&self, r: &RobotInfo) -> Option<f64> {
        match r.number(props::SPEED_MPS) {
            Some(s) if s > 0.0 => Some(s),
            Some(_) => None,
            None => r
                .skillset
                .as_ref()
                .is_some_and(|s| s.has("move"))
                .then_some(self.defaults.speed_mps),
        }
    }

    /// Seconds of the work itself. A `grab` with input `mode: place` (putting down, as
    /// the task models write it) takes the robot's `place` duration when it has one.
    pub fn work_s(&self, r: &RobotInfo, action: &RobotAction) -> f64 {
        let skill = action.skill.as_str();
        if skill == "grab" && props::is_place(action) {
            if let Some(s) = skill_duration(r, "place") {
                return s.max(0.0);
            }
        }
        skill_duration(r, skill)
            .or_else(|| self.defaults.skill_durations_s.get(skill).copied())
            .unwrap_or(self.defaults.other_skill_s)
            .max(0.0)
    }

    /// Nominal time of `action` for a robot standing at `from`.
    pub fn plan(&self, ctx: &RobotCtx, from: &str, action: &RobotAction) -> Result<Step, String> {
        let r = &ctx.robot;
        let work_s = self.work_s(r, action);
        if from == action.location {
            return Ok(Step {
                travel_s: 0.0,
                work_s,
                moves: false,
            });
        }
        match self.speed(r) {
            Some(speed) => {
                let d = ctx.site.distance(from, &action.location).ok_or_else(|| {
                    format!(
                        "{} cannot find its way from `{from}` to `{}`: no coordinates",
                        r.id, action.location
                    )
                })?;
                Ok(Step {
                    travel_s: d / speed,
                    work_s,
                    moves: true,
                })
            }
            // Stationary (no positive `speed_mps`): it reaches every location its skillset
            // grants (a gantry over two stations) without travelling; the SDK has
            // already refused locations outside the skillset.
            None => Ok(Step {
                travel_s: 0.0,
                work_s,
                moves: false,
            }),
        }
    }

    /// Payload, gripper and storage limits of the action's object.
    fn object_limits(&self, r: &RobotInfo, action: &RobotAction) -> Result<(), String> {
        let Some((object, facts)) = object_of(action) else {
            return Ok(());
        };
        let weight = weight_g(facts);
        match action.skill.as_str() {
            "grab" => {
                if let (Some(w), Some(limit)) = (weight, r.number(props::PAYLOAD_G)) {
                    if w > limit {
                        return Err(format!(
                            "the {object} weighs {} g; {} can lift at most {} g",
                            fmt_g(w),
                            r.id,
                            fmt_g(limit)
                        ));
                    }
                }
                if let (Some((needs, why)), Some(has)) = (
                    required_gripper(facts),
                    r.property(props::GRIPPER).and_then(|g| g.as_str()),
                ) {
                    if !gripper_fits(has, &needs) {
                        return Err(format!(
                            "the {object} needs a {needs} gripper because of {why}; {} has a {has} gripper",
                            r.id
                        ));
                    }
                }
            }
            "store" => {
                let cargo = self.cargo_lock().get(&r.id).cloned().unwrap_or_default();
                if cargo.iter().any(|l| l.object == object) {
                    return Ok(());
                }
                if let Some(cap) = r.number(props::STORAGE_CAPACITY) {
                    if cargo.len() as f64 >= cap {
                        return Err(format!(
                            "the storage of {} is full ({} of {} places taken)",
                            r.id,
                            cargo.len(),
                            fmt_g(cap)
                        ));
                    }
                }
                if let (Some(w), Some(limit)) = (weight, r.number(props::CARRY_LIMIT_G)) {
                    let loaded: f64 = cargo.iter().map(|l| l.weight_g).sum();
                    if loaded + w > limit {
                        let already = if loaded > 0.0 {
                            format!(", {} g already loaded", fmt_g(loaded))
                        } else {
                            String::new()
                        };
                        return Err(format!(
                            "the {object} weighs {} g; {} carries at most {} g{already}",
                            fmt_g(w),
                            r.id,
                            fmt_g(limit)
                        ));
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// `store` loads the object into the robot's storage; a later `grab` (pick it out,
    /// or `mode: place` to put it down) or `place` of it by the same robot unloads it.
    fn update_cargo(&self, robot: &str, action: &RobotAction) {
        let Some((object, facts)) = object_of(action) else {
            return;
        };
        let mut cargo = self.cargo_lock();
        let load = cargo.entry(robot.to_string()).or_default();
        match action.skill.as_str() {
            "store" if !load.iter().any(|l| l.object == object) => load.push(Load {
                object: object.to_string(),
                weight_g: weight_g(facts).unwrap_or(0.0),
            }),
            "grab" | "place" => load.retain(|l| l.object != object),
            _ => {}
        }
    }

    /// Waits `sim_seconds` of simulated time, reporting progress from `from` to `to`.
    /// False when aborted.
    async fn spend(&self, run: &Execution, sim_seconds: f64, from: f64, to: f64) -> bool {
        const STEPS: u32 = 10;
        let real = self.clock.real(sim_seconds);
        if real.is_zero() {
            run.progress(to);
            return !run.is_cancelled();
        }
        for i in 1..=STEPS {
            if !run.sleep(real / STEPS).await {
                return false;
            }
            run.progress(from + (to - from) * i as f64 / STEPS as f64);
        }
        true
    }
}

impl RobotDriver for SimDriver {
    async fn check(&self, ctx: &RobotCtx, action: &RobotAction) -> Result<(), String> {
        self.plan(ctx, &ctx.robot.location, action)?;
        self.object_limits(&ctx.robot, action)
    }

    async fn estimate(
        &self,
        ctx: &RobotCtx,
        from: &str,
        actions: &[RobotAction],
    ) -> Result<f64, String> {
        let mut at = from.to_string();
        let mut total = 0.0;
        for a in actions {
            let step = self.plan(ctx, &at, a)?;
            total += step.total();
            if step.moves {
                at = a.location.clone();
            }
        }
        Ok(total)
    }

    async fn execute(&self, ctx: &RobotCtx, command: &CommandRequest, run: Execution) -> Outcome {
        let action = &command.action;
        let step = match self.plan(ctx, &ctx.robot.location, action) {
            Ok(s) => s,
            Err(e) => return Outcome::failed(outcomes::NAVIGATION_ERROR, e),
        };
        let split = if step.total() > 0.0 {
            step.travel_s / step.total()
        } else {
            0.0
        };
        if !self.spend(&run, step.travel_s, 0.0, split).await
            || !self.spend(&run, step.work_s, split, 1.0).await
        {
            return Outcome::failed(outcomes::ERROR, "aborted before the end");
        }
        self.update_cargo(&ctx.robot.id, action);
        let out = Outcome::success();
        if step.moves {
            out.at(action.location.clone())
        } else {
            out
        }
    }

    /// An injected failure strikes halfway; the robot stays where it was.
    async fn fail(
        &self,
        ctx: &RobotCtx,
        command: &CommandRequest,
        outcome: String,
        run: Execution,
    ) -> Outcome {
        let half = self
            .plan(ctx, &ctx.robot.location, &command.action)
            .map(|s| s.total() / 2.0)
            .unwrap_or(0.0);
        self.spend(&run, half, 0.0, 0.5).await;
        Outcome::failed(
            outcome,
            format!(
                "injected failure after {half:.1} s of {}",
                command.action.skill
            ),
        )
    }

    fn robot_removed(&self, id: &str) {
        self.cargo_lock().remove(id);
    }
}
