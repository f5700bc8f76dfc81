//! Figures as PNG files with plotters, in an embedded DejaVu font (no system fonts needed).

use plotters::prelude::*;
use robot_model::RgbImage;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// The result of drawing a figure.
pub type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Registers the embedded font once; every figure calls it.
pub fn init_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .unwrap_or_else(|_| panic!("the embedded DejaVu font is a valid font"));
    });
}

/// Colours for up to six series (colour-blind safe, Okabe-Ito).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];

/// Writes an RGB picture (a top-down view) as PNG.
pub fn save_rgb(img: &RgbImage, path: &Path) -> PlotResult {
    let root =
        BitMapBackend::new(path, (img.width() as u32, img.height() as u32)).into_drawing_area();
    for y in 0..img.height() {
        for x in 0..img.width() {
            let [r, g, b] = img.get(x, y).expect("inside the image");
            root.draw_pixel((x as i32, y as i32), &RGBColor(r, g, b))?;
        }
    }
    root.present()?;
    Ok(())
}

/// Writes a map picture with som-plot: `{name}.png` (default picture: 24 pixels a cell,
/// viridis, a scale bar) and `{name}.csv` (the numbers) in `dir`, each atomically; a U-matrix
/// also `{name}_borders.csv`. Returns the PNG's path.
pub fn map_picture(
    dir: &Path,
    name: &str,
    picture: MapPicture<'_>,
) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let (mut png, mut csv) = (Vec::new(), Vec::new());
    let options = som_plot::Picture::default();
    match picture {
        MapPicture::UMatrix(u) => {
            u.write_png(&mut png, &options)?;
            u.write_csv(&mut csv)?;
            let mut borders = Vec::new();
            u.write_borders_csv(&mut borders)?;
            crate::cli::write_atomic(&dir.join(format!("{name}_borders.csv")), &borders)?;
        }
        MapPicture::Values(v) => {
            v.write_png(&mut png, &options)?;
            v.write_csv(&mut csv)?;
        }
    }
    crate::cli::write_atomic(&dir.join(format!("{name}.csv")), &csv)?;
    let path = dir.join(format!("{name}.png"));
    crate::cli::write_atomic(&path, &png)?;
    Ok(path)
}

/// What [`map_picture`] draws.
pub enum MapPicture<'a> {
    /// A U-matrix, with the borders between units.
    UMatrix(&'a som_plot::UMatrix),
    /// One value a unit (hits, a component plane).
    Values(&'a som_plot::UnitValues),
}

/// One line of a line chart, with an optional band (x, low, high) drawn under it.
pub struct Series<'a> {
    /// The legend.
    pub name: &'a str,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// A band around the line.
    pub band: Option<Vec<(f64, f64, f64)>>,
}

/// A line chart with axis labels, a title and a legend.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> PlotResult {
    init_fonts();
    let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for s in series {
        for (x, y) in &s.points {
            (x0, x1, y0, y1) = (x0.min(*x), x1.max(*x), y0.min(*y), y1.max(*y));
        }
        for (_, lo, hi) in s.band.iter().flatten() {
            (y0, y1) = (y0.min(*lo), y1.max(*hi));
        }
    }
    if x0 >= x1 {
        x1 = x0 + 1.0;
    }
    if y0 >= y1 {
        y1 = y0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()?;
    for (i, s) in series.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        if let Some(band) = &s.band {
            let mut poly: Vec<(f64, f64)> = band.iter().map(|(x, _, hi)| (*x, *hi)).collect();
            poly.extend(band.iter().rev().map(|(x, lo, _)| (*x, *lo)));
            chart.draw_series(std::iter::once(Polygon::new(poly, c.mix(0.18).filled())))?;
        }
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(2)))?
            .label(s.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::LowerRight)
        .draw()?;
    root.present()?;
    Ok(())
}

/// Small gray images in a grid (`grid_rows x grid_cols` of them, each `img_cols x img_rows`
/// values in [0, 1], 1 drawn black), with a title: a SOM codebook.
pub fn image_grid(
    path: &Path,
    title: &str,
    images: &[Vec<f32>],
    grid: (usize, usize),
    img: (usize, usize),
) -> PlotResult {
    init_fonts();
    let (grid_rows, grid_cols) = grid;
    let (img_cols, img_rows) = img;
    let px = 5; // pixels per cell
    let gap = 6;
    let (w, h) = (
        grid_cols * (img_cols * px + gap) + gap,
        grid_rows * (img_rows * px + gap) + gap + 40,
    );
    let root = BitMapBackend::new(path, (w as u32, h as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    root.draw(&Text::new(title, (gap as i32, 8), ("sans-serif", 20)))?;
    for (u, image) in images.iter().enumerate().take(grid_rows * grid_cols) {
        let (gr, gc) = (u / grid_cols, u % grid_cols);
        let (ox, oy) = (
            gap + gc * (img_cols * px + gap),
            40 + gap + gr * (img_rows * px + gap),
        );
        for (i, v) in image.iter().enumerate().take(img_cols * img_rows) {
            let level = (255.0 * (1.0 - v.clamp(0.0, 1.0))) as u8;
            let (cx, cy) = (ox + (i % img_cols) * px, oy + (i / img_cols) * px);
            root.draw(&Rectangle::new(
                [(cx as i32, cy as i32), ((cx + px) as i32, (cy + px) as i32)],
                RGBColor(level, level, level).filled(),
            ))?;
        }
        root.draw(&Rectangle::new(
            [
                (ox as i32 - 1, oy as i32 - 1),
                ((ox + img_cols * px) as i32, (oy + img_rows * px) as i32),
            ],
            RGBColor(120, 120, 120),
        ))?;
    }
    root.present()?;
    Ok(())
}

/// A heat map of `values` (rows x cols), each cell coloured from white (the minimum) to dark
/// blue (the maximum), with row and column labels.
pub fn heatmap(
    path: &Path,
    title: &str,
    values: &[Vec<f64>],
    row_label: &str,
    col_labels: &[&str],
) -> PlotResult {
    init_fonts();
    let rows = values.len();
    let cols = col_labels.len();
    let (lo, hi) = values
        .iter()
        .flatten()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    let span = if hi > lo { hi - lo } else { 1.0 };
    let (cw, ch) = (90, 14);
    let (left, top) = (70, 60);
    let root = BitMapBackend::new(
        path,
        (
            (left + cols * cw + 20) as u32,
            (top + rows * ch + 40) as u32,
        ),
    )
    .into_drawing_area();
    root.fill(&WHITE)?;
    root.draw(&Text::new(title, (10, 8), ("sans-serif", 18)))?;
    root.draw(&Text::new(
        format!("colour: {lo:.1} (white) to {hi:.1} (blue)"),
        (10, 32),
        ("sans-serif", 13),
    ))?;
    for (c, l) in col_labels.iter().enumerate() {
        root.draw(&Text::new(
            l.to_string(),
            ((left + c * cw + 4) as i32, (top - 14) as i32),
            ("sans-serif", 12),
        ))?;
    }
    root.draw(&Text::new(
        row_label,
        (8, (top - 14) as i32),
        ("sans-serif", 12),
    ))?;
    for (r, row) in values.iter().enumerate() {
        root.draw(&Text::new(
            format!("{r}"),
            (20, (top + r * ch) as i32),
            ("sans-serif", 11),
        ))?;
        for (c, v) in row.iter().enumerate().take(cols) {
            let t = (v - lo) / span;
            let colour = RGBColor(
                (255.0 - 230.0 * t) as u8,
                (255.0 - 180.0 * t) as u8,
                (255.0 - 80.0 * t) as u8,
            );
            let (x, y) = ((left + c * cw) as i32, (top + r * ch) as i32);
            root.draw(&Rectangle::new(
                [(x, y), (x + cw as i32 - 2, y + ch as i32 - 2)],
                colour.filled(),
            ))?;
        }
    }
    root.present()?;
    Ok(())
}

/// Arrows from the centres of a grid of cells, each shaded by a value: black for the largest
/// of the figure, white for the smallest. `arrows[cell]` lists (direction in radians, counter-
/// clockwise from east, value) or is empty for a cell with nothing to show.
pub fn arrow_grid(
    path: &Path,
    title: &str,
    rows: usize,
    cols: usize,
    arrows: &[Vec<(f64, f64)>],
    cell_label: impl Fn(usize) -> String,
) -> PlotResult {
    init_fonts();
    let s = 64usize;
    let top = 40usize;
    let root = BitMapBackend::new(path, ((cols * s + 10) as u32, (rows * s + top + 10) as u32))
        .into_drawing_area();
    root.fill(&WHITE)?;
    root.draw(&Text::new(title, (8, 8), ("sans-serif", 18)))?;
    let (lo, hi) = arrows
        .iter()
        .flatten()
        .fold((f64::MAX, f64::MIN), |(a, b), (_, v)| {
            (a.min(*v), b.max(*v))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    for (cell, list) in arrows.iter().enumerate().take(rows * cols) {
        let (r, c) = (cell / cols, cell % cols);
        let (cx, cy) = ((5 + c * s + s / 2) as f64, (top + r * s + s / 2) as f64);
        root.draw(&Rectangle::new(
            [
                ((5 + c * s) as i32, (top + r * s) as i32),
                ((5 + (c + 1) * s) as i32, (top + (r + 1) * s) as i32),
            ],
            RGBColor(220, 220, 220),
        ))?;
        if list.is_empty() {
            continue;
        }
        root.draw(&Text::new(
            cell_label(cell),
            ((7 + c * s) as i32, (top + r * s + 2) as i32),
            ("sans-serif", 9),
        ))?;
        for (dir, v) in list {
            let t = (v - lo) / span;
            let level = (230.0 * (1.0 - t)) as u8;
            let colour = RGBColor(level, level, level);
            let len = 0.38 * s as f64;
            let (ex, ey) = (cx + len * dir.cos(), cy - len * dir.sin());
            root.draw(&PathElement::new(
                vec![(cx as i32, cy as i32), (ex as i32, ey as i32)],
                colour.stroke_width(3),
            ))?;
            let head = |a: f64| (ex - 7.0 * (dir + a).cos(), ey + 7.0 * (dir + a).sin());
            let (h1, h2) = (head(0.5), head(-0.5));
            root.draw(&Polygon::new(
                vec![
                    (ex as i32, ey as i32),
                    (h1.0 as i32, h1.1 as i32),
                    (h2.0 as i32, h2.1 as i32),
                ],
                colour.filled(),
            ))?;
        }
    }
    root.present()?;
    Ok(())
}

/// A scatter of 2-D points in two classes, with axis labels and a legend.
pub fn scatter2(
    path: &Path,
    title: &str,
    labels: (&str, &str),
    classes: [(&str, &[(f64, f64)]); 2],
) -> PlotResult {
    init_fonts();
    let root = BitMapBackend::new(path, (760, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let all = classes.iter().flat_map(|(_, p)| p.iter());
    let (x0, x1, y0, y1) = all.fold(
        (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
        |(a, b, c, d), (x, y)| (a.min(*x), b.max(*x), c.min(*y), d.max(*y)),
    );
    let (px, py) = (0.05 * (x1 - x0).max(1.0), 0.05 * (y1 - y0).max(1.0));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d((x0 - px)..(x1 + px), (y0 - py)..(y1 + py))?;
    chart
        .configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .label_style(("sans-serif", 14))
        .draw()?;
    for (i, (name, pts)) in classes.iter().enumerate() {
        let c = PALETTE[i];
        chart
            .draw_series(
                pts.iter()
                    .map(|(x, y)| Circle::new((*x, *y), 4, c.filled())),
            )?
            .label(*name)
            .legend(move |(x, y)| Circle::new((x + 8, y), 5, c.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()?;
    root.present()?;
    Ok(())
}
