//! The inner loops: squared distances, best-matching-unit scans and the update of eq. 2.
//!
//! A distance keeps sixteen independent accumulators (lanes) and combines them in a fixed order,
//! so that it vectorizes and its rounding does not depend on the vector width: lane k takes a
//! row's elements k, k + 16, k + 32, ... in order (the last, partial chunk padded with zeros,
//! which add exactly nothing). On x86-64 a copy written for AVX-512 or AVX2 is chosen at run
//! time when the CPU has it (no `target-cpu=native` needed); fused multiply-add is deliberately
//! not used, so every copy rounds identically and a seeded run gives the same bits on every CPU.
//!
//! The codebook's rows lie `stride` values apart (see `codebook.rs`: padded with zeros to whole
//! chunks from dimension 16 on). A kernel given a sample of the row's length reads the padding
//! as data, which changes nothing (zeros against zeros); one given a sample of `dim` values
//! reads each row's first `dim` values, the last chunk through masks.

use crate::Float;

#[cfg(test)]
mod forced;
#[cfg(test)]
pub(crate) use forced::portable;
mod masked;

pub(crate) use masked::{
    load_masked, masked_move_toward_all, masked_nearest, masked_squared_euclidean,
};

/// Lanes of a distance: one AVX-512 register of `f32`s, one 64-byte cache line.
const LANES: usize = 16;

/// Units compared with a sample at once: four independent accumulator chains hide the latency
/// of the additions, each chunk of the sample is loaded once for four units, and the four
/// units' horizontal adds share shuffles.
const BLOCK: usize = 4;

/// Combines the sixteen lanes of a distance in a fixed order, by halving: lanes k and k + 8,
/// then k and k + 4, then neighbours. The order is the one vector code gets cheaply (two
/// half-register additions, then horizontal adds across four units), so all paths agree.
#[inline(always)]
fn reduce<T: Float>(acc: &[T; LANES]) -> T {
    let mut h8 = [T::zero(); 8];
    for k in 0..8 {
        h8[k] = acc[k] + acc[k + 8];
    }
    let mut h4 = [T::zero(); 4];
    for k in 0..4 {
        h4[k] = h8[k] + h8[k + 4];
    }
    (h4[0] + h4[1]) + (h4[2] + h4[3])
}

/// A chunk of exactly `LANES` values as an array, so that the compiler sees whole vectors.
#[inline(always)]
fn lanes<T: Float>(chunk: &[T]) -> &[T; LANES] {
    chunk.try_into().expect("chunks are LANES long")
}

/// Sixteen lanes of squared differences in the registers of one instruction set, and the update
/// of eq. 2. Every implementation computes the same values in the same order (see the module
/// documentation), so that all paths agree bit for bit. A trait (not closures) so that each
/// kernel is inlined into its caller and compiled with the caller's target features.
trait Vector<T: Float> {
    /// The registers that hold sixteen lanes.
    type V: Copy;
    fn zero() -> Self::V;
    /// acc += (w - x)^2 lane by lane, for the 16 values at `w` and `x`.
    fn step(acc: Self::V, w: &[T; LANES], x: &[T; LANES]) -> Self::V;
    fn to_array(v: Self::V) -> [T; LANES];

    /// [`Vector::step`] on the first `w.len() < LANES` lanes, the rest padded with zeros.
    #[inline(always)]
    fn step_partial(acc: Self::V, w: &[T], x: &[T]) -> Self::V {
        let (mut wp, mut xp) = ([T::zero(); LANES], [T::zero(); LANES]);
        wp[..w.len()].copy_from_slice(w);
        xp[..x.len()].copy_from_slice(x);
        Self::step(acc, &wp, &xp)
    }

    /// [`reduce`] of four units' accumulators.
    #[inline(always)]
    fn reduce4(acc: [Self::V; BLOCK]) -> [T; BLOCK] {
        let mut out = [T::zero(); BLOCK];
        for (o, a) in out.iter_mut().zip(acc) {
            *o = reduce(&Self::to_array(a));
        }
        out
    }
}

/// Plain Rust, for every target: the compiler vectorizes it as it can.
struct Portable;

impl<T: Float> Vector<T> for Portable {
    type V = [T; LANES];
    #[inline(always)]
    fn zero() -> Self::V {
        [T::zero(); LANES]
    }
    #[inline(always)]
    fn step(acc: Self::V, w: &[T; LANES], x: &[T; LANES]) -> Self::V {
        let mut d = [T::zero(); LANES];
        for k in 0..LANES {
            d[k] = w[k] - x[k];
        }
        let mut out = acc;
        for k in 0..LANES {
            out[k] += d[k] * d[k];
        }
        out
    }
    #[inline(always)]
    fn to_array(v: Self::V) -> [T; LANES] {
        v
    }
}

/// sum_k (a_k - b_k)^2 in the lanes of `S`.
#[inline(always)]
fn squared_euclidean_in<T: Float, S: Vector<T>>(a: &[T], b: &[T]) -> T {
    let mut acc = S::zero();
    let (ca, cb) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        acc = S::step(acc, lanes(x), lanes(y));
    }
    if !ra.is_empty() {
        acc = S::step_partial(acc, ra, rb);
    }
    reduce(&S::to_array(acc))
}

/// The squared distances from `x` to the `BLOCK` consecutive rows of `w` (`stride` values
/// apart, their first `x.len()` values), each computed exactly as [`squared_euclidean_in`] does
/// (same lanes, same order), so the two agree bit for bit.
#[inline(always)]
fn squared_euclidean_block<T: Float, S: Vector<T>>(w: &[T], stride: usize, x: &[T]) -> [T; BLOCK] {
    let dim = x.len();
    let (w0, w1, w2, w3) = (
        &w[..dim],
        &w[stride..stride + dim],
        &w[2 * stride..2 * stride + dim],
        &w[3 * stride..3 * stride + dim],
    );
    let mut acc = [S::zero(); BLOCK];
    let chunks = w0
        .chunks_exact(LANES)
        .zip(w1.chunks_exact(LANES))
        .zip(w2.chunks_exact(LANES))
        .zip(w3.chunks_exact(LANES))
        .zip(x.chunks_exact(LANES));
    for ((((c0, c1), c2), c3), xc) in chunks {
        let xc = lanes(xc);
        acc[0] = S::step(acc[0], lanes(c0), xc);
        acc[1] = S::step(acc[1], lanes(c1), xc);
        acc[2] = S::step(acc[2], lanes(c2), xc);
        acc[3] = S::step(acc[3], lanes(c3), xc);
    }
    let full = dim - dim % LANES;
    if full < dim {
        let xt = &x[full..];
        acc[0] = S::step_partial(acc[0], &w0[full..], xt);
        acc[1] = S::step_partial(acc[1], &w1[full..], xt);
        acc[2] = S::step_partial(acc[2], &w2[full..], xt);
        acc[3] = S::step_partial(acc[3], &w3[full..], xt);
    }
    S::reduce4(acc)
}

/// The nearest and second-nearest rows of `weights` to `x` by squared Euclidean distance,
/// `BLOCK` units at a time in the lanes of `S`; ties go to the lower index. Rows start `stride`
/// values apart and their first `x.len()` values are the unit's weights (see
/// [`Codebook`](crate::codebook::Codebook)).
#[inline(always)]
fn scan<T: Float, S: Vector<T>>(weights: &[T], stride: usize, x: &[T]) -> (usize, T, usize, T) {
    let mut best = BestTwo::new();
    let dim = x.len();
    let blocks = weights.chunks_exact(BLOCK * stride);
    let rest = blocks.remainder();
    let mut j = 0;
    for block in blocks {
        for d in squared_euclidean_block::<T, S>(block, stride, x) {
            best.consider(j, d);
            j += 1;
        }
    }
    for w in rest.chunks_exact(stride) {
        best.consider(j, squared_euclidean_in::<T, S>(&w[..dim], x));
        j += 1;
    }
    best.into_tuple()
}

/// The nearest row of `weights` to `x`: the winner [`scan`] finds, without tracking the
/// runner-up, so that choosing it is a few branch-free selects per four units (in [`Nearest`])
/// rather than compares and jumps per unit; on a 20 x 20 map of 100-dimensional rows they
/// were about a third of a scan's time.
#[inline(always)]
fn nearest_scan<T: Float, S: Vector<T>>(weights: &[T], stride: usize, x: &[T]) -> usize {
    let mut best = Nearest::new();
    let dim = x.len();
    let blocks = weights.chunks_exact(BLOCK * stride);
    let rest = blocks.remainder();
    for (b, block) in blocks.enumerate() {
        best.consider4(b * BLOCK, squared_euclidean_block::<T, S>(block, stride, x));
    }
    let first = (weights.len() / stride) - rest.len() / stride;
    best.finish(
        first,
        rest.chunks_exact(stride)
            .map(|w| squared_euclidean_in::<T, S>(&w[..dim], x)),
    )
}

/// The running nearest unit of each of `BLOCK` lanes (lane k sees units k, k + 4, ...), each
/// keeping its first minimum (strict <), combined at the end by value, then index: the unit a
/// sequential scan finds (ties to the lowest index; all distances infinite: unit 0).
struct Nearest<T> {
    d: [T; BLOCK],
    j: [usize; BLOCK],
}

impl<T: Float> Nearest<T> {
    /// Lane k starts at unit k with an infinite distance: consistent with unit k's own
    /// distance, whatever it is, once the first block has been considered.
    #[inline(always)]
    fn new() -> Self {
        Self {
            d: [T::of(f64::INFINITY); BLOCK],
            j: [0, 1, 2, 3],
        }
    }

    /// Units `base..base + BLOCK` at distances `d`.
    #[inline(always)]
    fn consider4(&mut self, base: usize, d: [T; BLOCK]) {
        let lanes = self.d.iter_mut().zip(&mut self.j);
        for (k, (&dk, (bd, bj))) in d.iter().zip(lanes).enumerate() {
            let lt = dk < *bd;
            *bd = if lt { dk } else { *bd };
            *bj = if lt { base + k } else { *bj };
        }
    }

    /// The winner, given the distances of the units `first..` that no block covered (every
    /// unit when `first` is 0).
    #[inline(always)]
    fn finish(self, first: usize, rest: impl Iterator<Item = T>) -> usize {
        let (mut b, mut bd) = (usize::MAX, T::of(f64::INFINITY));
        if first > 0 {
            for (&j, &d) in self.j.iter().zip(&self.d) {
                if b == usize::MAX || d < bd || (d == bd && j < b) {
                    (b, bd) = (j, d);
                }
            }
        }
        for (j, d) in (first..).zip(rest) {
            if b == usize::MAX || d < bd {
                (b, bd) = (j, d);
            }
        }
        b
    }
}

/// w_j += h_j (x - w_j) for every unit whose |h_j| is at least `T::NEGLIGIBLE_H`
/// (epsilon^2: 1.4e-14 for `f32`, 4.9e-32 for `f64`).
///
/// A smaller h changes a weight by less than epsilon^2 |x - w|, which rounds away unless the
/// sample is more than 1/epsilon times farther from the weight than the weight is from zero; but
/// its products are often subnormal, and each subnormal multiplication costs about a hundred
/// cycles on x86. Late in training, with a small radius, most units of a Gaussian neighbourhood
/// have such an h, and skipping them makes a step several times faster.
///
/// The units go last to first: a winner search has just read the codebook first to last, so the
/// last units are still in the L1 cache, and the next search finds the first ones there.
#[inline(always)]
fn move_toward_all_body<T: Float>(weights: &mut [T], stride: usize, x: &[T], h: &[f64]) {
    for (w, hj) in weights.chunks_exact_mut(stride).zip(h).rev() {
        if moves::<T>(*hj) {
            move_toward(&mut w[..x.len()], x, T::of(*hj));
        }
    }
}

/// Whether a unit with neighbourhood weight `h` moves (see [`move_toward_all_body`]).
#[inline(always)]
fn moves<T: Float>(h: f64) -> bool {
    h.abs() >= T::NEGLIGIBLE_H
}

/// w += h (x - w), element by element: eq. 2 for one unit.
#[inline(always)]
fn move_toward<T: Float>(w: &mut [T], x: &[T], h: T) {
    for (wk, xk) in w.iter_mut().zip(x) {
        *wk += h * (*xk - *wk);
    }
}

/// The portable nearest-unit scan.
#[inline(always)]
fn nearest_body<T: Float>(weights: &[T], stride: usize, x: &[T]) -> usize {
    nearest_scan::<T, Portable>(weights, stride, x)
}

/// The portable best-two scan.
#[inline(always)]
fn best_two_body<T: Float>(weights: &[T], stride: usize, x: &[T]) -> (usize, T, usize, T) {
    scan::<T, Portable>(weights, stride, x)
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

#[cfg(target_arch = "x86_64")]
mod x86;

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
fn finish_argmin<T: Float>(best: &[T], idx: &[u32], g: &[T], sq: &[T], full: usize) -> usize {
    let (mut b, mut bd) = (usize::MAX, T::of(f64::INFINITY));
    for k in 0..best.len().min(full) {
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

/// How many j have low_j - (g_j + g_j) - cross_j rho <= limit: the candidate test of the batch
/// winners (see `gemm_winners`). Element by element, so every vector width gives the same count.
#[inline(always)]
fn count_at_most_body<T: Float>(low: &[T], g: &[T], cross: &[T], rho: T, limit: T) -> usize {
    let mut n = 0u32;
    for ((l, gj), c) in low.iter().zip(g).zip(cross) {
        n += u32::from(*l - (*gj + *gj) - *c * rho <= limit);
    }
    n as usize
}

/// See [`count_at_most_body`]; compiled for AVX2 where the CPU has it, so that the compiler
/// vectorizes the compares (a hand-written AVX-512 copy was slower: docs/benchmarks.md, "What
/// changed in som-core, session 9").
pub(crate) fn count_at_most<T: Float>(low: &[T], g: &[T], cross: &[T], rho: T, limit: T) -> usize {
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { x86::count_at_most(low, g, cross, rho, limit) };
    }
    count_at_most_body(low, g, cross, rho, limit)
}

/// See [`argmin_distance_body`].
pub(crate) fn argmin_distance<T: Float>(g: &[T], sq: &[T]) -> usize {
    #[cfg(target_arch = "x86_64")]
    if has_avx512()
        && let (Some(g), Some(sq)) = (T::as_f32_slice(g), T::as_f32_slice(sq))
    {
        // SAFETY: the CPU supports AVX-512F, checked just above.
        return unsafe { x86::argmin_distance_f32_avx512(g, sq) };
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        if let (Some(g), Some(sq)) = (T::as_f32_slice(g), T::as_f32_slice(sq)) {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { x86::argmin_distance_f32(g, sq) };
        }
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { x86::argmin_distance(g, sq) };
    }
    argmin_distance_body(g, sq)
}

/// xc = x - mu row by row (rows of `mu.len()` values) and each centred row's squared norm
/// into `norms` (sixteen lanes summed pairwise: any order of the additions has the bound the
/// batch winners' filter assumes, `gemm_winners.rs`).
#[inline(always)]
fn centre_rows_body<T: Float>(x: &[T], mu: &[T], xc: &mut [T], norms: &mut Vec<T>) {
    let dim = mu.len();
    for (c, r) in xc.chunks_exact_mut(dim).zip(x.chunks_exact(dim)) {
        let mut acc = [T::zero(); LANES];
        for ((cc, rc), mc) in c
            .chunks_mut(LANES)
            .zip(r.chunks(LANES))
            .zip(mu.chunks(LANES))
        {
            for (k, ((o, a), m)) in cc.iter_mut().zip(rc).zip(mc).enumerate() {
                *o = *a - *m;
                acc[k] += *o * *o;
            }
        }
        norms.push(reduce(&acc));
    }
}

/// See [`centre_rows_body`]; compiled for AVX-512 where the CPU has it.
#[inline]
pub(crate) fn centre_rows<T: Float>(x: &[T], mu: &[T], xc: &mut [T], norms: &mut Vec<T>) {
    #[cfg(target_arch = "x86_64")]
    if has_avx512() {
        if let (Some(x), Some(mu), Some(xc), Some(norms)) = (
            T::as_f32_slice(x),
            T::as_f32_slice(mu),
            T::as_f32_slice_mut(xc),
            T::as_f32_vec_mut(norms),
        ) {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            return unsafe { x86::centre_rows_f32_avx512(x, mu, xc, norms) };
        }
        // SAFETY: the CPU supports AVX-512F, checked just above.
        return unsafe { x86::centre_rows(x, mu, xc, norms) };
    }
    centre_rows_body(x, mu, xc, norms)
}

/// sums += x scaled to a fixed-point grid: each value times its `mult`, truncated to an
/// integer, added exactly (the batch accumulator's sums).
///
/// # Safety
/// Every |x_d mult_d| < 2^63 and finite (the accumulator's range check), so that the
/// truncation is defined.
#[inline(always)]
unsafe fn add_scaled_body<T: Float>(sums: &mut [i128], x: &[T], mult: &[f64]) {
    for ((s, v), m) in sums.iter_mut().zip(x).zip(mult) {
        let scaled = v.as_f64() * m;
        // SAFETY: the caller's contract: finite and |scaled| < 2^63.
        *s += unsafe { scaled.to_int_unchecked::<i64>() } as i128;
    }
}

/// See [`add_scaled_body`]; eight values at a time in AVX-512 registers where the CPU has
/// AVX-512F and DQ (the same products, truncations and integer sums: the same bits).
///
/// # Safety
/// As [`add_scaled_body`].
#[inline]
pub(crate) unsafe fn add_scaled<T: Float>(sums: &mut [i128], x: &[T], mult: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if has_avx512dq() {
        // SAFETY: the CPU supports AVX-512F and DQ, checked just above; the range is the
        // caller's contract.
        unsafe {
            if let Some(x) = T::as_f32_slice(x) {
                return x86::add_scaled_f32_avx512(sums, x, mult);
            }
            if let Some(x) = T::as_f64_slice(x) {
                return x86::add_scaled_f64_avx512(sums, x, mult);
            }
        }
    }
    // SAFETY: the caller's contract.
    unsafe { add_scaled_body(sums, x, mult) }
}

/// out += a x, element by element: a multiplication and an addition each (no fused
/// multiply-add), so every vector width gives the same bits. The batch epoch's neighbourhood
/// sums (`smoothing.rs`).
#[inline(always)]
fn axpy_body(out: &mut [f64], a: f64, x: &[f64]) {
    for (o, v) in out.iter_mut().zip(x) {
        *o += a * *v;
    }
}

/// See [`axpy_body`]; compiled for AVX-512 or AVX2 where the CPU has it (the portable build
/// targets SSE2: two values an instruction, against eight).
#[inline]
pub(crate) fn axpy(out: &mut [f64], a: f64, x: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if has_avx512() {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            return unsafe { x86::axpy_avx512(out, a, x) };
        }
        if has_avx2() {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { x86::axpy_avx2(out, a, x) };
        }
    }
    axpy_body(out, a, x)
}

#[cfg(target_arch = "x86_64")]
#[inline]
fn has_avx2() -> bool {
    !portable_forced() && std::arch::is_x86_feature_detected!("avx2")
}

/// Whether the AVX-512F kernels run (the CPU has them and the portable ones are not forced).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx512() -> bool {
    !portable_forced() && std::arch::is_x86_feature_detected!("avx512f")
}

#[cfg(target_arch = "x86_64")]
#[inline]
fn has_avx512dq() -> bool {
    has_avx512() && std::arch::is_x86_feature_detected!("avx512dq")
}

/// Whether the portable kernels run although the CPU has vector ones: always in a build with
/// `--cfg somrl_portable_kernels` (CI runs this crate's tests so, `.ci/portable`: the code every
/// other architecture runs, tested on x86 too), and in this crate's unit tests on a thread
/// inside [`forced::portable`]. A constant `false` otherwise, so dispatch costs nothing more.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn portable_forced() -> bool {
    #[cfg(test)]
    if forced::active() {
        return true;
    }
    cfg!(somrl_portable_kernels)
}

/// Squared Euclidean distance between two equally long slices.
#[inline]
pub(crate) fn squared_euclidean<T: Float>(a: &[T], b: &[T]) -> T {
    squared_euclidean_in::<T, Portable>(a, b)
}

/// The vector instruction set the scans run in: `Some(true)` for AVX-512, `Some(false)` for
/// AVX2, `None` for neither (the portable copy).
#[cfg(target_arch = "x86_64")]
#[inline]
fn vector_isa() -> Option<bool> {
    if has_avx512() {
        Some(true)
    } else {
        has_avx2().then_some(false)
    }
}

/// The best and second-best units for `x` among the rows of `weights`, `stride` values apart;
/// the second is `usize::MAX` on a one-unit map.
pub(crate) fn best_two<T: Float>(weights: &[T], stride: usize, x: &[T]) -> (usize, T, usize, T) {
    #[cfg(target_arch = "x86_64")]
    if let Some(wide) = vector_isa() {
        if let (Some(w), Some(x)) = (T::as_f32_slice(weights), T::as_f32_slice(x)) {
            // SAFETY: `vector_isa` found the instruction set `wide` names.
            let (b1, d1, b2, d2) = unsafe { x86::best_two_f32(wide, w, stride, x) };
            return (b1, T::of(f64::from(d1)), b2, T::of(f64::from(d2)));
        }
        if let (Some(w), Some(x)) = (T::as_f64_slice(weights), T::as_f64_slice(x)) {
            // SAFETY: as above.
            let (b1, d1, b2, d2) = unsafe { x86::best_two_f64(wide, w, stride, x) };
            return (b1, T::of(d1), b2, T::of(d2));
        }
    }
    best_two_body(weights, stride, x)
}

/// The best-matching unit for `x` among the rows of `weights`, `stride` values apart: the first
/// unit [`best_two`] returns.
pub(crate) fn nearest<T: Float>(weights: &[T], stride: usize, x: &[T]) -> usize {
    #[cfg(target_arch = "x86_64")]
    if let Some(wide) = vector_isa() {
        if let (Some(w), Some(x)) = (T::as_f32_slice(weights), T::as_f32_slice(x)) {
            // SAFETY: `vector_isa` found the instruction set `wide` names.
            return unsafe { x86::nearest_f32(wide, w, stride, x) };
        }
        if let (Some(w), Some(x)) = (T::as_f64_slice(weights), T::as_f64_slice(x)) {
            // SAFETY: as above.
            return unsafe { x86::nearest_f64(wide, w, stride, x) };
        }
    }
    nearest_body(weights, stride, x)
}

/// The update of eq. 2 toward `x` with weights `h` ([`move_toward_all`]), then the
/// best-matching unit for the next sample `y` ([`nearest`]): on AVX-512 one fused pass over an
/// `f32` codebook, elsewhere the two in turn; the same weights and answer either way.
pub(crate) fn update_then_nearest<T: Float>(
    weights: &mut [T],
    stride: usize,
    x: &[T],
    h: &[f64],
    y: &[T],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    if has_avx512()
        && let (Some(w), Some(xs), Some(ys)) = (
            T::as_f32_slice_mut(weights),
            T::as_f32_slice(x),
            T::as_f32_slice(y),
        )
    {
        // SAFETY: the CPU supports AVX-512F, checked just above.
        return unsafe { x86::update_scan_f32_avx512(w, stride, xs, h, ys) };
    }
    move_toward_all(weights, stride, x, h);
    nearest(weights, stride, y)
}

/// w_j += h_j (x - w_j) for every unit j with |h_j| >= `T::NEGLIGIBLE_H`, the rows of
/// `weights` `stride` values apart.
pub(crate) fn move_toward_all<T: Float>(weights: &mut [T], stride: usize, x: &[T], h: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if has_avx512()
        && x.len() == stride
        && stride.is_multiple_of(LANES)
        && let (Some(w), Some(xs)) = (T::as_f32_slice_mut(weights), T::as_f32_slice(x))
    {
        // SAFETY: the CPU supports AVX-512F, checked just above.
        unsafe { x86::move_toward_all_f32_avx512(w, stride, xs, h) };
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx2() {
        // SAFETY: the CPU supports AVX2, checked just above.
        unsafe { x86::move_toward_all(weights, stride, x, h) };
        return;
    }
    move_toward_all_body(weights, stride, x, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows of `dim` values from `compact`, `stride` values apart, padded with zeros.
    fn pad<T: Float>(compact: &[T], dim: usize, stride: usize) -> Vec<T> {
        let mut out = Vec::new();
        for row in compact.chunks_exact(dim) {
            out.extend_from_slice(row);
            out.resize(out.len() + stride - dim, T::zero());
        }
        out
    }

    /// The rows of a padded codebook back to back.
    fn unpad<T: Float>(padded: &[T], dim: usize, stride: usize) -> Vec<T> {
        padded
            .chunks_exact(stride)
            .flat_map(|r| r[..dim].iter().copied())
            .collect()
    }

    /// The strides to test for `dim`: unpadded, the codebook's, and one more chunk.
    fn strides(dim: usize) -> Vec<usize> {
        let padded = crate::codebook::stride_for(dim).expect("a small dimension");
        let mut s = vec![dim, padded, dim.next_multiple_of(16) + 16];
        s.dedup();
        s
    }

    #[test]
    fn every_instruction_set_gives_the_portable_bits() {
        let bits32 = |r: (usize, f32, usize, f32)| (r.0, r.1.to_bits(), r.2, r.3.to_bits());
        let bits64 = |r: (usize, f64, usize, f64)| (r.0, r.1.to_bits(), r.2, r.3.to_bits());
        for dim in [1usize, 7, 8, 9, 15, 16, 17, 37, 100] {
            let x: Vec<f32> = (0..dim).map(|i| (i as f32 * 0.37).sin()).collect();
            let wc: Vec<f32> = (0..dim * 9).map(|i| (i as f32 * 0.11).cos()).collect();
            let (x64, wc64): (Vec<f64>, Vec<f64>) = (
                x.iter().map(|v| f64::from(*v) * 1.1).collect(),
                wc.iter().map(|v| f64::from(*v) * 0.9).collect(),
            );
            let (p32, p64) = (
                bits32(best_two_body(&wc, dim, &x)),
                bits64(best_two_body(&wc64, dim, &x64)),
            );
            let h: Vec<f64> = (0..9).map(|j| 0.1 * j as f64).collect();
            let mut portable = wc.clone();
            move_toward_all_body(&mut portable, dim, &x, &h);
            let mut portable64 = wc64.clone();
            move_toward_all_body(&mut portable64, dim, &x64, &h);
            for s in strides(dim) {
                let (w, w64) = (pad(&wc, dim, s), pad(&wc64, dim, s));
                let at = format!("dim {dim} stride {s}");
                assert_eq!(bits32(best_two_body(&w, s, &x)), p32, "portable f32, {at}");
                assert_eq!(bits32(best_two(&w, s, &x)), p32, "dispatched f32, {at}");
                assert_eq!(bits64(best_two(&w64, s, &x64)), p64, "dispatched f64, {at}");
                #[cfg(target_arch = "x86_64")]
                {
                    if has_avx2() {
                        // SAFETY: the CPU supports AVX2, checked just above.
                        unsafe {
                            assert_eq!(bits32(x86::best_two_f32_avx2(&w, s, &x)), p32, "{at}");
                            assert_eq!(bits64(x86::best_two_f64_avx2(&w64, s, &x64)), p64);
                            let (mut a, mut b) = (w.clone(), w64.clone());
                            x86::move_toward_all(&mut a, s, &x, &h);
                            x86::move_toward_all(&mut b, s, &x64, &h);
                            assert_eq!(unpad(&a, dim, s), portable, "avx2 update, {at}");
                            assert_eq!(unpad(&b, dim, s), portable64, "avx2 update, {at}");
                            assert_eq!(a, pad(&portable, dim, s), "the padding stays zero");
                        }
                    }
                    if has_avx512() {
                        // SAFETY: the CPU supports AVX-512F, checked just above.
                        unsafe {
                            let got = x86::best_two_f32_avx512(&w, s, &x);
                            assert_eq!(bits32(got), p32, "avx512, {at}");
                            assert_eq!(bits64(x86::best_two_f64_avx512(&w64, s, &x64)), p64);
                        }
                    }
                }
                let (mut d32, mut d64) = (w.clone(), w64.clone());
                move_toward_all(&mut d32, s, &x, &h);
                move_toward_all(&mut d64, s, &x64, &h);
                assert_eq!(d32, pad(&portable, dim, s), "dispatched update, {at}");
                assert_eq!(d64, pad(&portable64, dim, s), "dispatched update, {at}");
            }
        }
    }

    #[test]
    fn the_centring_kernels_give_the_portable_bits() {
        for dim in [1usize, 7, 15, 16, 17, 33, 100, 784] {
            for rows in [0usize, 1, 3, 256] {
                let x: Vec<f32> = (0..rows * dim)
                    .map(|i| 1e4 + (i as f32 * 0.37).sin() * 3.0)
                    .collect();
                let mu: Vec<f32> = (0..dim).map(|i| 1e4 + (i as f32 * 0.11).cos()).collect();
                let (mut want, mut want_norms) = (vec![0f32; x.len()], Vec::new());
                centre_rows_body(&x, &mu, &mut want, &mut want_norms);
                let (mut got, mut got_norms) = (vec![0f32; x.len()], Vec::new());
                centre_rows(&x, &mu, &mut got, &mut got_norms);
                let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "dim {dim}, {rows} rows");
                assert_eq!(
                    bits(&got_norms),
                    bits(&want_norms),
                    "dim {dim}, {rows} rows"
                );
                let (x64, mu64): (Vec<f64>, Vec<f64>) = (
                    x.iter().map(|v| f64::from(*v)).collect(),
                    mu.iter().map(|v| f64::from(*v)).collect(),
                );
                let (mut want, mut want_norms) = (vec![0f64; x.len()], Vec::new());
                centre_rows_body(&x64, &mu64, &mut want, &mut want_norms);
                let (mut got, mut got_norms) = (vec![0f64; x.len()], Vec::new());
                centre_rows(&x64, &mu64, &mut got, &mut got_norms);
                assert_eq!(got, want, "f64, dim {dim}, {rows} rows");
                assert_eq!(got_norms, want_norms, "f64, dim {dim}, {rows} rows");
            }
        }
    }

    /// The vectorized fixed-point sums against the scalar ones: every length around the
    /// vector width, signs, carries out of and borrows into the low halves, f32 and f64.
    #[test]
    fn the_vector_sums_give_the_scalar_sums() {
        let starts = [
            0i128,
            u64::MAX as i128,
            (u64::MAX as i128) - 5,
            1i128 << 64,
            -(1i128 << 64),
            -1,
            i128::MAX / 4,
            i128::MIN / 4,
        ];
        for len in [1usize, 7, 8, 9, 15, 16, 17, 100] {
            let x32: Vec<f32> = (0..len)
                .map(|i| ((i as f32) * 0.77).sin() * if i % 3 == 0 { 1e4 } else { 3.0 })
                .collect();
            let x64: Vec<f64> = x32.iter().map(|v| f64::from(*v) * 1.000_1).collect();
            // Powers of two, so that |x mult| stays below 2^63: the range check's contract.
            let mult: Vec<f64> = (0..len).map(|i| 2f64.powi(40 + (i % 5) as i32)).collect();
            for s0 in starts {
                // The same low half in every sum (the carries it makes or not), the high
                // halves apart.
                let start: Vec<i128> = (0..len).map(|i| s0 + ((i as i128 % 7) << 64)).collect();
                for round in 0..2 {
                    let (mut want, mut got) = (start.clone(), start.clone());
                    // SAFETY: |x mult| < 1.1e4 2^44 < 2^63, finite.
                    unsafe {
                        if round == 0 {
                            add_scaled_body(&mut want, &x32, &mult);
                            add_scaled(&mut got, &x32, &mult);
                        } else {
                            add_scaled_body(&mut want, &x64, &mult);
                            add_scaled(&mut got, &x64, &mult);
                        }
                    }
                    assert_eq!(got, want, "len {len}, start {s0}, round {round}");
                }
            }
        }
    }

    #[test]
    fn the_fused_update_and_search_equal_the_two_in_turn() {
        for dim in [1usize, 3, 12, 16, 17, 31, 100] {
            for units in [1usize, 4, 5, 9, 12] {
                let x: Vec<f32> = (0..dim).map(|i| (i as f32 * 0.37).sin()).collect();
                let y: Vec<f32> = (0..dim).map(|i| (i as f32 * 0.71).cos()).collect();
                for ties in [false, true] {
                    // With `ties`, rows repeat every three units (as do the h below), so that
                    // several units are equally near y, within a block and across blocks.
                    let wc: Vec<f32> = (0..dim * units)
                        .map(|i| {
                            let row = if ties { (i / dim) % 3 } else { i / dim };
                            ((row * dim + i % dim) as f32 * 0.11).cos()
                        })
                        .collect();
                    // Some units move, some have a negligible h (not written), one has h = 0.
                    let h: Vec<f64> = (0..units)
                        .map(|j| match j % 3 {
                            0 => 0.1 * (j + 1) as f64,
                            1 => 1e-20,
                            _ => 0.0,
                        })
                        .collect();
                    let mut apart = wc.clone();
                    move_toward_all_body(&mut apart, dim, &x, &h);
                    let want = best_two_body(&apart, dim, &y).0;
                    for s in strides(dim) {
                        let at = format!("dim {dim} units {units} stride {s}");
                        let mut fused = pad(&wc, dim, s);
                        let got = update_then_nearest(&mut fused, s, &x, &h, &y);
                        assert_eq!(fused, pad(&apart, dim, s), "weights, {at}");
                        assert_eq!(got, want, "winner, {at}");
                        // Values just past the codebook are never written (the last row's tail
                        // goes through masks when it ends the codebook; the other rows' tails are
                        // written whole, their spill-over unchanged).
                        let mut spill = pad(&wc, dim, s);
                        let n = spill.len();
                        spill.extend_from_slice(&[7.0; 16]);
                        let got = update_then_nearest(&mut spill[..n], s, &x, &h, &y);
                        assert_eq!(&spill[..n], &pad(&apart, dim, s)[..], "spill, {at}");
                        assert_eq!(&spill[n..], &[7.0; 16], "nothing past the codebook changes");
                        assert_eq!(got, want);
                    }
                }
            }
        }
    }

    /// The definition, written as plainly as possible: element e goes to lane e mod 16, each
    /// lane in order.
    fn reference_distance(w: &[f32], x: &[f32]) -> f32 {
        let mut acc = [0f32; LANES];
        for (e, (we, xe)) in w.iter().zip(x).enumerate() {
            let d = we - xe;
            acc[e % LANES] += d * d;
        }
        reduce(&acc)
    }

    #[test]
    fn every_path_follows_the_lane_definition() {
        for dim in [1usize, 3, 8, 13, 16, 17, 31, 100] {
            let units = 9;
            let x: Vec<f32> = (0..dim).map(|i| (i as f32 * 0.91).sin() * 7.0).collect();
            let w: Vec<f32> = (0..dim * units)
                .map(|i| (i as f32 * 0.13).cos() * 5.0)
                .collect();
            let reference: Vec<u32> = w
                .chunks_exact(dim)
                .map(|row| reference_distance(row, &x).to_bits())
                .collect();
            let single: Vec<u32> = w
                .chunks_exact(dim)
                .map(|row| squared_euclidean(row, &x).to_bits())
                .collect();
            assert_eq!(single, reference, "dim {dim}");
            let block = squared_euclidean_block::<f32, Portable>(&w[..BLOCK * dim], dim, &x);
            assert_eq!(block.map(f32::to_bits), reference[..BLOCK], "dim {dim}");
            let (b1, d1, b2, d2) = best_two(&w, dim, &x);
            assert_eq!((d1.to_bits(), d2.to_bits()), (reference[b1], reference[b2]));
            let mut by_distance: Vec<usize> = (0..units).collect();
            by_distance.sort_by(|a, b| {
                f32::from_bits(reference[*a]).total_cmp(&f32::from_bits(reference[*b]))
            });
            assert_eq!((b1, b2), (by_distance[0], by_distance[1]), "dim {dim}");
        }
    }

    #[test]
    fn lane_argmin_matches_a_sequential_scan() {
        for n in [
            1usize, 5, 8, 9, 16, 17, 23, 33, 48, 63, 64, 65, 80, 127, 128, 129, 400, 900,
        ] {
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
                #[cfg(target_arch = "x86_64")]
                {
                    if has_avx2() {
                        // SAFETY: the CPU supports AVX2, checked just above.
                        assert_eq!(unsafe { x86::argmin_distance_f32(&g32, &sq32) }, best);
                    }
                    if has_avx512() {
                        // SAFETY: the CPU supports AVX-512F, checked just above.
                        let got = unsafe { x86::argmin_distance_f32_avx512(&g32, &sq32) };
                        assert_eq!(got, best, "avx512 n {n} seed {seed}");
                    }
                }
            }
        }
    }

    /// The candidate count on every path, on values that put units exactly at the limit.
    #[test]
    fn the_candidate_count_is_the_same_on_every_path() {
        for n in [1usize, 7, 16, 17, 31, 400, 900] {
            let low: Vec<f32> = (0..n).map(|j| ((j * 13) % 7) as f32).collect();
            let g: Vec<f32> = (0..n).map(|j| ((j * 5) % 3) as f32 * 0.5).collect();
            let cross: Vec<f32> = (0..n).map(|j| ((j * 11) % 4) as f32 * 0.25).collect();
            for (rho, limit) in [(0.0, 2.0), (1.0, 3.0), (2.0, -1.0), (0.5, f32::INFINITY)] {
                let want = low
                    .iter()
                    .zip(&g)
                    .zip(&cross)
                    .filter(|((l, g), c)| **l - (**g + **g) - **c * rho <= limit)
                    .count();
                assert_eq!(count_at_most_body(&low, &g, &cross, rho, limit), want);
                assert_eq!(count_at_most(&low, &g, &cross, rho, limit), want, "n {n}");
                let portable = forced::portable(|| count_at_most(&low, &g, &cross, rho, limit));
                assert_eq!(portable, want, "portable, n {n}");
            }
        }
    }

    /// A unique minimum in the last, partial chunk (past the vector passes): found there.
    #[test]
    fn lane_argmin_finds_a_minimum_in_the_tail() {
        for n in [17usize, 33, 65, 100, 401] {
            let g: Vec<f32> = (0..n)
                .map(|j| if j == n - 1 { 10.0 } else { (j % 7) as f32 })
                .collect();
            let sq = vec![1.0f32; n];
            assert_eq!(argmin_distance(&g, &sq), n - 1, "n {n}");
            assert_eq!(argmin_distance_body(&g, &sq), n - 1, "n {n}");
        }
    }

    /// Scores that are NaN or infinite (the batch winners never pass them, but the kernel is
    /// general): every path finds what the portable lanes find.
    #[test]
    fn lane_argmin_with_scores_that_are_not_finite_matches_the_portable_lanes() {
        for n in [16usize, 17, 40, 64, 65, 100] {
            for (bad, value) in [
                (0, f32::NAN),
                (5, f32::NAN),
                (n - 1, f32::NAN),
                (3, f32::INFINITY),
            ] {
                for all in [false, true] {
                    let mut g: Vec<f32> = (0..n).map(|j| ((j * 7) % 5) as f32).collect();
                    let sq: Vec<f32> = (0..n).map(|j| ((j * 3) % 4) as f32).collect();
                    for (j, v) in g.iter_mut().enumerate() {
                        if j == bad || all {
                            *v = -value;
                        }
                    }
                    let want = argmin_distance_body(&g, &sq);
                    assert_eq!(argmin_distance(&g, &sq), want, "n {n} bad {bad} all {all}");
                }
            }
        }
    }

    #[test]
    fn the_nearest_unit_is_the_best_of_best_two_on_every_path() {
        // Few distinct rows (ties across the lanes of a block and across blocks) and rows so
        // far away that their distances overflow to infinity.
        for dim in [1usize, 5, 16, 100] {
            for units in [1usize, 2, 3, 4, 5, 8, 9, 13, 400] {
                for seed in 0..6usize {
                    let wc: Vec<f32> = (0..units * dim)
                        .map(|i| match ((i / dim) * 7 + seed) % 5 {
                            4 => 3e38,
                            v => v as f32,
                        })
                        .collect();
                    let x: Vec<f32> = (0..dim).map(|k| ((k + seed) % 3) as f32).collect();
                    let wc64: Vec<f64> = wc.iter().map(|v| f64::from(*v) * 1e300).collect();
                    let x64: Vec<f64> = x.iter().map(|v| f64::from(*v)).collect();
                    for s in strides(dim) {
                        let (w, w64) = (pad(&wc, dim, s), pad(&wc64, dim, s));
                        let at = format!("dim {dim} units {units} seed {seed} stride {s}");
                        let want = best_two_body(&w, s, &x).0;
                        assert_eq!(nearest_body(&w, s, &x), want, "portable, {at}");
                        assert_eq!(nearest(&w, s, &x), want, "dispatched, {at}");
                        let want64 = best_two_body(&w64, s, &x64).0;
                        assert_eq!(nearest(&w64, s, &x64), want64, "f64, {at}");
                        #[cfg(target_arch = "x86_64")]
                        if has_avx2() {
                            // SAFETY: the CPU supports AVX2, checked just above.
                            unsafe {
                                assert_eq!(x86::nearest_f32_avx2(&w, s, &x), want, "{at}");
                                assert_eq!(x86::nearest_f64_avx2(&w64, s, &x64), want64);
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn best_two_breaks_ties_low() {
        let w = [1.0f64, 1.0, 0.0, 1.0];
        assert_eq!(best_two(&w, 1, &[1.0]), (0, 0.0, 1, 0.0));
        assert_eq!(best_two(&[3.0f64], 1, &[1.0]).2, usize::MAX);
    }
}
