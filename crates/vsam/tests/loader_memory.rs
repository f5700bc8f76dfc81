//! Loaders validate the declared sizes against the data present before they allocate: a file
//! costs at most a small multiple of its own size, whatever sizes it claims. Measured with a
//! counting allocator (its own test binary, one test at a time).
#![cfg(feature = "serde")]

mod common;

use common::log_uniform;
use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use vsam::{ExplicitModel, StateActionMap};

struct Counting;

// Counted per thread: the test harness runs the other tests on other threads at the same time,
// and their frees would otherwise pull a measurement below what the measured thread allocated.
thread_local! {
    static CURRENT: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

fn grow(by: usize) {
    // `try_with`: an allocation while the thread's locals are torn down is simply not counted.
    let _ = CURRENT.try_with(|c| {
        let now = c.get() + by;
        c.set(now);
        let _ = PEAK.try_with(|p| p.set(p.get().max(now)));
    });
}

fn shrink(by: usize) {
    let _ = CURRENT.try_with(|c| c.set(c.get().saturating_sub(by)));
}

// SAFETY: every call is forwarded to `System` unchanged; the counters only observe sizes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        shrink(layout.size());
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            // Counted as the old and the new block both alive, the worst case of a move.
            grow(new_size);
            shrink(layout.size());
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The peak of bytes this thread allocated above the start while `f` runs.
fn peak_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = CURRENT.with(Cell::get);
    PEAK.with(|p| p.set(base));
    let out = f();
    (out, PEAK.with(Cell::get).saturating_sub(base))
}

/// What a loader may take: a small multiple of its input, plus a little for the parser.
fn budget(input: &str) -> usize {
    64 * input.len() + (64 << 10)
}

fn list(n: usize, item: &str) -> String {
    vec![item; n].join(",")
}

/// A map file claiming `n_states x n_actions` with `k` entries in each list.
fn map_file(n_states: usize, n_actions: usize, pairs: usize, states: usize) -> String {
    format!(
        "{{\"n_states\":{n_states},\"n_actions\":{n_actions},\"successors\":[{}],\"visited\":[{}],\"declared\":[{}],\"arrivals\":[{}],\"records\":0}}",
        list(pairs, "[]"),
        list(states, "false"),
        list(states, "false"),
        list(states, "[0,0.0]")
    )
}

#[test]
fn the_counter_sees_allocations() {
    let (v, peak) = peak_during(|| vec![1u8; 1 << 20]);
    assert!(peak >= 1 << 20, "{peak}");
    drop(v);
    let file = map_file(1000, 4, 4000, 1000);
    let (map, peak) = peak_during(|| serde_json::from_str::<StateActionMap>(&file));
    assert_eq!(map.unwrap().pairs_possible(), 0);
    // 4000 pairs of 2 x 24 bytes at least.
    assert!(peak >= 4000 * 48 && peak <= budget(&file), "{peak}");
}

#[test]
fn the_issues_105_byte_file_is_refused_without_allocating_its_claim() {
    // Before: 1.3 GB allocated (the map of 20,000,000 states) before the lengths were checked.
    let file = map_file(20_000_000, 1, 0, 0);
    assert!(file.len() <= 110, "{}", file.len());
    let (result, peak) = peak_during(|| serde_json::from_str::<StateActionMap>(&file));
    let e = result.unwrap_err().to_string();
    assert!(e.contains("`successors`") && e.contains("20000000"), "{e}");
    assert!(
        peak <= budget(&file),
        "{peak} bytes for a {}-byte file",
        file.len()
    );

    let file = "{\"n_states\":20000000,\"n_actions\":1,\"outcomes\":[]}";
    let (result, peak) = peak_during(|| serde_json::from_str::<ExplicitModel>(file));
    let e = result.unwrap_err().to_string();
    assert!(e.contains("`outcomes`") && e.contains("20000000"), "{e}");
    assert!(
        peak <= budget(file),
        "{peak} bytes for a {}-byte file",
        file.len()
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Any claimed sizes with lists of any short lengths: loaded only when the lengths match
    /// the sizes, never costing more than the budget.
    #[test]
    fn loaders_cost_what_the_file_holds(n_states in log_uniform(), n_actions in log_uniform(),
                                        pairs in 0usize..40, states in 0usize..40,
                                        matching in any::<bool>()) {
        // Half the time, lists as long as the sizes claim wherever that is short enough.
        let (pairs, states) = match n_states.checked_mul(n_actions) {
            Some(n) if matching && (1..=40).contains(&n) => (n, n_states),
            _ => (pairs, states),
        };
        let file = map_file(n_states, n_actions, pairs, states);
        let (result, peak) = peak_during(|| serde_json::from_str::<StateActionMap>(&file));
        prop_assert!(peak <= budget(&file), "{} bytes for {}", peak, file);
        let fits = n_states.checked_mul(n_actions) == Some(pairs) && pairs > 0 && states == n_states;
        match result {
            Ok(map) => {
                prop_assert!(fits, "{}", file);
                prop_assert_eq!(map.pairs_seen(), 0);
            }
            Err(e) => prop_assert!(!fits, "{}: {}", file, e),
        }

        let file = format!("{{\"n_states\":{n_states},\"n_actions\":{n_actions},\"outcomes\":[{}]}}",
                           list(pairs, "[]"));
        let (result, peak) = peak_during(|| serde_json::from_str::<ExplicitModel>(&file));
        prop_assert!(peak <= budget(&file), "{} bytes for {}", peak, file);
        let fits = n_states.checked_mul(n_actions) == Some(pairs) && pairs > 0;
        prop_assert_eq!(result.is_ok(), fits, "{}", file);
    }
}
