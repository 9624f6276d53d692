//! The spatial reduced model of SPART's 7-DOF arm against Pinocchio 4.1.0 (a different code
//! base: its own URDF reader, CRBA, RNEA and ABA).
//!
//! Reference: `pin` 4.1.0 from PyPI, `buildModelFromUrdf(spart_7dof.urdf, JointModelFreeFlyer())`,
//! gravity zero. H* = M_mm − M_m0 M_00⁻¹ M_0m from `crba`; the base velocity from
//! M_00 v_b = (0, Rᵀ h_cm) − M_0m q̇ (Pinocchio's (linear, angular) local convention); the
//! reduced bias b_m − M_m0 M_00⁻¹ b_0 from `nonLinearEffects`, g_h the same at q̇ = 0; q̈ also
//! from `aba` (it agrees with the H* route to 9e-16). Measured once on 2026-12-19 with
//! tests/data/spart_pinocchio_reference.py.

use ffsms::nalgebra::Vector3;
use ffsms::spatial::{Robot, SpatialReducedModel, attitude_from_wxyz};

const H_STAR: [[f64; 7]; 7] = [
    [
        136.9099969694871,
        34.9404845485258,
        77.70934879842343,
        26.901583323416645,
        5.8057703283617705,
        -0.9923497639909445,
        -0.008713462701805546,
    ],
    [
        34.9404845485258,
        241.55304009993299,
        72.03757405563684,
        -89.49541270671021,
        6.646325134681478,
        -2.978736624349824,
        -0.0042411954219729485,
    ],
    [
        77.70934879842343,
        72.03757405563684,
        63.21324203803324,
        -8.049155561227577,
        5.707043050480481,
        -1.2556296271875285,
        -0.004078860268825973,
    ],
    [
        26.901583323416645,
        -89.49541270671021,
        -8.049155561227577,
        96.64559325311993,
        -3.0458909661144546,
        5.643983526050158,
        -0.0045251280689486435,
    ],
    [
        5.8057703283617705,
        6.646325134681478,
        5.707043050480481,
        -3.0458909661144546,
        1.1875501114822629,
        -0.3909097642346992,
        0.010772918713354441,
    ],
    [
        -0.9923497639909445,
        -2.978736624349824,
        -1.2556296271875285,
        5.643983526050158,
        -0.3909097642346992,
        1.4128701127239869,
        -2.455462856935026e-05,
    ],
    [
        -0.008713462701805546,
        -0.0042411954219729485,
        -0.004078860268825973,
        -0.0045251280689486435,
        0.010772918713354441,
        -2.455462856935026e-05,
        0.017099808902496308,
    ],
];
const C_H: [f64; 7] = [
    0.5619470531549732,
    1.2113709376324797,
    0.6112574867395979,
    0.009605310840086818,
    0.03464304193627004,
    0.0437079329810158,
    -0.00016350942622997568,
];
const G_H: [f64; 7] = [
    -4.94631973717244e-05,
    0.0002364082000806309,
    5.565494990650432e-05,
    0.0007382023507638905,
    -2.297069529227496e-05,
    9.01971030246102e-05,
    -8.908485770837809e-10,
];
const C_H_ZERO_MOMENTUM: [f64; 7] = [
    0.5634513348753408,
    1.193601082914475,
    0.6102793715289476,
    0.00027188430988051016,
    0.035692101939781645,
    0.04120089509711127,
    -0.00015980193296659333,
];
const OMEGA0: [f64; 3] = [
    0.00012318446316783786,
    -0.0030290563411472485,
    -0.015587922230455666,
];
const V0: [f64; 3] = [
    0.004260088407090967,
    -0.0002095765828817214,
    0.0013768618526176445,
];
const QDD: [f64; 7] = [
    -0.06231209023073119,
    -0.07800924613657842,
    0.29387152286438506,
    -0.07857267875158648,
    -1.53576149936063,
    0.052572107053939346,
    6.823394260114514,
];
const OMEGA0_DOT: [f64; 3] = [
    0.0003972249033001325,
    -0.002428905431439551,
    -0.0015561621911494093,
];

const Q: [f64; 7] = [0.3, -0.5, 0.7, 1.1, -0.4, 0.9, -1.2];
const QD: [f64; 7] = [0.05, -0.04, 0.03, 0.06, -0.02, 0.07, -0.05];
const TAU: [f64; 7] = [1.0, -2.0, 0.5, 0.3, -0.7, 0.2, 0.1];

fn spart() -> Robot {
    Robot::from_urdf_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/spart_7dof.urdf"),
    )
    .unwrap()
}

/// Asserts agreement to `tol` relative to the largest entry and prints the worst deviation.
fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0f64;
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * scale,
            "{what}[{k}]: {g} vs Pinocchio {w} (scale {scale})"
        );
        worst = worst.max((g - w).abs() / scale);
    }
    eprintln!("{what}: worst deviation from Pinocchio {worst:.1e} of the largest entry");
}

#[test]
fn spart_reads_as_the_readme_describes() {
    let robot = spart();
    assert_eq!(robot.dof(), 7);
    assert!((robot.total_mass() - 1661.2).abs() < 1e-9);
    assert_eq!(robot.base.mass, 1579.2);
    assert_eq!(robot.base.inertia[0][0], 699.98);
    assert_eq!(
        robot.joints[6].inertia.mass, 9.0,
        "link 7 carries the 2 kg end effector"
    );
    assert_eq!(robot.end_effector_frame().unwrap().name, "Link_EE");
}

#[test]
fn reduced_model_matches_pinocchio() {
    let mut model = SpatialReducedModel::new(&spart()).unwrap();
    let attitude = {
        let raw = [0.9, 0.1, -0.3, 0.2];
        let norm = (raw.iter().map(|v: &f64| v * v).sum::<f64>()).sqrt();
        attitude_from_wxyz(&raw.map(|v| v / norm)).unwrap()
    };
    let h_cm = Vector3::new(2.0, -1.5, 3.0);
    let t = model.terms(&attitude, &h_cm, &Q, &QD).unwrap().clone();
    let flat: Vec<f64> = H_STAR.iter().flatten().copied().collect();
    let got: Vec<f64> = (0..7)
        .flat_map(|i| (0..7).map(move |j| (i, j)))
        .map(|(i, j)| t.h[(i, j)])
        .collect();
    assert_close("H*", &got, &flat, 1e-12);
    assert_close("c_h", t.c_h.as_slice(), &C_H, 1e-12);
    assert_close("g_h", t.g_h.as_slice(), &G_H, 1e-12);
    assert_close("omega0", t.omega0.as_slice(), &OMEGA0, 1e-12);
    assert_close("v0", t.v0.as_slice(), &V0, 1e-12);
    let mut qdd = [0.0; 7];
    let omega0_dot = model
        .joint_accelerations(&attitude, &h_cm, &Q, &QD, &TAU, &mut qdd)
        .unwrap();
    assert_close("qdd", &qdd, &QDD, 1e-12);
    assert_close("omega0_dot", omega0_dot.as_slice(), &OMEGA0_DOT, 1e-12);
    let zero = model.terms(&attitude, &Vector3::zeros(), &Q, &QD).unwrap();
    assert_close("c_h at h_cm = 0", zero.c_h.as_slice(), &C_H_ZERO_MOMENTUM, 1e-12);
    assert!(zero.g_h.iter().all(|g| *g == 0.0));
}
