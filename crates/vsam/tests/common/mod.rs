//! Strategies shared by the property tests.

use proptest::prelude::*;

/// Sizes log-uniform over the whole range of `usize`: 0, every power-of-two band
/// [2^e, 2^(e+1)) up to 2^63 (so 2^40 and beyond are as likely as 1..2), and `usize::MAX`.
pub fn log_uniform() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(0usize),
        Just(usize::MAX),
        (0u32..usize::BITS).prop_flat_map(|e| {
            let low = 1usize << e;
            low..=low.saturating_sub(1).saturating_mul(2).saturating_add(1)
        }),
    ]
}
