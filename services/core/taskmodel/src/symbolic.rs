//! Symbolic simulation of free variables (§6.2.3: "location variables stay symbolic until
//! matching binds them").
//!
//! The planner used to simulate a task once per binding of its free variables (ten places for
//! `location_B` × five ways to move = 50 runs for §7.4). Most of those runs are the same run
//! with another name in one place: the variable is only handed on — to robot locations, to
//! subtask parameters, into effects (the object now lies at `location_B`) and back out of the
//! KB (`location_of(object)`). So the variable is bound to a *placeholder* instead, the task is
//! simulated once, and every binding's trace is the placeholder's trace with the placeholder
//! replaced by the value ([`instantiate`]).
//!
//! That is sound only if nothing in the run *looked at* the placeholder. Everything that could
//! is watched while the symbolic run lasts:
//! - comparisons (`==`, `!=`, `contains`, `nearest`'s "same place"): the run took a placeholder
//!   to be unequal to everything but itself, which is true for every value of its domain except
//!   the ones it was compared with. Those are split off ([`Verdict::Generic`]'s `except`): the
//!   caller simulates them on their own (in §7.4: "is `location_B` where the object already
//!   is?");
//! - ordering, string building, `len`, text search: [`Verdict::Opaque`];
//! - KB queries about the placeholder ([`SymbolicWorld`]): answered for every value of the
//!   domain; one answer for all is the answer, differing answers make the run opaque;
//! - an effect on the placeholder itself (the place as the changed instance), or a path that
//!   does not end normally (a placeholder is no valid `choice` value, for one): opaque.
//!
//! An opaque run is thrown away and the caller simulates per binding as before. The planner's
//! tests check on every task fixture that both ways give the same execution paths.

use crate::kb::{Effect, KbView, KbWorld, Overlay};
use crate::simulate::{explore, SimOptions, Trace, TraceEnd};
use crate::TaskGraph;
use serde_json::Value;
use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

/// First character of every placeholder: ids in a KB never start with a control character, so
/// a placeholder is recognised without looking anything up.
const MARK: char = '\u{1}';

/// The placeholder that stands for free variable `variable`.
pub fn placeholder(variable: &str) -> String {
    format!("{MARK}free:{variable}")
}

fn is_placeholder(s: &str) -> bool {
    s.starts_with(MARK)
}

/// A free variable simulated symbolically, with the values it stands for.
#[derive(Clone, Debug, PartialEq)]
pub struct Symbol {
    pub variable: String,
    pub domain: Vec<String>,
}

/// What a symbolic run found out about its placeholders.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The traces of every binding are instances of the run's, except for bindings that give
    /// a variable one of the values it was compared with (`except`: variable → those values).
    Generic {
        except: BTreeMap<String, BTreeSet<String>>,
    },
    /// The run depended on a placeholder in a way that cannot be split; simulate per binding.
    Opaque { why: String },
}

impl Verdict {
    fn generic() -> Verdict {
        Verdict::Generic {
            except: BTreeMap::new(),
        }
    }
}

struct Watch {
    symbols: Vec<(String, Symbol)>,
    verdict: Verdict,
}

impl Watch {
    fn symbol(&self, placeholder: &str) -> Option<&Symbol> {
        self.symbols
            .iter()
            .find(|(p, _)| p == placeholder)
            .map(|(_, s)| s)
    }

    fn opaque(&mut self, why: String) {
        if !matches!(self.verdict, Verdict::Opaque { .. }) {
            self.verdict = Verdict::Opaque { why };
        }
    }

    fn split(&mut self, variable: &str, value: &str) {
        if let Verdict::Generic { except } = &mut self.verdict {
            except
                .entry(variable.to_string())
                .or_default()
                .insert(value.to_string());
        }
    }
}

thread_local! {
    /// The symbolic run in progress on this thread (simulation is single-threaded). A
    /// thread-local rather than a parameter because comparisons happen deep inside expression
    /// evaluation, also where no KB is at hand (skill effects).
    static WATCH: RefCell<Option<Watch>> = const { RefCell::new(None) };
}

fn with_watch(f: impl FnOnce(&mut Watch)) {
    WATCH.with(|w| {
        if let Some(w) = w.borrow_mut().as_mut() {
            f(w)
        }
    })
}

fn placeholder_in(v: &Value) -> Option<&str> {
    match v {
        Value::String(s) if is_placeholder(s) => Some(s),
        _ => None,
    }
}

/// Two values are about to be compared for equality.
pub fn observe_comparison(a: &Value, b: &Value) {
    // A place is text: a placeholder is unequal to a number or null under every binding.
    if let (Value::String(x), Value::String(y)) = (a, b) {
        observe_text_comparison(x, y)
    }
}

/// Two ids are about to be compared for equality.
pub fn observe_text_comparison(a: &str, b: &str) {
    match (is_placeholder(a), is_placeholder(b)) {
        (false, false) => {}
        (true, true) if a == b => {}
        (true, true) => {
            with_watch(|w| w.opaque("two free variables were compared with each other".into()))
        }
        (true, false) | (false, true) => {
            let (p, other) = if is_placeholder(a) { (a, b) } else { (b, a) };
            with_watch(|w| {
                let hit = w
                    .symbol(p)
                    .filter(|s| s.domain.iter().any(|d| d == other))
                    .map(|s| s.variable.clone());
                if let Some(variable) = hit {
                    w.split(&variable, other);
                }
            })
        }
    }
}

/// A value is about to be looked into (ordered, measured, concatenated, matched by text).
pub fn observe_inspection(v: &Value) {
    let inside = match v {
        Value::String(s) => s.contains(MARK),
        Value::Array(xs) => xs.iter().any(|x| placeholder_in(x).is_some()),
        _ => false,
    };
    if inside {
        with_watch(|w| w.opaque("a free variable's value was looked into".into()));
    }
}

/// Clears the watch however the run ends.
struct WatchGuard;

impl Drop for WatchGuard {
    fn drop(&mut self) {
        WATCH.with(|w| *w.borrow_mut() = None);
    }
}

/// The simulated world of a symbolic run: an [`Overlay`] whose queries about a placeholder are
/// answered for the whole domain at once.
#[derive(Clone)]
pub struct SymbolicWorld<'a> {
    inner: Overlay<'a>,
}

impl SymbolicWorld<'_> {
    /// `f` for `id`, or — when `id` is a placeholder — `f`'s one answer for every value of its
    /// domain (differing answers make the run opaque).
    fn per_value<T: PartialEq>(&self, id: &str, what: &str, f: impl Fn(&str) -> T) -> T {
        if !is_placeholder(id) {
            return f(id);
        }
        let domain = WATCH.with(|w| {
            w.borrow()
                .as_ref()
                .and_then(|w| w.symbol(id))
                .map(|s| s.domain.clone())
        });
        let Some(domain) = domain.filter(|d| !d.is_empty()) else {
            return f(id);
        };
        let first = f(&domain[0]);
        if domain[1..].iter().any(|v| f(v) != first) {
            with_watch(|w| {
                w.opaque(format!(
                    "the knowledge base's {what} differs between a free variable's values"
                ))
            });
        }
        first
    }
}

impl KbView for SymbolicWorld<'_> {
    fn concept_exists(&self, concept: &str) -> bool {
        self.per_value(concept, "concepts", |c| self.inner.concept_exists(c))
    }
    fn instance_exists(&self, id: &str) -> bool {
        self.per_value(id, "instances", |i| self.inner.instance_exists(i))
    }
    fn isa(&self, id: &str, concept: &str) -> bool {
        self.per_value(id, "concepts of an instance", |i| {
            self.per_value(concept, "instances of a concept", |c| self.inner.isa(i, c))
        })
    }
    fn property(&self, id: &str, path: &str) -> Option<Value> {
        self.per_value(id, "properties", |i| self.inner.property(i, path))
    }
    fn instances_of(&self, concept: &str) -> Vec<String> {
        self.per_value(concept, "instances of a concept", |c| {
            self.inner.instances_of(c)
        })
    }
    fn label(&self, id: &str, lang: &str) -> Option<String> {
        self.per_value(id, "labels", |i| self.inner.label(i, lang))
    }
    fn distance(&self, from: &str, to: &str) -> Option<f64> {
        self.per_value(from, "distances", |f| {
            self.per_value(to, "distances", |t| self.inner.distance(f, t))
        })
    }
    fn fits(&self, a: &str, b: &str) -> Option<bool> {
        self.per_value(a, "fits", |x| {
            self.per_value(b, "fits", |y| self.inner.fits(x, y))
        })
    }
}

impl KbWorld for SymbolicWorld<'_> {
    fn apply(&mut self, effect: &Effect) -> Result<(), String> {
        if is_placeholder(effect.instance()) {
            with_watch(|w| w.opaque("an effect changes a free variable's place itself".into()));
        }
        self.inner.apply(effect)
    }
}

/// Simulates `task` with each symbol's variable bound to its [`placeholder`] (and `fixed`
/// bound as given), forking at selectors like [`crate::simulate_shared`]. The traces are only
/// to be [`instantiate`]d for the bindings a [`Verdict::Generic`] covers.
pub fn simulate_symbolic(
    task: &Arc<TaskGraph>,
    args: &BTreeMap<String, Value>,
    fixed: &BTreeMap<String, Value>,
    symbols: &[Symbol],
    kb: &dyn KbView,
    opts: &SimOptions,
) -> Result<(Vec<Trace>, Verdict), String> {
    let mut bindings = fixed.clone();
    for s in symbols {
        bindings.insert(s.variable.clone(), Value::String(placeholder(&s.variable)));
    }
    let _guard = WatchGuard;
    WATCH.with(|w| {
        *w.borrow_mut() = Some(Watch {
            symbols: symbols
                .iter()
                .map(|s| (placeholder(&s.variable), s.clone()))
                .collect(),
            verdict: Verdict::generic(),
        })
    });
    let world = SymbolicWorld {
        inner: Overlay::new(kb),
    };
    let traces = explore(task, args, &bindings, kb, world, opts)?;
    let mut verdict = WATCH.with(|w| {
        w.borrow()
            .as_ref()
            .map(|w| w.verdict.clone())
            .unwrap_or_else(Verdict::generic)
    });
    if traces.iter().any(|t| t.end != TraceEnd::Done) {
        // Failures are explained per binding (the refusal names the place), so they are
        // simulated concretely.
        verdict = Verdict::Opaque {
            why: "an execution path does not end normally".into(),
        };
    }
    Ok((traces, verdict))
}

fn substitute(v: &Value, values: &[(String, &str)]) -> Value {
    match v {
        Value::String(s) if is_placeholder(s) => values
            .iter()
            .find(|(p, _)| p == s)
            .map(|(_, x)| Value::String(x.to_string()))
            .unwrap_or_else(|| v.clone()),
        Value::Array(xs) => Value::Array(xs.iter().map(|x| substitute(x, values)).collect()),
        Value::Object(m) => Value::Object(
            m.iter()
                .map(|(k, x)| (k.clone(), substitute(x, values)))
                .collect(),
        ),
        other => other.clone(),
    }
}

fn substitute_text(s: &str, values: &[(String, &str)]) -> String {
    if !s.contains(MARK) {
        return s.to_string();
    }
    values
        .iter()
        .fold(s.to_string(), |acc, (p, x)| acc.replace(p.as_str(), x))
}

/// The trace of a binding: a generic symbolic trace with each placeholder replaced by its
/// variable's value (`values`: variable → value).
pub fn instantiate(mut t: Trace, values: &BTreeMap<String, String>) -> Trace {
    let values: Vec<(String, &str)> = values
        .iter()
        .map(|(k, v)| (placeholder(k), v.as_str()))
        .collect();
    for v in t.bindings.values_mut() {
        *v = substitute(v, &values);
    }
    for a in &mut t.actions {
        a.location.value = substitute(&a.location.value, &values);
        for v in a.inputs.values_mut() {
            *v = substitute(v, &values);
        }
    }
    for e in &mut t.effects {
        if let Effect::SetProperty { value, .. } = e {
            *value = substitute(value, &values);
        }
    }
    for s in t.said.iter_mut().chain(t.logs.iter_mut()) {
        *s = substitute_text(s, &values);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn watching(domain: &[&str], f: impl FnOnce()) -> Verdict {
        let _guard = WatchGuard;
        WATCH.with(|w| {
            *w.borrow_mut() = Some(Watch {
                symbols: vec![(
                    placeholder("B"),
                    Symbol {
                        variable: "B".into(),
                        domain: domain.iter().map(|s| s.to_string()).collect(),
                    },
                )],
                verdict: Verdict::generic(),
            })
        });
        f();
        WATCH.with(|w| w.borrow().as_ref().unwrap().verdict.clone())
    }

    #[test]
    fn comparing_with_a_value_of_the_domain_splits_it_off() {
        let b = json!(placeholder("B"));
        let v = watching(&["dock", "shelf"], || {
            observe_comparison(&b, &json!("hall"));
            observe_comparison(&b, &b);
            observe_comparison(&Value::Null, &b);
        });
        assert_eq!(
            v,
            Verdict::generic(),
            "values outside the domain never equal B"
        );
        let v = watching(&["dock", "shelf", "hall"], || {
            observe_comparison(&json!("shelf"), &b);
            observe_comparison(&b, &json!("dock"));
        });
        assert_eq!(
            v,
            Verdict::Generic {
                except: BTreeMap::from([(
                    "B".to_string(),
                    BTreeSet::from(["dock".to_string(), "shelf".to_string()])
                )])
            },
        );
    }

    #[test]
    fn looking_into_a_placeholder_makes_the_run_opaque() {
        let b = json!(placeholder("B"));
        let v = watching(&["dock"], || observe_inspection(&b));
        assert!(matches!(v, Verdict::Opaque { .. }), "{v:?}");
        let v = watching(&["dock"], || {
            observe_comparison(&b, &json!("dock"));
            observe_inspection(&json!(["x", placeholder("B")]));
        });
        assert!(
            matches!(v, Verdict::Opaque { .. }),
            "opaque wins over a split: {v:?}"
        );
        let v = watching(&["dock"], || observe_inspection(&json!("plain text")));
        assert_eq!(v, Verdict::generic());
    }

    #[test]
    fn outside_a_symbolic_run_nothing_is_recorded() {
        observe_comparison(&json!(placeholder("B")), &json!("dock"));
        assert!(WATCH.with(|w| w.borrow().is_none()));
    }

    #[test]
    fn instantiation_replaces_placeholders_everywhere_they_can_be() {
        let p = placeholder("B");
        let t = Trace {
            choices: BTreeMap::new(),
            bindings: BTreeMap::from([("B".to_string(), json!(p))]),
            actions: vec![],
            segments: vec![],
            said: vec![format!("at {p}")],
            logs: vec![],
            effects: vec![Effect::SetProperty {
                instance: "box".into(),
                property: "location".into(),
                value: json!([p, "x"]),
            }],
            end: TraceEnd::Done,
        };
        let i = instantiate(t, &BTreeMap::from([("B".into(), "dock".into())]));
        assert_eq!(i.bindings["B"], json!("dock"));
        assert_eq!(i.said, vec!["at dock".to_string()]);
        assert_eq!(
            i.effects[0],
            Effect::SetProperty {
                instance: "box".into(),
                property: "location".into(),
                value: json!(["dock", "x"]),
            }
        );
    }
}
