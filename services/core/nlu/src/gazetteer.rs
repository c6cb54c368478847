//! Entity recognition by fuzzy gazetteer matching: value synonyms are stemmed per language and
//! matched against the utterance's token n-grams, tolerating inflection ("den roten Würfel"),
//! small recognition/spelling errors (edit distance) and partial names ("the EdelGold" when only
//! one value has that distinctive word). Deictic references and numbers are recognised here too.

use std::collections::{BTreeSet, HashMap};

use serde::{Deserialize, Serialize};

use crate::builtin;
use crate::lang::Lang;
use crate::spec::{CorpusSpec, NUMBER_ENTITY, REFERENCE_ENTITY};
use crate::text::{self, Tok};

/// Cache of fuzzy key lookups.
pub type KeyCache = HashMap<String, Vec<(String, f64)>>;

/// A synonym of a value, as stemmed key tokens.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Entry {
    value: String,
    entity_key: String,
    lang: Lang,
    keys: Vec<String>,
    /// References and very short names must match completely.
    full_only: bool,
}

/// The value lexicon built from a corpus spec.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Gazetteer {
    entries: Vec<Entry>,
    /// key token → entries containing it.
    index: HashMap<String, Vec<u32>>,
    /// deletion variant → key tokens (for fuzzy lookup).
    deletions: HashMap<String, Vec<String>>,
    /// key token → number of distinct values whose synonyms contain it.
    df: HashMap<String, u32>,
    /// value id → entity types it belongs to.
    value_types: HashMap<String, BTreeSet<String>>,
    /// Plain words of the templates: known words are never "corrected" into entity names
    /// ("glue" must not become "blue").
    known_words: BTreeSet<String>,
    /// Values that name a kind of thing ([`crate::EntityValue::kind`]).
    #[serde(default)]
    kinds: BTreeSet<String>,
    /// Every word of every value's names, normalised.
    #[serde(default)]
    label_words: BTreeSet<String>,
}

/// One recognised stretch of the utterance with the values it may denote (best first, all with
/// the same score when ambiguous).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mention {
    /// Token range [first, last).
    pub tok_start: usize,
    pub tok_end: usize,
    /// Character range into the original text.
    pub start: usize,
    pub end: usize,
    pub candidates: Vec<Candidate>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    pub value: String,
    /// Placeholder key (entity types joined), what the classifier sees instead of the words.
    pub entity_key: String,
    /// Match quality in (0, 1]: 1 = exact full synonym.
    pub score: f64,
}

/// Most values a name word may be shared by and still name them partially ("EdelGold": the
/// product line of three housings); a word more values share is a kind, not a name.
const MAX_SHARED_NAME: u32 = 4;

/// Cache-key prefix of compound lookups (kept apart from plain key lookups).
const COMPOUND_MARK: char = '\u{1}';
/// Shortest German word split as a compound, shortest head recognised in one.
const MIN_COMPOUND: usize = 8;
const MIN_COMPOUND_HEAD: usize = 5;
/// Match quality of a compound whose head is a name word.
const COMPOUND_SCORE: f64 = 0.8;

/// Match quality of a reference phrase relative to a named value.
const REFERENCE_SCORE: f64 = 0.6;

fn max_distance(len: usize) -> usize {
    match len {
        0..=3 => 0,
        4..=7 => 1,
        _ => 2,
    }
}

fn deletion_variants(s: &str, depth: usize, out: &mut BTreeSet<String>) {
    out.insert(s.to_string());
    if depth == 0 {
        return;
    }
    let chars: Vec<char> = s.chars().collect();
    for i in 0..chars.len() {
        let v: String = chars
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, c)| *c)
            .collect();
        if !out.contains(&v) {
            deletion_variants(&v, depth - 1, out);
        }
    }
}

/// Key of a normalised token in a language.
pub fn key(lang: Lang, norm: &str) -> String {
    text::stem(lang, norm)
}

impl Gazetteer {
    /// Builds the lexicon from all slot values (each synonym in its own language) plus the
    /// built-in reference phrases.
    pub fn build(spec: &CorpusSpec) -> Gazetteer {
        let mut value_types: HashMap<String, BTreeSet<String>> = HashMap::new();
        for intent in &spec.intents {
            for slot in &intent.slots {
                for v in &slot.values {
                    value_types
                        .entry(v.id.clone())
                        .or_default()
                        .insert(slot.entity.clone());
                }
            }
        }
        let builtin = crate::spec::BUILTIN_INTENTS
            .iter()
            .flat_map(|name| Lang::ALL.map(|lang| builtin::builtin_templates(name, lang)))
            .flatten()
            .copied();
        let known_words = crate::spec::template_words(
            spec.intents
                .iter()
                .flat_map(|i| i.templates.values().flatten())
                .map(String::as_str)
                .chain(builtin),
        );
        let kinds = spec
            .intents
            .iter()
            .flat_map(|i| &i.slots)
            .flat_map(|s| &s.values)
            .filter(|v| v.kind)
            .map(|v| v.id.clone())
            .collect();
        let label_words = spec
            .intents
            .iter()
            .flat_map(|i| &i.slots)
            .flat_map(|s| &s.values)
            .flat_map(|v| v.synonyms.values().flatten())
            .flat_map(|syn| text::tokenize(syn))
            .map(|t| t.norm)
            .collect();
        let mut g = Gazetteer {
            value_types,
            known_words,
            kinds,
            label_words,
            ..Default::default()
        };
        let mut seen: BTreeSet<(String, Lang, Vec<String>)> = BTreeSet::new();
        for intent in &spec.intents {
            for slot in &intent.slots {
                for v in &slot.values {
                    for (&lang, syns) in &v.synonyms {
                        for s in syns {
                            let keys: Vec<String> = text::tokenize(s)
                                .iter()
                                .map(|t| key(lang, &t.norm))
                                .collect();
                            if keys.is_empty() || !seen.insert((v.id.clone(), lang, keys.clone())) {
                                continue;
                            }
                            let entity_key = g.entity_key(&v.id);
                            let full_only = keys.len() == 1;
                            g.entries.push(Entry {
                                value: v.id.clone(),
                                entity_key,
                                lang,
                                keys,
                                full_only,
                            });
                        }
                    }
                }
            }
        }
        for lang in Lang::ALL {
            for (phrase, value) in builtin::reference_phrases(lang) {
                let keys: Vec<String> = text::tokenize(phrase)
                    .iter()
                    .map(|t| key(lang, &t.norm))
                    .collect();
                g.entries.push(Entry {
                    value: value.to_string(),
                    entity_key: REFERENCE_ENTITY.to_string(),
                    lang,
                    keys,
                    full_only: true,
                });
            }
        }
        let mut df_sets: HashMap<String, BTreeSet<String>> = HashMap::new();
        for (i, e) in g.entries.iter().enumerate() {
            for k in &e.keys {
                let list = g.index.entry(k.clone()).or_default();
                if list.last() != Some(&(i as u32)) {
                    list.push(i as u32);
                }
                df_sets
                    .entry(k.clone())
                    .or_default()
                    .insert(e.value.clone());
            }
        }
        g.df = df_sets
            .into_iter()
            .map(|(k, s)| (k, s.len() as u32))
            .collect();
        let keys: Vec<String> = g.index.keys().cloned().collect();
        for k in keys {
            let len = k.chars().count();
            let d = max_distance(len);
            if d == 0 || k.chars().any(|c| c.is_ascii_digit()) {
                continue;
            }
            let mut vars = BTreeSet::new();
            deletion_variants(&k, d, &mut vars);
            for v in vars {
                g.deletions.entry(v).or_default().push(k.clone());
            }
        }
        g
    }

    /// Entity types of a value joined with '|' (the classifier's placeholder key).
    pub fn entity_key(&self, value: &str) -> String {
        match self.value_types.get(value) {
            Some(t) => t.iter().cloned().collect::<Vec<_>>().join("|"),
            None => String::new(),
        }
    }

    /// Entity types a value belongs to.
    pub fn entity_types(&self, value: &str) -> Vec<String> {
        self.value_types
            .get(value)
            .map(|t| t.iter().cloned().collect())
            .unwrap_or_default()
    }

    /// Whether a matched word may carry a partial name: a word of one value's names ("SilverLine"),
    /// or a long word a few values share ("EdelGold" → A+, B- or B+, an ambiguous mention); never a
    /// word of the templates' own phrasing ("my", "the"); "housing" alone names no value.
    fn is_distinctive(&self, key: &str, norm: &str) -> bool {
        if self.known_words.contains(norm) {
            return false;
        }
        match self.df.get(key).copied().unwrap_or(0) {
            1 => key.chars().count() >= 2,
            2..=MAX_SHARED_NAME => key.chars().count() >= 5,
            _ => false,
        }
    }

    /// Key tokens similar to `k` (including itself) with their match quality.
    fn similar_keys(&self, k: &str) -> Vec<(String, f64)> {
        let mut out: Vec<(String, f64)> = vec![];
        if self.index.contains_key(k) {
            out.push((k.to_string(), 1.0));
        }
        let len = k.chars().count();
        let d = max_distance(len);
        if d == 0 || k.chars().any(|c| c.is_ascii_digit()) {
            return out;
        }
        let mut vars = BTreeSet::new();
        deletion_variants(k, d, &mut vars);
        for v in vars {
            if let Some(keys) = self.deletions.get(&v) {
                for cand in keys {
                    if out.iter().any(|(c, _)| c == cand) {
                        continue;
                    }
                    let dist = strsim::osa_distance(k, cand);
                    let allowed = max_distance(len.max(cand.chars().count())).min(d);
                    if dist > 0 && dist <= allowed {
                        out.push((cand.clone(), 1.0 - 0.2 * dist as f64));
                    }
                }
            }
        }
        out
    }

    /// German compounds ending in a known name word ("Edelstahlarmband" → "Stahlarmband"):
    /// the head of a compound names the thing, the rest only qualifies it.
    fn compound_keys(&self, k: &str) -> Vec<(String, f64)> {
        let n = k.chars().count();
        if n < MIN_COMPOUND || k.chars().any(|c| c.is_ascii_digit()) {
            return vec![];
        }
        let mut out: Vec<(String, f64)> = self
            .index
            .keys()
            .filter(|c| {
                let cn = c.chars().count();
                cn >= MIN_COMPOUND_HEAD && cn + 3 <= n && k.ends_with(c.as_str())
            })
            .map(|c| (c.clone(), COMPOUND_SCORE))
            .collect();
        // The longest head is the most specific name ("Stahlarmband", not "Armband").
        let longest = out
            .iter()
            .map(|(c, _)| c.chars().count())
            .max()
            .unwrap_or(0);
        out.retain(|(c, _)| c.chars().count() == longest);
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }

    /// Whether a normalised word is part of some value's name.
    pub fn is_label_word(&self, norm: &str) -> bool {
        self.label_words.contains(norm)
    }

    /// Whether a value names a kind of thing rather than one thing.
    pub fn is_kind(&self, value: &str) -> bool {
        self.kinds.contains(value)
    }

    /// Finds the mentions in a tokenised utterance: references, values and numbers, without
    /// overlaps (longer and better matches win).
    pub fn find(&self, toks: &[Tok]) -> Vec<Mention> {
        self.find_cached(toks, None)
    }

    /// [`Gazetteer::find`] with a cache of fuzzy key lookups (training sees few distinct words).
    pub fn find_cached(&self, toks: &[Tok], mut cache: Option<&mut KeyCache>) -> Vec<Mention> {
        let n = toks.len();
        // Per token and language: matching keys with quality.
        let mut matches: Vec<[Vec<(String, f64)>; 2]> = Vec::with_capacity(n);
        for t in toks {
            let mut lookup = |k: String| -> Vec<(String, f64)> {
                match cache.as_deref_mut() {
                    Some(c) => c
                        .entry(k)
                        .or_insert_with_key(|k| self.similar_keys(k))
                        .clone(),
                    None => self.similar_keys(&k),
                }
            };
            let known = self.known_words.contains(&t.norm);
            let mut en = lookup(key(Lang::En, &t.norm));
            let de_key = key(Lang::De, &t.norm);
            let mut de = lookup(de_key.clone());
            if !known && de.iter().all(|(_, q)| *q < 1.0) {
                let compounds = match cache.as_deref_mut() {
                    Some(c) => c
                        .entry(format!("{COMPOUND_MARK}{de_key}"))
                        .or_insert_with(|| self.compound_keys(&de_key))
                        .clone(),
                    None => self.compound_keys(&de_key),
                };
                for (k, q) in compounds {
                    if !de.iter().any(|(c, _)| *c == k) {
                        de.push((k, q));
                    }
                }
            }
            if known {
                en.retain(|(_, q)| *q >= 1.0);
                de.retain(|(_, q)| *q >= 1.0);
            }
            matches.push([en, de]);
        }
        let li = |l: Lang| if l == Lang::En { 0 } else { 1 };
        let q = |i: usize, lang: Lang, k: &str| -> f64 {
            matches[i][li(lang)]
                .iter()
                .filter(|(c, _)| c == k)
                .map(|(_, q)| *q)
                .fold(0.0, f64::max)
        };

        // Candidate entries: those containing a key any token matches.
        let mut touched: BTreeSet<u32> = BTreeSet::new();
        for m in &matches {
            for lm in m {
                for (k, _) in lm {
                    if let Some(list) = self.index.get(k) {
                        touched.extend(list.iter().copied());
                    }
                }
            }
        }

        struct Cand {
            s: usize,
            e: usize,
            value: String,
            entity_key: String,
            score: f64,
        }
        let mut cands: Vec<Cand> = vec![];
        for &ei in &touched {
            let entry = &self.entries[ei as usize];
            let m = entry.keys.len();
            for a in 0..n {
                // Align input tokens a.. to entry keys in order (a subsequence of the keys).
                let mut j = 0;
                let mut b = a;
                let mut total = 0.0;
                let mut distinctive = false;
                let mut first_key = None;
                while b < n && j < m {
                    let found = (j..m)
                        .map(|jj| (jj, q(b, entry.lang, &entry.keys[jj])))
                        .find(|(_, qq)| *qq > 0.0);
                    match found {
                        Some((jj, qq)) => {
                            if first_key.is_none() {
                                first_key = Some(jj);
                            }
                            if entry.full_only && (jj != j) {
                                break;
                            }
                            total += qq;
                            if self.is_distinctive(&entry.keys[jj], &toks[b].norm) {
                                distinctive = true;
                            }
                            j = jj + 1;
                            b += 1;
                        }
                        None => break,
                    }
                }
                if b == a {
                    continue;
                }
                let len = b - a;
                let full = len == m;
                if entry.full_only && !full {
                    continue;
                }
                if !full && !distinctive {
                    continue;
                }
                // A partial name must be spelt right: a misheard word that resembles part of
                // a long name ("stick" ~ "Stück" of "graues Stück") is no mention.
                if !full && total < len as f64 - 1e-9 {
                    continue;
                }
                let mut score = total / m as f64;
                if !full {
                    // Partial names are plausible but weaker than complete ones.
                    score = score.max(0.5) * 0.9;
                }
                if score < 0.45 {
                    continue;
                }
                if entry.entity_key == REFERENCE_ENTITY {
                    if !builtin::is_reference_use(toks, a) {
                        continue;
                    }
                    // A named value beats a pronoun when both could fill a slot.
                    score *= REFERENCE_SCORE;
                }
                cands.push(Cand {
                    s: a,
                    e: b,
                    value: entry.value.clone(),
                    entity_key: entry.entity_key.clone(),
                    score,
                });
            }
        }
        // Numbers on their own tokens.
        for (i, t) in toks.iter().enumerate() {
            if let Some(v) = text::number_value(&t.norm) {
                cands.push(Cand {
                    s: i,
                    e: i + 1,
                    value: v.to_string(),
                    entity_key: NUMBER_ENTITY.to_string(),
                    score: 0.7,
                });
            }
        }

        // Greedy selection: more covered tokens × quality first.
        cands.sort_by(|x, y| {
            let kx = (x.e - x.s) as f64 * x.score;
            let ky = (y.e - y.s) as f64 * y.score;
            ky.partial_cmp(&kx)
                .unwrap()
                .then(y.score.partial_cmp(&x.score).unwrap())
                .then(x.s.cmp(&y.s))
                .then(x.value.cmp(&y.value))
        });
        let mut taken = vec![false; n];
        let mut out: Vec<Mention> = vec![];
        let mut i = 0;
        while i < cands.len() {
            let c = &cands[i];
            if (c.s..c.e).any(|t| taken[t]) {
                i += 1;
                continue;
            }
            // Gather equally good alternatives for the same span.
            let mut m = Mention {
                tok_start: c.s,
                tok_end: c.e,
                start: toks[c.s].start,
                end: toks[c.e - 1].end,
                candidates: vec![],
            };
            for d in &cands[i..] {
                if d.s == c.s
                    && d.e == c.e
                    && (d.score - c.score).abs() < 1e-9
                    && !m.candidates.iter().any(|x| x.value == d.value)
                {
                    m.candidates.push(Candidate {
                        value: d.value.clone(),
                        entity_key: d.entity_key.clone(),
                        score: d.score,
                    });
                }
            }
            taken[c.s..c.e].iter_mut().for_each(|t| *t = true);
            out.push(m);
            i += 1;
        }
        out.sort_by_key(|m| m.tok_start);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{EntityValue, IntentSpec, SlotSpec};
    use std::collections::BTreeMap;

    fn value(id: &str, en: &[&str], de: &[&str]) -> EntityValue {
        let mut synonyms = BTreeMap::new();
        synonyms.insert(Lang::En, en.iter().map(|s| s.to_string()).collect());
        synonyms.insert(Lang::De, de.iter().map(|s| s.to_string()).collect());
        EntityValue {
            id: id.into(),
            synonyms,
            ..Default::default()
        }
    }

    fn gazetteer() -> Gazetteer {
        let mut templates = BTreeMap::new();
        templates.insert(Lang::En, vec!["bring me {object}".to_string()]);
        templates.insert(Lang::De, vec!["bring mir {object}".to_string()]);
        Gazetteer::build(&CorpusSpec {
            intents: vec![IntentSpec {
                name: "bring_object".into(),
                templates,
                slots: vec![SlotSpec {
                    name: "object".into(),
                    entity: "thing".into(),
                    values: vec![
                        value("start_piece", &["grey start piece"], &["graues Stück"]),
                        value("band", &["band"], &["Armband"]),
                        value("steel_band", &["steel band"], &["Stahlarmband"]),
                    ],
                    references: true,
                }],
            }],
            seed: None,
        })
    }

    fn values(g: &Gazetteer, text: &str) -> Vec<String> {
        g.find(&text::tokenize(text))
            .into_iter()
            .map(|m| m.candidates[0].value.clone())
            .collect()
    }

    #[test]
    fn a_misspelt_word_is_no_partial_name() {
        let g = gazetteer();
        // "stick" is one edit from "Stück", but only part of "graues Stück".
        assert!(values(&g, "stick it").iter().all(|v| v != "start_piece"));
        // Spelt right, the distinctive word alone still names it.
        assert_eq!(values(&g, "das Stück"), ["start_piece"]);
    }

    #[test]
    fn a_compound_is_recognised_by_its_longest_head() {
        let g = gazetteer();
        assert_eq!(values(&g, "ein Edelstahlarmband"), ["steel_band"]);
        assert_eq!(values(&g, "ein Lederarmband"), ["band"]);
        // Short words are no compounds.
        assert!(values(&g, "Arm").is_empty());
    }
}
