//! skillmesh-nlu: an embedded NLU (intent classification + entity extraction) for
//! English and German, trained from sentences generated out of task templates and knowledge
//! base values (thesis §5.1), with exports for Rasa, Cerence Mix and JSGF speech grammars.
//!
//! Pipeline: [`CorpusSpec`] (intents, templates per language, slots with values) →
//! [`generate`](generate::generate) annotated sentences → [`Model::train`]: a fuzzy gazetteer
//! finds entity mentions, mentions are masked by entity-type placeholders, a logistic-regression
//! classifier over word/bigram/char-n-gram features picks the intent (softmax temperature fitted
//! on held-out templates), and a per-intent context model assigns mentions to slots.
//!
//! Conventions the dialogue relies on:
//! - offsets in [`Entity`] are **character** offsets into the original text, end exclusive;
//! - built-in intents: `affirm`, `deny`, `cancel` (dialogue answers) and `none` (out of domain);
//! - deictic references are tagged, not resolved: value `@it` ("it", "that one", "es", "ihn",
//!   "sie") = the object last interacted with, `@workpiece` ("my current workpiece",
//!   "das Werkstück") = the worker's current workpiece; only slots with `references: true`
//!   take them; the dialogue grounds them from its discourse memory (thesis §5.2.5);
//! - numbers have entity type `number` and a decimal value ("zwei" → "2");
//! - an entity that fits no free slot of the parsed intent is reported with `slot: None`.

pub mod baseline;
pub mod builtin;
pub mod classifier;
pub mod eval;
pub mod export;
pub mod gazetteer;
pub mod generate;
pub mod lang;
pub mod model;
pub mod offtask;
pub mod rng;
pub mod roles;
pub mod spec;
pub use skillmesh_proto::template;
pub mod text;

pub use baseline::{Baseline, BaselineParse};
pub use eval::{eval, evaluate, EvalCase, EvalReport, Prediction};
pub use lang::Lang;
pub use model::{Entity, IntentScore, Model, Parse, TrainOptions, TrainStats, UnknownMention};
pub use spec::{CorpusSpec, EntityValue, IntentSpec, SlotSpec, SpecError};
