//! Every public constructor with arbitrary parameters: `Ok` or a typed `Err` naming the problem,
//! never a panic.

use qlearn_svm::{BinarySvm, Kernel, LabelRule, SvmParams};

#[test]
fn parameters_and_training_sets_across_their_edges() {
    let odd = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        0.0,
        1e-300,
        1.0,
        1e300,
        f64::MAX,
    ];
    for c in odd {
        for gamma in odd {
            match SvmParams::new(c, Kernel::Rbf { gamma }) {
                Ok(p) => assert!(p.c() > 0.0),
                Err(e) => {
                    let m = e.to_string();
                    assert!(m.contains("`c`") || m.contains("`gamma`"), "{m}");
                }
            }
        }
        for rule in [LabelRule::Margin(c), LabelRule::RelativeMargin(c)] {
            if let Err(e) = rule.labels(&[0.0, 1.0]) {
                let m = e.to_string();
                assert!(m.contains("`margin`") || m.contains("`fraction`"), "{m}");
            }
        }
    }
    // Extreme but finite features train or fail with a typed error, never a panic.
    let p = SvmParams::default();
    for v in [1e300, -1e300, 1e-300, 0.0] {
        let x = vec![vec![v, 0.0], vec![v, 1.0], vec![-v, 2.0]];
        let _ = BinarySvm::fit(&x, &[true, false, true], p);
    }
}

/// A size log-uniform over the whole range: an exponent e in 0..=64, then a uniform value in
/// [2^(e-1), 2^e); every fourth draw one of the edges 0, 1, 2^40, usize::MAX.
fn log_uniform(rng: &mut rand::rngs::StdRng) -> usize {
    use rand::RngExt;
    if rng.random_range(0..4) == 0 {
        return [0, 1, 1 << 40, usize::MAX][rng.random_range(0..4)];
    }
    match rng.random_range(0u32..=64) {
        0 => 0,
        e => {
            let low = 1u64 << (e - 1);
            usize::try_from(low + rng.random::<u64>() % low).unwrap_or(usize::MAX)
        }
    }
}

#[test]
fn sizes_log_uniform_over_the_whole_range() {
    use qlearn_svm::{Error, Generalizer, TrainingSet};
    use rand::SeedableRng;
    let mut rng = rand::rngs::StdRng::seed_from_u64(15);
    let p = SvmParams::new(1.0, Kernel::Linear).unwrap();
    let features: Vec<Vec<f64>> = (0..6).map(|i| vec![f64::from(i)]).collect();
    let labels: Vec<Vec<bool>> = (0..6).map(|i| vec![i < 3, i >= 3]).collect();
    let data = TrainingSet::from_labels(&features, &labels).unwrap();
    let (mut folds_tried, mut sets_refused) = (0, 0);
    for _ in 0..400 {
        // Folds: 2..=6 work, everything else is refused by name.
        let k = log_uniform(&mut rng);
        let mut fold_rng = rand::rngs::StdRng::seed_from_u64(k as u64);
        let cv = Generalizer::builder()
            .svm(p)
            .folds(k)
            .build()
            .and_then(|params| params.cross_validate(&data, &mut fold_rng));
        match cv {
            Ok(a) => {
                assert!((2..=6).contains(&k), "k {k}");
                assert!((0.0..=1.0).contains(&a));
                folds_tried += 1;
            }
            Err(e) => {
                assert!(!(2..=6).contains(&k), "k {k}: {e}");
                assert!(e.to_string().contains("`folds`"), "{e}");
            }
        }
        // Training sets: small ones train, those above the maximum are refused before the
        // solver runs; sizes that cannot be built in memory are not tried.
        let n = log_uniform(&mut rng);
        if n <= 32 || (n > BinarySvm::MAX_SAMPLES && n <= 1 << 16) {
            let x: Vec<Vec<f64>> = (0..n).map(|i| vec![(i % 7) as f64]).collect();
            let y: Vec<bool> = (0..n).map(|i| i % 7 < 3).collect();
            match BinarySvm::fit(&x, &y, p) {
                Ok(svm) => assert!((4..=32).contains(&n) && svm.dim() == 1, "n {n}"),
                Err(Error::TooManySamples { n: m, max }) => {
                    assert_eq!((m, max), (n, BinarySvm::MAX_SAMPLES));
                    sets_refused += 1;
                }
                Err(e) => {
                    let m = e.to_string();
                    assert!(n < 4, "n {n}: {m}"); // empty, or one class only
                    assert!(m.contains("empty") || m.contains("both classes"), "{m}");
                }
            }
        }
        // Label rows of any length up to 2^12 values.
        let len = log_uniform(&mut rng);
        if len <= 1 << 12 {
            let q: Vec<f64> = (0..len).map(|i| (i % 5) as f64).collect();
            let l = LabelRule::RelativeMargin(0.5).labels(&q).unwrap();
            assert_eq!(l.len(), len);
            assert_eq!(l.iter().filter(|b| **b).count() > 0, len > 0);
        }
    }
    assert!(
        folds_tried > 0 && sets_refused > 0,
        "{folds_tried} {sets_refused}"
    );
}
