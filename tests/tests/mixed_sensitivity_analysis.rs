//! The frequency-domain analysis of mixed-sensitivity controller files against a dense sweep
//! done here: Skogestad and Postlethwaite's Example 2.11 (`designs/mixsyn_example.ron`, SISO,
//! W_S and W_U) and a 2×2 coupled plant with W_S, W_U and a high-pass W_T written to a temporary
//! design file.
//!
//! For every weighted function (`S` with W_S, `KS` with W_U, `T` with W_T) the analysis's
//! `weighted_peak_over_gamma` (the level-set H∞ norm of its own realization of `W X`, over the
//! certified γ) must be at most 1 + 1e-6 and agree within 1e-3 with `max σ̄(W(jω) X(jω))/γ`
//! over 10⁻⁶ … 10⁶ rad/s, where `X(jω)` is formed from `G(jω)`, `K(jω)` and `W(jω)` by complex
//! matrix algebra (nalgebra, not the `lti` realizations), every local maximum refined by golden
//! section; the sweep must never exceed γ (1 + 1e-6) times the reported value. The unweighted
//! peaks are checked the same way, the MIMO loop functions exist with finite peaks, the
//! multi-loop disk margin is at most every loop-at-a-time one, and the JSON has the numbers.

use std::path::Path;

use formats::ControllerFile;
use formats::controller_file::{ControllerKind, MixedSensitivityController, Realization};
use formats::weights::DiagonalWeight;
use nalgebra::{Complex, DMatrix};
use sim::analysis::{Analysis, AnalysisOptions, analyze};

type C = Complex<f64>;
type CMat = DMatrix<C>;

/// Points of the logarithmic sweep over 10⁻⁶ … 10⁶ rad/s (2000 per decade).
const SWEEP_POINTS: usize = 24_001;
/// Golden-section steps refining each local maximum of the sweep.
const GOLDEN_STEPS: usize = 80;

const MIMO_DESIGN: &str = r#"// A 2×2 coupled stable plant, all three weights (W_T high-pass).
(
    name: "mixsyn_mimo",
    plant: MixedSensitivity(
        g: Transfer([
            [Rational(gain: 1.0, num: [1.0], den: [1.0, 1.0]), Rational(gain: 0.5, num: [1.0], den: [1.0, 2.0])],
            [Rational(gain: 0.2, num: [1.0], den: [1.0, 1.0]), Rational(gain: 1.0, num: [1.0], den: [1.0, 3.0])],
        ]),
        ws: Repeat(size: 2, weight: PerformanceStandard(m_s: 2.0, omega_b: 1.0, eps: 1e-3, k: 1)),
        wu: Repeat(size: 2, weight: Gain(0.1)),
        wt: Diagonal([
            FirstOrder(gain: 1.0, zero: 1.0, pole: 20.0),
            FirstOrder(gain: 1.5, zero: 2.0, pole: 40.0),
        ]),
    ),
    hinf: (gamma_rel_tol: 1e-8),
)
"#;

/// A realization as nalgebra matrices (the sizes of `B` and `C` from `A` and `D`).
struct System {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl System {
    fn of(r: &Realization) -> Self {
        let (n, p, m) = (r.a.nrows(), r.d.nrows(), r.d.ncols());
        let mat = |rows: &[Vec<f64>], nr: usize, nc: usize| DMatrix::from_fn(nr, nc, |i, j| rows[i][j]);
        Self {
            a: mat(r.a.rows(), n, n),
            b: mat(r.b.rows(), n, m),
            c: mat(r.c.rows(), p, n),
            d: mat(r.d.rows(), p, m),
        }
    }

    /// `C (jωI − A)⁻¹ B + D` by complex LU.
    fn at(&self, omega: f64) -> CMat {
        let re = |m: &DMatrix<f64>| m.map(|x| C::new(x, 0.0));
        let n = self.a.nrows();
        if n == 0 {
            return re(&self.d);
        }
        let resolvent = CMat::from_fn(n, n, |i, j| {
            C::new(-self.a[(i, j)], if i == j { omega } else { 0.0 })
        });
        let x = resolvent.lu().solve(&re(&self.b)).expect("jω is not a pole");
        re(&self.c) * x + re(&self.d)
    }

    /// `D` (the response at ω = ∞).
    fn at_infinity(&self) -> CMat {
        self.d.map(|x| C::new(x, 0.0))
    }
}

fn identity(n: usize) -> CMat {
    CMat::identity(n, n)
}

fn inverse(m: CMat) -> CMat {
    m.try_inverse().expect("I + G K is invertible")
}

fn sigma_max(m: &CMat) -> f64 {
    m.singular_values().max()
}

/// `diag(w_i(jω))` of a checked weight, from its entries' own responses.
fn weight_at(w: &DiagonalWeight, omega: f64) -> CMat {
    let entries = w.entries();
    let mut out = CMat::zeros(entries.len(), entries.len());
    for (i, e) in entries.iter().enumerate() {
        out[(i, i)] = e.response(C::new(0.0, omega));
    }
    out
}

/// The loop functions at one frequency from `G(jω)` and `K(jω)`.
struct Functions {
    so: CMat,
    to: CMat,
    si: CMat,
    ti: CMat,
    cso: CMat,
    psi: CMat,
}

impl Functions {
    fn of(g: &CMat, k: &CMat) -> Self {
        let (ny, nu) = (g.nrows(), g.ncols());
        let so = inverse(identity(ny) + g * k);
        let si = inverse(identity(nu) + k * g);
        Self {
            to: g * k * &so,
            ti: k * g * &si,
            cso: k * &so,
            psi: g * &si,
            so,
            si,
        }
    }

    fn get(&self, name: &str) -> &CMat {
        match name {
            "S" | "So" => &self.so,
            "T" | "To" => &self.to,
            "KS" | "CSo" => &self.cso,
            "Si" => &self.si,
            "Ti" => &self.ti,
            "PSi" => &self.psi,
            other => panic!("unknown function {other}"),
        }
    }
}

/// The largest value of `f` over ω = 0 and the logarithmic sweep, every interior local
/// maximum refined by golden section in log ω; returns (value, frequency).
fn sweep_max(f: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let omega: Vec<f64> = (0..SWEEP_POINTS)
        .map(|k| 10f64.powf(-6.0 + 12.0 * k as f64 / (SWEEP_POINTS - 1) as f64))
        .collect();
    let values: Vec<f64> = omega.iter().map(|&w| f(w)).collect();
    let mut best = (f(0.0), 0.0);
    for (&w, &v) in omega.iter().zip(&values) {
        if v > best.0 {
            best = (v, w);
        }
    }
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    for k in 1..SWEEP_POINTS - 1 {
        if values[k] < values[k - 1] || values[k] < values[k + 1] {
            continue;
        }
        let (mut lo, mut hi) = (omega[k - 1].ln(), omega[k + 1].ln());
        let g = |x: f64| f(x.exp());
        let (mut x1, mut x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        let (mut f1, mut f2) = (g(x1), g(x2));
        for _ in 0..GOLDEN_STEPS {
            if f1 >= f2 {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - phi * (hi - lo);
                f1 = g(x1);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + phi * (hi - lo);
                f2 = g(x2);
            }
        }
        for (x, v) in [(x1, f1), (x2, f2)] {
            if v > best.0 {
                best = (v, x.exp());
            }
        }
    }
    best
}

fn mixed(file: &ControllerFile) -> &MixedSensitivityController {
    match &file.controller {
        ControllerKind::MixedSensitivity(m) => m,
        _ => panic!("not a mixed-sensitivity controller file"),
    }
}

fn synthesize(path: &Path) -> ControllerFile {
    let design = formats::Design::load(path).expect("the design loads");
    synth::pipeline::synthesize_design(&design, &formats::Toolchain::new("", "test")).expect("synthesis")
}

/// Every check of the module documentation on one controller file (the MIMO functions and the
/// multi-loop margins when G is not 1×1).
fn check_file(file: &ControllerFile, label: &str) -> Analysis {
    let m = mixed(file);
    let gamma = m.hinf.gamma;
    assert_eq!(file.controller.hinf().map(|h| h.gamma), Some(gamma));
    let g = System::of(&m.g);
    let k = System::of(&m.hinf.controller);
    let (ny, nu) = (g.d.nrows(), g.d.ncols());
    assert_eq!((k.d.nrows(), k.d.ncols()), (nu, ny), "{label}: K is nu×ny");
    let check = |name: &str, block: &Option<formats::weights::WeightBlock>| {
        block
            .as_ref()
            .map(|b| b.check(name).expect("the stored weight checks"))
    };
    let (ws, wu, wt) = (check("W_S", &m.ws), check("W_U", &m.wu), check("W_T", &m.wt));
    let analysis = analyze(file, AnalysisOptions::default()).expect("analysis");
    assert_eq!(analysis.kind, "mixed_sensitivity");
    assert_eq!(analysis.gamma, gamma);
    let functions_at = |w: f64| Functions::of(&g.at(w), &k.at(w));

    let weight_of = |name: &str| match name {
        "S" => ws.as_ref(),
        "KS" => wu.as_ref(),
        "T" => wt.as_ref(),
        _ => None,
    };
    let mimo = ny > 1 || nu > 1;
    let mut names: Vec<&str> = vec!["S", "KS", "T"];
    if mimo {
        names.extend(["So", "Si", "To", "Ti", "CSo", "PSi"]);
    }
    let found: Vec<&str> = analysis.functions.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(found, names, "{label}: the functions of the analysis");

    for view in &analysis.functions {
        let name = view.name.as_str();
        let what = format!("{label}: {name}");
        assert!(
            view.peak.value.is_finite() && view.peak.value > 0.0,
            "{what}: peak {:?}",
            view.peak
        );
        assert_eq!(view.curve.len(), analysis.omega().len(), "{what}: curve length");

        // The unweighted peak against the sweep of σ̄(X(jω)).
        let (swept, at) = sweep_max(&|w| sigma_max(functions_at(w).get(name)));
        let rel = (swept - view.peak.value).abs() / view.peak.value;
        eprintln!(
            "{what}: ‖X‖∞ analysis {:.9e} at {:.4e}, sweep {swept:.9e} at {at:.4e}, relative {rel:.2e}",
            view.peak.value, view.peak.frequency
        );
        assert!(
            rel <= 1e-3,
            "{what}: unweighted peak, relative difference {rel:.3e}"
        );
        assert!(
            swept <= view.peak.value * (1.0 + 1e-6),
            "{what}: the sweep {swept:.9e} exceeds the level-set peak {:.9e}",
            view.peak.value
        );

        let weight = weight_of(name);
        assert_eq!(
            view.weighted_peak_over_gamma.is_some(),
            weight.is_some(),
            "{what}: weighted peak present exactly when the function is weighted"
        );
        let (Some(weight), Some(over)) = (weight, view.weighted_peak_over_gamma) else {
            continue;
        };
        assert!(
            over.value <= 1.0 + 1e-6,
            "{what}: ‖W X‖∞/γ = {:.9e} exceeds 1 for a certified design",
            over.value
        );
        let weighted = |w: f64| sigma_max(&(weight_at(weight, w) * functions_at(w).get(name)));
        let (swept, at) = sweep_max(&weighted);
        let swept_over = swept / gamma;
        let rel = (swept_over - over.value).abs() / over.value;
        eprintln!(
            "{what}: ‖W X‖∞/γ analysis {:.9e} at {:.4e}, sweep {swept_over:.9e} at {at:.4e}, relative {rel:.2e} \
             (γ = {gamma:.9e})",
            over.value, over.frequency
        );
        assert!(
            rel <= 1e-3,
            "{what}: weighted peak over γ, analysis {:.9e} against sweep {swept_over:.9e}: relative {rel:.3e}",
            over.value
        );
        assert!(
            swept <= gamma * (1.0 + 1e-6) * over.value,
            "{what}: the sweep {swept:.9e} exceeds γ (1 + 1e-6) × {:.9e}",
            over.value
        );
        // The reported value is attained at the reported frequency.
        let there = if over.frequency.is_finite() {
            weighted(over.frequency)
        } else {
            let x = Functions::of(&g.at_infinity(), &k.at_infinity());
            let hf = weight.high_frequency_gains();
            let w = CMat::from_fn(hf.len(), hf.len(), |i, j| {
                C::new(if i == j { hf[i] } else { 0.0 }, 0.0)
            });
            sigma_max(&(w * x.get(name)))
        };
        let rel_there = (there / gamma - over.value).abs() / over.value;
        assert!(
            rel_there <= 1e-8,
            "{what}: σ̄(W X)/γ at the reported ω = {:.6e} is {:.9e}, not {:.9e}",
            over.frequency,
            there / gamma,
            over.value
        );
        // The bound γ / min_i |w_i(jω)| on the grid, the one ‖W X‖∞ ≤ γ implies for σ̄(X).
        let bound = view.bound.as_ref().expect("a weighted function has a bound");
        for (b, &w) in bound.iter().zip(analysis.omega()) {
            let smallest = weight
                .entries()
                .iter()
                .map(|e| e.response(C::new(0.0, w)).norm())
                .fold(f64::INFINITY, f64::min);
            let want = gamma / smallest;
            assert!((b - want).abs() <= 1e-12 * want, "{what}: bound at ω = {w}");
            assert!(
                sigma_max(functions_at(w).get(name)) <= b * (1.0 + 1e-6),
                "{what}: σ̄(X) above its implied bound at ω = {w}"
            );
        }
    }

    // The JSON view.
    let json = analysis.to_json();
    for view in &analysis.functions {
        let entry = &json["functions"][view.name.as_str()];
        assert_eq!(
            entry["peak"].as_f64(),
            Some(view.peak.value),
            "{label}: JSON peak of {}",
            view.name
        );
        match view.weighted_peak_over_gamma {
            Some(over) => {
                let got = entry["weighted_peak_over_gamma"].as_f64();
                assert_eq!(
                    got,
                    Some(over.value),
                    "{label}: JSON functions.{}.weighted_peak_over_gamma",
                    view.name
                );
            }
            None => assert!(
                entry["weighted_peak_over_gamma"].is_null(),
                "{label}: JSON functions.{}.weighted_peak_over_gamma should be null: {entry}",
                view.name
            ),
        }
    }
    assert_eq!(json["gamma"].as_f64(), Some(gamma));
    assert_eq!(json["kind"].as_str(), Some("mixed_sensitivity"));

    // Margins: at the plant input and output; the MIMO multi-loop margin is at most every
    // loop-at-a-time margin.
    assert_eq!(analysis.margins.len(), 2, "{label}: two loop-breaking points");
    for point in &analysis.margins {
        let size = if point.name.contains("input") { nu } else { ny };
        assert_eq!(point.loop_at_a_time.len(), size, "{label}: {}", point.name);
        for lm in &point.loop_at_a_time {
            assert!(
                lm.disk.alpha > 0.0,
                "{label}: {} loop {}: α = {}",
                point.name,
                lm.channel,
                lm.disk.alpha
            );
        }
        match (&point.multiloop, size > 1) {
            (Some(multi), true) => {
                let alpha = multi.guaranteed.alpha;
                assert!(
                    alpha > 0.0 && alpha.is_finite(),
                    "{label}: {}: multi-loop α = {alpha}",
                    point.name
                );
                // The bracket may close to rounding (μ equals its D-scaled bound for two
                // complex scalar blocks).
                assert!(
                    alpha <= multi.alpha_upper * (1.0 + 1e-9),
                    "{label}: {}: α bracket: guaranteed {alpha:.12e} (at ω = {:.6e}) > upper {:.12e} (at ω = {:.6e})",
                    point.name,
                    multi.guaranteed.frequency,
                    multi.alpha_upper,
                    multi.frequency
                );
                for lm in &point.loop_at_a_time {
                    eprintln!(
                        "{label}: {}: multi-loop α {alpha:.6e} (upper {:.6e}), loop {} α {:.6e}",
                        point.name, multi.alpha_upper, lm.channel, lm.disk.alpha
                    );
                    assert!(
                        alpha <= lm.disk.alpha,
                        "{label}: {}: multi-loop α {alpha:.9e} > loop {} α {:.9e}",
                        point.name,
                        lm.channel,
                        lm.disk.alpha
                    );
                }
            }
            (None, false) => {}
            (multi, _) => panic!(
                "{label}: {}: multi-loop margin {multi:?} for {size} loops",
                point.name
            ),
        }
    }
    analysis
}

#[test]
fn siso_example_weighted_peaks_match_a_dense_sweep() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../designs/mixsyn_example.ron");
    let file = synthesize(Path::new(path));
    let m = mixed(&file);
    assert!(m.ws.is_some() && m.wu.is_some() && m.wt.is_none());
    let analysis = check_file(&file, "mixsyn_example");
    let weighted: Vec<&str> = analysis
        .functions
        .iter()
        .filter(|f| f.weighted_peak_over_gamma.is_some())
        .map(|f| f.name.as_str())
        .collect();
    assert_eq!(weighted, ["S", "KS"]);
    let json = analysis.to_json();
    assert!(json["functions"]["S"]["weighted_peak_over_gamma"].is_f64());
    assert!(json["functions"]["KS"]["weighted_peak_over_gamma"].is_f64());
    assert!(json["functions"]["T"]["weighted_peak_over_gamma"].is_null());
}

#[test]
fn mimo_design_weighted_peaks_match_a_dense_sweep() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("mixsyn_mimo.ron");
    std::fs::write(&path, MIMO_DESIGN).expect("write the design");
    let file = synthesize(&path);
    let m = mixed(&file);
    assert!(m.ws.is_some() && m.wu.is_some() && m.wt.is_some());
    let g = System::of(&m.g);
    assert_eq!((g.d.nrows(), g.d.ncols()), (2, 2));
    eprintln!(
        "mixsyn_mimo: γ = {:.9e}, G has {} states",
        m.hinf.gamma,
        g.a.nrows()
    );
    let analysis = check_file(&file, "mixsyn_mimo");
    for name in ["So", "Si", "To", "Ti", "CSo", "PSi"] {
        let view = analysis
            .functions
            .iter()
            .find(|f| f.name == name)
            .unwrap_or_else(|| panic!("{name} missing"));
        assert!(view.peak.value.is_finite(), "{name}: peak {:?}", view.peak);
    }
    let json = analysis.to_json();
    for name in ["S", "KS", "T"] {
        assert!(
            json["functions"][name]["weighted_peak_over_gamma"].is_f64(),
            "functions.{name}.weighted_peak_over_gamma: {}",
            json["functions"][name]
        );
    }
    for name in ["So", "Si", "To", "Ti", "CSo", "PSi"] {
        assert!(json["functions"][name]["peak"].is_f64(), "functions.{name}.peak");
    }
    assert!(
        json["margins"].as_array().is_some_and(|points| points
            .iter()
            .all(|p| p["multiloop"]["guaranteed"]["alpha"].is_f64())),
        "multi-loop α in the JSON"
    );
}
