//! Sessions over the scenarios' real KB and task files through `KbContext` (what the service
//! runs), with the parses the real NLU gives.

use serde_json::json;
use skillmesh_dialogue::{Action, Event, Session};
use skillmesh_dialogue_service::KbContext;
use skillmesh_proto::executor::{JobEvent, JobEventKind, JobState};
use skillmesh_proto::kb::{Change, ChangeSet};
use skillmesh_proto::nlu::{ParseReply, ParsedEntity};
use skillmesh_proto::planner::{Chosen, CostBreakdown, Plan, PlanReply};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;
use uuid::Uuid;

fn repo() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn world(scenario: &str) -> KbContext {
    let kb = skillmesh_ontology::fs::load_dir(repo().join("kb").join(scenario)).expect("kb loads");
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(&repo().join("tasks").join(scenario))
        .expect("tasks load");
    KbContext {
        kb: Arc::new(kb),
        tasks: Arc::new(skillmesh_dialogue_service::task_specs(&lib)),
    }
}

fn parse(text: &str, intent: &str, confidence: f64, entities: &[(&str, &str)]) -> Event {
    Event::UserSaid {
        text: text.into(),
        parse: ParseReply {
            text: text.into(),
            intent: intent.into(),
            confidence,
            language: "en".into(),
            entities: entities
                .iter()
                .map(|(s, v)| ParsedEntity {
                    slot: Some(s.to_string()),
                    entity: String::new(),
                    value: v.to_string(),
                    text: v.to_string(),
                    start: 0,
                    end: 0,
                    score: 1.0,
                    alternatives: vec![],
                })
                .collect(),
            alternatives: vec![],
            model_version: 1,
            unknown: vec![],
        },
        asr_confidence: None,
    }
}

fn plan(actions: &[Action]) -> Event {
    let call = actions
        .iter()
        .find_map(|a| match a {
            Action::RequestPlan(c) => Some(c.clone()),
            _ => None,
        })
        .expect("a plan request");
    Event::PlanResult(PlanReply::Planned {
        job_id: None,
        plan: Box::new(Plan {
            plan_id: Uuid::new_v4(),
            call: call.clone(),
            args: call.args.clone(),
            graph: Default::default(),
            kb_revision: 0,
            itax: "ID".into(),
            chosen: Chosen {
                combination: "1".into(),
                robots: vec![],
                assignment: BTreeMap::new(),
                bindings: BTreeMap::new(),
                cost: CostBreakdown {
                    total: 0.0,
                    robots: vec![],
                },
            },
            actions: vec![],
            selector_choices: BTreeMap::new(),
            requirements: vec![],
            candidates: vec![],
            rejected: vec![],
            explanation: vec![],
            combinations_considered: 1,
            planning_ms: 1.0,
        }),
    })
}

/// Plans, submits and finishes the request the last actions asked for.
fn run_job(s: &mut Session, ctx: &KbContext, actions: &[Action]) -> Vec<Action> {
    let _ = s.handle(plan(actions), ctx);
    let job = Uuid::new_v4();
    let _ = s.handle(Event::Submitted { job_id: job }, ctx);
    s.handle(
        Event::Job(JobEvent {
            job_id: job,
            seq: 5,
            session: Some(s.id().to_string()),
            kind: JobEventKind::Job {
                state: JobState::Succeeded,
                reason: None,
            },
        }),
        ctx,
    )
}

fn set(ctx: &mut KbContext, changes: Vec<Change>) {
    Arc::make_mut(&mut ctx.kb)
        .apply(&ChangeSet {
            expected_revision: None,
            changes,
        })
        .expect("changes apply");
}

fn at(id: &str, place: &str) -> Change {
    Change::SetProperty {
        id: id.into(),
        property: "location".into(),
        value: json!(place),
    }
}

fn reports(actions: &[Action]) -> Vec<ChangeSet> {
    actions
        .iter()
        .filter_map(|a| match a {
            Action::ReportKb(cs) => Some(cs.clone()),
            _ => None,
        })
        .collect()
}

fn texts(actions: &[Action]) -> Vec<String> {
    actions
        .iter()
        .filter_map(|a| match a {
            Action::Say(s) => Some(s.text.clone()),
            _ => None,
        })
        .collect()
}

fn call(actions: &[Action]) -> String {
    actions
        .iter()
        .find_map(|a| match a {
            Action::RequestPlan(c) => Some(format!("{}({:?})", c.task, c.args)),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no plan request in {actions:?}"))
}

/// The worker session of §7.5 with the parses the real NLU gives (its intents and scores for
/// the manual reports are wrong; the dialogue must not care), over the real KB: every object
/// of the session is remembered (objects are `LocationEntity`s too), the reports of manual
/// work name the right part, and the shipping request finds the finished watch.
#[test]
fn the_worker_session_of_7_5_over_the_real_kb() {
    let mut ctx = world("mrk40");
    let mut s = Session::new("w", None, "workbench");
    let a = s.handle(
        parse(
            "Please bring me the EdelGold B-",
            "bring_object",
            0.86,
            &[("object", "edelgold_b_minus")],
        ),
        &ctx,
    );
    assert_eq!(
        call(&a),
        r#"bring_object({"object": String("edelgold_b_minus")})"#
    );
    run_job(&mut s, &ctx, &a);
    set(&mut ctx, vec![at("edelgold_b_minus", "workbench")]);
    let a = s.handle(
        parse(
            "I need a Precise Clock A3",
            "bring_object",
            0.9,
            &[("object", "precise_clock_a3")],
        ),
        &ctx,
    );
    run_job(&mut s, &ctx, &a);
    set(&mut ctx, vec![at("precise_clock_a3", "workbench")]);
    let a = s.handle(
        parse("Hand me the appropriate screws", "hand_screws", 0.99, &[]),
        &ctx,
    );
    assert_eq!(
        call(&a),
        r#"hand_screws({"target": String("edelgold_b_minus")})"#
    );
    run_job(&mut s, &ctx, &a);
    // The real NLU reads the report as hand_screws (0.37) without a usable entity.
    let a = s.handle(
        parse("I have screwed the clockwork in", "hand_screws", 0.37, &[]),
        &ctx,
    );
    let r = reports(&a);
    assert_eq!(r.len(), 1, "{a:?}");
    assert!(
        r[0].changes.contains(&Change::SetProperty {
            id: "precise_clock_a3".into(),
            property: "joined_to".into(),
            value: json!("edelgold_b_minus")
        }),
        "{r:?}"
    );
    set(&mut ctx, r[0].changes.clone());
    let a = s.handle(
        parse(
            "Glue a Crystalclear 45mm cover glass to my current workpiece.",
            "glue_parts",
            0.99,
            &[("part", "crystalclear_45mm"), ("target", "@workpiece")],
        ),
        &ctx,
    );
    assert_eq!(
        call(&a),
        r#"glue_parts({"part": String("crystalclear_45mm"), "target": String("edelgold_b_minus")})"#
    );
    set(
        &mut ctx,
        vec![
            at("crystalclear_45mm", "edelgold_b_minus"),
            Change::SetProperty {
                id: "crystalclear_45mm".into(),
                property: "joined_to".into(),
                value: json!("edelgold_b_minus"),
            },
        ],
    );
    run_job(&mut s, &ctx, &a);
    let a = s.handle(
        parse(
            "Supply me with a set of brown leather band.",
            "bring_object",
            0.98,
            &[("object", "brown_leather_band")],
        ),
        &ctx,
    );
    run_job(&mut s, &ctx, &a);
    set(&mut ctx, vec![at("brown_leather_band", "workbench")]);
    let a = s.handle(
        parse("The band is attached.", "ship_object", 0.22, &[]),
        &ctx,
    );
    let r = reports(&a);
    assert_eq!(r.len(), 1, "the band is reported: {a:?}");
    assert!(
        r[0].changes.contains(&Change::AddConcepts {
            id: "edelgold_b_minus".into(),
            concepts: vec!["FinishedWristwatch".into()]
        }),
        "{r:?}"
    );
    assert!(
        texts(&a).iter().any(|t| t.contains("brown leather band")),
        "{a:?}"
    );
    set(&mut ctx, r[0].changes.clone());
    let a = s.handle(
        parse(
            "Send the finished watch to the customer.",
            "ship_object",
            0.99,
            &[],
        ),
        &ctx,
    );
    assert_eq!(
        call(&a),
        r#"ship_object({"object": String("edelgold_b_minus")})"#
    );
}

/// In German: a report of a part not at hand, then a part built in, each explained in German.
#[test]
fn parts_elsewhere_are_explained_in_german() {
    let mut ctx = world("mrk40");
    let mut s = Session::new("w", Some(skillmesh_dialogue::Lang::De), "workbench");
    let a = s.handle(
        parse(
            "Bring mir das EdelGold B-",
            "bring_object",
            0.9,
            &[("object", "edelgold_b_minus")],
        ),
        &ctx,
    );
    run_job(&mut s, &ctx, &a);
    set(&mut ctx, vec![at("edelgold_b_minus", "workbench")]);
    let a = s.handle(
        parse(
            "Ich habe das Precise Clock A3 eingeschraubt",
            "bring_object",
            0.48,
            &[("object", "precise_clock_a3")],
        ),
        &ctx,
    );
    assert!(reports(&a).is_empty(), "{a:?}");
    assert!(texts(&a).join(" ").contains("ist nicht bei dir"), "{a:?}");
    set(&mut ctx, vec![at("precise_clock_a3", "workbench")]);
    let a = s.handle(
        parse(
            "Ich habe das Uhrwerk eingeschraubt",
            "bring_object",
            0.48,
            &[("object", "clockwork")],
        ),
        &ctx,
    );
    let r = reports(&a);
    assert_eq!(r.len(), 1, "{a:?}");
    set(&mut ctx, r[0].changes.clone());
    let a = s.handle(
        parse(
            "Bring mir das Precise Clock A3",
            "bring_object",
            0.9,
            &[("object", "precise_clock_a3")],
        ),
        &ctx,
    );
    let t = texts(&a).join(" ");
    assert!(t.contains("ist Teil von EdelGold B-"), "{t}");
    assert!(t.contains("Was soll ich dir bringen?"), "{t}");
}

fn act(
    robot: &str,
    skill: &str,
    location: &str,
    object: Option<&str>,
) -> skillmesh_proto::planner::PlannedAction {
    skillmesh_proto::planner::PlannedAction {
        node_id: format!("{skill}@{location}"),
        robot: robot.into(),
        skill: skill.into(),
        location: location.into(),
        inputs: object
            .map(|o| [("object".to_string(), json!(o))].into_iter().collect())
            .unwrap_or_default(),
        estimate_s: 5.0,
    }
}

/// A cooperative plan as the real planner makes it is announced per object, naming every
/// robot that handles it, not per drive.
#[test]
fn a_cooperative_transport_is_announced_briefly() {
    let ctx = world("mrk40");
    let Event::PlanResult(PlanReply::Planned { mut plan, .. }) =
        plan(&[Action::RequestPlan(skillmesh_proto::TaskCall {
            task: "bring_object".into(),
            args: BTreeMap::new(),
            session: None,
            worker_location: None,
            lang: None,
        })])
    else {
        unreachable!()
    };
    plan.actions = vec![
        act("baxter_1", "move", "storage", None),
        act("baxter_1", "grab", "storage", Some("edelgold_b_minus")),
        act(
            "mir_toolbox_1",
            "store",
            "storage",
            Some("edelgold_b_minus"),
        ),
        act(
            "mir_toolbox_1",
            "move",
            "workbench",
            Some("edelgold_b_minus"),
        ),
        act("mobipick_1", "move", "workbench", None),
        act("mobipick_1", "grab", "workbench", Some("edelgold_b_minus")),
        act("yumi_1", "inspect", "yumi_cell", Some("edelgold_b_minus")),
    ];
    let parts = skillmesh_dialogue::announce::segments(&ctx, &plan, skillmesh_dialogue::Lang::En);
    assert_eq!(parts.len(), 2, "{parts:?}");
    assert!(parts[0].starts_with("Baxter, MiR"), "{parts:?}");
    assert!(
        parts[0].ends_with("and MobiPick bring the EdelGold B- to the workbench"),
        "{parts:?}"
    );
    assert!(parts[1].contains("inspects the EdelGold B-"), "{parts:?}");
    let de = skillmesh_dialogue::announce::segments(&ctx, &plan, skillmesh_dialogue::Lang::De);
    assert!(de[0].contains("bringen EdelGold B- zum Ort"), "{de:?}");
}
