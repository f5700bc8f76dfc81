//! The products g_sj = x'_s . w'_j of the batch winners' filter (`gemm_winners.rs`) for `f32`
//! on AVX-512: a matrix product written for this one shape, because the filter calls it once
//! per block of 256 samples against the same codebook all epoch long, and a general GEMM
//! (matrixmultiply, through nalgebra) packs the codebook again on every call and reached about
//! 45 G multiply-adds a second on this project's VM.
//!
//! The centred codebook is packed once per accumulation into panels of [`MR`] units (for each
//! component k, the panel's 32 values w'_jk side by side, zeros past the last unit); each block
//! of samples is packed into panels of [`NR`] samples the same way. A tile of 32 units x 14
//! samples lives in 28 registers over the whole dimension, one fused multiply-add per unit
//! pair and component. The order of the additions and the fused roundings differ from a
//! textbook dot product; the filter's error bound holds for any order, with or without fused
//! multiply-adds, and every winner is rechecked by the direct kernel, so the winners are the
//! same bits as on any other path.

use std::arch::x86_64::*;

/// Units of a tile: two registers of sixteen `f32`s.
pub(crate) const MR: usize = 32;
/// Samples of a tile: 2 x 14 accumulators, two unit loads and a broadcast fill 31 of the 32
/// registers.
pub(crate) const NR: usize = 14;

/// A centred codebook packed in panels of [`MR`] units.
pub(crate) struct PackedUnits {
    data: Vec<f32>,
    dim: usize,
    panels: usize,
}

impl PackedUnits {
    /// Packs `units` rows of `dim` values each, row j given by `row(j)`.
    pub(crate) fn new<'r>(units: usize, dim: usize, row: impl Fn(usize) -> &'r [f32]) -> Self {
        let panels = units.div_ceil(MR);
        let mut data = vec![0.0f32; panels * dim * MR];
        for j in 0..units {
            let (p, i) = (j / MR, j % MR);
            let panel = &mut data[p * dim * MR..(p + 1) * dim * MR];
            for (k, v) in row(j).iter().enumerate() {
                panel[k * MR + i] = *v;
            }
        }
        Self { data, dim, panels }
    }

    /// The stride of the products' rows: the units rounded up to whole panels.
    pub(crate) fn stride(&self) -> usize {
        self.panels * MR
    }
}

/// Packs `m` samples (`xc`, row by row, `dim` values each) into panels of [`NR`] (zeros past
/// the last sample) in `out`.
pub(crate) fn pack_samples(xc: &[f32], dim: usize, out: &mut Vec<f32>) {
    let m = xc.len() / dim;
    let panels = m.div_ceil(NR);
    out.clear();
    out.resize(panels * dim * NR, 0.0);
    for (s, x) in xc.chunks_exact(dim).enumerate() {
        let (q, i) = (s / NR, s % NR);
        let panel = &mut out[q * dim * NR..(q + 1) * dim * NR];
        for (k, v) in x.iter().enumerate() {
            panel[k * NR + i] = *v;
        }
    }
}

/// g[s * stride + j] = x'_s . w'_j for the `m` samples packed in `samples` and every unit of
/// `units` (the padding units' products are 0), `stride` = `units.stride()`.
///
/// # Safety
///
/// The CPU has AVX-512F; `samples` was packed by [`pack_samples`] from `m` samples of
/// `units`' dimension; `g` holds at least m x stride values.
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn products(units: &PackedUnits, samples: &[f32], m: usize, g: &mut [f32]) {
    let (dim, stride) = (units.dim, units.stride());
    assert!(samples.len() >= m.div_ceil(NR) * dim * NR && g.len() >= m * stride);
    for p in 0..units.panels {
        let a = &units.data[p * dim * MR..(p + 1) * dim * MR];
        for q in 0..m.div_ceil(NR) {
            let b = &samples[q * dim * NR..(q + 1) * dim * NR];
            let n = NR.min(m - q * NR);
            let out = &mut g[q * NR * stride + p * MR..];
            // SAFETY: AVX-512F (the caller); the panels hold dim x MR and dim x NR values; `out`
            // holds the n rows of stride values from this tile's corner (g's size, above).
            unsafe { tile(a.as_ptr(), b.as_ptr(), dim, out.as_mut_ptr(), stride, n) };
        }
    }
}

/// One tile: MR units x NR samples over the whole dimension; writes the first `n` samples'
/// rows.
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn tile(a: *const f32, b: *const f32, dim: usize, out: *mut f32, stride: usize, n: usize) {
    let mut lo = [_mm512_setzero_ps(); NR];
    let mut hi = [_mm512_setzero_ps(); NR];
    for k in 0..dim {
        // SAFETY: k < dim, within the panels (see `products`).
        unsafe {
            let (a0, a1) = (
                _mm512_loadu_ps(a.add(k * MR)),
                _mm512_loadu_ps(a.add(k * MR + 16)),
            );
            let bk = b.add(k * NR);
            for s in 0..NR {
                let x = _mm512_set1_ps(*bk.add(s));
                lo[s] = _mm512_fmadd_ps(a0, x, lo[s]);
                hi[s] = _mm512_fmadd_ps(a1, x, hi[s]);
            }
        }
    }
    for s in 0..n {
        // SAFETY: row s < n of the tile, MR values from its corner (see `products`).
        unsafe {
            _mm512_storeu_ps(out.add(s * stride), lo[s]);
            _mm512_storeu_ps(out.add(s * stride + 16), hi[s]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tiles_give_the_dot_products() {
        if !std::arch::is_x86_feature_detected!("avx512f") {
            return;
        }
        for (units, dim, m) in [
            (1usize, 1usize, 1usize),
            (33, 5, 15),
            (64, 17, 28),
            (100, 100, 256),
            (7, 300, 3),
        ] {
            let w: Vec<f32> = (0..units * dim)
                .map(|i| ((i * 37) % 101) as f32 / 50.0 - 1.0)
                .collect();
            let x: Vec<f32> = (0..m * dim)
                .map(|i| ((i * 53) % 97) as f32 / 40.0 - 1.2)
                .collect();
            let packed = PackedUnits::new(units, dim, |j| &w[j * dim..(j + 1) * dim]);
            let mut xs = Vec::new();
            pack_samples(&x, dim, &mut xs);
            let stride = packed.stride();
            let mut g = vec![f32::NAN; m * stride];
            // SAFETY: AVX-512F checked above; the buffers as `products` needs them.
            unsafe { products(&packed, &xs, m, &mut g) };
            for s in 0..m {
                for j in 0..stride {
                    let want: f64 = if j < units {
                        (0..dim)
                            .map(|k| f64::from(w[j * dim + k]) * f64::from(x[s * dim + k]))
                            .sum()
                    } else {
                        0.0
                    };
                    let got = f64::from(g[s * stride + j]);
                    assert!(
                        (got - want).abs() <= 1e-4 * (1.0 + want.abs()),
                        "{units}x{dim}x{m}: ({s}, {j}) {got} vs {want}"
                    );
                }
            }
        }
    }
}
