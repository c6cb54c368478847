//! The interpreter inputs the planner simulates with and the executor runs with; both
//! must build them the same way, or the executor would not run what was simulated.

/// Free-variable bindings (variable → place id) as the interpreter takes them. The planner
/// simulates and the executor runs with the same form, like [`run_options`].
pub fn run_bindings(
    bindings: &std::collections::BTreeMap<String, String>,
) -> std::collections::BTreeMap<String, serde_json::Value> {
    bindings
        .iter()
        .map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone())))
        .collect()
}

/// Interpreter options for a task call: its language and the context its tasks may read
/// with `context('worker_location')`. The planner and the executor must agree on these,
/// or the executor would not run what the planner simulated.
pub fn run_options(call: &skillmesh_proto::TaskCall) -> skillmesh_taskmodel::RunOptions {
    let mut o = skillmesh_taskmodel::RunOptions {
        language: call.lang.clone().unwrap_or_else(|| "en".into()),
        ..Default::default()
    };
    if let Some(at) = &call.worker_location {
        o.context.insert(
            "worker_location".into(),
            serde_json::Value::String(at.clone()),
        );
    }
    if let Some(s) = &call.session {
        o.context
            .insert("session".into(), serde_json::Value::String(s.clone()));
    }
    o
}
