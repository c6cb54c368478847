//! Refusals the dialogue can say (in English and German) and act on (cause, parameter,
//! data). Every refusal of the planner is built here so the two languages stay together.

use serde_json::{Map, Value};
use skillmesh_proto::planner::{Refusal, Stage};
use std::collections::BTreeMap;

/// A refusal with its sentence in English (`message`) and German (`messages["de"]`).
pub fn refusal(stage: Stage, cause: &str, en: impl Into<String>, de: impl Into<String>) -> Refusal {
    let en = en.into();
    let mut messages = BTreeMap::new();
    messages.insert("en".to_string(), en.clone());
    messages.insert("de".to_string(), de.into());
    Refusal {
        stage,
        cause: cause.into(),
        message: en,
        messages,
        parameter: None,
        data: Map::new(),
    }
}

/// Builder-style additions.
pub trait RefusalExt {
    fn with_parameter(self, parameter: impl Into<String>) -> Self;
    fn with_data(self, key: &str, value: impl Into<Value>) -> Self;
}

impl RefusalExt for Refusal {
    fn with_parameter(mut self, parameter: impl Into<String>) -> Self {
        self.parameter = Some(parameter.into());
        self
    }

    fn with_data(mut self, key: &str, value: impl Into<Value>) -> Self {
        self.data.insert(key.to_string(), value.into());
        self
    }
}

/// "a, b and c" / "a, b und c".
pub fn join_words(items: &[String], and: &str) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} {and} {last}", rest.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_languages_and_data_are_filled() {
        let r = refusal(Stage::Match, "no_robot", "No robot.", "Kein Roboter.")
            .with_parameter("object")
            .with_data("object", "x");
        assert_eq!(r.message, "No robot.");
        assert_eq!(r.messages["de"], "Kein Roboter.");
        assert_eq!(r.messages["en"], r.message);
        assert_eq!(r.parameter.as_deref(), Some("object"));
        assert_eq!(r.data["object"], "x");
        assert_eq!(
            join_words(&["a".into(), "b".into(), "c".into()], "and"),
            "a, b and c"
        );
        assert_eq!(join_words(&["a".into()], "und"), "a");
    }
}
