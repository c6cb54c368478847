//! Senone scoring of a pocketsphinx decoder, computed by us: the same algorithm and the same
//! arithmetic as the library's `ptm_mgau_frame_eval` (phonetically tied mixtures, the en-us
//! model), on the library's own model arrays and top-N state, so the scores are bit for bit the
//! library's; only faster.
//!
//! Why: scoring is where the recognizer's time went (96 % of the phone loop's CPU time, which
//! scores every senone, was in that one function: about 60 % Gaussians, 40 % senones). The
//! library evaluates each Gaussian one dimension at a time in scalar code and mixes the
//! senones in model order; here the 128 Gaussians of a codebook are evaluated side by side in
//! SIMD lanes (a transposed copy of the means and variances), the re-scored best Gaussians of
//! the last frame are taken from those distances, and when all senones are scored they are
//! taken codebook by codebook, eight at a time (AVX2 gathers of their mixture weights and of
//! the log-add table). Every operation on a Gaussian keeps the library's order and rounding
//! (no fused multiply-add), the top-N insertion and the integer normalisation are the
//! library's, so the decoders' paths and the rescoring's score gaps are unchanged
//! (`tests/speech.rs` compares the senone logs of both byte for byte; every clip of the
//! bench decodes to the same result and score). Without AVX2 the same code runs on SSE2.
//!
//! One difference in principle: the library reads its 256-entry log-add table without a
//! bound (a difference of two scores can exceed 255 by a few in rare frames: it then reads
//! past the table); ours reads 0 there, the true value (the addend of a difference of 256
//! units, 0.1 nat each, is e^-26).
//!
//! How: a decoder's acoustic model calls its scorer through a table of function pointers
//! (`ps_mgau_t.vt`). [`FastPtm::install`] gives the decoder's model a copy of that table with
//! our function in it. The layout of the library's structures is that of Debian's
//! 0.8+5prealpha (read from its headers and checked against its code), so it is only tried
//! when the loaded libraries are exactly those files (size and hash, [`library_build_known`]);
//! then the table must name "ptm" and hold exactly the library's exported
//! `ptm_mgau_frame_eval`, and the model's sizes must be plausible, else the library keeps
//! scoring itself. (x86-64 only: elsewhere the library scores.)

use std::ffi::{c_char, c_void, CStr};

pub use crate::sphinx::FrameEval;

/// `ps_mgaufuncs_t`.
#[repr(C)]
#[derive(Clone, Copy)]
struct MgauFuncs {
    name: *const c_char,
    frame_eval: FrameEval,
    transform: *const c_void,
    free: *const c_void,
}

/// `ptm_topn_t`.
#[repr(C)]
#[derive(Clone, Copy)]
struct TopN {
    cw: i32,
    score: i32,
}

/// `ptm_fast_eval_t`.
#[repr(C)]
struct FastEval {
    topn: *mut *mut *mut TopN,
    mgau_active: *mut u32,
}

// Byte offsets in the library's structures (x86-64, 0.8+5prealpha).
/// `ps_decoder_t.acmod`, `acmod_t.mgau`.
const PS_ACMOD: usize = 0x10;
const ACMOD_MGAU: usize = 0x38;
/// `ptm_mgau_t`: base.vt, base.frame_idx, g, n_sen, sen2cb, mixw, mixw_cb, max_topn, ds_ratio,
/// hist, f, n_fast_hist, lmath_8b.
const MG_VT: usize = 0;
const MG_FRAME_IDX: usize = 8;
const MG_G: usize = 24;
const MG_N_SEN: usize = 32;
const MG_SEN2CB: usize = 40;
const MG_MIXW: usize = 48;
const MG_MIXW_CB: usize = 64;
const MG_MAX_TOPN: usize = 72;
const MG_DS_RATIO: usize = 74;
const MG_HIST: usize = 80;
const MG_F: usize = 88;
const MG_N_FAST_HIST: usize = 96;
const MG_LMATH_8B: usize = 104;
/// `gauden_t`: mean, var, det, n_mgau, n_feat, n_density, featlen.
const G_MEAN: usize = 0;
const G_VAR: usize = 8;
const G_DET: usize = 16;
const G_N_MGAU: usize = 32;
const G_N_FEAT: usize = 36;
const G_N_DENSITY: usize = 40;
const G_FEATLEN: usize = 48;
/// `logmath_t.t`: table, table_size.
const LM_TABLE: usize = 0;
const LM_TABLE_SIZE: usize = 8;

/// The library's clamp of a normalised density score (`MAX_NEG_ASCR`).
const MAX_NEG_ASCR: i32 = 96;
/// `WORST_SCORE`, the start of the per-stream normaliser.
const WORST_SCORE: i32 = 0xE000_0000_u32 as i32;
/// `SENSCR_SHIFT`.
const SENSCR_SHIFT: i32 = 10;
/// Entries of our copy of the 8-bit log-add table (the library's has 256: beyond them the
/// addend is 0; differences stay below 400 with scores clamped to 96 and weights to 255).
const TABLE_LEN: usize = 1024;
/// SIMD lane multiple the densities are padded to.
const LANES: usize = 16;

/// The builds whose structure layout the offsets above were read from and checked against:
/// (file name, size, FNV-1a 64 of the file) of Debian's libpocketsphinx3 0.8+5prealpha+1-15
/// and libsphinxbase3 0.8+5prealpha+1-16 (x86-64). Another build may lay its structures out
/// differently, and reading a pointer at a wrong offset would crash before any check could
/// tell: so [`FastPtm::install`] is only tried when the loaded libraries are these files.
const KNOWN_BUILDS: [(&str, u64, u64); 2] = [
    ("libpocketsphinx.so", 301_704, 0x361b_9531_b170_248b),
    ("libsphinxbase.so", 272_560, 0x3ce2_c85a_19d1_e9f8),
];

fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Whether the pocketsphinx and sphinxbase this process has loaded are the builds of
/// [`KNOWN_BUILDS`] (found through `/proc/self/maps`; checked once per process).
pub fn library_build_known() -> bool {
    static KNOWN: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *KNOWN.get_or_init(|| {
        let maps = std::fs::read_to_string("/proc/self/maps").unwrap_or_default();
        let known = KNOWN_BUILDS.iter().all(|&(name, size, hash)| {
            let Some(path) = maps
                .lines()
                .filter_map(|l| l.split_whitespace().nth(5))
                .find(|p| {
                    std::path::Path::new(p)
                        .file_name()
                        .and_then(|f| f.to_str())
                        .is_some_and(|f| f.starts_with(name))
                })
            else {
                return false;
            };
            std::fs::read(path)
                .is_ok_and(|b| b.len() as u64 == size && fnv1a64(&b) == hash)
        });
        if !known {
            tracing::info!(
                "pocketsphinx is not the build fastgmm was checked against: the library scores senones itself"
            );
        }
        known
    })
}

unsafe fn rd<T: Copy>(p: *const u8, off: usize) -> T {
    std::ptr::read_unaligned(p.add(off).cast::<T>())
}

/// Our scorer for one decoder's acoustic model. `funcs` must stay first: the model's `vt`
/// points at it, and `frame_eval` finds the rest from there.
#[repr(C)]
pub struct FastPtm {
    funcs: MgauFuncs,
    /// The library's own scorer (if ours panicked, the frame is scored by it).
    library: FrameEval,
    /// The `ptm_mgau_t`.
    s: *mut u8,
    n_mgau: usize,
    n_feat: usize,
    n_density: usize,
    padded: usize,
    max_topn: usize,
    featlen: Vec<usize>,
    n_sen: usize,
    /// Means and variances by (codebook, stream), dimension-major: `[dim][density]`, each
    /// row `padded` long; where each (codebook, stream) block starts.
    mean_t: Vec<f32>,
    var_t: Vec<f32>,
    block: Vec<usize>,
    /// The library's own means and variances by (codebook, stream), density-major
    /// (`[density][dim]`, for re-scoring the few previous best densities).
    mean_r: Vec<*const f32>,
    var_r: Vec<*const f32>,
    /// The determinants by (codebook, stream), `padded` long each.
    det: Vec<f32>,
    /// The senones of each codebook, in order.
    by_cb: Vec<Vec<u32>>,
    table: Vec<u8>,
    /// The same table widened, for AVX2 gathers.
    table32: Vec<i32>,
    avx2: bool,
}

impl FastPtm {
    /// Puts our scorer into the decoder `ps` (a `ps_decoder_t` just made by `ps_init`);
    /// `library` is the library's exported `ptm_mgau_frame_eval`. None (and the decoder
    /// untouched) when its model is not one we know how to score exactly.
    ///
    /// # Safety
    /// `ps` must be a live decoder of the 0.8+5prealpha library and outlive the result; the
    /// result must not be dropped before the decoder is freed.
    pub unsafe fn install(ps: *mut c_void, library: FrameEval) -> Option<Box<FastPtm>> {
        if ps.is_null() {
            return None;
        }
        let acmod: *const u8 = rd(ps.cast(), PS_ACMOD);
        if acmod.is_null() {
            return None;
        }
        let s: *mut u8 = rd(acmod, ACMOD_MGAU);
        if s.is_null() {
            return None;
        }
        let vt: *const MgauFuncs = rd(s, MG_VT);
        if vt.is_null() {
            return None;
        }
        let funcs = *vt;
        if funcs.name.is_null()
            || CStr::from_ptr(funcs.name).to_bytes() != b"ptm"
            || funcs.frame_eval as usize != library as usize
        {
            return None;
        }
        let g: *const u8 = rd(s, MG_G);
        let n_mgau: i32 = rd(g, G_N_MGAU);
        let n_feat: i32 = rd(g, G_N_FEAT);
        let n_density: i32 = rd(g, G_N_DENSITY);
        let n_sen: i32 = rd(s, MG_N_SEN);
        let max_topn: i16 = rd(s, MG_MAX_TOPN);
        let ds_ratio: i16 = rd(s, MG_DS_RATIO);
        let n_fast_hist: i32 = rd(s, MG_N_FAST_HIST);
        let mixw_cb: *const u8 = rd(s, MG_MIXW_CB);
        let lmath: *const u8 = rd(s, MG_LMATH_8B);
        let plausible = (1..=256).contains(&n_mgau)
            && (1..=4).contains(&n_feat)
            && (1..=512).contains(&n_density)
            && (1..=100_000).contains(&n_sen)
            && (1..=16).contains(&max_topn)
            && ds_ratio >= 1
            && (1..=1000).contains(&n_fast_hist)
            && mixw_cb.is_null()
            && !lmath.is_null();
        if !plausible {
            return None;
        }
        let (n_mgau, n_feat, n_density) = (n_mgau as usize, n_feat as usize, n_density as usize);
        let featlen_p: *const i32 = rd(g, G_FEATLEN);
        let featlen: Vec<usize> = (0..n_feat).map(|f| *featlen_p.add(f) as usize).collect();
        if featlen.iter().any(|&l| l == 0 || l > 64) {
            return None;
        }
        let padded = n_density.div_ceil(LANES) * LANES;
        let mean: *const *const *const *const f32 = rd(g, G_MEAN);
        let var: *const *const *const *const f32 = rd(g, G_VAR);
        let det: *const *const *const f32 = rd(g, G_DET);
        let (mut mean_t, mut var_t, mut block, mut dets) = (vec![], vec![], vec![], vec![]);
        let (mut mean_r, mut var_r) = (vec![], vec![]);
        for cb in 0..n_mgau {
            for (f, &len) in featlen.iter().enumerate() {
                block.push(mean_t.len());
                let m = *(*(*mean.add(cb)).add(f));
                let v = *(*(*var.add(cb)).add(f));
                let d = *(*det.add(cb)).add(f);
                for j in 0..len {
                    for k in 0..padded {
                        let (mk, vk) = if k < n_density {
                            (*m.add(k * len + j), *v.add(k * len + j))
                        } else {
                            (0.0, 0.0)
                        };
                        mean_t.push(mk);
                        var_t.push(vk);
                    }
                }
                mean_r.push(m);
                var_r.push(v);
                for k in 0..padded {
                    dets.push(if k < n_density { *d.add(k) } else { f32::MIN });
                }
            }
        }
        let sen2cb: *const u8 = rd(s, MG_SEN2CB);
        let mut by_cb = vec![vec![]; n_mgau];
        for sen in 0..n_sen as usize {
            let cb = *sen2cb.add(sen) as usize;
            if cb >= n_mgau {
                return None;
            }
            by_cb[cb].push(sen as u32);
        }
        let lib_table: *const u8 = rd(lmath, LM_TABLE);
        let table_size: u32 = rd(lmath, LM_TABLE_SIZE);
        if lib_table.is_null() {
            return None;
        }
        let mut table = vec![0u8; TABLE_LEN];
        for (i, t) in table
            .iter_mut()
            .enumerate()
            .take((table_size as usize).min(TABLE_LEN))
        {
            *t = *lib_table.add(i);
        }
        tracing::debug!(
            n_mgau,
            n_sen,
            max_topn,
            table_size,
            avx2 = is_x86_feature_detected!("avx2"),
            "our senone scorer replaces the library's"
        );
        let mut fast = Box::new(FastPtm {
            funcs,
            library,
            s,
            n_mgau,
            n_feat,
            n_density,
            padded,
            max_topn: max_topn as usize,
            featlen,
            n_sen: n_sen as usize,
            mean_t,
            var_t,
            block,
            mean_r,
            var_r,
            det: dets,
            by_cb,
            table32: table.iter().map(|&t| i32::from(t)).collect(),
            table,
            avx2: is_x86_feature_detected!("avx2"),
        });
        fast.funcs.frame_eval = frame_eval;
        let ours: *const MgauFuncs = &fast.funcs;
        std::ptr::write_unaligned(s.add(MG_VT).cast::<*const MgauFuncs>(), ours);
        Some(fast)
    }

    /// The top-N of codebook `cb`, stream `f`, of fast-evaluation frame `fe`.
    unsafe fn topn(&self, fe: *const FastEval, cb: usize, f: usize) -> *mut TopN {
        *(*(*fe).topn.add(cb)).add(f)
    }

    /// `eval_topn`: re-scores the previous frame's best densities and sorts them.
    unsafe fn eval_topn(&self, topn: *mut TopN, cb: usize, f: usize, z: *const f32) {
        let len = self.featlen[f];
        let at = cb * self.n_feat + f;
        let dets = &self.det[at * self.padded..];
        for i in 0..self.max_topn {
            let cw = (*topn.add(i)).cw as usize;
            let mut d = dets[cw];
            let m = std::slice::from_raw_parts(self.mean_r[at].add(cw * len), len);
            let v = std::slice::from_raw_parts(self.var_r[at].add(cw * len), len);
            for ((&x, &mj), &vj) in std::slice::from_raw_parts(z, len).iter().zip(m).zip(v) {
                let diff = x - mj;
                d -= diff * diff * vj;
            }
            insertion_sort_topn(topn, i, to_score(d));
        }
    }

    /// The distance terms of every density of codebook `cb`, stream `f`, into `d`.
    unsafe fn distances(&self, cb: usize, f: usize, z: *const f32, d: &mut [f32]) {
        let len = self.featlen[f];
        let base = self.block[cb * self.n_feat + f];
        let p = self.padded;
        let at = (cb * self.n_feat + f) * p;
        d.copy_from_slice(&self.det[at..at + p]);
        let zs = std::slice::from_raw_parts(z, len);
        let means = &self.mean_t[base..base + len * p];
        let vars = &self.var_t[base..base + len * p];
        if self.avx2 {
            distances_avx2(d, zs, means, vars);
        } else {
            distances(d, zs, means, vars);
        }
    }

    /// `eval_cb` on the densities' distances `d`: better ones enter the top-N.
    unsafe fn eval_cb(&self, topn: *mut TopN, d: &[f32]) {
        let n = self.max_topn;
        let worst = topn.add(n - 1);
        let mut thresh = (*worst).score as f32;
        for (cw, &dk) in d.iter().enumerate().take(self.n_density) {
            // The library stops a density as soon as its partial sum falls below the
            // threshold; partial sums only decrease, so the full sum decides the same.
            // (`!(a >= b)` rather than `a < b`: a NaN is left out too, as there.)
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if !(dk >= thresh) {
                continue;
            }
            if (0..n).any(|i| (*topn.add(i)).cw == cw as i32) {
                continue;
            }
            insertion_sort_cb(topn, n, cw as i32, to_score(dk));
            thresh = (*worst).score as f32;
        }
    }

    /// `ptm_mgau_frame_eval`.
    unsafe fn eval(
        &self,
        senone_scores: *mut i16,
        senone_active: *const u8,
        n_active: i32,
        featbuf: *const *const f32,
        frame: i32,
        compallsen: i32,
    ) -> i32 {
        let s = self.s;
        let n_fast_hist: i32 = rd(s, MG_N_FAST_HIST);
        let hist: *mut FastEval = rd(s, MG_HIST);
        let idx = frame % n_fast_hist;
        let fe = hist.add(idx as usize);
        std::ptr::write_unaligned(s.add(MG_F).cast::<*mut FastEval>(), fe);
        let words = self.n_mgau.div_ceil(32);
        let frame_idx: i32 = rd(s, MG_FRAME_IDX);
        if frame >= frame_idx {
            let lastf = if idx == 0 {
                hist.add(n_fast_hist as usize - 1)
            } else {
                hist.add(idx as usize - 1)
            };
            let count = self.n_mgau * self.n_feat * self.max_topn;
            std::ptr::copy(self.topn(lastf, 0, 0), self.topn(fe, 0, 0), count);
            let active = std::slice::from_raw_parts_mut((*fe).mgau_active, words);
            if compallsen != 0 {
                active.fill(u32::MAX);
            } else {
                active.fill(0);
                let sen2cb: *const u8 = rd(s, MG_SEN2CB);
                let mut sen = 0usize;
                for i in 0..n_active.max(0) as usize {
                    sen += *senone_active.add(i) as usize;
                    let cb = *sen2cb.add(sen) as usize;
                    active[cb / 32] |= 1 << (cb % 32);
                }
            }
            let is_active = |cb: usize| active[cb / 32] & (1 << (cb % 32)) != 0;
            // `ptm_mgau_codebook_eval`: the previous best densities of every codebook
            // re-scored, then (unless this frame is skipped by `-ds`) every density of the
            // active ones. Each (codebook, stream) on its own, so both steps are done one
            // codebook at a time; for a fully evaluated one, the re-scored densities are
            // taken from its distances (the same arithmetic: the same numbers).
            let ds_ratio: i16 = rd(s, MG_DS_RATIO);
            let full = frame % i32::from(ds_ratio) == 0;
            let mut d = vec![0f32; self.padded];
            for cb in 0..self.n_mgau {
                for f in 0..self.n_feat {
                    let (topn, z) = (self.topn(fe, cb, f), *featbuf.add(f));
                    if full && is_active(cb) {
                        self.distances(cb, f, z, &mut d);
                        for i in 0..self.max_topn {
                            let cw = (*topn.add(i)).cw as usize;
                            insertion_sort_topn(topn, i, to_score(d[cw]));
                        }
                        self.eval_cb(topn, &d);
                    } else {
                        self.eval_topn(topn, cb, f, z);
                    }
                }
            }
            // `ptm_mgau_codebook_norm`.
            for f in 0..self.n_feat {
                let mut norm = WORST_SCORE;
                for cb in (0..self.n_mgau).filter(|&cb| is_active(cb)) {
                    norm = norm.max((*self.topn(fe, cb, f)).score >> SENSCR_SHIFT);
                }
                for cb in (0..self.n_mgau).filter(|&cb| is_active(cb)) {
                    let t = self.topn(fe, cb, f);
                    for k in 0..self.max_topn {
                        let e = &mut *t.add(k);
                        e.score = (norm - (e.score >> SENSCR_SHIFT)).min(MAX_NEG_ASCR);
                    }
                }
            }
        }
        self.senone_eval(fe, senone_scores, senone_active, n_active, compallsen != 0);
        0
    }

    /// `fast_logmath_add` of two negated log scores.
    #[inline(always)]
    fn add(&self, x: i32, y: i32) -> i32 {
        let d = (x - y).unsigned_abs() as usize;
        x.min(y) - i32::from(self.table[d.min(TABLE_LEN - 1)])
    }

    /// The score of senone `sen` of codebook `cb` (`ptm_mgau_senone_eval`'s inner loops).
    #[inline(always)]
    unsafe fn senone(&self, rows: &[[*const u8; 16]; 4], sc: &[[i32; 16]; 4], sen: usize) -> i32 {
        let mut ascore = 0;
        for f in 0..self.n_feat {
            let mut fden = i32::from(*rows[f][0].add(sen)) + sc[f][0];
            for k in 1..self.max_topn {
                fden = self.add(fden, i32::from(*rows[f][k].add(sen)) + sc[f][k]);
            }
            ascore += fden;
        }
        ascore
    }

    /// [`Self::senone`] for eight senones of one codebook at a time (`sens.len()` a multiple
    /// of 8, each senone at least 4 before its row's end): their scores into `scores`, and
    /// the best of them.
    #[target_feature(enable = "avx2")]
    unsafe fn senones_avx2(
        &self,
        rows: &[[*const u8; 16]; 4],
        sc: &[[i32; 16]; 4],
        sens: &[u32],
        scores: &mut [i16],
    ) -> i32 {
        use std::arch::x86_64::*;
        let mut best = i32::MAX;
        let bytes = _mm256_set1_epi32(0xff);
        let last = _mm256_set1_epi32(TABLE_LEN as i32 - 1);
        let table = self.table32.as_ptr();
        for chunk in sens.chunks_exact(8) {
            let idx = _mm256_loadu_si256(chunk.as_ptr().cast());
            let mut ascore = _mm256_setzero_si256();
            for f in 0..self.n_feat {
                let weight = |k: usize| {
                    let w = _mm256_i32gather_epi32::<1>(rows[f][k].cast(), idx);
                    _mm256_add_epi32(_mm256_and_si256(w, bytes), _mm256_set1_epi32(sc[f][k]))
                };
                let mut fden = weight(0);
                for k in 1..self.max_topn {
                    let y = weight(k);
                    let d = _mm256_min_epi32(_mm256_abs_epi32(_mm256_sub_epi32(fden, y)), last);
                    let t = _mm256_i32gather_epi32::<4>(table, d);
                    fden = _mm256_sub_epi32(_mm256_min_epi32(fden, y), t);
                }
                ascore = _mm256_add_epi32(ascore, fden);
            }
            let mut out = [0i32; 8];
            _mm256_storeu_si256(out.as_mut_ptr().cast(), ascore);
            for (&sen, &a) in chunk.iter().zip(&out) {
                best = best.min(a);
                scores[sen as usize] = a as i16;
            }
        }
        best
    }

    /// The mixture-weight rows and scores of codebook `cb`'s top-N densities.
    #[allow(clippy::type_complexity)]
    unsafe fn rows(
        &self,
        fe: *const FastEval,
        cb: usize,
    ) -> ([[*const u8; 16]; 4], [[i32; 16]; 4]) {
        let mixw: *const *const *const u8 = rd(self.s, MG_MIXW);
        let mut rows = [[std::ptr::null(); 16]; 4];
        let mut sc = [[0; 16]; 4];
        for f in 0..self.n_feat {
            let t = self.topn(fe, cb, f);
            for k in 0..self.max_topn {
                let e = *t.add(k);
                rows[f][k] = *(*mixw.add(f)).add(e.cw as usize);
                sc[f][k] = e.score;
            }
        }
        (rows, sc)
    }

    /// The scores of senones `sens` (ascending) of codebook `cb` into `scores`, and the best.
    unsafe fn score_codebook(
        &self,
        fe: *const FastEval,
        cb: usize,
        sens: &[u32],
        scores: &mut [i16],
    ) -> i32 {
        let (rows, sc) = self.rows(fe, cb);
        let mut best = i32::MAX;
        // Eight senones at a time where reading four bytes at a senone's weight stays
        // inside its row (the last three senones of a row are done one by one).
        let vector = if self.avx2 {
            let safe = sens.partition_point(|&sen| sen as usize + 4 <= self.n_sen);
            let n = safe / 8 * 8;
            best = self.senones_avx2(&rows, &sc, &sens[..n], scores);
            n
        } else {
            0
        };
        for &sen in &sens[vector..] {
            let a = self.senone(&rows, &sc, sen as usize);
            best = best.min(a);
            scores[sen as usize] = a as i16;
        }
        best
    }

    /// `ptm_mgau_senone_eval`.
    unsafe fn senone_eval(
        &self,
        fe: *const FastEval,
        senone_scores: *mut i16,
        senone_active: *const u8,
        n_active: i32,
        compall: bool,
    ) {
        let scores = std::slice::from_raw_parts_mut(senone_scores, self.n_sen);
        scores.fill(0);
        let words = std::slice::from_raw_parts((*fe).mgau_active, self.n_mgau.div_ceil(32));
        let is_active = |cb: usize| words[cb / 32] & (1 << (cb % 32)) != 0;
        let knock_out = |cb: usize| {
            for f in 0..self.n_feat {
                let t = self.topn(fe, cb, f);
                for k in 0..self.max_topn {
                    (*t.add(k)).score = MAX_NEG_ASCR;
                }
            }
        };
        let mut best = i32::MAX;
        if compall {
            // Every senone: codebook by codebook (the same scores, in another order).
            for cb in 0..self.n_mgau {
                if self.by_cb[cb].is_empty() {
                    continue;
                }
                if !is_active(cb) {
                    knock_out(cb);
                }
                best = best.min(self.score_codebook(fe, cb, &self.by_cb[cb], scores));
            }
        } else {
            // One by one in the list's order, as the library does (grouping them by codebook
            // measured no faster: the grammar's time is in its search).
            let sen2cb: *const u8 = rd(self.s, MG_SEN2CB);
            let mut sen = 0usize;
            let mut last_cb = usize::MAX;
            let mut cache = self.rows(fe, 0);
            for i in 0..n_active.max(0) as usize {
                sen += *senone_active.add(i) as usize;
                let cb = *sen2cb.add(sen) as usize;
                if !is_active(cb) {
                    knock_out(cb);
                    last_cb = usize::MAX;
                }
                if cb != last_cb {
                    cache = self.rows(fe, cb);
                    last_cb = cb;
                }
                let a = self.senone(&cache.0, &cache.1, sen);
                best = best.min(a);
                scores[sen] = a as i16;
            }
        }
        let b = best as i16;
        for v in scores.iter_mut() {
            *v = v.wrapping_sub(b);
        }
    }
}

/// `(int32)d`, with the library's floor at `MAX_NEG_INT32`.
#[inline(always)]
fn to_score(d: f32) -> i32 {
    if d < i32::MIN as f32 {
        i32::MIN
    } else {
        d as i32
    }
}

/// `insertion_sort_topn`.
unsafe fn insertion_sort_topn(topn: *mut TopN, i: usize, d: i32) {
    (*topn.add(i)).score = d;
    if i == 0 {
        return;
    }
    let v = *topn.add(i);
    let mut j = i as isize - 1;
    while j >= 0 && d > (*topn.add(j as usize)).score {
        *topn.add(j as usize + 1) = *topn.add(j as usize);
        j -= 1;
    }
    *topn.add((j + 1) as usize) = v;
}

/// `insertion_sort_cb`: `cw` replaces the worst of the `n` and moves up past worse ones.
unsafe fn insertion_sort_cb(topn: *mut TopN, n: usize, cw: i32, d: i32) {
    let mut cur = n as isize - 2;
    while cur >= 0 && d >= (*topn.add(cur as usize)).score {
        *topn.add(cur as usize + 1) = *topn.add(cur as usize);
        cur -= 1;
    }
    *topn.add((cur + 1) as usize) = TopN { cw, score: d };
}

/// `d[k] -= ((z[j] - mean[j][k])^2) * var[j][k]` for every dimension `j` in order: the
/// library's arithmetic per density, with the densities side by side.
#[inline(always)]
fn distances_body(d: &mut [f32], z: &[f32], means: &[f32], vars: &[f32]) {
    let p = d.len();
    for (j, &x) in z.iter().enumerate() {
        let m = &means[j * p..(j + 1) * p];
        let v = &vars[j * p..(j + 1) * p];
        for ((dk, &mk), &vk) in d.iter_mut().zip(m).zip(v) {
            let diff = x - mk;
            *dk -= diff * diff * vk;
        }
    }
}

fn distances(d: &mut [f32], z: &[f32], means: &[f32], vars: &[f32]) {
    distances_body(d, z, means, vars)
}

#[target_feature(enable = "avx2")]
unsafe fn distances_avx2(d: &mut [f32], z: &[f32], means: &[f32], vars: &[f32]) {
    distances_body(d, z, means, vars)
}

/// The library's entry point, called through the model's function table: our scorer, or the
/// library's own should ours panic (a panic must not cross into C).
unsafe extern "C" fn frame_eval(
    mgau: *mut c_void,
    senone_scores: *mut i16,
    senone_active: *const u8,
    n_active: i32,
    featbuf: *const *const f32,
    frame: i32,
    compallsen: i32,
) -> i32 {
    let fast: *const FastPtm = rd(mgau.cast(), MG_VT);
    let fast = &*fast;
    let ours = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        fast.eval(
            senone_scores,
            senone_active,
            n_active,
            featbuf,
            frame,
            compallsen,
        )
    }));
    match ours {
        Ok(rc) => rc,
        Err(_) => (fast.library)(
            mgau,
            senone_scores,
            senone_active,
            n_active,
            featbuf,
            frame,
            compallsen,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(t: &[TopN]) -> Vec<(i32, i32)> {
        t.iter().map(|e| (e.cw, e.score)).collect()
    }

    #[test]
    fn the_build_check_hashes_with_fnv1a() {
        // Reference values of 64-bit FNV-1a.
        assert_eq!(super::fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(super::fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn a_better_density_enters_the_top_n_in_order() {
        let mut t = [
            TopN { cw: 1, score: -10 },
            TopN { cw: 2, score: -20 },
            TopN { cw: 3, score: -30 },
        ];
        unsafe { insertion_sort_cb(t.as_mut_ptr(), 3, 7, -15) };
        assert_eq!(entries(&t), [(1, -10), (7, -15), (2, -20)]);
        unsafe { insertion_sort_cb(t.as_mut_ptr(), 3, 8, -10) };
        assert_eq!(entries(&t), [(8, -10), (1, -10), (7, -15)], "ties go first");
    }

    #[test]
    fn re_scored_densities_are_sorted_best_first() {
        let mut t = [
            TopN { cw: 1, score: 0 },
            TopN { cw: 2, score: 0 },
            TopN { cw: 3, score: 0 },
        ];
        for (i, d) in [-30, -10, -20].into_iter().enumerate() {
            unsafe { insertion_sort_topn(t.as_mut_ptr(), i, d) };
        }
        assert_eq!(entries(&t), [(2, -10), (3, -20), (1, -30)]);
    }

    #[test]
    fn the_score_of_a_density_truncates_and_floors() {
        assert_eq!(to_score(-12.9), -12);
        assert_eq!(to_score(-1e12), i32::MIN);
        assert_eq!(to_score(5.5), 5);
    }

    #[test]
    fn densities_side_by_side_keep_the_scalar_arithmetic() {
        let z = [0.3f32, -1.7, 2.25];
        let p = 4;
        let means: Vec<f32> = (0..3 * p).map(|i| i as f32 * 0.37 - 1.0).collect();
        let vars: Vec<f32> = (0..3 * p).map(|i| 0.01 + i as f32 * 0.013).collect();
        let det = [10.0f32, -3.5, 0.125, 7.0];
        let mut d = det;
        distances(&mut d, &z, &means, &vars);
        let mut d2 = det;
        if is_x86_feature_detected!("avx2") {
            unsafe { distances_avx2(&mut d2, &z, &means, &vars) };
        } else {
            distances(&mut d2, &z, &means, &vars);
        }
        for k in 0..p {
            let mut s = det[k];
            for j in 0..3 {
                let diff = z[j] - means[j * p + k];
                let sq = diff * diff;
                let c = sq * vars[j * p + k];
                s -= c;
            }
            assert_eq!(d[k].to_bits(), s.to_bits(), "density {k}");
            assert_eq!(d2[k].to_bits(), s.to_bits(), "density {k} (avx2)");
        }
    }
}
