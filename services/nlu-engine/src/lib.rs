//! skillmesh-nlu-engine: an embedded NLU (intent classification + entity extraction) for
//! English and German, trained from sentences generated out of task templates and knowledge
//! base values (thesis §5.1), with exports for Rasa, Cerence Mix and JSGF speech grammars.

pub mod builtin;
pub mod classifier;
pub mod gazetteer;
pub mod eval;
pub mod export;
pub mod generate;
pub mod lang;
pub mod model;
pub mod rng;
pub mod roles;
pub mod spec;
pub mod template;
pub mod text;

pub use lang::Lang;
pub use spec::{CorpusSpec, EntityValue, IntentSpec, SlotSpec, SpecError};
pub use model::{Entity, IntentScore, Model, Parse, TrainOptions, TrainStats};
pub use eval::{eval, EvalCase, EvalReport};
