use crate::arena::Arena;
use crate::body::Body;
use crate::error::{Error, Result};
use crate::geometry::{Point, Polygon};
use crate::pose::Pose;
use crate::sensors::{Infrared, ScalarField, Tactile};
use rand::Rng;
use somrl_traits::param;
use somrl_traits::{ActionId, Environment, StateId, Step};

/// Ko et al.'s world, with every choice the paper leaves open written down.
///
/// From the paper: walls the robot cannot cross, a light it can cross at a bad reward, a goal;
/// three IR sensors, a temperature sensor, a front touch sensor; the robot moves by
/// encoder-controlled distances; Q-learning per step over states discovered on the way.
///
/// Chosen here (the paper's Fig. 2 has no dimensions): a 200 x 200 cm arena read as a 10 x 10
/// grid of 20 cm cells; two inner walls, x = 60-62 cm for y < 140 and x = 120-122 cm for y > 60,
/// so that the way from the start (cell (0, 0), bottom left) to the goal (cell (9, 9), top right)
/// winds through both gaps; the light over x 122-200, y 100-160, right in the way (-10 per step in
/// it; the temperature there reads 20 degrees above the ambient 20); four actions moving 20 cm
/// north, east, south or west (the robot turns, then drives; a move into a wall is cut at it, the
/// touch sensor fires and the step costs -5); -1 per ordinary step, +100 on reaching the goal cell
/// (terminal); episodes truncated at 200 steps. The body is a disc of radius 6 cm.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct KoConfig {
    /// The arena with its inner walls.
    pub arena: Arena,
    /// Cell size, cm (the grid is arena / cell).
    pub cell: f64,
    /// Body radius, cm.
    pub radius: f64,
    /// The light: a region crossable at a cost.
    pub light: Polygon,
    /// The temperature field (the light warms it).
    pub temperature: ScalarField,
    /// The goal region.
    pub goal: Polygon,
    /// The start pose of [`Environment::reset`].
    pub start: Pose,
    /// The three IR sensors.
    pub ir: [Infrared; 3],
    /// The front touch sensor.
    pub touch: Tactile,
    /// Reward of an ordinary step.
    pub step_reward: f64,
    /// Reward of a step that ends in the light.
    pub light_reward: f64,
    /// Reward of a step blocked by a wall.
    pub bump_reward: f64,
    /// Reward of reaching the goal.
    pub goal_reward: f64,
    /// Steps per episode.
    pub time_limit: u64,
}

impl KoConfig {
    /// The defaults described on the type.
    ///
    /// # Errors
    ///
    /// None in practice: the defaults are valid (the `Result` is that of the constructors).
    pub fn paper() -> Result<Self> {
        let arena = Arena::new(200.0, 200.0)?
            .with_obstacle(Polygon::rectangle(60.0, 0.0, 62.0, 140.0)?)?
            .with_obstacle(Polygon::rectangle(120.0, 60.0, 122.0, 200.0)?)?;
        let light = Polygon::rectangle(122.0, 100.0, 200.0, 160.0)?;
        Ok(Self {
            arena,
            cell: 20.0,
            radius: 6.0,
            temperature: ScalarField::new(20.0)?.with_region(light.clone(), 20.0, 10.0)?,
            light,
            goal: Polygon::rectangle(180.0, 180.0, 200.0, 200.0)?,
            start: Pose::new(10.0, 10.0, 0.0)?,
            ir: Infrared::ko_triplet(),
            touch: Tactile::new(0.0, 1.0, 30f64.to_radians())?,
            step_reward: -1.0,
            light_reward: -10.0,
            bump_reward: -5.0,
            goal_reward: 100.0,
            time_limit: 200,
        })
    }
}

/// What Ko et al.'s robot senses, with where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct KoObservation {
    /// The grid cell of the robot's centre (row-major from the bottom-left cell).
    pub cell: StateId,
    /// The continuous pose.
    pub pose: Pose,
    /// The three IR readings (right, front, left).
    pub ir: [f64; 3],
    /// The temperature reading.
    pub temperature: f64,
    /// The front touch sensor.
    pub touch: bool,
}

/// Ko et al.'s world as an [`Environment`]: actions 0 north, 1 east, 2 south, 3 west.
///
/// ```
/// use robot_model::{KoConfig, KoWorld};
/// use somrl_traits::{ActionId, Environment, StateId};
/// let mut world = KoWorld::new(KoConfig::paper()?)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let start = world.reset(&mut rng)?;
/// assert_eq!(start.cell, StateId::new(0));
/// let north = world.step(ActionId::new(0), &mut rng)?;
/// assert_eq!(north.observation.cell, StateId::new(10));
/// assert_eq!(north.reward, -1.0);
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct KoWorld {
    config: KoConfig,
    cols: usize,
    rows: usize,
    body: Option<Body>,
    steps: u64,
}

impl KoWorld {
    /// The most grid cells a world has (2^30, so that the count fits a 32-bit `usize` too): the
    /// states of a Q-table over them.
    pub const MAX_CELLS: usize = 1 << 30;

    /// A world of `config`; the start must fit, the cell size divide the arena into at most
    /// [`MAX_CELLS`](Self::MAX_CELLS) cells, and the rewards be finite.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `cell` if it is not finite and > 0, does not divide
    /// the arena's width and height, or makes more than `MAX_CELLS` cells; naming a reward that
    /// is not finite; [`Error::RobotInObstacle`] (or the radius's error) if the body does not
    /// fit at the start.
    pub fn new(config: KoConfig) -> Result<Self> {
        let cell = param::positive("cell", config.cell)?;
        let (cols, rows) = (config.arena.width() / cell, config.arena.height() / cell);
        param::check(
            "cell",
            cell,
            cols.fract() == 0.0 && rows.fract() == 0.0,
            "a cell size that divides the arena's width and height",
        )?;
        // Checked before the casts: the grid's cell count must fit (and index a Q-table).
        param::check(
            "cell",
            cell,
            cols >= 1.0 && rows >= 1.0 && cols * rows <= Self::MAX_CELLS as f64,
            "a cell size that makes at most 2^30 cells (KoWorld::MAX_CELLS)",
        )?;
        for (name, r) in [
            ("step_reward", config.step_reward),
            ("light_reward", config.light_reward),
            ("bump_reward", config.bump_reward),
            ("goal_reward", config.goal_reward),
        ] {
            param::finite(name, r)?;
        }
        Body::place(&config.arena, config.start, config.radius)?;
        Ok(Self {
            cols: cols as usize,
            rows: rows as usize,
            config,
            body: None,
            steps: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &KoConfig {
        &self.config
    }

    /// The number of grid cells.
    pub fn n_cells(&self) -> usize {
        self.cols * self.rows
    }

    /// Grid columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The cell of a point (clamped to the grid for points on its far edges).
    pub fn cell_of(&self, p: &Point) -> StateId {
        let c = ((p.x / self.config.cell) as usize).min(self.cols - 1);
        let r = ((p.y / self.config.cell) as usize).min(self.rows - 1);
        StateId::new(r * self.cols + c)
    }

    /// The centre of a cell.
    pub fn cell_centre(&self, cell: StateId) -> Point {
        let (c, r) = (cell.index() % self.cols, cell.index() / self.cols);
        Point::new(
            (c as f64 + 0.5) * self.config.cell,
            (r as f64 + 0.5) * self.config.cell,
        )
    }

    /// Starts at `pose`.
    ///
    /// # Errors
    ///
    /// [`Error::RobotInObstacle`] if the body does not fit there.
    pub fn reset_at(&mut self, pose: Pose) -> Result<KoObservation> {
        self.body = Some(Body::place(&self.config.arena, pose, self.config.radius)?);
        self.steps = 0;
        self.observe(false)
    }

    /// The robot's pose, once reset.
    pub fn pose(&self) -> Option<Pose> {
        self.body.map(|b| *b.pose())
    }

    fn observe(&self, bumped: bool) -> Result<KoObservation> {
        let body = self.body.ok_or(Error::NotReset)?;
        let c = &self.config;
        let pose = *body.pose();
        // The IR sensors are read without noise so that the observation is a function of the
        // pose (the generalization experiments rely on it).
        Ok(KoObservation {
            cell: self.cell_of(&pose.position()),
            pose,
            ir: std::array::from_fn(|i| c.ir[i].value(&c.arena, &body)),
            temperature: c.temperature.value(&pose.position()),
            touch: bumped || c.touch.pressed(&c.arena, &body),
        })
    }
}

impl Environment for KoWorld {
    type Observation = KoObservation;
    type Error = Error;

    fn n_actions(&self) -> usize {
        4
    }

    fn reset<R: Rng + ?Sized>(&mut self, _rng: &mut R) -> Result<KoObservation> {
        self.reset_at(self.config.start)
    }

    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        _rng: &mut R,
    ) -> Result<Step<KoObservation>> {
        use std::f64::consts::FRAC_PI_2;
        let heading = match action.index() {
            0 => FRAC_PI_2,
            1 => 0.0,
            2 => -FRAC_PI_2,
            3 => std::f64::consts::PI,
            i => {
                return Err(Error::ActionOutOfRange {
                    action: i,
                    n_actions: 4,
                });
            }
        };
        let mut body = self.body.ok_or(Error::NotReset)?;
        let c = &self.config;
        // Turn in place, then drive one cell (the encoder-controlled move).
        let turned = Pose::new(body.pose().x, body.pose().y, heading)?;
        body = Body::place(&c.arena, turned, c.radius)?;
        let drive = crate::drive::DiffDrive::builder()
            .wheel_base(2.0 * c.radius)
            .max_speed(c.cell)
            .build()?;
        let blocked = body.move_by(&c.arena, &drive, c.cell, c.cell, 1.0)?;
        self.body = Some(body);
        self.steps += 1;
        let obs = self.observe(blocked)?;
        let p = obs.pose.position();
        let at_goal = c.goal.contains(&p);
        let reward = if at_goal {
            c.goal_reward
        } else if blocked {
            c.bump_reward
        } else if c.light.contains(&p) {
            c.light_reward
        } else {
            c.step_reward
        };
        Ok(Step::new(
            obs,
            reward,
            at_goal,
            !at_goal && self.steps >= c.time_limit,
        ))
    }
}
