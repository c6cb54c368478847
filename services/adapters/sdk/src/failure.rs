//! Failure injection (`.../inject`): the next N commands end with an outcome, or each
//! does with a probability drawn from a seeded generator, so test runs repeat.

use skillmesh_proto::robot::InjectFailure;
use skillmesh_proto::ErrorReply;
use std::collections::VecDeque;

/// The failures planned for one robot.
#[derive(Clone, Debug)]
pub struct FailurePlan {
    next: VecDeque<String>,
    random: Option<(String, f64)>,
    rng: u64,
}

impl FailurePlan {
    pub fn new(seed: u64) -> Self {
        Self {
            next: VecDeque::new(),
            random: None,
            rng: seed,
        }
    }

    /// A seed per robot from the adapter's seed and the robot id (FNV-1a), so two
    /// robots of one adapter do not fail in lockstep.
    pub fn seed_for(seed: u64, robot: &str) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ seed;
        for b in robot.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        h
    }

    /// Applies an injection; refuses nonsense with the offending field named.
    pub fn apply(&mut self, inj: &InjectFailure) -> Result<(), ErrorReply> {
        if !(0.0..=1.0).contains(&inj.probability) || inj.probability.is_nan() {
            return Err(ErrorReply::invalid(format!(
                "probability {} is not between 0 and 1",
                inj.probability
            ))
            .with_field("probability"));
        }
        let adds = inj.count > 0 || inj.probability > 0.0;
        if adds && inj.outcome.trim().is_empty() {
            return Err(ErrorReply::invalid(
                "an injected failure needs an outcome, e.g. `navigation_error`",
            )
            .with_field("outcome"));
        }
        if inj.replace {
            self.next.clear();
            self.random = None;
        }
        for _ in 0..inj.count {
            self.next.push_back(inj.outcome.clone());
        }
        if inj.probability > 0.0 {
            self.random = Some((inj.outcome.clone(), inj.probability));
        }
        Ok(())
    }

    pub fn pending(&self) -> u32 {
        self.next.len() as u32
    }

    pub fn probability(&self) -> f64 {
        self.random.as_ref().map_or(0.0, |r| r.1)
    }

    /// The injected outcome of the next command, if any (consumes a counted failure).
    pub fn draw(&mut self) -> Option<String> {
        if let Some(o) = self.next.pop_front() {
            return Some(o);
        }
        let (outcome, p) = self.random.clone()?;
        (self.uniform() < p).then_some(outcome)
    }

    /// splitmix64 → [0, 1).
    fn uniform(&mut self) -> f64 {
        self.rng = self.rng.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inj(outcome: &str, count: u32, probability: f64, replace: bool) -> InjectFailure {
        InjectFailure {
            outcome: outcome.into(),
            count,
            probability,
            replace,
        }
    }

    #[test]
    fn counted_failures_come_first_and_run_out() {
        let mut p = FailurePlan::new(1);
        p.apply(&inj("navigation_error", 2, 0.0, false)).unwrap();
        p.apply(&inj("error", 1, 0.0, false)).unwrap();
        assert_eq!(p.pending(), 3);
        assert_eq!(p.draw().as_deref(), Some("navigation_error"));
        assert_eq!(p.draw().as_deref(), Some("navigation_error"));
        assert_eq!(p.draw().as_deref(), Some("error"));
        assert_eq!(p.draw(), None);
    }

    #[test]
    fn replace_with_nothing_clears() {
        let mut p = FailurePlan::new(1);
        p.apply(&inj("error", 5, 0.5, false)).unwrap();
        p.apply(&inj("", 0, 0.0, true)).unwrap();
        assert_eq!((p.pending(), p.probability()), (0, 0.0));
        assert_eq!(p.draw(), None);
    }

    #[test]
    fn probability_is_seeded_and_roughly_right() {
        let run = |seed| {
            let mut p = FailurePlan::new(seed);
            p.apply(&inj("error", 0, 0.3, false)).unwrap();
            (0..2000).map(|_| p.draw().is_some()).collect::<Vec<_>>()
        };
        assert_eq!(run(7), run(7), "same seed, same failures");
        assert_ne!(run(7), run(8));
        let hits = run(7).iter().filter(|h| **h).count();
        assert!((450..750).contains(&hits), "{hits} of 2000 at p=0.3");
    }

    #[test]
    fn bad_injections_name_the_field() {
        let mut p = FailurePlan::new(1);
        assert_eq!(
            p.apply(&inj("error", 0, 1.5, false))
                .unwrap_err()
                .field
                .as_deref(),
            Some("probability")
        );
        assert_eq!(
            p.apply(&inj(" ", 1, 0.0, false))
                .unwrap_err()
                .field
                .as_deref(),
            Some("outcome")
        );
        assert_ne!(FailurePlan::seed_for(1, "a"), FailurePlan::seed_for(1, "b"));
    }
}
