//! `cargo xtask model`: evaluates the reduced joint-space model (1) of the nominal plant at
//! one state and prints H, c_h, g_h and θ̇₀.

use std::io::Write;
use std::str::FromStr;

use anyhow::{Context, Result, bail};
use ffsms::nalgebra::Vector2;
use ffsms::{Parameters, ReducedModel};

/// Two comma-separated finite numbers, e.g. `-15,60`.
#[derive(Debug, Clone, Copy)]
pub struct Pair([f64; 2]);

impl FromStr for Pair {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        let [a, b] = parts[..] else {
            return Err(format!(
                "expected two comma-separated numbers such as -15,60, got {s:?}"
            ));
        };
        Ok(Self([finite(a)?, finite(b)?]))
    }
}

fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{s:?} is not a finite number"))
    }
}

/// Arguments of `cargo xtask model`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Joint angles q1,q2 in degrees, e.g. `--q-deg -15,60`.
    #[arg(long = "q-deg", value_name = "Q1,Q2", allow_hyphen_values = true)]
    q_deg: Pair,
    /// Joint rates q̇1,q̇2 in rad/s.
    #[arg(long, value_name = "QD1,QD2", allow_hyphen_values = true)]
    qd: Pair,
    /// Total angular momentum h_cm about the system centre of mass, N m s.
    #[arg(long = "h-cm", value_name = "H", allow_negative_numbers = true, value_parser = finite)]
    h_cm: f64,
    /// Print JSON with keys `H`, `c_h`, `g_h`, `theta0_dot` (SI units, radians).
    #[arg(long)]
    json: bool,
}

/// Runs the command on the nominal plant (Table I).
pub fn run(args: &Args) -> Result<()> {
    let text = render(args)?;
    writeln!(std::io::stdout().lock(), "{text}").context("writing to standard output")
}

/// The command's output: JSON or the readable table.
fn render(args: &Args) -> Result<String> {
    let model = ReducedModel::new(&Parameters::nominal()).context("building the nominal model")?;
    let q = Vector2::new(args.q_deg.0[0].to_radians(), args.q_deg.0[1].to_radians());
    let qd = Vector2::from(args.qd.0);
    let t = model.terms(args.h_cm, &q, &qd);
    let theta0_dot = model.theta0_dot(args.h_cm, &q, &qd);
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
        args.q_deg.0[0],
        args.q_deg.0[1],
        qd[0],
        qd[1],
        args.h_cm,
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
        assert_eq!(a.q_deg.0, [-15.0, 60.0]);
        assert_eq!(a.qd.0, [-0.5, -1e-3]);
        assert_eq!(a.h_cm, -3.0);
        let b = parse(&["--q-deg=-15, 60", "--qd=0,0", "--h-cm=-2.5", "--json"]).unwrap();
        assert_eq!(b.q_deg.0, [-15.0, 60.0]);
        assert!(b.json);
    }

    #[test]
    fn bad_input_is_rejected_with_a_message() {
        for line in [
            &["--q-deg", "-15", "--qd", "0,0", "--h-cm", "1"][..],
            &["--q-deg", "1,2,3", "--qd", "0,0", "--h-cm", "1"],
            &["--q-deg", "x,2", "--qd", "0,0", "--h-cm", "1"],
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
