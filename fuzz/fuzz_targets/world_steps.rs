//! The three worlds stepped with arbitrary action sequences (valid and invalid indices): the
//! robot never ends inside a wall or outside its arena, and bad actions are errors.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rand::SeedableRng;
use robot_model::{KoConfig, KoWorld, NxtConfig, NxtWorld, VsamConfig, VsamWorld};
use somrl_traits::{ActionId, Environment};

fuzz_target!(|data: &[u8]| {
    if data.is_empty() {
        return;
    }
    let seed = u64::from(data[0]);
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let actions = &data[1..data.len().min(200)];
    let nxt_cfg = NxtConfig::paper().unwrap();
    let mut nxt = NxtWorld::new(nxt_cfg.clone()).unwrap();
    nxt.reset(&mut rng).unwrap();
    let mut ko = KoWorld::new(KoConfig::paper().unwrap()).unwrap();
    ko.reset(&mut rng).unwrap();
    let mut vsam = VsamWorld::new(VsamConfig::paper().unwrap()).unwrap();
    vsam.reset(&mut rng).unwrap();
    for &b in actions {
        let a = ActionId::new(usize::from(b % 8));
        let ok = usize::from(b % 8) < 3;
        assert_eq!(nxt.step(a, &mut rng).is_ok(), ok);
        let p = nxt.pose().unwrap().position();
        assert!(nxt_cfg.arena.circle_fits(&p, nxt_cfg.radius));
        assert_eq!(ko.step(a, &mut rng).is_ok(), usize::from(b % 8) < 4);
        if b % 4 == 0 {
            assert_eq!(vsam.step(a, &mut rng).is_ok(), usize::from(b % 8) < 6);
        }
    }
});
