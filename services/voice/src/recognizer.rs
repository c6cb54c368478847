//! The recognizer: one long-lived decoder, the NLU's grammar (whole, or narrowed to an awaited
//! parameter) and the rejection of off-command speech.
//!
//! Rejection: a grammar decoder always finds *some* sentence of the grammar. So every
//! utterance is decoded twice: with the grammar, and with a free loop of one-phone "words"
//! (the garbage model, which explains any speech about as well as speech can be explained).
//! Speech the grammar covers scores nearly as well with the grammar as with the phone loop;
//! off-command speech ("what time is it"), forced into a grammar sentence, scores much worse.
//! The score gap per 10 ms frame, through a logistic curve, is the confidence; below
//! [`Calibration::min_confidence`] the utterance is rejected. `skillmesh bench voice` measures
//! acceptance of commands and rejection of off-command clips for the calibration.
//!
//! Why two searches rather than the phone loop as a rival branch of the grammar network (an
//! earlier version): inside one search the loop won on whole commands whenever one word was
//! badly matched or the audio was noisy, and the decision was all or nothing. Two searches give
//! the grammar's best sentence always and a graded score to decide on.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::time::Instant;

use crate::fsg::Network;
use crate::grammar::Jsgf;
use crate::pron::{self, Entry, Lexicon};
use crate::sphinx::{Decoder, ModelPaths};
use crate::wav::Audio;
use crate::VoiceError;

/// Search name (and cache key) of the yes/no grammar.
const ANSWER_KEY: &str = "answer";

/// Search name of the whole command grammar.
pub const COMMAND_SEARCH: &str = "command";

/// Search name of the phone loop every utterance is also decoded with.
pub const GARBAGE_SEARCH: &str = "garbage";

/// The phone loop alone: any sequence of one or more phones.
pub fn phone_loop(penalty: f64) -> Network {
    with_garbage(
        Network {
            states: 2,
            start: 0,
            end: 1,
            ..Network::default()
        },
        penalty,
    )
}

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
    /// Natural-log penalty per phone of the garbage loop (more negative: the loop explains
    /// speech less well, so fewer rejections).
    pub garbage_phone_log_penalty: f64,
    /// Least confidence of an accepted grammar sentence.
    pub min_confidence: f64,
    /// Score gap per frame (grammar path minus phone-loop path, pocketsphinx units) at which
    /// the confidence of clean audio is 0.5, and the curve's width.
    pub fit_midpoint: f64,
    pub fit_width: f64,
    /// Below this signal-to-noise ratio (dB, [`crate::wav::snr_db`]) the midpoint moves down
    /// by `noise_shift_per_db` per dB: the phone loop explains noise better than any sentence
    /// does, so a noisy command lies further below the loop than a clean one.
    pub clean_snr_db: f64,
    pub noise_shift_per_db: f64,
}

impl Calibration {
    /// Confidence 0..1 of a score gap per frame in audio of `snr_db`.
    pub fn fit(&self, gap_per_frame: f64, snr_db: f64) -> f64 {
        let mid =
            self.fit_midpoint - self.noise_shift_per_db * (self.clean_snr_db - snr_db).max(0.0);
        1.0 / (1.0 + (-(gap_per_frame - mid) / self.fit_width).exp())
    }
}

impl Default for Calibration {
    /// Chosen with `skillmesh bench voice` on espeak-ng and flite clips of the MRK4.0 grammar
    /// against off-command sentences: clean commands lie at -13..+8 per frame, clean
    /// off-command clips at -27..-12; with 10 dB noise (estimated at 12-15 dB) commands at
    /// -22..+2, off-command clips at -27..-16. Clean speech is separated; noisy speech is
    /// not, and the noise shift trades noisy commands against noisy rejections.
    fn default() -> Self {
        Calibration {
            garbage_phone_log_penalty: 0.0,
            min_confidence: 0.5,
            fit_midpoint: -12.0,
            fit_width: 1.5,
            clean_snr_db: 30.0,
            noise_shift_per_db: 0.25,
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
    /// Only yes/no/cancel (the dialogue asked "Did you mean ...?").
    Answer,
}

/// One recognized utterance.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Recognition {
    /// Best grammar sentence (empty when nothing was found).
    pub text: String,
    /// How well the grammar explains the audio, 0..1 (see the module doc).
    pub confidence: f64,
    /// A grammar sentence won against the garbage loop with enough confidence.
    pub accepted: bool,
    /// Phones of the garbage loop's path when rejected (0 when accepted).
    pub garbage_phones: usize,
    /// Which grammar: `command` or `parameter:NAME`.
    pub search: String,
    pub frames: i32,
    /// Decoding time, both passes.
    pub decode_ms: f64,
}

/// A decoder with the current grammar loaded, and one with the phone loop.
pub struct Recognizer {
    decoder: Decoder,
    /// The phone loop's own decoder, so both searches run at once (on two threads): the
    /// utterance waits for the slower one only.
    garbage: Decoder,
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

fn phones_dict(dict: &std::path::Path) -> PathBuf {
    dict.with_extension("phones.dict")
}

fn write_dict(path: &PathBuf, text: &str) -> Result<(), VoiceError> {
    std::fs::write(path, text)
        .map_err(|e| VoiceError::Engine(format!("cannot write dictionary {}: {e}", path.display())))
}

impl Recognizer {
    /// Loads the model once (about half a second); a grammar comes with [`Self::set_grammar`].
    pub fn new(model: &ModelPaths) -> Result<Recognizer, VoiceError> {
        model.check()?;
        let lexicon = Lexicon::load(&model.dict)?;
        let dict_path = temp_dict_path();
        write_dict(&dict_path, "yes Y EH S\n")?;
        let decoder = Decoder::new(model, &dict_path)?;
        let phones: String = PHONES
            .iter()
            .map(|p| format!("{} {p}\n", phone_word(p)))
            .collect();
        write_dict(&phones_dict(&dict_path), &phones)?;
        let garbage = Decoder::new(model, &phones_dict(&dict_path))?;
        Ok(Recognizer {
            decoder,
            garbage,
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
        let g = Jsgf::parse(jsgf)?.with_manual_reports();
        let fresh = pron::dictionary(&g.vocabulary(), &self.lexicon)?;
        // The dictionary only grows: pocketsphinx re-initialises every existing search on a
        // dictionary change and crashes on a search whose words vanished.
        let mut entries = std::mem::take(&mut self.entries);
        entries.extend(fresh);
        let dict = pron::dictionary_text(&entries);
        write_dict(&self.dict_path, &dict)?;
        self.decoder.load_dict(&self.dict_path)?;
        let net = crate::fsg::compile(&g)?;
        self.decoder.set_fsg(
            COMMAND_SEARCH,
            &net.to_fsg(COMMAND_SEARCH),
            &self.fsg_path(),
        )?;
        // (pocketsphinx's own phone search, `-allphone`, decodes with triphones: 6 s per
        // utterance here; a loop of one-phone words is fast enough.)
        let garbage = phone_loop(self.calibration.garbage_phone_log_penalty);
        self.garbage.set_fsg(
            GARBAGE_SEARCH,
            &garbage.to_fsg(GARBAGE_SEARCH),
            &self.fsg_path(),
        )?;
        self.entries = entries;
        self.narrowed.clear();
        self.grammar = Some(g);
        Ok(())
    }

    fn fsg_path(&self) -> PathBuf {
        self.dict_path.with_extension("fsg")
    }

    /// The pronunciations of the current grammar's words, and of earlier grammars' words (the
    /// dictionary only grows).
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
            Listen::Answer => {
                if let Some(done) = self.narrowed.get(ANSWER_KEY) {
                    return Ok(if *done {
                        ANSWER_KEY.to_string()
                    } else {
                        COMMAND_SEARCH.to_string()
                    });
                }
                let Some(text) = g.answers() else {
                    self.narrowed.insert(ANSWER_KEY.to_string(), false);
                    return Ok(COMMAND_SEARCH.to_string());
                };
                let net = crate::fsg::compile(&Jsgf::parse(&text)?)?;
                let scratch = self.fsg_path();
                self.decoder
                    .set_fsg(ANSWER_KEY, &net.to_fsg("answer"), &scratch)?;
                self.narrowed.insert(ANSWER_KEY.to_string(), true);
                Ok(ANSWER_KEY.to_string())
            }
            Listen::Parameter(p) => {
                let name = format!("parameter:{p}");
                match self.narrowed.get(p) {
                    Some(true) => return Ok(name),
                    Some(false) => return Ok(COMMAND_SEARCH.to_string()),
                    None => {}
                }
                match g.narrowed(p) {
                    Some(text) => {
                        let net = crate::fsg::compile(&Jsgf::parse(&text)?)?;
                        let scratch = self.fsg_path();
                        self.decoder
                            .set_fsg(&name, &net.to_fsg("answer"), &scratch)?;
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
        let snr = crate::wav::snr_db(audio);
        // Whole-utterance first: its cepstral mean depends on this utterance only, so a short
        // "yes" after a long command is heard the same as on its own. When that search ends
        // outside the network (it happens on long utterances), decode again block-wise.
        let (decoder, garbage) = (&mut self.decoder, &mut self.garbage);
        let samples = &audio.samples;
        let (h, g) = std::thread::scope(|scope| {
            let loop_pass = scope.spawn(|| garbage.decode(GARBAGE_SEARCH, samples, true));
            let h = decoder.decode(&search, samples, true);
            let g = loop_pass.join().unwrap_or_else(|_| {
                Err(VoiceError::Engine("the phone-loop decoder panicked".into()))
            });
            (h, g)
        });
        let (mut h, mut g) = (h?, g?);
        if h.text.trim().is_empty() {
            h = self.decoder.decode(&search, samples, false)?;
            g = self.garbage.decode(GARBAGE_SEARCH, samples, false)?;
        }
        let decode_ms = t0.elapsed().as_secs_f64() * 1000.0;
        let frames = h.frames.max(1);
        let gap = (h.score as f64 - g.score as f64) / frames as f64;
        let words: Vec<&str> = h.text.split_whitespace().collect();
        let garbage_phones = g.text.split_whitespace().filter(|w| is_garbage(w)).count();
        let confidence = if words.is_empty() {
            0.0
        } else {
            self.calibration.fit(gap, snr)
        };
        let accepted = !words.is_empty() && confidence >= self.calibration.min_confidence;
        tracing::debug!(search = %search, hyp = %h.text, score = h.score, garbage = g.score,
            gap, confidence, frames, accepted, snr, "decoded");
        // A rejected utterance carries no text: nothing of it may reach the dialogue.
        let text = if accepted {
            words.join(" ")
        } else {
            String::new()
        };
        let garbage_phones = if accepted { 0 } else { garbage_phones };
        Ok(Recognition {
            text,
            confidence,
            accepted,
            garbage_phones,
            search,
            frames,
            decode_ms,
        })
    }
}

impl Drop for Recognizer {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.dict_path);
        let _ = std::fs::remove_file(phones_dict(&self.dict_path));
        let _ = std::fs::remove_file(self.fsg_path());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fsg;

    fn net() -> Network {
        let g = Jsgf::parse(
            "grammar g;\npublic <a> = bring me <a__object>;\n<a__object> = gold | silver;\n",
        )
        .unwrap();
        fsg::compile(&g).unwrap()
    }

    #[test]
    fn the_garbage_branch_rivals_the_grammar_from_start_to_end() {
        let n = with_garbage(net(), -2.0);
        assert!(n.accepts("bring me gold"), "the grammar stays");
        assert!(
            n.accepts("ph_w ph_ah ph_t"),
            "any phone sequence is garbage"
        );
        assert!(
            !n.accepts("bring me ph_g"),
            "garbage does not mix into a sentence"
        );
        assert!(!n.accepts(""), "at least one phone");
        assert_eq!(n.weighted.len(), PHONES.len());
        let p = (-2.0f64).exp();
        assert!(n
            .weighted
            .iter()
            .all(|(_, _, w, q)| is_garbage(w) && (q - p).abs() < 1e-12));
        let text = n.to_fsg("c");
        assert!(
            text.contains(" ph_zh\n") && text.contains(&format!("{p:e}")),
            "{text}"
        );
    }

    #[test]
    fn fit_is_monotone_and_centred_on_its_midpoint() {
        let c = Calibration::default();
        assert!((c.fit(c.fit_midpoint, 60.0) - 0.5).abs() < 1e-12);
        assert!(c.fit(0.0, 60.0) > c.fit(-5.0, 60.0) && c.fit(-5.0, 60.0) > c.fit(-20.0, 60.0));
        assert!(
            c.fit(0.0, 60.0) > 0.95,
            "a grammar path as good as the phones is sure"
        );
        assert!(c.fit(-20.0, 60.0) < 0.01);
    }

    #[test]
    fn noise_lowers_the_bar_in_proportion() {
        let c = Calibration::default();
        assert_eq!(
            c.fit(-14.0, 30.0),
            c.fit(-14.0, 60.0),
            "clean enough is clean"
        );
        assert!(c.fit(-14.0, 10.0) > 0.85 && c.fit(-14.0, 60.0) < 0.3);
        let shifted = c.fit_midpoint - 20.0 * c.noise_shift_per_db;
        assert!((c.fit(shifted, 10.0) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn the_phone_loop_takes_any_phone_sequence() {
        let n = phone_loop(0.0);
        assert!(n.accepts("ph_w ph_ah ph_t") && n.accepts("ph_zh") && !n.accepts(""));
        assert!(!n.accepts("gold"));
    }

    #[test]
    fn garbage_words_are_recognized_by_name() {
        assert!(is_garbage("ph_aa") && !is_garbage("phone") && !is_garbage("gold"));
        assert_eq!(phone_word("ZH"), "ph_zh");
    }
}
