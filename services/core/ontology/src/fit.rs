//! Interface checks (§7.3.1, Fig. 76): parts that share an interface concept fit
//! when the interface's properties compare as required: its own properties must
//! be equal, unless a fit rule of a shared interface mentions them; rules compare
//! properties across the two parts (`WatchScrew.screw_length_mm <= ScrewHole.hole_depth_mm`)
//! and apply only when one part has the left and the other the right property.

use crate::builtin::INTERFACE;
use crate::kb::KnowledgeBase;
use crate::value::{compare, equal, overlap};
use serde_json::Value;
use skillmesh_proto::kb::{CompareOp, FitCheck, FitReport};
use std::cmp::Ordering;

#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FitError {
    #[error("unknown instance `{0}`")]
    UnknownInstance(String),
    #[error("unknown concept `{0}`")]
    UnknownConcept(String),
    #[error("`{a}` and `{b}` share no interface concept, so nothing says whether they fit")]
    NoSharedInterface { a: String, b: String },
    #[error("`{id}` has no value for `{property}` (needed by interface {interface})")]
    MissingValue {
        id: String,
        property: String,
        interface: String,
    },
}

fn holds(op: CompareOp, l: &Value, r: &Value) -> bool {
    match op {
        CompareOp::Equal => equal(l, r),
        CompareOp::Overlap => overlap(l, r),
        other => match compare(l, r) {
            Some(o) => match other {
                CompareOp::Less => o == Ordering::Less,
                CompareOp::LessOrEqual => o != Ordering::Greater,
                CompareOp::Greater => o == Ordering::Greater,
                _ => o != Ordering::Less,
            },
            None => false,
        },
    }
}

impl KnowledgeBase {
    /// The interface concepts (below `Interface`) two instances share, sorted.
    pub fn shared_interfaces(&self, a: &str, b: &str) -> Vec<String> {
        let (Ok(x), Ok(y)) = (self.ancestors(a), self.ancestors(b)) else {
            return vec![];
        };
        x.intersection(y)
            .filter(|c| *c != INTERFACE && self.isa(c, INTERFACE))
            .cloned()
            .collect()
    }

    fn needed(&self, id: &str, key: &str, interface: &str) -> Result<Option<Value>, FitError> {
        match self.property(id, key) {
            Ok(p) if p.value.is_null() => Err(FitError::MissingValue {
                id: id.into(),
                property: key.into(),
                interface: interface.into(),
            }),
            Ok(p) => Ok(Some(p.value.clone())),
            Err(_) => Ok(None),
        }
    }

    /// Every comparison the shared interfaces of `a` and `b` ask for.
    pub fn fit_report(&self, a: &str, b: &str) -> Result<FitReport, FitError> {
        for id in [a, b] {
            if self.instance(id).is_none() {
                return Err(FitError::UnknownInstance(id.into()));
            }
        }
        let interfaces = self.shared_interfaces(a, b);
        if interfaces.is_empty() {
            return Err(FitError::NoSharedInterface {
                a: a.into(),
                b: b.into(),
            });
        }
        // A property that some rule compares is decided by that rule only.
        let plain = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
        let ruled: std::collections::BTreeSet<String> = interfaces
            .iter()
            .filter_map(|i| self.concept(i))
            .flat_map(|d| d.fit.iter().flat_map(|r| [plain(&r.left), plain(&r.right)]))
            .collect();
        let mut checks = Vec::new();
        for iface in &interfaces {
            let def = self.concept(iface).expect("interface is a concept");
            let mut rules = def.fit.clone();
            for p in def.properties.keys() {
                if !ruled.contains(p) {
                    rules.push(skillmesh_proto::kb::FitRule {
                        left: p.clone(),
                        op: CompareOp::Equal,
                        right: p.clone(),
                    });
                }
            }
            for rule in rules {
                let qualify = |k: &str| {
                    if k.contains('.') {
                        k.to_string()
                    } else {
                        format!("{iface}.{k}")
                    }
                };
                let (l, r) = (qualify(&rule.left), qualify(&rule.right));
                // Sides: a on the left if it has the left property and b the right one, else swapped.
                for (x, y) in [(a, b), (b, a)] {
                    let (Some(lv), Some(rv)) =
                        (self.needed(x, &l, iface)?, self.needed(y, &r, iface)?)
                    else {
                        continue;
                    };
                    checks.push(FitCheck {
                        interface: iface.clone(),
                        left: format!("{x}.{}", rule.left),
                        op: rule.op,
                        right: format!("{y}.{}", rule.right),
                        ok: holds(rule.op, &lv, &rv),
                        left_value: lv,
                        right_value: rv,
                    });
                    break;
                }
            }
        }
        let fits = checks.iter().all(|c| c.ok);
        Ok(FitReport {
            a: a.into(),
            b: b.into(),
            fits,
            checks,
        })
    }

    /// Does `a` fit `b`? Errors when no interface decides it or a value is missing.
    pub fn fits(&self, a: &str, b: &str) -> Result<bool, FitError> {
        Ok(self.fit_report(a, b)?.fits)
    }

    /// Instances of `concept` that fit `target` (e.g. which screws fit this
    /// housing), sorted; candidates lacking values or interfaces do not fit.
    pub fn fitting(&self, target: &str, concept: &str) -> Result<Vec<String>, FitError> {
        if self.instance(target).is_none() {
            return Err(FitError::UnknownInstance(target.into()));
        }
        if self.concept(concept).is_none() {
            return Err(FitError::UnknownConcept(concept.into()));
        }
        Ok(self
            .instances_of(concept)
            .into_iter()
            .filter(|c| c != target && matches!(self.fits(c, target), Ok(true)))
            .collect())
    }
}
