//! The winners' product in AVX-512 registers: tiles of 48 units x 8 samples (24 accumulators).
//!
//! Why not matrixmultiply's kernel: its AVX-512 tile is 16 x 16, one vector load and sixteen
//! broadcasts for sixteen multiply-adds, so the load ports share its pace with the two
//! multiply-add units; a 48 x 8 tile loads three vectors and eight broadcasts for twenty-four
//! multiply-adds. Measured in paired calls (`product::timing`, its command and figures in
//! docs/benchmarks.md, "What changed in som-core, session 9"), matrixmultiply's product of a
//! block took 1.12x to 1.34x the tiles' time on the benchmarks' shapes; the tile shapes, loop
//! orders and block sizes tried and not kept are in that section.
//!
//! Operands: the units in panels of [`MR`] (see [`super::Units`]; the last panel may be 16 or
//! 32 wide), each panel dimension by dimension (its values for dimension k contiguous, so a
//! tile loads them as vectors); the samples as they are, row after row, each sample's value
//! broadcast from its row (packing them as well, a scattered copy of every block, cost more
//! than it saved). The dimensions are taken in blocks of at most [`KC`]: a panel's block stays
//! in L1 while the samples' block streams past it from L2.

use core::arch::x86_64::*;

/// Units in a panel: three registers of sixteen `f32`s.
pub(super) const MR: usize = 48;
/// Samples in a tile.
pub(super) const NR: usize = 8;
/// Dimensions in a block at most: a panel's block is 48 x 192 x 4 bytes = 36 KiB (L1 holds 48),
/// 256 samples' 256 x 192 x 4 = 192 KiB (L2 holds 2 MiB).
const KC: usize = 192;

/// g[s ld + j] = sum_k a_jk x_sk for every unit j < `units_pad` and sample s < `m`, from the
/// panels `a` (`units_pad` units, a multiple of 16, `dim` values each) and the rows of `x`
/// (`dim` values each).
///
/// # Safety
///
/// The CPU has AVX-512F; `dim` > 0; `a` holds `units_pad * dim` values, `x` `m * dim`, `g` at
/// least `(m - 1) * ld + units_pad` (so every tile's rows fit), and `ld >= units_pad`.
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn product(
    a: &[f32],
    (units_pad, dim, m): (usize, usize, usize),
    x: &[f32],
    g: &mut [f32],
    ld: usize,
) {
    debug_assert!(dim > 0 && units_pad % 16 == 0 && ld >= units_pad);
    debug_assert!(a.len() >= units_pad * dim && x.len() >= m * dim);
    debug_assert!(m == 0 || g.len() >= (m - 1) * ld + units_pad);
    // Blocks of equal length, so that no block is a sliver.
    let kc = dim.div_ceil(dim.div_ceil(KC));
    let (a, x, g) = (a.as_ptr(), x.as_ptr(), g.as_mut_ptr());
    let mut k0 = 0;
    while k0 < dim {
        let len = kc.min(dim - k0);
        let first = k0 == 0;
        for p0 in (0..units_pad).step_by(MR) {
            let width = MR.min(units_pad - p0);
            for s0 in (0..m).step_by(NR) {
                let rows = NR.min(m - s0);
                // SAFETY: panel p0 / MR starts at p0 dim and holds `width` values a dimension;
                // samples s0.. s0 + rows lie in x and their rows of products, columns p0.. p0 +
                // width, in g.
                unsafe {
                    let a = a.add(p0 * dim + k0 * width);
                    let b = x.add(s0 * dim + k0);
                    let c = g.add(s0 * ld + p0);
                    match width / 16 {
                        3 => tile_rows::<3>(a, (b, dim), len, c, ld, rows, first),
                        2 => tile_rows::<2>(a, (b, dim), len, c, ld, rows, first),
                        _ => tile_rows::<1>(a, (b, dim), len, c, ld, rows, first),
                    }
                }
            }
        }
        k0 += len;
    }
}

/// [`tile`] with the number of rows as a constant, so that its accumulators stay in registers.
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn tile_rows<const V: usize>(
    a: *const f32,
    b: (*const f32, usize),
    len: usize,
    c: *mut f32,
    ld: usize,
    rows: usize,
    first: bool,
) {
    macro_rules! rows {
        ($($n:literal)*) => {
            match rows {
                // SAFETY: as the caller's.
                $($n => unsafe { tile::<V, $n>(a, b, len, c, ld, first) },)*
                _ => unreachable!("a tile holds 1 to 8 samples"),
            }
        };
    }
    rows!(8 7 6 5 4 3 2 1)
}

/// One tile: `V` registers of units (16 each) by `N` samples (rows of `b`, `stride` apart) over
/// `len` dimensions, written to (`first`) or added into the rows of `c`, `ld` apart.
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn tile<const V: usize, const N: usize>(
    a: *const f32,
    (b, stride): (*const f32, usize),
    len: usize,
    c: *mut f32,
    ld: usize,
    first: bool,
) {
    let mut acc = [[_mm512_setzero_ps(); V]; N];
    for k in 0..len {
        // SAFETY (the loads): the panel holds V x 16 values a dimension, each row `len`.
        let mut w = [_mm512_setzero_ps(); V];
        for (v, w) in w.iter_mut().enumerate() {
            *w = unsafe { _mm512_loadu_ps(a.add((k * V + v) * 16)) };
        }
        for (i, acc) in acc.iter_mut().enumerate() {
            let x = _mm512_set1_ps(unsafe { *b.add(i * stride + k) });
            for (acc, w) in acc.iter_mut().zip(&w) {
                *acc = _mm512_fmadd_ps(*w, x, *acc);
            }
        }
    }
    for (i, acc) in acc.iter().enumerate() {
        for (v, acc) in acc.iter().enumerate() {
            // SAFETY: row i of the tile holds V x 16 values of c.
            unsafe {
                let p = c.add(i * ld + v * 16);
                let sum = if first {
                    *acc
                } else {
                    _mm512_add_ps(_mm512_loadu_ps(p), *acc)
                };
                _mm512_storeu_ps(p, sum);
            }
        }
    }
}
