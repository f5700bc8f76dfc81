//! `activate` and the memberships over all units allocate nothing: counted with a counting
//! allocator (this test binary holds one test, so that nothing else allocates meanwhile).

use som_core::{Lattice, Membership, SoftSom, Som, Touzet};
use somrl_traits::SoftQuantizer;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting allocations.
struct Counting;

static CALLS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        CALLS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        CALLS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn activate_and_memberships_over_all_units_allocate_nothing() {
    let l = Lattice::hexagonal(4, 5).unwrap();
    let w: Vec<f64> = (0..20 * 3).map(|i| (i as f64 * 0.37).sin()).collect();
    let som = Som::<f64>::with_weights(l, 3, Touzet::default().into(), &w).unwrap();
    let gaussian = SoftSom::new(som.clone(), Membership::lattice_gaussian(1.0).unwrap()).unwrap();
    let inverse =
        SoftSom::new(som.clone(), Membership::inverse_distance(2.0, 20).unwrap()).unwrap();
    let mut out = vec![0.0; 20];
    let x = [0.1, -0.2, 0.3];
    let before = CALLS.load(Ordering::Relaxed);
    for _ in 0..10 {
        som.activate(&x, &mut out).unwrap();
        gaussian.memberships(&x[..], &mut out).unwrap();
        inverse.memberships(&x, &mut out).unwrap();
    }
    assert_eq!(CALLS.load(Ordering::Relaxed), before);
    // The counter counts: a k-best query allocates.
    som.k_best_units(&x, 3).unwrap();
    assert!(CALLS.load(Ordering::Relaxed) > before);
}
