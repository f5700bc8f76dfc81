//! Every saved model type, loaded from arbitrary bytes: an `Ok` model or an `Err`, never a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // Generalizers refit their SVMs on load: keep inputs small enough for the solver.
    if data.len() > 4096 {
        return;
    }
    if let Ok(som) = serde_json::from_slice::<som_core::Som<f64>>(data) {
        // A loaded map is usable: quantize a zero vector of its dimension.
        let _ = som.best_matching_unit(&vec![0.0; som.dim()]);
    }
    if let Ok(q) = serde_json::from_slice::<qlearn::QTable>(data) {
        let _ = q.greedy_policy();
    }
    if let Ok(mut mdp) = serde_json::from_slice::<qlearn::FiniteMdp>(data) {
        // A loaded model is a world that runs: reset and step it.
        use somrl_traits::Environment;
        let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(0);
        if mdp.reset(&mut rng).is_ok() {
            let _ = mdp.step(somrl_traits::ActionId::new(0), &mut rng).expect("a loaded model steps");
        }
    }
    if let Ok(map) = serde_json::from_slice::<vsam::StateActionMap>(data) {
        let _ = (map.coverage(), map.mapped_states());
    }
    if let Ok(m) = serde_json::from_slice::<vsam::ExplicitModel>(data) {
        let _ = vsam::value_iteration(&m, 0.5, 1e-6, 100, vsam::Unvisited::Ignore);
    }
    if let Ok(g) = serde_json::from_slice::<qlearn_svm::Generalizer>(data) {
        let _ = g.decisions(&vec![0.0; g.dim()]);
    }
    let _ = serde_json::from_slice::<somrl_traits::AnySchedule>(data);
    robot_model_types(data);
});

/// The robot model's saved types: each loaded one passes its constructor's checks, so using it
/// never panics or produces NaN from finite values.
fn robot_model_types(data: &[u8]) {
    use robot_model::*;
    if let Ok(img) = serde_json::from_slice::<GrayImage>(data) {
        let _ = img.get(img.width() - 1, img.height() - 1).expect("a loaded image has its last pixel");
    }
    if let Ok(p) = serde_json::from_slice::<Polygon>(data) {
        let _ = (p.contains(&Point::new(0.0, 0.0)), p.area(), p.bounds());
    }
    if let Ok(s) = serde_json::from_slice::<Segment>(data) {
        assert!(s.length().is_finite());
    }
    if let Ok(cmd) = serde_json::from_slice::<MotorCommand>(data) {
        assert!((-1.0..=1.0).contains(&cmd.left()) && (-1.0..=1.0).contains(&cmd.right()));
    }
    if let Ok(d) = serde_json::from_slice::<DiffDrive>(data) {
        if let Ok(p) = d.advance(&Pose::new(0.0, 0.0, 0.0).unwrap(), d.max_speed(), -d.max_speed(), 1.0) {
            assert!(p.x().is_finite() && p.y().is_finite() && p.theta().is_finite());
        }
    }
    if let Ok(a) = serde_json::from_slice::<Arena>(data) {
        let _ = a.clearance(&Point::new(a.width() / 2.0, a.height() / 2.0));
    }
    if let Ok(set) = serde_json::from_slice::<ActionSet>(data) {
        assert!(!set.is_empty());
    }
    if let Ok(pre) = serde_json::from_slice::<Preprocessor>(data) {
        let _ = pre.blur(&vec![1; pre.len()]);
    }
    let _ = serde_json::from_slice::<Pose>(data);
    let _ = serde_json::from_slice::<Scene>(data);
    let _ = serde_json::from_slice::<Tactile>(data);
    let _ = serde_json::from_slice::<Ultrasonic>(data);
    let _ = serde_json::from_slice::<Infrared>(data);
    let _ = serde_json::from_slice::<ScalarField>(data);
}
