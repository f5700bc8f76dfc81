//! This crate reads JSON as a user's crate does, without serde_json's `float_roundtrip`: the
//! condition under which task 1's bit-for-bit reload means something. Floats written as plain
//! JSON numbers do come back changed here (about one in ten uniform values in [0, 1)), while the
//! family's `serde_float` strings come back exact.

use somrl::traits::serde_float;

/// 1,000,000 uniform f64 in [0, 1) from a fixed xorshift generator.
fn uniform() -> impl Iterator<Item = f64> {
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..1_000_000).map(move |_| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    })
}

/// `v` written and read back through `serde_float::value`, as the models' fields are.
fn through_strings(v: f64) -> f64 {
    let mut json = Vec::new();
    serde_float::value::serialize(&v, &mut serde_json::Serializer::new(&mut json)).unwrap();
    let text = std::str::from_utf8(&json).unwrap();
    serde_float::value::deserialize(&mut serde_json::Deserializer::from_str(text)).unwrap()
}

#[test]
fn plain_numbers_lose_bits_here_and_the_familys_strings_do_not() {
    let (mut plain_misread, mut exact_misread) = (0, 0);
    for v in uniform() {
        let plain: f64 = serde_json::from_str(&serde_json::to_string(&v).unwrap()).unwrap();
        plain_misread += usize::from(plain.to_bits() != v.to_bits());
        exact_misread += usize::from(through_strings(v).to_bits() != v.to_bits());
    }
    println!(
        "of 1,000,000 uniform f64 in [0, 1): {plain_misread} misread as plain JSON numbers, {exact_misread} as serde_float strings"
    );
    assert!(
        plain_misread > 0,
        "this crate's serde_json reads floats exactly: float_roundtrip is on, and task 1 proves nothing"
    );
    assert_eq!(exact_misread, 0);
}

/// The models whose floats sit in tuples (a map's arrival sums, a field's regions) reload bit for
/// bit here too, with rewards that this reader misreads as plain numbers.
#[test]
fn maps_and_fields_reload_bit_for_bit() -> somrl::Result<()> {
    use somrl::prelude::*;
    use somrl::robot::{Polygon, sensors::ScalarField};
    let misread: Vec<f64> = uniform()
        .filter(|v| {
            serde_json::from_str::<f64>(&v.to_string())
                .unwrap()
                .to_bits()
                != v.to_bits()
        })
        .take(60)
        .collect();
    let mut map = StateActionMap::new(20, 3)?;
    for (i, r) in misread.iter().enumerate() {
        let (s, a, next) = (
            StateId::new(i % 20),
            ActionId::new(i % 3),
            StateId::new(i * 7 % 20),
        );
        map.record(&Transition::new(s, a, *r, next, false))?;
    }
    let back: StateActionMap =
        serde_json::from_str(&serde_json::to_string(&map).map_err(somrl::Error::other)?)
            .map_err(somrl::Error::other)?;
    assert_eq!(back, map);
    let field = ScalarField::new(misread[0])?.with_region(
        Polygon::rectangle(0.0, 0.0, 1.0, 1.0)?,
        misread[1],
        misread[2] + 0.5,
    )?;
    let back: ScalarField =
        serde_json::from_str(&serde_json::to_string(&field).map_err(somrl::Error::other)?)
            .map_err(somrl::Error::other)?;
    assert_eq!(back, field);
    Ok(())
}
