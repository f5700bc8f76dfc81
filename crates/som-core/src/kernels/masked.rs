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

use super::{LANES, moves, reduce};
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

/// The unit of `weights` (rows `stride` apart) nearest to `x` over its present components;
/// ties go to the lower index.
#[inline(always)]
fn masked_nearest_body<T: Float>(weights: &[T], stride: usize, x: &[T], present: &[bool]) -> usize {
    let (mut b, mut bd) = (usize::MAX, T::of(f64::INFINITY));
    for (j, w) in weights.chunks_exact(stride).enumerate() {
        let d = masked_squared_body(w, x, present);
        // The index check keeps the scan total when distances overflow to infinity.
        if d < bd || b == usize::MAX {
            (b, bd) = (j, d);
        }
    }
    b
}

/// w_j += h_j (x - w_j) on the present components of every unit whose h moves it, last unit
/// first (as `move_toward_all_body`): the same expression per component, so a present
/// component moves by the bits of the plain update and a missing one not at all.
#[inline(always)]
fn masked_move_body<T: Float>(
    weights: &mut [T],
    stride: usize,
    x: &[T],
    present: &[bool],
    h: &[f64],
) {
    let n = x.len();
    for (w, hj) in weights.chunks_exact_mut(stride).zip(h).rev() {
        if moves::<T>(*hj) {
            let h = T::of(*hj);
            for ((wk, xk), pk) in w[..n].iter_mut().zip(x).zip(&present[..n]) {
                let moved = *wk + h * (*xk - *wk);
                *wk = if *pk { moved } else { *wk };
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use crate::Float;

    #[target_feature(enable = "avx512f")]
    pub(super) fn nearest_avx512<T: Float>(w: &[T], s: usize, x: &[T], p: &[bool]) -> usize {
        super::masked_nearest_body(w, s, x, p)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn nearest_avx2<T: Float>(w: &[T], s: usize, x: &[T], p: &[bool]) -> usize {
        super::masked_nearest_body(w, s, x, p)
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn move_avx512<T: Float>(w: &mut [T], s: usize, x: &[T], p: &[bool], h: &[f64]) {
        super::masked_move_body(w, s, x, p, h)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn move_avx2<T: Float>(w: &mut [T], s: usize, x: &[T], p: &[bool], h: &[f64]) {
        super::masked_move_body(w, s, x, p, h)
    }
}

/// The squared Euclidean distance between `w` and `x` over the components `present` marks.
pub(crate) fn masked_squared_euclidean<T: Float>(w: &[T], x: &[T], present: &[bool]) -> T {
    masked_squared_body(w, x, present)
}

/// The nearest unit to `x` over its present components (see [`masked_nearest_body`]).
pub(crate) fn masked_nearest<T: Float>(
    weights: &[T],
    stride: usize,
    x: &[T],
    present: &[bool],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    match super::vector_isa() {
        // SAFETY: the CPU supports AVX-512F (`true`) or AVX2 (`false`), as `vector_isa` found.
        Some(true) => return unsafe { x86::nearest_avx512(weights, stride, x, present) },
        Some(false) => return unsafe { x86::nearest_avx2(weights, stride, x, present) },
        None => {}
    }
    masked_nearest_body(weights, stride, x, present)
}

/// The update of eq. 2 on the present components (see [`masked_move_body`]).
pub(crate) fn masked_move_toward_all<T: Float>(
    weights: &mut [T],
    stride: usize,
    x: &[T],
    present: &[bool],
    h: &[f64],
) {
    #[cfg(target_arch = "x86_64")]
    match super::vector_isa() {
        // SAFETY: as in `masked_nearest`.
        Some(true) => return unsafe { x86::move_avx512(weights, stride, x, present, h) },
        Some(false) => return unsafe { x86::move_avx2(weights, stride, x, present, h) },
        None => {}
    }
    masked_move_body(weights, stride, x, present, h)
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
            assert_eq!(
                masked_nearest(&w, dim, &x, &all),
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
            masked_move_toward_all(&mut moved, dim, &x, &all, &h);
            super::super::move_toward_all(&mut plain, dim, &x, &h);
            assert_eq!(moved, plain);
            let none = vec![false; dim];
            let mut still = w.clone();
            masked_move_toward_all(&mut still, dim, &x, &none, &h);
            assert_eq!(still, w);
        }
    }
}
