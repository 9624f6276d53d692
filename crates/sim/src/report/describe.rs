//! What the report's prose says about a controller's design, read from its design file and
//! controller file: the PD part's frequencies (9)–(11) and the H∞ weights as text, such as
//! `1000 (0.0001 s + 1)/(0.5 s + 1) I4`. This is the only place the report reads the design
//! and weight types of `formats`.

use formats::PlantSpec;
use formats::weights::{HinfWeights, ScalarWeight, WeightBlock};

use crate::study::StudyController;

/// The PD part's design rule numbers, from the controller file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdFacts {
    /// ω_h = ω_res / r of (9) (rad/s).
    pub omega_h: f64,
    /// The bandwidth ratio r of (9).
    pub bandwidth_ratio: f64,
    /// ω_res of (10) (rad/s).
    pub omega_res: f64,
    /// ω_panel of (11) (rad/s).
    pub omega_panel: f64,
    /// Which frequency ω_res is: `"slosh"` or `"panel"`.
    pub limiting: &'static str,
}

/// The four H∞ weights as text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WeightsText {
    /// W_u.
    pub w_u: String,
    /// W_e.
    pub w_e: String,
    /// W_d.
    pub w_d: String,
    /// W_n.
    pub w_n: String,
}

impl WeightsText {
    /// `W_u = …, W_e = …, W_d = …, W_n = …`.
    pub fn list(&self) -> String {
        format!(
            "W_u = {}, W_e = {}, W_d = {}, W_n = {}",
            self.w_u, self.w_e, self.w_d, self.w_n
        )
    }
}

/// What the report says about one controller's design.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignFacts {
    /// The PD part (MB-PD, MB-PD/H∞).
    pub pd: Option<PdFacts>,
    /// The H∞ weights (MB-PD/H∞, LPV/H∞).
    pub weights: Option<WeightsText>,
}

/// The facts of `controller`: the weights from its design, the PD rule numbers from its
/// controller file.
pub fn of(controller: &StudyController) -> DesignFacts {
    let weights = match &controller.design.file.plant {
        PlantSpec::MbPdHinf(spec) => Some(weights_text(&spec.weights)),
        PlantSpec::SpatialMbPdHinf(spec) => Some(weights_text(&spec.weights)),
        PlantSpec::LpvHinf(spec) => Some(weights_text(&spec.weights)),
        PlantSpec::StateSpace(_)
        | PlantSpec::MixedSensitivity(_)
        | PlantSpec::MbPd(_)
        | PlantSpec::SpatialMbPd(_)
        | PlantSpec::Polytope(_) => None,
    };
    let pd = controller.file.controller.mbpd_design().map(|d| PdFacts {
        omega_h: d.omega_h,
        bandwidth_ratio: d.bandwidth_ratio,
        omega_res: d.omega_res,
        omega_panel: d.omega_panel,
        limiting: if d.omega_slosh <= d.omega_panel {
            "slosh"
        } else {
            "panel"
        },
    });
    DesignFacts { pd, weights }
}

fn weights_text(w: &HinfWeights) -> WeightsText {
    WeightsText {
        w_u: block(&w.w_u),
        w_e: block(&w.w_e),
        w_d: block(&w.w_d),
        w_n: block(&w.w_n),
    }
}

/// A number as a person writes it: plain (`1000`, `0.0001`) unless the exponent form is
/// much shorter (`1e-7`, `1e6`).
pub fn number(v: f64) -> String {
    let plain = format!("{v}");
    let exponent = format!("{v:e}");
    if plain.len() <= exponent.len() + 2 {
        plain
    } else {
        exponent
    }
}

/// A polynomial in descending powers of s: `0.0001 s + 1`, `s^2 + 2 s + 1`.
pub fn polynomial(coefficients: &[f64]) -> String {
    let degree = coefficients.len().saturating_sub(1);
    let mut s = String::new();
    for (i, &c) in coefficients.iter().enumerate() {
        if c == 0.0 {
            continue;
        }
        let power = degree - i;
        let sign = if c < 0.0 { "−" } else { "+" };
        if s.is_empty() {
            if c < 0.0 {
                s.push('−');
            }
        } else {
            s.push_str(&format!(" {sign} "));
        }
        let magnitude = c.abs();
        let variable = match power {
            0 => String::new(),
            1 => "s".into(),
            p => format!("s^{p}"),
        };
        if variable.is_empty() {
            s.push_str(&number(magnitude));
        } else if magnitude == 1.0 {
            s.push_str(&variable);
        } else {
            s.push_str(&format!("{} {variable}", number(magnitude)));
        }
    }
    if s.is_empty() { "0".into() } else { s }
}

/// `gain (num)/(den)` with the gain left out when 1 and a constant denominator folded in.
fn ratio(gain: f64, num: &str, den: &str) -> String {
    let fraction = if den == "1" {
        format!("({num})")
    } else {
        format!("({num})/({den})")
    };
    if gain == 1.0 {
        fraction
    } else {
        format!("{} {fraction}", number(gain))
    }
}

/// A scalar weight as text: `1e-7`, `1000 (s + 5)/(s + 50)`, `(2 s + 1)/(s + 0.0001)`, or the
/// parameters of (19), (20).
pub fn scalar(w: &ScalarWeight) -> String {
    match w {
        ScalarWeight::Gain(g) => number(*g),
        ScalarWeight::FirstOrder { gain, zero, pole } => {
            ratio(*gain, &polynomial(&[1.0, *zero]), &polynomial(&[1.0, *pole]))
        }
        ScalarWeight::Rational { gain, num, den } => ratio(*gain, &polynomial(num), &polynomial(den)),
        ScalarWeight::ControlStandard {
            m_u,
            omega_bc,
            eps1,
            k,
        } => format!(
            "(19) with M_u = {}, ω_bc = {} rad/s, ε₁ = {}, k = {k}",
            number(*m_u),
            number(*omega_bc),
            number(*eps1)
        ),
        ScalarWeight::PerformanceStandard { m_s, omega_b, eps, k } => format!(
            "(20) with M_s = {}, ω_b = {} rad/s, ε = {}, k = {k}",
            number(*m_s),
            number(*omega_b),
            number(*eps)
        ),
    }
}

/// A weight block as text: `w I_n` for a repeated weight, `diag(w₁, …)` otherwise.
pub fn block(b: &WeightBlock) -> String {
    match b {
        WeightBlock::Repeat { size, weight } => format!("{} I{size}", scalar(weight)),
        WeightBlock::Diagonal(ws) => {
            format!("diag({})", ws.iter().map(scalar).collect::<Vec<_>>().join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn repeat(size: usize, weight: ScalarWeight) -> String {
        block(&WeightBlock::Repeat { size, weight })
    }

    /// The paper's (46), (47) and (49), written as the design files write them.
    #[test]
    fn the_papers_weights_read_as_printed() {
        let w_e46 = ScalarWeight::Rational {
            gain: 1000.0,
            num: vec![0.0001, 1.0],
            den: vec![0.5, 1.0],
        };
        assert_eq!(repeat(4, w_e46), "1000 (0.0001 s + 1)/(0.5 s + 1) I4");
        let w_u46 = ScalarWeight::FirstOrder {
            gain: 1000.0,
            zero: 5.0,
            pole: 50.0,
        };
        assert_eq!(repeat(2, w_u46), "1000 (s + 5)/(s + 50) I2");
        let w_e49 = ScalarWeight::Rational {
            gain: 1.0,
            num: vec![2.0, 1.0],
            den: vec![1.0, 0.0001],
        };
        assert_eq!(repeat(4, w_e49), "(2 s + 1)/(s + 0.0001) I4");
        assert_eq!(repeat(2, ScalarWeight::Gain(1e-7)), "1e-7 I2");
        assert_eq!(repeat(4, ScalarWeight::Gain(1e6)), "1e6 I4");
        assert_eq!(repeat(2, ScalarWeight::Gain(1e3)), "1000 I2");
    }

    #[test]
    fn polynomials_and_diagonals() {
        assert_eq!(polynomial(&[1.0, -2.5, 0.0]), "s^2 − 2.5 s");
        assert_eq!(polynomial(&[-1.0, 3.0]), "−s + 3");
        assert_eq!(polynomial(&[0.0]), "0");
        let d = WeightBlock::Diagonal(vec![
            ScalarWeight::Gain(2.0),
            ScalarWeight::Rational {
                gain: 3.0,
                num: vec![1.0, 1.0],
                den: vec![1.0],
            },
        ]);
        assert_eq!(block(&d), "diag(2, 3 (s + 1))");
    }
}
