//! Slot role assignment: which recognised entity fills which slot of the chosen intent. Several
//! slots may share an entity type ("glue {part} to {target}"), so the words around a mention
//! ("to", "an", "auf") and its order are learned per intent and slot from the generated
//! sentences (a small naive Bayes model), with the template order as the fallback.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use serde::{Deserialize, Serialize};

/// Pseudo-slot for mentions that fill no slot.
pub const NO_SLOT: &str = "_none";

/// Likelihood floor for context features in [`RoleModel::score`].
const UNSEEN_FLOOR: f64 = 0.02;

/// Context counts for one intent.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct RoleModel {
    /// slot → feature → count.
    counts: BTreeMap<String, HashMap<String, u32>>,
    /// slot → number of training mentions.
    totals: BTreeMap<String, u32>,
    /// Plain words of the intent's templates: a mention made only of them ("the appropriate
    /// screws") is more likely phrasing than a slot filler.
    words: BTreeSet<String>,
}

/// Context features of a mention at token range [s, e) of a masked-token view.
pub fn context(
    tokens: &[String],
    s: usize,
    e: usize,
    ordinal: usize,
    literal: bool,
) -> Vec<String> {
    let at = |i: isize| -> &str {
        if i < 0 {
            "^"
        } else {
            tokens.get(i as usize).map(|x| x.as_str()).unwrap_or("$")
        }
    };
    let s = s as isize;
    let e = e as isize;
    vec![
        format!("p1:{}", at(s - 1)),
        format!("p2:{}", at(s - 2)),
        format!("p12:{}_{}", at(s - 2), at(s - 1)),
        format!("n1:{}", at(e)),
        format!("n2:{}", at(e + 1)),
        format!("ord:{ordinal}"),
        format!("key:{}", at(s)),
        format!("lit:{literal}"),
    ]
}

impl RoleModel {
    pub fn with_words(words: BTreeSet<String>) -> RoleModel {
        RoleModel {
            words,
            ..Default::default()
        }
    }

    /// Whether all the given normalised words are template words of the intent.
    pub fn is_literal<'a>(&self, mut norms: impl Iterator<Item = &'a str>) -> bool {
        norms.all(|w| self.words.contains(w))
    }

    pub fn observe(&mut self, slot: &str, ctx: &[String]) {
        let c = self.counts.entry(slot.to_string()).or_default();
        for f in ctx {
            *c.entry(f.clone()).or_default() += 1;
        }
        *self.totals.entry(slot.to_string()).or_default() += 1;
    }

    /// Score of leaving a mention unassigned, when training saw enough such mentions.
    pub fn no_slot_score(&self, ctx: &[String]) -> Option<f64> {
        (self.totals.get(NO_SLOT).copied().unwrap_or(0) >= 5).then(|| self.score(NO_SLOT, ctx))
    }

    /// Log-score of `slot` for a mention with context `ctx`.
    pub fn score(&self, slot: &str, ctx: &[String]) -> f64 {
        let total = self.totals.get(slot).copied().unwrap_or(0) as f64;
        let all: f64 = self
            .totals
            .values()
            .map(|&t| t as f64)
            .sum::<f64>()
            .max(1.0);
        let prior = ((total + 1.0) / (all + self.totals.len() as f64 + 1.0)).ln();
        let counts = self.counts.get(slot);
        let mut s = prior;
        for f in ctx {
            let c = counts.and_then(|m| m.get(f)).copied().unwrap_or(0) as f64;
            // Unseen context costs every slot the same, so that rarely observed slots (and
            // the no-slot class) do not win merely by having seen little.
            s += ((c + 0.1) / (total + 1.0)).max(UNSEEN_FLOOR).ln();
        }
        s
    }
}

/// Best injective assignment of mentions to slots: `scores[m][s]` is `None` when mention m
/// cannot fill slot s; mention m may stay unassigned at score `unassigned[m]`. Returns the slot
/// index per mention.
pub fn assign(
    scores: &[Vec<Option<f64>>],
    n_slots: usize,
    unassigned: &[f64],
) -> Vec<Option<usize>> {
    let mut best = (f64::NEG_INFINITY, vec![None; scores.len()]);
    let mut cur = vec![None; scores.len()];
    let mut used = vec![false; n_slots];
    fn rec(
        m: usize,
        total: f64,
        scores: &[Vec<Option<f64>>],
        unassigned: &[f64],
        cur: &mut Vec<Option<usize>>,
        used: &mut Vec<bool>,
        best: &mut (f64, Vec<Option<usize>>),
    ) {
        if m == scores.len() {
            if total > best.0 {
                *best = (total, cur.clone());
            }
            return;
        }
        for s in 0..used.len() {
            if let Some(v) = scores[m][s] {
                if !used[s] {
                    used[s] = true;
                    cur[m] = Some(s);
                    rec(m + 1, total + v, scores, unassigned, cur, used, best);
                    used[s] = false;
                    cur[m] = None;
                }
            }
        }
        rec(
            m + 1,
            total + unassigned[m],
            scores,
            unassigned,
            cur,
            used,
            best,
        );
    }
    // Keep the search small: beyond 8 mentions the rest stay unassigned.
    let limit = scores.len().min(8);
    rec(
        0,
        0.0,
        &scores[..limit],
        unassigned,
        &mut cur,
        &mut used,
        &mut best,
    );
    best.1.resize(scores.len(), None);
    best.1
}
