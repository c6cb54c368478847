//! The three confidence bands of thesis §5.2.3.

/// Above this the intent is taken without asking.
pub const ACCEPT_ABOVE: f64 = 0.8;
/// Below this (or intent `none`) the worker is asked to say it differently; in between the
/// system says what it understood and waits for yes/no.
pub const CONFIRM_FROM: f64 = 0.5;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Band {
    Accept,
    Confirm,
    Rephrase,
}

/// The NLU probability combined with the speech recognizer's: both must be right, so the
/// product (an ASR confidence of `None` — typed text — counts as certain).
pub fn combined(nlu: f64, asr: Option<f64>) -> f64 {
    let asr = asr.unwrap_or(1.0);
    (nlu.clamp(0.0, 1.0)) * asr.clamp(0.0, 1.0)
}

pub fn band(intent: &str, confidence: f64) -> Band {
    if intent.is_empty() || intent == "none" || confidence < CONFIRM_FROM {
        Band::Rephrase
    } else if confidence > ACCEPT_ABOVE {
        Band::Accept
    } else {
        Band::Confirm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_follow_the_thesis_thresholds() {
        for (intent, c, want) in [
            ("bring_object", 0.95, Band::Accept),
            ("bring_object", 0.81, Band::Accept),
            ("bring_object", 0.8, Band::Confirm),
            ("bring_object", 0.65, Band::Confirm),
            ("bring_object", 0.5, Band::Confirm),
            ("bring_object", 0.49, Band::Rephrase),
            ("none", 0.99, Band::Rephrase),
            ("", 0.99, Band::Rephrase),
        ] {
            assert_eq!(band(intent, c), want, "{intent} {c}");
        }
    }

    #[test]
    fn speech_confidence_lowers_the_band() {
        assert_eq!(band("x", combined(0.9, None)), Band::Accept);
        assert_eq!(band("x", combined(0.9, Some(0.8))), Band::Confirm);
        assert_eq!(band("x", combined(0.9, Some(0.4))), Band::Rephrase);
    }
}
