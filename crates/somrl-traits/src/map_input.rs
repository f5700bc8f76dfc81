//! A quantizer over a mapped input: quantize what a function picks out of an observation, as
//! Gymnasium's `TransformObservation` wraps an environment, so that no newtype and no
//! `Quantizer` impl per observation type is needed (the orphan rule forbids implementing a
//! foreign trait for a foreign quantizer over a foreign observation; an adapter owned by this
//! crate is the way around it).
//!
//! [`QuantizerExt`] is implemented for every [`Quantizer`]; it gives two adapters:
//!
//! - [`QuantizerExt::map_input`]: `f(&observation) -> X` returns the inner quantizer's input by
//!   value. For a fixed-size array (`[f32; 2]` made of two fields) nothing is allocated.
//! - [`QuantizerExt::map_input_ref`]: `f(&observation) -> &X` borrows it (a field, a slice of a
//!   field); nothing is copied.
//!
//! Both implement [`Quantizer`] over the observation, and [`AdaptiveQuantizer`] when the inner
//! quantizer is adaptive, so they go wherever a quantizer goes (an agent's encoder, a recording
//! of a state-action map).
//!
//! ```
//! use somrl_traits::{Quantizer, QuantizerExt, StateId};
//!
//! // A quantizer of a slice: which half of [0, 10) its first value falls in.
//! struct Halves;
//! impl Quantizer<[f64]> for Halves {
//!     type Error = std::convert::Infallible;
//!     fn n_states(&self) -> usize { 2 }
//!     fn quantize(&self, x: &[f64]) -> Result<StateId, Self::Error> {
//!         Ok(StateId::new(usize::from(x[0] >= 5.0)))
//!     }
//! }
//!
//! // A robot's observation, a type the quantizer's crate has never heard of.
//! struct Reading { sonar: Vec<f64>, bumped: bool }
//!
//! let q = Halves.map_input_ref(|r: &Reading| r.sonar.as_slice());
//! let far = Reading { sonar: vec![7.5, 1.0], bumped: false };
//! assert_eq!(q.quantize(&far)?, StateId::new(1));
//! assert_eq!(q.n_states(), 2);
//! # let _ = far.bumped;
//! # Ok::<(), std::convert::Infallible>(())
//! ```

use crate::{AdaptiveQuantizer, Quantizer, StateId};
use std::fmt;
use std::marker::PhantomData;

/// Adapters for every [`Quantizer`]: quantize a value computed from, or borrowed from, an
/// observation of another type.
///
/// Blanket-implemented for every `Q: Quantizer<X>`; bring it into scope with
/// `use somrl_traits::QuantizerExt` (or a prelude) and call it on a quantizer, a reference to
/// one (`(&som).map_input(..)` keeps the quantizer usable elsewhere), or a `&mut` one.
pub trait QuantizerExt<X: ?Sized>: Quantizer<X> {
    /// A quantizer of observations `O` that quantizes `f(&o)` with `self`.
    ///
    /// `f` returns the inner quantizer's input by value: a fixed-size array built from a few
    /// fields costs no allocation per observation.
    ///
    /// ```
    /// use somrl_traits::{Quantizer, QuantizerExt, StateId};
    ///
    /// // The quadrant of a point given as an array.
    /// struct Quadrant;
    /// impl Quantizer<[f32; 2]> for Quadrant {
    ///     type Error = std::convert::Infallible;
    ///     fn n_states(&self) -> usize { 4 }
    ///     fn quantize(&self, p: &[f32; 2]) -> Result<StateId, Self::Error> {
    ///         Ok(StateId::new(usize::from(p[0] >= 0.0) + 2 * usize::from(p[1] >= 0.0)))
    ///     }
    /// }
    ///
    /// struct Pose { x: f32, y: f32, heading: f32 }
    /// let q = Quadrant.map_input(|p: &Pose| [p.x, p.y]);
    /// let pose = Pose { x: 1.0, y: -2.0, heading: 0.5 };
    /// assert_eq!(q.quantize(&pose)?, Quadrant.quantize(&[1.0, -2.0])?);
    /// assert_eq!(q.n_states(), 4);
    /// # let _ = pose.heading;
    /// # Ok::<(), std::convert::Infallible>(())
    /// ```
    fn map_input<O, F>(self, f: F) -> MapInput<Self, F, O, X>
    where
        Self: Sized,
        X: Sized,
        O: ?Sized,
        F: Fn(&O) -> X,
    {
        MapInput {
            inner: self,
            f,
            _types: PhantomData,
        }
    }

    /// A quantizer of observations `O` that quantizes the `&X` that `f` borrows from each (a
    /// field, a slice of a field) with `self`; nothing is copied.
    ///
    /// ```
    /// use somrl_traits::{Quantizer, QuantizerExt, StateId};
    ///
    /// // Above or below the mean of a slice.
    /// struct Bright;
    /// impl Quantizer<[f32]> for Bright {
    ///     type Error = std::convert::Infallible;
    ///     fn n_states(&self) -> usize { 2 }
    ///     fn quantize(&self, x: &[f32]) -> Result<StateId, Self::Error> {
    ///         let mean = x.iter().sum::<f32>() / x.len().max(1) as f32;
    ///         Ok(StateId::new(usize::from(mean > 0.5)))
    ///     }
    /// }
    ///
    /// struct Frame { pixels: Vec<f32>, touching: [bool; 2] }
    /// let q = Bright.map_input_ref(|f: &Frame| &f.pixels[..]);
    /// let frame = Frame { pixels: vec![0.9, 0.8, 0.7], touching: [false; 2] };
    /// assert_eq!(q.quantize(&frame)?, StateId::new(1));
    /// # let _ = frame.touching;
    /// # Ok::<(), std::convert::Infallible>(())
    /// ```
    fn map_input_ref<O, F>(self, f: F) -> MapInputRef<Self, F, O, X>
    where
        Self: Sized,
        O: ?Sized,
        F: Fn(&O) -> &X,
    {
        MapInputRef {
            inner: self,
            f,
            _types: PhantomData,
        }
    }
}

impl<X: ?Sized, Q: Quantizer<X> + ?Sized> QuantizerExt<X> for Q {}

/// A quantizer of `O` that quantizes `f(&o)` (an owned `X`) with an inner quantizer; made by
/// [`QuantizerExt::map_input`].
///
/// The type parameters `O` and `X` fix the observation and the inner input, so that
/// [`n_states`](MapInput::n_states) needs no type annotation even when the inner quantizer
/// takes several input types (a SOM takes slices, `Vec`s and vectors).
pub struct MapInput<Q, F, O: ?Sized, X> {
    inner: Q,
    f: F,
    // `fn(&O) -> X`: the adapter neither owns an `O` nor an `X`, so it is `Send`/`Sync`
    // whenever `Q` and `F` are, whatever `O` and `X` are.
    _types: PhantomData<fn(&O) -> X>,
}

/// A quantizer of `O` that quantizes the `&X` that `f` borrows from `o` with an inner
/// quantizer; made by [`QuantizerExt::map_input_ref`].
///
/// As for [`MapInput`], `O` and `X` are fixed, so [`n_states`](MapInputRef::n_states) needs no
/// type annotation.
pub struct MapInputRef<Q, F, O: ?Sized, X: ?Sized> {
    inner: Q,
    f: F,
    // See `MapInput::_types`; `X` may be unsized (`[f32]`), so it is only borrowed here.
    _types: PhantomData<fn(&O, &X)>,
}

/// The inherent methods and the standard traits of both adapters, written once.
macro_rules! adapter_common {
    ($name:ident, $($x:tt)+) => {
        impl<Q, F, O: ?Sized, $($x)+> $name<Q, F, O, X> {
            /// The number of states of the inner quantizer (also
            /// [`Quantizer::n_states`], without the observation type to name).
            pub fn n_states(&self) -> usize
            where
                Q: Quantizer<X>,
            {
                self.inner.n_states()
            }

            /// The inner quantizer.
            pub fn inner(&self) -> &Q {
                &self.inner
            }

            /// The inner quantizer, mutably (to train a SOM between uses).
            pub fn inner_mut(&mut self) -> &mut Q {
                &mut self.inner
            }

            /// The inner quantizer and the function, apart.
            pub fn into_parts(self) -> (Q, F) {
                (self.inner, self.f)
            }
        }

        impl<Q: Clone, F: Clone, O: ?Sized, $($x)+> Clone for $name<Q, F, O, X> {
            fn clone(&self) -> Self {
                Self {
                    inner: self.inner.clone(),
                    f: self.f.clone(),
                    _types: PhantomData,
                }
            }
        }

        /// Shows the inner quantizer only: a closure has no `Debug`.
        impl<Q: fmt::Debug, F, O: ?Sized, $($x)+> fmt::Debug for $name<Q, F, O, X> {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.debug_struct(stringify!($name))
                    .field("inner", &self.inner)
                    .finish_non_exhaustive()
            }
        }
    };
}

adapter_common!(MapInput, X);
adapter_common!(MapInputRef, X: ?Sized);

impl<Q, F, O, X> Quantizer<O> for MapInput<Q, F, O, X>
where
    Q: Quantizer<X>,
    F: Fn(&O) -> X,
    O: ?Sized,
{
    type Error = Q::Error;

    fn n_states(&self) -> usize {
        self.inner.n_states()
    }

    /// The inner quantizer's state of `f(o)`.
    fn quantize(&self, o: &O) -> Result<StateId, Q::Error> {
        self.inner.quantize(&(self.f)(o))
    }
}

impl<Q, F, O, X> AdaptiveQuantizer<O> for MapInput<Q, F, O, X>
where
    Q: AdaptiveQuantizer<X>,
    F: Fn(&O) -> X,
    O: ?Sized,
{
    /// Adapts the inner quantizer to `f(o)`.
    fn adapt(&mut self, o: &O, step: u64) -> Result<StateId, Q::Error> {
        let x = (self.f)(o);
        self.inner.adapt(&x, step)
    }
}

impl<Q, F, O, X> Quantizer<O> for MapInputRef<Q, F, O, X>
where
    Q: Quantizer<X>,
    F: Fn(&O) -> &X,
    O: ?Sized,
    X: ?Sized,
{
    type Error = Q::Error;

    fn n_states(&self) -> usize {
        self.inner.n_states()
    }

    /// The inner quantizer's state of the `&X` that `f` borrows from `o`.
    fn quantize(&self, o: &O) -> Result<StateId, Q::Error> {
        self.inner.quantize((self.f)(o))
    }
}

impl<Q, F, O, X> AdaptiveQuantizer<O> for MapInputRef<Q, F, O, X>
where
    Q: AdaptiveQuantizer<X>,
    F: Fn(&O) -> &X,
    O: ?Sized,
    X: ?Sized,
{
    /// Adapts the inner quantizer to the `&X` that `f` borrows from `o`.
    fn adapt(&mut self, o: &O, step: u64) -> Result<StateId, Q::Error> {
        self.inner.adapt((self.f)(o), step)
    }
}
