//! The winners' matrix product g = W' X'^T: every centred unit against every centred sample of
//! a block (see `gemm_winners.rs`, which uses it only as a filter with a rounding bound that
//! holds for any summation order, so the kernel chosen here never changes a winner).
//!
//! Two kernels, chosen once per codebook: with `f32` on a CPU with AVX-512F (and the portable
//! kernels not forced), this project's 48 x 8 register tile ([`avx512`]); otherwise
//! matrixmultiply's packed kernels (AVX2, AVX-512 or portable, chosen by that crate at run
//! time), `f64` always. The layout of the units follows the kernel.

#[cfg(target_arch = "x86_64")]
mod avx512;

use crate::Float;

/// A buffer whose used part starts on a 64-byte boundary (a cache line: no vector load of a
/// panel or store of a tile splits two lines).
#[derive(Default)]
pub(crate) struct Aligned<T> {
    buf: Vec<T>,
    start: usize,
    len: usize,
}

impl<T: Float> Aligned<T> {
    /// Room for `len` values, aligned: zeros in a buffer that grew, otherwise whatever was
    /// there (every user writes what it reads).
    fn resize(&mut self, len: usize) {
        let extra = 64 / core::mem::size_of::<T>();
        if self.buf.len() < len + extra {
            self.buf.clear();
            self.buf.resize(len + extra, T::zero());
        }
        let misaligned = self.buf.as_ptr() as usize % 64 / core::mem::size_of::<T>();
        self.start = (extra - misaligned) % extra;
        self.len = len;
    }

    fn get(&self) -> &[T] {
        &self.buf[self.start..self.start + self.len]
    }

    fn get_mut(&mut self) -> &mut [T] {
        &mut self.buf[self.start..self.start + self.len]
    }
}

/// The centred units in the layout of the product's kernel.
pub(crate) struct Units<T: Float> {
    values: Aligned<T>,
    units: usize,
    dim: usize,
    /// Whether the AVX-512 tiles compute the product (then `values` is in panels and `ld` is
    /// `units` rounded up to 16); otherwise matrixmultiply does, from `values` stored by
    /// dimension (component k of unit j at k units + j), and `ld` is `units`.
    tiles: bool,
    ld: usize,
}

/// The products of a block of samples, aligned.
#[derive(Default)]
pub(crate) struct Products<T> {
    g: Aligned<T>,
}

/// Whether the AVX-512 tiles compute the product of `T`s on this CPU.
fn use_tiles<T: Float>() -> bool {
    #[cfg(target_arch = "x86_64")]
    if T::as_f32_slice(&[T::zero()]).is_some() {
        return crate::kernels::has_avx512();
    }
    false
}

impl<T: Float> Units<T> {
    /// Room for `units` centred units of `dim` values, all zero.
    pub(crate) fn new(units: usize, dim: usize) -> Self {
        let tiles = use_tiles::<T>();
        let ld = if tiles {
            units.div_ceil(16) * 16
        } else {
            units
        };
        let mut values = Aligned::default();
        values.resize(ld * dim);
        Self {
            values,
            units,
            dim,
            tiles,
            ld,
        }
    }

    /// Unit `j`'s centred values (`dim` of them).
    pub(crate) fn set(&mut self, j: usize, row: &[T]) {
        debug_assert!(j < self.units && row.len() == self.dim);
        let units = self.units;
        let values = self.values.get_mut();
        if self.tiles {
            #[cfg(target_arch = "x86_64")]
            {
                // Panel p = j / MR starts at p MR dim; it holds `width` values a dimension.
                let p0 = j / avx512::MR * avx512::MR;
                let width = avx512::MR.min(self.ld - p0);
                let base = p0 * self.dim + (j - p0);
                for (k, v) in row.iter().enumerate() {
                    values[base + k * width] = *v;
                }
            }
        } else {
            for (k, v) in row.iter().enumerate() {
                values[k * units + j] = *v;
            }
        }
    }

    /// The distance between one sample's products and the next in [`Units::product`]'s
    /// result (`units` or more).
    pub(crate) fn ld(&self) -> usize {
        self.ld
    }

    /// The products of the units with the `m` rows of `x` (`dim` values a row): `m` rows of
    /// [`Units::ld`] values, of which the first `units` are unit 0's, 1's, ... product with
    /// that sample (the rest are padding).
    pub(crate) fn product<'p>(&self, x: &[T], products: &'p mut Products<T>) -> &'p [T] {
        let (units, dim, ld) = (self.units, self.dim, self.ld);
        let m = x.len().checked_div(dim).unwrap_or(0);
        assert!(x.len() == m * dim, "whole samples");
        products.g.resize(m * ld);
        if m == 0 {
            return products.g.get();
        }
        #[cfg(target_arch = "x86_64")]
        if self.tiles {
            if let (Some(a), Some(xp), Some(g)) = (
                T::as_f32_slice(self.values.get()),
                T::as_f32_slice(x),
                T::as_f32_slice_mut(products.g.get_mut()),
            ) {
                // SAFETY: `tiles` is only set where the CPU has AVX-512F; dim > 0 (m > 0); the
                // panels hold ld x dim values (ld a multiple of 16), x m rows of dim, and g m
                // rows of ld.
                unsafe { avx512::product(a, (ld, dim, m), xp, g, ld) };
            } else {
                unreachable!("the tiles are only chosen for f32");
            }
            return products.g.get();
        }
        let (d, u) = (dim as isize, units as isize);
        let (w, g) = (self.values.get(), products.g.get_mut());
        // Strides in elements: W' (j, k) at k units + j, X'^T (k, s) at s dim + k, g (j, s)
        // at s units + j.
        macro_rules! call {
            ($gemm:path, $w:ident, $x:ident, $g:ident) => {
                // SAFETY: the slices hold units x dim, m x dim and units x m values (the
                // layout above and the assert), and the strides address exactly those
                // elements; with beta 0, g is only written.
                unsafe {
                    $gemm(
                        units,
                        dim,
                        m,
                        1.0,
                        $w.as_ptr(),
                        1,
                        u,
                        $x.as_ptr(),
                        1,
                        d,
                        0.0,
                        $g.as_mut_ptr(),
                        1,
                        u,
                    )
                }
            };
        }
        if let (Some(w), Some(x), Some(g)) = (
            T::as_f32_slice(w),
            T::as_f32_slice(x),
            T::as_f32_slice_mut(g),
        ) {
            call!(matrixmultiply::sgemm, w, x, g);
        } else if let (Some(w), Some(x), Some(g)) = (
            T::as_f64_slice(w),
            T::as_f64_slice(x),
            T::as_f64_slice_mut(g),
        ) {
            call!(matrixmultiply::dgemm, w, x, g);
        }
        products.g.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plain triple loop in f64 (exact enough to compare with at these sizes).
    fn naive(w: &[f32], x: &[f32], units: usize, dim: usize) -> Vec<f64> {
        let m = x.len().checked_div(dim).unwrap_or(0);
        let mut g = vec![0.0; m * units];
        for s in 0..m {
            for j in 0..units {
                g[s * units + j] = (0..dim)
                    .map(|k| f64::from(w[j * dim + k]) * f64::from(x[s * dim + k]))
                    .sum();
            }
        }
        g
    }

    /// Every kernel on every shape around its tile and block sizes: the units' and samples'
    /// remainders, one and several dimension blocks.
    #[test]
    fn the_product_is_the_sum_of_products_for_every_shape() {
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) - 0.5
        };
        for &(units, dim, m) in &[
            (1, 1, 1),
            (16, 3, 12),
            (17, 5, 13),
            (31, 16, 11),
            (32, 17, 24),
            (33, 100, 25),
            (48, 385, 7),
            (80, 9, 9),
            (96, 200, 17),
            (400, 100, 256),
            (7, 800, 30),
            (50, 0, 3),
        ] {
            let w: Vec<f32> = (0..units * dim).map(|_| next()).collect();
            let x: Vec<f32> = (0..m * dim).map(|_| next()).collect();
            let expected = naive(&w, &x, units, dim);
            let check = || {
                let mut book = Units::<f32>::new(units, dim);
                for j in 0..units {
                    book.set(j, &w[j * dim..(j + 1) * dim]);
                }
                // The tiles exactly where the CPU has AVX-512F and the portable kernels are not
                // forced (so the second run below tests matrixmultiply's path).
                #[cfg(target_arch = "x86_64")]
                assert_eq!(book.tiles, crate::kernels::has_avx512());
                let mut products = Products::default();
                // Through the same scratch: the full block, half of it (as a last block may
                // be), the full block again after its values.
                for rows in [m, m / 2, m] {
                    let g = book.product(&x[..rows * dim], &mut products);
                    let m_seen = if dim == 0 { 0 } else { rows };
                    assert_eq!(g.len(), m_seen * book.ld());
                    for s in 0..m_seen {
                        for j in 0..units {
                            let got = f64::from(g[s * book.ld() + j]);
                            let want = expected[s * units + j];
                            assert!(
                                (got - want).abs() <= 1e-5 * (dim as f64).max(1.0),
                                "{units} units, {dim} dims, {m} samples: g[{s}][{j}] = {got}, \
                                 not {want}"
                            );
                        }
                    }
                }
            };
            // The kernel this CPU runs (the tiles with AVX-512), then matrixmultiply's.
            check();
            crate::kernels::portable(check);
        }
    }
}

/// The tiles against matrixmultiply's product in one process, call by call in turn (the host
/// this project measures on changes speed by up to 2x within seconds, so only paired calls
/// compare): `cargo test --profile release-lto -p som-core --lib product::timing -- --ignored
/// --nocapture`. Prints, for the shapes of a block of the benchmarks' workloads, the median and
/// quartiles of 400 ratios (matrixmultiply's time over the tiles') and each kernel's best rate.
#[cfg(test)]
mod timing {
    use super::*;
    use std::time::Instant;

    #[test]
    #[ignore = "a measurement, not a check: run it with --ignored in a release profile"]
    fn tiles_against_matrixmultiply() {
        let shapes = [
            (400, 100, 256),
            (900, 784, 256),
            (400, 784, 256),
            (100, 16, 256),
        ];
        for (units, dim, m) in shapes {
            let w: Vec<f32> = (0..units * dim)
                .map(|i| ((i * 7919) % 1000) as f32 / 1e3)
                .collect();
            let x: Vec<f32> = (0..m * dim)
                .map(|i| ((i * 104729) % 1000) as f32 / 1e3)
                .collect();
            let build = || {
                let mut book = Units::<f32>::new(units, dim);
                for j in 0..units {
                    book.set(j, &w[j * dim..(j + 1) * dim]);
                }
                book
            };
            let (tiles, plain) = (build(), crate::kernels::portable(build));
            let (mut pt, mut pp) = (Products::default(), Products::default());
            let (mut ratios, mut best) = (Vec::new(), (f64::MAX, f64::MAX));
            for _ in 0..400 {
                let t = Instant::now();
                std::hint::black_box(tiles.product(&x, &mut pt));
                let a = t.elapsed().as_secs_f64();
                let t = Instant::now();
                std::hint::black_box(plain.product(&x, &mut pp));
                let b = t.elapsed().as_secs_f64();
                ratios.push(b / a);
                best = (best.0.min(a), best.1.min(b));
            }
            ratios.sort_by(f64::total_cmp);
            let fma = (units * dim * m) as f64 / 1e9;
            println!(
                "{units} units x {dim} dims x {m} samples: matrixmultiply / tiles median {:.3} \
                 (quartiles {:.3}, {:.3}); best {:.1} and {:.1} G multiply-adds/s",
                ratios[200],
                ratios[100],
                ratios[300],
                fma / best.0,
                fma / best.1
            );
        }
    }
}
