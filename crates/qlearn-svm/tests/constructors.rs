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
