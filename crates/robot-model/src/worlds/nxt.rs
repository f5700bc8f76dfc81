use super::placement::random_pose;
use crate::actions::ActionSet;
use crate::arena::Arena;
use crate::body::Body;
use crate::drive::{DiffDrive, MotorCommand};
use crate::error::{Error, Result};
use crate::geometry::Polygon;
use crate::pose::Pose;
use crate::sensors::{Tactile, Ultrasonic};
use rand::Rng;
use somrl_traits::param::{self, InvalidParameter};
use somrl_traits::{ActionId, Environment, Step};

/// The NXT study's course and robot, with every choice the paper leaves open written down.
///
/// From the paper: one forward ultrasonic sensor (0-255 cm), bump sensors front-left and
/// front-right, three actions (both motors forward; left backward, right stopped; right
/// backward, left stopped), motor speeds in -900..900 deg/s, 0.3 s per iteration (240 s for 800
/// iterations), and the reward function ([`NxtWorld::reward`]).
///
/// Chosen here (the paper shows no course): a 240 x 180 cm arena with two box obstacles,
/// 40 x 40 cm centred at (80, 120) and 30 x 50 cm centred at (170, 60) (see [`NxtConfig::course`]);
/// the robot of the author's textbook approximated as a disc of radius 8 cm with wheels 11.5 cm
/// apart and 2.8 cm in radius; command 1 turns a motor at the paper's full speed of 900 deg/s
/// (44.0 cm/s; the paper scales motor speeds of -900..900); the NXT sonar of [`Ultrasonic::nxt`]
/// with specular loss of echo beyond [`NXT_SPECULAR_LIMIT_DEG`] degrees of incidence (a real
/// ultrasonic sensor reads 255 off an oblique wall), and bumpers of [`Tactile::front_left`] /
/// [`Tactile::front_right`]; wheel noise 5% (Enki's uniform factor); random start poses; episodes
/// truncated at 800 iterations.
///
/// Beyond the paper: more sonars fanned around the forward one ([`NxtConfig::with_sonar_fan`],
/// the paper's closing question of scaling with sensor inputs); none by default.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct NxtConfig {
    /// The course.
    pub arena: Arena,
    /// Body radius, cm.
    pub radius: f64,
    /// Wheel radius, cm (to turn motor speeds into wheel speeds).
    pub wheel_radius: f64,
    /// Motor speed at command 1, deg/s (at most 900).
    pub motor_speed: f64,
    /// The drive (its maximum speed is the wheel speed at command 1).
    pub drive: DiffDrive,
    /// Seconds per iteration.
    pub dt: f64,
    /// The ultrasonic sensor (forward; the reward's).
    pub sonar: Ultrasonic,
    /// Sonars besides [`sonar`](Self::sonar), read after it in this order, at most
    /// [`NXT_MAX_SIDE_SONARS`]; empty (the paper's robot) unless set, e.g. by
    /// [`NxtConfig::with_sonar_fan`]. They are inputs only: the reward reads the forward sonar.
    pub side_sonars: Vec<Ultrasonic>,
    /// The bumpers (left, right).
    pub bumpers: [Tactile; 2],
    /// The actions.
    pub actions: ActionSet,
    /// Iterations per episode.
    pub iterations: u64,
}

impl NxtConfig {
    /// The course described on the type: 240 x 180 cm with two boxes.
    ///
    /// # Errors
    ///
    /// None in practice: the course is valid (the `Result` is that of the constructors).
    pub fn course() -> Result<Arena> {
        Arena::new(240.0, 180.0)?
            .with_obstacle(Polygon::rectangle(60.0, 100.0, 100.0, 140.0)?)?
            .with_obstacle(Polygon::rectangle(155.0, 35.0, 185.0, 85.0)?)
    }

    /// The defaults described on the type.
    ///
    /// # Errors
    ///
    /// None in practice: the defaults are valid (the `Result` is that of the constructors).
    pub fn paper() -> Result<Self> {
        let wheel_radius = 2.8;
        let motor_speed: f64 = NXT_FULL_SPEED;
        let wheel_speed = motor_speed.to_radians() * wheel_radius;
        Ok(Self {
            arena: Self::course()?,
            radius: 8.0,
            wheel_radius,
            motor_speed,
            drive: DiffDrive::builder()
                .wheel_base(11.5)
                .max_speed(wheel_speed)
                .noise(0.05)
                .build()?,
            dt: 0.3,
            sonar: Ultrasonic::builder()
                .specular_limit(NXT_SPECULAR_LIMIT_DEG.to_radians())
                .build()?,
            side_sonars: Vec::new(),
            bumpers: [Tactile::front_left(), Tactile::front_right()],
            actions: ActionSet::three(),
            iterations: 800,
        })
    }

    /// The same configuration with command 1 turning a motor at `motor_speed` deg/s, the
    /// drive's wheel speed following (the reproduction's earlier 540 deg/s is `540.0`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] unless `motor_speed` is finite and in (0, 900].
    pub fn with_motor_speed(mut self, motor_speed: f64) -> Result<Self> {
        let speed = check_motor_speed(motor_speed)?;
        self.drive = self
            .drive
            .to_builder()
            .max_speed(speed.to_radians() * self.wheel_radius)
            .build()?;
        self.motor_speed = speed;
        Ok(self)
    }

    /// The same configuration with `count` sonars fanned `spacing` rad apart: the forward
    /// [`sonar`](Self::sonar) and, as [`side_sonars`](Self::side_sonars), copies of it turned
    /// +spacing, -spacing, +2 spacing, -2 spacing, ... (left before right, the inner pair first;
    /// positive angles turn counter-clockwise, to the robot's left), each mounted on the body's
    /// rim in the direction it faces. `count` 1 removes the side sonars. The fan of 5 at 30
    /// degrees faces 0, +-30, +-60 degrees; its first three are the fan of 3.
    ///
    /// ```
    /// use robot_model::NxtConfig;
    /// let five = NxtConfig::paper()?.with_sonar_fan(5, 30f64.to_radians())?;
    /// let degrees: Vec<f64> = five.side_sonars.iter().map(|s| s.angle().to_degrees().round()).collect();
    /// assert_eq!(degrees, [30.0, -30.0, 60.0, -60.0]);
    /// assert!(NxtConfig::paper()?.with_sonar_fan(4, 0.5).is_err()); // even: no forward centre
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `count` unless it is odd and at most
    /// 1 + [`NXT_MAX_SIDE_SONARS`], `spacing` unless it is finite, > 0 and the outermost sonar
    /// faces at most pi rad (180 degrees) to either side.
    pub fn with_sonar_fan(mut self, count: usize, spacing: f64) -> Result<Self> {
        param::check(
            "count",
            count as f64,
            count % 2 == 1 && count <= 1 + NXT_MAX_SIDE_SONARS,
            "an odd number of sonars, at most 9 (1 + NXT_MAX_SIDE_SONARS)",
        )?;
        let spacing = param::positive("spacing", spacing)?;
        let pairs = (count - 1) / 2;
        param::check(
            "spacing",
            spacing,
            pairs as f64 * spacing <= std::f64::consts::PI,
            "a spacing whose outermost sonar faces at most pi rad to either side",
        )?;
        let forward = self.sonar.angle();
        self.side_sonars = (1..=pairs)
            .flat_map(|k| [k as f64 * spacing, -(k as f64) * spacing])
            .map(|off| self.sonar.to_builder().angle(forward + off).build())
            .collect::<Result<_>>()?;
        Ok(self)
    }
}

/// The most side sonars an NXT world reads (8: a fan of 9 with the forward one).
pub const NXT_MAX_SIDE_SONARS: usize = 8;

/// The NXT motor's full speed, deg/s: the paper's motor speeds range over -900..900.
pub const NXT_FULL_SPEED: f64 = 900.0;

/// The specular limit of the NXT world's sonar, degrees of incidence beyond which a ray returns
/// no echo (chosen in docs/reproductions/nxt.md: the paper gives none).
pub const NXT_SPECULAR_LIMIT_DEG: f64 = 35.0;

fn check_motor_speed(motor_speed: f64) -> std::result::Result<f64, InvalidParameter> {
    let speed = param::positive("motor_speed", motor_speed)?;
    param::check(
        "motor_speed",
        speed,
        speed <= NXT_FULL_SPEED,
        "a motor speed of at most 900 deg/s",
    )
}

/// How the motor speeds enter the SOM input (the paper scales them by 100/1800 but does not say
/// whether the sign is kept).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum MotorEncoding {
    /// speed x 100/1800, in -50..50: the paper's formula applied to the signed speed.
    Signed,
    /// |speed| x 100/1800, in 0..50: the speed's magnitude, as LeJOS's `Motor.getSpeed` reports
    /// it (the direction is separate).
    Magnitude,
}

/// What the NXT robot senses after each iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct NxtObservation {
    /// The ultrasonic reading, cm (255: no echo).
    pub sonar: u8,
    /// The bumpers (left, right).
    pub bumpers: [bool; 2],
    /// The motors' commanded speeds (left, right), deg/s, in -900..900.
    pub motor_speeds: [f64; 2],
    /// The side sonars' readings, cm, in [`NxtConfig::side_sonars`]' order (the first `n_side`).
    side: [u8; NXT_MAX_SIDE_SONARS],
    n_side: u8,
}

impl NxtObservation {
    /// Readings taken elsewhere (a real robot's, a log's), to scale them as the study does or to
    /// score them with [`NxtWorld::reward`].
    ///
    /// ```
    /// use robot_model::{NxtObservation, NxtWorld};
    /// let o = NxtObservation::new(100, [false, false], [540.0, 540.0]);
    /// assert_eq!(NxtWorld::reward(&o), 1.0);
    /// assert_eq!(o.scaled(false).len(), 3);
    /// ```
    pub const fn new(sonar: u8, bumpers: [bool; 2], motor_speeds: [f64; 2]) -> Self {
        Self {
            sonar,
            bumpers,
            motor_speeds,
            side: [0; NXT_MAX_SIDE_SONARS],
            n_side: 0,
        }
    }

    /// The same readings with the side sonars' `side` (cm, in [`NxtConfig::side_sonars`]'
    /// order), as a world with a sonar fan senses them.
    ///
    /// ```
    /// use robot_model::NxtObservation;
    /// let o = NxtObservation::new(100, [false, false], [900.0, 900.0]).with_side_sonars(&[40, 255])?;
    /// assert_eq!(o.side_sonars(), [40, 255]);
    /// assert_eq!(o.scaled(false).len(), 5); // three sonars, two bumpers
    /// assert!(o.with_side_sonars(&[0; 9]).is_err());
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `side_sonars` for more than [`NXT_MAX_SIDE_SONARS`].
    pub fn with_side_sonars(mut self, side: &[u8]) -> Result<Self> {
        if side.len() > NXT_MAX_SIDE_SONARS {
            return Err(InvalidParameter::new(
                "side_sonars",
                side.len() as f64,
                "at most 8 side sonars (NXT_MAX_SIDE_SONARS)",
            )
            .into());
        }
        self.side = [0; NXT_MAX_SIDE_SONARS];
        self.side[..side.len()].copy_from_slice(side);
        self.n_side = side.len() as u8;
        Ok(self)
    }

    /// The side sonars' readings, cm (255: no echo), in [`NxtConfig::side_sonars`]' order;
    /// empty for the paper's robot.
    pub fn side_sonars(&self) -> &[u8] {
        &self.side[..usize::from(self.n_side)]
    }

    /// The SOM input of the study: each reading times 100 / (max - min) of its range (sonar
    /// 0..255, bumpers 0..1, motor speeds -900..900, signed: [`MotorEncoding::Signed`]).
    /// `with_motors` gives the (a) variants' length-5 vector [sonar, left bumper, right bumper,
    /// left motor, right motor], otherwise the (b) variants' length-3 vector. The side sonars'
    /// readings, if any, follow the forward sonar's, scaled as it is (so the paper's robot, with
    /// none, gets the paper's vectors).
    pub fn scaled(&self, with_motors: bool) -> Vec<f64> {
        self.scaled_as(with_motors, MotorEncoding::Signed)
    }

    /// [`NxtObservation::scaled`] with the motor speeds encoded as `encoding` says.
    pub fn scaled_as(&self, with_motors: bool, encoding: MotorEncoding) -> Vec<f64> {
        let motor = |s: f64| match encoding {
            MotorEncoding::Signed => s,
            MotorEncoding::Magnitude => s.abs(),
        };
        let sonar = |d: u8| f64::from(d) * 100.0 / 255.0;
        let mut v = Vec::with_capacity(5 + self.side_sonars().len());
        v.push(sonar(self.sonar));
        v.extend(self.side_sonars().iter().map(|&d| sonar(d)));
        v.push(f64::from(u8::from(self.bumpers[0])) * 100.0);
        v.push(f64::from(u8::from(self.bumpers[1])) * 100.0);
        if with_motors {
            v.push(motor(self.motor_speeds[0]) * 100.0 / 1800.0);
            v.push(motor(self.motor_speeds[1]) * 100.0 / 1800.0);
        }
        v
    }
}

/// The NXT study's world as an [`Environment`].
///
/// ```
/// use robot_model::{NxtConfig, NxtWorld};
/// use somrl_traits::{ActionId, Environment};
/// let mut world = NxtWorld::new(NxtConfig::paper()?)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(3);
/// # use rand::SeedableRng;
/// world.reset(&mut rng)?;
/// let mut total = 0.0;
/// for _ in 0..800 {
///     total += world.step(ActionId::new(1), &mut rng)?.reward; // keep turning
/// }
/// assert!((0.0..=400.0).contains(&total)); // 0.5 at most per turning iteration
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct NxtWorld {
    config: NxtConfig,
    body: Option<Body>,
    last: Option<NxtObservation>,
    steps: u64,
}

impl NxtWorld {
    /// A world of `config`. A step costs the same for any `dt`: a move is swept only over
    /// what the arena can hold (see [`Body::move_by`]).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `dt`, `radius` or `wheel_radius` if it is not finite
    /// and > 0, `motor_speed` if it is not in (0, 900], `iterations` if it is 0, `side_sonars`
    /// if there are more than [`NXT_MAX_SIDE_SONARS`] (an
    /// [`ActionSet`] is never empty).
    pub fn new(config: NxtConfig) -> Result<Self> {
        param::positive("dt", config.dt)?;
        param::positive("radius", config.radius)?;
        param::positive("wheel_radius", config.wheel_radius)?;
        check_motor_speed(config.motor_speed)?;
        if config.side_sonars.len() > NXT_MAX_SIDE_SONARS {
            return Err(InvalidParameter::new(
                "side_sonars",
                config.side_sonars.len() as f64,
                "at most 8 side sonars (NXT_MAX_SIDE_SONARS)",
            )
            .into());
        }
        if config.iterations == 0 {
            return Err(InvalidParameter::new("iterations", 0.0, "at least one iteration").into());
        }
        Ok(Self {
            config,
            body: None,
            last: None,
            steps: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &NxtConfig {
        &self.config
    }

    /// The robot's pose, once reset.
    pub fn pose(&self) -> Option<Pose> {
        self.body.map(|b| *b.pose())
    }

    /// The study's reward for an observation: 0 when a bumper is pressed; otherwise 1.0 when both
    /// motors go forward and 0.5 otherwise, times sonar / 20 when the sonar reads 20 cm or less
    /// (the paper's "scaled down depending on how close the sonar value is to zero cm", read as
    /// linear).
    pub fn reward(obs: &NxtObservation) -> f64 {
        if obs.bumpers[0] || obs.bumpers[1] {
            return 0.0;
        }
        let base = if obs.motor_speeds[0] > 0.0 && obs.motor_speeds[1] > 0.0 {
            1.0
        } else {
            0.5
        };
        if obs.sonar <= 20 {
            base * f64::from(obs.sonar) / 20.0
        } else {
            base
        }
    }

    /// Starts at a given pose.
    ///
    /// # Errors
    ///
    /// [`Error::RobotInObstacle`] if the body does not fit there.
    pub fn reset_at<R: Rng + ?Sized>(&mut self, pose: Pose, rng: &mut R) -> Result<NxtObservation> {
        self.body = Some(Body::place(&self.config.arena, pose, self.config.radius)?);
        self.steps = 0;
        let obs = self.sense([0.0, 0.0], rng)?;
        self.last = Some(obs);
        Ok(obs)
    }

    fn sense<R: Rng + ?Sized>(
        &self,
        motor_speeds: [f64; 2],
        rng: &mut R,
    ) -> Result<NxtObservation> {
        let body = self.body.ok_or(Error::NotReset)?;
        let c = &self.config;
        let mut obs = NxtObservation::new(
            c.sonar.read(&c.arena, &body, rng),
            c.bumpers.map(|b| b.pressed(&c.arena, &body)),
            motor_speeds,
        );
        // After the forward sonar and the bumpers, so that a world without side sonars draws
        // exactly what it drew before they existed.
        for (slot, s) in obs.side.iter_mut().zip(&c.side_sonars) {
            *slot = s.read(&c.arena, &body, rng);
        }
        obs.n_side = c.side_sonars.len() as u8;
        Ok(obs)
    }
}

impl Environment for NxtWorld {
    type Observation = NxtObservation;
    type Error = Error;

    fn n_actions(&self) -> usize {
        self.config.actions.len()
    }

    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<NxtObservation> {
        let pose = random_pose(&self.config.arena, self.config.radius, rng)?;
        self.reset_at(pose, rng)
    }

    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        rng: &mut R,
    ) -> Result<Step<NxtObservation>> {
        let cmd = self.config.actions.command(action)?;
        self.step_command(cmd, rng)
    }
}

impl NxtWorld {
    /// One iteration with a continuous motor command instead of one of the three actions (Smith's
    /// continuous action space): each motor at its part of `cmd` times the full speed, so
    /// `MotorCommand::new(0.3, 0.8)` turns the left motor at 0.3 x 900 deg/s. The reward is the
    /// study's ([`NxtWorld::reward`]: 1.0 needs both motors forward, at any speed). An
    /// [`Environment::step`] is this with the action's command: the three actions give the same
    /// bits either way.
    ///
    /// ```
    /// use robot_model::{MotorCommand, NxtConfig, NxtWorld};
    /// use somrl_traits::{ActionId, Environment};
    /// use rand::SeedableRng;
    /// let (mut a, mut b) = (NxtWorld::new(NxtConfig::paper()?)?, NxtWorld::new(NxtConfig::paper()?)?);
    /// let (mut ra, mut rb) = (rand::rngs::StdRng::seed_from_u64(5), rand::rngs::StdRng::seed_from_u64(5));
    /// a.reset(&mut ra)?;
    /// b.reset(&mut rb)?;
    /// let by_action = a.step(ActionId::new(0), &mut ra)?;   // both motors forward
    /// let by_command = b.step_command(MotorCommand::new(1.0, 1.0)?, &mut rb)?;
    /// assert_eq!(by_action.observation, by_command.observation);
    /// let slow = b.step_command(MotorCommand::new(0.25, 0.5)?, &mut rb)?;
    /// assert_eq!(slow.observation.motor_speeds, [225.0, 450.0]);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::NotReset`] before a reset.
    pub fn step_command<R: Rng + ?Sized>(
        &mut self,
        cmd: MotorCommand,
        rng: &mut R,
    ) -> Result<Step<NxtObservation>> {
        let mut body = self.body.ok_or(Error::NotReset)?;
        let c = &self.config;
        body.drive(&c.arena, &c.drive, cmd, c.dt, rng)?;
        self.body = Some(body);
        self.steps += 1;
        let speeds = [
            cmd.left() * self.config.motor_speed,
            cmd.right() * self.config.motor_speed,
        ];
        let obs = self.sense(speeds, rng)?;
        self.last = Some(obs);
        Ok(Step::new(
            obs,
            Self::reward(&obs),
            false,
            self.steps >= self.config.iterations,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_step_is_a_step_command_with_the_actions_command_bit_for_bit() {
        let config = || NxtConfig::paper().unwrap();
        let (mut a, mut b) = (
            NxtWorld::new(config()).unwrap(),
            NxtWorld::new(config()).unwrap(),
        );
        let mut ra = rand::rngs::StdRng::seed_from_u64(11);
        let mut rb = rand::rngs::StdRng::seed_from_u64(11);
        assert_eq!(a.reset(&mut ra).unwrap(), b.reset(&mut rb).unwrap());
        for i in 0..300 {
            let action = ActionId::new((i * 7 / 5) % 3);
            let cmd = a.config().actions.command(action).unwrap();
            let (x, y) = (
                a.step(action, &mut ra).unwrap(),
                b.step_command(cmd, &mut rb).unwrap(),
            );
            assert_eq!(x, y);
            assert_eq!(x.reward.to_bits(), y.reward.to_bits());
        }
        assert_eq!(a.pose(), b.pose());
        let mut fresh = NxtWorld::new(config()).unwrap();
        assert!(matches!(
            fresh.step_command(MotorCommand::new(0.5, 0.5).unwrap(), &mut ra),
            Err(Error::NotReset)
        ));
    }
}
