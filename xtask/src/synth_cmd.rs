//! `cargo xtask synth DESIGN.ron [--out DIR]`.

use std::path::PathBuf;

use anyhow::Context;
use synth::controller_file::ControllerKind;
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
}

/// Synthesises, certifies and writes the controller.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let design = Design::load(&args.design)?;
    let file = synth::pipeline::synthesize_design(&design)?;
    let path = file
        .write(&args.out)
        .with_context(|| format!("writing the controller of {}", args.design.display()))?;
    if !args.quiet {
        match &file.controller {
            ControllerKind::Hinf(h) => {
                let c = &h.certificate;
                println!("design       {}", file.name);
                println!("gamma_opt    {:.9e}", h.gamma_opt);
                println!(
                    "gamma        {:.9e}  (delivered, {:+.2e} relative)",
                    h.gamma,
                    h.gamma / h.gamma_opt - 1.0
                );
                println!("iterations   {}", h.iterations);
                println!("time         {:.3} ms", file.synthesis_time_s * 1e3);
                println!(
                    "certificate  closed-loop abscissa {:.4e}, ‖P⋆K‖∞ = {:.9e} ≤ γ (ratio {:.6}), order {}",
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
        }
        println!("written      {}", path.display());
    }
    Ok(())
}
