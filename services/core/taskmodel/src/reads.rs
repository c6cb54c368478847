//! What a simulation asked the KB, so that its result can be reused after the KB changed.
//!
//! A simulation is a function of the task, its arguments and bindings, and the answers the KB
//! gave it. So a simulation stays right for a newer KB as long as every question it asked
//! still gets the same answer ([`Reads::still_hold`]) — a robot that drove somewhere, or any
//! other object that moved, does not undo the simulation of a task that never asked about
//! them. Asking the same questions again is a few lookups; simulating again is a few hundred
//! interpreter steps per execution path.

use crate::kb::KbView;
use serde_json::Value;
use std::cell::RefCell;
use std::collections::BTreeMap;

/// One question to a [`KbView`].
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Query {
    ConceptExists(String),
    InstanceExists(String),
    Isa(String, String),
    Property(String, String),
    InstancesOf(String),
    Label(String, String),
    Distance(String, String),
    Fits(String, String),
}

/// Its answer.
#[derive(Clone, Debug, PartialEq)]
enum Answer {
    Yes(bool),
    Value(Option<Value>),
    Ids(Vec<String>),
    Text(Option<String>),
    Number(Option<f64>),
    Maybe(Option<bool>),
}

fn ask(kb: &dyn KbView, q: &Query) -> Answer {
    match q {
        Query::ConceptExists(c) => Answer::Yes(kb.concept_exists(c)),
        Query::InstanceExists(i) => Answer::Yes(kb.instance_exists(i)),
        Query::Isa(i, c) => Answer::Yes(kb.isa(i, c)),
        Query::Property(i, p) => Answer::Value(kb.property(i, p)),
        Query::InstancesOf(c) => Answer::Ids(kb.instances_of(c)),
        Query::Label(i, l) => Answer::Text(kb.label(i, l)),
        Query::Distance(a, b) => Answer::Number(kb.distance(a, b)),
        Query::Fits(a, b) => Answer::Maybe(kb.fits(a, b)),
    }
}

/// The questions a simulation asked, each with the answer it got.
#[derive(Clone, Debug, Default)]
pub struct Reads(BTreeMap<Query, Answer>);

impl Reads {
    /// Whether `kb` still gives every recorded answer.
    pub fn still_hold(&self, kb: &dyn KbView) -> bool {
        self.0.iter().all(|(q, a)| ask(kb, q) == *a)
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// A [`KbView`] that records every question and its answer (and answers a repeated question
/// from the record).
pub struct Recording<'a> {
    inner: &'a dyn KbView,
    reads: RefCell<Reads>,
}

impl<'a> Recording<'a> {
    pub fn new(inner: &'a dyn KbView) -> Self {
        Recording {
            inner,
            reads: RefCell::new(Reads::default()),
        }
    }

    pub fn into_reads(self) -> Reads {
        self.reads.into_inner()
    }

    fn answer(&self, q: Query) -> Answer {
        if let Some(a) = self.reads.borrow().0.get(&q) {
            return a.clone();
        }
        let a = ask(self.inner, &q);
        self.reads.borrow_mut().0.insert(q, a.clone());
        a
    }
}

impl KbView for Recording<'_> {
    fn concept_exists(&self, concept: &str) -> bool {
        matches!(
            self.answer(Query::ConceptExists(concept.into())),
            Answer::Yes(true)
        )
    }
    fn instance_exists(&self, id: &str) -> bool {
        matches!(
            self.answer(Query::InstanceExists(id.into())),
            Answer::Yes(true)
        )
    }
    fn isa(&self, id: &str, concept: &str) -> bool {
        matches!(
            self.answer(Query::Isa(id.into(), concept.into())),
            Answer::Yes(true)
        )
    }
    fn property(&self, id: &str, path: &str) -> Option<Value> {
        match self.answer(Query::Property(id.into(), path.into())) {
            Answer::Value(v) => v,
            _ => None,
        }
    }
    fn instances_of(&self, concept: &str) -> Vec<String> {
        match self.answer(Query::InstancesOf(concept.into())) {
            Answer::Ids(v) => v,
            _ => Vec::new(),
        }
    }
    fn label(&self, id: &str, lang: &str) -> Option<String> {
        match self.answer(Query::Label(id.into(), lang.into())) {
            Answer::Text(t) => t,
            _ => None,
        }
    }
    fn distance(&self, from: &str, to: &str) -> Option<f64> {
        match self.answer(Query::Distance(from.into(), to.into())) {
            Answer::Number(d) => d,
            _ => None,
        }
    }
    fn fits(&self, a: &str, b: &str) -> Option<bool> {
        match self.answer(Query::Fits(a.into(), b.into())) {
            Answer::Maybe(f) => f,
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kb::tests::Tiny;
    use crate::kb::{KbWorld, Overlay};
    use crate::Effect;
    use serde_json::json;

    fn moved<'a>(base: &'a Tiny, id: &str) -> Overlay<'a> {
        let mut o = Overlay::new(base);
        o.apply(&Effect::SetProperty {
            instance: id.into(),
            property: "location".into(),
            value: json!("far"),
        })
        .unwrap();
        o
    }

    #[test]
    fn reads_hold_until_an_answer_they_got_changes() {
        let base = Tiny;
        let rec = Recording::new(&base);
        assert_eq!(rec.property("box", "location"), Some(json!("shelf")));
        assert!(rec.isa("box", "Thing"));
        assert_eq!(rec.property("box", "location"), Some(json!("shelf")));
        let reads = rec.into_reads();
        assert_eq!(reads.len(), 2, "a repeated question is recorded once");
        assert!(reads.still_hold(&base));
        // The robot driving off changes nothing that was asked; the box moving does.
        assert!(reads.still_hold(&moved(&base, "bot")));
        assert!(!reads.still_hold(&moved(&base, "box")));
    }
}
