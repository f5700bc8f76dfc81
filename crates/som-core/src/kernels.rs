//! The inner loops: squared distances, best-matching-unit scans and the update of eq. 2.
//!
//! Each loop keeps eight independent accumulators and combines them in a fixed order, so the
//! compiler vectorizes it and the result does not depend on the vector width. On x86-64 a copy
//! compiled for AVX2 is chosen at run time when the CPU has it (no `target-cpu=native` needed);
//! FMA is deliberately not enabled, so both copies round identically and a seeded run gives the
//! same bits with and without AVX2.

use crate::Float;

const LANES: usize = 8;

/// Combines the eight lanes and the tail in a fixed order, whatever the vector width.
#[inline(always)]
fn reduce<T: Float>(acc: &[T; LANES], tail: T) -> T {
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// sum_k (a_k - b_k)^2, eight lanes at a time.
#[inline(always)]
fn squared_euclidean_body<T: Float>(a: &[T], b: &[T]) -> T {
    let mut acc = [T::zero(); LANES];
    let (ca, cb) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..LANES {
            let d = x[k] - y[k];
            acc[k] += d * d;
        }
    }
    let mut tail = T::zero();
    for (x, y) in ra.iter().zip(rb) {
        let d = *x - *y;
        tail += d * d;
    }
    reduce(&acc, tail)
}

/// A chunk of exactly `LANES` values as an array, so that the compiler sees whole vectors.
#[inline(always)]
fn lanes<T: Float>(chunk: &[T]) -> &[T; LANES] {
    chunk.try_into().expect("chunks are LANES long")
}

/// acc += (w - x)^2, lane by lane.
#[inline(always)]
fn accumulate_squares<T: Float>(acc: &mut [T; LANES], w: &[T; LANES], x: &[T; LANES]) {
    let mut d = [T::zero(); LANES];
    for k in 0..LANES {
        d[k] = w[k] - x[k];
    }
    for k in 0..LANES {
        acc[k] += d[k] * d[k];
    }
}

/// Units compared with a sample at once: four independent accumulator chains hide the latency
/// of the additions, and each chunk of the sample is loaded once for four units.
const BLOCK: usize = 4;

/// The squared distances from `x` to the `BLOCK` consecutive rows of `w`, each computed exactly
/// as [`squared_euclidean_body`] does (same lanes, same order), so the two agree bit for bit.
/// Written out unit by unit: the compiler then keeps each unit's lanes in one vector register
/// instead of shuffling across units.
#[inline(always)]
fn squared_euclidean_block<T: Float>(w: &[T], x: &[T]) -> [T; BLOCK] {
    let dim = x.len();
    let (w0, rest) = w.split_at(dim);
    let (w1, rest) = rest.split_at(dim);
    let (w2, w3) = rest.split_at(dim);
    let zero = [T::zero(); LANES];
    let (mut a0, mut a1, mut a2, mut a3) = (zero, zero, zero, zero);
    let full = dim - dim % LANES;
    for i in (0..full).step_by(LANES) {
        let xc = lanes(&x[i..i + LANES]);
        accumulate_squares(&mut a0, lanes(&w0[i..i + LANES]), xc);
        accumulate_squares(&mut a1, lanes(&w1[i..i + LANES]), xc);
        accumulate_squares(&mut a2, lanes(&w2[i..i + LANES]), xc);
        accumulate_squares(&mut a3, lanes(&w3[i..i + LANES]), xc);
    }
    let finish = |acc: &[T; LANES], row: &[T]| {
        let mut tail = T::zero();
        for k in full..dim {
            let d = row[k] - x[k];
            tail += d * d;
        }
        reduce(acc, tail)
    };
    [
        finish(&a0, w0),
        finish(&a1, w1),
        finish(&a2, w2),
        finish(&a3, w3),
    ]
}

/// The distances from a sample to `BLOCK` consecutive units: the inner kernel of [`scan`], one
/// portable and one written with AVX2 intrinsics. A trait (not a closure) so that the kernel is
/// inlined into the caller and compiled with the caller's target features.
trait BlockKernel<T: Float> {
    fn block(w: &[T], x: &[T]) -> [T; BLOCK];
}

/// The portable kernel.
struct Portable;

impl<T: Float> BlockKernel<T> for Portable {
    #[inline(always)]
    fn block(w: &[T], x: &[T]) -> [T; BLOCK] {
        squared_euclidean_block(w, x)
    }
}

/// The nearest and second-nearest rows of `weights` (rows of length `x.len()`) to `x` by
/// squared Euclidean distance, `BLOCK` units at a time through `K`; ties go to the lower index.
#[inline(always)]
fn scan<T: Float, K: BlockKernel<T>>(weights: &[T], x: &[T]) -> (usize, T, usize, T) {
    let mut best = BestTwo::new();
    let dim = x.len();
    let blocks = weights.len() / (BLOCK * dim);
    for b in 0..blocks {
        let ds = K::block(&weights[b * BLOCK * dim..(b + 1) * BLOCK * dim], x);
        for (u, d) in ds.into_iter().enumerate() {
            best.consider(b * BLOCK + u, d);
        }
    }
    for (j, w) in weights[blocks * BLOCK * dim..]
        .chunks_exact(dim)
        .enumerate()
    {
        best.consider(blocks * BLOCK + j, squared_euclidean_body(w, x));
    }
    best.into_tuple()
}

/// The portable best-two scan.
#[inline(always)]
fn best_two_body<T: Float>(weights: &[T], x: &[T]) -> (usize, T, usize, T) {
    scan::<T, Portable>(weights, x)
}

/// The running best and second-best (index, distance); ties keep the lower index.
struct BestTwo<T> {
    b1: usize,
    d1: T,
    b2: usize,
    d2: T,
}

impl<T: Float> BestTwo<T> {
    #[inline(always)]
    fn new() -> Self {
        let inf = T::of(f64::INFINITY);
        Self {
            b1: usize::MAX,
            d1: inf,
            b2: usize::MAX,
            d2: inf,
        }
    }

    #[inline(always)]
    fn consider(&mut self, j: usize, d: T) {
        // The index checks keep the scan total when distances overflow to infinity.
        if d < self.d1 || self.b1 == usize::MAX {
            (self.b2, self.d2) = (self.b1, self.d1);
            (self.b1, self.d1) = (j, d);
        } else if d < self.d2 || self.b2 == usize::MAX {
            (self.b2, self.d2) = (j, d);
        }
    }

    #[inline(always)]
    fn into_tuple(self) -> (usize, T, usize, T) {
        (self.b1, self.d1, self.b2, self.d2)
    }
}

/// w += h (x - w).
#[inline(always)]
fn move_toward_body<T: Float>(w: &mut [T], x: &[T], h: T) {
    for (wk, xk) in w.iter_mut().zip(x) {
        *wk += h * (*xk - *wk);
    }
}

/// The best-two scan written with AVX2 intrinsics: four units at a time, each unit's eight lanes
/// in one register (two for `f64`), reduced and finished exactly as the portable code does.
/// (Left to itself, the compiler vectorizes the four-unit block across units, with shuffles.)
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{BLOCK, LANES, move_toward_all_body, reduce};
    use crate::Float;
    use core::arch::x86_64::*;

    /// Eight lanes of `T` in AVX2 registers.
    trait Lanes: Float {
        type V: Copy;
        fn vzero() -> Self::V;
        /// acc += (w - x)^2 lane by lane, for the 8 values at `w` and `x`.
        fn step(acc: Self::V, w: &[Self; LANES], x: &[Self; LANES]) -> Self::V;
        fn to_array(v: Self::V) -> [Self; LANES];
    }

    impl Lanes for f32 {
        type V = __m256;
        #[inline(always)]
        fn vzero() -> __m256 {
            // SAFETY: only reached from functions compiled with AVX2.
            unsafe { _mm256_setzero_ps() }
        }
        #[inline(always)]
        fn step(acc: __m256, w: &[f32; LANES], x: &[f32; LANES]) -> __m256 {
            // SAFETY: the arrays hold 8 f32s; AVX2 is enabled in every caller.
            unsafe {
                let d = _mm256_sub_ps(_mm256_loadu_ps(w.as_ptr()), _mm256_loadu_ps(x.as_ptr()));
                _mm256_add_ps(acc, _mm256_mul_ps(d, d))
            }
        }
        #[inline(always)]
        fn to_array(v: __m256) -> [f32; LANES] {
            let mut out = [0.0; LANES];
            // SAFETY: `out` holds 8 f32s.
            unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) };
            out
        }
    }

    impl Lanes for f64 {
        type V = (__m256d, __m256d);
        #[inline(always)]
        fn vzero() -> Self::V {
            // SAFETY: only reached from functions compiled with AVX2.
            unsafe { (_mm256_setzero_pd(), _mm256_setzero_pd()) }
        }
        #[inline(always)]
        fn step(acc: Self::V, w: &[f64; LANES], x: &[f64; LANES]) -> Self::V {
            // SAFETY: the arrays hold 8 f64s; AVX2 is enabled in every caller.
            unsafe {
                let lo = _mm256_sub_pd(_mm256_loadu_pd(w.as_ptr()), _mm256_loadu_pd(x.as_ptr()));
                let hi = _mm256_sub_pd(
                    _mm256_loadu_pd(w.as_ptr().add(4)),
                    _mm256_loadu_pd(x.as_ptr().add(4)),
                );
                (
                    _mm256_add_pd(acc.0, _mm256_mul_pd(lo, lo)),
                    _mm256_add_pd(acc.1, _mm256_mul_pd(hi, hi)),
                )
            }
        }
        #[inline(always)]
        fn to_array(v: Self::V) -> [f64; LANES] {
            let mut out = [0.0; LANES];
            // SAFETY: `out` holds 8 f64s.
            unsafe {
                _mm256_storeu_pd(out.as_mut_ptr(), v.0);
                _mm256_storeu_pd(out.as_mut_ptr().add(4), v.1);
            }
            out
        }
    }

    // No closures in here: a closure is compiled without the caller's target features, and
    // the intrinsics inside it would then stay out-of-line calls.
    #[inline(always)]
    fn block<T: Lanes>(w: &[T], x: &[T]) -> [T; BLOCK] {
        let dim = x.len();
        let mut acc = [T::vzero(); BLOCK];
        let full = dim - dim % LANES;
        let mut i = 0;
        while i < full {
            let xc = super::lanes(&x[i..i + LANES]);
            for (u, a) in acc.iter_mut().enumerate() {
                let row = &w[u * dim..(u + 1) * dim];
                *a = T::step(*a, super::lanes(&row[i..i + LANES]), xc);
            }
            i += LANES;
        }
        let mut out = [T::of(0.0); BLOCK];
        for (u, o) in out.iter_mut().enumerate() {
            let row = &w[u * dim..(u + 1) * dim];
            let mut tail = T::of(0.0);
            for k in full..dim {
                let d = row[k] - x[k];
                tail += d * d;
            }
            *o = reduce(&T::to_array(acc[u]), tail);
        }
        out
    }

    /// The AVX2 kernel.
    struct Avx2;

    impl<T: Lanes> super::BlockKernel<T> for Avx2 {
        #[inline(always)]
        fn block(w: &[T], x: &[T]) -> [T; BLOCK] {
            block(w, x)
        }
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn best_two_f32(weights: &[f32], x: &[f32]) -> (usize, f32, usize, f32) {
        super::scan::<f32, Avx2>(weights, x)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn best_two_f64(weights: &[f64], x: &[f64]) -> (usize, f64, usize, f64) {
        super::scan::<f64, Avx2>(weights, x)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn argmin_distance<T: Float>(g: &[T], sq: &[T]) -> usize {
        super::argmin_distance_body(g, sq)
    }

    /// [`super::argmin_distance_body`] for `f32` with explicit compares and blends (the
    /// compiler leaves the generic one scalar): the same per-lane minima, so the same unit.
    #[target_feature(enable = "avx2")]
    pub(super) fn argmin_distance_f32(g: &[f32], sq: &[f32]) -> usize {
        let n = g.len().min(sq.len());
        let full = n - n % LANES;
        if full == 0 {
            return super::argmin_distance_body(g, sq);
        }
        let mut best = _mm256_set1_ps(f32::INFINITY);
        let mut idx = _mm256_setzero_si256();
        let mut lane_idx = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        let step = _mm256_set1_epi32(LANES as i32);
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
            base += LANES;
        }
        let mut bv = [0f32; LANES];
        let mut iv = [0i32; LANES];
        // SAFETY: both arrays hold 8 lanes.
        unsafe {
            _mm256_storeu_ps(bv.as_mut_ptr(), best);
            _mm256_storeu_si256(iv.as_mut_ptr().cast(), idx);
        }
        super::finish_argmin(&bv, &iv.map(|i| i as u32), g, sq, full)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn move_toward_all<T: Float>(weights: &mut [T], x: &[T], h: &[f64]) {
        move_toward_all_body(weights, x, h)
    }
}

/// The unit j minimising ||w_j||^2 - 2 x.w_j (the squared distance less ||x||^2, which is the
/// same for every unit), given the products g_j = x.w_j; ties go to the lower index.
///
/// Eight lanes keep their own running minimum (strict <, so each keeps its first minimum), then
/// the lanes are combined taking the smallest value and, among equal values, the smallest index:
/// the same unit a sequential scan finds, in a form the compiler vectorizes.
#[inline(always)]
fn argmin_distance_body<T: Float>(g: &[T], sq: &[T]) -> usize {
    const L: usize = 8;
    let inf = T::of(f64::INFINITY);
    let mut best = [inf; L];
    let mut idx = [0u32; L];
    let full = g.len() - g.len() % L;
    for base in (0..full).step_by(L) {
        for k in 0..L {
            let j = base + k;
            let d = sq[j] - (g[j] + g[j]);
            let lt = d < best[k];
            best[k] = if lt { d } else { best[k] };
            idx[k] = if lt { j as u32 } else { idx[k] };
        }
    }
    finish_argmin(&best, &idx, g, sq, full)
}

/// Combines per-lane minima (smallest value, then smallest index) and scans the tail from
/// `full` on.
#[inline(always)]
fn finish_argmin<T: Float>(best: &[T; 8], idx: &[u32; 8], g: &[T], sq: &[T], full: usize) -> usize {
    let (mut b, mut bd) = (usize::MAX, T::of(f64::INFINITY));
    for k in 0..8.min(full) {
        let (j, d) = (idx[k] as usize, best[k]);
        if d < bd || (d == bd && j < b) || b == usize::MAX {
            (b, bd) = (j, d);
        }
    }
    for j in full..g.len() {
        let d = sq[j] - (g[j] + g[j]);
        if d < bd || b == usize::MAX {
            (b, bd) = (j, d);
        }
    }
    b
}

/// See [`argmin_distance_body`].
pub(crate) fn argmin_distance<T: Float>(g: &[T], sq: &[T]) -> usize {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        if let (Some(g), Some(sq)) = (T::as_f32_slice(g), T::as_f32_slice(sq)) {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { avx2::argmin_distance_f32(g, sq) };
        }
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { avx2::argmin_distance(g, sq) };
    }
    argmin_distance_body(g, sq)
}

#[inline]
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Squared Euclidean distance between two equally long slices.
#[inline]
pub(crate) fn squared_euclidean<T: Float>(a: &[T], b: &[T]) -> T {
    squared_euclidean_body(a, b)
}

/// The best and second-best units for `x`; the second is `usize::MAX` on a one-unit map.
pub(crate) fn best_two<T: Float>(weights: &[T], x: &[T]) -> (usize, T, usize, T) {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        if let (Some(w), Some(x)) = (T::as_f32_slice(weights), T::as_f32_slice(x)) {
            // SAFETY: the CPU supports AVX2, checked just above.
            let (b1, d1, b2, d2) = unsafe { avx2::best_two_f32(w, x) };
            return (b1, T::of(f64::from(d1)), b2, T::of(f64::from(d2)));
        }
        if let (Some(w), Some(x)) = (T::as_f64_slice(weights), T::as_f64_slice(x)) {
            // SAFETY: the CPU supports AVX2, checked just above.
            let (b1, d1, b2, d2) = unsafe { avx2::best_two_f64(w, x) };
            return (b1, T::of(d1), b2, T::of(d2));
        }
    }
    best_two_body(weights, x)
}

/// w_j += h_j (x - w_j) for every unit j with h_j != 0.
pub(crate) fn move_toward_all<T: Float>(weights: &mut [T], x: &[T], h: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU supports AVX2, checked just above.
        unsafe { avx2::move_toward_all(weights, x, h) };
        return;
    }
    move_toward_all_body(weights, x, h)
}

/// w_j += h_j (x - w_j) for every unit whose |h_j| is at least `T::NEGLIGIBLE_H` (epsilon^2:
/// 1.4e-14 for `f32`, 4.9e-32 for `f64`).
///
/// A smaller h changes a weight by less than epsilon^2 |x - w|, which rounds away unless the
/// sample is more than 1/epsilon times farther from the weight than the weight is from zero; but
/// its products are often subnormal, and each subnormal multiplication costs about a hundred
/// cycles on x86. Late in training, with a small radius, most units of a Gaussian neighbourhood
/// have such an h, and skipping them makes a step several times faster.
#[inline(always)]
fn move_toward_all_body<T: Float>(weights: &mut [T], x: &[T], h: &[f64]) {
    for (w, hj) in weights.chunks_exact_mut(x.len()).zip(h) {
        if hj.abs() >= T::NEGLIGIBLE_H {
            move_toward_body(w, x, T::of(*hj));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn avx2_and_portable_paths_agree_bit_for_bit() {
        let x: Vec<f32> = (0..37).map(|i| (i as f32 * 0.37).sin()).collect();
        let w: Vec<f32> = (0..37 * 9).map(|i| (i as f32 * 0.11).cos()).collect();
        let portable = best_two_body(&w, &x);
        let dispatched = best_two(&w, &x);
        assert_eq!(portable.0, dispatched.0);
        assert_eq!(portable.1.to_bits(), dispatched.1.to_bits());
        assert_eq!(portable.2, dispatched.2);
        let h: Vec<f64> = (0..9).map(|j| 0.1 * j as f64).collect();
        let (mut a, mut b) = (w.clone(), w.clone());
        move_toward_all(&mut a, &x, &h);
        move_toward_all_body(&mut b, &x, &h);
        assert_eq!(a, b);
    }

    #[test]
    fn blocked_and_single_distances_agree_bit_for_bit() {
        for dim in [1usize, 3, 8, 13, 100] {
            let x: Vec<f32> = (0..dim).map(|i| (i as f32 * 0.91).sin() * 7.0).collect();
            let w: Vec<f32> = (0..dim * BLOCK)
                .map(|i| (i as f32 * 0.13).cos() * 5.0)
                .collect();
            let block = squared_euclidean_block(&w, &x);
            for (u, d) in block.iter().enumerate() {
                let single = squared_euclidean_body(&w[u * dim..(u + 1) * dim], &x);
                assert_eq!(d.to_bits(), single.to_bits(), "dim {dim} unit {u}");
            }
        }
    }

    #[test]
    fn lane_argmin_matches_a_sequential_scan() {
        for n in [1usize, 5, 8, 9, 23, 400] {
            for seed in 0..20u32 {
                // Few distinct values, so that ties across lanes happen.
                let g: Vec<f64> = (0..n).map(|j| ((j as u32 * 7 + seed) % 5) as f64).collect();
                let sq: Vec<f64> = (0..n).map(|j| ((j as u32 * 3 + seed) % 4) as f64).collect();
                let mut best = 0;
                for j in 0..n {
                    if sq[j] - 2.0 * g[j] < sq[best] - 2.0 * g[best] {
                        best = j;
                    }
                }
                assert_eq!(argmin_distance(&g, &sq), best, "n {n} seed {seed}");
                assert_eq!(argmin_distance_body(&g, &sq), best);
                let g32: Vec<f32> = g.iter().map(|v| *v as f32).collect();
                let sq32: Vec<f32> = sq.iter().map(|v| *v as f32).collect();
                assert_eq!(argmin_distance(&g32, &sq32), best, "f32 n {n} seed {seed}");
            }
        }
    }

    #[test]
    fn best_two_breaks_ties_low() {
        let w = [1.0f64, 1.0, 0.0, 1.0];
        assert_eq!(best_two(&w, &[1.0]), (0, 0.0, 1, 0.0));
        assert_eq!(best_two(&[3.0f64], &[1.0]).2, usize::MAX);
    }
}
