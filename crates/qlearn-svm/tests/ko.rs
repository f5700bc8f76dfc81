//! The Ko et al. experiment in the Ko world.

use qlearn_svm::{KoExperiment, run_ko};
use rand::SeedableRng;

#[test]
fn the_generalized_policy_agrees_with_q_and_reaches_the_goal() {
    let exp = KoExperiment::paper().unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(2024);
    let r = run_ko(&exp, &mut rng).unwrap();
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
    assert!(r.visited_agreement >= 0.9, "{}", r.visited_agreement);
    assert!(r.svm_success_rate >= 0.9, "{}", r.svm_success_rate);
}
