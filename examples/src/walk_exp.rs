//! The 19-state random walk of Sutton and Barto (2nd ed., example 7.1, used again in chapter 12):
//! TD(lambda) with accumulating traces (the book's figure 12.6) and true online TD(lambda) (its
//! figure 12.8), learned with qlearn's [`TdLambda`] and [`TrueOnlineTdLambda`]; the RMS error over
//! the 19 states against alpha for each lambda.

use crate::plot::{PlotResult, init_fonts};
use crate::stats::Summary;
use plotters::prelude::*;
use qlearn::traces::{TdLambda, Trace, TrueOnlineTdLambda};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use somrl_traits::StateId;
use std::path::Path;

/// The non-terminal states, numbered 0..19 (the book's 1..19); the walk starts in the middle.
pub const N_STATES: usize = 19;

/// The book's lambdas (figures 12.3, 12.6, 12.8).
pub const LAMBDAS: [f64; 8] = [0.0, 0.4, 0.8, 0.9, 0.95, 0.975, 0.99, 1.0];

/// The true values: v(i) = (i - 9) / 10 for i = 0..19 (-1 on the left end, +1 on the right).
pub fn true_values() -> [f64; N_STATES] {
    std::array::from_fn(|i| (i as f64 - 9.0) / 10.0)
}

/// One episode: the states visited from the start (the last is the state the walk left from)
/// and which end it reached (+1 on the right, -1 on the left).
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    /// The states visited, in order.
    pub states: Vec<usize>,
    /// The reward at the end: -1 left, +1 right (every other step pays 0).
    pub end_reward: f64,
}

/// A walk from the middle, each step left or right with probability 1/2.
pub fn walk(rng: &mut StdRng) -> Walk {
    let mut s = N_STATES / 2;
    let mut states = vec![s];
    loop {
        let right = rng.random::<bool>();
        match (s, right) {
            (0, false) => {
                return Walk {
                    states,
                    end_reward: -1.0,
                };
            }
            (s0, true) if s0 == N_STATES - 1 => {
                return Walk {
                    states,
                    end_reward: 1.0,
                };
            }
            _ => {
                s = if right { s + 1 } else { s - 1 };
                states.push(s);
            }
        }
    }
}

/// The learner of a curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// TD(lambda), accumulating traces (figure 12.6).
    TdLambda,
    /// True online TD(lambda), dutch traces (figure 12.8).
    TrueOnline,
}

/// Either learner, one step at a time.
enum Learner {
    Td(TdLambda),
    TrueOnline(TrueOnlineTdLambda),
}

impl Learner {
    fn new(algorithm: Algorithm, lambda: f64, cutoff: f64) -> qlearn::Result<Self> {
        Ok(match algorithm {
            Algorithm::TdLambda => Self::Td(
                TdLambda::builder()
                    .lambda(lambda)
                    .trace(Trace::Accumulating)
                    .cutoff(cutoff)
                    .build()?,
            ),
            Algorithm::TrueOnline => Self::TrueOnline(
                TrueOnlineTdLambda::builder()
                    .lambda(lambda)
                    .cutoff(cutoff)
                    .build()?,
            ),
        })
    }

    /// One episode of `w`, undiscounted (the book's gamma = 1).
    fn episode(&mut self, v: &mut [f64], w: &Walk, alpha: f64) -> qlearn::Result<()> {
        match self {
            Self::Td(l) => l.begin_episode(),
            Self::TrueOnline(l) => l.begin_episode(),
        }
        let last = w.states.len() - 1;
        for (t, &s) in w.states.iter().enumerate() {
            let (reward, next) = if t == last {
                (w.end_reward, None)
            } else {
                (0.0, Some(StateId::new(w.states[t + 1])))
            };
            let s = StateId::new(s);
            match self {
                Self::Td(l) => l.update(v, s, reward, next, alpha, 1.0)?,
                Self::TrueOnline(l) => l.update(v, s, reward, next, alpha, 1.0)?,
            };
        }
        Ok(())
    }
}

/// The errors of one run of `walks`: the RMS error over the 19 states after each episode, or
/// `None` when the values overflowed f64 (TD(lambda) diverges at large alpha and lambda).
pub fn run_errors(
    algorithm: Algorithm,
    lambda: f64,
    alpha: f64,
    cutoff: f64,
    walks: &[Walk],
) -> qlearn::Result<Option<Vec<f64>>> {
    let mut learner = Learner::new(algorithm, lambda, cutoff)?;
    let truth = true_values();
    let mut v = vec![0.0; N_STATES];
    let mut errors = Vec::with_capacity(walks.len());
    for w in walks {
        match learner.episode(&mut v, w, alpha) {
            Ok(()) => {}
            Err(qlearn::Error::Overflow { .. }) => return Ok(None),
            Err(e) => return Err(e),
        }
        let sq: f64 = v.iter().zip(&truth).map(|(v, t)| (v - t).powi(2)).sum();
        errors.push((sq / N_STATES as f64).sqrt());
    }
    Ok(Some(errors))
}

/// One point of a curve: the mean over runs of a run's error, with its spread.
#[derive(Debug, Clone, Serialize)]
pub struct Point {
    /// The step size.
    pub alpha: f64,
    /// The RMS error averaged over the first episodes (the book's measure), over the runs.
    pub mean_over_episodes: Summary,
    /// The RMS error after the last episode, over the runs.
    pub after_last: Summary,
    /// Runs whose values overflowed f64 (then the summaries are of the other runs, and the
    /// point is not drawn).
    pub diverged: usize,
}

impl Point {
    /// The error averaged over the episodes, or with `after_last` the error after the last.
    pub fn measure(&self, after_last: bool) -> &Summary {
        if after_last {
            &self.after_last
        } else {
            &self.mean_over_episodes
        }
    }
}

/// One curve: a lambda's points.
#[derive(Debug, Clone, Serialize)]
pub struct Curve {
    /// lambda.
    pub lambda: f64,
    /// One point per alpha.
    pub points: Vec<Point>,
}

impl Curve {
    /// The point of least mean error among those without divergence: by the error averaged over
    /// the episodes (the book's measure), or with `after_last` by the error after the last.
    pub fn best(&self, after_last: bool) -> Option<&Point> {
        self.points
            .iter()
            .filter(|p| p.diverged == 0)
            .min_by(|a, b| {
                a.measure(after_last)
                    .mean
                    .total_cmp(&b.measure(after_last).mean)
            })
    }
}

/// The experiment's settings.
#[derive(Debug, Clone, Serialize)]
pub struct Settings {
    /// Independent runs, each of `episodes` fresh walks (the same walks for every lambda and
    /// alpha: common random numbers).
    pub runs: usize,
    /// Episodes per run.
    pub episodes: usize,
    /// The step sizes.
    pub alphas: Vec<f64>,
    /// The lambdas.
    pub lambdas: Vec<f64>,
    /// The traces' cut-off.
    pub cutoff: f64,
    /// The seed of run r is `seed + r`.
    pub seed: u64,
}

/// Every curve of `algorithm`.
pub fn curves(algorithm: Algorithm, s: &Settings) -> qlearn::Result<Vec<Curve>> {
    let walks: Vec<Vec<Walk>> = (0..s.runs)
        .map(|r| {
            let mut rng = StdRng::seed_from_u64(s.seed.wrapping_add(r as u64));
            (0..s.episodes).map(|_| walk(&mut rng)).collect()
        })
        .collect();
    let mut out = Vec::new();
    for &lambda in &s.lambdas {
        let mut points = Vec::new();
        for &alpha in &s.alphas {
            let (mut means, mut lasts, mut diverged) = (Vec::new(), Vec::new(), 0);
            for run in &walks {
                match run_errors(algorithm, lambda, alpha, s.cutoff, run)? {
                    Some(e) => {
                        means.push(e.iter().sum::<f64>() / e.len() as f64);
                        lasts.push(e[e.len() - 1]);
                    }
                    None => diverged += 1,
                }
            }
            if means.is_empty() {
                // Every run diverged: nothing to summarize.
                means.push(f64::INFINITY);
                lasts.push(f64::INFINITY);
            }
            points.push(Point {
                alpha,
                mean_over_episodes: Summary::of(&means),
                after_last: Summary::of(&lasts),
                diverged,
            });
        }
        out.push(Curve { lambda, points });
    }
    Ok(out)
}

/// Eight colours, one per lambda (Okabe-Ito and black).
const COLOURS: [RGBColor; 8] = [
    RGBColor(0, 0, 0),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(240, 228, 66),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(204, 121, 167),
];

/// The book's plot: error against alpha, one line per lambda, the y axis `y` = (low, high) cut
/// at 0.55 as in the book so that diverging curves leave the top; a point of a run that diverged, or above
/// the top, is not drawn. `after_last` plots the error after the last episode instead of the
/// mean over episodes.
pub fn figure(
    path: &Path,
    title: &str,
    curves: &[Curve],
    after_last: bool,
    y: (f64, f64),
) -> PlotResult {
    let y_max = y.1;
    init_fonts();
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let x_max = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.alpha))
        .fold(0.0, f64::max);
    let y_label = if after_last {
        "RMS error over the 19 states after the last episode"
    } else {
        "RMS error over the 19 states, averaged over the episodes"
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_max, y.0..y_max)?;
    chart
        .configure_mesh()
        .x_desc("alpha")
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .draw()?;
    for (i, c) in curves.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        // The line runs while the curve stays below the top, as the book's do.
        let pts: Vec<(f64, f64)> = c
            .points
            .iter()
            .map(|p| {
                let y = p.measure(after_last).mean;
                (p.alpha, if p.diverged == 0 { y } else { f64::INFINITY })
            })
            .take_while(|(_, y)| *y <= y_max)
            .collect();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?
            .label(format!("lambda = {}", c.lambda))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
            });
        chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, colour.filled())))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::LowerLeft)
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walks_end_at_either_side_and_the_true_values_are_the_books() {
        let mut rng = StdRng::seed_from_u64(3);
        let walks: Vec<Walk> = (0..400).map(|_| walk(&mut rng)).collect();
        for w in &walks {
            assert_eq!(w.states[0], 9);
            assert!(w.states.windows(2).all(|p| p[0].abs_diff(p[1]) == 1));
            let last = w.states[w.states.len() - 1];
            assert!((last == 0 && w.end_reward == -1.0) || (last == 18 && w.end_reward == 1.0));
        }
        // The right end is reached about half the time, from the middle.
        let right = walks.iter().filter(|w| w.end_reward > 0.0).count();
        assert!((160..240).contains(&right), "{right}");
        assert_eq!(
            (true_values()[0], true_values()[9], true_values()[18]),
            (-0.9, 0.0, 0.9)
        );
    }

    /// The book's shape, on 30 runs: an intermediate lambda (0.8) does better at its best alpha
    /// than lambda = 0 and lambda = 1 do at theirs, for true online TD(lambda).
    #[test]
    fn an_intermediate_lambda_is_best() {
        let s = Settings {
            runs: 30,
            episodes: 10,
            alphas: (1..=20).map(|i| f64::from(i) / 20.0).collect(),
            lambdas: vec![0.0, 0.8, 1.0],
            cutoff: 0.0,
            seed: 1,
        };
        let c = curves(Algorithm::TrueOnline, &s).unwrap();
        let best: Vec<f64> = c
            .iter()
            .map(|c| c.best(false).unwrap().mean_over_episodes.mean)
            .collect();
        assert!(best[1] < best[0] && best[1] < best[2], "{best:?}");
    }
}
