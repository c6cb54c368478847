//! Compiles the NLU's JSGF grammar into a compact word network (pocketsphinx FSG text format).
//!
//! Why not let pocketsphinx compile the JSGF itself: it copies a referenced rule at every
//! reference, and the NLU's grammar refers to the same ~300 product phrases from every
//! template of every intent. The MRK4.0 grammar became a 35 000-state network that decodes at
//! 0.5× real time, far from the 100 ms aim. Here the grammar is built as a word network and
//! then made deterministic and minimal ([`Network::minimized`]): sentences that share a start
//! share states (one branch per first word, not one per template), and phrase lists followed
//! by the same rest of the sentence are one sub-network. The language stays exactly the
//! grammar's. (An earlier version shared each slot list among all its references, which let
//! any template's continuation follow any other's — "ship the assembled watch" was heard as
//! "see if the assembled watch", a fragment of an inspection template. That shared form is
//! still the fallback for a grammar whose exact network would be too large.)

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;

use crate::grammar::Jsgf;
use crate::VoiceError;

/// A JSGF rule body as a tree.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Expr {
    Word(String),
    Ref(String),
    Seq(Vec<Expr>),
    Alt(Vec<Expr>),
    Opt(Box<Expr>),
    /// `<NULL>`: matches nothing.
    Null,
    /// `<VOID>`: can never be spoken.
    Void,
}

#[derive(Debug, PartialEq)]
enum Tok {
    Word(String),
    Ref(String),
    Open(char),
    Close(char),
    Bar,
}

fn lex(body: &str, rule: &str) -> Result<Vec<Tok>, VoiceError> {
    let mut out = vec![];
    let cs: Vec<char> = body.chars().collect();
    let mut i = 0;
    while i < cs.len() {
        let c = cs[i];
        match c {
            c if c.is_whitespace() => i += 1,
            '(' | '[' => {
                out.push(Tok::Open(c));
                i += 1
            }
            ')' | ']' => {
                out.push(Tok::Close(c));
                i += 1
            }
            '|' => {
                out.push(Tok::Bar);
                i += 1
            }
            '<' => {
                let end = cs[i..].iter().position(|x| *x == '>').ok_or_else(|| {
                    VoiceError::Grammar(format!("rule <{rule}>: unclosed `<` at character {i}"))
                })?;
                out.push(Tok::Ref(cs[i + 1..i + end].iter().collect()));
                i += end + 1;
            }
            '{' => {
                // Tags carry no sound.
                let end = cs[i..].iter().position(|x| *x == '}').ok_or_else(|| {
                    VoiceError::Grammar(format!("rule <{rule}>: unclosed `{{` at character {i}"))
                })?;
                i += end + 1;
            }
            '/' | '*' | '+' => {
                return Err(VoiceError::Grammar(format!(
                    "rule <{rule}>: weights and repeats (`{c}`) are not supported"
                )))
            }
            _ => {
                let start = i;
                while i < cs.len() && !cs[i].is_whitespace() && !"()[]|<{".contains(cs[i]) {
                    i += 1;
                }
                out.push(Tok::Word(
                    cs[start..i].iter().collect::<String>().to_lowercase(),
                ));
            }
        }
    }
    Ok(out)
}

struct Parser<'a> {
    toks: Vec<Tok>,
    at: usize,
    rule: &'a str,
}

impl Parser<'_> {
    fn alts(&mut self) -> Result<Expr, VoiceError> {
        let mut alts = vec![self.seq()?];
        while self.toks.get(self.at) == Some(&Tok::Bar) {
            self.at += 1;
            alts.push(self.seq()?);
        }
        Ok(if alts.len() == 1 {
            alts.pop().unwrap_or(Expr::Null)
        } else {
            Expr::Alt(alts)
        })
    }

    fn seq(&mut self) -> Result<Expr, VoiceError> {
        let mut items = vec![];
        loop {
            match self.toks.get(self.at) {
                None | Some(Tok::Bar) | Some(Tok::Close(_)) => break,
                Some(Tok::Word(w)) => {
                    items.push(Expr::Word(w.clone()));
                    self.at += 1;
                }
                Some(Tok::Ref(r)) => {
                    items.push(match r.as_str() {
                        "NULL" => Expr::Null,
                        "VOID" => Expr::Void,
                        _ => Expr::Ref(r.clone()),
                    });
                    self.at += 1;
                }
                Some(Tok::Open(o)) => {
                    let o = *o;
                    self.at += 1;
                    let inner = self.alts()?;
                    let want = if o == '(' { ')' } else { ']' };
                    if self.toks.get(self.at) != Some(&Tok::Close(want)) {
                        return Err(VoiceError::Grammar(format!(
                            "rule <{}>: `{o}` without matching `{want}`",
                            self.rule
                        )));
                    }
                    self.at += 1;
                    items.push(if o == '[' {
                        Expr::Opt(Box::new(inner))
                    } else {
                        inner
                    });
                }
            }
        }
        Ok(match items.len() {
            0 => Expr::Null,
            1 => items.pop().unwrap_or(Expr::Null),
            _ => Expr::Seq(items),
        })
    }
}

/// Parses one rule body.
pub fn parse_body(body: &str, rule: &str) -> Result<Expr, VoiceError> {
    let mut p = Parser {
        toks: lex(body, rule)?,
        at: 0,
        rule,
    };
    let e = p.alts()?;
    if p.at != p.toks.len() {
        return Err(VoiceError::Grammar(format!(
            "rule <{rule}>: unexpected `{:?}` at token {}",
            p.toks[p.at],
            p.at + 1
        )));
    }
    Ok(e)
}

/// A word network: arcs `(from, to, word)`, `None` = null arc.
#[derive(Clone, Debug, Default)]
pub struct Network {
    pub states: usize,
    pub arcs: Vec<(usize, usize, Option<String>)>,
    /// Word arcs with a probability other than 1 (the garbage loop).
    pub weighted: Vec<(usize, usize, String, f64)>,
    pub start: usize,
    pub end: usize,
}

impl Network {
    fn state(&mut self) -> usize {
        self.states += 1;
        self.states - 1
    }
    fn arc(&mut self, a: usize, b: usize, w: Option<&str>) {
        self.arcs.push((a, b, w.map(str::to_string)));
    }

    /// The pocketsphinx FSG text form.
    pub fn to_fsg(&self, name: &str) -> String {
        let mut s = format!(
            "FSG_BEGIN {name}\nNUM_STATES {}\nSTART_STATE {}\nFINAL_STATE {}\n",
            self.states, self.start, self.end
        );
        for (a, b, w) in &self.arcs {
            let _ = match w {
                Some(w) => writeln!(s, "TRANSITION {a} {b} 1.0 {w}"),
                None => writeln!(s, "TRANSITION {a} {b} 1.0"),
            };
        }
        for (a, b, w, p) in &self.weighted {
            let _ = writeln!(s, "TRANSITION {a} {b} {p:e} {w}");
        }
        s.push_str("FSG_END\n");
        s
    }

    /// Every word sequence from start to end, up to `limit` of them (for tests).
    pub fn sentences(&self, limit: usize) -> Vec<String> {
        let mut out = vec![];
        let mut stack: Vec<(usize, Vec<String>, usize)> = vec![(self.start, vec![], 0)];
        while let Some((s, words, depth)) = stack.pop() {
            if out.len() >= limit || depth > 200 {
                continue;
            }
            if s == self.end {
                out.push(words.join(" "));
            }
            for (a, b, w) in self.arcs.iter().rev() {
                if *a == s {
                    let mut nw = words.clone();
                    if let Some(w) = w {
                        nw.push(w.clone());
                    }
                    stack.push((*b, nw, depth + 1));
                }
            }
        }
        out
    }

    /// Is `sentence` (space-separated words) a path of the network?
    pub fn accepts(&self, sentence: &str) -> bool {
        let words: Vec<&str> = sentence.split_whitespace().collect();
        let mut from: HashMap<usize, Vec<(usize, Option<&str>)>> = HashMap::new();
        for (a, b, w) in &self.arcs {
            from.entry(*a).or_default().push((*b, w.as_deref()));
        }
        for (a, b, w, _) in &self.weighted {
            from.entry(*a).or_default().push((*b, Some(w.as_str())));
        }
        let closure = |set: Vec<usize>| {
            let mut seen: Vec<usize> = set.clone();
            let mut todo = set;
            while let Some(s) = todo.pop() {
                for (b, w) in from.get(&s).into_iter().flatten() {
                    if w.is_none() && !seen.contains(b) {
                        seen.push(*b);
                        todo.push(*b);
                    }
                }
            }
            seen
        };
        let mut cur = closure(vec![self.start]);
        for w in words {
            let next: Vec<usize> = cur
                .iter()
                .flat_map(|s| from.get(s).into_iter().flatten())
                .filter(|(_, x)| *x == Some(w))
                .map(|(b, _)| *b)
                .collect();
            cur = closure(next);
            if cur.is_empty() {
                return false;
            }
        }
        cur.contains(&self.end)
    }
}

/// Builds the network of the grammar's public rule `top` (or its first public rule).
pub struct Compiler<'a> {
    grammar: &'a Jsgf,
    parsed: HashMap<String, Expr>,
    /// Shared sub-networks of slot rules, keyed by body text: (entry, exit).
    shared: HashMap<String, (usize, usize)>,
    net: Network,
    depth: usize,
    /// Build each slot list once for all its references (approximate, see the module doc).
    share: bool,
}

/// Rules built once and shared: the NLU's slot value lists `<intent__slot>`.
fn is_shared(rule: &str) -> bool {
    rule.contains("__")
}

impl<'a> Compiler<'a> {
    pub fn new(grammar: &'a Jsgf) -> Result<Self, VoiceError> {
        let mut parsed = HashMap::new();
        for r in &grammar.rules {
            parsed.insert(r.name.clone(), parse_body(&r.body, &r.name)?);
        }
        Ok(Compiler {
            grammar,
            parsed,
            shared: HashMap::new(),
            net: Network::default(),
            depth: 0,
            share: false,
        })
    }

    /// Builds each slot list once and shares it among its references: a small network that
    /// accepts more than the grammar (any continuation may follow a shared list).
    pub fn shared(mut self) -> Self {
        self.share = true;
        self
    }

    pub fn compile(mut self, top: Option<&str>) -> Result<Network, VoiceError> {
        let top = match top {
            Some(t) => t.to_string(),
            None => self
                .grammar
                .rules
                .iter()
                .find(|r| r.public)
                .map(|r| r.name.clone())
                .ok_or_else(|| VoiceError::Grammar("no public rule".into()))?,
        };
        let start = self.net.state();
        let end = self.rule(&top, start)?;
        self.net.start = start;
        // One final state without outgoing arcs.
        let fin = self.net.state();
        self.net.arc(end, fin, None);
        self.net.end = fin;
        Ok(self.net)
    }

    fn rule(&mut self, name: &str, from: usize) -> Result<usize, VoiceError> {
        let e = self.parsed.get(name).cloned().ok_or_else(|| {
            VoiceError::Grammar(format!("rule <{name}> is referenced but not defined"))
        })?;
        self.depth += 1;
        if self.depth > 50 {
            return Err(VoiceError::Grammar(format!("rule <{name}> is recursive")));
        }
        let out = if self.share && is_shared(name) {
            let body = self
                .grammar
                .rule(name)
                .map(|r| r.body.clone())
                .unwrap_or_default();
            let (entry, exit) = match self.shared.get(&body) {
                Some(x) => *x,
                None => {
                    let entry = self.net.state();
                    let exit = self.build(&e, entry)?;
                    self.shared.insert(body, (entry, exit));
                    (entry, exit)
                }
            };
            self.net.arc(from, entry, None);
            let cont = self.net.state();
            self.net.arc(exit, cont, None);
            Ok(cont)
        } else {
            self.build(&e, from)
        };
        self.depth -= 1;
        out
    }

    /// Pure word sequences of an alternative list, when every alternative is one.
    fn phrases(alts: &[Expr]) -> Option<Vec<Vec<String>>> {
        alts.iter()
            .map(|a| match a {
                Expr::Word(w) => Some(vec![w.clone()]),
                Expr::Seq(items) => items
                    .iter()
                    .map(|i| match i {
                        Expr::Word(w) => Some(w.clone()),
                        _ => None,
                    })
                    .collect(),
                _ => None,
            })
            .collect()
    }

    fn build(&mut self, e: &Expr, from: usize) -> Result<usize, VoiceError> {
        Ok(match e {
            Expr::Word(w) => {
                let to = self.net.state();
                self.net.arc(from, to, Some(w));
                to
            }
            Expr::Ref(r) => self.rule(r, from)?,
            Expr::Seq(items) => {
                let mut cur = from;
                for i in items {
                    cur = self.build(i, cur)?;
                }
                cur
            }
            Expr::Alt(alts) => {
                let end = self.net.state();
                if let Some(ph) = Self::phrases(alts) {
                    self.trie(&ph, from, end);
                } else {
                    for a in alts {
                        let x = self.build(a, from)?;
                        self.net.arc(x, end, None);
                    }
                }
                end
            }
            Expr::Opt(inner) => {
                let x = self.build(inner, from)?;
                let end = self.net.state();
                self.net.arc(x, end, None);
                self.net.arc(from, end, None);
                end
            }
            Expr::Null => from,
            // A dead state: nothing leads on.
            Expr::Void => self.net.state(),
        })
    }

    /// Phrases as a word trie from `from`, each phrase's last node joined to `end`.
    fn trie(&mut self, phrases: &[Vec<String>], from: usize, end: usize) {
        let mut children: HashMap<(usize, String), usize> = HashMap::new();
        for p in phrases {
            let mut cur = from;
            for w in p {
                cur = match children.get(&(cur, w.clone())) {
                    Some(n) => *n,
                    None => {
                        let n = self.net.state();
                        self.net.arc(cur, n, Some(w));
                        children.insert((cur, w.clone()), n);
                        n
                    }
                };
            }
            if cur == from {
                self.net.arc(from, end, None);
            } else if !self
                .net
                .arcs
                .iter()
                .any(|(a, b, w)| *a == cur && *b == end && w.is_none())
            {
                self.net.arc(cur, end, None);
            }
        }
    }
}

/// Largest exact network (deterministic states) before falling back to the shared form.
pub const MAX_EXACT_STATES: usize = 200_000;

/// The network of a grammar text's public rule: exact and minimal, or (for a grammar whose
/// exact network would exceed [`MAX_EXACT_STATES`]) the smaller shared approximation.
pub fn compile(jsgf: &Jsgf) -> Result<Network, VoiceError> {
    let raw = Compiler::new(jsgf)?.compile(None)?;
    match raw.minimized(MAX_EXACT_STATES) {
        Ok(n) => Ok(n),
        Err(e) => {
            tracing::warn!(grammar = %jsgf.name, "{e}; using the shared (approximate) network");
            Compiler::new(jsgf)?.shared().compile(None)
        }
    }
}

impl Network {
    /// The same language as a deterministic, minimal network (ε-arcs removed, one arc per
    /// word out of a state, states with the same rest of the sentence merged), with one final
    /// state reached by ε-arcs. Weighted arcs (the garbage loop) must be added afterwards;
    /// the language must be finite (JSGF without repeats is). Fails when determinization
    /// exceeds `max_states`.
    pub fn minimized(&self, max_states: usize) -> Result<Network, VoiceError> {
        if !self.weighted.is_empty() {
            return Err(VoiceError::Grammar(
                "minimize the word network before adding weighted arcs".into(),
            ));
        }
        // Words interned; adjacency by state.
        let mut vocab: Vec<&str> = vec![];
        let mut ids: HashMap<&str, u32> = HashMap::new();
        let mut eps: Vec<Vec<usize>> = vec![vec![]; self.states];
        let mut out: Vec<Vec<(u32, usize)>> = vec![vec![]; self.states];
        for (a, b, w) in &self.arcs {
            match w {
                None => eps[*a].push(*b),
                Some(w) => {
                    let id = *ids.entry(w.as_str()).or_insert_with(|| {
                        vocab.push(w.as_str());
                        (vocab.len() - 1) as u32
                    });
                    out[*a].push((id, *b));
                }
            }
        }
        let closure = |seed: &mut Vec<usize>| {
            let mut todo = seed.clone();
            while let Some(s) = todo.pop() {
                for &b in &eps[s] {
                    if !seed.contains(&b) {
                        seed.push(b);
                        todo.push(b);
                    }
                }
            }
            seed.sort_unstable();
            seed.dedup();
        };
        // Subset construction.
        let mut start = vec![self.start];
        closure(&mut start);
        let mut index: HashMap<Vec<usize>, usize> = HashMap::new();
        let mut sets: Vec<Vec<usize>> = vec![start.clone()];
        index.insert(start, 0);
        let mut delta: Vec<BTreeMap<u32, usize>> = vec![];
        let mut fin: Vec<bool> = vec![];
        let mut i = 0;
        while i < sets.len() {
            let set = sets[i].clone();
            fin.push(set.contains(&self.end));
            let mut by_word: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
            for &s in &set {
                for &(w, b) in &out[s] {
                    by_word.entry(w).or_default().push(b);
                }
            }
            let mut row = BTreeMap::new();
            for (w, mut next) in by_word {
                closure(&mut next);
                let id = match index.get(&next) {
                    Some(id) => *id,
                    None => {
                        if sets.len() >= max_states {
                            return Err(VoiceError::Grammar(format!(
                                "the exact word network exceeds {max_states} states"
                            )));
                        }
                        sets.push(next.clone());
                        index.insert(next, sets.len() - 1);
                        sets.len() - 1
                    }
                };
                row.insert(w, id);
            }
            delta.push(row);
            i += 1;
        }
        drop(sets);
        // Minimization of the acyclic automaton: a state's class is its (final, arcs to
        // classes) signature, computed children first.
        const OPEN: usize = usize::MAX - 1;
        const NONE: usize = usize::MAX;
        let n = delta.len();
        let mut class = vec![NONE; n];
        let mut classes: HashMap<(bool, Vec<(u32, usize)>), usize> = HashMap::new();
        let mut class_rows: Vec<(bool, Vec<(u32, usize)>)> = vec![];
        let mut stack: Vec<(usize, bool)> = vec![(0, false)];
        while let Some((s, children_done)) = stack.pop() {
            if children_done {
                let sig: Vec<(u32, usize)> =
                    delta[s].iter().map(|(w, t)| (*w, class[*t])).collect();
                let key = (fin[s], sig);
                let c = match classes.get(&key) {
                    Some(c) => *c,
                    None => {
                        class_rows.push(key.clone());
                        classes.insert(key, class_rows.len() - 1);
                        class_rows.len() - 1
                    }
                };
                class[s] = c;
                continue;
            }
            if class[s] != NONE {
                continue;
            }
            class[s] = OPEN;
            stack.push((s, true));
            for t in delta[s].values() {
                match class[*t] {
                    OPEN => {
                        return Err(VoiceError::Grammar(
                            "the word network has a cycle (a repeat in the grammar)".into(),
                        ))
                    }
                    NONE => stack.push((*t, false)),
                    _ => {}
                }
            }
        }
        let mut net = Network {
            states: class_rows.len() + 1,
            start: class[0],
            end: class_rows.len(),
            ..Network::default()
        };
        for (c, (is_final, row)) in class_rows.iter().enumerate() {
            for (w, t) in row {
                net.arcs.push((c, *t, Some(vocab[*w as usize].to_string())));
            }
            if *is_final {
                net.arcs.push((c, net.end, None));
            }
        }
        Ok(net)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: &str = "#JSGF V1.0;\ngrammar g;\n\
        public <command> = <bring> | <ship> | <yes>;\n\
        <bring> = (bring me [the] <bring__object> [please]) | (i need <bring__object>);\n\
        <ship> = send the <ship__object> to the customer;\n\
        <bring__object> = edelgold b minus | edelgold b plus | precise clock a3;\n\
        <ship__object> = edelgold b minus | edelgold b plus | precise clock a3;\n\
        <yes> = yes {tag} | <NULL> okay | <VOID> never;\n";

    fn net() -> Network {
        compile(&Jsgf::parse(G).unwrap()).unwrap()
    }

    #[test]
    fn accepts_the_grammar_sentences() {
        let n = net();
        for s in [
            "bring me edelgold b minus",
            "bring me the precise clock a3 please",
            "i need edelgold b plus",
            "send the precise clock a3 to the customer",
            "yes",
            "okay",
        ] {
            assert!(n.accepts(s), "{s}");
        }
        for s in [
            "bring me",
            "never",
            "edelgold b minus",
            "bring me the edelgold b",
            "yes okay",
        ] {
            assert!(!n.accepts(s), "{s}");
        }
    }

    #[test]
    fn identical_slot_lists_are_built_once_with_a_shared_trie() {
        let n = net();
        let edelgold = n
            .arcs
            .iter()
            .filter(|(_, _, w)| w.as_deref() == Some("edelgold"))
            .count();
        // One `edelgold` arc after each of "bring me", "bring me the", "i need", "send the":
        // the two `bring` arcs lead to the same (merged) rest of the sentence.
        assert_eq!(edelgold, 4);
        // Exact: no template's continuation follows another's slot.
        assert!(!n.accepts("i need edelgold b minus to the customer"));
        assert!(!n.accepts("send the edelgold b minus please"));
        // The shared form is smaller and overgenerates.
        let g = Jsgf::parse(G).unwrap();
        let shared = Compiler::new(&g).unwrap().shared().compile(None).unwrap();
        assert!(shared.accepts("i need edelgold b minus to the customer"));
    }

    #[test]
    fn minimizing_keeps_the_language_and_merges_states() {
        let g = Jsgf::parse(G).unwrap();
        let raw = Compiler::new(&g).unwrap().compile(None).unwrap();
        let min = raw.minimized(1000).unwrap();
        let mut a = raw.sentences(10_000);
        let mut b = min.sentences(10_000);
        a.sort();
        a.dedup();
        b.sort();
        b.dedup();
        assert_eq!(a, b);
        assert!(min.states < raw.states, "{} !< {}", min.states, raw.states);
        // Deterministic: no state has two arcs with the same word, and no ε-arc but to the end.
        let mut seen = std::collections::HashSet::new();
        for (x, y, w) in &min.arcs {
            match w {
                Some(w) => assert!(seen.insert((*x, w.clone())), "two `{w}` arcs from {x}"),
                None => assert_eq!(*y, min.end),
            }
        }
        assert!(raw
            .minimized(3)
            .unwrap_err()
            .to_string()
            .contains("exceeds 3"));
    }

    #[test]
    fn fsg_text_has_every_arc() {
        let n = net();
        let t = n.to_fsg("g");
        assert!(t.starts_with("FSG_BEGIN g\nNUM_STATES "), "{t}");
        assert_eq!(t.matches("TRANSITION").count(), n.arcs.len());
        assert!(t.contains(" 1.0 edelgold\n") && t.ends_with("FSG_END\n"));
    }

    #[test]
    fn errors_name_the_rule() {
        let g = Jsgf::parse("grammar g;\npublic <a> = (b | c;\n").unwrap();
        let e = compile(&g).unwrap_err().to_string();
        assert!(e.contains("<a>") && e.contains("matching"), "{e}");
        let g = Jsgf::parse("grammar g;\npublic <a> = b <c>;\n").unwrap();
        let e = compile(&g).unwrap_err().to_string();
        assert!(e.contains("<c> is referenced but not defined"), "{e}");
        let g = Jsgf::parse("grammar g;\npublic <a> = b <a>;\n").unwrap();
        assert!(compile(&g).unwrap_err().to_string().contains("recursive"));
        let g = Jsgf::parse("grammar g;\npublic <a> = b /2/ c;\n").unwrap();
        assert!(compile(&g).unwrap_err().to_string().contains("weights"));
    }

    #[test]
    fn sentences_enumerates_paths() {
        let g = Jsgf::parse("grammar g;\npublic <a> = (red | blue) [ball];\n").unwrap();
        let mut s = compile(&g).unwrap().sentences(10);
        s.sort();
        assert_eq!(s, ["blue", "blue ball", "red", "red ball"]);
    }
}
