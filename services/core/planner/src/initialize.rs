//! Stage 1, initialize (§6.2.1): the task exists, every argument fits its parameter's type
//! and concept constraints in the KB. Each problem becomes a refusal naming the parameter,
//! with the value and what was expected as data, so the dialogue can ask again.

use crate::refusal::{join_words, refusal, RefusalExt};
use serde_json::Value;
use skillmesh_ontology::KnowledgeBase;
use skillmesh_proto::planner::{Refusal, Stage};
use skillmesh_proto::task::ParamKind;
use skillmesh_proto::TaskCall;
use skillmesh_taskmodel::{TaskGraph, TaskLibrary};
use std::collections::BTreeMap;

/// The task and its arguments with defaults filled in.
pub fn initialize<'l>(
    call: &TaskCall,
    kb: &KnowledgeBase,
    lib: &'l TaskLibrary,
) -> Result<(&'l TaskGraph, BTreeMap<String, Value>), Refusal> {
    let Some(def) = lib.get(&call.task) else {
        let known: Vec<String> = lib
            .tasks
            .values()
            .filter(|t| t.callable)
            .map(|t| t.id.clone())
            .collect();
        return Err(refusal(
            Stage::Initialize,
            "unknown_task",
            format!(
                "I do not know the task `{}` (I know {}).",
                call.task,
                join_words(&known, "and")
            ),
            format!(
                "Die Aufgabe `{}` kenne ich nicht (ich kenne {}).",
                call.task,
                join_words(&known, "und")
            ),
        )
        .with_data("task", call.task.clone()));
    };
    if let Some(k) = call
        .args
        .keys()
        .find(|k| !def.parameters.iter().any(|p| &p.name == *k))
    {
        let names: Vec<String> = def.parameters.iter().map(|p| p.name.clone()).collect();
        return Err(refusal(
            Stage::Initialize,
            "unknown_parameter",
            format!(
                "The task {} has no parameter `{k}` (it has {}).",
                def.id,
                join_words(&names, "and")
            ),
            format!(
                "Die Aufgabe {} hat keinen Parameter `{k}` (sie hat {}).",
                def.id,
                join_words(&names, "und")
            ),
        )
        .with_parameter(k.clone()));
    }
    for p in &def.parameters {
        let given = call.args.get(&p.name).is_some_and(|v| !v.is_null());
        if p.required && p.default.is_none() && !given {
            let en = p
                .ask
                .get("en")
                .cloned()
                .unwrap_or_else(|| format!("Please tell me the {}.", p.name));
            let de = p
                .ask
                .get("de")
                .cloned()
                .unwrap_or_else(|| format!("Bitte nenne mir den Wert für {}.", p.name));
            return Err(refusal(Stage::Initialize, "missing_parameter", en, de)
                .with_parameter(p.name.clone()));
        }
    }
    let args = skillmesh_taskmodel::run::bind_parameters(&def.parameters, &call.args, &def.id)
        .map_err(|e| {
            let p = def
                .parameters
                .iter()
                .find(|p| e.contains(&format!("`{}`", p.name)));
            let mut r = refusal(
                Stage::Initialize,
                "wrong_type",
                format!("{e}."),
                format!("Ungültiger Wert: {e}."),
            );
            if let Some(p) = p {
                r = r.with_parameter(p.name.clone());
                if let Some(v) = call.args.get(&p.name) {
                    r = r.with_data("value", v.clone());
                }
                if !p.values.is_empty() {
                    r = r.with_data("allowed", p.values.clone());
                }
            }
            r
        })?;
    for p in &def.parameters {
        let Some(Value::String(id)) = args.get(&p.name) else {
            continue;
        };
        if p.concepts.is_empty() && !matches!(p.kind, ParamKind::Instance | ParamKind::Location) {
            continue;
        }
        if kb.instance(id).is_none() {
            return Err(refusal(
                Stage::Initialize,
                "not_found",
                format!(
                    "I do not know `{id}`, so it cannot be the {} of {}.",
                    p.name, def.id
                ),
                format!(
                    "`{id}` kenne ich nicht, daher kann es nicht {} von {} sein.",
                    p.name, def.id
                ),
            )
            .with_parameter(p.name.clone())
            .with_data("value", id.clone()));
        }
        let mut wanted = p.concepts.clone();
        if p.kind == ParamKind::Location && !wanted.iter().any(|c| c == "Location") {
            wanted.push("Location".into());
        }
        if let Some(c) = wanted.iter().find(|c| !kb.isa(id, c)) {
            let actual: Vec<String> = kb
                .instance(id)
                .map(|d| d.concepts.clone())
                .unwrap_or_default();
            let en_label = kb.display_label(id, "en");
            let de_label = kb.display_label(id, "de");
            return Err(refusal(
                Stage::Initialize,
                "wrong_type",
                format!(
                    "The {en_label} cannot be the {} of {}: it is not {} {c} (it is {}).",
                    p.name,
                    def.id,
                    if c.starts_with(['A', 'E', 'I', 'O', 'U']) {
                        "an"
                    } else {
                        "a"
                    },
                    join_words(&actual, "and")
                ),
                format!(
                    "{de_label} kann nicht {} von {} sein: es ist nicht vom Typ {c} (sondern {}).",
                    p.name,
                    def.id,
                    join_words(&actual, "und")
                ),
            )
            .with_parameter(p.name.clone())
            .with_data("value", id.clone())
            .with_data("expected", c.clone())
            .with_data("actual", actual));
        }
    }
    Ok((def, args))
}
