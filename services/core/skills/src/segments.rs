//! From the planner's execution paths to task requirements (thesis §6.2.3, §7.4).
//!
//! Per execution path the planner hands over the robot actions in order, cut into segments
//! at robot turnovers and parallel branches; each segment "can but need not" be done by a
//! different robot. Each segment becomes one robot requirement (Algorithm 1).
//!
//! Merging segments is never needed for matching: a skillset satisfies the aggregate of
//! two segments iff it satisfies each of them (Definition 4 is a per-capability subset test
//! and aggregation is a per-capability union), and Definition 9 lets one robot serve several
//! robot requirements. So the finest split, matched with robot reuse, covers every way of
//! merging at turnovers. [`segment_groupings`] still lists the merges, for explanation.

use crate::requirement::{aggregate, RobotRequirement, SimpleRequirement, TaskRequirement};
use serde::Serialize;

/// One robot requirement per non-empty segment, in segment order. Empty segments (two
/// turnovers with no robot action between them) need no robot and are left out.
pub fn task_requirement(segments: &[Vec<SimpleRequirement>]) -> TaskRequirement {
    TaskRequirement(
        segments
            .iter()
            .filter(|s| !s.is_empty())
            .map(|s| aggregate(s))
            .collect(),
    )
}

/// One way of handing consecutive segments to the same robot.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentGrouping {
    /// Indices of the (non-empty) segments each robot does, in order.
    pub groups: Vec<Vec<usize>>,
    pub requirement: TaskRequirement,
}

/// Every merge/split choice at the turnovers between consecutive segments:
/// `2^(k-1)` groupings for `k` non-empty segments, finest split first. Non-consecutive
/// segments done by one robot are not listed: Definition 9's reuse expresses them.
/// Returns nothing when there are more than `max_segments` segments (the count explodes).
pub fn segment_groupings(
    segments: &[Vec<SimpleRequirement>],
    max_segments: usize,
) -> Vec<SegmentGrouping> {
    let parts: Vec<RobotRequirement> = task_requirement(segments).0;
    let k = parts.len();
    if k == 0 {
        return vec![SegmentGrouping {
            groups: vec![],
            requirement: TaskRequirement::default(),
        }];
    }
    if k > max_segments || k > 20 {
        return vec![];
    }
    let cuts = k - 1;
    // Bit i set = the turnover after segment i is kept (a robot change may happen there).
    let mut masks: Vec<u32> = (0..(1u32 << cuts)).collect();
    masks.sort_by_key(|m| std::cmp::Reverse(m.count_ones()));
    masks
        .into_iter()
        .map(|mask| {
            let mut groups = vec![vec![0usize]];
            for i in 1..k {
                if mask & (1 << (i - 1)) != 0 {
                    groups.push(vec![i]);
                } else {
                    groups.last_mut().expect("non-empty").push(i);
                }
            }
            let requirement = TaskRequirement(
                groups
                    .iter()
                    .map(|g| {
                        g.iter()
                            .fold(RobotRequirement::new(), |acc, &i| acc.merged(&parts[i]))
                    })
                    .collect(),
            );
            SegmentGrouping {
                groups,
                requirement,
            }
        })
        .collect()
}
