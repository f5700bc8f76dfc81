//! Beyond the NXT study (issue 21): Touzet's goal-directed agent, without a reward, and Smith's
//! continuous action map, in the study's NXT world, scored by the study's total reward (which
//! the goal-directed agent never sees).

use crate::nxt_exp::{NxtRun, NxtSettings};
use qlearn::{ActionMapAgent, Adaptive, EpsilonProportional, QTable};
use rand::SeedableRng;
use robot_model::{MotorCommand, MotorEncoding, NxtObservation, NxtWorld};
use som_core::{Gaussian, Lattice, Som, Touzet};
use somrl_traits::{AnySchedule, Environment, InverseTime, QuantizerExt};
use vsam::GoalDirected;

/// The goal of the goal-directed agent, in the study's scaled (b) input [sonar, left bumper,
/// right bumper]: far from obstacles (the sonar at its 255 cm, 100%), no bumper pressed.
pub const FAR_AND_FREE: [f64; 3] = [100.0, 0.0, 0.0];

/// The goal of the goal-directed agent and the input it is stated in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Goal {
    /// [`FAR_AND_FREE`] in the (b) input: the goal.
    FarAndFree,
    /// [`FAR_FREE_FORWARD`] in the (a) input with the motor speeds' magnitudes: the goal also
    /// asks for both motors at full speed (the study's reward pays 1.0 only going forward).
    FarFreeForward,
}

/// [`FAR_AND_FREE`] with both motors at full speed, in the (a) input [sonar, left bumper, right
/// bumper, |left motor|, |right motor|] (magnitude encoding: 900 deg/s is 50).
pub const FAR_FREE_FORWARD: [f64; 5] = [100.0, 0.0, 0.0, 50.0, 50.0];

impl Goal {
    /// The row's name in the tables.
    pub fn name(self) -> &'static str {
        match self {
            Goal::FarAndFree => "goal far + free",
            Goal::FarFreeForward => "goal far + free + forward",
        }
    }

    fn input(self) -> &'static [f64] {
        match self {
            Goal::FarAndFree => &FAR_AND_FREE,
            Goal::FarFreeForward => &FAR_FREE_FORWARD,
        }
    }

    fn encode(self, o: &NxtObservation) -> Vec<f64> {
        match self {
            Goal::FarAndFree => o.scaled(false),
            Goal::FarFreeForward => o.scaled_as(true, MotorEncoding::Magnitude),
        }
    }
}

/// The first map of the goal-directed agent: one of the study's two SOM rules, over the (b)
/// input, 36 units starting at 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SituationMap {
    /// QSOMb's map: Smith's Gaussian neighbourhood, lr = 1/(1 + t/100), radius 3 lr.
    Smith,
    /// QTb's map: Touzet's winner 0.9, Manhattan neighbours 0.4.
    Touzet,
}

impl SituationMap {
    /// The row's name in the tables.
    pub fn name(self) -> &'static str {
        match self {
            SituationMap::Smith => "Goal-directed (Smith SOM)",
            SituationMap::Touzet => "Goal-directed (Touzet SOM)",
        }
    }

    fn som(self, dim: usize) -> Result<Som<f64>, Box<dyn std::error::Error>> {
        let neighborhood: som_core::AnyNeighborhood = match self {
            SituationMap::Touzet => Touzet::default().into(),
            SituationMap::Smith => {
                let lr: AnySchedule = InverseTime::new(1.0, 100.0)?.into();
                Gaussian::new(lr.clone(), lr.scaled(3.0)?).into()
            }
        };
        Ok(Som::<f64>::new(
            Lattice::rectangular(6, 6)?,
            dim,
            neighborhood,
        )?)
    }
}

/// One run of Touzet's goal-directed agent (goal `goal`, the defaults of
/// [`vsam::GoalDirectedBuilder`]: epsilon 0.25/(1 + t/100) as the study's lr/4, untried actions
/// first, one-step lookahead) for `iterations` iterations of the study's world from `seed`.
/// The world's reward is summed for the score; the agent sees only the inputs.
pub fn run_goal_directed(
    settings: &NxtSettings,
    map: SituationMap,
    goal: Goal,
    iterations: u64,
    seed: u64,
) -> Result<NxtRun, Box<dyn std::error::Error>> {
    let mut world = NxtWorld::new(settings.config(iterations)?)?;
    let dim = goal.input().len();
    let mut agent =
        GoalDirected::builder(goal.input().to_vec(), world.n_actions()).build(map.som(dim)?)?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut obs: NxtObservation = world.reset(&mut rng)?;
    let (mut rewards, mut sonar) = (Vec::new(), Vec::new());
    for _ in 0..iterations {
        let action = agent.step(&goal.encode(&obs), &mut rng)?;
        let step = world.step(action, &mut rng)?;
        rewards.push(step.reward);
        sonar.push(step.observation.sonar);
        obs = step.observation;
        if step.terminated || step.truncated {
            break;
        }
    }
    let codebook = agent
        .situations()
        .weights_flat()
        .chunks(dim)
        .map(<[f64]>::to_vec)
        .collect();
    Ok(NxtRun {
        total: rewards.iter().sum(),
        rewards,
        codebook: Some(codebook),
        sonar,
    })
}

/// The action map of Smith's agent: a SOM over motor commands [left, right] in [-1, 1]^2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ActionMapInit {
    /// Three units (a 1 x 3 lattice) starting at the study's three commands (forward; left
    /// backward; right backward), free to move in the continuous space.
    Three,
    /// Nine units (3 x 3) starting at every command of {-1, 0, 1}^2.
    Nine,
}

impl ActionMapInit {
    /// The row's name in the tables.
    pub fn name(self) -> &'static str {
        match self {
            ActionMapInit::Three => "Smith actions (3 units)",
            ActionMapInit::Nine => "Smith actions (9 units)",
        }
    }

    fn som(self, lr: &AnySchedule, radius: f64) -> Result<Som<f64>, Box<dyn std::error::Error>> {
        let (lattice, weights): (Lattice, Vec<f64>) = match self {
            ActionMapInit::Three => (
                Lattice::rectangular(1, 3)?,
                vec![1.0, 1.0, -1.0, 0.0, 0.0, -1.0],
            ),
            ActionMapInit::Nine => (
                Lattice::rectangular(3, 3)?,
                [-1.0, 0.0, 1.0]
                    .iter()
                    .flat_map(|&l| [-1.0, 0.0, 1.0].map(|r| [l, r]))
                    .flatten()
                    .collect(),
            ),
        };
        let rule = Gaussian::new(lr.clone(), lr.clone().scaled(radius)?);
        Ok(Som::with_weights(lattice, 2, rule.into(), &weights)?)
    }
}

/// A run of Smith's agent: the run, and how fast it drove.
#[derive(Debug, Clone)]
pub struct ContinuousRun {
    /// The run (the codebook is the action map's, [left, right] per unit).
    pub run: NxtRun,
    /// The mean over the iterations of (left + right) / 2, the commands in [-1, 1].
    pub mean_forward: f64,
    /// The fraction of iterations with both motors forward (the reward's 1.0 needs it).
    pub both_forward: f64,
}

/// One run of Smith's agent with continuous motor commands ([`NxtWorld::step_command`]):
/// QSOMb's input map (Smith's Gaussian SOM, 36 units at 0, the (b) input) and its Q-learning
/// parameters (lr = 1/(1 + t/100) for Q and both maps, radius 3 lr, epsilon lr/4 with the
/// reward-proportional choice, gamma 0.5, Q at 0.5), an action map of `init` whose Gaussian
/// neighbourhood has the radius `radius` lr (the study's input maps: 3 lr), and the
/// perturbation's half-width 0.5/(1 + t/100) (the default of [`qlearn::ActionMapAgentBuilder`]).
pub fn run_continuous(
    settings: &NxtSettings,
    init: ActionMapInit,
    radius: f64,
    iterations: u64,
    seed: u64,
) -> Result<ContinuousRun, Box<dyn std::error::Error>> {
    let mut world = NxtWorld::new(settings.config(iterations)?)?;
    let lr: AnySchedule = InverseTime::new(1.0, 100.0)?.into();
    let states = SituationMap::Smith
        .som(3)?
        .map_input(|o: &NxtObservation| o.scaled(false));
    let actions = init.som(&lr, radius)?;
    let n_units = actions.n_units();
    let mut agent = ActionMapAgent::builder()
        .encoder(Adaptive(states))
        .action_map(actions)
        .policy(EpsilonProportional::new(lr.clone().scaled(0.25)?)?)
        .table(QTable::new(36, n_units, 0.5)?)
        .step_size(lr)
        .gamma(0.5)
        .build()?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let obs = world.reset(&mut rng)?;
    let mut cmd = agent.start(&obs, &mut rng)?.to_vec();
    let (mut rewards, mut sonar) = (Vec::new(), Vec::new());
    let (mut forward, mut both) = (0.0, 0usize);
    for _ in 0..iterations {
        let step = world.step_command(MotorCommand::new(cmd[0], cmd[1])?, &mut rng)?;
        forward += (cmd[0] + cmd[1]) / 2.0;
        both += usize::from(cmd[0] > 0.0 && cmd[1] > 0.0);
        rewards.push(step.reward);
        sonar.push(step.observation.sonar);
        match agent.step(step.reward, &step.observation, step.terminated, &mut rng)? {
            Some(next) if !step.truncated => cmd = next.to_vec(),
            _ => break,
        }
    }
    let n = rewards.len().max(1) as f64;
    let codebook = agent
        .action_map()
        .weights_flat()
        .chunks(2)
        .map(<[f64]>::to_vec)
        .collect();
    Ok(ContinuousRun {
        run: NxtRun {
            total: rewards.iter().sum(),
            rewards,
            codebook: Some(codebook),
            sonar,
        },
        mean_forward: forward / n,
        both_forward: both as f64 / n,
    })
}

/// The largest Euclidean distance between two units of a codebook (0 for fewer than two):
/// how far Smith's action units stayed apart.
pub fn spread(codebook: &[Vec<f64>]) -> f64 {
    let mut best: f64 = 0.0;
    for (i, a) in codebook.iter().enumerate() {
        for b in &codebook[i + 1..] {
            let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
            best = best.max(d.sqrt());
        }
    }
    best
}

/// `runs` runs of `f` from seeds `seed`, `seed + 1`, ..., calling `tick` after each.
pub fn runs_of(
    runs: usize,
    seed: u64,
    mut tick: impl FnMut(),
    mut f: impl FnMut(u64) -> Result<NxtRun, Box<dyn std::error::Error>>,
) -> Result<Vec<NxtRun>, Box<dyn std::error::Error>> {
    (0..runs as u64)
        .map(|i| {
            let r = f(seed.wrapping_add(i));
            tick();
            r
        })
        .collect()
}

/// A results table in the study's form (mean, its 95% interval, sd, median, min, max, mean per
/// iteration) for named rows of runs.
pub fn table(rows: &[(String, Vec<NxtRun>)], iterations: u64) -> String {
    let mut out = String::from(
        "| | mean | 95% CI of mean | sd | median | min | max | mean/iter. | runs |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for (name, rs) in rows {
        let r = crate::nxt_exp::NxtRow::of(rs, iterations);
        let t = r.totals;
        out.push_str(&format!(
            "| {name} | {:.2} | {:.2} - {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {} |\n",
            t.mean,
            t.mean - t.ci95,
            t.mean + t.ci95,
            t.sd,
            t.median,
            t.min,
            t.max,
            r.mean_per_iter,
            t.n
        ));
    }
    out
}

/// The agents' study: the six controllers, the goal-directed agent (two situation maps, two
/// goals) and Smith's action map (two initial maps, two radii), `runs` runs each on seeds from
/// `c.seed`, `iterations` iterations; prints the tables, writes the figures under `c.out_dir`,
/// and returns the numbers as JSON. Run by `nxt_agents` and by `reproduce --open-questions`.
///
/// # Errors
///
/// A run's error, or a figure that cannot be written.
pub fn study(
    c: &crate::cli::Common,
    runs: usize,
    iterations: u64,
) -> Result<serde_json::Value, Box<dyn std::error::Error>> {
    use crate::{figures, nxt_exp, plot};
    let start = std::time::Instant::now();
    let settings = NxtSettings::paper();
    let goals = [
        (SituationMap::Smith, Goal::FarAndFree),
        (SituationMap::Touzet, Goal::FarAndFree),
        (SituationMap::Smith, Goal::FarFreeForward),
        (SituationMap::Touzet, Goal::FarFreeForward),
    ];
    let inits = [
        (ActionMapInit::Three, 3.0),
        (ActionMapInit::Three, 0.5),
        (ActionMapInit::Nine, 3.0),
        (ActionMapInit::Nine, 0.5),
    ];
    let bar = c.progress(
        (runs * (6 + goals.len() + inits.len())) as u64,
        "NXT agents",
    );
    let six = nxt_exp::run_all_with(&settings, runs, iterations, c.seed, || bar.inc(1))?;
    let mut rows: Vec<(String, Vec<nxt_exp::NxtRun>)> = six
        .into_iter()
        .map(|(k, rs)| (k.name().to_string(), rs))
        .collect();
    for (map, goal) in goals {
        let rs = runs_of(
            runs,
            c.seed,
            || bar.inc(1),
            |seed| run_goal_directed(&settings, map, goal, iterations, seed),
        )?;
        rows.push((format!("{}, {}", map.name(), goal.name()), rs));
    }
    let mut speeds = Vec::new();
    for (init, radius) in inits {
        let name = format!("{}, radius {radius} lr", init.name());
        let rs = (0..runs as u64)
            .map(|i| {
                let r = run_continuous(&settings, init, radius, iterations, c.seed.wrapping_add(i));
                bar.inc(1);
                r
            })
            .collect::<Result<Vec<_>, _>>()?;
        let n = rs.len() as f64;
        speeds.push((
            name.clone(),
            rs.iter().map(|r| r.mean_forward).sum::<f64>() / n,
            rs.iter().map(|r| r.both_forward).sum::<f64>() / n,
            rs.iter()
                .map(|r| r.run.codebook.as_deref().map_or(0.0, spread))
                .sum::<f64>()
                / n,
        ));
        rows.push((name, rs.into_iter().map(|r| r.run).collect()));
    }
    bar.finish_and_clear();
    println!(
        "NXT world, {runs} runs per controller, {iterations} iterations, seeds {}..{}; {} ({:.1} s)\n",
        c.seed,
        c.seed.wrapping_add(runs as u64 - 1),
        nxt_exp::settings_line(&settings),
        start.elapsed().as_secs_f64()
    );
    println!("{}", table(&rows, iterations));
    let totals = |name: &str| -> Vec<f64> {
        rows.iter()
            .find(|(n, _)| n == name)
            .map(|(_, rs)| rs.iter().map(|r| r.total).collect())
            .unwrap_or_default()
    };
    let mut welch = Vec::new();
    for (a, b) in goals
        .iter()
        .flat_map(|(m, g)| {
            let name = format!("{}, {}", m.name(), g.name());
            let same_map = match m {
                SituationMap::Smith => "QSOMb",
                SituationMap::Touzet => "QTb",
            };
            [(name.clone(), same_map), (name, "Qa")]
        })
        .chain(speeds.iter().map(|(n, ..)| (n.clone(), "QSOMb")))
    {
        let a = a.as_str();
        if let Some(w) = crate::stats::welch(&totals(a), &totals(b)) {
            println!(
                "{a} against {b}, Welch's t-test: t = {:.2}, df = {:.1}, p = {:.4}",
                w.t, w.df, w.p
            );
            welch.push(serde_json::json!({"a": a, "b": b, "t": w.t, "df": w.df, "p": w.p}));
        }
    }
    // What the rewards say about the behaviour: 1.0 only driving forward with the sonar beyond
    // 20 cm, 0.5 only otherwise (turning, backing) beyond 20 cm, 0 only on a bump.
    println!(
        "\niterations by reward (fractions of all iterations of all runs):\n\n| | 1.0 (forward, clear) | 0.5 (not forward, clear) | 0 (bumper pressed) | other (within 20 cm) |\n|---|---|---|---|---|"
    );
    let mut by_reward = Vec::new();
    for (name, rs) in &rows {
        let all: Vec<f64> = rs.iter().flat_map(|r| r.rewards.iter().copied()).collect();
        let n = all.len().max(1) as f64;
        let frac = |v: f64| all.iter().filter(|&&r| r == v).count() as f64 / n;
        let (one, half, zero) = (frac(1.0), frac(0.5), frac(0.0));
        println!(
            "| {name} | {one:.3} | {half:.3} | {zero:.3} | {:.3} |",
            1.0 - one - half - zero
        );
        by_reward.push(serde_json::json!({"name": name, "one": one, "half": half, "zero": zero}));
    }
    println!("\nSmith's agents' commands (means over the runs of the per-run means):\n");
    println!(
        "| | mean (left + right) / 2, of full speed | iterations with both motors forward | final action units' spread |\n|---|---|---|---|"
    );
    for (name, fwd, both, spread) in &speeds {
        println!("| {name} | {fwd:.3} | {both:.3} | {spread:.3} |");
    }
    let dir = c.out_dir("nxt_agents")?;
    let curves = |pick: &dyn Fn(&str) -> bool| -> Vec<plot::Series<'_>> {
        rows.iter()
            .filter(|(n, _)| pick(n))
            .map(|(n, rs)| figures::reward_curve(n, rs))
            .collect()
    };
    let mut files = Vec::new();
    for (file, pick) in [
        (
            "nxt_goal_directed_curves.png",
            &(|n: &str| n == "QSOMb" || n == "QTb" || n.starts_with("Goal-directed"))
                as &dyn Fn(&str) -> bool,
        ),
        (
            "nxt_action_map_curves.png",
            &(|n: &str| n == "QSOMb" || n.starts_with("Smith")) as &dyn Fn(&str) -> bool,
        ),
    ] {
        let p = dir.join(file);
        plot::line_chart(
            &p,
            "Reward per iteration (mean and one s.d. over runs, 25-iteration window)",
            "iteration",
            "reward per iteration",
            &curves(pick),
        )?;
        files.push(p);
    }
    println!("\nfigures:");
    for f in &files {
        println!("  {}", f.display());
    }
    let json: serde_json::Map<String, serde_json::Value> = rows
        .iter()
        .map(|(name, rs)| {
            let totals: Vec<f64> = rs.iter().map(|r| r.total).collect();
            (
                name.clone(),
                serde_json::json!({
                    "summary": nxt_exp::NxtRow::of(rs, iterations),
                    "totals": totals,
                }),
            )
        })
        .collect();
    Ok(serde_json::json!({
        "runs": runs, "iterations": iterations, "seed": c.seed,
        "settings": settings, "rows": json, "welch": welch, "figures": files, "by_reward": by_reward,
        "smith_commands": speeds.iter().map(|(n, f, b, sp)| serde_json::json!({"name": n, "mean_forward": f, "both_forward": b, "action_spread": sp})).collect::<Vec<_>>(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_goal_directed_run_is_deterministic_and_scored_within_the_rewards_bounds() {
        let s = NxtSettings::paper();
        let a = run_goal_directed(&s, SituationMap::Smith, Goal::FarAndFree, 150, 4).unwrap();
        let b = run_goal_directed(&s, SituationMap::Smith, Goal::FarAndFree, 150, 4).unwrap();
        assert_eq!(a.rewards, b.rewards);
        assert_eq!(a.rewards.len(), 150);
        assert!((0.0..=150.0).contains(&a.total));
        let t = run_goal_directed(&s, SituationMap::Touzet, Goal::FarFreeForward, 150, 4).unwrap();
        assert_eq!(t.rewards.len(), 150);
    }

    #[test]
    fn spread_is_the_largest_distance_between_units() {
        assert_eq!(spread(&[]), 0.0);
        assert_eq!(spread(&[vec![1.0, 1.0]]), 0.0);
        let cb = [vec![0.0, 0.0], vec![3.0, 4.0], vec![1.0, 0.0]];
        assert_eq!(spread(&cb), 5.0);
    }

    #[test]
    fn a_continuous_run_is_deterministic_and_its_commands_within_bounds() {
        let s = NxtSettings::paper();
        for init in [ActionMapInit::Three, ActionMapInit::Nine] {
            let a = run_continuous(&s, init, 3.0, 150, 2).unwrap();
            let b = run_continuous(&s, init, 3.0, 150, 2).unwrap();
            assert_eq!(a.run.rewards, b.run.rewards);
            assert_eq!(a.run.rewards.len(), 150);
            assert!((-1.0..=1.0).contains(&a.mean_forward));
            let cb = a.run.codebook.unwrap();
            assert!(cb.iter().flatten().all(|w| (-1.0..=1.0).contains(w)));
        }
    }
}
