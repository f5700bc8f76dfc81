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
});
