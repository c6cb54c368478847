//! Languages the engine understands.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// A language of templates, synonyms and utterances (ISO 639-1 code on the wire).
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum Lang {
    En,
    De,
}

impl Lang {
    pub const ALL: [Lang; 2] = [Lang::En, Lang::De];

    pub fn code(self) -> &'static str {
        match self {
            Lang::En => "en",
            Lang::De => "de",
        }
    }

    /// Locale tag as used by Cerence Mix (TRSX `xml:lang`).
    pub fn locale(self) -> &'static str {
        match self {
            Lang::En => "eng-USA",
            Lang::De => "deu-DEU",
        }
    }
}

impl fmt::Display for Lang {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

impl FromStr for Lang {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "en" | "eng" | "english" => Ok(Lang::En),
            "de" | "deu" | "ger" | "german" | "deutsch" => Ok(Lang::De),
            other => Err(format!(
                "unknown language '{other}' (expected 'en' or 'de')"
            )),
        }
    }
}
