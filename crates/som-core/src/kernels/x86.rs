//! The x86-64 kernels: [`Vector`] in AVX2 and AVX-512 registers, the scans and updates compiled
//! for each (chosen at run time by the caller), and the AVX-512 update fused with the next
//! sample's winner search that online training uses.
//!
//! Each unit's sixteen lanes live in registers (two for AVX2 `f32`, one for AVX-512 `f32`, and
//! twice that for `f64`), the last partial chunk is read through masked loads, and the lanes
//! are reduced exactly as the portable code does, so every path returns the same bits. (Left to
//! itself, the compiler vectorizes the four-unit block across units, with shuffles.) Only
//! subtractions, multiplications and additions are used (no fused multiply-add, even where
//! AVX-512 has it), for the same reason.

use super::{BLOCK, LANES, Vector, move_toward_all_body, nearest_scan, scan};
use crate::Float;
use core::arch::x86_64::*;

/// AVX2: 256-bit registers.
pub(super) struct Avx2;

/// AVX-512F: 512-bit registers.
pub(super) struct Avx512;

// SAFETY (every `unsafe` block in the impls and helpers below): the intrinsics only touch the
// arrays and slices they are given (partial chunks through masked loads and stores, which do
// not access masked-off lanes), and these functions are only inlined into functions compiled
// with the instruction set they use (`Avx2` into `avx2`, `Avx512` into `avx512f`).

/// The last step of [`super::reduce`] for four units at once, from each unit's four partial
/// sums h4: two rounds of horizontal adds give (h4[0] + h4[1]) + (h4[2] + h4[3]) per unit.
#[inline(always)]
fn sum_quarters(q: [__m128; BLOCK]) -> [f32; BLOCK] {
    let mut out = [0.0; BLOCK];
    unsafe {
        let r = _mm_hadd_ps(_mm_hadd_ps(q[0], q[1]), _mm_hadd_ps(q[2], q[3]));
        _mm_storeu_ps(out.as_mut_ptr(), r);
    }
    out
}

/// h4[k] = h8[k] + h8[k + 4].
#[inline(always)]
fn quarter(h8: __m256) -> __m128 {
    unsafe { _mm_add_ps(_mm256_castps256_ps128(h8), _mm256_extractf128_ps::<1>(h8)) }
}

/// AVX2 masks selecting lanes `from..to` (of 16) in two 8-lane halves.
#[inline(always)]
fn avx2_masks(from: usize, to: usize) -> (__m256i, __m256i) {
    unsafe {
        let (above, below) = (
            _mm256_set1_epi32(from as i32 - 1),
            _mm256_set1_epi32(to as i32),
        );
        let lo = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        let hi = _mm256_add_epi32(lo, _mm256_set1_epi32(8));
        (
            _mm256_and_si256(_mm256_cmpgt_epi32(lo, above), _mm256_cmpgt_epi32(below, lo)),
            _mm256_and_si256(_mm256_cmpgt_epi32(hi, above), _mm256_cmpgt_epi32(below, hi)),
        )
    }
}

/// An AVX-512 mask selecting lanes `from..to` (of 16).
#[inline(always)]
fn avx512_mask(from: usize, to: usize) -> __mmask16 {
    (((1u32 << to) - 1) & !((1u32 << from) - 1)) as __mmask16
}

impl Vector<f32> for Avx2 {
    type V = (__m256, __m256);
    #[inline(always)]
    fn zero() -> Self::V {
        unsafe { (_mm256_setzero_ps(), _mm256_setzero_ps()) }
    }
    #[inline(always)]
    fn step(acc: Self::V, w: &[f32; LANES], x: &[f32; LANES]) -> Self::V {
        unsafe {
            let (w, x) = (w.as_ptr(), x.as_ptr());
            let lo = _mm256_sub_ps(_mm256_loadu_ps(w), _mm256_loadu_ps(x));
            let hi = _mm256_sub_ps(_mm256_loadu_ps(w.add(8)), _mm256_loadu_ps(x.add(8)));
            (
                _mm256_add_ps(acc.0, _mm256_mul_ps(lo, lo)),
                _mm256_add_ps(acc.1, _mm256_mul_ps(hi, hi)),
            )
        }
    }
    #[inline(always)]
    fn to_array(v: Self::V) -> [f32; LANES] {
        let mut out = [0.0; LANES];
        unsafe {
            _mm256_storeu_ps(out.as_mut_ptr(), v.0);
            _mm256_storeu_ps(out.as_mut_ptr().add(8), v.1);
        }
        out
    }
    #[inline(always)]
    fn step_partial(acc: Self::V, w: &[f32], x: &[f32]) -> Self::V {
        let (ml, mh) = avx2_masks(0, w.len().min(x.len()));
        unsafe {
            let (w, x) = (w.as_ptr(), x.as_ptr());
            // The upper half may start past the end; an all-zero mask reads nothing there.
            let (w8, x8) = (w.wrapping_add(8), x.wrapping_add(8));
            let lo = _mm256_sub_ps(_mm256_maskload_ps(w, ml), _mm256_maskload_ps(x, ml));
            let hi = _mm256_sub_ps(_mm256_maskload_ps(w8, mh), _mm256_maskload_ps(x8, mh));
            (
                _mm256_add_ps(acc.0, _mm256_mul_ps(lo, lo)),
                _mm256_add_ps(acc.1, _mm256_mul_ps(hi, hi)),
            )
        }
    }
    #[inline(always)]
    fn reduce4(acc: [Self::V; BLOCK]) -> [f32; BLOCK] {
        let mut q = [unsafe { _mm_setzero_ps() }; BLOCK];
        for (qu, (lo, hi)) in q.iter_mut().zip(acc) {
            *qu = quarter(unsafe { _mm256_add_ps(lo, hi) });
        }
        sum_quarters(q)
    }
}

impl Vector<f64> for Avx2 {
    type V = [__m256d; 4];
    #[inline(always)]
    fn zero() -> Self::V {
        unsafe { [_mm256_setzero_pd(); 4] }
    }
    #[inline(always)]
    fn step(acc: Self::V, w: &[f64; LANES], x: &[f64; LANES]) -> Self::V {
        let mut out = acc;
        for (q, o) in out.iter_mut().enumerate() {
            unsafe {
                let d = _mm256_sub_pd(
                    _mm256_loadu_pd(w.as_ptr().add(4 * q)),
                    _mm256_loadu_pd(x.as_ptr().add(4 * q)),
                );
                *o = _mm256_add_pd(*o, _mm256_mul_pd(d, d));
            }
        }
        out
    }
    #[inline(always)]
    fn to_array(v: Self::V) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        for (q, r) in v.iter().enumerate() {
            unsafe { _mm256_storeu_pd(out.as_mut_ptr().add(4 * q), *r) };
        }
        out
    }
}

impl Vector<f32> for Avx512 {
    type V = __m512;
    #[inline(always)]
    fn zero() -> Self::V {
        unsafe { _mm512_setzero_ps() }
    }
    #[inline(always)]
    fn step(acc: Self::V, w: &[f32; LANES], x: &[f32; LANES]) -> Self::V {
        unsafe {
            let d = _mm512_sub_ps(_mm512_loadu_ps(w.as_ptr()), _mm512_loadu_ps(x.as_ptr()));
            _mm512_add_ps(acc, _mm512_mul_ps(d, d))
        }
    }
    #[inline(always)]
    fn to_array(v: Self::V) -> [f32; LANES] {
        let mut out = [0.0; LANES];
        unsafe { _mm512_storeu_ps(out.as_mut_ptr(), v) };
        out
    }
    #[inline(always)]
    fn step_partial(acc: Self::V, w: &[f32], x: &[f32]) -> Self::V {
        let m = avx512_mask(0, w.len().min(x.len()));
        unsafe {
            let d = _mm512_sub_ps(
                _mm512_maskz_loadu_ps(m, w.as_ptr()),
                _mm512_maskz_loadu_ps(m, x.as_ptr()),
            );
            _mm512_add_ps(acc, _mm512_mul_ps(d, d))
        }
    }
    #[inline(always)]
    fn reduce4(acc: [Self::V; BLOCK]) -> [f32; BLOCK] {
        reduce4_avx512(acc)
    }
}

/// [`super::reduce`] of four units' sixteen lanes in AVX-512 registers, the four units side by
/// side so that each shuffle and addition serves all of them: the same sums in the same order,
/// in about half the instructions of reducing each unit alone.
#[inline(always)]
fn reduce4_avx512(acc: [__m512; BLOCK]) -> [f32; BLOCK] {
    let [a, b, c, d] = acc;
    let mut out = [0.0; BLOCK];
    unsafe {
        // h8[k] = lane k + lane k + 8: the 256-bit halves of two units at once, giving
        // [a.h8, b.h8] and [c.h8, d.h8].
        let ab = _mm512_add_ps(
            _mm512_shuffle_f32x4::<0x44>(a, b),
            _mm512_shuffle_f32x4::<0xEE>(a, b),
        );
        let cd = _mm512_add_ps(
            _mm512_shuffle_f32x4::<0x44>(c, d),
            _mm512_shuffle_f32x4::<0xEE>(c, d),
        );
        // h4[k] = h8[k] + h8[k + 4], one unit per 128-bit quarter: [a.h4, b.h4, c.h4, d.h4].
        let h4 = _mm512_add_ps(
            _mm512_shuffle_f32x4::<0x88>(ab, cd),
            _mm512_shuffle_f32x4::<0xDD>(ab, cd),
        );
        // (h4[0] + h4[1]) + (h4[2] + h4[3]) in element 0 of each quarter.
        let pairs = _mm512_add_ps(h4, _mm512_permute_ps::<0xB1>(h4));
        let sums = _mm512_add_ps(pairs, _mm512_permute_ps::<0x4E>(pairs));
        let firsts = _mm512_setr_epi32(0, 4, 8, 12, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
        let r = _mm512_castps512_ps128(_mm512_permutexvar_ps(firsts, sums));
        _mm_storeu_ps(out.as_mut_ptr(), r);
    }
    out
}

impl Vector<f64> for Avx512 {
    type V = (__m512d, __m512d);
    #[inline(always)]
    fn zero() -> Self::V {
        unsafe { (_mm512_setzero_pd(), _mm512_setzero_pd()) }
    }
    #[inline(always)]
    fn step(acc: Self::V, w: &[f64; LANES], x: &[f64; LANES]) -> Self::V {
        unsafe {
            let (w, x) = (w.as_ptr(), x.as_ptr());
            let lo = _mm512_sub_pd(_mm512_loadu_pd(w), _mm512_loadu_pd(x));
            let hi = _mm512_sub_pd(_mm512_loadu_pd(w.add(8)), _mm512_loadu_pd(x.add(8)));
            (
                _mm512_add_pd(acc.0, _mm512_mul_pd(lo, lo)),
                _mm512_add_pd(acc.1, _mm512_mul_pd(hi, hi)),
            )
        }
    }
    #[inline(always)]
    fn to_array(v: Self::V) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        unsafe {
            _mm512_storeu_pd(out.as_mut_ptr(), v.0);
            _mm512_storeu_pd(out.as_mut_ptr().add(8), v.1);
        }
        out
    }
}

/// For each scan and element type: its AVX-512 and AVX2 copies, and a selector that runs the
/// one the caller has checked the CPU for.
macro_rules! scan_copies {
    ($($select:ident, $wide:ident, $narrow:ident: $scan:ident::<$t:ty> -> $out:ty;)*) => {$(
        #[target_feature(enable = "avx512f")]
        pub(super) fn $wide(weights: &[$t], stride: usize, x: &[$t]) -> $out {
            $scan::<$t, Avx512>(weights, stride, x)
        }

        #[target_feature(enable = "avx2")]
        pub(super) fn $narrow(weights: &[$t], stride: usize, x: &[$t]) -> $out {
            $scan::<$t, Avx2>(weights, stride, x)
        }

        /// The AVX-512 copy if `wide`, else the AVX2 one.
        ///
        /// # Safety
        /// The CPU has AVX-512F if `wide`, else AVX2.
        pub(super) unsafe fn $select(wide: bool, weights: &[$t], stride: usize, x: &[$t]) -> $out {
            // SAFETY: the caller checked the instruction set chosen.
            unsafe {
                if wide {
                    $wide(weights, stride, x)
                } else {
                    $narrow(weights, stride, x)
                }
            }
        }
    )*};
}

scan_copies! {
    best_two_f32, best_two_f32_avx512, best_two_f32_avx2: scan::<f32> -> (usize, f32, usize, f32);
    best_two_f64, best_two_f64_avx512, best_two_f64_avx2: scan::<f64> -> (usize, f64, usize, f64);
    nearest_f32, nearest_f32_avx512, nearest_f32_avx2: nearest_scan::<f32> -> usize;
    nearest_f64, nearest_f64_avx512, nearest_f64_avx2: nearest_scan::<f64> -> usize;
}

/// [`super::centre_rows_body`] compiled for AVX-512 (the `f64` path).
#[target_feature(enable = "avx512f")]
pub(super) fn centre_rows<T: Float>(x: &[T], mu: &[T], xc: &mut [T], norms: &mut Vec<T>) {
    super::centre_rows_body(x, mu, xc, norms)
}

/// [`super::centre_rows_body`] for `f32` with its sixteen lanes in one AVX-512 register and the
/// last partial chunk of each row through masked loads and stores: the same differences and
/// the same per-lane sums (a masked-off lane adds +0 to a sum of squares, which leaves it
/// unchanged), reduced as [`super::reduce`] does, so the same bits as the portable loop.
/// (Compiled from the portable loop, the partial chunks kept it scalar: a sixth of a batch
/// epoch's time on 100-d data in the profile of docs/benchmarks.md, "What changed in som-core,
/// session 8".)
#[target_feature(enable = "avx512f")]
pub(super) fn centre_rows_f32_avx512(x: &[f32], mu: &[f32], xc: &mut [f32], norms: &mut Vec<f32>) {
    const L: usize = 16;
    let dim = mu.len();
    if dim == 0 {
        return;
    }
    let (full, rest) = (dim - dim % L, dim % L);
    let tail = avx512_mask(0, rest);
    for (c, r) in xc.chunks_exact_mut(dim).zip(x.chunks_exact(dim)) {
        let mut acc = _mm512_setzero_ps();
        let mut k = 0;
        while k < full {
            // SAFETY: k + 16 <= full <= dim, within the row, its output and mu.
            unsafe {
                let d = _mm512_sub_ps(
                    _mm512_loadu_ps(r.as_ptr().add(k)),
                    _mm512_loadu_ps(mu.as_ptr().add(k)),
                );
                _mm512_storeu_ps(c.as_mut_ptr().add(k), d);
                acc = _mm512_add_ps(acc, _mm512_mul_ps(d, d));
            }
            k += L;
        }
        if rest > 0 {
            // SAFETY: the mask selects the rest < 16 values from `full`, within each slice;
            // masked-off lanes are neither read nor written.
            unsafe {
                let d = _mm512_sub_ps(
                    _mm512_maskz_loadu_ps(tail, r.as_ptr().add(full)),
                    _mm512_maskz_loadu_ps(tail, mu.as_ptr().add(full)),
                );
                _mm512_mask_storeu_ps(c.as_mut_ptr().add(full), tail, d);
                acc = _mm512_add_ps(acc, _mm512_mul_ps(d, d));
            }
        }
        let mut lanes = [0f32; L];
        // SAFETY: the array holds 16 lanes.
        unsafe { _mm512_storeu_ps(lanes.as_mut_ptr(), acc) };
        norms.push(super::reduce(&lanes));
    }
}

/// [`super::add_scaled_body`] for `f32` samples, eight values at a time.
///
/// # Safety
/// As [`super::add_scaled_body`]; the CPU has AVX-512F and DQ.
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) unsafe fn add_scaled_f32_avx512(sums: &mut [i128], x: &[f32], mult: &[f64]) {
    let n = sums.len().min(x.len()).min(mult.len());
    let mut k = 0;
    while k + 8 <= n {
        // SAFETY: k + 8 <= n values of each slice; exact widening to f64.
        let v = unsafe { _mm512_cvtps_pd(_mm256_loadu_ps(x.as_ptr().add(k))) };
        // SAFETY: as above, for `sums` and `mult`.
        unsafe { add_eight(sums.as_mut_ptr().add(k), v, mult.as_ptr().add(k)) };
        k += 8;
    }
    // SAFETY: the caller's contract, for the rest.
    unsafe { super::add_scaled_body(&mut sums[k..n], &x[k..n], &mult[k..n]) }
}

/// [`super::add_scaled_body`] for `f64` samples, eight values at a time.
///
/// # Safety
/// As [`super::add_scaled_body`]; the CPU has AVX-512F and DQ.
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) unsafe fn add_scaled_f64_avx512(sums: &mut [i128], x: &[f64], mult: &[f64]) {
    let n = sums.len().min(x.len()).min(mult.len());
    let mut k = 0;
    while k + 8 <= n {
        // SAFETY: k + 8 <= n values of each slice.
        unsafe {
            let v = _mm512_loadu_pd(x.as_ptr().add(k));
            add_eight(sums.as_mut_ptr().add(k), v, mult.as_ptr().add(k));
        }
        k += 8;
    }
    // SAFETY: the caller's contract, for the rest.
    unsafe { super::add_scaled_body(&mut sums[k..n], &x[k..n], &mult[k..n]) }
}

/// sums[0..8] += trunc(v mult[0..8]) as 128-bit integers: each sum's low and high halves
/// gathered into two registers, the low halves added with their carries into the high halves
/// with the value's sign extension, and interleaved back (little-endian i128: low half first).
///
/// # Safety
/// `sums` and `mult` point to 8 values each; each |v_i mult_i| < 2^63 and finite; the CPU has
/// AVX-512F and DQ.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn add_eight(sums: *mut i128, v: __m512d, mult: *const f64) {
    // SAFETY: the contract above; unaligned loads and stores of the 16 halves.
    unsafe {
        let q = _mm512_cvttpd_epi64(_mm512_mul_pd(v, _mm512_loadu_pd(mult)));
        let (a_at, b_at) = (sums.cast::<__m512i>(), sums.add(4).cast::<__m512i>());
        let (a, b) = (_mm512_loadu_si512(a_at), _mm512_loadu_si512(b_at));
        let evens = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14);
        let odds = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
        let lo = _mm512_permutex2var_epi64(a, evens, b);
        let hi = _mm512_permutex2var_epi64(a, odds, b);
        let new_lo = _mm512_add_epi64(lo, q);
        let carry = _mm512_cmplt_epu64_mask(new_lo, lo);
        let hi = _mm512_add_epi64(hi, _mm512_srai_epi64::<63>(q));
        let new_hi = _mm512_mask_sub_epi64(hi, carry, hi, _mm512_set1_epi64(-1));
        let first = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11);
        let second = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
        _mm512_storeu_si512(a_at, _mm512_permutex2var_epi64(new_lo, first, new_hi));
        _mm512_storeu_si512(b_at, _mm512_permutex2var_epi64(new_lo, second, new_hi));
    }
}

/// [`super::axpy_body`] compiled for AVX-512.
#[target_feature(enable = "avx512f")]
pub(super) fn axpy_avx512(out: &mut [f64], a: f64, x: &[f64]) {
    super::axpy_body(out, a, x)
}

/// [`super::axpy_body`] compiled for AVX2.
#[target_feature(enable = "avx2")]
pub(super) fn axpy_avx2(out: &mut [f64], a: f64, x: &[f64]) {
    super::axpy_body(out, a, x)
}

#[target_feature(enable = "avx2")]
pub(super) fn count_at_most<T: Float>(low: &[T], g: &[T], cross: &[T], rho: T, limit: T) -> usize {
    super::count_at_most_body(low, g, cross, rho, limit)
}

#[target_feature(enable = "avx2")]
pub(super) fn argmin_distance<T: Float>(g: &[T], sq: &[T]) -> usize {
    super::argmin_distance_body(g, sq)
}

/// [`super::argmin_distance_body`] for `f32` with explicit compares and blends (the compiler
/// leaves the generic one scalar): the same per-lane minima, so the same unit.
#[target_feature(enable = "avx2")]
pub(super) fn argmin_distance_f32(g: &[f32], sq: &[f32]) -> usize {
    const L: usize = 8;
    let n = g.len().min(sq.len());
    let full = n - n % L;
    if full == 0 {
        return super::argmin_distance_body(g, sq);
    }
    let mut best = _mm256_set1_ps(f32::INFINITY);
    let mut idx = _mm256_setzero_si256();
    let mut lane_idx = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    let step = _mm256_set1_epi32(L as i32);
    let mut base = 0;
    while base < full {
        // SAFETY: base + 8 <= full <= n, within both slices.
        let (gv, sv) = unsafe {
            (
                _mm256_loadu_ps(g.as_ptr().add(base)),
                _mm256_loadu_ps(sq.as_ptr().add(base)),
            )
        };
        let d = _mm256_sub_ps(sv, _mm256_add_ps(gv, gv));
        let lt = _mm256_cmp_ps::<_CMP_LT_OQ>(d, best);
        best = _mm256_blendv_ps(best, d, lt);
        idx = _mm256_castps_si256(_mm256_blendv_ps(
            _mm256_castsi256_ps(idx),
            _mm256_castsi256_ps(lane_idx),
            lt,
        ));
        lane_idx = _mm256_add_epi32(lane_idx, step);
        base += L;
    }
    let mut bv = [0f32; L];
    let mut iv = [0i32; L];
    // SAFETY: both arrays hold 8 lanes.
    unsafe {
        _mm256_storeu_ps(bv.as_mut_ptr(), best);
        _mm256_storeu_si256(iv.as_mut_ptr().cast(), idx);
    }
    super::finish_argmin(&bv, &iv.map(|i| i as u32), g, sq, full)
}

/// [`super::argmin_distance_body`] for `f32` in AVX-512: the same unit as a sequential scan
/// (the first of the smallest), in two passes. The minimum first, in four independent chains of
/// `vminps` (exact, so it is the sequential scan's minimum); then the first unit whose score
/// equals it. One chain of compares and blends, sixteen lanes with their indices, was bound by
/// its latency: 9.5% of a 2-thread batch epoch of the 10,000 x 100 workload on a 20 x 20 map
/// (docs/benchmarks.md, "What changed in som-core, session 9"). Scores that are not finite
/// (never in the batch winners, whose bound checks them) take the lanes' scan.
#[target_feature(enable = "avx512f")]
pub(super) fn argmin_distance_f32_avx512(g: &[f32], sq: &[f32]) -> usize {
    const L: usize = 16;
    let n = g.len().min(sq.len());
    let full = n - n % L;
    if full == 0 {
        return super::argmin_distance_body(g, sq);
    }
    // SAFETY (the loads): base + 16 <= full <= n, within both slices.
    let score = |base: usize| unsafe {
        let (gv, sv) = (
            _mm512_loadu_ps(g.as_ptr().add(base)),
            _mm512_loadu_ps(sq.as_ptr().add(base)),
        );
        _mm512_sub_ps(sv, _mm512_add_ps(gv, gv))
    };
    let mut low = [_mm512_set1_ps(f32::INFINITY); 4];
    let mut base = 0;
    while base + 4 * L <= full {
        for (t, low) in low.iter_mut().enumerate() {
            // The score first: min returns its second operand when one is a NaN.
            *low = _mm512_min_ps(score(base + t * L), *low);
        }
        base += 4 * L;
    }
    while base < full {
        low[0] = _mm512_min_ps(score(base), low[0]);
        base += L;
    }
    let lanes = _mm512_min_ps(_mm512_min_ps(low[0], low[1]), _mm512_min_ps(low[2], low[3]));
    let mut least = _mm512_reduce_min_ps(lanes);
    let tail = |j: usize| sq[j] - (g[j] + g[j]);
    for j in full..n {
        least = if tail(j) < least { tail(j) } else { least };
    }
    if least.is_finite() {
        let target = _mm512_set1_ps(least);
        for base in (0..full).step_by(L) {
            let equal = _mm512_cmp_ps_mask::<_CMP_EQ_OQ>(score(base), target);
            if equal != 0 {
                return base + equal.trailing_zeros() as usize;
            }
        }
        if let Some(j) = (full..n).find(|&j| tail(j) == least) {
            return j;
        }
    }
    super::argmin_distance_body(g, sq)
}

// The update is elementwise: the compiler's own vectorization of the portable loop gives the
// same bits at any width. This AVX2 copy serves `f64` and rows that are not whole chunks (or a
// sample that is not padded); padded `f32` rows take `move_toward_all_f32_avx512` below. (On
// rows that are not 64-byte aligned, hand-written AVX-512 was slower than this loop: each
// 64-byte store split across two cache lines.)
#[target_feature(enable = "avx2")]
pub(super) fn move_toward_all<T: Float>(weights: &mut [T], stride: usize, x: &[T], h: &[f64]) {
    move_toward_all_body(weights, stride, x, h)
}

/// [`super::move_toward_all_body`] in AVX-512 registers for `f32` rows that are whole chunks
/// (`x.len() == stride`, a multiple of 16: a padded codebook and a padded sample), so that
/// every load and store covers one cache line of an aligned codebook. The same operations on
/// the same values as the portable loop, so the same bits.
#[target_feature(enable = "avx512f")]
pub(super) fn move_toward_all_f32_avx512(weights: &mut [f32], stride: usize, x: &[f32], h: &[f64]) {
    assert!(
        x.len() == stride && stride.is_multiple_of(LANES),
        "rows and the sample are whole chunks"
    );
    let xp = x.as_ptr();
    for (w, hj) in weights.chunks_exact_mut(stride).zip(h).rev() {
        if !super::moves::<f32>(*hj) {
            continue;
        }
        let hv = _mm512_set1_ps(*hj as f32);
        let wp = w.as_mut_ptr();
        for c in (0..stride).step_by(LANES) {
            // SAFETY: c + 16 <= stride = w.len() = x.len().
            unsafe {
                let p = wp.add(c);
                let wv = _mm512_loadu_ps(p);
                let xv = _mm512_loadu_ps(xp.add(c));
                _mm512_storeu_ps(
                    p,
                    _mm512_add_ps(wv, _mm512_mul_ps(hv, _mm512_sub_ps(xv, wv))),
                );
            }
        }
    }
}

/// What [`whole_chunks`] works on: one block of four rows.
struct Block<'a> {
    /// The rows' first values.
    rows: [*mut f32; BLOCK],
    /// How many whole chunks each row (and x and y) has.
    full: usize,
    /// The sample the rows move toward, and the next sample they are measured against.
    x: *const f32,
    y: *const f32,
    /// Each unit's h, in every lane.
    h: &'a [__m512; BLOCK],
    /// Which units move (all lanes set) and which do not (none).
    keep: &'a [__mmask16; BLOCK],
    /// The units' distance accumulators.
    acc: &'a mut [__m512; BLOCK],
}

/// The whole chunks of a block in [`update_scan_f32_avx512`]: each moved toward x (every unit
/// if `ALL`, none unless `SOME`, else those `keep` marks), written back and measured against y.
///
/// # Safety
/// The rows' and samples' first `full` chunks are valid to read (and the rows' to write), and
/// the CPU has AVX-512F.
#[inline(always)]
unsafe fn whole_chunks<const SOME: bool, const ALL: bool>(b: Block<'_>) {
    for c in 0..b.full {
        // SAFETY: c < full, see the function's contract.
        unsafe {
            let xv = _mm512_loadu_ps(b.x.add(c * LANES));
            let yv = _mm512_loadu_ps(b.y.add(c * LANES));
            for u in 0..BLOCK {
                let p = b.rows[u].add(c * LANES);
                let mut w = _mm512_loadu_ps(p);
                if ALL || (SOME && b.keep[u] != 0) {
                    w = _mm512_add_ps(w, _mm512_mul_ps(b.h[u], _mm512_sub_ps(xv, w)));
                    _mm512_storeu_ps(p, w);
                }
                let d = _mm512_sub_ps(w, yv);
                b.acc[u] = _mm512_add_ps(b.acc[u], _mm512_mul_ps(d, d));
            }
        }
    }
}

/// The update of eq. 2 toward `x` with weights `h` fused with the search for the best-matching
/// unit for the next sample `y`, in AVX-512 registers: each 16-value chunk of four units is
/// loaded once, moved (unless its unit's h is negligible), written back and measured against
/// `y` while still in a register. The same weights and distances, bit for bit, as the update
/// followed by the scan: the same operations on the same values, lane by lane.
#[target_feature(enable = "avx512f")]
pub(super) fn update_scan_f32_avx512(
    weights: &mut [f32],
    stride: usize,
    x: &[f32],
    h: &[f64],
    y: &[f32],
) -> usize {
    let dim = x.len();
    let units = weights.len() / stride;
    assert!(
        y.len() == dim && stride >= dim && h.len() >= units,
        "rows, samples and weights agree"
    );
    let full = dim / LANES;
    let rest = dim % LANES;
    let tail = ((1u32 << rest) - 1) as __mmask16;
    let mut best = super::Nearest::new();
    let blocks = units / BLOCK;
    let (wp, xp, yp) = (weights.as_mut_ptr(), x.as_ptr(), y.as_ptr());
    let weights_len = weights.len();
    for b in 0..blocks {
        let j = b * BLOCK;
        let mut acc = [_mm512_setzero_ps(); BLOCK];
        let mut hv = [_mm512_setzero_ps(); BLOCK];
        let mut keep = [0 as __mmask16; BLOCK];
        for u in 0..BLOCK {
            hv[u] = _mm512_set1_ps(h[j + u] as f32);
            // A unit whose h is negligible is not written (see `move_toward_all_body`).
            keep[u] = if super::moves::<f32>(h[j + u]) {
                0xffff
            } else {
                0
            };
        }
        // SAFETY: rows j..j + 4 start `stride` values apart and hold `dim` values each inside
        // `weights`; chunk c < full of a row and of x and y is inside them; a row's tail chunk is
        // read and written whole only when it ends inside `weights`, else through masks that
        // touch only the row's last `rest` values, as for x and y.
        unsafe {
            let rows = [
                wp.add(j * stride),
                wp.add((j + 1) * stride),
                wp.add((j + 2) * stride),
                wp.add((j + 3) * stride),
            ];
            // One copy of the loop for each case, so that the common ones (the four units all
            // move, or none does) have no test per chunk.
            let moving = keep.iter().filter(|k| **k != 0).count();
            let whole = Block {
                rows,
                full,
                x: xp,
                y: yp,
                h: &hv,
                keep: &keep,
                acc: &mut acc,
            };
            match moving {
                BLOCK => whole_chunks::<true, true>(whole),
                0 => whole_chunks::<false, false>(whole),
                _ => whole_chunks::<true, false>(whole),
            }
            if rest > 0 {
                let xv = _mm512_maskz_loadu_ps(tail, xp.add(full * LANES));
                let yv = _mm512_maskz_loadu_ps(tail, yp.add(full * LANES));
                for u in 0..BLOCK {
                    let at = (j + u) * stride + full * LANES;
                    let p = rows[u].add(full * LANES);
                    let mine = tail & keep[u];
                    let w = if at + LANES <= weights_len {
                        // A whole chunk, the lanes past this row (its zero padding, or the
                        // next row's first values in an unpadded codebook) written back
                        // unchanged: a masked store costs several times a plain one on the
                        // reference machine.
                        let w = _mm512_loadu_ps(p);
                        let moved = _mm512_add_ps(w, _mm512_mul_ps(hv[u], _mm512_sub_ps(xv, w)));
                        let w = _mm512_mask_blend_ps(mine, w, moved);
                        if mine != 0 {
                            _mm512_storeu_ps(p, w);
                        }
                        w
                    } else {
                        let w = _mm512_maskz_loadu_ps(tail, p);
                        let moved = _mm512_add_ps(w, _mm512_mul_ps(hv[u], _mm512_sub_ps(xv, w)));
                        _mm512_mask_storeu_ps(p, mine, moved);
                        _mm512_mask_blend_ps(mine, w, moved)
                    };
                    let d = _mm512_maskz_sub_ps(tail, w, yv);
                    acc[u] = _mm512_add_ps(acc[u], _mm512_mul_ps(d, d));
                }
            }
        }
        best.consider4(j, reduce4_avx512(acc));
    }
    // The last units % 4 rows: the portable update, then the portable distance (same bits).
    let (first, done) = (blocks * BLOCK, blocks * BLOCK * stride);
    for (k, w) in weights[done..].chunks_exact_mut(stride).enumerate() {
        if super::moves::<f32>(h[first + k]) {
            super::move_toward(&mut w[..dim], x, h[first + k] as f32);
        }
    }
    let rest = weights[done..].chunks_exact(stride);
    best.finish(first, rest.map(|w| super::squared_euclidean(&w[..dim], y)))
}
