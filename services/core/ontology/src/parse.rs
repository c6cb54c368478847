//! KB YAML (Fig. 43) → concept and instance definitions, with positions.
//!
//! A file whose name starts with `concepts` is a mapping of concept name →
//! definition, one starting with `instances` a mapping of id → definition; any
//! other file has top-level sections `concepts:` and/or `instances:`.

use crate::error::{EntityKind, LoadError};
use crate::yaml::{self, Node};
use serde_json::Value;
use skillmesh_proto::kb::{
    CompareOp, ConceptDef, FitRule, InstanceDef, Labels, LocationSpec, PropertyDecl, ValueType,
};
use std::collections::{BTreeMap, HashMap};

/// Where an entity and its keys were written.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct EntityPos {
    pub file: String,
    pub line: usize,
    /// `properties.weight_g` → line, `parents.Screw` → line, ...
    pub keys: HashMap<String, usize>,
}

/// Positions of every entity read from files.
pub type Positions = HashMap<(EntityKind, String), EntityPos>;

/// Everything read from the sources, in source order (duplicates included, so
/// the merge can name both places).
#[derive(Default)]
pub struct Parsed {
    pub concepts: Vec<(ConceptDef, EntityPos)>,
    pub instances: Vec<(InstanceDef, EntityPos)>,
    pub errors: Vec<LoadError>,
}

/// Reads `(file name, text)` sources.
pub fn parse_sources<S: AsRef<str>, T: AsRef<str>>(sources: &[(S, T)]) -> Parsed {
    let mut out = Parsed::default();
    for (name, text) in sources {
        parse_file(name.as_ref(), text.as_ref(), &mut out);
    }
    out
}

struct Ctx<'a> {
    file: &'a str,
    out: &'a mut Parsed,
}

impl Ctx<'_> {
    fn err(&mut self, line: usize, key: impl Into<String>, message: impl Into<String>) {
        self.out.errors.push(LoadError {
            file: self.file.to_string(),
            line,
            key: key.into(),
            message: message.into(),
        });
    }
}

fn parse_file(file: &str, text: &str, out: &mut Parsed) {
    let root = match yaml::parse(text) {
        Ok(Some(root)) => root,
        Ok(None) => return,
        Err(errs) => {
            for e in errs {
                out.errors.push(LoadError {
                    file: file.to_string(),
                    line: e.line,
                    key: e.key,
                    message: e.message,
                });
            }
            return;
        }
    };
    let base = file.rsplit(['/', '\\']).next().unwrap_or(file);
    let mut cx = Ctx { file, out };
    let Node::Map { entries, .. } = root else {
        cx.err(
            root.line(),
            "",
            format!("a KB file must be a mapping, found {}", root.kind()),
        );
        return;
    };
    if base.starts_with("concepts") {
        concepts_map(&mut cx, entries);
    } else if base.starts_with("instances") {
        instances_map(&mut cx, entries);
    } else {
        for (key, line, node) in entries {
            match (key.as_str(), node) {
                ("concepts", Node::Map { entries, .. }) => concepts_map(&mut cx, entries),
                ("instances", Node::Map { entries, .. }) => instances_map(&mut cx, entries),
                ("concepts" | "instances", Node::Scalar { value: Value::Null, .. }) => {}
                ("concepts" | "instances", other) => {
                    cx.err(line, key.clone(), format!("expected a mapping, found {}", other.kind()))
                }
                _ => cx.err(
                    line,
                    key.clone(),
                    "unknown section (files not named concepts*/instances* have sections `concepts:` and `instances:`)",
                ),
            }
        }
    }
}

fn concepts_map(cx: &mut Ctx, entries: Vec<(String, usize, Node)>) {
    for (name, line, node) in entries {
        let mut pos = EntityPos {
            file: cx.file.to_string(),
            line,
            keys: HashMap::new(),
        };
        if let Some(def) = concept(cx, &name, node, &mut pos) {
            cx.out.concepts.push((def, pos));
        }
    }
}

fn instances_map(cx: &mut Ctx, entries: Vec<(String, usize, Node)>) {
    for (id, line, node) in entries {
        let mut pos = EntityPos {
            file: cx.file.to_string(),
            line,
            keys: HashMap::new(),
        };
        if let Some(def) = instance(cx, &id, node, &mut pos) {
            cx.out.instances.push((def, pos));
        }
    }
}

/// Entries of a mapping node, or of nothing for `null`.
fn entries_of(cx: &mut Ctx, key: &str, node: Node) -> Option<Vec<(String, usize, Node)>> {
    match node {
        Node::Map { entries, .. } => Some(entries),
        Node::Scalar {
            value: Value::Null, ..
        } => Some(Vec::new()),
        other => {
            cx.err(
                other.line(),
                key,
                format!("expected a mapping, found {}", other.kind()),
            );
            None
        }
    }
}

/// A list of names, or a single name.
fn names(cx: &mut Ctx, key: &str, node: Node) -> Vec<(String, usize)> {
    match node {
        Node::Scalar {
            value: Value::Null, ..
        } => vec![],
        Node::Scalar { text, line, .. } => vec![(text, line)],
        Node::Seq { items, .. } => items
            .into_iter()
            .filter_map(|n| match n {
                Node::Scalar { text, line, value } if !value.is_null() => Some((text, line)),
                other => {
                    cx.err(
                        other.line(),
                        key,
                        format!("expected a name, found {}", other.kind()),
                    );
                    None
                }
            })
            .collect(),
        other => {
            cx.err(
                other.line(),
                key,
                format!("expected a list of names, found {}", other.kind()),
            );
            vec![]
        }
    }
}

fn concept(cx: &mut Ctx, name: &str, node: Node, pos: &mut EntityPos) -> Option<ConceptDef> {
    let entries = entries_of(cx, name, node)?;
    let mut def = ConceptDef {
        name: name.to_string(),
        ..Default::default()
    };
    for (key, line, value) in entries {
        pos.keys.insert(key.clone(), line);
        let k = format!("{name}.{key}");
        match key.as_str() {
            "parents" => {
                for (p, l) in names(cx, &k, value) {
                    pos.keys.insert(format!("parents.{p}"), l);
                    def.parents.push(p);
                }
            }
            "properties" => {
                for (p, l, v) in entries_of(cx, &k, value).unwrap_or_default() {
                    pos.keys.insert(format!("properties.{p}"), l);
                    if let Some(d) = property_decl(cx, &format!("{k}.{p}"), v) {
                        def.properties.insert(p, d);
                    }
                }
            }
            "override" => {
                for (p, l, v) in entries_of(cx, &k, value).unwrap_or_default() {
                    pos.keys.insert(format!("override.{p}"), l);
                    def.overrides.insert(p, v.to_json());
                }
            }
            "skills" => def.skills = skills(cx, &k, value, pos),
            "capability" => match value {
                Node::Scalar { text, value, .. } if !value.is_null() => def.capability = Some(text),
                other => cx.err(other.line(), k, "expected a capability name"),
            },
            "fit" => def.fit = fit_rules(cx, &k, value),
            "labels" => def.labels = labels(cx, &k, value, pos),
            "doc" => def.doc = Some(value.to_json().as_str().map(str::to_string).unwrap_or_default()),
            _ => cx.err(
                line,
                k,
                "unknown key (a concept has parents, properties, override, skills, capability, fit, labels, doc)",
            ),
        }
    }
    Some(def)
}

fn instance(cx: &mut Ctx, id: &str, node: Node, pos: &mut EntityPos) -> Option<InstanceDef> {
    let entries = entries_of(cx, id, node)?;
    let mut def = InstanceDef {
        id: id.to_string(),
        ..Default::default()
    };
    for (key, line, value) in entries {
        pos.keys.insert(key.clone(), line);
        let k = format!("{id}.{key}");
        match key.as_str() {
            "concepts" => {
                for (c, l) in names(cx, &k, value) {
                    pos.keys.insert(format!("concepts.{c}"), l);
                    def.concepts.push(c);
                }
            }
            "properties" => {
                for (p, l, v) in entries_of(cx, &k, value).unwrap_or_default() {
                    pos.keys.insert(format!("properties.{p}"), l);
                    def.properties.insert(p, v.to_json());
                }
            }
            "skills" => def.skills = skills(cx, &k, value, pos),
            "labels" => def.labels = labels(cx, &k, value, pos),
            _ => cx.err(
                line,
                k,
                "unknown key (an instance has concepts, properties, labels, skills)",
            ),
        }
    }
    Some(def)
}

fn value_type(text: &str) -> Option<ValueType> {
    Some(match text {
        "any" => ValueType::Any,
        "string" | "text" => ValueType::String,
        "number" => ValueType::Number,
        "integer" | "int" => ValueType::Integer,
        "bool" | "boolean" => ValueType::Bool,
        "list" => ValueType::List,
        "object" => ValueType::Object,
        "ref" | "reference" => ValueType::Ref,
        _ => return None,
    })
}

const DECL_KEYS: [&str; 5] = ["type", "items", "concept", "default", "unit"];

/// `name: null` (placeholder), `name: 4` (typed default), or
/// `name: {type: number, default: 4, unit: g}` / `{type: ref, concept: Location}`.
fn property_decl(cx: &mut Ctx, key: &str, node: Node) -> Option<PropertyDecl> {
    if let Node::Map { entries, .. } = &node {
        let is_decl = entries.iter().any(|(k, _, _)| k == "type")
            && entries
                .iter()
                .all(|(k, _, _)| DECL_KEYS.contains(&k.as_str()));
        if is_decl {
            let mut d = PropertyDecl::default();
            for (k, line, v) in entries {
                let text = v.to_json().as_str().map(str::to_string);
                match k.as_str() {
                    "type" | "items" => match text.as_deref().and_then(value_type) {
                        Some(t) if k == "type" => d.value_type = t,
                        Some(t) => d.items = Some(t),
                        None => {
                            cx.err(
                                *line,
                                format!("{key}.{k}"),
                                format!("unknown type {}", v.to_json()),
                            );
                            return None;
                        }
                    },
                    "concept" => d.concept = text,
                    "unit" => d.unit = text,
                    _ => d.default = v.to_json(),
                }
            }
            return Some(d);
        }
    }
    let default = node.to_json();
    let value_type = match &default {
        Value::Null => ValueType::Any,
        Value::Bool(_) => ValueType::Bool,
        Value::Number(_) => ValueType::Number,
        Value::String(_) => ValueType::String,
        Value::Array(_) => ValueType::List,
        Value::Object(_) => ValueType::Object,
    };
    Some(PropertyDecl {
        value_type,
        default,
        ..Default::default()
    })
}

/// `capability: all`, `capability: storage` (a location or zone), or a list.
fn skills(
    cx: &mut Ctx,
    key: &str,
    node: Node,
    pos: &mut EntityPos,
) -> BTreeMap<String, LocationSpec> {
    let mut out = BTreeMap::new();
    for (cap, line, v) in entries_of(cx, key, node).unwrap_or_default() {
        pos.keys.insert(format!("skills.{cap}"), line);
        let spec = match v {
            Node::Scalar { text, .. } if text == "all" => LocationSpec::All,
            other => {
                let locs = names(cx, &format!("{key}.{cap}"), other);
                for (l, line) in &locs {
                    pos.keys.insert(format!("skills.{cap}.{l}"), *line);
                }
                LocationSpec::Only(locs.into_iter().map(|(l, _)| l).collect())
            }
        };
        out.insert(cap, spec);
    }
    out
}

/// `en: [first, synonym, ...]` or `en: single`.
fn labels(cx: &mut Ctx, key: &str, node: Node, pos: &mut EntityPos) -> Labels {
    let mut out = Labels::new();
    for (lang, line, v) in entries_of(cx, key, node).unwrap_or_default() {
        pos.keys.insert(format!("labels.{lang}"), line);
        let list = names(cx, &format!("{key}.{lang}"), v)
            .into_iter()
            .map(|(l, _)| l)
            .collect();
        out.insert(lang, list);
    }
    out
}

pub fn compare_op(text: &str) -> Option<CompareOp> {
    Some(match text {
        "equal" | "eq" | "==" => CompareOp::Equal,
        "overlap" | "overlaps" => CompareOp::Overlap,
        "<" | "less" => CompareOp::Less,
        "<=" | "at_most" => CompareOp::LessOrEqual,
        ">" | "greater" => CompareOp::Greater,
        ">=" | "at_least" => CompareOp::GreaterOrEqual,
        _ => return None,
    })
}

/// `- {property: p, op: overlap}` or `- {left: A.p, op: "<=", right: B.q}`.
fn fit_rules(cx: &mut Ctx, key: &str, node: Node) -> Vec<FitRule> {
    let items = match node {
        Node::Seq { items, .. } => items,
        Node::Scalar {
            value: Value::Null, ..
        } => return vec![],
        other => {
            cx.err(
                other.line(),
                key,
                format!("expected a list of rules, found {}", other.kind()),
            );
            return vec![];
        }
    };
    let mut out = Vec::new();
    for item in items {
        let line = item.line();
        let j = item.to_json();
        let get = |k: &str| j.get(k).and_then(Value::as_str).map(str::to_string);
        let op = get("op").and_then(|o| compare_op(&o));
        let (left, right) = match (get("property"), get("left"), get("right")) {
            (Some(p), None, None) => (Some(p.clone()), Some(p)),
            (None, l, r) => (l, r),
            _ => (None, None),
        };
        match (left, op, right) {
            (Some(left), Some(op), Some(right)) => out.push(FitRule { left, op, right }),
            _ => cx.err(
                line,
                key,
                "a fit rule is {property: p, op: equal|overlap|<|<=|>|>=} or {left: A.p, op: .., right: B.q}",
            ),
        }
    }
    out
}
