use crate::FiniteMdp;
use crate::error::{Error, Result};
use rand::{Rng, RngExt};
use somrl_traits::{InvalidParameter, Outcome, StateId, param};

/// Gymnasium's 4 x 4 map (`map_name="4x4"`).
const FOUR_BY_FOUR: [&str; 4] = ["SFFF", "FHFH", "FFFH", "HFFG"];

/// Gymnasium's 8 x 8 map (`map_name="8x8"`).
const EIGHT_BY_EIGHT: [&str; 8] = [
    "SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF", "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG",
];

/// Gymnasium's FrozenLake (`FrozenLakeEnv`, checked against Gymnasium 1.4.0): cross a frozen
/// lake from S to G without falling into a hole H.
///
/// The same as Gymnasium's, entry for entry (the test `gymnasium_worlds` compares the whole
/// model with Gymnasium's `env.unwrapped.P`, dumped by `benches/compare/gymnasium_reference.py`):
///
/// - state `row * ncol + col`, row 0 at the top; actions 0 left, 1 down, 2 right, 3 up; a move
///   off the map stays in place;
/// - slippery (the default): the intended direction with probability `success_rate` (default
///   1/3) and each perpendicular one with `(1 - success_rate) / 2` (0.33333333333333337 in
///   `f64`, as in Gymnasium), listed as Gymnasium lists them (`(a - 1) % 4`, `a`, `(a + 1) % 4`,
///   the same next state possibly twice); not slippery: the intended direction;
/// - reward `reward_schedule` (default (1, 0, 0): goal, hole, frozen or start) of the cell
///   entered; entering G or H terminates;
/// - in G and H every action stays there, with reward 0, terminated (Gymnasium's `P` holds these
///   entries; an episode runner stops before taking them);
/// - the episode starts on an S cell, uniformly over the S cells (one on the standard maps).
///
/// Gymnasium registers `FrozenLake-v1` with a time limit of 100 steps and `FrozenLake8x8-v1`
/// with 200: wrap the lake in [`TimeLimit`](crate::TimeLimit) for the same episodes.
///
/// ```
/// use qlearn::{FrozenLake, TimeLimit};
/// use somrl_traits::{ActionId, Environment, StateId};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// let mut lake = FrozenLake::four_by_four(false);
/// let mut rng = StdRng::seed_from_u64(0);
/// assert_eq!(lake.reset(&mut rng)?, StateId::new(0));
/// let (down, right) = (ActionId::new(1), ActionId::new(2));
/// let mut last = None;
/// for a in [down, down, right, right, down, right] {
///     last = Some(lake.step(a, &mut rng)?);
/// }
/// let last = last.unwrap();
/// assert_eq!((last.observation, last.reward, last.terminated), (StateId::new(15), 1.0, true));
///
/// // Gymnasium's FrozenLake-v1, with its time limit:
/// let v1 = TimeLimit::new(FrozenLake::four_by_four(true), 100)?;
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FrozenLake {
    map: Vec<String>,
    ncol: usize,
    mdp: FiniteMdp,
}

impl FrozenLake {
    /// Gymnasium's 4 x 4 lake (`FrozenLake-v1`), slippery or not, with its defaults otherwise.
    ///
    /// ```
    /// assert_eq!(qlearn::FrozenLake::four_by_four(true).map()[1], "FHFH");
    /// ```
    pub fn four_by_four(slippery: bool) -> Self {
        Self::standard(&FOUR_BY_FOUR, slippery)
    }

    /// Gymnasium's 8 x 8 lake (`FrozenLake8x8-v1`), slippery or not, with its defaults
    /// otherwise.
    ///
    /// ```
    /// assert_eq!(qlearn::FrozenLake::eight_by_eight(false).map()[7], "FFFHFFFG");
    /// ```
    pub fn eight_by_eight(slippery: bool) -> Self {
        Self::standard(&EIGHT_BY_EIGHT, slippery)
    }

    fn standard(map: &[&str], slippery: bool) -> Self {
        let map: Vec<String> = map.iter().map(|r| (*r).to_owned()).collect();
        let success = if slippery { Some(1.0 / 3.0) } else { None };
        // The standard maps and parameters make a valid model (the tests check it through the
        // builder's checks), so they skip them.
        Self::from_valid(map, success, [1.0, 0.0, 0.0])
    }

    /// A builder for a lake of another map or other parameters (Gymnasium's `desc`,
    /// `is_slippery`, `success_rate`, `reward_schedule`).
    ///
    /// ```
    /// use qlearn::FrozenLake;
    /// let lake = FrozenLake::builder().map(&["SH", "FG"]).success_rate(0.8).build()?;
    /// assert_eq!(lake.model().n_states(), 4);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn builder() -> FrozenLakeBuilder {
        FrozenLakeBuilder::default()
    }

    /// A random map of `size x size` cells with a path from S (top-left) to G (bottom-right),
    /// each other cell frozen with probability `p_frozen`, as Gymnasium's `generate_random_map`
    /// makes them: boards are drawn until one has a path, here at most `max_tries`. The draws
    /// are this crate's, not numpy's: the maps for a seed are not Gymnasium's maps for that seed.
    /// A try costs O(size^2).
    ///
    /// ```
    /// use qlearn::FrozenLake;
    /// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
    /// let map = FrozenLake::random_map(8, 0.8, 1000, &mut StdRng::seed_from_u64(1))?;
    /// assert_eq!((map.len(), &map[0][..1], &map[7][7..]), (8, "S", "G"));
    /// let lake = FrozenLake::builder().map(&map).build()?;
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a size below 2 or above 1024, a `p_frozen` outside (0, 1]
    /// or `max_tries` 0; [`Error::InvalidModel`] when no board of the tries had a path.
    pub fn random_map<R: Rng + ?Sized>(
        size: usize,
        p_frozen: f64,
        max_tries: u64,
        rng: &mut R,
    ) -> Result<Vec<String>> {
        param::check(
            "size",
            size as f64,
            (2..=1 << 10).contains(&size),
            "between 2 and 1024 cells a side",
        )?;
        param::check(
            "p_frozen",
            p_frozen,
            p_frozen > 0.0 && p_frozen <= 1.0,
            "a probability in (0, 1]",
        )?;
        param::check("max_tries", max_tries as f64, max_tries > 0, "at least 1")?;
        let mut board = vec![b'F'; size * size];
        for _ in 0..max_tries {
            for cell in &mut board {
                *cell = if rng.random::<f64>() < p_frozen {
                    b'F'
                } else {
                    b'H'
                };
            }
            board[0] = b'S';
            board[size * size - 1] = b'G';
            if has_path(&board, size) {
                return Ok(board
                    .chunks(size)
                    .map(|r| r.iter().map(|c| *c as char).collect())
                    .collect());
            }
        }
        Err(Error::InvalidModel {
            state: 0,
            action: None,
            problem: "no random board of the tries had a path from S to G (expected one)",
            value: max_tries as f64,
        })
    }

    /// A lake from a checked map and parameters (`success_rate` `None`: not slippery).
    fn from_valid(map: Vec<String>, success_rate: Option<f64>, rewards: [f64; 3]) -> Self {
        let nrow = map.len();
        let ncol = map[0].len();
        let cells: Vec<u8> = map.iter().flat_map(|r| r.bytes()).collect();
        let n = nrow * ncol;
        let mut pairs = Vec::with_capacity(n * 4);
        for s in 0..n {
            let (row, col) = (s / ncol, s % ncol);
            for a in 0..4 {
                if matches!(cells[s], b'G' | b'H') {
                    pairs.push(vec![Outcome::new(StateId::new(s), 1.0, 0.0, true)]);
                    continue;
                }
                let entered = |b: usize| {
                    let (r, c) = match b {
                        0 => (row, col.saturating_sub(1)),
                        1 => ((row + 1).min(nrow - 1), col),
                        2 => (row, (col + 1).min(ncol - 1)),
                        _ => (row.saturating_sub(1), col),
                    };
                    let next = r * ncol + c;
                    let (reward, terminal) = match cells[next] {
                        b'G' => (rewards[0], true),
                        b'H' => (rewards[1], true),
                        _ => (rewards[2], false),
                    };
                    (StateId::new(next), reward, terminal)
                };
                pairs.push(match success_rate {
                    Some(success) => {
                        let fail = (1.0 - success) / 2.0;
                        [(a + 3) % 4, a, (a + 1) % 4]
                            .into_iter()
                            .map(|b| {
                                let (next, r, t) = entered(b);
                                Outcome::new(next, if b == a { success } else { fail }, r, t)
                            })
                            .collect()
                    }
                    None => {
                        let (next, r, t) = entered(a);
                        vec![Outcome::new(next, 1.0, r, t)]
                    }
                });
            }
        }
        let n_start = cells.iter().filter(|c| **c == b'S').count();
        let start = cells
            .iter()
            .map(|c| {
                if *c == b'S' {
                    1.0 / n_start as f64
                } else {
                    0.0
                }
            })
            .collect();
        Self {
            map,
            ncol,
            mdp: FiniteMdp::from_valid_parts(n, 4, pairs, start),
        }
    }

    /// The map, one string per row, as Gymnasium's `desc`.
    pub fn map(&self) -> &[String] {
        &self.map
    }

    /// The (row, col) of state `s`.
    ///
    /// ```
    /// use somrl_traits::StateId;
    /// assert_eq!(qlearn::FrozenLake::eight_by_eight(true).coords(StateId::new(19)), (2, 3));
    /// ```
    pub fn coords(&self, s: StateId) -> (usize, usize) {
        (s.index() / self.ncol, s.index() % self.ncol)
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

/// Whether `board` (`size x size`, row-major) has a path of 4-neighbour moves from the top-left
/// cell to a G that never enters a hole (Gymnasium's `is_valid`).
fn has_path(board: &[u8], size: usize) -> bool {
    let mut seen = vec![false; board.len()];
    let mut frontier = vec![0usize];
    seen[0] = true;
    while let Some(i) = frontier.pop() {
        let (r, c) = (i / size, i % size);
        let neighbours = [
            (r > 0).then(|| i - size),
            (r + 1 < size).then(|| i + size),
            (c > 0).then(|| i - 1),
            (c + 1 < size).then(|| i + 1),
        ];
        for j in neighbours.into_iter().flatten() {
            if board[j] == b'G' {
                return true;
            }
            if !seen[j] && board[j] != b'H' {
                seen[j] = true;
                frontier.push(j);
            }
        }
    }
    false
}

crate::env::finite_mdp::environment_through_model!(FrozenLake);

/// The parts of a [`FrozenLake`], each with Gymnasium's default, checked at
/// [`build`](FrozenLakeBuilder::build). Made by [`FrozenLake::builder`].
///
/// ```
/// use qlearn::FrozenLake;
/// // The builder's defaults are Gymnasium's: the 4 x 4 map, slippery, success rate 1/3.
/// assert_eq!(FrozenLake::builder().build()?, FrozenLake::four_by_four(true));
/// let dry = FrozenLake::builder().map(&["SFFG"]).slippery(false).build();
/// assert!(dry.is_ok());
/// assert!(FrozenLake::builder().map(&["SX"]).build().is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[must_use = "a builder does nothing until `build()`"]
pub struct FrozenLakeBuilder {
    map: Vec<String>,
    slippery: bool,
    success_rate: f64,
    rewards: [f64; 3],
}

impl Default for FrozenLakeBuilder {
    fn default() -> Self {
        Self {
            map: FOUR_BY_FOUR.iter().map(|r| (*r).to_owned()).collect(),
            slippery: true,
            success_rate: 1.0 / 3.0,
            rewards: [1.0, 0.0, 0.0],
        }
    }
}

impl FrozenLakeBuilder {
    /// The map: rows of equal length of `S` (start), `F` (frozen), `H` (hole), `G` (goal), with
    /// at least one `S`. Default Gymnasium's 4 x 4 map.
    pub fn map<S: AsRef<str>>(mut self, rows: &[S]) -> Self {
        self.map = rows.iter().map(|r| r.as_ref().to_owned()).collect();
        self
    }

    /// Whether the ice is slippery (Gymnasium's `is_slippery`). Default true.
    pub fn slippery(mut self, slippery: bool) -> Self {
        self.slippery = slippery;
        self
    }

    /// The probability of moving in the intended direction on slippery ice, in [0, 1]; each
    /// perpendicular direction has half the rest. Default 1/3.
    pub fn success_rate(mut self, success_rate: f64) -> Self {
        self.success_rate = success_rate;
        self
    }

    /// The rewards for entering the goal, a hole, and a frozen (or start) cell. Default
    /// (1, 0, 0).
    pub fn reward_schedule(mut self, goal: f64, hole: f64, frozen: f64) -> Self {
        self.rewards = [goal, hole, frozen];
        self
    }

    /// The lake.
    ///
    /// # Errors
    ///
    /// [`Error::ShapeMismatch`] for an empty map or rows of different lengths;
    /// [`Error::InvalidParameter`] for a cell other than S, F, H, G (its index given), a map
    /// without S, more than 2^20 cells (the model holds up to 12 outcomes a cell), or a success rate outside [0, 1];
    /// [`Error::NonFinite`] for a NaN or infinite reward.
    pub fn build(self) -> Result<FrozenLake> {
        let ncol = self.map.first().map_or(0, String::len);
        if ncol == 0 || self.map.iter().any(|r| r.len() != ncol) {
            return Err(Error::ShapeMismatch(
                "a FrozenLake map needs rows of one length, at least one cell",
            ));
        }
        let cells = || self.map.iter().flat_map(|r| r.bytes());
        if let Some(i) = cells().position(|c| !matches!(c, b'S' | b'F' | b'H' | b'G')) {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                "map cell",
                i as f64,
                "S, F, H or G",
            )));
        }
        let n = ncol.saturating_mul(self.map.len());
        param::check("map cells", n as f64, n <= 1 << 20, "at most 2^20 cells")?;
        if !cells().any(|c| c == b'S') {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                "map",
                0.0,
                "at least one start cell S",
            )));
        }
        let success = param::probability("success_rate", self.success_rate)?;
        for r in self.rewards {
            param::finite_value("reward", r)?;
        }
        Ok(FrozenLake::from_valid(
            self.map,
            self.slippery.then_some(success),
            self.rewards,
        ))
    }
}
