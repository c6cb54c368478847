//! Location terms: a concrete location id or a variable that the robots' skills bind later
//! (thesis §4.2.2: "often the locations are not concrete locations but variables").

use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// Variable name → concrete location id. One binding holds for a whole task requirement.
pub type Binding = BTreeMap<String, String>;

/// Optional restriction of variables to a set of locations (e.g. from the task's parameter
/// constraints). A variable without an entry may take any location some robot offers.
pub type Domains = BTreeMap<String, BTreeSet<String>>;

/// A location in a requirement. In text (YAML/JSON) a variable is written with a leading `$`
/// (`$location_B`), a concrete location as its KB id (`yumi_cell`).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LocationTerm {
    Location(String),
    Variable(String),
}

impl LocationTerm {
    pub fn loc(id: impl Into<String>) -> Self {
        LocationTerm::Location(id.into())
    }

    pub fn var(name: impl Into<String>) -> Self {
        LocationTerm::Variable(name.into())
    }

    /// Parses the text form: `$name` is a variable, anything else a location id.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.strip_prefix('$') {
            Some("") => Err("`$` must be followed by a variable name".into()),
            Some(name) => Ok(LocationTerm::Variable(name.to_string())),
            None if text.is_empty() => Err("empty location id".into()),
            None => Ok(LocationTerm::Location(text.to_string())),
        }
    }

    pub fn is_variable(&self) -> bool {
        matches!(self, LocationTerm::Variable(_))
    }

    pub fn variable(&self) -> Option<&str> {
        match self {
            LocationTerm::Variable(v) => Some(v),
            LocationTerm::Location(_) => None,
        }
    }

    /// The concrete location under `binding`; `None` for an unbound variable.
    pub fn resolve<'a>(&'a self, binding: &'a Binding) -> Option<&'a str> {
        match self {
            LocationTerm::Location(l) => Some(l),
            LocationTerm::Variable(v) => binding.get(v).map(String::as_str),
        }
    }
}

impl fmt::Display for LocationTerm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LocationTerm::Location(l) => write!(f, "{l}"),
            LocationTerm::Variable(v) => write!(f, "${v}"),
        }
    }
}

impl Serialize for LocationTerm {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for LocationTerm {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        LocationTerm::parse(&text).map_err(serde::de::Error::custom)
    }
}

impl JsonSchema for LocationTerm {
    fn schema_name() -> String {
        "LocationTerm".into()
    }

    fn json_schema(gen: &mut schemars::gen::SchemaGenerator) -> schemars::schema::Schema {
        let mut schema = String::json_schema(gen).into_object();
        schema.metadata().description =
            Some("A location id, or a variable written `$name` that a robot's skill binds".into());
        schema.into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_form_round_trips_and_rejects_empty() {
        let terms: Vec<LocationTerm> =
            serde_json::from_str(r#"["storage", "$location_B"]"#).unwrap();
        assert_eq!(
            terms,
            vec![
                LocationTerm::loc("storage"),
                LocationTerm::var("location_B")
            ]
        );
        assert_eq!(
            serde_json::to_string(&terms).unwrap(),
            r#"["storage","$location_B"]"#
        );
        assert!(serde_json::from_str::<LocationTerm>(r#""$""#).is_err());
        assert!(serde_json::from_str::<LocationTerm>(r#""""#).is_err());
    }

    #[test]
    fn resolve_uses_binding_only_for_variables() {
        let b: Binding = [("location_B".to_string(), "kuka_cell".to_string())].into();
        assert_eq!(
            LocationTerm::var("location_B").resolve(&b),
            Some("kuka_cell")
        );
        assert_eq!(LocationTerm::var("other").resolve(&b), None);
        assert_eq!(LocationTerm::loc("storage").resolve(&b), Some("storage"));
    }
}
