//! The portable kernels forced on one thread, for the unit tests below: a whole training with
//! the kernels this CPU has and with the portable ones (what an ARM board runs) gives the same
//! bits, and its winners are the nearest units by a direct computation. CI also runs every test
//! of the crate with the portable kernels (`--cfg somrl_portable_kernels`, `.ci/portable`).

use std::cell::Cell;

thread_local! {
    static PORTABLE: Cell<bool> = const { Cell::new(false) };
}

/// Whether this thread is inside [`portable`].
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(super) fn active() -> bool {
    PORTABLE.with(Cell::get)
}

/// `f` run with the portable kernels on this thread (they are the only ones off x86-64).
pub(crate) fn portable<R>(f: impl FnOnce() -> R) -> R {
    struct Reset;
    impl Drop for Reset {
        fn drop(&mut self) {
            PORTABLE.with(|p| p.set(false));
        }
    }
    PORTABLE.with(|p| p.set(true));
    let _reset = Reset;
    f()
}

#[cfg(test)]
mod tests {
    use super::portable;
    use crate::{Dataset, Float, Gaussian, Lattice, Som};
    use rand::SeedableRng;
    use rand::rngs::StdRng;

    /// Online then batch training of a 5 x 4 map on `dim`-dimensional data, seeded; the
    /// weights and the winners of every sample. Run on one rayon thread, this one, so that the
    /// batch step's work stays where [`portable`] is in force.
    fn train<T: Float>(dim: usize) -> (Vec<T>, Vec<usize>, Vec<T>) {
        let n = 120;
        let values: Vec<T> = (0..n * dim)
            .map(|i| T::of(((i * 7919) % 1000) as f64 / 100.0 - 5.0))
            .collect();
        let data = Dataset::new(&values, dim).expect("a valid data set");
        let lattice = Lattice::rectangular(5, 4).expect("a valid lattice");
        let hood = Gaussian::minisom(2.0, 0.5, 200).expect("valid parameters");
        let mut som = Som::<T>::new(lattice, dim, hood.into()).expect("a valid map");
        let mut rng = StdRng::seed_from_u64(42);
        som.init_uniform(&data, &mut rng).expect("initialized");
        som.train_shuffled(&data, 200, &mut rng)
            .expect("trained online");
        som.train_batch(&data, 3).expect("trained in batch");
        let winners = som.quantize_all(&data).expect("quantized");
        (som.weights_flat().into_owned(), winners, values)
    }

    /// `train` on the detected kernels and on the portable ones.
    fn both<T: Float>(dim: usize) -> [(Vec<T>, Vec<usize>, Vec<T>); 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a one-thread pool");
        pool.install(|| [train::<T>(dim), portable(|| train::<T>(dim))])
    }

    /// Each winner is a nearest unit by sum_k (w_k - x_k)^2 in f64, in index order (the
    /// kernels' lanes round differently, so a tie within rounding may go either way).
    fn winners_are_nearest<T: Float>(weights: &[T], winners: &[usize], values: &[T], dim: usize) {
        let d2 = |u: usize, x: &[T]| -> f64 {
            let w = &weights[u * dim..(u + 1) * dim];
            w.iter()
                .zip(x)
                .map(|(a, b)| (a.as_f64() - b.as_f64()).powi(2))
                .sum()
        };
        for (x, &won) in values.chunks_exact(dim).zip(winners) {
            let best = (0..weights.len() / dim)
                .map(|u| d2(u, x))
                .fold(f64::INFINITY, f64::min);
            let tolerance = 1e-4 * best.max(1.0);
            assert!(
                d2(won, x) - best <= tolerance,
                "dim {dim}: unit {won} is not nearest"
            );
        }
    }

    fn check<T: Float>(bits: impl Fn(&T) -> u64) {
        for dim in [1usize, 3, 8, 16, 17, 40, 100] {
            let [(w, win, values), (pw, pwin, _)] = both::<T>(dim);
            let b = |v: &[T]| v.iter().map(&bits).collect::<Vec<_>>();
            assert_eq!(
                b(&w),
                b(&pw),
                "dim {dim}: weights, detected vs portable kernels"
            );
            assert_eq!(
                win, pwin,
                "dim {dim}: winners, detected vs portable kernels"
            );
            winners_are_nearest(&w, &win, &values, dim);
        }
    }

    #[test]
    fn training_with_the_portable_kernels_gives_the_bits_of_the_detected_ones_f32() {
        check::<f32>(|v| u64::from(v.to_bits()));
    }

    #[test]
    fn training_with_the_portable_kernels_gives_the_bits_of_the_detected_ones_f64() {
        check::<f64>(|v| v.to_bits());
    }

    #[test]
    fn portable_is_in_force_inside_only() {
        assert!(!super::active());
        assert!(portable(super::active));
        assert!(!super::active());
        // The dispatch sees it: no vector instruction set inside.
        #[cfg(target_arch = "x86_64")]
        {
            use super::super::{has_avx2, has_avx512};
            assert!(!portable(has_avx2) && !portable(has_avx512));
        }
    }
}
