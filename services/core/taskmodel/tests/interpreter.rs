//! The interpreter: scopes, subtask calls, if, loops and their bound, parallel and selector
//! semantics, exceptions, serialization of a run mid-way, effects on a copy.
mod common;

use common::FakeKb;
use serde_json::{json, Value};
use skillmesh_taskmodel::classify::{classify_in, ITax};
use skillmesh_taskmodel::kb::{KbView, KbWorld, Overlay};
use skillmesh_taskmodel::run::{NodeStatus, RunStatus, SegmentStart};
use skillmesh_taskmodel::simulate::{simulate, SimOptions, TraceEnd};
use skillmesh_taskmodel::{unfold, Completion, Run, RunOptions, Step, TaskLibrary};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn lib() -> TaskLibrary {
    TaskLibrary::load_dir(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/lib"))
        .unwrap()
}

fn kb() -> FakeKb {
    FakeKb::default()
        .concept("Location", &[])
        .concept("Robot", &[])
        .concept("Ball", &[])
        .instance("bench", &["Location"], json!({}))
        .instance("dock", &["Location"], json!({}))
        .instance("shelf", &["Location"], json!({}))
        .instance("paint_station", &["Location"], json!({}))
        .instance(
            "ball",
            &["Ball"],
            json!({"location": "shelf", "colour": "black"}),
        )
        .instance("cube", &[], json!({"location": "shelf", "colour": "black"}))
}

fn args(pairs: &[(&str, Value)]) -> BTreeMap<String, Value> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect()
}

fn start(id: &str, a: &[(&str, Value)], b: &[(&str, Value)]) -> Run {
    Run::new(
        unfold(&lib(), id).unwrap(),
        args(a),
        args(b),
        RunOptions::default(),
    )
    .unwrap()
}

/// The parallel task `together` on the ball and the cube, painted at the paint station.
fn together() -> Run {
    start(
        "together",
        &[("a", json!("ball")), ("b", json!("cube"))],
        &[("spot", json!("paint_station"))],
    )
}

/// Drives a run to its end, completing every action with `success` and applying effects.
fn drive(run: &mut Run, world: &mut Overlay) -> (Vec<Step>, Step) {
    let mut seen = Vec::new();
    loop {
        let s = run.step(&*world);
        match &s {
            Step::Robot { actions } => {
                for a in actions.clone() {
                    for e in run
                        .complete(a.action_id, Completion::outcome("success"))
                        .unwrap()
                    {
                        world.apply(&e).unwrap();
                    }
                }
                seen.push(s);
            }
            Step::Say { .. } | Step::Log { .. } => seen.push(s),
            _ => return (seen, s),
        }
    }
}

#[test]
fn loop_with_counter_and_arithmetic() {
    let kb = kb();
    let mut run = start("counter", &[("n", json!(4))], &[]);
    let mut w = Overlay::new(&kb);
    let (seen, end) = drive(&mut run, &mut w);
    assert_eq!(end, Step::Done);
    assert_eq!(
        seen,
        vec![Step::Log {
            node_id: "report".into(),
            message: "counted 4, sum 20".into()
        }]
    );
    assert_eq!(run.variable("i"), Some(&json!(4)));
}

#[test]
fn endless_loop_hits_the_step_bound() {
    let kb = kb();
    let task = unfold(&lib(), "forever").unwrap();
    let mut run = Run::new(
        task,
        BTreeMap::new(),
        BTreeMap::new(),
        RunOptions {
            max_steps: 500,
            ..Default::default()
        },
    )
    .unwrap();
    match run.step(&kb) {
        Step::Error { message } => assert!(
            message.contains("did not terminate after 500 steps"),
            "{message}"
        ),
        other => panic!("expected the bound, got {other:?}"),
    }
    // the error is sticky
    assert!(matches!(run.step(&kb), Step::Error { .. }));
    assert!(matches!(run.status(), RunStatus::Error(_)));
}

#[test]
fn subtask_scopes_are_fresh_and_do_not_leak() {
    let kb = kb();
    let mut run = start("caller", &[("thing", json!("ball"))], &[]);
    let mut w = Overlay::new(&kb);
    let (seen, end) = drive(&mut run, &mut w);
    assert_eq!(end, Step::Done);
    let said: Vec<String> = seen
        .iter()
        .filter_map(|s| {
            if let Step::Say { text, .. } = s {
                Some(text.clone())
            } else {
                None
            }
        })
        .collect();
    // default of the optional parameter, then the value passed; caller's tmp untouched
    assert_eq!(
        said,
        [
            "ball is at bench, colour blue",
            "ball is at dock, colour red",
            "tmp is caller"
        ]
    );
    assert_eq!(run.variable("tmp"), Some(&json!("caller")));
    assert_eq!(run.variable("first/tmp"), Some(&json!("shelf")));
    // second call starts at the bench, where the first one left the ball
    assert_eq!(run.variable("second/tmp"), Some(&json!("bench")));
    assert_eq!(run.variable("second/colour"), Some(&json!("red")));
    assert!(run.variable("colour").is_none());
    // the overlay saw the moves; the KB did not
    assert_eq!(
        skillmesh_taskmodel::kb::location_of(&w, "ball").as_deref(),
        Some("dock")
    );
    assert_eq!(kb.property("ball", "location"), Some(json!("shelf")));
}

#[test]
fn outcome_transitions_and_handled_exceptions() {
    let kb = kb();
    let mut run = start("caller", &[("thing", json!("ball"))], &[]);
    let w = Overlay::new(&kb);
    // first call: succeed everything
    let mut n = 0;
    loop {
        match run.step(&w) {
            Step::Robot { actions } => {
                for a in actions {
                    n += 1;
                    // the 5th action is the second call's first move: a navigation error
                    let outcome = if n == 5 {
                        "navigation_error"
                    } else {
                        "success"
                    };
                    run.complete(a.action_id, Completion::outcome(outcome))
                        .unwrap();
                }
            }
            Step::Say { text, .. } if text.starts_with("handled") => {
                assert_eq!(text, "handled: fetching ball failed");
                break;
            }
            Step::Say { .. } => {}
            other => panic!("unexpected {other:?}"),
        }
    }
    assert_eq!(run.step(&w), Step::Done);
    assert_eq!(run.node_status("second/go"), NodeStatus::Failed);
    // an undeclared outcome is refused
    let mut run = start("caller", &[("thing", json!("ball"))], &[]);
    let Step::Robot { actions } = run.step(&w) else {
        panic!()
    };
    let err = run
        .complete(actions[0].action_id, Completion::outcome("exploded"))
        .unwrap_err();
    assert!(err.contains("no outcome `exploded`"), "{err}");
    assert!(run.complete(999, Completion::outcome("success")).is_err());
}

#[test]
fn unhandled_exception_stops_the_run() {
    let kb = kb();
    let mut run = start(
        "fetch",
        &[("object", json!("ball")), ("to", json!("bench"))],
        &[],
    );
    let w = Overlay::new(&kb);
    let Step::Robot { actions } = run.step(&w) else {
        panic!()
    };
    run.complete(actions[0].action_id, Completion::outcome("error"))
        .unwrap();
    match run.step(&w) {
        Step::Exception(c) => {
            assert_eq!(c.node_id, "oops");
            assert_eq!(c.message, "fetching ball failed");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn selector_waits_for_a_choice_and_parallel_yields_both_actions() {
    let kb = kb();
    let mut run = together();
    let w = Overlay::new(&kb);
    let Step::Choose {
        selector,
        alternatives,
    } = run.step(&w)
    else {
        panic!("selector first")
    };
    assert_eq!(selector, "how");
    assert_eq!(alternatives, ["one_by_one", "both_at_once"]);
    assert!(run.choose("how", "no_such").is_err());
    run.choose("how", "both_at_once").unwrap();
    let Step::Robot { actions } = run.step(&w) else {
        panic!()
    };
    assert_eq!(actions.len(), 2, "both branches at once");
    assert_ne!(actions[0].segment, actions[1].segment);
    assert_eq!(run.node_status("o1"), NodeStatus::Disabled);
    let all = run.node_statuses();
    assert_eq!(all.get("tell"), Some(&NodeStatus::Waiting));
    assert_eq!(all.get("how"), Some(&NodeStatus::Running));
    assert_eq!(all.get("start"), Some(&NodeStatus::Finished));
    assert_eq!(run.node_status("l1"), NodeStatus::Running);
    // complete one branch: still waiting for the other (join)
    run.complete(actions[1].action_id, Completion::outcome("success"))
        .unwrap();
    assert_eq!(
        run.step(&w),
        Step::Waiting {
            pending: vec![actions[0].action_id]
        }
    );
    // mid-way: journal the run and resume from JSON
    let journal = serde_json::to_string(&run).unwrap();
    let mut resumed: Run = serde_json::from_str(&journal).unwrap();
    assert_eq!(resumed, run);
    resumed
        .complete(actions[0].action_id, Completion::outcome("success"))
        .unwrap();
    let Step::Robot { actions: next } = resumed.step(&w) else {
        panic!()
    };
    assert_eq!(next[0].skill, "inspect");
    // after the turnover a new segment starts
    assert!(matches!(
        resumed.segments()[next[0].segment as usize].start,
        SegmentStart::Turnover { .. }
    ));
    let mut out = BTreeMap::new();
    out.insert("finding".to_string(), json!("nothing"));
    resumed
        .complete(
            next[0].action_id,
            Completion {
                outcome: "success".into(),
                robot: Some("kuka_1".into()),
                outputs: out,
            },
        )
        .unwrap();
    let Step::Say { text, .. } = resumed.step(&w) else {
        panic!()
    };
    assert_eq!(text, "ball is black, found nothing");
    assert_eq!(resumed.step(&w), Step::Done);
}

#[test]
fn parallel_continues_with_the_named_branch_segment() {
    let kb = kb();
    let task = unfold(&lib(), "together").unwrap();
    let traces = simulate(
        &task,
        &args(&[("a", json!("ball")), ("b", json!("cube"))]),
        &args(&[("spot", json!("dock"))]),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert_eq!(traces.len(), 2);
    let par = traces
        .iter()
        .find(|t| t.choices["how"] == "both_at_once")
        .unwrap();
    let seq = traces
        .iter()
        .find(|t| t.choices["how"] == "one_by_one")
        .unwrap();
    assert_eq!(seq.requirements().len(), 2, "{}", seq.label()); // paint paint | inspect
    assert_eq!(par.requirements().len(), 3, "{}", par.label()); // paint | paint | inspect
                                                                // paint effects on the copy: the inspection sees colour red
    assert!(par.said[0].starts_with("ball is red"), "{:?}", par.said);
    assert_eq!(kb.property("ball", "colour"), Some(json!("black")));
    assert!(par.requirements().iter().any(|(s, _)| matches!(&s.start, SegmentStart::ParallelBranch { branch, .. } if branch == "right")));
}

#[test]
fn recursion_is_bounded_by_unfolding() {
    let kb = kb();
    let task = unfold(&lib(), "recurse").unwrap();
    let ok = simulate(
        &task,
        &args(&[("n", json!(3))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert_eq!(ok[0].end, TraceEnd::Done);
    assert_eq!(ok[0].logs, ["bottom reached"]);
    let deep = simulate(
        &task,
        &args(&[("n", json!(50))]),
        &BTreeMap::new(),
        &kb,
        &SimOptions::default(),
    )
    .unwrap();
    assert!(
        matches!(&deep[0].end, TraceEnd::Error { message } if message.contains("recursion bound")),
        "{:?}",
        deep[0].end
    );
}

#[test]
fn arguments_are_checked() {
    let task = unfold(&lib(), "plain").unwrap();
    let e = Run::new(
        task.clone(),
        args(&[("object", json!("ball"))]),
        BTreeMap::new(),
        RunOptions::default(),
    )
    .unwrap_err();
    assert!(e.contains("needs parameter `colour`"), "{e}");
    let e = Run::new(
        task.clone(),
        args(&[("object", json!("ball")), ("colour", json!("green"))]),
        BTreeMap::new(),
        RunOptions::default(),
    )
    .unwrap_err();
    assert!(e.contains("`green` is not one of red, blue"), "{e}");
    let e = Run::new(
        task.clone(),
        args(&[("objekt", json!("ball"))]),
        BTreeMap::new(),
        RunOptions::default(),
    )
    .unwrap_err();
    assert!(e.contains("no parameter `objekt`"), "{e}");
    let e = Run::new(
        task.clone(),
        BTreeMap::new(),
        args(&[("spot", json!("x"))]),
        RunOptions::default(),
    )
    .unwrap_err();
    assert!(e.contains("not a free variable"), "{e}");
    let e = simulate(
        &task,
        &args(&[("object", json!("cube")), ("colour", json!("red"))]),
        &BTreeMap::new(),
        &kb(),
        &SimOptions::default(),
    )
    .unwrap_err();
    assert!(e.contains("is not a Ball"), "{e}");
    // a task with calls must be unfolded first
    let raw = lib().get("caller").unwrap().clone();
    assert!(Run::new(
        raw,
        args(&[("thing", json!("ball"))]),
        BTreeMap::new(),
        RunOptions::default()
    )
    .unwrap_err()
    .contains("not unfolded"));
}

#[test]
fn unbound_free_variable_is_a_clear_error() {
    let kb = kb();
    let mut run = start(
        "together",
        &[("a", json!("ball")), ("b", json!("cube"))],
        &[],
    );
    run.choose("how", "one_by_one").unwrap();
    match run.step(&kb) {
        Step::Error { message } => assert!(
            message.contains("free variable `spot` is not bound"),
            "{message}"
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn classification() {
    let l = lib();
    assert_eq!(classify_in(&l, "plain").unwrap(), ITax::ID);
    assert_eq!(classify_in(&l, "counter").unwrap(), ITax::ID);
    assert_eq!(classify_in(&l, "caller").unwrap(), ITax::ID);
    assert_eq!(classify_in(&l, "together").unwrap(), ITax::CD);
}

#[test]
fn unfolding_prefixes_ids_and_keeps_no_calls() {
    let task = unfold(&lib(), "caller").unwrap();
    assert!(task.find("first/go").is_some());
    assert!(task.find("second/drop").is_some());
    let mut calls = 0;
    task.root.walk(&mut |n| {
        if n.kind.type_name() == "call" {
            calls += 1
        }
    });
    assert_eq!(calls, 0);
    assert_eq!(task.find("first").unwrap().kind.type_name(), "enter");
    assert_eq!(task.find("first/go").unwrap().scope, "first/");
}

#[test]
fn handled_exception_in_a_parallel_branch_cancels_the_sibling() {
    let kb = kb();
    let mut run = start(
        "guarded",
        &[("a", json!("ball")), ("b", json!("cube"))],
        &[],
    );
    let Step::Robot { actions } = run.step(&kb) else {
        panic!()
    };
    assert_eq!(actions.len(), 2);
    let (first, second) = (&actions[0], &actions[1]);
    assert_eq!(first.node_id, "try/pa");
    run.complete(first.action_id, Completion::outcome("error"))
        .unwrap();
    let Step::Say { text, .. } = run.step(&kb) else {
        panic!("handler speaks")
    };
    assert_eq!(text, "sorry: ball could not be painted");
    let cancelled = run.take_cancelled();
    assert_eq!(cancelled.len(), 1);
    assert_eq!(cancelled[0].action_id, second.action_id);
    assert!(run.pending().is_empty());
    assert_eq!(run.step(&kb), Step::Done);
    // the cancelled action can no longer complete
    assert!(run
        .complete(second.action_id, Completion::outcome("success"))
        .is_err());
    // without failure: both paint, then "all painted"
    let mut run = start(
        "guarded",
        &[("a", json!("ball")), ("b", json!("cube"))],
        &[],
    );
    let Step::Robot { actions } = run.step(&kb) else {
        panic!()
    };
    for a in &actions {
        run.complete(a.action_id, Completion::outcome("success"))
            .unwrap();
    }
    assert_eq!(
        run.step(&kb),
        Step::Say {
            node_id: "fine".into(),
            text: "all painted".into()
        }
    );
}

#[test]
fn unhandled_exception_in_a_branch_reports_pending_actions() {
    let kb = kb();
    let mut run = start("pair", &[("a", json!("ball")), ("b", json!("cube"))], &[]);
    let Step::Robot { actions } = run.step(&kb) else {
        panic!()
    };
    run.complete(actions[1].action_id, Completion::outcome("error"))
        .unwrap();
    match run.step(&kb) {
        Step::Exception(c) => {
            assert_eq!(c.node_id, "pb_err");
            assert_eq!(c.message, "cube could not be painted");
            assert_eq!(c.pending.len(), 1);
            assert_eq!(c.pending[0].action_id, actions[0].action_id);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_unknown_location_stops_the_run_with_the_node_named() {
    // the cube has no location in this KB: fetching it cannot say where to go
    let kb = kb().instance("cube", &[], json!({}));
    let mut run = start(
        "fetch",
        &[("object", json!("cube")), ("to", json!("bench"))],
        &[],
    );
    match run.step(&kb) {
        Step::Error { message } => {
            assert!(
                message.starts_with("node go: location `tmp` of skill `move` is unknown (null)"),
                "{message}"
            )
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn state_without_the_graph_restores_the_run_mid_parallel() {
    let kb = kb();
    let mut run = together();
    let w = Overlay::new(&kb);
    assert!(matches!(run.step(&w), Step::Choose { .. }));
    run.choose("how", "both_at_once").unwrap();
    let Step::Robot { actions } = run.step(&w) else {
        panic!("both branches' actions")
    };
    run.complete(actions[1].action_id, Completion::outcome("success"))
        .unwrap();
    let mut state = run.state();
    assert!(state.get("task").is_none(), "the graph is left out");
    let full = serde_json::to_value(&run).unwrap();
    state["task"] = full["task"].clone();
    let back: Run = serde_json::from_value(state).unwrap();
    assert_eq!(back, run);
    // The restored run goes on like the original: the other branch is still pending.
    let mut a = run.clone();
    let mut b = back;
    assert_eq!(a.step(&w), b.step(&w));
}

#[test]
fn a_run_without_node_states_takes_the_same_steps() {
    let kb = kb();
    for alternative in ["one_by_one", "both_at_once"] {
        let mut tracked = together();
        let mut untracked = together().without_node_states();
        for run in [&mut tracked, &mut untracked] {
            run.choose("how", alternative).unwrap();
        }
        let (mut w1, mut w2) = (Overlay::new(&kb), Overlay::new(&kb));
        let a = drive(&mut tracked, &mut w1);
        let b = drive(&mut untracked, &mut w2);
        assert_eq!(a, b, "{alternative}");
        assert_eq!(w1.applied(), w2.applied());
        assert_eq!(tracked.node_status("how"), NodeStatus::Finished);
        assert!(
            untracked
                .node_statuses()
                .values()
                .all(|s| *s == NodeStatus::Waiting),
            "an untracked run keeps no node states"
        );
    }
}
