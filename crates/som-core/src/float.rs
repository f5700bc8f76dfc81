//! The floating-point types a map can hold.

use nalgebra::RealField;

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// `f32` or `f64`: the element type of a map's weights and of its data.
///
/// `f32` halves memory and doubles SIMD width; `f64` is the type for reproducing another
/// library's results to 1e-9. Sealed: the fast kernels are written for these two.
pub trait Float:
    RealField + Copy + Default + PartialOrd + Send + Sync + std::fmt::Debug + sealed::Sealed + 'static
{
    /// The square of this type's machine epsilon, as `f64`: the smallest neighbourhood weight h
    /// for which an online step moves a unit (see [`Som::step`](crate::Som::step)).
    const NEGLIGIBLE_H: f64;
    /// This type's machine epsilon, as `f64`.
    const EPSILON: f64;
    /// This type's smallest positive normal value, as `f64`.
    const MIN_POSITIVE: f64;
    /// This type's largest finite value, as `f64`.
    const MAX: f64;
    /// Converts from `f64` (rounding to nearest for `f32`).
    fn of(x: f64) -> Self;
    /// Converts to `f64` exactly.
    fn as_f64(self) -> f64;
    /// Whether the value is neither NaN nor infinite.
    fn is_finite_value(self) -> bool;
    /// The slice as `f32`s if `Self` is `f32` (for the hand-vectorized kernels).
    fn as_f32_slice(s: &[Self]) -> Option<&[f32]>;
    /// The slice as `f64`s if `Self` is `f64`.
    fn as_f64_slice(s: &[Self]) -> Option<&[f64]>;
    /// The slice as mutable `f32`s if `Self` is `f32`.
    fn as_f32_slice_mut(s: &mut [Self]) -> Option<&mut [f32]>;
    /// The slice as mutable `f64`s if `Self` is `f64`.
    fn as_f64_slice_mut(s: &mut [Self]) -> Option<&mut [f64]>;
    /// The vector as a vector of `f32`s if `Self` is `f32`.
    fn as_f32_vec_mut(v: &mut Vec<Self>) -> Option<&mut Vec<f32>>;
}

impl Float for f32 {
    const NEGLIGIBLE_H: f64 = (f32::EPSILON as f64) * (f32::EPSILON as f64);
    const EPSILON: f64 = f32::EPSILON as f64;
    const MIN_POSITIVE: f64 = f32::MIN_POSITIVE as f64;
    const MAX: f64 = f32::MAX as f64;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn as_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn is_finite_value(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn as_f32_slice(s: &[Self]) -> Option<&[f32]> {
        Some(s)
    }
    #[inline(always)]
    fn as_f64_slice(_: &[Self]) -> Option<&[f64]> {
        None
    }
    #[inline(always)]
    fn as_f32_slice_mut(s: &mut [Self]) -> Option<&mut [f32]> {
        Some(s)
    }
    #[inline(always)]
    fn as_f64_slice_mut(_: &mut [Self]) -> Option<&mut [f64]> {
        None
    }
    #[inline(always)]
    fn as_f32_vec_mut(v: &mut Vec<Self>) -> Option<&mut Vec<f32>> {
        Some(v)
    }
}

impl Float for f64 {
    const NEGLIGIBLE_H: f64 = f64::EPSILON * f64::EPSILON;
    const EPSILON: f64 = f64::EPSILON;
    const MIN_POSITIVE: f64 = f64::MIN_POSITIVE;
    const MAX: f64 = f64::MAX;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn as_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn is_finite_value(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn as_f32_slice(_: &[Self]) -> Option<&[f32]> {
        None
    }
    #[inline(always)]
    fn as_f64_slice(s: &[Self]) -> Option<&[f64]> {
        Some(s)
    }
    #[inline(always)]
    fn as_f32_slice_mut(_: &mut [Self]) -> Option<&mut [f32]> {
        None
    }
    #[inline(always)]
    fn as_f64_slice_mut(s: &mut [Self]) -> Option<&mut [f64]> {
        Some(s)
    }
    #[inline(always)]
    fn as_f32_vec_mut(_: &mut Vec<Self>) -> Option<&mut Vec<f32>> {
        None
    }
}
