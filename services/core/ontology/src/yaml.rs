//! A YAML tree that remembers the line of every node and refuses duplicate keys.
//!
//! serde_yaml keeps the last of two equal keys silently and has no positions, so
//! the KB is read through yaml-rust2's event parser into this small tree.

use serde_json::Value;
use std::collections::HashMap;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::{Marker, TScalarStyle};

/// A YAML node with the (1-based) line where it starts.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    Scalar {
        value: Value,
        text: String,
        line: usize,
    },
    Seq {
        items: Vec<Node>,
        line: usize,
    },
    Map {
        entries: Vec<(String, usize, Node)>,
        line: usize,
    },
}

impl Node {
    pub fn line(&self) -> usize {
        match self {
            Node::Scalar { line, .. } | Node::Seq { line, .. } | Node::Map { line, .. } => *line,
        }
    }

    /// The plain JSON value of this node (maps keep their key order only as JSON does).
    pub fn to_json(&self) -> Value {
        match self {
            Node::Scalar { value, .. } => value.clone(),
            Node::Seq { items, .. } => Value::Array(items.iter().map(Node::to_json).collect()),
            Node::Map { entries, .. } => Value::Object(
                entries
                    .iter()
                    .map(|(k, _, v)| (k.clone(), v.to_json()))
                    .collect(),
            ),
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            Node::Scalar {
                value: Value::Null, ..
            } => "null",
            Node::Scalar { .. } => "a scalar",
            Node::Seq { .. } => "a list",
            Node::Map { .. } => "a mapping",
        }
    }
}

/// A syntax problem or a duplicate key, with its line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct YamlError {
    pub line: usize,
    pub key: String,
    pub message: String,
}

/// Parses one document; an empty text gives `None`.
pub fn parse(text: &str) -> Result<Option<Node>, Vec<YamlError>> {
    let mut builder = Builder::default();
    let mut parser = Parser::new_from_str(text);
    if let Err(e) = parser.load(&mut builder, false) {
        return Err(vec![YamlError {
            line: e.marker().line(),
            key: "yaml".into(),
            message: format!("YAML syntax error: {}", e.info()),
        }]);
    }
    if !builder.errors.is_empty() {
        return Err(builder.errors);
    }
    Ok(builder.root)
}

enum Frame {
    Seq {
        items: Vec<Node>,
        line: usize,
        anchor: usize,
    },
    Map {
        entries: Vec<(String, usize, Node)>,
        line: usize,
        anchor: usize,
        pending_key: Option<(String, usize)>,
    },
}

#[derive(Default)]
struct Builder {
    stack: Vec<Frame>,
    root: Option<Node>,
    anchors: HashMap<usize, Node>,
    errors: Vec<YamlError>,
}

impl Builder {
    fn path(&self) -> String {
        let mut parts = Vec::new();
        for f in &self.stack {
            match f {
                Frame::Map {
                    pending_key: Some((k, _)),
                    ..
                } => parts.push(k.clone()),
                Frame::Seq { items, .. } => parts.push(format!("[{}]", items.len())),
                _ => {}
            }
        }
        parts.join(".")
    }

    fn push_node(&mut self, node: Node, anchor: usize) {
        if anchor > 0 {
            self.anchors.insert(anchor, node.clone());
        }
        let path = self.path();
        match self.stack.last_mut() {
            None => self.root = Some(node),
            Some(Frame::Seq { items, .. }) => items.push(node),
            Some(Frame::Map {
                entries,
                pending_key,
                ..
            }) => match pending_key.take() {
                Some((key, line)) => entries.push((key, line, node)),
                None => {
                    let line = node.line();
                    match node {
                        Node::Scalar { text, .. } => {
                            if entries.iter().any(|(k, _, _)| *k == text) {
                                let first =
                                    entries.iter().find(|(k, _, _)| *k == text).map(|e| e.1);
                                let key = if path.is_empty() {
                                    text.clone()
                                } else {
                                    format!("{path}.{text}")
                                };
                                self.errors.push(YamlError {
                                    line,
                                    key,
                                    message: format!(
                                        "duplicate key `{text}` (first at line {})",
                                        first.unwrap_or(0)
                                    ),
                                });
                            }
                            *pending_key = Some((text, line));
                        }
                        other => {
                            self.errors.push(YamlError {
                                line,
                                key: path,
                                message: format!(
                                    "mapping keys must be plain text, found {}",
                                    other.kind()
                                ),
                            });
                            *pending_key = Some((String::new(), line));
                        }
                    }
                }
            },
        }
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        let line = mark.line();
        match ev {
            Event::Scalar(text, style, anchor, _tag) => {
                let value = if style == TScalarStyle::Plain {
                    plain_scalar(&text)
                } else {
                    Value::String(text.clone())
                };
                self.push_node(Node::Scalar { value, text, line }, anchor);
            }
            Event::SequenceStart(anchor, _) => self.stack.push(Frame::Seq {
                items: Vec::new(),
                line,
                anchor,
            }),
            Event::MappingStart(anchor, _) => self.stack.push(Frame::Map {
                entries: Vec::new(),
                line,
                anchor,
                pending_key: None,
            }),
            Event::SequenceEnd | Event::MappingEnd => {
                if let Some(frame) = self.stack.pop() {
                    let (node, anchor) = match frame {
                        Frame::Seq {
                            items,
                            line,
                            anchor,
                        } => (Node::Seq { items, line }, anchor),
                        Frame::Map {
                            entries,
                            line,
                            anchor,
                            ..
                        } => (Node::Map { entries, line }, anchor),
                    };
                    self.push_node(node, anchor);
                }
            }
            Event::Alias(id) => match self.anchors.get(&id).cloned() {
                Some(node) => self.push_node(node, 0),
                None => self.errors.push(YamlError {
                    line,
                    key: self.path(),
                    message: "alias to an unknown anchor".into(),
                }),
            },
            _ => {}
        }
    }
}

/// YAML 1.2 core schema for plain scalars: null, booleans, integers, floats, text.
fn plain_scalar(text: &str) -> Value {
    match text {
        "" | "~" | "null" | "Null" | "NULL" => return Value::Null,
        "true" | "True" | "TRUE" => return Value::Bool(true),
        "false" | "False" | "FALSE" => return Value::Bool(false),
        _ => {}
    }
    if let Ok(i) = text.parse::<i64>() {
        return Value::from(i);
    }
    let looks_numeric = text
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+' || c == '.')
        && text
            .chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+'));
    if looks_numeric {
        if let Ok(f) = text.parse::<f64>() {
            if let Some(n) = serde_json::Number::from_f64(f) {
                return Value::Number(n);
            }
        }
    }
    Value::String(text.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalars_follow_the_core_schema() {
        let n = parse("a: 1\nb: 2.5\nc: true\nd: ~\ne: M6\nf: '7'\ng: 10Nm\nh: -3\n")
            .unwrap()
            .unwrap();
        let j = n.to_json();
        assert_eq!(j["a"], 1);
        assert_eq!(j["b"], 2.5);
        assert_eq!(j["c"], true);
        assert!(j["d"].is_null());
        assert_eq!(j["e"], "M6");
        assert_eq!(j["f"], "7");
        assert_eq!(j["g"], "10Nm");
        assert_eq!(j["h"], -3);
    }

    #[test]
    fn lines_are_recorded_per_key() {
        let n = parse("first:\n  x: 1\nsecond:\n  y: [a, b]\n")
            .unwrap()
            .unwrap();
        let Node::Map { entries, .. } = n else {
            panic!("not a map")
        };
        assert_eq!(entries[0].0, "first");
        assert_eq!(entries[0].1, 1);
        assert_eq!(entries[1].1, 3);
        let Node::Map { entries: inner, .. } = &entries[1].2 else {
            panic!()
        };
        assert_eq!(inner[0].1, 4);
    }

    #[test]
    fn duplicate_keys_are_reported_with_both_lines() {
        let errs = parse("a:\n  x: 1\n  x: 2\n").unwrap_err();
        assert_eq!(errs.len(), 1);
        assert_eq!(errs[0].line, 3);
        assert_eq!(errs[0].key, "a.x");
        assert!(
            errs[0].message.contains("first at line 2"),
            "{}",
            errs[0].message
        );
    }

    #[test]
    fn syntax_errors_have_a_line() {
        let errs = parse("a: [1, 2\nb: 3\n").unwrap_err();
        assert!(errs[0].line >= 1);
        assert!(errs[0].message.contains("syntax"));
    }

    #[test]
    fn aliases_copy_the_anchored_node() {
        let j = parse("a: &x [1, 2]\nb: *x\n").unwrap().unwrap().to_json();
        assert_eq!(j["b"], serde_json::json!([1, 2]));
    }
}
