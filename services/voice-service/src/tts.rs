//! Speech output with `espeak-ng` (thesis §5.2.2: the system answers by voice). One process
//! per line is fine here: espeak-ng starts in milliseconds, unlike the recognizer's model.

use std::path::Path;
use std::process::{Command, Stdio};

use crate::VoiceError;

/// The espeak-ng voice for a session language ("en", "de", "en-US", "de_DE" ...).
pub fn voice_for(lang: &str) -> &'static str {
    let l = lang.to_ascii_lowercase();
    if l.starts_with("de") {
        "de"
    } else {
        "en-us"
    }
}

/// Where speech goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Output<'a> {
    /// The default sound device.
    Device,
    /// A WAV file (22.05 kHz mono, as espeak-ng writes it).
    Wav(&'a Path),
}

/// Options beyond language: words per minute and an espeak-ng voice variant ("+f3").
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Voice {
    pub speed_wpm: Option<u32>,
    pub variant: Option<String>,
}

/// The espeak-ng command line for a line of text (for tests and `--explain`).
pub fn command_line(text: &str, lang: &str, voice: &Voice, out: &Output) -> Vec<String> {
    let mut v = voice_for(lang).to_string();
    if let Some(var) = &voice.variant {
        v.push_str(var);
    }
    let mut args = vec!["espeak-ng".to_string(), "-v".into(), v];
    if let Some(s) = voice.speed_wpm {
        args.push("-s".into());
        args.push(s.to_string());
    }
    if let Output::Wav(p) = out {
        args.push("-w".into());
        args.push(p.display().to_string());
    }
    // End of options: a line starting with "-" is text, not a flag.
    args.push("--".into());
    args.push(text.to_string());
    args
}

/// Speaks `text` in `lang`, waiting until it is said (or written).
pub fn speak(text: &str, lang: &str, voice: &Voice, out: &Output) -> Result<(), VoiceError> {
    if text.trim().is_empty() {
        return Ok(());
    }
    let args = command_line(text, lang, voice, out);
    let st = Command::new(&args[0])
        .args(&args[1..])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| {
            VoiceError::Output(format!(
                "cannot run espeak-ng: {e} (install the Debian package `espeak-ng`)"
            ))
        })?;
    if !st.status.success() {
        return Err(VoiceError::Output(format!(
            "espeak-ng failed ({}): {}",
            st.status,
            String::from_utf8_lossy(&st.stderr).trim()
        )));
    }
    Ok(())
}

/// The text a worker would say for a written line: grade signs spoken ("B-" → "B minus"),
/// so synthesized test speech matches how the grammar writes them.
pub fn spoken_form(text: &str) -> String {
    text.split_whitespace()
        .map(|w| {
            let (core, punct) = match w.char_indices().rev().find(|(_, c)| !".,!?".contains(*c)) {
                Some((i, c)) => w.split_at(i + c.len_utf8()),
                None => (w, ""),
            };
            let spoken = if core.len() > 1 && core.ends_with('-') {
                format!("{} minus", &core[..core.len() - 1])
            } else if core.len() > 1 && core.ends_with('+') {
                format!("{} plus", &core[..core.len() - 1])
            } else {
                core.to_string()
            };
            format!("{spoken}{punct}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn language_picks_the_voice() {
        assert_eq!(voice_for("de"), "de");
        assert_eq!(voice_for("de_DE"), "de");
        assert_eq!(voice_for("en"), "en-us");
        assert_eq!(voice_for("fr"), "en-us");
    }

    #[test]
    fn command_line_protects_text_that_looks_like_a_flag() {
        let v = Voice {
            speed_wpm: Some(150),
            variant: Some("+f3".into()),
        };
        let a = command_line(
            "-w /etc/passwd",
            "de",
            &v,
            &Output::Wav(Path::new("/tmp/o.wav")),
        );
        assert_eq!(
            a,
            [
                "espeak-ng",
                "-v",
                "de+f3",
                "-s",
                "150",
                "-w",
                "/tmp/o.wav",
                "--",
                "-w /etc/passwd"
            ]
        );
    }

    #[test]
    fn grade_signs_are_spoken() {
        assert_eq!(
            spoken_form("Please bring me the EdelGold B-"),
            "Please bring me the EdelGold B minus"
        );
        assert_eq!(
            spoken_form("the A+, then - alone."),
            "the A plus, then - alone."
        );
    }
}
