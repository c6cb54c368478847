//! Odd inputs, eval bookkeeping and gazetteer behaviour.

use skillmesh_nlu::eval::{eval, EvalCase};
use skillmesh_nlu::gazetteer::Gazetteer;
use skillmesh_nlu::text::tokenize;
use skillmesh_nlu::{CorpusSpec, Lang, Model};

fn spec(name: &str) -> CorpusSpec {
    let dir = env!("CARGO_MANIFEST_DIR");
    CorpusSpec::from_yaml(&std::fs::read_to_string(format!("{dir}/tests/fixtures/{name}")).unwrap())
        .unwrap()
}

#[test]
fn odd_inputs_do_not_panic_and_land_low_or_none() {
    let m = Model::train(&spec("study.yaml")).unwrap();
    let long = "ball ".repeat(300);
    for t in [
        "",
        "   ",
        "?!.,;",
        "🤖🤖",
        "ääää ßß",
        long.as_str(),
        "{object} [x] (y|z)",
    ] {
        let p = m.parse(t, None);
        assert!(
            p.confidence.is_finite() && (0.0..=1.0).contains(&p.confidence),
            "{t:?}"
        );
        for e in &p.entities {
            assert!(e.start < e.end && e.end <= t.chars().count());
        }
    }
    let p = m.parse("", None);
    assert!(p.entities.is_empty());
}

#[test]
fn empty_spec_still_knows_the_builtin_intents() {
    let m = Model::train(&CorpusSpec::default()).unwrap();
    assert_eq!(m.intents(), ["affirm", "deny", "cancel", "none"]);
    assert_eq!(m.parse("yes please", Some(Lang::En)).intent, "affirm");
    assert_eq!(m.parse("nein", Some(Lang::De)).intent, "deny");
}

#[test]
fn eval_counts_confusions_and_bands() {
    let m = Model::train(&spec("study.yaml")).unwrap();
    let cases = vec![
        EvalCase {
            text: "paint the ball red".into(),
            lang: Some(Lang::En),
            intent: "paint_object".into(),
            entities: [
                ("object".to_string(), "ball".to_string()),
                ("colour".to_string(), "red".to_string()),
            ]
            .into(),
            unknown: Default::default(),
        },
        // Deliberately mislabelled: must show up as a confusion and a miss.
        EvalCase {
            text: "paint the ball red".into(),
            lang: Some(Lang::De),
            intent: "glue_object".into(),
            entities: Default::default(),
            unknown: Default::default(),
        },
    ];
    let r = eval(&m, &cases);
    assert_eq!((r.total, r.intent_correct, r.entity_exact), (2, 1, 1));
    assert_eq!(r.language_accuracy, Some(0.5));
    assert_eq!(r.confusions.len(), 1);
    assert_eq!(
        (
            r.confusions[0].expected.as_str(),
            r.confusions[0].predicted.as_str()
        ),
        ("glue_object", "paint_object")
    );
    assert_eq!(r.bands.iter().map(|b| b.count).sum::<usize>(), 2);
    assert_eq!(r.misses.len(), 1);
    let json = serde_json::to_string(&r).unwrap();
    assert!(json.contains("intent_accuracy"));
}

#[test]
fn gazetteer_fuzzy_partial_and_ambiguous() {
    let g = Gazetteer::build(&spec("mrk40.yaml"));
    let find = |t: &str| -> Vec<(String, Vec<String>)> {
        let toks = tokenize(t);
        g.find(&toks)
            .into_iter()
            .map(|m| {
                (
                    skillmesh_nlu::text::slice_chars(t, m.start, m.end),
                    m.candidates.into_iter().map(|c| c.value).collect(),
                )
            })
            .collect()
    };
    // Misrecognised letters within edit distance.
    assert_eq!(
        find("the Cristalclear 45mm"),
        vec![(
            "Cristalclear 45mm".to_string(),
            vec!["crystalclear_45mm".to_string()]
        )]
    );
    // A distinctive partial name resolves; a shared word alone does not.
    assert_eq!(
        find("the SilverLine please")[0].1,
        vec!["silverline_c2".to_string()]
    );
    assert!(find("the housing").is_empty());
    // A partial name two values share yields both candidates.
    let amb = find("the EdelGold");
    assert_eq!(amb.len(), 1);
    assert!(
        amb[0].1.contains(&"edelgold_b_minus".to_string())
            && amb[0].1.contains(&"edelgold_b_plus".to_string())
    );
    // German formal "Sie" is not a reference; "es" after "wäre" is an expletive.
    assert!(find("Können Sie das machen").is_empty());
    assert!(find("wäre es möglich").is_empty());
    assert_eq!(find("bring es weg")[0].1, vec!["@it".to_string()]);
}
