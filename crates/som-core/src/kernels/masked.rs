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

use super::{BLOCK, LANES, moves, reduce};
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

/// The squared distances over the present components from `xm` (the sample with 0 in its
/// missing components) to the `BLOCK` rows of `w` (`stride` apart), `m` the mask as 1 or 0 per
/// component: d_k = w_k m_k - xm_k, which is w_k - x_k exactly for a present component and 0
/// for a missing one (the weights are finite), in the lanes and order of the plain kernels.
#[inline(always)]
fn masked_block<T: Float>(w: &[T], stride: usize, xm: &[T], m: &[T]) -> [T; BLOCK] {
    let n = xm.len();
    let full = n - n % LANES;
    let mut acc = [[T::zero(); LANES]; BLOCK];
    for base in (0..full).step_by(LANES) {
        let xc: &[T; LANES] = xm[base..base + LANES].try_into().expect("a whole chunk");
        let mc: &[T; LANES] = m[base..base + LANES].try_into().expect("a whole chunk");
        for (u, a) in acc.iter_mut().enumerate() {
            let o = u * stride + base;
            let wc: &[T; LANES] = w[o..o + LANES].try_into().expect("a whole chunk");
            for k in 0..LANES {
                let d = wc[k] * mc[k] - xc[k];
                a[k] += d * d;
            }
        }
    }
    for (u, a) in acc.iter_mut().enumerate() {
        for k in 0..n - full {
            let d = w[u * stride + full + k] * m[full + k] - xm[full + k];
            a[k] += d * d;
        }
    }
    let mut out = [T::zero(); BLOCK];
    for (o, a) in out.iter_mut().zip(&acc) {
        *o = reduce(a);
    }
    out
}

/// The unit of `weights` (rows `stride` apart) nearest to the sample `xm` (0 in its missing
/// components) over the components the mask `m` (1 present, 0 missing) keeps, `BLOCK` units at
/// a time; ties go to the lower index.
#[inline(always)]
fn masked_nearest_body<T: Float>(weights: &[T], stride: usize, xm: &[T], m: &[T]) -> usize {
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
        for d in masked_block(block, stride, xm, m) {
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
/// of -0 may become +0). `xm` and `m` as in [`masked_nearest_body`].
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
    use crate::Float;

    #[target_feature(enable = "avx512f")]
    pub(super) fn nearest_avx512<T: Float>(w: &[T], s: usize, x: &[T], p: &[T]) -> usize {
        super::masked_nearest_body(w, s, x, p)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn nearest_avx2<T: Float>(w: &[T], s: usize, x: &[T], p: &[T]) -> usize {
        super::masked_nearest_body(w, s, x, p)
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn move_avx512<T: Float>(w: &mut [T], s: usize, x: &[T], p: &[T], h: &[f64]) {
        super::masked_move_body(w, s, x, p, h)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn move_avx2<T: Float>(w: &mut [T], s: usize, x: &[T], p: &[T], h: &[f64]) {
        super::masked_move_body(w, s, x, p, h)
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

/// The nearest unit over the present components (see [`masked_nearest_body`]); `xm` and `m`
/// from [`load_masked`], `dim` or `stride` long (with zero padding).
pub(crate) fn masked_nearest<T: Float>(weights: &[T], stride: usize, xm: &[T], m: &[T]) -> usize {
    #[cfg(target_arch = "x86_64")]
    match super::vector_isa() {
        // SAFETY: the CPU supports AVX-512F (`true`) or AVX2 (`false`), as `vector_isa` found.
        Some(true) => return unsafe { x86::nearest_avx512(weights, stride, xm, m) },
        Some(false) => return unsafe { x86::nearest_avx2(weights, stride, xm, m) },
        None => {}
    }
    masked_nearest_body(weights, stride, xm, m)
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
