//! The NXT and Ko worlds stepped with arbitrary action sequences (valid and invalid indices):
//! the robot never ends inside a wall or outside its arena, and bad actions are errors. (The
//! VSAM world's camera path is fuzzed by `preprocess`; stepping it here made each input 10x
//! slower.)
#![no_main]

use libfuzzer_sys::fuzz_target;
use rand::SeedableRng;
use robot_model::{KoConfig, KoWorld, NxtConfig, NxtWorld};
use somrl_traits::{ActionId, Environment};
use std::sync::OnceLock;

/// The worlds, built once (the camera's tables take a while); each input steps fresh clones.
fn worlds() -> &'static (NxtWorld, KoWorld) {
    static W: OnceLock<(NxtWorld, KoWorld)> = OnceLock::new();
    W.get_or_init(|| {
        (
            NxtWorld::new(NxtConfig::paper().unwrap()).unwrap(),
            KoWorld::new(KoConfig::paper().unwrap()).unwrap(),
        )
    })
}

fuzz_target!(|data: &[u8]| {
    if data.is_empty() {
        return;
    }
    let seed = u64::from(data[0]);
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let actions = &data[1..data.len().min(33)];
    let (n, k) = worlds();
    let (mut nxt, mut ko) = (n.clone(), k.clone());
    let nxt_cfg = nxt.config().clone();
    nxt.reset(&mut rng).unwrap();
    ko.reset(&mut rng).unwrap();
    for &b in actions {
        let a = ActionId::new(usize::from(b % 8));
        let ok = usize::from(b % 8) < 3;
        assert_eq!(nxt.step(a, &mut rng).is_ok(), ok);
        let p = nxt.pose().unwrap().position();
        assert!(nxt_cfg.arena.circle_fits(&p, nxt_cfg.radius));
        assert_eq!(ko.step(a, &mut rng).is_ok(), usize::from(b % 8) < 4);
    }
});
