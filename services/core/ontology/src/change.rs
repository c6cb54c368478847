//! Change sets (§4.1: the ABox changes at run time, e.g. when a robot moves an
//! object): applied to a copy, validated like loading, swapped in only if valid.

use crate::builtin;
use crate::error::{EntityKind, Problem};
use crate::index::{Index, Model};
use crate::kb::KnowledgeBase;
use skillmesh_proto::kb::{Change, ChangeError, ChangeSet};
use std::collections::{HashMap, HashSet};
use std::sync::Arc;

fn error(index: usize, id: &str, field: Option<&str>, message: impl Into<String>) -> ChangeError {
    ChangeError {
        index: Some(index),
        id: id.to_string(),
        field: field.map(str::to_string),
        message: message.into(),
    }
}

impl KnowledgeBase {
    /// The KB after `set`, the changes of every change set a KB of record applied up to
    /// its `revision`, in order, at that revision: a mirror catching up on several events
    /// at once copies and re-indexes the KB once instead of once per event (and leaves the
    /// copy readers hold untouched).
    pub fn applied_through(
        &self,
        set: &ChangeSet,
        revision: u64,
    ) -> Result<KnowledgeBase, Vec<ChangeError>> {
        if revision <= self.revision {
            return Err(vec![ChangeError {
                index: None,
                id: String::new(),
                field: None,
                message: format!(
                    "revision {revision} is not newer than the KB's {}",
                    self.revision
                ),
            }]);
        }
        let (model, index) = match self.changed(set)? {
            Some((model, index)) => (model, Arc::new(index)),
            None => (self.model.clone(), self.index.clone()),
        };
        Ok(KnowledgeBase {
            model,
            index,
            revision,
        })
    }

    /// Applies all changes or none. Returns the new revision (unchanged for an
    /// empty set). Errors name the change index, the id and the field.
    pub fn apply(&mut self, set: &ChangeSet) -> Result<u64, Vec<ChangeError>> {
        if let Some(expected) = set.expected_revision {
            if expected != self.revision {
                return Err(vec![ChangeError {
                    index: None,
                    id: String::new(),
                    field: None,
                    message: format!(
                        "revision conflict: expected {expected}, KB is at {}",
                        self.revision
                    ),
                }]);
            }
        }
        if let Some((model, index)) = self.changed(set)? {
            self.model = model;
            self.index = Arc::new(index);
            self.revision += 1;
        }
        Ok(self.revision)
    }

    /// The model and index after `set` (all changes or an error naming each bad one);
    /// `None` for an empty set.
    fn changed(&self, set: &ChangeSet) -> Result<Option<(Model, Index)>, Vec<ChangeError>> {
        if set.changes.is_empty() {
            return Ok(None);
        }
        let mut model = self.model.clone();
        let mut errors = Vec::new();
        // Entity → index of the last change that touched it.
        let mut touched: HashMap<(EntityKind, String), usize> = HashMap::new();
        let builtins = builtin::names();
        for (n, change) in set.changes.iter().enumerate() {
            let target = change.target().to_string();
            let kind = if matches!(change, Change::AddConcept { .. }) {
                EntityKind::Concept
            } else {
                EntityKind::Instance
            };
            touched.insert((kind, target.clone()), n);
            let missing = |model: &crate::index::Model| !model.instances.contains_key(&target);
            match change {
                Change::AddConcept { concept } => {
                    if model
                        .concepts
                        .contains_key(builtin::canonical(&concept.name))
                    {
                        let why = if builtins.contains(builtin::canonical(&concept.name)) {
                            "a built-in concept"
                        } else {
                            "already a concept"
                        };
                        errors.push(error(
                            n,
                            &concept.name,
                            None,
                            format!("`{}` is {why}", concept.name),
                        ));
                    } else {
                        let mut def = concept.clone();
                        for p in &mut def.parents {
                            *p = builtin::canonical(p).to_string();
                        }
                        Arc::make_mut(&mut model.concepts).insert(def.name.clone(), def);
                    }
                }
                Change::AddInstance { instance } => {
                    if model.instances.contains_key(&instance.id) {
                        errors.push(error(
                            n,
                            &instance.id,
                            None,
                            "an instance with this id already exists",
                        ));
                    } else {
                        let mut def = instance.clone();
                        for c in &mut def.concepts {
                            *c = builtin::canonical(c).to_string();
                        }
                        model.instances.insert(def.id.clone(), def);
                    }
                }
                _ if missing(&model) => errors.push(error(n, &target, None, "unknown instance")),
                Change::RemoveInstance { id } => {
                    model.instances.remove(id);
                }
                Change::SetProperty {
                    id,
                    property,
                    value,
                } => {
                    let def = model.instances.get_mut(id).expect("checked");
                    def.properties.insert(property.clone(), value.clone());
                }
                Change::RemoveProperty { id, property } => {
                    let def = model.instances.get_mut(id).expect("checked");
                    if def.properties.remove(property).is_none() {
                        errors.push(error(
                            n,
                            id,
                            Some(&format!("properties.{property}")),
                            "the instance sets no value for this property",
                        ));
                    }
                }
                Change::AddConcepts { id, concepts } => {
                    let def = model.instances.get_mut(id).expect("checked");
                    for c in concepts {
                        let c = builtin::canonical(c).to_string();
                        if !def.concepts.contains(&c) {
                            def.concepts.push(c);
                        }
                    }
                }
                Change::RemoveConcepts { id, concepts } => {
                    let def = model.instances.get_mut(id).expect("checked");
                    for c in concepts {
                        let c = builtin::canonical(c);
                        match def.concepts.iter().position(|x| x == c) {
                            Some(p) => {
                                def.concepts.remove(p);
                            }
                            None => errors.push(error(
                                n,
                                id,
                                Some("concepts"),
                                format!("`{c}` is not a direct concept of the instance"),
                            )),
                        }
                    }
                }
                Change::SetLabels { id, labels } => {
                    model.instances.get_mut(id).expect("checked").labels = labels.clone();
                }
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        let tbox_changed = set
            .changes
            .iter()
            .any(|c| matches!(c, Change::AddConcept { .. }));
        let touched_ids: HashSet<String> = touched.keys().map(|(_, id)| id.clone()).collect();
        let reuse = if tbox_changed {
            None
        } else {
            Some((&*self.index, &touched_ids))
        };
        let (index, problems) = Index::build_reusing(&model, reuse);
        if !problems.is_empty() {
            let last = set.changes.len() - 1;
            return Err(problems
                .iter()
                .map(|p| change_error(p, &touched, last))
                .collect());
        }
        Ok(Some((model, index)))
    }
}

/// Blames the change that touched the entity, else the one that touched what it refers to.
fn change_error(
    p: &Problem,
    touched: &HashMap<(EntityKind, String), usize>,
    last: usize,
) -> ChangeError {
    let index = touched
        .get(&(p.kind, p.entity.clone()))
        .or_else(|| {
            p.caused_by
                .as_ref()
                .and_then(|c| touched.get(&(EntityKind::Instance, c.clone())))
        })
        .copied()
        .unwrap_or(last);
    ChangeError {
        index: Some(index),
        id: p.entity.clone(),
        field: (!p.field.is_empty()).then(|| p.field.clone()),
        message: p.message.clone(),
    }
}
