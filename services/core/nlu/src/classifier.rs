//! Intent classifier: multinomial logistic regression over sparse features of the masked
//! sentence (entities replaced by placeholders), trained by AdaGrad SGD, with a softmax
//! temperature fitted on held-out templates so confidences mean something on unseen sentences.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::rng::Rng;

/// Group of features that belong to no single word (never dropped as a word).
pub const NO_WORD: u16 = u16::MAX;

/// Sparse binary feature strings of a masked token sequence (placeholders look like `<colour>`).
pub fn features(tokens: &[String], stems: &[String]) -> Vec<String> {
    features_grouped(tokens, stems)
        .into_iter()
        .map(|(f, _)| f)
        .collect()
}

/// Features with the index of the word each comes from (word, stem, char n-grams, the bigram
/// ending at it), so training can drop whole words.
pub fn features_grouped(tokens: &[String], stems: &[String]) -> Vec<(String, u16)> {
    let mut f: Vec<(String, u16)> = Vec::with_capacity(tokens.len() * 8);
    let mut prev = "^".to_string();
    for (i, t) in tokens.iter().enumerate() {
        let g = i.min(NO_WORD as usize - 1) as u16;
        f.push((format!("w:{t}"), g));
        if !t.starts_with('<') {
            if stems[i] != *t {
                f.push((format!("s:{}", stems[i]), g));
            }
            if let Some(r) = verb_root(t) {
                f.push((format!("r:{r}"), g));
            }
            let padded: Vec<char> = format!("#{t}#").chars().collect();
            for n in [3usize, 4] {
                if padded.len() >= n {
                    for w in padded.windows(n) {
                        f.push((format!("c:{}", w.iter().collect::<String>()), g));
                    }
                }
            }
        }
        f.push((format!("b:{prev}_{t}"), g));
        prev.clone_from(t);
    }
    f.push((format!("b:{prev}_$"), NO_WORD));
    // How a sentence opens together with how it ends: "i need … <object>" asks for the
    // object, "i need … shipped" for shipping it. Word and bigram features alone cannot
    // tell these apart when every other word is shared.
    if tokens.len() >= 3 {
        f.push((
            format!(
                "fl:{}_{}|{}",
                tokens[0],
                tokens[1],
                tokens[tokens.len() - 1]
            ),
            NO_WORD,
        ));
    }
    if tokens.len() <= 2 {
        f.push((format!("len:{}", tokens.len()), NO_WORD));
    }
    f.sort();
    f.dedup_by(|a, b| a.0 == b.0);
    f
}

/// A rough verb root shared by a German verb's forms: "geprüft", "prüfe", "prüfen" → "pruf";
/// "geklebt", "klebe" → "kleb". Passive and verb-final sentences use the participle, templates
/// mostly the imperative; this feature lets one carry over to the other. `None` when the
/// word is too short to have a root worth a feature.
fn verb_root(t: &str) -> Option<String> {
    if t.chars().count() < 4 || !t.chars().all(char::is_alphabetic) {
        return None;
    }
    let mut w = t;
    if let Some(rest) = w.strip_prefix("ge") {
        if rest.chars().count() >= 4 {
            w = rest;
        }
    }
    for suffix in ["test", "ten", "en", "et", "st", "t", "e", "n"] {
        if let Some(rest) = w.strip_suffix(suffix) {
            if rest.chars().count() >= 3 {
                w = rest;
                break;
            }
        }
    }
    (w != t).then(|| w.to_string())
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Classifier {
    pub classes: Vec<String>,
    vocab: HashMap<String, u32>,
    /// Row-major: feature × class.
    weights: Vec<f32>,
    bias: Vec<f32>,
    pub temperature: f32,
}

/// Optimiser settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hyper {
    pub epochs: usize,
    pub learning_rate: f32,
    pub l2: f32,
    /// Share of an example's features dropped at random per step: forces the model to spread
    /// weight over many cues, which is what carries over to unseen sentence shapes.
    pub dropout: f64,
    /// Probability of dropping each whole word (all its features) per step: the sentence
    /// must stay recognisable when a user leaves words out or uses unknown ones.
    #[serde(default)]
    pub word_dropout: f64,
}

impl Default for Hyper {
    fn default() -> Self {
        Hyper {
            epochs: 6,
            learning_rate: 0.5,
            l2: 1e-5,
            dropout: 0.2,
            word_dropout: 0.15,
        }
    }
}

/// One training example: feature strings and class index.
pub struct Example {
    pub features: Vec<String>,
    /// Word index per feature (see [`features_grouped`]); empty = no word dropout.
    pub groups: Vec<u16>,
    pub class: usize,
}

impl Classifier {
    /// Trains on examples; `epochs` passes in a seeded random order.
    pub fn train(
        classes: Vec<String>,
        examples: &[Example],
        hyper: &Hyper,
        seed: u64,
    ) -> Classifier {
        let k = classes.len();
        let mut vocab: HashMap<String, u32> = HashMap::new();
        let encoded: Vec<(Vec<u32>, usize)> = examples
            .iter()
            .map(|e| {
                let ids = e
                    .features
                    .iter()
                    .map(|s| {
                        let n = vocab.len() as u32;
                        *vocab.entry(s.clone()).or_insert(n)
                    })
                    .collect();
                (ids, e.class)
            })
            .collect();
        let nf = vocab.len();
        let mut w = vec![0f32; nf * k];
        let mut g2 = vec![1e-6f32; nf * k];
        let mut b = vec![0f32; k];
        let mut bg2 = vec![1e-6f32; k];
        let lr = hyper.learning_rate;
        let mut kept: Vec<u32> = vec![];
        let mut dropped: Vec<bool> = vec![];
        let mut order: Vec<usize> = (0..encoded.len()).collect();
        let mut rng = Rng::new(seed);
        let mut probs = vec![0f32; k];
        for _ in 0..hyper.epochs {
            rng.shuffle(&mut order);
            for &i in &order {
                let (all_ids, y) = &encoded[i];
                let groups = &examples[i].groups;
                dropped.clear();
                if hyper.word_dropout > 0.0 {
                    let words = groups
                        .iter()
                        .filter(|g| **g != NO_WORD)
                        .max()
                        .map_or(0, |m| *m as usize + 1);
                    dropped.extend((0..words).map(|_| rng.unit() < hyper.word_dropout));
                    if dropped.iter().all(|d| *d) {
                        dropped.clear();
                    }
                }
                kept.clear();
                for (fi, &f) in all_ids.iter().enumerate() {
                    let g = groups.get(fi).copied().unwrap_or(NO_WORD) as usize;
                    if dropped.get(g).copied().unwrap_or(false) {
                        continue;
                    }
                    if hyper.dropout > 0.0 && rng.unit() < hyper.dropout {
                        continue;
                    }
                    kept.push(f);
                }
                if kept.is_empty() {
                    kept.extend_from_slice(all_ids);
                }
                let ids = &kept;
                let scale = 1.0 / (ids.len() as f32).sqrt();
                scores(&w, &b, k, ids, scale, &mut probs);
                softmax(&mut probs, 1.0);
                for c in 0..k {
                    let grad = probs[c] - if c == *y { 1.0 } else { 0.0 };
                    if grad.abs() < 1e-4 {
                        continue;
                    }
                    for &f in ids.iter() {
                        let idx = f as usize * k + c;
                        let gr = grad * scale + hyper.l2 * w[idx];
                        g2[idx] += gr * gr;
                        w[idx] -= lr * gr / g2[idx].sqrt();
                    }
                    bg2[c] += grad * grad;
                    b[c] -= lr * grad / bg2[c].sqrt();
                }
            }
        }
        Classifier {
            classes,
            vocab,
            weights: w,
            bias: b,
            temperature: 1.0,
        }
    }

    /// Raw scores (logits) for a feature set, and how many features were known.
    pub fn logits(&self, features: &[String]) -> (Vec<f32>, usize) {
        let k = self.classes.len();
        let ids: Vec<u32> = features
            .iter()
            .filter_map(|f| self.vocab.get(f).copied())
            .collect();
        let mut out = vec![0f32; k];
        let scale = 1.0 / (features.len().max(1) as f32).sqrt();
        scores(&self.weights, &self.bias, k, &ids, scale, &mut out);
        (out, ids.len())
    }

    /// Class probabilities with the fitted temperature.
    pub fn predict(&self, features: &[String]) -> Vec<f32> {
        let (mut l, _) = self.logits(features);
        softmax(&mut l, self.temperature);
        l
    }

    pub fn knows(&self, feature: &str) -> bool {
        self.vocab.contains_key(feature)
    }

    pub fn class_index(&self, name: &str) -> Option<usize> {
        self.classes.iter().position(|c| c == name)
    }
}

fn scores(w: &[f32], b: &[f32], k: usize, ids: &[u32], scale: f32, out: &mut [f32]) {
    out.copy_from_slice(b);
    for &f in ids {
        let row = &w[f as usize * k..f as usize * k + k];
        for c in 0..k {
            out[c] += row[c] * scale;
        }
    }
}

/// In-place softmax of logits divided by `t`.
pub fn softmax(v: &mut [f32], t: f32) {
    let m = v.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
    let mut sum = 0.0;
    for x in v.iter_mut() {
        *x = ((*x - m) / t).exp();
        sum += *x;
    }
    for x in v.iter_mut() {
        *x /= sum;
    }
}

/// The temperature minimising the negative log-likelihood of held-out (logits, true class).
pub fn fit_temperature(held_out: &[(Vec<f32>, usize)]) -> f32 {
    if held_out.is_empty() {
        return 1.0;
    }
    let nll = |t: f32| -> f64 {
        held_out
            .iter()
            .map(|(l, y)| {
                let mut p = l.clone();
                softmax(&mut p, t);
                -(p[*y].max(1e-9) as f64).ln()
            })
            .sum()
    };
    let mut best = (1.0f32, nll(1.0));
    let mut t = 0.2f32;
    while t <= 6.0 {
        let v = nll(t);
        if v < best.1 {
            best = (t, v);
        }
        t += 0.1;
    }
    best.0
}
