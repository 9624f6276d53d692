//! `cargo xtask model`: evaluates the reduced joint-space model (1) at one state and prints
//! H, c_h, g_h and the base velocity: of the paper's planar arm (Table I), or with
//! `--robot URDF` of a spatial free-floating robot ([`crate::model_spatial`]).

use std::io::Write;
use std::path::PathBuf;
use std::str::FromStr;

use anyhow::{Context, Result, bail};
use ffsms::nalgebra::Vector2;
use ffsms::{Parameters, ReducedModel};

/// Comma-separated finite numbers, e.g. `-15,60`.
#[derive(Debug, Clone, PartialEq)]
pub struct Numbers(pub Vec<f64>);

impl FromStr for Numbers {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let values = s
            .split(',')
            .map(str::trim)
            .map(finite)
            .collect::<Result<Vec<f64>, String>>()?;
        Ok(Self(values))
    }
}

fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("{s:?} is not a number (give comma-separated numbers such as -15,60)"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{s:?} is not a finite number"))
    }
}

impl Numbers {
    /// The values, which must be exactly `n`: `option` and `what` name them in the error.
    pub fn exactly(&self, n: usize, option: &str, what: &str) -> Result<&[f64]> {
        if self.0.len() != n {
            let values = if n == 1 { "value" } else { "values" };
            bail!("{option} takes {n} {values} ({what}), got {}", self.0.len());
        }
        Ok(&self.0)
    }
}

/// Arguments of `cargo xtask model`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A spatial robot (URDF, the root link is the free-floating base). Without it, the
    /// paper's planar two-link arm.
    #[arg(long, value_name = "URDF")]
    pub robot: Option<PathBuf>,
    /// Planar: joint angles q1,q2 in degrees, e.g. `--q-deg -15,60`.
    #[arg(long = "q-deg", value_name = "Q1,Q2", allow_hyphen_values = true)]
    pub q_deg: Option<Numbers>,
    /// With --robot: the N joint angles in radians, in URDF order.
    #[arg(long, value_name = "Q1,…,QN", allow_hyphen_values = true)]
    pub q: Option<Numbers>,
    /// Joint rates in rad/s: two (planar) or N (with --robot).
    #[arg(long, value_name = "QD1,…", allow_hyphen_values = true)]
    pub qd: Numbers,
    /// With --robot: the base attitude as a unit quaternion W,X,Y,Z rotating base-frame
    /// vectors into the inertial frame (normalised if within 1e-6 of unit norm).
    #[arg(long, value_name = "W,X,Y,Z", allow_hyphen_values = true)]
    pub attitude: Option<Numbers>,
    /// Angular momentum about the system centre of mass, N m s: one value (planar, normal to
    /// the plane) or HX,HY,HZ in inertial axes (with --robot).
    #[arg(long = "h-cm", value_name = "H", allow_hyphen_values = true)]
    pub h_cm: Numbers,
    /// With --robot: joint torques (N m) for the accelerations `qdd` and `omega0_dot`.
    #[arg(long, value_name = "T1,…,TN", allow_hyphen_values = true)]
    pub tau: Option<Numbers>,
    /// Print JSON: `H`, `c_h`, `g_h` and `theta0_dot` (planar) or `omega0`, `v0` (and with
    /// --tau `qdd`, `omega0_dot`) (SI units, radians).
    #[arg(long)]
    pub json: bool,
}

/// Runs the command on the nominal plant (Table I), or on the robot of `--robot`.
pub fn run(args: &Args) -> Result<()> {
    let text = match &args.robot {
        Some(path) => crate::model_spatial::render(path, args)?,
        None => render(args)?,
    };
    writeln!(std::io::stdout().lock(), "{text}").context("writing to standard output")
}

/// The command's output: JSON or the readable table.
fn render(args: &Args) -> Result<String> {
    for (given, option) in [
        (args.q.is_some(), "--q"),
        (args.attitude.is_some(), "--attitude"),
        (args.tau.is_some(), "--tau"),
    ] {
        if given {
            bail!(
                "{option} needs --robot URDF; the planar arm takes --q-deg Q1,Q2, --qd QD1,QD2 and --h-cm H"
            );
        }
    }
    let Some(q_deg) = &args.q_deg else {
        bail!("give the joint angles: --q-deg Q1,Q2 (planar, degrees), or --robot URDF with --q (radians)");
    };
    let q_deg = q_deg.exactly(2, "--q-deg", "q1,q2 in degrees")?;
    let qd = Vector2::from_column_slice(args.qd.exactly(2, "--qd", "q̇1,q̇2 in rad/s")?);
    let h_cm = args
        .h_cm
        .exactly(1, "--h-cm", "the planar arm's h_cm, normal to the plane")?[0];
    let model = ReducedModel::new(&Parameters::nominal()).context("building the nominal model")?;
    let q = Vector2::new(q_deg[0].to_radians(), q_deg[1].to_radians());
    let t = model.terms(h_cm, &q, &qd);
    let theta0_dot = model.theta0_dot(h_cm, &q, &qd);
    let values = t.h.iter().chain(&t.c_h).chain(&t.g_h).chain([&theta0_dot]);
    if values.into_iter().any(|v| !v.is_finite()) {
        bail!("the model overflows at this state: use joint rates and h_cm of physical size");
    }
    if args.json {
        let value = serde_json::json!({
            "H": [[t.h[(0, 0)], t.h[(0, 1)]], [t.h[(1, 0)], t.h[(1, 1)]]],
            "c_h": [t.c_h[0], t.c_h[1]],
            "g_h": [t.g_h[0], t.g_h[1]],
            "theta0_dot": theta0_dot,
        });
        return serde_json::to_string_pretty(&value).context("encoding JSON");
    }
    Ok(format!(
        "Reduced model (1) at q = ({}, {}) deg, q̇ = ({}, {}) rad/s, h_cm = {} N m s\n\
         H (kg m²)     [{:>14.6e} {:>14.6e}]\n\
         \x20             [{:>14.6e} {:>14.6e}]\n\
         c_h (N m)     [{:>14.6e} {:>14.6e}]\n\
         g_h (N m)     [{:>14.6e} {:>14.6e}]\n\
         θ̇0 (rad/s)    {:>15.6e}",
        q_deg[0],
        q_deg[1],
        qd[0],
        qd[1],
        h_cm,
        t.h[(0, 0)],
        t.h[(0, 1)],
        t.h[(1, 0)],
        t.h[(1, 1)],
        t.c_h[0],
        t.c_h[1],
        t.g_h[0],
        t.g_h[1],
        theta0_dot,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    fn parse(line: &[&str]) -> Result<Args, clap::Error> {
        Cli::try_parse_from(std::iter::once("model").chain(line.iter().copied())).map(|c| c.args)
    }

    #[test]
    fn negative_values_parse_as_written() {
        let a = parse(&["--q-deg", "-15,60", "--qd", "-0.5,-1e-3", "--h-cm", "-3"]).unwrap();
        assert_eq!(a.q_deg.unwrap().0, [-15.0, 60.0]);
        assert_eq!(a.qd.0, [-0.5, -1e-3]);
        assert_eq!(a.h_cm.0, [-3.0]);
        let b = parse(&["--q-deg=-15, 60", "--qd=0,0", "--h-cm=-2.5", "--json"]).unwrap();
        assert_eq!(b.q_deg.unwrap().0, [-15.0, 60.0]);
        assert!(b.json);
    }

    #[test]
    fn bad_input_is_rejected_with_a_message() {
        for (line, expected) in [
            (
                &["--q-deg", "-15", "--qd", "0,0", "--h-cm", "1"][..],
                "--q-deg takes 2 values",
            ),
            (
                &["--q-deg", "1,2,3", "--qd", "0,0", "--h-cm", "1"],
                "--q-deg takes 2 values",
            ),
            (
                &["--q-deg", "1,2", "--qd", "0,0,0", "--h-cm", "1"],
                "--qd takes 2 values",
            ),
            (
                &["--q-deg", "1,2", "--qd", "0,0", "--h-cm", "1,2,3"],
                "--h-cm takes 1 value",
            ),
            (&["--qd", "0,0", "--h-cm", "1"], "--q-deg Q1,Q2"),
            (
                &["--q-deg", "1,2", "--qd", "0,0", "--h-cm", "1", "--tau", "1,2"],
                "--tau needs --robot",
            ),
            (&["--q", "1,2", "--qd", "0,0", "--h-cm", "1"], "--q needs --robot"),
        ] {
            let err = render(&parse(line).unwrap()).expect_err("must fail").to_string();
            assert!(err.contains(expected), "{err}");
        }
        for line in [
            &["--q-deg", "x,2", "--qd", "0,0", "--h-cm", "1"][..],
            &["--q-deg", "1,2", "--qd", "nan,0", "--h-cm", "1"],
            &["--q-deg", "1,2", "--qd", "0,0", "--h-cm", "inf"],
            &["--q-deg", "1,2", "--qd", "0,0"],
        ] {
            let err = parse(line).expect_err("must fail").to_string();
            assert!(!err.is_empty());
        }
        let huge = parse(&["--q-deg", "0,0", "--qd", "1e300,1e300", "--h-cm", "1e300"]).unwrap();
        assert!(render(&huge).is_err());
    }

    #[test]
    fn json_has_the_contract_keys_in_si_units() {
        let a = parse(&[
            "--q-deg",
            "-15,60",
            "--qd",
            "0.01,-0.02",
            "--h-cm",
            "25",
            "--json",
        ])
        .unwrap();
        let v: serde_json::Value = serde_json::from_str(&render(&a).unwrap()).unwrap();
        let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        assert_eq!(keys.len(), 4);
        for k in ["H", "c_h", "g_h", "theta0_dot"] {
            assert!(v.get(k).is_some(), "{k}");
        }
        let model = ReducedModel::new(&Parameters::nominal()).unwrap();
        let q = Vector2::new((-15f64).to_radians(), 60f64.to_radians());
        let h = model.reduced_inertia(&q);
        assert_eq!(v["H"][0][1].as_f64().unwrap(), h[(0, 1)]);
        assert_eq!(v["H"][1][0].as_f64().unwrap(), h[(1, 0)]);
        let rate = model.theta0_dot(25.0, &q, &Vector2::new(0.01, -0.02));
        assert_eq!(v["theta0_dot"].as_f64().unwrap(), rate);
        let table = parse(&["--q-deg", "-15,60", "--qd", "0.01,-0.02", "--h-cm", "25"]).unwrap();
        assert!(render(&table).unwrap().contains("c_h (N m)"));
    }
}
