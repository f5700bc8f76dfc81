use crate::QTable;
use crate::error::{Error, Result};
use crate::table::argmax;
use rand::Rng;
use somrl_traits::{ActionId, Environment, InvalidParameter, StateId, Step, param};

/// (next state, reward, terminated), as [`GridWorld::model`] gives it.
type Outcome = (StateId, f64, bool);

/// What a cell of a [`GridWorld`] is.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Cell {
    /// Free to enter.
    Free,
    /// Cannot be entered: a move into it leaves the agent where it was.
    Wall,
    /// Entering it gives this reward and ends the episode.
    Goal(f64),
    /// Entering it gives this reward and sends the agent back to the start (cliff walking).
    Cliff(f64),
}

/// A grid of `width x height` cells; state `y * width + x`, (0, 0) the top-left cell.
///
/// Actions: 0 up, 1 right, 2 down, 3 left. A move off the grid or into a wall leaves the agent in
/// place. Each step gives the step reward (default -1), except entering a goal (its reward; the
/// episode ends) or a cliff (its reward; back to the start). An optional time limit truncates
/// the episode.
///
/// [`GridWorld::cliff_walking`] is Sutton and Barto's Example 6.6.
///
/// ```
/// use qlearn::GridWorld;
/// use somrl_traits::{ActionId, Environment, StateId};
/// let g = GridWorld::new(3, 3)?.with_wall(1, 1)?.with_goal(2, 2, 10.0)?;
/// assert_eq!(g.model(StateId::new(1), ActionId::new(2))?, (StateId::new(1), -1.0, false)); // wall below
/// assert_eq!(g.model(StateId::new(5), ActionId::new(2))?, (StateId::new(8), 10.0, true));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GridWorld {
    width: usize,
    height: usize,
    cells: Vec<Cell>,
    start: usize,
    step_reward: f64,
    time_limit: Option<u64>,
    /// The agent's cell, as (x, y): a step then needs no division to find its neighbours.
    at: (usize, usize),
    t: u64,
}

impl GridWorld {
    /// An empty grid (at least 1 x 1, at most 2^32 cells), start at (0, 0), step reward -1.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for fewer than 1 or more than 2^32 cells,
    /// [`Error::TooManyStates`] when the cells cannot be allocated.
    pub fn new(width: usize, height: usize) -> Result<Self> {
        let n = width
            .checked_mul(height)
            .filter(|n| *n >= 1 && *n as u64 <= 1 << 32)
            .ok_or(Error::InvalidParameter(InvalidParameter::new(
                "width x height",
                width as f64 * height as f64,
                "between 1 and 2^32 cells",
            )))?;
        Ok(Self {
            width,
            height,
            cells: somrl_traits::__private::try_filled(n, Cell::Free)
                .ok_or(Error::TooManyStates)?,
            start: 0,
            step_reward: -1.0,
            time_limit: None,
            at: (0, 0),
            t: 0,
        })
    }

    /// Sutton and Barto's cliff walking: 12 x 4, start bottom-left, goal bottom-right, the cells
    /// between them a cliff (-100, back to the start); -1 per step, the step into the goal too.
    pub fn cliff_walking() -> Self {
        let mut cells = vec![Cell::Free; 12 * 4];
        for cell in &mut cells[3 * 12 + 1..3 * 12 + 11] {
            *cell = Cell::Cliff(-100.0);
        }
        cells[3 * 12 + 11] = Cell::Goal(-1.0);
        Self {
            width: 12,
            height: 4,
            cells,
            start: 3 * 12,
            step_reward: -1.0,
            time_limit: None,
            at: (0, 0),
            t: 0,
        }
    }

    fn index(&self, x: usize, y: usize) -> Result<usize> {
        if x < self.width && y < self.height {
            Ok(y * self.width + x)
        } else {
            Err(Error::StateOutOfRange {
                state: y.saturating_mul(self.width).saturating_add(x),
                n_states: self.cells.len(),
            })
        }
    }

    /// Makes (x, y) a cell of kind `cell` (finite rewards; not the start for walls, goals, cliffs).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] for a cell outside the grid, [`Error::NonFinite`] for a NaN
    /// or infinite reward, [`Error::InvalidParameter`] for anything but a free cell at the start.
    pub fn with_cell(mut self, x: usize, y: usize, cell: Cell) -> Result<Self> {
        let i = self.index(x, y)?;
        match cell {
            Cell::Goal(r) | Cell::Cliff(r) => {
                param::finite_value("reward", r)?;
            }
            Cell::Free | Cell::Wall => {}
        }
        if i == self.start && cell != Cell::Free {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                "cell",
                i as f64,
                "a cell other than the start",
            )));
        }
        self.cells[i] = cell;
        Ok(self)
    }

    /// A wall at (x, y).
    ///
    /// # Errors
    ///
    /// As [`with_cell`](GridWorld::with_cell).
    pub fn with_wall(self, x: usize, y: usize) -> Result<Self> {
        self.with_cell(x, y, Cell::Wall)
    }

    /// A goal at (x, y) with `reward`.
    ///
    /// # Errors
    ///
    /// As [`with_cell`](GridWorld::with_cell).
    pub fn with_goal(self, x: usize, y: usize, reward: f64) -> Result<Self> {
        self.with_cell(x, y, Cell::Goal(reward))
    }

    /// The start at (x, y), a free cell.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] for a cell outside the grid, [`Error::InvalidParameter`] for a
    /// cell that is not free.
    pub fn with_start(mut self, x: usize, y: usize) -> Result<Self> {
        let i = self.index(x, y)?;
        if self.cells[i] != Cell::Free {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                "start",
                i as f64,
                "a free cell",
            )));
        }
        self.start = i;
        Ok(self)
    }

    /// The reward of an ordinary step, which must be finite.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN or infinite reward.
    pub fn with_step_reward(mut self, reward: f64) -> Result<Self> {
        self.step_reward = param::finite_value("step_reward", reward)?;
        Ok(self)
    }

    /// Truncates episodes after `steps` steps (at least 1).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for 0 steps.
    pub fn with_time_limit(mut self, steps: u64) -> Result<Self> {
        if steps == 0 {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                "steps",
                0.0,
                "a time limit of at least 1 step",
            )));
        }
        self.time_limit = Some(steps);
        Ok(self)
    }

    /// Width x height.
    pub fn n_states(&self) -> usize {
        self.cells.len()
    }

    /// The start state.
    pub fn start(&self) -> StateId {
        StateId::new(self.start)
    }

    /// The kind of cell of state `s`.
    pub fn cell(&self, s: StateId) -> Option<Cell> {
        self.cells.get(s.index()).copied()
    }

    /// The (x, y) of state `s` (a state of the grid: for one beyond it, y is past the last row).
    pub fn coords(&self, s: StateId) -> (usize, usize) {
        (s.index() % self.width, s.index() / self.width)
    }

    /// The center of state `s`'s cell in the plane, (x + 0.5, y + 0.5): a continuous position
    /// of the state, for generalizing over the grid (qlearn-svm's features).
    ///
    /// ```
    /// use somrl_traits::StateId;
    /// let grid = qlearn::GridWorld::new(6, 6)?;
    /// assert_eq!(grid.center(StateId::new(8)), [2.5, 1.5]); // x 2, y 1
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn center(&self, s: StateId) -> [f64; 2] {
        let (x, y) = self.coords(s);
        [x as f64 + 0.5, y as f64 + 0.5]
    }

    /// The deterministic model: (next state, reward, terminated) of action `a` in state `s`.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for a state beyond the grid or an
    /// action other than 0-3.
    pub fn model(&self, s: StateId, a: ActionId) -> Result<(StateId, f64, bool)> {
        if s.index() >= self.cells.len() {
            return Err(Error::StateOutOfRange {
                state: s.index(),
                n_states: self.cells.len(),
            });
        }
        Ok(self.model_at(self.coords(s), a)?.0)
    }

    /// [`GridWorld::model`] from the cell at `(x, y)` (inside the grid), with the coordinates of
    /// the cell it leads to.
    #[inline]
    fn model_at(&self, (x, y): (usize, usize), a: ActionId) -> Result<(Outcome, (usize, usize))> {
        // The moves up, right, down, left as offsets (-1 wrapping to a value past any edge),
        // looked up and selected without a branch: an agent that explores picks its actions at
        // random, and a branch on them would be mispredicted three times in four.
        const DX: [usize; 4] = [0, 1, 0, usize::MAX];
        const DY: [usize; 4] = [usize::MAX, 0, 1, 0];
        let i = a.index();
        let (Some(dx), Some(dy)) = (DX.get(i), DY.get(i)) else {
            return Err(Error::ActionOutOfRange {
                action: i,
                n_actions: 4,
            });
        };
        let (nx, ny) = (x.wrapping_add(*dx), y.wrapping_add(*dy));
        let inside = (nx < self.width) & (ny < self.height);
        let here = (x, y);
        let to = (if inside { nx } else { x }, if inside { ny } else { y });
        let state = |(x, y): (usize, usize)| StateId::new(y * self.width + x);
        // A free cell, the one met most, tested on its own: one comparison where a `match` of
        // the four kinds, inlined, takes a jump table (eight instructions a step).
        match self.cells[to.1 * self.width + to.0] {
            Cell::Free => Ok(((state(to), self.step_reward, false), to)),
            other => Ok(self.enter(other, here, to)),
        }
    }

    /// What entering a cell other than a free one gives, from `here` towards `to`.
    #[inline(never)]
    fn enter(
        &self,
        cell: Cell,
        here: (usize, usize),
        to: (usize, usize),
    ) -> (Outcome, (usize, usize)) {
        let state = |(x, y): (usize, usize)| StateId::new(y * self.width + x);
        match cell {
            Cell::Wall => ((state(here), self.step_reward, false), here),
            Cell::Free => ((state(to), self.step_reward, false), to),
            Cell::Goal(r) => ((state(to), r, true), to),
            Cell::Cliff(r) => {
                let start = StateId::new(self.start);
                ((start, r, false), self.coords(start))
            }
        }
    }

    /// The states visited by the greedy policy of `q` from the start, the start included, until
    /// a goal, `max_len` states, or `n_states + 1` states: the greedy path is deterministic, so a
    /// path that long has repeated a state and would only go round the same cycle for ever.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] when `q` has fewer states than the grid,
    /// [`Error::ActionOutOfRange`] when its greedy action is not one of the grid's 4.
    pub fn greedy_path(&self, q: &QTable, max_len: usize) -> Result<Vec<StateId>> {
        let mut s = self.start();
        let mut path = vec![s];
        let max_len = max_len.min(self.n_states().saturating_add(1));
        while path.len() < max_len {
            let a = ActionId::new(argmax(q.row(s)?));
            let (next, _, done) = self.model(s, a)?;
            path.push(next);
            if done {
                break;
            }
            s = next;
        }
        Ok(path)
    }
}

impl Environment for GridWorld {
    type Observation = StateId;
    type Error = Error;

    fn n_actions(&self) -> usize {
        4
    }

    fn reset<R: Rng + ?Sized>(&mut self, _rng: &mut R) -> Result<StateId> {
        self.at = self.coords(StateId::new(self.start));
        self.t = 0;
        Ok(StateId::new(self.start))
    }

    #[inline]
    fn step<R: Rng + ?Sized>(&mut self, a: ActionId, _rng: &mut R) -> Result<Step<StateId>> {
        let ((next, reward, terminated), at) = self.model_at(self.at, a)?;
        self.at = at;
        self.t += 1;
        Ok(Step::new(
            next,
            reward,
            terminated,
            !terminated && self.time_limit.is_some_and(|l| self.t >= l),
        ))
    }
}
