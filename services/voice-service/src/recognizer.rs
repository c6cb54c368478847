//! The recognizer: long-lived decoders, the NLU's grammar (whole, or narrowed to an awaited
//! parameter) and the rejection of off-command speech.
//!
//! Rejection: a grammar decoder always finds *some* sentence of the grammar. So every
//! utterance is decoded twice: with the grammar, and with a free loop of context-independent
//! phones (pocketsphinx's `-allphone` search with `-allphone_ci`, no phone language model: the
//! garbage model, which explains any speech about as well as speech can be explained).
//! Speech the grammar covers scores nearly as well with the grammar as with the phone loop;
//! off-command speech ("what time is it"), forced into a grammar sentence, scores much worse.
//! The score gap per 10 ms frame, through a logistic curve, is the confidence; below
//! [`Calibration::min_confidence`] the utterance is rejected. `skillmesh bench voice` measures
//! acceptance of commands and rejection of off-command clips for the calibration.
//!
//! Why two searches rather than the phone loop as a rival branch of the grammar network (an
//! earlier version): inside one search the loop won on whole commands whenever one word was
//! badly matched or the audio was noisy, and the decision was all or nothing. Two searches give
//! the grammar's best sentence always and a graded score to decide on. (A loop of one-phone
//! words in a word network, the version before, cost twice as much: the network search keeps a
//! history per state and left phone in every frame.)
//!
//! Three decoders of one model, so that the two paths are compared on the same per-frame
//! scores while only one decoder pays for scoring every senone:
//! - the grammar's decoder finds the sentence, scoring only the senones its search has
//!   active (`-compallsen no`: about 40 % less time than scoring all, and fewer errors);
//! - the phone loop's decoder, at the same time on a second thread, scores every senone
//!   (`-compallsen`, with `-topn 3` Gaussians per codebook) and logs the scores of each
//!   frame (`-senlogdir`);
//! - the rescoring decoder aligns the grammar's sentence alone to those logged scores
//!   (`ps_decode_senscr`: no front end, no acoustic scoring, ~3 ms). The sentence's path and
//!   the loop's path are then measured against the same per-frame best senone, so their gap
//!   means the same in every utterance.
//!
//! Earlier both searches scored every senone themselves (the grammar's path score was the
//! one compared); on the bench the rescored version is faster (the grammar's decoder ~40 %
//! less CPU) and separates commands from off-command speech better (held-out set).
//! Measured and dropped: the loop at every second frame (`-ds 2`, which the earlier version
//! used) blurs the rescored gap (a quarter of the clean commands fall below the best
//! off-command clip); `-topn 2` in either decoder costs accuracy; `-ds 2` in the grammar's
//! decoder ruins it; `-maxhmmpf` saved nothing (the search was not where the time went:
//! scoring was).
//!
//! Scoring is therefore ours ([`crate::fastgmm`]): the library's algorithm on the library's
//! model arrays, bit for bit the same senone scores (the same paths, gaps and figures on every
//! bench clip), with the Gaussians of a codebook evaluated side by side in SIMD lanes.
//! Profiled before: 96 % of the phone loop's time was in the library's `ptm_mgau_frame_eval`
//! (about 60 % Gaussians, 40 % mixing the 5126 senones). On the bench (the machine shared, load
//! about 3 on 2 cores; 3 runs with the library's scorer interleaved with 5 with ours) the
//! phone loop's CPU time per utterance went from 90-94 ms to 25-32 ms, the grammar's from
//! 75-78 ms to 46-54 ms (now mostly the library's search: ~70 % of it), recognition p50 from
//! 141-177 ms to 49-84 ms, p95 from 279-338 ms to 146-190 ms (`SKILLMESH_SPHINX_SCORER=library`
//! brings the library's scorer back, to compare).
//! Measured and left as they were: writing and reading back the senone log (2.4 MB per
//! utterance) did not show in the profile (< 0.1 %), so it stays a file in the temp dir; the
//! block-wise retry decodes 35 of the bench's 288 clips twice (28 of them off-command), and
//! were it free p50 would drop by ~3 %, p95 by ~6 %. Dropped: AVX-512 for the Gaussians
//! (no gain over AVX2 measurable on the shared machine); grouping the grammar's active
//! senones by codebook (no gain: its time is in the search); the grammar's decoder scoring
//! all senones too (slower, 60 ms, and clean WER 2.8 %); `-maxhmmpf 1500` there (the same
//! figures, no time saved); narrower grammar beams (`-beam`/`-pbeam 1e-40 -wbeam 1e-24`:
//! clean command accuracy 90.7 %, for a saving within the noise); no filler loops in the
//! grammar's network (`-fsgusefiller no`: clean accuracy 77.8 %, no faster). Not tried, since
//! scoring stopped being the bound: splitting the all-senone scoring across the cores by
//! frame ranges.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::time::Instant;

use crate::grammar::Jsgf;
use crate::pron::{self, Entry, Lexicon};
use crate::sphinx::{Decoder, ModelPaths, RawHyp, Segment};
use crate::wav::Audio;
use crate::VoiceError;

/// Search name (and cache key) of the yes/no grammar.
const ANSWER_KEY: &str = "answer";

/// Search name of the whole command grammar.
pub const COMMAND_SEARCH: &str = "command";

/// Search name of the phone loop every utterance is also decoded with.
pub const GARBAGE_SEARCH: &str = "garbage";

/// A jump of the estimated signal-to-noise ratio (dB) between two utterances larger than this
/// counts as a new channel: the front end forgets the noise floor it tracked.
pub const NEW_CHANNEL_DB: f64 = 15.0;

/// Settings of the phone loop's decoder (see the module doc).
const LOOP_ARGS: [&str; 4] = ["-allphone_ci", "yes", "-topn", "3"];

/// Settings of the grammar's decoder (see the module doc): it only finds the sentence, so it
/// scores the senones its search needs, not all of them (the rescoring pass compares).
const GRAMMAR_ARGS: [&str; 2] = ["-compallsen", "no"];

/// Settings of the rescoring decoder: beams so wide that no alignment of the one sentence is
/// pruned (the search is one sentence long, so this costs next to nothing). Why: the library
/// reports a sentence only if a path ends in the network's final state in the very last frame
/// with any word exit, which a narrow beam sometimes prunes.
const FORCED_ARGS: [&str; 6] = ["-beam", "1e-100", "-pbeam", "1e-100", "-wbeam", "1e-100"];

/// Search name of the rescoring pass: the grammar's sentence alone, aligned to the phone
/// loop's senone scores.
pub const FORCED_SEARCH: &str = "forced";

/// A word network of exactly one sentence (pocketsphinx adds its silence and filler loops and
/// the words' alternate pronunciations).
pub fn sentence_fsg(name: &str, words: &[&str]) -> String {
    use std::fmt::Write;
    let mut s = format!(
        "FSG_BEGIN {name}\nNUM_STATES {}\nSTART_STATE 0\nFINAL_STATE {}\n",
        words.len() + 1,
        words.len()
    );
    for (i, w) in words.iter().enumerate() {
        let _ = writeln!(s, "TRANSITION {i} {} 1.0 {w}", i + 1);
    }
    s.push_str("FSG_END\n");
    s
}

/// `base` followed by the words of the environment variable `var` (to tune one decoder's
/// settings without a rebuild; a later value of a flag replaces an earlier one).
fn env_args(var: &str, base: &[&str]) -> Vec<String> {
    let extra = std::env::var(var).unwrap_or_default();
    base.iter()
        .map(|s| s.to_string())
        .chain(extra.split_whitespace().map(str::to_string))
        .collect()
}

fn as_strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// The silence and noise "phones" of the acoustic model, which are not speech.
fn is_filler_phone(p: &str) -> bool {
    p == "SIL" || p.starts_with('+') || p.starts_with('[')
}

/// Is this segment of a grammar path silence, noise or a null transition (not a word)?
fn is_filler_word(w: &str) -> bool {
    w.starts_with('<') || w.starts_with('(') || w.starts_with('[') || w.starts_with('+')
}

/// The phone loop's acoustic score over frames `start..=end`, each loop segment counted in
/// proportion to its overlap.
fn loop_score_over(segments: &[Segment], start: i32, end: i32) -> f64 {
    segments
        .iter()
        .map(|s| {
            let overlap = (end.min(s.end) - start.max(s.start) + 1).max(0);
            f64::from(s.acoustic) * f64::from(overlap) / f64::from((s.end - s.start + 1).max(1))
        })
        .sum()
}

/// The segments with frames counted from the first one's start. Why: frames of a block-wise
/// decode count from the start of the audio stream, those of the rescoring pass (which never
/// sees audio) from the utterance's start; both paths must be compared from the same origin.
fn from_origin(segments: &[Segment]) -> Vec<Segment> {
    let origin = segments.first().map_or(0, |s| s.start);
    segments
        .iter()
        .map(|s| Segment {
            start: s.start - origin,
            end: s.end - origin,
            ..s.clone()
        })
        .collect()
}

/// The score gap per frame over the frames the grammar path spends in words (not in
/// silence): None without words. Why besides the whole gap: silence scores alike in both
/// searches, so an utterance the grammar explains as a short sentence in a lot of silence
/// ("did you see the game last night" as "the workpiece is on") has a good whole gap and a
/// bad speech gap.
pub fn speech_gap(grammar: &[Segment], phone_loop: &[Segment]) -> Option<f64> {
    let (mut acoustic, mut reference, mut frames) = (0.0, 0.0, 0);
    for w in grammar
        .iter()
        .filter(|s| !is_filler_word(&s.word) && s.end >= s.start)
    {
        acoustic += f64::from(w.acoustic);
        reference += loop_score_over(phone_loop, w.start, w.end);
        frames += w.end - w.start + 1;
    }
    (frames > 0).then(|| (acoustic - reference) / f64::from(frames))
}

/// The rejection knobs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Calibration {
    /// Least confidence of an accepted grammar sentence. Why 0.8 rather than 0.5: the
    /// dialogue multiplies this confidence with the NLU's and asks the worker to rephrase
    /// below 0.5 (thesis §5.2.3), so an accepted sentence must carry enough confidence to be
    /// at least confirmed ("You want me to ...?") rather than silently thrown away there.
    pub min_confidence: f64,
    /// Score gap per frame (grammar path minus phone-loop path, pocketsphinx units) at which
    /// the confidence of clean audio is 0.5, and the curve's width.
    pub fit_midpoint: f64,
    pub fit_width: f64,
    /// Below this signal-to-noise ratio (dB, [`crate::wav::snr_db`]) the midpoint rises by
    /// `noise_raise_per_db` per dB: in noise, short grammar words ("it", "that one") absorb
    /// the noise about as well as the phone loop does, so off-command speech comes closer to
    /// the loop, and the bar must rise to keep it out.
    pub clean_snr_db: f64,
    pub noise_raise_per_db: f64,
    /// The score decided on is the lesser of the whole gap and the speech gap
    /// ([`speech_gap`]) plus this margin (speech alone lies lower than speech with silence).
    pub speech_margin: f64,
}

impl Calibration {
    /// The score to decide on: the whole gap, or the speech gap plus the margin if lower.
    pub fn score(&self, gap: f64, speech_gap: Option<f64>) -> f64 {
        speech_gap.map_or(gap, |s| gap.min(s + self.speech_margin))
    }

    /// Confidence 0..1 of a score gap per frame in audio of `snr_db`.
    pub fn fit(&self, gap_per_frame: f64, snr_db: f64) -> f64 {
        let mid =
            self.fit_midpoint + self.noise_raise_per_db * (self.clean_snr_db - snr_db).max(0.0);
        1.0 / (1.0 + (-(gap_per_frame - mid) / self.fit_width).exp())
    }
}

impl Default for Calibration {
    /// Tuned on the sets of `skillmesh bench voice` (espeak-ng en-us, en-us+m3 and flite
    /// reading the MRK4.0 commands and off-command sentences, clean and with 10 dB white
    /// noise); the bench's held-out sentences were not used. Scores are those of the grammar's
    /// sentence rescored on the phone loop's senone scores (see [`Recognizer::recognize`]).
    /// Clean: commands score -21.5..0, off-command clips -39.7..-21.8 (the bar, -21.6, sits in
    /// that thin gap). Noisy (estimated 12-15 dB SNR): off-command clips up to -18.0,
    /// correctly heard commands from -25.6; the bar there (-17.6..-17.0) gives up about half
    /// of the noisy commands to keep every noisy off-command out.
    fn default() -> Self {
        // Accepted from a score of -21.6 (clean): the midpoint plus ln 4 widths.
        Calibration {
            min_confidence: 0.8,
            fit_midpoint: -23.0,
            fit_width: 1.0,
            clean_snr_db: 35.0,
            noise_raise_per_db: 0.2,
            speech_margin: 4.0,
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
    /// The score gap per frame the confidence was computed from ([`Calibration::score`];
    /// for calibration; None without a grammar sentence).
    #[serde(default)]
    pub score: Option<f64>,
    /// A grammar sentence won against the garbage loop with enough confidence.
    pub accepted: bool,
    /// Speech phones of the phone loop's path when rejected (0 when accepted).
    pub garbage_phones: usize,
    /// Which grammar: `command` or `parameter:NAME`.
    pub search: String,
    pub frames: i32,
    /// Decoding time, both passes.
    pub decode_ms: f64,
    /// CPU time of the grammar search (its first pass, and the block-wise retry if any).
    #[serde(default)]
    pub grammar_ms: f64,
    /// CPU time of the phone loop (it runs at the same time as the grammar search).
    #[serde(default)]
    pub loop_ms: f64,
    /// CPU time of rescoring the sentence on the phone loop's senone scores (after both).
    #[serde(default)]
    pub rescore_ms: f64,
    /// The whole-utterance grammar pass found no sentence, so both were decoded again
    /// block-wise.
    #[serde(default)]
    pub retried: bool,
}

/// A decoder with the current grammar loaded, one with the phone loop, and one that rescores
/// the grammar's sentence on the phone loop's senone scores.
pub struct Recognizer {
    decoder: Decoder,
    /// The phone loop's own decoder, so both searches run at once (on two threads): the
    /// utterance waits for the slower one only. It scores every senone and logs the scores
    /// (`-senlogdir`) for the rescoring pass.
    garbage: Decoder,
    /// Rescores the grammar's sentence on the phone loop's logged senone scores (no audio).
    forced: Decoder,
    /// Where the phone loop logs its senone scores (one file per utterance, removed after use).
    senone_dir: PathBuf,
    lexicon: Lexicon,
    grammar: Option<Jsgf>,
    entries: BTreeMap<String, Entry>,
    narrowed: HashMap<String, bool>,
    dict_path: PathBuf,
    pub calibration: Calibration,
    /// Estimated signal-to-noise ratio of the last utterance (see [`Self::recognize`]).
    last_snr: Option<f64>,
}

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

extern "C" {
    fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
}

/// CPU time of the calling thread, ms (Linux `CLOCK_THREAD_CPUTIME_ID`).
fn thread_cpu_ms() -> f64 {
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut t = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: t is a valid timespec for the call to fill.
    if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) } != 0 {
        return 0.0;
    }
    t.tv_sec as f64 * 1000.0 + t.tv_nsec as f64 / 1e6
}

/// Runs `f`, and the CPU time it took on this thread (ms). Why CPU rather than wall time:
/// the two decoders share the cores with whatever else runs, and the question answered
/// here is where the work goes.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t = thread_cpu_ms();
    let v = f();
    (v, thread_cpu_ms() - t)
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
        let grammar_args = env_args("SKILLMESH_GRAMMAR_ARGS", &GRAMMAR_ARGS);
        let decoder = Decoder::new(model, &dict_path, &as_strs(&grammar_args))?;
        // The phone loop needs no words, but the library loads a dictionary for every decoder.
        write_dict(&phones_dict(&dict_path), "yes Y EH S\n")?;
        let senone_dir = dict_path.with_extension("senones");
        std::fs::create_dir_all(&senone_dir).map_err(|e| {
            VoiceError::Engine(format!("cannot create {}: {e}", senone_dir.display()))
        })?;
        let mut loop_args = env_args("SKILLMESH_LOOP_ARGS", &LOOP_ARGS);
        loop_args.extend(["-senlogdir".to_string(), senone_dir.display().to_string()]);
        let mut garbage = Decoder::new(model, &phones_dict(&dict_path), &as_strs(&loop_args))?;
        garbage.set_phone_loop(GARBAGE_SEARCH)?;
        let forced = Decoder::new(model, &dict_path, &FORCED_ARGS)?;
        Ok(Recognizer {
            decoder,
            garbage,
            forced,
            senone_dir,
            lexicon,
            grammar: None,
            entries: BTreeMap::new(),
            narrowed: HashMap::new(),
            dict_path,
            calibration: Calibration::default(),
            last_snr: None,
        })
    }

    /// Loads a new grammar (the NLU's JSGF export): generates the dictionary for its words and
    /// compiles the command search. Narrowed searches are compiled on first use.
    pub fn set_grammar(&mut self, jsgf: &str) -> Result<(), VoiceError> {
        let g = Jsgf::parse(jsgf)?
            .with_manual_reports()
            .with_phrases_as_words();
        let fresh = pron::dictionary(&g.vocabulary(), &self.lexicon)?;
        // The dictionary only grows: pocketsphinx re-initialises every existing search on a
        // dictionary change and crashes on a search whose words vanished.
        let mut entries = std::mem::take(&mut self.entries);
        entries.extend(fresh);
        let dict = pron::dictionary_text(&entries);
        write_dict(&self.dict_path, &dict)?;
        self.decoder.load_dict(&self.dict_path)?;
        self.forced.load_dict(&self.dict_path)?;
        let net = crate::fsg::compile(&g)?;
        tracing::debug!(
            states = net.states,
            arcs = net.arcs.len(),
            "command network"
        );
        self.decoder.set_fsg(
            COMMAND_SEARCH,
            &net.to_fsg(COMMAND_SEARCH),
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

    /// Decodes `samples` with the grammar search and the phone loop at once (two threads):
    /// both results and each one's time (ms).
    fn decode_both(
        &mut self,
        search: &str,
        samples: &[i16],
        whole: bool,
        new_stream: bool,
    ) -> Result<(RawHyp, RawHyp, f64, f64), VoiceError> {
        let (decoder, garbage) = (&mut self.decoder, &mut self.garbage);
        let ((h, grammar_ms), (g, loop_ms)) = std::thread::scope(|scope| {
            let loop_pass = scope
                .spawn(|| timed(|| garbage.decode(GARBAGE_SEARCH, samples, whole, new_stream)));
            let h = timed(|| decoder.decode(search, samples, whole, new_stream));
            let g = loop_pass.join().unwrap_or_else(|_| {
                (
                    Err(VoiceError::Engine("the phone-loop decoder panicked".into())),
                    0.0,
                )
            });
            (h, g)
        });
        Ok((h?, g?, grammar_ms, loop_ms))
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
        // outside the network (it happens on long utterances, and on most off-command speech),
        // decode again block-wise. Beware: the library's first block-wise decode switches the
        // decoder's cepstral mean normalisation for good from per-utterance to a running
        // mean carried from utterance to utterance (feat.c turns CMN_BATCH into CMN_PRIOR
        // outside whole-utterance mode), so from then on what was heard before matters. On
        // the bench that mix is the best of the ways tried (a running mean from the start:
        // 94 % clean accuracy; never switching, i.e. no retry: 85 %).
        // The front end's noise floor carries over from one utterance to the next (the same
        // worker at the same place: it adapts), unless the signal-to-noise ratio jumps (a new
        // channel, or the noise stopped): then it starts afresh, else a clean command right
        // after noisy ones is heard through the old noise estimate and often rejected.
        let new_stream = self
            .last_snr
            .is_none_or(|last| (last - snr).abs() > NEW_CHANNEL_DB);
        self.last_snr = Some(snr);
        let (mut h, mut g, mut grammar_ms, mut loop_ms) =
            self.decode_both(&search, &audio.samples, true, new_stream)?;
        let retried = h.text.trim().is_empty();
        if retried {
            let (h2, g2, gm, lm) = self.decode_both(&search, &audio.samples, false, false)?;
            (h, g) = (h2, g2);
            grammar_ms += gm;
            loop_ms += lm;
        }
        // The phone search reports its path score through its segments only.
        let loop_score: i64 = g
            .segments
            .iter()
            .map(|s| i64::from(s.acoustic) + i64::from(s.language))
            .sum();
        // The grammar's sentence rescored on the phone loop's senone scores, so both paths
        // are measured against the same per-frame scores. Without a sentence (no path reached
        // the end of the network), or when the sentence cannot be aligned: rejected.
        let (forced, rescore_ms) = timed(|| self.rescore(&h.text));
        let forced = forced?;
        let phone_loop = from_origin(&g.segments);
        let decode_ms = t0.elapsed().as_secs_f64() * 1000.0;
        let frames = g.frames.max(1);
        let gap = forced
            .as_ref()
            .map(|f| (f64::from(f.score) - loop_score as f64) / f64::from(frames));
        let words: Vec<&str> = h.text.split_whitespace().collect();
        let garbage_phones = g
            .segments
            .iter()
            .filter(|s| !is_filler_phone(&s.word))
            .count();
        let speech = forced
            .as_ref()
            .and_then(|f| speech_gap(&f.segments, &phone_loop));
        let score = gap.map(|gap| self.calibration.score(gap, speech));
        let confidence = score.map_or(0.0, |s| self.calibration.fit(s, snr));
        let accepted = !words.is_empty() && confidence >= self.calibration.min_confidence;
        tracing::debug!(search = %search, hyp = %h.text, garbage = loop_score,
            forced = forced.as_ref().map_or(0, |f| f.score), grammar = h.score,
            forced_frames = forced.as_ref().map_or(0, |f| f.frames), grammar_frames = h.frames,
            gap = gap.unwrap_or(f64::NAN), speech = speech.unwrap_or(f64::NAN), confidence,
            frames, accepted, snr, rescore_ms, "decoded");
        // A rejected utterance carries no text: nothing of it may reach the dialogue.
        let text = if accepted {
            words.join(" ").replace(crate::grammar::PHRASE_JOINER, " ")
        } else {
            String::new()
        };
        let garbage_phones = if accepted { 0 } else { garbage_phones };
        Ok(Recognition {
            text,
            confidence,
            score,
            accepted,
            garbage_phones,
            search,
            frames,
            decode_ms,
            grammar_ms,
            loop_ms,
            rescore_ms,
            retried,
        })
    }

    /// Aligns `sentence` to the senone scores the phone loop logged for the last utterance
    /// (and removes the log). None for an empty sentence or when no alignment reached its end.
    fn rescore(&mut self, sentence: &str) -> Result<Option<RawHyp>, VoiceError> {
        let log = self.garbage.last_senone_log(&self.senone_dir);
        let words: Vec<&str> = sentence.split_whitespace().collect();
        let result = match &log {
            Some(log) if !words.is_empty() => {
                let net = sentence_fsg(FORCED_SEARCH, &words);
                let scratch = self.dict_path.with_extension("forced.fsg");
                self.forced.set_fsg(FORCED_SEARCH, &net, &scratch)?;
                let f = self.forced.decode_scores(FORCED_SEARCH, log)?;
                Ok((!f.text.trim().is_empty()).then_some(f))
            }
            _ => Ok(None),
        };
        // Every log of this decoder goes (a retried utterance leaves two).
        if let Ok(dir) = std::fs::read_dir(&self.senone_dir) {
            for e in dir.flatten() {
                let _ = std::fs::remove_file(e.path());
            }
        }
        result
    }
}

impl Drop for Recognizer {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.dict_path);
        let _ = std::fs::remove_file(phones_dict(&self.dict_path));
        let _ = std::fs::remove_file(self.fsg_path());
        let _ = std::fs::remove_file(self.dict_path.with_extension("forced.fsg"));
        let _ = std::fs::remove_dir_all(&self.senone_dir);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_is_monotone_and_centred_on_its_midpoint() {
        let c = Calibration::default();
        assert!((c.fit(c.fit_midpoint, 60.0) - 0.5).abs() < 1e-12);
        assert!(c.fit(0.0, 60.0) > c.fit(-10.0, 60.0) && c.fit(-10.0, 60.0) > c.fit(-20.0, 60.0));
        assert!(
            c.fit(0.0, 60.0) > 0.95,
            "a grammar path as good as the phones is sure"
        );
        assert!(c.fit(c.fit_midpoint - 5.0, 60.0) < 0.01);
    }

    #[test]
    fn noise_raises_the_bar_in_proportion() {
        let c = Calibration::default();
        assert_eq!(
            c.fit(-14.0, c.clean_snr_db),
            c.fit(-14.0, 60.0),
            "clean enough is clean"
        );
        // A score just accepted in clean audio is rejected 20 dB below clean.
        let just = c.fit_midpoint + 1.5 * c.fit_width;
        assert!(c.fit(just, 60.0) >= c.min_confidence);
        assert!(c.fit(just, c.clean_snr_db - 20.0) < c.min_confidence);
        let raised = c.fit_midpoint + 20.0 * c.noise_raise_per_db;
        assert!((c.fit(raised, c.clean_snr_db - 20.0) - 0.5).abs() < 1e-12);
    }

    fn seg(word: &str, start: i32, end: i32, acoustic: i32) -> Segment {
        Segment {
            word: word.into(),
            start,
            end,
            acoustic,
            language: 0,
        }
    }

    #[test]
    fn the_speech_gap_leaves_out_silence_and_prorates_loop_segments() {
        let grammar = [
            seg("<sil>", 0, 9, -100),
            seg("gold", 10, 19, -300),
            seg("(NULL)", 19, 19, 0),
            seg("<sil>", 20, 29, -100),
        ];
        let phone_loop = [
            seg("SIL", 0, 4, -50),
            seg("G", 5, 14, -200),
            seg("OW", 15, 29, -300),
        ];
        // Frames 10..=19 of the loop: half of G (-100) and a third of OW (-100).
        let g = speech_gap(&grammar, &phone_loop).unwrap();
        assert!((g - (-300.0 + 200.0) / 10.0).abs() < 1e-9, "{g}");
        assert_eq!(speech_gap(&grammar[..1], &phone_loop), None, "silence only");
    }

    #[test]
    fn the_lesser_of_whole_and_speech_gap_decides() {
        let c = Calibration::default();
        assert_eq!(c.score(-5.0, None), -5.0);
        assert_eq!(c.score(-5.0, Some(-20.0)), -20.0 + c.speech_margin);
        assert_eq!(c.score(-5.0, Some(0.0)), -5.0);
    }

    #[test]
    fn a_sentence_network_is_one_chain_from_start_to_final_state() {
        let net = sentence_fsg("forced", &["bring", "me", "edelgold_b_minus"]);
        let lines: Vec<&str> = net.lines().collect();
        assert_eq!(
            lines,
            [
                "FSG_BEGIN forced",
                "NUM_STATES 4",
                "START_STATE 0",
                "FINAL_STATE 3",
                "TRANSITION 0 1 1.0 bring",
                "TRANSITION 1 2 1.0 me",
                "TRANSITION 2 3 1.0 edelgold_b_minus",
                "FSG_END",
            ]
        );
        // The network the library reads back holds exactly that sentence.
        let parsed = crate::fsg::Network {
            states: 4,
            start: 0,
            end: 3,
            arcs: vec![
                (0, 1, Some("bring".into())),
                (1, 2, Some("me".into())),
                (2, 3, Some("edelgold_b_minus".into())),
            ],
            weighted: vec![],
        };
        assert_eq!(parsed.to_fsg("forced"), net);
    }

    #[test]
    fn a_block_wise_path_is_compared_from_the_utterance_start() {
        let stream = [seg("SIL", 300, 309, -50), seg("G", 310, 329, -200)];
        let moved = from_origin(&stream);
        assert_eq!((moved[0].start, moved[0].end), (0, 9));
        assert_eq!(
            (moved[1].start, moved[1].end, moved[1].acoustic),
            (10, 29, -200)
        );
        // Against a rescored path from frame 0, the loop's scores line up frame by frame.
        let forced = [seg("<sil>", 0, 9, -60), seg("gold", 10, 29, -260)];
        let g = speech_gap(&forced, &moved).unwrap();
        assert!((g - (-260.0 + 200.0) / 20.0).abs() < 1e-9, "{g}");
        assert!(from_origin(&[]).is_empty());
    }

    #[test]
    fn env_args_follow_the_built_in_ones() {
        assert_eq!(
            env_args("SKILLMESH_TEST_UNSET_VARIABLE", &["-topn", "3"]),
            ["-topn", "3"]
        );
    }

    #[test]
    fn thread_cpu_time_grows_with_work() {
        let n = std::hint::black_box(3_000_000u64);
        let (sum, ms) = timed(|| {
            (0..n)
                .map(|i| std::hint::black_box(i ^ (i >> 3)))
                .sum::<u64>()
        });
        assert!(sum > 0 && ms > 0.0, "{ms} ms");
        let (_, idle) = timed(|| std::thread::sleep(std::time::Duration::from_millis(30)));
        assert!(idle < 20.0, "sleeping is not CPU time: {idle} ms");
    }

    #[test]
    fn silence_and_noise_phones_are_not_speech() {
        assert!(is_filler_phone("SIL") && is_filler_phone("+NSN+") && is_filler_phone("[NOISE]"));
        assert!(!is_filler_phone("AA") && !is_filler_phone("S"));
        assert!(is_filler_word("<sil>") && is_filler_word("(NULL)") && is_filler_word("[NOISE]"));
        assert!(!is_filler_word("gold") && !is_filler_word("edelgold_b_minus"));
    }
}
