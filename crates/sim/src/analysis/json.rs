//! [`super::Analysis`] as JSON (`cargo xtask analyze --json`).

use lti::margins::{ClassicalMargins, DiskMargin, LoopMargins, MultiloopDiskMargin};
use serde_json::{Map, Value, json};

use super::{Analysis, LoopPoint};

/// A finite number, or `null` (an infinite margin, a peak at ω = ∞).
fn number(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

pub(super) fn analysis(a: &Analysis) -> Value {
    let functions: Map<String, Value> = a
        .functions
        .iter()
        .map(|f| {
            let over = f.weighted_peak_over_gamma;
            (
                f.name.clone(),
                json!({
                    "description": f.description,
                    "peak": number(f.peak.value),
                    "peak_frequency": number(f.peak.frequency),
                    "weighted_peak_over_gamma": over.map(|p| number(p.value)),
                    "weighted_peak_frequency": over.map(|p| number(p.frequency)),
                }),
            )
        })
        .collect();
    json!({
        "name": a.name,
        "kind": a.kind,
        "gamma": a.gamma,
        "vertex": a.vertex,
        "notes": a.notes,
        "closed_loop": {
            "peak": number(a.closed_loop_peak.value),
            "peak_frequency": number(a.closed_loop_peak.frequency),
            "peak_over_gamma": number(a.closed_loop_peak.value / a.gamma),
        },
        "functions": functions,
        "convention": a.convention,
        "margins": a.margins.iter().map(loop_point).collect::<Vec<_>>(),
    })
}

fn loop_point(p: &LoopPoint) -> Value {
    json!({
        "at": p.name,
        "loop_at_a_time": p.loop_at_a_time.iter().map(loop_margins).collect::<Vec<_>>(),
        "multiloop": p.multiloop.as_ref().map(multiloop),
    })
}

fn loop_margins(m: &LoopMargins) -> Value {
    json!({
        "channel": m.channel,
        "classical": classical(&m.classical),
        "disk": disk(&m.disk),
    })
}

fn classical(c: &ClassicalMargins) -> Value {
    let gm = c.gain_margin();
    let pm = c.phase_margin();
    json!({
        "closed_loop_stable": c.closed_loop_stable,
        "gain_margin": gm.as_ref().map(|g| json!({
            "factor": number(g.margin),
            "db": number(20.0 * g.margin.log10()),
            "frequency": number(g.frequency),
        })),
        "phase_margin": pm.as_ref().map(|p| json!({
            "degrees": number(p.margin),
            "frequency": number(p.frequency),
        })),
        "all_gain_margins": c.gain_margins.iter().map(|g| json!([number(g.margin), number(g.frequency)])).collect::<Vec<_>>(),
        "all_phase_margins": c.phase_margins.iter().map(|p| json!([number(p.margin), number(p.frequency)])).collect::<Vec<_>>(),
    })
}

fn disk(d: &DiskMargin) -> Value {
    let (lo_db, hi_db) = d.gain_interval_db();
    json!({
        "alpha": number(d.alpha),
        "frequency": number(d.frequency),
        "gain_interval": [number(d.gain_interval.0), number(d.gain_interval.1)],
        "gain_interval_db": [number(lo_db), number(hi_db)],
        "phase_margin_deg": number(d.phase_margin_deg),
    })
}

fn multiloop(m: &MultiloopDiskMargin) -> Value {
    json!({
        "guaranteed": disk(&m.guaranteed),
        "alpha_upper": number(m.alpha_upper),
        "frequency": number(m.frequency),
    })
}
