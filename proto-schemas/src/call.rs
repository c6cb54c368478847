//! A task call: which task, with which arguments, for whom — `inspect_object(object=edelgold_b_minus)`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct TaskCall {
    pub task: String,
    /// Parameter name → value (KB ids and list values as strings, numbers as numbers).
    #[serde(default)]
    pub args: BTreeMap<String, serde_json::Value>,
    /// The dialogue session that asked, if any (job events and speech go back there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub session: Option<String>,
    /// Where the worker is (`workbench`); "bring me" tasks deliver there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worker_location: Option<String>,
    /// Language of the session, for speech during execution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lang: Option<String>,
}

/// Why a `TASK(param=value, ...)` string is not a task call.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CallSyntaxError {
    pub column: usize,
    pub message: String,
}

impl std::fmt::Display for CallSyntaxError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "column {}: {}", self.column, self.message)
    }
}

impl std::error::Error for CallSyntaxError {}

fn is_ident(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
}

impl TaskCall {
    pub fn new(task: impl Into<String>) -> Self {
        Self {
            task: task.into(),
            ..Default::default()
        }
    }

    pub fn arg(mut self, name: impl Into<String>, value: impl Into<serde_json::Value>) -> Self {
        self.args.insert(name.into(), value.into());
        self
    }

    /// Parses `task(param=value, other="text with, comma", n=3)`. Values are JSON when
    /// they parse as a number, bool or quoted string, else bare words.
    pub fn parse(text: &str) -> Result<TaskCall, CallSyntaxError> {
        let err = |column: usize, message: &str| CallSyntaxError {
            column: column + 1,
            message: message.to_string(),
        };
        let text = text.trim();
        let (task, rest) = match text.find('(') {
            Some(i) => (&text[..i], &text[i + 1..]),
            None => (text, ")"),
        };
        let task = task.trim();
        if !is_ident(task) {
            return Err(err(0, "expected a task name such as `bring_object`"));
        }
        let Some(body) = rest.trim_end().strip_suffix(')') else {
            return Err(err(text.len(), "missing closing `)`"));
        };
        let offset = task.len() + 1;
        let mut call = TaskCall::new(task);
        // Split on commas outside quotes.
        let mut parts = Vec::new();
        let (mut start, mut quoted) = (0, false);
        for (i, c) in body.char_indices() {
            match c {
                '"' => quoted = !quoted,
                ',' if !quoted => {
                    parts.push((start, &body[start..i]));
                    start = i + 1;
                }
                _ => {}
            }
        }
        if quoted {
            return Err(err(offset + body.len(), "unterminated string"));
        }
        parts.push((start, &body[start..]));
        for (at, part) in parts {
            if part.trim().is_empty() {
                if body.trim().is_empty() {
                    break;
                }
                return Err(err(offset + at, "empty argument"));
            }
            let Some((name, value)) = part.split_once('=') else {
                return Err(err(offset + at, "expected `param=value`"));
            };
            let (name, value) = (name.trim(), value.trim());
            if !is_ident(name) {
                return Err(err(
                    offset + at,
                    "parameter names are letters, digits and `_`",
                ));
            }
            if value.is_empty() {
                return Err(err(offset + at + part.len(), "missing value"));
            }
            let v = serde_json::from_str::<serde_json::Value>(value)
                .ok()
                .filter(|v| v.is_number() || v.is_boolean() || v.is_string())
                .unwrap_or_else(|| serde_json::Value::String(value.to_string()));
            if call.args.insert(name.to_string(), v).is_some() {
                return Err(err(offset + at, &format!("parameter `{name}` given twice")));
            }
        }
        Ok(call)
    }
}

impl std::fmt::Display for TaskCall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}(", self.task)?;
        for (i, (k, v)) in self.args.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            match v {
                serde_json::Value::String(s) if is_ident(s) => write!(f, "{k}={s}")?,
                other => write!(f, "{k}={other}")?,
            }
        }
        write!(f, ")")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints_task_calls() {
        let c =
            TaskCall::parse("inspect_object(object=edelgold_b_minus, aspect=scratches)").unwrap();
        assert_eq!(c.task, "inspect_object");
        assert_eq!(c.args["object"], "edelgold_b_minus");
        assert_eq!(
            c.to_string(),
            "inspect_object(aspect=scratches, object=edelgold_b_minus)"
        );
        let c = TaskCall::parse(r#"say(text="hello, world", n=3, ok=true)"#).unwrap();
        assert_eq!(c.args["text"], "hello, world");
        assert_eq!(c.args["n"], 3);
        assert_eq!(c.args["ok"], true);
        assert!(TaskCall::parse("ship_workpiece()").unwrap().args.is_empty());
        assert!(TaskCall::parse("ship_workpiece").unwrap().args.is_empty());
    }

    #[test]
    fn syntax_errors_name_the_column() {
        let e = TaskCall::parse("bring_object(object)").unwrap_err();
        assert!(e.message.contains("param=value"), "{e}");
        assert_eq!(
            TaskCall::parse("bring_object(object=x")
                .unwrap_err()
                .message,
            "missing closing `)`"
        );
        assert!(TaskCall::parse("bring_object(object=x, object=y)")
            .unwrap_err()
            .message
            .contains("twice"));
        assert!(TaskCall::parse("(x=1)").is_err());
    }
}
