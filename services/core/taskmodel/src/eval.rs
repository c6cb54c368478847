//! Evaluation of [`Expr`] against variables and a [`KbView`].

use crate::expr::{number, BinOp, Expr, Piece};
use crate::kb::{location_of, nearest, values_equal, KbView};
use crate::symbolic::{observe_comparison, observe_inspection};
use serde_json::Value;

/// What an expression can see while it is evaluated.
pub struct Ctx<'a> {
    pub kb: &'a dyn KbView,
    pub lang: &'a str,
    pub var: &'a dyn Fn(&str) -> Option<Value>,
    /// Context values of the call (`context('worker_location')`).
    pub context: &'a std::collections::BTreeMap<String, Value>,
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "true/false",
        Value::Number(_) => "a number",
        Value::String(_) => "text",
        Value::Array(_) => "a list",
        Value::Object(_) => "a map",
    }
}

fn num(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64()
        .ok_or_else(|| format!("{what} must be a number, got {} `{v}`", kind(v)))
}

fn boolean(v: &Value, what: &str) -> Result<bool, String> {
    v.as_bool()
        .ok_or_else(|| format!("{what} must be true/false, got {} `{v}`", kind(v)))
}

fn text<'v>(v: &'v Value, what: &str) -> Result<&'v str, String> {
    v.as_str()
        .ok_or_else(|| format!("{what} must be text (an id), got {} `{v}`", kind(v)))
}

/// Plain text of a value (strings without quotes).
pub fn display(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => "nothing".into(),
        Value::Array(xs) => xs.iter().map(display).collect::<Vec<_>>().join(", "),
        other => other.to_string(),
    }
}

/// Evaluates an expression; errors name the problem.
pub fn eval(e: &Expr, cx: &Ctx) -> Result<Value, String> {
    Ok(match e {
        Expr::Lit(v) => v.clone(),
        Expr::Var(name) => {
            (cx.var)(name).ok_or_else(|| format!("variable `{name}` has no value"))?
        }
        Expr::List(xs) => Value::Array(xs.iter().map(|x| eval(x, cx)).collect::<Result<_, _>>()?),
        Expr::Map(kv) => {
            let mut m = serde_json::Map::new();
            for (k, x) in kv {
                m.insert(k.clone(), eval(x, cx)?);
            }
            Value::Object(m)
        }
        Expr::Prop(x, name) => match eval(x, cx)? {
            Value::String(id) => cx.kb.property(&id, name).unwrap_or(Value::Null),
            Value::Object(m) => m.get(name).cloned().unwrap_or(Value::Null),
            other => {
                return Err(format!(
                    "cannot read `{name}` of {} `{other}`",
                    kind(&other)
                ))
            }
        },
        Expr::Not(x) => Value::Bool(!boolean(&eval(x, cx)?, "the operand of `not`")?),
        Expr::Neg(x) => number(-num(&eval(x, cx)?, "the operand of `-`")?),
        Expr::Bin(BinOp::And, a, b) => {
            Value::Bool(boolean(&eval(a, cx)?, "`and`")? && boolean(&eval(b, cx)?, "`and`")?)
        }
        Expr::Bin(BinOp::Or, a, b) => {
            Value::Bool(boolean(&eval(a, cx)?, "`or`")? || boolean(&eval(b, cx)?, "`or`")?)
        }
        Expr::Bin(op, a, b) => binary(*op, eval(a, cx)?, eval(b, cx)?)?,
        Expr::Call(f, args) => {
            let vals = args
                .iter()
                .map(|x| eval(x, cx))
                .collect::<Result<Vec<_>, _>>()?;
            call(f, &vals, cx)?
        }
    })
}

fn binary(op: BinOp, a: Value, b: Value) -> Result<Value, String> {
    use BinOp::*;
    Ok(match op {
        Eq | Ne => {
            observe_comparison(&a, &b);
            Value::Bool(values_equal(&a, &b) == (op == Eq))
        }
        Lt | Le | Gt | Ge => {
            observe_inspection(&a);
            observe_inspection(&b);
            let ord = match (&a, &b) {
                (Value::String(x), Value::String(y)) => x.cmp(y),
                _ => num(&a, "a comparison operand")?
                    .partial_cmp(&num(&b, "a comparison operand")?)
                    .ok_or("comparison with NaN")?,
            };
            Value::Bool(match op {
                Lt => ord.is_lt(),
                Le => ord.is_le(),
                Gt => ord.is_gt(),
                _ => ord.is_ge(),
            })
        }
        Add => match (&a, &b) {
            (Value::Array(x), Value::Array(y)) => {
                Value::Array(x.iter().chain(y).cloned().collect())
            }
            (Value::String(_), _) | (_, Value::String(_)) => {
                observe_inspection(&a);
                observe_inspection(&b);
                Value::String(display(&a) + &display(&b))
            }
            _ => number(num(&a, "`+`")? + num(&b, "`+`")?),
        },
        Sub => number(num(&a, "`-`")? - num(&b, "`-`")?),
        Mul => number(num(&a, "`*`")? * num(&b, "`*`")?),
        Div | Rem => {
            let y = num(&b, "the divisor")?;
            if y == 0.0 {
                return Err("division by zero".into());
            }
            let x = num(&a, "the dividend")?;
            number(if op == Div { x / y } else { x % y })
        }
        And | Or => unreachable!("short-circuit operators are evaluated in eval"),
    })
}

fn strings(v: &Value, what: &str) -> Result<Vec<String>, String> {
    match v {
        Value::String(s) => Ok(vec![s.clone()]),
        Value::Array(xs) => xs
            .iter()
            .map(|x| text(x, what).map(str::to_string))
            .collect(),
        other => Err(format!(
            "{what} must be text or a list of text, got {}",
            kind(other)
        )),
    }
}

fn call(f: &str, a: &[Value], cx: &Ctx) -> Result<Value, String> {
    let kb = cx.kb;
    Ok(match f {
        "isa" => Value::Bool(match &a[0] {
            Value::Null => false,
            v => kb.isa(text(v, "isa's instance")?, text(&a[1], "isa's concept")?),
        }),
        "prop" => kb
            .property(text(&a[0], "prop's instance")?, text(&a[1], "prop's path")?)
            .unwrap_or(Value::Null),
        "has" => Value::Bool(
            kb.property(text(&a[0], "has's instance")?, text(&a[1], "has's path")?)
                .is_some(),
        ),
        "location_of" => match &a[0] {
            Value::Null => Value::Null,
            v => location_of(kb, text(v, "location_of's instance")?)
                .map(Value::String)
                .unwrap_or(Value::Null),
        },
        "nearest" => {
            let concepts = strings(&a[0], "nearest's concepts")?;
            let from = text(&a[1], "nearest's location")?;
            let filters: Vec<(String, Value)> = match a.get(2) {
                None | Some(Value::Null) => Vec::new(),
                Some(Value::Object(m)) => m.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
                Some(other) => {
                    return Err(format!(
                        "nearest's filters must be a map, got {}",
                        kind(other)
                    ))
                }
            };
            nearest(kb, &concepts, from, &filters)
                .map(Value::String)
                .unwrap_or(Value::Null)
        }
        "instances_of" => Value::Array(
            kb.instances_of(text(&a[0], "instances_of's concept")?)
                .into_iter()
                .map(Value::String)
                .collect(),
        ),
        "label" => match &a[0] {
            Value::String(id) => Value::String(kb.label(id, cx.lang).unwrap_or_else(|| id.clone())),
            other => Value::String(display(other)),
        },
        "exists" => Value::Bool(match &a[0] {
            Value::String(id) => kb.instance_exists(id),
            _ => false,
        }),
        "len" => match &a[0] {
            Value::Array(xs) => Value::from(xs.len()),
            Value::String(s) => {
                observe_inspection(&a[0]);
                Value::from(s.chars().count())
            }
            other => return Err(format!("len needs a list or text, got {}", kind(other))),
        },
        "contains" => Value::Bool(match &a[0] {
            Value::Array(xs) => xs.iter().any(|x| {
                observe_comparison(x, &a[1]);
                values_equal(x, &a[1])
            }),
            Value::String(s) => {
                observe_inspection(&a[0]);
                observe_inspection(&a[1]);
                s.contains(text(&a[1], "contains' needle")?)
            }
            other => {
                return Err(format!(
                    "contains needs a list or text, got {}",
                    kind(other)
                ))
            }
        }),
        "first" => match &a[0] {
            Value::Array(xs) => xs.first().cloned().unwrap_or(Value::Null),
            other => return Err(format!("first needs a list, got {}", kind(other))),
        },
        "abs" => number(num(&a[0], "abs")?.abs()),
        "min" => number(num(&a[0], "min")?.min(num(&a[1], "min")?)),
        "max" => number(num(&a[0], "max")?.max(num(&a[1], "max")?)),
        "text" => Value::String(display(&a[0])),
        "context" => cx
            .context
            .get(text(&a[0], "context's name")?)
            .cloned()
            .unwrap_or(Value::Null),
        "default" => {
            if a[0].is_null() {
                a[1].clone()
            } else {
                a[0].clone()
            }
        }
        "fits" => {
            let (x, y) = (
                text(&a[0], "fits' first part")?,
                text(&a[1], "fits' second part")?,
            );
            Value::Bool(kb.fits(x, y).ok_or_else(|| {
                format!("the knowledge base cannot tell whether `{x}` fits `{y}`")
            })?)
        }
        "fitting" => {
            let concepts = strings(&a[0], "fitting's concepts")?;
            let other = text(&a[1], "fitting's counterpart")?;
            let Some(first) = concepts.first() else {
                return Ok(Value::Array(vec![]));
            };
            Value::Array(
                kb.instances_of(first)
                    .into_iter()
                    .filter(|i| {
                        concepts.iter().all(|c| kb.isa(i, c)) && kb.fits(i, other) == Some(true)
                    })
                    .map(Value::String)
                    .collect(),
            )
        }
        other => return Err(format!("unknown function `{other}`")),
    })
}

/// Renders an interpolated text; instance ids are shown by their label.
pub fn render(pieces: &[Piece], cx: &Ctx) -> Result<String, String> {
    let mut out = String::new();
    for p in pieces {
        match p {
            Piece::Text(t) => out.push_str(t),
            Piece::Expr(e) => match eval(e, cx)? {
                Value::String(id) if cx.kb.instance_exists(&id) => {
                    out.push_str(&cx.kb.label(&id, cx.lang).unwrap_or(id))
                }
                v => out.push_str(&display(&v)),
            },
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{parse, parse_interpolated};
    use serde_json::json;
    use std::collections::BTreeMap;

    struct Kb;
    impl KbView for Kb {
        fn concept_exists(&self, _: &str) -> bool {
            true
        }
        fn instance_exists(&self, id: &str) -> bool {
            id == "glass" || id == "case"
        }
        fn isa(&self, id: &str, c: &str) -> bool {
            id == "glass" && c == "Glass"
        }
        fn property(&self, id: &str, p: &str) -> Option<Value> {
            match (id, p) {
                ("glass", "Interface.diameter") | ("case", "Interface.diameter") => Some(json!(45)),
                ("glass", "location") => Some(json!("shelf")),
                _ => None,
            }
        }
        fn instances_of(&self, c: &str) -> Vec<String> {
            if c == "Glass" {
                vec!["glass".into()]
            } else {
                vec![]
            }
        }
        fn label(&self, id: &str, lang: &str) -> Option<String> {
            (id == "glass").then(|| {
                if lang == "de" {
                    "Deckglas".into()
                } else {
                    "cover glass".into()
                }
            })
        }
    }

    fn ev(src: &str) -> Result<Value, String> {
        let vars: BTreeMap<&str, Value> = [
            ("n", json!(3)),
            ("g", json!("glass")),
            ("xs", json!([1, 2])),
        ]
        .into();
        let get = |k: &str| vars.get(k).cloned();
        let ctx = BTreeMap::from([("worker_location".to_string(), json!("bench"))]);
        let cx = Ctx {
            kb: &Kb,
            lang: "en",
            var: &get,
            context: &ctx,
        };
        eval(&parse(src).map_err(|e| e.to_string())?, &cx)
    }

    #[test]
    fn arithmetic_comparison_logic() {
        assert_eq!(ev("n * 2 + 1").unwrap(), json!(7));
        assert_eq!(ev("n / 2").unwrap(), json!(1.5));
        assert_eq!(ev("n % 2 == 1 and not (n < 0)").unwrap(), json!(true));
        assert_eq!(ev("-n + 1").unwrap(), json!(-2));
        assert_eq!(ev("'a' + n").unwrap(), json!("a3"));
        assert_eq!(ev("xs + [3]").unwrap(), json!([1, 2, 3]));
        assert_eq!(ev("'abc' < 'abd'").unwrap(), json!(true));
        assert_eq!(ev("3 == 3.0").unwrap(), json!(true));
        assert!(ev("n / 0").unwrap_err().contains("division by zero"));
        assert!(ev("n and true").unwrap_err().contains("true/false"));
        assert!(ev("missing + 1")
            .unwrap_err()
            .contains("`missing` has no value"));
        assert!(ev("'a' - 1").unwrap_err().contains("must be a number"));
    }

    #[test]
    fn kb_functions() {
        assert_eq!(ev("isa(g, 'Glass')").unwrap(), json!(true));
        assert_eq!(ev("isa(null, 'Glass')").unwrap(), json!(false));
        assert_eq!(
            ev("prop(g, 'Interface.diameter') == prop('case', 'Interface.diameter')").unwrap(),
            json!(true)
        );
        assert_eq!(ev("g.colour").unwrap(), Value::Null);
        assert_eq!(ev("has(g, 'location')").unwrap(), json!(true));
        assert_eq!(ev("location_of(g)").unwrap(), json!("shelf"));
        assert_eq!(ev("nearest('Glass', 'shelf')").unwrap(), json!("glass"));
        assert_eq!(
            ev("nearest(['Glass'], 'shelf', {'location': 'dock'})").unwrap(),
            Value::Null
        );
        assert_eq!(ev("len(instances_of('Glass'))").unwrap(), json!(1));
        assert_eq!(ev("first(instances_of('Nothing'))").unwrap(), Value::Null);
        assert_eq!(ev("contains(xs, 2)").unwrap(), json!(true));
        assert_eq!(ev("label(g)").unwrap(), json!("cover glass"));
        assert_eq!(ev("default(null, 'x')").unwrap(), json!("x"));
        assert_eq!(ev("context('worker_location')").unwrap(), json!("bench"));
        assert!(ev("fits(g, 'case')").unwrap_err().contains("cannot tell"));
        assert!(ev("n.colour").unwrap_err().contains("cannot read `colour`"));
    }

    #[test]
    fn rendering_uses_labels_per_language() {
        let get = |k: &str| (k == "g").then(|| json!("glass"));
        let ctx = BTreeMap::new();
        let p = parse_interpolated("Here is the {g} ({1 + 1}).").unwrap();
        let en = Ctx {
            kb: &Kb,
            lang: "en",
            var: &get,
            context: &ctx,
        };
        assert_eq!(render(&p, &en).unwrap(), "Here is the cover glass (2).");
        let de = Ctx {
            kb: &Kb,
            lang: "de",
            var: &get,
            context: &ctx,
        };
        assert_eq!(render(&p, &de).unwrap(), "Here is the Deckglas (2).");
    }
}
