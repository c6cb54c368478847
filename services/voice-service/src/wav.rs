//! WAV reading: RIFF/PCM 16-bit (8-bit and 32-bit float too), any rate and channel count, turned
//! into the 16 kHz mono samples the acoustic model was trained on.

use crate::VoiceError;

/// Sample rate of the en-us acoustic model.
pub const MODEL_RATE: u32 = 16_000;

/// Decoded audio.
#[derive(Clone, Debug, PartialEq)]
pub struct Audio {
    pub rate: u32,
    pub samples: Vec<i16>,
}

impl Audio {
    pub fn seconds(&self) -> f64 {
        self.samples.len() as f64 / self.rate.max(1) as f64
    }
}

fn bad(what: &str, msg: impl std::fmt::Display) -> VoiceError {
    VoiceError::Audio(format!("{what}: {msg}"))
}

fn u16le(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}
fn u32le(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

/// Parses WAV bytes (`what` names the source in errors) into mono samples at the file's rate.
pub fn parse(bytes: &[u8], what: &str) -> Result<Audio, VoiceError> {
    if bytes.len() < 12 || &bytes[0..4] != b"RIFF" || &bytes[8..12] != b"WAVE" {
        return Err(bad(what, "not a RIFF/WAVE file"));
    }
    let mut at = 12;
    let mut fmt: Option<(u16, u16, u32, u16)> = None;
    while at + 8 <= bytes.len() {
        let id = &bytes[at..at + 4];
        let declared = u32le(bytes, at + 4) as usize;
        let start = at + 8;
        // Streaming writers (espeak-ng to a pipe, sox) leave 0 or 0xffffffff in the data size.
        let len = declared.min(bytes.len() - start);
        match id {
            b"fmt " => {
                if len < 16 {
                    return Err(bad(what, format!("fmt chunk of {len} bytes at byte {at}")));
                }
                fmt = Some((
                    u16le(bytes, start),
                    u16le(bytes, start + 2),
                    u32le(bytes, start + 4),
                    u16le(bytes, start + 14),
                ));
            }
            b"data" => {
                let Some((format, channels, rate, bits)) = fmt else {
                    return Err(bad(what, "data chunk before the fmt chunk"));
                };
                let len = if declared == 0 || declared == u32::MAX as usize {
                    bytes.len() - start
                } else {
                    len
                };
                let data = &bytes[start..start + len];
                return decode_pcm(data, format, channels, rate, bits, what);
            }
            _ => {}
        }
        at = start + len + (len & 1);
    }
    Err(bad(what, "no data chunk"))
}

fn decode_pcm(
    data: &[u8],
    format: u16,
    channels: u16,
    rate: u32,
    bits: u16,
    what: &str,
) -> Result<Audio, VoiceError> {
    if channels == 0 || rate == 0 {
        return Err(bad(what, format!("{channels} channels at {rate} Hz")));
    }
    // 1 = PCM, 3 = IEEE float, 0xFFFE = extensible (we trust bits then).
    let sample: fn(&[u8]) -> f32 = match (format, bits) {
        (1 | 0xFFFE, 16) => |b| i16::from_le_bytes([b[0], b[1]]) as f32,
        (1 | 0xFFFE, 8) => |b| (b[0] as f32 - 128.0) * 256.0,
        (1 | 0xFFFE, 24) => |b| (i32::from_le_bytes([0, b[0], b[1], b[2]]) >> 16) as f32,
        (1 | 0xFFFE, 32) => |b| (i32::from_le_bytes([b[0], b[1], b[2], b[3]]) >> 16) as f32,
        (3, 32) => |b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]) * 32767.0,
        _ => {
            return Err(bad(
                what,
                format!("unsupported sample format {format} with {bits} bits (use 16-bit PCM)"),
            ))
        }
    };
    let width = (bits / 8) as usize * channels as usize;
    let samples = data
        .chunks_exact(width)
        .map(|frame| {
            let sum: f32 = frame.chunks_exact((bits / 8) as usize).map(sample).sum();
            (sum / channels as f32).clamp(-32768.0, 32767.0) as i16
        })
        .collect();
    Ok(Audio { rate, samples })
}

/// Resamples to `to` Hz with a windowed-sinc low-pass (so 22 kHz espeak-ng output does not
/// alias into the model's band).
pub fn resample(a: &Audio, to: u32) -> Audio {
    if a.rate == to || a.samples.is_empty() {
        return Audio {
            rate: to,
            samples: a.samples.clone(),
        };
    }
    let ratio = a.rate as f64 / to as f64;
    let cutoff = (1.0 / ratio).min(1.0);
    let half = 16i64;
    let n_out = ((a.samples.len() as f64) / ratio).floor() as usize;
    let mut out = Vec::with_capacity(n_out);
    for i in 0..n_out {
        let t = i as f64 * ratio;
        let centre = t.floor() as i64;
        let mut acc = 0.0;
        for k in (centre - half + 1)..=(centre + half) {
            if k < 0 || k as usize >= a.samples.len() {
                continue;
            }
            let x = t - k as f64;
            let arg = std::f64::consts::PI * x * cutoff;
            let sinc = if arg.abs() < 1e-9 {
                1.0
            } else {
                arg.sin() / arg
            };
            let w = 0.5 + 0.5 * (std::f64::consts::PI * x / half as f64).cos();
            acc += a.samples[k as usize] as f64 * sinc * cutoff * w;
        }
        out.push(acc.clamp(-32768.0, 32767.0) as i16);
    }
    Audio {
        rate: to,
        samples: out,
    }
}

/// A rough signal-to-noise ratio in dB (0..=60): the mean power of the loudest fifth of
/// 25 ms frames over that of the quietest tenth (the pauses before, between and after words).
/// The recognizer's rejection threshold follows it: noise is explained better by a free phone
/// loop than by any sentence, so noisy commands score further below the loop.
pub fn snr_db(a: &Audio) -> f64 {
    let n = (a.rate as usize * 25 / 1000).max(1);
    let hop = (a.rate as usize / 100).max(1);
    let mut e: Vec<f64> = (0..a.samples.len().saturating_sub(n))
        .step_by(hop)
        .map(|i| {
            a.samples[i..i + n]
                .iter()
                .map(|s| (*s as f64).powi(2))
                .sum::<f64>()
                / n as f64
        })
        .collect();
    if e.len() < 10 {
        return 0.0;
    }
    e.sort_by(|x, y| x.total_cmp(y));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let quiet = mean(&e[..e.len() / 10]);
    let loud = mean(&e[e.len() - e.len() / 5..]);
    // A floor of 1 (in 16-bit units squared): digital silence is not infinitely quiet.
    (10.0 * (loud / (quiet + 1.0)).log10()).clamp(0.0, 60.0)
}

/// Parses WAV bytes and brings them to the model's rate.
pub fn for_model(bytes: &[u8], what: &str) -> Result<Audio, VoiceError> {
    let a = parse(bytes, what)?;
    if a.samples.is_empty() {
        return Err(bad(what, "no samples"));
    }
    Ok(resample(&a, MODEL_RATE))
}

/// 16-bit mono PCM WAV bytes (for tests and the WAV-file output).
pub fn encode(a: &Audio) -> Vec<u8> {
    let data_len = (a.samples.len() * 2) as u32;
    let mut b = Vec::with_capacity(44 + data_len as usize);
    b.extend_from_slice(b"RIFF");
    b.extend_from_slice(&(36 + data_len).to_le_bytes());
    b.extend_from_slice(b"WAVEfmt ");
    b.extend_from_slice(&16u32.to_le_bytes());
    b.extend_from_slice(&1u16.to_le_bytes());
    b.extend_from_slice(&1u16.to_le_bytes());
    b.extend_from_slice(&a.rate.to_le_bytes());
    b.extend_from_slice(&(a.rate * 2).to_le_bytes());
    b.extend_from_slice(&2u16.to_le_bytes());
    b.extend_from_slice(&16u16.to_le_bytes());
    b.extend_from_slice(b"data");
    b.extend_from_slice(&data_len.to_le_bytes());
    for s in &a.samples {
        b.extend_from_slice(&s.to_le_bytes());
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(rate: u32, hz: f64, secs: f64) -> Audio {
        let n = (rate as f64 * secs) as usize;
        Audio {
            rate,
            samples: (0..n)
                .map(|i| {
                    ((i as f64 * hz * 2.0 * std::f64::consts::PI / rate as f64).sin() * 10000.0)
                        as i16
                })
                .collect(),
        }
    }

    #[test]
    fn snr_tells_quiet_pauses_from_noise() {
        let mut a = tone(16000, 440.0, 1.0);
        for s in &mut a.samples[..4000] {
            *s = 0;
        }
        assert!(snr_db(&a) > 50.0, "{}", snr_db(&a));
        // Steady noise at a tenth of the tone's amplitude everywhere: about 20 dB.
        let noisy = Audio {
            rate: 16000,
            samples: a
                .samples
                .iter()
                .enumerate()
                .map(|(i, s)| s + if i % 2 == 0 { 700 } else { -700 })
                .collect(),
        };
        let snr = snr_db(&noisy);
        assert!((15.0..25.0).contains(&snr), "{snr}");
        assert_eq!(
            snr_db(&Audio {
                rate: 16000,
                samples: vec![]
            }),
            0.0
        );
    }

    #[test]
    fn round_trips_16_bit_pcm() {
        let a = tone(16000, 440.0, 0.1);
        let back = parse(&encode(&a), "t.wav").unwrap();
        assert_eq!(back, a);
    }

    #[test]
    fn resampling_keeps_duration_and_in_band_tone() {
        let a = tone(22050, 1000.0, 1.0);
        let r = resample(&a, 16000);
        assert_eq!(r.rate, 16000);
        assert!((r.seconds() - 1.0).abs() < 0.01, "{}", r.seconds());
        let peak = r.samples[100..15900]
            .iter()
            .map(|s| s.unsigned_abs())
            .max()
            .unwrap();
        assert!((9000..=10500).contains(&peak), "1 kHz tone peak {peak}");
    }

    #[test]
    fn resampling_removes_tones_above_the_new_nyquist() {
        let a = tone(22050, 10000.0, 0.5);
        let r = resample(&a, 16000);
        let peak = r.samples[100..7900]
            .iter()
            .map(|s| s.unsigned_abs())
            .max()
            .unwrap();
        assert!(peak < 2500, "10 kHz tone leaks with peak {peak}");
    }

    #[test]
    fn stereo_is_mixed_down() {
        let mut b = encode(&Audio {
            rate: 8000,
            samples: vec![100, 300, -50, 50],
        });
        // Patch to 2 channels: the 4 samples become 2 stereo frames.
        b[22] = 2;
        let a = parse(&b, "s.wav").unwrap();
        assert_eq!(a.samples, vec![200, 0]);
    }

    #[test]
    fn rejects_non_wav_and_odd_formats_with_the_name() {
        let e = parse(b"hello world, not audio", "x.wav")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.wav") && e.contains("RIFF"), "{e}");
        let mut b = encode(&Audio {
            rate: 8000,
            samples: vec![1, 2],
        });
        b[34] = 12; // 12-bit samples
        let e = parse(&b, "y.wav").unwrap_err().to_string();
        assert!(e.contains("y.wav") && e.contains("12 bits"), "{e}");
    }

    #[test]
    fn tolerates_streaming_header_with_unknown_data_size() {
        let mut b = encode(&Audio {
            rate: 8000,
            samples: vec![5, 6, 7],
        });
        b[40..44].copy_from_slice(&u32::MAX.to_le_bytes());
        assert_eq!(parse(&b, "p.wav").unwrap().samples, vec![5, 6, 7]);
    }
}
