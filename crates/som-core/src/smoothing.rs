//! The neighbourhood sums of a batch epoch: for every unit j, O_j = sum_k h_kj V_k, where the
//! row V_k holds what unit k accumulated (its Voronoi sum S_k, then its count n_k or its
//! per-component counts).
//!
//! Written out this is a units x units product, units^2 x width operations per epoch, and it was
//! the serial part of a batch epoch: a 30 x 30 map of 784-d data spends 635 M multiply-adds on
//! it. A Gaussian on a rectangular lattice factorizes, h_kj = alpha g(dr) g(dc) with dr and dc
//! the row and column offsets (wrapped on a torus), so the sum runs in two passes along the
//! axes,
//!
//! T(r_k, c_j) = sum over c_k of g(|c_j - c_k|) V(r_k, c_k), then
//! O(r_j, c_j) = sum over r_k of g(|r_j - r_k|) T(r_k, c_j),
//!
//! units x (rows + cols) x width operations (42 M for that map). The factor alpha is the same
//! in every h, numerator and denominator alike, so it is left out and cancels exactly. Every
//! other neighbourhood (and every hexagonal lattice) sums h_kj V_k directly over the units that
//! won something; a Gaussian's h there is alpha' g(d) with alpha' = alpha times the power of two
//! that brings it to [1, 2): a tiny alpha (a subnormal alpha g has few bits, or is 0) cancels to
//! rounding too, and any other gives the bits of alpha g, scaled exactly.
//!
//! A term whose factor is 0 is skipped, not added (0 x an infinite sum would be NaN). Each
//! output is summed in one fixed order; threads (feature `parallel`) split the outputs, never a
//! sum, so the bits do not depend on the thread count.

use crate::neighborhood::{gaussian as gaussian_of, separable_gaussian_axes};
use crate::{Error, Lattice, Neighborhood};

/// The neighbourhood of one batch epoch, between every pair of units.
pub(crate) enum Smoothing<'a> {
    /// h_kj = alpha rows[|r_j - r_k|] cols[|c_j - c_k|] (offsets wrapped on a torus).
    Separable {
        lattice: &'a Lattice,
        alpha: f64,
        rows: Vec<f64>,
        cols: Vec<f64>,
    },
    /// h_kj for every unit j (row) and every unit k that won something (column), units x hits,
    /// divided by `factor` (a power of two for a Gaussian, see the module docs, else 1).
    Pairs { h: Vec<f64>, factor: f64 },
}

impl<'a> Smoothing<'a> {
    /// The neighbourhood `n` at `step` on `lattice`, evaluated the way an online step evaluates
    /// it (the separable product for a Gaussian on a rectangular lattice), so that both agree.
    /// `hit` lists the units that won something, in increasing order.
    ///
    /// [`Error::NeighborhoodTableTooLarge`] if the pairwise table cannot be allocated.
    pub(crate) fn new<N: Neighborhood>(
        lattice: &'a Lattice,
        n: &N,
        step: u64,
        hit: &[usize],
    ) -> Result<Self, Error> {
        if let Some((alpha, sigma)) = n.separable_gaussian(step) {
            let (mut rows, mut cols) = (vec![0.0; lattice.rows()], vec![0.0; lattice.cols()]);
            let mut offsets = vec![0; lattice.rows() + lattice.cols()];
            let mut table = vec![0.0; lattice.rows().max(lattice.cols())];
            // Offsets from unit 0 to row (col) i are those between any two rows (cols) i apart,
            // wrapped or not.
            let scratch = (&mut offsets[..], &mut table[..]);
            if separable_gaussian_axes(lattice, 0, sigma, scratch, &mut rows, &mut cols) {
                return Ok(Self::Separable {
                    lattice,
                    alpha,
                    rows,
                    cols,
                });
            }
        }
        let r2 = n.support(step).map_or(f64::INFINITY, |r| r * r);
        let gaussian = n
            .separable_gaussian(step)
            .filter(|(alpha, _)| alpha.is_finite() && *alpha > 0.0);
        let (h, factor) = match gaussian {
            Some((alpha, sigma)) => {
                let scaled = to_one_two(alpha);
                let h = pairs(lattice, hit, r2, |d2| scaled * gaussian_of(d2, sigma))?;
                (h, alpha)
            }
            // Any other kernel's h as it is; a Gaussian's alpha that is 0, negative, NaN or
            // infinite goes to the test of `common_factor`.
            None => (
                pairs(lattice, hit, r2, n.kernel(step))?,
                n.separable_gaussian(step).map_or(1.0, |(alpha, _)| alpha),
            ),
        };
        Ok(Self::Pairs { h, factor })
    }

    /// The factor left out of every h, up to a power of two (a Gaussian's alpha, else 1): a
    /// unit's weighted count is positive only if this is.
    pub(crate) fn common_factor(&self) -> f64 {
        match self {
            Self::Separable { alpha, .. } => *alpha,
            Self::Pairs { factor, .. } => *factor,
        }
    }

    /// O = sum_k h_kj V_k, up to a positive factor common to every output (see
    /// [`common_factor`](Self::common_factor)), for `v` of units x `width` values (row k all zeros
    /// unless k is in `hit`, the units that won something, in increasing order). `spare` lends
    /// its memory for the intermediate buffer and gets the one no longer needed back, so that
    /// a training's epochs reuse the same two buffers.
    pub(crate) fn apply(
        &self,
        mut v: Vec<f64>,
        width: usize,
        hit: &[usize],
        spare: &mut Vec<f64>,
    ) -> Vec<f64> {
        if width == 0 {
            return v;
        }
        match self {
            Self::Separable {
                lattice,
                rows,
                cols,
                ..
            } => {
                let (nr, nc) = (lattice.rows(), lattice.cols());
                let line = nc * width;
                // Rows of the lattice that hold a winner: the others' T is 0.
                let mut busy = vec![false; nr];
                hit.iter().for_each(|k| busy[k / nc] = true);
                let mut t = zeroed(spare, v.len());
                // Along the columns, lattice row by lattice row.
                for_each_line(&mut t, line, |r, t_row| {
                    if busy[r] {
                        let v_row = &v[r * line..(r + 1) * line];
                        for (cj, out) in t_row.chunks_exact_mut(width).enumerate() {
                            for (ck, vk) in v_row.chunks_exact(width).enumerate() {
                                axpy(out, cols[cj.abs_diff(ck)], vk);
                            }
                        }
                    }
                });
                // Along the rows, into V's memory (V is not needed any more): two buffers of
                // units x width values, not three, at the peak of a large map's epoch.
                v.fill(0.0);
                for_each_line(&mut v, line, |rj, o_row| {
                    for (rk, t_row) in t.chunks_exact(line).enumerate() {
                        if busy[rk] {
                            axpy(o_row, rows[rj.abs_diff(rk)], t_row);
                        }
                    }
                });
                *spare = t;
                v
            }
            Self::Pairs { h, .. } => {
                let n_hit = hit.len();
                let mut out = zeroed(spare, v.len());
                for_each_line(&mut out, width, |j, o| {
                    for (&k, &hkj) in hit.iter().zip(&h[j * n_hit..(j + 1) * n_hit]) {
                        axpy(o, hkj, &v[k * width..(k + 1) * width]);
                    }
                });
                *spare = v;
                out
            }
        }
    }
}

/// `len` zeros in `buf`'s memory (taken from it): a buffer kept from the last epoch is written,
/// not allocated again (a 20 x 20 map's rows of 100 sums and a count are 323 KB, 79 pages).
pub(crate) fn zeroed(buf: &mut Vec<f64>, len: usize) -> Vec<f64> {
    let mut v = std::mem::take(buf);
    v.clear();
    v.resize(len, 0.0);
    v
}

/// A weighted count (sum_k h_kj n_k, alpha left out) below this, 2^-960, is refined by
/// [`refine_far_units`]: far enough above the subnormals that the roundings of h (2^-1075 each
/// at worst) leave a mean accurate to about 2^-100 of its dimension's largest sum.
const TINY_COUNT: f64 = f64::MIN_POSITIVE * (1u64 << 62) as f64;

/// For a Gaussian (sigma > 0): the rows of `out` (units x `width` values, the sums of
/// [`Smoothing::apply`] then the weighted counts from column `dim`) whose weighted count is
/// positive but below [`TINY_COUNT`] are summed again with h_kj divided by the h of j's nearest
/// winner, exp(-(d_kj^2 - d_min^2) / (2 sigma^2)): at most 1, and 1 for that winner, so the
/// ratio of sums keeps its bits. Such a unit lies about 37 sigma or more from every winner; h
/// there is subnormal (or two small factors' product) and O_j / count_j was off by up to its
/// few bits (1.714 for a single winner's 1.7 at h = 1.4e-322). `v_row(k, row)` writes unit
/// k's V. Cost: hits x width for each such unit; every other row keeps its bits.
pub(crate) fn refine_far_units<N: Neighborhood>(
    (lattice, n, step): (&Lattice, &N, u64),
    hit: &[usize],
    (out, width, dim): (&mut [f64], usize, usize),
    v_row: impl Fn(usize, &mut [f64]),
) {
    let Some((alpha, sigma)) = n.separable_gaussian(step) else {
        return;
    };
    let two_s2 = 2.0 * sigma * sigma;
    if !(alpha.is_finite() && alpha > 0.0 && two_s2.is_finite() && two_s2 > 0.0) {
        return;
    }
    let (mut vk, mut d2) = (vec![0.0; width], vec![0.0; hit.len()]);
    for (j, row) in out.chunks_exact_mut(width).enumerate() {
        if !row[dim..].iter().any(|c| *c > 0.0 && *c < TINY_COUNT) {
            continue;
        }
        for (d, &k) in d2.iter_mut().zip(hit) {
            *d = lattice.squared_distance(k, j);
        }
        let nearest = d2.iter().fold(f64::INFINITY, |m, d| m.min(*d));
        row.fill(0.0);
        for (&k, d) in hit.iter().zip(&d2) {
            v_row(k, &mut vk);
            axpy(row, (-(d - nearest) / two_s2).exp(), &vk);
        }
    }
}

/// h(d^2) for every unit j (row) and every unit k of `hit` (column), 0 beyond `r2`.
/// [`Error::NeighborhoodTableTooLarge`] (nothing allocated) if the table's bytes overflow or
/// cannot be reserved.
fn pairs(
    lattice: &Lattice,
    hit: &[usize],
    r2: f64,
    h: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, Error> {
    let (units, hits) = (lattice.n_units(), hit.len());
    let too_large = Error::NeighborhoodTableTooLarge { units, hits };
    let len = units
        .checked_mul(hits)
        .filter(|l| l.checked_mul(8).is_some_and(|b| b <= isize::MAX as usize))
        .ok_or_else(|| too_large.clone())?;
    let mut out = Vec::new();
    out.try_reserve_exact(len).map_err(|_| too_large)?;
    for j in 0..lattice.n_units() {
        out.extend(hit.iter().map(|&k| {
            let d2 = lattice.squared_distance(k, j);
            if d2 > r2 { 0.0 } else { h(d2) }
        }));
    }
    Ok(out)
}

/// `a` (finite, > 0) times the power of two that brings it to [1, 2), exactly, subnormals too.
fn to_one_two(a: f64) -> f64 {
    const EXPONENT: u64 = 0x7ff << 52;
    // A subnormal has no exponent bits: 2^64 first makes it normal (exactly).
    let a = if a < f64::MIN_POSITIVE {
        a * 2f64.powi(64)
    } else {
        a
    };
    f64::from_bits((a.to_bits() & !EXPONENT) | (1023 << 52))
}

/// out += a x, skipped when a is 0.
#[inline]
fn axpy(out: &mut [f64], a: f64, x: &[f64]) {
    if a != 0.0 {
        crate::kernels::axpy(out, a, x);
    }
}

/// Calls `f(i, line_i)` for every `len`-long line of `out` until one fails, the lines spread
/// over threads; the error of the first failing line in line order (lines after it may or may
/// not have been called).
pub(crate) fn try_each_line<E: Send, F>(out: &mut [f64], len: usize, f: F) -> Result<(), E>
where
    F: Fn(usize, &mut [f64]) -> Result<(), E> + Sync + Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(len)
            .enumerate()
            .filter_map(|(i, line)| f(i, line).err())
            .find_first(|_| true)
            .map_or(Ok(()), Err)
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(len)
        .enumerate()
        .find_map(|(i, line)| f(i, line).err())
        .map_or(Ok(()), Err)
}

/// Calls `f(i, line_i)` for every `len`-long line of `out`, the lines spread over threads.
pub(crate) fn for_each_line<T: Send, F: Fn(usize, &mut [T]) + Sync + Send>(
    out: &mut [T],
    len: usize,
    f: F,
) {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(len)
            .enumerate()
            .for_each(|(i, line)| f(i, line));
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(len)
        .enumerate()
        .for_each(|(i, line)| f(i, line));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{Boundary, Topology};
    use crate::{Gaussian, Neighborhood};
    use somrl_traits::Constant;

    /// sum_k h_kj V_k written out with the online step's h, against both paths.
    #[test]
    fn the_axis_passes_equal_the_pairwise_sums() {
        for (rows, cols) in [(1usize, 1usize), (1, 7), (5, 1), (4, 6), (7, 7)] {
            for boundary in [Boundary::Planar, Boundary::Toroidal] {
                for sigma in [0.0, 0.3, 1.0, 2.5, 40.0] {
                    let lattice =
                        Lattice::new(rows, cols, Topology::Rectangular, boundary).unwrap();
                    let n = lattice.n_units();
                    let g =
                        Gaussian::new(Constant::new(0.7).unwrap(), Constant::new(sigma).unwrap());
                    let width = 3;
                    // Every third unit won nothing (a zero row).
                    let hit: Vec<usize> = (0..n).filter(|k| k % 3 != 1).collect();
                    let mut v = vec![0.0; n * width];
                    for &k in &hit {
                        for d in 0..width {
                            v[k * width + d] =
                                ((k * 7 + d * 13) % 17) as f64 - 8.0 + 0.25 * d as f64;
                        }
                    }
                    let s = Smoothing::new(&lattice, &g, 0, &hit).unwrap();
                    assert!(matches!(s, Smoothing::Separable { .. }));
                    let got = s.apply(v.clone(), width, &hit, &mut Vec::new());
                    let kernel = g.kernel(0);
                    for j in 0..n {
                        for d in 0..width {
                            let want: f64 = hit
                                .iter()
                                .map(|&k| kernel(lattice.squared_distance(k, j)) * v[k * width + d])
                                .sum();
                            let have = got[j * width + d] * s.common_factor();
                            let scale: f64 = hit.iter().map(|&k| v[k * width + d].abs()).sum();
                            assert!(
                                (have - want).abs() <= 1e-13 * scale,
                                "{rows}x{cols} {boundary:?} sigma {sigma}: unit {j} dim {d}: {have} vs {want}"
                            );
                        }
                    }
                    // The same sums by the pairwise path, whose h is 1.4 g: twice alpha g.
                    let hex = Lattice::new(rows, cols, Topology::Hexagonal, boundary);
                    if let Ok(hex) = hex {
                        let p = Smoothing::new(&hex, &g, 0, &hit).unwrap();
                        assert!(matches!(p, Smoothing::Pairs { .. }));
                        assert_eq!(p.common_factor(), 0.7);
                        let got: Vec<f64> = p
                            .apply(v.clone(), width, &hit, &mut Vec::new())
                            .iter()
                            .map(|o| o / 2.0)
                            .collect();
                        for j in 0..n {
                            let want: f64 = hit
                                .iter()
                                .map(|&k| kernel(hex.squared_distance(k, j)) * v[k * width])
                                .sum();
                            assert_eq!(got[j * width], want, "hexagonal, unit {j}");
                        }
                    }
                }
            }
        }
    }

    /// The power of two that brings a value to [1, 2), for normal and subnormal values alike.
    #[test]
    fn to_one_two_scales_by_a_power_of_two() {
        for (a, k) in [(1.0, 0), (0.7, 1), (3.0, -1), (1e300, -996), (5e-324, 1074)] {
            let s = to_one_two(a);
            assert!((1.0..2.0).contains(&s), "{a:e}: {s}");
            // s = a 2^k: checked in two halves, each 2^(k/2) finite.
            let half = 2f64.powi(k / 2);
            assert_eq!(a * half * 2f64.powi(k - k / 2), s, "{a:e}");
        }
    }

    /// An infinite sum far from a unit whose h is 0 does not reach it as NaN.
    #[test]
    fn zero_factors_are_skipped() {
        let lattice = Lattice::rectangular(1, 40).unwrap();
        let g = Gaussian::new(Constant::new(1.0).unwrap(), Constant::new(0.5).unwrap());
        let mut v = vec![0.0; 40];
        v[0] = f64::INFINITY;
        v[39] = 1.0;
        let s = Smoothing::new(&lattice, &g, 0, &[0, 39]).unwrap();
        let out = s.apply(v, 1, &[0, 39], &mut Vec::new());
        assert_eq!(out[39], 1.0);
        assert!(out[0].is_infinite());
    }
}
