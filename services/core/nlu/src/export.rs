//! Training-data exports for external NLU and speech systems (thesis §5.1.3–5.1.4), from the
//! same templates and values the embedded engine trains on:
//! - Rasa 3.x `nlu.yml` (annotated examples, lookup tables, synonyms),
//! - Nuance/Cerence Mix TRSX (ontology, dictionaries, annotated samples),
//! - a JSGF grammar for grammar-constrained speech recognition (pocketsphinx).

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

use crate::builtin;
use crate::generate::{self, GenerateOptions, Sample};
use crate::lang::Lang;
use crate::spec::{CorpusSpec, SpecError, NUMBER_ENTITY};
use crate::template::{self, Element, Sequence};
use crate::text;

fn samples_for(
    spec: &CorpusSpec,
    lang: Option<Lang>,
    opts: &GenerateOptions,
) -> Result<Vec<Sample>, SpecError> {
    Ok(generate::generate(spec, opts)?
        .into_iter()
        .filter(|s| lang.is_none() || lang == Some(s.lang))
        .collect())
}

/// Characters that would break an annotated Rasa example.
fn rasa_clean(s: &str) -> String {
    s.chars()
        .map(|c| {
            if matches!(c, '[' | ']' | '{' | '}' | '(' | ')' | '\n' | '\r') {
                ' '
            } else {
                c
            }
        })
        .collect()
}

/// Entity types with all synonyms (per value) in the spec, for lookups and dictionaries.
fn entity_values(
    spec: &CorpusSpec,
    lang: Option<Lang>,
) -> BTreeMap<String, BTreeMap<String, BTreeSet<String>>> {
    let mut out: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for i in &spec.intents {
        for s in &i.slots {
            let e = out.entry(s.entity.clone()).or_default();
            for v in &s.values {
                let syns = e.entry(v.id.clone()).or_default();
                for (l, list) in &v.synonyms {
                    if lang.is_none() || lang == Some(*l) {
                        syns.extend(list.iter().filter(|x| !x.trim().is_empty()).cloned());
                    }
                }
            }
        }
    }
    out
}

/// A YAML scalar for a name: plain when safe, else a JSON-quoted string (valid YAML).
fn yaml_str(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '@'))
        && !s.starts_with(['-', '@', '.'])
        && !matches!(
            s,
            "true" | "false" | "null" | "yes" | "no" | "on" | "off" | "~"
        )
        && s.parse::<f64>().is_err();
    if plain {
        s.to_string()
    } else {
        serde_json::to_string(s).unwrap_or_default()
    }
}

/// Rasa 3.x training data (`version: "3.1"`). `lang` = None exports both languages.
pub fn rasa(
    spec: &CorpusSpec,
    lang: Option<Lang>,
    opts: &GenerateOptions,
) -> Result<String, SpecError> {
    let samples = samples_for(spec, lang, opts)?;
    let mut by_intent: BTreeMap<&str, Vec<String>> = BTreeMap::new();
    let mut order: Vec<&str> = vec![];
    for s in &samples {
        if !by_intent.contains_key(s.intent.as_str()) {
            order.push(&s.intent);
        }
        let chars: Vec<char> = s.text.chars().collect();
        let mut line = String::new();
        let mut pos = 0;
        for a in &s.entities {
            line.push_str(&rasa_clean(&chars[pos..a.start].iter().collect::<String>()));
            let surface: String = chars[a.start..a.end].iter().collect();
            let meta = serde_json::json!({ "entity": a.entity, "role": a.slot, "value": a.value });
            let _ = write!(line, "[{}]{}", rasa_clean(&surface), meta);
            pos = a.end;
        }
        line.push_str(&rasa_clean(&chars[pos..].iter().collect::<String>()));
        let list = by_intent.entry(&s.intent).or_default();
        if !list.contains(&line) {
            list.push(line);
        }
    }
    let mut out = String::from("version: \"3.1\"\nnlu:\n");
    for intent in order {
        let _ = writeln!(out, "- intent: {}\n  examples: |", yaml_str(intent));
        for l in &by_intent[intent] {
            let _ = writeln!(out, "    - {}", l.trim());
        }
    }
    let values = entity_values(spec, lang);
    for (entity, vals) in &values {
        if entity == NUMBER_ENTITY {
            continue;
        }
        let _ = writeln!(out, "- lookup: {}\n  examples: |", yaml_str(entity));
        let all: BTreeSet<String> = vals
            .values()
            .flatten()
            .map(|s| rasa_clean(s).trim().to_string())
            .collect();
        for s in all {
            let _ = writeln!(out, "    - {s}");
        }
    }
    let mut seen = BTreeSet::new();
    for vals in values.values() {
        for (id, syns) in vals {
            if !seen.insert(id.clone()) {
                continue;
            }
            let _ = writeln!(out, "- synonym: {}\n  examples: |", yaml_str(id));
            for s in syns {
                let _ = writeln!(out, "    - {}", rasa_clean(s).trim());
            }
        }
    }
    Ok(out)
}

/// Escapes text for XML content and attribute values.
pub fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// Cerence (Nuance) Mix TRSX project for one language: intents linked to the concepts (entity
/// types) of their slots, dictionaries of literal → value, and annotated samples.
pub fn trsx(spec: &CorpusSpec, lang: Lang, opts: &GenerateOptions) -> Result<String, SpecError> {
    let samples = samples_for(spec, Some(lang), opts)?;
    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        out,
        "<project xmlns:nuance=\"https://developer.nuance.com/mix/nlu/trsx\" xml:lang=\"{}\" nuance:version=\"2.6\">",
        lang.locale()
    );
    let _ = writeln!(
        out,
        "  <ontology base=\"http://localhost:8080/resources/ontology-1.0.xml\">\n    <intents>"
    );
    let mut intents: Vec<(String, BTreeSet<String>)> = spec
        .intents
        .iter()
        .map(|i| {
            (
                i.name.clone(),
                i.slots.iter().map(|s| s.entity.clone()).collect(),
            )
        })
        .collect();
    for b in ["affirm", "deny", "cancel"] {
        intents.push((b.to_string(), BTreeSet::new()));
    }
    for (name, concepts) in &intents {
        let _ = writeln!(out, "      <intent name=\"{}\">", xml_escape(name));
        if !concepts.is_empty() {
            let _ = writeln!(out, "        <links>");
            for c in concepts {
                let _ = writeln!(out, "          <link conceptref=\"{}\"/>", xml_escape(c));
            }
            let _ = writeln!(out, "        </links>");
        }
        let _ = writeln!(out, "      </intent>");
    }
    let _ = writeln!(out, "    </intents>\n    <concepts>");
    let values = entity_values(spec, Some(lang));
    let mut concepts: BTreeSet<String> = values.keys().cloned().collect();
    concepts.extend(
        samples
            .iter()
            .flat_map(|s| s.entities.iter().map(|a| a.entity.clone())),
    );
    for c in &concepts {
        let _ = writeln!(out, "      <concept name=\"{}\"/>", xml_escape(c));
    }
    let _ = writeln!(out, "    </concepts>\n  </ontology>\n  <dictionaries>");
    for (entity, vals) in &values {
        if vals.is_empty() {
            continue;
        }
        let _ = writeln!(
            out,
            "    <dictionary conceptref=\"{}\">",
            xml_escape(entity)
        );
        for (id, syns) in vals {
            for s in syns {
                let _ = writeln!(
                    out,
                    "      <entry literal=\"{}\" value=\"{}\"/>",
                    xml_escape(s),
                    xml_escape(id)
                );
            }
        }
        let _ = writeln!(out, "    </dictionary>");
    }
    let _ = writeln!(out, "  </dictionaries>\n  <samples>");
    let mut seen = BTreeSet::new();
    for s in samples.iter().filter(|s| s.intent != "none") {
        let chars: Vec<char> = s.text.chars().collect();
        let mut body = String::new();
        let mut pos = 0;
        for a in &s.entities {
            body.push_str(&xml_escape(&chars[pos..a.start].iter().collect::<String>()));
            let surface: String = chars[a.start..a.end].iter().collect();
            let _ = write!(
                body,
                "<annotation conceptref=\"{}\">{}</annotation>",
                xml_escape(&a.entity),
                xml_escape(&surface)
            );
            pos = a.end;
        }
        body.push_str(&xml_escape(&chars[pos..].iter().collect::<String>()));
        if seen.insert((s.intent.clone(), body.clone())) {
            let _ = writeln!(
                out,
                "    <sample intentref=\"{}\" count=\"1\">{}</sample>",
                xml_escape(&s.intent),
                body
            );
        }
    }
    let _ = writeln!(out, "  </samples>\n</project>");
    Ok(out)
}

/// Lowercased JSGF tokens for a phrase: grade signs spoken ("B-" → "b minus", "B+" → "b plus"),
/// everything JSGF cannot hold in a token becomes a break.
pub fn jsgf_tokens(phrase: &str) -> Vec<String> {
    let mut out = vec![];
    for t in text::tokenize(&phrase.to_lowercase()) {
        let raw = text::slice_chars(&phrase.to_lowercase(), t.start, t.end);
        let (word, suffix) = if let Some(w) = raw.strip_suffix('+') {
            (w.to_string(), Some("plus"))
        } else if let Some(w) = raw.strip_suffix('-') {
            (w.to_string(), Some("minus"))
        } else {
            (raw, None)
        };
        let clean: String = word
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '\'' {
                    c
                } else {
                    ' '
                }
            })
            .collect();
        out.extend(clean.split_whitespace().map(|s| s.to_string()));
        if let Some(s) = suffix {
            out.push(s.to_string());
        }
    }
    out
}

fn jsgf_seq(seq: &Sequence, intent: &str) -> String {
    let mut parts: Vec<String> = vec![];
    for e in seq {
        match e {
            Element::Word(w) => parts.extend(jsgf_tokens(w)),
            Element::Slot(s) => parts.push(format!("<{}>", slot_rule(intent, s))),
            Element::Optional(a) => parts.push(format!("[{}]", jsgf_alts(a, intent))),
            Element::Alternatives(a) => parts.push(format!("({})", jsgf_alts(a, intent))),
        }
    }
    if parts.is_empty() {
        "<NULL>".to_string()
    } else {
        parts.join(" ")
    }
}

fn jsgf_alts(alts: &[Sequence], intent: &str) -> String {
    alts.iter()
        .map(|s| jsgf_seq(s, intent))
        .collect::<Vec<_>>()
        .join(" | ")
}

fn rule_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn slot_rule(intent: &str, slot: &str) -> String {
    format!("{}__{}", rule_name(intent), rule_name(slot))
}

/// A JSGF grammar for one language: `public <command>` = one alternative per intent (built-in
/// affirm/deny/cancel included), one rule per intent from its templates, one rule per slot
/// listing its values' synonyms (numbers as spoken words one…twenty).
pub fn jsgf(spec: &CorpusSpec, lang: Lang) -> Result<String, SpecError> {
    let checked = spec.check()?;
    let mut out = String::from("#JSGF V1.0;\n\ngrammar skillmesh;\n\n");
    let mut rules: Vec<String> = vec![];
    let mut body = String::new();
    for (ii, intent) in spec.intents.iter().enumerate() {
        let Some(templates) = checked.templates[ii].get(&lang).filter(|t| !t.is_empty()) else {
            continue;
        };
        let alts: Vec<String> = templates
            .iter()
            .map(|t| jsgf_alts(t.alternatives(), &intent.name))
            .collect();
        let r = rule_name(&intent.name);
        let _ = writeln!(body, "<{r}> = ({});", alts.join(") | ("));
        rules.push(r);
        for slot in &intent.slots {
            let mut phrases: BTreeSet<String> = BTreeSet::new();
            if slot.entity == NUMBER_ENTITY && slot.values.is_empty() {
                for n in 1..=20 {
                    phrases.insert(text::number_word(lang, n).to_string());
                }
            }
            for v in &slot.values {
                for s in v.synonyms_for(lang) {
                    let t = jsgf_tokens(s);
                    if !t.is_empty() {
                        phrases.insert(t.join(" "));
                    }
                }
            }
            if slot.references {
                for r in builtin::generated_references(lang) {
                    phrases.insert(jsgf_tokens(r).join(" "));
                }
            }
            let alts = if phrases.is_empty() {
                "<VOID>".to_string()
            } else {
                phrases.into_iter().collect::<Vec<_>>().join(" | ")
            };
            let _ = writeln!(
                body,
                "<{}> = {};",
                slot_rule(&intent.name, &slot.name),
                alts
            );
        }
    }
    for b in ["affirm", "deny", "cancel"] {
        let alts: Vec<String> = builtin::builtin_templates(b, lang)
            .iter()
            .filter_map(|s| template::parse(s).ok())
            .map(|t| jsgf_alts(t.alternatives(), b))
            .collect();
        let _ = writeln!(body, "<{b}> = ({});", alts.join(") | ("));
        rules.push(b.to_string());
    }
    let cmd: Vec<String> = rules.iter().map(|r| format!("<{r}>")).collect();
    let _ = writeln!(out, "public <command> = {};\n", cmd.join(" | "));
    out.push_str(&body);
    Ok(out)
}
