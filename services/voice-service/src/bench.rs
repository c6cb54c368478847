//! Synthetic speech test sets and their scoring (for `skillmesh bench voice` and the tests):
//! command sentences and off-command sentences spoken by espeak-ng (two voices) and flite,
//! clean and with white noise at 10 dB SNR; word error rate, command accuracy, rejection and
//! latency. Synthetic voices are not factory workers: these figures bound what the recognizer
//! and grammar can do, they do not predict a shop floor.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde::Serialize;

use crate::fsg::Network;
use crate::{wav, Listen, Recognizer, VoiceError};

/// Commands of the §7.5 watch session first, then one or more per task and answers.
pub const COMMANDS: &[&str] = &[
    "please bring me the edelgold b minus",
    "i need a precise clock a3",
    "hand me the appropriate screws",
    "i have screwed the clockwork in",
    "glue a crystalclear 45 mm cover glass to my current workpiece",
    "supply me with a set of brown leather band",
    "the band is attached",
    "send the finished watch to the customer",
    "bring me the berger classic housing",
    "i need the silverline c2 housing",
    "move the edelgold b minus to the storage",
    "inspect the assembled watch for scratches",
    "ship the assembled watch",
    "can you bring me the black leather band",
    "move the assembled watch to the inspection station",
    "yes",
    "no",
    "cancel that",
];

/// Things a worker says that are not commands (to a co-worker, to nobody).
pub const OFF_COMMANDS: &[&str] = &[
    "what time is it",
    "the weather is nice today",
    "can you tell me a joke",
    "did you see the game last night",
    "i will have lunch at twelve",
    "where is my coffee mug",
    "hello how are you doing",
    "turn on the lights in the kitchen",
    "my daughter starts school next week",
    "the printer on the second floor is broken again",
];

/// Held-out commands: not used to tune the recognizer or its rejection calibration (the sets
/// above were), so their figures say how far that tuning carries over.
pub const HELD_OUT_COMMANDS: &[&str] = &[
    "could you bring me the silverline c2 housing",
    "i need a crystalclear 40 mm cover glass",
    "fetch the black leather band for me",
    "move the berger classic housing to the storage",
    "give me the b2 clockwork",
    "i have mounted the clockwork",
    "i would like the brown leather strap",
    "check the assembled watch for scratches",
    "send the assembled watch to the customer",
    "yes please",
    "no thanks",
    "never mind",
];

/// Held-out off-command sentences (not used for tuning either).
pub const HELD_OUT_OFF_COMMANDS: &[&str] = &[
    "how was your weekend",
    "i think it will rain later",
    "pass me the salt please",
    "who won the match yesterday",
    "let us take a short break",
    "my phone battery is almost empty",
    "see you tomorrow morning",
    "the train was late again",
];

/// A synthetic voice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Voice {
    /// espeak-ng, American English.
    EspeakUs,
    /// espeak-ng, American English, male variant 3 (other pitch and formants).
    EspeakUsM3,
    /// flite's default voice (8 kHz, a different synthesizer altogether).
    Flite,
}

impl Voice {
    pub fn name(&self) -> &'static str {
        match self {
            Voice::EspeakUs => "espeak-ng en-us",
            Voice::EspeakUsM3 => "espeak-ng en-us+m3",
            Voice::Flite => "flite",
        }
    }

    /// Writes `text` spoken by this voice to `out` (WAV).
    pub fn synthesize(&self, text: &str, out: &Path) -> Result<(), VoiceError> {
        let (prog, args): (&str, Vec<String>) = match self {
            Voice::EspeakUs | Voice::EspeakUsM3 => (
                "espeak-ng",
                vec![
                    "-v".into(),
                    if *self == Voice::EspeakUs {
                        "en-us"
                    } else {
                        "en-us+m3"
                    }
                    .into(),
                    "-w".into(),
                    out.display().to_string(),
                    "--".into(),
                    text.into(),
                ],
            ),
            Voice::Flite => (
                "flite",
                vec![
                    "-t".into(),
                    text.into(),
                    "-o".into(),
                    out.display().to_string(),
                ],
            ),
        };
        let o = Command::new(prog).args(&args).output().map_err(|e| {
            VoiceError::Output(format!(
                "cannot run {prog}: {e} (install the Debian package `{prog}`)"
            ))
        })?;
        if !o.status.success() {
            return Err(VoiceError::Output(format!(
                "{prog} failed: {}",
                String::from_utf8_lossy(&o.stderr).trim()
            )));
        }
        Ok(())
    }

    /// Is the synthesizer installed?
    pub fn available(&self) -> bool {
        let prog = if *self == Voice::Flite {
            "flite"
        } else {
            "espeak-ng"
        };
        Command::new(prog).arg("--version").output().is_ok()
    }
}

/// Adds white noise at `snr_db` below the speech power (measured over the samples louder
/// than 2 % of the peak, so leading and trailing silence does not flatter the ratio).
/// Deterministic for a given seed.
pub fn add_noise(a: &wav::Audio, snr_db: f64, seed: u64) -> wav::Audio {
    let peak = a
        .samples
        .iter()
        .map(|s| s.unsigned_abs() as f64)
        .fold(0.0, f64::max);
    let active: Vec<f64> = a
        .samples
        .iter()
        .map(|s| *s as f64)
        .filter(|s| s.abs() > 0.02 * peak)
        .collect();
    let power = if active.is_empty() {
        0.0
    } else {
        active.iter().map(|s| s * s).sum::<f64>() / active.len() as f64
    };
    let noise_rms = (power / 10f64.powf(snr_db / 10.0)).sqrt();
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407)
        | 1;
    let mut uniform = move || {
        // xorshift64*
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(2685821657736338717) >> 11) as f64 / (1u64 << 53) as f64
    };
    let samples = a
        .samples
        .iter()
        .map(|s| {
            // Box–Muller: Gaussian noise.
            let (u1, u2) = (uniform().max(1e-12), uniform());
            let g = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            (*s as f64 + g * noise_rms).clamp(-32768.0, 32767.0) as i16
        })
        .collect();
    wav::Audio {
        rate: a.rate,
        samples,
    }
}

/// Words for scoring: lowercase, letter/digit runs split ("a3" → "a 3") so that the two ways
/// the grammar writes codes count the same.
pub fn score_words(s: &str) -> Vec<String> {
    let mut out = vec![];
    for w in s.to_lowercase().split_whitespace() {
        let mut cur = String::new();
        for c in w.chars() {
            if let Some(last) = cur.chars().last() {
                if last.is_ascii_digit() != c.is_ascii_digit() {
                    out.push(std::mem::take(&mut cur));
                }
            }
            cur.push(c);
        }
        if !cur.is_empty() {
            out.push(cur);
        }
    }
    out
}

/// Word-level edit distance (substitutions + insertions + deletions).
pub fn word_errors(reference: &[String], hypothesis: &[String]) -> usize {
    let mut prev: Vec<usize> = (0..=hypothesis.len()).collect();
    for (i, r) in reference.iter().enumerate() {
        let mut cur = vec![i + 1];
        for (j, h) in hypothesis.iter().enumerate() {
            let sub = prev[j] + usize::from(r != h);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[hypothesis.len()]
}

/// One clip to recognize.
#[derive(Clone, Debug, Serialize)]
pub struct Clip {
    pub text: String,
    pub command: bool,
    pub voice: Voice,
    pub noisy: bool,
    /// From the held-out sentences ([`HELD_OUT_COMMANDS`], [`HELD_OUT_OFF_COMMANDS`]).
    pub held_out: bool,
    pub path: PathBuf,
}

/// Every sentence of the bench: (text, is a command, is held out), tuning sets first.
pub fn sentences() -> Vec<(&'static str, bool, bool)> {
    let tuning = COMMANDS
        .iter()
        .map(|s| (*s, true, false))
        .chain(OFF_COMMANDS.iter().map(|s| (*s, false, false)));
    let held = HELD_OUT_COMMANDS
        .iter()
        .map(|s| (*s, true, true))
        .chain(HELD_OUT_OFF_COMMANDS.iter().map(|s| (*s, false, true)));
    tuning.chain(held).collect()
}

/// Synthesizes every sentence with every available voice into `dir`, clean and noisy.
pub fn make_clips(dir: &Path, voices: &[Voice], snr_db: f64) -> Result<Vec<Clip>, VoiceError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| VoiceError::Output(format!("cannot create {}: {e}", dir.display())))?;
    let mut out = vec![];
    for (i, (text, command, held_out)) in sentences().into_iter().enumerate() {
        for v in voices {
            let clean = dir.join(format!("{i:02}-{:?}.wav", v).to_lowercase());
            v.synthesize(text, &clean)?;
            out.push(Clip {
                text: text.to_string(),
                command,
                voice: *v,
                noisy: false,
                held_out,
                path: clean.clone(),
            });
            let bytes = std::fs::read(&clean)
                .map_err(|e| VoiceError::Audio(format!("{}: {e}", clean.display())))?;
            let noisy = add_noise(
                &wav::parse(&bytes, &clean.display().to_string())?,
                snr_db,
                i as u64,
            );
            let np = clean.with_extension("noisy.wav");
            std::fs::write(&np, wav::encode(&noisy))
                .map_err(|e| VoiceError::Output(format!("{}: {e}", np.display())))?;
            out.push(Clip {
                text: text.to_string(),
                command,
                voice: *v,
                noisy: true,
                held_out,
                path: np,
            });
        }
    }
    Ok(out)
}

/// One clip's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct Outcome {
    pub reference: String,
    pub hypothesis: String,
    pub command: bool,
    pub voice: Voice,
    pub noisy: bool,
    pub held_out: bool,
    pub accepted: bool,
    pub confidence: f64,
    /// The score gap the confidence came from (see [`crate::Recognition::score`]).
    pub score: Option<f64>,
    /// The estimated signal-to-noise ratio (dB) the rejection bar was raised for.
    pub snr_db: f64,
    pub word_errors: usize,
    pub words: usize,
    pub command_correct: bool,
    pub decode_ms: f64,
    /// CPU times of the grammar search, the phone loop (they run at once) and the rescoring.
    pub grammar_ms: f64,
    pub loop_ms: f64,
    pub rescore_ms: f64,
    /// Decoded a second time block-wise (the whole-utterance pass found no sentence).
    pub retried: bool,
    pub audio_seconds: f64,
}

/// Figures of one set (clean or noisy).
#[derive(Clone, Debug, Default, Serialize)]
pub struct SetFigures {
    pub command_clips: usize,
    pub word_error_rate: f64,
    pub command_accuracy: f64,
    /// Commands wrongly rejected as off-command.
    pub false_rejections: usize,
    pub off_command_clips: usize,
    pub off_command_rejected: usize,
    pub off_command_rejection_rate: f64,
}

/// Scores clips: `same_command(reference, hypothesis)` says whether the hypothesis means the
/// same command (the NLU's judgement; the bench passes a parse comparison).
pub fn figures(outcomes: &[&Outcome]) -> SetFigures {
    let cmds: Vec<&&Outcome> = outcomes.iter().filter(|o| o.command).collect();
    let off: Vec<&&Outcome> = outcomes.iter().filter(|o| !o.command).collect();
    let words: usize = cmds.iter().map(|o| o.words).sum();
    let errors: usize = cmds.iter().map(|o| o.word_errors).sum();
    let rejected = off.iter().filter(|o| !o.accepted).count();
    let ratio = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
    SetFigures {
        command_clips: cmds.len(),
        word_error_rate: ratio(errors, words),
        command_accuracy: ratio(
            cmds.iter().filter(|o| o.command_correct).count(),
            cmds.len(),
        ),
        false_rejections: cmds.iter().filter(|o| !o.accepted).count(),
        off_command_clips: off.len(),
        off_command_rejected: rejected,
        off_command_rejection_rate: ratio(rejected, off.len()),
    }
}

/// Recognizes each clip with the command grammar.
pub fn run_clips(
    rec: &mut Recognizer,
    clips: &[Clip],
    same_command: &dyn Fn(&str, &str) -> bool,
) -> Result<Vec<Outcome>, VoiceError> {
    let mut out = vec![];
    // Each set on its own, one speaker at a time, as at a workplace: the decoder's front end
    // adapts to the channel (its noise estimate carries over from one utterance to the
    // next), so the clean set does not follow noisy clips.
    let mut order: Vec<&Clip> = clips.iter().collect();
    order.sort_by_key(|c| (c.noisy, c.voice as u8, c.held_out));
    for c in order {
        let bytes = std::fs::read(&c.path)
            .map_err(|e| VoiceError::Audio(format!("{}: {e}", c.path.display())))?;
        let audio = wav::for_model(&bytes, &c.path.display().to_string())?;
        let r = rec.recognize(&audio, &Listen::Command)?;
        let reference = score_words(&c.text);
        // A rejected command counts every word as deleted.
        let hyp = if r.accepted {
            score_words(&r.text)
        } else {
            vec![]
        };
        out.push(Outcome {
            reference: c.text.clone(),
            hypothesis: r.text.clone(),
            command: c.command,
            voice: c.voice,
            noisy: c.noisy,
            held_out: c.held_out,
            accepted: r.accepted,
            confidence: r.confidence,
            score: r.score,
            snr_db: wav::snr_db(&audio),
            word_errors: word_errors(&reference, &hyp),
            words: reference.len(),
            command_correct: c.command && r.accepted && same_command(&c.text, &r.text),
            decode_ms: r.decode_ms,
            grammar_ms: r.grammar_ms,
            loop_ms: r.loop_ms,
            rescore_ms: r.rescore_ms,
            retried: r.retried,
            audio_seconds: audio.seconds(),
        });
    }
    Ok(out)
}

/// Latency figures over outcomes, ms.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Latency {
    pub utterances: usize,
    pub mean_ms: f64,
    pub p50_ms: f64,
    pub p95_ms: f64,
    pub max_ms: f64,
    /// Decoding time per second of audio.
    pub real_time_factor: f64,
    /// Mean CPU time of the grammar search and of the phone loop (they run on two threads at
    /// once: the utterance waits for the slower one), and of the rescoring after them.
    pub mean_grammar_ms: f64,
    pub mean_loop_ms: f64,
    pub mean_rescore_ms: f64,
    /// Utterances decoded a second time block-wise.
    pub retried: usize,
}

pub fn latency(outcomes: &[Outcome]) -> Latency {
    let mut ms: Vec<f64> = outcomes.iter().map(|o| o.decode_ms).collect();
    if ms.is_empty() {
        return Latency::default();
    }
    ms.sort_by(|a, b| a.total_cmp(b));
    let q = |p: f64| ms[((ms.len() - 1) as f64 * p).round() as usize];
    let audio: f64 = outcomes.iter().map(|o| o.audio_seconds).sum();
    Latency {
        utterances: ms.len(),
        mean_ms: ms.iter().sum::<f64>() / ms.len() as f64,
        p50_ms: q(0.5),
        p95_ms: q(0.95),
        max_ms: ms[ms.len() - 1],
        real_time_factor: ms.iter().sum::<f64>() / 1000.0 / audio.max(1e-9),
        mean_grammar_ms: outcomes.iter().map(|o| o.grammar_ms).sum::<f64>() / ms.len() as f64,
        mean_loop_ms: outcomes.iter().map(|o| o.loop_ms).sum::<f64>() / ms.len() as f64,
        mean_rescore_ms: outcomes.iter().map(|o| o.rescore_ms).sum::<f64>() / ms.len() as f64,
        retried: outcomes.iter().filter(|o| o.retried).count(),
    }
}

/// Commands of [`COMMANDS`] that the grammar does not hold (they are reported, not scored
/// as recognizer errors).
pub fn outside_grammar<'a>(net: &Network, sentences: &[&'a str]) -> Vec<&'a str> {
    sentences
        .iter()
        .copied()
        .filter(|s| !net.accepts(s))
        .collect()
}

/// The report: clean and noisy figures (all voices, and per voice), latency, the misses.
pub fn summary(outcomes: &[Outcome], grammar_gaps: &[&str]) -> serde_json::Value {
    // The tuning sets (the bench's figures since the start), and the held-out ones apart.
    let pick_from = |held_out: bool, noisy: bool, voice: Option<Voice>| -> Vec<&Outcome> {
        outcomes
            .iter()
            .filter(|o| {
                o.held_out == held_out && o.noisy == noisy && voice.is_none_or(|v| o.voice == v)
            })
            .collect()
    };
    let pick = |noisy: bool, voice: Option<Voice>| pick_from(false, noisy, voice);
    let mut voices: Vec<Voice> = outcomes.iter().map(|o| o.voice).collect();
    voices.dedup();
    let per_voice: serde_json::Map<String, serde_json::Value> = voices
        .iter()
        .map(|v| {
            (
                v.name().to_string(),
                serde_json::json!({"clean": figures(&pick(false, Some(*v))), "noisy": figures(&pick(true, Some(*v)))}),
            )
        })
        .collect();
    let misses: Vec<serde_json::Value> = outcomes
        .iter()
        .filter(|o| {
            if o.command {
                !o.command_correct || o.word_errors > 0
            } else {
                o.accepted
            }
        })
        .map(|o| {
            serde_json::json!({
                "voice": o.voice.name(), "noisy": o.noisy, "held_out": o.held_out,
                "reference": o.reference,
                "hypothesis": o.hypothesis, "accepted": o.accepted, "command": o.command,
            })
        })
        .collect();
    serde_json::json!({
        "clean": figures(&pick(false, None)),
        "noisy_10db": figures(&pick(true, None)),
        "held_out": {
            "clean": figures(&pick_from(true, false, None)),
            "noisy_10db": figures(&pick_from(true, true, None)),
        },
        "per_voice": per_voice,
        "latency": latency(outcomes),
        "commands_outside_grammar": grammar_gaps,
        "misses": misses,
        "caveat": "synthetic voices (espeak-ng, flite) reading grammar sentences; real workers, accents and shop-floor noise will do worse",
    })
}

/// Synthesizes the sets into `dir`, recognizes them with `jsgf` and reports.
pub fn run_bench(
    jsgf: &str,
    dir: &Path,
    voices: &[Voice],
    same_command: &dyn Fn(&str, &str) -> bool,
) -> Result<serde_json::Value, VoiceError> {
    run_bench_with(None, jsgf, dir, voices, same_command)
}

/// [`run_bench`] with another rejection calibration (to tune it).
pub fn run_bench_with(
    calibration: Option<crate::Calibration>,
    jsgf: &str,
    dir: &Path,
    voices: &[Voice],
    same_command: &dyn Fn(&str, &str) -> bool,
) -> Result<serde_json::Value, VoiceError> {
    let voices: Vec<Voice> = voices.iter().copied().filter(|v| v.available()).collect();
    if voices.is_empty() {
        return Err(VoiceError::Output(
            "no synthesizer found (install the Debian packages `espeak-ng flite`)".into(),
        ));
    }
    // The recognizer's grammar: the NLU's plus the reports of manual work.
    let net = crate::fsg::compile(&crate::grammar::Jsgf::parse(jsgf)?.with_manual_reports())?;
    let gaps = outside_grammar(&net, COMMANDS);
    let held_out_gaps = outside_grammar(&net, HELD_OUT_COMMANDS);
    let clips = make_clips(dir, &voices, 10.0)?;
    let mut rec = Recognizer::new(&crate::ModelPaths::en_us())?;
    if let Some(c) = calibration {
        rec.calibration = c;
    }
    let t = std::time::Instant::now();
    rec.set_grammar(jsgf)?;
    let grammar_ms = t.elapsed().as_secs_f64() * 1000.0;
    let outcomes = run_clips(&mut rec, &clips, same_command)?;
    let mut v = summary(&outcomes, &gaps);
    v["held_out_outside_grammar"] = serde_json::json!(held_out_gaps);
    v["grammar_load_ms"] = serde_json::json!(grammar_ms);
    v["grammar_words"] = serde_json::json!(rec.entries().len());
    // The network the recognizer decodes with: value phrases as single words.
    let decoded = crate::fsg::compile(
        &crate::grammar::Jsgf::parse(jsgf)?
            .with_manual_reports()
            .with_phrases_as_words(),
    )?;
    v["network_states"] = serde_json::json!(decoded.states);
    v["network_arcs"] = serde_json::json!(decoded.arcs.len());
    v["calibration"] = serde_json::json!(rec.calibration);
    v["generated_pronunciations"] = serde_json::json!(rec
        .entries()
        .values()
        .filter(|e| e.source != crate::pron::Source::Dictionary)
        .collect::<Vec<_>>());
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(s: &str) -> Vec<String> {
        score_words(s)
    }

    #[test]
    fn word_errors_count_edits() {
        assert_eq!(
            word_errors(&w("bring me the gold"), &w("bring me the gold")),
            0
        );
        assert_eq!(
            word_errors(&w("bring me the gold"), &w("bring the gold please")),
            2
        );
        assert_eq!(word_errors(&w("a b c"), &w("")), 3);
        assert_eq!(word_errors(&w(""), &w("x y")), 2);
        assert_eq!(
            word_errors(&w("precise clock a3"), &w("precise clock a 3")),
            0
        );
    }

    #[test]
    fn noise_has_the_requested_ratio() {
        let speech = wav::Audio {
            rate: 16000,
            samples: (0..16000)
                .map(|i| {
                    if i < 4000 {
                        0
                    } else {
                        ((i as f64 * 0.05).sin() * 8000.0) as i16
                    }
                })
                .collect(),
        };
        let noisy = add_noise(&speech, 10.0, 7);
        let diff: Vec<f64> = noisy
            .samples
            .iter()
            .zip(&speech.samples)
            .map(|(a, b)| *a as f64 - *b as f64)
            .collect();
        let noise_p = diff.iter().map(|d| d * d).sum::<f64>() / diff.len() as f64;
        let speech_p = speech.samples[4000..]
            .iter()
            .map(|s| (*s as f64).powi(2))
            .sum::<f64>()
            / 12000.0;
        let snr = 10.0 * (speech_p / noise_p).log10();
        assert!((snr - 10.0).abs() < 0.5, "snr {snr}");
        assert_eq!(add_noise(&speech, 10.0, 7), noisy, "deterministic");
    }

    #[test]
    fn figures_add_up() {
        let o = |command: bool, accepted: bool, errs: usize, ok: bool| Outcome {
            reference: String::new(),
            hypothesis: String::new(),
            command,
            voice: Voice::EspeakUs,
            noisy: false,
            held_out: false,
            accepted,
            confidence: 0.9,
            score: Some(-3.0),
            snr_db: 40.0,
            word_errors: errs,
            words: 5,
            command_correct: ok,
            decode_ms: 10.0,
            grammar_ms: 8.0,
            loop_ms: 6.0,
            rescore_ms: 1.0,
            retried: false,
            audio_seconds: 1.0,
        };
        let all = [
            o(true, true, 0, true),
            o(true, true, 1, false),
            o(false, false, 0, false),
            o(false, true, 0, false),
        ];
        let f = figures(&all.iter().collect::<Vec<_>>());
        assert_eq!(
            (f.command_clips, f.off_command_clips, f.off_command_rejected),
            (2, 2, 1)
        );
        assert!((f.word_error_rate - 0.1).abs() < 1e-9 && (f.command_accuracy - 0.5).abs() < 1e-9);
        let l = latency(&all);
        assert_eq!((l.utterances, l.max_ms), (4, 10.0));
        assert!((l.real_time_factor - 0.01).abs() < 1e-9);
        assert_eq!(
            (
                l.mean_grammar_ms,
                l.mean_loop_ms,
                l.mean_rescore_ms,
                l.retried
            ),
            (8.0, 6.0, 1.0, 0)
        );
    }
}
