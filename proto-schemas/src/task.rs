//! Task graph format (owned by the task-model work; see services/core/taskmodel).
//!
//! One task per YAML file under `tasks/<scenario>/`, and one skill library per scenario
//! (`tasks/<scenario>/skills.yaml`) that declares, once, what each skill does to the world
//! (thesis §4.5). Expressions (locations, inputs, conditions, assignments) are strings in the
//! small expression language of `skillmesh-taskmodel::expr`: identifiers are variables,
//! `'text'` is a string or instance id, `a.b` reads a KB property.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Per-language text, keyed by language code (`en`, `de`).
pub type Texts = BTreeMap<String, String>;

/// A task file: one directed graph with one entry node and one or more end nodes (Fig. 52).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// Task id; subtask calls and intents refer to it.
    pub id: String,
    #[serde(default)]
    pub description: String,
    /// Whether the worker may call it (then it carries sentence templates on its entry).
    #[serde(default)]
    pub callable: bool,
    /// Location variables that are never assigned in the task; the planner binds them (§7.3.3,
    /// `location_B` of "inspect object").
    #[serde(default)]
    pub free_variables: Vec<FreeVariableDef>,
    pub nodes: Vec<NodeDef>,
}

/// A variable the planner binds from outside (it enumerates candidate values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FreeVariableDef {
    pub name: String,
    /// Concepts every candidate value must be an instance of (usually none: any location).
    #[serde(default)]
    pub concepts: Vec<String>,
    #[serde(default)]
    pub description: String,
}

/// The kind of value a parameter holds (§6.2.1: parameters carry a checkable type).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ParamKind {
    /// An instance of the KB that is an instance of all `concepts`.
    Instance,
    /// A location instance of the KB.
    Location,
    /// One value of the closed list `values` (colours, directions, ...).
    Choice,
    Number,
    Text,
    Boolean,
}

/// An entry parameter of a task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParameterDef {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: ParamKind,
    /// Concept constraints (conjunction) for `instance` and `location` parameters.
    #[serde(default)]
    pub concepts: Vec<String>,
    /// Allowed values of a `choice` parameter.
    #[serde(default)]
    pub values: Vec<String>,
    #[serde(default = "yes")]
    pub required: bool,
    /// Value of an optional parameter the caller did not give.
    #[serde(default)]
    pub default: Option<serde_json::Value>,
    /// The question the dialogue asks when the parameter is missing, per language.
    #[serde(default)]
    pub ask: Texts,
    #[serde(default)]
    pub description: String,
}

fn yes() -> bool {
    true
}

/// A node of the task graph; `id` is unique within the file (branches included).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum NodeDef {
    Entry(EntryNode),
    End(EndNode),
    Robot(RobotNode),
    Turnover(TurnoverNode),
    Say(SayNode),
    Compute(ComputeNode),
    If(IfNode),
    Selector(SelectorNode),
    Parallel(ParallelNode),
    Call(CallNode),
    Exception(ExceptionNode),
    Log(LogNode),
}

/// The node types, in the order of Fig. 60, for messages and tools.
pub const NODE_TYPES: &[&str] = &[
    "entry",
    "end",
    "robot",
    "turnover",
    "say",
    "compute",
    "if",
    "selector",
    "parallel",
    "call",
    "exception",
    "log",
];

impl NodeDef {
    pub fn id(&self) -> &str {
        match self {
            NodeDef::Entry(n) => &n.id,
            NodeDef::End(n) => &n.id,
            NodeDef::Robot(n) => &n.id,
            NodeDef::Turnover(n) => &n.id,
            NodeDef::Say(n) => &n.id,
            NodeDef::Compute(n) => &n.id,
            NodeDef::If(n) => &n.id,
            NodeDef::Selector(n) => &n.id,
            NodeDef::Parallel(n) => &n.id,
            NodeDef::Call(n) => &n.id,
            NodeDef::Exception(n) => &n.id,
            NodeDef::Log(n) => &n.id,
        }
    }

    pub fn type_name(&self) -> &'static str {
        match self {
            NodeDef::Entry(_) => "entry",
            NodeDef::End(_) => "end",
            NodeDef::Robot(_) => "robot",
            NodeDef::Turnover(_) => "turnover",
            NodeDef::Say(_) => "say",
            NodeDef::Compute(_) => "compute",
            NodeDef::If(_) => "if",
            NodeDef::Selector(_) => "selector",
            NodeDef::Parallel(_) => "parallel",
            NodeDef::Call(_) => "call",
            NodeDef::Exception(_) => "exception",
            NodeDef::Log(_) => "log",
        }
    }
}

/// Entry: parameters, and for callable tasks the annotated sentence templates per language
/// (`{slot}`, `[optional]`, `(a|b)`, nesting allowed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EntryNode {
    pub id: String,
    #[serde(default)]
    pub parameters: Vec<ParameterDef>,
    #[serde(default)]
    pub templates: BTreeMap<String, Vec<String>>,
    pub next: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EndNode {
    pub id: String,
}

/// Robot node: one skill, a location (expression, often a variable), further inputs, and one
/// transition per outcome of the skill (`other` catches the outcomes not named).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotNode {
    pub id: String,
    pub skill: String,
    pub location: String,
    #[serde(default)]
    pub inputs: BTreeMap<String, String>,
    /// Skill output name → variable that receives it.
    #[serde(default)]
    pub outputs: BTreeMap<String, String>,
    #[serde(default)]
    pub on: BTreeMap<String, String>,
}

/// Robot turnover: another robot may (but need not) do what follows (Fig. 55).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TurnoverNode {
    pub id: String,
    pub next: Option<String>,
}

/// Speech output to the worker; `{expr}` in the text interpolates a value (instances by label).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SayNode {
    pub id: String,
    pub text: Texts,
    pub next: Option<String>,
}

/// One assignment `var := value` of a computation node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Assignment {
    pub var: String,
    pub value: String,
}

/// Computation: assignments evaluated in order (KB queries, arithmetic, comparisons).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComputeNode {
    pub id: String,
    pub assign: Vec<Assignment>,
    pub next: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IfNode {
    pub id: String,
    pub condition: String,
    pub then: Option<String>,
    #[serde(rename = "else")]
    pub otherwise: Option<String>,
}

/// A branch of a selector or parallel node: a sub-graph with its own start and end nodes
/// (reaching an `end` inside a branch means the branch is done). Edges between branches are
/// invalid (§4.5.5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BranchDef {
    pub name: String,
    pub start: String,
    pub nodes: Vec<NodeDef>,
}

/// Skill selector: exactly one branch runs; the planner's assignment picks it (Fig. 57).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SelectorNode {
    pub id: String,
    pub branches: Vec<BranchDef>,
    pub next: Option<String>,
}

/// Parallel execution: all branches run; they join at the node's end (Fig. 58). Each branch
/// opens its own robot segment; after the join a new segment starts, unless `continues` names
/// the branch whose robot carries on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParallelNode {
    pub id: String,
    pub branches: Vec<BranchDef>,
    #[serde(default)]
    pub continues: Option<String>,
    /// The branch run by the robot that was working before the parallel node (its segment
    /// goes on); the other branches open new segments.
    #[serde(default)]
    pub inherits: Option<String>,
    pub next: Option<String>,
}

/// Subtask call: parameter name → expression evaluated in the caller's scope (§4.5.6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CallNode {
    pub id: String,
    pub task: String,
    #[serde(default)]
    pub args: BTreeMap<String, String>,
    pub next: Option<String>,
    /// Where to continue when the subtask raises an exception (otherwise the exception ends
    /// the whole task); the exception's text goes into `exception_var` when given.
    #[serde(default)]
    pub on_exception: Option<String>,
    #[serde(default)]
    pub exception_var: Option<String>,
}

/// Exception: the task cannot go on; the worker is warned (text per language, interpolated).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExceptionNode {
    pub id: String,
    #[serde(default)]
    pub text: Texts,
}

/// Log entry (interpolated like speech).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LogNode {
    pub id: String,
    pub message: String,
    pub next: Option<String>,
}

/// `tasks/<scenario>/skills.yaml`: what every skill takes, can end with, and does to the KB.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SkillLibraryFile {
    pub skills: BTreeMap<String, SkillDef>,
}

/// One skill's declaration. The location input is implicit (every robot node has one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SkillDef {
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub inputs: BTreeMap<String, SkillInputDef>,
    /// Output name → value the simulation assumes.
    #[serde(default)]
    pub outputs: BTreeMap<String, SkillOutputDef>,
    /// Outcome names, i.e. the transitions a robot node of this skill must provide.
    pub outcomes: Vec<String>,
    /// Outcome → effects on the KB when the robot reports that outcome.
    #[serde(default)]
    pub effects: BTreeMap<String, Vec<EffectDef>>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SkillInputDef {
    #[serde(rename = "type")]
    pub kind: ParamKind,
    #[serde(default)]
    pub values: Vec<String>,
    #[serde(default = "yes")]
    pub required: bool,
    #[serde(default)]
    pub default: Option<serde_json::Value>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SkillOutputDef {
    #[serde(default)]
    pub simulated: serde_json::Value,
    #[serde(default)]
    pub description: String,
}

/// One effect. Expressions see `robot` (the robot that acted), `location` and the inputs and
/// outputs of the action. Exactly one of `set`, `add_concept`, `remove_concept`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EffectDef {
    /// Condition; the effect applies only when it is true.
    #[serde(default)]
    pub when: Option<String>,
    /// Expression naming the instance changed.
    pub instance: String,
    /// Property to set to `value`.
    #[serde(default)]
    pub set: Option<String>,
    #[serde(default)]
    pub value: Option<String>,
    #[serde(default)]
    pub add_concept: Option<String>,
    #[serde(default)]
    pub remove_concept: Option<String>,
}
