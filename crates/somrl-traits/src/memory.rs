//! Allocation that reports failure instead of aborting.

/// A vector of `len` copies of `value`, or `None` when the memory cannot be reserved.
///
/// The crates build their tables, codebooks and images with it, so that a map or table too large
/// for the machine is a typed error (naming the sizes asked for) rather than an abort of the
/// process. The check is the allocator's: on systems that overcommit memory a reservation can
/// succeed for more than is physically there.
pub fn try_filled<T: Clone>(len: usize, value: T) -> Option<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).ok()?;
    v.resize(len, value);
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::try_filled;

    #[test]
    fn a_fill_that_fits_is_made_and_one_that_does_not_is_none() {
        assert_eq!(try_filled(3, 0.5f64), Some(vec![0.5; 3]));
        assert!(try_filled(usize::MAX / 2, 0u64).is_none());
    }
}
