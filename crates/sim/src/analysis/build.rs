//! Building the views of [`super::Analysis`] from a controller file.

use formats::controller_file::{
    ControllerKind, HinfController, MixedSensitivityController, PartitionedPlant, Realization,
};
use formats::weights::{DiagonalWeight, HinfWeights, WeightBlock};
use lti::frequency::{adaptive_grid, sigma};
use lti::interconnect::{lft_lower, series};
use lti::loops::LoopSensitivities;
use lti::margins::{loop_at_a_time, multiloop_disk_margin};
use lti::mixsyn::{MixedWeights, augmented_plant};
use lti::{HinfNormOptions, LtiError, Partitioned, StateSpace, hinf_norm};

use super::{Analysis, AnalysisError, AnalysisOptions, FunctionView, LoopPoint, Peak, WeightCurve};

/// The views of a controller file; see the module documentation of [`super`] for what each
/// kind shows.
///
/// **Errors.** [`AnalysisError::NoHinfPart`] for an MB-PD file, [`AnalysisError::NoSuchVertex`]
/// for a vertex beyond a polytopic file's, [`AnalysisError::Damaged`] when a stored matrix does
/// not rebuild, [`AnalysisError::Numerical`] when a frequency response or norm fails.
pub fn analyze(file: &formats::ControllerFile, options: AnalysisOptions) -> Result<Analysis, AnalysisError> {
    let ctx = Context {
        name: file.name.clone(),
        options,
    };
    let kind = file.controller.kind_name();
    match &file.controller {
        ControllerKind::MbPd(_) | ControllerKind::SpatialMbPd(_) => {
            Err(AnalysisError::NoHinfPart { name: ctx.name })
        }
        ControllerKind::Hinf(h) => ctx.generalized(kind, h),
        ControllerKind::MixedSensitivity(m) => ctx.mixed(kind, m),
        ControllerKind::MbPdHinf(m) => ctx.mbpd_hinf(kind, &m.hinf, &m.weights),
        ControllerKind::SpatialMbPdHinf(m) => ctx.mbpd_hinf(kind, &m.hinf, &m.weights),
        ControllerKind::Polytopic(_) | ControllerKind::LpvHinf(_) => {
            let polytopic = file
                .controller
                .polytopic()
                .ok_or_else(|| ctx.damaged("no vertices".into()))?;
            let count = polytopic.vertices.len();
            let vertex = polytopic
                .vertices
                .get(options.vertex)
                .ok_or(AnalysisError::NoSuchVertex {
                    name: ctx.name.clone(),
                    vertex: options.vertex,
                    count,
                })?;
            let weights = match &file.controller {
                ControllerKind::LpvHinf(l) => ctx.checked_weights(&l.weights)?,
                _ => Vec::new(),
            };
            ctx.vertex(
                kind,
                polytopic.gamma,
                &vertex.plant,
                &vertex.controller,
                count,
                weights,
            )
        }
    }
}

/// The file's name and the options, for errors and grids.
struct Context {
    name: String,
    options: AnalysisOptions,
}

/// The closed loop of a plant and a controller `u = K y`, with its curves.
struct ClosedLoop {
    plant: Partitioned,
    closed: StateSpace,
    controller: StateSpace,
    omega: Vec<f64>,
    analysis: Analysis,
}

impl Context {
    fn damaged(&self, what: String) -> AnalysisError {
        AnalysisError::Damaged {
            name: self.name.clone(),
            what,
        }
    }

    fn numerical(&self, what: &str) -> impl FnOnce(LtiError) -> AnalysisError + use<> {
        let (name, what) = (self.name.clone(), what.to_string());
        move |source| AnalysisError::Numerical { name, what, source }
    }

    fn system(&self, what: &str, r: &Realization) -> Result<StateSpace, AnalysisError> {
        r.to_state_space()
            .map_err(|e| self.damaged(format!("the stored {what} does not rebuild: {e}")))
    }

    fn plant(&self, p: &PartitionedPlant) -> Result<Partitioned, AnalysisError> {
        let sys = StateSpace::from_rows(p.a.rows(), p.b.rows(), p.c.rows(), p.d.rows())
            .map_err(|e| self.damaged(format!("the stored plant does not rebuild: {e}")))?;
        Partitioned::new(sys, p.nmeas, p.ncon)
            .map_err(|e| self.damaged(format!("the stored plant's partition: {e}")))
    }

    fn peak(&self, what: &str, sys: &StateSpace) -> Result<Peak, AnalysisError> {
        let norm = hinf_norm(sys, HinfNormOptions::default()).map_err(self.numerical(what))?;
        Ok(Peak {
            value: norm.value,
            frequency: norm.peak_frequency,
        })
    }

    /// `σ̄(X(jω))` on the grid.
    fn curve(&self, what: &str, sys: &StateSpace, omega: &[f64]) -> Result<Vec<f64>, AnalysisError> {
        omega
            .iter()
            .map(|&w| sys.sigma_max(w).map_err(self.numerical(what)))
            .collect()
    }

    /// The closed loop `P ⋆ K` on a grid spanning its dynamics and `extra` systems'.
    fn closed_loop(
        &self,
        kind: &'static str,
        gamma: f64,
        plant: &PartitionedPlant,
        controller: &Realization,
        extra: &[&StateSpace],
    ) -> Result<ClosedLoop, AnalysisError> {
        let p = self.plant(plant)?;
        let k = self.system("controller", controller)?;
        let cl =
            lft_lower(p.sys(), &k, p.nmeas(), p.ncon()).map_err(self.numerical("the closed loop P ⋆ K"))?;
        let mut systems = vec![&cl, &k];
        systems.extend_from_slice(extra);
        let grid = adaptive_grid(&systems, self.options.frequency_range)
            .map_err(self.numerical("the frequency grid"))?;
        let curves = sigma(&cl, &grid).map_err(self.numerical("σ(T_zw)"))?;
        let peak = self.peak("‖T_zw‖∞", &cl)?;
        let omega = curves.omega.clone();
        Ok(ClosedLoop {
            plant: p,
            closed: cl,
            controller: k,
            omega,
            analysis: Analysis {
                name: self.name.clone(),
                kind,
                gamma,
                vertex: None,
                notes: Vec::new(),
                closed_loop: curves,
                closed_loop_peak: peak,
                functions: Vec::new(),
                weights: Vec::new(),
                convention: String::new(),
                margins: Vec::new(),
            },
        })
    }

    /// Margins of `u = K y` broken at `u`: with `G = −P22` the loop is the negative-feedback
    /// `u = K e`, `e = −y`, so the input loop is `L_i = −K P22`.
    fn margins_at_u(&self, loop_: &mut ClosedLoop, point: &str) -> Result<(), AnalysisError> {
        let blocks = loop_.plant.blocks();
        let minus_p22 = StateSpace::new(blocks.a.clone(), blocks.b2.clone(), -&blocks.c2, -&blocks.d22)
            .map_err(self.numerical("−P22"))?;
        let loops =
            LoopSensitivities::new(&minus_p22, &loop_.controller).map_err(self.numerical("the loop at u"))?;
        loop_.analysis.convention =
            "u = K y (positive feedback, as hinfsyn); margins of the loop broken at u, \
                                     L = −K P22 in negative feedback"
                .into();
        loop_.analysis.margins = vec![self.loop_point(point, &loops.input_loop)?];
        Ok(())
    }

    fn loop_point(&self, name: &str, l: &StateSpace) -> Result<LoopPoint, AnalysisError> {
        let loop_at_a_time = loop_at_a_time(l).map_err(self.numerical("loop-at-a-time margins"))?;
        let multiloop = if l.ninputs() > 1 {
            Some(multiloop_disk_margin(l).map_err(self.numerical("the multi-loop disk margin"))?)
        } else {
            None
        };
        Ok(LoopPoint {
            name: name.into(),
            loop_at_a_time,
            multiloop,
        })
    }

    fn generalized(&self, kind: &'static str, h: &HinfController) -> Result<Analysis, AnalysisError> {
        let mut cl = self.closed_loop(kind, h.gamma, &h.plant, &h.controller, &[])?;
        self.margins_at_u(&mut cl, "the control input u")?;
        Ok(cl.analysis)
    }

    fn vertex(
        &self,
        kind: &'static str,
        gamma: f64,
        plant: &PartitionedPlant,
        controller: &Realization,
        count: usize,
        weights: Vec<DiagonalWeight>,
    ) -> Result<Analysis, AnalysisError> {
        let mut cl = self.closed_loop(kind, gamma, plant, controller, &[])?;
        self.margins_at_u(&mut cl, "the controller output u")?;
        let k = self.options.vertex;
        cl.analysis.vertex = Some(k);
        cl.analysis.notes.push(format!(
            "these views hold for the frozen vertex {k} of {count} (its plant with its controller K_{k}); \
             γ = {gamma:.6e} bounds the quadratic performance over the whole polytope, so the vertex's \
             ‖T_zw‖∞ is at most γ, and the scheduled loop between vertices is not an LTI system"
        ));
        if !weights.is_empty() {
            self.channels(&mut cl, &weights)?;
        }
        Ok(cl.analysis)
    }

    fn mixed(&self, kind: &'static str, m: &MixedSensitivityController) -> Result<Analysis, AnalysisError> {
        let g = self.system("plant G", &m.g)?;
        let check = |name: &str, block: &Option<WeightBlock>| {
            block
                .as_ref()
                .map(|b| b.check(name).map_err(|e| self.damaged(e.to_string())))
                .transpose()
        };
        let (ws, wu, wt) = (check("W_S", &m.ws)?, check("W_U", &m.wu)?, check("W_T", &m.wt)?);
        let rebuilt = augmented_plant(
            &g,
            MixedWeights {
                ws: ws.as_ref().map(DiagonalWeight::realization),
                wu: wu.as_ref().map(DiagonalWeight::realization),
                wt: wt.as_ref().map(DiagonalWeight::realization),
            },
        )
        .map_err(|e| self.damaged(format!("its G and weights do not fit together: {e}")))?;
        if !same_system(rebuilt.sys(), self.plant(&m.hinf.plant)?.sys()) {
            return Err(self.damaged("its G and weights do not give its generalized plant".into()));
        }
        let weights: Vec<&DiagonalWeight> = [&ws, &wu, &wt].into_iter().flatten().collect();
        let mut extra = vec![&g];
        extra.extend(weights.iter().map(|w| w.realization()));
        let mut cl = self.closed_loop(kind, m.hinf.gamma, &m.hinf.plant, &m.hinf.controller, &extra)?;
        let loops =
            LoopSensitivities::new(&g, &cl.controller).map_err(self.numerical("the loop functions"))?;
        let gamma = m.hinf.gamma;
        let mut functions = vec![
            self.function(
                "S",
                "S = (I + G K)⁻¹, from r to e",
                &loops.so,
                ws.as_ref(),
                gamma,
                &cl.omega,
            )?,
            self.function(
                "KS",
                "K S, from r to u",
                &loops.cso,
                wu.as_ref(),
                gamma,
                &cl.omega,
            )?,
            self.function(
                "T",
                "T = G K (I + G K)⁻¹, from r to y",
                &loops.to,
                wt.as_ref(),
                gamma,
                &cl.omega,
            )?,
        ];
        if g.noutputs() > 1 || g.ninputs() > 1 {
            // So, To and CSo are S, T and KS unweighted: their peaks and curves are those views'.
            enum Source<'a> {
                Same(usize),
                Own(&'a StateSpace),
            }
            for (name, description, source) in [
                ("So", "output sensitivity (I + G K)⁻¹", Source::Same(0)),
                ("Si", "input sensitivity (I + K G)⁻¹", Source::Own(&loops.si)),
                (
                    "To",
                    "output complementary sensitivity G K (I + G K)⁻¹",
                    Source::Same(2),
                ),
                (
                    "Ti",
                    "input complementary sensitivity K G (I + K G)⁻¹",
                    Source::Own(&loops.ti),
                ),
                ("CSo", "K (I + G K)⁻¹, from r to u", Source::Same(1)),
                (
                    "PSi",
                    "G (I + K G)⁻¹, from an input disturbance to y",
                    Source::Own(&loops.psi),
                ),
            ] {
                let view = match source {
                    Source::Own(sys) => self.function(name, description, sys, None, gamma, &cl.omega)?,
                    Source::Same(k) => FunctionView {
                        name: name.into(),
                        description: description.into(),
                        weighted_peak_over_gamma: None,
                        bound: None,
                        ..functions[k].clone()
                    },
                };
                functions.push(view);
            }
        }
        cl.analysis.functions = functions;
        cl.analysis.weights = weights
            .iter()
            .flat_map(|w| self.entry_curves(w, &cl.omega))
            .collect();
        cl.analysis.convention = "u = K e, e = r − y (negative feedback); L_o = G K at the plant output, \
                                  L_i = K G at the plant input"
            .into();
        cl.analysis.margins = vec![
            self.loop_point("the plant input u", &loops.input_loop)?,
            self.loop_point("the plant output y", &loops.output_loop)?,
        ];
        Ok(cl.analysis)
    }

    /// One function `X` of the specification view, with the bound γ σ̄(W⁻¹) its weight implies.
    fn function(
        &self,
        name: &str,
        description: &str,
        x: &StateSpace,
        weight: Option<&DiagonalWeight>,
        gamma: f64,
        omega: &[f64],
    ) -> Result<FunctionView, AnalysisError> {
        let weighted_peak_over_gamma = match weight {
            Some(w) => {
                let wx = series(x, w.realization()).map_err(self.numerical("W X"))?;
                let peak = self.peak(&format!("‖W {name}‖∞"), &wx)?;
                Some(Peak {
                    value: peak.value / gamma,
                    frequency: peak.frequency,
                })
            }
            None => None,
        };
        let bound = weight.map(|w| {
            omega
                .iter()
                .map(|&om| gamma / w.gains_at(om).into_iter().fold(f64::INFINITY, f64::min))
                .collect()
        });
        Ok(FunctionView {
            name: name.into(),
            description: description.into(),
            peak: self.peak(&format!("‖{name}‖∞"), x)?,
            weighted_peak_over_gamma,
            curve: self.curve(name, x, omega)?,
            bound,
        })
    }

    /// The magnitude curves of a block's entries; entries with equal curves are drawn once,
    /// under the block's name.
    fn entry_curves(&self, w: &DiagonalWeight, omega: &[f64]) -> Vec<WeightCurve> {
        let mut curves = vec![Vec::with_capacity(omega.len()); w.size()];
        for &om in omega {
            for (curve, gain) in curves.iter_mut().zip(w.gains_at(om)) {
                curve.push(gain);
            }
        }
        if curves.windows(2).all(|c| c[0] == c[1]) {
            return vec![WeightCurve {
                name: w.name().to_string(),
                magnitude: curves.into_iter().next().unwrap_or_default(),
            }];
        }
        curves
            .into_iter()
            .enumerate()
            .map(|(i, magnitude)| WeightCurve {
                name: format!("{}[{i}]", w.name()),
                magnitude,
            })
            .collect()
    }

    /// The four weights of an MB-PD/H∞ or LPV/H∞ file, checked (sizes were checked at
    /// synthesis).
    fn checked_weights(&self, weights: &formats::HinfWeights) -> Result<Vec<DiagonalWeight>, AnalysisError> {
        [
            ("W_u", &weights.w_u),
            ("W_e", &weights.w_e),
            ("W_d", &weights.w_d),
            ("W_n", &weights.w_n),
        ]
        .into_iter()
        .map(|(name, block)| block.check(name).map_err(|e| self.damaged(e.to_string())))
        .collect()
    }

    fn mbpd_hinf(
        &self,
        kind: &'static str,
        h: &HinfController,
        weights: &HinfWeights,
    ) -> Result<Analysis, AnalysisError> {
        let weights = self.checked_weights(weights)?;
        let realizations: Vec<&StateSpace> = weights.iter().map(DiagonalWeight::realization).collect();
        let mut cl = self.closed_loop(kind, h.gamma, &h.plant, &h.controller, &realizations)?;
        self.margins_at_u(&mut cl, "the controller output u∞")?;
        cl.analysis.convention = "u∞ = K y, y = E + W_n n (positive feedback, as hinfsyn); margins of the \
                                  loop broken at u∞, L = −K P22 in negative feedback"
            .into();
        self.channels(&mut cl, &weights)?;
        Ok(cl.analysis)
    }

    /// The weighted channels of an MB-PD/H∞ or LPV/H∞ plant, whose outputs are
    /// `[z_u (N); z_e (2N); y]` and inputs `[d (N); n (2N); u]` (`synth::mbpd_hinf`), with notes
    /// on which of them set γ.
    fn channels(&self, cl: &mut ClosedLoop, weights: &[DiagonalWeight]) -> Result<(), AnalysisError> {
        let gamma = cl.analysis.gamma;
        let joints = cl.plant.ncon();
        let outputs = [("z_u", "W_u u", 0, joints), ("z_e", "W_e E", joints, 2 * joints)];
        let inputs = [("d", "W_d d", 0, joints), ("n", "W_n n", joints, 2 * joints)];
        let at_peak = cl.analysis.closed_loop_peak.frequency;
        let mut functions = Vec::new();
        let mut shares = Vec::new();
        for (z, z_text, z0, nz) in outputs {
            for (w, w_text, w0, nw) in inputs {
                let channel = cl
                    .closed
                    .channel(z0, nz, w0, nw)
                    .map_err(self.numerical("a channel of T_zw"))?;
                let name = format!("{z}<-{w}");
                let share = if at_peak.is_finite() {
                    channel
                        .sigma_max(at_peak)
                        .map_err(self.numerical("a channel at the peak"))?
                } else {
                    lti::linalg::sigma_max(channel.d().as_ref())
                        .map_err(self.numerical("a channel's feedthrough"))?
                };
                shares.push((name.clone(), share));
                let mut view = self.function(
                    &name,
                    &format!("from {w_text} to {z_text}"),
                    &channel,
                    None,
                    gamma,
                    &cl.omega,
                )?;
                view.weighted_peak_over_gamma = Some(Peak {
                    value: view.peak.value / gamma,
                    frequency: view.peak.frequency,
                });
                view.bound = Some(vec![gamma; cl.omega.len()]);
                functions.push(view);
            }
        }
        let peak = cl.analysis.closed_loop_peak.value;
        let listed: Vec<String> = shares.iter().map(|(n, v)| format!("{n} {v:.4e}")).collect();
        let verdict = match shares.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
            Some((name, value)) if *value >= 0.999 * peak => format!("the channel {name} alone sets γ"),
            _ => "no channel alone reaches it: the channels together set γ".to_string(),
        };
        cl.analysis.notes.push(format!(
            "‖T_zw‖∞ = {peak:.4e} is reached at ω = {at_peak:.4e} rad/s, where the channels have σ̄ {}; {verdict}",
            listed.join(", ")
        ));
        if let Some(binding) = functions
            .iter()
            .max_by(|a, b| a.peak.value.total_cmp(&b.peak.value))
        {
            cl.analysis.notes.push(binding_note(binding, gamma, weights));
        }
        cl.analysis.functions = functions;
        cl.analysis.weights = weights
            .iter()
            .flat_map(|w| self.entry_curves(w, &cl.omega))
            .collect();
        Ok(())
    }
}

/// The largest weighted channel and the weights' gains at its peak: the unweighted transfer
/// there is the peak divided by their product.
fn binding_note(binding: &FunctionView, gamma: f64, weights: &[DiagonalWeight]) -> String {
    let w = binding.peak.frequency;
    // The largest entry of each weight: the gain the channel's worst direction can see.
    let gain = |name: &str| {
        weights
            .iter()
            .find(|d| d.name() == name)
            .map(|d| {
                let gains = if w.is_finite() {
                    d.gains_at(w)
                } else {
                    d.high_frequency_gains()
                };
                gains.into_iter().fold(0.0, f64::max)
            })
            .unwrap_or(f64::NAN)
    };
    let (z_weight, w_weight) = match binding.name.as_str() {
        "z_u<-d" => ("W_u", "W_d"),
        "z_u<-n" => ("W_u", "W_n"),
        "z_e<-d" => ("W_e", "W_d"),
        _ => ("W_e", "W_n"),
    };
    let (gz, gw) = (gain(z_weight), gain(w_weight));
    let unweighted = binding.peak.value / (gz * gw);
    let reading = if unweighted <= 10.0 {
        "γ is of the order of the weights' gains, not the sign of a poor loop"
    } else {
        "the loop itself amplifies this channel beyond the weights' gains"
    };
    format!(
        "the largest single channel is {} ({}): its peak {:.4e} is {:.4} γ, at ω = {:.4e} rad/s, where \
         max |{z_weight}| = {gz:.4e} and max |{w_weight}| = {gw:.4e}; their product {:.3e} multiplies an \
         unweighted transfer of at least {unweighted:.4e}: {reading}",
        binding.name,
        binding.description,
        binding.peak.value,
        binding.peak.value / gamma,
        w,
        gz * gw,
    )
}

/// Whether two realizations hold the same matrices, to rounding (1e-9 of each matrix's size).
fn same_system(a: &StateSpace, b: &StateSpace) -> bool {
    let close = |x: &lti::Matrix, y: &lti::Matrix| {
        x.nrows() == y.nrows()
            && x.ncols() == y.ncols()
            && lti::linalg::norm_fro((x - y).as_ref()) <= 1e-9 * lti::linalg::norm_fro(x.as_ref()).max(1.0)
    };
    close(a.a(), b.a()) && close(a.b(), b.b()) && close(a.c(), b.c()) && close(a.d(), b.d())
}
