//! Targeted behaviour of a session that scripts express poorly: event order races, fixed
//! languages, the bus message, job ends, manual work corner cases.

mod common;

use common::*;
use skillmesh_dialogue::{Action, Event, Expectation, Lang, Session};
use skillmesh_proto::dialogue::SystemKind;
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState};
use skillmesh_proto::kb::Change;
use skillmesh_proto::planner::{PlanReply, Refusal, Stage};
use skillmesh_proto::task::ParamKind;
use uuid::Uuid;

fn bring(s: &mut Session, w: &World, object: &str, label: &str) -> Uuid {
    let a = s.handle(
        said(
            &format!("bring me the {label}"),
            parse(
                "",
                "bring_object",
                0.95,
                "en",
                vec![entity(Some("object"), object, label)],
            ),
        ),
        w,
    );
    let call = plan_call(&a).expect("plan requested").clone();
    let a = s.handle(
        Event::PlanResult(plan_for(
            &call,
            vec![
                action("mobipick_1", "grab", "storage", &[("object", object)], 10.0),
                action(
                    "mobipick_1",
                    "move",
                    "workbench",
                    &[("object", object)],
                    10.0,
                ),
            ],
        )),
        w,
    );
    assert!(matches!(a[1], Action::Submit(_)), "{a:?}");
    let job = Uuid::new_v4();
    assert!(s.handle(Event::Submitted { job_id: job }, w).is_empty());
    job
}

#[test]
fn a_fixed_language_is_kept_and_the_bus_message_carries_it() {
    let w = World::load("mrk40");
    let mut s = Session::new("s1", Some(Lang::De), "workbench");
    let a = s.handle(
        said("What time is it?", parse("", "none", 0.99, "en", vec![])),
        &w,
    );
    let line = says(&a)[0];
    assert_eq!(line.kind, SystemKind::Rephrase);
    assert!(line.text.contains("anders formulieren"), "{}", line.text);
    let u = s.to_utterance(line, None);
    assert_eq!(
        (u.lang.as_str(), u.session.as_str(), u.awaiting_input),
        ("de", "s1", true)
    );
}

#[test]
fn the_expectation_describes_the_awaited_parameter() {
    let w = World::load("mrk40");
    let mut s = Session::new("s1", None, "workbench");
    assert_eq!(s.expectation(), Expectation::Request);
    s.handle(
        said(
            "inspect",
            parse(
                "",
                "glue_parts",
                0.9,
                "en",
                vec![entity(
                    Some("part"),
                    "crystalclear_45mm",
                    "Crystalclear 45mm",
                )],
            ),
        ),
        &w,
    );
    match s.expectation() {
        Expectation::Parameter {
            task,
            name,
            kind,
            concepts,
            ..
        } => {
            assert_eq!(
                (task.as_str(), name.as_str(), kind),
                ("glue_parts", "target", ParamKind::Instance)
            );
            assert_eq!(
                concepts,
                w.tasks["glue_parts"].parameter("target").unwrap().concepts
            );
        }
        other => panic!("{other:?}"),
    }
    // A confirmation is parsed unfiltered: the answer may be a corrected request.
    assert!(Expectation::YesNo.intent_filter().is_empty());
    assert!(s.expectation().intent_filter().is_empty());
}

#[test]
fn job_events_before_the_submit_reply_are_followed() {
    let w = World::load("mrk40");
    let mut s = Session::new("s1", Some(Lang::En), "workbench");
    let a = s.handle(
        said(
            "x",
            parse(
                "",
                "bring_object",
                0.95,
                "en",
                vec![entity(Some("object"), "edelgold_b_minus", "EdelGold B-")],
            ),
        ),
        &w,
    );
    let call = plan_call(&a).unwrap().clone();
    s.handle(Event::PlanResult(plan_for(&call, vec![])), &w);
    let job = Uuid::new_v4();
    // The executor's event overtakes its submit reply.
    let running = Event::Job(JobEvent {
        job_id: job,
        seq: 1,
        session: Some("s1".into()),
        kind: JobEventKind::Job {
            state: JobState::Running,
            reason: None,
        },
    });
    assert!(s.handle(running, &w).is_empty());
    assert!(s.handle(Event::Submitted { job_id: job }, &w).is_empty());
    let a = s.handle(job_state(job, 2, "s1", JobState::Succeeded, None), &w);
    assert_eq!(says(&a)[0].text, "Finished: bring the EdelGold B- to you.");
    assert_eq!(says(&a)[0].job_id, Some(job));
    // Unknown jobs of other sessions are ignored.
    assert!(s
        .handle(
            job_state(Uuid::new_v4(), 1, "s2", JobState::Failed, Some("x")),
            &w
        )
        .is_empty());
}

#[test]
fn the_end_of_a_job_is_told_with_its_reason() {
    let w = World::load("mrk40");
    let mut s = Session::new("s1", Some(Lang::En), "workbench");
    let job = bring(&mut s, &w, "edelgold_b_minus", "EdelGold B-");
    let a = s.handle(job_state(job, 1, "s1", JobState::Replanning, None), &w);
    assert_eq!(says(&a)[0].kind, SystemKind::Progress);
    let a = s.handle(
        job_state(
            job,
            2,
            "s1",
            JobState::Exception,
            Some("The gripper is stuck."),
        ),
        &w,
    );
    let line = says(&a)[0];
    assert_eq!(line.kind, SystemKind::Failure);
    assert!(
        line.text
            .contains("handed it over to a person: The gripper is stuck."),
        "{}",
        line.text
    );
    // After the end, nothing more about it.
    assert!(s
        .handle(job_state(job, 3, "s1", JobState::Succeeded, None), &w)
        .is_empty());
    let job = bring(&mut s, &w, "precise_clock_a3", "Precise Clock A3");
    let a = s.handle(job_state(job, 1, "s1", JobState::Failed, None), &w);
    assert!(
        says(&a)[0].text.contains("no reason given"),
        "{}",
        says(&a)[0].text
    );
}

#[test]
fn a_german_refusal_is_said_in_german() {
    let w = World::load("mrk40");
    let mut s = Session::new("s1", None, "workbench");
    s.handle(
        said(
            "x",
            parse(
                "",
                "bring_object",
                0.95,
                "de",
                vec![entity(Some("object"), "edelgold_b_minus", "EdelGold B-")],
            ),
        ),
        &w,
    );
    let refusal = Refusal {
        stage: Stage::Simulate,
        cause: "not_at_location".into(),
        message: "The EdelGold B- is not in the storage.".into(),
        messages: [(
            "de".to_string(),
            "Das EdelGold B- ist nicht im Lager.".to_string(),
        )]
        .into(),
        parameter: None,
        data: Default::default(),
    };
    let a = s.handle(Event::PlanResult(PlanReply::Refused { refusal }), &w);
    assert_eq!(says(&a)[0].text, "Das EdelGold B- ist nicht im Lager.");
}

#[test]
fn a_new_request_while_planning_drops_the_old_plan() {
    let w = World::load("mrk40");
    let mut s = Session::new("s1", Some(Lang::En), "workbench");
    let a = s.handle(
        said(
            "x",
            parse(
                "",
                "bring_object",
                0.95,
                "en",
                vec![entity(Some("object"), "edelgold_b_minus", "EdelGold B-")],
            ),
        ),
        &w,
    );
    let first = plan_call(&a).unwrap().clone();
    // Small talk does not disturb the planning.
    let a = s.handle(said("hello", parse("", "none", 0.9, "en", vec![])), &w);
    assert_eq!(says(&a)[0].kind, SystemKind::Rephrase);
    let a = s.handle(
        said(
            "x",
            parse(
                "",
                "bring_object",
                0.95,
                "en",
                vec![entity(Some("object"), "precise_clock_a3", "A3")],
            ),
        ),
        &w,
    );
    let second = plan_call(&a).unwrap().clone();
    assert!(
        s.handle(Event::PlanResult(plan_for(&first, vec![])), &w)
            .is_empty(),
        "stale plan used"
    );
    let a = s.handle(Event::PlanResult(plan_for(&second, vec![])), &w);
    assert!(
        matches!(&a[1], Action::Submit(p) if p.call.args["object"] == "precise_clock_a3"),
        "{a:?}"
    );
}

#[test]
fn manual_work_needs_a_workpiece_and_a_part() {
    let mut w = World::load("mrk40");
    let mut s = Session::new("s1", Some(Lang::En), "workbench");
    let a = s.handle(
        said(
            "I have screwed the clockwork in",
            parse("", "none", 0.3, "en", vec![]),
        ),
        &w,
    );
    assert!(says(&a)[0].text.contains("no current workpiece"), "{a:?}");
    let job = bring(&mut s, &w, "edelgold_b_minus", "EdelGold B-");
    s.handle(job_state(job, 1, "s1", JobState::Succeeded, None), &w);
    assert_eq!(s.workpiece(&w).as_deref(), Some("edelgold_b_minus"));
    // Nothing named, nothing open: which part?
    let a = s.handle(
        said("I have attached it", parse("", "none", 0.3, "en", vec![])),
        &w,
    );
    assert!(says(&a)[0].text.contains("Which part"), "{a:?}");
    for (id, label) in [
        ("precise_clock_a3", "Precise Clock A3"),
        ("brown_leather_band", "brown leather band"),
    ] {
        let job = bring(&mut s, &w, id, label);
        s.handle(job_state(job, 1, "s1", JobState::Succeeded, None), &w);
    }
    // Two parts open and none named: still ambiguous.
    let a = s.handle(
        said("I have attached it", parse("", "none", 0.3, "en", vec![])),
        &w,
    );
    assert!(says(&a)[0].text.contains("Which part"), "{a:?}");
    // Named by an entity.
    let a = s.handle(
        said(
            "I've mounted the Precise Clock A3",
            parse(
                "",
                "none",
                0.3,
                "en",
                vec![entity(None, "precise_clock_a3", "Precise Clock A3")],
            ),
        ),
        &w,
    );
    let Action::ReportKb(cs) = &a[0] else {
        panic!("{a:?}")
    };
    w.apply(cs);
    let a = s.handle(
        said(
            "I have screwed the clockwork in",
            parse("", "none", 0.3, "en", vec![]),
        ),
        &w,
    );
    assert!(says(&a)[0].text.contains("already"), "{a:?}");
    // One part left open: "done" needs no name. Not finished: the glass is missing.
    let a = s.handle(
        said(
            "I have attached it, done",
            parse("", "none", 0.3, "en", vec![]),
        ),
        &w,
    );
    let Action::ReportKb(cs) = &a[0] else {
        panic!("{a:?}")
    };
    assert!(
        cs.changes
            .iter()
            .all(|c| !matches!(c, Change::AddConcepts { .. })),
        "{cs:?}"
    );
    assert!(cs
        .changes
        .iter()
        .any(|c| c.target() == "brown_leather_band"));
    w.apply(cs);
    // The robot glues the glass last: the job's end completes the watch.
    let a = s.handle(
        said(
            "glue",
            parse(
                "",
                "glue_parts",
                0.9,
                "en",
                vec![
                    entity(Some("part"), "crystalclear_45mm", "glass"),
                    entity(Some("target"), "@workpiece", "workpiece"),
                ],
            ),
        ),
        &w,
    );
    let call = plan_call(&a).unwrap().clone();
    s.handle(Event::PlanResult(plan_for(&call, vec![])), &w);
    let job = Uuid::new_v4();
    s.handle(Event::Submitted { job_id: job }, &w);
    let a = s.handle(job_state(job, 1, "s1", JobState::Succeeded, None), &w);
    let report = a.iter().find_map(|x| {
        if let Action::ReportKb(cs) = x {
            Some(cs)
        } else {
            None
        }
    });
    let report = report.unwrap_or_else(|| panic!("no finished report: {a:?}"));
    assert_eq!(
        report.changes,
        vec![Change::AddConcepts {
            id: "edelgold_b_minus".into(),
            concepts: vec!["FinishedWristwatch".into()]
        }]
    );
}

#[test]
fn a_workpiece_reference_grounds_per_session_and_is_asked_when_missing() {
    let w = World::load("mrk40");
    let mut s = Session::new("s1", Some(Lang::En), "workbench");
    let a = s.handle(
        said(
            "glue",
            parse(
                "",
                "glue_parts",
                0.9,
                "en",
                vec![
                    entity(Some("part"), "crystalclear_45mm", "glass"),
                    entity(Some("target"), "@workpiece", "my workpiece"),
                ],
            ),
        ),
        &w,
    );
    let line = says(&a)[0];
    assert_eq!(line.awaiting_parameter.as_deref(), Some("target"));
    assert!(
        line.text.starts_with("You have no current workpiece yet."),
        "{}",
        line.text
    );
    // The bare answer fills it.
    let a = s.handle(
        said(
            "the EdelGold B-",
            parse(
                "",
                "bring_object",
                0.7,
                "en",
                vec![entity(Some("object"), "edelgold_b_minus", "EdelGold B-")],
            ),
        ),
        &w,
    );
    assert_eq!(plan_call(&a).unwrap().args["target"], "edelgold_b_minus");
}
