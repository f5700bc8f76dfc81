//! The mapped-input adapters: a mapped quantizer gives the state of the mapped value quantized
//! by hand, adapts the inner quantizer, and allocates nothing per observation for an array.

use somrl_traits::{AdaptiveQuantizer, Quantizer, QuantizerExt, StateId};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of the current thread (tests run on several threads at once).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counter is a
// const-initialized thread-local `Cell`, which itself never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: the caller's contract for `alloc` is the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// The nearest of a few fixed points (a tiny codebook), over arrays and slices; `adapt` moves
/// the winner halfway toward the input.
#[derive(Debug, Clone)]
struct Nearest {
    points: Vec<[f32; 2]>,
}

#[derive(Debug, PartialEq)]
struct Bad;
impl std::fmt::Display for Bad {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("expected 2 finite values")
    }
}
impl std::error::Error for Bad {}

impl Nearest {
    fn winner(&self, x: &[f32]) -> Result<usize, Bad> {
        if x.len() != 2 || x.iter().any(|v| !v.is_finite()) {
            return Err(Bad);
        }
        let d = |p: &[f32; 2]| (p[0] - x[0]).powi(2) + (p[1] - x[1]).powi(2);
        Ok((0..self.points.len())
            .min_by(|a, b| d(&self.points[*a]).total_cmp(&d(&self.points[*b])))
            .unwrap_or(0))
    }
}

impl Quantizer<[f32]> for Nearest {
    type Error = Bad;
    fn n_states(&self) -> usize {
        self.points.len()
    }
    fn quantize(&self, x: &[f32]) -> Result<StateId, Bad> {
        self.winner(x).map(StateId::new)
    }
}

impl Quantizer<[f32; 2]> for Nearest {
    type Error = Bad;
    fn n_states(&self) -> usize {
        self.points.len()
    }
    fn quantize(&self, x: &[f32; 2]) -> Result<StateId, Bad> {
        self.winner(x).map(StateId::new)
    }
}

impl AdaptiveQuantizer<[f32; 2]> for Nearest {
    fn adapt(&mut self, x: &[f32; 2], _step: u64) -> Result<StateId, Bad> {
        let w = self.winner(x)?;
        let p = &mut self.points[w];
        p[0] += 0.5 * (x[0] - p[0]);
        p[1] += 0.5 * (x[1] - p[1]);
        Ok(StateId::new(w))
    }
}

impl AdaptiveQuantizer<[f32]> for Nearest {
    fn adapt(&mut self, x: &[f32], step: u64) -> Result<StateId, Bad> {
        let a: [f32; 2] = x.try_into().map_err(|_| Bad)?;
        self.adapt(&a, step)
    }
}

/// A robot's observation: a type no quantizer knows.
struct Robot {
    x: f32,
    y: f32,
    sensors: Vec<f32>,
}

fn grid() -> Nearest {
    Nearest {
        points: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]],
    }
}

fn robots() -> Vec<Robot> {
    (0..50)
        .map(|i| {
            let t = i as f32 * 0.37;
            Robot {
                x: t.sin().abs(),
                y: t.cos().abs(),
                sensors: vec![(t * 1.3).cos().abs(), (t * 0.7).sin().abs()],
            }
        })
        .collect()
}

#[test]
fn a_mapped_quantizer_gives_the_state_of_the_mapped_value() {
    let q = grid();
    let by_value = (&q).map_input(|r: &Robot| [r.x, r.y]);
    let by_ref = (&q).map_input_ref(|r: &Robot| &r.sensors[..]);
    for r in robots() {
        assert_eq!(by_value.quantize(&r), q.quantize(&[r.x, r.y]));
        assert_eq!(by_ref.quantize(&r), q.quantize(&r.sensors[..]));
    }
    // Two input types on the inner quantizer, and still no annotation needed.
    assert_eq!(by_value.n_states(), 4);
    assert_eq!(by_ref.n_states(), 4);
    assert_eq!(Quantizer::<Robot>::n_states(&by_value), 4);
}

#[test]
fn the_inner_quantizers_errors_come_through() {
    let q = grid().map_input(|r: &Robot| [r.x, f32::NAN]);
    let r = &robots()[0];
    assert_eq!(q.quantize(r), Err(Bad));
    let short = grid().map_input_ref(|r: &Robot| &r.sensors[..1]);
    assert_eq!(short.quantize(r), Err(Bad));
}

#[test]
fn a_mapped_adaptive_quantizer_adapts_the_inner_one_as_by_hand() {
    let mut by_hand = grid();
    let mut mapped = grid().map_input(|r: &Robot| [r.x, r.y]);
    let mut mapped_ref = grid().map_input_ref(|r: &Robot| &r.sensors[..]);
    let mut by_hand_ref = grid();
    for (t, r) in robots().iter().enumerate() {
        let t = t as u64;
        assert_eq!(mapped.adapt(r, t), by_hand.adapt(&[r.x, r.y], t));
        assert_eq!(mapped_ref.adapt(r, t), by_hand_ref.adapt(&r.sensors[..], t));
    }
    assert_eq!(mapped.inner().points, by_hand.points);
    assert_eq!(mapped_ref.inner().points, by_hand_ref.points);
    // The adapters changed what they wrap: the points moved from the grid.
    assert_ne!(mapped.inner().points, grid().points);
    let (inner, _f) = mapped.into_parts();
    assert_eq!(inner.points, by_hand.points);
}

#[test]
fn a_mapped_quantizer_of_an_array_allocates_nothing_per_observation() {
    let rs = robots();
    let q = grid();
    let by_value = (&q).map_input(|r: &Robot| [r.x, r.y]);
    let mut by_ref = grid().map_input_ref(|r: &Robot| &r.sensors[..]);
    let before = allocations();
    let mut states = 0;
    for (t, r) in rs.iter().enumerate() {
        states += by_value.quantize(r).map_or(0, StateId::index);
        states += by_ref.adapt(r, t as u64).map_or(0, StateId::index);
    }
    assert_eq!(allocations() - before, 0);
    // The counter counts: a Vec of the same values allocates once.
    let before = allocations();
    let v: Vec<f32> = std::hint::black_box(vec![rs[0].x, rs[0].y]);
    assert_eq!(allocations() - before, 1);
    assert!(states > 0 && v.len() == 2);
}

#[test]
fn debug_shows_the_inner_quantizer() {
    let q = grid().map_input(|r: &Robot| [r.x, r.y]);
    let text = format!("{q:?}");
    assert!(text.starts_with("MapInput { inner: Nearest"), "{text}");
}
