//! `rollout` runs a chooser of the user's own as `evaluate` runs an agent's policy: a chooser
//! that is the greedy policy over a table gives the same episode, step for step.

use qlearn::{Agent, Greedy, GridWorld, QTable, StepSize, Tabular};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, ActionValues, Environment, StateId};

#[test]
fn a_greedy_chooser_runs_as_evaluate_with_greedy() -> Result<(), Box<dyn std::error::Error>> {
    let mut env = GridWorld::new(4, 4)?.with_goal(3, 3, 0.0)?;
    // Values that lead east, then north.
    let mut q = QTable::builder().n_states(16).n_actions(4).build()?;
    for s in 0..16 {
        let (x, _) = env.coords(StateId::new(s));
        q.set(
            StateId::new(s),
            ActionId::new(if x < 3 { 1 } else { 0 }),
            1.0,
        )?;
    }
    let agent = Agent::builder()
        .fixed(Tabular::new(16))
        .policy(Greedy)
        .step_size(StepSize::visit_count(1.0)?)
        .gamma(0.9)
        .table(q.clone())
        .build()?;
    for seed in 0..5 {
        let by_agent = qlearn::evaluate(
            &mut env,
            &agent,
            &Greedy,
            50,
            &mut StdRng::seed_from_u64(seed),
        )?;
        let by_chooser = qlearn::rollout(
            &mut env,
            50,
            &mut StdRng::seed_from_u64(seed),
            |s: &StateId, _| Ok(q.greedy(s)?),
        )?;
        assert_eq!(by_chooser, by_agent);
        assert_eq!(
            by_chooser.rewards.as_ref().map(Vec::len),
            Some(by_chooser.steps as usize)
        );
    }
    Ok(())
}

#[test]
fn a_chooser_is_refused_an_action_the_environment_does_not_have()
-> Result<(), Box<dyn std::error::Error>> {
    let mut env = GridWorld::new(2, 2)?;
    let mut rng = StdRng::seed_from_u64(0);
    let e = qlearn::rollout(&mut env, 10, &mut rng, |_, _| Ok(ActionId::new(4))).unwrap_err();
    assert!(
        matches!(
            e,
            qlearn::Error::ActionOutOfRange {
                action: 4,
                n_actions: 4
            }
        ),
        "{e:?}"
    );
    let e = qlearn::rollout(&mut env, 0, &mut rng, |_, _| Ok(ActionId::new(0))).unwrap_err();
    assert!(matches!(e, qlearn::Error::InvalidParameter(p) if p.name == "max_steps"));
    assert_eq!(env.n_actions(), 4);
    Ok(())
}
