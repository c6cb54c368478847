//! Tokenisation and normalisation shared by training and parsing, so both see the same forms.
//! Offsets are in characters (Unicode scalar values) into the original text.

use rust_stemmers::{Algorithm, Stemmer};

use crate::lang::Lang;

/// One token of an utterance.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tok {
    /// Lowercased, umlauts folded (ä→a, ß→ss), as matched against synonyms.
    pub norm: String,
    /// First character (inclusive).
    pub start: usize,
    /// Last character (exclusive).
    pub end: usize,
}

/// Lowercases and folds German special letters so "Würfel", "WÜRFEL" and "Wurfel" meet.
pub fn fold(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        for l in c.to_lowercase() {
            match l {
                'ä' | 'à' | 'á' | 'â' => out.push('a'),
                'ö' | 'ó' | 'ò' | 'ô' => out.push('o'),
                'ü' | 'ú' | 'ù' | 'û' => out.push('u'),
                'é' | 'è' | 'ê' => out.push('e'),
                'ß' => out.push_str("ss"),
                other => out.push(other),
            }
        }
    }
    out
}

/// Splits into word tokens: runs of letters/digits; a trailing `+`/`-` directly after a word
/// and before a break stays with it ("B-", "B+"); other punctuation separates.
pub fn tokenize(text: &str) -> Vec<Tok> {
    let chars: Vec<char> = text.chars().collect();
    let mut toks = vec![];
    let mut i = 0;
    while i < chars.len() {
        if !chars[i].is_alphanumeric() {
            i += 1;
            continue;
        }
        let start = i;
        while i < chars.len() && chars[i].is_alphanumeric() {
            i += 1;
        }
        // "3.5" / "3,5" numbers stay one token.
        while i + 1 < chars.len()
            && (chars[i] == '.' || chars[i] == ',')
            && chars[i - 1].is_ascii_digit()
            && chars[i + 1].is_ascii_digit()
        {
            i += 1;
            while i < chars.len() && chars[i].is_alphanumeric() {
                i += 1;
            }
        }
        if i < chars.len()
            && (chars[i] == '+' || chars[i] == '-')
            && (i + 1 == chars.len() || !chars[i + 1].is_alphanumeric())
        {
            i += 1;
        }
        let raw: String = chars[start..i].iter().collect();
        toks.push(Tok {
            norm: fold(&raw),
            start,
            end: i,
        });
    }
    toks
}

/// Stems a normalised token for `lang` (Snowball).
pub fn stem(lang: Lang, norm: &str) -> String {
    let alg = match lang {
        Lang::En => Algorithm::English,
        Lang::De => Algorithm::German,
    };
    Stemmer::create(alg).stem(norm).into_owned()
}

/// Character offsets → the substring of `text`.
pub fn slice_chars(text: &str, start: usize, end: usize) -> String {
    text.chars()
        .skip(start)
        .take(end.saturating_sub(start))
        .collect()
}

/// English number words, zero to twenty (the speech side spells numbers with them too).
pub const EN_NUMBERS: [&str; 21] = [
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
    "thirteen",
    "fourteen",
    "fifteen",
    "sixteen",
    "seventeen",
    "eighteen",
    "nineteen",
    "twenty",
];
const DE_NUMBERS: [&str; 21] = [
    "null", "eins", "zwei", "drei", "vier", "funf", "sechs", "sieben", "acht", "neun", "zehn",
    "elf", "zwolf", "dreizehn", "vierzehn", "funfzehn", "sechzehn", "siebzehn", "achtzehn",
    "neunzehn", "zwanzig",
];

/// The number a normalised token denotes, if any ("2", "two", "zwei", "zwo", "a dozen" is not).
/// The articles "a"/"ein" are deliberately not numbers.
pub fn number_value(norm: &str) -> Option<u64> {
    if !norm.is_empty() && norm.len() <= 9 && norm.chars().all(|c| c.is_ascii_digit()) {
        return norm.parse().ok();
    }
    if norm == "zwo" || norm == "couple" {
        return Some(2);
    }
    if norm == "dozen" || norm == "dutzend" {
        return Some(12);
    }
    EN_NUMBERS
        .iter()
        .position(|w| *w == norm)
        .or_else(|| DE_NUMBERS.iter().position(|w| *w == norm))
        .map(|i| i as u64)
}

/// Number words of a language 1..=n (for generating sentences with numbers).
pub fn number_word(lang: Lang, n: usize) -> &'static str {
    match lang {
        Lang::En => EN_NUMBERS[n.min(20)],
        Lang::De => DE_NUMBERS[n.min(20)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_keep_char_offsets_and_grade_suffixes() {
        let text = "Bring mir den Würfel, EdelGold B- bitte!";
        let toks = tokenize(text);
        let norms: Vec<&str> = toks.iter().map(|t| t.norm.as_str()).collect();
        assert_eq!(
            norms,
            ["bring", "mir", "den", "wurfel", "edelgold", "b-", "bitte"]
        );
        assert_eq!(slice_chars(text, toks[3].start, toks[3].end), "Würfel");
        assert_eq!(slice_chars(text, toks[5].start, toks[5].end), "B-");
    }

    #[test]
    fn hyphenated_words_split_and_decimals_stay() {
        let norms: Vec<String> = tokenize("leather-band 3.5 mm")
            .into_iter()
            .map(|t| t.norm)
            .collect();
        assert_eq!(norms, ["leather", "band", "3.5", "mm"]);
    }

    #[test]
    fn numbers_in_both_languages() {
        assert_eq!(number_value("two"), Some(2));
        assert_eq!(number_value(&fold("fünf")), Some(5));
        assert_eq!(number_value("12"), Some(12));
        assert_eq!(number_value("ein"), None);
        assert_eq!(number_value("a"), None);
    }

    #[test]
    fn german_stems_meet_inflections() {
        assert_eq!(stem(Lang::De, "roten"), stem(Lang::De, "rot"));
        assert_eq!(stem(Lang::De, "rote"), stem(Lang::De, "rot"));
        assert_eq!(stem(Lang::En, "screws"), stem(Lang::En, "screw"));
    }
}
