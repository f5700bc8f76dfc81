//! rurel 0.6 on the comparison's tabular workload: Q-learning on a 10 x 10 gridworld, uniformly
//! random exploration (rurel's `RandomExploration`), alpha 0.1, gamma 0.99, -1 per step, the goal
//! in the far corner sends the agent back to the start. Prints the updates per second of each
//! repetition, as JSON.
//!
//! `cargo run --release -- UPDATES REPETITIONS`

use rurel::mdp::{Agent, State};
use rurel::strategy::explore::RandomExploration;
use rurel::strategy::learn::QLearning;
use rurel::strategy::terminate::FixedIterations;
use rurel::AgentTrainer;
use std::time::Instant;

const SIZE: i32 = 10;

#[derive(PartialEq, Eq, Hash, Clone)]
struct Cell {
    x: i32,
    y: i32,
}

#[derive(PartialEq, Eq, Hash, Clone)]
struct Move {
    dx: i32,
    dy: i32,
}

impl State for Cell {
    type A = Move;
    fn reward(&self) -> f64 {
        if self.x == SIZE - 1 && self.y == SIZE - 1 {
            0.0
        } else {
            -1.0
        }
    }
    fn actions(&self) -> Vec<Move> {
        vec![
            Move { dx: 0, dy: -1 },
            Move { dx: 1, dy: 0 },
            Move { dx: 0, dy: 1 },
            Move { dx: -1, dy: 0 },
        ]
    }
}

struct Walker {
    state: Cell,
}

impl Agent<Cell> for Walker {
    fn current_state(&self) -> &Cell {
        &self.state
    }
    fn take_action(&mut self, m: &Move) {
        if self.state.x == SIZE - 1 && self.state.y == SIZE - 1 {
            self.state = Cell { x: 0, y: 0 };
            return;
        }
        self.state = Cell {
            x: (self.state.x + m.dx).clamp(0, SIZE - 1),
            y: (self.state.y + m.dy).clamp(0, SIZE - 1),
        };
    }
}

fn main() {
    let args: Vec<u64> = std::env::args().skip(1).map(|a| a.parse().expect("a number")).collect();
    let (updates, reps) = (args.first().copied().unwrap_or(2_000_000), args.get(1).copied().unwrap_or(5));
    let mut per_s = Vec::new();
    for _ in 0..reps {
        let mut trainer = AgentTrainer::new();
        let mut agent = Walker { state: Cell { x: 0, y: 0 } };
        let start = Instant::now();
        trainer.train(
            &mut agent,
            &QLearning::new(0.1, 0.99, 0.0),
            &mut FixedIterations::new(updates as u32),
            &RandomExploration::new(),
        );
        per_s.push(updates as f64 / start.elapsed().as_secs_f64());
        assert!(trainer.expected_value(&Cell { x: 0, y: 0 }, &Move { dx: 1, dy: 0 }).is_some());
    }
    let mut sorted = per_s.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    println!("{{\"per_s\": {median}, \"runs\": {per_s:?}}}");
}
