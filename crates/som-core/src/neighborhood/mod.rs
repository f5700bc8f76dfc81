//! Neighbourhood functions h_ci(t): how much unit i moves toward a sample won by unit c at
//! step t, as a function of their lattice distance d = ||r_c - r_i||.
//!
//! | type | h_ci(t) | source |
//! |---|---|---|
//! | [`Linear`] | alpha(t) (N_c(t) + 1 - d) / N_c(t) for d <= N_c(t), else 0 | VSAM eq. 3, with alpha and N_c from eq. 4-5 |
//! | [`Gaussian`] | alpha(t) exp(-d^2 / (2 sigma(t)^2)) | Smith; MiniSom's convention |
//! | [`Touzet`] | 0.9 at the winner, 0.4 at its Manhattan neighbours (d = 1), else 0 | Touzet, as the NXT study describes it |
//! | [`Bubble`] | alpha(t) for d <= radius(t), else 0 | Kohonen |
//! | [`MexicanHat`] | alpha(t) exp(-d^2 / (2 sigma^2)) (1 - d^2 / sigma^2) | MiniSom |
//! | [`Cutoff`] | any of the above, 0 beyond a fixed radius | — |
//! | [`AnyNeighborhood`] | any of the above as one (serializable) type | — |
//!
//! The learning rate alpha(t) is part of the neighbourhood, as in eq. 3; each neighbourhood
//! takes its rates from [`somrl_traits::Schedule`]s.
//!
//! Online training ([`Som::step`](crate::Som::step) and the `train_ordered` / `train_shuffled`
//! family) uses h as it is. Batch training ([`Som::train_batch`](crate::Som::train_batch)) has
//! no learning rate: each unit goes to the mean of the samples weighted by h, so a factor common
//! to every h (alpha(t) of [`Linear`], [`Gaussian`], [`Bubble`], [`MexicanHat`]) cancels and
//! only the shape and radius count (for [`Touzet`], the ratio of its two rates). A learning rate
//! of 0 makes every h 0, and a batch epoch then leaves the map unchanged.

mod any;
mod bubble;
mod cutoff;
mod gaussian;
mod linear;
mod mexican_hat;
mod touzet;

pub use any::AnyNeighborhood;
pub use bubble::Bubble;
pub use cutoff::Cutoff;
pub use gaussian::Gaussian;
pub use linear::Linear;
pub use mexican_hat::MexicanHat;
pub use touzet::Touzet;

/// A neighbourhood function h_ci(t).
///
/// [`kernel`](Neighborhood::kernel) is called once per training step and returns the function
/// of the squared lattice distance d^2 for that step, so that schedules are evaluated once and
/// not once per unit. Implement it for a neighbourhood of your own:
///
/// ```
/// use som_core::{Lattice, Neighborhood, Som};
///
/// /// Moves the winner half way, nothing else.
/// struct WinnerOnly;
/// impl Neighborhood for WinnerOnly {
///     fn kernel(&self, _step: u64) -> impl Fn(f64) -> f64 {
///         |d2| if d2 == 0.0 { 0.5 } else { 0.0 }
///     }
///     fn support(&self, _step: u64) -> Option<f64> { Some(0.0) }
/// }
///
/// let mut som = Som::<f64, _>::new(Lattice::rectangular(1, 2)?, 1, WinnerOnly)?;
/// som.set_weights(&[0.0, 10.0])?;
/// som.step(&[4.0], 0)?;
/// assert_eq!(som.weights_flat()[..], [2.0, 10.0]);
/// # Ok::<(), som_core::Error>(())
/// ```
pub trait Neighborhood {
    /// h_ci(step) as a function of the squared lattice distance d^2 between c and i.
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64;

    /// The largest lattice distance at which h can be non-zero at `step`, or `None` if every
    /// unit may move. Lets training skip the units beyond it.
    fn support(&self, _step: u64) -> Option<f64> {
        None
    }

    /// `Some((alpha, sigma))` if h is exactly alpha exp(-d^2 / (2 sigma^2)) at `step`, so that a
    /// rectangular lattice can evaluate it as a product of per-row and per-column factors
    /// (rows + cols exponentials instead of rows x cols), as MiniSom does.
    fn separable_gaussian(&self, _step: u64) -> Option<(f64, f64)> {
        None
    }

    /// Checks the parameters once, before training: [`SomBuilder::build`](crate::SomBuilder::build)
    /// calls it. This crate's neighbourhoods check that every rate and radius schedule whose
    /// [`Schedule::bounds`](somrl_traits::Schedule::bounds) are known stays finite and >= 0
    /// (their own constructors and schedules already do; a schedule of a user's own in their
    /// public fields may not). The default accepts everything.
    ///
    /// # Errors
    ///
    /// [`InvalidParameter`](somrl_traits::InvalidParameter) naming the schedule
    /// (`learning_rate`, `sigma`, `radius`) and the offending bound.
    fn check_parameters(&self) -> Result<(), somrl_traits::InvalidParameter> {
        Ok(())
    }
}

/// Checks that a schedule's values, where its bounds are known, are finite and >= 0.
pub(crate) fn check_schedule<S: somrl_traits::Schedule>(
    name: &'static str,
    schedule: &S,
) -> Result<(), somrl_traits::InvalidParameter> {
    const EXPECTED: &str = "a schedule whose values are finite and >= 0";
    if let Some((lo, hi)) = schedule.bounds() {
        somrl_traits::param::check(name, lo, lo.is_finite() && lo >= 0.0, EXPECTED)?;
        somrl_traits::param::check(name, hi, hi.is_finite() && hi >= 0.0, EXPECTED)?;
    }
    Ok(())
}

impl<N: Neighborhood + ?Sized> Neighborhood for &N {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        (**self).kernel(step)
    }
    fn support(&self, step: u64) -> Option<f64> {
        (**self).support(step)
    }
    fn separable_gaussian(&self, step: u64) -> Option<(f64, f64)> {
        (**self).separable_gaussian(step)
    }
    fn check_parameters(&self) -> Result<(), somrl_traits::InvalidParameter> {
        (**self).check_parameters()
    }
}

/// The separable Gaussian of a rectangular lattice around `unit`: exp(-dr^2 / (2 sigma^2)) for
/// each row into `rows` and exp(-dc^2 / (2 sigma^2)) for each column into `cols`, so that
/// h = (rows[r] cols[c]) alpha. Each distinct offset's exponential is computed once (into
/// `table`, which holds at least max(rows, cols) values), so a step on an n x n map costs at most
/// n exponentials, not 2n. `offsets` holds at least rows + cols values. `false` (and nothing
/// written) for a hexagonal lattice.
pub(crate) fn separable_gaussian_axes(
    lattice: &crate::Lattice,
    unit: usize,
    sigma: f64,
    (offsets, table): (&mut [usize], &mut [f64]),
    rows: &mut [f64],
    cols: &mut [f64],
) -> bool {
    let (row_off, col_off) = offsets[..rows.len() + cols.len()].split_at_mut(rows.len());
    if !lattice.axis_offsets(unit, row_off, col_off) {
        return false;
    }
    let reach = row_off
        .iter()
        .chain(col_off.iter())
        .max()
        .map_or(0, |k| k + 1);
    for (k, g) in table[..reach].iter_mut().enumerate() {
        *g = gaussian((k * k) as f64, sigma);
    }
    for (g, k) in rows.iter_mut().zip(row_off.iter()) {
        *g = table[*k];
    }
    for (g, k) in cols.iter_mut().zip(col_off.iter()) {
        *g = table[*k];
    }
    true
}

/// exp(-d^2 / (2 sigma^2)), with sigma = 0 meaning the winner only (the limit). A sigma so
/// small that 2 sigma^2 underflows to 0 (below about 1.5e-162) is that limit too: otherwise the
/// winner's 0 / 0 would be NaN and no unit would move.
#[inline]
pub(crate) fn gaussian(d2: f64, sigma: f64) -> f64 {
    let d = 2.0 * sigma * sigma;
    if sigma > 0.0 && d > 0.0 {
        (-d2 / d).exp()
    } else if d2 == 0.0 {
        1.0
    } else {
        0.0
    }
}
