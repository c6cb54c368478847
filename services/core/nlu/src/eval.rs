//! Evaluation on held-out sentences: intent accuracy, entity exact match, out-of-scope
//! recognition, confident right and wrong answers, calibration (ECE), confusion pairs and
//! accuracy per confidence band (the dialogue's thresholds, thesis §5.2.3). Any parser can be
//! evaluated ([`evaluate`]); [`eval`] runs the engine.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::lang::Lang;
use crate::model::Model;

/// One held-out sentence. Eval files are YAML lists of these.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EvalCase {
    pub text: String,
    #[serde(default)]
    pub lang: Option<Lang>,
    pub intent: String,
    /// slot → value id (or `@it` / `@workpiece`, or a number).
    #[serde(default)]
    pub entities: BTreeMap<String, String>,
    /// slot → phrase naming something that is not in the KB (must be reported unknown).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub unknown: BTreeMap<String, String>,
}

/// What a parser says about one sentence, as far as evaluation looks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Prediction {
    pub intent: String,
    pub confidence: f64,
    pub entities: BTreeMap<String, String>,
    pub unknown: BTreeMap<String, String>,
    pub language: Option<Lang>,
}

impl Prediction {
    pub fn of(p: &crate::model::Parse) -> Prediction {
        Prediction {
            intent: p.intent.clone(),
            confidence: p.confidence,
            entities: p
                .entities
                .iter()
                .filter_map(|e| e.slot.clone().map(|s| (s, e.value.clone())))
                .collect(),
            unknown: p
                .unknown
                .iter()
                .map(|u| (u.slot.clone(), u.text.clone()))
                .collect(),
            language: Some(p.language),
        }
    }
}

/// Whether the predicted unknown phrases cover the expected ones (same slot; one phrase
/// contains the other, case-insensitively).
fn unknown_ok(expected: &BTreeMap<String, String>, got: &BTreeMap<String, String>) -> bool {
    let fold = |s: &str| crate::text::fold(s);
    expected.iter().all(|(slot, text)| {
        got.get(slot).is_some_and(|g| {
            let (g, t) = (fold(g), fold(text));
            g.contains(&t) || t.contains(&g)
        })
    }) && got.keys().all(|k| expected.contains_key(k))
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Confusion {
    pub expected: String,
    pub predicted: String,
    pub count: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Band {
    /// `high` (>0.8), `medium` (0.5–0.8), `low` (<0.5).
    pub name: String,
    pub count: usize,
    pub correct: usize,
    pub accuracy: Option<f64>,
}

/// A sentence the model got wrong (intent or entities).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Miss {
    pub text: String,
    pub expected_intent: String,
    pub predicted_intent: String,
    pub confidence: f64,
    pub expected_entities: BTreeMap<String, String>,
    pub predicted_entities: BTreeMap<String, String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EvalReport {
    pub total: usize,
    pub intent_correct: usize,
    pub intent_accuracy: f64,
    /// Sentences whose assigned slots (slot → value) equal the expected ones exactly.
    pub entity_exact: usize,
    pub entity_exact_rate: f64,
    /// Detected language right (cases that name a language).
    pub language_accuracy: Option<f64>,
    /// Sentences that belong to a task (intent other than `none`).
    pub in_scope: usize,
    /// Of those: intent and slots right with confidence ≥ 0.8 (run without a question).
    pub right_confident_rate: f64,
    /// Of all sentences: intent wrong with confidence ≥ 0.8 (the worst outcome).
    pub wrong_confident_rate: f64,
    /// Out-of-scope sentences (`none`) and the share recognised as `none`.
    pub out_of_scope: usize,
    pub none_recall: Option<f64>,
    /// Sentences naming something unknown, and the share reported as unknown.
    pub unknown_cases: usize,
    pub unknown_recall: Option<f64>,
    /// Expected calibration error of the intent confidence (10 equal-width bins).
    pub ece: f64,
    pub confusions: Vec<Confusion>,
    pub bands: Vec<Band>,
    pub misses: Vec<Miss>,
}

/// Parses a YAML eval file.
pub fn load_cases(yaml: &str) -> Result<Vec<EvalCase>, serde_yaml::Error> {
    serde_yaml::from_str(yaml)
}

/// Runs the model on every case with language detection (the case's `lang` is only checked).
pub fn eval(model: &Model, cases: &[EvalCase]) -> EvalReport {
    evaluate(cases, |text| Prediction::of(&model.parse(text, None)))
}

/// Evaluates any parser on the cases.
pub fn evaluate(cases: &[EvalCase], mut parse: impl FnMut(&str) -> Prediction) -> EvalReport {
    let mut intent_correct = 0;
    let mut entity_exact = 0;
    let mut lang_total = 0;
    let mut lang_right = 0;
    let (mut in_scope, mut right_confident, mut wrong_confident) = (0, 0, 0);
    let (mut out_of_scope, mut none_right) = (0, 0);
    let (mut unknown_cases, mut unknown_right) = (0, 0);
    let mut bins = [(0usize, 0usize, 0f64); 10];
    let mut confusions: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut bands = [("high", 0usize, 0usize), ("medium", 0, 0), ("low", 0, 0)];
    let mut misses = vec![];
    for c in cases {
        let p = parse(&c.text);
        if let (Some(l), Some(pl)) = (c.lang, p.language) {
            lang_total += 1;
            lang_right += usize::from(pl == l);
        }
        let ok = p.intent == c.intent;
        intent_correct += usize::from(ok);
        if !ok {
            *confusions
                .entry((c.intent.clone(), p.intent.clone()))
                .or_default() += 1;
        }
        let unknown_fine = unknown_ok(&c.unknown, &p.unknown);
        let ents_ok = p.entities == c.entities && unknown_fine;
        entity_exact += usize::from(ents_ok);
        let confident = p.confidence >= 0.8;
        if c.intent == "none" {
            out_of_scope += 1;
            none_right += usize::from(ok);
        } else {
            in_scope += 1;
            right_confident += usize::from(ok && ents_ok && confident);
        }
        wrong_confident += usize::from(!ok && confident);
        if !c.unknown.is_empty() {
            unknown_cases += 1;
            unknown_right += usize::from(unknown_fine);
        }
        let bin = ((p.confidence * 10.0) as usize).min(9);
        bins[bin].0 += 1;
        bins[bin].1 += usize::from(ok);
        bins[bin].2 += p.confidence;
        let b = if p.confidence > 0.8 {
            0
        } else if p.confidence >= 0.5 {
            1
        } else {
            2
        };
        bands[b].1 += 1;
        bands[b].2 += usize::from(ok);
        if !ok || !ents_ok {
            misses.push(Miss {
                text: c.text.clone(),
                expected_intent: c.intent.clone(),
                predicted_intent: p.intent.clone(),
                confidence: p.confidence,
                expected_entities: c.entities.clone(),
                predicted_entities: p.entities.clone(),
            });
        }
    }
    let total = cases.len();
    let rate = |n: usize, d: usize| if d == 0 { 0.0 } else { n as f64 / d as f64 };
    let ece = bins
        .iter()
        .filter(|b| b.0 > 0)
        .map(|(n, right, conf)| {
            (*n as f64 / total.max(1) as f64) * (conf / *n as f64 - *right as f64 / *n as f64).abs()
        })
        .sum();
    let mut confusions: Vec<Confusion> = confusions
        .into_iter()
        .map(|((expected, predicted), count)| Confusion {
            expected,
            predicted,
            count,
        })
        .collect();
    confusions.sort_by_key(|c| std::cmp::Reverse(c.count));
    EvalReport {
        total,
        intent_correct,
        intent_accuracy: rate(intent_correct, total),
        entity_exact,
        entity_exact_rate: rate(entity_exact, total),
        language_accuracy: (lang_total > 0).then(|| rate(lang_right, lang_total)),
        in_scope,
        right_confident_rate: rate(right_confident, in_scope),
        wrong_confident_rate: rate(wrong_confident, total),
        out_of_scope,
        none_recall: (out_of_scope > 0).then(|| rate(none_right, out_of_scope)),
        unknown_cases,
        unknown_recall: (unknown_cases > 0).then(|| rate(unknown_right, unknown_cases)),
        ece,
        confusions,
        bands: bands
            .iter()
            .map(|(name, count, correct)| Band {
                name: name.to_string(),
                count: *count,
                correct: *correct,
                accuracy: (*count > 0).then(|| *correct as f64 / *count as f64),
            })
            .collect(),
        misses,
    }
}
