//! SVG plots of the spatial study: the joint errors and torques of each controller (one panel
//! per controller, one line per joint, like the paper's Figs. 4 and 3b), the joint angles
//! against the reference (Fig. 3a), and the base attitude (roll, pitch, yaw; one line per
//! controller).

use std::path::Path;

use crate::SimError;
use plotters::prelude::SeriesLabelPosition;

use crate::plot::{COLORS, Panel, Series, draw, draw_with_legend};

use super::record::{SpatialRecord, SpatialRow};

/// One line per joint of `record`, `f(row, joint)`.
fn joint_lines(record: &SpatialRecord, f: &dyn Fn(&SpatialRow, usize) -> f64) -> Vec<Series> {
    (0..record.joints)
        .map(|j| Series {
            label: format!("joint {}", j + 1),
            points: record.rows.iter().map(|r| (r.t, f(r, j))).collect(),
            color: COLORS[j % COLORS.len()],
        })
        .collect()
}

/// One panel per controller.
fn per_controller(
    records: &[&SpatialRecord],
    unit: &str,
    f: &dyn Fn(&SpatialRow, usize) -> f64,
) -> Vec<Panel> {
    records
        .iter()
        .map(|r| Panel {
            y_label: format!("{} ({unit})", r.name),
            series: joint_lines(r, f),
        })
        .collect()
}

/// The file names [`write_all`] writes.
pub const FIGURES: [&str; 4] = [
    "spatial_joint_angles.svg",
    "spatial_errors.svg",
    "spatial_torques.svg",
    "spatial_base_attitude.svg",
];

/// Writes the [`FIGURES`] into `dir`.
pub fn write_all(dir: &Path, records: &[&SpatialRecord]) -> Result<(), SimError> {
    let deg = f64::to_degrees;
    if let Some(last) = records.last() {
        let mut reference = joint_lines(last, &|r, j| deg(r.q_ref[j]));
        for s in &mut reference {
            s.label = format!("{} desired", s.label);
        }
        draw_with_legend(
            &dir.join(FIGURES[0]),
            "Fig. 3a (spatial): desired joint angles and the last controller's",
            &[
                Panel {
                    y_label: "q_d (deg)".into(),
                    series: reference,
                },
                Panel {
                    y_label: format!("{} q (deg)", last.name),
                    series: joint_lines(last, &|r, j| deg(r.q[j])),
                },
            ],
            SeriesLabelPosition::UpperLeft,
        )?;
    }
    draw(
        &dir.join(FIGURES[1]),
        "Fig. 4 (spatial): joint errors q_d - q",
        &per_controller(records, "deg", &|r, j| deg(r.q_ref[j] - r.q[j])),
    )?;
    draw(
        &dir.join(FIGURES[2]),
        "Fig. 3b (spatial): joint torques",
        &per_controller(records, "N m", &|r, j| r.tau[j]),
    )?;
    let axes = ["roll", "pitch", "yaw"];
    let panels: Vec<Panel> = axes
        .iter()
        .enumerate()
        .map(|(a, axis)| Panel {
            y_label: format!("base {axis} (deg)"),
            series: records
                .iter()
                .enumerate()
                .map(|(i, r)| Series {
                    label: r.name.clone(),
                    points: r
                        .rows
                        .iter()
                        .map(|row| (row.t, deg(row.roll_pitch_yaw()[a])))
                        .collect(),
                    color: COLORS[(i + 1) % COLORS.len()],
                })
                .collect(),
        })
        .collect();
    draw_with_legend(
        &dir.join(FIGURES[3]),
        "Base attitude (x-y-z Euler angles, base to inertial)",
        &panels,
        SeriesLabelPosition::LowerLeft,
    )
}
