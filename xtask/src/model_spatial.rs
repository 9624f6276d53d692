//! `cargo xtask model --robot URDF`: the spatial reduced model (1) of a free-floating robot
//! at one state: H*, c_h, g_h, the base's angular velocity ω₀ and origin velocity v₀
//! (inertial axes), and with `--tau` the accelerations q̈ and ω̇₀.

use std::path::Path;

use anyhow::{Context, Result, bail};
use ffsms::nalgebra::Vector3;
use ffsms::spatial::{Robot, SpatialReducedModel, attitude_from_wxyz};

use crate::model::Args;

/// The output for `args` on the robot at `path`: JSON or the readable table.
pub fn render(path: &Path, args: &Args) -> Result<String> {
    if args.q_deg.is_some() {
        bail!("--q-deg is the planar arm's option: with --robot give --q in radians");
    }
    let robot =
        Robot::from_urdf_file(path).with_context(|| format!("reading the robot {}", path.display()))?;
    let n = robot.dof();
    let per_joint = format!("one per joint: {} has N = {n} revolute joints", path.display());
    let Some(q) = &args.q else {
        bail!("give the joint angles with --q Q1,…,Q{n} (radians, URDF order)");
    };
    let q = q.exactly(n, "--q", &per_joint)?;
    let qd = args.qd.exactly(n, "--qd", &per_joint)?;
    let Some(attitude) = &args.attitude else {
        bail!("give the base attitude with --attitude W,X,Y,Z (e.g. 1,0,0,0 for the identity)");
    };
    let wxyz = attitude.exactly(4, "--attitude", "a quaternion W,X,Y,Z")?;
    let attitude = attitude_from_wxyz(&[wxyz[0], wxyz[1], wxyz[2], wxyz[3]]).context("--attitude")?;
    let h = args
        .h_cm
        .exactly(3, "--h-cm", "HX,HY,HZ in inertial axes, N m s")?;
    let h_cm = Vector3::new(h[0], h[1], h[2]);
    let mut model = SpatialReducedModel::new(&robot)
        .with_context(|| format!("building the model of {}", path.display()))?;
    let accelerations = match &args.tau {
        Some(tau) => {
            let tau = tau.exactly(n, "--tau", &per_joint)?;
            let mut qdd = vec![0.0; n];
            let omega0_dot = model
                .joint_accelerations(&attitude, &h_cm, q, qd, tau, &mut qdd)
                .context("the accelerations at this state")?;
            Some((qdd, omega0_dot))
        }
        None => None,
    };
    let t = model
        .terms(&attitude, &h_cm, q, qd)
        .context("the model at this state")?;
    let rows: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| t.h[(i, j)]).collect()).collect();
    if args.json {
        let mut value = serde_json::json!({
            "H": rows,
            "c_h": t.c_h.as_slice(),
            "g_h": t.g_h.as_slice(),
            "omega0": t.omega0.as_slice(),
            "v0": t.v0.as_slice(),
        });
        if let Some((qdd, omega0_dot)) = &accelerations {
            value["qdd"] = serde_json::json!(qdd);
            value["omega0_dot"] = serde_json::json!(omega0_dot.as_slice());
        }
        return serde_json::to_string_pretty(&value).context("encoding JSON");
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:>13.5e}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut text = format!(
        "Reduced model (1) of {} ({} joints) at q = ({}) rad, q̇ = ({}) rad/s,\n\
         attitude (w, x, y, z) = ({}), h_cm = ({}) N m s (inertial axes)\n",
        robot.name,
        n,
        join(q),
        join(qd),
        join(&[attitude.w, attitude.i, attitude.j, attitude.k]),
        join(h),
    );
    for (i, row) in rows.iter().enumerate() {
        let label = if i == 0 { "H* (kg m²)" } else { "" };
        text += &format!("{label:<16}[{}]\n", list(row));
    }
    text += &format!("{:<16}[{}]\n", "c_h (N m)", list(t.c_h.as_slice()));
    text += &format!("{:<16}[{}]\n", "g_h (N m)", list(t.g_h.as_slice()));
    text += &format!("{:<16}[{}]\n", "ω0 (rad/s)", list(t.omega0.as_slice()));
    text += &format!("{:<16}[{}]", "v0 (m/s)", list(t.v0.as_slice()));
    if let Some((qdd, omega0_dot)) = &accelerations {
        text += &format!("\n{:<16}[{}]\n", "qdd (rad/s²)", list(qdd));
        text += &format!("{:<16}[{}]", "dω0/dt (rad/s²)", list(omega0_dot.as_slice()));
    }
    Ok(text)
}

fn join(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(", ")
}
