//! `cargo xtask inspect CONTROLLER.ron [--json] [--export m|json [--vertex K] [--output PATH]]`,
//! or `cargo xtask inspect DESIGN.ron [--frequency W]`.

use std::path::PathBuf;

use anyhow::Context;
use formats::controller_file::{ControllerFile, PartitionedPlant, Realization};
use serde_json::{Value, json};

/// Export formats of a realization.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Export {
    /// Octave/MATLAB script: `K = ss(A, B, C, D)`.
    M,
    /// Plain JSON `{a, b, c, d}` for python-control.
    Json,
}

/// Arguments of `inspect`.
#[derive(clap::Args)]
pub struct Args {
    /// A controller file, or a design file (then its weights are shown).
    file: PathBuf,
    /// For a design file: also show each weight's gain at this frequency (rad/s).
    #[arg(long)]
    frequency: Option<f64>,
    /// Print the whole file as JSON.
    #[arg(long, conflicts_with = "export")]
    json: bool,
    /// Write the controller realization in this format.
    #[arg(long, value_enum)]
    export: Option<Export>,
    /// Where to write the export (default: next to the controller file, `.m` or `.json`).
    #[arg(long, requires = "export")]
    output: Option<PathBuf>,
    /// For a polytopic controller: export only vertex K (from 0) instead of all vertices.
    #[arg(long, requires = "export")]
    vertex: Option<usize>,
}

/// Shows, prints as JSON, or exports a controller; or shows a design's weights.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if !is_controller_file(&args.file)? {
        if args.export.is_some() || args.json {
            anyhow::bail!(
                "{} is a design file: --export and --json apply to controller files; run `cargo xtask synth {}` first and inspect the controller file it writes",
                args.file.display(),
                args.file.display()
            );
        }
        return inspect_design(args);
    }
    let file = ControllerFile::load(&args.file)?;
    if let Some(format) = args.export {
        return export(args, &file, format);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&to_json(&file))?);
        return Ok(());
    }
    print_summary(&file);
    Ok(())
}

/// The JSON view: `name`, `kind`, and for H∞ kinds `gamma`, `gamma_opt`,
/// `controller: {a,b,c,d}`, `plant: {a,b,c,d,nmeas,ncon}`, `certificate`.
fn to_json(file: &ControllerFile) -> Value {
    let mut v = json!({
        "format": file.format,
        "name": file.name,
        "kind": file.controller.kind_name(),
        "design_hash": file.design_hash,
        "toolchain": file.toolchain,
        "synthesis_time_s": file.synthesis_time_s,
    });
    if let Some(d) = file.controller.mbpd_design() {
        v["kp"] = json!(d.kp);
        v["kd"] = json!(d.kd);
        v["omega_panel"] = json!(d.omega_panel);
        v["omega_slosh"] = json!(d.omega_slosh);
        v["omega_res"] = json!(d.omega_res);
        v["omega_h"] = json!(d.omega_h);
        v["zeta"] = json!(d.zeta);
        v["bandwidth_ratio"] = json!(d.bandwidth_ratio);
        v["model_coriolis"] = json!(d.model_coriolis);
        v["space"] = serde_json::to_value(d.space).unwrap_or(Value::Null);
        v["notes"] = json!(d.notes);
    }
    if let Some(m) = file.controller.mbpd() {
        v["model"] = serde_json::to_value(&m.model).unwrap_or(Value::Null);
    }
    if let Some(m) = file.controller.spatial_mbpd() {
        v["robot"] = serde_json::to_value(&m.robot).unwrap_or(Value::Null);
        v["appendages"] = serde_json::to_value(m.appendages).unwrap_or(Value::Null);
        v["joints"] = json!(m.robot.dof());
    }
    if let Some(h) = file.controller.hinf() {
        v["gamma"] = json!(h.gamma);
        v["gamma_opt"] = json!(h.gamma_opt);
        v["iterations"] = json!(h.iterations);
        v["controller"] = realization_json(&h.controller);
        v["plant"] = plant_json(&h.plant);
        v["certificate"] = serde_json::to_value(&h.certificate).unwrap_or(Value::Null);
    }
    if let Some(p) = file.controller.polytopic() {
        v["gamma"] = json!(p.gamma);
        v["gamma_opt"] = json!(p.gamma_opt);
        v["gamma_lmi"] = json!(p.gamma_opt);
        v["lmi_count"] = json!(p.certificate.lmi_count);
        // The contract's `controller` and `plant` for LPV kinds: those of vertex 0 (θ at the
        // lower corner of the box); every vertex is in `vertices`.
        if let Some(first) = p.vertices.first() {
            v["controller"] = realization_json(&first.controller);
            v["plant"] = plant_json(&first.plant);
        }
        v["vertices"] = Value::Array(
            p.vertices
                .iter()
                .map(|e| json!({ "controller": realization_json(&e.controller), "plant": plant_json(&e.plant) }))
                .collect(),
        );
        v["certificate"] = serde_json::to_value(&p.certificate).unwrap_or(Value::Null);
    }
    if let formats::ControllerKind::MixedSensitivity(m) = &file.controller {
        v["g"] = realization_json(&m.g);
        for (key, block) in [("ws", &m.ws), ("wu", &m.wu), ("wt", &m.wt)] {
            v[key] = serde_json::to_value(block).unwrap_or(Value::Null);
        }
    }
    if let formats::ControllerKind::LpvHinf(l) = &file.controller {
        v["psm"] = serde_json::to_value(&l.psm).unwrap_or(Value::Null);
        v["vertex_theta"] = json!(l.vertex_theta);
        v["model"] = serde_json::to_value(&l.model).unwrap_or(Value::Null);
    }
    v
}

fn realization_json(r: &Realization) -> Value {
    json!({ "a": r.a.rows(), "b": r.b.rows(), "c": r.c.rows(), "d": r.d.rows() })
}

fn plant_json(p: &PartitionedPlant) -> Value {
    json!({ "a": p.a.rows(), "b": p.b.rows(), "c": p.c.rows(), "d": p.d.rows(), "nmeas": p.nmeas, "ncon": p.ncon })
}

fn print_summary(file: &ControllerFile) {
    println!("name         {}", file.name);
    println!("kind         {}", file.controller.kind_name());
    println!("design hash  {}", file.design_hash);
    let t = &file.toolchain;
    println!(
        "toolchain    {} ({}, {})",
        t.version,
        t.commit.as_deref().unwrap_or("commit unknown"),
        t.rustc
    );
    if let Some(m) = file.controller.spatial_mbpd() {
        println!("robot        {:?}, N = {} joints", m.robot.name, m.robot.dof());
    }
    if let Some(d) = file.controller.mbpd_design() {
        println!("K_P, K_D     {:?}, {:?}", d.kp, d.kd);
        println!(
            "frequencies  omega_panel {:.6e}, omega_slosh {:.6e}, omega_res {:.6e}, omega_h {:.6e} rad/s",
            d.omega_panel, d.omega_slosh, d.omega_res, d.omega_h
        );
        for note in &d.notes {
            println!("note         {note}");
        }
    }
    if let formats::ControllerKind::MixedSensitivity(m) = &file.controller {
        print_mixed(m);
    }
    if let Some(p) = file.controller.polytopic() {
        let c = &p.certificate;
        println!(
            "gamma        {:.9e}  (LMI optimum {:.9e}; largest vertex Riccati γ_opt {:.9e})",
            p.gamma, c.gamma_lmi, c.gamma_vertex_max
        );
        println!(
            "LMIs         {} (2^(l+1) + 1); γ problem {}; centring {:?}",
            c.lmi_count,
            c.gamma_problem_summary(),
            c.centring_problem.status
        );
        println!(
            "vertices     {}, controller order {}; X_cl condition {:.3e}",
            p.vertices.len(),
            p.vertices.first().map_or(0, |v| v.controller.a.nrows()),
            c.lyapunov_condition
        );
        for (k, v) in c.vertices.iter().enumerate() {
            println!(
                "vertex {k:<5} abscissa {:.4e}; ‖P⋆K‖∞/γ {:.8}; common-Lyapunov margin {:.3e}; vertex γ_opt {:.6e}",
                v.closed_loop_abscissa,
                v.norm_over_gamma,
                v.common_lyapunov.min_eigenvalue,
                v.vertex_gamma_opt
            );
        }
        println!(
            "interior     {} random points: max abscissa {:.4e}, max bounded-real eigenvalue {:.3e}",
            c.interior_points, c.interior_max_abscissa, c.interior_max_lyapunov_eigenvalue
        );
    }
    if let Some(h) = file.controller.hinf() {
        {
            let c = &h.certificate;
            println!("gamma        {:.9e}  (delivered: the level certified)", h.gamma);
            for line in crate::hinf_text::gamma_opt_lines(c) {
                println!("{line}");
            }
            println!(
                "controller   order {}, {} measurements → {} controls",
                h.controller.a.nrows(),
                h.plant.nmeas,
                h.plant.ncon
            );
            println!(
                "plant        {} states, {} inputs, {} outputs",
                h.plant.a.nrows(),
                h.plant.b.ncols(),
                h.plant.c.nrows()
            );
            println!(
                "certificate  abscissa {:.4e}; ‖P⋆K‖∞ {:.9e} (upper {:.9e}) at ω = {:.4e} rad/s; ratio to γ {:.8}",
                c.closed_loop_abscissa,
                c.closed_loop_hinf_norm,
                c.closed_loop_hinf_norm_upper,
                c.peak_frequency,
                c.norm_over_gamma
            );
            for line in crate::hinf_text::certificate_lines(c) {
                println!("{line}");
            }
        }
    }
}

/// The plant G and the weights of a mixed-sensitivity controller.
fn print_mixed(m: &formats::controller_file::MixedSensitivityController) {
    let g = &m.g;
    println!(
        "G            {}×{}, {} states (minimal); A = {:?}, B = {:?}, C = {:?}, D = {:?}",
        g.d.nrows(),
        g.d.ncols(),
        g.a.nrows(),
        g.a.rows(),
        g.b.rows(),
        g.c.rows(),
        g.d.rows()
    );
    for (name, block) in [("W_S", &m.ws), ("W_U", &m.wu), ("W_T", &m.wt)] {
        match block {
            Some(block) => println!("{name:<12} {}", weight_block_text(name, block)),
            None => println!("{name:<12} none (no such output)"),
        }
    }
}

/// A weight block as the design wrote it, with its gains at DC and at high frequency.
fn weight_block_text(name: &str, block: &formats::weights::WeightBlock) -> String {
    let written = ron::to_string(block).unwrap_or_default();
    match block.check(name) {
        Ok(w) => format!(
            "{written}; |W| at DC {:?}, at ∞ {:?}",
            w.dc_gains(),
            w.high_frequency_gains()
        ),
        Err(e) => format!("{written} (does not check: {e})"),
    }
}

/// What `--export` writes: one realization, or all vertices of a polytopic controller.
enum Exported<'a> {
    Single(&'a Realization),
    Vertices(Vec<&'a Realization>),
}

fn export(args: &Args, file: &ControllerFile, format: Export) -> anyhow::Result<()> {
    let what = match (file.controller.hinf(), file.controller.polytopic(), args.vertex) {
        (Some(h), _, None) => Exported::Single(&h.controller),
        (None, Some(p), _) if p.vertices.is_empty() => anyhow::bail!(
            "{}: the polytopic controller has no vertices; synthesise it again",
            args.file.display()
        ),
        (None, Some(p), None) => Exported::Vertices(p.vertices.iter().map(|v| &v.controller).collect()),
        (None, Some(p), Some(k)) => match p.vertices.get(k) {
            Some(v) => Exported::Single(&v.controller),
            None => anyhow::bail!(
                "{}: --vertex {k} is out of range: the controller has {} vertices, 0 to {}",
                args.file.display(),
                p.vertices.len(),
                p.vertices.len().saturating_sub(1)
            ),
        },
        (Some(_), _, Some(_)) => anyhow::bail!(
            "{}: --vertex applies to polytopic controllers; a {} controller has one realization",
            args.file.display(),
            file.controller.kind_name()
        ),
        (None, None, _) => anyhow::bail!(
            "{}: a {} controller has no state-space realization to export (only H∞ kinds do)",
            args.file.display(),
            file.controller.kind_name()
        ),
    };
    let (text, ext) = match (format, &what) {
        (Export::M, Exported::Single(r)) => (octave_script(&file.name, args.vertex, r), "m"),
        (Export::M, Exported::Vertices(rs)) => (octave_vertices(&file.name, rs), "m"),
        (Export::Json, Exported::Single(r)) => {
            (serde_json::to_string_pretty(&realization_json(r))? + "\n", "json")
        }
        (Export::Json, Exported::Vertices(rs)) => {
            let vertices: Vec<Value> = rs.iter().map(|r| realization_json(r)).collect();
            (
                serde_json::to_string_pretty(&json!({ "vertices": vertices }))? + "\n",
                "json",
            )
        }
    };
    let path = args.output.clone().unwrap_or_else(|| {
        let stem = args
            .file
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or("controller");
        let stem = stem.strip_suffix(".ron").unwrap_or(stem);
        let suffix = args.vertex.map_or_else(String::new, |k| format!(".vertex{k}"));
        args.file.with_file_name(format!("{stem}{suffix}.{ext}"))
    });
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    println!("{}", path.display());
    Ok(())
}

/// `A = …; B = …; C = …; D = …;` for one realization, with its reshapes.
fn octave_matrices(r: &Realization) -> String {
    let mat = |m: &formats::MatrixRows, cols: usize| -> String {
        if m.nrows() == 0 {
            return format!("zeros(0, {cols})");
        }
        let rows: Vec<String> = m
            .rows()
            .iter()
            .map(|row| {
                row.iter()
                    .map(|v| format!("{v:.17e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .collect();
        format!("[{}]", rows.join("; ...\n     "))
    };
    let n = r.a.nrows();
    let (ny, nu) = (r.d.nrows(), r.d.ncols());
    format!(
        "A = {};\nB = {};\nC = {};\nD = {};\nA = reshape(A, {n}, {n}); B = reshape(B, {n}, {nu}); C = reshape(C, {ny}, {n});\n",
        mat(&r.a, n),
        mat(&r.b, nu),
        mat(&r.c, n),
        mat(&r.d, nu),
    )
}

fn octave_script(name: &str, vertex: Option<usize>, r: &Realization) -> String {
    let which = vertex.map_or_else(String::new, |k| format!(", vertex {k}"));
    format!(
        "% Controller {name}{which}: u = K y, exported by ffsms toolchain {}.\n{}K = ss(A, B, C, D);\n",
        env!("CARGO_PKG_VERSION"),
        octave_matrices(r)
    )
}

/// All vertex controllers as `K{k}` (k = 1 … N for vertex k − 1).
fn octave_vertices(name: &str, rs: &[&Realization]) -> String {
    let mut text = format!(
        "% Vertex controllers of {name}, exported by ffsms toolchain {}: K{{k}} is the controller\n% of vertex k - 1, u = K{{k}} y. They share one state basis: blend A, B, C, D entrywise\n% with the polytopic coordinates (36)-(38).\nK = cell(1, {});\n",
        env!("CARGO_PKG_VERSION"),
        rs.len()
    );
    for (k, r) in rs.iter().enumerate() {
        text += &format!(
            "% vertex {k}\n{}K{{{}}} = ss(A, B, C, D);\n",
            octave_matrices(r),
            k + 1
        );
    }
    text
}

/// Whether a file is a controller file (it carries the format tag) rather than a design.
fn is_controller_file(path: &std::path::Path) -> anyhow::Result<bool> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(formats::ron_text::locate_field(&text, "format").is_some())
}

/// Shows a design file: its kind and, for MB-PD/H∞ designs, each weight's realization and
/// gains at DC, at `--frequency` and at high frequency.
fn inspect_design(args: &Args) -> anyhow::Result<()> {
    use formats::{Design, PlantSpec};
    let design = Design::load(&args.file)?;
    println!("design       {}", design.file.name);
    if let Some(origin) = &design.file.sweep {
        println!(
            "sweep        variant {} of {} (base design {})",
            origin.variant,
            origin.file.display(),
            origin.base.display()
        );
        for set in &origin.values {
            println!("{:<12} {} = {}", "", set.path, set.value);
        }
    }
    if let PlantSpec::MixedSensitivity(spec) = &design.file.plant {
        println!("kind         mixed sensitivity (u = K e, e = r − y)");
        let checked = spec.check(&design)?;
        let g = &checked.g;
        println!(
            "G            {}×{}, {} states after minimal realisation ({} removed); poles {}",
            g.noutputs(),
            g.ninputs(),
            g.nstates(),
            checked.g_states_removed,
            g.poles()
                .unwrap_or_default()
                .iter()
                .map(|p| format!("{:.4e}{:+.4e}i", p.re, p.im))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for (name, block) in [("W_S", &spec.ws), ("W_U", &spec.wu), ("W_T", &spec.wt)] {
            match block {
                Some(block) => println!("{name:<12} {}", weight_block_text(name, block)),
                None => println!("{name:<12} none (no such output)"),
            }
        }
        if let Some(omega) = args.frequency {
            for w in [&checked.ws, &checked.wu, &checked.wt].into_iter().flatten() {
                println!("{:<12} |W| at {omega} rad/s {:?}", w.name(), w.gains_at(omega));
            }
        }
        return Ok(());
    }
    let (kind, physical, weights) = match &design.file.plant {
        PlantSpec::MbPdHinf(spec) => ("MB-PD/H∞", &spec.mbpd.physical, &spec.weights),
        PlantSpec::LpvHinf(spec) => ("LPV/H∞ (PSM vertex plants)", &spec.physical, &spec.weights),
        other => {
            println!(
                "kind         {}",
                match other {
                    PlantSpec::StateSpace(_) => "generalized plant (StateSpace), no weights",
                    PlantSpec::Polytope(_) => "polytopic plant (Polytope), no weights",
                    _ => "MB-PD (no weights)",
                }
            );
            return Ok(());
        }
    };
    println!("kind         {kind}");
    let model = formats::PlantDescription::load_for_design(&design.path, physical)?;
    let weights = weights
        .check(model.joints())
        .with_context(|| format!("weights of {}", args.file.display()))?;
    for w in [&weights.w_u, &weights.w_e, &weights.w_d, &weights.w_n] {
        let r = w.realization();
        println!(
            "{:<12} {}×{} diagonal, {} states; |W| at DC {:?}, at ∞ {:?}",
            w.name(),
            w.size(),
            w.size(),
            r.nstates(),
            w.dc_gains(),
            w.high_frequency_gains()
        );
        if let Some(omega) = args.frequency {
            println!("{:<12} |W| at {omega} rad/s {:?}", "", w.gains_at(omega));
        }
        if r.nstates() > 0 {
            println!("{:<12} A = {:?}", "", Realization::of(r).a.rows());
            println!("{:<12} B = {:?}", "", Realization::of(r).b.rows());
            println!("{:<12} C = {:?}", "", Realization::of(r).c.rows());
        }
        println!("{:<12} D = {:?}", "", Realization::of(r).d.rows());
    }
    Ok(())
}
