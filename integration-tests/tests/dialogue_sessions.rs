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
const SPEED: f64 = 100.0;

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
        self.concepts
            .iter()
            .chain(&self.ancestors)
            .any(|c| c == concept)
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
            .map(|a| {
                a.iter()
                    .filter_map(|c| c.as_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default()
    };
    Shown {
        props,
        concepts: list("concepts"),
        ancestors: list("ancestors"),
    }
}

fn location(mesh: &Mesh, id: &str) -> String {
    show(mesh, id)
        .str("location")
        .unwrap_or_default()
        .to_string()
}

fn system(events: &[Value]) -> Vec<&Value> {
    events.iter().filter(|e| e["type"] == "system").collect()
}

fn kinds(events: &[Value]) -> Vec<String> {
    system(events)
        .iter()
        .map(|e| {
            format!(
                "{}: {}",
                e["kind"].as_str().unwrap_or("?"),
                e["text"].as_str().unwrap_or("")
            )
        })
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
    if system(&events)
        .last()
        .is_some_and(|e| e["kind"] == "confirm")
    {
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
        events
            .iter()
            .any(|e| e["type"] == "job" && e["state"] == "succeeded"),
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
    let screws_before = mesh.instances_at("WatchScrew", "workbench");

    // 1. The housing comes to the workbench.
    job_done(&mesh, w, lang, sc.housing);
    assert_eq!(location(&mesh, housing), "workbench");

    // 2. The clockwork.
    job_done(&mesh, w, lang, sc.clockwork);
    assert_eq!(location(&mesh, "precise_clock_a3"), "workbench");

    // 3. The screws that fit the workpiece (the KB finds them, the workpiece is grounded).
    let ev = job_done(&mesh, w, lang, sc.screws);
    let new_screws: Vec<String> = mesh
        .instances_at("WatchScrew", "workbench")
        .into_iter()
        .filter(|s| !screws_before.contains(s))
        .collect();
    assert_eq!(
        new_screws.len(),
        1,
        "one set of screws arrived: {new_screws:?}; {:#?}",
        kinds(&ev)
    );

    // 4. The worker screws the clockwork in and says so: the KB records the join.
    let ev = say(&mesh, w, lang, sc.screwed_in);
    let clockwork = show(&mesh, "precise_clock_a3");
    assert_eq!(
        clockwork.str("joined_to"),
        Some(housing),
        "{:#?}",
        kinds(&ev)
    );
    assert_eq!(clockwork.str("location"), Some(housing));
    assert!(
        !show(&mesh, housing).is("FinishedWristwatch"),
        "not finished yet"
    );

    // 5. YuMi glues the cover glass on; the housing comes back to the worker.
    let ev = job_done(&mesh, w, lang, sc.glue);
    assert!(
        nodes_finished(&ev)
            .iter()
            .any(|(r, s)| r == "yumi_1" && s == "glue"),
        "YuMi glued: {:?}",
        nodes_finished(&ev)
    );
    let glass = show(&mesh, "crystalclear_45mm");
    assert_eq!(glass.str("joined_to"), Some(housing));
    assert_eq!(glass.str("location"), Some(housing));
    assert_eq!(location(&mesh, housing), "workbench");
    assert_eq!(
        location(&mesh, "precise_clock_a3"),
        housing,
        "the clockwork stays in the housing"
    );

    // 6. The band.
    job_done(&mesh, w, lang, sc.band);
    assert_eq!(location(&mesh, "brown_leather_band"), "workbench");

    // 7. The worker attaches the band: the watch is finished.
    let ev = say(&mesh, w, lang, sc.band_on);
    let band = show(&mesh, "brown_leather_band");
    assert_eq!(band.str("joined_to"), Some(housing), "{:#?}", kinds(&ev));
    assert_eq!(band.str("location"), Some(housing));
    assert!(
        show(&mesh, housing).is("FinishedWristwatch"),
        "the watch is finished: {:#?}",
        kinds(&ev)
    );

    // 8. Shipping: the gold finish is inspected for scratches on the way.
    let ev = job_done(&mesh, w, lang, sc.ship);
    let ran = nodes_finished(&ev);
    assert!(
        ran.iter().any(|(_, s)| s == "inspect"),
        "an inspection ran: {ran:?}"
    );
    assert_eq!(location(&mesh, housing), "shipping");
    for part in [
        "precise_clock_a3",
        "crystalclear_45mm",
        "brown_leather_band",
    ] {
        assert_eq!(
            location(&mesh, part),
            housing,
            "{part} travels inside the watch"
        );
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

/// The first sentence the running NLU scores in the confirmation band (0.5–0.8) as a task.
fn mid_confidence_sentence(mesh: &Mesh, candidates: &[&str]) -> String {
    let mut seen = vec![];
    for c in candidates {
        let p = mesh.cli_json(&["nlu", "parse", c, "--json"]);
        let conf = p["confidence"].as_f64().unwrap_or(0.0);
        let intent = p["intent"].as_str().unwrap_or("");
        if (0.5..0.8).contains(&conf) && !["none", "affirm", "deny", "cancel"].contains(&intent) {
            return c.to_string();
        }
        seen.push(format!("{c:?}: {intent} {conf:.2}"));
    }
    panic!("no candidate lands in the confirmation band: {seen:#?}");
}

/// §5.2.3/§5.2.4 on the real mesh: a missing parameter asked for and filled from a bare
/// answer; a mid-confidence parse confirmed, "no" → say it differently, nothing moves; a part
/// that is elsewhere (not at hand, or built into the watch) explained and the KB left right.
#[test]
fn enquiry_confirmation_and_objects_elsewhere() {
    let mesh = Mesh::start(Path::new(BIN), "dlg-enquiry", "mrk40", SPEED);
    let w = "worker-enq";

    // A missing parameter: the task's question, then a bare answer.
    // (The NLU may be unsure of so short a request; then it is confirmed first.)
    let ev = say(&mesh, w, "en", "Bring me something");
    let q = system(&ev).last().cloned().cloned().unwrap_or_default();
    assert_eq!(q["kind"], "question", "{:#?}", kinds(&ev));
    assert_eq!(q["awaiting_parameter"], "object", "{q}");
    assert!(
        q["text"]
            .as_str()
            .unwrap()
            .contains("What should I bring you?"),
        "{q}"
    );
    assert_eq!(location(&mesh, "brown_leather_band"), "storage");
    job_done(&mesh, w, "en", "the brown leather band");
    assert_eq!(location(&mesh, "brown_leather_band"), "workbench");

    // Mid confidence: confirmed; "no" → rephrase; the world unchanged.
    let sentence = mid_confidence_sentence(
        &mesh,
        &[
            "I need a Precise Clock A3",
            "I want the Crystalclear 40mm",
            "Get me the Berger Classic",
            "Fetch the black leather band",
            "Could I have the EdelGold A+",
            "the SilverLine C2 please",
        ],
    );
    let before: Vec<(String, String)> = [
        "precise_clock_a3",
        "crystalclear_40mm",
        "edelgold_b_minus",
        "black_leather_band",
    ]
    .iter()
    .map(|o| (o.to_string(), location(&mesh, o)))
    .collect();
    let (ev, ok) = mesh.chat(w, Some("en"), &[&sentence, "no"]);
    assert!(ok, "{:#?}", kinds(&ev));
    let s = system(&ev);
    assert!(
        s.iter()
            .any(|e| e["kind"] == "confirm"
                && e["text"].as_str().unwrap().starts_with("You want me to")),
        "`{sentence}` is confirmed: {:#?}",
        kinds(&ev)
    );
    assert_eq!(
        s.last().unwrap()["kind"],
        "rephrase",
        "after no: {:#?}",
        kinds(&ev)
    );
    assert!(
        !ev.iter().any(|e| e["type"] == "job"),
        "nothing ran: {:#?}",
        kinds(&ev)
    );
    for (o, at) in &before {
        assert_eq!(&location(&mesh, o), at, "{o} did not move");
    }

    // A part that is not at hand cannot have been screwed in.
    job_done(&mesh, w, "en", "Please bring me the EdelGold B-");
    let ev = say(&mesh, w, "en", "I have screwed the Precise Clock A3 in");
    let t = kinds(&ev).join("\n");
    assert!(t.contains("not at your place"), "{t}");
    let clockwork = show(&mesh, "precise_clock_a3");
    assert_eq!(clockwork.str("location"), Some("storage"));
    assert_eq!(clockwork.str("joined_to"), None);

    // Once delivered and screwed in, it is part of the housing and cannot be fetched alone.
    job_done(&mesh, w, "en", "I need a Precise Clock A3");
    say(&mesh, w, "en", "I have screwed the clockwork in");
    assert_eq!(
        show(&mesh, "precise_clock_a3").str("joined_to"),
        Some("edelgold_b_minus")
    );
    let ev = say(&mesh, w, "en", "Bring me the Precise Clock A3");
    let t = kinds(&ev).join("\n");
    assert!(t.contains("part of the EdelGold B-"), "explained: {t}");
    assert_eq!(
        system(&ev).last().unwrap()["kind"],
        "question",
        "asked again: {t}"
    );
    let (ev2, ok) = mesh.chat(w, Some("en"), &["cancel"]);
    assert!(ok, "{:#?}", kinds(&ev2));
    assert!(
        !ev.iter().chain(&ev2).any(|e| e["type"] == "job"),
        "nothing ran: {t}"
    );
    assert_eq!(location(&mesh, "precise_clock_a3"), "edelgold_b_minus");
}

/// The study pieces attached to a workpiece.
fn attached(mesh: &Mesh, workpiece: &str) -> Vec<String> {
    mesh.cli_json(&[
        "kb",
        "find",
        "StudyPiece",
        "--where",
        &format!("attached_to={workpiece}"),
        "--json",
    ])
    .as_array()
    .unwrap()
    .iter()
    .filter_map(|f| f["id"].as_str().map(str::to_string))
    .collect()
}

/// Appendix A.1's snake rule, independently: from the piece added last step in the direction
/// until a free cell.
fn snake(occupied: &[(i64, i64)], last: (i64, i64), step: (i64, i64)) -> (i64, i64) {
    let mut c = (last.0 + step.0, last.1 + step.1);
    while occupied.contains(&c) {
        c = (c.0 + step.0, c.1 + step.1);
    }
    c
}

/// A join by the study's robots: exactly one new piece, in the cell the snake rule gives,
/// recorded as the piece added last.
fn join_step(mesh: &Mesh, w: &str, text: &str, step: (i64, i64), painted: Option<&str>) -> String {
    let wp = "workpiece_1";
    let before = attached(mesh, wp);
    let cells: Vec<(i64, i64)> = before
        .iter()
        .map(|p| {
            let s = show(mesh, p);
            (s.int("grid_x").unwrap(), s.int("grid_y").unwrap())
        })
        .collect();
    let last_id = show(mesh, wp)
        .str("last_added")
        .unwrap_or("start_piece")
        .to_string();
    let last = show(mesh, &last_id);
    let from = (
        last.int("grid_x").unwrap_or(0),
        last.int("grid_y").unwrap_or(0),
    );
    let ev = job_done(mesh, w, "en", text);
    let new: Vec<String> = attached(mesh, wp)
        .into_iter()
        .filter(|p| !before.contains(p))
        .collect();
    assert_eq!(
        new.len(),
        1,
        "`{text}` attached one piece: {new:?}; {:#?}",
        kinds(&ev)
    );
    let piece = show(mesh, &new[0]);
    let expected = snake(&cells, from, step);
    assert_eq!(
        (piece.int("grid_x"), piece.int("grid_y")),
        (Some(expected.0), Some(expected.1)),
        "`{text}`: {} from {from:?} by {step:?} over {cells:?}",
        new[0]
    );
    assert_eq!(piece.str("location"), Some(wp));
    assert_eq!(show(mesh, wp).str("last_added"), Some(new[0].as_str()));
    if let Some(colour) = painted {
        assert_eq!(
            piece.str("colour"),
            Some(colour),
            "{} keeps its paint",
            new[0]
        );
    }
    new[0].clone()
}

/// Chapter 8: a workpiece of four pieces painted, brought, glued and screwed around the start
/// piece by the snake rule (one step has to skip the start piece), then shipped. "Paint it
/// red" right after a delivery grounds "it" to the delivered ball.
#[test]
fn a_study_workpiece_grows_like_the_snake_and_is_shipped() {
    let mesh = Mesh::start(Path::new(BIN), "dlg-study", "study", SPEED);
    let w = "worker-study";
    let balls_here = || -> Vec<String> {
        mesh.cli_json(&[
            "kb",
            "find",
            "Ball",
            "--where",
            "location=workbench",
            "--json",
        ])
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|f| f["id"].as_str().map(str::to_string))
        .collect()
    };
    assert!(balls_here().is_empty());
    job_done(&mesh, w, "en", "Bring me a ball");
    let delivered = balls_here();
    assert_eq!(delivered.len(), 1, "{delivered:?}");
    let ball = delivered[0].clone();
    assert_eq!(show(&mesh, &ball).str("colour"), Some("black"));
    // "it" is the ball just delivered.
    job_done(&mesh, w, "en", "Paint it red");
    assert_eq!(show(&mesh, &ball).str("colour"), Some("red"));
    assert_eq!(location(&mesh, &ball), "workbench");

    let first = join_step(&mesh, w, "Glue it on the left", (-1, 0), Some("red"));
    assert_eq!(first, ball);
    job_done(&mesh, w, "en", "Bring me a cube");
    join_step(&mesh, w, "Screw it on the top", (0, 1), None);
    job_done(&mesh, w, "en", "Paint a cube yellow");
    join_step(&mesh, w, "Glue it on the right", (1, 0), Some("yellow"));
    // From the cell above the start piece downwards: the start piece is skipped.
    let last = join_step(&mesh, w, "Glue a ball at the bottom", (0, -1), None);
    let s = show(&mesh, &last);
    assert_eq!(
        (s.int("grid_x"), s.int("grid_y")),
        (Some(0), Some(-1)),
        "skipped the start piece"
    );
    assert_eq!(
        attached(&mesh, "workpiece_1").len(),
        5,
        "start piece and four pieces"
    );

    job_done(&mesh, w, "en", "Send the workpiece to the customer");
    assert_eq!(location(&mesh, "workpiece_1"), "shipping");
    for p in attached(&mesh, "workpiece_1") {
        assert_eq!(
            location(&mesh, &p),
            "workpiece_1",
            "{p} travels with the workpiece"
        );
    }
}

/// Two workers at once, each in their own session: "it" in each refers to its own last object.
#[test]
fn two_sessions_at_once_keep_their_own_memories() {
    let mesh = Mesh::start(Path::new(BIN), "dlg-two", "study", SPEED);
    let here = |concept: &str| -> Vec<String> {
        mesh.cli_json(&[
            "kb",
            "find",
            concept,
            "--where",
            "location=workbench",
            "--json",
        ])
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|f| f["id"].as_str().map(str::to_string))
        .collect()
    };
    std::thread::scope(|scope| {
        let a = scope.spawn(|| {
            job_done(&mesh, "worker-a", "en", "Bring me a ball");
            job_done(&mesh, "worker-a", "en", "Paint it red")
        });
        let b = scope.spawn(|| {
            job_done(&mesh, "worker-b", "en", "Bring me a cube");
            job_done(&mesh, "worker-b", "en", "Paint it blue")
        });
        let (ea, eb) = (a.join().unwrap(), b.join().unwrap());
        let ta = kinds(&ea).join("\n");
        let tb = kinds(&eb).join("\n");
        assert!(
            ta.contains("ball") && !ta.contains("cube"),
            "worker a paints the ball: {ta}"
        );
        assert!(
            tb.contains("cube") && !tb.contains("ball"),
            "worker b paints the cube: {tb}"
        );
    });
    let (balls, cubes) = (here("Ball"), here("Cube"));
    assert_eq!((balls.len(), cubes.len()), (1, 1), "{balls:?} {cubes:?}");
    assert_eq!(show(&mesh, &balls[0]).str("colour"), Some("red"));
    assert_eq!(show(&mesh, &cubes[0]).str("colour"), Some("blue"));
}
