//! The VSAM perception-to-action loop, somrl's side (anchors_vsam.py is the NumPy + MiniSom
//! side, written to compute the same thing). One step: draw an action from a 64-bit LCG (the
//! same sequence in both languages), drive the VSAM robot's body with it (the paper's six
//! actions, the VSAM world's drive: wheels 20 cm apart, 10 cm/s, 1 s, a move into the wall cut
//! at the contact), render the 160 x 120 camera into a reused image and preprocess it to the
//! 12 x 9 blurred cells (`Camera::render_features`: the cells' black pixels counted from the
//! render's column runs, the features of the image bit for bit), find the winner on a 10 x 10 f32 SOM, and record (previous winner, action,
//! reward, winner) in a `vsam::StateActionMap` (reward -1 when the move stalled at a wall).
//!
//! - `vsam-write DIR`: trains the SOM on 201 images of the same walk (one every 10th step, the
//!   VSAM example's settings) and writes DIR/vsam_weights.f32 (100 x 108, little-endian).
//! - `vsam-loop DIR STEPS REPS`: the timed loop from the start pose, per-step seconds.
//! - `vsam-check DIR STEPS`: the first STEPS steps' poses, actions, frames, features and
//!   winners, and the map's counts n(s, a, s'), as files for anchors_vsam.py to compare.

use rand::SeedableRng;
use robot_model::{
    ActionSet, Arena, Body, Camera, DiffDrive, GrayImage, Pose, Preprocessor, Scene,
};
use som_core::{Dataset, Lattice, Linear, Som};
use somrl_traits::{ActionId, StateId, Transition};
use std::path::Path;
use std::time::Instant;
use vsam::StateActionMap;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// The 10 x 10 map of 108-d features (12 x 9 cells).
const SIDE: usize = 10;
const UNITS: usize = SIDE * SIDE;
const FEATURES: usize = 108;
const ACTIONS: usize = 6;

/// The walk's action sequence: Knuth's MMIX LCG, action = (state >> 33) mod 6, from state 1
/// (anchors_vsam.py draws the same numbers with Python integers).
struct Lcg(u64);

impl Lcg {
    fn action(&mut self) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 33) % ACTIONS as u64) as usize
    }
}

/// The VSAM world's robot, arena, camera and preprocessing (`VsamConfig::paper`'s values,
/// without the tactile sensors), driven by the LCG from the middle of the arena facing +x.
struct Robot {
    arena: Arena,
    camera: Camera,
    scene: Scene,
    pre: Preprocessor,
    drive: DiffDrive,
    actions: ActionSet,
    body: Body,
    img: GrayImage,
    lcg: Lcg,
    // The drive has no noise, so it never draws from this.
    rng: rand::rngs::StdRng,
}

impl Robot {
    fn new() -> Res<Self> {
        let config = robot_model::VsamConfig::paper()?;
        let camera = config.camera.clone();
        let img = GrayImage::new(camera.width(), camera.height(), 0)?;
        let body = Body::place(&config.arena, Pose::new(45.0, 90.0, 0.0)?, config.radius)?;
        Ok(Self {
            arena: config.arena,
            camera,
            scene: config.scene,
            pre: config.preprocessor,
            drive: config.drive,
            actions: config.actions,
            body,
            img,
            lcg: Lcg(1),
            rng: rand::rngs::StdRng::seed_from_u64(0),
        })
    }

    /// Renders the camera image and returns its features (counted from the render's column
    /// runs: `Preprocessor::features` of the image, bit for bit).
    fn render(&mut self) -> Res<Vec<f32>> {
        Ok(self.camera.render_features(
            &self.arena,
            self.body.pose(),
            &self.scene,
            &self.pre,
            &mut self.img,
        )?)
    }

    /// One action and the image after it: (action, stalled at a wall, the image's features).
    fn act(&mut self) -> Res<(usize, bool, Vec<f32>)> {
        let a = self.lcg.action();
        let cmd = self.actions.command(ActionId::new(a))?;
        let stalled = self
            .body
            .drive(&self.arena, &self.drive, cmd, 1.0, &mut self.rng)?;
        let x = self.render()?;
        Ok((a, stalled, x))
    }
}

/// The robot, the SOM and the map: the perception-to-action loop.
struct Loop {
    robot: Robot,
    som: Som<f32>,
    map: StateActionMap,
    state: usize,
}

impl Loop {
    fn new(weights: &[f32]) -> Res<Self> {
        let mut robot = Robot::new()?;
        let som = Som::<f32>::with_weights(
            Lattice::rectangular(SIDE, SIDE)?,
            FEATURES,
            Linear::vsam(0.9, 3.0, 200)?.into(),
            weights,
        )?;
        let state = som.best_matching_unit(&robot.render()?)?;
        Ok(Self {
            robot,
            som,
            map: StateActionMap::new(UNITS, ACTIONS)?,
            state,
        })
    }

    /// One step; returns the action, the features and the winner.
    fn step(&mut self) -> Res<(usize, Vec<f32>, usize)> {
        let (a, stalled, x) = self.robot.act()?;
        let s = self.som.best_matching_unit(&x)?;
        let reward = if stalled { -1.0 } else { 0.0 };
        self.map.record(&Transition::new(
            StateId::new(self.state),
            ActionId::new(a),
            reward,
            StateId::new(s),
            false,
        ))?;
        self.state = s;
        Ok((a, x, s))
    }
}

fn weights(dir: &Path) -> Vec<f32> {
    super::read_f32(&dir.join("vsam_weights.f32"))
}

/// Dispatches `vsam-write`, `vsam-loop` and `vsam-check` (`args[0]`).
pub fn main(args: &[String]) -> Res<()> {
    let num = |i: usize| -> Res<u64> {
        let a = args.get(i).ok_or("missing argument")?;
        Ok(a.parse().map_err(|e| format!("{a}: {e}"))?)
    };
    let dir = Path::new(args.get(1).ok_or("missing DIR")?);
    match args[0].as_str() {
        "vsam-write" => {
            std::fs::create_dir_all(dir)?;
            // The VSAM example's SOM: 201 images, random samples as initial weights, eq. 2-5
            // with alpha0 0.9, d0 3, 200 ordered steps.
            let mut robot = Robot::new()?;
            let mut flat = robot.render()?;
            while flat.len() < 201 * FEATURES {
                let mut x = Vec::new();
                for _ in 0..10 {
                    x = robot.act()?.2;
                }
                flat.extend(x);
            }
            let data = Dataset::new(&flat, FEATURES)?;
            let mut som = Som::<f32>::new(
                Lattice::rectangular(SIDE, SIDE)?,
                FEATURES,
                Linear::vsam(0.9, 3.0, 200)?.into(),
            )?;
            som.init_random_samples(&data, &mut rand::rngs::StdRng::seed_from_u64(1))?;
            som.train_ordered(&data, 200)?;
            super::write_f32(&dir.join("vsam_weights.f32"), &som.weights_flat());
            println!(
                "{{\"units\": {UNITS}, \"dim\": {FEATURES}, \"mapped\": {}}}",
                som.mapped_units(&data)?.len()
            );
        }
        "vsam-loop" => {
            let (steps, reps) = (num(2)?, num(3)?);
            let w = weights(dir);
            let mut runs = Vec::new();
            for _ in 0..reps {
                let mut lp = Loop::new(&w)?;
                let t = Instant::now();
                for _ in 0..steps {
                    std::hint::black_box(lp.step()?);
                }
                runs.push(t.elapsed().as_secs_f64() / steps as f64);
                // The steps ran: every one was recorded.
                if lp.map.n_records() != steps {
                    return Err("the map did not record every step".into());
                }
            }
            super::print("median_s", &runs);
        }
        "vsam-check" => {
            let steps = num(2)?;
            let mut lp = Loop::new(&weights(dir))?;
            let (mut poses, mut actions, mut frames, mut features, mut winners) = (
                Vec::new(),
                Vec::new(),
                Vec::new(),
                Vec::new(),
                vec![lp.state as u32],
            );
            for _ in 0..steps {
                let (a, x, s) = lp.step()?;
                let p = lp.robot.body.pose();
                poses.extend([p.x(), p.y(), p.theta()]);
                actions.push(a as u8);
                frames.extend_from_slice(lp.robot.img.pixels());
                features.extend(x);
                winners.push(s as u32);
            }
            let mut counts = vec![0u32; UNITS * ACTIONS * UNITS];
            for s in 0..UNITS {
                for a in 0..ACTIONS {
                    for x in lp.map.successors(StateId::new(s), ActionId::new(a)) {
                        counts[(s * ACTIONS + a) * UNITS + x.next.index()] =
                            u32::try_from(x.count)?;
                    }
                }
            }
            let bytes = |v: &[f64]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
            let words = |v: &[u32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
            std::fs::write(dir.join("check_poses.f64"), bytes(&poses))?;
            std::fs::write(dir.join("check_actions.u8"), &actions)?;
            std::fs::write(dir.join("check_frames.u8"), &frames)?;
            super::write_f32(&dir.join("check_features.f32"), &features);
            std::fs::write(dir.join("check_winners.u32"), words(&winners))?;
            std::fs::write(dir.join("check_counts.u32"), words(&counts))?;
            println!("{{\"steps\": {steps}}}");
        }
        other => return Err(format!("unknown workload {other}").into()),
    }
    Ok(())
}
