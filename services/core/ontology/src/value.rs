//! Property values: type checks and comparisons shared by validation, `find` and fit checks.

use serde_json::Value;
use skillmesh_proto::kb::{PropertyDecl, ValueType};
use std::cmp::Ordering;

pub fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "bool",
        Value::Number(n) if n.is_i64() || n.is_u64() => "integer",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "list",
        Value::Object(_) => "object",
    }
}

fn matches(t: ValueType, v: &Value) -> bool {
    match (t, v) {
        (ValueType::Any, _) => true,
        (ValueType::String | ValueType::Ref, Value::String(_)) => true,
        (ValueType::Number, Value::Number(_)) => true,
        (ValueType::Integer, Value::Number(n)) => n.is_i64() || n.is_u64(),
        (ValueType::Bool, Value::Bool(_)) => true,
        (ValueType::List, Value::Array(_)) => true,
        (ValueType::Object, Value::Object(_)) => true,
        _ => false,
    }
}

fn type_word(t: ValueType) -> &'static str {
    match t {
        ValueType::Any => "any",
        ValueType::String => "string",
        ValueType::Number => "number",
        ValueType::Integer => "integer",
        ValueType::Bool => "bool",
        ValueType::List => "list",
        ValueType::Object => "object",
        ValueType::Ref => "reference (an instance id)",
    }
}

/// `None` when `v` fits the declaration; null always fits (unassigned placeholder).
pub fn type_error(decl: &PropertyDecl, v: &Value) -> Option<String> {
    if v.is_null() {
        return None;
    }
    if !matches(decl.value_type, v) {
        return Some(format!(
            "expected {}, got {} {}",
            type_word(decl.value_type),
            type_name(v),
            v
        ));
    }
    if let (ValueType::List, Some(item), Value::Array(items)) = (decl.value_type, decl.items, v) {
        if let Some(bad) = items.iter().find(|i| !matches(item, i)) {
            return Some(format!(
                "expected a list of {}, got item {} {}",
                type_word(item),
                type_name(bad),
                bad
            ));
        }
    }
    None
}

/// Equality that treats 1 and 1.0 as equal and numbers within 1e-9 as equal.
pub fn equal(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => (x - y).abs() < 1e-9,
        _ => a == b,
    }
}

/// Orders numbers numerically and strings lexically; other pairs are incomparable.
pub fn compare(a: &Value, b: &Value) -> Option<Ordering> {
    if equal(a, b) {
        return Some(Ordering::Equal);
    }
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64()?.partial_cmp(&y.as_f64()?),
        (Value::String(x), Value::String(y)) => Some(x.cmp(y)),
        _ => None,
    }
}

/// Two values share an element (scalars count as one-element lists).
pub fn overlap(a: &Value, b: &Value) -> bool {
    let as_list = |v: &Value| match v {
        Value::Array(items) => items.clone(),
        other => vec![other.clone()],
    };
    let (la, lb) = (as_list(a), as_list(b));
    la.iter().any(|x| lb.iter().any(|y| equal(x, y)))
}

/// `a` contains `b`: a list element, or a substring.
pub fn contains(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Array(items), _) => items.iter().any(|i| equal(i, b)),
        (Value::String(s), Value::String(t)) => s.contains(t.as_str()),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn null_fits_every_type_and_wrong_types_are_named() {
        let d = PropertyDecl {
            value_type: ValueType::Number,
            ..Default::default()
        };
        assert_eq!(type_error(&d, &Value::Null), None);
        assert_eq!(type_error(&d, &json!(3.5)), None);
        let e = type_error(&d, &json!("heavy")).unwrap();
        assert!(e.contains("expected number") && e.contains("heavy"), "{e}");
    }

    #[test]
    fn list_items_are_checked() {
        let d = PropertyDecl {
            value_type: ValueType::List,
            items: Some(ValueType::String),
            ..Default::default()
        };
        assert_eq!(type_error(&d, &json!(["a", "b"])), None);
        assert!(type_error(&d, &json!(["a", 1])).is_some());
    }

    #[test]
    fn comparisons() {
        assert!(equal(&json!(1), &json!(1.0)));
        assert_eq!(compare(&json!(2), &json!(3.5)), Some(Ordering::Less));
        assert_eq!(compare(&json!("a"), &json!(1)), None);
        assert!(overlap(&json!(["screw", "glue"]), &json!(["glue"])));
        assert!(!overlap(&json!(["screw"]), &json!("glue")));
        assert!(contains(&json!(["x", "y"]), &json!("y")));
    }
}
