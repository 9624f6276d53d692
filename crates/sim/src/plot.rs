//! SVG plots of a study, like the paper's Fig. 3a (desired and actual joint angles), Fig. 3b
//! (torques) and Fig. 4 (errors), plus the base attitude and the panel and slosh motion.
//! Every figure has two panels (joint 1 and joint 2, or panel and slosh), one line per
//! controller (and the reference where there is one).

use std::path::Path;

use plotters::prelude::*;

use crate::SimError;
use crate::record::{Record, Row};

/// One line of a panel.
pub(crate) struct Series {
    /// The legend entry.
    pub(crate) label: String,
    /// (t, value) points.
    pub(crate) points: Vec<(f64, f64)>,
    /// The line colour.
    pub(crate) color: RGBColor,
}

/// One panel of a figure.
pub(crate) struct Panel {
    /// The y axis label.
    pub(crate) y_label: String,
    /// The lines.
    pub(crate) series: Vec<Series>,
}

/// The line colours of every figure (matplotlib's first eight).
pub(crate) const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// Draws `panels` one above the other into the SVG file `path`, against t (s), with the
/// legends at the upper right.
pub(crate) fn draw(path: &Path, title: &str, panels: &[Panel]) -> Result<(), SimError> {
    draw_with_legend(path, title, panels, SeriesLabelPosition::UpperRight)
}

/// [`draw`] with the legends at `legend`.
pub(crate) fn draw_with_legend(
    path: &Path,
    title: &str,
    panels: &[Panel],
    legend: SeriesLabelPosition,
) -> Result<(), SimError> {
    let fail = |e: &dyn std::fmt::Display| SimError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let root = SVGBackend::new(path, (900, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|e| fail(&e))?;
    for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let all = panel.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) =
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in all {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if !(x0.is_finite() && y0.is_finite()) {
            (x0, x1, y0, y1) = (0.0, 1.0, -1.0, 1.0);
        }
        let pad = ((y1 - y0) * 0.05).max(1e-12 * y1.abs().max(1.0));
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(panel.y_label.as_str())
            .y_label_formatter(&|v| tick_label(*v))
            .draw()
            .map_err(|e| fail(&e))?;
        for s in &panel.series {
            let color = s.color;
            chart
                .draw_series(LineSeries::new(s.points.iter().copied(), color.stroke_width(2)))
                .map_err(|e| fail(&e))?
                .label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(legend.clone())
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))?;
    Ok(())
}

fn series(record: &Record, label: String, color: RGBColor, f: impl Fn(&Row) -> f64) -> Series {
    Series {
        label,
        points: record.rows.iter().map(|r| (r.t, f(r))).collect(),
        color,
    }
}

fn per_controller(records: &[&Record], what: &str, f: impl Fn(&Row) -> f64 + Copy) -> Vec<Series> {
    per_controller_shown(records, what, &|_| true, f)
}

/// [`per_controller`] for the records `shown` keeps, each in the colour of its place in
/// `records` (the same as in the other figures).
fn per_controller_shown(
    records: &[&Record],
    what: &str,
    shown: &dyn Fn(&Record) -> bool,
    f: impl Fn(&Row) -> f64 + Copy,
) -> Vec<Series> {
    records
        .iter()
        .enumerate()
        .filter(|(_, r)| shown(r))
        .map(|(i, r)| series(r, format!("{} {what}", r.name), COLORS[(i + 1) % COLORS.len()], f))
        .collect()
}

/// Whether Fig. 4 shows this record: as the paper's Fig. 4, the H∞ laws only (MB-PD's error is
/// a hundred times theirs and would flatten them), unless there is no H∞ law.
fn in_fig4(records: &[&Record]) -> impl Fn(&Record) -> bool + use<> {
    let hinf = |r: &Record| !MBPD_KINDS.contains(&r.kind);
    let any_hinf = records.iter().any(|r| hinf(r));
    move |r| !any_hinf || hinf(r)
}

/// The MB-PD laws' kinds (planar and spatial), as [`Record::kind`] names them.
const MBPD_KINDS: [&str; 2] = ["mbpd", "spatial_mbpd"];

/// Writes `fig3a_joint_angles.svg`, `fig3b_torques.svg`, `fig4_errors.svg`,
/// `base_attitude.svg` and `appendages.svg` into `dir`.
pub fn write_all(dir: &Path, records: &[&Record]) -> Result<(), SimError> {
    let deg = f64::to_degrees;
    let all = |_: &Record| true;
    let fig4 = in_fig4(records);
    let joints = |title: &str,
                  file: &str,
                  unit: &str,
                  f: &dyn Fn(&Row, usize) -> f64,
                  reference: bool,
                  shown: &dyn Fn(&Record) -> bool| {
        let panels: Vec<Panel> = (0..2)
            .map(|j| {
                let mut s = Vec::new();
                if reference && let Some(first) = records.first() {
                    s.push(series(first, format!("q{} desired", j + 1), COLORS[0], |r| {
                        deg(r.q_ref[j])
                    }));
                }
                s.extend(per_controller_shown(
                    records,
                    &format!("joint {}", j + 1),
                    shown,
                    |r| f(r, j),
                ));
                Panel {
                    y_label: format!("joint {} ({unit})", j + 1),
                    series: s,
                }
            })
            .collect();
        draw(&dir.join(file), title, &panels)
    };
    joints(
        "Fig. 3a: desired and actual joint angles",
        "fig3a_joint_angles.svg",
        "deg",
        &|r, j| deg(r.q[j]),
        true,
        &all,
    )?;
    joints(
        "Fig. 3b: joint torques",
        "fig3b_torques.svg",
        "N m",
        &|r, j| r.tau[j],
        false,
        &all,
    )?;
    joints(
        "Fig. 4: joint errors q_d - q",
        "fig4_errors.svg",
        "deg",
        &|r, j| deg(r.q_ref[j] - r.q[j]),
        false,
        &fig4,
    )?;
    draw(
        &dir.join("base_attitude.svg"),
        "Base attitude and rate",
        &[
            Panel {
                y_label: "theta0 (deg)".into(),
                series: per_controller(records, "theta0", |r| deg(r.theta0)),
            },
            Panel {
                y_label: "theta0 rate (deg/s)".into(),
                series: per_controller(records, "theta0 rate", |r| deg(r.theta0_dot)),
            },
        ],
    )?;
    draw(
        &dir.join("appendages.svg"),
        "Panel tip deflection and fuel slosh",
        &[
            Panel {
                y_label: "panel tip 2 eta (m)".into(),
                series: per_controller(records, "panel tip", |r| 2.0 * r.panel_eta),
            },
            Panel {
                y_label: "slosh s (m)".into(),
                series: per_controller(records, "slosh", |r| r.slosh_s),
            },
        ],
    )
}

/// A tick label with four significant digits: plain for magnitudes in [1e-3, 1e4), scientific
/// otherwise, and `0` for values that are zero up to rounding of the axis range.
pub(crate) fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        "0".to_string()
    } else if (1e-3..1e4).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let text = format!("{v:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fig. 4 leaves MB-PD out beside an H∞ law, as the paper's does, and keeps it alone.
    #[test]
    fn fig4_shows_the_hinf_laws() {
        let pd = Record::with_capacity("mbpd", "mbpd", 0, 0);
        let hinf = Record::with_capacity("mbpd_hinf", "mbpd_hinf", 0, 0);
        let lpv = Record::with_capacity("lpv_hinf", "lpv_hinf", 0, 0);
        let shown = in_fig4(&[&pd, &hinf, &lpv]);
        assert!(!shown(&pd) && shown(&hinf) && shown(&lpv));
        assert!(in_fig4(&[&pd])(&pd));
        let spatial_pd = Record::with_capacity("spatial_mbpd", "spatial_mbpd", 0, 0);
        let spatial_hinf = Record::with_capacity("spatial_mbpd_hinf", "spatial_mbpd_hinf", 0, 0);
        assert!(!in_fig4(&[&spatial_pd, &spatial_hinf])(&spatial_pd));
    }
}
