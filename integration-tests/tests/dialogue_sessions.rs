//! The dialogue over the real mesh (issue 7): every service and simulated adapter is its own
//! process; the worker types into `skillmesh chat --json`; the KB is checked after each step.
//!
//! A step is one `chat` run with one utterance (the session lives in the dialogue service, so
//! the next `chat` run continues it). When the NLU's confidence is in the middle band the
//! dialogue asks "You want me to ...?"; `say` then answers yes, because which sentences land
//! there moves as the NLU improves — the confirmation itself is tested on its own.

use serde_json::Value;
use skillmesh_integration_tests::*;
use std::collections::BTreeMap;
use std::path::Path;

const BIN: &str = env!("CARGO_BIN_EXE_skillmesh");
const SPEED: f64 = 60.0;

/// An instance as the KB shows it: properties by name and concepts.
struct Shown {
    props: BTreeMap<String, Value>,
    concepts: Vec<String>,
    ancestors: Vec<String>,
}

impl Shown {
    fn str(&self, name: &str) -> Option<&str> {
        self.props.get(name).and_then(|v| v.as_str())
    }
    fn int(&self, name: &str) -> Option<i64> {
        self.props.get(name).and_then(|v| v.as_i64())
    }
    fn is(&self, concept: &str) -> bool {
        self.concepts.iter().chain(&self.ancestors).any(|c| c == concept)
    }
}

fn show(mesh: &Mesh, id: &str) -> Shown {
    let v = mesh.cli_json(&["kb", "show", id, "--json"]);
    let props = v["properties"]
        .as_array()
        .unwrap_or_else(|| panic!("`kb show {id}` has no properties: {v}"))
        .iter()
        .filter_map(|p| Some((p["name"].as_str()?.to_string(), p["value"].clone())))
        .collect();
    let list = |k: &str| -> Vec<String> {
        v[k].as_array()
            .map(|a| a.iter().filter_map(|c| c.as_str().map(str::to_string)).collect())
            .unwrap_or_default()
    };
    Shown {
        props,
        concepts: list("concepts"),
        ancestors: list("ancestors"),
    }
}

fn location(mesh: &Mesh, id: &str) -> String {
    show(mesh, id).str("location").unwrap_or_default().to_string()
}

fn system(events: &[Value]) -> Vec<&Value> {
    events.iter().filter(|e| e["type"] == "system").collect()
}

fn kinds(events: &[Value]) -> Vec<String> {
    system(events)
        .iter()
        .map(|e| format!("{}: {}", e["kind"].as_str().unwrap_or("?"), e["text"].as_str().unwrap_or("")))
        .collect()
}

/// Robot nodes that finished, as (robot, skill).
fn nodes_finished(events: &[Value]) -> Vec<(String, String)> {
    events
        .iter()
        .filter(|e| e["type"] == "node" && e["state"] == "finished")
        .map(|e| {
            (
                e["robot"].as_str().unwrap_or_default().to_string(),
                e["skill"].as_str().unwrap_or_default().to_string(),
            )
        })
        .collect()
}

fn yes(lang: &str) -> &'static str {
    if lang == "de" {
        "ja"
    } else {
        "yes"
    }
}

/// One utterance in its own `chat` run; a mid-confidence confirmation is answered yes. The
/// chat must end well (every job it saw succeeded).
fn say(mesh: &Mesh, session: &str, lang: &str, text: &str) -> Vec<Value> {
    let (mut events, ok) = mesh.chat(session, Some(lang), &[text]);
    assert!(ok, "`{text}`: chat failed: {:#?}", kinds(&events));
    if system(&events).last().is_some_and(|e| e["kind"] == "confirm") {
        let (more, ok) = mesh.chat(session, Some(lang), &[yes(lang)]);
        assert!(ok, "`{text}` confirmed: chat failed: {:#?}", kinds(&more));
        events.extend(more);
    }
    events
}

/// `say`, and the request must have become a job that succeeded and was told.
fn job_done(mesh: &Mesh, session: &str, lang: &str, text: &str) -> Vec<Value> {
    let events = say(mesh, session, lang, text);
    let s = system(&events);
    assert!(
        s.iter().any(|e| e["kind"] == "announce"),
        "`{text}`: a plan is announced: {:#?}",
        kinds(&events)
    );
    assert!(
        events.iter().any(|e| e["type"] == "job" && e["state"] == "succeeded"),
        "`{text}`: the job succeeded: {:#?}",
        kinds(&events)
    );
    assert!(
        s.iter().any(|e| e["kind"] == "done"),
        "`{text}`: its end is told: {:#?}",
        kinds(&events)
    );
    events
}

/// The screws at the worker's place that were not there before.
fn screws_at(mesh: &Mesh, place: &str) -> Vec<String> {
    let found = mesh.cli_json(&["kb", "find", "WatchScrew", "--where", &format!("location={place}"), "--json"]);
    found
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|f| f["id"].as_str().map(str::to_string))
        .collect()
}

/// Sentences of one language for the §7.5 session.
struct Script {
    lang: &'static str,
    housing: &'static str,
    clockwork: &'static str,
    screws: &'static str,
    screwed_in: &'static str,
    glue: &'static str,
    band: &'static str,
    band_on: &'static str,
    ship: &'static str,
}

const EN: Script = Script {
    lang: "en",
    housing: "Please bring me the EdelGold B-",
    clockwork: "I need a Precise Clock A3",
    screws: "Hand me the appropriate screws",
    screwed_in: "I have screwed the clockwork in",
    glue: "Glue a Crystalclear 45mm cover glass to my current workpiece.",
    band: "Supply me with a set of brown leather band.",
    band_on: "The band is attached.",
    ship: "Send the finished watch to the customer.",
};

const DE: Script = Script {
    lang: "de",
    housing: "Bitte bring mir das EdelGold B-",
    clockwork: "Ich brauche ein Precise Clock A3",
    screws: "Gib mir die passenden Schrauben",
    screwed_in: "Ich habe das Uhrwerk eingeschraubt",
    glue: "Klebe ein Crystalclear 45mm Deckglas auf mein aktuelles Werkstück.",
    band: "Bring mir ein braunes Lederarmband.",
    band_on: "Das Armband ist dran.",
    ship: "Versende die fertige Uhr an den Kunden.",
};

/// Thesis §7.5: the wristwatch built together, with the KB right after every step.
fn worker_session(name: &str, sc: &Script) {
    let mesh = Mesh::start(Path::new(BIN), name, "mrk40", SPEED);
    let (w, lang) = ("worker-75", sc.lang);
    let housing = "edelgold_b_minus";
    assert_eq!(location(&mesh, housing), "storage");
    let screws_before = screws_at(&mesh, "workbench");

    // 1. The housing comes to the workbench.
    job_done(&mesh, w, lang, sc.housing);
    assert_eq!(location(&mesh, housing), "workbench");

    // 2. The clockwork.
    job_done(&mesh, w, lang, sc.clockwork);
    assert_eq!(location(&mesh, "precise_clock_a3"), "workbench");

    // 3. The screws that fit the workpiece (the KB finds them, the workpiece is grounded).
    let ev = job_done(&mesh, w, lang, sc.screws);
    let new_screws: Vec<String> = screws_at(&mesh, "workbench")
        .into_iter()
        .filter(|s| !screws_before.contains(s))
        .collect();
    assert_eq!(new_screws.len(), 1, "one set of screws arrived: {new_screws:?}; {:#?}", kinds(&ev));

    // 4. The worker screws the clockwork in and says so: the KB records the join.
    let ev = say(&mesh, w, lang, sc.screwed_in);
    let clockwork = show(&mesh, "precise_clock_a3");
    assert_eq!(clockwork.str("joined_to"), Some(housing), "{:#?}", kinds(&ev));
    assert_eq!(clockwork.str("location"), Some(housing));
    assert!(!show(&mesh, housing).is("FinishedWristwatch"), "not finished yet");

    // 5. YuMi glues the cover glass on; the housing comes back to the worker.
    let ev = job_done(&mesh, w, lang, sc.glue);
    assert!(
        nodes_finished(&ev).iter().any(|(r, s)| r == "yumi_1" && s == "glue"),
        "YuMi glued: {:?}",
        nodes_finished(&ev)
    );
    let glass = show(&mesh, "crystalclear_45mm");
    assert_eq!(glass.str("joined_to"), Some(housing));
    assert_eq!(glass.str("location"), Some(housing));
    assert_eq!(location(&mesh, housing), "workbench");
    assert_eq!(location(&mesh, "precise_clock_a3"), housing, "the clockwork stays in the housing");

    // 6. The band.
    job_done(&mesh, w, lang, sc.band);
    assert_eq!(location(&mesh, "brown_leather_band"), "workbench");

    // 7. The worker attaches the band: the watch is finished.
    let ev = say(&mesh, w, lang, sc.band_on);
    let band = show(&mesh, "brown_leather_band");
    assert_eq!(band.str("joined_to"), Some(housing), "{:#?}", kinds(&ev));
    assert_eq!(band.str("location"), Some(housing));
    assert!(show(&mesh, housing).is("FinishedWristwatch"), "the watch is finished: {:#?}", kinds(&ev));

    // 8. Shipping: the gold finish is inspected for scratches on the way.
    let ev = job_done(&mesh, w, lang, sc.ship);
    let ran = nodes_finished(&ev);
    assert!(ran.iter().any(|(_, s)| s == "inspect"), "an inspection ran: {ran:?}");
    assert_eq!(location(&mesh, housing), "shipping");
    for part in ["precise_clock_a3", "crystalclear_45mm", "brown_leather_band"] {
        assert_eq!(location(&mesh, part), housing, "{part} travels inside the watch");
    }
}

#[test]
fn the_worker_session_of_7_5_in_english() {
    worker_session("dlg-75-en", &EN);
}

#[test]
fn the_worker_session_of_7_5_in_german() {
    worker_session("dlg-75-de", &DE);
}
