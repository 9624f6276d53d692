//! The lines `synth` and `inspect` print about an H∞ certificate: the method and why, what
//! γ_opt is, ε, the controller's conditioning and the Riccati evidence.

use formats::{ControllerRoute, GammaOptKind, HinfCertificate};

/// `method …`, `epsilon …`, `conditioning …` and, for the Riccati routes, `riccati …` lines.
pub fn certificate_lines(c: &HinfCertificate) -> Vec<String> {
    let mut lines = vec![format!("method       {}: {}", c.method.name(), c.method_reason)];
    if let Some(e) = &c.regularization {
        lines.push(format!(
            "epsilon      {e}  (the central controller of the plant regularised with these ε, certified on the plant as given)"
        ));
    }
    if c.route == ControllerRoute::H2 {
        lines.push(
            "controller   the H2 controller: no central controller passed its certificate (see --trace)"
                .into(),
        );
    }
    let k = &c.conditioning;
    lines.push(format!(
        "conditioning controller poles |λ| from {:.3e} to {:.3e} rad/s (max Re λ {:.3e}); peak gain sup σ̄(K(jω)) {:.3e}",
        k.slowest_pole, k.fastest_pole, k.pole_abscissa, k.peak_gain
    ));
    if let Some(r) = &c.riccati {
        lines.push(format!(
            "riccati      X: residual {:.1e}, condition {:.1e}, basis {:.1e}, min eig {:.3e}",
            r.x_residual, r.x_condition, r.x_basis_condition, r.x_min_eig
        ));
        lines.push(format!(
            "             Y: residual {:.1e}, condition {:.1e}, basis {:.1e}, min eig {:.3e};  ρ(XY)/γ² {:.6}",
            r.y_residual, r.y_condition, r.y_basis_condition, r.y_min_eig, r.rho_xy_over_gamma2
        ));
    }
    lines
}

/// `gamma_opt …` and `bracket …`: the optimum or the infimum approached, with the bracket.
pub fn gamma_opt_lines(c: &HinfCertificate) -> Vec<String> {
    let what = match c.gamma_opt_kind {
        GammaOptKind::Attained => "the optimum",
        GammaOptKind::Infimum => "the infimum approached (a singular problem: not attained)",
    };
    let first = if c.gamma_opt_is_zero {
        format!(
            "gamma_opt    0 to working precision: the floor {:.4e} is feasible",
            c.gamma_opt
        )
    } else {
        format!("gamma_opt    {:.9e}  ({what})", c.gamma_opt)
    };
    vec![
        first,
        format!(
            "bracket      [{:.6e}, {:.6e}]  lower end: {}",
            c.gamma_lower, c.gamma_opt, c.gamma_lower_reason
        ),
    ]
}
