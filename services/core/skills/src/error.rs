//! Errors of the skill model: bad fixtures and bad configuration, each naming where.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum SkillsError {
    /// YAML that does not parse or does not fit the expected shape; serde_yaml's message
    /// carries line and column.
    #[error("{source_name}: {message}")]
    Yaml {
        source_name: String,
        message: String,
    },
    /// A robot entry that parses but makes no sense.
    #[error("{source_name}: robot #{index} ({id}): field `{field}`: {problem}")]
    InvalidRobot {
        source_name: String,
        index: usize,
        id: String,
        field: String,
        problem: String,
    },
    /// A cost weight that would make the metric meaningless (negative, NaN, infinite).
    #[error("cost weights: field `{field}` = {value}: {problem}")]
    InvalidWeight {
        field: String,
        value: f64,
        problem: String,
    },
    /// A usage count that is negative or not finite.
    #[error(
        "cost model: usage of capability `{capability}` = {value}: must be a finite number >= 0"
    )]
    InvalidUsage { capability: String, value: f64 },
    /// Bench configuration out of range.
    #[error("bench config: field `{field}`: {problem}")]
    InvalidBench { field: String, problem: String },
}
