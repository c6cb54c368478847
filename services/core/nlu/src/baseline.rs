//! The baseline every figure of the engine is reported beside: TF-IDF over word 1–2-grams
//! and character 2–5-grams inside word boundaries (scikit-learn's `char_wb`), a multinomial
//! logistic regression trained on the same generated corpus, and entities by exact label
//! match (longest first) put into the first free slot of the predicted intent that accepts
//! the value. Nothing of the engine's masking, roles or calibration is used.

use std::collections::{BTreeMap, HashMap};

use crate::generate::{self, GenerateOptions};
use crate::lang::Lang;
use crate::rng::Rng;
use crate::spec::{CorpusSpec, SpecError, BUILTIN_INTENTS};
use crate::text;

/// A trained baseline.
pub struct Baseline {
    classes: Vec<String>,
    vocab: HashMap<String, u32>,
    idf: Vec<f32>,
    /// Row-major: feature × class.
    weights: Vec<f32>,
    bias: Vec<f32>,
    /// Folded label token sequences → (value id, slot names that accept it per intent).
    labels: Vec<(Vec<String>, String)>,
    /// intent → slots with the value ids each accepts.
    slots: BTreeMap<String, Vec<(String, Vec<String>)>>,
}

/// What the baseline says about a sentence.
#[derive(Clone, Debug, PartialEq)]
pub struct BaselineParse {
    pub intent: String,
    pub confidence: f64,
    pub entities: BTreeMap<String, String>,
}

fn ngrams(text: &str) -> Vec<String> {
    let words: Vec<String> = text::tokenize(text).into_iter().map(|t| t.norm).collect();
    let mut f = Vec::with_capacity(words.len() * 16);
    for (i, w) in words.iter().enumerate() {
        f.push(format!("w:{w}"));
        if i + 1 < words.len() {
            f.push(format!("b:{w} {}", words[i + 1]));
        }
        let padded: Vec<char> = format!(" {w} ").chars().collect();
        for n in 2..=5 {
            for win in padded.windows(n) {
                f.push(format!("c:{}", win.iter().collect::<String>()));
            }
        }
    }
    f
}

/// Sparse TF-IDF vector (feature index, weight), L2-normalised; unknown features dropped.
fn tfidf(vocab: &HashMap<String, u32>, idf: &[f32], text: &str) -> Vec<(u32, f32)> {
    let mut tf: BTreeMap<u32, f32> = BTreeMap::new();
    for g in ngrams(text) {
        if let Some(&i) = vocab.get(&g) {
            *tf.entry(i).or_default() += 1.0;
        }
    }
    let mut v: Vec<(u32, f32)> = tf
        .into_iter()
        .map(|(i, c)| (i, c * idf[i as usize]))
        .collect();
    let norm = v.iter().map(|(_, w)| w * w).sum::<f32>().sqrt();
    if norm > 0.0 {
        v.iter_mut().for_each(|(_, w)| *w /= norm);
    }
    v
}

impl Baseline {
    /// Trains on the corpus the engine trains on (same generator, same options).
    pub fn train(spec: &CorpusSpec) -> Result<Baseline, SpecError> {
        let samples = generate::generate(spec, &GenerateOptions::default())?;
        let mut classes: Vec<String> = spec.intents.iter().map(|i| i.name.clone()).collect();
        classes.extend(BUILTIN_INTENTS.iter().map(|s| s.to_string()));
        let class_of: HashMap<&str, usize> = classes
            .iter()
            .enumerate()
            .map(|(i, c)| (c.as_str(), i))
            .collect();

        let mut vocab: HashMap<String, u32> = HashMap::new();
        let mut df: Vec<u32> = vec![];
        for s in &samples {
            let mut grams = ngrams(&s.text);
            grams.sort();
            grams.dedup();
            for g in grams {
                let next = vocab.len() as u32;
                let i = *vocab.entry(g).or_insert(next);
                if i as usize == df.len() {
                    df.push(0);
                }
                df[i as usize] += 1;
            }
        }
        let n = samples.len() as f32;
        let idf: Vec<f32> = df
            .iter()
            .map(|&d| ((1.0 + n) / (1.0 + d as f32)).ln() + 1.0)
            .collect();
        let data: Vec<(Vec<(u32, f32)>, usize)> = samples
            .iter()
            .map(|s| (tfidf(&vocab, &idf, &s.text), class_of[s.intent.as_str()]))
            .collect();

        // Multinomial logistic regression, AdaGrad, L2 (scikit-learn's default C = 1 is
        // about l2 = 1 / n per example).
        let k = classes.len();
        let mut weights = vec![0f32; vocab.len() * k];
        let mut bias = vec![0f32; k];
        let mut g2w = vec![1e-8f32; weights.len()];
        let mut g2b = vec![1e-8f32; k];
        let (lr, l2) = (0.5f32, 1.0 / n);
        let mut order: Vec<usize> = (0..data.len()).collect();
        let mut rng = Rng::new(7);
        let mut p = vec![0f32; k];
        for _ in 0..12 {
            rng.shuffle(&mut order);
            for &di in &order {
                let (x, y) = &data[di];
                logits(&weights, &bias, k, x, &mut p);
                softmax(&mut p);
                for c in 0..k {
                    let g = p[c] - f32::from(c == *y);
                    g2b[c] += g * g;
                    bias[c] -= lr * g / g2b[c].sqrt();
                    for &(f, v) in x {
                        let wi = f as usize * k + c;
                        let gw = g * v + l2 * weights[wi];
                        g2w[wi] += gw * gw;
                        weights[wi] -= lr * gw / g2w[wi].sqrt();
                    }
                }
            }
        }

        let mut labels = vec![];
        let mut slots = BTreeMap::new();
        for intent in &spec.intents {
            let mut list = vec![];
            for s in &intent.slots {
                list.push((
                    s.name.clone(),
                    s.values.iter().map(|v| v.id.clone()).collect(),
                ));
                for v in &s.values {
                    for l in Lang::ALL {
                        for syn in v.synonyms.get(&l).into_iter().flatten() {
                            let toks: Vec<String> =
                                text::tokenize(syn).into_iter().map(|t| t.norm).collect();
                            if !toks.is_empty() {
                                labels.push((toks, v.id.clone()));
                            }
                        }
                    }
                }
            }
            slots.insert(intent.name.clone(), list);
        }
        labels.sort_by(|a, b| b.0.len().cmp(&a.0.len()).then(a.cmp(b)));
        labels.dedup();
        Ok(Baseline {
            classes,
            vocab,
            idf,
            weights,
            bias,
            labels,
            slots,
        })
    }

    pub fn parse(&self, text: &str) -> BaselineParse {
        let k = self.classes.len();
        let mut p = vec![0f32; k];
        logits(
            &self.weights,
            &self.bias,
            k,
            &tfidf(&self.vocab, &self.idf, text),
            &mut p,
        );
        softmax(&mut p);
        let (best, conf) = p
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        let intent = self.classes[best].clone();
        BaselineParse {
            entities: self.entities(&intent, text),
            intent,
            confidence: conf as f64,
        }
    }

    fn entities(&self, intent: &str, text: &str) -> BTreeMap<String, String> {
        let toks: Vec<String> = text::tokenize(text).into_iter().map(|t| t.norm).collect();
        let mut taken = vec![false; toks.len()];
        let mut found: Vec<(usize, String)> = vec![];
        for (label, id) in &self.labels {
            let n = label.len();
            for s in 0..toks.len().saturating_sub(n - 1) {
                if !taken[s..s + n].iter().any(|t| *t) && toks[s..s + n] == label[..] {
                    taken[s..s + n].iter_mut().for_each(|t| *t = true);
                    found.push((s, id.clone()));
                }
            }
        }
        found.sort();
        let mut out = BTreeMap::new();
        for (_, id) in found {
            if let Some(slot) = self.slots.get(intent).and_then(|sl| {
                sl.iter()
                    .find(|(name, vals)| !out.contains_key(name) && vals.contains(&id))
            }) {
                out.insert(slot.0.clone(), id);
            }
        }
        out
    }
}

fn logits(w: &[f32], b: &[f32], k: usize, x: &[(u32, f32)], out: &mut [f32]) {
    out.copy_from_slice(b);
    for &(f, v) in x {
        let row = &w[f as usize * k..(f as usize + 1) * k];
        for c in 0..k {
            out[c] += row[c] * v;
        }
    }
}

fn softmax(p: &mut [f32]) {
    let m = p.iter().copied().fold(f32::MIN, f32::max);
    let mut sum = 0.0;
    for x in p.iter_mut() {
        *x = (*x - m).exp();
        sum += *x;
    }
    p.iter_mut().for_each(|x| *x /= sum);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tfidf_vectors_are_unit_length_and_skip_unknown_grams() {
        let mut vocab = HashMap::new();
        vocab.insert("w:bring".to_string(), 0);
        vocab.insert("c: b".to_string(), 1);
        let v = tfidf(&vocab, &[1.0, 2.0], "bring zzz");
        assert_eq!(v.len(), 2);
        let norm: f32 = v.iter().map(|(_, w)| w * w).sum();
        assert!((norm - 1.0).abs() < 1e-5);
        assert!(tfidf(&vocab, &[1.0, 2.0], "qqq").is_empty());
    }
}
