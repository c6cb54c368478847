//! Errors: load problems with file and line, validation problems, query errors.

use std::fmt;

/// One problem found while loading a KB, e.g.
/// `concepts.yaml:12: Wood_screw.parents: unknown parent concept `Scrw``.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct LoadError {
    pub file: String,
    /// 1-based; 0 when the problem has no line (e.g. a snapshot).
    pub line: usize,
    /// `Entity.section` (or a YAML path for syntax problems).
    pub key: String,
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: {}: {}",
            self.file, self.line, self.key, self.message
        )
    }
}

/// Whether a problem is about a concept or an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EntityKind {
    Concept,
    Instance,
}

/// A validation problem of the whole KB, independent of where the definitions
/// came from (files or change sets); mapped to `LoadError` or `ChangeError`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    pub kind: EntityKind,
    pub entity: String,
    /// Section and name for position lookup, e.g. `properties.weight_g` or `parents.Scrw`.
    pub path: String,
    /// The field shown to people, e.g. `parents` or `properties.weight_g`.
    pub field: String,
    pub message: String,
    /// Another entity whose change may have caused this (a removed reference target).
    pub caused_by: Option<String>,
}

impl Problem {
    pub fn new(
        kind: EntityKind,
        entity: &str,
        path: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        let path = path.into();
        let field = shown_field(&path);
        Problem {
            kind,
            entity: entity.to_string(),
            path,
            field,
            message: message.into(),
            caused_by: None,
        }
    }

    pub fn caused_by(mut self, other: &str) -> Self {
        self.caused_by = Some(other.to_string());
        self
    }
}

/// List items (`parents.X`, `concepts.X`, `skills.move.X`) show their list, not the item.
fn shown_field(path: &str) -> String {
    let mut parts: Vec<&str> = path.split('.').collect();
    match parts.first().copied() {
        Some("parents") | Some("concepts") => parts.truncate(1),
        Some("skills") | Some("labels") => parts.truncate(2),
        _ => {}
    }
    parts.join(".")
}

/// A refused query (unknown id, ambiguous property, ...).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct QueryError(pub String);

impl From<QueryError> for skillmesh_proto::kb::KbQueryError {
    fn from(e: QueryError) -> Self {
        skillmesh_proto::kb::KbQueryError { message: e.0 }
    }
}
