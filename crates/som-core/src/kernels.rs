//! The inner loops: squared distances, best-matching-unit scans and the update of eq. 2.
//!
//! Each loop keeps eight independent accumulators and combines them in a fixed order, so the
//! compiler vectorizes it and the result does not depend on the vector width. On x86-64 a copy
//! compiled for AVX2 is chosen at run time when the CPU has it (no `target-cpu=native` needed);
//! FMA is deliberately not enabled, so both copies round identically and a seeded run gives the
//! same bits with and without AVX2.

use crate::Float;

const LANES: usize = 8;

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
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// The nearest and second-nearest rows of `weights` (rows of length `x.len()`) to `x` by
/// squared Euclidean distance; ties go to the lower index.
#[inline(always)]
fn best_two_body<T: Float>(weights: &[T], x: &[T]) -> (usize, T, usize, T) {
    let inf = T::of(f64::INFINITY);
    let (mut b1, mut d1, mut b2, mut d2) = (0, inf, usize::MAX, inf);
    for (j, w) in weights.chunks_exact(x.len()).enumerate() {
        let d = squared_euclidean_body(w, x);
        if d < d1 {
            (b2, d2) = (b1, d1);
            (b1, d1) = (j, d);
        } else if d < d2 {
            (b2, d2) = (j, d);
        }
    }
    (b1, d1, b2, d2)
}

/// w += h (x - w).
#[inline(always)]
fn move_toward_body<T: Float>(w: &mut [T], x: &[T], h: T) {
    for (wk, xk) in w.iter_mut().zip(x) {
        *wk += h * (*xk - *wk);
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::*;

    #[target_feature(enable = "avx2")]
    pub(super) fn best_two<T: Float>(weights: &[T], x: &[T]) -> (usize, T, usize, T) {
        best_two_body(weights, x)
    }

    #[target_feature(enable = "avx2")]
    pub(super) fn move_toward_all<T: Float>(weights: &mut [T], x: &[T], h: &[f64]) {
        for (w, hj) in weights.chunks_exact_mut(x.len()).zip(h) {
            if *hj != 0.0 {
                move_toward_body(w, x, T::of(*hj));
            }
        }
    }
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
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { avx2::best_two(weights, x) };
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
    for (w, hj) in weights.chunks_exact_mut(x.len()).zip(h) {
        if *hj != 0.0 {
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
        for (wj, hj) in b.chunks_exact_mut(37).zip(&h) {
            if *hj != 0.0 {
                move_toward_body(wj, &x, *hj as f32);
            }
        }
        assert_eq!(a, b);
    }

    #[test]
    fn best_two_breaks_ties_low() {
        let w = [1.0f64, 1.0, 0.0, 1.0];
        assert_eq!(best_two(&w, &[1.0]), (0, 0.0, 1, 0.0));
    }
}
