use super::placement::random_pose;
use crate::actions::ActionSet;
use crate::arena::Arena;
use crate::body::Body;
use crate::camera::{Camera, Scene};
use crate::drive::DiffDrive;
use crate::error::{Error, Result};
use crate::image::GrayImage;
use crate::pose::Pose;
use crate::preprocess::Preprocessor;
use crate::sensors::Tactile;
use rand::Rng;
use somrl_traits::param;
use somrl_traits::{ActionId, Environment, Step};

/// The VSAM paper's world, with every choice the paper leaves open written down.
///
/// From the paper: a 90 x 180 cm arena with a 40 cm wall and a 5 cm black line at its base; a
/// robot with two motors taking commands -1, 0, +1 and the six actions a1..a6; a 160 x 120
/// camera; two tactile sensors at the front; reward -1 when a tactile sensor touches the wall.
///
/// Chosen here (the R3 robot's size and speed are not given): body radius 10 cm, wheels 20 cm
/// apart, 10 cm/s at command 1, 1 s per action (a1 drives 10 cm; a2 turns about 29 degrees
/// about the right wheel); the camera of [`Camera::vsam`]; the tactile pair of
/// [`Tactile::vsam_pair`]; no wheel noise; random start poses; episodes without end (the
/// experiments run a fixed number of steps) unless `time_limit` is set.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct VsamConfig {
    /// The arena.
    pub arena: Arena,
    /// Body radius, cm.
    pub radius: f64,
    /// The drive.
    pub drive: DiffDrive,
    /// Seconds per action.
    pub dt: f64,
    /// The camera.
    pub camera: Camera,
    /// What the camera sees.
    pub scene: Scene,
    /// The image preprocessing.
    pub preprocessor: Preprocessor,
    /// The two tactile sensors.
    pub tactile: [Tactile; 2],
    /// The actions.
    pub actions: ActionSet,
    /// Truncate episodes after this many steps.
    pub time_limit: Option<u64>,
}

impl VsamConfig {
    /// The defaults described on the type.
    ///
    /// # Errors
    ///
    /// None in practice: the defaults are valid (the `Result` is that of the constructors).
    pub fn paper() -> Result<Self> {
        Ok(Self {
            arena: Arena::new(90.0, 180.0)?,
            radius: 10.0,
            drive: DiffDrive::builder()
                .wheel_base(20.0)
                .max_speed(10.0)
                .build()?,
            dt: 1.0,
            camera: Camera::vsam()?,
            scene: Scene::vsam(),
            preprocessor: Preprocessor::vsam(),
            tactile: Tactile::vsam_pair(),
            actions: ActionSet::six(),
            time_limit: None,
        })
    }
}

/// What the VSAM robot observes after each action.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct VsamObservation {
    /// The preprocessed camera image: 12 x 9 cells, blurred, row by row.
    pub features: Vec<f32>,
    /// The two tactile sensors (left, right).
    pub touching: [bool; 2],
}

/// The VSAM world as an [`Environment`]: observations are [`VsamObservation`]s, actions index
/// [`ActionSet::six`].
///
/// ```
/// use robot_model::{VsamConfig, VsamWorld};
/// use somrl_traits::{ActionId, Environment};
/// let mut world = VsamWorld::new(VsamConfig::paper()?)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// # use rand::SeedableRng;
/// let first = world.reset(&mut rng)?;
/// assert_eq!(first.features.len(), 108);
/// let step = world.step(ActionId::new(0), &mut rng)?; // a1: forward
/// assert!(step.reward == 0.0 || step.reward == -1.0);
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct VsamWorld {
    config: VsamConfig,
    body: Option<Body>,
    image: GrayImage,
    steps: u64,
}

impl VsamWorld {
    /// A world of `config` (checked: the preprocessing must take the camera's image size). A
    /// step costs the same for any `dt`: a move is swept only over what the arena can hold (see
    /// [`Body::move_by`]).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `dt` or `radius` if it is not finite and > 0, or the
    /// camera's image size if its memory cannot be reserved; [`Error::ImageSize`] if the preprocessing does not take the camera's images.
    pub fn new(config: VsamConfig) -> Result<Self> {
        param::positive("dt", config.dt)?;
        param::positive("radius", config.radius)?;
        let image = GrayImage::new(config.camera.width(), config.camera.height(), 0)?;
        // The preprocessing must accept the camera's images.
        config.preprocessor.cells(&image)?;
        Ok(Self {
            config,
            body: None,
            image,
            steps: 0,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &VsamConfig {
        &self.config
    }

    /// The robot's pose, once reset.
    pub fn pose(&self) -> Option<Pose> {
        self.body.map(|b| *b.pose())
    }

    /// The last camera image.
    pub fn image(&self) -> &GrayImage {
        &self.image
    }

    /// Starts at a given pose.
    ///
    /// # Errors
    ///
    /// [`Error::RobotInObstacle`] if the body does not fit there.
    pub fn reset_at(&mut self, pose: Pose) -> Result<VsamObservation> {
        self.body = Some(Body::place(&self.config.arena, pose, self.config.radius)?);
        self.steps = 0;
        self.observe()
    }

    fn observe(&mut self) -> Result<VsamObservation> {
        let body = self.body.ok_or(Error::NotReset)?;
        let c = &self.config;
        // The features of the image, counted from the render's runs (bit for bit those of
        // `Preprocessor::features` on the image).
        let features = c.camera.render_features(
            &c.arena,
            body.pose(),
            &c.scene,
            &c.preprocessor,
            &mut self.image,
        )?;
        let touching = c.tactile.map(|t| t.pressed(&c.arena, &body));
        Ok(VsamObservation { features, touching })
    }
}

impl Environment for VsamWorld {
    type Observation = VsamObservation;
    type Error = Error;

    fn n_actions(&self) -> usize {
        self.config.actions.len()
    }

    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<VsamObservation> {
        let pose = random_pose(&self.config.arena, self.config.radius, rng)?;
        self.reset_at(pose)
    }

    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        rng: &mut R,
    ) -> Result<Step<VsamObservation>> {
        let cmd = self.config.actions.command(action)?;
        let mut body = self.body.ok_or(Error::NotReset)?;
        let c = &self.config;
        body.drive(&c.arena, &c.drive, cmd, c.dt, rng)?;
        self.body = Some(body);
        self.steps += 1;
        let obs = self.observe()?;
        let reward = if obs.touching.iter().any(|t| *t) {
            -1.0
        } else {
            0.0
        };
        Ok(Step::new(
            obs,
            reward,
            false,
            self.config.time_limit.is_some_and(|l| self.steps >= l),
        ))
    }
}
