//! Exact Euclidean winners for many samples at once through one matrix product.
//!
//! ||x - w||^2 = ||x||^2 + ||w||^2 - 2 x.w, so the unit minimising S_j = ||w_j||^2 - 2 x.w_j is
//! the nearest, and a block of samples gets every x.w_j from one GEMM. In floating point that
//! ranking cancels: away from zero ||w||^2 and 2 x.w are huge and nearly equal, and the product's
//! rounding (about n u ||x|| ||w||) swamps the differences between units (with `f32`, 64% of the
//! samples got a wrong winner at an offset of 1,000 before this filter). So the product is only a filter:
//!
//! 1. Data and codebook are centred on the data's mean (distances do not change under a shift,
//!    and the centred norms, hence the rounding, are as small as the data's spread allows).
//! 2. Every error is bounded. With rho_x = ||x'||, rho_j = ||w'_j|| (centred), the computed
//!    score S_j is within B_j = a rho_x rho_j + b rho_j^2 + c (rho_x + rho_j)^2 (+ a subnormal
//!    term) of ||x - w_j||^2 - ||x'||^2 *as the direct kernel computes it*, where
//!    a = 2 (n + 2) eps covers the product (2 gamma_n ||x'|| ||w'||, by Cauchy-Schwarz, for any
//!    summation order or fused multiply-adds), b = (n + 2) eps the norm (gamma_n ||w'||^2) and
//!    c = (L + 3) eps, L = ceil(n / 16) + 6, the direct kernel's own rounding (its sixteen lanes
//!    each add ceil(n / 16) squares, then four levels of pairwise sums: gamma_L of the distance)
//!    and the centring's (2 u (rho_x + rho_j)^2); each is twice the textbook bound (u = eps / 2,
//!    gamma_k = k u / (1 - k u)). Beyond n eps = 0.05 the bounds would not be small, and every
//!    winner comes from the direct scan.
//! 3. The unit c that [`best_matching_unit`](crate::Som::best_matching_unit) returns satisfies
//!    S_c - B_c <= S_m + B_m for the unit m of lowest score; every unit passing that test (the
//!    candidates) gets its exact distance from the same kernel as `best_matching_unit`, and the
//!    nearest candidate, ties to the lowest index, wins. That is the direct winner, bit for bit.
//!
//! Usually m is the only candidate and no distance is recomputed. When the bound cannot be
//! evaluated in the float type (values so large that the centred norms overflow) the sample's
//! winner comes from the direct scan.

use crate::codebook::Codebook;
use crate::product::{Products, Units};
use crate::{Dataset, Float, kernels};

/// Samples per block of the product.
pub(crate) const CHUNK: usize = 256;

/// The centred codebook of a map, the norms of its rows and the error bound's constants, built
/// once per accumulation.
pub(crate) struct GemmWinners<'a, T: Float> {
    /// The map's codebook rows, uncentred, for the exact recheck.
    rows: Vec<&'a [T]>,
    /// The padded codebook and its stride, for the direct scan.
    padded: &'a [T],
    stride: usize,
    dim: usize,
    /// The centre mu (the data's mean, rounded to `T`).
    mu: Vec<T>,
    /// fl(w_j - mu) for every unit j, in the layout of the product's kernel.
    centred: Units<T>,
    /// fl(||w'_j||^2) (summed in sixteen lanes, as the samples' norms are).
    sq: Vec<T>,
    /// fl(||w'_j||^2) - (b + c) fl(||w'_j||)^2: the low end of each unit's interval, less the
    /// terms in x.
    sq_low: Vec<T>,
    /// (a + 2 c) ||w'_j||: the cross term of the bound.
    cross: Vec<T>,
    /// ||w'_j||.
    rho: Vec<T>,
    /// max_j ||w'_j||, and whether the bound is usable at all (every centred norm finite).
    rho_max: T,
    usable: bool,
    /// The constants a, b, c of the bound, and its subnormal term.
    a: T,
    b: T,
    c: T,
    tiny: T,
}

/// Scratch for [`in_pieces`]: one [`Block`] and one list of winners a piece, and room for the
/// winners of a batch's block of samples. A training keeps one across its epochs: buffers
/// freed and touched again every epoch cost page faults, an eighth of a 2-thread epoch of the
/// 10,000 x 100 workload on a 20 x 20 map (a rayon worker's allocator hands freed memory back
/// to the system, and the next epoch's first touch faults it in again; the profile and its
/// command are in docs/benchmarks.md, "What changed in som-core, session 8").
#[derive(Default)]
pub(crate) struct Scratch<T: Float> {
    /// A block and its winners for each piece.
    pub(crate) pieces: Vec<Piece<T>>,
    /// A batch's block of winners (`BatchAccumulator`).
    pub(crate) winners: Vec<usize>,
}

/// One piece's scratch: its block, and the winners of its last block of samples.
pub(crate) type Piece<T> = (Block<T>, Vec<usize>);

/// Scratch for one block: the centred samples, the products, their norms, the candidates.
#[derive(Default)]
pub(crate) struct Block<T: Float> {
    xc: Vec<T>,
    /// The products: one sample's row of units after another, [`Units::ld`] apart.
    products: Products<T>,
    rho_x: Vec<T>,
    candidates: Vec<usize>,
}

impl<'a, T: Float> GemmWinners<'a, T> {
    /// The filter for `rows` (the codebook's rows, uncentred), centred on `mean`.
    pub(crate) fn new(
        rows: Vec<&'a [T]>,
        padded: &'a [T],
        stride: usize,
        dim: usize,
        mean: &[f64],
    ) -> Self {
        let units = rows.len();
        let mu: Vec<T> = mean.iter().map(|m| T::of(*m)).collect();
        // Row by row through the samples' centring kernel: contiguous rows and their norms in
        // one pass (nalgebra's column-major matrix, filled row by row, was 8% of a 1,000-sample
        // epoch in the profile of docs/benchmarks.md, "What changed in som-core, session 8").
        let (mut row, mut centred) = (vec![T::zero(); dim], Units::new(units, dim));
        let mut sq = Vec::with_capacity(units);
        for (j, w) in rows.iter().enumerate() {
            kernels::centre_rows(w, &mu, &mut row, &mut sq);
            centred.set(j, &row);
        }
        let rho: Vec<T> = sq.iter().map(|s| s.sqrt()).collect();
        let (n, eps) = (dim as f64, T::EPSILON);
        let lanes = (n / 16.0).ceil() + 6.0;
        let (a, b, c) = (2.0 * (n + 2.0) * eps, (n + 2.0) * eps, (lanes + 3.0) * eps);
        let tiny = T::of(8.0 * (n + 8.0) * T::MIN_POSITIVE);
        let usable = n * eps <= 0.05 && rho.iter().all(|r| r.is_finite_value());
        let rho_max = rho.iter().fold(T::zero(), |m, r| m.max(*r));
        let (low, mid) = (T::of(b + c), T::of(a + 2.0 * c));
        let sq_low = sq
            .iter()
            .zip(&rho)
            .map(|(s, r)| *s - low * *r * *r)
            .collect();
        let cross = rho.iter().map(|r| mid * *r).collect();
        let (a, b, c) = (T::of(a), T::of(b), T::of(c));
        Self {
            rows,
            padded,
            stride,
            dim,
            mu,
            centred,
            sq,
            sq_low,
            cross,
            rho,
            rho_max,
            usable,
            a,
            b,
            c,
            tiny,
        }
    }

    /// The winner of each sample of `chunk` (at most [`CHUNK`] samples, finite, `dim` values
    /// each) into `out`: exactly the unit the direct scan finds.
    pub(crate) fn winners(&self, chunk: &[T], block: &mut Block<T>, out: &mut Vec<usize>) {
        out.clear();
        let dim = self.dim;
        // Every value is written: a resize, not a clear, and AVX-512 where the CPU has it.
        block.xc.resize(chunk.len(), T::zero());
        block.rho_x.clear();
        kernels::centre_rows(chunk, &self.mu, &mut block.xc, &mut block.rho_x);
        block.rho_x.iter_mut().for_each(|r| *r = r.sqrt());
        let (units, ld) = (self.sq.len(), self.centred.ld());
        let products = self.centred.product(&block.xc, &mut block.products);
        let four = T::of(4.0);
        for ((g, x), &rho_x) in products
            .chunks(ld)
            .zip(chunk.chunks_exact(dim))
            .zip(&block.rho_x)
        {
            let g = &g[..units];
            let reach = rho_x + self.rho_max;
            if !self.usable || !(reach * reach * four).is_finite_value() {
                out.push(kernels::nearest(self.padded, self.stride, x));
                continue;
            }
            let best = kernels::argmin_distance(g, &self.sq);
            let s_best = self.sq[best] - (g[best] + g[best]);
            let rho_m = self.rho[best];
            let r = rho_x + rho_m;
            let b_best = self.a * rho_x * rho_m + self.b * rho_m * rho_m + self.c * r * r;
            // A unit is a candidate if S_j - B_j <= S_m + B_m, that is
            // sq_low_j - 2 g_j - cross_j rho_x <= S_m + B_m + c rho_x^2 + 2 tiny.
            let limit = s_best + b_best + self.c * rho_x * rho_x + self.tiny + self.tiny;
            let n = self.count_candidates(g, rho_x, limit);
            if n <= 1 {
                out.push(best);
                continue;
            }
            block.candidates.clear();
            for (j, ((gj, low), c)) in g.iter().zip(&self.sq_low).zip(&self.cross).enumerate() {
                if *low - (*gj + *gj) - *c * rho_x <= limit {
                    block.candidates.push(j);
                }
            }
            out.push(self.nearest_of(x, &block.candidates));
        }
    }

    /// How many units pass the candidate test.
    #[inline]
    fn count_candidates(&self, g: &[T], rho_x: T, limit: T) -> usize {
        kernels::count_at_most(&self.sq_low, g, &self.cross, rho_x, limit)
    }

    /// The candidate nearest to `x` by the direct kernel; ties to the lowest index.
    fn nearest_of(&self, x: &[T], candidates: &[usize]) -> usize {
        let mut best = (usize::MAX, T::zero());
        for &j in candidates {
            let d = kernels::squared_euclidean(x, self.rows[j]);
            if best.0 == usize::MAX || d < best.1 {
                best = (j, d);
            }
        }
        best.0
    }
}

/// The mean of the codebook's rows (a sum of w / n, so that weights near `f64::MAX` cannot
/// overflow it).
fn codebook_mean<T: Float>(book: &Codebook<T>, dim: usize) -> Vec<f64> {
    let rows = book.rows();
    let inv = 1.0 / rows.len().max(1) as f64;
    let mut mean = vec![0.0f64; dim];
    for w in rows {
        for (m, v) in mean.iter_mut().zip(w) {
            *m += v.as_f64() * inv;
        }
    }
    mean
}

/// The exact Euclidean winner of every sample of `data` (of the codebook's dimension) on
/// `book`: blocks of [`CHUNK`] samples, spread over the threads with the `parallel` feature
/// (each block's winners are exact, so the answer does not depend on the split).
pub(crate) fn all_winners<T: Float>(book: &Codebook<T>, data: &Dataset<'_, T>) -> Vec<usize> {
    let dim = data.dim();
    let filter = GemmWinners::new(
        book.rows().collect(),
        book.padded(),
        book.stride(),
        dim,
        // The codebook's mean: any centre gives the exact winners, and one near the data keeps
        // the centred norms, hence the bounds and the rechecks, small; a map's units lie among
        // the data they quantize, and their mean costs units x dim, not samples x dim.
        &codebook_mean(book, dim),
    );
    let mut out = vec![0usize; data.n_samples()];
    let mut scratch = Scratch::default();
    in_pieces(
        &mut out,
        data.as_flat(),
        dim,
        &mut scratch.pieces,
        |chunk, block, found| filter.winners(chunk, block, found),
    );
    out
}

/// `out[i]` = the winner of sample i of `flat` (rows of `dim` values) by `winners_of`, which
/// takes blocks of at most [`CHUNK`] samples with a scratch block: the samples in one
/// contiguous piece per thread (feature `parallel`), each piece with its own scratch from
/// `scratch` (grown to one a piece, kept for the next call).
pub(crate) fn in_pieces<T: Float>(
    out: &mut [usize],
    flat: &[T],
    dim: usize,
    scratch: &mut Vec<Piece<T>>,
    winners_of: impl Fn(&[T], &mut Block<T>, &mut Vec<usize>) + Sync,
) {
    let n = out.len();
    let per_piece = (n.div_ceil(crate::batch::pieces(n)).div_ceil(CHUNK) * CHUNK).max(CHUNK);
    let n_pieces = n.div_ceil(per_piece);
    if scratch.len() < n_pieces {
        scratch.resize_with(n_pieces, Default::default);
    }
    let run = |((o, piece), (block, found)): ((&mut [usize], &[T]), &mut Piece<T>)| {
        for (o, chunk) in o.chunks_mut(CHUNK).zip(piece.chunks(CHUNK * dim)) {
            winners_of(chunk, block, found);
            o.copy_from_slice(found);
        }
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(per_piece)
            .zip(flat.par_chunks(per_piece * dim))
            .zip(scratch.par_iter_mut())
            .for_each(run);
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(per_piece)
        .zip(flat.chunks(per_piece * dim))
        .zip(scratch.iter_mut())
        .for_each(run);
}
