//! Writes the fuzz targets' seed corpora (`fuzz/seeds/TARGET/`): for `deserialize_models`, a valid
//! saved model of every type, and crafted files made from them (sizes that claim far more data
//! than the file holds, counts at `u64::MAX`, shapes that disagree, non-finite and out-of-range
//! values), each of which once cost gigabytes, panicked or loaded a broken model; for the other
//! targets, a few typical inputs. Run from the repository root:
//!
//! ```sh
//! cargo run --release --example fuzz_seeds
//! ```
//!
//! The files are committed; the command regenerates them bit for bit.

use qlearn::QTable;
use qlearn_svm::{Generalizer, TrainingSet};
use rand::SeedableRng;
use rand::rngs::StdRng;
use robot_model::{
    ActionSet, Arena, DiffDrive, GrayImage, Infrared, MotorCommand, Point, Polygon, Pose,
    Preprocessor, ScalarField, Scene, Segment, Tactile, Ultrasonic,
};
use serde_json::{Value, json};
use som_core::{Dataset, Gaussian, Lattice, Som};
use somrl_traits::{ActionId, AnySchedule, InverseTime, StateId, Transition};
use std::path::Path;
use vsam::{ExplicitModel, Outcome, StateActionMap};

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

fn main() -> std::process::ExitCode {
    somrl_examples::cli::exit_code("fuzz_seeds", run())
}

fn run() -> Result<()> {
    let root = Path::new("fuzz/seeds");
    let models = root.join("deserialize_models");
    std::fs::create_dir_all(&models)?;
    let mut n = 0;
    let valid = valid_models()?;
    write_dictionary(&valid, Path::new("fuzz/dict/deserialize_models.dict"))?;
    for (name, value) in valid.iter().cloned().chain(crafted()?) {
        std::fs::write(
            models.join(format!("{name}.json")),
            serde_json::to_vec(&value)?,
        )?;
        n += 1;
    }
    // Vectors for `quantize`: little-endian floats, typical and extreme.
    let quantize = root.join("quantize");
    std::fs::create_dir_all(&quantize)?;
    let vectors: [(&str, Vec<f64>); 4] = [
        ("unit_range", (0..8).map(|i| f64::from(i) / 8.0).collect()),
        ("offset_1e4", (0..8).map(|i| 1e4 + f64::from(i)).collect()),
        (
            "huge",
            vec![f64::MAX, -f64::MAX, 1e300, -1e300, 0.0, 1.0, 2.0, 3.0],
        ),
        (
            "non_finite",
            vec![f64::NAN, f64::INFINITY, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        ),
    ];
    for (name, v) in vectors {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        std::fs::write(quantize.join(format!("{name}_f64")), bytes)?;
        let bytes: Vec<u8> = v.iter().flat_map(|x| (*x as f32).to_le_bytes()).collect();
        std::fs::write(quantize.join(format!("{name}_f32")), bytes)?;
        n += 2;
    }
    // Images for `preprocess`: the size bytes, then pixels (the target pads with white).
    let preprocess = root.join("preprocess");
    std::fs::create_dir_all(&preprocess)?;
    let mut line = vec![10u8, 10]; // 160 x 120, the camera's size
    line.extend((0..160 * 120).map(|i| if i / 160 > 90 { 0u8 } else { 255 }));
    std::fs::write(preprocess.join("camera_size_line"), &line)?;
    std::fs::write(
        preprocess.join("other_size_black"),
        vec![3u8, 7, 0, 0, 0, 0],
    )?;
    n += 2;
    // Action sequences for `world_steps`: a seed byte, then actions.
    let steps = root.join("world_steps");
    std::fs::create_dir_all(&steps)?;
    std::fs::write(steps.join("forward"), [1u8; 33])?;
    std::fs::write(
        steps.join("all_actions"),
        [7u8, 0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2],
    )?;
    n += 2;
    println!("{n} seed files under {}", root.display());
    Ok(())
}

/// One valid saved model of every type the `deserialize_models` target loads.
fn valid_models() -> Result<Vec<(&'static str, Value)>> {
    let mut rng = StdRng::seed_from_u64(1);
    let flat: Vec<f64> = (0..40 * 3)
        .map(|i| f64::from((i * 37) % 101) / 10.0)
        .collect();
    let data = Dataset::new(&flat, 3)?;
    let mut som = Som::<f64>::new(
        Lattice::hexagonal(3, 4)?,
        3,
        Gaussian::minisom(1.0, 0.5, 50)?.into(),
    )?;
    som.init_random_samples(&data, &mut rng)?;
    som.train_ordered(&data, 50)?;

    let mut q = QTable::new(4, 2, 0.5)?;
    q.set(StateId::new(1), ActionId::new(0), -1.25)?;

    let mut map = StateActionMap::new(4, 2)?;
    for (s, a, r, next) in [
        (0, 0, 0.0, 1),
        (0, 0, 0.0, 2),
        (1, 1, -1.0, 3),
        (3, 0, 0.5, 0),
    ] {
        map.record(&Transition::new(
            StateId::new(s),
            ActionId::new(a),
            r,
            StateId::new(next),
            false,
        ))?;
    }

    let mut model = ExplicitModel::new(3, 2)?;
    let to = |next: usize, probability: f64, reward: f64| {
        Outcome::new(StateId::new(next), probability, reward, next == 2)
    };
    model.set(
        StateId::new(0),
        ActionId::new(0),
        vec![to(1, 0.75, 0.0), to(2, 0.25, 1.0)],
    )?;
    model.set(StateId::new(1), ActionId::new(1), vec![to(2, 1.0, 1.0)])?;

    let mut line = QTable::new(6, 2, 0.0)?;
    for s in 0..6 {
        line.set(StateId::new(s), ActionId::new(usize::from(s < 3)), 1.0)?;
    }
    let features: Vec<Vec<f64>> = (0..6).map(|s| vec![f64::from(s)]).collect();
    let states: Vec<StateId> = (0..6).map(StateId::new).collect();
    let generalizer = Generalizer::builder()
        .build()?
        .fit(&TrainingSet::from_table(&line, &states, &features)?)?;

    let schedule = AnySchedule::from(InverseTime::new(1.0, 100.0)?);
    Ok(vec![
        ("som_f64", serde_json::to_value(&som)?),
        ("q_table", serde_json::to_value(&q)?),
        ("state_action_map", serde_json::to_value(&map)?),
        ("explicit_model", serde_json::to_value(&model)?),
        (
            "finite_mdp",
            serde_json::to_value(
                qlearn::FrozenLake::builder()
                    .map(&["SF", "HG"])
                    .slippery(false)
                    .build()?
                    .into_model(),
            )?,
        ),
        ("generalizer", serde_json::to_value(&generalizer)?),
        ("schedule_inverse_time", serde_json::to_value(&schedule)?),
        (
            "gray_image",
            serde_json::to_value(GrayImage::from_pixels(3, 2, vec![0, 64, 128, 192, 255, 7])?)?,
        ),
        (
            "polygon",
            serde_json::to_value(Polygon::rectangle(10.0, 20.0, 30.0, 50.0)?)?,
        ),
        (
            "segment",
            serde_json::to_value(Segment::new(Point::new(0.0, 0.0), Point::new(3.0, 4.0))?)?,
        ),
        ("pose", serde_json::to_value(Pose::new(45.0, 90.0, 1.0)?)?),
        (
            "motor_command",
            serde_json::to_value(MotorCommand::new(1.0, -0.5)?)?,
        ),
        (
            "diff_drive",
            serde_json::to_value(DiffDrive::new(20.0, 10.0)?.with_noise(0.1)?)?,
        ),
        (
            "arena",
            serde_json::to_value(
                Arena::new(90.0, 180.0)?
                    .with_obstacle(Polygon::rectangle(30.0, 60.0, 50.0, 80.0)?)?,
            )?,
        ),
        ("action_set", serde_json::to_value(ActionSet::six())?),
        ("preprocessor", serde_json::to_value(Preprocessor::vsam())?),
        ("scene", serde_json::to_value(Scene::vsam())?),
        ("tactile", serde_json::to_value(Tactile::vsam_pair()[0])?),
        ("ultrasonic", serde_json::to_value(Ultrasonic::nxt())?),
        (
            "infrared",
            serde_json::to_value(Infrared::ko_triplet()[1].clone())?,
        ),
        (
            "scalar_field",
            serde_json::to_value(ScalarField::new(20.0)?)?,
        ),
    ])
}

/// libFuzzer's dictionary for `deserialize_models`: every key and string of the valid models (so
/// that mutations keep the files' structure), and the numbers that probe limits.
fn write_dictionary(valid: &[(&str, Value)], path: &Path) -> Result<()> {
    fn walk(v: &Value, words: &mut std::collections::BTreeSet<String>) {
        match v {
            Value::Object(map) => {
                for (k, x) in map {
                    words.insert(format!("\"{k}\":"));
                    walk(x, words);
                }
            }
            Value::Array(items) => items.iter().for_each(|x| walk(x, words)),
            Value::String(s) => {
                words.insert(format!("\"{s}\""));
            }
            _ => {}
        }
    }
    let mut words = std::collections::BTreeSet::new();
    for (_, v) in valid {
        walk(v, &mut words);
    }
    let numbers = [
        "0",
        "-1",
        "1e308",
        "-1e308",
        "1e-310",
        "4294967296",
        "18446744073709551615",
        "1099511627776",
    ];
    words.extend(numbers.iter().map(|s| s.to_string()));
    words.extend(
        ["null", "true", "false", "[]", "{}"]
            .iter()
            .map(|s| s.to_string()),
    );
    let mut text = String::from("# Written by `cargo run --release --example fuzz_seeds`.\n");
    for w in words {
        // libFuzzer's dictionary syntax: a quoted string with \" and \\ escaped.
        text += &format!("\"{}\"\n", w.replace('\\', "\\\\").replace('"', "\\\""));
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, text)?;
    Ok(())
}

/// Sets `value[path...] = to` in a copy of `base`.
fn with(base: &Value, path: &[&str], to: Value) -> Value {
    let mut v = base.clone();
    let mut cur = &mut v;
    for key in path {
        cur = match key.parse::<usize>() {
            Ok(i) => &mut cur[i],
            Err(_) => &mut cur[*key],
        };
    }
    *cur = to;
    v
}

/// The crafted files: each a valid model with one field made hostile.
fn crafted() -> Result<Vec<(&'static str, Value)>> {
    let valid: std::collections::HashMap<_, _> = valid_models()?.into_iter().collect();
    let som = &valid["som_f64"];
    let q = &valid["q_table"];
    let map = &valid["state_action_map"];
    let model = &valid["explicit_model"];
    let g = &valid["generalizer"];
    let mdp = &valid["finite_mdp"];
    Ok(vec![
        (
            "crafted_finite_mdp_huge_states",
            with(mdp, &["n_states"], json!(1u64 << 40)),
        ),
        (
            "crafted_finite_mdp_probability",
            with(mdp, &["outcomes", "0", "0", "probability"], json!(0.5)),
        ),
        (
            "crafted_som_huge_dim",
            with(som, &["dim"], json!(100_000_000u64)),
        ),
        (
            "crafted_som_dim_usize_max",
            with(som, &["dim"], json!(u64::MAX)),
        ),
        (
            "crafted_q_table_huge_actions",
            json!({"n_actions": 1u64 << 62, "initial": 0.5, "values": []}),
        ),
        (
            "crafted_q_table_ragged",
            with(q, &["values"], json!([0.5, 0.5, 0.5])),
        ),
        (
            "crafted_q_table_null_value",
            with(q, &["values", "0"], Value::Null),
        ),
        (
            "crafted_q_table_max_values",
            with(q, &["values"], json!([f64::MAX, f64::MAX, -f64::MAX, 0.0])),
        ),
        (
            "crafted_map_huge_states",
            with(map, &["n_states"], json!(20_000_000u64)),
        ),
        (
            "crafted_map_huge_actions",
            with(map, &["n_actions"], json!(1u64 << 40)),
        ),
        (
            "crafted_map_count_overflow",
            with(
                &with(map, &["successors", "0", "0", "count"], json!(u64::MAX)),
                &["successors", "0", "1", "count"],
                json!(2),
            ),
        ),
        (
            "crafted_map_count_max",
            with(map, &["successors", "0", "0", "count"], json!(u64::MAX)),
        ),
        (
            "crafted_map_arrivals_max",
            with(map, &["arrivals", "0", "0"], json!(u64::MAX)),
        ),
        (
            "crafted_map_reward_max",
            with(
                map,
                &["successors", "0", "0", "reward_sum"],
                json!(f64::MAX),
            ),
        ),
        (
            "crafted_model_huge_states",
            with(model, &["n_states"], json!(20_000_000u64)),
        ),
        (
            "crafted_model_probability",
            with(model, &["outcomes", "0", "0", "probability"], json!(1.8e19)),
        ),
        (
            "crafted_generalizer_one_label_row",
            with(g, &["labels"], json!([[false, true]])),
        ),
        (
            "crafted_gray_image_zero_width",
            json!({"width": 0, "height": 2, "pixels": [1, 2]}),
        ),
        (
            "crafted_gray_image_huge",
            json!({"width": 1u64 << 32, "height": 1u64 << 32, "pixels": [1, 2]}),
        ),
        ("crafted_polygon_empty", json!({"vertices": []})),
        (
            "crafted_diff_drive_zero_base",
            with(&valid["diff_drive"], &["wheel_base"], json!(0.0)),
        ),
        (
            "crafted_motor_command_out_of_range",
            with(&valid["motor_command"], &["left"], json!(3.0)),
        ),
        (
            "crafted_arena_negative",
            with(&valid["arena"], &["width"], json!(-90.0)),
        ),
        (
            "crafted_action_set_empty",
            with(&valid["action_set"], &["commands"], json!([])),
        ),
        (
            "crafted_preprocessor_zero_cols",
            with(&valid["preprocessor"], &["cols"], json!(0)),
        ),
        (
            "crafted_ultrasonic_huge_rays",
            with(&valid["ultrasonic"], &["rays"], json!(1u64 << 40)),
        ),
        (
            "crafted_generalizer_ragged_features",
            with(g, &["features", "2"], json!([2.0, 7.0])),
        ),
    ])
}
