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
    let exp = ko_exp::settings(qlearn_svm::KoProtocol::ExploringStarts, true).unwrap();
    let out = ko_exp::run(&exp, 1).unwrap();
    let n = ko_exp::KoNumbers::of(&out.result);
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

#[test]
fn the_specular_sonar_loses_echoes_the_ideal_one_never_did() {
    use nxt_exp::NxtSettings;
    let paper = nxt_exp::run_all_with(&NxtSettings::paper(), 2, 800, 1, || {}).unwrap();
    let before = nxt_exp::run_all_with(&NxtSettings::before(), 2, 800, 1, || {}).unwrap();
    let (p, b) = (
        nxt_exp::sonar_census(&paper),
        nxt_exp::sonar_census(&before),
    );
    assert_eq!((p.readings, b.readings), (6 * 2 * 800, 6 * 2 * 800));
    assert_eq!(b.at_least_230, 0, "{b:?}");
    assert!(p.no_echo > 0 && p.at_least_230 >= p.no_echo, "{p:?}");
    // The codebook diagnosis: four SOM controllers, motor ranges only for the (a) variants, and
    // with the magnitude encoding the motor weights stay in 0..50 (signed: -50..50).
    let d = nxt_exp::diagnose(&paper);
    assert_eq!(d.len(), 4);
    for (c, x) in &d {
        assert_eq!(
            x.motors.is_some(),
            matches!(c, Controller::QSomA | Controller::QTa)
        );
        assert!(x.sonar.lowest >= 0.0 && x.sonar.highest <= 100.0, "{x:?}");
        if let Some(m) = x.motors {
            assert!(m.lowest >= 0.0 && m.highest <= 50.0 + 1e-9, "{m:?}");
        }
    }
    let signed = nxt_exp::diagnose(&before);
    let m = signed[0].1.motors.unwrap();
    assert!(m.lowest < 0.0 && m.highest > 0.0, "{m:?}");
    assert!(nxt_exp::qa_vs_qb(&paper).is_some_and(|w| (0.0..=1.0).contains(&w.p)));
}

#[test]
fn weight_ranges_by_hand() {
    let cb = vec![
        vec![10.0, 0.0, 0.0, 5.0, -2.0],
        vec![90.0, 1.0, 0.0, 40.0, 3.0],
    ];
    assert_eq!(nxt_exp::weight_range(&cb, &[0]), (10.0, 90.0));
    assert_eq!(nxt_exp::weight_range(&cb, &[3, 4]), (-2.0, 40.0));
    assert!(nxt_exp::weight_ranges(&[], &[0]).is_none());
}

#[test]
fn ko_quick_study_puts_the_papers_protocol_first_and_repeats_single_runs() {
    use qlearn_svm::KoProtocol;
    let study = ko_exp::study(true, 1, || {}).unwrap();
    assert_eq!(study.seeds, vec![1, 2, 3]);
    assert_eq!(study.protocols[0].protocol, KoProtocol::Paper);
    assert_eq!(study.outcomes.len(), 2);
    for n in study.protocols[0].headline() {
        assert_eq!(n.episodes, n.first_goal_episode, "{n:?}");
    }
    // The study's headline at seed 1 is the single run's, bit for bit.
    let exp = ko_exp::settings(KoProtocol::Paper, true).unwrap();
    let alone = ko_exp::KoNumbers::of(&ko_exp::run(&exp, 1).unwrap().result);
    let first = study.protocols[0].headline()[0];
    assert_eq!(
        first.svm_success_rate.to_bits(),
        alone.svm_success_rate.to_bits()
    );
    assert_eq!(first.states, alone.states);
    let table = ko_exp::table(&study);
    assert!(table.contains("| quantity | paper protocol | exploring starts |"));
    assert!(ko_exp::curve_table(&study).lines().count() >= 2 + 2 * 3);
    let json = ko_exp::json(&study);
    assert!(json["protocols"]["paper"]["summary"]["svm_success_rate"]["ci95"].is_number());
}
