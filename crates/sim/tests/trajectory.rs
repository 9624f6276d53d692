//! The trajectory (40)–(41): end conditions, derivatives against finite differences, the
//! hold-interval mean acceleration.

use nalgebra::Vector2;
use sim::trajectory::Trajectory;

#[test]
fn quintic_meets_its_end_conditions() {
    let tr = Trajectory::paper(60.0);
    let (q_in, q_fin) = (
        Vector2::new(-15f64.to_radians(), 60f64.to_radians()),
        Vector2::new(80f64.to_radians(), 100f64.to_radians()),
    );
    for (t, q) in [(0.0, q_in), (60.0, q_fin)] {
        let d = tr.desired(t);
        assert!((d.q - q).norm() < 1e-12);
        assert!(d.qd.norm() < 1e-12 && d.qdd.norm() < 1e-12);
    }
    // Midway s = 1/2 by symmetry; peak rate 15/8 Δq / T.
    let mid = tr.desired(30.0);
    assert!((mid.q - (q_in + q_fin) / 2.0).norm() < 1e-12);
    assert!((mid.qd - 1.875 * (q_fin - q_in) / 60.0).norm() < 1e-12);
    assert_eq!(tr.desired(-1.0).q, q_in);
    assert_eq!(tr.desired(61.0).q, q_fin);
}

#[test]
fn derivatives_agree_with_finite_differences() {
    let tr = Trajectory::paper(60.0);
    let h = 1e-4;
    for t in [3.0, 17.0, 31.0, 52.0] {
        let (a, b, d) = (tr.desired(t - h), tr.desired(t + h), tr.desired(t));
        assert!(((b.q - a.q) / (2.0 * h) - d.qd).norm() < 1e-9);
        assert!(((b.qd - a.qd) / (2.0 * h) - d.qdd).norm() < 1e-9);
    }
}

#[test]
fn hold_mean_is_the_average_acceleration() {
    let tr = Trajectory::paper(60.0);
    let (t, h) = (12.0, 0.01);
    let n = 1000;
    let average = (0..n)
        .map(|i| tr.desired(t + (i as f64 + 0.5) * h / n as f64).qdd)
        .sum::<Vector2<f64>>()
        / n as f64;
    assert!((tr.mean_acceleration(t, h) - average).norm() < 1e-12);
}
