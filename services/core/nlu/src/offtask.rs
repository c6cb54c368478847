//! Out-of-scope robot commands made from the corpus itself: verbs that no template of the
//! corpus uses, applied to the things its tasks take ("sand the EdelGold A+", "das
//! Uhrwerk muss geschliffen werden"). Trained as `none`, they teach the model that a known
//! object alone does not make a request one of the tasks. A verb any template uses is left
//! out, so a world whose tasks paint or open keeps those verbs.

use std::collections::BTreeSet;

use crate::generate::Sample;
use crate::lang::Lang;
use crate::rng::Rng;
use crate::spec::{CorpusSpec, NUMBER_ENTITY};
use crate::text;

/// English verbs: (base form, past participle).
const EN: &[(&str, &str)] = &[
    ("sand", "sanded"),
    ("drill", "drilled"),
    ("polish", "polished"),
    ("weld", "welded"),
    ("cut", "cut"),
    ("saw", "sawn"),
    ("bend", "bent"),
    ("melt", "melted"),
    ("throw", "thrown"),
    ("rotate", "rotated"),
    ("spin", "spun"),
    ("flip", "flipped"),
    ("stack", "stacked"),
    ("count", "counted"),
    ("weigh", "weighed"),
    ("measure", "measured"),
    ("hang", "hung"),
    ("charge", "charged"),
    ("wash", "washed"),
    ("wipe", "wiped"),
    ("fold", "folded"),
    ("cook", "cooked"),
    ("heat", "heated"),
    ("freeze", "frozen"),
    ("break", "broken"),
    ("hide", "hidden"),
    ("sell", "sold"),
    ("buy", "bought"),
    ("recycle", "recycled"),
    ("scan", "scanned"),
    ("photograph", "photographed"),
    ("label", "labelled"),
    ("sort", "sorted"),
    ("shake", "shaken"),
    ("hammer", "hammered"),
    ("smash", "smashed"),
    ("engrave", "engraved"),
    ("repair", "repaired"),
    ("paint", "painted"),
    ("glue", "glued"),
    ("screw", "screwed"),
    ("clean", "cleaned"),
    ("lick", "licked"),
    ("squeeze", "squeezed"),
    ("unpack", "unpacked"),
    ("wrap", "wrapped"),
    ("dismantle", "dismantled"),
];

/// German verbs: (imperative, infinitive, past participle).
const DE: &[(&str, &str, &str)] = &[
    ("schleif", "schleifen", "geschliffen"),
    ("bohr", "bohren", "gebohrt"),
    ("polier", "polieren", "poliert"),
    ("schweiß", "schweißen", "geschweißt"),
    ("schneid", "schneiden", "geschnitten"),
    ("säg", "sägen", "gesägt"),
    ("bieg", "biegen", "gebogen"),
    ("schmilz", "schmelzen", "geschmolzen"),
    ("wirf", "werfen", "geworfen"),
    ("dreh", "drehen", "gedreht"),
    ("stapel", "stapeln", "gestapelt"),
    ("zähl", "zählen", "gezählt"),
    ("wieg", "wiegen", "gewogen"),
    ("miss", "messen", "gemessen"),
    ("häng", "hängen", "gehängt"),
    ("wasch", "waschen", "gewaschen"),
    ("wisch", "wischen", "gewischt"),
    ("falte", "falten", "gefaltet"),
    ("koch", "kochen", "gekocht"),
    ("erhitz", "erhitzen", "erhitzt"),
    ("zerbrich", "zerbrechen", "zerbrochen"),
    ("versteck", "verstecken", "versteckt"),
    ("verkauf", "verkaufen", "verkauft"),
    ("kauf", "kaufen", "gekauft"),
    ("scann", "scannen", "gescannt"),
    ("fotografier", "fotografieren", "fotografiert"),
    ("beschrifte", "beschriften", "beschriftet"),
    ("sortier", "sortieren", "sortiert"),
    ("schüttel", "schütteln", "geschüttelt"),
    ("hämmer", "hämmern", "gehämmert"),
    ("graviere", "gravieren", "graviert"),
    ("reparier", "reparieren", "repariert"),
    ("lackier", "lackieren", "lackiert"),
    ("kleb", "kleben", "geklebt"),
    ("schraub", "schrauben", "geschraubt"),
    ("putz", "putzen", "geputzt"),
    ("pack", "auspacken", "ausgepackt"),
    ("zerleg", "zerlegen", "zerlegt"),
];

fn used(words: &BTreeSet<String>, forms: &[&str]) -> bool {
    forms
        .iter()
        .flat_map(|f| text::tokenize(f))
        .any(|t| words.contains(&t.norm))
}

/// About `per_lang` sentences per language (none when the corpus has no things to name).
pub fn generate(spec: &CorpusSpec, per_lang: usize, rng: &mut Rng, out: &mut Vec<Sample>) {
    let words = crate::spec::template_words(
        spec.intents
            .iter()
            .flat_map(|i| i.templates.values().flatten())
            .map(String::as_str),
    );
    for lang in Lang::ALL {
        let things: Vec<&str> = spec
            .intents
            .iter()
            .flat_map(|i| &i.slots)
            .filter(|s| s.entity != NUMBER_ENTITY)
            .flat_map(|s| &s.values)
            .flat_map(|v| v.synonyms_for(lang))
            .collect();
        if things.is_empty() {
            continue;
        }
        let en: Vec<_> = EN.iter().filter(|(b, p)| !used(&words, &[b, p])).collect();
        let de: Vec<_> = DE
            .iter()
            .filter(|(i, n, p)| !used(&words, &[i, n, p]))
            .collect();
        for k in 0..per_lang {
            let x = things[rng.below(things.len())];
            let text = match lang {
                Lang::En if !en.is_empty() => {
                    let (v, _) = en[rng.below(en.len())];
                    // Bare commands only: the polite frames ("could you … for me") are shared
                    // with the tasks, and trained as `none` they would pull an unseen verb of a
                    // task ("fetch") there.
                    match k % 2 {
                        0 => format!("{v} the {x}"),
                        _ => format!("please {v} the {x}"),
                    }
                }
                Lang::De if !de.is_empty() => {
                    let (imp, _, _) = de[rng.below(de.len())];
                    let art = ["den", "die", "das"][rng.below(3)];
                    match k % 2 {
                        0 => format!("{imp} {art} {x}"),
                        _ => format!("bitte {imp} {art} {x}"),
                    }
                }
                _ => continue,
            };
            out.push(Sample {
                text,
                lang,
                intent: "none".to_string(),
                entities: vec![],
                template: 1000 + k % 2,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{EntityValue, IntentSpec, SlotSpec};
    use std::collections::BTreeMap;

    fn spec(template: &str) -> CorpusSpec {
        let mut synonyms = BTreeMap::new();
        synonyms.insert(Lang::En, vec!["cube".to_string()]);
        synonyms.insert(Lang::De, vec!["Würfel".to_string()]);
        let mut templates = BTreeMap::new();
        templates.insert(Lang::En, vec![template.to_string()]);
        CorpusSpec {
            intents: vec![IntentSpec {
                name: "paint_object".into(),
                templates,
                slots: vec![SlotSpec {
                    name: "object".into(),
                    entity: "thing".into(),
                    values: vec![EntityValue {
                        id: "cube".into(),
                        synonyms,
                        kind: false,
                    }],
                    references: false,
                }],
            }],
            seed: None,
        }
    }

    #[test]
    fn verbs_of_the_templates_are_never_out_of_scope() {
        let mut out = vec![];
        generate(&spec("paint {object}"), 400, &mut Rng::new(1), &mut out);
        assert!(out.len() >= 700, "{}", out.len());
        assert!(out.iter().all(|s| s.intent == "none"));
        assert!(!out
            .iter()
            .any(|s| s.text.split(' ').any(|w| w == "paint" || w == "painted")));
        // Without the task, painting is out of scope.
        let mut out = vec![];
        generate(&spec("bring me {object}"), 400, &mut Rng::new(1), &mut out);
        assert!(out.iter().any(|s| s.text.starts_with("paint ")));
        assert!(out.iter().any(|s| s.text.contains("Würfel")));
    }
}
