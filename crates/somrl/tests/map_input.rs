//! A map through the mapped-input adapters gives the state of the mapped value quantized by
//! hand, and an online map adapted through them learns as one adapted by hand.

use somrl::prelude::*;

/// An observation of the user's own type.
struct Obs {
    position: [f32; 2],
    sensors: Vec<f32>,
}

fn observations() -> Vec<Obs> {
    (0..40)
        .map(|i| {
            let t = i as f32 * 0.41;
            Obs {
                position: [t.sin(), t.cos()],
                sensors: vec![(t * 1.7).sin(), (t * 0.3).cos()],
            }
        })
        .collect()
}

fn map() -> somrl::Result<Som<f32>> {
    let mut som = Som::new(
        Lattice::rectangular(4, 4)?,
        2,
        Gaussian::minisom(0.5, 1.0, 100)?.into(),
    )?;
    som.init_uniform(
        &Dataset::new(&[-1.0, -1.0, 1.0, 1.0], 2)?,
        &mut StdRng::seed_from_u64(2),
    )?;
    Ok(som)
}

#[test]
fn a_mapped_map_gives_the_best_matching_unit_of_the_mapped_value() -> somrl::Result<()> {
    let som = map()?;
    let by_value = (&som).map_input(|o: &Obs| o.position.to_vec());
    let by_ref = (&som).map_input_ref(|o: &Obs| &o.sensors[..]);
    for o in observations() {
        let want = StateId::new(som.best_matching_unit(&o.position)?);
        assert_eq!(by_value.quantize(&o)?, want);
        let want = StateId::new(som.best_matching_unit(&o.sensors)?);
        assert_eq!(by_ref.quantize(&o)?, want);
    }
    // No type annotation, though a map quantizes several input types.
    assert_eq!(by_ref.n_states(), 16);
    Ok(())
}

#[test]
fn a_mapped_online_map_learns_as_one_adapted_by_hand() -> somrl::Result<()> {
    let mut by_hand = map()?;
    let mut mapped = map()?.map_input_ref(|o: &Obs| &o.sensors[..]);
    for (t, o) in observations().iter().enumerate() {
        let t = t as u64;
        assert_eq!(
            mapped.adapt(o, t)?,
            StateId::new(by_hand.step(&o.sensors, t)?)
        );
    }
    let bits = |s: &Som<f32>| {
        s.weights_flat()
            .iter()
            .map(|w| w.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(mapped.inner()), bits(&by_hand));
    assert_ne!(bits(mapped.inner()), bits(&map()?));
    Ok(())
}
