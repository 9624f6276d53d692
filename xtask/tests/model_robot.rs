//! `cargo xtask model --robot`: the JSON contract on SPART's 7-DOF arm, checked against
//! Pinocchio 4.1.0 (the reference of crates/ffsms/tests/spatial_pinocchio.rs, same state), and
//! the errors for wrong counts and a non-unit attitude.

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("running xtask")
}

fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

const STATE: [&str; 11] = [
    "model",
    "--robot",
    "designs/spart_7dof.urdf",
    "--q",
    "0.3,-0.5,0.7,1.1,-0.4,0.9,-1.2",
    "--qd",
    "0.05,-0.04,0.03,0.06,-0.02,0.07,-0.05",
    "--attitude",
    "0.9233805168766387,0.10259783520851541,-0.3077935056255462,0.20519567041703082",
    "--h-cm",
    "2,-1.5,3",
];

#[test]
fn json_has_the_contract_keys_and_pinocchios_numbers() {
    let mut args = STATE.to_vec();
    args.extend(["--tau", "1,-2,0.5,0.3,-0.7,0.2,0.1", "--json"]);
    let out = run(&args, repo());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    keys.sort();
    assert_eq!(keys, ["H", "c_h", "g_h", "omega0", "omega0_dot", "qdd", "v0"]);
    let close = |got: &serde_json::Value, want: f64, tol: f64| {
        (got.as_f64().unwrap() - want).abs() <= tol * want.abs().max(1e-3)
    };
    // Pinocchio 4.1.0: H*[0][0], H*[1][3], c_h[1], g_h[3], omega0[2], v0[0], qdd[6], omega0_dot[1].
    assert!(close(&v["H"][0][0], 136.9099969694871, 1e-12));
    assert!(close(&v["H"][1][3], -89.49541270671021, 1e-12));
    assert!(close(&v["c_h"][1], 1.2113709376324797, 1e-10));
    assert!(close(&v["g_h"][3], 0.0007382023507638905, 1e-8));
    assert!(close(&v["omega0"][2], -0.015587922230455666, 1e-10));
    assert!(close(&v["v0"][0], 0.004260088407090967, 1e-10));
    assert!(close(&v["qdd"][6], 6.823394260114514, 1e-10));
    assert!(close(&v["omega0_dot"][1], -0.002428905431439551, 1e-9));
    assert_eq!(v["H"].as_array().unwrap().len(), 7);
    // Without --tau there are no accelerations.
    let mut plain = STATE.to_vec();
    plain.push("--json");
    let v: serde_json::Value = serde_json::from_slice(&run(&plain, repo()).stdout).unwrap();
    assert!(v.get("qdd").is_none() && v.get("omega0_dot").is_none());
}

#[test]
fn wrong_counts_and_a_non_unit_attitude_are_errors_that_state_n() {
    let cases: [(usize, &str, &str); 5] = [
        (3, "0.3,-0.5", "--q takes 7 values"),
        (5, "0,0,0,0,0,0", "--qd takes 7 values"),
        (7, "1,0,0,0.01", "norm 1.0000499"),
        (9, "1,2", "--h-cm takes 3 values"),
        (7, "1,0,0", "--attitude takes 4 values"),
    ];
    for (index, value, expected) in cases {
        let mut args = STATE.to_vec();
        args[index + 1] = value;
        let out = run(&args, repo());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(expected), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    }
    let mut args = STATE.to_vec();
    args.extend(["--tau", "1"]);
    let err = String::from_utf8_lossy(&run(&args, repo()).stderr).into_owned();
    assert!(
        err.contains("--tau takes 7 values") && err.contains("N = 7"),
        "{err}"
    );
    let mut args = STATE.to_vec();
    args[2] = "designs/no_such_robot.urdf";
    let err = String::from_utf8_lossy(&run(&args, repo()).stderr).into_owned();
    assert!(err.contains("no_such_robot.urdf"), "{err}");
}

#[test]
fn without_robot_the_planar_command_is_unchanged() {
    let out = run(
        &[
            "model",
            "--q-deg",
            "-15,60",
            "--qd",
            "0.01,-0.02",
            "--h-cm",
            "25",
            "--json",
        ],
        repo(),
    );
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v.as_object().unwrap().len(), 4);
    assert!(v.get("theta0_dot").is_some());
}
