//! The exact float strings of `serde_float`: every f64 and f32 bit pattern reads back to the same
//! bits, and the JSON holds strings, not numbers (which a reader without serde_json's
//! `float_roundtrip` would misread: 0.9856906946328695 is one of them; tests/downstream checks
//! a model from such a reader).
#![cfg(feature = "serde")]

use proptest::prelude::*;
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize, Debug)]
struct Saved {
    #[serde(with = "somrl_traits::serde_float::value")]
    one: f64,
    #[serde(with = "somrl_traits::serde_float::vec")]
    many: Vec<f32>,
    #[serde(with = "somrl_traits::serde_float::rows")]
    rows: Vec<Vec<f64>>,
    #[serde(with = "somrl_traits::serde_float::option")]
    maybe: Option<f64>,
    #[serde(with = "somrl_traits::serde_float::pairs")]
    curve: Vec<(f64, f64)>,
    #[serde(with = "somrl_traits::serde_float::pair")]
    point: (f64, f64),
}

fn same_bits(a: &Saved, b: &Saved) -> bool {
    let f64s = |s: &Saved| {
        let mut v = vec![s.one, s.point.0, s.point.1];
        v.extend(s.rows.iter().flatten());
        v.extend(s.maybe);
        v.extend(s.curve.iter().flat_map(|(x, y)| [*x, *y]));
        v.into_iter().map(f64::to_bits).collect::<Vec<_>>()
    };
    let f32s = |s: &Saved| s.many.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    f64s(a) == f64s(b) && f32s(a) == f32s(b)
}

#[test]
fn the_json_holds_strings_of_the_shortest_round_trip_digits() {
    let s = Saved {
        one: 0.9856906946328695,
        many: vec![0.1, f32::MAX, -f32::MIN_POSITIVE],
        rows: vec![vec![1e300, -5e-324], vec![]],
        maybe: None,
        curve: vec![(0.0, -0.0)],
        point: (1e16, 1e-5),
    };
    let json = serde_json::to_string(&s).unwrap();
    assert_eq!(
        json,
        r#"{"one":"0.9856906946328695","many":["0.1","3.4028235e38","-1.1754944e-38"],"rows":[["1e300","-5e-324"],[]],"maybe":null,"curve":[["0","-0"]],"point":["1e16","0.00001"]}"#
    );
    let back: Saved = serde_json::from_str(&json).unwrap();
    assert!(same_bits(&s, &back), "{back:?}");
}

#[test]
fn plain_numbers_and_non_finite_strings_are_read_and_junk_is_refused() {
    let typed =
        r#"{"one":1,"many":[-2,0.5],"rows":[[3]],"maybe":4.5,"curve":[[1,2]],"point":[0,1e3]}"#;
    let s: Saved = serde_json::from_str(typed).unwrap();
    assert_eq!(
        (s.one, s.many.clone(), s.maybe, s.point),
        (1.0, vec![-2.0, 0.5], Some(4.5), (0.0, 1000.0))
    );
    // NaN and infinities read as what they are: the types' validators refuse them after.
    let nan = typed.replace(r#""one":1"#, r#""one":"NaN""#);
    assert!(serde_json::from_str::<Saved>(&nan).unwrap().one.is_nan());
    for junk in [
        r#""one":"0x1p3""#,
        r#""one":"1,5""#,
        r#""one":true"#,
        r#""one":"""#,
    ] {
        let bad = typed.replace(r#""one":1"#, junk);
        assert_ne!(bad, typed);
        let e = serde_json::from_str::<Saved>(&bad).unwrap_err().to_string();
        assert!(e.contains("a float"), "{junk}: {e}");
    }
}

proptest! {
    #[test]
    fn every_bit_pattern_reads_back_to_its_bits(a in any::<u64>(), b in any::<u32>(), c in any::<u64>()) {
        let (x, y, z) = (f64::from_bits(a), f32::from_bits(b), f64::from_bits(c));
        prop_assume!(!x.is_nan() && !y.is_nan() && !z.is_nan());
        let s = Saved { one: x, many: vec![y], rows: vec![vec![z, x]], maybe: Some(z), curve: vec![(x, z)], point: (z, x) };
        let json = serde_json::to_string(&s).unwrap();
        let back: Saved = serde_json::from_str(&json).unwrap();
        prop_assert!(same_bits(&s, &back), "{json}");
    }
}
