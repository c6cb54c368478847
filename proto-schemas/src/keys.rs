//! The key-expression scheme, in one place. Every key lives under [`ROOT`];
//! multi-site separation uses Zenoh's `namespace` setting, not key prefixes.
//!
//! The table in ARCHITECTURE.md is the human form of this module.

pub const ROOT: &str = "skillmesh";

/// Everything skillmesh says, for `skillmesh watch` and `z_sub -k 'skillmesh/**'`.
pub const ALL: &str = "skillmesh/**";

// --- knowledge base -------------------------------------------------------------------
pub const KB_SNAPSHOT: &str = "skillmesh/kb/snapshot";
pub const KB_QUERY: &str = "skillmesh/kb/query";
pub const KB_UPDATE: &str = "skillmesh/kb/update";
pub const KB_RELOAD: &str = "skillmesh/kb/reload";
pub const KB_EVENTS: &str = "skillmesh/kb/events";
pub const KB_INSTANCE_ANY: &str = "skillmesh/kb/instance/*";
pub const KB_CONCEPT_ANY: &str = "skillmesh/kb/concept/*";

pub fn kb_instance(id: &str) -> String {
    format!("skillmesh/kb/instance/{id}")
}
pub fn kb_concept(name: &str) -> String {
    format!("skillmesh/kb/concept/{name}")
}

// --- services (presence) --------------------------------------------------------------
/// Liveliness token of one running service process: `skillmesh/service/{name}/{instance}`.
pub fn service_alive(name: &str, instance: &str) -> String {
    format!("skillmesh/service/{name}/{instance}")
}
pub const SERVICE_ALIVE_ANY: &str = "skillmesh/service/**";
pub fn service_info(name: &str, instance: &str) -> String {
    format!("skillmesh/service/{name}/{instance}/info")
}
pub const SERVICE_INFO_ANY: &str = "skillmesh/service/*/*/info";

// --- robots -----------------------------------------------------------------------------
pub const ROBOT_ALIVE_ANY: &str = "skillmesh/robot/*/alive";
pub fn robot_alive(id: &str) -> String {
    format!("skillmesh/robot/{id}/alive")
}
pub fn robot_check(id: &str) -> String {
    format!("skillmesh/robot/{id}/check")
}
pub fn robot_estimate(id: &str) -> String {
    format!("skillmesh/robot/{id}/estimate")
}
pub fn robot_assess(id: &str) -> String {
    format!("skillmesh/robot/{id}/assess")
}
pub fn robot_cancel(id: &str) -> String {
    format!("skillmesh/robot/{id}/cancel")
}
pub fn robot_command(id: &str) -> String {
    format!("skillmesh/robot/{id}/command")
}
pub fn robot_outcome(id: &str) -> String {
    format!("skillmesh/robot/{id}/outcome")
}
pub const ROBOT_OUTCOME_ANY: &str = "skillmesh/robot/*/outcome";
pub fn robot_state(id: &str) -> String {
    format!("skillmesh/robot/{id}/state")
}
pub const ROBOT_STATE_ANY: &str = "skillmesh/robot/*/state";
pub fn robot_inject(id: &str) -> String {
    format!("skillmesh/robot/{id}/inject")
}
/// The robot's command log (every command id executed, once), for duplicate checks.
pub fn robot_log(id: &str) -> String {
    format!("skillmesh/robot/{id}/log")
}
/// Liveliness of an adapter process: `skillmesh/adapter/{robot_type}/{instance}`.
pub fn adapter_alive(robot_type: &str, instance: &str) -> String {
    format!("skillmesh/adapter/{robot_type}/{instance}")
}

/// The robot id in a `skillmesh/robot/{id}/...` key.
pub fn robot_id_of(key: &str) -> Option<&str> {
    let rest = key.strip_prefix("skillmesh/robot/")?;
    rest.split('/').next().filter(|s| !s.is_empty())
}

// --- NLU, dialogue, planner, executor -------------------------------------------------
pub const NLU_PARSE: &str = "skillmesh/nlu/parse";
pub const NLU_MODEL: &str = "skillmesh/nlu/model";
pub fn nlu_export(format: &str) -> String {
    format!("skillmesh/nlu/export/{format}")
}
pub fn dialogue_user(session: &str) -> String {
    format!("skillmesh/dialogue/{session}/user")
}
pub fn dialogue_system(session: &str) -> String {
    format!("skillmesh/dialogue/{session}/system")
}
pub const DIALOGUE_USER_ANY: &str = "skillmesh/dialogue/*/user";
/// Speech recognition: `RecognizeRequest` → `RecognizeReply`.
pub const VOICE_RECOGNIZE: &str = "skillmesh/voice/recognize";
pub const PLANNER_PLAN: &str = "skillmesh/planner/plan";
/// Plan and hand the plan to the executor in one request (what the dialogue does after
/// every plan); its own key so that ACLs grant it like `executor/submit`.
pub const PLANNER_SUBMIT: &str = "skillmesh/planner/submit";
pub const EXECUTOR_SUBMIT: &str = "skillmesh/executor/submit";
pub const EXECUTOR_JOBS: &str = "skillmesh/executor/jobs";
pub const EXECUTOR_CONTROL: &str = "skillmesh/executor/control";
pub const EXECUTOR_QUEUE: &str = "skillmesh/executor/queue";
pub fn executor_job(id: &str) -> String {
    format!("skillmesh/executor/job/{id}")
}
pub fn executor_events(job: &str) -> String {
    format!("skillmesh/executor/events/{job}")
}
pub const EXECUTOR_EVENTS_ANY: &str = "skillmesh/executor/events/*";
/// Jobs that reached an exception node, for an external transfer-of-control handler (§6.4.3).
pub const EXECUTOR_EXCEPTIONS: &str = "skillmesh/executor/exceptions";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn robot_id_is_read_back_from_its_keys() {
        assert_eq!(robot_id_of(&robot_outcome("kuka_1")), Some("kuka_1"));
        assert_eq!(robot_id_of(&robot_alive("mavic_1")), Some("mavic_1"));
        assert_eq!(robot_id_of("skillmesh/kb/snapshot"), None);
        assert_eq!(robot_id_of("skillmesh/robot/"), None);
    }
}
