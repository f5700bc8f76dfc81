use crate::FiniteMdp;
use crate::error::{Error, Result};
use somrl_traits::{Outcome, StateId, param};

/// Gymnasium's map: `|` is a wall between two cells, `:` none.
const MAP: [&[u8; 11]; 7] = [
    b"+---------+",
    b"|R: | : :G|",
    b"| : | : : |",
    b"| : : : : |",
    b"| | : | : |",
    b"|Y| : |B: |",
    b"+---------+",
];

/// The parts of a [`Taxi`] state, as Gymnasium's `decode` gives them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaxiState {
    /// The taxi's row, 0 (top) to 4.
    pub taxi_row: usize,
    /// The taxi's column, 0 (left) to 4.
    pub taxi_col: usize,
    /// The passenger: 0-3 waiting at [`Taxi::LOCATIONS`]`[i]`, 4 in the taxi.
    pub passenger: usize,
    /// The destination, 0-3, one of [`Taxi::LOCATIONS`].
    pub destination: usize,
}

/// Gymnasium's Taxi (`TaxiEnv`, Dietterich's taxi problem; checked against Gymnasium 1.4.0,
/// where it is registered as `Taxi-v4`), its default form (not rainy, no fickle passenger).
///
/// The same as Gymnasium's, entry for entry (the test `gymnasium_worlds` compares the whole
/// model and the start distribution with Gymnasium's `env.unwrapped.P` and
/// `initial_state_distrib`, dumped by `benches/compare/gymnasium_reference.py`):
///
/// - 500 states `((taxi_row * 5 + taxi_col) * 5 + passenger) * 4 + destination`
///   ([`Taxi::encode`]); the locations R (0, 0), G (0, 4), Y (4, 0), B (4, 3);
/// - actions 0 south, 1 north, 2 east, 3 west (walls and edges stop the taxi), 4 pick up,
///   5 drop off; every step -1, except an illegal pick-up or drop-off, -10, and the drop-off at
///   the destination, +20, which terminates; a drop-off with the passenger aboard at another of
///   the four locations leaves them there (-1);
/// - the start uniform over the 300 states with the passenger waiting at a location other than
///   the destination.
///
/// Gymnasium's registration adds a time limit of 200 steps: wrap the taxi in
/// [`TimeLimit`](crate::TimeLimit) for the same episodes.
///
/// ```
/// use qlearn::{Taxi, TaxiState};
/// use somrl_traits::{ActionId, Environment};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// let mut taxi = Taxi::new();
/// let mut rng = StdRng::seed_from_u64(2);
/// let s = taxi.reset(&mut rng)?;
/// let TaxiState { passenger, destination, .. } = Taxi::decode(s)?;
/// assert!(passenger < 4 && passenger != destination);
/// assert_eq!(taxi.step(ActionId::new(5), &mut rng)?.reward, -10.0); // nobody aboard
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Taxi {
    mdp: FiniteMdp,
}

impl Default for Taxi {
    fn default() -> Self {
        Self::new()
    }
}

impl Taxi {
    /// The four locations (row, col): R, G, Y, B.
    pub const LOCATIONS: [(usize, usize); 4] = [(0, 0), (0, 4), (4, 0), (4, 3)];

    /// The number of states.
    pub const N_STATES: usize = 500;

    /// Gymnasium's taxi.
    ///
    /// ```
    /// assert_eq!(qlearn::Taxi::new().model().n_states(), 500);
    /// ```
    pub fn new() -> Self {
        let mut pairs = Vec::with_capacity(Self::N_STATES * 6);
        let mut start = vec![0.0; Self::N_STATES];
        // Gymnasium's loop order (row, col, passenger, destination) is the encoding's, so the
        // pairs come out in state order.
        for (s, p) in start.iter_mut().enumerate() {
            let x = decoded(s);
            if x.passenger < 4 && x.passenger != x.destination {
                *p = 1.0;
            }
            for a in 0..6 {
                pairs.push(vec![transition(x, a)]);
            }
        }
        let n_start = start.iter().sum::<f64>();
        for p in &mut start {
            *p /= n_start;
        }
        // Every pair has one outcome of probability 1, no state is absorbing, and the start
        // distribution is uniform: a valid model (the tests check it through the builder).
        Self {
            mdp: FiniteMdp::from_valid_parts(Self::N_STATES, 6, pairs, start),
        }
    }

    /// The state of taxi position `(row, col)`, passenger `passenger` (0-3 at a location, 4 in
    /// the taxi) and destination `destination` (0-3).
    ///
    /// ```
    /// use qlearn::{Taxi, TaxiState};
    /// let x = TaxiState { taxi_row: 3, taxi_col: 1, passenger: 2, destination: 0 };
    /// assert_eq!(Taxi::encode(x)?.index(), 328);
    /// assert_eq!(Taxi::decode(Taxi::encode(x)?)?, x);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a part out of its range.
    pub fn encode(x: TaxiState) -> Result<StateId> {
        for (name, value, n, expected) in [
            ("taxi_row", x.taxi_row, 5, "a row 0 to 4"),
            ("taxi_col", x.taxi_col, 5, "a column 0 to 4"),
            (
                "passenger",
                x.passenger,
                5,
                "0 to 3 (a location) or 4 (in the taxi)",
            ),
            ("destination", x.destination, 4, "a location 0 to 3"),
        ] {
            param::check(name, value as f64, value < n, expected)?;
        }
        Ok(StateId::new(encoded(x)))
    }

    /// The parts of state `s`.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] for a state beyond 500.
    pub fn decode(s: StateId) -> Result<TaxiState> {
        if s.index() < Self::N_STATES {
            Ok(decoded(s.index()))
        } else {
            Err(Error::StateOutOfRange {
                state: s.index(),
                n_states: Self::N_STATES,
            })
        }
    }

    /// The model (Gymnasium's `P` and `initial_state_distrib`), for planning and for
    /// comparison.
    pub fn model(&self) -> &FiniteMdp {
        &self.mdp
    }

    /// The model, owned.
    pub fn into_model(self) -> FiniteMdp {
        self.mdp
    }
}

fn encoded(x: TaxiState) -> usize {
    ((x.taxi_row * 5 + x.taxi_col) * 5 + x.passenger) * 4 + x.destination
}

fn decoded(s: usize) -> TaxiState {
    TaxiState {
        taxi_row: s / 100,
        taxi_col: s / 20 % 5,
        passenger: s / 4 % 5,
        destination: s % 4,
    }
}

/// The one outcome of action `a` in state `x`.
fn transition(x: TaxiState, a: usize) -> Outcome {
    let (row, col) = (x.taxi_row, x.taxi_col);
    let mut next = x;
    let (mut reward, mut terminal) = (-1.0, false);
    // The map's character right of cell (row, col) is at 2 * col + 2, left of it at 2 * col.
    let open = |i: usize| MAP[1 + row][i] == b':';
    match a {
        0 => next.taxi_row = (row + 1).min(4),
        1 => next.taxi_row = row.saturating_sub(1),
        2 if open(2 * col + 2) => next.taxi_col = (col + 1).min(4),
        3 if open(2 * col) => next.taxi_col = col.saturating_sub(1),
        4 => {
            if x.passenger < 4 && Taxi::LOCATIONS[x.passenger] == (row, col) {
                next.passenger = 4;
            } else {
                reward = -10.0;
            }
        }
        5 => {
            let at = Taxi::LOCATIONS.iter().position(|l| *l == (row, col));
            match at {
                Some(i) if x.passenger == 4 && i == x.destination => {
                    next.passenger = i;
                    (reward, terminal) = (20.0, true);
                }
                Some(i) if x.passenger == 4 => next.passenger = i,
                _ => reward = -10.0,
            }
        }
        _ => {} // east or west into a wall
    }
    Outcome::new(StateId::new(encoded(next)), 1.0, reward, terminal)
}

crate::env::finite_mdp::environment_through_model!(Taxi);
