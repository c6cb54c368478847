//! The recognizer: one long-lived decoder, the NLU's grammar (whole, or narrowed to an awaited
//! parameter) and the rejection score.
//!
//! Rejection: a grammar decoder always finds *some* sentence of the grammar, so its own score
//! says little. We decode the same audio a second time with a free phone loop (no grammar) and
//! compare: speech the grammar covers scores nearly as well under the grammar as under the free
//! loop; off-command speech ("what time is it") scores much worse, because the grammar forces
//! wrong phones on it. The per-frame log-likelihood gap is mapped to a confidence in 0..1 by a
//! logistic curve whose midpoint is the calibrated threshold (`Calibration`).

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::time::Instant;

use crate::grammar::Jsgf;
use crate::pron::{self, Entry, Lexicon};
use crate::sphinx::{Decoder, ModelPaths, PHONE_SEARCH};
use crate::wav::Audio;
use crate::VoiceError;

/// Search name of the whole command grammar.
pub const COMMAND_SEARCH: &str = "command";

/// Where the gap between grammar and free phone loop (natural log per 10 ms frame) is judged.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Calibration {
    /// Gap at which confidence is 0.5; below it the utterance is rejected.
    pub threshold: f64,
    /// Width of the logistic curve (gap units for confidence 0.27 → 0.73).
    pub scale: f64,
}

impl Default for Calibration {
    /// Measured with `skillmesh bench voice` on espeak-ng and flite clips of the MRK4.0 grammar
    /// against off-command sentences (see the README's voice figures).
    fn default() -> Self {
        Calibration {
            threshold: -0.9,
            scale: 0.15,
        }
    }
}

impl Calibration {
    pub fn confidence(&self, gap: f64) -> f64 {
        1.0 / (1.0 + (-(gap - self.threshold) / self.scale).exp())
    }
}

/// What to listen for.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Listen {
    /// Any command of the grammar.
    Command,
    /// Only the values of one awaited parameter (plus yes/no/cancel).
    Parameter(String),
}

/// One recognized utterance.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Recognition {
    /// Best grammar sentence (empty when nothing was found).
    pub text: String,
    /// 0..1; `accepted` is `confidence >= 0.5`.
    pub confidence: f64,
    pub accepted: bool,
    /// Grammar minus free-phone-loop log-likelihood per frame.
    pub gap: f64,
    /// Which grammar: `command` or `parameter:NAME`.
    pub search: String,
    pub frames: i32,
    /// Decoding time, both passes.
    pub decode_ms: f64,
}

/// A decoder with the current grammar loaded.
pub struct Recognizer {
    decoder: Decoder,
    lexicon: Lexicon,
    grammar: Option<Jsgf>,
    entries: BTreeMap<String, Entry>,
    narrowed: HashMap<String, bool>,
    dict_path: PathBuf,
    pub calibration: Calibration,
}

fn temp_dict_path() -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "skillmesh-voice-{}-{}.dict",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ))
}

fn write_dict(path: &PathBuf, text: &str) -> Result<(), VoiceError> {
    std::fs::write(path, text).map_err(|e| {
        VoiceError::Engine(format!("cannot write dictionary {}: {e}", path.display()))
    })
}

impl Recognizer {
    /// Loads the model once (about half a second); a grammar comes with [`Self::set_grammar`].
    pub fn new(model: &ModelPaths) -> Result<Recognizer, VoiceError> {
        model.check()?;
        let lexicon = Lexicon::load(&model.dict)?;
        let dict_path = temp_dict_path();
        write_dict(&dict_path, "yes Y EH S\n")?;
        let decoder = Decoder::new(model, &dict_path)?;
        Ok(Recognizer {
            decoder,
            lexicon,
            grammar: None,
            entries: BTreeMap::new(),
            narrowed: HashMap::new(),
            dict_path,
            calibration: Calibration::default(),
        })
    }

    /// Loads a new grammar (the NLU's JSGF export): generates the dictionary for its words and
    /// compiles the command search. Narrowed searches are compiled on first use.
    pub fn set_grammar(&mut self, jsgf: &str) -> Result<(), VoiceError> {
        let g = Jsgf::parse(jsgf)?;
        let entries = pron::dictionary(&g.vocabulary(), &self.lexicon)?;
        write_dict(&self.dict_path, &pron::dictionary_text(&entries))?;
        self.decoder.load_dict(&self.dict_path)?;
        self.decoder.set_jsgf(COMMAND_SEARCH, &g.to_text())?;
        self.entries = entries;
        self.narrowed.clear();
        self.grammar = Some(g);
        Ok(())
    }

    /// The generated pronunciations of the current grammar (for `--explain` and tests).
    pub fn entries(&self) -> &BTreeMap<String, Entry> {
        &self.entries
    }

    /// The generated dictionary text (CMU format).
    pub fn dictionary_text(&self) -> String {
        pron::dictionary_text(&self.entries)
    }

    pub fn has_grammar(&self) -> bool {
        self.grammar.is_some()
    }

    /// The search for `listen`, compiling a narrowed one on demand; falls back to the whole
    /// grammar when no rule holds the parameter (the answer may still be a command).
    fn search_for(&mut self, listen: &Listen) -> Result<String, VoiceError> {
        let Some(g) = &self.grammar else {
            return Err(VoiceError::Grammar(
                "no grammar loaded yet (the NLU's JSGF export did not arrive)".into(),
            ));
        };
        match listen {
            Listen::Command => Ok(COMMAND_SEARCH.to_string()),
            Listen::Parameter(p) => {
                let name = format!("parameter:{p}");
                match self.narrowed.get(p) {
                    Some(true) => return Ok(name),
                    Some(false) => return Ok(COMMAND_SEARCH.to_string()),
                    None => {}
                }
                match g.narrowed(p) {
                    Some(text) => {
                        self.decoder.set_jsgf(&name, &text)?;
                        self.narrowed.insert(p.clone(), true);
                        Ok(name)
                    }
                    None => {
                        self.narrowed.insert(p.clone(), false);
                        Ok(COMMAND_SEARCH.to_string())
                    }
                }
            }
        }
    }

    /// Recognizes one utterance of 16 kHz audio.
    pub fn recognize(&mut self, audio: &Audio, listen: &Listen) -> Result<Recognition, VoiceError> {
        if audio.rate != crate::wav::MODEL_RATE {
            return Err(VoiceError::Audio(format!(
                "audio at {} Hz, the model needs {} Hz (use wav::for_model)",
                audio.rate,
                crate::wav::MODEL_RATE
            )));
        }
        let search = self.search_for(listen)?;
        let t0 = Instant::now();
        let g = self.decoder.decode(&search, &audio.samples)?;
        let free = self.decoder.decode(PHONE_SEARCH, &audio.samples)?;
        let decode_ms = t0.elapsed().as_secs_f64() * 1000.0;
        let frames = g.frames.max(1);
        let text = g.text.trim().to_string();
        let gap = if text.is_empty() {
            f64::NEG_INFINITY
        } else {
            (self.decoder.ln(g.score) - self.decoder.ln(free.score)) / frames as f64
        };
        let confidence = if gap.is_finite() {
            self.calibration.confidence(gap)
        } else {
            0.0
        };
        Ok(Recognition {
            text,
            confidence,
            accepted: confidence >= 0.5,
            gap,
            search,
            frames,
            decode_ms,
        })
    }
}

impl Drop for Recognizer {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.dict_path);
    }
}
