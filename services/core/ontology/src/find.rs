//! "Nearest object with properties" and positions (§4.4, §4.5 computation nodes).

use crate::builtin::{LOCATION, LOCATION_PROPERTY, X, Y};
use crate::error::QueryError;
use crate::kb::KnowledgeBase;
use crate::value::{compare, contains, equal};
use serde_json::Value;
use skillmesh_proto::kb::{FilterOp, FindQuery, FoundInstance, PropertyFilter};
use std::cmp::Ordering;
use std::collections::BTreeSet;

impl KnowledgeBase {
    /// Coordinates (m) of an instance: a `Location`'s own x/y, else those of
    /// where it is, following `location` through carriers (an object on a robot).
    pub fn position(&self, id: &str) -> Option<(f64, f64)> {
        let mut current = id;
        for _ in 0..16 {
            if self.isa(current, LOCATION) {
                let x = self.index.value_of(current, X)?.as_f64()?;
                let y = self.index.value_of(current, Y)?.as_f64()?;
                return Some((x, y));
            }
            current = self.index.value_of(current, LOCATION_PROPERTY)?.as_str()?;
        }
        None
    }

    /// The `Location` an instance is at, following carriers; itself for a location.
    pub fn location_of(&self, id: &str) -> Option<String> {
        let mut current = id;
        for _ in 0..16 {
            if self.isa(current, LOCATION) {
                return Some(current.to_string());
            }
            current = self.index.value_of(current, LOCATION_PROPERTY)?.as_str()?;
        }
        None
    }

    /// Euclidean distance in metres between two instances' positions.
    pub fn distance(&self, from: &str, to: &str) -> Option<f64> {
        let (a, b) = (self.position(from)?, self.position(to)?);
        Some(((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt())
    }

    /// A property value for filtering: missing and unset are `None`; ambiguity is an error.
    fn filter_value(&self, id: &str, key: &str) -> Result<Option<&Value>, QueryError> {
        match self.property(id, key) {
            Ok(p) if p.value.is_null() => Ok(None),
            Ok(p) => Ok(Some(&p.value)),
            Err(e) if e.0.contains("ambiguous") => Err(e),
            Err(_) => Ok(None),
        }
    }

    fn passes(&self, id: &str, f: &PropertyFilter) -> Result<bool, QueryError> {
        let v = self.filter_value(id, &f.property)?;
        Ok(match (f.op, v) {
            (FilterOp::Exists, v) => v.is_some(),
            (FilterOp::Missing, v) => v.is_none(),
            (FilterOp::Ne, None) => true,
            (_, None) => false,
            (FilterOp::Eq, Some(v)) => equal(v, &f.value),
            (FilterOp::Ne, Some(v)) => !equal(v, &f.value),
            (FilterOp::Contains, Some(v)) => contains(v, &f.value),
            (op, Some(v)) => match compare(v, &f.value) {
                Some(o) => match op {
                    FilterOp::Lt => o == Ordering::Less,
                    FilterOp::Le => o != Ordering::Greater,
                    FilterOp::Gt => o == Ordering::Greater,
                    _ => o != Ordering::Less,
                },
                None => false,
            },
        })
    }

    /// Instances of all `concepts` passing all filters, nearest to `near` first
    /// (unknown positions last), ties by id.
    pub fn find(&self, q: &FindQuery) -> Result<Vec<FoundInstance>, QueryError> {
        let mut ids: Option<BTreeSet<String>> = None;
        for c in &q.concepts {
            if self.concept(c).is_none() {
                return Err(QueryError(format!("unknown concept `{c}`")));
            }
            let members: BTreeSet<String> = self.instances_of(c).into_iter().collect();
            ids = Some(match ids {
                None => members,
                Some(prev) => prev.intersection(&members).cloned().collect(),
            });
        }
        let ids = ids.unwrap_or_else(|| self.instance_ids().map(str::to_string).collect());
        if let Some(near) = &q.near {
            if self.instance(near).is_none() {
                return Err(QueryError(format!("unknown instance `{near}`")));
            }
        }
        let mut out = Vec::new();
        'ids: for id in ids {
            for f in &q.filters {
                if !self.passes(&id, f)? {
                    continue 'ids;
                }
            }
            let distance_m = q.near.as_ref().and_then(|n| self.distance(&id, n));
            out.push(FoundInstance { id, distance_m });
        }
        out.sort_by(|a, b| match (a.distance_m, b.distance_m) {
            (Some(x), Some(y)) => x
                .partial_cmp(&y)
                .unwrap_or(Ordering::Equal)
                .then_with(|| a.id.cmp(&b.id)),
            (Some(_), None) => Ordering::Less,
            (None, Some(_)) => Ordering::Greater,
            (None, None) => a.id.cmp(&b.id),
        });
        if let Some(limit) = q.limit {
            out.truncate(limit);
        }
        Ok(out)
    }

    /// The nearest instance of all `concepts` with the filters, if any.
    pub fn nearest(
        &self,
        concepts: &[&str],
        filters: &[PropertyFilter],
        near: &str,
    ) -> Result<Option<String>, QueryError> {
        let q = FindQuery {
            concepts: concepts.iter().map(|c| c.to_string()).collect(),
            filters: filters.to_vec(),
            near: Some(near.to_string()),
            limit: Some(1),
        };
        Ok(self.find(&q)?.into_iter().next().map(|f| f.id))
    }
}
