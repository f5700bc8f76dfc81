//! A frame's rays without a sine and a cosine per ray: each column's direction from the angle
//! sum (the heading's sine and cosine, once a frame, with the camera's table of the azimuths'),
//! and bounds on the wall's distance that the library's direction would give, so that the
//! render can tell where the run ends are the same anywhere within them and take the exact
//! direction only where they are not.
//!
//! Every bound below holds whatever the rounding: each floating-point operation is monotone in
//! each operand (round to nearest), and each slack is many times the rounding it covers.

use crate::arena::Arena;
use crate::geometry::Point;

/// How far (in each component) a direction from the angle sum may be from the library's
/// `sin_cos` of the rounded angle, with room to spare: 2^-40. The angle sum's own error is
/// below 2^-47 (four library values within an ulp, two products and a difference rounded, the
/// angle's rounding, at most 2^-51 at headings up to [`MAX_HEADING`] plus the widest azimuth),
/// and a library's `sin_cos` within 2^-41 of the true values (glibc's and musl's are within an
/// ulp, 2^-52 at most) keeps the total below it.
pub(crate) const DIRECTION_SLACK: f64 = 1.0 / (1u64 << 40) as f64;

/// The largest heading (in magnitude, rad) the angle sum is used at: beyond it the rounding of
/// the angle is no longer small against [`DIRECTION_SLACK`] (a pose's heading is within pi).
pub(crate) const MAX_HEADING: f64 = 4.0;

/// The relative slack of the comparisons against the ends of a wall piece (2^-40): far above
/// the rounding of the few operations each side takes.
const RELATIVE_SLACK: f64 = 1.0 / (1u64 << 40) as f64;

/// The relative rounding of the quotient and of the bounds' few operations, with room (2^-48).
const ROUNDING: f64 = 1.0 / (1u64 << 48) as f64;

/// A quotient of at least this much (2^-180) does not round to zero: far above the smallest
/// normal number.
const TINY: f64 = 1.0 / (1u64 << 60) as f64 / (1u64 << 60) as f64 / (1u64 << 60) as f64;

/// For each ray `i` from `origin` whose library direction is within [`DIRECTION_SLACK`] of
/// (`dx[i]`, `dy[i]`) in each component: `lo[i] <= hi[i]` bound the distance that
/// [`Arena::ray_cast_many`] gives along the library direction (bit for bit, that value lies
/// within), with `max_range` where nothing is within it; NaN in `lo[i]` where that cannot be
/// told (a wall piece met or missed too close to its end, or too nearly along the ray, nearer
/// than the bound). The slices are taken to the shortest length.
///
/// Each piece's test is `Segment::ray_meets`'s: the denominator `dx e.y - dy e.x` and the
/// numerator of `u` move by at most (|e.x| + |e.y|) or (|w.x| + |w.y|) times the slack (and
/// their rounding, covered twice over), the numerator of `t` does not depend on the direction
/// (the same bits); a piece surely meets the ray where the bounds keep `t >= 0` and `u` in
/// [0, 1] with the denominator's sign fixed, surely misses it where they keep `t < 0` (away
/// from an underflow to -0) or `u` outside, and `t` is within a relative 2 x slack / |denom|
/// (+ 2^-48 for the rounding) of the quotient by the approximate denominator.
///
/// Runs the same operations compiled for AVX-512 or AVX2 where the CPU has them (the same
/// bits: no fused operations), else as written.
pub(crate) fn wall_bounds(
    arena: &Arena,
    origin: &Point,
    dx: &[f64],
    dy: &[f64],
    max_range: f64,
    lo: &mut [f64],
    hi: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if !portable_forced() {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F, checked just above.
            return unsafe { wall_bounds_avx512(arena, origin, dx, dy, max_range, lo, hi) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above.
            return unsafe { wall_bounds_avx2(arena, origin, dx, dy, max_range, lo, hi) };
        }
    }
    wall_bounds_body(arena, origin, dx, dy, max_range, lo, hi)
}

/// [`wall_bounds_body`] compiled for AVX-512.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn wall_bounds_avx512(
    arena: &Arena,
    origin: &Point,
    dx: &[f64],
    dy: &[f64],
    max_range: f64,
    lo: &mut [f64],
    hi: &mut [f64],
) {
    wall_bounds_body(arena, origin, dx, dy, max_range, lo, hi)
}

/// [`wall_bounds_body`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn wall_bounds_avx2(
    arena: &Arena,
    origin: &Point,
    dx: &[f64],
    dy: &[f64],
    max_range: f64,
    lo: &mut [f64],
    hi: &mut [f64],
) {
    wall_bounds_body(arena, origin, dx, dy, max_range, lo, hi)
}

/// Whether the portable [`wall_bounds_body`] runs although the CPU has vector copies: in a
/// build with `--cfg somrl_portable_kernels` (as som-core's kernels), and in this crate's tests
/// on a thread inside [`tests::portable`].
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn portable_forced() -> bool {
    #[cfg(test)]
    if tests::PORTABLE.get() {
        return true;
    }
    cfg!(somrl_portable_kernels)
}

/// [`wall_bounds`]' work, branch-free in the rays so that it runs on vectors.
#[inline(always)]
fn wall_bounds_body(
    arena: &Arena,
    origin: &Point,
    dx: &[f64],
    dy: &[f64],
    max_range: f64,
    lo: &mut [f64],
    hi: &mut [f64],
) {
    let slack = 2.0 * direction_slack();
    let n = lo.len().min(hi.len()).min(dx.len()).min(dy.len());
    let (dx, dy, lo, hi) = (&dx[..n], &dy[..n], &mut lo[..n], &mut hi[..n]);
    lo.fill(max_range);
    hi.fill(max_range);
    // Per ray, the least lower bound of the pieces the bounds cannot tell met or missed
    // (-infinity for one whose denominator's sign is not known): such a piece cannot lower the
    // distance if that bound is at least the distance's upper bound.
    let mut unsure = [f64::INFINITY; super::COLUMN_BLOCK];
    let mut unsure_rest = Vec::new();
    let unsure: &mut [f64] = if n <= unsure.len() {
        &mut unsure[..n]
    } else {
        unsure_rest.resize(n, f64::INFINITY);
        &mut unsure_rest
    };
    for s in arena.segments() {
        let e = s.b - s.a;
        let w = s.a - origin;
        // `ray_meets`'s numerator of t, the same bits.
        let tn = w.x * e.y - w.y * e.x;
        let dd = (e.x.abs() + e.y.abs()) * slack;
        let du = (w.x.abs() + w.y.abs()) * slack;
        for i in 0..n {
            let (x, y) = (dx[i], dy[i]);
            let d = x * e.y - y * e.x;
            let un = w.x * y - w.y * x;
            // Signs turned so that the denominator is positive.
            let flip = d < 0.0;
            let ds = d.abs();
            let us = if flip { -un } else { un };
            let ts = if flip { -tn } else { tn };
            let sure_sign = ds > 4.0 * dd;
            let t_in = ts >= 0.0;
            let t_out = (ts < 0.0) & (-ts >= ds * TINY);
            let u_in =
                (us >= 2.0 * du) & (us + 2.0 * du <= (ds - 2.0 * dd) * (1.0 - RELATIVE_SLACK));
            let u_out = (us + 2.0 * du < -(ds * RELATIVE_SLACK))
                | (us - 2.0 * du > (ds + 2.0 * dd) * (1.0 + RELATIVE_SLACK));
            let meets = sure_sign & t_in & u_in;
            let misses = sure_sign & (t_out | u_out);
            let r = 1.0 / d;
            let t = tn * r;
            let spread = t.abs() * (2.0 * dd * r.abs() + ROUNDING);
            let (t_lo, t_hi) = (t - spread, t + spread);
            lo[i] = if meets & (t_lo < lo[i]) { t_lo } else { lo[i] };
            hi[i] = if meets & (t_hi < hi[i]) { t_hi } else { hi[i] };
            let least = if sure_sign { t_lo } else { f64::NEG_INFINITY };
            unsure[i] = if meets | misses | (least >= unsure[i]) {
                unsure[i]
            } else {
                least
            };
        }
    }
    for ((lo, hi), unsure) in lo.iter_mut().zip(hi.iter()).zip(unsure.iter()) {
        // Also where either is NaN.
        if (*unsure).partial_cmp(hi).is_none_or(|o| o.is_lt()) {
            *lo = f64::NAN;
        }
    }
}

/// [`DIRECTION_SLACK`], or in this crate's tests the slack set on the thread by
/// [`tests::with_slack`] (a wider one is as exact, and sends more columns to the library).
#[inline(always)]
fn direction_slack() -> f64 {
    #[cfg(test)]
    if let Some(slack) = tests::SLACK.get() {
        return slack;
    }
    DIRECTION_SLACK
}

/// Counts the columns whose ends the bounds could not tell (in this crate's tests).
#[inline(always)]
pub(crate) fn note_library_column() {
    #[cfg(test)]
    tests::LIBRARY_COLUMNS.set(tests::LIBRARY_COLUMNS.get() + 1);
}

#[cfg(test)]
pub(crate) mod tests {
    use std::cell::Cell;

    thread_local! {
        pub(super) static PORTABLE: Cell<bool> = const { Cell::new(false) };
        pub(super) static SLACK: Cell<Option<f64>> = const { Cell::new(None) };
        pub(super) static LIBRARY_COLUMNS: Cell<usize> = const { Cell::new(0) };
    }

    /// Runs `f` with the portable body of [`super::wall_bounds`] on this thread.
    pub(crate) fn portable<T>(f: impl FnOnce() -> T) -> T {
        PORTABLE.set(true);
        let out = f();
        PORTABLE.set(false);
        out
    }

    /// Runs `f` with the directions' slack `slack` on this thread; returns its value and the
    /// columns it sent to the library's direction.
    pub(crate) fn with_slack<T>(slack: Option<f64>, f: impl FnOnce() -> T) -> (T, usize) {
        SLACK.set(slack);
        LIBRARY_COLUMNS.set(0);
        let out = f();
        SLACK.set(None);
        (out, LIBRARY_COLUMNS.get())
    }
}
