//! The Ko et al. experiment in the Ko world.

use qlearn_svm::{KoExperiment, KoProtocol, run_ko, run_ko_checkpoints};
use rand::SeedableRng;

fn rng(seed: u64) -> rand::rngs::StdRng {
    rand::rngs::StdRng::seed_from_u64(seed)
}

#[test]
fn with_exploring_starts_the_generalized_policy_agrees_with_q_and_reaches_the_goal() {
    let exp = KoExperiment::exploring_starts().unwrap();
    let r = run_ko(&exp, &mut rng(2024)).unwrap();
    eprintln!(
        "states {} first goal episode {} episodes {} visited {:.3} heldout {:.3} svm {:.2} ({:.1} steps) tabular {:.2} ({:.1}) shortest {:.1} classifier {:.3}",
        r.cells.len(),
        r.first_goal_episode,
        r.episodes,
        r.visited_agreement,
        r.heldout_agreement,
        r.svm_success_rate,
        r.svm_mean_path,
        r.tabular_success_rate,
        r.tabular_mean_path,
        r.shortest_mean_path,
        r.classifier_accuracy
    );
    assert_eq!(r.episodes, r.first_goal_episode + 1_000);
    assert!(r.visited_agreement >= 0.9, "{}", r.visited_agreement);
    assert!(r.svm_success_rate >= 0.9, "{}", r.svm_success_rate);
    // Every free cell was visited: nothing to measure outside them.
    assert_eq!(r.unvisited_cells, 0);
    assert_eq!(r.unvisited_cell_success_rate, None);
    assert_eq!(r.unvisited_optimal_agreement, None);
    assert!(r.start_svm_steps.is_some());
}

#[test]
fn the_papers_protocol_fits_after_the_first_success_from_the_worlds_start() {
    let exp = KoExperiment::paper().unwrap();
    assert!(!exp.random_starts);
    assert_eq!(exp.episodes_after_goal, 0);
    assert_eq!(
        KoExperiment::with_protocol(KoProtocol::Paper)
            .unwrap()
            .episodes_after_goal,
        0
    );
    let r = run_ko(&exp, &mut rng(1)).unwrap();
    assert_eq!(r.episodes, r.first_goal_episode);
    // Every discovered state was visited at least once; each episode's start is a visit.
    assert_eq!(r.visits.len(), r.cells.len());
    assert!(r.visits.iter().all(|v| *v >= 1), "{:?}", r.visits);
    assert!(r.visits.iter().sum::<u64>() > r.episodes, "{:?}", r.visits);
    // Every discovered state but the goal's is a free cell or a cell the body only crossed.
    assert!(r.cells.len() < 100 && r.unvisited_cells > 0, "{r:?}");
    assert!(r.free_cells <= 100 && r.unvisited_cells < r.free_cells);
    for f in [
        r.unvisited_cell_success_rate,
        r.unvisited_optimal_agreement,
        r.visited_cell_success_rate,
        r.visited_optimal_agreement,
        r.tabular_optimal_agreement,
    ] {
        assert!(f.is_some_and(|f| (0.0..=1.0).contains(&f)), "{f:?}");
    }
}

#[test]
fn checkpoints_repeat_separate_runs_bit_for_bit() {
    let mut exp = KoExperiment::exploring_starts().unwrap();
    exp.starts = 10;
    let points = [12, 0, 5];
    let curve = run_ko_checkpoints(&exp, &points, &mut rng(7)).unwrap();
    assert_eq!(curve.len(), 3);
    for (k, c) in points.iter().zip(&curve) {
        exp.episodes_after_goal = *k;
        let alone = run_ko(&exp, &mut rng(7)).unwrap();
        assert_eq!(c.episodes, alone.first_goal_episode + k);
        assert_eq!(c.table, alone.table);
        assert_eq!(c.cells, alone.cells);
        assert_eq!(c.start_poses, alone.start_poses);
        for (a, b) in [
            (c.svm_success_rate, alone.svm_success_rate),
            (c.heldout_agreement, alone.heldout_agreement),
            (c.classifier_accuracy, alone.classifier_accuracy),
        ] {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }
    // The measures at every point use the same start poses.
    assert_eq!(curve[0].start_poses, curve[1].start_poses);
}

#[test]
fn absurd_counts_are_errors_not_panics_or_nan() {
    // Regression: `first goal + episodes_after_goal` overflowed (a panic in debug builds), and
    // zero starts gave success rates of 0 / 0 = NaN.
    for (after, starts, max_episodes) in [
        (u64::MAX, 100, 5_000),
        (5_000, 100, 5_000),
        (0, 0, 5_000),
        (0, usize::MAX, 5_000),
        (0, 100, 0),
        (0, 100, u64::MAX),
    ] {
        let mut exp = KoExperiment::paper().unwrap();
        exp.episodes_after_goal = after;
        exp.starts = starts;
        exp.max_episodes = max_episodes;
        let e = run_ko(&exp, &mut rng(1)).unwrap_err();
        assert!(
            matches!(e, qlearn_svm::Error::InvalidParameter(_)),
            "{after} {starts} {max_episodes}: {e}"
        );
    }
    let mut exp = KoExperiment::paper().unwrap();
    exp.max_steps = u64::MAX;
    assert!(run_ko(&exp, &mut rng(1)).is_err());
    // A world the robot-model accepts (up to 2^30 cells) but whose measures would not fit: the
    // cell model once asked for about 96 GiB and aborted.
    let mut exp = KoExperiment::paper().unwrap();
    exp.world.cell /= 64.0;
    let e = run_ko(&exp, &mut rng(1)).unwrap_err();
    assert!(e.to_string().contains("MAX_MEASURED_CELLS"), "{e}");
    let exp = KoExperiment::paper().unwrap();
    assert!(run_ko_checkpoints(&exp, &[0, 5_000], &mut rng(1)).is_err());
    assert!(run_ko_checkpoints(&exp, &vec![0; 1_001], &mut rng(1)).is_err());
    assert!(
        run_ko_checkpoints(&exp, &[], &mut rng(1))
            .unwrap()
            .is_empty()
    );
}
