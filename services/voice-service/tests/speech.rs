//! Real speech through the real recognizer: sentences spoken by espeak-ng, recognized by
//! pocketsphinx against the NLU's grammar for the MRK4.0 KB. Needs the Debian packages
//! `espeak-ng pocketsphinx pocketsphinx-en-us`; without them each test says so and passes,
//! unless SKILLMESH_VOICE_REQUIRE=1 (CI sets it) makes a missing package a failure.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use skillmesh_nlu::model::Model;
use skillmesh_voice_service::bench::{add_noise, score_words, Voice};
use skillmesh_voice_service::{offline, wav, Listen, ModelPaths, Recognizer};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tools_present() -> bool {
    let ok = Voice::EspeakUs.available() && ModelPaths::en_us().check().is_ok();
    if !ok {
        assert!(
            std::env::var_os("SKILLMESH_VOICE_REQUIRE").is_none(),
            "espeak-ng or pocketsphinx-en-us missing and SKILLMESH_VOICE_REQUIRE is set"
        );
        eprintln!("skipped: install espeak-ng pocketsphinx pocketsphinx-en-us");
    }
    ok
}

fn nlu() -> &'static (String, Model) {
    static NLU: OnceLock<(String, Model)> = OnceLock::new();
    NLU.get_or_init(|| {
        offline::nlu_for(&repo().join("kb/mrk40"), &repo().join("tasks/mrk40")).unwrap()
    })
}

fn recognizer(jsgf: &str) -> Recognizer {
    let mut r = Recognizer::new(&ModelPaths::en_us()).unwrap();
    r.set_grammar(jsgf).unwrap();
    r
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "skillmesh-voice-test-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn spoken(text: &str, voice: Voice, dir: &Path, name: &str) -> wav::Audio {
    let p = dir.join(format!("{name}.wav"));
    voice.synthesize(text, &p).unwrap();
    wav::for_model(&std::fs::read(&p).unwrap(), name).unwrap()
}

#[test]
fn the_first_steps_of_the_watch_session_are_understood_from_speech() {
    if !tools_present() {
        return;
    }
    let (jsgf, model) = nlu();
    let mut r = recognizer(jsgf);
    let dir = scratch("steps");
    for (i, s) in [
        "please bring me the edelgold b minus",
        "i need a precise clock a3",
    ]
    .iter()
    .enumerate()
    {
        let a = spoken(s, Voice::EspeakUs, &dir, &format!("s{i}"));
        let got = r.recognize(&a, &Listen::Command).unwrap();
        assert!(got.accepted, "{s:?} rejected: {got:?}");
        assert!(
            offline::same_command(model, s, &got.text),
            "{s:?} heard as {:?}",
            got.text
        );
        assert!(got.confidence > 0.5 && got.confidence <= 1.0, "{got:?}");
        assert_eq!(got.search, "command");
    }
}

#[test]
fn off_command_speech_is_rejected_not_forced_into_a_command() {
    if !tools_present() {
        return;
    }
    let mut r = recognizer(&nlu().0);
    let dir = scratch("off");
    for (i, s) in [
        "what time is it",
        "hello how are you doing",
        "did you see the game last night",
    ]
    .iter()
    .enumerate()
    {
        let a = spoken(s, Voice::EspeakUs, &dir, &format!("o{i}"));
        let got = r.recognize(&a, &Listen::Command).unwrap();
        assert!(
            !got.accepted && got.text.is_empty(),
            "{s:?} taken as {:?}",
            got.text
        );
        assert!(got.garbage_phones > 0, "{got:?}");
        assert!(got.confidence < r.calibration.min_confidence, "{got:?}");
    }
}

#[test]
fn an_awaited_parameter_narrows_recognition_to_its_values_and_answers() {
    if !tools_present() {
        return;
    }
    let mut r = recognizer(&nlu().0);
    let dir = scratch("narrow");
    let a = spoken("the edelgold b minus", Voice::EspeakUs, &dir, "value");
    let got = r
        .recognize(&a, &Listen::Parameter("object".into()))
        .unwrap();
    assert_eq!(got.search, "parameter:object");
    assert!(got.accepted, "{got:?}");
    assert!(got.text.ends_with("edelgold b minus"), "{got:?}");
    let yes = spoken("yes", Voice::EspeakUs, &dir, "yes");
    let got = r.recognize(&yes, &Listen::Answer).unwrap();
    assert_eq!(
        (got.search.as_str(), got.text.as_str(), got.accepted),
        ("answer", "yes", true),
        "{got:?}"
    );
    // A parameter no rule holds falls back to the whole command grammar.
    let got = r
        .recognize(&a, &Listen::Parameter("colour".into()))
        .unwrap();
    assert_eq!(got.search, "command");
}

#[test]
fn a_new_grammar_makes_new_products_speakable() {
    if !tools_present() {
        return;
    }
    // As after a KB change: the NLU's grammar with two more products in its object list.
    let old = nlu().0.clone();
    let rule = "<bring_object__object> = ";
    assert!(old.contains(rule), "the NLU grammar has no {rule}");
    let new = old.replace(rule, &format!("{rule}golden anchor housing | zyrkonia | "));
    let mut r = recognizer(&old);
    let dir = scratch("update");
    let a = spoken(
        "bring me the golden anchor housing",
        Voice::EspeakUs,
        &dir,
        "p",
    );
    let before = r.recognize(&a, &Listen::Command).unwrap();
    assert!(!before.text.contains("golden anchor"), "{before:?}");
    r.set_grammar(&new).unwrap();
    let after = r.recognize(&a, &Listen::Command).unwrap();
    assert!(
        after.accepted && after.text.ends_with("golden anchor housing"),
        "{after:?}"
    );
    // The invented name got a generated pronunciation (`zyrkonia`: a value of one word).
    let z = &r.entries()["zyrkonia"];
    assert_ne!(z.source, skillmesh_voice_service::pron::Source::Dictionary);
    assert!(
        r.dictionary_text().contains("zyrkonia "),
        "{}",
        r.dictionary_text()
    );
    // And the old vocabulary still decodes after the dictionary changed.
    let b = spoken("i need a precise clock a3", Voice::EspeakUs, &dir, "q");
    assert!(r
        .recognize(&b, &Listen::Command)
        .unwrap()
        .text
        .contains("precise clock"));
}

#[test]
fn noisy_commands_are_understood_or_rejected_never_mistaken() {
    if !tools_present() {
        return;
    }
    let (jsgf, model) = nlu();
    let mut r = recognizer(jsgf);
    let dir = scratch("noise");
    let mut heard = vec![];
    for (i, s) in [
        "hand me the appropriate screws",
        "bring me the berger classic housing",
        "i need the silverline c2 housing",
    ]
    .iter()
    .enumerate()
    {
        let clean = spoken(s, Voice::EspeakUs, &dir, &format!("n{i}"));
        // Resampled first, so the noise is white within the model's band.
        for snr in [20.0, 10.0] {
            let noisy = add_noise(&clean, snr, i as u64 + 1);
            let got = r.recognize(&noisy, &Listen::Command).unwrap();
            if got.accepted {
                assert!(
                    offline::same_command(model, s, &got.text),
                    "{s:?} at {snr} dB heard as {:?}",
                    got.text
                );
                heard.push((snr, score_words(&got.text) == score_words(s)));
            } else {
                assert!(got.text.is_empty(), "{got:?}");
            }
        }
    }
    eprintln!("accepted (snr, word for word): {heard:?}");
    assert!(
        heard.iter().filter(|(snr, _)| *snr == 20.0).count() >= 2,
        "at 20 dB most commands are understood: {heard:?}"
    );
}

#[test]
fn audio_at_another_rate_is_refused_by_the_recognizer() {
    if !tools_present() {
        return;
    }
    let mut r = recognizer(&nlu().0);
    let a = wav::Audio {
        rate: 8000,
        samples: vec![0; 8000],
    };
    let e = r.recognize(&a, &Listen::Command).unwrap_err().to_string();
    assert!(e.contains("8000 Hz"), "{e}");
}

#[test]
fn system_lines_are_spoken_in_the_session_language_to_a_wav_file() {
    if !tools_present() {
        return;
    }
    use skillmesh_voice_service::tts::{speak, Output, Voice as TtsVoice};
    let dir = scratch("tts");
    let mut seconds = vec![];
    for (lang, text) in [
        ("en", "Finished: bring the EdelGold B- to you."),
        ("de", "Fertig: die EdelGold B- ist da."),
    ] {
        let p = dir.join(format!("{lang}.wav"));
        speak(text, lang, &TtsVoice::default(), &Output::Wav(&p)).unwrap();
        let a = wav::parse(&std::fs::read(&p).unwrap(), lang).unwrap();
        seconds.push(a.seconds());
    }
    assert!(seconds.iter().all(|s| *s > 1.0), "{seconds:?}");
    // Speech output is heard again by the recognizer as the command it names.
    let p = dir.join("again.wav");
    speak(
        "i need a precise clock a3",
        "en",
        &TtsVoice::default(),
        &Output::Wav(&p),
    )
    .unwrap();
    let got = recognizer(&nlu().0)
        .recognize(
            &wav::for_model(&std::fs::read(&p).unwrap(), "again").unwrap(),
            &Listen::Command,
        )
        .unwrap();
    assert!(got.text.contains("precise clock"), "{got:?}");
}

/// Our senone scorer (`fastgmm`) gives the library's scores bit for bit: the senone logs of
/// two phone loops (every senone scored; the second with `-topn 2 -ds 2`) and of a grammar
/// decoder (`-compallsen no`: the active senones only) over a clean command and noisy
/// off-command speech in a row, whole-utterance and block-wise, are the same bytes whichever
/// scores them, and so are the hypotheses.
#[test]
#[cfg(target_arch = "x86_64")]
fn our_senone_scores_are_the_librarys_bit_for_bit() {
    use skillmesh_voice_service::sphinx::{Decoder, Scoring};
    if !tools_present() {
        return;
    }
    let dir = scratch("scorer");
    let clean = spoken(
        "please bring me the edelgold b minus",
        Voice::EspeakUs,
        &dir,
        "clean",
    );
    let off = add_noise(
        &spoken("what time is it", Voice::EspeakUsM3, &dir, "off"),
        10.0,
        7,
    );
    let model = ModelPaths::en_us();
    let words = [
        "please", "bring", "me", "the", "gold", "what", "time", "is", "it",
    ];
    let dict: String = std::fs::read_to_string(&model.dict)
        .unwrap()
        .lines()
        .filter(|l| words.contains(&l.split_whitespace().next().unwrap_or("")))
        .map(|l| format!("{l}\n"))
        .collect();
    let dict_path = dir.join("words.dict");
    std::fs::write(&dict_path, dict).unwrap();
    let jsgf =
        "#JSGF V1.0;\ngrammar g;\npublic <s> = please bring me the gold | what time is it;\n";
    let mut hyps = vec![];
    for (name, scoring) in [("library", Scoring::Library), ("fast", Scoring::Fast)] {
        let logs = |what: &str| {
            let d = dir.join(name).join(what);
            std::fs::create_dir_all(&d).unwrap();
            d.display().to_string()
        };
        // The bench's phone loop, a coarser one (two Gaussians, the top-N searched anew at
        // every second frame only) and a grammar search.
        let (loop_logs, coarse_logs, grammar_logs) =
            (logs("loop"), logs("coarse"), logs("grammar"));
        let settings: [(&str, Vec<&str>); 3] = [
            (
                "loop",
                vec![
                    "-allphone_ci",
                    "yes",
                    "-topn",
                    "3",
                    "-senlogdir",
                    &loop_logs,
                ],
            ),
            (
                "loop",
                vec![
                    "-allphone_ci",
                    "yes",
                    "-topn",
                    "2",
                    "-ds",
                    "2",
                    "-senlogdir",
                    &coarse_logs,
                ],
            ),
            ("g", vec!["-compallsen", "no", "-senlogdir", &grammar_logs]),
        ];
        let mut decoders = vec![];
        for (search, args) in &settings {
            let mut d = Decoder::with_scoring(&model, &dict_path, args, scoring).unwrap();
            if *search == "g" {
                d.set_jsgf("g", jsgf).unwrap();
            } else {
                d.set_phone_loop(search).unwrap();
            }
            assert_eq!(
                d.fast_scoring(),
                scoring == Scoring::Fast,
                "{name}: our scorer installed only when asked for"
            );
            decoders.push((d, *search));
        }
        let mut got = vec![];
        for (audio, whole, new_stream) in [
            (&clean, true, true),
            (&off, true, false),
            (&clean, false, false),
        ] {
            for (d, search) in &mut decoders {
                let h = d.decode(search, &audio.samples, whole, new_stream).unwrap();
                got.push((h.text, h.score, h.segments));
            }
        }
        hyps.push(got);
    }
    assert_eq!(hyps[0], hyps[1], "the same paths and scores");
    for what in ["loop", "coarse", "grammar"] {
        let files = |name: &str| {
            let mut v: Vec<_> = std::fs::read_dir(dir.join(name).join(what))
                .unwrap()
                .map(|e| e.unwrap().path())
                .collect();
            v.sort();
            v
        };
        let (lib, fast) = (files("library"), files("fast"));
        assert_eq!(lib.len(), 3, "{what}: one senone log per utterance");
        assert_eq!(lib.len(), fast.len());
        for (a, b) in lib.iter().zip(&fast) {
            let (a_bytes, b_bytes) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
            assert!(a_bytes.len() > 10_000, "{}: a real log", a.display());
            assert!(
                a_bytes == b_bytes,
                "{what}: {} and {} differ",
                a.display(),
                b.display()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
