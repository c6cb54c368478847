//! Derived data of a KB (ancestor sets, resolved properties, members per
//! concept, skillsets) and the validation of the whole KB in one pass.
//!
//! Built in full after loading and after a change set that adds concepts; a
//! change set that touches only instances reuses the TBox part and the data of
//! untouched instances, and redoes every check across instances (references,
//! skill locations, skillsets), so both paths enforce the same rules.

use crate::builtin::{self, LOCATION, ROBOT, ROBOT_SKILL, ZONE, ZONE_LOCATIONS};
use crate::error::{EntityKind, Problem};
use crate::value::type_error;
use serde_json::Value;
use skillmesh_proto::kb::{
    ConceptDef, InstanceDef, LocationSpec, PropertyDecl, ResolvedProperty, ValueOrigin, ValueType,
};
use skillmesh_proto::SkillSet;
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};
use std::sync::Arc;

/// A property slot: the concept declaring it and its name. Same-named slots of
/// different declarers are different slots (§4.1: kept apart, not overwritten).
pub type SlotId = (String, String);

/// The definitions: built-in and user concepts, instances.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// Shared between copies: most change sets touch only instances.
    pub concepts: Arc<BTreeMap<String, ConceptDef>>,
    pub instances: BTreeMap<String, InstanceDef>,
}

/// Everything derived from one instance alone.
#[derive(Clone, Debug, Default)]
pub struct InstanceData {
    /// All concepts the instance is.
    pub ancestors: BTreeSet<String>,
    /// Resolved properties, sorted by name, then declarer.
    pub properties: Vec<ResolvedProperty>,
    /// (property, referenced id, concept the target must be).
    refs: Vec<(String, String, Option<String>)>,
}

/// Concept-level values of one set of ancestors, with conflicts and slot keys.
type Resolved = (
    Vec<ResolvedProperty>,
    Vec<(SlotId, String)>,
    Arc<Vec<(SlotId, ())>>,
);

/// The TBox part (shared between copies and reused by change sets that only
/// touch instances) sits behind `Arc`s.
#[derive(Clone, Debug, Default)]
pub struct Index {
    /// Concept → itself and all its ancestors.
    pub ancestors: Arc<HashMap<String, BTreeSet<String>>>,
    /// Concept → direct children.
    pub children: Arc<HashMap<String, BTreeSet<String>>>,
    /// Concept → the slots its `override` sets, with values.
    overrides: Arc<HashMap<String, Vec<(SlotId, Value)>>>,
    /// Override conflicts already reported at concept level.
    concept_conflicts: Arc<HashSet<(SlotId, String)>>,
    /// Instance → what follows from it alone (shared with the previous index
    /// for instances a change set did not touch).
    instances: HashMap<String, Arc<InstanceData>>,
    /// Concept → its instances, transitively.
    pub members: HashMap<String, BTreeSet<String>>,
    /// Skill concept → capability.
    pub capabilities: Arc<BTreeMap<String, String>>,
    /// Robot instance → skillset.
    pub skillsets: HashMap<String, SkillSet>,
}

/// Ids and concept names end up in key expressions and `Parent.property` keys.
pub fn name_problem(name: &str) -> Option<String> {
    if name.is_empty() {
        return Some("empty name".into());
    }
    if let Some(c) = name
        .chars()
        .find(|c| c.is_whitespace() || matches!(c, '.' | '/' | '*' | '$' | '#' | '?'))
    {
        return Some(format!(
            "`{name}` contains `{c}`; names may not contain whitespace or . / * $ # ?"
        ));
    }
    None
}

impl Index {
    pub fn isa_concept(&self, concept: &str, ancestor: &str) -> bool {
        self.ancestors
            .get(concept)
            .is_some_and(|a| a.contains(ancestor))
    }

    /// All slots visible from a set of concepts.
    fn slots<'m>(
        &self,
        model: &'m Model,
        ancestors: &BTreeSet<String>,
    ) -> Vec<(SlotId, &'m PropertyDecl)> {
        let mut out = Vec::new();
        for a in ancestors {
            if let Some(def) = model.concepts.get(a) {
                for (name, decl) in &def.properties {
                    out.push(((a.clone(), name.clone()), decl));
                }
            }
        }
        out
    }

    /// Resolves `property` or `Concept.property` among `slots` seen from `ancestors`.
    /// `Ok(None)`: no slot of that plain name. Ambiguity names the candidates.
    pub fn lookup<'s, D>(
        &self,
        slots: &'s [(SlotId, D)],
        ancestors: &BTreeSet<String>,
        key: &str,
    ) -> Result<Option<&'s (SlotId, D)>, String> {
        let (qualifier, name) = match key.split_once('.') {
            Some((q, n)) => (Some(builtin::canonical(q)), n),
            None => (None, key),
        };
        let candidates: Vec<&(SlotId, D)> = match qualifier {
            Some(q) => {
                if !ancestors.contains(q) {
                    return Err(format!("`{q}` is not a concept of this entity"));
                }
                let q_anc = self.ancestors.get(q).cloned().unwrap_or_default();
                let c: Vec<_> = slots
                    .iter()
                    .filter(|(s, _)| s.1 == name && q_anc.contains(&s.0))
                    .collect();
                if c.is_empty() {
                    return Err(format!("`{q}` has no property `{name}`"));
                }
                c
            }
            None => slots.iter().filter(|(s, _)| s.1 == name).collect(),
        };
        let specific: Vec<_> = candidates
            .iter()
            .filter(|(c, _)| {
                !candidates
                    .iter()
                    .any(|(d, _)| d.0 != c.0 && self.isa_concept(&d.0, &c.0))
            })
            .copied()
            .collect();
        match specific.len() {
            0 => Ok(None),
            1 => Ok(Some(specific[0])),
            _ => Err(format!(
                "ambiguous property `{name}`: write one of {}",
                specific
                    .iter()
                    .map(|(s, _)| format!("{}.{}", s.0, s.1))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        }
    }

    /// Property values of an entity with these ancestors: defaults, then the most
    /// specific overrides. Conflicting overrides are returned as messages.
    fn concept_values(
        &self,
        model: &Model,
        ancestors: &BTreeSet<String>,
    ) -> (Vec<ResolvedProperty>, Vec<(SlotId, String)>) {
        let mut out = Vec::new();
        let mut conflicts = Vec::new();
        for ((declarer, name), decl) in self.slots(model, ancestors) {
            let slot = (declarer.clone(), name.clone());
            let setters: Vec<(&String, &Value)> = ancestors
                .iter()
                .filter_map(|x| {
                    self.overrides
                        .get(x)?
                        .iter()
                        .find(|(s, _)| *s == slot)
                        .map(|(_, v)| (x, v))
                })
                .collect();
            let specific: Vec<_> = setters
                .iter()
                .filter(|(x, _)| {
                    !setters
                        .iter()
                        .any(|(y, _)| y != x && self.isa_concept(y, x))
                })
                .collect();
            let (value, from) = match specific.first() {
                Some((x, v)) => {
                    if specific.iter().any(|(_, w)| w != v) {
                        let who: Vec<String> =
                            specific.iter().map(|(x, v)| format!("{x} ({v})")).collect();
                        conflicts.push((
                            slot.clone(),
                            format!(
                                "conflicting overrides of {declarer}.{name} from {}; override it here",
                                who.join(", ")
                            ),
                        ));
                    }
                    ((*v).clone(), (*x).clone())
                }
                None => (decl.default.clone(), declarer.clone()),
            };
            out.push(ResolvedProperty {
                name,
                declared_by: Some(declarer),
                value_from: ValueOrigin::Concept(from),
                value,
                value_type: decl.value_type,
            });
        }
        sort_props(&mut out);
        (out, conflicts)
    }

    /// Resolved properties of a concept (for `ConceptView`).
    pub fn concept_properties(&self, model: &Model, concept: &str) -> Vec<ResolvedProperty> {
        match self.ancestors.get(concept) {
            Some(a) => self.concept_values(model, a).0,
            None => vec![],
        }
    }

    /// The declaration behind a resolved property, if any.
    pub fn decl<'m>(&self, model: &'m Model, p: &ResolvedProperty) -> Option<&'m PropertyDecl> {
        model
            .concepts
            .get(p.declared_by.as_deref()?)?
            .properties
            .get(&p.name)
    }

    /// Builds the index and reports every problem of the model.
    pub fn build(model: &Model) -> (Index, Vec<Problem>) {
        Self::build_reusing(model, None)
    }

    /// Instance → all concepts it is.
    pub fn instance_ancestors(&self, id: &str) -> Option<&BTreeSet<String>> {
        self.instances.get(id).map(|d| &d.ancestors)
    }

    /// Instance → resolved properties.
    pub fn instance_properties(&self, id: &str) -> Option<&[ResolvedProperty]> {
        self.instances.get(id).map(|d| d.properties.as_slice())
    }

    /// Like `build`, but takes the TBox part from `prev` (valid for `model`'s
    /// concepts, which must be unchanged) and re-resolves only the instances
    /// in `touched`; checks across instances run in full.
    pub fn build_reusing(
        model: &Model,
        prev: Option<(&Index, &HashSet<String>)>,
    ) -> (Index, Vec<Problem>) {
        let tbox = prev.map(|(p, _)| p);
        let mut ix = Index::default();
        let mut problems = Vec::new();
        match tbox {
            Some(t) => {
                ix.ancestors = t.ancestors.clone();
                ix.children = t.children.clone();
                ix.overrides = t.overrides.clone();
                ix.concept_conflicts = t.concept_conflicts.clone();
                ix.capabilities = t.capabilities.clone();
            }
            None => ix.build_tbox(model, &mut problems),
        }
        ix.build_abox(model, &mut problems, prev);
        (ix, problems)
    }

    fn build_tbox(&mut self, model: &Model, problems: &mut Vec<Problem>) {
        let ix = self;
        let c = EntityKind::Concept;

        // Concept graph.
        for (name, def) in model.concepts.iter() {
            if let Some(p) = name_problem(name) {
                problems.push(Problem::new(c, name, "", p));
            }
            for p in &def.parents {
                if !model.concepts.contains_key(p) {
                    problems.push(Problem::new(
                        c,
                        name,
                        format!("parents.{p}"),
                        format!("unknown parent concept `{p}`"),
                    ));
                } else {
                    Arc::make_mut(&mut ix.children)
                        .entry(p.clone())
                        .or_default()
                        .insert(name.clone());
                }
            }
        }
        let mut cycles: HashSet<BTreeSet<String>> = HashSet::new();
        for name in model.concepts.keys() {
            let mut stack = Vec::new();
            ancestors_of(
                model,
                name,
                &mut stack,
                Arc::make_mut(&mut ix.ancestors),
                problems,
                &mut cycles,
            );
        }

        // Skill concepts and their capabilities.
        let mut capabilities = BTreeMap::new();
        for (name, anc) in ix.ancestors.iter() {
            if name != ROBOT_SKILL && anc.contains(ROBOT_SKILL) && !anc.contains(ROBOT) {
                let def = &model.concepts[name];
                match def
                    .capability
                    .clone()
                    .or_else(|| builtin::derived_capability(name))
                {
                    Some(cap) => {
                        capabilities.insert(name.clone(), cap);
                    }
                    None => problems.push(Problem::new(
                        c,
                        name,
                        "",
                        "a skill concept needs `capability:` (or a name ending in `Skill`)",
                    )),
                }
            }
        }

        ix.capabilities = Arc::new(capabilities);

        // Declarations and overrides per concept.
        let mut overrides = HashMap::new();
        for (name, def) in model.concepts.iter() {
            let anc = ix.ancestors[name].clone();
            if def.capability.is_some() && !ix.capabilities.contains_key(name) {
                problems.push(Problem::new(
                    c,
                    name,
                    "capability",
                    "only sub-concepts of RobotSkill have a capability",
                ));
            }
            for (p, decl) in &def.properties {
                let path = format!("properties.{p}");
                if let Some(msg) = name_problem(p) {
                    problems.push(Problem::new(c, name, &path, msg));
                }
                if let Some(msg) = type_error(decl, &decl.default) {
                    problems.push(Problem::new(c, name, &path, format!("default {msg}")));
                }
                if let Some(k) = &decl.concept {
                    if !model.concepts.contains_key(k) {
                        problems.push(Problem::new(
                            c,
                            name,
                            &path,
                            format!("unknown concept `{k}` in type"),
                        ));
                    }
                }
            }
            let slots = ix.slots(model, &anc);
            let mut targets = Vec::new();
            for (key, value) in &def.overrides {
                let path = format!("override.{key}");
                match ix.lookup(&slots, &anc, key) {
                    Ok(Some((slot, decl))) => {
                        if let Some(msg) = type_error(decl, value) {
                            problems.push(Problem::new(c, name, &path, msg));
                        }
                        targets.push((slot.clone(), value.clone()));
                    }
                    Ok(None) => problems.push(Problem::new(
                        c,
                        name,
                        &path,
                        format!(
                            "override of `{key}`, but no parent declares a property of that name"
                        ),
                    )),
                    Err(msg) => problems.push(Problem::new(c, name, &path, msg)),
                }
            }
            overrides.insert(name.clone(), targets);
        }
        ix.overrides = Arc::new(overrides);
        let mut seen_conflicts = HashSet::new();
        for (name, anc) in ix.ancestors.iter() {
            for (slot, msg) in ix.concept_values(model, anc).1 {
                if seen_conflicts.insert((slot.clone(), msg.clone())) {
                    problems.push(Problem::new(c, name, format!("override.{}", slot.1), msg));
                }
            }
        }
        for (name, def) in model.concepts.iter() {
            if !def.fit.is_empty() && !ix.isa_concept(name, builtin::INTERFACE) {
                problems.push(Problem::new(
                    c,
                    name,
                    "fit",
                    "only sub-concepts of Interface have fit rules",
                ));
            }
            for rule in &def.fit {
                for side in [&rule.left, &rule.right] {
                    if let Err(msg) = ix.check_fit_property(model, name, side) {
                        problems.push(Problem::new(c, name, "fit", msg));
                    }
                }
            }
        }
        ix.concept_conflicts = Arc::new(seen_conflicts);
    }

    /// Resolves one instance alone: its concepts, property values and types.
    fn resolve_instance(
        &self,
        model: &Model,
        id: &str,
        def: &InstanceDef,
        cache: &mut HashMap<BTreeSet<String>, Resolved>,
        seen_conflicts: &mut HashSet<(SlotId, String)>,
        problems: &mut Vec<Problem>,
    ) -> InstanceData {
        let i = EntityKind::Instance;
        if let Some(p) = name_problem(id) {
            problems.push(Problem::new(i, id, "", p));
        }
        if def.concepts.is_empty() {
            problems.push(Problem::new(
                i,
                id,
                "concepts",
                "an instance needs at least one concept",
            ));
        }
        let mut anc = BTreeSet::new();
        for k in &def.concepts {
            match self.ancestors.get(k) {
                Some(a) => anc.extend(a.iter().cloned()),
                None => problems.push(Problem::new(
                    i,
                    id,
                    format!("concepts.{k}"),
                    format!("unknown concept `{k}`"),
                )),
            }
        }
        let (mut props, conflicts, slot_keys) = {
            let (p, c, k) = cache.entry(anc.clone()).or_insert_with(|| {
                let (props, conflicts) = self.concept_values(model, &anc);
                let keys: Vec<(SlotId, ())> = props
                    .iter()
                    .map(|p| {
                        (
                            (p.declared_by.clone().unwrap_or_default(), p.name.clone()),
                            (),
                        )
                    })
                    .collect();
                (props, conflicts, Arc::new(keys))
            });
            (p.clone(), std::mem::take(c), k.clone())
        };
        for (slot, msg) in conflicts {
            if seen_conflicts.insert((slot.clone(), msg.clone())) {
                problems.push(Problem::new(i, id, format!("properties.{}", slot.1), msg));
            }
        }
        for (key, value) in &def.properties {
            let path = format!("properties.{key}");
            match self.lookup(&slot_keys, &anc, key) {
                Ok(Some((slot, ()))) => {
                    let p = props
                        .iter_mut()
                        .find(|p| p.declared_by.as_deref() == Some(&slot.0) && p.name == slot.1)
                        .expect("slot comes from props");
                    p.value = value.clone();
                    p.value_from = ValueOrigin::Instance;
                }
                Ok(None) => {
                    if let Some(msg) = name_problem(key) {
                        problems.push(Problem::new(i, id, &path, msg));
                    }
                    props.push(ResolvedProperty {
                        name: key.clone(),
                        declared_by: None,
                        value_from: ValueOrigin::Instance,
                        value: value.clone(),
                        value_type: ValueType::Any,
                    });
                }
                Err(msg) => problems.push(Problem::new(i, id, &path, msg)),
            }
        }
        sort_props(&mut props);
        for (lang, list) in &def.labels {
            if list.is_empty() || list.iter().any(|l| l.trim().is_empty()) {
                problems.push(Problem::new(
                    i,
                    id,
                    format!("labels.{lang}"),
                    "labels must be non-empty texts",
                ));
            }
        }
        let mut refs = Vec::new();
        for p in &props {
            let Some(decl) = self.decl(model, p) else {
                continue;
            };
            if let Some(msg) = type_error(decl, &p.value) {
                problems.push(Problem::new(i, id, format!("properties.{}", p.name), msg));
                continue;
            }
            let targets: Vec<&Value> = match (decl.value_type, &p.value) {
                (ValueType::Ref, v) => vec![v],
                (ValueType::List, Value::Array(items)) if decl.items == Some(ValueType::Ref) => {
                    items.iter().collect()
                }
                _ => vec![],
            };
            for t in targets.into_iter().filter_map(Value::as_str) {
                refs.push((p.name.clone(), t.to_string(), decl.concept.clone()));
            }
        }
        InstanceData {
            ancestors: anc,
            properties: props,
            refs,
        }
    }

    /// Instances, members, references and skills. With `prev`, instances not in
    /// `touched` keep their resolved data; everything across instances is
    /// checked again (references, skill locations, skillsets).
    fn build_abox(
        &mut self,
        model: &Model,
        problems: &mut Vec<Problem>,
        prev: Option<(&Index, &HashSet<String>)>,
    ) {
        let c = EntityKind::Concept;
        let i = EntityKind::Instance;
        let mut seen_conflicts = (*self.concept_conflicts).clone();
        let mut cache = HashMap::new();
        for (id, def) in &model.instances {
            let reused = prev.and_then(|(p, touched)| {
                if touched.contains(id) {
                    None
                } else {
                    p.instances.get(id).cloned()
                }
            });
            let data = match reused {
                Some(d) => d,
                None => Arc::new(self.resolve_instance(
                    model,
                    id,
                    def,
                    &mut cache,
                    &mut seen_conflicts,
                    problems,
                )),
            };
            for k in &data.ancestors {
                self.members
                    .entry(k.clone())
                    .or_default()
                    .insert(id.clone());
            }
            self.instances.insert(id.clone(), data);
        }
        let ix = &*self;

        // References (need all instances).
        for (id, data) in &ix.instances {
            for (name, target, concept) in &data.refs {
                let path = format!("properties.{name}");
                match ix.instances.get(target) {
                    None => problems.push(
                        Problem::new(i, id, &path, format!("`{target}` is not an instance"))
                            .caused_by(target),
                    ),
                    Some(t) => {
                        if let Some(k) = concept {
                            if !t.ancestors.contains(k) {
                                problems.push(
                                    Problem::new(i, id, &path, format!("`{target}` is not a {k}"))
                                        .caused_by(target),
                                );
                            }
                        }
                    }
                }
            }
        }

        // Skills.
        let empty = BTreeSet::new();
        let locations = ix.members.get(LOCATION).unwrap_or(&empty);
        for (name, def) in model.concepts.iter().filter(|(_, d)| !d.skills.is_empty()) {
            check_skill_specs(ix, c, name, &def.skills, &ix.ancestors[name], problems);
        }
        let mut skillsets = HashMap::new();
        for (id, def) in &model.instances {
            let anc = &ix.instances[id].ancestors;
            check_skill_specs(ix, i, id, &def.skills, anc, problems);
            if !anc.contains(ROBOT) {
                continue;
            }
            let mut set = SkillSet::new();
            for (skill_concept, cap) in ix.capabilities.iter() {
                if !anc.contains(skill_concept) {
                    continue;
                }
                let specs: Vec<&LocationSpec> = match def.skills.get(cap) {
                    Some(s) => vec![s],
                    None => {
                        let declarers: Vec<&String> = anc
                            .iter()
                            .filter(|k| model.concepts[*k].skills.contains_key(cap))
                            .collect();
                        declarers
                            .iter()
                            .filter(|x| !declarers.iter().any(|y| y != *x && ix.isa_concept(y, x)))
                            .map(|x| &model.concepts[*x].skills[cap])
                            .collect()
                    }
                };
                let mut locs = BTreeSet::new();
                if specs.is_empty() {
                    let here = ix
                        .value_of(id, builtin::LOCATION_PROPERTY)
                        .and_then(Value::as_str);
                    match here.filter(|h| locations.contains(*h)) {
                        Some(h) => {
                            locs.insert(h.to_string());
                        }
                        None => problems.push(Problem::new(
                            i,
                            id,
                            format!("skills.{cap}"),
                            format!(
                                "no locations for skill `{cap}`: declare `skills: {{{cap}: ...}}` here or on a concept, or give the robot a Location as `location`"
                            ),
                        )),
                    }
                }
                for spec in specs {
                    locs.extend(ix.expand(spec, locations));
                }
                set.add(cap.clone(), locs);
            }
            skillsets.insert(id.clone(), set);
        }
        self.skillsets = skillsets;
    }

    /// The value of a property of an instance by plain name: the instance's
    /// own property, else the most specific declaration; `None` if ambiguous.
    pub fn value_of(&self, id: &str, name: &str) -> Option<&Value> {
        let cands: Vec<&ResolvedProperty> = self
            .instance_properties(id)?
            .iter()
            .filter(|p| p.name == name)
            .collect();
        if let Some(own) = cands.iter().find(|p| p.declared_by.is_none()) {
            return Some(&own.value);
        }
        let specific: Vec<&&ResolvedProperty> = cands
            .iter()
            .filter(|c| {
                !cands
                    .iter()
                    .any(|d| match (&d.declared_by, &c.declared_by) {
                        (Some(dd), Some(cd)) => dd != cd && self.isa_concept(dd, cd),
                        _ => false,
                    })
            })
            .collect();
        match specific.as_slice() {
            [one] => Some(&one.value),
            _ => None,
        }
    }

    /// Location ids of a spec: all locations, or the listed locations and zones.
    fn expand(&self, spec: &LocationSpec, locations: &BTreeSet<String>) -> BTreeSet<String> {
        match spec {
            LocationSpec::All => locations.clone(),
            LocationSpec::Only(list) => {
                let mut out = BTreeSet::new();
                for l in list {
                    if locations.contains(l) {
                        out.insert(l.clone());
                    } else if self.instance_ancestors(l).is_some_and(|a| a.contains(ZONE)) {
                        if let Some(Value::Array(items)) = self.value_of(l, ZONE_LOCATIONS) {
                            out.extend(items.iter().filter_map(Value::as_str).map(str::to_string));
                        }
                    }
                }
                out
            }
        }
    }

    fn check_fit_property(&self, model: &Model, interface: &str, key: &str) -> Result<(), String> {
        let (owner, _) = match key.split_once('.') {
            Some((q, n)) => (builtin::canonical(q).to_string(), n),
            None => (interface.to_string(), key),
        };
        let Some(anc) = self.ancestors.get(&owner) else {
            return Err(format!("fit rule names unknown concept `{owner}`"));
        };
        let slots = self.slots(model, anc);
        match self.lookup(&slots, anc, key) {
            Ok(Some(_)) => Ok(()),
            Ok(None) => Err(format!(
                "fit rule names `{key}`, which `{owner}` does not have"
            )),
            Err(e) => Err(format!("fit rule `{key}`: {e}")),
        }
    }
}

fn sort_props(props: &mut [ResolvedProperty]) {
    props.sort_by(|a, b| (&a.name, &a.declared_by).cmp(&(&b.name, &b.declared_by)));
}

/// Depth-first ancestor sets; a back edge is reported once per cycle and ignored.
fn ancestors_of(
    model: &Model,
    name: &str,
    stack: &mut Vec<String>,
    memo: &mut HashMap<String, BTreeSet<String>>,
    problems: &mut Vec<Problem>,
    cycles: &mut HashSet<BTreeSet<String>>,
) -> BTreeSet<String> {
    if let Some(a) = memo.get(name) {
        return a.clone();
    }
    stack.push(name.to_string());
    let mut out = BTreeSet::from([name.to_string()]);
    if let Some(def) = model.concepts.get(name) {
        for p in &def.parents {
            if !model.concepts.contains_key(p) {
                continue;
            }
            if let Some(pos) = stack.iter().position(|s| s == p) {
                let members: BTreeSet<String> = stack[pos..].iter().cloned().collect();
                if cycles.insert(members) {
                    let mut path: Vec<&str> = stack[pos..].iter().map(String::as_str).collect();
                    path.push(p);
                    problems.push(Problem::new(
                        EntityKind::Concept,
                        name,
                        format!("parents.{p}"),
                        format!("inheritance cycle: {}", path.join(" → ")),
                    ));
                }
                continue;
            }
            out.extend(ancestors_of(model, p, stack, memo, problems, cycles));
        }
    }
    stack.pop();
    // Inside a cycle the set depends on the entry point; only memoise outside one.
    if !stack.iter().any(|s| out.contains(s) && s != name) {
        memo.insert(name.to_string(), out.clone());
    }
    out
}

fn check_skill_specs(
    ix: &Index,
    kind: EntityKind,
    name: &str,
    skills: &BTreeMap<String, LocationSpec>,
    anc: &BTreeSet<String>,
    problems: &mut Vec<Problem>,
) {
    for (cap, spec) in skills {
        let path = format!("skills.{cap}");
        let has = ix
            .capabilities
            .iter()
            .any(|(k, c)| c == cap && anc.contains(k));
        if !ix.capabilities.values().any(|c| c == cap) {
            problems.push(Problem::new(
                kind,
                name,
                &path,
                format!("unknown skill `{cap}`"),
            ));
        } else if !has {
            problems.push(Problem::new(
                kind,
                name,
                &path,
                format!("locations for `{cap}`, but `{name}` does not inherit a skill concept with that capability"),
            ));
        }
        if let LocationSpec::Only(list) = spec {
            for l in list {
                let ok = ix
                    .instance_ancestors(l)
                    .is_some_and(|a| a.contains(LOCATION) || a.contains(ZONE));
                if !ok {
                    problems.push(
                        Problem::new(
                            kind,
                            name,
                            format!("{path}.{l}"),
                            format!("unknown location `{l}`"),
                        )
                        .caused_by(l),
                    );
                }
            }
        }
    }
}
