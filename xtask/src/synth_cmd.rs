//! `cargo xtask synth DESIGN.ron [--out DIR]`.

use std::path::PathBuf;

use anyhow::Context;
use formats::Design;
use formats::MbPdDesign;
use formats::controller_file::{HinfController, PolytopicController};

/// Arguments of `synth`.
#[derive(clap::Args)]
pub struct Args {
    /// The design file.
    design: PathBuf,
    /// Directory for the controller file.
    #[arg(long, default_value = "controllers")]
    out: PathBuf,
    /// Print nothing but errors.
    #[arg(long)]
    quiet: bool,
    /// Print every γ tried, with the Riccati test's outcome.
    #[arg(long, conflicts_with = "quiet")]
    trace: bool,
}

/// Synthesises, certifies and writes the controller.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let design = Design::load(&args.design)?;
    // LMI syntheses take seconds: a spinner with the current step on a terminal.
    let spinner = crate::step_spinner(args.quiet);
    let progress = |step: &str| spinner.set_message(step.to_string());
    let file = synth::pipeline::synthesize_design_reporting(&design, &crate::toolchain(), &progress);
    spinner.finish_and_clear();
    let file = file?;
    let path = file
        .write(&args.out)
        .with_context(|| format!("writing the controller of {}", args.design.display()))?;
    if !args.quiet {
        println!("design       {} ({})", file.name, file.controller.kind_name());
        if let Some(d) = file.controller.mbpd_design() {
            print_mbpd(d);
        }
        if let Some(m) = file.controller.spatial_mbpd() {
            println!("robot        {:?}, N = {} joints", m.robot.name, m.robot.dof());
        }
        if let Some(h) = file.controller.hinf() {
            if args.trace {
                print_trace(h);
            }
            print_hinf(h);
        }
        if let Some(p) = file.controller.polytopic() {
            print_polytopic(p);
        }
        println!("time         {:.3} ms", file.synthesis_time_s * 1e3);
        println!("written      {}", path.display());
    }
    Ok(())
}

fn print_mbpd(d: &MbPdDesign) {
    println!("omega_panel  {:.6e} rad/s  (11) with Table II", d.omega_panel);
    println!("omega_slosh  {:.6e} rad/s  (11)", d.omega_slosh);
    println!("omega_res    {:.6e} rad/s  (10)", d.omega_res);
    println!(
        "omega_h      {:.6e} rad/s  (9), r = {}",
        d.omega_h, d.bandwidth_ratio
    );
    println!("K_P, K_D     {:?}, {:?}  (6), zeta = {}", d.kp, d.kd, d.zeta);
    println!(
        "c_h model    {}",
        if d.model_coriolis {
            "nominal ĉ_h"
        } else {
            "ĉ_h = 0"
        }
    );
    for note in &d.notes {
        println!("note         {note}");
    }
}

fn print_hinf(h: &HinfController) {
    let c = &h.certificate;
    for line in crate::hinf_text::gamma_opt_lines(c) {
        println!("{line}");
    }
    if let Some(n) = h.h2_norm {
        println!("h2 bound     {n:.6e}  (closed-loop H∞ norm of the H2 controller)");
    }
    println!(
        "gamma        {:.9e}  (delivered: the level certified for this controller, {:+.2e} relative to gamma_opt)",
        h.gamma,
        h.gamma / h.gamma_opt - 1.0
    );
    println!("iterations   {}", h.iterations);
    println!(
        "certificate  closed-loop abscissa {:.4e}, ‖P⋆K‖∞ = {:.9e} ≤ γ (ratio {:.6}), bounded-real lemma at γ(1+1e-6) holds, order {}{}",
        c.closed_loop_abscissa,
        c.closed_loop_hinf_norm,
        c.norm_over_gamma,
        h.controller.a.nrows(),
        if c.closed_loop_blocks > 1 {
            format!(
                "; the closed loop is {} decoupled blocks, checked one by one",
                c.closed_loop_blocks
            )
        } else {
            String::new()
        }
    );
    for line in crate::hinf_text::certificate_lines(c) {
        println!("{line}");
    }
}

fn print_polytopic(p: &PolytopicController) {
    let c = &p.certificate;
    println!(
        "gamma_lmi    {:.9e}  (largest vertex Riccati γ_opt {:.9e})",
        c.gamma_lmi, c.gamma_vertex_max
    );
    println!(
        "gamma        {:.9e}  (delivered, {:+.2e} relative)",
        p.gamma,
        p.gamma / c.gamma_lmi - 1.0
    );
    println!(
        "LMIs         {} (2^(l+1) + 1) over {} vertices; γ problem {}",
        c.lmi_count,
        p.vertices.len(),
        c.gamma_problem_summary()
    );
    let worst = c
        .vertices
        .iter()
        .map(|v| v.norm_over_gamma)
        .fold(0.0_f64, f64::max);
    let abscissa = c
        .vertices
        .iter()
        .map(|v| v.closed_loop_abscissa)
        .fold(f64::NEG_INFINITY, f64::max);
    let margin = c
        .vertices
        .iter()
        .map(|v| v.common_lyapunov.min_eigenvalue)
        .fold(f64::INFINITY, f64::min);
    println!(
        "certificate  every vertex: abscissa ≤ {abscissa:.4e}, ‖P⋆K‖∞/γ ≤ {worst:.6}, common-Lyapunov margin ≥ {margin:.3e}; {} interior points stable (max abscissa {:.4e})",
        c.interior_points, c.interior_max_abscissa
    );
}

fn print_trace(h: &HinfController) {
    println!(
        "{:>4}  {:>5}  {:>17}  {:>10}  {:>12}  {:>25}  why",
        "step", "block", "gamma", "verdict", "ρ(XY)/γ²", "bracket after"
    );
    for (i, t) in h.trace.iter().enumerate() {
        let verdict = if t.feasible {
            "feasible"
        } else if t.undecided {
            "undecided"
        } else {
            "infeasible"
        };
        let why = match (&t.note, t.feasible) {
            (Some(n), _) => n.clone(),
            (None, true) => "X∞ ≥ 0, Y∞ ≥ 0 stabilising, ρ(XY) < γ²".to_string(),
            (None, false) => String::new(),
        };
        println!(
            "{:>4}  {:>5}  {:>17.10e}  {:>10}  {:>12}  [{:.4e}, {:.4e}]  {}",
            i + 1,
            t.block + 1,
            t.gamma,
            verdict,
            t.coupling.map_or_else(|| "-".to_string(), |c| format!("{c:.6}")),
            t.bracket.0,
            t.bracket.1,
            why
        );
    }
}
