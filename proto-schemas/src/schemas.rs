//! JSON Schemas of every bus message, generated from the Rust types.
//!
//! `cargo run -p skillmesh-proto --bin gen-schemas` rewrites `proto-schemas/schemas/`;
//! the `committed_schemas_match_the_types` test fails when they drift apart.

use crate::envelope::{Empty, Envelope, ErrorReply};
use crate::{dialogue, executor, kb, nlu, planner, robot, service, voice};
use schemars::schema::RootSchema;
use schemars::JsonSchema;

fn enveloped<T: JsonSchema>(name: &str) -> (String, RootSchema) {
    let mut schema = schemars::schema_for!(Envelope<T>);
    if let Some(meta) = schema.schema.metadata.as_mut() {
        meta.title = Some(name.to_string());
    }
    (name.to_string(), schema)
}

/// Every message, by file name (without `.json`), as it travels: inside the envelope.
pub fn all() -> Vec<(String, RootSchema)> {
    vec![
        enveloped::<Empty>("Empty"),
        enveloped::<ErrorReply>("ErrorReply"),
        // knowledge base
        enveloped::<kb::KbSnapshot>("KbSnapshot"),
        enveloped::<kb::InstanceView>("InstanceView"),
        enveloped::<kb::ConceptView>("ConceptView"),
        enveloped::<kb::KbQuery>("KbQuery"),
        enveloped::<kb::KbAnswer>("KbAnswer"),
        enveloped::<kb::ChangeSet>("ChangeSet"),
        enveloped::<kb::KbEvent>("KbEvent"),
        enveloped::<service::UpdateReply>("UpdateReply"),
        enveloped::<service::ReloadReply>("ReloadReply"),
        // robots
        enveloped::<robot::CheckRequest>("CheckRequest"),
        enveloped::<robot::CheckReply>("CheckReply"),
        enveloped::<robot::EstimateRequest>("EstimateRequest"),
        enveloped::<robot::EstimateReply>("EstimateReply"),
        enveloped::<robot::AssessRequest>("AssessRequest"),
        enveloped::<robot::AssessReply>("AssessReply"),
        enveloped::<robot::CancelRequest>("CancelRequest"),
        enveloped::<robot::CommandRequest>("CommandRequest"),
        enveloped::<robot::CommandReply>("CommandReply"),
        enveloped::<robot::CommandEvent>("CommandEvent"),
        enveloped::<robot::RobotState>("RobotState"),
        enveloped::<robot::InjectFailure>("InjectFailure"),
        enveloped::<robot::InjectReply>("InjectReply"),
        enveloped::<robot::CommandLog>("CommandLog"),
        // NLU
        enveloped::<nlu::ParseRequest>("ParseRequest"),
        enveloped::<nlu::ParseReply>("ParseReply"),
        enveloped::<nlu::ExportRequest>("ExportRequest"),
        enveloped::<nlu::ExportReply>("ExportReply"),
        enveloped::<nlu::ModelEvent>("ModelEvent"),
        // dialogue
        enveloped::<dialogue::UserUtterance>("UserUtterance"),
        enveloped::<dialogue::SystemUtterance>("SystemUtterance"),
        // planner
        enveloped::<planner::PlanRequest>("PlanRequest"),
        enveloped::<planner::PlanReply>("PlanReply"),
        // executor
        enveloped::<executor::SubmitRequest>("SubmitRequest"),
        enveloped::<executor::SubmitReply>("SubmitReply"),
        enveloped::<executor::JobEvent>("JobEvent"),
        enveloped::<executor::JobException>("JobException"),
        enveloped::<executor::JobView>("JobView"),
        enveloped::<executor::JobList>("JobList"),
        enveloped::<executor::JobControl>("JobControl"),
        enveloped::<executor::QueueReply>("QueueReply"),
        // voice
        enveloped::<voice::RecognizeRequest>("RecognizeRequest"),
        enveloped::<voice::RecognizeReply>("RecognizeReply"),
        // services
        enveloped::<service::ServiceInfo>("ServiceInfo"),
    ]
}

/// The schema files as they are committed: pretty JSON with a trailing newline.
pub fn rendered() -> Vec<(String, String)> {
    all()
        .into_iter()
        .map(|(name, schema)| {
            (
                format!("{name}.json"),
                serde_json::to_string_pretty(&schema).unwrap() + "\n",
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn committed_schemas_match_the_types() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("schemas");
        let mut drifted = Vec::new();
        for (file, text) in rendered() {
            match std::fs::read_to_string(dir.join(&file)) {
                Ok(committed) if committed == text => {}
                Ok(_) => drifted.push(format!("{file} differs")),
                Err(_) => drifted.push(format!("{file} is missing")),
            }
        }
        let known: std::collections::BTreeSet<String> =
            rendered().into_iter().map(|(f, _)| f).collect();
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.ends_with(".json") && !known.contains(&name) {
                drifted.push(format!("{name} has no message type any more"));
            }
        }
        assert!(
            drifted.is_empty(),
            "schemas drifted from the types ({}); run `cargo run -p skillmesh-proto --bin gen-schemas`",
            drifted.join(", ")
        );
    }
}
