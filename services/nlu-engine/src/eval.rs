//! Evaluation of a model on held-out sentences: intent accuracy, entity exact match, confusion
//! pairs and accuracy per confidence band (the dialogue's thresholds, thesis §5.2.3).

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
    let mut intent_correct = 0;
    let mut entity_exact = 0;
    let mut lang_total = 0;
    let mut lang_right = 0;
    let mut confusions: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut bands = [("high", 0usize, 0usize), ("medium", 0, 0), ("low", 0, 0)];
    let mut misses = vec![];
    for c in cases {
        let p = model.parse(&c.text, None);
        if let Some(l) = c.lang {
            lang_total += 1;
            lang_right += usize::from(p.language == l);
        }
        let ok = p.intent == c.intent;
        intent_correct += usize::from(ok);
        if !ok {
            *confusions
                .entry((c.intent.clone(), p.intent.clone()))
                .or_default() += 1;
        }
        let got: BTreeMap<String, String> = p
            .entities
            .iter()
            .filter_map(|e| e.slot.clone().map(|s| (s, e.value.clone())))
            .collect();
        let ents_ok = got == c.entities;
        entity_exact += usize::from(ents_ok);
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
                predicted_entities: got,
            });
        }
    }
    let total = cases.len();
    let rate = |n: usize, d: usize| if d == 0 { 0.0 } else { n as f64 / d as f64 };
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
