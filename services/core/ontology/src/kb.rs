//! The knowledge base: definitions, derived index, revision, and its queries.

use crate::builtin;
use crate::error::{EntityKind, LoadError, Problem, QueryError};
use crate::index::{Index, Model};
use crate::parse::{self, EntityPos, Positions};
use serde_json::Value;
use skillmesh_proto::kb::{
    ConceptDef, ConceptView, InstanceDef, InstanceView, KbAnswer, KbQuery, KbSnapshot, Labels,
    ResolvedProperty,
};
use skillmesh_proto::SkillSet;
use std::collections::BTreeSet;
use std::sync::Arc;

/// TBox + ABox with a revision. `Clone` is cheap enough for the planner to
/// simulate on a copy (the derived index is shared until the copy changes).
#[derive(Clone, Debug)]
pub struct KnowledgeBase {
    pub(crate) model: Model,
    pub(crate) index: Arc<Index>,
    pub(crate) revision: u64,
}

fn builtin_model() -> Model {
    let mut m = Model::default();
    let concepts = Arc::make_mut(&mut m.concepts);
    for c in builtin::concepts() {
        concepts.insert(c.name.clone(), c);
    }
    m
}

fn normalize_concept(mut def: ConceptDef) -> ConceptDef {
    for p in &mut def.parents {
        *p = builtin::canonical(p).to_string();
    }
    def
}

fn normalize_instance(mut def: InstanceDef) -> InstanceDef {
    for c in &mut def.concepts {
        *c = builtin::canonical(c).to_string();
    }
    def
}

/// `file:line` of an entity, or a placeholder.
fn at(pos: &EntityPos) -> String {
    format!("{}:{}", pos.file, pos.line)
}

impl KnowledgeBase {
    /// A KB with the built-in concepts only.
    pub fn empty() -> Self {
        let model = builtin_model();
        let (index, problems) = Index::build(&model);
        debug_assert!(
            problems.is_empty(),
            "built-in concepts are valid: {problems:?}"
        );
        KnowledgeBase {
            model,
            index: Arc::new(index),
            revision: 0,
        }
    }

    /// Loads `(file name, YAML text)` sources (Fig. 43), merging all of them, and
    /// reports every problem with file, line and key.
    pub fn from_sources<S: AsRef<str>, T: AsRef<str>>(
        sources: &[(S, T)],
    ) -> Result<Self, Vec<LoadError>> {
        let parsed = parse::parse_sources(sources);
        let mut errors = parsed.errors;
        let mut model = builtin_model();
        let mut positions = Positions::new();
        for (def, pos) in parsed.concepts {
            if model.concepts.contains_key(builtin::canonical(&def.name)) {
                let message = match positions.get(&(EntityKind::Concept, def.name.clone())) {
                    Some(first) => {
                        format!("duplicate concept `{}` (first at {})", def.name, at(first))
                    }
                    None => format!(
                        "`{}` is a built-in concept and cannot be redefined",
                        def.name
                    ),
                };
                errors.push(LoadError {
                    file: pos.file.clone(),
                    line: pos.line,
                    key: def.name.clone(),
                    message,
                });
                continue;
            }
            positions.insert((EntityKind::Concept, def.name.clone()), pos);
            Arc::make_mut(&mut model.concepts).insert(def.name.clone(), normalize_concept(def));
        }
        for (def, pos) in parsed.instances {
            if let Some(first) = positions.get(&(EntityKind::Instance, def.id.clone())) {
                errors.push(LoadError {
                    file: pos.file.clone(),
                    line: pos.line,
                    key: def.id.clone(),
                    message: format!("duplicate instance `{}` (first at {})", def.id, at(first)),
                });
                continue;
            }
            positions.insert((EntityKind::Instance, def.id.clone()), pos);
            model
                .instances
                .insert(def.id.clone(), normalize_instance(def));
        }
        let (index, problems) = Index::build(&model);
        errors.extend(problems.iter().map(|p| load_error(&positions, p)));
        if !errors.is_empty() {
            errors.sort_by(|a, b| (&a.file, a.line, &a.key).cmp(&(&b.file, b.line, &b.key)));
            errors.dedup();
            return Err(errors);
        }
        Ok(KnowledgeBase {
            model,
            index: Arc::new(index),
            revision: 0,
        })
    }

    /// Rebuilds a KB from a snapshot (e.g. received over the bus), validated like loading.
    pub fn from_snapshot(snapshot: &KbSnapshot) -> Result<Self, Vec<LoadError>> {
        let mut model = builtin_model();
        let mut errors = Vec::new();
        let err = |key: &str, message: String| LoadError {
            file: "<snapshot>".into(),
            line: 0,
            key: key.into(),
            message,
        };
        for def in &snapshot.concepts {
            if model.concepts.contains_key(builtin::canonical(&def.name)) {
                errors.push(err(
                    &def.name,
                    format!("duplicate or built-in concept `{}`", def.name),
                ));
            }
            Arc::make_mut(&mut model.concepts)
                .insert(def.name.clone(), normalize_concept(def.clone()));
        }
        for def in &snapshot.instances {
            if model.instances.contains_key(&def.id) {
                errors.push(err(&def.id, format!("duplicate instance `{}`", def.id)));
            }
            model
                .instances
                .insert(def.id.clone(), normalize_instance(def.clone()));
        }
        let (index, problems) = Index::build(&model);
        let positions = Positions::new();
        errors.extend(problems.iter().map(|p| load_error(&positions, p)));
        if !errors.is_empty() {
            return Err(errors);
        }
        Ok(KnowledgeBase {
            model,
            index: Arc::new(index),
            revision: snapshot.revision,
        })
    }

    /// The whole KB (user concepts and instances) with its revision.
    pub fn snapshot(&self) -> KbSnapshot {
        let builtins = builtin::names();
        KbSnapshot {
            revision: self.revision,
            concepts: self
                .model
                .concepts
                .values()
                .filter(|c| !builtins.contains(&c.name))
                .cloned()
                .collect(),
            instances: self.model.instances.values().cloned().collect(),
        }
    }

    pub fn revision(&self) -> u64 {
        self.revision
    }

    pub fn concept(&self, name: &str) -> Option<&ConceptDef> {
        self.model.concepts.get(builtin::canonical(name))
    }

    pub fn instance(&self, id: &str) -> Option<&InstanceDef> {
        self.model.instances.get(id)
    }

    pub fn concept_names(&self) -> impl Iterator<Item = &str> {
        self.model.concepts.keys().map(String::as_str)
    }

    pub fn instance_ids(&self) -> impl Iterator<Item = &str> {
        self.model.instances.keys().map(String::as_str)
    }

    pub fn is_builtin(&self, concept: &str) -> bool {
        builtin::names().contains(builtin::canonical(concept))
    }

    /// Is `id` (an instance, else a concept) transitively a `concept`?
    pub fn isa(&self, id: &str, concept: &str) -> bool {
        let concept = builtin::canonical(concept);
        match self.index.instance_ancestors(id) {
            Some(a) => a.contains(concept),
            None => self.index.isa_concept(builtin::canonical(id), concept),
        }
    }

    /// Instances of `concept`, transitively, sorted by id.
    pub fn instances_of(&self, concept: &str) -> Vec<String> {
        self.index
            .members
            .get(builtin::canonical(concept))
            .map(|s| s.iter().cloned().collect())
            .unwrap_or_default()
    }

    /// All concepts an instance or concept is (including a concept itself), sorted.
    pub fn ancestors(&self, id: &str) -> Result<&BTreeSet<String>, QueryError> {
        self.index
            .instance_ancestors(id)
            .or_else(|| self.index.ancestors.get(builtin::canonical(id)))
            .ok_or_else(|| QueryError(format!("unknown instance or concept `{id}`")))
    }

    fn require(&self, id: &str) -> Result<&InstanceDef, QueryError> {
        self.model
            .instances
            .get(id)
            .ok_or_else(|| QueryError(format!("unknown instance `{id}`")))
    }

    /// Every resolved property of an instance, with origin.
    pub fn properties(&self, id: &str) -> Result<&[ResolvedProperty], QueryError> {
        self.require(id)?;
        Ok(self.index.instance_properties(id).unwrap_or_default())
    }

    /// One property by `name` or `Concept.name`; ambiguity names the candidates.
    pub fn property(&self, id: &str, key: &str) -> Result<&ResolvedProperty, QueryError> {
        let props = self.properties(id)?;
        let anc = self.index.instance_ancestors(id).expect("instance exists");
        let slots: Vec<((String, String), &ResolvedProperty)> = props
            .iter()
            .filter_map(|p| Some(((p.declared_by.clone()?, p.name.clone()), p)))
            .collect();
        match self.index.lookup(&slots, anc, key) {
            Ok(Some((_, p))) => Ok(p),
            Ok(None) => props
                .iter()
                .find(|p| p.declared_by.is_none() && p.name == key)
                .ok_or_else(|| QueryError(format!("`{id}` has no property `{key}`"))),
            Err(e) => Err(QueryError(format!("{id}: {e}"))),
        }
    }

    /// The value of a property (`Value::Null` when declared but unassigned).
    pub fn value(&self, id: &str, key: &str) -> Result<&Value, QueryError> {
        Ok(&self.property(id, key)?.value)
    }

    pub fn labels(&self, id: &str) -> Result<&Labels, QueryError> {
        Ok(&self.require(id)?.labels)
    }

    /// First label in `lang`, else in `en`, else the id.
    pub fn display_label(&self, id: &str, lang: &str) -> String {
        self.instance(id)
            .and_then(|d| d.labels.get(lang).or_else(|| d.labels.get("en")))
            .and_then(|l| l.first().cloned())
            .unwrap_or_else(|| id.to_string())
    }

    /// Instances having `text` as a label in `lang` (case-insensitive).
    pub fn find_by_label(&self, lang: &str, text: &str) -> Vec<String> {
        let t = text.to_lowercase();
        self.model
            .instances
            .values()
            .filter(|d| {
                d.labels
                    .get(lang)
                    .is_some_and(|l| l.iter().any(|x| x.to_lowercase() == t))
            })
            .map(|d| d.id.clone())
            .collect()
    }

    /// The skillset of a robot instance (Definitions 1–2).
    pub fn skillset(&self, robot: &str) -> Result<SkillSet, QueryError> {
        self.require(robot)?;
        self.index
            .skillsets
            .get(robot)
            .cloned()
            .ok_or_else(|| QueryError(format!("`{robot}` is not a Robot")))
    }

    /// All robot instances, sorted.
    pub fn robots(&self) -> Vec<String> {
        self.instances_of(builtin::ROBOT)
    }

    /// All locations, sorted.
    pub fn locations(&self) -> Vec<String> {
        self.instances_of(builtin::LOCATION)
    }

    /// Skill concept → capability, for every skill the KB knows.
    pub fn capabilities(&self) -> &std::collections::BTreeMap<String, String> {
        &self.index.capabilities
    }

    /// The skill concept whose capability is `capability` (e.g. `move` → `MoveSkill`).
    pub fn skill_concept(&self, capability: &str) -> Option<&str> {
        self.index
            .capabilities
            .iter()
            .find(|(_, c)| *c == capability)
            .map(|(k, _)| k.as_str())
    }

    pub fn instance_view(&self, id: &str) -> Result<InstanceView, QueryError> {
        let def = self.require(id)?;
        Ok(InstanceView {
            id: id.to_string(),
            concepts: def.concepts.clone(),
            ancestors: self
                .index
                .instance_ancestors(id)
                .into_iter()
                .flatten()
                .cloned()
                .collect(),
            labels: def.labels.clone(),
            properties: self
                .index
                .instance_properties(id)
                .unwrap_or_default()
                .to_vec(),
            skillset: self.index.skillsets.get(id).cloned(),
            revision: self.revision,
        })
    }

    pub fn concept_view(&self, name: &str) -> Result<ConceptView, QueryError> {
        let name = builtin::canonical(name);
        let def = self
            .concept(name)
            .ok_or_else(|| QueryError(format!("unknown concept `{name}`")))?;
        Ok(ConceptView {
            name: name.to_string(),
            parents: def.parents.clone(),
            ancestors: self.index.ancestors[name]
                .iter()
                .filter(|a| *a != name)
                .cloned()
                .collect(),
            children: self
                .index
                .children
                .get(name)
                .map(|c| c.iter().cloned().collect())
                .unwrap_or_default(),
            builtin: self.is_builtin(name),
            labels: def.labels.clone(),
            properties: self.index.concept_properties(&self.model, name),
            capability: self.index.capabilities.get(name).cloned(),
            instances: self.instances_of(name),
            revision: self.revision,
        })
    }

    /// Serves one `skillmesh/kb/query` request.
    pub fn answer(&self, query: &KbQuery) -> Result<KbAnswer, QueryError> {
        Ok(match query {
            KbQuery::Isa { id, concept } => {
                self.ancestors(id)?;
                KbAnswer::Bool(self.isa(id, concept))
            }
            KbQuery::InstancesOf { concept } => {
                self.concept(concept)
                    .ok_or_else(|| QueryError(format!("unknown concept `{concept}`")))?;
                KbAnswer::Ids(self.instances_of(concept))
            }
            KbQuery::Property { id, property } => {
                KbAnswer::Property(self.property(id, property)?.clone())
            }
            KbQuery::Find(q) => KbAnswer::Found(self.find(q)?),
            KbQuery::Fits { a, b } => KbAnswer::Fit(
                self.fit_report(a, b)
                    .map_err(|e| QueryError(e.to_string()))?,
            ),
            KbQuery::Fitting { target, concept } => KbAnswer::Ids(
                self.fitting(target, concept)
                    .map_err(|e| QueryError(e.to_string()))?,
            ),
            KbQuery::Skillset { robot } => KbAnswer::Skillset(self.skillset(robot)?),
            KbQuery::Distance { from, to } => {
                self.require(from)?;
                self.require(to)?;
                KbAnswer::Distance(self.distance(from, to))
            }
        })
    }
}

/// Maps a validation problem to a file position (the closest recorded key).
pub(crate) fn load_error(positions: &Positions, p: &Problem) -> LoadError {
    let key = if p.field.is_empty() {
        p.entity.clone()
    } else {
        format!("{}.{}", p.entity, p.field)
    };
    match positions.get(&(p.kind, p.entity.clone())) {
        Some(pos) => {
            let mut path = p.path.as_str();
            let line = loop {
                if let Some(l) = pos.keys.get(path) {
                    break *l;
                }
                match path.rsplit_once('.') {
                    Some((head, _)) => path = head,
                    None => break pos.line,
                }
            };
            LoadError {
                file: pos.file.clone(),
                line,
                key,
                message: p.message.clone(),
            }
        }
        None => LoadError {
            file: "<builtin>".into(),
            line: 0,
            key,
            message: p.message.clone(),
        },
    }
}
