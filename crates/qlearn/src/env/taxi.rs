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
/// where it is registered as `Taxi-v4`): its default form ([`Taxi::new`]) and the rainy one
/// ([`Taxi::rainy`]). Gymnasium's fickle passenger (a destination changed during the ride,
/// outside the table `P`) is not offered.
///
/// The same as Gymnasium's, entry for entry (the test `gymnasium_worlds` compares the whole
/// model and the start distribution, dry and rainy, with Gymnasium's `env.unwrapped.P` and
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
        Self::with_rain(None)
    }

    /// Gymnasium's rainy taxi (`is_rainy=True`, `rainy_probability`; Gymnasium's default 0.8):
    /// a move that is possible goes the intended way with probability `rainy_probability`, and
    /// to the cell on its left or on its right (relative to the heading) with half the rest
    /// each, walls and edges stopping a sideways move east or west as Gymnasium's
    /// `_calc_new_position` does; a move into a wall or an edge stays, in three entries of those
    /// probabilities; every move gives -1. Pick-up and drop-off are as in [`Taxi::new`].
    ///
    /// ```
    /// use qlearn::{Taxi, TaxiState};
    /// use somrl_traits::ActionId;
    /// let taxi = Taxi::rainy(0.8)?;
    /// let s = Taxi::encode(TaxiState { taxi_row: 2, taxi_col: 2, passenger: 0, destination: 1 })?;
    /// let south = taxi.model().outcomes(s, ActionId::new(0))?;
    /// assert_eq!(south.iter().map(|o| o.probability).collect::<Vec<_>>(), [0.8, 0.09999999999999998, 0.09999999999999998]);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a probability outside [0, 1].
    pub fn rainy(rainy_probability: f64) -> Result<Self> {
        Ok(Self::with_rain(Some(param::probability(
            "rainy_probability",
            rainy_probability,
        )?)))
    }

    fn with_rain(rain: Option<f64>) -> Self {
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
                pairs.push(match rain {
                    Some(p) if a < 4 => rainy_moves(x, a, p),
                    _ => vec![transition(x, a)],
                });
            }
        }
        let n_start = start.iter().sum::<f64>();
        for p in &mut start {
            *p /= n_start;
        }
        // Every pair's probabilities sum to 1 (p + 2 (1 - p) / 2), no state is absorbing, and
        // the start distribution is uniform: a valid model (the tests check it through the
        // builder).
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

/// The outcomes of move `a` (0-3) in state `x` in the rain with `p` the intended way:
/// Gymnasium's `_build_rainy_transitions`, in its order (intended, left, right).
fn rainy_moves(x: TaxiState, a: usize, p: f64) -> Vec<Outcome> {
    // (intended, left, right) of each heading, as (row, col) offsets.
    const MOVES: [[(isize, isize); 3]; 4] = [
        [(1, 0), (0, 1), (0, -1)],  // south: left is east
        [(-1, 0), (0, -1), (0, 1)], // north: left is west
        [(0, 1), (-1, 0), (1, 0)],  // east: left is north
        [(0, -1), (1, 0), (-1, 0)], // west: left is south
    ];
    let (row, col) = (x.taxi_row, x.taxi_col);
    let clamp = |(dr, dc): (isize, isize)| {
        (
            row.saturating_add_signed(dr).min(4),
            col.saturating_add_signed(dc).min(4),
        )
    };
    // Gymnasium's `_calc_new_position`: a sideways move east or west is stopped by the map's
    // character beside the cell it would reach.
    let sideways = |m: (isize, isize)| {
        let (r, c) = clamp(m);
        let blocked =
            (m.1 == 1 && MAP[1 + r][2 * c] != b':') || (m.1 == -1 && MAP[1 + r][2 * c + 2] != b':');
        if blocked { (row, col) } else { (r, c) }
    };
    let possible = match a {
        0 => row < 4,
        1 => row > 0,
        2 => MAP[1 + row][2 * col + 2] == b':',
        _ => MAP[1 + row][2 * col] == b':',
    };
    let [intended, left, right] = if possible {
        [
            clamp(MOVES[a][0]),
            sideways(MOVES[a][1]),
            sideways(MOVES[a][2]),
        ]
    } else {
        [(row, col); 3]
    };
    let lateral = (1.0 - p) / 2.0;
    [(intended, p), (left, lateral), (right, lateral)]
        .into_iter()
        .map(|((r, c), q)| {
            let next = TaxiState {
                taxi_row: r,
                taxi_col: c,
                ..x
            };
            Outcome::new(StateId::new(encoded(next)), q, -1.0, false)
        })
        .collect()
}

/// The one outcome of action `a` in state `x` (without rain).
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
