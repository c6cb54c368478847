//! Every sentence the dialogue says, in English and German. Kept in one place so that a new
//! language is one file and nothing the worker hears is assembled elsewhere.

use crate::lang::Lang;

/// "a, b or c" / "a, b oder c".
pub fn or_list(lang: Lang, items: &[String]) -> String {
    join(items, lang.pick("or", "oder"))
}

/// "a, b and c" / "a, b und c".
pub fn and_list(lang: Lang, items: &[String]) -> String {
    join(items, lang.pick("and", "und"))
}

fn join(items: &[String], last: &str) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., tail] => format!("{} {last} {tail}", init.join(", ")),
    }
}

/// English indefinite article for a noun phrase.
pub fn a(noun: &str) -> String {
    let vowel = noun
        .chars()
        .next()
        .is_some_and(|c| "aeiouAEIOU".contains(c));
    format!("{} {noun}", if vowel { "an" } else { "a" })
}

/// First letter upper-case (sentence start).
pub fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

/// An object by label as the sentence's subject or object: "the EdelGold B-" / "EdelGold B-".
pub fn the(lang: Lang, label: &str) -> String {
    match lang {
        Lang::En => format!("the {label}"),
        Lang::De => label.to_string(),
    }
}

pub fn rephrase(lang: Lang) -> String {
    lang.pick(
        "Sorry, I did not understand that. Could you say it differently?",
        "Entschuldigung, das habe ich nicht verstanden. Kannst du es anders formulieren?",
    )
    .into()
}

/// An unknown name: never replaced by the nearest known one.
pub fn unknown_thing(lang: Lang, said: &str) -> String {
    match lang {
        Lang::En => format!("I do not know \"{said}\": there is nothing by that name here."),
        Lang::De => format!("„{said}“ kenne ich nicht: so etwas gibt es hier nicht."),
    }
}

/// A correction of a job that already started: it is stopped first.
pub fn correcting(lang: Lang, phrase: &str) -> String {
    match lang {
        Lang::En => format!("Okay, I am stopping: {phrase}."),
        Lang::De => format!("In Ordnung, ich breche ab: {phrase}."),
    }
}

pub fn welcome(lang: Lang) -> String {
    lang.pick("You're welcome.", "Gern geschehen.").into()
}

/// Task ids as the worker hears them: "bring object, move object".
pub fn task_names(tasks: &[String]) -> String {
    tasks
        .iter()
        .map(|t| t.replace('_', " "))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A command none of the tasks does, about a known `thing` if it names one, with what is
/// possible.
pub fn no_task(lang: Lang, thing: Option<&str>, tasks: &[String]) -> String {
    let head = match (lang, thing) {
        (Lang::En, Some(t)) => format!("I cannot do that with the {t}: none of my tasks does it."),
        (Lang::En, None) => "I cannot do that: none of my tasks does it.".to_string(),
        (Lang::De, Some(t)) => {
            format!("Das kann ich mit {t} nicht: keine meiner Aufgaben macht das.")
        }
        (Lang::De, None) => "Das kann ich nicht: keine meiner Aufgaben macht das.".to_string(),
    };
    if tasks.is_empty() {
        return head;
    }
    let names = task_names(tasks);
    match lang {
        Lang::En => format!("{head} I can: {names}."),
        Lang::De => format!("{head} Ich kann: {names}."),
    }
}

pub fn cannot_do(lang: Lang, intent: &str) -> String {
    let intent = intent.replace('_', " ");
    match lang {
        Lang::En => format!("I understood \"{intent}\", but that is no task I can do. Could you say it differently?"),
        Lang::De => format!("Ich habe „{intent}“ verstanden, aber das ist keine Aufgabe, die ich ausführen kann. Kannst du es anders formulieren?"),
    }
}

pub fn confirm(lang: Lang, phrase: &str) -> String {
    match lang {
        Lang::En => format!("You want me to {phrase}?"),
        Lang::De => format!("Soll ich {phrase}?"),
    }
}

pub fn yes_or_no(lang: Lang, question: &str) -> String {
    match lang {
        Lang::En => format!("Please answer yes or no. {question}"),
        Lang::De => format!("Bitte antworte mit ja oder nein. {question}"),
    }
}

pub fn denied(lang: Lang) -> String {
    lang.pick(
        "Okay, not that. Please tell me again what you need, in other words.",
        "Gut, dann nicht. Sag mir bitte noch einmal mit anderen Worten, was du brauchst.",
    )
    .into()
}

pub fn nothing_to_confirm(lang: Lang) -> String {
    lang.pick(
        "There is nothing to confirm right now.",
        "Gerade gibt es nichts zu bestätigen.",
    )
    .into()
}

pub fn did_not_catch(lang: Lang, question: &str) -> String {
    match lang {
        Lang::En => format!("I did not catch that. {question}"),
        Lang::De => format!("Das habe ich nicht verstanden. {question}"),
    }
}

/// Fallback question for a parameter the task gives no `ask` text for.
pub fn ask_location(lang: Lang, name: &str) -> String {
    match lang {
        Lang::En => format!("Which location ({name})?"),
        Lang::De => format!("Welcher Ort ({name})?"),
    }
}

pub fn ask_instance(lang: Lang, concept_label: Option<&str>, name: &str) -> String {
    match (lang, concept_label) {
        (Lang::En, Some(c)) => format!("Which {c} ({name})?"),
        (Lang::En, None) => format!("Which object ({name})?"),
        (Lang::De, Some(c)) => format!("Welches Objekt vom Typ „{c}“ ({name})?"),
        (Lang::De, None) => format!("Welches Objekt ({name})?"),
    }
}

pub fn ask_choice(lang: Lang, name: &str, values: &[String]) -> String {
    match lang {
        Lang::En => format!("Which {name}: {}?", or_list(lang, values)),
        Lang::De => format!("Welche(r) {name}: {}?", or_list(lang, values)),
    }
}

pub fn ask_number(lang: Lang, name: &str) -> String {
    match lang {
        Lang::En => format!("What number for {name}?"),
        Lang::De => format!("Welche Zahl für {name}?"),
    }
}

pub fn ask_boolean(lang: Lang, name: &str) -> String {
    match lang {
        Lang::En => format!("{} — yes or no?", capitalise(name)),
        Lang::De => format!("{} — ja oder nein?", capitalise(name)),
    }
}

pub fn ask_text(lang: Lang, name: &str) -> String {
    match lang {
        Lang::En => format!("What should {name} be?"),
        Lang::De => format!("Was soll {name} sein?"),
    }
}

/// What a parameter expects, as a noun phrase: "a location", "a housing", "one of: ...".
pub fn expected_location(lang: Lang) -> String {
    lang.pick("a location", "ein Ort").into()
}
pub fn location_noun(lang: Lang) -> &'static str {
    lang.pick("location", "Ort")
}
pub fn expected_instance(lang: Lang, concept_label: &str) -> String {
    match lang {
        Lang::En => a(concept_label),
        Lang::De => format!("ein Objekt vom Typ „{concept_label}“"),
    }
}
pub fn expected_choice(lang: Lang, values: &[String]) -> String {
    match lang {
        Lang::En => format!("one of {}", or_list(lang, values)),
        Lang::De => format!("eins von {}", or_list(lang, values)),
    }
}
pub fn expected_number(lang: Lang) -> String {
    lang.pick("a number", "eine Zahl").into()
}
pub fn expected_boolean(lang: Lang) -> String {
    lang.pick("yes or no", "ja oder nein").into()
}

pub fn unknown_value(lang: Lang, said: &str) -> String {
    match lang {
        Lang::En => format!("I don't know \"{said}\"."),
        Lang::De => format!("„{said}“ kenne ich nicht."),
    }
}

/// "There are several: the EdelGold A+, the Berger Classic or the SilverLine C2."
pub fn which_one(lang: Lang, said: &str, names: &[String]) -> String {
    let list = or_list(lang, names);
    match lang {
        Lang::En => format!("There are several kinds of \"{said}\": {list}."),
        Lang::De => format!("Für „{said}“ gibt es mehrere: {list}."),
    }
}

/// "The Crystalclear 45mm is not a housing."
pub fn not_a(lang: Lang, label: &str, concept_label: &str) -> String {
    match lang {
        Lang::En => format!("The {label} is not {}.", a(concept_label)),
        Lang::De => format!("{label} ist nicht vom Typ „{concept_label}“."),
    }
}

/// "The ball 1 is part of the workpiece (at the shipping table); I cannot take it on its own."
pub fn part_of(lang: Lang, label: &str, whole: &str, place: Option<&str>) -> String {
    match (lang, place) {
        (Lang::En, Some(at)) => format!(
            "The {label} is part of the {whole}, which is at the {at}; I cannot take it on its own."
        ),
        (Lang::En, None) => {
            format!("The {label} is part of the {whole}; I cannot take it on its own.")
        }
        (Lang::De, Some(at)) => format!(
            "{} ist Teil von {whole}, das sich bei {at} befindet; einzeln kann ich es nicht nehmen.",
            capitalise(label)
        ),
        (Lang::De, None) => format!(
            "{} ist Teil von {whole}; einzeln kann ich es nicht nehmen.",
            capitalise(label)
        ),
    }
}

/// "The red is a colour, not a location."
pub fn wrong_kind(lang: Lang, label: &str, is: Option<&str>, expected: &str) -> String {
    match (lang, is) {
        (Lang::En, Some(is)) => format!("The {label} is {}, not {expected}.", a(is)),
        (Lang::En, None) => format!("The {label} is not {expected}."),
        (Lang::De, Some(is)) => format!(
            "{} ({is}) passt hier nicht, gefragt ist {expected}.",
            capitalise(label)
        ),
        (Lang::De, None) => format!(
            "{} passt hier nicht, gefragt ist {expected}.",
            capitalise(label)
        ),
    }
}

pub fn not_a_choice(lang: Lang, said: &str, values: &[String]) -> String {
    match lang {
        Lang::En => format!("\"{said}\" is not one of {}.", or_list(lang, values)),
        Lang::De => format!(
            "„{said}“ ist keine der Möglichkeiten {}.",
            or_list(lang, values)
        ),
    }
}

pub fn not_a_number(lang: Lang, said: &str) -> String {
    match lang {
        Lang::En => format!("\"{said}\" is not a number."),
        Lang::De => format!("„{said}“ ist keine Zahl."),
    }
}

pub fn unresolved_reference(lang: Lang, said: &str) -> String {
    match lang {
        Lang::En => format!("I don't know yet what you mean by \"{said}\"."),
        Lang::De => format!("Ich weiß noch nicht, was du mit „{said}“ meinst."),
    }
}

pub fn no_workpiece(lang: Lang) -> String {
    lang.pick(
        "You have no current workpiece yet.",
        "Du hast noch kein aktuelles Werkstück.",
    )
    .into()
}

pub fn no_free_cell(lang: Lang, direction: &str) -> String {
    match lang {
        Lang::En => {
            format!("I cannot work out a free place \"{direction}\" of the piece added last.")
        }
        Lang::De => {
            format!("Ich finde „{direction}“ vom zuletzt angefügten Teil keinen freien Platz.")
        }
    }
}

pub fn cancelled_request(lang: Lang) -> String {
    lang.pick(
        "Okay, I have cancelled that request.",
        "In Ordnung, ich habe die Anfrage abgebrochen.",
    )
    .into()
}

pub fn cancelling_job(lang: Lang, phrase: &str) -> String {
    match lang {
        Lang::En => format!("Okay, I am cancelling: {phrase}."),
        Lang::De => format!("In Ordnung, ich breche ab: {phrase}."),
    }
}

pub fn nothing_to_cancel(lang: Lang) -> String {
    lang.pick("There is nothing to cancel.", "Es gibt nichts abzubrechen.")
        .into()
}

/// "Okay: mobipick_1 brings the EdelGold B- to the workbench. About 2 minutes."
pub fn announce(lang: Lang, segments: &[String], seconds: f64) -> String {
    let what = capitalise(&and_list(lang, segments));
    let time = duration(lang, seconds);
    match lang {
        Lang::En => format!("Okay: {what}. That takes about {time}."),
        Lang::De => format!("In Ordnung: {what}. Das dauert etwa {time}."),
    }
}

pub fn announce_nothing(lang: Lang, phrase: &str) -> String {
    match lang {
        Lang::En => format!("Okay, I will {phrase}."),
        Lang::De => format!("In Ordnung, ich werde {phrase}."),
    }
}

pub fn duration(lang: Lang, seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    if s < 90 {
        let s = s.max(1);
        match lang {
            Lang::En => format!("{s} second{}", if s == 1 { "" } else { "s" }),
            Lang::De => format!("{s} Sekunde{}", if s == 1 { "" } else { "n" }),
        }
    } else {
        let m = (s + 30) / 60;
        match lang {
            Lang::En => format!("{m} minutes"),
            Lang::De => format!("{m} Minuten"),
        }
    }
}

/// A robot's part of a plan: "mobipick_1 brings the EdelGold B- to the workbench".
pub fn segment_bring(lang: Lang, robot: &str, object: &str, place: &str) -> String {
    match lang {
        Lang::En => format!("{robot} brings the {object} to the {place}"),
        Lang::De => format!("{robot} bringt {object} zum Ort „{place}“"),
    }
}
/// "Baxter and MobiPick bring the EdelGold B- to the workbench" (one robot: "brings").
pub fn segment_bring_by(lang: Lang, robots: &[String], object: &str, place: &str) -> String {
    let who = and_list(lang, robots);
    match (lang, robots.len()) {
        (_, 0 | 1) => segment_bring(lang, &who, object, place),
        (Lang::En, _) => format!("{who} bring the {object} to the {place}"),
        (Lang::De, _) => format!("{who} bringen {object} zum Ort „{place}“"),
    }
}

pub fn segment_skill(
    lang: Lang,
    robot: &str,
    skill: &str,
    object: Option<&str>,
    place: &str,
) -> String {
    let verb = skill_verb(lang, skill);
    match (lang, object) {
        // A drive without a load goes somewhere ("moves to the storage").
        (Lang::En, None) if skill == "move" => format!("{robot} {verb} to the {place}"),
        (Lang::De, None) if skill == "move" => format!("{robot} {verb} zum Ort „{place}“"),
        (Lang::En, Some(o)) => format!("{robot} {verb} the {o} at the {place}"),
        (Lang::En, None) => format!("{robot} {verb} at the {place}"),
        (Lang::De, Some(o)) => format!("{robot} {verb} {o} am Ort „{place}“"),
        (Lang::De, None) => format!("{robot} {verb} am Ort „{place}“"),
    }
}

/// Third person of a skill ("glues", "klebt"); unknown skills by name.
pub fn skill_verb(lang: Lang, skill: &str) -> String {
    let known = match (lang, skill) {
        (Lang::En, "grab") => "picks up",
        (Lang::En, "move") => "moves",
        (Lang::En, "store") => "stores",
        (Lang::En, "glue") => "glues",
        (Lang::En, "screw") => "screws",
        (Lang::En, "inspect") => "inspects",
        (Lang::En, "paint") => "paints",
        (Lang::En, "place") => "puts down",
        (Lang::En, "engrave") => "engraves",
        (Lang::De, "grab") => "greift",
        (Lang::De, "move") => "fährt",
        (Lang::De, "store") => "lädt",
        (Lang::De, "glue") => "klebt",
        (Lang::De, "screw") => "schraubt",
        (Lang::De, "inspect") => "prüft",
        (Lang::De, "paint") => "lackiert",
        (Lang::De, "place") => "legt ab",
        (Lang::De, "engrave") => "graviert",
        (Lang::En, _) => return format!("does \"{skill}\""),
        (Lang::De, _) => return format!("führt „{skill}“ aus"),
    };
    known.to_string()
}

pub fn job_done(lang: Lang, phrase: &str) -> String {
    match lang {
        Lang::En => format!("Finished: {phrase}."),
        Lang::De => format!("Erledigt: {phrase}."),
    }
}

pub fn job_failed(lang: Lang, phrase: &str, reason: &str) -> String {
    match lang {
        Lang::En => format!("That did not work ({phrase}): {reason}"),
        Lang::De => format!("Das hat nicht geklappt ({phrase}): {reason}"),
    }
}

pub fn job_exception(lang: Lang, phrase: &str, reason: &str) -> String {
    match lang {
        Lang::En => format!("I could not finish ({phrase}) and handed it over to a person: {reason}"),
        Lang::De => format!("Ich konnte das nicht abschließen ({phrase}) und habe es an einen Menschen übergeben: {reason}"),
    }
}

pub fn job_cancelled(lang: Lang, phrase: &str) -> String {
    match lang {
        Lang::En => format!("Cancelled: {phrase}."),
        Lang::De => format!("Abgebrochen: {phrase}."),
    }
}

pub fn job_replanning(lang: Lang, phrase: &str) -> String {
    match lang {
        Lang::En => format!("Something went wrong, I am re-planning the rest ({phrase})."),
        Lang::De => format!("Etwas ist schiefgegangen, ich plane den Rest neu ({phrase})."),
    }
}

pub fn submit_failed(lang: Lang, reason: &str) -> String {
    match lang {
        Lang::En => format!("I could not start that: {reason}"),
        Lang::De => format!("Ich konnte das nicht starten: {reason}"),
    }
}

pub fn no_reason(lang: Lang) -> String {
    lang.pick("no reason given.", "ohne Angabe eines Grundes.")
        .into()
}

pub fn status_idle(lang: Lang) -> String {
    lang.pick(
        "Nothing is running for you right now.",
        "Gerade läuft nichts für dich.",
    )
    .into()
}

/// One running job: "bring the EdelGold B- to you (now mobipick_1 moves)".
pub fn status_job(lang: Lang, phrase: &str, now: Option<(&str, &str)>, queued: bool) -> String {
    match (lang, now, queued) {
        (Lang::En, _, true) => format!("{phrase} (waiting in the queue)"),
        (Lang::De, _, true) => format!("{phrase} (wartet in der Warteschlange)"),
        (Lang::En, Some((robot, skill)), _) => {
            format!("{phrase} (now {robot} {})", skill_verb(lang, skill))
        }
        (Lang::De, Some((robot, skill)), _) => {
            format!("{phrase} (gerade {robot}: {})", skill_verb(lang, skill))
        }
        (Lang::En, None, _) => format!("{phrase} (in progress)"),
        (Lang::De, None, _) => format!("{phrase} (läuft)"),
    }
}

pub fn status_running(lang: Lang, jobs: &[String]) -> String {
    match lang {
        Lang::En => format!("Right now: {}.", jobs.join("; ")),
        Lang::De => format!("Gerade: {}.", jobs.join("; ")),
    }
}

pub fn status_waiting(lang: Lang, question: &str) -> String {
    match lang {
        Lang::En => format!("I am waiting for your answer: {question}"),
        Lang::De => format!("Ich warte auf deine Antwort: {question}"),
    }
}

pub fn status_planning(lang: Lang) -> String {
    lang.pick(
        "I am planning your last request.",
        "Ich plane gerade deine letzte Anfrage.",
    )
    .into()
}

pub fn manual_noted(lang: Lang, part: &str, workpiece: &str) -> String {
    match lang {
        Lang::En => format!("Noted: the {part} is now part of the {workpiece}."),
        Lang::De => format!("Notiert: {part} ist jetzt Teil von {workpiece}."),
    }
}

pub fn manual_finished(lang: Lang, workpiece: &str, finished_label: &str) -> String {
    match lang {
        Lang::En => format!("The {workpiece} is now {}.", a(finished_label)),
        Lang::De => format!(
            "{} ist jetzt fertig ({finished_label}).",
            capitalise(workpiece)
        ),
    }
}

pub fn manual_which_part(lang: Lang) -> String {
    lang.pick(
        "Which part did you attach? I could not tell.",
        "Welches Teil hast du angebracht? Das konnte ich nicht erkennen.",
    )
    .into()
}

pub fn manual_no_workpiece(lang: Lang) -> String {
    lang.pick(
        "You have no current workpiece yet, so I cannot note that.",
        "Du hast noch kein aktuelles Werkstück, deshalb kann ich das nicht vermerken.",
    )
    .into()
}

/// The worker reports joining a part that is not at hand.
pub fn manual_not_here(lang: Lang, part: &str, at: &str) -> String {
    match lang {
        Lang::En => {
            format!("The {part} is not at your place, it is at the {at}, so I have not noted it.")
        }
        Lang::De => format!(
            "{} ist nicht bei dir, sondern bei {at}; deshalb habe ich es nicht vermerkt.",
            capitalise(part)
        ),
    }
}

pub fn manual_already(lang: Lang, part: &str, workpiece: &str) -> String {
    match lang {
        Lang::En => format!("I already have the {part} noted as part of the {workpiece}."),
        Lang::De => format!(
            "{} ist bei mir schon als Teil von {workpiece} vermerkt.",
            capitalise(part)
        ),
    }
}

pub fn try_again(lang: Lang) -> String {
    lang.pick("Let's correct that.", "Lass uns das korrigieren.")
        .into()
}

/// The planner's refusal in words when it sent no sentence in the session language.
pub fn refusal_by_cause(lang: Lang, cause: &str, parameter: Option<&str>) -> Option<String> {
    let p = parameter.unwrap_or("");
    let s = match (lang, cause) {
        (Lang::En, "not_found") => format!("I could not find what you asked for ({p})."),
        (Lang::De, "not_found") => format!("Ich konnte nicht finden, was du wolltest ({p})."),
        (Lang::En, "wrong_type") => format!("That does not fit the task ({p})."),
        (Lang::De, "wrong_type") => format!("Das passt nicht zur Aufgabe ({p})."),
        (Lang::En, "not_at_location") => "The object is not where it would have to be.".to_string(),
        (Lang::De, "not_at_location") => {
            "Das Objekt ist nicht dort, wo es sein müsste.".to_string()
        }
        (Lang::En, "no_robot") => "No robot can do that right now.".to_string(),
        (Lang::De, "no_robot") => "Das kann gerade kein Roboter ausführen.".to_string(),
        (Lang::En, "missing_parameter") => format!("Something is missing ({p})."),
        (Lang::De, "missing_parameter") => format!("Es fehlt noch etwas ({p})."),
        (Lang::En, "bad_arguments") => format!("That value does not fit the task ({p})."),
        (Lang::De, "bad_arguments") => format!("Dieser Wert passt nicht zur Aufgabe ({p})."),
        (Lang::En, "unknown_task") => "I do not know that task.".to_string(),
        (Lang::De, "unknown_task") => "Diese Aufgabe kenne ich nicht.".to_string(),
        (Lang::En, "no_location") => "I found no place where this could be done.".to_string(),
        (Lang::De, "no_location") => "Ich habe keinen Ort gefunden, an dem das ginge.".to_string(),
        (Lang::En, "simulation_failed") => {
            "Trying it out on a copy of the world, every way failed.".to_string()
        }
        (Lang::De, "simulation_failed") => {
            "Beim Durchspielen auf einer Kopie der Welt ist jeder Weg gescheitert.".to_string()
        }
        (Lang::En, "rejected") => "Every robot that could do it declined.".to_string(),
        (Lang::De, "rejected") => "Jeder Roboter, der es könnte, hat abgelehnt.".to_string(),
        _ => return None,
    };
    Some(s)
}

pub fn refusal_generic(lang: Lang) -> String {
    lang.pick(
        "The planner could not make a plan for that.",
        "Dafür konnte kein Plan erstellt werden.",
    )
    .into()
}
