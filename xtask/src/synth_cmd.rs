//! `cargo xtask synth DESIGN.ron [--out DIR]`.

use std::path::PathBuf;

use anyhow::Context;
use synth::controller_file::{HinfController, MbPdController};
use synth::design::Design;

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
    let file = synth::pipeline::synthesize_design(&design)?;
    let path = file
        .write(&args.out)
        .with_context(|| format!("writing the controller of {}", args.design.display()))?;
    if !args.quiet {
        println!("design       {} ({})", file.name, file.controller.kind_name());
        if let Some(m) = file.controller.mbpd() {
            print_mbpd(m);
        }
        if let Some(h) = file.controller.hinf() {
            if args.trace {
                print_trace(h);
            }
            print_hinf(h);
        }
        println!("time         {:.3} ms", file.synthesis_time_s * 1e3);
        println!("written      {}", path.display());
    }
    Ok(())
}

fn print_mbpd(m: &MbPdController) {
    let d = &m.design;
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
    println!("gamma_opt    {:.9e}", h.gamma_opt);
    println!(
        "gamma        {:.9e}  (delivered, {:+.2e} relative)",
        h.gamma,
        h.gamma / h.gamma_opt - 1.0
    );
    println!("iterations   {}", h.iterations);
    println!(
        "certificate  closed-loop abscissa {:.4e}, ‖P⋆K‖∞ = {:.9e} ≤ γ (ratio {:.6}), bounded-real lemma at γ(1+1e-6) holds, order {}",
        c.closed_loop_abscissa,
        c.closed_loop_hinf_norm,
        c.norm_over_gamma,
        h.controller.a.nrows()
    );
    println!(
        "riccati      X: residual {:.1e}, condition {:.1e};  Y: residual {:.1e}, condition {:.1e};  ρ(XY)/γ² = {:.4}",
        c.x_residual, c.x_condition, c.y_residual, c.y_condition, c.rho_xy_over_gamma2
    );
}

fn print_trace(h: &HinfController) {
    println!(
        "{:>4}  {:>17}  {:>8}  {:>14}  note",
        "step", "gamma", "feasible", "ρ(XY)/γ²"
    );
    for (i, t) in h.trace.iter().enumerate() {
        println!(
            "{:>4}  {:>17.10e}  {:>8}  {:>14}  {}",
            i + 1,
            t.gamma,
            if t.feasible { "yes" } else { "no" },
            t.coupling.map_or_else(|| "-".to_string(), |c| format!("{c:.9}")),
            t.note.as_deref().unwrap_or("")
        );
    }
}
