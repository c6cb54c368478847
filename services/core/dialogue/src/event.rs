//! What goes into a session and what comes out of it.

use serde::{Deserialize, Serialize};
use skillmesh_proto::dialogue::SystemKind;
use skillmesh_proto::executor::JobEvent;
use skillmesh_proto::kb::ChangeSet;
use skillmesh_proto::nlu::ParseReply;
use skillmesh_proto::planner::{Plan, PlanReply};
use skillmesh_proto::task::ParamKind;
use skillmesh_proto::TaskCall;
use uuid::Uuid;

/// Something that happened to a session. The service does the IO (NLU parse, planner query,
/// executor submit, job events) and feeds the results in.
#[derive(Clone, Debug)]
pub enum Event {
    /// The worker said something; `parse` is the NLU's reading (with an intent filter when the
    /// session awaits a parameter or yes/no, see [`crate::Session::expectation`]).
    UserSaid {
        text: String,
        parse: ParseReply,
        asr_confidence: Option<f64>,
    },
    /// The planner's answer to the last [`Action::RequestPlan`].
    PlanResult(PlanReply),
    /// The executor accepted the oldest outstanding [`Action::Submit`].
    Submitted { job_id: Uuid },
    /// The executor refused the oldest outstanding [`Action::Submit`].
    SubmitFailed { reason: String },
    /// A job event (the service routes events of this session's jobs here; others are ignored).
    Job(JobEvent),
}

/// What the service should do.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Say this to the worker (publish a `SystemUtterance`, speak it).
    Say(Say),
    /// Ask the planner (`skillmesh/planner/plan`); answer with [`Event::PlanResult`].
    RequestPlan(TaskCall),
    /// Enqueue at the executor; answer with [`Event::Submitted`] or [`Event::SubmitFailed`].
    Submit(Box<Plan>),
    /// Cancel a job (`skillmesh/executor/control`, action cancel).
    CancelJob(Uuid),
    /// Apply a change set to the KB (`skillmesh/kb/update`): manual work of the worker, and
    /// bookkeeping the task effects do not do (the study workpiece's `last_added`).
    ReportKb(ChangeSet),
}

/// One system line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Say {
    pub text: String,
    pub kind: SystemKind,
    /// True when the dialogue now waits for the worker (question or yes/no).
    pub awaiting_input: bool,
    /// The parameter asked for, when `kind` is `Question`.
    pub awaiting_parameter: Option<String>,
    /// The job the line is about, if any.
    pub job_id: Option<Uuid>,
}

/// What the session waits for, so the service can parse the next utterance with an intent
/// filter (yes/no: `affirm`, `deny`, `cancel`) or with the awaited parameter's type in mind.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "awaiting")]
pub enum Expectation {
    /// A new request: parse freely.
    Request,
    /// Yes or no to "You want me to ...?".
    YesNo,
    /// One parameter of `task`.
    Parameter {
        task: String,
        name: String,
        kind: ParamKind,
        /// Concept constraints (instance / location parameters).
        concepts: Vec<String>,
        /// Allowed values (choice parameters).
        values: Vec<String>,
    },
}

impl Expectation {
    /// Intents worth keeping when parsing the next utterance: none (= all), in every state.
    /// A bare answer is read through its entities; and a worker asked "You want me to ...?"
    /// may answer with a corrected request ("no — paint it red"), which a yes/no-only parse
    /// would hide. The NLU tells "yes"/"no"/"ja"/"nein" apart well unfiltered, and the
    /// session also knows the words.
    pub fn intent_filter(&self) -> Vec<String> {
        vec![]
    }
}
