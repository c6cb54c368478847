//! The trained NLU model: gazetteer entity recognition, masking, intent classification,
//! slot role assignment and language identification, trained from a [`CorpusSpec`].

use std::collections::{BTreeMap, BTreeSet, HashMap};

use serde::{Deserialize, Serialize};

use crate::builtin;
use crate::classifier::{self, Classifier, Example, Hyper};
use crate::gazetteer::{Candidate, Gazetteer, KeyCache, Mention};
use crate::generate::{self, GenerateOptions, Sample};
use crate::lang::Lang;
use crate::roles::{self, RoleModel};
use crate::spec::{CorpusSpec, SpecError, BUILTIN_INTENTS, NUMBER_ENTITY, REFERENCE_ENTITY};
use crate::text::{self, Tok};

/// Training knobs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrainOptions {
    pub generate: GenerateOptions,
    pub hyper: Hyper,
    /// Fit the softmax temperature on held-out templates (costs a second training run).
    pub calibrate: bool,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions {
            generate: GenerateOptions::default(),
            hyper: Hyper::default(),
            calibrate: true,
        }
    }
}

/// What training saw, for logs and reports.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct TrainStats {
    pub sentences: usize,
    pub features: usize,
    pub temperature: f32,
    /// Intent accuracy of the calibration model on sentences of held-out templates.
    pub held_out_accuracy: Option<f64>,
    pub held_out_sentences: usize,
    /// The same per intent: low values flag intents whose templates are too uniform.
    pub held_out_by_intent: BTreeMap<String, f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct SlotInfo {
    name: String,
    entity: String,
    values: BTreeSet<String>,
    references: bool,
}

/// Language identification from word frequencies of the corpus plus function words.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct LangId {
    counts: [HashMap<String, u32>; 2],
    totals: [u32; 2],
}

impl LangId {
    fn add(&mut self, lang: Lang, word: &str, n: u32) {
        let i = lang_index(lang);
        *self.counts[i].entry(word.to_string()).or_default() += n;
        self.totals[i] += n;
    }

    fn detect(&self, text: &str, toks: &[Tok]) -> Lang {
        let mut score = [0f64; 2];
        let vocab = (self.counts[0].len() + self.counts[1].len()) as f64 + 1.0;
        for t in toks {
            for (i, s) in score.iter_mut().enumerate() {
                let c = self.counts[i].get(&t.norm).copied().unwrap_or(0) as f64;
                *s += ((c + 0.1) / (self.totals[i] as f64 + 0.1 * vocab)).ln();
            }
        }
        if text
            .chars()
            .any(|c| matches!(c, 'ä' | 'ö' | 'ü' | 'ß' | 'Ä' | 'Ö' | 'Ü'))
        {
            score[1] += 3.0;
        }
        if score[1] > score[0] {
            Lang::De
        } else {
            Lang::En
        }
    }
}

fn lang_index(l: Lang) -> usize {
    match l {
        Lang::En => 0,
        Lang::De => 1,
    }
}

/// An entity found in an utterance. Offsets are character offsets into the original text
/// (end exclusive). Values starting with `@` are deictic references (`@it`, `@workpiece`) that
/// the dialogue grounds; numbers have entity type `number` and the decimal value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Entity {
    /// The slot of the parsed intent this entity fills; `None` if it fits no free slot.
    pub slot: Option<String>,
    /// Entity type (the slot's type when assigned).
    pub entity: String,
    pub value: String,
    /// The words as written in the utterance.
    pub text: String,
    pub start: usize,
    pub end: usize,
    /// Match quality in (0, 1].
    pub score: f64,
    /// Other values the same words match equally well (and that fit the slot): the name was
    /// ambiguous ("the EdelGold" → B- or B+), the dialogue should ask.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub alternatives: Vec<String>,
}

/// The result of parsing one utterance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Parse {
    pub text: String,
    pub intent: String,
    /// Calibrated probability of `intent` (thresholds §5.2.3: >0.8 accept, 0.5–0.8 confirm,
    /// <0.5 rephrase).
    pub confidence: f64,
    pub language: Lang,
    pub entities: Vec<Entity>,
    /// Other intents, best first (at most 4).
    pub alternatives: Vec<IntentScore>,
    /// Phrases in a slot's position that name nothing the model knows ("the ceramic
    /// housing"): the dialogue says it does not know them instead of guessing.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unknown: Vec<UnknownMention>,
}

/// A phrase that would fill a slot but matches no value (the wire type itself).
pub use skillmesh_proto::nlu::UnknownMention;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct IntentScore {
    pub intent: String,
    pub confidence: f64,
}

impl Parse {
    /// Value of an assigned slot.
    pub fn slot(&self, name: &str) -> Option<&str> {
        self.entities
            .iter()
            .find(|e| e.slot.as_deref() == Some(name))
            .map(|e| e.value.as_str())
    }
}

/// A trained model. Cheap to clone relative to training; `Send + Sync`; serialisable.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Model {
    gazetteer: Gazetteer,
    classifier: Classifier,
    roles: BTreeMap<String, RoleModel>,
    intents: BTreeMap<String, Vec<SlotInfo>>,
    langid: LangId,
    pub stats: TrainStats,
}

/// An utterance with entities replaced by placeholders.
struct Masked {
    tokens: Vec<String>,
    stems: Vec<String>,
    /// Masked-token index of each span.
    span_pos: Vec<usize>,
}

/// Replaces each span (token ranges, sorted, non-overlapping) by its placeholder.
fn mask(toks: &[Tok], spans: &[(usize, usize, String)], lang: Lang) -> Masked {
    let mut tokens = vec![];
    let mut stems = vec![];
    let mut span_pos = vec![];
    let mut i = 0;
    let mut si = 0;
    while i < toks.len() {
        if si < spans.len() && spans[si].0 == i {
            span_pos.push(tokens.len());
            tokens.push(spans[si].2.clone());
            stems.push(spans[si].2.clone());
            i = spans[si].1.max(i + 1);
            si += 1;
        } else {
            tokens.push(toks[i].norm.clone());
            stems.push(text::stem(lang, &toks[i].norm));
            i += 1;
        }
    }
    Masked {
        tokens,
        stems,
        span_pos,
    }
}

fn placeholder(entity_key: &str) -> String {
    format!("<{entity_key}>")
}

impl Model {
    /// Trains with default options.
    pub fn train(spec: &CorpusSpec) -> Result<Model, SpecError> {
        Model::train_with(spec, &TrainOptions::default())
    }

    pub fn train_with(spec: &CorpusSpec, opts: &TrainOptions) -> Result<Model, SpecError> {
        let samples = generate::generate(spec, &opts.generate)?;
        let gazetteer = Gazetteer::build(spec);
        let mut cache = KeyCache::new();

        let mut classes: Vec<String> = spec.intents.iter().map(|i| i.name.clone()).collect();
        classes.extend(BUILTIN_INTENTS.iter().map(|s| s.to_string()));
        let class_of: HashMap<&str, usize> = classes
            .iter()
            .enumerate()
            .map(|(i, c)| (c.as_str(), i))
            .collect();

        let intents: BTreeMap<String, Vec<SlotInfo>> = spec
            .intents
            .iter()
            .map(|i| {
                let slots = i
                    .slots
                    .iter()
                    .map(|s| SlotInfo {
                        name: s.name.clone(),
                        entity: s.entity.clone(),
                        values: s.values.iter().map(|v| v.id.clone()).collect(),
                        references: s.references,
                    })
                    .collect();
                (i.name.clone(), slots)
            })
            .collect();

        let mut langid = LangId::default();
        for lang in Lang::ALL {
            for w in builtin::function_words(lang) {
                langid.add(lang, w, 5);
            }
        }
        let mut roles: BTreeMap<String, RoleModel> = BTreeMap::new();
        let mut examples = Vec::with_capacity(samples.len());
        for s in &samples {
            let toks = text::tokenize(&s.text);
            for t in &toks {
                langid.add(s.lang, &t.norm, 1);
            }
            let (masked, ann_spans) = mask_sample(&gazetteer, s, &toks, &mut cache);
            if intents.get(&s.intent).is_some_and(|sl| !sl.is_empty()) {
                let rm = roles
                    .entry(s.intent.clone())
                    .or_insert_with(|| RoleModel::with_words(template_words(spec, &s.intent)));
                let mut ord = 0;
                for (ai, pos, (ts, te)) in &ann_spans {
                    let literal = rm.is_literal(toks[*ts..*te].iter().map(|t| t.norm.as_str()));
                    let ctx = roles::context(&masked.tokens, *pos, pos + 1, ord, literal);
                    match ai {
                        Some(ai) => {
                            rm.observe(&s.entities[*ai].slot, &ctx);
                            ord += 1;
                        }
                        // Template words that look like entities ("the right screws"): learn
                        // that such contexts fill no slot.
                        // References are exempt: "paint it {colour}" means the object.
                        None if masked.tokens[*pos] != placeholder(REFERENCE_ENTITY) => {
                            rm.observe(roles::NO_SLOT, &ctx)
                        }
                        None => {}
                    }
                }
            }
            let (features, groups) = classifier::features_grouped(&masked.tokens, &masked.stems)
                .into_iter()
                .unzip();
            examples.push(Example {
                features,
                groups,
                class: class_of[s.intent.as_str()],
            });
        }

        let mut stats = TrainStats {
            sentences: samples.len(),
            ..Default::default()
        };
        let mut temperature = 1.0;
        if opts.calibrate {
            let held = held_out_mask(&samples);
            let train: Vec<Example> = examples
                .iter()
                .zip(&held)
                .filter(|(_, h)| !**h)
                .map(|(e, _)| Example {
                    features: e.features.clone(),
                    groups: e.groups.clone(),
                    class: e.class,
                })
                .collect();
            let cal =
                Classifier::train(classes.clone(), &train, &opts.hyper, opts.generate.seed ^ 1);
            let held_logits: Vec<(Vec<f32>, usize)> = examples
                .iter()
                .zip(&held)
                .filter(|(_, h)| **h)
                .map(|(e, _)| (cal.logits(&e.features).0, e.class))
                .collect();
            if !held_logits.is_empty() {
                let mut per: BTreeMap<String, (usize, usize)> = BTreeMap::new();
                for (l, y) in &held_logits {
                    let best = l
                        .iter()
                        .enumerate()
                        .max_by(|a, b| a.1.total_cmp(b.1))
                        .map(|(i, _)| i);
                    let e = per.entry(classes[*y].clone()).or_default();
                    e.0 += usize::from(best == Some(*y));
                    e.1 += 1;
                }
                let right: usize = per.values().map(|v| v.0).sum();
                stats.held_out_by_intent = per
                    .into_iter()
                    .map(|(k, (r, n))| (k, r as f64 / n as f64))
                    .collect();
                stats.held_out_accuracy = Some(right as f64 / held_logits.len() as f64);
                stats.held_out_sentences = held_logits.len();
                temperature = classifier::fit_temperature(&held_logits);
            }
        }
        let mut clf = Classifier::train(classes, &examples, &opts.hyper, opts.generate.seed);
        clf.temperature = temperature;
        stats.temperature = temperature;
        stats.features =
            examples.iter().map(|e| e.features.len()).sum::<usize>() / examples.len().max(1);
        Ok(Model {
            gazetteer,
            classifier: clf,
            roles,
            intents,
            langid,
            stats,
        })
    }

    /// Intent names the model knows (task intents first, then built-ins).
    pub fn intents(&self) -> &[String] {
        &self.classifier.classes
    }

    /// Parses an utterance; `lang` = None detects the language.
    pub fn parse(&self, text: &str, lang: Option<Lang>) -> Parse {
        self.parse_among(text, lang, None)
    }

    /// Parses, considering only the given intents (e.g. the dialogue expects affirm/deny).
    /// Confidences are not renormalised over the subset; if no listed intent is known the
    /// result is `none` with confidence 0.
    pub fn parse_among(&self, text: &str, lang: Option<Lang>, only: Option<&[&str]>) -> Parse {
        let toks = text::tokenize(text);
        let language = lang.unwrap_or_else(|| self.langid.detect(text, &toks));
        let mentions = self.gazetteer.find(&toks);
        let spans: Vec<(usize, usize, String)> = mentions
            .iter()
            .map(|m| {
                (
                    m.tok_start,
                    m.tok_end,
                    placeholder(&m.candidates[0].entity_key),
                )
            })
            .collect();
        let masked = mask(&toks, &spans, language);
        let feats = classifier::features(&masked.tokens, &masked.stems);
        let mut probs = self.classifier.predict(&feats);
        self.weigh_by_slot_fit(&mut probs, &toks, &mentions);
        if let Some(only) = only {
            for (i, c) in self.classifier.classes.iter().enumerate() {
                if !only.contains(&c.as_str()) {
                    probs[i] = 0.0;
                }
            }
            // No renormalisation: the confidence stays the full model's probability, so the
            // dialogue's thresholds keep their meaning ("paint it" is no confident "yes").
        }
        let mut ranked: Vec<(usize, f32)> = probs.iter().copied().enumerate().collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
        let (best, conf) = ranked.first().copied().unwrap_or((0, 0.0));
        let intent = match self.classifier.classes.get(best) {
            Some(c) if conf > 0.0 => c.clone(),
            _ => "none".to_string(),
        };
        let mut entities = self.assign_slots(&intent, text, &toks, &mentions, &masked);
        let unknown = self.unknown_mentions(&intent, text, &toks, &mentions, &mut entities);
        let alternatives = ranked
            .iter()
            .skip(1)
            .take(4)
            .map(|(i, p)| IntentScore {
                intent: self.classifier.classes[*i].clone(),
                confidence: *p as f64,
            })
            .collect();
        Parse {
            text: text.to_string(),
            intent,
            confidence: conf as f64,
            language,
            entities,
            alternatives,
            unknown,
        }
    }

    /// A named thing that no slot of an intent takes and that is no word of its templates
    /// ("… to the Kuka cell" for shipping, which has no destination) speaks against that
    /// intent: its probability is multiplied by [`UNEXPLAINED`] per such mention, then all are
    /// renormalised. References and numbers are left out (any intent may hear them).
    fn weigh_by_slot_fit(&self, probs: &mut [f32], toks: &[Tok], mentions: &[Mention]) {
        let mut changed = false;
        for (i, class) in self.classifier.classes.iter().enumerate() {
            let Some(slots) = self.intents.get(class) else {
                continue;
            };
            let role = self.roles.get(class);
            let unexplained = mentions
                .iter()
                .filter(|m| {
                    let key = &m.candidates[0].entity_key;
                    key != REFERENCE_ENTITY
                        && key != NUMBER_ENTITY
                        && !m
                            .candidates
                            .iter()
                            .any(|c| slots.iter().any(|s| fits(c, s)))
                        && !role.is_some_and(|r| {
                            r.is_literal(
                                toks[m.tok_start..m.tok_end].iter().map(|t| t.norm.as_str()),
                            )
                        })
                })
                .count();
            if unexplained > 0 {
                probs[i] *= UNEXPLAINED.powi(unexplained as i32);
                changed = true;
            }
        }
        if changed {
            let sum: f32 = probs.iter().sum();
            if sum > 0.0 {
                probs.iter_mut().for_each(|p| *p /= sum);
            }
        }
    }

    /// Unknown phrases, which the dialogue must not swap for known things:
    /// - a run of words that no task template and no value contains, standing where a noun
    ///   phrase stands (after an article or a preposition): "the flux capacitor". Before a kind
    ///   the run takes the kind with it ("the ceramic housing");
    /// - such a run right after a partial name ("Precise Clock C7" when only A3, B2 and C1
    ///   exist): the name with the run;
    /// - such a run right after a mention, when a closed-list slot is still free ("paint the
    ///   cube purple");
    /// - a kind followed by a number that no slot takes ("ball 9" when balls have other
    ///   numbers).
    ///
    /// A phrase fills the slot of the name it absorbed, else the first free slot.
    fn unknown_mentions(
        &self,
        intent: &str,
        text: &str,
        toks: &[Tok],
        mentions: &[Mention],
        entities: &mut Vec<Entity>,
    ) -> Vec<UnknownMention> {
        let Some(slots) = self.intents.get(intent) else {
            return vec![];
        };
        if slots.iter().all(|s| s.entity == NUMBER_ENTITY) {
            return vec![];
        }
        let covered = |i: usize| {
            mentions
                .iter()
                .any(|m| (m.tok_start..m.tok_end).contains(&i))
        };
        let unknown_word = |i: usize| {
            let n = toks[i].norm.as_str();
            !covered(i)
                && n.chars().any(char::is_alphabetic)
                && text::number_value(n).is_none()
                && !self
                    .roles
                    .values()
                    .any(|r| r.is_literal(std::iter::once(n)))
                && !self.gazetteer.is_label_word(n)
                && !Lang::ALL
                    .iter()
                    .any(|&l| builtin::function_words(l).contains(&n))
                && !builtin::is_determiner(n)
                && !builtin::is_filler(n)
        };
        let mention_ending_at = |b: usize| mentions.iter().position(|m| m.tok_end == b);
        let mention_starting_at = |a: usize| mentions.iter().position(|m| m.tok_start == a);
        let is_kind = |m: &Mention| self.gazetteer.is_kind(&m.candidates[0].value);
        let mut out: Vec<UnknownMention> = vec![];
        // Takes the entity of mention `m` out of the parse; its slot, if it had one.
        let absorb = |entities: &mut Vec<Entity>, m: &Mention| -> Option<String> {
            let ei = entities
                .iter()
                .position(|e| e.start == m.start && e.end == m.end)?;
            entities.remove(ei).slot
        };
        let free_slot = |entities: &[Entity], out: &[UnknownMention], closed_list_only: bool| {
            let filled = |name: &str| {
                entities.iter().any(|e| e.slot.as_deref() == Some(name))
                    || out.iter().any(|u| u.slot == name)
            };
            slots
                .iter()
                .filter(|s| s.entity != NUMBER_ENTITY && !filled(&s.name))
                .find(|s| !closed_list_only || !s.values.iter().any(|v| self.gazetteer.is_kind(v)))
                .map(|s| s.name.clone())
        };
        let push = |out: &mut Vec<UnknownMention>, slot: String, a: usize, b: usize| {
            let (start, end) = (toks[a].start, toks[b - 1].end);
            out.push(UnknownMention {
                slot,
                text: text::slice_chars(text, start, end),
                start,
                end,
            });
        };
        // A name matched only in part (or with a typo), not a kind, a reference or a number.
        let partial_name = |m: &&Mention| {
            let key = &m.candidates[0].entity_key;
            m.candidates[0].score < 1.0
                && !is_kind(m)
                && key != REFERENCE_ENTITY
                && key != NUMBER_ENTITY
        };
        let mut i = 0;
        while i < toks.len() {
            if !unknown_word(i) {
                i += 1;
                continue;
            }
            let mut a = i;
            while i < toks.len() && unknown_word(i) {
                i += 1;
            }
            let mut b = i;
            let after_determiner = a > 0 && builtin::is_determiner(&toks[a - 1].norm);
            let before = mention_ending_at(a).map(|mi| &mentions[mi]);
            let slot = if let Some(m) = before.filter(partial_name) {
                a = m.tok_start;
                absorb(entities, m).or_else(|| free_slot(entities, &out, false))
            } else if after_determiner {
                match mention_starting_at(b)
                    .map(|mi| &mentions[mi])
                    .filter(|m| is_kind(m))
                {
                    Some(m) => {
                        b = m.tok_end;
                        i = b;
                        absorb(entities, m).or_else(|| free_slot(entities, &out, false))
                    }
                    None => free_slot(entities, &out, false),
                }
            } else if before.is_some() {
                free_slot(entities, &out, true)
            } else {
                None
            };
            if let Some(slot) = slot {
                push(&mut out, slot, a, b);
            }
        }
        // "ball 9": a kind and a number nothing takes.
        for m in mentions.iter().filter(|m| is_kind(m)) {
            let Some(n) = mention_starting_at(m.tok_end).map(|ni| &mentions[ni]) else {
                continue;
            };
            let number_unused = n.candidates[0].entity_key == NUMBER_ENTITY
                && entities
                    .iter()
                    .any(|e| e.start == n.start && e.end == n.end && e.slot.is_none());
            if number_unused {
                if let Some(slot) = absorb(entities, m) {
                    entities.retain(|e| !(e.start == n.start && e.end == n.end));
                    push(&mut out, slot, m.tok_start, n.tok_end);
                }
            }
        }
        out
    }

    fn assign_slots(
        &self,
        intent: &str,
        text: &str,
        toks: &[Tok],
        mentions: &[Mention],
        masked: &Masked,
    ) -> Vec<Entity> {
        let empty = vec![];
        let slots = self.intents.get(intent).unwrap_or(&empty);
        let role = self.roles.get(intent);
        // Per mention and slot: best compatible candidate.
        let compat = |m: &Mention, s: &SlotInfo| -> Option<usize> {
            m.candidates.iter().position(|c| fits(c, s))
        };
        let mut ordinal = 0;
        let mut scores: Vec<Vec<Option<f64>>> = vec![];
        let mut unassigned: Vec<f64> = vec![];
        for (mi, m) in mentions.iter().enumerate() {
            let fits: Vec<Option<usize>> = slots.iter().map(|s| compat(m, s)).collect();
            let literal = role.is_some_and(|r| {
                r.is_literal(toks[m.tok_start..m.tok_end].iter().map(|t| t.norm.as_str()))
            });
            let ctx = roles::context(
                &masked.tokens,
                masked.span_pos[mi],
                masked.span_pos[mi] + 1,
                ordinal,
                literal,
            );
            unassigned.push(role.and_then(|r| r.no_slot_score(&ctx)).unwrap_or(-1e4));
            if fits.iter().any(|f| f.is_some()) {
                ordinal += 1;
            }
            scores.push(
                slots
                    .iter()
                    .zip(&fits)
                    .map(|(s, f)| {
                        f.map(|ci| {
                            let r = role.map(|r| r.score(&s.name, &ctx)).unwrap_or(0.0);
                            r + m.candidates[ci].score.ln()
                        })
                    })
                    .collect(),
            );
        }
        let chosen = roles::assign(&scores, slots.len(), &unassigned);
        mentions
            .iter()
            .zip(chosen)
            .map(|(m, slot)| {
                let (ci, slot_name, entity) = match slot {
                    Some(si) => {
                        let s = &slots[si];
                        (
                            compat(m, s).unwrap_or(0),
                            Some(s.name.clone()),
                            s.entity.clone(),
                        )
                    }
                    None => {
                        let c = &m.candidates[0];
                        let entity = self
                            .gazetteer
                            .entity_types(&c.value)
                            .into_iter()
                            .next()
                            .unwrap_or_else(|| c.entity_key.clone());
                        (0, None, entity)
                    }
                };
                let c = &m.candidates[ci];
                let alternatives = m
                    .candidates
                    .iter()
                    .enumerate()
                    .filter(|(i, a)| *i != ci && slot.map_or(true, |si| fits(a, &slots[si])))
                    .map(|(_, a)| a.value.clone())
                    .collect();
                Entity {
                    alternatives,
                    slot: slot_name,
                    entity,
                    value: c.value.clone(),
                    text: text::slice_chars(text, m.start, m.end),
                    start: m.start,
                    end: m.end,
                    score: c.score,
                }
            })
            .collect()
    }
}

/// Factor on an intent's probability per named thing it has no slot for.
const UNEXPLAINED: f32 = 0.25;

/// Whether a candidate value can fill a slot.
fn fits(c: &Candidate, s: &SlotInfo) -> bool {
    if c.entity_key == REFERENCE_ENTITY {
        s.references
    } else if c.entity_key == NUMBER_ENTITY {
        s.entity == NUMBER_ENTITY
    } else {
        s.values.contains(&c.value)
    }
}

/// Sentences of every 4th template (per intent and language, where there are at least three)
/// are held out for calibration: unseen sentence shapes, like real users produce.
fn held_out_mask(samples: &[Sample]) -> Vec<bool> {
    let mut templates: BTreeMap<(&str, Lang), BTreeSet<usize>> = BTreeMap::new();
    for s in samples {
        templates
            .entry((s.intent.as_str(), s.lang))
            .or_default()
            .insert(s.template);
    }
    samples
        .iter()
        .map(|s| templates[&(s.intent.as_str(), s.lang)].len() >= 3 && s.template % 4 == 3)
        .collect()
}

/// Per masked span: annotation index (None: found by the gazetteer only), masked-token
/// position, original token range.
type SpanInfo = (Option<usize>, usize, (usize, usize));

/// Normalised plain words of an intent's templates (all languages).
fn template_words(spec: &CorpusSpec, intent: &str) -> BTreeSet<String> {
    crate::spec::template_words(
        spec.intents
            .iter()
            .filter(|i| i.name == intent)
            .flat_map(|i| i.templates.values().flatten())
            .map(String::as_str),
    )
}

/// Masks a generated sentence: annotated entities by their placeholders, then whatever else
/// the gazetteer finds (exactly what parsing will do). Returns the masked view and, per
/// span, its annotation (None: found by the gazetteer only) and masked-token position.
fn mask_sample(
    g: &Gazetteer,
    s: &Sample,
    toks: &[Tok],
    cache: &mut KeyCache,
) -> (Masked, Vec<SpanInfo>) {
    let mut spans: Vec<(usize, usize, String, Option<usize>)> = vec![];
    for (ai, a) in s.entities.iter().enumerate() {
        let ts = toks
            .iter()
            .position(|t| t.start >= a.start && t.end <= a.end);
        let te = toks
            .iter()
            .rposition(|t| t.start >= a.start && t.end <= a.end);
        if let (Some(ts), Some(te)) = (ts, te) {
            let key = match a.entity.as_str() {
                REFERENCE_ENTITY => REFERENCE_ENTITY.to_string(),
                NUMBER_ENTITY => NUMBER_ENTITY.to_string(),
                _ => g.entity_key(&a.value),
            };
            spans.push((ts, te + 1, placeholder(&key), Some(ai)));
        }
    }
    for m in g.find_cached(toks, Some(cache)) {
        if spans
            .iter()
            .all(|(s, e, _, _)| m.tok_end <= *s || m.tok_start >= *e)
        {
            spans.push((
                m.tok_start,
                m.tok_end,
                placeholder(&m.candidates[0].entity_key),
                None,
            ));
        }
    }
    spans.sort_by_key(|s| s.0);
    let plain: Vec<(usize, usize, String)> = spans
        .iter()
        .map(|(a, b, c, _)| (*a, *b, c.clone()))
        .collect();
    let masked = mask(toks, &plain, s.lang);
    let ann: Vec<SpanInfo> = spans
        .iter()
        .enumerate()
        .map(|(i, sp)| (sp.3, masked.span_pos[i], (sp.0, sp.1)))
        .collect();
    (masked, ann)
}
