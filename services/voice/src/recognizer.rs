//! The recognizer: one long-lived decoder, the NLU's grammar (whole, or narrowed to an awaited
//! parameter) and the rejection of off-command speech.
//!
//! Rejection: a grammar decoder always finds *some* sentence of the grammar. So each grammar
//! network gets a rival branch, a free loop of one-phone "words" with a penalty per phone
//! (the garbage model). Speech the grammar covers is explained better by a grammar sentence;
//! off-command speech ("what time is it") is explained better by the phone loop, and is
//! rejected. The penalty is the calibrated knob ([`Calibration`]); `skillmesh bench voice`
//! measures acceptance of commands and rejection of off-command clips for it. The confidence
//! is the posterior of the winning grammar sentence in the decoder's word lattice (where the
//! garbage branch competes), so near-misses get low values.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::time::Instant;

use crate::fsg::Network;
use crate::grammar::Jsgf;
use crate::pron::{self, Entry, Lexicon};
use crate::sphinx::{Decoder, ModelPaths};
use crate::wav::Audio;
use crate::VoiceError;

/// Search name of the whole command grammar.
pub const COMMAND_SEARCH: &str = "command";

/// The acoustic model's context-independent phones; each becomes a one-phone word `ph_xx` of
/// the phone loop.
pub const PHONES: [&str; 39] = [
    "AA", "AE", "AH", "AO", "AW", "AY", "B", "CH", "D", "DH", "EH", "ER", "EY", "F", "G", "HH",
    "IH", "IY", "JH", "K", "L", "M", "N", "NG", "OW", "OY", "P", "R", "S", "SH", "T", "TH", "UH",
    "UW", "V", "W", "Y", "Z", "ZH",
];

fn phone_word(p: &str) -> String {
    format!("ph_{}", p.to_lowercase())
}

/// Adds the garbage branch to a network: from its start, one or more phone words, each with
/// probability `exp(penalty)`, to its end.
pub fn with_garbage(mut net: Network, penalty: f64) -> Network {
    let a = net.states;
    let b = a + 1;
    net.states += 2;
    net.arcs.push((net.start, a, None));
    for p in PHONES {
        net.weighted.push((a, b, phone_word(p), penalty.exp()));
    }
    net.arcs.push((b, a, None));
    net.arcs.push((b, net.end, None));
    net
}

/// Is this hypothesis word from the garbage branch?
pub fn is_garbage(word: &str) -> bool {
    word.starts_with("ph_")
}

/// The rejection knobs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Calibration {
    /// Natural-log penalty per phone of the garbage loop (more negative: fewer rejections).
    pub garbage_phone_log_penalty: f64,
    /// Least posterior of an accepted grammar sentence.
    pub min_confidence: f64,
}

impl Default for Calibration {
    /// Chosen with `skillmesh bench voice` on espeak-ng and flite clips of the MRK4.0 grammar
    /// against off-command sentences (the README has the figures).
    fn default() -> Self {
        Calibration {
            garbage_phone_log_penalty: -8.0,
            min_confidence: 0.5,
        }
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
    /// Posterior of `text` in the lattice, 0..1 (0 when rejected).
    pub confidence: f64,
    /// A grammar sentence won against the garbage loop with enough confidence.
    pub accepted: bool,
    /// Phones the garbage loop took (> 0: off-command speech, `text` is empty).
    pub garbage_phones: usize,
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
        let mut dict = pron::dictionary_text(&entries);
        for p in PHONES {
            dict.push_str(&format!("{} {p}\n", phone_word(p)));
        }
        write_dict(&self.dict_path, &dict)?;
        self.decoder.load_dict(&self.dict_path)?;
        let net = with_garbage(crate::fsg::compile(&g)?, self.calibration.garbage_phone_log_penalty);
        self.decoder.set_fsg(COMMAND_SEARCH, &net.to_fsg(COMMAND_SEARCH), &self.fsg_path())?;
        self.entries = entries;
        self.narrowed.clear();
        self.grammar = Some(g);
        Ok(())
    }

    fn fsg_path(&self) -> PathBuf {
        self.dict_path.with_extension("fsg")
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
                        let net = with_garbage(
                            crate::fsg::compile(&Jsgf::parse(&text)?)?,
                            self.calibration.garbage_phone_log_penalty,
                        );
                        let scratch = self.fsg_path();
                        self.decoder.set_fsg(&name, &net.to_fsg("answer"), &scratch)?;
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
        let h = self.decoder.decode(&search, &audio.samples)?;
        let decode_ms = t0.elapsed().as_secs_f64() * 1000.0;
        if std::env::var_os("SKILLMESH_VOICE_DEBUG").is_some() {
            eprintln!("{h:?}");
        }
        let words: Vec<&str> = h.text.split_whitespace().collect();
        let garbage = words.iter().filter(|w| is_garbage(w)).count();
        let text = if garbage > 0 { String::new() } else { words.join(" ") };
        let confidence = if text.is_empty() { 0.0 } else { h.log_posterior.exp() };
        let frames = h.frames;
        let accepted = !text.is_empty() && confidence >= self.calibration.min_confidence;
        Ok(Recognition {
            text,
            confidence,
            accepted,
            garbage_phones: garbage,
            search,
            frames,
            decode_ms,
        })
    }
}

impl Drop for Recognizer {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.dict_path);
        let _ = std::fs::remove_file(self.fsg_path());
    }
}
