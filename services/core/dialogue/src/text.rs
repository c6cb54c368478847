//! Small text helpers for the intent-free recognisers (status, cancel, manual work, pronouns).

/// Lower-case words, punctuation removed (umlauts kept; ß kept).
pub fn words(text: &str) -> Vec<String> {
    text.to_lowercase()
        .split(|c: char| !(c.is_alphanumeric() || c == '\'' || c == '-'))
        .filter(|w| !w.is_empty())
        .map(|w| w.trim_matches('\'').to_string())
        .filter(|w| !w.is_empty())
        .collect()
}

/// The words joined by single spaces, with a space at both ends, so that ` phrase ` finds
/// whole words only.
pub fn padded(text: &str) -> String {
    format!(" {} ", words(text).join(" "))
}

/// Whether the padded text contains one of the phrases as whole words.
pub fn has_phrase(padded: &str, phrases: &[&str]) -> bool {
    phrases.iter().any(|p| padded.contains(&format!(" {p} ")))
}

/// Whether any word starts or ends with one of the stems ("eingeschraubt" ends with "geschraubt").
pub fn has_word_part(words: &[String], parts: &[&str]) -> bool {
    words
        .iter()
        .any(|w| parts.iter().any(|p| w.ends_with(p) || w.starts_with(p)))
}

/// "GraspableEntity" → "graspable entity"; "finished_watch" → "finished watch".
pub fn humanise(id: &str) -> String {
    let mut out = String::new();
    for (i, c) in id.chars().enumerate() {
        if c == '_' {
            out.push(' ');
        } else if c.is_uppercase() && i > 0 && !out.ends_with(' ') {
            out.push(' ');
            out.extend(c.to_lowercase());
        } else {
            out.extend(c.to_lowercase());
        }
    }
    out
}

/// "finished_wristwatch" → "FinishedWristwatch", "ball" → "Ball".
pub fn camel(id: &str) -> String {
    id.split(['_', ' ', '-'])
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next()
                .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_and_phrases() {
        assert_eq!(
            words("Done, the band is ON!"),
            vec!["done", "the", "band", "is", "on"]
        );
        let p = padded("What are you doing?");
        assert!(has_phrase(&p, &["what are you doing"]));
        assert!(!has_phrase(
            &padded("what are you doingx"),
            &["what are you doing"]
        ));
        assert!(has_word_part(
            &words("Ich habe es eingeschraubt"),
            &["geschraubt"]
        ));
    }

    #[test]
    fn names() {
        assert_eq!(humanise("GraspableEntity"), "graspable entity");
        assert_eq!(humanise("finished_watch"), "finished watch");
        assert_eq!(camel("finished_wristwatch"), "FinishedWristwatch");
        assert_eq!(camel("ball"), "Ball");
    }
}
