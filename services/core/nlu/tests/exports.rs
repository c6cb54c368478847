//! Exports: Rasa nlu.yml structure (serde_yaml), TRSX well-formedness (quick-xml), JSGF syntax
//! (a small checker below), for both scenario fixtures.

use std::collections::BTreeSet;

use quick_xml::events::Event;
use skillmesh_nlu::export::{jsgf, jsgf_tokens, rasa, trsx};
use skillmesh_nlu::generate::GenerateOptions;
use skillmesh_nlu::{CorpusSpec, Lang};

fn spec(name: &str) -> CorpusSpec {
    let dir = env!("CARGO_MANIFEST_DIR");
    CorpusSpec::from_yaml(&std::fs::read_to_string(format!("{dir}/tests/fixtures/{name}")).unwrap())
        .unwrap()
}

const FIXTURES: [&str; 2] = ["mrk40.yaml", "study.yaml"];

#[test]
fn rasa_output_has_rasa_3_structure() {
    for f in FIXTURES {
        let spec = spec(f);
        let out = rasa(&spec, None, &GenerateOptions::default()).unwrap();
        let doc: serde_yaml::Value =
            serde_yaml::from_str(&out).unwrap_or_else(|e| panic!("{f}: {e}\n{out}"));
        assert_eq!(doc["version"].as_str(), Some("3.1"));
        let nlu = doc["nlu"].as_sequence().unwrap();
        let intents: BTreeSet<&str> = nlu.iter().filter_map(|i| i["intent"].as_str()).collect();
        for i in &spec.intents {
            assert!(
                intents.contains(i.name.as_str()),
                "{f}: intent {} missing",
                i.name
            );
        }
        for b in ["affirm", "deny", "cancel", "none"] {
            assert!(intents.contains(b));
        }
        // Every example line is "- ..." and annotations carry JSON with entity/role/value.
        let annotation = regex_lite_find(&out);
        assert!(annotation > 0, "{f}: no annotated examples");
        for item in nlu {
            let examples = item["examples"].as_str().unwrap();
            assert!(
                examples.lines().all(|l| l.starts_with("- ")),
                "{f}: bad example block {examples}"
            );
        }
        // Every value of every slot appears as a synonym entry with all its synonyms.
        for i in &spec.intents {
            for s in &i.slots {
                for v in &s.values {
                    let syn = nlu
                        .iter()
                        .find(|x| x["synonym"].as_str() == Some(v.id.as_str()));
                    let syn = syn.unwrap_or_else(|| panic!("{f}: no synonym entry for {}", v.id));
                    for list in v.synonyms.values() {
                        for name in list {
                            assert!(
                                syn["examples"].as_str().unwrap().contains(name.as_str()),
                                "{f}: {name}"
                            );
                        }
                    }
                }
                assert!(
                    nlu.iter()
                        .any(|x| x["lookup"].as_str() == Some(s.entity.as_str())),
                    "{f}: lookup {}",
                    s.entity
                );
            }
        }
    }
}

/// Counts `]{"entity": ..., "role": ..., "value": ...}` annotations and checks each parses.
fn regex_lite_find(out: &str) -> usize {
    let mut n = 0;
    for (i, _) in out.match_indices("]{") {
        let rest = &out[i + 1..];
        let end = rest.find('}').unwrap() + 1;
        let v: serde_json::Value = serde_json::from_str(&rest[..end]).unwrap();
        assert!(
            v["entity"].is_string() && v["role"].is_string() && v["value"].is_string(),
            "{v}"
        );
        n += 1;
    }
    n
}

#[test]
fn rasa_examples_annotate_both_slots_of_glue_parts() {
    let out = rasa(
        &spec("mrk40.yaml"),
        Some(Lang::En),
        &GenerateOptions::default(),
    )
    .unwrap();
    assert!(out.contains(r#""role":"part""#) && out.contains(r#""role":"target""#));
    assert!(
        !out.contains("Gehäuse"),
        "German synonyms leaked into the English export"
    );
}

#[test]
fn trsx_is_well_formed_xml_with_ontology_dictionaries_samples() {
    for f in FIXTURES {
        for lang in Lang::ALL {
            let spec = spec(f);
            let out = trsx(&spec, lang, &GenerateOptions::default()).unwrap();
            let mut reader = quick_xml::Reader::from_str(&out);
            let mut stack: Vec<String> = vec![];
            let mut seen: BTreeSet<String> = BTreeSet::new();
            let mut samples = 0;
            let mut annotations = 0;
            loop {
                match reader.read_event() {
                    Ok(Event::Start(e)) => {
                        let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                        if name == "sample" {
                            samples += 1;
                        }
                        if name == "annotation" {
                            annotations += 1;
                            assert_eq!(stack.last().map(|s| s.as_str()), Some("sample"));
                        }
                        seen.insert(name.clone());
                        stack.push(name);
                    }
                    Ok(Event::Empty(e)) => {
                        seen.insert(String::from_utf8(e.name().as_ref().to_vec()).unwrap());
                    }
                    Ok(Event::End(e)) => {
                        let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                        assert_eq!(stack.pop().as_deref(), Some(name.as_str()));
                    }
                    Ok(Event::Text(t)) => {
                        t.unescape()
                            .unwrap_or_else(|e| panic!("{f}: bad escape {e}"));
                    }
                    Ok(Event::Eof) => break,
                    Ok(_) => {}
                    Err(e) => panic!(
                        "{f} {lang}: not well-formed at {}: {e}",
                        reader.error_position()
                    ),
                }
            }
            assert!(stack.is_empty());
            for tag in [
                "project",
                "ontology",
                "intents",
                "intent",
                "concepts",
                "concept",
                "dictionaries",
                "dictionary",
                "entry",
                "samples",
                "sample",
                "link",
            ] {
                assert!(seen.contains(tag), "{f}: <{tag}> missing");
            }
            assert!(
                samples > 100 && annotations > 50,
                "{f}: {samples} samples, {annotations} annotations"
            );
            assert!(out.contains(&format!("xml:lang=\"{}\"", lang.locale())));
        }
    }
}

#[test]
fn xml_special_characters_are_escaped() {
    let mut spec = spec("study.yaml");
    spec.intents[0].slots[0].values[0]
        .synonyms
        .insert(Lang::En, vec!["ball <&> \"quoted\"".into()]);
    let out = trsx(&spec, Lang::En, &GenerateOptions::default()).unwrap();
    assert!(out.contains("ball &lt;&amp;&gt; &quot;quoted&quot;"));
    let mut reader = quick_xml::Reader::from_str(&out);
    loop {
        match reader.read_event() {
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("{e}"),
        }
    }
}

/// A small JSGF checker: header, grammar name, rules `<name> = expansion;`, balanced
/// (), [], <>; every referenced rule defined; tokens free of JSGF special characters.
fn check_jsgf(src: &str) -> Result<(), String> {
    let mut lines = src.lines().filter(|l| !l.trim().is_empty());
    if lines.next() != Some("#JSGF V1.0;") {
        return Err("missing '#JSGF V1.0;' header".into());
    }
    if lines.next() != Some("grammar skillmesh;") {
        return Err("missing grammar declaration".into());
    }
    let mut defined = BTreeSet::new();
    let mut referenced = BTreeSet::new();
    let mut public = 0;
    for (n, line) in lines.enumerate() {
        let line = line.trim();
        let line = line.strip_suffix(';').ok_or(format!("rule {n}: no ';'"))?;
        let (head, body) = line
            .split_once(" = ")
            .ok_or(format!("rule {n}: no ' = '"))?;
        let head = match head.strip_prefix("public ") {
            Some(h) => {
                public += 1;
                h
            }
            None => head,
        };
        let name = head
            .strip_prefix('<')
            .and_then(|h| h.strip_suffix('>'))
            .ok_or(format!("bad rule name {head}"))?;
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!("bad rule name {name}"));
        }
        if !defined.insert(name.to_string()) {
            return Err(format!("rule {name} defined twice"));
        }
        let mut stack = vec![];
        let mut chars = body.chars().peekable();
        let mut token = String::new();
        let flush = |token: &mut String| -> Result<(), String> {
            if !token.is_empty() {
                if token.chars().any(|c| "+*/\\\"{}=;".contains(c))
                    || token.chars().any(|c| c.is_uppercase())
                {
                    return Err(format!("bad token '{token}'"));
                }
                token.clear();
            }
            Ok(())
        };
        while let Some(c) = chars.next() {
            match c {
                '(' | '[' => {
                    flush(&mut token)?;
                    stack.push(c)
                }
                ')' | ']' => {
                    flush(&mut token)?;
                    let o = stack.pop().ok_or(format!("{name}: unbalanced '{c}'"))?;
                    if (o == '(') != (c == ')') {
                        return Err(format!("{name}: '{o}' closed by '{c}'"));
                    }
                }
                '<' => {
                    flush(&mut token)?;
                    let r: String = chars.by_ref().take_while(|&c| c != '>').collect();
                    if r != "NULL" && r != "VOID" {
                        referenced.insert(r);
                    }
                }
                '|' | ' ' => flush(&mut token)?,
                '>' => return Err(format!("{name}: stray '>'")),
                c => token.push(c),
            }
        }
        flush(&mut token)?;
        if !stack.is_empty() {
            return Err(format!("{name}: unclosed {stack:?}"));
        }
    }
    if public != 1 || !defined.contains("command") {
        return Err("need exactly one public <command>".into());
    }
    if let Some(r) = referenced.iter().find(|r| !defined.contains(*r)) {
        return Err(format!("rule <{r}> referenced but not defined"));
    }
    Ok(())
}

#[test]
fn jsgf_grammars_pass_the_checker() {
    for f in FIXTURES {
        for lang in Lang::ALL {
            let spec = spec(f);
            let g = jsgf(&spec, lang).unwrap();
            check_jsgf(&g).unwrap_or_else(|e| panic!("{f} {lang}: {e}\n{g}"));
            for i in &spec.intents {
                assert!(g.contains(&format!("<{}>", i.name)));
            }
        }
    }
}

#[test]
fn jsgf_checker_rejects_broken_grammars() {
    let ok = "#JSGF V1.0;\ngrammar skillmesh;\npublic <command> = <a>;\n<a> = hello [world];\n";
    assert!(check_jsgf(ok).is_ok());
    for bad in [
        "#JSGF V1.0;\ngrammar skillmesh;\npublic <command> = <a>;\n<a> = hello [world;\n",
        "#JSGF V1.0;\ngrammar skillmesh;\npublic <command> = <b>;\n<a> = hello;\n",
        "#JSGF V1.0;\ngrammar skillmesh;\npublic <command> = <a>;\n<a> = b+;\n",
        "grammar skillmesh;\npublic <command> = <a>;\n<a> = x;\n",
    ] {
        assert!(check_jsgf(bad).is_err(), "{bad}");
    }
}

#[test]
fn jsgf_tokens_speak_grades_and_drop_punctuation() {
    assert_eq!(jsgf_tokens("EdelGold B-"), ["edelgold", "b", "minus"]);
    assert_eq!(
        jsgf_tokens("EdelGold B+ (housing)"),
        ["edelgold", "b", "plus", "housing"]
    );
    assert_eq!(jsgf_tokens("Würfel!"), ["würfel"]);
}

/// A JSGF expansion, parsed for matching.
#[derive(Debug)]
enum Jsgf {
    Tok(String),
    Rule(String),
    Seq(Vec<Jsgf>),
    Alt(Vec<Jsgf>),
    Opt(Box<Jsgf>),
    Null,
}

fn parse_expansion(chars: &[char], pos: &mut usize, close: Option<char>) -> Jsgf {
    let mut alts = vec![];
    let mut seq = vec![];
    while *pos < chars.len() {
        let c = chars[*pos];
        match c {
            ' ' => *pos += 1,
            '|' => {
                *pos += 1;
                alts.push(Jsgf::Seq(std::mem::take(&mut seq)));
            }
            '(' | '[' => {
                *pos += 1;
                let inner = parse_expansion(chars, pos, Some(if c == '(' { ')' } else { ']' }));
                seq.push(if c == '[' {
                    Jsgf::Opt(Box::new(inner))
                } else {
                    inner
                });
            }
            ')' | ']' => {
                assert_eq!(Some(c), close);
                *pos += 1;
                break;
            }
            '<' => {
                let end = chars[*pos..].iter().position(|&x| x == '>').unwrap() + *pos;
                let name: String = chars[*pos + 1..end].iter().collect();
                *pos = end + 1;
                seq.push(if name == "NULL" {
                    Jsgf::Null
                } else {
                    Jsgf::Rule(name)
                });
            }
            _ => {
                let start = *pos;
                while *pos < chars.len() && !" |()[]<".contains(chars[*pos]) {
                    *pos += 1;
                }
                seq.push(Jsgf::Tok(chars[start..*pos].iter().collect()));
            }
        }
    }
    alts.push(Jsgf::Seq(seq));
    if alts.len() == 1 {
        alts.pop().unwrap()
    } else {
        Jsgf::Alt(alts)
    }
}

/// Positions reachable after matching `e` from each of `starts`.
fn advance(
    e: &Jsgf,
    rules: &std::collections::HashMap<String, Jsgf>,
    words: &[String],
    starts: BTreeSet<usize>,
) -> BTreeSet<usize> {
    match e {
        Jsgf::Null => starts,
        Jsgf::Tok(t) => starts
            .into_iter()
            .filter(|&p| words.get(p) == Some(t))
            .map(|p| p + 1)
            .collect(),
        Jsgf::Rule(r) => advance(&rules[r], rules, words, starts),
        Jsgf::Seq(s) => s
            .iter()
            .fold(starts, |acc, x| advance(x, rules, words, acc)),
        Jsgf::Alt(a) => a
            .iter()
            .flat_map(|x| advance(x, rules, words, starts.clone()))
            .collect(),
        Jsgf::Opt(x) => {
            let mut out = advance(x, rules, words, starts.clone());
            out.extend(starts);
            out
        }
    }
}

#[test]
fn jsgf_grammar_accepts_every_generated_sentence_and_rejects_others() {
    use skillmesh_nlu::generate::generate;
    for f in FIXTURES {
        for lang in Lang::ALL {
            let spec = spec(f);
            let g = jsgf(&spec, lang).unwrap();
            let mut rules = std::collections::HashMap::new();
            for line in g.lines().filter(|l| l.contains(" = ")) {
                let line = line.trim().trim_end_matches(';');
                let (head, body) = line.split_once(" = ").unwrap();
                let name = head
                    .trim_start_matches("public ")
                    .trim_matches(|c| c == '<' || c == '>')
                    .to_string();
                let chars: Vec<char> = body.chars().collect();
                rules.insert(name, parse_expansion(&chars, &mut 0, None));
            }
            let accepts = |sentence: &str| {
                let words = jsgf_tokens(sentence);
                advance(&rules["command"], &rules, &words, [0].into()).contains(&words.len())
            };
            let samples = generate(&spec, &GenerateOptions::default()).unwrap();
            let mut checked = 0;
            for s in samples
                .iter()
                .filter(|s| s.lang == lang && s.intent != "none")
            {
                assert!(accepts(&s.text), "{f} {lang}: grammar rejects {:?}", s.text);
                checked += 1;
            }
            assert!(checked > 100);
            assert!(!accepts("what is the weather like on mars"));
            assert!(!accepts(""));
        }
    }
}
