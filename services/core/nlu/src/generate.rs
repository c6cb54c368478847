//! Generation of annotated training sentences (thesis §5.1.2): every template is expanded and
//! its placeholders filled with slot values (synonyms in the template's language), sampling
//! where the cross product is too large, deterministically from a seed. Every synonym of every
//! value occurs at least once per slot, so exporters that have no value lists (Rasa) see them all.

use std::collections::{BTreeMap, BTreeSet};

use serde::{Deserialize, Serialize};

use crate::builtin;
use crate::lang::Lang;
use crate::rng::Rng;
use crate::spec::{
    CorpusSpec, SlotSpec, SpecError, BUILTIN_INTENTS, NUMBER_ENTITY, REFERENCE_ENTITY,
};
use crate::template::{self, Expansion, Template, Token};
use crate::text;

/// An annotated sentence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub text: String,
    pub lang: Lang,
    pub intent: String,
    pub entities: Vec<Annotation>,
    /// Index of the template (within intent and language) the sentence came from.
    pub template: usize,
}

/// One entity in an annotated sentence; offsets in characters, end exclusive.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Annotation {
    pub slot: String,
    pub entity: String,
    pub value: String,
    pub start: usize,
    pub end: usize,
}

/// How many sentences to generate.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GenerateOptions {
    /// Target number of sentences per intent and language (before coverage additions).
    pub per_intent: usize,
    /// Minimum number of sentences per template.
    pub per_template_min: usize,
    /// Share of fills that use a deictic reference, for slots that accept references.
    pub reference_rate: f64,
    pub seed: u64,
}

impl Default for GenerateOptions {
    fn default() -> Self {
        GenerateOptions {
            per_intent: 240,
            per_template_min: 6,
            reference_rate: 0.12,
            seed: 42,
        }
    }
}

/// Generates the annotated corpus: task intents from the spec, then the built-in intents.
pub fn generate(spec: &CorpusSpec, opts: &GenerateOptions) -> Result<Vec<Sample>, SpecError> {
    let checked = spec.check()?;
    let mut rng = Rng::new(spec.seed.unwrap_or(opts.seed));
    let mut out = vec![];
    for (ii, intent) in spec.intents.iter().enumerate() {
        for (&lang, templates) in &checked.templates[ii] {
            if templates.is_empty() {
                continue;
            }
            generate_intent(
                &intent.name,
                &intent.slots,
                lang,
                templates,
                opts,
                &mut rng,
                &mut out,
            );
        }
    }
    for name in BUILTIN_INTENTS {
        for lang in Lang::ALL {
            for (ti, src) in builtin::builtin_templates(name, lang).iter().enumerate() {
                let t = template::parse(src).expect("built-in templates are valid");
                for e in t.expand_limited(64) {
                    out.push(Sample {
                        text: e.render(|_| String::new()),
                        lang,
                        intent: name.to_string(),
                        entities: vec![],
                        template: ti,
                    });
                }
            }
        }
    }
    // 3/8 of an intent's share: enough to teach `none` for commands no task offers (its
    // recall on the held-out sets went from about 0.4 to 0.9), little enough not to pull
    // the tasks' own bare commands ("bring mir den roten Würfel") there.
    crate::offtask::generate(spec, opts.per_intent * 3 / 8, &mut rng, &mut out);
    Ok(out)
}

/// Per-slot cycling through the values in a shuffled order: even coverage of all values.
struct ValueCycle {
    order: Vec<usize>,
    pos: usize,
}

impl ValueCycle {
    fn new(n: usize, rng: &mut Rng) -> ValueCycle {
        let mut order: Vec<usize> = (0..n).collect();
        rng.shuffle(&mut order);
        ValueCycle { order, pos: 0 }
    }
    fn next(&mut self, rng: &mut Rng, avoid: &BTreeSet<usize>) -> Option<usize> {
        let n = self.order.len();
        for _ in 0..n {
            if self.pos >= n {
                self.pos = 0;
                rng.shuffle(&mut self.order);
            }
            let v = self.order[self.pos];
            self.pos += 1;
            if !avoid.contains(&v) {
                return Some(v);
            }
        }
        None
    }
}

/// What fills one slot occurrence.
enum Fill<'a> {
    Value { value: usize, synonym: &'a str },
    Reference(&'static str),
    Number(String),
}

#[allow(clippy::too_many_arguments)]
fn generate_intent(
    intent: &str,
    slots: &[SlotSpec],
    lang: Lang,
    templates: &[Template],
    opts: &GenerateOptions,
    rng: &mut Rng,
    out: &mut Vec<Sample>,
) {
    let slot_index: BTreeMap<&str, usize> = slots
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name.as_str(), i))
        .collect();
    let mut cycles: Vec<ValueCycle> = slots
        .iter()
        .map(|s| ValueCycle::new(s.values.len(), rng))
        .collect();
    let mut used: BTreeSet<(usize, usize, String)> = BTreeSet::new();
    let per_template = opts
        .per_template_min
        .max(opts.per_intent.div_ceil(templates.len()));

    let expansions: Vec<Vec<Expansion>> = templates
        .iter()
        .map(|t| {
            if t.expansion_count() <= 256 {
                let mut e = t.expand();
                rng.shuffle(&mut e);
                e
            } else {
                let mut pick = |n: usize| rng.below(n);
                (0..256).map(|_| t.sample(&mut pick)).collect()
            }
        })
        .collect();

    for (ti, exps) in expansions.iter().enumerate() {
        let count = if exps.iter().all(|e| e.slots().is_empty()) {
            exps.len().min(per_template)
        } else {
            per_template
        };
        for k in 0..count {
            let e = &exps[k % exps.len()];
            let sample = fill_expansion(
                intent,
                slots,
                &slot_index,
                lang,
                e,
                ti,
                None,
                opts,
                rng,
                &mut cycles,
                &mut used,
            );
            out.push(sample);
        }
    }

    // Coverage: every synonym of every value at least once per slot.
    for (si, slot) in slots.iter().enumerate() {
        let carriers: Vec<(usize, &Expansion)> = expansions
            .iter()
            .enumerate()
            .flat_map(|(ti, exps)| exps.iter().map(move |e| (ti, e)))
            .filter(|(_, e)| e.slots().contains(&slot.name.as_str()))
            .collect();
        if carriers.is_empty() {
            continue;
        }
        for (vi, v) in slot.values.iter().enumerate() {
            for syn in v.synonyms_for(lang) {
                if used.contains(&(si, vi, syn.to_string())) {
                    continue;
                }
                let (ti, e) = carriers[rng.below(carriers.len())];
                let forced = Some((si, vi, syn));
                let sample = fill_expansion(
                    intent,
                    slots,
                    &slot_index,
                    lang,
                    e,
                    ti,
                    forced,
                    opts,
                    rng,
                    &mut cycles,
                    &mut used,
                );
                out.push(sample);
            }
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn fill_expansion(
    intent: &str,
    slots: &[SlotSpec],
    slot_index: &BTreeMap<&str, usize>,
    lang: Lang,
    e: &Expansion,
    template: usize,
    forced: Option<(usize, usize, &str)>,
    opts: &GenerateOptions,
    rng: &mut Rng,
    cycles: &mut [ValueCycle],
    used: &mut BTreeSet<(usize, usize, String)>,
) -> Sample {
    // Choose fills per distinct slot; values of one entity type differ within a sentence.
    let mut fills: BTreeMap<&str, Fill> = BTreeMap::new();
    let mut taken: BTreeMap<&str, BTreeSet<usize>> = BTreeMap::new();
    let mut order: Vec<&str> = e.slots();
    order.dedup();
    if let Some((si, _, _)) = forced {
        // Fill the forced slot first so others avoid its value.
        order.sort_by_key(|s| slot_index.get(s) != Some(&si));
    }
    let mut any_reference = false;
    for name in order {
        if fills.contains_key(name) {
            continue;
        }
        let si = slot_index[name];
        let slot = &slots[si];
        let fill = if let Some((_, fvi, syn)) = forced.filter(|f| f.0 == si) {
            Fill::Value {
                value: fvi,
                synonym: syn,
            }
        } else if slot.entity == NUMBER_ENTITY && slot.values.is_empty() {
            let n = 1 + rng.below(12);
            Fill::Number(if rng.below(2) == 0 {
                n.to_string()
            } else {
                text::number_word(lang, n).to_string()
            })
        } else if slot.references
            && !any_reference
            && forced.is_none()
            && rng.unit() < opts.reference_rate
        {
            any_reference = true;
            let refs = builtin::generated_references(lang);
            Fill::Reference(refs[rng.below(refs.len())])
        } else {
            let avoid = taken.get(slot.entity.as_str()).cloned().unwrap_or_default();
            let vi = cycles[si].next(rng, &avoid).unwrap_or(0);
            let syns = slot.values[vi].synonyms_for(lang);
            Fill::Value {
                value: vi,
                synonym: syns[rng.below(syns.len())],
            }
        };
        if let Fill::Value { value, .. } = &fill {
            taken
                .entry(slot.entity.as_str())
                .or_default()
                .insert(*value);
        }
        fills.insert(name, fill);
    }

    let mut text = String::new();
    let mut len = 0usize; // in chars
    let mut entities = vec![];
    for t in &e.tokens {
        let (piece, ann) = match t {
            Token::Word(w) => (w.as_str(), None),
            Token::Slot(s) => {
                let si = slot_index[s.as_str()];
                let slot = &slots[si];
                match &fills[s.as_str()] {
                    Fill::Value { value, synonym } => {
                        used.insert((si, *value, synonym.to_string()));
                        (
                            *synonym,
                            Some((slot.entity.clone(), slot.values[*value].id.clone())),
                        )
                    }
                    Fill::Reference(r) => {
                        let norm = text::fold(r);
                        let id = builtin::reference_phrases(lang)
                            .iter()
                            .find(|(p, _)| *p == norm)
                            .map(|(_, v)| v.to_string())
                            .unwrap_or_default();
                        (*r, Some((REFERENCE_ENTITY.to_string(), id)))
                    }
                    Fill::Number(n) => {
                        let v = text::number_value(&text::fold(n)).unwrap_or(0).to_string();
                        (n.as_str(), Some((NUMBER_ENTITY.to_string(), v)))
                    }
                }
            }
        };
        if piece.is_empty() {
            continue;
        }
        if !text.is_empty() {
            text.push(' ');
            len += 1;
        }
        let start = len;
        text.push_str(piece);
        len += piece.chars().count();
        if let (Some((entity, value)), Token::Slot(s)) = (ann, t) {
            entities.push(Annotation {
                slot: s.clone(),
                entity,
                value,
                start,
                end: len,
            });
        }
    }
    Sample {
        text,
        lang,
        intent: intent.to_string(),
        entities,
        template,
    }
}
