//! Built-in material every corpus gets: the dialogue intents (`affirm`, `deny`, `cancel`), the
//! out-of-domain intent `none`, deictic reference phrases and function words per language.

use crate::lang::Lang;
use crate::spec::{REF_IT, REF_WORKPIECE};

/// Templates of the built-in intents per language (same syntax as task templates).
pub fn builtin_templates(intent: &str, lang: Lang) -> &'static [&'static str] {
    match (intent, lang) {
        ("affirm", Lang::En) => &[
            "yes [please|exactly|that is right|do it]",
            "(yeah|yep|sure|okay|ok|correct|right|exactly|affirmative|of course|absolutely|definitely)",
            "(that is|that's) (right|correct|it)",
            "yes (that is|that's) (right|correct|what i (want|meant))",
            "(go ahead|do it|sounds good|fine|perfect|great)",
            "yes go ahead",
        ],
        ("affirm", Lang::De) => &[
            "ja [bitte|genau|richtig|mach das]",
            "(jawohl|jup|klar|okay|ok|korrekt|richtig|genau|stimmt|sicher|natürlich|gerne|passt)",
            "(das ist|das stimmt|ist) (richtig|korrekt|genau)",
            "ja (das ist richtig|das stimmt|genau das|das meinte ich)",
            "(mach das|mach weiter|leg los|in ordnung|alles klar|passt so|perfekt)",
            "ja mach weiter",
        ],
        ("deny", Lang::En) => &[
            "no [thanks|that is wrong|not that]",
            "(nope|nah|wrong|incorrect|negative|not really|no way)",
            "(that is|that's) (wrong|not right|not correct|not what i (want|meant))",
            "no (that is|that's) (wrong|not it|not correct)",
            "not that one",
        ],
        ("deny", Lang::De) => &[
            "nein [danke|das ist falsch|nicht das]",
            "(nö|ne|falsch|nicht richtig|auf keinen fall|keineswegs)",
            "(das ist|das war) (falsch|nicht richtig|nicht korrekt|nicht das was ich (wollte|meinte))",
            "nein (das ist|das war) (falsch|nicht richtig)",
            "nicht (das|den|die) da",
        ],
        ("cancel", Lang::En) => &[
            "(cancel|stop|abort|forget it|never mind|nevermind) [that|it|please]",
            "(cancel|stop|abort) (the|this) (task|request|order)",
            "i (changed|have changed) my mind",
            "(please|just) (stop|cancel)",
            "do not do (that|it|anything)",
        ],
        ("cancel", Lang::De) => &[
            "(abbrechen|stopp|stop|halt|vergiss es|egal|lass es) [bitte]",
            "(brich|bricht) (das|den auftrag|die aufgabe) ab",
            "ich habe es mir anders überlegt",
            "(bitte|sofort) (abbrechen|aufhören)",
            "(mach|tu) das nicht",
        ],
        ("none", Lang::En) => &[
            "what time is it [now]",
            "what is the weather [like] [today|tomorrow]",
            "(how|how's) is (it going|your day)",
            "hello [there|robot]",
            "(hi|hey|good morning|good afternoon) [robot|everyone]",
            "tell me a joke",
            "who are you",
            "what is your name",
            "play some music",
            "i am going for lunch [now]",
            "the meeting (starts|is) at three",
            "thank you [very much]",
            "(where|when) is the (canteen|meeting|break)",
            "how many hours until (lunch|the end of the shift)",
            "can you hear me",
            "did you see the football game yesterday",
            "my coffee is cold",
            "set an alarm for seven",
            "spin around",
            "do a little dance",
            "sing (me|us) a song",
            "this is the (kitchen|office|canteen)",
            "(shut|power) yourself down",
            "what day is it today",
            "i like this song",
            "call my colleague",
            "how old are you",
            "the printer is broken again",
        ],
        ("none", Lang::De) => &[
            "wie spät ist es [jetzt]",
            "wie ist das wetter [heute|morgen]",
            "wie geht es dir [heute]",
            "hallo [roboter|zusammen]",
            "(guten morgen|guten tag|servus|moin) [roboter]",
            "erzähl mir einen witz",
            "wer bist du",
            "wie heißt du",
            "spiel [mir] musik",
            "ich gehe [jetzt] zum mittagessen",
            "das meeting ist um drei",
            "danke [schön|sehr]",
            "(wo|wann) ist die (kantine|pause|besprechung)",
            "wie lange noch bis (zur pause|feierabend)",
            "hörst du mich",
            "hast du gestern das fußballspiel gesehen",
            "mein kaffee ist kalt",
            "stell einen wecker auf sieben",
            "dreh dich im kreis",
            "tanz mal",
            "sing [mir] ein lied",
            "das hier ist die (küche|kantine)",
            "schalte dich aus",
            "welcher tag ist heute",
            "ich mag dieses lied",
            "ruf meinen kollegen an",
            "wie alt bist du",
            "der drucker ist schon wieder kaputt",
            "was gibt es heute in der kantine",
        ],
        _ => &[],
    }
}

/// Articles, possessives and prepositions (normalised, both languages): what stands before a
/// noun phrase.
pub fn is_determiner(norm: &str) -> bool {
    const WORDS: &[&str] = &[
        "the", "a", "an", "my", "your", "our", "this", "that", "these", "those", "some", "to",
        "into", "onto", "from", "at", "in", "on", "with", "for", "of", "der", "die", "das", "den",
        "dem", "des", "ein", "eine", "einen", "einem", "einer", "mein", "meine", "meinen",
        "meinem", "dein", "deine", "diese", "diesen", "dieses", "zum", "zur", "ins", "im", "am",
        "vom", "von", "zu", "auf", "an", "mit", "fur", "aus", "nach", "unser", "unsere",
    ];
    WORDS.contains(&norm)
}

/// Small words that are no names: particles, adverbs and conjunctions people put anywhere
/// ("noch eine, aber in blau", "now a cube, then…").
pub fn is_filler(norm: &str) -> bool {
    const WORDS: &[&str] = &[
        "aber",
        "auch",
        "noch",
        "mal",
        "doch",
        "jetzt",
        "dann",
        "danach",
        "nochmal",
        "gleich",
        "schon",
        "also",
        "lieber",
        "eben",
        "halt",
        "ja",
        "einfach",
        "sofort",
        "bitte",
        "gerne",
        "gern",
        "nun",
        "erst",
        "zuerst",
        "wieder",
        "bloss",
        "nur",
        "eigentlich",
        "vielleicht",
        "then",
        "now",
        "too",
        "again",
        "please",
        "just",
        "really",
        "first",
        "instead",
        "maybe",
        "actually",
        "quickly",
        "soon",
        "later",
        "next",
        "other",
        "another",
        "same",
        "one",
        "ones",
        "but",
        "or",
        "so",
        "well",
        "kindly",
        "rather",
        "eins",
        "eine",
        "einer",
        "anderen",
        "andere",
        "anderes",
        "selben",
        "gleiche",
        "gleichen",
    ];
    WORDS.contains(&norm)
}

/// Deictic reference phrases per language (normalised forms) and the value each stands for.
/// The dialogue grounds the values from its discourse memory (thesis §5.2.5).
pub fn reference_phrases(lang: Lang) -> &'static [(&'static str, &'static str)] {
    match lang {
        Lang::En => &[
            ("it", REF_IT),
            ("this one", REF_IT),
            ("that one", REF_IT),
            ("the last one", REF_IT),
            ("my current workpiece", REF_WORKPIECE),
            ("the current workpiece", REF_WORKPIECE),
            ("my workpiece", REF_WORKPIECE),
            ("the workpiece", REF_WORKPIECE),
            ("my work piece", REF_WORKPIECE),
            ("the work piece", REF_WORKPIECE),
            ("what i am working on", REF_WORKPIECE),
            ("my current piece", REF_WORKPIECE),
        ],
        Lang::De => &[
            ("es", REF_IT),
            ("ihn", REF_IT),
            ("sie", REF_IT),
            ("dieses", REF_IT),
            ("diesen", REF_IT),
            ("das letzte", REF_IT),
            ("mein aktuelles werkstuck", REF_WORKPIECE),
            ("meinem aktuellen werkstuck", REF_WORKPIECE),
            ("das aktuelle werkstuck", REF_WORKPIECE),
            ("dem aktuellen werkstuck", REF_WORKPIECE),
            ("mein werkstuck", REF_WORKPIECE),
            ("meinem werkstuck", REF_WORKPIECE),
            ("das werkstuck", REF_WORKPIECE),
            ("dem werkstuck", REF_WORKPIECE),
            ("am werkstuck", REF_WORKPIECE),
            ("ans werkstuck", REF_WORKPIECE),
        ],
    }
}

/// Reference phrases used when generating sentences (a readable subset).
pub fn generated_references(lang: Lang) -> &'static [&'static str] {
    match lang {
        Lang::En => &[
            "it",
            "that one",
            "my current workpiece",
            "the workpiece",
            "my workpiece",
        ],
        Lang::De => &[
            "es",
            "ihn",
            "mein aktuelles Werkstück",
            "das Werkstück",
            "dem Werkstück",
            "meinem Werkstück",
        ],
    }
}

/// Words after which German "sie" is the formal "you", not a reference ("können Sie …").
const SIE_FORMAL_AFTER: [&str; 11] = [
    "konnen", "konnten", "wurden", "wurde", "wollen", "mochten", "sollen", "haben", "bitte",
    "danke", "fur",
];
/// Words around which "es"/"it" is an expletive ("wäre es möglich", "gibt es", "is it possible").
const EXPLETIVE_BEFORE: [&str; 9] = [
    "ware", "ist", "gibt", "geht", "war", "wird", "is", "was", "make",
];
const EXPLETIVE_AFTER: [&str; 4] = ["moglich", "possible", "gibt", "okay"];

/// Whether the pronoun at token `i` refers to an object (rather than being the formal "Sie"
/// or an expletive "es"/"it").
pub fn is_reference_use(toks: &[crate::text::Tok], i: usize) -> bool {
    let w = toks[i].norm.as_str();
    let prev = i.checked_sub(1).map(|p| toks[p].norm.as_str());
    let next = toks.get(i + 1).map(|t| t.norm.as_str());
    match w {
        "sie" => prev.is_some_and(|p| !SIE_FORMAL_AFTER.contains(&p)),
        "es" | "it" => {
            !prev.is_some_and(|p| EXPLETIVE_BEFORE.contains(&p))
                && !next.is_some_and(|n| EXPLETIVE_AFTER.contains(&n))
        }
        _ => true,
    }
}

/// Frequent function words for language identification.
pub fn function_words(lang: Lang) -> &'static [&'static str] {
    match lang {
        Lang::En => &[
            "the", "a", "an", "to", "me", "my", "please", "can", "you", "could", "would", "it",
            "on", "onto", "of", "for", "with", "and", "is", "this", "that", "i", "need", "want",
            "get", "bring", "give", "send", "what", "yes", "no", "some", "from", "at", "in", "be",
            "should", "left", "right", "top", "bottom",
        ],
        Lang::De => &[
            "der", "die", "das", "den", "dem", "des", "ein", "eine", "einen", "einem", "mir",
            "mein", "meine", "bitte", "kannst", "du", "konntest", "wurdest", "es", "auf", "an",
            "zu", "zum", "zur", "mit", "und", "ist", "ich", "brauche", "mochte", "gib", "bring",
            "bringe", "schick", "was", "ja", "nein", "von", "im", "aus", "soll", "links", "rechts",
            "oben", "unten",
        ],
    }
}
