//! Task 4: a Q-table generalized with qlearn-svm (somrl's feature `svm`).

use somrl::prelude::*;

#[test]
fn task4_svm_generalizes_a_q_table() -> somrl::Result<()> {
    let mut rng = StdRng::seed_from_u64(5);
    let mut env = somrl::qlearn::GridWorld::new(6, 6)?.with_goal(5, 5, 0.0)?;
    let mut agent = Agent::new(
        Fixed(Tabular::new(env.n_states())),
        EpsilonGreedy::new(Constant::new(0.2)?),
        QLearning::default(),
        StepSize::Global(Constant::new(0.5)?),
        0.9,
        QTable::new(env.n_states(), env.n_actions(), 0.0)?,
    )?;
    for _ in 0..500 {
        somrl::qlearn::run_episode(&mut env, &mut agent, 200, false, &mut rng)?;
    }
    let table = agent.table();

    // One SVM per action over the cells' centres (every cell but the goal's).
    let goal = StateId::new(env.n_states() - 1);
    let states: Vec<StateId> = (0..env.n_states())
        .map(StateId::new)
        .filter(|s| *s != goal)
        .collect();
    let centre = |s: StateId| {
        let (x, y) = env.coords(s);
        [x as f64 + 0.5, y as f64 + 0.5]
    };
    let features: Vec<Vec<f64>> = states.iter().map(|s| centre(*s).to_vec()).collect();
    let params = SvmParams::new(100.0, Kernel::Rbf { gamma: 1.0 })?;
    let g = Generalizer::fit(table, &states, &features, LabelRule::Greedy, params)?;
    let agreement = g.training_agreement()?;
    assert!(agreement >= 0.9, "agreement on the cells {agreement}");

    // Off the centres, the SVMs' action is one of the cell's best (a grid has many ties).
    let (mut good, mut n) = (0, 0);
    for s in &states {
        let [x, y] = centre(*s);
        for (dx, dy) in [(-0.3, -0.3), (0.3, 0.3), (-0.3, 0.3), (0.3, -0.3)] {
            let a = g.greedy(&[x + dx, y + dy][..])?;
            good += usize::from(table.get(*s, a)? >= table.max_value(*s)? - 0.5);
            n += 1;
        }
    }
    let off_centre = good as f64 / n as f64;
    assert!(
        off_centre >= 0.9,
        "best actions off the centres {off_centre}"
    );
    Ok(())
}
