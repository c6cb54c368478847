//! A minimal binding of the pocketsphinx library that Debian ships (0.8+5prealpha,
//! `libpocketsphinx.so.3` + `libsphinxbase.so.3`), loaded at run time.
//!
//! Why our own binding: the `pocketsphinx` 0.6 crate declares the older 0.8 signatures
//! (`ps_start_utt(ps, uttid)`, `ps_get_hyp(ps, &score, &uttid)`), which corrupt the stack on the
//! 5prealpha library. Why loaded at run time (dlopen) rather than linked: every crate that
//! depends on the voice service (the `skillmesh` binary) would otherwise need the `-dev`
//! package to build; this way the workspace builds anywhere and only a voice service started on
//! a machine without pocketsphinx fails, with a message saying which package is missing.
//! Why in-process rather than a helper process: a decoder lives as long as the service, so the
//! model is loaded once, and audio does not cross another pipe.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};

use libloading::Library;

use crate::VoiceError;

type CmdLnParseR =
    unsafe extern "C" fn(*mut c_void, *const c_void, i32, *const *const c_char, i32) -> *mut c_void;
type PsArgs = unsafe extern "C" fn() -> *const c_void;
type ErrSetLogfp = unsafe extern "C" fn(*mut c_void);
type PsInit = unsafe extern "C" fn(*mut c_void) -> *mut c_void;
type PsFree = unsafe extern "C" fn(*mut c_void) -> c_int;
type CmdLnFreeR = unsafe extern "C" fn(*mut c_void) -> c_int;
type PsLoadDict =
    unsafe extern "C" fn(*mut c_void, *const c_char, *const c_char, *const c_char) -> c_int;
type PsSetJsgfString = unsafe extern "C" fn(*mut c_void, *const c_char, *const c_char) -> c_int;
type FsgModelReadfile = unsafe extern "C" fn(*const c_char, *mut c_void, f32) -> *mut c_void;
type FsgModelFree = unsafe extern "C" fn(*mut c_void) -> c_int;
type PsSetFsg = unsafe extern "C" fn(*mut c_void, *const c_char, *mut c_void) -> c_int;
type PsSetSearch = unsafe extern "C" fn(*mut c_void, *const c_char) -> c_int;
type PsStartStream = unsafe extern "C" fn(*mut c_void) -> c_int;
type PsStartUtt = unsafe extern "C" fn(*mut c_void) -> c_int;
type PsEndUtt = unsafe extern "C" fn(*mut c_void) -> c_int;
type PsProcessRaw = unsafe extern "C" fn(*mut c_void, *const i16, usize, c_int, c_int) -> c_int;
type PsGetHyp = unsafe extern "C" fn(*mut c_void, *mut i32) -> *const c_char;
type PsGetNFrames = unsafe extern "C" fn(*mut c_void) -> c_int;
type PsGetLogmath = unsafe extern "C" fn(*mut c_void) -> *mut c_void;
type PsSetAllphoneFile = unsafe extern "C" fn(*mut c_void, *const c_char, *const c_char) -> c_int;
type PsSegIter = unsafe extern "C" fn(*mut c_void) -> *mut c_void;
type PsSegNext = unsafe extern "C" fn(*mut c_void) -> *mut c_void;
type PsSegWord = unsafe extern "C" fn(*mut c_void) -> *const c_char;
type PsSegFrames = unsafe extern "C" fn(*mut c_void, *mut c_int, *mut c_int);
type PsSegProb = unsafe extern "C" fn(*mut c_void, *mut i32, *mut i32, *mut i32) -> i32;
type PsDecodeSenscr = unsafe extern "C" fn(*mut c_void, *mut c_void) -> c_int;
/// `int ptm_mgau_frame_eval(ps_mgau_t *, int16 *senone_scores, uint8 *senone_active,
/// int32 n_senone_active, mfcc_t **featbuf, int32 frame, int32 compallsen)`.
pub type FrameEval =
    unsafe extern "C" fn(*mut c_void, *mut i16, *const u8, i32, *const *const f32, i32, i32) -> i32;

/// Our senone scorer (x86-64 only; elsewhere the library's scores).
#[cfg(target_arch = "x86_64")]
type Fast = crate::fastgmm::FastPtm;
#[cfg(not(target_arch = "x86_64"))]
type Fast = ();

// The C library's stdio, for the one entry point that takes a `FILE *` (std links libc).
extern "C" {
    fn fopen(path: *const c_char, mode: *const c_char) -> *mut c_void;
    fn fclose(f: *mut c_void) -> c_int;
}

/// The library's entry points, resolved once.
struct Api {
    cmd_ln_parse_r: CmdLnParseR,
    cmd_ln_free_r: CmdLnFreeR,
    err_set_logfp: ErrSetLogfp,
    ps_args: PsArgs,
    ps_init: PsInit,
    ps_free: PsFree,
    ps_load_dict: PsLoadDict,
    ps_set_jsgf_string: PsSetJsgfString,
    ps_set_search: PsSetSearch,
    ps_set_fsg: PsSetFsg,
    fsg_model_readfile: FsgModelReadfile,
    fsg_model_free: FsgModelFree,
    ps_start_stream: PsStartStream,
    ps_start_utt: PsStartUtt,
    ps_end_utt: PsEndUtt,
    ps_process_raw: PsProcessRaw,
    ps_get_hyp: PsGetHyp,
    ps_get_n_frames: PsGetNFrames,
    ps_get_logmath: PsGetLogmath,
    ps_set_allphone_file: PsSetAllphoneFile,
    ps_seg_iter: PsSegIter,
    ps_seg_next: PsSegNext,
    ps_seg_word: PsSegWord,
    ps_seg_frames: PsSegFrames,
    ps_seg_prob: PsSegProb,
    ps_decode_senscr: PsDecodeSenscr,
    /// The library's senone scorer (None if not exported): `fastgmm` replaces it.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    ptm_mgau_frame_eval: Option<FrameEval>,
    // Keep the libraries loaded for as long as the pointers above are used.
    _ps: Library,
    _sb: Library,
}

const PS_LIBS: &[&str] = &["libpocketsphinx.so.3", "libpocketsphinx.so"];
const SB_LIBS: &[&str] = &["libsphinxbase.so.3", "libsphinxbase.so"];
const INSTALL_HINT: &str = "install the Debian packages `pocketsphinx pocketsphinx-en-us`";

fn open(names: &[&str]) -> Result<Library, VoiceError> {
    let mut last = String::new();
    for n in names {
        // SAFETY: loading a C library runs its initialisers; pocketsphinx's have no side effects.
        match unsafe { Library::new(n) } {
            Ok(l) => return Ok(l),
            Err(e) => last = e.to_string(),
        }
    }
    Err(VoiceError::Engine(format!(
        "cannot load {}: {last} ({INSTALL_HINT})",
        names[0]
    )))
}

macro_rules! sym {
    ($lib:expr, $name:literal) => {{
        // SAFETY: the type alias matches the declaration in the 5prealpha headers.
        let s = unsafe { $lib.get(concat!($name, "\0").as_bytes()) }.map_err(|e| {
            VoiceError::Engine(format!(
                "pocketsphinx has no `{}`: {e} (expected the 5prealpha library Debian ships)",
                $name
            ))
        })?;
        *s
    }};
}

impl Api {
    fn load() -> Result<Api, VoiceError> {
        let sb = open(SB_LIBS)?;
        let ps = open(PS_LIBS)?;
        Ok(Api {
            cmd_ln_parse_r: sym!(sb, "cmd_ln_parse_r"),
            cmd_ln_free_r: sym!(sb, "cmd_ln_free_r"),
            err_set_logfp: sym!(sb, "err_set_logfp"),
            ps_args: sym!(ps, "ps_args"),
            ps_init: sym!(ps, "ps_init"),
            ps_free: sym!(ps, "ps_free"),
            ps_load_dict: sym!(ps, "ps_load_dict"),
            ps_set_jsgf_string: sym!(ps, "ps_set_jsgf_string"),
            ps_set_search: sym!(ps, "ps_set_search"),
            ps_set_fsg: sym!(ps, "ps_set_fsg"),
            fsg_model_readfile: sym!(sb, "fsg_model_readfile"),
            fsg_model_free: sym!(sb, "fsg_model_free"),
            ps_start_stream: sym!(ps, "ps_start_stream"),
            ps_start_utt: sym!(ps, "ps_start_utt"),
            ps_end_utt: sym!(ps, "ps_end_utt"),
            ps_process_raw: sym!(ps, "ps_process_raw"),
            ps_get_hyp: sym!(ps, "ps_get_hyp"),
            ps_get_n_frames: sym!(ps, "ps_get_n_frames"),
            ps_get_logmath: sym!(ps, "ps_get_logmath"),
            ps_set_allphone_file: sym!(ps, "ps_set_allphone_file"),
            ps_seg_iter: sym!(ps, "ps_seg_iter"),
            ps_seg_next: sym!(ps, "ps_seg_next"),
            ps_seg_word: sym!(ps, "ps_seg_word"),
            ps_seg_frames: sym!(ps, "ps_seg_frames"),
            ps_seg_prob: sym!(ps, "ps_seg_prob"),
            ps_decode_senscr: sym!(ps, "ps_decode_senscr"),
            // SAFETY: the type alias matches the library's `ptm_mgau_frame_eval`.
            ptm_mgau_frame_eval: unsafe { ps.get(b"ptm_mgau_frame_eval\0") }.ok().map(|s| *s),
            _ps: ps,
            _sb: sb,
        })
    }
}

/// Where the acoustic model, dictionary and phone language model are.
#[derive(Clone, Debug)]
pub struct ModelPaths {
    /// Acoustic model folder (`-hmm`).
    pub hmm: PathBuf,
    /// The full pronunciation dictionary (read to generate the small grammar dictionary).
    pub dict: PathBuf,
}

impl ModelPaths {
    /// The en-us model of Debian's `pocketsphinx-en-us`, or `$SKILLMESH_SPHINX_MODEL` (a folder
    /// laid out like `/usr/share/pocketsphinx/model/en-us`).
    pub fn en_us() -> ModelPaths {
        let root = std::env::var_os("SKILLMESH_SPHINX_MODEL")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("/usr/share/pocketsphinx/model/en-us"));
        ModelPaths {
            hmm: root.join("en-us"),
            dict: root.join("cmudict-en-us.dict"),
        }
    }

    /// Every path exists, or an error naming the first that does not.
    pub fn check(&self) -> Result<(), VoiceError> {
        for p in [&self.hmm, &self.dict] {
            if !p.exists() {
                return Err(VoiceError::Engine(format!(
                    "speech model file {} is missing ({INSTALL_HINT})",
                    p.display()
                )));
            }
        }
        Ok(())
    }
}

/// One word (or phone, or silence) of a search's best path.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub word: String,
    /// First and last frame (10 ms each), inclusive.
    pub start: i32,
    pub end: i32,
    /// Acoustic and language (transition) score of the segment, pocketsphinx units.
    pub acoustic: i32,
    pub language: i32,
}

/// One search's result on one utterance.
#[derive(Clone, Debug, PartialEq)]
pub struct RawHyp {
    pub text: String,
    /// Path score (log base 1.0001 as pocketsphinx keeps it; more negative is worse).
    pub score: i32,
    pub frames: i32,
    /// The best path word by word.
    pub segments: Vec<Segment>,
}

static GLOBAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Weight of the network's log probabilities against acoustic scores (the library's `-lw`
/// default, which `pocketsphinx_continuous -fsg` applies too).
pub const FSG_LANGUAGE_WEIGHT: f32 = 6.5;

/// Who scores the senones of a decoder: the library, or `fastgmm` (the same scores,
/// faster; it falls back to the library's by itself for a model it does not know).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scoring {
    Fast,
    Library,
}

/// A live pocketsphinx decoder. Not thread-safe: use from one thread at a time.
pub struct Decoder {
    api: Api,
    ps: *mut c_void,
    config: *mut c_void,
    /// Utterances started so far: the library names the senone score log of utterance `n`
    /// (`-senlogdir`) after it, `%09u.sen`.
    utterances: u32,
    /// Our senone scorer in this decoder's acoustic model (see `fastgmm`); dropped after the
    /// decoder (the model calls it until freed).
    fast: Option<Box<Fast>>,
}

// SAFETY: the decoder is only ever used through `&mut self` (one thread at a time); the library
// keeps no thread-local state.
unsafe impl Send for Decoder {}

fn cstr(s: &str, what: &str) -> Result<CString, VoiceError> {
    CString::new(s).map_err(|_| VoiceError::Engine(format!("{what} contains a NUL byte")))
}

fn path_str(p: &Path) -> Result<CString, VoiceError> {
    cstr(&p.display().to_string(), "a model path")
}

impl Decoder {
    /// Loads the acoustic model once, with `dict` as the (small, generated) dictionary; senones
    /// scored by `fastgmm` unless `SKILLMESH_SPHINX_SCORER=library`.
    pub fn new(model: &ModelPaths, dict: &Path, extra: &[&str]) -> Result<Decoder, VoiceError> {
        let scoring = match std::env::var("SKILLMESH_SPHINX_SCORER").as_deref() {
            Ok("library") => Scoring::Library,
            _ => Scoring::Fast,
        };
        Decoder::with_scoring(model, dict, extra, scoring)
    }

    /// [`Self::new`] with the senone scorer chosen.
    pub fn with_scoring(
        model: &ModelPaths,
        dict: &Path,
        extra: &[&str],
        scoring: Scoring,
    ) -> Result<Decoder, VoiceError> {
        model.check()?;
        let api = Api::load()?;
        // The library's log and configuration are process-global: silence it once, and create
        // and free decoders one at a time (several tests, or services, share the process).
        let _guard = GLOBAL.lock().unwrap_or_else(|e| e.into_inner());
        // SAFETY: a NULL stream turns the library's logging off.
        unsafe { (api.err_set_logfp)(std::ptr::null_mut()) };
        let mut settings: Vec<(String, String)> = vec![
            ("-hmm".into(), model.hmm.display().to_string()),
            ("-dict".into(), dict.display().to_string()),
            // The grammar's Viterbi path is the answer: no lattice pass (time).
            ("-bestpath".into(), "no".into()),
            // Every senone scored in every frame: path scores of different searches are then
            // normalised alike (by the frame's best senone) and can be compared (rejection).
            ("-compallsen".into(), "yes".into()),
        ];
        // The caller's settings, then the operator's (`SKILLMESH_SPHINX_ARGS`, to tune beams
        // or -topn without a rebuild), each replacing an earlier value of the same flag.
        let env = std::env::var("SKILLMESH_SPHINX_ARGS").unwrap_or_default();
        let more: Vec<&str> = extra
            .iter()
            .copied()
            .chain(env.split_whitespace())
            .collect();
        for pair in more.chunks(2) {
            let [k, v] = pair else {
                return Err(VoiceError::Engine(format!(
                    "decoder argument `{}` has no value",
                    pair[0]
                )));
            };
            match settings.iter_mut().find(|(key, _)| key == k) {
                Some(slot) => slot.1 = v.to_string(),
                None => settings.push((k.to_string(), v.to_string())),
            }
        }
        let args: Vec<CString> = settings
            .iter()
            .flat_map(|(k, v)| [k, v])
            .map(|s| cstr(s, "a decoder argument"))
            .collect::<Result<_, _>>()?;
        let argv: Vec<*const c_char> = args.iter().map(|a| a.as_ptr()).collect();
        // SAFETY: argv holds argc valid C strings that outlive the call; defn comes from ps_args.
        let config = unsafe {
            (api.cmd_ln_parse_r)(
                std::ptr::null_mut(),
                (api.ps_args)(),
                argv.len() as i32,
                argv.as_ptr(),
                1,
            )
        };
        if config.is_null() {
            return Err(VoiceError::Engine(
                "pocketsphinx rejected the decoder arguments".into(),
            ));
        }
        // SAFETY: config is a valid cmd_ln_t.
        let ps = unsafe { (api.ps_init)(config) };
        if ps.is_null() {
            // SAFETY: config is ours to free.
            unsafe { (api.cmd_ln_free_r)(config) };
            return Err(VoiceError::Engine(format!(
                "pocketsphinx could not load the model {} with dictionary {}",
                model.hmm.display(),
                dict.display()
            )));
        }
        // Our scorer, unless the library's is asked for or the model is not one ours scores
        // exactly.
        #[cfg(target_arch = "x86_64")]
        let fast = match (api.ptm_mgau_frame_eval, scoring) {
            (Some(lib), Scoring::Fast) if crate::fastgmm::library_build_known() => {
                // SAFETY: ps was just made by ps_init of the library `lib` belongs to; the
                // scorer is kept in the decoder and dropped after ps_free.
                unsafe { crate::fastgmm::FastPtm::install(ps, lib) }
            }
            _ => None,
        };
        #[cfg(not(target_arch = "x86_64"))]
        let fast: Option<Box<Fast>> = {
            let _ = scoring;
            None
        };
        let mut d = Decoder {
            api,
            ps,
            config,
            utterances: 0,
            fast,
        };
        d.ps_ok()?;
        Ok(d)
    }

    fn ps_ok(&mut self) -> Result<(), VoiceError> {
        if self.ps.is_null() {
            Err(VoiceError::Engine("decoder is gone".into()))
        } else {
            Ok(())
        }
    }

    /// Replaces the dictionary (searches must be set again afterwards).
    pub fn load_dict(&mut self, dict: &Path) -> Result<(), VoiceError> {
        let p = path_str(dict)?;
        // SAFETY: ps valid, p outlives the call; NULL filler dict keeps the model's own.
        let rc = unsafe {
            (self.api.ps_load_dict)(self.ps, p.as_ptr(), std::ptr::null(), std::ptr::null())
        };
        if rc < 0 {
            return Err(VoiceError::Engine(format!(
                "pocketsphinx could not load dictionary {}",
                dict.display()
            )));
        }
        Ok(())
    }

    /// Adds (or replaces) a named grammar search from JSGF text.
    pub fn set_jsgf(&mut self, name: &str, jsgf: &str) -> Result<(), VoiceError> {
        let n = cstr(name, "search name")?;
        let g = cstr(jsgf, "the grammar")?;
        // SAFETY: ps valid, strings outlive the call.
        let rc = unsafe { (self.api.ps_set_jsgf_string)(self.ps, n.as_ptr(), g.as_ptr()) };
        if rc < 0 {
            return Err(VoiceError::Grammar(format!(
                "pocketsphinx rejected grammar `{name}` (a word without pronunciation, or a JSGF syntax error)"
            )));
        }
        Ok(())
    }

    /// Adds (or replaces) a named grammar search from a word network in FSG text form
    /// (written to `scratch`, which the caller owns).
    pub fn set_fsg(&mut self, name: &str, fsg: &str, scratch: &Path) -> Result<(), VoiceError> {
        std::fs::write(scratch, fsg).map_err(|e| {
            VoiceError::Engine(format!(
                "cannot write grammar network {}: {e}",
                scratch.display()
            ))
        })?;
        let n = cstr(name, "search name")?;
        let p = path_str(scratch)?;
        // SAFETY: ps valid; the fsg model is retained by the search and our reference freed.
        unsafe {
            let lm = (self.api.ps_get_logmath)(self.ps);
            let model = (self.api.fsg_model_readfile)(p.as_ptr(), lm, FSG_LANGUAGE_WEIGHT);
            if model.is_null() {
                return Err(VoiceError::Grammar(format!(
                    "pocketsphinx could not read the word network for `{name}`"
                )));
            }
            let rc = (self.api.ps_set_fsg)(self.ps, n.as_ptr(), model);
            (self.api.fsg_model_free)(model);
            if rc < 0 {
                return Err(VoiceError::Grammar(format!(
                    "pocketsphinx rejected the network for `{name}` (a word without pronunciation?)"
                )));
            }
        }
        Ok(())
    }

    /// Adds (or replaces) a named free phone loop (`-allphone` search without a phone
    /// language model: every phone may follow every phone, with `-pip` per phone).
    pub fn set_phone_loop(&mut self, name: &str) -> Result<(), VoiceError> {
        let n = cstr(name, "search name")?;
        // SAFETY: ps valid, n outlives the call; a NULL path means no phone language model.
        let rc = unsafe { (self.api.ps_set_allphone_file)(self.ps, n.as_ptr(), std::ptr::null()) };
        if rc < 0 {
            return Err(VoiceError::Engine(format!(
                "pocketsphinx could not create the phone loop `{name}`"
            )));
        }
        Ok(())
    }

    /// The best path of the last utterance, segment by segment.
    fn segments(&mut self) -> Vec<Segment> {
        let mut out = vec![];
        // SAFETY: the iterator is walked to its end (which frees it) or freed here; each
        // word pointer is copied before the next step.
        unsafe {
            let mut seg = (self.api.ps_seg_iter)(self.ps);
            while !seg.is_null() {
                let w = (self.api.ps_seg_word)(seg);
                let word = if w.is_null() {
                    String::new()
                } else {
                    CStr::from_ptr(w).to_string_lossy().into_owned()
                };
                let (mut sf, mut ef) = (0, 0);
                (self.api.ps_seg_frames)(seg, &mut sf, &mut ef);
                let (mut ascr, mut lscr, mut lback) = (0, 0, 0);
                (self.api.ps_seg_prob)(seg, &mut ascr, &mut lscr, &mut lback);
                out.push(Segment {
                    word,
                    start: sf,
                    end: ef,
                    acoustic: ascr,
                    language: lscr,
                });
                seg = (self.api.ps_seg_next)(seg);
            }
        }
        out
    }

    /// Decodes one whole utterance (16 kHz mono samples) with the named search: `whole` hands
    /// it over in one call (cepstral mean from this utterance alone), else in 2048-sample
    /// blocks as a live microphone would (the mean carried over from earlier utterances).
    /// `new_stream` makes the front end forget the noise floor it tracked over earlier
    /// utterances (a new channel); else it carries on adapting.
    pub fn decode(
        &mut self,
        search: &str,
        samples: &[i16],
        whole: bool,
        new_stream: bool,
    ) -> Result<RawHyp, VoiceError> {
        let n = cstr(search, "search name")?;
        // SAFETY: all calls get the valid decoder and buffers that outlive them.
        unsafe {
            if (self.api.ps_set_search)(self.ps, n.as_ptr()) < 0 {
                return Err(VoiceError::Engine(format!("no search named `{search}`")));
            }
            if new_stream && (self.api.ps_start_stream)(self.ps) < 0 {
                return Err(VoiceError::Engine("could not start an audio stream".into()));
            }
            if (self.api.ps_start_utt)(self.ps) < 0 {
                return Err(VoiceError::Engine("could not start an utterance".into()));
            }
            self.utterances += 1;
            let mut rc = 0;
            let size = if whole { samples.len().max(1) } else { 2048 };
            for block in samples.chunks(size) {
                rc = (self.api.ps_process_raw)(
                    self.ps,
                    block.as_ptr(),
                    block.len(),
                    0,
                    c_int::from(whole),
                );
                if rc < 0 {
                    break;
                }
            }
            let end = (self.api.ps_end_utt)(self.ps);
            if rc < 0 || end < 0 {
                return Err(VoiceError::Engine("decoding the audio failed".into()));
            }
        }
        Ok(self.result())
    }

    /// The best path of the utterance just decoded.
    fn result(&mut self) -> RawHyp {
        let mut score: i32 = 0;
        // SAFETY: ps valid; the hypothesis string is copied before the next call.
        let text = unsafe {
            let hyp = (self.api.ps_get_hyp)(self.ps, &mut score);
            if hyp.is_null() {
                String::new()
            } else {
                CStr::from_ptr(hyp).to_string_lossy().into_owned()
            }
        };
        // SAFETY: ps valid.
        let frames = unsafe { (self.api.ps_get_n_frames)(self.ps) };
        let segments = self.segments();
        RawHyp {
            text,
            score,
            frames,
            segments,
        }
    }

    /// The senone score log the library wrote for the last utterance, when this decoder was
    /// made with `-senlogdir DIR` (None before the first utterance).
    pub fn last_senone_log(&self, dir: &Path) -> Option<PathBuf> {
        let n = self.utterances.checked_sub(1)?;
        Some(dir.join(format!("{n:09}.sen")))
    }

    /// Decodes one utterance from senone scores another decoder of the same model logged
    /// (`-senlogdir`) with the named search: no front end, no acoustic scoring, so the path
    /// score is measured against exactly the same per-frame scores as that decoder's.
    pub fn decode_scores(&mut self, search: &str, senone_log: &Path) -> Result<RawHyp, VoiceError> {
        let n = cstr(search, "search name")?;
        let p = path_str(senone_log)?;
        // SAFETY: ps valid; the FILE is opened here, handed to the library for the call and
        // closed here (the library only reads it during the call).
        unsafe {
            if (self.api.ps_set_search)(self.ps, n.as_ptr()) < 0 {
                return Err(VoiceError::Engine(format!("no search named `{search}`")));
            }
            let f = fopen(p.as_ptr(), c"rb".as_ptr());
            if f.is_null() {
                return Err(VoiceError::Engine(format!(
                    "cannot open the senone score log {}",
                    senone_log.display()
                )));
            }
            let rc = (self.api.ps_decode_senscr)(self.ps, f);
            fclose(f);
            self.utterances += 1;
            if rc < 0 {
                return Err(VoiceError::Engine(format!(
                    "decoding the senone scores of {} failed",
                    senone_log.display()
                )));
            }
        }
        Ok(self.result())
    }

    /// Whether this decoder scores senones with `fastgmm` (else the library does).
    pub fn fast_scoring(&self) -> bool {
        self.fast.is_some()
    }

    /// Converts a pocketsphinx log score to natural log (the decoder's log base is 1.0001).
    pub fn ln(&self, score: i32) -> f64 {
        score as f64 * 1.0001f64.ln()
    }
}

impl Drop for Decoder {
    fn drop(&mut self) {
        let _guard = GLOBAL.lock().unwrap_or_else(|e| e.into_inner());
        // SAFETY: both were created by us and are freed once.
        unsafe {
            if !self.ps.is_null() {
                (self.api.ps_free)(self.ps);
            }
            if !self.config.is_null() {
                (self.api.cmd_ln_free_r)(self.config);
            }
        }
        self.ps = std::ptr::null_mut();
    }
}
