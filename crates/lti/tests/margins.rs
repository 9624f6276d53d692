//! Loop margins against closed forms: classical gain and phase margins, SISO disk margins,
//! loop-at-a-time and multi-loop disk margins, and unstable closed loops.

use faer::c64;
use lti::interconnect::{append, series};
use lti::margins::{
    ClassicalMargins, Crossing, DiskMargin, classical_margins, loop_at_a_time, multiloop_disk_margin,
};
use lti::{LtiError, Matrix, StateSpace};

/// `num(s)/den(s)` (coefficients in descending powers, `deg num < deg den`) in controllable
/// canonical form.
fn tf(num: &[f64], den: &[f64]) -> StateSpace {
    let n = den.len() - 1;
    assert!(num.len() <= n, "strictly proper only");
    let lead = den[0];
    // Ascending coefficients: den = s^n + a_{n−1} s^{n−1} + … + a_0, num = Σ b_k s^k.
    let a_asc: Vec<f64> = (0..n).map(|k| den[n - k] / lead).collect();
    let b_asc: Vec<f64> = (0..n)
        .map(|k| {
            if k < num.len() {
                num[num.len() - 1 - k] / lead
            } else {
                0.0
            }
        })
        .collect();
    let a = Matrix::from_fn(n, n, |i, j| {
        if i + 1 == n {
            -a_asc[j]
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    });
    let b = Matrix::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
    let c = Matrix::from_fn(1, n, |_, j| b_asc[j]);
    StateSpace::new(a, b, c, Matrix::zeros(1, 1)).unwrap()
}

fn ss(a: &[&[f64]], b: &[&[f64]], c: &[&[f64]], d: &[&[f64]]) -> StateSpace {
    let rows = |m: &[&[f64]]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    StateSpace::from_rows(&rows(a), &rows(b), &rows(c), &rows(d)).unwrap()
}

fn assert_close(found: f64, expected: f64, rel: f64, what: &str) {
    let err = (found - expected).abs();
    assert!(
        err <= rel * expected.abs().max(f64::MIN_POSITIVE) || found == expected,
        "{what}: found {found:.17e}, expected {expected:.17e} (relative error {:.3e})",
        err / expected.abs()
    );
}

fn assert_crossing(found: Crossing, frequency: f64, margin: f64, rel: f64, what: &str) {
    assert_close(found.frequency, frequency, rel, &format!("{what}: frequency"));
    assert_close(found.margin, margin, rel, &format!("{what}: margin"));
}

/// The disk margin `α` at `frequency` with its gain interval and phase margin from the
/// definitions: `((2 − α)/(2 + α), (2 + α)/(2 − α))` and `2 atan(α/2)`. The value of a smooth
/// maximum is located to rounding, its frequency only to about `√ε` relative, hence the looser
/// `freq_rel`.
fn assert_disk(found: &DiskMargin, alpha: f64, frequency: f64, freq_rel: f64, what: &str) {
    assert_close(found.alpha, alpha, 1e-9, &format!("{what}: α"));
    assert_close(
        found.frequency,
        frequency,
        freq_rel,
        &format!("{what}: frequency"),
    );
    let (lo, hi) = ((2.0 - alpha) / (2.0 + alpha), (2.0 + alpha) / (2.0 - alpha));
    assert_close(found.gain_interval.0, lo, 1e-9, &format!("{what}: lower gain"));
    assert_close(found.gain_interval.1, hi, 1e-9, &format!("{what}: upper gain"));
    let phase = 2.0 * (alpha / 2.0).atan().to_degrees();
    assert_close(
        found.phase_margin_deg,
        phase,
        1e-9,
        &format!("{what}: phase margin"),
    );
    let (lo_db, hi_db) = found.gain_interval_db();
    assert_close(
        lo_db,
        20.0 * lo.log10(),
        1e-9,
        &format!("{what}: lower gain (dB)"),
    );
    assert_close(
        hi_db,
        20.0 * hi.log10(),
        1e-9,
        &format!("{what}: upper gain (dB)"),
    );
}

fn siso_disk(l: &StateSpace) -> DiskMargin {
    let margins = loop_at_a_time(l).unwrap();
    assert_eq!(margins.len(), 1);
    margins[0].disk
}

/// `k/(s(s+1))`.
fn integrator_lag(k: f64) -> StateSpace {
    tf(&[k], &[1.0, 1.0, 0.0])
}

/// `k/(s(s+1)(s+2))`.
fn integrator_two_lags(k: f64) -> StateSpace {
    tf(&[k], &[1.0, 3.0, 2.0, 0.0])
}

#[test]
fn integrator_with_lag_has_no_gain_margin() {
    // L(jω) = k/(−ω² + jω) = k (−ω² − jω)/(ω⁴ + ω²): Im L = −k ω/(ω⁴ + ω²) < 0, so L is
    // never real negative (no phase crossover, infinite gain margin). |L| = k/(ω √(ω² + 1))
    // = 1 gives ω_c⁴ + ω_c² = k², ω_c² = (√(1 + 4k²) − 1)/2, and
    // arg L = −90° − atan ω_c, so PM = 90° − atan ω_c. Closed loop s² + s + k: stable.
    for k in [1.0, 10.0] {
        let m = classical_margins(&integrator_lag(k)).unwrap();
        assert!(m.gain_margins.is_empty(), "k = {k}: {m:?}");
        assert_eq!(m.gain_margin(), None);
        assert!(m.closed_loop_stable);
        assert_eq!(m.phase_margins.len(), 1, "k = {k}: {m:?}");
        let wc = ((1.0 + 4.0 * k * k).sqrt() - 1.0).sqrt() / 2f64.sqrt();
        let pm = 90.0 - wc.atan().to_degrees();
        assert_crossing(
            m.phase_margin().unwrap(),
            wc,
            pm,
            1e-9,
            &format!("k/(s(s+1)), k = {k}"),
        );
    }
}

/// The positive root of `x³ + 5x² + 4x − k² = 0` by Newton's method from the right (the cubic
/// is increasing and convex for `x > 0`, so the iterates decrease monotonically to the root).
fn cubic_root(k: f64) -> f64 {
    let mut x = k.max(1.0);
    for _ in 0..100 {
        let f = x * x * x + 5.0 * x * x + 4.0 * x - k * k;
        let step = f / (3.0 * x * x + 10.0 * x + 4.0);
        x -= step;
        if step.abs() <= 1e-16 * x {
            break;
        }
    }
    x
}

#[test]
fn integrator_with_two_lags_gain_and_phase_margins() {
    // Denominator at s = jω: (jω)³ + 3(jω)² + 2jω = −3ω² + j(2ω − ω³). It is real at ω = √2,
    // where it equals −6: L(j√2) = −k/6, so GM = 6/k (the closed loop s³ + 3s² + 2s + k is
    // stable iff k < 6, Routh). |den|² = 9ω⁴ + (2ω − ω³)² = ω⁶ + 5ω⁴ + 4ω², so the gain
    // crossover solves x³ + 5x² + 4x = k² in x = ω² (one positive root), and
    // PM = 180° − 90° − atan ω − atan(ω/2).
    for k in [1.0, 3.0] {
        let what = format!("k/(s(s+1)(s+2)), k = {k}");
        let m = classical_margins(&integrator_two_lags(k)).unwrap();
        assert!(m.closed_loop_stable, "{what}");
        assert_eq!(m.gain_margins.len(), 1, "{what}: {m:?}");
        assert_crossing(m.gain_margin().unwrap(), 2f64.sqrt(), 6.0 / k, 1e-9, &what);
        assert_eq!(m.phase_margins.len(), 1, "{what}: {m:?}");
        let wc = cubic_root(k).sqrt();
        let pm = 90.0 - wc.atan().to_degrees() - (wc / 2.0).atan().to_degrees();
        assert_crossing(m.phase_margin().unwrap(), wc, pm, 1e-9, &what);
    }
    // k = 3: a gain margin of exactly 2.
    let m = classical_margins(&integrator_two_lags(3.0)).unwrap();
    assert_close(m.gain_margin().unwrap().margin, 2.0, 1e-9, "k = 3");
}

#[test]
fn disk_margin_of_integrator_with_lag() {
    // S = s(s+1)/(s² + s + k), S − 1/2 = (s² + s − k)/(2(s² + s + k)); at s = jω with x = ω²,
    // |S − 1/2|² = ((x + k)² + x)/(4((k − x)² + x)). With N = (x + k)² + x = D + 4kx and
    // D = (k − x)² + x, N'D − ND' = 4k(D − x D') = 4k(k² − x²): the maximum is at x = k,
    // |S − 1/2| = √(4k + 1)/2 there (above the 1/2 at ω = 0 and ω = ∞), so
    // α = 2/√(4k + 1) at ω = √k.
    for k in [1.0, 4.0] {
        let l = integrator_lag(k);
        let alpha = 2.0 / (4.0 * k + 1.0).sqrt();
        let what = format!("k/(s(s+1)), k = {k}");
        assert_disk(&siso_disk(&l), alpha, k.sqrt(), 1e-6, &what);
        // For one loop, μ of a scalar is its modulus: the multi-loop margin is the same.
        let multi = multiloop_disk_margin(&l).unwrap();
        assert_disk(&multi.guaranteed, alpha, k.sqrt(), 1e-6, &what);
        assert_close(multi.alpha_upper, alpha, 1e-9, &what);
        assert_close(multi.frequency, k.sqrt(), 1e-6, &what);
    }
}

#[test]
fn first_order_lag_has_unbounded_gain_interval() {
    // L = a/(s+1): S − 1/2 = (s + 1 − a)/(2(s + 1 + a)), |S − 1/2|² =
    // ((1 − a)² + ω²)/(4((1 + a)² + ω²)) rises to 1/4 as ω → ∞: α = 2 (reached at infinite
    // frequency), gain interval (0, ∞), phase margin 2 atan 1 = 90°.
    for a in [0.5, 2.0, 10.0] {
        let l = tf(&[a], &[1.0, 1.0]);
        let disk = siso_disk(&l);
        assert_eq!(disk.alpha, 2.0, "a = {a}: {disk:?}");
        assert_eq!(disk.frequency, f64::INFINITY);
        assert_eq!(disk.gain_interval, (0.0, f64::INFINITY));
        assert_eq!(disk.gain_interval_db(), (f64::NEG_INFINITY, f64::INFINITY));
        assert_close(disk.phase_margin_deg, 90.0, 1e-12, "phase margin");
        // No phase crossover (Im L = −aω/(1 + ω²) < 0); |L| = a/√(1 + ω²) crosses 1 at
        // ω = √(a² − 1) when a > 1, where PM = 180° − atan ω.
        let m = classical_margins(&l).unwrap();
        assert!(
            m.gain_margins.is_empty() && m.closed_loop_stable,
            "a = {a}: {m:?}"
        );
        if a > 1.0 {
            let wc = (a * a - 1.0).sqrt();
            let pm = 180.0 - wc.atan().to_degrees();
            assert_crossing(m.phase_margin().unwrap(), wc, pm, 1e-9, &format!("a = {a}"));
        } else {
            assert_eq!(m.phase_margin(), None);
        }
    }
}

#[test]
fn disk_margin_from_alpha() {
    let d = DiskMargin::from_alpha(1.0, 3.0);
    assert_eq!(d.gain_interval, (1.0 / 3.0, 3.0));
    assert_close(
        d.phase_margin_deg,
        2.0 * 0.5f64.atan().to_degrees(),
        1e-15,
        "phase",
    );
    assert_eq!(d.frequency, 3.0);
    let d = DiskMargin::from_alpha(f64::INFINITY, 0.0);
    assert_eq!(d.gain_interval, (0.0, f64::INFINITY));
    assert_eq!(d.phase_margin_deg, 180.0);
    let d = DiskMargin::from_alpha(0.0, 1.0);
    assert_eq!(d.gain_interval, (1.0, 1.0));
    assert_eq!(d.gain_interval_db(), (0.0, 0.0));
    assert_eq!(d.phase_margin_deg, 0.0);
}

#[test]
fn open_loop_unstable_loop_has_gain_reduction_margin() {
    // L = 2/(s − 1): 1 + L = (s + 1)/(s − 1), closed loop stable. L(0) = −2 is real negative:
    // the gain can drop by a factor 1/2 before the closed-loop pole reaches 0 (GM = 1/2 at
    // ω = 0); Im L = −2ω/(1 + ω²) < 0 elsewhere. |L| = 2/√(1 + ω²) = 1 at ω = √3 where
    // arg L = arg(−1 − j√3) = −120°: PM = 60°.
    let l = tf(&[2.0], &[1.0, -1.0]);
    let m = classical_margins(&l).unwrap();
    assert!(m.closed_loop_stable);
    assert_eq!(
        m.gain_margins,
        vec![Crossing {
            frequency: 0.0,
            margin: 0.5
        }]
    );
    assert_eq!(
        m.gain_margin(),
        Some(Crossing {
            frequency: 0.0,
            margin: 0.5
        })
    );
    assert_eq!(m.phase_margins.len(), 1);
    assert_crossing(m.phase_margin().unwrap(), 3f64.sqrt(), 60.0, 1e-9, "2/(s−1)");
    // S − 1/2 = (s − 3)/(2(s + 1)): |S − 1/2|² = (9 + ω²)/(4(1 + ω²)) is largest at ω = 0,
    // 3/2: α = 2/3 and the gain interval (1/2, 2) matches the gain reduction margin.
    let disk = siso_disk(&l);
    assert_disk(&disk, 2.0 / 3.0, 0.0, 0.0, "2/(s−1)");
    assert_close(disk.gain_interval.0, 0.5, 1e-12, "lower gain");
}

#[test]
fn unstable_closed_loops_are_reported() {
    // L = −2/(s + 1): 1 + L = (s − 1)/(s + 1), a closed-loop pole at +1. The margins are still
    // computed: L(0) = −2 gives GM = 1/2 at ω = 0, and |L| = 1 at ω = √3 with
    // arg L = arg(−1 + j√3) = 120°, PM = 300° ≡ −60°.
    let l = tf(&[-2.0], &[1.0, 1.0]);
    let m = classical_margins(&l).unwrap();
    assert!(!m.closed_loop_stable);
    assert_eq!(
        m.gain_margins,
        vec![Crossing {
            frequency: 0.0,
            margin: 0.5
        }]
    );
    assert_crossing(m.phase_margin().unwrap(), 3f64.sqrt(), -60.0, 1e-9, "−2/(s+1)");
    // k = 10 > 6 in k/(s(s+1)(s+2)): GM = 6/10 at √2, unstable closed loop.
    let l2 = integrator_two_lags(10.0);
    let m = classical_margins(&l2).unwrap();
    assert!(!m.closed_loop_stable);
    assert_crossing(
        m.gain_margin().unwrap(),
        2f64.sqrt(),
        0.6,
        1e-9,
        "10/(s(s+1)(s+2))",
    );
    // The disk margins of an unstable closed loop are 0.
    for l in [&l, &l2] {
        let lat = loop_at_a_time(l).unwrap();
        assert!(!lat[0].classical.closed_loop_stable);
        assert_eq!(lat[0].disk.alpha, 0.0);
        assert!(lat[0].disk.frequency.is_nan());
        assert_eq!(lat[0].disk.gain_interval, (1.0, 1.0));
        let multi = multiloop_disk_margin(l).unwrap();
        assert_eq!(multi.guaranteed.alpha, 0.0);
        assert_eq!(multi.alpha_upper, 0.0);
        assert!(multi.frequency.is_nan());
    }
}

#[test]
fn poles_on_the_imaginary_axis_are_not_crossings() {
    // L = 2s/(s² + 1): L(jω) = 2jω/(1 − ω²) is imaginary, so Im L changes sign only through
    // the pole at ω = 1 (no phase crossover). |L| = 1 at ω² ± 2ω − 1 = 0, ω = √2 ∓ 1, with
    // arg L = 90° (PM 270° ≡ −90°) below the pole and −90° (PM 90°) above. The closed loop
    // s² + 2s + 1 is stable, and S − 1/2 = (s − 1)²/(2(s + 1)²) has modulus 1/2 everywhere:
    // α = 2.
    let l = tf(&[2.0, 0.0], &[1.0, 0.0, 1.0]);
    let m = classical_margins(&l).unwrap();
    assert!(m.closed_loop_stable);
    assert!(m.gain_margins.is_empty(), "{m:?}");
    assert_eq!(m.phase_margins.len(), 2, "{m:?}");
    assert_crossing(
        m.phase_margins[0],
        2f64.sqrt() - 1.0,
        -90.0,
        1e-9,
        "below the pole",
    );
    assert_crossing(
        m.phase_margins[1],
        2f64.sqrt() + 1.0,
        90.0,
        1e-9,
        "above the pole",
    );
    assert_close(siso_disk(&l).alpha, 2.0, 1e-9, "α");
}

#[test]
fn non_siso_and_non_square_loops_are_rejected() {
    let l = append(&integrator_lag(1.0), &integrator_lag(2.0)).unwrap();
    assert!(matches!(
        classical_margins(&l),
        Err(LtiError::Incompatible { .. })
    ));
    let wide = StateSpace::gain(Matrix::from_fn(1, 2, |_, _| 1.0));
    assert!(matches!(
        loop_at_a_time(&wide),
        Err(LtiError::Incompatible { .. })
    ));
    assert!(matches!(
        multiloop_disk_margin(&wide),
        Err(LtiError::Incompatible { .. })
    ));
}

fn assert_same_classical(found: &ClassicalMargins, expected: &ClassicalMargins, what: &str) {
    assert_eq!(found.closed_loop_stable, expected.closed_loop_stable, "{what}");
    for (f, e, kind) in [
        (&found.gain_margins, &expected.gain_margins, "gain"),
        (&found.phase_margins, &expected.phase_margins, "phase"),
    ] {
        assert_eq!(f.len(), e.len(), "{what}: {kind} margins {f:?} vs {e:?}");
        for (f, e) in f.iter().zip(e) {
            assert_crossing(*f, e.frequency, e.margin, 1e-9, &format!("{what}: {kind}"));
        }
    }
}

#[test]
fn diagonal_mimo_loop_decouples() {
    // L = diag(4/(s(s+1)), 3/(s(s+1)(s+2))): S − I/2 is diagonal, loop i broken with the other
    // closed sees L_i itself, and μ of a diagonal matrix is max |M_ii|: the multi-loop margin
    // is the smaller of the two SISO margins (the first, α = 2/√17 at ω = 2, against the
    // second's; both are checked against the SISO computation).
    let (l1, l2) = (integrator_lag(4.0), integrator_two_lags(3.0));
    let l = append(&l1, &l2).unwrap();
    let lat = loop_at_a_time(&l).unwrap();
    assert_eq!(lat.len(), 2);
    for (i, li) in [&l1, &l2].into_iter().enumerate() {
        let what = format!("loop {i}");
        assert_eq!(lat[i].channel, i);
        assert_same_classical(&lat[i].classical, &classical_margins(li).unwrap(), &what);
        let siso = siso_disk(li);
        assert_close(lat[i].disk.alpha, siso.alpha, 1e-9, &what);
        assert_close(lat[i].disk.frequency, siso.frequency, 1e-6, &what);
    }
    // Closed forms of the first loop and of the second's GM = 2.
    assert_disk(&lat[0].disk, 2.0 / 17f64.sqrt(), 2.0, 1e-6, "loop 0");
    assert_close(
        lat[1].classical.gain_margin().unwrap().margin,
        2.0,
        1e-9,
        "loop 1 GM",
    );
    let (alpha_min, w_min) = lat
        .iter()
        .map(|m| (m.disk.alpha, m.disk.frequency))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    let multi = multiloop_disk_margin(&l).unwrap();
    assert_close(multi.guaranteed.alpha, alpha_min, 1e-9, "guaranteed α");
    assert_close(multi.alpha_upper, alpha_min, 1e-9, "α upper");
    assert_close(multi.guaranteed.frequency, w_min, 1e-6, "frequency");
    assert_close(multi.frequency, w_min, 1e-6, "frequency");
}

/// The spinning satellite (Doyle; Skogestad and Postlethwaite, example 3.12): with unit
/// feedback `T = 1/(s+1) [[1, a], [−a, 1]]`, open-loop poles `±ja`.
fn satellite(a: f64) -> StateSpace {
    ss(
        &[&[0.0, a], &[-a, 0.0]],
        &[&[1.0, 0.0], &[0.0, 1.0]],
        &[&[1.0, a], &[-a, 1.0]],
        &[&[0.0, 0.0], &[0.0, 0.0]],
    )
}

#[test]
fn spinning_satellite_loop_at_a_time_hides_poor_multiloop_margin() {
    // S = I − T = 1/(s+1) [[s, −a], [a, s]]: each loop broken with the other closed sees
    // S_ii = s/(s + 1), l_i = 1/s (no phase crossover, PM 90° at ω = 1), and
    // |S_ii − 1/2| = |s − 1|/(2|s + 1|) = 1/2 at every frequency: α_i = 2.
    let a = 10.0;
    let l = satellite(a);
    for m in loop_at_a_time(&l).unwrap() {
        let what = format!("loop {}", m.channel);
        assert!(m.classical.closed_loop_stable);
        assert_eq!(m.classical.gain_margin(), None, "{what}: {m:?}");
        assert_eq!(m.classical.phase_margins.len(), 1, "{what}: {m:?}");
        assert_crossing(m.classical.phase_margin().unwrap(), 1.0, 90.0, 1e-9, &what);
        assert_close(m.disk.alpha, 2.0, 1e-9, &what);
    }
    // M = S − I/2 = 1/(2(s + 1)) [[s − 1, −2a], [2a, s − 1]] is normal (p I + q J with
    // J = [[0, −1], [1, 0]]), so μ = ρ(M) = σ̄(M) = √(1 + (ω + 2a)²)/(2√(1 + ω²)). With
    // b = 2a, the derivative of (1 + (ω + b)²)/(1 + ω²) vanishes where ω² + bω − 1 = 0,
    // ω* = (√(b² + 4) − b)/2 = √(a² + 1) − a, and the peak is (√(b² + 4) + b)/4 =
    // (√(a² + 1) + a)/2: α = 2(√(a² + 1) − a) ≈ 0.0998 for a = 10, against α_i = 2.
    let multi = multiloop_disk_margin(&l).unwrap();
    let root = (a * a + 1.0).sqrt();
    assert_disk(&multi.guaranteed, 2.0 * (root - a), root - a, 1e-6, "satellite");
    assert_close(multi.alpha_upper, 2.0 * (root - a), 1e-9, "satellite, α upper");
    assert_close(multi.frequency, root - a, 1e-6, "satellite, frequency");
}

/// `M = (I + L(jω))⁻¹ − I/2` for a 2×2 loop, by the closed-form inverse.
fn centred_sensitivity(l: &StateSpace, w: f64) -> [[c64; 2]; 2] {
    let g = l.freq_response(w).unwrap();
    let one = c64::new(1.0, 0.0);
    let (p, q, r, s) = (one + g[(0, 0)], g[(0, 1)], g[(1, 0)], one + g[(1, 1)]);
    let det = p * s - q * r;
    let half = c64::new(0.5, 0.0);
    [[s / det - half, -q / det], [-r / det, p / det - half]]
}

/// Spectral radius of a 2×2 complex matrix from its characteristic polynomial.
fn spectral_radius(m: [[c64; 2]; 2]) -> f64 {
    let tr = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = (tr * tr * 0.25 - det).sqrt();
    (tr * 0.5 + disc).norm().max((tr * 0.5 - disc).norm())
}

/// Largest singular value of a 2×2 complex matrix from the eigenvalues of `MᴴM`.
fn sigma_max_2x2(m: [[c64; 2]; 2]) -> f64 {
    let a = m[0][0].norm_sqr() + m[1][0].norm_sqr();
    let d = m[0][1].norm_sqr() + m[1][1].norm_sqr();
    let b = m[0][0].conj() * m[0][1] + m[1][0].conj() * m[1][1];
    let h = 0.5 * (a - d);
    (0.5 * (a + d) + (h * h + b.norm_sqr()).sqrt()).sqrt()
}

/// Maximum of `f` over `[lo, hi]`: a grid of `points` then golden-section search around the
/// best point.
fn maximise(f: impl Fn(f64) -> f64, lo: f64, hi: f64, points: usize) -> f64 {
    let step = (hi - lo) / points as f64;
    let best = (0..=points)
        .map(|k| lo + step * k as f64)
        .max_by(|x, y| f(*x).total_cmp(&f(*y)))
        .unwrap();
    let (mut a, mut b) = (best - step, best + step);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (x1, x2) = (b - r * (b - a), a + r * (b - a));
        if f(x1) > f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    f(best).max(f(0.5 * (a + b)))
}

/// μ of a 2×2 matrix with two complex scalar blocks, twice: the lower bound
/// `max_θ ρ(diag(1, e^{jθ}) M)` and the upper bound `min_x σ̄(diag(e^x, 1) M diag(e^{−x}, 1))`
/// (equal for two blocks).
fn mu_2x2(m: [[c64; 2]; 2]) -> (f64, f64) {
    let lower = maximise(
        |t| {
            let q = c64::new(t.cos(), t.sin());
            spectral_radius([m[0], [q * m[1][0], q * m[1][1]]])
        },
        0.0,
        2.0 * std::f64::consts::PI,
        3600,
    );
    let upper = -maximise(
        |x| {
            let e = x.exp();
            -sigma_max_2x2([[m[0][0], m[0][1] * e], [m[1][0] / e, m[1][1]]])
        },
        -20.0,
        20.0,
        4000,
    );
    (lower, upper)
}

/// `K₀/(s(s+1))` with a coupling gain `K₀`: `L = K₀ H`, `H = diag(1/(s(s+1)))`.
fn coupled_integrators() -> StateSpace {
    let h = append(&integrator_lag(1.0), &integrator_lag(1.0)).unwrap();
    let k0 = Matrix::from_fn(2, 2, |i, j| [[2.0, 1.0], [0.5, 3.0]][i][j]);
    series(&h, &StateSpace::gain(k0)).unwrap()
}

/// A 2×2 loop with different dynamics in each entry: integrators, lags and a direct coupling.
fn coupled_dynamics() -> StateSpace {
    ss(
        &[
            &[0.0, 0.0, 0.0, 0.0],
            &[0.0, -1.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, -3.0],
        ],
        &[&[1.0, 0.0], &[1.0, 0.5], &[0.0, 1.0], &[-0.4, 1.0]],
        &[&[1.5, 0.8, 0.0, 0.6], &[0.3, -0.5, 2.0, 1.2]],
        &[&[0.0, 0.0], &[0.0, 0.0]],
    )
}

#[test]
fn coupled_mimo_bounds_agree_and_are_below_loop_at_a_time() {
    for (name, l) in [
        ("K₀/(s(s+1))", coupled_integrators()),
        ("dynamic coupling", coupled_dynamics()),
    ] {
        let multi = multiloop_disk_margin(&l).unwrap();
        let lat = loop_at_a_time(&l).unwrap();
        assert!(lat.iter().all(|m| m.classical.closed_loop_stable), "{name}");
        assert!(multi.guaranteed.alpha > 0.0, "{name}: {multi:?}");
        // Two complex scalar blocks: the D-scaled upper bound is μ, so the bounds agree.
        assert_close(
            multi.guaranteed.alpha,
            multi.alpha_upper,
            1e-6,
            &format!("{name}: bounds"),
        );
        assert!(
            multi.guaranteed.alpha <= multi.alpha_upper * (1.0 + 1e-12),
            "{name}: {multi:?}"
        );
        // Perturbing one loop alone is a special case of perturbing all.
        let alpha_min = lat.iter().map(|m| m.disk.alpha).fold(f64::INFINITY, f64::min);
        assert!(
            multi.alpha_upper <= alpha_min * (1.0 + 1e-9),
            "{name}: {multi:?} vs {alpha_min}"
        );
        // μ at the reported frequency, computed independently, is 1/α.
        let (lower, upper) = mu_2x2(centred_sensitivity(&l, multi.frequency));
        assert_close(lower, upper, 1e-6, &format!("{name}: independent bounds"));
        assert_close(
            1.0 / multi.alpha_upper,
            lower,
            1e-6,
            &format!("{name}: μ at the peak"),
        );
        // No frequency of an independent grid has a larger μ than the guaranteed bound allows.
        for k in 0..=400 {
            let w = 10f64.powf(-3.0 + 6.0 * k as f64 / 400.0);
            let (_, upper) = mu_2x2(centred_sensitivity(&l, w));
            assert!(
                upper * multi.guaranteed.alpha <= 1.0 + 1e-6,
                "{name}: μ({w}) = {upper} above 1/α = {}",
                1.0 / multi.guaranteed.alpha
            );
        }
    }
}
