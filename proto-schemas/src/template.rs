//! Sentence templates (Rhasspy/Padatious style) for the annotated example sentences that task
//! models carry (thesis §5.1.2): one template stands for many sentences, with placeholders
//! where the task's parameters go.
//!
//! Syntax:
//! - plain words, separated by whitespace (`bring me`; any characters except `[]()|{}`),
//! - `{slot}` — a placeholder for a task parameter (`[A-Za-z_][A-Za-z0-9_]*`),
//! - `[optional words]` — may be left out; `[a|b]` = `a`, `b` or nothing,
//! - `(alt one|alt two)` — exactly one of the alternatives,
//! - `a|b` at the top level — alternatives for the whole template,
//! - groups nest: `[please] (bring|(fetch|get) me) [the] {object}`.
//!
//! This module's API is used by the task-model crate to validate templates; keep it stable.

use std::fmt;

use serde::{Deserialize, Serialize};

/// Hard cap for [`Template::expand`]: a template that expands into more sentences than this is
/// almost certainly a mistake, and the generator samples instead.
pub const MAX_EXPANSIONS: usize = 100_000;

/// A parsed template.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Template {
    source: String,
    /// Top-level alternatives (usually exactly one sequence).
    root: Vec<Sequence>,
}

/// A sequence of template elements.
pub type Sequence = Vec<Element>;

/// One element of a template.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Element {
    /// A literal word.
    Word(String),
    /// `{name}` — a slot placeholder.
    Slot(String),
    /// `[...]` — the alternatives or nothing.
    Optional(Vec<Sequence>),
    /// `(...)` — exactly one of the alternatives.
    Alternatives(Vec<Sequence>),
}

/// One concrete shape of a template: words and slot placeholders.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Token {
    Word(String),
    Slot(String),
}

/// One expansion of a template (no optional/alternative left).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Expansion {
    pub tokens: Vec<Token>,
}

impl Expansion {
    /// Renders the expansion, replacing every slot by what `fill` returns for its name.
    pub fn render(&self, mut fill: impl FnMut(&str) -> String) -> String {
        let mut out = String::new();
        for t in &self.tokens {
            let piece = match t {
                Token::Word(w) => w.clone(),
                Token::Slot(s) => fill(s),
            };
            if piece.is_empty() {
                continue;
            }
            if !out.is_empty() {
                out.push(' ');
            }
            out.push_str(&piece);
        }
        out
    }

    /// Slot names in this expansion, in order (with repetitions).
    pub fn slots(&self) -> Vec<&str> {
        self.tokens
            .iter()
            .filter_map(|t| match t {
                Token::Slot(s) => Some(s.as_str()),
                Token::Word(_) => None,
            })
            .collect()
    }
}

impl fmt::Display for Expansion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(|s| format!("{{{s}}}")))
    }
}

/// What is wrong with a template.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TemplateErrorKind {
    #[error("'{0}' is never closed")]
    Unclosed(char),
    #[error("'{found}' closes nothing")]
    UnexpectedClose { found: char },
    #[error("'{found}' does not match '{open}' opened at column {open_column}")]
    MismatchedClose {
        open: char,
        open_column: usize,
        found: char,
    },
    #[error("empty slot name in '{{}}'")]
    EmptySlotName,
    #[error(
        "invalid slot name '{0}' (expected letters, digits and '_', not starting with a digit)"
    )]
    InvalidSlotName(String),
    #[error("unexpected '{0}' inside a slot name")]
    BadCharInSlot(char),
    #[error("empty alternative in '{0}' group (use [..] for optional words)")]
    EmptyAlternative(char),
    #[error("empty template")]
    Empty,
}

/// A template syntax error; `column` is 1-based and counts characters.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("template column {column}: {kind}")]
pub struct TemplateError {
    pub column: usize,
    pub kind: TemplateErrorKind,
}

/// Parses a template. Errors name the column (1-based, in characters) and the problem.
pub fn parse(src: &str) -> Result<Template, TemplateError> {
    let chars: Vec<char> = src.chars().collect();
    let mut p = Parser {
        chars: &chars,
        pos: 0,
    };
    let root = p.alternatives(None)?;
    if root.iter().all(|s| s.is_empty()) {
        return Err(TemplateError {
            column: 1,
            kind: TemplateErrorKind::Empty,
        });
    }
    if root.iter().any(|s| s.is_empty()) {
        // `a|` at the top level: an empty alternative for the whole sentence.
        let col = top_level_pipe_column(&chars).unwrap_or(1);
        return Err(TemplateError {
            column: col,
            kind: TemplateErrorKind::EmptyAlternative('|'),
        });
    }
    Ok(Template {
        source: src.to_string(),
        root,
    })
}

fn top_level_pipe_column(chars: &[char]) -> Option<usize> {
    let mut depth = 0i32;
    for (i, c) in chars.iter().enumerate() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            '|' if depth == 0 => return Some(i + 1),
            _ => {}
        }
    }
    None
}

struct Parser<'a> {
    chars: &'a [char],
    pos: usize,
}

impl Parser<'_> {
    fn err(&self, column0: usize, kind: TemplateErrorKind) -> TemplateError {
        TemplateError {
            column: column0 + 1,
            kind,
        }
    }

    /// Parses `seq (| seq)*` until the closing char of `open` (or end of input at top level).
    /// `open` = (opening char, its 0-based position).
    fn alternatives(
        &mut self,
        open: Option<(char, usize)>,
    ) -> Result<Vec<Sequence>, TemplateError> {
        let mut alts = vec![];
        let mut cur: Sequence = vec![];
        let mut word = String::new();
        let flush = |word: &mut String, cur: &mut Sequence| {
            if !word.is_empty() {
                cur.push(Element::Word(std::mem::take(word)));
            }
        };
        while self.pos < self.chars.len() {
            let c = self.chars[self.pos];
            let here = self.pos;
            match c {
                c if c.is_whitespace() => {
                    flush(&mut word, &mut cur);
                    self.pos += 1;
                }
                '[' | '(' => {
                    flush(&mut word, &mut cur);
                    self.pos += 1;
                    let inner = self.alternatives(Some((c, here)))?;
                    if c == '(' {
                        if inner.iter().any(|s| s.is_empty()) {
                            return Err(self.err(here, TemplateErrorKind::EmptyAlternative('(')));
                        }
                        cur.push(Element::Alternatives(inner));
                    } else {
                        if inner.iter().all(|s| s.is_empty()) {
                            return Err(self.err(here, TemplateErrorKind::EmptyAlternative('[')));
                        }
                        let inner: Vec<Sequence> =
                            inner.into_iter().filter(|s| !s.is_empty()).collect();
                        cur.push(Element::Optional(inner));
                    }
                }
                '{' => {
                    flush(&mut word, &mut cur);
                    let name = self.slot(here)?;
                    cur.push(Element::Slot(name));
                }
                '|' => {
                    flush(&mut word, &mut cur);
                    alts.push(std::mem::take(&mut cur));
                    self.pos += 1;
                }
                ')' | ']' | '}' => {
                    flush(&mut word, &mut cur);
                    match open {
                        None => {
                            return Err(
                                self.err(here, TemplateErrorKind::UnexpectedClose { found: c })
                            )
                        }
                        Some((o, ocol)) => {
                            let expected = if o == '(' { ')' } else { ']' };
                            if c != expected {
                                return Err(self.err(
                                    here,
                                    TemplateErrorKind::MismatchedClose {
                                        open: o,
                                        open_column: ocol + 1,
                                        found: c,
                                    },
                                ));
                            }
                            self.pos += 1;
                            alts.push(cur);
                            return Ok(alts);
                        }
                    }
                }
                _ => {
                    word.push(c);
                    self.pos += 1;
                }
            }
        }
        flush(&mut word, &mut cur);
        if let Some((o, ocol)) = open {
            return Err(self.err(ocol, TemplateErrorKind::Unclosed(o)));
        }
        alts.push(cur);
        Ok(alts)
    }

    /// Parses `{name}` starting at the `{`.
    fn slot(&mut self, open: usize) -> Result<String, TemplateError> {
        self.pos += 1;
        let mut name = String::new();
        let mut name_start = None;
        while self.pos < self.chars.len() {
            let c = self.chars[self.pos];
            match c {
                '}' => {
                    self.pos += 1;
                    let name = name.trim().to_string();
                    if name.is_empty() {
                        return Err(self.err(open, TemplateErrorKind::EmptySlotName));
                    }
                    let valid = name
                        .chars()
                        .next()
                        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
                        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                    if !valid {
                        return Err(self.err(
                            name_start.unwrap_or(open),
                            TemplateErrorKind::InvalidSlotName(name),
                        ));
                    }
                    return Ok(name);
                }
                '{' | '[' | ']' | '(' | ')' | '|' => {
                    return Err(self.err(self.pos, TemplateErrorKind::BadCharInSlot(c)));
                }
                _ => {
                    if name_start.is_none() && !c.is_whitespace() {
                        name_start = Some(self.pos);
                    }
                    name.push(c);
                    self.pos += 1;
                }
            }
        }
        Err(self.err(open, TemplateErrorKind::Unclosed('{')))
    }
}

impl Template {
    /// The source text the template was parsed from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The parsed structure (top-level alternatives).
    pub fn alternatives(&self) -> &[Sequence] {
        &self.root
    }

    /// Slot names in order of first appearance, each once.
    pub fn slots(&self) -> Vec<String> {
        let mut out: Vec<String> = vec![];
        fn walk(seqs: &[Sequence], out: &mut Vec<String>) {
            for seq in seqs {
                for e in seq {
                    match e {
                        Element::Slot(s) => {
                            if !out.contains(s) {
                                out.push(s.clone());
                            }
                        }
                        Element::Optional(a) | Element::Alternatives(a) => walk(a, out),
                        Element::Word(_) => {}
                    }
                }
            }
        }
        walk(&self.root, &mut out);
        out
    }

    /// Every literal word of the template, in every alternative, in order of first
    /// appearance, each once (without expanding).
    pub fn words(&self) -> Vec<&str> {
        fn walk<'a>(seqs: &'a [Sequence], out: &mut Vec<&'a str>) {
            for seq in seqs {
                for e in seq {
                    match e {
                        Element::Word(w) => {
                            if !out.contains(&w.as_str()) {
                                out.push(w);
                            }
                        }
                        Element::Optional(a) | Element::Alternatives(a) => walk(a, out),
                        Element::Slot(_) => {}
                    }
                }
            }
        }
        let mut out = vec![];
        walk(&self.root, &mut out);
        out
    }

    /// Number of distinct expansions (saturating), without expanding.
    pub fn expansion_count(&self) -> u128 {
        fn seq(s: &Sequence) -> u128 {
            s.iter().fold(1u128, |acc, e| acc.saturating_mul(elem(e)))
        }
        fn elem(e: &Element) -> u128 {
            match e {
                Element::Word(_) | Element::Slot(_) => 1,
                Element::Optional(a) => alts(a).saturating_add(1),
                Element::Alternatives(a) => alts(a),
            }
        }
        fn alts(a: &[Sequence]) -> u128 {
            a.iter().fold(0u128, |acc, s| acc.saturating_add(seq(s)))
        }
        alts(&self.root)
    }

    /// All expansions, in a deterministic order, at most [`MAX_EXPANSIONS`] (the rest is cut;
    /// use [`Template::sample`] for huge templates).
    pub fn expand(&self) -> Vec<Expansion> {
        self.expand_limited(MAX_EXPANSIONS)
    }

    /// All expansions, at most `limit`.
    pub fn expand_limited(&self, limit: usize) -> Vec<Expansion> {
        let mut out = vec![];
        for s in &self.root {
            for toks in expand_seq(s, limit.saturating_sub(out.len())) {
                out.push(Expansion { tokens: toks });
                if out.len() >= limit {
                    return out;
                }
            }
        }
        out
    }

    /// One expansion drawn uniformly-ish from the template: `pick(n)` must return a number in
    /// `0..n` (the caller's seeded RNG), keeping generation deterministic.
    pub fn sample(&self, pick: &mut impl FnMut(usize) -> usize) -> Expansion {
        let mut tokens = vec![];
        let i = pick(self.root.len()).min(self.root.len() - 1);
        sample_seq(&self.root[i], pick, &mut tokens);
        Expansion { tokens }
    }
}

fn expand_seq(seq: &Sequence, limit: usize) -> Vec<Vec<Token>> {
    let mut acc: Vec<Vec<Token>> = vec![vec![]];
    for e in seq {
        let options: Vec<Vec<Token>> = match e {
            Element::Word(w) => vec![vec![Token::Word(w.clone())]],
            Element::Slot(s) => vec![vec![Token::Slot(s.clone())]],
            Element::Optional(a) => {
                let mut o = vec![vec![]];
                for s in a {
                    o.extend(expand_seq(s, limit));
                }
                o
            }
            Element::Alternatives(a) => a.iter().flat_map(|s| expand_seq(s, limit)).collect(),
        };
        let mut next = Vec::with_capacity(acc.len() * options.len());
        'outer: for prefix in &acc {
            for o in &options {
                let mut v = prefix.clone();
                v.extend(o.iter().cloned());
                next.push(v);
                if next.len() >= limit.max(1) {
                    break 'outer;
                }
            }
        }
        acc = next;
    }
    acc
}

fn sample_seq(seq: &Sequence, pick: &mut impl FnMut(usize) -> usize, out: &mut Vec<Token>) {
    for e in seq {
        match e {
            Element::Word(w) => out.push(Token::Word(w.clone())),
            Element::Slot(s) => out.push(Token::Slot(s.clone())),
            Element::Optional(a) => {
                let i = pick(a.len() + 1).min(a.len());
                if i < a.len() {
                    sample_seq(&a[i], pick, out);
                }
            }
            Element::Alternatives(a) => {
                let i = pick(a.len()).min(a.len() - 1);
                sample_seq(&a[i], pick, out);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(t: &Template) -> Vec<String> {
        let mut v: Vec<String> = t.expand().iter().map(|e| e.to_string()).collect();
        v.sort();
        v
    }

    #[test]
    fn expands_optional_and_alternatives() {
        let t = parse("[please] (bring|fetch) me [the] {object}").unwrap();
        assert_eq!(t.slots(), vec!["object"]);
        assert_eq!(t.expansion_count(), 8);
        let v = texts(&t);
        assert_eq!(v.len(), 8);
        assert!(v.contains(&"please fetch me the {object}".to_string()));
        assert!(v.contains(&"bring me {object}".to_string()));
    }

    #[test]
    fn nesting_and_top_level_alternatives() {
        let t = parse("(glue {part} (to|onto) {target}|attach {part} [to|on] {target})").unwrap();
        assert_eq!(t.slots(), vec!["part", "target"]);
        assert_eq!(t.expansion_count(), 5);
        let t2 = parse("hi | hello there").unwrap();
        assert_eq!(texts(&t2), vec!["hello there", "hi"]);
    }

    #[test]
    fn errors_name_the_column() {
        let cases = [
            ("bring (me", 7, TemplateErrorKind::Unclosed('(')),
            (
                "bring me]",
                9,
                TemplateErrorKind::UnexpectedClose { found: ']' },
            ),
            (
                "a (b]",
                5,
                TemplateErrorKind::MismatchedClose {
                    open: '(',
                    open_column: 3,
                    found: ']',
                },
            ),
            ("get {} now", 5, TemplateErrorKind::EmptySlotName),
            ("get { } now", 5, TemplateErrorKind::EmptySlotName),
            (
                "get {1x}",
                6,
                TemplateErrorKind::InvalidSlotName("1x".into()),
            ),
            (
                "get {a b}",
                6,
                TemplateErrorKind::InvalidSlotName("a b".into()),
            ),
            ("get {a(b}", 7, TemplateErrorKind::BadCharInSlot('(')),
            ("get {obj", 5, TemplateErrorKind::Unclosed('{')),
            ("(a||b)", 1, TemplateErrorKind::EmptyAlternative('(')),
            ("x []", 3, TemplateErrorKind::EmptyAlternative('[')),
            ("   ", 1, TemplateErrorKind::Empty),
            ("hi |", 4, TemplateErrorKind::EmptyAlternative('|')),
        ];
        for (src, col, kind) in cases {
            let e = parse(src).unwrap_err();
            assert_eq!((e.column, &e.kind), (col, &kind), "{src}");
            assert!(e.to_string().contains(&format!("column {col}")));
        }
    }

    #[test]
    fn column_counts_characters_not_bytes() {
        let e = parse("Bringe mir den Würfel {").unwrap_err();
        assert_eq!(e.column, 23);
    }

    #[test]
    fn sampling_is_driven_by_pick() {
        let t = parse("(a|b|c) [d] {x}").unwrap();
        let mut zero = |_n: usize| 0usize;
        assert_eq!(t.sample(&mut zero).to_string(), "a d {x}");
        let mut last = |n: usize| n - 1;
        assert_eq!(t.sample(&mut last).to_string(), "c {x}");
    }

    #[test]
    fn expansion_limit_is_respected() {
        let t = parse("(a|b) (c|d) (e|f) (g|h)").unwrap();
        assert_eq!(t.expansion_count(), 16);
        assert_eq!(t.expand_limited(5).len(), 5);
        assert_eq!(t.expand().len(), 16);
    }

    #[test]
    fn words_keep_punctuation() {
        let t = parse("bring the EdelGold B- and 45mm glass").unwrap();
        assert_eq!(
            t.expand()[0].to_string(),
            "bring the EdelGold B- and 45mm glass"
        );
    }
}
