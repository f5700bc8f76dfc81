//! The experiment library in its quick form: the invariants every run must keep.

use somrl_examples::nxt_exp::{self, Controller};
use somrl_examples::{ko_exp, vsam_exp};

#[test]
fn vsam_quick_run_keeps_its_invariants_and_the_greedy_policy_avoids_the_wall() {
    let out = vsam_exp::run_vsam(&vsam_exp::VsamSettings::quick(), 1, |_| {}).unwrap();
    let n = out.numbers;
    assert_eq!(n.pairs_possible, 6 * n.units_mapped);
    assert!(n.pairs_seen <= n.pairs_possible);
    assert!(n.units_mapped > 0 && n.units_mapped <= 100);
    assert!(
        n.greedy_touches_per_1000 < n.random_touches_per_1000,
        "{n:?}"
    );
    // The coverage curve never decreases and ends at the pairs seen.
    assert!(out.coverage.windows(2).all(|w| w[1] >= w[0]));
    assert_eq!(*out.coverage.last().unwrap(), n.pairs_seen);
    assert_eq!(out.table1.rows().len(), n.units_mapped);
    // The new measures are in range: 100-step starts visit 1..=101 cells; at most one reversal
    // and one touch per step; the paths drawn start where the evaluation starts.
    for c in [n.greedy_cells_per_start, n.random_cells_per_start] {
        assert!((1.0..=101.0).contains(&c), "{n:?}");
    }
    for r in [n.greedy_reversals_per_1000, n.random_reversals_per_1000] {
        assert!((0.0..=1000.0).contains(&r), "{n:?}");
    }
    assert!(n.images_touching_blank <= n.images_touching.min(n.images_blank));
    assert!(n.images_distinct <= 201 && n.mapped_units_reached <= n.units_mapped);
    assert_eq!(out.greedy_paths.len(), vsam_exp::PATHS_DRAWN);
    assert!(out.greedy_paths.iter().all(|p| p.len() == 101));
}

#[test]
fn vsam_before_issue_16_keeps_its_seed_1_numbers() {
    // The old collection (an image after each action of the walk) maps 52 units and sees 155 of
    // 312 pairs at seed 1 (the figures of docs/reproductions/vsam.md before issue 16); these do
    // not depend on the replay or the evaluation, so the quick sizes keep them.
    let settings = vsam_exp::VsamSettings {
        replay_updates: 1_000,
        eval_starts: 1,
        ..vsam_exp::VsamSettings::before_issue_16()
    };
    let n = vsam_exp::run_vsam(&settings, 1, |_| {}).unwrap().numbers;
    assert_eq!(
        (n.units_mapped, n.pairs_seen, n.pairs_possible),
        (52, 155, 312)
    );
    // The new collection maps more units at the same seed.
    let new = vsam_exp::VsamSettings {
        replay_updates: 1_000,
        eval_starts: 1,
        ..vsam_exp::VsamSettings::paper()
    };
    assert_eq!(
        vsam_exp::run_vsam(&new, 1, |_| {})
            .unwrap()
            .numbers
            .units_mapped,
        70
    );
}

#[test]
fn every_nxt_controller_earns_between_0_and_800() {
    let all = nxt_exp::run_all(2, 800, 3, || {}).unwrap();
    assert_eq!(all.len(), 6);
    for (c, runs) in &all {
        for r in runs {
            assert!((0.0..=800.0).contains(&r.total), "{} {}", c.name(), r.total);
            assert_eq!(r.rewards.len(), 800);
            assert!(r.rewards.iter().all(|x| (0.0..=1.0).contains(x)));
            assert_eq!(
                r.codebook.is_some(),
                !matches!(c, Controller::Qa | Controller::Qb)
            );
        }
    }
    // Same seed, same totals.
    let again = nxt_exp::run_controller(Controller::QSomB, 800, 3).unwrap();
    assert_eq!(again.total.to_bits(), all[3].1[0].total.to_bits());
}

#[test]
fn ko_quick_run_measures_are_fractions_and_paths() {
    let out = ko_exp::run(&ko_exp::settings(true).unwrap(), 1).unwrap();
    let n = out.numbers();
    for f in [
        n.visited_agreement,
        n.heldout_agreement,
        n.svm_success_rate,
        n.tabular_success_rate,
    ] {
        assert!((0.0..=1.0).contains(&f));
    }
    assert!(n.shortest_mean_path >= 1.0 && n.svm_mean_path >= 1.0);
    assert!(n.visited_agreement >= 0.9);
    assert!(!out.svm_path.is_empty() && !out.readings.is_empty());
}

#[test]
fn models_save_atomically_load_and_save_byte_identically_and_corruption_names_the_file() {
    use somrl_examples::cli::{load_model, save_model};
    let dir = std::env::temp_dir().join(format!("somrl-models-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut q = qlearn::QTable::new(5, 3, 0.5).unwrap();
    q.set(
        somrl_traits::StateId::new(2),
        somrl_traits::ActionId::new(1),
        -1.0 / 3.0,
    )
    .unwrap();
    let path = dir.join("q.json");
    save_model(&path, &q).unwrap();
    assert!(
        !dir.join("q.tmp").exists(),
        "the temporary file was renamed"
    );
    let first = std::fs::read(&path).unwrap();
    let back: qlearn::QTable = load_model(&path).unwrap();
    assert_eq!(back, q);
    save_model(&path, &back).unwrap();
    assert_eq!(
        std::fs::read(&path).unwrap(),
        first,
        "save / load / save is byte-identical"
    );
    // Truncated, and corrupted (a value that fails the checks).
    std::fs::write(&path, &first[..first.len() / 2]).unwrap();
    let e = load_model::<qlearn::QTable>(&path).unwrap_err();
    assert!(e.contains("q.json") && e.contains("EOF"), "{e}");
    let text =
        String::from_utf8(first.clone())
            .unwrap()
            .replacen("\"n_actions\":3", "\"n_actions\":0", 1);
    std::fs::write(&path, text).unwrap();
    let e = load_model::<qlearn::QTable>(&path).unwrap_err();
    assert!(e.contains("q.json") && e.contains("zero actions"), "{e}");
    let e = load_model::<qlearn::QTable>(&dir.join("missing.json")).unwrap_err();
    assert!(
        e.contains("missing.json") && e.contains("cannot read"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
