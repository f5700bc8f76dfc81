//! The papers' figures, drawn from the experiments' outcomes.

use crate::ko_exp::{KoOutcome, KoStudy};
use crate::nxt_exp::{Controller, ControllerRuns, NxtRun};
use crate::plot::{self, Series};
use crate::vsam_exp::VsamOutcome;
use robot_model::{KoConfig, TopDown, VsamConfig};
use somrl_traits::{ActionId, ActionValues, StateId};
use std::path::{Path, PathBuf};
use vsam::TransitionModel;

/// Directions (radians, counter-clockwise from "ahead" drawn up) in which each of VSAM's six
/// actions moves the robot's centre: a1 ahead, a2 ahead-right, a3 back-right, a4 back, a5
/// back-left, a6 ahead-left.
const VSAM_DIRECTIONS: [f64; 6] = [90.0, 60.0, -60.0, -90.0, -120.0, 120.0];

/// Writes the VSAM figures into `dir`: the codebook (Fig. 5), the map's U-matrix and hit map
/// (with their numbers as CSV), the Q-values (Fig. 6), the greedy path (Fig. 8), the coverage
/// curve, and Table 1 (Markdown and CSV). Returns the PNG paths.
pub fn vsam(out: &VsamOutcome, dir: &Path) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let (rows, cols) = (out.som.lattice().rows(), out.som.lattice().cols());
    let mut files = Vec::new();
    let codebook: Vec<Vec<f32>> = (0..out.som.n_units())
        .map(|u| out.som.unit_weights(u).map(<[f32]>::to_vec))
        .collect::<Result<_, _>>()?;
    let p = dir.join("vsam_codebook.png");
    plot::image_grid(
        &p,
        "SOM codebook: each unit's 12 x 9 weights (Fig. 5)",
        &codebook,
        (rows, cols),
        (12, 9),
    )?;
    files.push(p);
    // The map's U-matrix and hit map (som-plot): cluster borders and the mapped units.
    let u = som_plot::UMatrix::of(&out.som)?;
    files.push(plot::map_picture(
        dir,
        "vsam_u_matrix",
        plot::MapPicture::UMatrix(&u),
    )?);
    let images = som_core::Dataset::new(&out.images, out.som.dim())?;
    let hits = som_plot::UnitValues::hits(&out.som, &images)?;
    files.push(plot::map_picture(
        dir,
        "vsam_hits",
        plot::MapPicture::Values(&hits),
    )?);
    let arrows: Vec<Vec<(f64, f64)>> = (0..out.som.n_units())
        .map(|u| {
            let s = StateId::new(u);
            (0..6)
                .filter(|a| out.map.is_known(s, ActionId::new(*a)))
                .map(|a| {
                    (
                        VSAM_DIRECTIONS[a].to_radians(),
                        out.table.get(s, ActionId::new(a)).unwrap_or(0.0),
                    )
                })
                .collect()
        })
        .collect();
    let p = dir.join("vsam_q_values.png");
    plot::arrow_grid(
        &p,
        "Learned Q-values per unit (black high, white low; Fig. 6)",
        rows,
        cols,
        &arrows,
        |u| format!("{},{}", u / cols, u % cols),
    )?;
    files.push(p);
    let arena = VsamConfig::paper()?.arena;
    let mut img = TopDown::new(&arena, 3.0)?;
    for path in &out.random_paths {
        img = img.trajectory(path, [220, 140, 140]);
    }
    for path in &out.greedy_paths {
        img = img.trajectory(path, [0, 90, 200]);
        if let Some(start) = path.first() {
            img = img.robot(start, 10.0, [0, 90, 200]);
        }
    }
    let img = img.finish();
    let p = dir.join("vsam_path.png");
    plot::save_rgb(&img, &p)?;
    files.push(p);
    let possible = out.numbers.pairs_possible.max(1) as f64;
    let p = dir.join("vsam_coverage.png");
    plot::line_chart(
        &p,
        "Pairs seen of possible during the random exploration",
        "exploration step",
        "pairs seen / pairs possible",
        &[Series {
            name: "coverage",
            points: out
                .coverage
                .iter()
                .enumerate()
                .map(|(i, c)| ((i + 1) as f64, *c as f64 / possible))
                .collect(),
            band: None,
        }],
    )?;
    files.push(p);
    crate::cli::write_atomic(
        &dir.join("vsam_table1.md"),
        out.table1.to_markdown().as_bytes(),
    )?;
    crate::cli::write_atomic(&dir.join("vsam_table1.csv"), out.table1.to_csv().as_bytes())?;
    Ok(files)
}

/// Draws the NXT controllers' mean total reward (with its 95% interval as a band) against the
/// sonar's specular limit: `sweep` holds, per limit in degrees, each controller's row.
pub fn nxt_sweep(
    sweep: &[(f64, Vec<(Controller, crate::nxt_exp::NxtRow)>)],
    path: &Path,
) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let series: Vec<Series<'_>> = Controller::ALL
        .iter()
        .map(|c| {
            let rows: Vec<(f64, crate::stats::Summary)> = sweep
                .iter()
                .filter_map(|(deg, rows)| {
                    rows.iter()
                        .find(|(k, _)| k == c)
                        .map(|(_, r)| (*deg, r.totals))
                })
                .collect();
            Series {
                name: c.name(),
                points: rows.iter().map(|(d, s)| (*d, s.mean)).collect(),
                band: Some(
                    rows.iter()
                        .map(|(d, s)| (*d, s.mean - s.ci95, s.mean + s.ci95))
                        .collect(),
                ),
            }
        })
        .collect();
    plot::line_chart(
        path,
        "Mean total reward (95% interval) against the sonar's specular limit",
        "specular limit, degrees of incidence",
        "total reward over 800 iterations",
        &series,
    )?;
    Ok(path.to_path_buf())
}

/// Draws the exploration curve: wall touches per 1,000 steps (greedy and random, mean and 95%
/// interval over the seeds) and the pairs seen against the number of exploration actions.
pub fn vsam_exploration(
    curve: &[(u64, crate::vsam_exp::VsamSpread)],
    dir: &Path,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let series = |key: &'static str, name: &'static str| -> Result<Series<'static>, String> {
        let mut points = Vec::new();
        let mut band = Vec::new();
        for (n, sp) in curve {
            let s = sp.get(key).ok_or(format!("no field {key}"))?;
            let half = if s.ci95.is_finite() { s.ci95 } else { 0.0 };
            points.push((*n as f64, s.mean));
            band.push((*n as f64, s.mean - half, s.mean + half));
        }
        Ok(Series {
            name,
            points,
            band: Some(band),
        })
    };
    let mut files = Vec::new();
    let p = dir.join("vsam_exploration_touches.png");
    plot::line_chart(
        &p,
        "Wall touches after more exploration (mean, 95% interval over seeds)",
        "exploration actions",
        "wall touches per 1,000 steps",
        &[
            series("greedy_touches_per_1000", "greedy")?,
            series("random_touches_per_1000", "random")?,
        ],
    )?;
    files.push(p);
    let p = dir.join("vsam_exploration_cells.png");
    plot::line_chart(
        &p,
        "Ground covered after more exploration (mean, 95% interval over seeds)",
        "exploration actions",
        "distinct 10 cm cells per 100-step start",
        &[
            series("greedy_cells_per_start", "greedy")?,
            series("random_cells_per_start", "random")?,
        ],
    )?;
    files.push(p);
    Ok(files)
}

/// The reward per iteration of a set of runs as a curve: the mean over the runs of each run's
/// mean reward over a 25-iteration window, every 5 iterations, with a band of one s.d. over the
/// runs.
pub fn reward_curve<'a>(name: &'a str, rs: &[NxtRun]) -> Series<'a> {
    let window = 25usize;
    let iters = rs.iter().map(|r| r.rewards.len()).min().unwrap_or(0);
    let mut points = Vec::new();
    let mut band = Vec::new();
    for t in (window..=iters).step_by(5) {
        let per_run: Vec<f64> = rs
            .iter()
            .map(|r| r.rewards[t - window..t].iter().sum::<f64>() / window as f64)
            .collect();
        let s = crate::stats::Summary::of(&per_run);
        points.push((t as f64, s.mean));
        band.push((t as f64, s.mean - s.sd, s.mean + s.sd));
    }
    Series {
        name,
        points,
        band: Some(band),
    }
}

/// Writes the NXT figures: learning curves (mean and a band of one standard deviation over the
/// runs, in a moving window of 25 iterations) and the codebooks of a QSOMa and a QSOMb run.
pub fn nxt(
    runs: &[ControllerRuns],
    dir: &Path,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let mut files = Vec::new();
    let series: Vec<Series<'_>> = runs
        .iter()
        .map(|(c, rs)| reward_curve(c.name(), rs))
        .collect();
    for (pair, name) in [
        ([0usize, 1], "nxt_curves_q.png"),
        ([2, 3], "nxt_curves_qsom.png"),
        ([4, 5], "nxt_curves_qt.png"),
    ] {
        let chosen: Vec<Series<'_>> = pair
            .iter()
            .filter_map(|i| series.get(*i))
            .map(|s| Series {
                name: s.name,
                points: s.points.clone(),
                band: s.band.clone(),
            })
            .collect();
        let p = dir.join(name);
        plot::line_chart(
            &p,
            "Reward per iteration (mean and one s.d. over runs, 25-iteration window)",
            "iteration",
            "reward per iteration",
            &chosen,
        )?;
        files.push(p);
    }
    for (c, name, labels) in [
        (
            Controller::QSomA,
            "nxt_codebook_qsoma.png",
            vec!["sonar", "bump L", "bump R", "motor L", "motor R"],
        ),
        (
            Controller::QSomB,
            "nxt_codebook_qsomb.png",
            vec!["sonar", "bump L", "bump R"],
        ),
    ] {
        if let Some((_, rs)) = runs.iter().find(|(k, _)| *k == c)
            && let Some(cb) = &rs[0].codebook
        {
            let p = dir.join(name);
            plot::heatmap(
                &p,
                &format!("{} codebook after 800 iterations (scaled inputs)", c.name()),
                cb,
                "unit",
                &labels,
            )?;
            files.push(p);
        }
    }
    Ok(files)
}

/// Writes the Ko figures of one run, named `ko_{name}_*.png`: the Q map (Fig. 4), the greedy
/// paths (Fig. 5), the SVM's action preference over the whole arena (Fig. 6), the good/bad
/// sensor classification (Fig. 7).
pub fn ko(
    out: &KoOutcome,
    name: &str,
    dir: &Path,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let cfg = KoConfig::paper()?;
    let r = &out.result;
    let mut files = Vec::new();
    let (cols, rows) = (10usize, 10usize);
    // Rows drawn from the top: grid row 9 (north) first.
    let mut arrows = vec![Vec::new(); rows * cols];
    for (s, cell) in r.cells.iter().enumerate() {
        let (c, gr) = (cell.index() % cols, cell.index() / cols);
        let drawn = (rows - 1 - gr) * cols + c;
        let row = r.table.row(StateId::new(s))?;
        arrows[drawn] = [90.0f64, 0.0, -90.0, 180.0]
            .iter()
            .zip(row)
            .map(|(d, q)| (d.to_radians(), *q))
            .collect();
    }
    let p = dir.join(format!("ko_{name}_q_map.png"));
    plot::arrow_grid(
        &p,
        "Learned Q-values per cell (black high; Fig. 4)",
        rows,
        cols,
        &arrows,
        |i| {
            let (rr, c) = (rows - 1 - i / cols, i % cols);
            format!("{c},{rr}")
        },
    )?;
    files.push(p);
    let base = |scale: f64| -> Result<TopDown, Box<dyn std::error::Error>> {
        Ok(TopDown::new(&cfg.arena, scale)?
            .region(&cfg.light, [255, 230, 120])
            .region(&cfg.goal, [150, 220, 150]))
    };
    let img = base(3.0)?
        .trajectory(&out.tabular_path, [200, 120, 120])
        .trajectory(&out.svm_path, [0, 90, 200])
        .robot(&cfg.start, cfg.radius, [0, 0, 0])
        .finish();
    let p = dir.join(format!("ko_{name}_paths.png"));
    plot::save_rgb(&img, &p)?;
    files.push(p);
    // The preference map: each point coloured by the SVMs' best action.
    let colours = [
        [0u8, 114, 178],
        [213, 94, 0],
        [0, 158, 115],
        [204, 121, 167],
    ];
    let scale = 2.0;
    let mut pic = base(scale)?.finish();
    let (w, h) = (pic.width(), pic.height());
    let mut pixels = pic.pixels().to_vec();
    for y in 0..h {
        for x in 0..w {
            let (px, py) = (x as f64 / scale, cfg.arena.height() - y as f64 / scale);
            let p = robot_model::Point::new(px, py);
            if !cfg.arena.is_free(&p) {
                continue;
            }
            let f = qlearn_svm::ko::features(&cfg, px, py);
            let a = r.generalizer.greedy(f.as_slice())?.index();
            let i = 3 * (y * w + x);
            let light = cfg.light.contains(&p) || cfg.goal.contains(&p);
            for k in 0..3 {
                let c = colours[a][k] as f64;
                pixels[i + k] = if light {
                    (0.6 * c + 0.4 * pixels[i + k] as f64) as u8
                } else {
                    c as u8
                };
            }
        }
    }
    pic = robot_model::RgbImage::from_pixels(w, h, pixels)?;
    let p = dir.join(format!("ko_{name}_preference.png"));
    plot::save_rgb(&pic, &p)?;
    files.push(p);
    let good: Vec<(f64, f64)> = out
        .readings
        .iter()
        .filter(|(_, g)| *g)
        .map(|(r, _)| (r[1], r[3]))
        .collect();
    let bad: Vec<(f64, f64)> = out
        .readings
        .iter()
        .filter(|(_, g)| !*g)
        .map(|(r, _)| (r[1], r[3]))
        .collect();
    let p = dir.join(format!("ko_{name}_sensors.png"));
    plot::scatter2(
        &p,
        "Sensor readings classified good / bad (Fig. 7)",
        ("front IR reading", "temperature"),
        [("good", &good), ("bad", &bad)],
    )?;
    files.push(p);
    Ok(files)
}

/// Writes the Ko protocol curve: success of the SVM and the tabular policy from the random starts
/// against the episodes run after the first success before the SVMs are fitted (mean and 95%
/// interval over the seeds, clipped to [0, 100]), per protocol.
pub fn ko_curve(study: &KoStudy, dir: &Path) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let mut series = Vec::new();
    let names = [
        ["paper protocol: SVM", "paper protocol: tabular"],
        ["exploring starts: SVM", "exploring starts: tabular"],
    ];
    for (p, names) in study.protocols.iter().zip(names) {
        for (key, name) in ["svm_success_rate", "tabular_success_rate"]
            .into_iter()
            .zip(names)
        {
            let mut points = Vec::new();
            let mut band = Vec::new();
            let mut order: Vec<usize> = (0..p.after_goal.len()).collect();
            order.sort_by_key(|i| p.after_goal[*i]);
            for i in order {
                let x = ((p.after_goal[i] + 1) as f64).log10();
                if let Some((_, s)) = crate::ko_exp::summarize(&p.numbers[i])
                    .into_iter()
                    .find(|(k, _)| *k == key)
                {
                    let ci = if s.ci95.is_finite() { s.ci95 } else { 0.0 };
                    points.push((x, 100.0 * s.mean));
                    band.push((
                        x,
                        (100.0 * (s.mean - ci)).max(0.0),
                        (100.0 * (s.mean + ci)).min(100.0),
                    ));
                }
            }
            if !points.is_empty() {
                series.push(Series {
                    name,
                    points,
                    band: Some(band),
                });
            }
        }
    }
    let p = dir.join("ko_protocol_curve.png");
    plot::line_chart(
        &p,
        "Success from random starts vs episodes before the fit (mean, 95% interval over seeds)",
        "log10(1 + episodes after the first success); 0 = the paper's protocol",
        "success (%)",
        &series,
    )?;
    Ok(vec![p])
}

/// Draws series of mean and 95% band: `lines` holds per series its name and (x, summary)
/// points.
fn summary_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    lines: &[(String, Vec<(f64, crate::stats::Summary)>)],
) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let series: Vec<Series<'_>> = lines
        .iter()
        .map(|(name, pts)| Series {
            name,
            points: pts.iter().map(|(x, s)| (*x, s.mean)).collect(),
            band: Some(
                pts.iter()
                    .map(|(x, s)| {
                        let h = if s.ci95.is_finite() { s.ci95 } else { 0.0 };
                        (*x, s.mean - h, s.mean + h)
                    })
                    .collect(),
            ),
        })
        .collect();
    plot::line_chart(path, title, x_label, y_label, &series)?;
    Ok(path.to_path_buf())
}

/// Writes the figures of the NXT study's open questions (docs/reproductions/nxt-open-questions.md)
/// into `dir`: for the pollution question, the total reward and the map's measures at the last
/// probe against the motor components' weight (a line per controller and SOM schedule), and the
/// sonar's quantization error over training; for the scalability question, the total reward and
/// the states used against the number of sonars. Bands are 95% intervals of the mean.
pub fn nxt_open(
    study: &crate::nxt_open::OpenStudy,
    dir: &Path,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    use crate::nxt_open::{Cell, Probe, QSchedule, Rule, SomSchedule, mean_churn};
    let mut files = Vec::new();
    let label = |r: &crate::nxt_open::SomRow| {
        if r.q_schedule == QSchedule::Paper {
            format!("SOM lr {}", r.schedule_name())
        } else {
            format!("SOM lr {}; {}", r.schedule_name(), r.q_schedule_name())
        }
    };
    let by_weight = |rule: Rule, f: &dyn Fn(&Cell) -> Option<crate::stats::Summary>| {
        let mut lines: Vec<(String, Vec<(f64, crate::stats::Summary)>)> = Vec::new();
        for (row, cell) in study.pollution.iter().filter(|(r, _)| r.rule == rule) {
            let name = label(row);
            let point = f(cell).map(|s| (row.motor_weight.unwrap_or(0.0), s));
            match lines.iter_mut().find(|(n, _)| *n == name) {
                Some((_, pts)) => pts.extend(point),
                None => lines.push((name, point.into_iter().collect())),
            }
        }
        lines
    };
    let weight_axis = "motor components' weight (x the study's 100/1800 scaling)";
    type Measure = (&'static str, &'static str, &'static str, fn(&Probe) -> f64);
    let measures: [Measure; 5] = [
        (
            "open_pollution_forward_units",
            "units that win the inputs after a forward move (it. 800)",
            "distinct winners after forward, last 100 inputs",
            |p| p.units_per_action[0] as f64,
        ),
        (
            "open_pollution_sonar_qe",
            "sonar quantization error at iteration 800",
            "sonar QE, % of 255 cm",
            |p| p.quantization_error[0],
        ),
        (
            "open_pollution_motor_share",
            "motors' share of the codebook's variance (it. 800)",
            "share of variance across the 36 units",
            |p| p.variance_share[2],
        ),
        (
            "open_pollution_sonar_units",
            "units told apart from their nearest by the sonar (it. 800)",
            "units separated by the sonar",
            |p| p.separated_by[0] as f64,
        ),
        (
            "open_pollution_motor_units",
            "units told apart from their nearest by the motors (it. 800)",
            "units separated by the motors",
            |p| p.separated_by[2] as f64,
        ),
    ];
    for (rule, tag, name) in [
        (Rule::Smith, "qsoma", "QSOMa"),
        (Rule::Touzet, "qta", "QTa"),
    ] {
        files.push(summary_chart(
            &dir.join(format!("open_pollution_reward_{tag}.png")),
            &format!("{name}: total reward over 800 iterations against the motor weight"),
            weight_axis,
            "total reward",
            &by_weight(rule, &|c| Some(c.totals())),
        )?);
        for (file, title, y, f) in measures {
            files.push(summary_chart(
                &dir.join(format!("{file}_{tag}.png")),
                &format!("{name}: {title}"),
                weight_axis,
                y,
                &by_weight(rule, &|c| c.last_probe(|p| Some(f(p)))),
            )?);
        }
        files.push(summary_chart(
            &dir.join(format!("open_pollution_churn_{tag}.png")),
            &format!("{name}: inputs whose state changed since the last probe (mean over probes)"),
            weight_axis,
            "share of the window's inputs",
            &by_weight(rule, &|c| {
                let v: Option<Vec<f64>> = c.runs.iter().map(mean_churn).collect();
                v.filter(|v| !v.is_empty())
                    .map(|v| crate::stats::Summary::of(&v))
            }),
        )?);
    }
    for (rule, file, name) in [
        (Rule::Smith, "open_training_qsoma.png", "QSOMa"),
        (Rule::Touzet, "open_training_qta.png", "QTa"),
    ] {
        let lines: Vec<(String, Vec<(f64, crate::stats::Summary)>)> = study
            .pollution
            .iter()
            .filter(|(r, _)| {
                r.rule == rule
                    && r.schedule == SomSchedule::Paper
                    && r.q_schedule == QSchedule::Paper
            })
            .map(|(r, cell)| {
                let k = cell.runs.iter().map(|x| x.probes.len()).min().unwrap_or(0);
                let pts = (0..k)
                    .filter_map(|i| {
                        let s = cell.probe(i, |p| Some(p.quantization_error[0]))?;
                        Some((cell.runs[0].probes[i].step as f64, s))
                    })
                    .collect();
                (format!("motors x{}", r.motor_weight.unwrap_or(0.0)), pts)
            })
            .collect();
        files.push(summary_chart(
            &dir.join(file),
            &format!("{name} (the study's schedule): sonar quantization error over training"),
            "iteration",
            "sonar QE over the last 100 inputs, % of 255 cm",
            &lines,
        )?);
    }
    let by_sonars = |f: &dyn Fn(&Cell) -> crate::stats::Summary| {
        let mut lines: Vec<(String, Vec<(f64, crate::stats::Summary)>)> = Vec::new();
        for cell in &study.scaling {
            let point = (cell.world.sonars as f64, f(cell));
            match lines.iter_mut().find(|(n, _)| *n == cell.row) {
                Some((_, pts)) => pts.push(point),
                None => lines.push((cell.row.clone(), vec![point])),
            }
        }
        lines
    };
    files.push(summary_chart(
        &dir.join("open_scaling_reward.png"),
        "Total reward over 800 iterations against the number of sonars",
        "sonars (0, +-30, +-60 degrees)",
        "total reward",
        &by_sonars(&Cell::totals),
    )?);
    files.push(summary_chart(
        &dir.join("open_scaling_states.png"),
        "States used in a run against the number of sonars",
        "sonars (0, +-30, +-60 degrees)",
        "distinct states in 800 iterations",
        &by_sonars(&Cell::states_used),
    )?);
    Ok(files)
}
