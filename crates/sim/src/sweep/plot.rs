//! The Pareto plot of a sweep: RMS joint error against RMS torque, one point per evaluated
//! variant labelled with its k, the front joined by a line with filled markers, the dominated
//! variants hollow, the base design a black cross; each axis logarithmic when its values span
//! more than a factor of 10.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::summary::SweepReport;
use crate::SimError;
use crate::plot::{COLORS, tick_label};

/// Above this ratio of largest to smallest value, an axis is logarithmic.
const LOG_RATIO: f64 = 10.0;

/// What the plot shows.
struct Points {
    /// (k, RMS torque, RMS error) of the front, by increasing torque.
    front: Vec<(usize, f64, f64)>,
    /// The other evaluated variants.
    dominated: Vec<(usize, f64, f64)>,
    /// The base design.
    base: Option<(f64, f64)>,
}

/// Writes the Pareto plot of `report` to `path` (SVG).
pub fn write(path: &Path, report: &SweepReport, title: &str) -> Result<(), SimError> {
    let fail = |e: &dyn std::fmt::Display| SimError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut points = Points {
        front: Vec::new(),
        dominated: Vec::new(),
        base: report.base.point(),
    };
    for r in &report.variants {
        if let (Some(k), Some((x, y))) = (r.k, r.point()) {
            let list = if report.pareto.contains(&k) {
                &mut points.front
            } else {
                &mut points.dominated
            };
            list.push((k, x, y));
        }
    }
    points.front.sort_by(|a, b| a.1.total_cmp(&b.1));
    let all: Vec<(f64, f64)> = points
        .front
        .iter()
        .chain(&points.dominated)
        .map(|&(_, x, y)| (x, y))
        .chain(points.base)
        .collect();
    let canvas = SVGBackend::new(path, (900, 700)).into_drawing_area();
    canvas.fill(&WHITE).map_err(|e| fail(&e))?;
    let root = canvas.titled(title, ("sans-serif", 20)).map_err(|e| fail(&e))?;
    let (x0, x1, log_x) = axis(all.iter().map(|p| p.0));
    let (y0, y1, log_y) = axis(all.iter().map(|p| p.1));
    match (log_x, log_y) {
        (false, false) => chart(&canvas, &root, x0..x1, y0..y1, &points),
        (true, false) => chart(&canvas, &root, (x0..x1).log_scale(), y0..y1, &points),
        (false, true) => chart(&canvas, &root, x0..x1, (y0..y1).log_scale(), &points),
        (true, true) => chart(
            &canvas,
            &root,
            (x0..x1).log_scale(),
            (y0..y1).log_scale(),
            &points,
        ),
    }
    .map_err(|e| fail(&e))?;
    canvas.present().map_err(|e| fail(&e))
}

/// The range of an axis, padded, and whether it is logarithmic.
fn axis(values: impl Iterator<Item = f64>) -> (f64, f64, bool) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0, false);
    }
    if hi / lo > LOG_RATIO {
        let pad = (hi / lo).powf(0.06);
        (lo / pad, hi * pad, true)
    } else {
        let pad = ((hi - lo) * 0.08).max(hi * 0.02);
        ((lo - pad).max(0.0), hi + pad, false)
    }
}

/// Draws the chart into `root`, the labels (placed so as not to cover each other or the
/// points) onto `canvas` in pixels.
fn chart<X, Y>(
    canvas: &DrawingArea<SVGBackend<'_>, Shift>,
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    x: X,
    y: Y,
    points: &Points,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(root)
        .margin(20)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc("RMS torque (N m)")
        .y_desc("RMS joint error (rad)")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .y_labels(12)
        .x_labels(12)
        .draw()?;
    let front_color = COLORS[1];
    let other_color = COLORS[0];
    let label_font = ("sans-serif", 14).into_font();
    chart
        .draw_series(LineSeries::new(
            points.front.iter().map(|&(_, x, y)| (x, y)),
            front_color.stroke_width(2),
        ))?
        .label("Pareto front")
        .legend(move |(x, y)| {
            EmptyElement::at((x + 10, y))
                + PathElement::new(vec![(-10, 0), (10, 0)], front_color.stroke_width(2))
                + Circle::new((0, 0), 5, front_color.filled())
        });
    chart.draw_series(
        points
            .front
            .iter()
            .map(|&(_, x, y)| Circle::new((x, y), 5, front_color.filled())),
    )?;
    chart
        .draw_series(
            points
                .dominated
                .iter()
                .map(|&(_, x, y)| Circle::new((x, y), 5, other_color.stroke_width(2))),
        )?
        .label("dominated variant")
        .legend(move |(x, y)| Circle::new((x + 10, y), 5, other_color.stroke_width(2)));
    if let Some((x, y)) = points.base {
        chart
            .draw_series(std::iter::once(Cross::new((x, y), 9, BLACK.stroke_width(3))))?
            .label("base design")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    let pixel = |x: f64, y: f64| chart.backend_coord(&(x, y));
    let mut labels: Vec<(String, (i32, i32), RGBColor)> = Vec::new();
    if let Some((x, y)) = points.base {
        labels.push(("base".into(), pixel(x, y), BLACK));
    }
    for (list, color) in [(&points.front, front_color), (&points.dominated, other_color)] {
        labels.extend(list.iter().map(|&(k, x, y)| (k.to_string(), pixel(x, y), color)));
    }
    // The markers labels must not cover: the base design's cross is larger than a circle.
    let markers: Vec<((i32, i32), i32)> = labels
        .iter()
        .map(|l| (l.1, if l.2 == BLACK { CROSS_HALF } else { CIRCLE_HALF }))
        .collect();
    let mut placed: Vec<Rect> = Vec::new();
    for (text, at, color) in &labels {
        let rect = place_label(text, *at, &markers, &placed);
        canvas.draw(&Text::new(
            text.clone(),
            (rect.0, rect.1),
            label_font.clone().color(color),
        ))?;
        placed.push(rect);
    }
    Ok(())
}

/// A label's box in pixels: left, top, right, bottom.
type Rect = (i32, i32, i32, i32);

/// Half the size of a circle marker and of the base design's cross (px), with a margin.
const CIRCLE_HALF: i32 = 7;
const CROSS_HALF: i32 = 11;

/// The horizontal gap between two labels (px).
const LABEL_GAP: i32 = 6;

/// Label font size (px) and the width of one character in it.
const LABEL_HEIGHT: i32 = 14;
const CHAR_WIDTH: i32 = 8;

/// The box for `text` next to the point `at`: the first of the positions around it (nearest
/// first) that covers no marker (centre, half size) and no label placed before, else the one
/// that overlaps least.
fn place_label(text: &str, at: (i32, i32), markers: &[((i32, i32), i32)], placed: &[Rect]) -> Rect {
    let w = CHAR_WIDTH * text.chars().count() as i32;
    let h = LABEL_HEIGHT;
    let (x, y) = at;
    let offsets = [
        (7, -h - 3),
        (7, 3),
        (-7 - w, -h - 3),
        (-7 - w, 3),
        (9, -h / 2),
        (-9 - w, -h / 2),
        (-w / 2, -h - 9),
        (-w / 2, 9),
        (16, -h - 14),
        (16, 14),
        (-16 - w, -h - 14),
        (-16 - w, 14),
    ];
    let overlap = |a: &Rect, b: &Rect| {
        let dx = (a.2.min(b.2) - a.0.max(b.0)).max(0);
        let dy = (a.3.min(b.3) - a.1.max(b.1)).max(0);
        dx * dy
    };
    let cost = |r: &Rect| {
        let covered: i32 = markers
            .iter()
            .map(|&((px, py), half)| overlap(r, &(px - half, py - half, px + half, py + half)))
            .sum();
        // Labels keep a gap between them, so that "7" and "9" never read as "79".
        let gap = |p: &Rect| (p.0 - LABEL_GAP, p.1 - 2, p.2 + LABEL_GAP, p.3 + 2);
        covered + placed.iter().map(|p| overlap(r, &gap(p))).sum::<i32>()
    };
    let candidates = offsets.map(|(dx, dy)| (x + dx, y + dy, x + dx + w, y + dy + h));
    candidates
        .iter()
        .find(|r| cost(r) == 0)
        .or_else(|| candidates.iter().min_by_key(|r| cost(r)))
        .copied()
        .unwrap_or((x, y, x + w, y + h))
}

/// A tick label: a power of ten as `1e-4`, anything else as [`tick_label`] writes it.
fn tick(v: f64) -> String {
    let exponent = v.abs().log10().round();
    if v > 0.0 && (v / 10f64.powf(exponent) - 1.0).abs() < 1e-9 && !(-3.0..4.0).contains(&exponent) {
        format!("1e{exponent}")
    } else {
        tick_label(v)
    }
}
