//! Push-to-talk (thesis §5.2.2: a button opens and closes the microphone, so the system knows
//! what is addressed to it): Enter starts recording, Enter stops it. Records with ALSA's
//! `arecord` (Debian `alsa-utils`) at the model's 16 kHz, mono.

use std::io::BufRead;
use std::path::Path;
use std::process::{Command, Stdio};

use crate::VoiceError;

/// The recorder command line for `out`.
pub fn recorder(out: &Path) -> Vec<String> {
    [
        "arecord", "-q", "-f", "S16_LE", "-r", "16000", "-c", "1", "-t", "wav",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain(std::iter::once(out.display().to_string()))
    .collect()
}

/// Is there a recorder and a capture device? Checked before the console starts, so a worker
/// without a microphone hears why at once rather than after the first Enter.
pub fn check_recorder() -> Result<(), VoiceError> {
    let o = Command::new("arecord")
        .arg("-l")
        .stdin(Stdio::null())
        .output()
        .map_err(|e| {
            VoiceError::Audio(format!(
                "push-to-talk needs `arecord` to record from the microphone: {e} (install the Debian package `alsa-utils`)"
            ))
        })?;
    capture_devices(&String::from_utf8_lossy(&o.stdout))
}

/// The devices in `arecord -l` output, or an error when there is none.
fn capture_devices(listing: &str) -> Result<(), VoiceError> {
    if listing.lines().any(|l| l.starts_with("card ")) {
        Ok(())
    } else {
        Err(VoiceError::Audio(
            "no recording device: `arecord -l` lists no capture card (plug in a microphone, or use `chat --wav FILE...`)"
                .into(),
        ))
    }
}

/// Waits for Enter, records until the next Enter, and leaves a WAV file at `out`. Returns
/// false when the input closed before recording started (the worker left).
pub fn record_turn(input: &mut impl BufRead, out: &Path) -> Result<bool, VoiceError> {
    let mut line = String::new();
    let io = |e: std::io::Error| VoiceError::Audio(format!("push-to-talk input: {e}"));
    if input.read_line(&mut line).map_err(io)? == 0 {
        return Ok(false);
    }
    let args = recorder(out);
    let mut child = Command::new(&args[0])
        .args(&args[1..])
        .stdin(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| {
            VoiceError::Audio(format!(
                "cannot run arecord: {e} (install the Debian package `alsa-utils`)"
            ))
        })?;
    line.clear();
    input.read_line(&mut line).map_err(io)?;
    // SIGINT makes arecord finish the WAV header.
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let out_status = child.wait().map_err(io)?;
    if !out.exists() {
        return Err(VoiceError::Audio(format!(
            "arecord wrote nothing ({out_status}); is there a microphone?"
        )));
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_at_the_model_rate_into_the_file() {
        let a = recorder(Path::new("/tmp/x.wav"));
        assert_eq!(a[0], "arecord");
        assert!(a.windows(2).any(|w| w == ["-r", "16000"]));
        assert_eq!(a.last().unwrap(), "/tmp/x.wav");
    }

    #[test]
    fn a_listing_without_capture_cards_is_a_clear_error() {
        let none = capture_devices("").unwrap_err().to_string();
        assert!(none.contains("no recording device"), "{none}");
        let one = "**** List of CAPTURE Hardware Devices ****\ncard 0: PCH [HDA Intel PCH], device 0: ALC3246 Analog [ALC3246 Analog]\n";
        assert!(capture_devices(one).is_ok());
    }

    #[test]
    fn closed_input_ends_without_recording() {
        let mut empty = std::io::Cursor::new(Vec::<u8>::new());
        assert!(!record_turn(&mut empty, Path::new("/nonexistent/x.wav")).unwrap());
    }
}
