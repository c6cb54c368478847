//! The NLU gateway over the real bus, in the real mesh: parsing in both languages with slot
//! and character span, retraining in the running service when the KB gains an instance,
//! the three exports, and the offline eval command.

use skillmesh_integration_tests::*;
use skillmesh_proto::kb::{Change, ChangeSet, InstanceDef};
use skillmesh_proto::keys;
use skillmesh_proto::nlu::{ModelEvent, ParseReply, ParseRequest};
use skillmesh_proto::service::UpdateReply;
use std::path::Path;
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");

/// The entity filling `slot`, if any.
fn slot<'a>(parse: &'a serde_json::Value, slot: &str) -> Option<&'a serde_json::Value> {
    parse["entities"]
        .as_array()?
        .iter()
        .find(|e| e["slot"] == slot)
}

/// The characters [start, end) of `text`.
fn chars(text: &str, start: u64, end: u64) -> String {
    text.chars()
        .skip(start as usize)
        .take((end - start) as usize)
        .collect()
}

/// Checks that `text` is well-formed XML: one root, every element closed in order, quoted
/// attributes, no stray `<` or `&`. (The engine's own tests validate with a full parser.)
fn well_formed_xml(text: &str) -> Result<(), String> {
    let mut stack: Vec<String> = vec![];
    let mut roots = 0;
    let mut rest = text;
    let mut line = 1;
    while let Some(i) = rest.find(['<', '&']) {
        line += rest[..i].matches('\n').count();
        let (head, tail) = rest.split_at(i);
        if !head.trim().is_empty() && stack.is_empty() {
            return Err(format!("line {line}: text outside the root element"));
        }
        if let Some(t) = tail.strip_prefix('&') {
            let end = t
                .find(';')
                .ok_or(format!("line {line}: unterminated entity"))?;
            let name = &t[..end];
            let known =
                ["amp", "lt", "gt", "quot", "apos"].contains(&name) || name.starts_with('#');
            if !known {
                return Err(format!("line {line}: unknown entity &{name};"));
            }
            rest = &t[end + 1..];
            continue;
        }
        let (close, skip) = if tail.starts_with("<?") {
            ("?>", true)
        } else if tail.starts_with("<!--") {
            ("-->", true)
        } else if tail.starts_with("<![CDATA[") {
            ("]]>", true)
        } else {
            (">", false)
        };
        let end = tail
            .find(close)
            .ok_or(format!("line {line}: unterminated markup"))?;
        let tag = &tail[1..end];
        line += tag.matches('\n').count();
        rest = &tail[end + close.len()..];
        if skip {
            continue;
        }
        if tag.contains('<') {
            return Err(format!("line {line}: `<` inside a tag"));
        }
        if let Some(name) = tag.strip_prefix('/') {
            match stack.pop() {
                Some(open) if open == name.trim() => {}
                other => return Err(format!("line {line}: </{name}> closes {other:?}")),
            }
            continue;
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name = body.split_whitespace().next().unwrap_or_default();
        if name.is_empty() {
            return Err(format!("line {line}: empty tag"));
        }
        if body.matches('"').count() % 2 != 0 {
            return Err(format!("line {line}: unbalanced quotes in <{name}>"));
        }
        if stack.is_empty() {
            roots += 1;
        }
        if !self_closing {
            stack.push(name.to_string());
        }
    }
    if !rest.trim().is_empty() {
        return Err("text after the root element".into());
    }
    match (stack.is_empty(), roots) {
        (true, 1) => Ok(()),
        (false, _) => Err(format!("unclosed elements {stack:?}")),
        (true, n) => Err(format!("{n} root elements")),
    }
}

/// A housing the KB does not hold at start, as a worker's supervisor would enter it.
fn new_housing() -> InstanceDef {
    serde_json::from_value(serde_json::json!({
        "id": "nordlicht_n7",
        "concepts": ["BergerHousing"],
        "labels": {"en": ["Nordlicht N7", "Nordlicht N7 housing"], "de": ["Nordlicht N7"]},
        "properties": {
            "location": "storage",
            "weight_g": 130,
            "finish": "steel",
            "hc_diameter_mm": 38,
            "glass_diameter_mm": 40,
            "lug_width_mm": 18,
            "screw_diameter_mm": 1.2,
            "hole_depth_mm": 4.0
        }
    }))
    .expect("a valid instance definition")
}

async fn parse(bus: &skillmesh_bus::Bus, text: &str) -> ParseReply {
    bus.query(
        keys::NLU_PARSE,
        &ParseRequest {
            text: text.into(),
            lang: None,
            intents: vec![],
        },
        Duration::from_secs(10),
    )
    .await
    .unwrap_or_else(|e| panic!("parse {text:?}: {e}"))
}

#[tokio::test(flavor = "multi_thread")]
async fn nlu_parses_exports_and_retrains_on_a_kb_change_over_the_bus() {
    let mesh = Mesh::start(Path::new(BIN), "nlu-service", "mrk40", 50.0);

    // English: the thesis's first example (§7.5), with slot, value and character span.
    let text = "Please bring me the EdelGold B-";
    let en = mesh.cli_json(&["nlu", "parse", text, "--json"]);
    assert_eq!(en["intent"], "bring_object", "{en:#}");
    assert_eq!(en["language"], "en", "{en:#}");
    let object = slot(&en, "object").unwrap_or_else(|| panic!("no object: {en:#}"));
    assert_eq!(object["value"], "edelgold_b_minus", "{en:#}");
    let (start, end) = (
        object["start"].as_u64().unwrap(),
        object["end"].as_u64().unwrap(),
    );
    assert_eq!(chars(text, start, end), "EdelGold B-", "{en:#}");
    assert_eq!(object["text"], "EdelGold B-");
    assert!(en["confidence"].as_f64().unwrap() > 0.5, "{en:#}");
    let first_version = en["model_version"].as_u64().unwrap();

    // German, language detected: inflection, article and the kind after the name.
    let de_text = "Bring mir bitte das EdelGold B- Gehäuse";
    let de = mesh.cli_json(&["nlu", "parse", de_text, "--json"]);
    assert_eq!(de["intent"], "bring_object", "{de:#}");
    assert_eq!(de["language"], "de", "{de:#}");
    let object = slot(&de, "object").unwrap_or_else(|| panic!("no object: {de:#}"));
    assert_eq!(object["value"], "edelgold_b_minus", "{de:#}");
    let said = chars(
        de_text,
        object["start"].as_u64().unwrap(),
        object["end"].as_u64().unwrap(),
    );
    assert!(said.starts_with("EdelGold B-"), "span {said:?}: {de:#}");
    // The language can also be given.
    let given = mesh.cli_json(&[
        "nlu",
        "parse",
        "Hol mir das Stahlarmband",
        "--lang",
        "de",
        "--json",
    ]);
    assert_eq!(given["language"], "de");
    assert_eq!(
        slot(&given, "object").unwrap()["value"],
        "steel_band",
        "{given:#}"
    );

    // Before the KB knows it, the new housing's name fills no slot with its id.
    let bus = mesh.bus().await;
    let sentence = "Please bring me the Nordlicht N7";
    let before = parse(&bus, sentence).await;
    assert!(
        before.entities.iter().all(|e| e.value != "nordlicht_n7"),
        "{before:?}"
    );

    // Add it through the KB service; the NLU retrains without a restart.
    let models = bus
        .subscribe::<ModelEvent>(keys::NLU_MODEL)
        .await
        .expect("subscribe to model versions");
    let reply: UpdateReply = bus
        .query(
            keys::KB_UPDATE,
            &ChangeSet {
                expected_revision: None,
                changes: vec![Change::AddInstance {
                    instance: new_housing(),
                }],
            },
            Duration::from_secs(10),
        )
        .await
        .expect("the KB accepts the new housing");
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut announced = None;
    let mut latest = before.model_version;
    while latest <= first_version.max(before.model_version) {
        assert!(
            Instant::now() < deadline,
            "no new model version within 60 s after KB revision {} (nlu log:\n{})",
            reply.revision,
            mesh.log("nlu")
        );
        // Either the published event or a parse tells the new version.
        if let Ok(Some(ev)) = tokio::time::timeout(Duration::from_millis(500), models.recv()).await
        {
            if let Ok(ev) = ev.msg {
                if ev.version > first_version {
                    announced = Some(ev);
                }
            }
        }
        latest = latest.max(parse(&bus, sentence).await.model_version);
        if let Some(ev) = &announced {
            latest = latest.max(ev.version);
        }
    }
    if let Some(ev) = &announced {
        assert!(ev.kb_revision >= reply.revision, "{ev:?} after {reply:?}");
    }
    let after = mesh.cli_json(&["nlu", "parse", sentence, "--json"]);
    assert!(
        after["model_version"].as_u64().unwrap() > first_version,
        "{after:#}"
    );
    assert_eq!(after["intent"], "bring_object", "{after:#}");
    let object = slot(&after, "object").unwrap_or_else(|| panic!("no object: {after:#}"));
    assert_eq!(object["value"], "nordlicht_n7", "{after:#}");
    assert_eq!(
        chars(
            sentence,
            object["start"].as_u64().unwrap(),
            object["end"].as_u64().unwrap()
        ),
        "Nordlicht N7"
    );
    bus.close().await;

    // Rasa: YAML with version "3.1", intents with examples, the new label in the data.
    // (Exports go to files: `run_cli` reads the output only after the exit, and a pipe holds
    // less than an export.)
    let exports = scratch("nlu-export");
    let export = |format: &str, lang: Option<&str>| -> String {
        let file = exports.join(format!("{format}.out"));
        let mut args = vec![
            "nlu",
            "export",
            "--format",
            format,
            "-o",
            file.to_str().unwrap(),
        ];
        if let Some(l) = lang {
            args.extend(["--lang", l]);
        }
        let out = mesh.cli(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(&file).unwrap()
    };
    let rasa_text = export("rasa", None);
    let rasa: serde_yaml::Value = serde_yaml::from_str(&rasa_text).expect("rasa export is YAML");
    assert_eq!(rasa["version"].as_str(), Some("3.1"));
    let nlu = rasa["nlu"].as_sequence().expect("an nlu: list");
    let intents: Vec<&str> = nlu.iter().filter_map(|e| e["intent"].as_str()).collect();
    for want in [
        "bring_object",
        "move_object",
        "inspect_object",
        "affirm",
        "deny",
    ] {
        assert!(
            intents.contains(&want),
            "rasa intents {intents:?} lack {want}"
        );
    }
    let bring = nlu
        .iter()
        .find(|e| e["intent"].as_str() == Some("bring_object"))
        .unwrap();
    let examples = bring["examples"].as_str().unwrap();
    assert!(examples.contains("\"role\": \"object\"") || examples.contains("\"role\":\"object\""));
    assert!(
        rasa_text.contains("Nordlicht N7"),
        "the retrained corpus names the new housing"
    );

    // Mix (TRSX): well-formed XML with the intents.
    let trsx = export("mix", Some("de"));
    well_formed_xml(&trsx).unwrap_or_else(|e| panic!("TRSX is not well-formed: {e}"));
    assert!(
        trsx.contains("<intent name=\"bring_object\""),
        "{}",
        &trsx[..trsx.len().min(400)]
    );

    // JSGF grammar, to a file.
    let jsgf = export("jsgf", None);
    assert!(
        jsgf.starts_with("#JSGF"),
        "{}",
        &jsgf[..jsgf.len().min(200)]
    );
    assert!(jsgf.contains("public <"), "a public rule");

    // An unknown format is refused with a message naming it.
    let out = mesh.cli(&["nlu", "export", "--format", "docx"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("docx"));
}

#[test]
fn nlu_eval_reports_the_figures_of_a_held_out_file() {
    let root = repo();
    let file = root.join("tasks/mrk40/eval/nlu.yaml");
    let cases: Vec<serde_yaml::Value> =
        serde_yaml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let report = cli_json(
        Path::new(BIN),
        &[
            "nlu",
            "eval",
            file.to_str().unwrap(),
            "--tasks",
            root.join("tasks/mrk40").to_str().unwrap(),
            "--kb",
            root.join("kb/mrk40").to_str().unwrap(),
            "--json",
        ],
    );
    assert_eq!(
        report["total"].as_u64(),
        Some(cases.len() as u64),
        "{report:#}"
    );
    let intent = report["intent_accuracy"].as_f64().unwrap();
    let entities = report["entity_exact_rate"].as_f64().unwrap();
    assert!(intent >= 0.95, "intent accuracy {intent}: {report:#}");
    assert!(
        entities >= 0.90,
        "entity exact match {entities}: {report:#}"
    );
    let bands = report["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 3);
    let counted: u64 = bands.iter().map(|b| b["count"].as_u64().unwrap()).sum();
    assert_eq!(counted, cases.len() as u64);
    // Misses are listed with what was expected.
    let misses = report["misses"].as_array().unwrap();
    let wrong = cases.len() as u64 - report["entity_exact"].as_u64().unwrap();
    assert!(misses.len() as u64 >= wrong);

    // The study scenario through the same command.
    let study = cli_json(
        Path::new(BIN),
        &[
            "nlu",
            "eval",
            root.join("tasks/study/eval/nlu.yaml").to_str().unwrap(),
            "--tasks",
            root.join("tasks/study").to_str().unwrap(),
            "--kb",
            root.join("kb/study").to_str().unwrap(),
            "--json",
        ],
    );
    assert!(
        study["intent_accuracy"].as_f64().unwrap() >= 0.95,
        "{study:#}"
    );
    assert!(
        study["entity_exact_rate"].as_f64().unwrap() >= 0.90,
        "{study:#}"
    );

    // A file that is not an eval set is refused with its name.
    let bad = run_cli(
        Path::new(BIN),
        &[
            "nlu",
            "eval",
            root.join("kb/mrk40/instances.yaml").to_str().unwrap(),
            "--tasks",
            root.join("tasks/mrk40").to_str().unwrap(),
            "--kb",
            root.join("kb/mrk40").to_str().unwrap(),
        ],
    );
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("instances.yaml"));
}
