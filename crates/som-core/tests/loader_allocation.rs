//! A loaded map's sizes are checked against the data present before anything is allocated for
//! them: a small file declaring a huge dimension costs no more memory than a small multiple of
//! its own size. Measured with a counting allocator (this test binary holds one test, so that
//! nothing else allocates meanwhile).
#![cfg(feature = "serde")]

use som_core::{Gaussian, Lattice, Som};
use somrl_traits::Constant;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, recording the largest single allocation.
struct Counting;

static LARGEST: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn a_small_file_declaring_a_huge_map_fails_without_allocating_it() {
    let g = Gaussian::new(
        Constant::new(0.5).unwrap().into(),
        Constant::new(1.0).unwrap().into(),
    );
    let som = Som::<f64>::new(Lattice::rectangular(1, 2).unwrap(), 2, g.into()).unwrap();
    let json = serde_json::to_string(&som).unwrap();
    for (dim, lattice) in [
        ("100000000", None),
        ("18446744073709551615", None),
        ("2", Some(r#""rows":65536,"cols":65536"#)),
    ] {
        let mut crafted = json.replace(r#""dim":2"#, &format!(r#""dim":{dim}"#));
        if let Some(l) = lattice {
            crafted = crafted.replace(r#""rows":1,"cols":2"#, l);
        }
        assert_ne!(crafted, json);
        LARGEST.store(0, Ordering::Relaxed);
        let err = serde_json::from_str::<Som<f64>>(&crafted)
            .unwrap_err()
            .to_string();
        let largest = LARGEST.load(Ordering::Relaxed);
        assert!(err.contains("weights hold 4 values"), "{err}");
        assert!(
            largest <= 64 * crafted.len(),
            "loading {} bytes allocated {largest} bytes at once",
            crafted.len()
        );
    }
}
