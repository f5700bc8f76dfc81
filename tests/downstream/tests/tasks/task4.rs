//! Task 4: a Q-table generalized with qlearn-svm (somrl's feature `svm`): Q-learning on a grid,
//! then one SVM per action over the cells' centers gives an action at any point of the plane.

use somrl::prelude::*;

#[test]
fn task4_svm_generalizes_a_q_table() -> somrl::Result<()> {
    let mut env = GridWorld::new(6, 6)?.with_goal(5, 5, 0.0)?;
    let mut agent = Agent::builder()
        .fixed(Tabular::new(env.n_states()))
        .policy(EpsilonGreedy::new(Constant::new(0.2)?)?)
        .step_size(StepSize::global(Constant::new(0.5)?)?)
        .gamma(0.9)
        .table(QTable::builder().n_actions(env.n_actions()).build()?)
        .build()?;
    let trainer = Trainer::builder().episodes(500).max_steps(200).build()?;
    trainer.train(&mut env, &mut agent, &mut (), &mut StdRng::seed_from_u64(5))?;
    // One SVM per action over the cells' centers (every cell but the goal, the last).
    let states: Vec<StateId> = (0..35).map(StateId::new).collect();
    let centers: Vec<[f64; 2]> = states.iter().map(|s| env.center(*s)).collect();
    let data = TrainingSet::from_table(agent.table(), &states, &centers)?;
    let g = Generalizer::builder().c(100.0).gamma(1.0).fit(&data)?;
    assert!(g.training_agreement()? >= 0.9);
    // Off the centers, the SVMs' action is one of the cell's best (within 0.5: many ties).
    for (dx, dy) in [(-0.3, -0.3), (0.3, 0.3), (-0.3, 0.3), (0.3, -0.3)] {
        let off: Vec<_> = centers.iter().map(|[x, y]| [x + dx, y + dy]).collect();
        assert!(g.agreement(&data.with_features(&off)?, LabelRule::Margin(0.5))? >= 0.9);
    }
    Ok(())
}
