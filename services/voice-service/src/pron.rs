//! Pronunciations for the grammar's words. Words in the CMU dictionary keep theirs; the rest
//! (product names "EdelGold", "Crystalclear", numbers "45", codes "A3") get generated ones by
//! hand rules, in this order: numbers spoken as English words, letter+digit codes spelled,
//! compounds split into dictionary words (with -s/-es/-ing/-ed endings), and finally a small
//! letter-to-sound rule set. The result is a small dictionary file holding only the grammar's
//! vocabulary, which the decoder loads in milliseconds.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

use crate::VoiceError;

/// How a pronunciation was found (reported, so a bad one can be traced and fixed by hand).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    Dictionary,
    Number,
    Spelled,
    Compound,
    LetterToSound,
    /// A value phrase made one word ([`crate::grammar::Jsgf::with_phrases_as_words`]): its
    /// words' pronunciations in a row.
    Phrase,
}

/// The CMU pronunciation dictionary: word → pronunciations (ARPAbet, space-separated).
#[derive(Clone, Debug, Default)]
pub struct Lexicon {
    words: HashMap<String, Vec<String>>,
}

impl Lexicon {
    /// Reads a CMU-format dictionary (`word PH ON ES`, alternates as `word(2) ...`).
    pub fn load(path: &Path) -> Result<Lexicon, VoiceError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            VoiceError::Engine(format!("cannot read dictionary {}: {e}", path.display()))
        })?;
        Ok(Lexicon::parse(&text))
    }

    pub fn parse(text: &str) -> Lexicon {
        let mut words: HashMap<String, Vec<String>> = HashMap::new();
        for line in text.lines() {
            let mut it = line.split_whitespace();
            let Some(w) = it.next() else { continue };
            let phones: Vec<&str> = it.collect();
            if phones.is_empty() || w.starts_with(";;") {
                continue;
            }
            let base = w.split('(').next().unwrap_or(w).to_lowercase();
            words.entry(base).or_default().push(phones.join(" "));
        }
        Lexicon { words }
    }

    pub fn get(&self, w: &str) -> Option<&[String]> {
        self.words.get(w).map(|v| v.as_slice())
    }

    pub fn len(&self) -> usize {
        self.words.len()
    }

    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }
}

/// One word's pronunciations and where they came from.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Entry {
    pub word: String,
    pub phones: Vec<String>,
    pub source: Source,
}

/// Zero to nineteen: the NLU's own number words, so both sides spell numbers alike.
const ONES: &[&str] = skillmesh_nlu::text::EN_NUMBERS.split_at(20).0;
const TENS: [&str; 10] = [
    "", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety",
];

/// English words for 0..=9999 ("45" → "forty five").
pub fn number_words(n: u32) -> Vec<&'static str> {
    let mut out = vec![];
    if n >= 1000 {
        out.extend(number_words(n / 1000));
        out.push("thousand");
        if n.is_multiple_of(1000) {
            return out;
        }
    }
    let r = n % 1000;
    if r >= 100 {
        out.push(ONES[(r / 100) as usize]);
        out.push("hundred");
        if r.is_multiple_of(100) {
            return out;
        }
    }
    let r = r % 100;
    if r < 20 {
        if r > 0 || out.is_empty() {
            out.push(ONES[r as usize]);
        }
    } else {
        out.push(TENS[(r / 10) as usize]);
        if !r.is_multiple_of(10) {
            out.push(ONES[(r % 10) as usize]);
        }
    }
    out
}

const LETTERS: [&str; 26] = [
    "EY",
    "B IY",
    "S IY",
    "D IY",
    "IY",
    "EH F",
    "JH IY",
    "EY CH",
    "AY",
    "JH EY",
    "K EY",
    "EH L",
    "EH M",
    "EH N",
    "OW",
    "P IY",
    "K Y UW",
    "AA R",
    "EH S",
    "T IY",
    "Y UW",
    "V IY",
    "D AH B AH L Y UW",
    "EH K S",
    "W AY",
    "Z IY",
];

/// Most pronunciations of one joined phrase (each word's alternates multiply).
pub const MAX_PHRASE_VARIANTS: usize = 8;

/// Generates pronunciations for the words of a grammar.
pub struct Pronouncer<'a> {
    lex: &'a Lexicon,
}

impl<'a> Pronouncer<'a> {
    pub fn new(lex: &'a Lexicon) -> Self {
        Pronouncer { lex }
    }

    /// The pronunciations of `word` (lowercase), never empty for a word of letters/digits.
    pub fn entry(&self, word: &str) -> Option<Entry> {
        let w = word.to_lowercase();
        if w.contains(crate::grammar::PHRASE_JOINER) {
            return self.phrase(&w);
        }
        let mk = |phones: Vec<String>, source| {
            Some(Entry {
                word: w.clone(),
                phones,
                source,
            })
        };
        if let Some(p) = self.lex.get(&w) {
            let mut phones = p.to_vec();
            // "mm" in product sizes is said as the unit as often as spelled.
            if w == "mm" {
                phones = vec!["EH M EH M".into(), "M IH L AH M IY T ER".into()];
            }
            return mk(phones, Source::Dictionary);
        }
        if let Some(p) = self.number(&w) {
            return mk(vec![p], Source::Number);
        }
        if let Some(p) = self.spelled(&w) {
            return mk(p, Source::Spelled);
        }
        if let Some(p) = self.compound(&w) {
            return mk(vec![p], Source::Compound);
        }
        let p = letter_to_sound(&w)?;
        mk(vec![p], Source::LetterToSound)
    }

    /// A joined phrase: every combination of its words' pronunciations, at most
    /// [`MAX_PHRASE_VARIANTS`] (the first pronunciation of each word is always among them).
    fn phrase(&self, w: &str) -> Option<Entry> {
        let mut variants = vec![String::new()];
        for part in w
            .split(crate::grammar::PHRASE_JOINER)
            .filter(|p| !p.is_empty())
        {
            let e = self.entry(part)?;
            let mut next = vec![];
            for v in &variants {
                for p in &e.phones {
                    next.push(format!("{v} {p}").trim().to_string());
                }
            }
            // Variants with first pronunciations come first, so truncation keeps them.
            next.truncate(MAX_PHRASE_VARIANTS);
            variants = next;
        }
        (!variants[0].is_empty()).then(|| Entry {
            word: w.to_string(),
            phones: variants,
            source: Source::Phrase,
        })
    }

    fn first(&self, w: &str) -> Option<String> {
        self.lex.get(w).and_then(|p| p.first().cloned())
    }

    fn number(&self, w: &str) -> Option<String> {
        let n: u32 = w.parse().ok().filter(|n| *n < 10_000)?;
        let parts: Option<Vec<String>> = number_words(n).iter().map(|x| self.first(x)).collect();
        Some(parts?.join(" "))
    }

    /// Letter+digit codes ("a3", "b2", "s1", "40mm"): letters spelled (or a unit word), digits
    /// as a number.
    fn spelled(&self, w: &str) -> Option<Vec<String>> {
        if !w.chars().any(|c| c.is_ascii_digit()) || !w.chars().all(|c| c.is_ascii_alphanumeric()) {
            return None;
        }
        // Split into runs of digits and letters.
        let mut runs: Vec<String> = vec![];
        for c in w.chars() {
            match runs.last_mut() {
                Some(r)
                    if r.chars().next().map(|x| x.is_ascii_digit()) == Some(c.is_ascii_digit()) =>
                {
                    r.push(c)
                }
                _ => runs.push(c.to_string()),
            }
        }
        let mut variants: Vec<String> = vec![String::new()];
        for r in &runs {
            let options: Vec<String> = if r.chars().all(|c| c.is_ascii_digit()) {
                vec![self.number(r)?]
            } else if r.len() > 1 {
                // A unit or word ("mm") keeps its own pronunciations, else spell it.
                match self.entry(r) {
                    Some(e) => e.phones,
                    None => vec![spell(r)],
                }
            } else {
                vec![spell(r)]
            };
            variants = variants
                .iter()
                .flat_map(|v| {
                    options
                        .iter()
                        .map(move |o| format!("{v} {o}").trim().to_string())
                })
                .collect();
        }
        Some(variants)
    }

    /// Splits a compound into dictionary words, fewest pieces first (each piece ≥ 3 letters,
    /// the last may carry an -s/-es/-ing/-ed ending on a dictionary stem). A piece without a
    /// dictionary entry may be sounded out by the letter rules, at a cost.
    fn compound(&self, w: &str) -> Option<String> {
        let n = w.len();
        if !w.is_ascii() || n < 4 {
            return None;
        }
        // best[i] = (cost, phones) for w[..i]
        let mut best: Vec<Option<(u32, String)>> = vec![None; n + 1];
        best[0] = Some((0, String::new()));
        for i in 0..n {
            let Some((c, p)) = best[i].clone() else {
                continue;
            };
            for j in (i + 2)..=n {
                let piece = &w[i..j];
                let found = if piece.len() >= 3 || (i == 0 && j == n) {
                    self.first(piece)
                        .map(|x| (1, x))
                        .or_else(|| self.inflected(piece).map(|x| (1, x)))
                } else {
                    None
                }
                .or_else(|| {
                    if piece.len() >= 3 && j - i <= 5 {
                        letter_to_sound(piece).map(|x| (3, x))
                    } else {
                        None
                    }
                });
                if let Some((pc, ph)) = found {
                    let cand = (c + pc, format!("{p} {ph}").trim().to_string());
                    if !matches!(&best[j], Some(b) if b.0 <= cand.0) {
                        best[j] = Some(cand);
                    }
                }
            }
        }
        let (cost, phones) = best[n].clone()?;
        // All letter rules is no compound: leave it to letter_to_sound.
        (cost < 3 * ((n as u32) / 3).max(1)).then_some(phones)
    }

    /// A dictionary stem with a regular ending: "smudges", "gluing", "glued".
    fn inflected(&self, w: &str) -> Option<String> {
        let try_stems = |stem: &str, tail: &str| -> Option<String> {
            self.first(stem)
                .or_else(|| self.first(&format!("{stem}e")))
                .map(|p| format!("{p} {tail}"))
        };
        if let Some(s) = w.strip_suffix("ing") {
            return try_stems(s, "IH NG");
        }
        if let Some(s) = w.strip_suffix("es") {
            if let Some(p) = self.first(&format!("{s}e")).or_else(|| self.first(s)) {
                return Some(format!("{p} IH Z"));
            }
        }
        if let Some(s) = w.strip_suffix('s') {
            return self.first(s).map(|p| format!("{p} Z"));
        }
        if let Some(s) = w.strip_suffix("ed") {
            return try_stems(s, "D");
        }
        None
    }
}

fn spell(letters: &str) -> String {
    letters
        .chars()
        .filter_map(|c| {
            let i = (c.to_ascii_lowercase() as u8).checked_sub(b'a')? as usize;
            LETTERS.get(i).copied()
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// A deliberately small letter-to-sound rule set (German-looking names read the English way a
/// synthesizer would: "edel" → EH D AH L, "kuka" → K UW K AH, "yumi" → Y UW M IY).
pub fn letter_to_sound(w: &str) -> Option<String> {
    let chars: Vec<char> = w.chars().collect();
    if chars.is_empty() || !chars.iter().all(|c| c.is_ascii_lowercase()) {
        return None;
    }
    const DIGRAPHS: &[(&str, &str)] = &[
        ("sch", "SH"),
        ("tch", "CH"),
        ("ch", "K"),
        ("sh", "SH"),
        ("th", "TH"),
        ("ph", "F"),
        ("ck", "K"),
        ("ng", "NG"),
        ("qu", "K W"),
        ("ee", "IY"),
        ("ea", "IY"),
        ("oo", "UW"),
        ("ou", "AW"),
        ("ai", "EY"),
        ("ay", "EY"),
        ("ei", "AY"),
        ("ie", "IY"),
        ("oa", "OW"),
        ("au", "AW"),
        ("eu", "OY"),
    ];
    let mut out: Vec<&str> = vec![];
    let mut i = 0;
    let n = chars.len();
    'outer: while i < n {
        for (g, p) in DIGRAPHS {
            let gl = g.len();
            if i + gl <= n && chars[i..i + gl].iter().copied().eq(g.chars()) {
                out.push(p);
                i += gl;
                continue 'outer;
            }
        }
        let c = chars[i];
        let last = i + 1 == n;
        let vowel_count = chars.iter().filter(|c| "aeiou".contains(**c)).count();
        let p = match c {
            'a' => {
                if last {
                    "AH"
                } else {
                    "AA"
                }
            }
            'e' => {
                if last && vowel_count > 1 {
                    i += 1;
                    continue;
                }
                // Unstressed e before a final consonant: schwa ("edel" → EH D AH L).
                if i > 0 && i + 2 == n {
                    "AH"
                } else {
                    "EH"
                }
            }
            'i' => "IY",
            'o' => "OW",
            'u' => "UW",
            'y' => {
                if i == 0 {
                    "Y"
                } else {
                    "IY"
                }
            }
            'b' => "B",
            'c' => {
                if matches!(chars.get(i + 1), Some('e' | 'i' | 'y')) {
                    "S"
                } else {
                    "K"
                }
            }
            'd' => "D",
            'f' => "F",
            'g' => "G",
            'h' => "HH",
            'j' => "JH",
            'k' => "K",
            'l' => "L",
            'm' => "M",
            'n' => "N",
            'p' => "P",
            'q' => "K",
            'r' => "R",
            's' => "S",
            't' => "T",
            'v' => "V",
            'w' => "W",
            'x' => "K S",
            'z' => "Z",
            _ => return None,
        };
        // Double consonants sound once.
        if i > 0 && chars[i - 1] == c && !"aeiou".contains(c) {
            i += 1;
            continue;
        }
        out.push(p);
        i += 1;
    }
    (!out.is_empty()).then(|| out.join(" "))
}

/// The dictionary for a vocabulary: entries in word order, and the words nothing could
/// pronounce (non-letters) reported as an error naming them.
pub fn dictionary(
    vocabulary: &BTreeSet<String>,
    lex: &Lexicon,
) -> Result<BTreeMap<String, Entry>, VoiceError> {
    let p = Pronouncer::new(lex);
    let mut out = BTreeMap::new();
    let mut missing = vec![];
    for w in vocabulary {
        match p.entry(w) {
            Some(e) => {
                out.insert(w.clone(), e);
            }
            None => missing.push(w.clone()),
        }
    }
    if !missing.is_empty() {
        return Err(VoiceError::Grammar(format!(
            "no pronunciation for grammar word(s) {}",
            missing.join(", ")
        )));
    }
    Ok(out)
}

/// CMU dictionary text for the entries (`word(2)` for alternates).
pub fn dictionary_text(entries: &BTreeMap<String, Entry>) -> String {
    let mut s = String::new();
    for (w, e) in entries {
        for (i, p) in e.phones.iter().enumerate() {
            if i == 0 {
                s.push_str(&format!("{w} {p}\n"));
            } else {
                s.push_str(&format!("{w}({}) {p}\n", i + 1));
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lex() -> Lexicon {
        Lexicon::parse(
            "gold G OW L D\ncrystal K R IH S T AH L\nclear K L IH R\nsilver S IH L V ER\nline L AY N\n\
             glue G L UW\nsmudge S M AH JH\nforty F AO R T IY\nfive F AY V\none W AH N\n\
             three TH R IY\nfour F AO R\nmm M\nmm(2) EH M EH M\nwork W ER K\npiece P IY S\n\
             hundred HH AH N D R AH D\ntwo T UW\n",
        )
    }

    #[test]
    fn phrases_are_their_words_in_a_row_with_alternates_multiplied() {
        let l = lex();
        let p = Pronouncer::new(&l);
        let e = p.entry("forty_five_mm").unwrap();
        assert_eq!(e.source, Source::Phrase);
        assert_eq!(
            e.phones,
            [
                "F AO R T IY F AY V EH M EH M",
                "F AO R T IY F AY V M IH L AH M IY T ER"
            ]
        );
        let many = p.entry("mm_mm_mm_mm").unwrap();
        assert_eq!(
            many.phones.len(),
            MAX_PHRASE_VARIANTS,
            "16 combinations, capped"
        );
        assert_eq!(
            many.phones[0],
            ["EH M EH M"; 4].join(" "),
            "first readings first"
        );
        assert!(p.entry("gold_#").is_none(), "a part without pronunciation");
    }

    #[test]
    fn numbers_are_spoken_in_words() {
        assert_eq!(number_words(45), ["forty", "five"]);
        assert_eq!(number_words(0), ["zero"]);
        assert_eq!(number_words(300), ["three", "hundred"]);
        assert_eq!(
            number_words(1204),
            ["one", "thousand", "two", "hundred", "four"]
        );
        let l = lex();
        let e = Pronouncer::new(&l).entry("45").unwrap();
        assert_eq!(e.phones, ["F AO R T IY F AY V"]);
        assert_eq!(e.source, Source::Number);
    }

    #[test]
    fn codes_are_spelled_and_units_keep_both_readings() {
        let l = lex();
        let p = Pronouncer::new(&l);
        assert_eq!(p.entry("a3").unwrap().phones, ["EY TH R IY"]);
        let mm = p.entry("45mm").unwrap();
        assert_eq!(mm.source, Source::Spelled);
        assert!(
            mm.phones
                .contains(&"F AO R T IY F AY V EH M EH M".to_string()),
            "{mm:?}"
        );
        assert!(
            mm.phones.iter().any(|x| x.ends_with("M IH L AH M IY T ER")),
            "{mm:?}"
        );
    }

    #[test]
    fn compounds_split_into_dictionary_words() {
        let l = lex();
        let p = Pronouncer::new(&l);
        let c = p.entry("crystalclear").unwrap();
        assert_eq!(
            (c.source, c.phones[0].as_str()),
            (Source::Compound, "K R IH S T AH L K L IH R")
        );
        assert_eq!(
            p.entry("silverline").unwrap().phones[0],
            "S IH L V ER L AY N"
        );
        assert_eq!(p.entry("workpiece").unwrap().phones[0], "W ER K P IY S");
        // A piece without entry is sounded out, the known one kept.
        assert_eq!(p.entry("edelgold").unwrap().phones[0], "EH D AH L G OW L D");
    }

    #[test]
    fn regular_endings_attach_to_dictionary_stems() {
        let l = lex();
        let p = Pronouncer::new(&l);
        assert_eq!(p.entry("gluing").unwrap().phones[0], "G L UW IH NG");
        assert_eq!(p.entry("smudges").unwrap().phones[0], "S M AH JH IH Z");
    }

    #[test]
    fn unknown_names_get_letter_rules() {
        assert_eq!(letter_to_sound("kuka").unwrap(), "K UW K AH");
        assert_eq!(letter_to_sound("yumi").unwrap(), "Y UW M IY");
        assert_eq!(letter_to_sound("schmidt").unwrap(), "SH M IY D T");
        assert!(letter_to_sound("ß").is_none());
    }

    #[test]
    fn dictionary_lists_alternates_and_names_unpronounceable_words() {
        let l = lex();
        let v: BTreeSet<String> = ["gold", "mm"].iter().map(|s| s.to_string()).collect();
        let d = dictionary(&v, &l).unwrap();
        let t = dictionary_text(&d);
        assert!(t.contains("gold G OW L D\n") && t.contains("mm(2) "), "{t}");
        let v: BTreeSet<String> = ["gold", "größe"].iter().map(|s| s.to_string()).collect();
        let e = dictionary(&v, &l).unwrap_err().to_string();
        assert!(e.contains("größe"), "{e}");
    }
}
