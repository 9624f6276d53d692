//! The SVG figures of an analysis: `<name>_sigma.svg` (the closed loop's singular values and
//! γ), `<name>_specification.svg` (each function against its bound γ/|W|) and
//! `<name>_weights.svg` (each weight and its inverse). Log frequency, magnitudes in dB.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::Analysis;
use crate::SimError;
use crate::plot::COLORS;

/// Lowest magnitude drawn (dB): deeper notches are clipped so the scale stays readable.
const FLOOR_DB: f64 = -200.0;

/// One curve of a figure.
struct Line {
    label: Option<String>,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
    dashed: bool,
}

fn db(x: f64) -> f64 {
    (20.0 * x.log10()).max(FLOOR_DB)
}

fn line(
    label: Option<String>,
    omega: &[f64],
    values: &[f64],
    color: RGBColor,
    width: u32,
    dashed: bool,
) -> Line {
    Line {
        label,
        points: omega
            .iter()
            .zip(values)
            .filter(|(_, v)| v.is_finite() && **v > 0.0)
            .map(|(&w, &v)| (w, db(v)))
            .collect(),
        color,
        width,
        dashed,
    }
}

/// Writes the figures of `a` into `dir`; returns their paths. The specification and weights
/// figures are written only when the analysis has functions or weights.
pub fn write(dir: &Path, a: &Analysis) -> Result<Vec<PathBuf>, SimError> {
    let mut written = Vec::new();
    let title = format!(
        "{}: singular values of the closed loop (peak {:.4e} at {:.3e} rad/s)",
        a.name, a.closed_loop_peak.value, a.closed_loop_peak.frequency
    );
    let path = dir.join(format!("{}_sigma.svg", a.name));
    draw(
        &path,
        &title,
        &a.convention,
        &sigma_lines(a),
        SeriesLabelPosition::LowerLeft,
    )?;
    written.push(path);
    if !a.functions.is_empty() {
        let title = format!("{}: specification (each function against its bound)", a.name);
        let path = dir.join(format!("{}_specification.svg", a.name));
        draw(
            &path,
            &title,
            &a.convention,
            &specification_lines(a),
            SeriesLabelPosition::LowerLeft,
        )?;
        written.push(path);
    }
    if !a.weights.is_empty() {
        let title = format!("{}: weights and their inverses", a.name);
        let path = dir.join(format!("{}_weights.svg", a.name));
        draw(
            &path,
            &title,
            "",
            &weight_lines(a),
            SeriesLabelPosition::UpperRight,
        )?;
        written.push(path);
    }
    Ok(written)
}

/// Every singular value of the closed loop (σ̄ bold) and the γ line.
fn sigma_lines(a: &Analysis) -> Vec<Line> {
    let omega = a.omega();
    let gamma_line = vec![a.gamma; omega.len()];
    let mut sigma_lines = Vec::new();
    let count = a.closed_loop.values.first().map_or(0, Vec::len);
    for i in 0..count {
        let values: Vec<f64> = a.closed_loop.values.iter().map(|v| v[i]).collect();
        let label = match i {
            0 => Some("σ̄(T_zw)".to_string()),
            1 => Some("other σ_i(T_zw)".to_string()),
            _ => None,
        };
        let (color, width) = if i == 0 {
            (COLORS[0], 2)
        } else {
            (RGBColor(120, 120, 120), 1)
        };
        sigma_lines.push(line(label, omega, &values, color, width, false));
    }
    sigma_lines.push(line(
        Some(format!("γ = {:.4e}", a.gamma)),
        omega,
        &gamma_line,
        COLORS[1],
        2,
        true,
    ));
    sigma_lines
}

/// The specification view's curves, with their bounds drawn last.
fn specification_lines(a: &Analysis) -> Vec<Line> {
    let omega = a.omega();
    // Mixed sensitivity: S, KS, T, each with the bound γ σ̄(W⁻¹) that ‖W X‖∞ ≤ γ implies,
    // labelled γ/|W| (it is γ/min_i |w_i| for a diagonal weight). Weighted channels (MB-PD/H∞)
    // share one bound, γ. The bounds are drawn over the curves, so one a curve touches stays
    // visible.
    let mixed = a.kind == "mixed_sensitivity";
    let shown: Vec<_> = a
        .functions
        .iter()
        .filter(|f| !mixed || ["S", "KS", "T"].contains(&f.name.as_str()))
        .take(COLORS.len())
        .collect();
    let mut lines = Vec::new();
    let mut bounds = Vec::new();
    for (i, f) in shown.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        lines.push(line(
            Some(format!("σ̄({})", f.name)),
            omega,
            &f.curve,
            color,
            2,
            false,
        ));
        if mixed && let Some(bound) = &f.bound {
            let weight = match f.name.as_str() {
                "S" => "W_S",
                "KS" => "W_U",
                _ => "W_T",
            };
            bounds.push(line(Some(format!("γ/|{weight}|")), omega, bound, color, 2, true));
        }
    }
    if !mixed && let Some(bound) = shown.iter().find_map(|f| f.bound.as_ref()) {
        bounds.push(line(
            Some(format!("γ = {:.4e}", a.gamma)),
            omega,
            bound,
            BLACK,
            2,
            true,
        ));
    }
    lines.extend(bounds);
    lines
}

/// Each weight and its inverse (a unit weight once).
fn weight_lines(a: &Analysis) -> Vec<Line> {
    let omega = a.omega();
    let mut lines = Vec::new();
    for (i, w) in a.weights.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        // A unit weight is its own inverse: one line, labelled so.
        if w.magnitude.iter().all(|m| (m - 1.0).abs() <= 1e-12) {
            lines.push(line(
                Some(format!("|{}| = 1/|{}| = 1", w.name, w.name)),
                omega,
                &w.magnitude,
                color,
                2,
                false,
            ));
            continue;
        }
        let inverse: Vec<f64> = w.magnitude.iter().map(|m| 1.0 / m).collect();
        lines.push(line(
            Some(format!("|{}|", w.name)),
            omega,
            &w.magnitude,
            color,
            2,
            false,
        ));
        lines.push(line(
            Some(format!("1/|{}|", w.name)),
            omega,
            &inverse,
            color,
            2,
            true,
        ));
    }
    lines
}

fn draw(
    path: &Path,
    title: &str,
    caption: &str,
    lines: &[Line],
    legend: SeriesLabelPosition,
) -> Result<(), SimError> {
    let fail = |e: &dyn std::fmt::Display| SimError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, 0.0_f64, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in lines.iter().flat_map(|l| l.points.iter()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !(x0 > 0.0 && x1 > x0 && y0.is_finite()) {
        (x0, x1, y0, y1) = (1e-2, 1e2, -20.0, 20.0);
    }
    let pad = ((y1 - y0) * 0.05).max(1.0);
    let root = SVGBackend::new(path, (1000, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let root = root.titled(title, ("sans-serif", 18)).map_err(|e| fail(&e))?;
    let (chart_area, caption_area) = root.split_vertically(600);
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d((x0..x1).log_scale(), (y0 - pad)..(y1 + pad))
        .map_err(|e| fail(&e))?;
    chart
        .configure_mesh()
        .x_desc("ω (rad/s)")
        .y_desc("magnitude (dB)")
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(|e| fail(&e))?;
    for l in lines {
        let style = l.color.stroke_width(l.width);
        let drawn = if l.dashed {
            chart
                .draw_series(DashedLineSeries::new(l.points.iter().copied(), 8, 5, style))
                .map_err(|e| fail(&e))?
        } else {
            chart
                .draw_series(LineSeries::new(l.points.iter().copied(), style))
                .map_err(|e| fail(&e))?
        };
        if let Some(label) = &l.label {
            let style = l.color.stroke_width(l.width);
            // A dashed line's legend entry is two dashes; a solid one's two touching halves.
            let gap = if l.dashed { 6 } else { 0 };
            drawn.label(label.as_str()).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (10 - gap / 2, 0)], style)
                    + PathElement::new(vec![(10 + gap / 2, 0), (20, 0)], style)
            });
        }
    }
    chart
        .configure_series_labels()
        .position(legend)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| fail(&e))?;
    caption_area
        .draw_text(
            caption,
            &("sans-serif", 13).into_text_style(&caption_area),
            (70, 10),
        )
        .map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}
