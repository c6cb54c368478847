//! The questions for the robots' adapters (`check` per action, `estimate` per robot
//! requirement's actions), their answers, and the estimator/check the search asks.
//!
//! Every distinct action and every distinct segment (the actions of one robot requirement
//! of one simulated path) is interned once, so a question is asked once per robot however
//! many paths share it. A robot that gives no answer is unavailable for that action: its
//! check fails with "did not answer", never an error of the planner.
//!
//! The search memoises answers per robot requirement *content* (capabilities and
//! locations): two robot requirements of one task requirement with equal content (fetching
//! at the storage on the way out, putting down there on the way back) get one answer. So the
//! answer for a requirement is made content-wide here: the longest estimate and every
//! check of the segments sharing its content. That keeps the search's memo exact.

use crate::paths::Combination;
use foldhash::HashMap;
use serde_json::Value;
use skillmesh_proto::robot::RobotAction as WireAction;
use skillmesh_skills::{ActionCheck, Query, Robot, RobotRequirement, RuntimeEstimator};
use std::collections::{BTreeMap, BTreeSet};

/// Interned actions and segments of all combinations.
#[derive(Clone, Debug, Default)]
pub struct ActionTable {
    pub actions: Vec<WireAction>,
    /// Skill → location → the ids of the actions there (told apart by their inputs): found
    /// without building a key, as every robot node of every trace is looked up.
    action_ix: HashMap<String, HashMap<String, Vec<u32>>>,
    /// Per segment: its action ids in order.
    pub segments: Vec<Vec<u32>>,
    segment_ix: HashMap<Vec<u32>, u32>,
}

impl ActionTable {
    /// The id of an action (skill, location, inputs); `objects` (the KB facts the adapters
    /// need) is only computed for an action not seen before.
    pub fn action(
        &mut self,
        skill: &str,
        location: &str,
        inputs: &BTreeMap<String, Value>,
        objects: impl FnOnce() -> BTreeMap<String, BTreeMap<String, Value>>,
    ) -> u32 {
        let found = self
            .action_ix
            .get(skill)
            .and_then(|at| at.get(location))
            .and_then(|ids| {
                ids.iter()
                    .copied()
                    .find(|&i| self.actions[i as usize].inputs == *inputs)
            });
        if let Some(i) = found {
            return i;
        }
        let i = self.actions.len() as u32;
        self.actions.push(WireAction {
            skill: skill.to_string(),
            location: location.to_string(),
            inputs: inputs.clone(),
            objects: objects(),
        });
        self.action_ix
            .entry(skill.to_string())
            .or_default()
            .entry(location.to_string())
            .or_default()
            .push(i);
        i
    }

    pub fn segment(&mut self, actions: Vec<u32>) -> u32 {
        if let Some(&i) = self.segment_ix.get(&actions) {
            return i;
        }
        let i = self.segments.len() as u32;
        self.segments.push(actions.clone());
        self.segment_ix.insert(actions, i);
        i
    }

    pub fn segment_actions(&self, segment: u32) -> impl Iterator<Item = &WireAction> {
        self.segments[segment as usize]
            .iter()
            .map(|&a| &self.actions[a as usize])
    }
}

/// Robot index (into `Prepared::robots`) with an action or segment id.
pub type RobotItem = (usize, u32);

/// What to ask the adapters.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Questions {
    pub checks: BTreeSet<RobotItem>,
    pub estimates: BTreeSet<RobotItem>,
}

/// What the adapters answered; a missing entry is a robot that did not answer.
#[derive(Clone, Debug, Default)]
pub struct Answers {
    pub checks: HashMap<RobotItem, Result<(), String>>,
    /// Seconds for a segment's actions, from where the robot is now.
    pub estimates: HashMap<RobotItem, f64>,
    /// Why a robot gave no estimate for a segment, in its own words.
    pub estimate_errors: HashMap<RobotItem, String>,
}

/// Can `r` (in service) use every action's skill at its location?
pub fn can_do_all<'a>(r: &Robot, mut actions: impl Iterator<Item = &'a WireAction>) -> bool {
    r.in_service
        && actions.all(|a| {
            r.skillset
                .locations(&a.skill)
                .is_some_and(|l| l.contains(&a.location))
        })
}

/// Why a robot cannot serve a requirement on a path (see [`Oracle::first_failure`]).
enum Failure<'a> {
    NoEstimate(Option<&'a str>),
    Declined(&'a WireAction, &'a str),
    NoCheck(&'a WireAction),
}

/// The estimator and the check of one combination, over the collected answers.
pub struct Oracle<'a> {
    pub combination: &'a Combination,
    /// Per trace of the combination, per robot requirement: the segment id.
    pub segments: &'a [Vec<u32>],
    pub table: &'a ActionTable,
    pub answers: &'a Answers,
    pub robot_ix: &'a HashMap<String, usize>,
    /// Per robot requirement: the requirements with equal content (itself included).
    pub same: &'a [Vec<usize>],
}

impl<'a> Oracle<'a> {
    pub fn new(
        combination: &'a Combination,
        segments: &'a [Vec<u32>],
        table: &'a ActionTable,
        answers: &'a Answers,
        robot_ix: &'a HashMap<String, usize>,
    ) -> Self {
        Oracle {
            combination,
            segments,
            table,
            answers,
            robot_ix,
            same: &combination.same_content,
        }
    }

    fn estimate_at(&self, robot: usize, trace: usize, index: usize) -> f64 {
        self.same[index]
            .iter()
            .map(|&j| {
                self.answers
                    .estimates
                    .get(&(robot, self.segments[trace][j]))
                    .copied()
                    .unwrap_or(f64::INFINITY)
            })
            .fold(0.0, f64::max)
    }

    /// The estimate of the segment itself (not content-wide), for the plan's actions.
    pub fn segment_estimate(&self, robot: usize, trace: usize, index: usize) -> Option<f64> {
        self.answers
            .estimates
            .get(&(robot, self.segments[trace][index]))
            .copied()
    }

    /// The first reason robot `robot` cannot serve requirement `index` under trace
    /// `trace`, if any: the one walk over its segments' answers that both
    /// [`Self::passes`] and the worded [`Self::check_at`] take.
    fn first_failure(&self, robot: usize, trace: usize, index: usize) -> Option<Failure<'_>> {
        for &j in &self.same[index] {
            let seg = self.segments[trace][j];
            if !self.answers.estimates.contains_key(&(robot, seg)) {
                let why = self.answers.estimate_errors.get(&(robot, seg));
                return Some(Failure::NoEstimate(why.map(String::as_str)));
            }
            for (&a, action) in self.table.segments[seg as usize]
                .iter()
                .zip(self.table.segment_actions(seg))
            {
                match self.answers.checks.get(&(robot, a)) {
                    Some(Ok(())) => {}
                    Some(Err(reason)) => return Some(Failure::Declined(action, reason)),
                    None => return Some(Failure::NoCheck(action)),
                }
            }
        }
        None
    }

    fn check_at(
        &self,
        robot_id: &str,
        robot: usize,
        trace: usize,
        index: usize,
    ) -> Result<(), String> {
        match self.first_failure(robot, trace, index) {
            None => Ok(()),
            Some(Failure::NoEstimate(None)) => {
                Err(format!("{robot_id} did not answer how long it would take"))
            }
            Some(Failure::NoEstimate(Some(why))) => Err(format!(
                "{robot_id} cannot say how long it would take: {why}"
            )),
            Some(Failure::Declined(action, reason)) => Err(format!(
                "{robot_id} cannot {} at {}: {reason}",
                action.skill, action.location
            )),
            Some(Failure::NoCheck(action)) => Err(format!(
                "{robot_id} did not answer whether it can {} at {}",
                action.skill, action.location
            )),
        }
    }

    /// Whether robot `robot` (index into the planner's robots) answered for requirement
    /// `index` under trace `trace` and passes every check there: [`Self::check_at`]
    /// without putting the reason into words.
    pub fn passes(&self, robot: usize, trace: usize, index: usize) -> bool {
        self.first_failure(robot, trace, index).is_none()
    }

    /// The check for robot `robot_id` serving requirement `index` under trace `trace`.
    pub fn check_trace(&self, robot_id: &str, trace: usize, index: usize) -> Result<(), String> {
        let Some(&r) = self.robot_ix.get(robot_id) else {
            return Err(format!("{robot_id} is not known to the planner"));
        };
        self.check_at(robot_id, r, trace, index)
    }
}

impl Oracle<'_> {
    /// The traces a query's binding selects: those agreeing on the requirement's own
    /// variables (all of them for a requirement without variables).
    fn agreeing<'q>(&'q self, q: &'q Query<'_>) -> impl Iterator<Item = usize> + 'q {
        self.combination
            .traces
            .iter()
            .enumerate()
            .filter(|(_, (b, _))| {
                q.bound
                    .iter()
                    .all(|(k, v)| b.get(*k).map(String::as_str) == Some(*v))
            })
            .map(|(i, _)| i)
    }
}

impl RuntimeEstimator for Oracle<'_> {
    /// The longest over the traces the binding selects (they differ only in variables the
    /// requirement does not use).
    fn estimate(&self, q: &Query<'_>) -> f64 {
        let Some(&r) = self.robot_ix.get(&q.robot.id) else {
            return f64::INFINITY;
        };
        let mut any = false;
        let mut worst: f64 = 0.0;
        for t in self.agreeing(q) {
            any = true;
            worst = worst.max(self.estimate_at(r, t, q.index));
        }
        if any {
            worst
        } else {
            f64::INFINITY
        }
    }

    /// The robot's own reason for a missing estimate on a trace the binding selects.
    fn why_not(&self, q: &Query<'_>) -> Option<String> {
        let &r = self.robot_ix.get(&q.robot.id)?;
        self.agreeing(q).find_map(|t| {
            self.same[q.index].iter().find_map(|&j| {
                let seg = self.segments[t][j];
                self.answers
                    .estimate_errors
                    .get(&(r, seg))
                    .map(|e| format!("{} cannot say how long it would take: {e}", q.robot.id))
            })
        })
    }

    /// The smallest per-trace estimate: never above any estimate.
    fn lower_bound(&self, robot: &Robot, index: usize, _requirement: &RobotRequirement) -> f64 {
        let Some(&r) = self.robot_ix.get(&robot.id) else {
            return 0.0;
        };
        (0..self.combination.traces.len())
            .map(|t| self.estimate_at(r, t, index))
            .fold(f64::INFINITY, f64::min)
    }
}

impl ActionCheck for Oracle<'_> {
    fn check(&self, q: &Query<'_>) -> Result<(), String> {
        let mut any = false;
        for t in self.agreeing(q) {
            any = true;
            self.check_trace(&q.robot.id, t, q.index)?;
        }
        if any {
            Ok(())
        } else {
            Err("no simulated path for this binding".into())
        }
    }
}
