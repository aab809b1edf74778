//! Log-log scatter plots of named series with their Pareto front, for the benchmarks.
//!
//! Drawn with `plotters` into an RGB buffer (bitmap backend, no encoder) and saved as an
//! opaque PNG through the `image` crate: white background, a title (one or more lines),
//! labelled log axes with 1-2-5 ticks and a light grid, one marker per series (a filled or
//! hollow circle in the series' colour), the Pareto front over all series as a red line, and
//! a legend beside the chart. Text is rendered by `ab_glyph` with the bundled DejaVu Sans
//! (`tests/assets/fonts/`, Bitstream Vera licence beside it), so no system font is needed.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, Context, Result};
use plotters::coord::combinators::{BindKeyPoints, IntoLogRange};
use plotters::coord::Shift;
use plotters::element::ComposedElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};

/// Size of the written PNG in pixels (width, height).
pub const SIZE: (u32, u32) = (1200, 760);
/// Width of the legend column at the right of the image.
const LEGEND_W: u32 = 290;
/// The family name the bundled font is registered under.
const FONT: &str = "sans-serif";
const FONT_TTF: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FRONT: RGBColor = RGBColor(220, 0, 0);
const TEXT: RGBColor = RGBColor(20, 20, 20);
const MARKER_RADIUS: i32 = 5;
/// plotters' ab_glyph layout puts vertically centred text a few pixels high: the legend
/// lowers its labels by this much to line them up with the markers.
const TEXT_DROP: i32 = 3;

/// Marker colours (RGB) for a plot's series, in order.
pub const PALETTE: [[u8; 3]; 8] = [
    [40, 40, 40],
    [30, 90, 200],
    [200, 60, 40],
    [40, 150, 60],
    [150, 60, 170],
    [200, 140, 30],
    [20, 160, 170],
    [120, 120, 120],
];

/// One named series of a plot: its points share a legend entry and a marker style.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text, e.g. "seed Taylor, per-pixel".
    pub label: String,
    /// Marker colour (RGB).
    pub colour: [u8; 3],
    /// Filled circle (true) or hollow circle (false).
    pub filled: bool,
    /// The (x, y) values. Points that a log axis cannot show (x or y not finite or <= 0) are
    /// left out of the plot and of its Pareto front.
    pub points: Vec<(f64, f64)>,
}

/// The texts of a plot.
#[derive(Clone, Copy, Debug)]
pub struct Labels<'a> {
    /// Title above the chart; each '\n' starts a new (smaller) line.
    pub title: &'a str,
    /// The x axis: quantity and unit, e.g. "GPU frame time (ms)".
    pub x: &'a str,
    /// The y axis: quantity and unit.
    pub y: &'a str,
}

/// Indices of the Pareto-optimal points, sorted by x: no other point is at most as large in
/// both x and y and smaller in one. Points with a NaN coordinate are never on the front.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let dominates =
        |q: (f64, f64), p: (f64, f64)| q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1);
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| {
            let p = points[i];
            !p.0.is_nan() && !p.1.is_nan() && !points.iter().any(|&q| dominates(q, p))
        })
        .collect();
    front.sort_by(|&a, &b| {
        let (p, q) = (points[a], points[b]);
        p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1))
    });
    front
}

/// Whether a log-log plot can show `p`.
fn drawable(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite() && p.0 > 0.0 && p.1 > 0.0
}

/// Registers the bundled font with plotters (once per process).
fn register_bundled_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, FONT_TTF).is_ok());
    ok.then_some(())
        .ok_or_else(|| anyhow!("the bundled font DejaVuSans.ttf does not parse"))
}

/// A log axis range around `values`: from the largest one-significant-digit number below the
/// smallest value (less 10 %) to the smallest one above the largest (plus 10 %); 1..10 when
/// there are no values.
fn log_range(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return 1.0..10.0;
    }
    let round = |v: f64, up: bool| {
        let unit = 10f64.powf(v.log10().floor());
        let digit = v / unit;
        unit * if up { digit.ceil() } else { digit.floor() }.max(1.0)
    };
    round(lo / 1.1, false)..round(hi * 1.1, true)
}

/// The labelled (bold) and grid-only (light) ticks of a log axis: 1..9, 1-2-5 or powers of
/// ten per decade as the range spans under one, up to 4.5, or more decades.
fn log_ticks(range: &Range<f64>) -> (Vec<f64>, Vec<f64>) {
    let span = (range.end / range.start).log10();
    let bold_digits: &[f64] = match span {
        s if s < 1.0 => &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
        s if s <= 4.5 => &[1.0, 2.0, 5.0],
        _ => &[1.0],
    };
    let all_digits = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    let (first, last) = (
        range.start.log10().floor() as i32,
        range.end.log10().ceil() as i32,
    );
    let inside = |v: &f64| *v >= range.start * (1.0 - 1e-9) && *v <= range.end * (1.0 + 1e-9);
    let ticks = |digits: &[f64]| -> Vec<f64> {
        (first..=last)
            .flat_map(|e| digits.iter().map(move |d| d * 10f64.powi(e)))
            .filter(inside)
            .collect()
    };
    (ticks(bold_digits), ticks(&all_digits))
}

/// A tick value as text: plain decimals from 0.001 to 99999, else scientific ("2e-5").
fn tick_label(v: &f64) -> String {
    if !(1e-3..1e5).contains(&v.abs()) {
        return format!("{v:e}");
    }
    let decimals = (-v.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// A series' marker at `at`: a circle in its colour, white inside when hollow (so a line
/// behind it does not fill it).
fn marker<'a, C>(at: C, series: &Series) -> Marker<'a, C> {
    let [r, g, b] = series.colour;
    let colour = RGBColor(r, g, b);
    let inside = if series.filled { colour } else { WHITE };
    EmptyElement::at(at)
        + Circle::new((0, 0), MARKER_RADIUS + 1, colour.filled())
        + Circle::new((0, 0), MARKER_RADIUS - 1, inside.filled())
}

type Marker<'a, C> =
    ComposedElement<C, BitMapBackend<'a>, Circle<(i32, i32), i32>, Circle<(i32, i32), i32>>;

/// Draws `series` on log-log axes with the Pareto front over all their points joined by a red
/// line, the `labels`, and a legend, and saves it to `path` as an RGB PNG of [`SIZE`].
/// Points a log axis cannot show are skipped; no points still gives a plot with axes.
pub fn save_pareto_plot(labels: &Labels, series: &[Series], path: &Path) -> Result<()> {
    register_bundled_font()?;
    let (w, h) = SIZE;
    let mut buffer = vec![255u8; w as usize * h as usize * 3];
    draw(&mut buffer, labels, series).context("drawing the plot")?;
    let image = image::RgbImage::from_raw(w, h, buffer)
        .ok_or_else(|| anyhow!("plot buffer does not match {w}x{h}"))?;
    image
        .save_with_format(path, image::ImageFormat::Png)
        .with_context(|| format!("writing {}", path.display()))
}

/// Draws the whole image into `buffer` (RGB, [`SIZE`]).
fn draw(buffer: &mut [u8], labels: &Labels, series: &[Series]) -> Result<()> {
    let root = BitMapBackend::with_buffer(buffer, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let title_lines = labels.title.lines().count() as u32;
    let (top, body) = root.split_vertically(16 + 28 * title_lines.max(1));
    draw_title(&top, labels.title)?;
    let (chart_area, legend_area) = body.split_horizontally(SIZE.0 - LEGEND_W);
    let points: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied().filter(drawable))
        .collect();
    let front: Vec<(f64, f64)> = pareto_front(&points)
        .into_iter()
        .map(|i| points[i])
        .collect();
    draw_chart(&chart_area, labels, series, &points, &front)?;
    draw_legend(&legend_area, series, !front.is_empty())?;
    root.present()?;
    Ok(())
}

/// The title, centred: the first line large, further lines (e.g. the adapter) smaller.
fn draw_title(area: &DrawingArea<BitMapBackend, Shift>, title: &str) -> Result<()> {
    let centre = area.dim_in_pixel().0 as i32 / 2;
    let mut y = 12;
    for (i, line) in title.lines().enumerate() {
        let size = if i == 0 { 24 } else { 17 };
        let style = TextStyle::from((FONT, size).into_font())
            .color(&TEXT)
            .pos(Pos::new(HPos::Center, VPos::Top));
        area.draw_text(line, &style, (centre, y))?;
        y += size + 8;
    }
    Ok(())
}

/// The axes, grid, front and markers.
fn draw_chart(
    area: &DrawingArea<BitMapBackend, Shift>,
    labels: &Labels,
    series: &[Series],
    points: &[(f64, f64)],
    front: &[(f64, f64)],
) -> Result<()> {
    let x_range = log_range(points.iter().map(|p| p.0));
    let y_range = log_range(points.iter().map(|p| p.1));
    let (x_bold, x_light) = log_ticks(&x_range);
    let (y_bold, y_light) = log_ticks(&y_range);
    let mut chart = ChartBuilder::on(area)
        .margin_left(10)
        .margin_right(20)
        .margin_top(10)
        .margin_bottom(10)
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d(
            x_range
                .log_scale()
                .with_key_points(x_bold)
                .with_light_points(x_light),
            y_range
                .log_scale()
                .with_key_points(y_bold)
                .with_light_points(y_light),
        )?;
    chart
        .configure_mesh()
        .x_desc(labels.x)
        .y_desc(labels.y)
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .label_style((FONT, 16).into_font().color(&TEXT))
        .axis_desc_style((FONT, 18).into_font().color(&TEXT))
        .bold_line_style(RGBColor(205, 205, 205))
        .light_line_style(RGBColor(238, 238, 238))
        .axis_style(TEXT)
        .draw()?;
    chart.draw_series(LineSeries::new(
        front.iter().copied(),
        FRONT.stroke_width(2),
    ))?;
    for s in series {
        chart.draw_series(
            s.points
                .iter()
                .copied()
                .filter(drawable)
                .map(|p| marker(p, s)),
        )?;
    }
    Ok(())
}

/// The legend: one row per series (marker and label), then the front's red line.
fn draw_legend(
    area: &DrawingArea<BitMapBackend, Shift>,
    series: &[Series],
    has_front: bool,
) -> Result<()> {
    let rows = series.len() + usize::from(has_front);
    if rows == 0 {
        return Ok(());
    }
    let (row_h, left, top) = (28, 8, 20);
    let width = area.dim_in_pixel().0 as i32 - 2 * left;
    let bottom = top + 10 + row_h * rows as i32;
    area.draw(&Rectangle::new(
        [(left, top), (left + width, bottom)],
        RGBColor(160, 160, 160),
    ))?;
    let text = TextStyle::from((FONT, 16).into_font())
        .color(&TEXT)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let row_y = |i: usize| top + 5 + row_h / 2 + row_h * i as i32;
    let (marker_x, text_x) = (left + 22, left + 44);
    for (i, s) in series.iter().enumerate() {
        area.draw(&marker((marker_x, row_y(i)), s))?;
        area.draw_text(&s.label, &text, (text_x, row_y(i) + TEXT_DROP))?;
    }
    if has_front {
        let y = row_y(series.len());
        area.draw(&PathElement::new(
            vec![(marker_x - 12, y), (marker_x + 12, y)],
            FRONT.stroke_width(2),
        ))?;
        area.draw_text("Pareto front", &text, (text_x, y + TEXT_DROP))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_keeps_only_undominated_points() {
        let pts = [(1.0, 5.0), (2.0, 2.0), (3.0, 3.0), (4.0, 1.0), (2.0, 6.0)];
        assert_eq!(pareto_front(&pts), vec![0, 1, 3]);
        assert_eq!(pareto_front(&[(f64::NAN, 0.0), (1.0, 1.0)]), vec![1]);
        assert!(pareto_front(&[]).is_empty());
    }

    #[test]
    fn ticks_are_one_two_five_and_labels_plain() {
        let (bold, light) = log_ticks(&(0.4..60.0));
        let text: Vec<String> = bold.iter().map(tick_label).collect();
        assert_eq!(text, ["0.5", "1", "2", "5", "10", "20", "50"]);
        assert_eq!(light.len(), 6 + 9 + 6, "0.4..0.9, 1..9, 10..60");
        assert_eq!(tick_label(&2e-5), "2e-5");
        assert_eq!(log_range([0.47, 52.0].into_iter()), 0.4..60.0);
    }

    /// Water-bench-like data: 3 sin/cos modes x 2 lighting modes x 6 grid sizes, plus points a
    /// log axis cannot show.
    fn synthetic() -> Vec<Series> {
        let modes = [
            ("seed Taylor", [0, 0, 0], 6.0),
            ("range-reduced", [0, 90, 220], 1.0),
            ("native", [0, 160, 60], 0.6),
        ];
        let mut series = Vec::new();
        for (m, &(name, colour, error)) in modes.iter().enumerate() {
            for (filled, lighting, cost) in [(false, "per-vertex", 1.0), (true, "per-pixel", 1.6)] {
                let points = (0..6)
                    .map(|k| {
                        let cells = 2f64.powi(k);
                        let x = 0.5 * cost * (1.0 + 0.1 * m as f64) * cells.powf(1.3);
                        let y = 30.0 * error / 6.0 / cells.powf(if filled { 1.6 } else { 1.0 });
                        (x, y.max(0.05))
                    })
                    .collect();
                series.push(Series {
                    label: format!("{name}, {lighting}"),
                    colour,
                    filled,
                    points,
                });
            }
        }
        series[0].points.extend([
            (0.0, 1.0),
            (-1.0, 2.0),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
        ]);
        series
    }

    /// Counts (dark, red) pixels of the chart column (left of the legend).
    fn chart_pixels(path: &Path) -> (usize, usize) {
        let img = image::open(path).unwrap();
        assert_eq!(img.color(), image::ColorType::Rgb8, "opaque RGB, no alpha");
        assert_eq!((img.width(), img.height()), SIZE);
        let rgb = img.to_rgb8();
        let chart = rgb
            .enumerate_pixels()
            .filter(|(x, _, _)| *x < SIZE.0 - LEGEND_W);
        chart.fold((0, 0), |(dark, red), (_, _, p)| {
            let [r, g, b] = p.0;
            let is_dark = r < 80 && g < 80 && b < 80;
            let is_red = r > 180 && g < 60 && b < 60;
            (dark + usize::from(is_dark), red + usize::from(is_red))
        })
    }

    const LABELS: Labels = Labels {
        title: "Lit water 640x360: RMS error against GPU frame time (6 grids per series)\n\
                llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan, llvmpipe Mesa 25.0.7-2 (LLVM 19.1.7))",
        x: "GPU frame time (ms)",
        y: "RMS error vs f64 reference (8-bit LSB)",
    };

    /// Writes `$TMPDIR/scene-tests-pareto-sample.png` (kept, to look at).
    #[test]
    fn plot_is_opaque_png_with_text_axes_and_front() {
        let path = std::env::temp_dir().join("scene-tests-pareto-sample.png");
        save_pareto_plot(&LABELS, &synthetic(), &path).unwrap();
        let (dark, red) = chart_pixels(&path);
        assert!(dark > 2000, "text, axes and markers: {dark} dark pixels");
        assert!(red > 200, "the Pareto front: {red} red pixels");
    }

    #[test]
    fn empty_plot_still_has_axes() {
        let path =
            std::env::temp_dir().join(format!("scene-tests-empty-{}.png", std::process::id()));
        save_pareto_plot(&LABELS, &[], &path).unwrap();
        let (dark, red) = chart_pixels(&path);
        std::fs::remove_file(&path).unwrap();
        assert!(dark > 1000, "title, axes and ticks: {dark} dark pixels");
        assert_eq!(red, 0, "no front without points");
    }

    #[test]
    fn unwritable_path_is_an_error() {
        let path = Path::new("/nonexistent-dir/plot.png");
        assert!(save_pareto_plot(&LABELS, &synthetic(), path).is_err());
    }
}
