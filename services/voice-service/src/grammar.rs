//! The recognizer's grammar comes from the NLU's JSGF export (one grammar, shared with the
//! NLU: the thesis's lesson of §5.1.3). This module reads what the decoder needs from it: the
//! vocabulary (for the dictionary) and the grammar narrowed to one awaited parameter.

use std::collections::BTreeSet;

use crate::VoiceError;

/// Rules of the exported grammar that answer any question (`yes`, `no`, `cancel`).
pub const ANSWER_RULES: [&str; 3] = ["affirm", "deny", "cancel"];

/// The rule [`Jsgf::with_manual_reports`] adds (no `__`: it is not a parameter's value list).
pub const MANUAL_RULE: &str = "manual_report";

/// Joins the words of a value phrase into one recognizer word (see
/// [`Jsgf::with_phrases_as_words`]); the recognizer's transcript splits them again.
pub const PHRASE_JOINER: char = '_';

/// One rule definition `<name> = body;` (public or not).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rule {
    pub name: String,
    pub public: bool,
    pub body: String,
}

/// A parsed JSGF grammar: header and rules, in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Jsgf {
    pub name: String,
    pub rules: Vec<Rule>,
}

fn strip_comments(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    for line in src.lines() {
        let l = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        out.push_str(l);
        out.push('\n');
    }
    out
}

impl Jsgf {
    /// Parses the subset the NLU writes: `#JSGF` header, `grammar X;`, `[public] <r> = ...;`.
    pub fn parse(src: &str) -> Result<Jsgf, VoiceError> {
        let text = strip_comments(src);
        let mut name = None;
        let mut rules = vec![];
        for (i, stmt) in text.split(';').enumerate() {
            let s = stmt.trim();
            if s.is_empty() {
                continue;
            }
            let s = if s.starts_with("#JSGF") {
                match s.find('\n') {
                    Some(nl) => s[nl..].trim(),
                    None => continue,
                }
            } else {
                s
            };
            if s.is_empty() {
                continue;
            }
            if let Some(g) = s.strip_prefix("grammar ") {
                name = Some(g.trim().to_string());
                continue;
            }
            let (public, rest) = match s.strip_prefix("public ") {
                Some(r) => (true, r.trim()),
                None => (false, s),
            };
            let Some((lhs, body)) = rest.split_once('=') else {
                return Err(VoiceError::Grammar(format!(
                    "JSGF statement {} is not a rule: `{}`",
                    i + 1,
                    s.chars().take(60).collect::<String>()
                )));
            };
            let lhs = lhs.trim();
            let Some(n) = lhs.strip_prefix('<').and_then(|x| x.strip_suffix('>')) else {
                return Err(VoiceError::Grammar(format!(
                    "JSGF rule name `{lhs}` is not in <angle brackets>"
                )));
            };
            rules.push(Rule {
                name: n.to_string(),
                public,
                body: body.trim().to_string(),
            });
        }
        let name = name.ok_or_else(|| VoiceError::Grammar("JSGF has no `grammar NAME;`".into()))?;
        if !rules.iter().any(|r| r.public) {
            return Err(VoiceError::Grammar(format!(
                "JSGF grammar {name} has no public rule"
            )));
        }
        Ok(Jsgf { name, rules })
    }

    pub fn rule(&self, name: &str) -> Option<&Rule> {
        self.rules.iter().find(|r| r.name == name)
    }

    /// Every spoken word of every rule (lowercase).
    pub fn vocabulary(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        for r in &self.rules {
            let mut in_ref = false;
            let mut word = String::new();
            for c in r.body.chars().chain(std::iter::once(' ')) {
                match c {
                    '<' => in_ref = true,
                    '>' => in_ref = false,
                    _ if in_ref => {}
                    c if c.is_alphanumeric() || c == '\'' || c == '-' || c == '_' => word.push(c),
                    _ => {
                        if !word.is_empty() {
                            out.insert(word.to_lowercase());
                            word.clear();
                        }
                    }
                }
            }
        }
        out
    }

    /// Parameter slots: rule names `<intent>__<parameter>` the NLU writes for slot values.
    pub fn parameter_rules(&self, parameter: &str) -> Vec<&str> {
        let suffix = format!("__{parameter}");
        self.rules
            .iter()
            .filter(|r| r.name.ends_with(&suffix))
            .map(|r| r.name.as_str())
            .collect()
    }

    /// The grammar narrowed to one awaited parameter: its values (from every intent that has
    /// such a parameter) plus yes/no/cancel, optionally led by a few carrier words ("the").
    /// None when no rule holds that parameter.
    pub fn narrowed(&self, parameter: &str) -> Option<String> {
        let slots = self.parameter_rules(parameter);
        if slots.is_empty() {
            return None;
        }
        let mut alts: Vec<String> = vec![format!(
            "[the | a | an | my | to the | to] ({})",
            slots
                .iter()
                .map(|s| format!("<{s}>"))
                .collect::<Vec<_>>()
                .join(" | ")
        )];
        for a in ANSWER_RULES {
            if self.rule(a).is_some() {
                alts.push(format!("<{a}>"));
            }
        }
        Some(self.with_public("answer", &alts.join(" | ")))
    }

    /// The grammar of a yes/no question: only `yes`, `no`, `cancel` and their variants.
    pub fn answers(&self) -> Option<String> {
        let alts: Vec<String> = ANSWER_RULES
            .iter()
            .filter(|a| self.rule(a).is_some())
            .map(|a| format!("<{a}>"))
            .collect();
        (!alts.is_empty()).then(|| self.with_public("answer", &alts.join(" | ")))
    }

    /// The grammar plus the worker's reports of work done by hand (§7.5 steps 4 and 7: "i have
    /// screwed the clockwork in", "the band is attached") as one more alternative of the public
    /// rule. Why here: the NLU has no intent for them (the dialogue recognises such statements
    /// itself, `skillmesh_dialogue::manual`), so its export lacks them, yet a worker says them;
    /// the sentences are built to pass that recogniser (a test checks every one). The parts
    /// are the grammar's own object list. Unchanged when the grammar has no object list or
    /// already has the rule.
    pub fn with_manual_reports(mut self) -> Jsgf {
        if self.rule(MANUAL_RULE).is_some() {
            return self;
        }
        let objects = self
            .rules
            .iter()
            .map(|r| r.name.as_str())
            .filter(|n| n.ends_with("__object"))
            .min_by_key(|n| (!n.starts_with("bring_object"), n.len()))
            .map(str::to_string);
        let (Some(objects), Some(top)) = (objects, self.rules.iter().position(|r| r.public)) else {
            return self;
        };
        let top_body = &mut self.rules[top].body;
        *top_body = format!("{top_body} | <{MANUAL_RULE}>");
        let o = format!("[the | my | a] <{objects}>");
        self.rules.push(Rule {
            name: MANUAL_RULE.into(),
            public: false,
            body: format!(
                "((i have | i just | i already | i have just | i have now) <manual_done> {o} \
                 [in | on | into the housing | onto the housing | to the housing]) \
                 | ({o} is (attached | on | in | done)) \
                 | ({o} (is now | has been) <manual_done> [in | on])"
            ),
        });
        self.rules.push(Rule {
            name: "manual_done".into(),
            public: false,
            body: "screwed | attached | mounted | fitted | fastened | installed | inserted | fixed"
                .into(),
        });
        self
    }

    /// The grammar with every multi-word value of a parameter's list ("berger classic
    /// housing") turned into one word joined by [`PHRASE_JOINER`] ("berger_classic_housing").
    /// Why: pocketsphinx's word-network search spends, in every 10 ms frame, time in
    /// proportion to the network's states (times the phone set), and the value lists, copied
    /// into every template that uses them, are most of the states; as single words, a list is
    /// one state pair with parallel arcs. The language is the same (a phrase's words are its
    /// pronunciation, [`crate::pron`]); only a pause inside a phrase is no longer modelled.
    /// Lists with brackets or references are left as they are.
    pub fn with_phrases_as_words(mut self) -> Jsgf {
        for r in self.rules.iter_mut().filter(|r| r.name.contains("__")) {
            if r.body.contains(|c: char| "()[]<>{}/*+".contains(c)) {
                continue;
            }
            r.body = r
                .body
                .split('|')
                .map(|alt| {
                    alt.split_whitespace()
                        .collect::<Vec<_>>()
                        .join(&PHRASE_JOINER.to_string())
                })
                .collect::<Vec<_>>()
                .join(" | ");
        }
        self
    }

    /// JSGF text with a new public rule `<top>` and every old rule kept, made private.
    pub fn with_public(&self, top: &str, body: &str) -> String {
        let mut s = format!(
            "#JSGF V1.0;\n\ngrammar {};\n\npublic <{top}> = {body};\n\n",
            self.name
        );
        for r in &self.rules {
            s.push_str(&format!("<{}> = {};\n", r.name, r.body));
        }
        s
    }

    /// JSGF text of this grammar (as given).
    pub fn to_text(&self) -> String {
        let mut s = format!("#JSGF V1.0;\n\ngrammar {};\n\n", self.name);
        for r in &self.rules {
            let p = if r.public { "public " } else { "" };
            s.push_str(&format!("{p}<{}> = {};\n", r.name, r.body));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: &str = "#JSGF V1.0;\n\ngrammar skillmesh;\n\n\
        public <command> = <bring_object> | <affirm> | <cancel>;\n\n\
        <bring_object> = (bring me <bring_object__object>) | (i need [the | a] <bring_object__object>);\n\
        <bring_object__object> = edelgold b minus | precise clock a3;\n\
        <move_object__object> = crystalclear 45 mm;\n\
        <affirm> = (yes [please]); // comment\n\
        <cancel> = (cancel);\n";

    #[test]
    fn parses_rules_and_vocabulary() {
        let g = Jsgf::parse(G).unwrap();
        assert_eq!(g.name, "skillmesh");
        assert_eq!(g.rules.len(), 6);
        assert!(g.rules[0].public && !g.rules[1].public);
        let v = g.vocabulary();
        for w in ["bring", "edelgold", "a3", "45", "mm", "yes", "cancel"] {
            assert!(v.contains(w), "{w} missing from {v:?}");
        }
        assert!(
            !v.contains("bring_object__object") && !v.contains("comment"),
            "{v:?}"
        );
    }

    #[test]
    fn narrows_to_every_rule_of_the_parameter_plus_answers() {
        let g = Jsgf::parse(G).unwrap();
        assert_eq!(
            g.parameter_rules("object"),
            ["bring_object__object", "move_object__object"]
        );
        let n = g.narrowed("object").unwrap();
        assert!(n.contains("public <answer> = [the | a | an | my | to the | to] (<bring_object__object> | <move_object__object>) | <affirm> | <cancel>;"), "{n}");
        // The narrowed grammar parses again and keeps the rules it refers to, all private.
        let back = Jsgf::parse(&n).unwrap();
        assert_eq!(back.rules.iter().filter(|r| r.public).count(), 1);
        assert!(back.rule("bring_object__object").is_some());
        assert_eq!(g.narrowed("colour"), None);
    }

    #[test]
    fn answers_keep_only_yes_no_cancel() {
        let g = Jsgf::parse(G).unwrap();
        let a = g.answers().unwrap();
        assert!(a.contains("public <answer> = <affirm> | <cancel>;"), "{a}");
        let none = Jsgf::parse("grammar x;\npublic <a> = b;").unwrap();
        assert_eq!(none.answers(), None);
    }

    #[test]
    fn bad_grammars_are_named() {
        let e = Jsgf::parse("grammar x;\n<a> = b;").unwrap_err().to_string();
        assert!(e.contains("no public rule"), "{e}");
        let e = Jsgf::parse("grammar x;\npublic a = b;")
            .unwrap_err()
            .to_string();
        assert!(e.contains("angle brackets"), "{e}");
        let e = Jsgf::parse("public <a> = b;").unwrap_err().to_string();
        assert!(e.contains("grammar NAME"), "{e}");
    }

    #[test]
    fn manual_reports_join_the_public_rule_and_pass_the_dialogue() {
        let g = Jsgf::parse(G).unwrap().with_manual_reports();
        assert!(
            g.rules[0].body.ends_with("| <manual_report>"),
            "{}",
            g.rules[0].body
        );
        assert!(g.parameter_rules("done").is_empty() && g.parameter_rules("report").is_empty());
        let net = crate::fsg::compile(&g).unwrap();
        for s in [
            "i have screwed the edelgold b minus in",
            "the precise clock a3 is attached",
        ] {
            assert!(net.accepts(s), "{s}");
        }
        let all = net.sentences(100_000);
        let reports: Vec<&String> = all
            .iter()
            .filter(|s| {
                s.starts_with("i ") && !s.starts_with("i need")
                    || s.contains(" is ")
                    || s.contains(" has been ")
            })
            .collect();
        assert!(reports.len() > 50, "{}", reports.len());
        for s in reports {
            assert!(
                skillmesh_dialogue::manual::is_manual_report(s),
                "the dialogue misses {s:?}"
            );
        }
        // Idempotent; a grammar without an object list is left alone.
        assert_eq!(g.clone().with_manual_reports(), g);
        let plain = Jsgf::parse("grammar x;\npublic <a> = b;").unwrap();
        assert_eq!(plain.clone().with_manual_reports(), plain);
    }

    #[test]
    fn value_phrases_become_single_words_and_templates_stay() {
        let plain = Jsgf::parse(G).unwrap();
        let g = plain.clone().with_phrases_as_words();
        assert_eq!(
            g.rule("bring_object__object").unwrap().body,
            "edelgold_b_minus | precise_clock_a3"
        );
        assert_eq!(
            g.rule("move_object__object").unwrap().body,
            "crystalclear_45_mm"
        );
        assert_eq!(g.rule("bring_object"), plain.rule("bring_object"));
        let structured = Jsgf::parse(
            "grammar g;\npublic <a> = <a__x>;\n<a__x> = (big | small) box | red box;\n",
        )
        .unwrap()
        .with_phrases_as_words();
        assert_eq!(
            structured.rule("a__x").unwrap().body,
            "(big | small) box | red box",
            "a list with brackets is left alone"
        );
        let net = crate::fsg::compile(&g).unwrap();
        assert!(net.accepts("bring me edelgold_b_minus"));
        assert!(!net.accepts("bring me edelgold b minus"));
        assert!(g.vocabulary().contains("precise_clock_a3"));
    }

    #[test]
    fn round_trips_text() {
        let g = Jsgf::parse(G).unwrap();
        assert_eq!(Jsgf::parse(&g.to_text()).unwrap(), g);
    }
}
