//! The public types can be sent to and shared between threads: a test, so that a field added
//! later (an `Rc`, a `Cell`, a boxed trait object without `Send`) cannot take that away silently.

use qlearn::{
    Adaptive, Agent, AgentBuilder, Bins, Chain, DoubleQLearning, Episode, EpsilonGreedy,
    EpsilonProportional, Error, ExpectedSarsa, Fixed, Greedy, GridWorld, Product, QLearning,
    QTable, QTableBuilder, Sarsa, Softmax, StepSize, Tabular, Trainer, TrainingReport,
};

fn send_sync<T: Send + Sync>() {}

#[test]
fn the_public_types_are_send_and_sync() {
    send_sync::<QTable>();
    send_sync::<QTableBuilder>();
    send_sync::<Agent<Fixed<Tabular>, EpsilonGreedy>>();
    send_sync::<Agent<Fixed<Bins>, Softmax, Sarsa>>();
    send_sync::<Agent<Fixed<Product>, EpsilonProportional, ExpectedSarsa>>();
    send_sync::<Agent<Fixed<Tabular>, Greedy, DoubleQLearning>>();
    send_sync::<Agent<Adaptive<Tabular>, EpsilonGreedy, QLearning>>();
    send_sync::<AgentBuilder>();
    send_sync::<StepSize>();
    send_sync::<Trainer>();
    send_sync::<TrainingReport>();
    send_sync::<Episode>();
    send_sync::<GridWorld>();
    send_sync::<Chain>();
    send_sync::<qlearn::EpsilonGreedyRandomTies>();
    send_sync::<Error>();
}
