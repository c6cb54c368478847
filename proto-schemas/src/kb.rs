//! Knowledge-base definitions, views and change sets (thesis §4.1–4.4).
//!
//! These are the data of the TBox (concepts) and ABox (instances) as they travel
//! between services: a whole-KB snapshot for simulation on a copy, one resolved
//! concept or instance for `kb show`, change sets with revisions, and queries.
//! The logic (inheritance, validation, queries) lives in `skillmesh-ontology`.

use crate::skill::SkillSet;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;

/// Human labels per language (`en`, `de`, ...); the first label of a language is
/// the display label, the rest are synonyms the NLU trains on.
pub type Labels = BTreeMap<String, Vec<String>>;

/// The type a concept may declare for a property. `Ref` values are instance ids.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ValueType {
    #[default]
    Any,
    String,
    Number,
    Integer,
    Bool,
    List,
    Object,
    /// The id of another instance (e.g. `location: storage`).
    Ref,
}

/// A property declared by a concept: a placeholder (`default: null`) or a value
/// children and instances inherit. `Value::Null` always type-checks (unassigned).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PropertyDecl {
    #[serde(default, rename = "type")]
    pub value_type: ValueType,
    /// Item type when `value_type` is `List`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub items: Option<ValueType>,
    /// For `Ref` (or a list of refs): the referenced instance must be of this concept.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub concept: Option<String>,
    #[serde(default)]
    pub default: Value,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

/// Where a robot may use a skill (Definitions 1–2): every location of the KB, or
/// a list of `Location` and `Zone` instance ids.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LocationSpec {
    All,
    Only(Vec<String>),
}

/// Comparison used by interface fit rules (§7.3.1, Fig. 76).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CompareOp {
    /// Same value (numbers compared with a tiny tolerance).
    Equal,
    /// Lists (or scalars) share at least one element.
    Overlap,
    Less,
    LessOrEqual,
    Greater,
    GreaterOrEqual,
}

/// `left op right`, where left and right are properties, optionally qualified
/// by the concept that declares them (`ThreadedScrew.screw_length_mm`). The two
/// objects being compared are assigned to the sides by who has which property.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct FitRule {
    pub left: String,
    pub op: CompareOp,
    pub right: String,
}

/// A TBox concept as written in `concepts.yaml`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ConceptDef {
    pub name: String,
    #[serde(default)]
    pub parents: Vec<String>,
    /// Properties this concept declares (new slots, kept apart from same-named
    /// inherited ones).
    #[serde(default)]
    pub properties: BTreeMap<String, PropertyDecl>,
    /// Values for inherited properties; keys are `property` or `Parent.property`.
    #[serde(default, rename = "override")]
    pub overrides: BTreeMap<String, Value>,
    /// Robot concepts: capability → where instances may use it.
    #[serde(default)]
    pub skills: BTreeMap<String, LocationSpec>,
    /// Skill concepts (sub-concepts of `RobotSkill`): the capability name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capability: Option<String>,
    /// Interface concepts (sub-concepts of `Interface`): extra comparison rules.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fit: Vec<FitRule>,
    #[serde(default)]
    pub labels: Labels,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub doc: Option<String>,
}

/// An ABox instance as written in `instances.yaml`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct InstanceDef {
    pub id: String,
    pub concepts: Vec<String>,
    /// Values; keys are `property`, `Parent.property`, or new instance-only names.
    #[serde(default)]
    pub properties: BTreeMap<String, Value>,
    #[serde(default)]
    pub labels: Labels,
    /// Robot instances: capability → where this robot may use it (wins over concepts).
    #[serde(default)]
    pub skills: BTreeMap<String, LocationSpec>,
}

/// The whole KB (user concepts and instances; built-in concepts are implied).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct KbSnapshot {
    pub revision: u64,
    pub concepts: Vec<ConceptDef>,
    pub instances: Vec<InstanceDef>,
}

/// Where a resolved property value comes from.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", tag = "kind", content = "name")]
pub enum ValueOrigin {
    /// Declared default or `override` of this concept.
    Concept(String),
    /// Set on the instance itself.
    Instance,
}

/// One property after inheritance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ResolvedProperty {
    pub name: String,
    /// The concept declaring the slot; `None` for instance-only properties.
    pub declared_by: Option<String>,
    pub value_from: ValueOrigin,
    pub value: Value,
    pub value_type: ValueType,
}

impl ResolvedProperty {
    /// `Declarer.name` (or plain `name` for instance-only properties).
    pub fn qualified_name(&self) -> String {
        match &self.declared_by {
            Some(d) => format!("{d}.{}", self.name),
            None => self.name.clone(),
        }
    }
}

/// One instance as `kb show` prints it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct InstanceView {
    pub id: String,
    pub concepts: Vec<String>,
    /// Every concept the instance is (transitively), sorted.
    pub ancestors: Vec<String>,
    pub labels: Labels,
    pub properties: Vec<ResolvedProperty>,
    /// Present for robots.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skillset: Option<SkillSet>,
    pub revision: u64,
}

/// One concept as `kb show` prints it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ConceptView {
    pub name: String,
    pub parents: Vec<String>,
    /// Every concept this one is (transitively, itself excluded), sorted.
    pub ancestors: Vec<String>,
    pub children: Vec<String>,
    pub builtin: bool,
    pub labels: Labels,
    pub properties: Vec<ResolvedProperty>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capability: Option<String>,
    /// Instances of this concept, transitively, sorted.
    pub instances: Vec<String>,
    pub revision: u64,
}

/// One change of a change set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", tag = "op")]
pub enum Change {
    SetProperty {
        id: String,
        property: String,
        value: Value,
    },
    /// Removes the instance's own value (an inherited value shows again).
    RemoveProperty {
        id: String,
        property: String,
    },
    AddInstance {
        instance: InstanceDef,
    },
    RemoveInstance {
        id: String,
    },
    /// e.g. a housing becomes a `FinishedWristwatch`.
    AddConcepts {
        id: String,
        concepts: Vec<String>,
    },
    RemoveConcepts {
        id: String,
        concepts: Vec<String>,
    },
    SetLabels {
        id: String,
        labels: Labels,
    },
    /// TBox change at run time.
    AddConcept {
        concept: ConceptDef,
    },
}

impl Change {
    /// The instance or concept the change is about.
    pub fn target(&self) -> &str {
        match self {
            Change::SetProperty { id, .. }
            | Change::RemoveProperty { id, .. }
            | Change::RemoveInstance { id }
            | Change::AddConcepts { id, .. }
            | Change::RemoveConcepts { id, .. }
            | Change::SetLabels { id, .. } => id,
            Change::AddInstance { instance } => &instance.id,
            Change::AddConcept { concept } => &concept.name,
        }
    }
}

/// Applied atomically; refused when `expected_revision` is given and differs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ChangeSet {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expected_revision: Option<u64>,
    pub changes: Vec<Change>,
}

/// Why a change set was refused: which change, which id, which field.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct ChangeError {
    /// Index of the change in the set (`None` for set-level errors such as a
    /// revision conflict).
    pub index: Option<usize>,
    pub id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    pub message: String,
}

impl std::fmt::Display for ChangeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.index {
            Some(i) => write!(f, "change #{i}: ")?,
            None => write!(f, "change set: ")?,
        }
        write!(f, "{}", self.id)?;
        if let Some(field) = &self.field {
            write!(f, ".{field}")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// Published on `skillmesh/kb/events` after a change set was applied.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct KbEvent {
    pub revision: u64,
    pub changes: Vec<Change>,
}

/// A property filter of a `find` query.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PropertyFilter {
    /// `property` or `Concept.property`.
    pub property: String,
    pub op: FilterOp,
    /// Ignored by `exists` / `missing`.
    #[serde(default)]
    pub value: Value,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FilterOp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    /// The property's value is a list containing `value`, or a string containing it.
    Contains,
    /// Set and not null.
    Exists,
    /// Unset or null.
    Missing,
}

/// "Nearest object with properties" (§4.5 computation nodes).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FindQuery {
    /// The instance must be all of these concepts.
    #[serde(default)]
    pub concepts: Vec<String>,
    #[serde(default)]
    pub filters: Vec<PropertyFilter>,
    /// Sort by distance to this location (or entity, via its location).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub near: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<usize>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FoundInstance {
    pub id: String,
    /// Metres to `near`; `None` when either position is unknown (sorted last).
    pub distance_m: Option<f64>,
}

/// One comparison made by a fit check.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FitCheck {
    pub interface: String,
    pub left: String,
    pub op: CompareOp,
    pub right: String,
    pub left_value: Value,
    pub right_value: Value,
    pub ok: bool,
}

/// Does `a` fit `b`? Every interface concept both share, every comparison made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FitReport {
    pub a: String,
    pub b: String,
    pub fits: bool,
    pub checks: Vec<FitCheck>,
}

/// Requests served on `skillmesh/kb/query`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", tag = "query")]
pub enum KbQuery {
    Isa { id: String, concept: String },
    InstancesOf { concept: String },
    Property { id: String, property: String },
    Find(FindQuery),
    Fits { a: String, b: String },
    Fitting { target: String, concept: String },
    Skillset { robot: String },
    Distance { from: String, to: String },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", tag = "answer", content = "value")]
pub enum KbAnswer {
    Bool(bool),
    Ids(Vec<String>),
    Property(ResolvedProperty),
    Found(Vec<FoundInstance>),
    Fit(FitReport),
    Skillset(SkillSet),
    Distance(Option<f64>),
}

/// A refused query.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct KbQueryError {
    pub message: String,
}
