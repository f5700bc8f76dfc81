//! Sutton and Barto's Dyna maze (Example 8.1) and its finer versions (Example 8.4), and the
//! shortest way through a grid, by which a learned path is judged.

use super::gridworld::GridWorld;
use crate::QTable;
use crate::error::{Error, Result};
use somrl_traits::{ActionId, InvalidParameter, StateId};
use std::collections::VecDeque;

/// The walls of the Dyna maze, as (column, row) of the 9 x 6 grid (Sutton and Barto, Figure
/// 8.2): column 2 rows 1-3, column 5 row 4, column 7 rows 0-2.
const WALLS: [(usize, usize); 7] = [(2, 1), (2, 2), (2, 3), (5, 4), (7, 0), (7, 1), (7, 2)];

impl GridWorld {
    /// Sutton and Barto's Dyna maze (Example 8.1, Figure 8.2): 9 columns x 6 rows, walls at the
    /// book's seven cells, start S at column 0, row 2, goal G at column 8, row 0; every step
    /// rewards 0 and the step into G rewards +1 and ends the episode. 47 free cells; the
    /// shortest path takes 14 steps.
    ///
    /// ```
    /// use qlearn::GridWorld;
    /// let maze = GridWorld::dyna_maze();
    /// assert_eq!((maze.n_states(), maze.shortest_path_steps()), (54, Some(14)));
    /// ```
    pub fn dyna_maze() -> Self {
        // The book's maze is a valid grid: none of these calls can fail.
        Self::dyna_maze_scaled(1).unwrap_or_else(|_| unreachable!("the book's maze is valid"))
    }

    /// The Dyna maze at `factor` times its resolution (Example 8.4's "exactly the same structure
    /// ... except that they vary in the grid resolution"): every cell becomes `factor x factor`
    /// cells, walls and goal alike (so the goal is a block of `factor^2` goal cells), and the
    /// start is the top-left cell of the start's block. `47 factor^2` free cells.
    ///
    /// ```
    /// use qlearn::GridWorld;
    /// let maze = GridWorld::dyna_maze_scaled(2)?;
    /// assert_eq!(maze.n_states(), 4 * 54);
    /// assert_eq!(maze.shortest_path_steps(), Some(27)); // 13 k + 1 for factor k
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `factor` for 0 or a grid beyond 2^32 cells.
    pub fn dyna_maze_scaled(factor: usize) -> Result<Self> {
        let too_big = || {
            Error::InvalidParameter(InvalidParameter::new(
                "factor",
                factor as f64,
                "a resolution factor of at least 1, at most 2^32 / 54 cells",
            ))
        };
        if factor == 0 || factor > 1 << 13 {
            return Err(too_big());
        }
        let k = factor;
        let mut g = GridWorld::new(9 * k, 6 * k)?
            .with_step_reward(0.0)?
            .with_start(0, 2 * k)?;
        for dy in 0..k {
            for dx in 0..k {
                for (x, y) in WALLS {
                    g = g.with_wall(x * k + dx, y * k + dy)?;
                }
                g = g.with_goal(8 * k + dx, dy, 1.0)?;
            }
        }
        Ok(g)
    }

    /// The fewest steps from the start to a goal, by breadth-first search over the model; `None`
    /// when no goal can be reached. Costs O(states x 4).
    ///
    /// ```
    /// use qlearn::GridWorld;
    /// let g = GridWorld::new(3, 1)?.with_goal(2, 0, 0.0)?;
    /// assert_eq!(g.shortest_path_steps(), Some(2));
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn shortest_path_steps(&self) -> Option<u64> {
        let n = self.n_states();
        let mut dist = vec![u64::MAX; n];
        let mut queue = VecDeque::from([self.start()]);
        dist[self.start().index()] = 0;
        while let Some(s) = queue.pop_front() {
            for a in 0..4 {
                // In range: s is a state of the grid, a one of its 4 actions.
                let Ok((next, _, done)) = self.model(s, ActionId::new(a)) else {
                    continue;
                };
                let d = dist[s.index()] + 1;
                if done {
                    return Some(d);
                }
                if dist[next.index()] == u64::MAX {
                    dist[next.index()] = d;
                    queue.push_back(next);
                }
            }
        }
        None
    }

    /// The steps the greedy policy of `q` (ties to the lowest index) takes from the start to a
    /// goal, or `None` when it never reaches one (it goes round a cycle): compared with
    /// [`shortest_path_steps`](GridWorld::shortest_path_steps), whether the "optimal path" of
    /// Sutton and Barto's Example 8.4 is found. Costs at most `n_states` greedy steps.
    ///
    /// ```
    /// use qlearn::{GridWorld, QTable};
    /// use somrl_traits::{ActionId, StateId};
    /// let g = GridWorld::new(3, 1)?.with_goal(2, 0, 1.0)?;
    /// let mut q = QTable::new(3, 4, 0.0)?;
    /// assert_eq!(g.greedy_steps(&q)?, None); // "up" bumps against the edge for ever
    /// for s in 0..2 {
    ///     q.set(StateId::new(s), ActionId::new(1), 1.0)?;
    /// }
    /// assert_eq!(g.greedy_steps(&q)?, g.shortest_path_steps());
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// Those of [`GridWorld::greedy_path`].
    pub fn greedy_steps(&self, q: &QTable) -> Result<Option<u64>> {
        let path = self.greedy_path(q, usize::MAX)?;
        let last = path.last().copied().unwrap_or(self.start());
        Ok((path.len() > 1 && self.is_goal(last)).then(|| path.len() as u64 - 1))
    }

    fn is_goal(&self, s: StateId) -> bool {
        matches!(self.cell(s), Some(super::Cell::Goal(_)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use somrl_traits::Environment;

    #[test]
    fn the_book_maze_has_its_walls_start_goal_and_rewards() {
        let m = GridWorld::dyna_maze();
        let walls = (0..54)
            .filter(|s| m.cell(StateId::new(*s)) == Some(super::super::Cell::Wall))
            .count();
        assert_eq!(walls, 7);
        assert_eq!(m.coords(m.start()), (0, 2));
        assert_eq!(m.cell(StateId::new(8)), Some(super::super::Cell::Goal(1.0)));
        assert_eq!(m.n_actions(), 4);
        // From the start, right is free (0 reward), and entering G from (8, 1) pays 1 and ends.
        assert_eq!(
            m.model(m.start(), ActionId::new(1)).unwrap(),
            (StateId::new(19), 0.0, false)
        );
        assert_eq!(
            m.model(StateId::new(17), ActionId::new(0)).unwrap(),
            (StateId::new(8), 1.0, true)
        );
    }

    #[test]
    fn scaled_mazes_keep_the_structure() {
        for k in 1..=4 {
            let m = GridWorld::dyna_maze_scaled(k).unwrap();
            let free = (0..m.n_states())
                .filter(|s| m.cell(StateId::new(*s)) != Some(super::super::Cell::Wall))
                .count();
            assert_eq!(free, 47 * k * k);
            assert_eq!(m.shortest_path_steps(), Some(13 * k as u64 + 1));
        }
        assert!(GridWorld::dyna_maze_scaled(0).is_err());
        assert!(GridWorld::dyna_maze_scaled(usize::MAX).is_err());
    }
}
