//! The kernels of samples with missing components (see `missing`): the squared distance over
//! the present components only, the nearest unit by it, and the update of eq. 2 on the present
//! components only.
//!
//! A missing component contributes exactly 0 to its lane (selected, not multiplied, so that a
//! value left in a missing slot, even a NaN, never reaches a sum), and the lanes are combined
//! by the plain kernels' [`reduce`](super::reduce) in the same order: with every component
//! present a masked distance has the bits of the plain one. The loops are plain Rust compiled
//! for AVX-512 or AVX2 where the CPU has them (chosen at run time, as the plain kernels are),
//! with only subtractions, multiplications, additions and selects, so every copy rounds alike.

use super::{BLOCK, LANES, Portable, Vector, lanes, moves, reduce};
use crate::Float;

/// sum over present k of (w_k - x_k)^2, lane k taking components k, k + 16, ..., as
/// `squared_euclidean` does (`w` at least `x.len()` long, `present` as long as `x`).
#[inline(always)]
fn masked_squared_body<T: Float>(w: &[T], x: &[T], present: &[bool]) -> T {
    let mut acc = [T::zero(); LANES];
    let n = x.len();
    let full = n - n % LANES;
    let (w, x, p) = (&w[..n], &x[..n], &present[..n]);
    for ((wc, xc), pc) in w[..full]
        .chunks_exact(LANES)
        .zip(x[..full].chunks_exact(LANES))
        .zip(p[..full].chunks_exact(LANES))
    {
        for k in 0..LANES {
            let d = if pc[k] { wc[k] - xc[k] } else { T::zero() };
            acc[k] += d * d;
        }
    }
    for k in 0..n - full {
        let d = if p[full + k] {
            w[full + k] - x[full + k]
        } else {
            T::zero()
        };
        acc[k] += d * d;
    }
    reduce(&acc)
}

/// `w` times the mask `m`, lane by lane: w_k where present, 0 where missing.
#[inline(always)]
fn masked<T: Float>(w: &[T; LANES], m: &[T; LANES]) -> [T; LANES] {
    let mut out = [T::zero(); LANES];
    for k in 0..LANES {
        out[k] = w[k] * m[k];
    }
    out
}

/// The squared distances over the present components from `xm` (the sample with 0 in its
/// missing components) to the `BLOCK` rows of `w` (`stride` apart), `m` the mask as 1 or 0 per
/// component, in the lanes of `S`: the plain kernels' (w_k m_k - xm_k)^2, which is
/// (w_k - x_k)^2 exactly for a present component and 0 for a missing one (weights are
/// finite), summed and reduced in the plain kernels' order (as `squared_euclidean_block`).
#[inline(always)]
fn masked_block<T: Float, S: Vector<T>>(w: &[T], stride: usize, xm: &[T], m: &[T]) -> [T; BLOCK] {
    let n = xm.len();
    let (w0, w1, w2, w3) = (
        &w[..n],
        &w[stride..stride + n],
        &w[2 * stride..2 * stride + n],
        &w[3 * stride..3 * stride + n],
    );
    let mut acc = [S::zero(); BLOCK];
    let chunks = w0
        .chunks_exact(LANES)
        .zip(w1.chunks_exact(LANES))
        .zip(w2.chunks_exact(LANES))
        .zip(w3.chunks_exact(LANES))
        .zip(xm.chunks_exact(LANES).zip(m.chunks_exact(LANES)));
    for ((((c0, c1), c2), c3), (xc, mc)) in chunks {
        let (xc, mc) = (lanes(xc), lanes(mc));
        acc[0] = S::step(acc[0], &masked(lanes(c0), mc), xc);
        acc[1] = S::step(acc[1], &masked(lanes(c1), mc), xc);
        acc[2] = S::step(acc[2], &masked(lanes(c2), mc), xc);
        acc[3] = S::step(acc[3], &masked(lanes(c3), mc), xc);
    }
    let full = n - n % LANES;
    if full < n {
        let (xt, mt) = (&xm[full..], &m[full..]);
        for (a, row) in acc.iter_mut().zip([w0, w1, w2, w3]) {
            let mut wm = [T::zero(); LANES];
            for ((o, wk), mk) in wm.iter_mut().zip(&row[full..]).zip(mt) {
                *o = *wk * *mk;
            }
            *a = S::step_partial(*a, &wm[..n - full], xt);
        }
    }
    S::reduce4(acc)
}

/// The unit of `weights` (rows `stride` apart) nearest to the sample `xm` (0 in its missing
/// components) over the components the mask `m` (1 present, 0 missing) keeps, `BLOCK` units at
/// a time in the lanes of `S`; ties go to the lower index.
#[inline(always)]
fn masked_nearest_in<T: Float, S: Vector<T>>(
    weights: &[T],
    stride: usize,
    xm: &[T],
    m: &[T],
) -> usize {
    let (mut b, mut bd) = (usize::MAX, T::of(f64::INFINITY));
    let mut consider = |j: usize, d: T| {
        // The index check keeps the scan total when distances overflow to infinity.
        if d < bd || b == usize::MAX {
            (b, bd) = (j, d);
        }
    };
    let blocks = weights.chunks_exact(BLOCK * stride);
    let rest = blocks.remainder();
    let mut j = 0;
    for block in blocks {
        for d in masked_block::<T, S>(block, stride, xm, m) {
            consider(j, d);
            j += 1;
        }
    }
    for w in rest.chunks_exact(stride) {
        // A unit past the last whole block: component i into lane i mod 16, in order, as
        // the block does.
        let mut acc = [T::zero(); LANES];
        for (i, ((wk, xk), mk)) in w[..xm.len()].iter().zip(xm).zip(m).enumerate() {
            let d = *wk * *mk - *xk;
            acc[i % LANES] += d * d;
        }
        consider(j, reduce(&acc));
        j += 1;
    }
    b
}

/// w_j += h_j (x - w_j) on the present components (`m` 1) of every unit whose h moves it,
/// last unit first (as `move_toward_all_body`): w += (h (x - w)) m, so a present component
/// moves by the bits of the plain update and a missing one by 0 (its value unchanged; a weight
/// of -0 may become +0). `xm` and `m` as in [`masked_nearest_in`].
#[inline(always)]
fn masked_move_body<T: Float>(weights: &mut [T], stride: usize, xm: &[T], m: &[T], h: &[f64]) {
    let n = xm.len();
    for (w, hj) in weights.chunks_exact_mut(stride).zip(h).rev() {
        if moves::<T>(*hj) {
            let h = T::of(*hj);
            for ((wk, xk), mk) in w[..n].iter_mut().zip(xm).zip(m) {
                // Times the mask, not selected: a select becomes a masked store, which
                // stalled the loop (62% of a masked step). h (x - w) times 1 is exact; for a
                // missing component it is h (0 - w) (finite by the step's safety check) times 0.
                *wk += (h * (*xk - *wk)) * *mk;
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::super::x86::{Avx2, Avx512};
    use crate::Float;

    #[target_feature(enable = "avx512f")]
    pub(super) fn nearest_f32_avx512(w: &[f32], s: usize, x: &[f32], m: &[f32]) -> usize {
        super::masked_nearest_in::<f32, Avx512>(w, s, x, m)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn nearest_f32_avx2(w: &[f32], s: usize, x: &[f32], m: &[f32]) -> usize {
        super::masked_nearest_in::<f32, Avx2>(w, s, x, m)
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn nearest_f64_avx512(w: &[f64], s: usize, x: &[f64], m: &[f64]) -> usize {
        super::masked_nearest_in::<f64, Avx512>(w, s, x, m)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn nearest_f64_avx2(w: &[f64], s: usize, x: &[f64], m: &[f64]) -> usize {
        super::masked_nearest_in::<f64, Avx2>(w, s, x, m)
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn move_avx512<T: Float>(w: &mut [T], s: usize, x: &[T], m: &[T], h: &[f64]) {
        super::masked_move_body(w, s, x, m, h)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn move_avx2<T: Float>(w: &mut [T], s: usize, x: &[T], m: &[T], h: &[f64]) {
        super::masked_move_body(w, s, x, m, h)
    }
}

/// The squared Euclidean distance between `w` and `x` over the components `present` marks.
pub(crate) fn masked_squared_euclidean<T: Float>(w: &[T], x: &[T], present: &[bool]) -> T {
    masked_squared_body(w, x, present)
}

/// `x` with 0 in its missing components into `xm`, and the mask as 1 (present) or 0 into `m`:
/// the form [`masked_nearest`] and [`masked_move_toward_all`] read (all four equally long).
pub(crate) fn load_masked<T: Float>(x: &[T], present: &[bool], xm: &mut [T], m: &mut [T]) {
    for (((v, p), xo), mo) in x.iter().zip(present).zip(xm).zip(m) {
        (*xo, *mo) = if *p {
            (*v, T::one())
        } else {
            (T::zero(), T::zero())
        };
    }
}

/// The nearest unit over the present components (see [`masked_nearest_in`]); `xm` and `m`
/// from [`load_masked`], `dim` or `stride` long (with zero padding).
pub(crate) fn masked_nearest<T: Float>(weights: &[T], stride: usize, xm: &[T], m: &[T]) -> usize {
    #[cfg(target_arch = "x86_64")]
    if let Some(wide) = super::vector_isa() {
        let f32s = (
            T::as_f32_slice(weights),
            T::as_f32_slice(xm),
            T::as_f32_slice(m),
        );
        if let (Some(w), Some(x), Some(m)) = f32s {
            // SAFETY: the CPU supports AVX-512F (`wide`) or AVX2, as `vector_isa` found.
            return unsafe {
                if wide {
                    x86::nearest_f32_avx512(w, stride, x, m)
                } else {
                    x86::nearest_f32_avx2(w, stride, x, m)
                }
            };
        }
        let f64s = (
            T::as_f64_slice(weights),
            T::as_f64_slice(xm),
            T::as_f64_slice(m),
        );
        if let (Some(w), Some(x), Some(m)) = f64s {
            // SAFETY: as above.
            return unsafe {
                if wide {
                    x86::nearest_f64_avx512(w, stride, x, m)
                } else {
                    x86::nearest_f64_avx2(w, stride, x, m)
                }
            };
        }
    }
    masked_nearest_in::<T, Portable>(weights, stride, xm, m)
}

/// The update of eq. 2 on the present components (see [`masked_move_body`]).
pub(crate) fn masked_move_toward_all<T: Float>(
    weights: &mut [T],
    stride: usize,
    xm: &[T],
    m: &[T],
    h: &[f64],
) {
    #[cfg(target_arch = "x86_64")]
    match super::vector_isa() {
        // SAFETY: as in `masked_nearest`.
        Some(true) => return unsafe { x86::move_avx512(weights, stride, xm, m, h) },
        Some(false) => return unsafe { x86::move_avx2(weights, stride, xm, m, h) },
        None => {}
    }
    masked_move_body(weights, stride, xm, m, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With every component present the masked kernels give the plain kernels' bits; with some
    /// missing, the distance equals the plain distance of the present components alone.
    #[test]
    fn masked_kernels_agree_with_the_plain_ones() {
        for dim in [1usize, 5, 16, 17, 40, 100] {
            let units = 9;
            let w: Vec<f32> = (0..units * dim)
                .map(|i| 1e4 + ((i * 7919) % 1013) as f32 * 0.37)
                .collect();
            let x: Vec<f32> = (0..dim).map(|i| 1e4 + ((i * 31) % 97) as f32).collect();
            let all = vec![true; dim];
            let ones = vec![1.0f32; dim];
            assert_eq!(
                masked_nearest(&w, dim, &x, &ones),
                super::super::nearest(&w, dim, &x)
            );
            for j in 0..units {
                let row = &w[j * dim..(j + 1) * dim];
                assert_eq!(
                    masked_squared_euclidean(row, &x, &all).to_bits(),
                    super::super::squared_euclidean(row, &x).to_bits()
                );
                // Missing components hold NaN, which must not reach the sum.
                let present: Vec<bool> = (0..dim).map(|k| k % 3 != 1).collect();
                let xn: Vec<f32> = x
                    .iter()
                    .zip(&present)
                    .map(|(v, p)| if *p { *v } else { f32::NAN })
                    .collect();
                let d = masked_squared_euclidean(row, &xn, &present);
                let direct: f64 = row
                    .iter()
                    .zip(&x)
                    .zip(&present)
                    .filter(|(_, p)| **p)
                    .map(|((a, b), _)| (f64::from(*a) - f64::from(*b)).powi(2))
                    .sum();
                assert!((f64::from(d) - direct).abs() <= 1e-5 * direct.max(1.0));
            }
            let mut moved = w.clone();
            let mut plain = w.clone();
            let h: Vec<f64> = (0..units).map(|j| 0.1 * j as f64).collect();
            masked_move_toward_all(&mut moved, dim, &x, &ones, &h);
            super::super::move_toward_all(&mut plain, dim, &x, &h);
            assert_eq!(moved, plain);
            let (mut xm, mut m) = (vec![0.0; dim], vec![0.0; dim]);
            load_masked(&x, &vec![false; dim], &mut xm, &mut m);
            let mut still = w.clone();
            masked_move_toward_all(&mut still, dim, &xm, &m, &h);
            assert_eq!(still, w);
            // Some missing: the nearest by the mask is the nearest by the direct masked sums.
            let present: Vec<bool> = (0..dim).map(|k| k % 4 != 2).collect();
            load_masked(&x, &present, &mut xm, &mut m);
            let direct = (0..units)
                .map(|j| masked_squared_euclidean(&w[j * dim..(j + 1) * dim], &x, &present))
                .enumerate()
                .fold(
                    (0, f32::INFINITY),
                    |b, (j, d)| if d < b.1 { (j, d) } else { b },
                );
            assert_eq!(masked_nearest(&w, dim, &xm, &m), direct.0);
        }
    }
}
