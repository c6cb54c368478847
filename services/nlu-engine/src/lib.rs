//! skillmesh-nlu-engine: an embedded NLU (intent classification + entity extraction) for
//! English and German, trained from sentences generated out of task templates and knowledge
//! base values (thesis §5.1), with exports for Rasa, Cerence Mix and JSGF speech grammars.

pub mod builtin;
pub mod gazetteer;
pub mod generate;
pub mod lang;
pub mod rng;
pub mod spec;
pub mod template;
pub mod text;

pub use lang::Lang;
pub use spec::{CorpusSpec, EntityValue, IntentSpec, SlotSpec, SpecError};
