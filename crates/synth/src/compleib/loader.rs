//! The loader of `data/compleib/compleib.json`: JSON with Python's non-finite literals,
//! entries checked against their sizes and turned into typed plants, and its errors.

use std::path::{Path, PathBuf};

use lti::{LtiError, Matrix};
use thiserror::Error;

use super::*;

/// Errors of reading the benchmark data.
#[derive(Debug, Error)]
pub enum CompleibError {
    /// The file could not be read.
    #[error("{}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not a JSON object (with `Infinity`, `-Infinity`, `NaN` allowed as numbers).
    #[error("COMPleib data is not a JSON object of plants")]
    Json {
        /// The parser's error (line and column).
        source: serde_json::Error,
    },
    /// A plant's entry has a missing, unknown or mistyped field.
    #[error("plant {plant}")]
    Entry {
        /// The plant's name.
        plant: String,
        /// What is wrong.
        source: serde_json::Error,
    },
    /// A matrix of a plant has the wrong shape or a non-finite entry.
    #[error("plant {plant}")]
    Matrix {
        /// The plant's name.
        plant: String,
        /// Which matrix, with the expected and found shapes or the offending entry.
        source: LtiError,
    },
    /// A key of `gamma_regularized` is not a positive number ε.
    #[error("plant {plant}: gamma_regularized key {key:?} is not a positive number ε")]
    Epsilon {
        /// The plant's name.
        plant: String,
        /// The key.
        key: String,
    },
    /// A regular, stabilisable plant has no usable reference γ.
    #[error(
        "plant {plant}: regular and stabilisable, so gamma_ref must be a positive finite number (found {found:?})"
    )]
    MissingReference {
        /// The plant's name.
        plant: String,
        /// What was there.
        found: Option<f64>,
    },
}
/// A number that may be written `Infinity`, `-Infinity` or `NaN` (quoted by
/// [`quote_non_finite`] before parsing).
#[derive(Debug, Clone, Copy)]
struct Real(f64);

impl<'de> Deserialize<'de> for Real {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Real;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number (or Infinity, -Infinity, NaN)")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Real, E> {
                Ok(Real(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Real, E> {
                Ok(Real(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Real, E> {
                Ok(Real(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Real, E> {
                match v {
                    "Infinity" => Ok(Real(f64::INFINITY)),
                    "-Infinity" => Ok(Real(f64::NEG_INFINITY)),
                    "NaN" => Ok(Real(f64::NAN)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(v), &self)),
                }
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

type Rows = Vec<Vec<Real>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct RawMatrices {
    A: Rows,
    B1: Rows,
    B2: Rows,
    C1: Rows,
    C2: Rows,
    D11: Rows,
    D12: Rows,
    D21: Rows,
    D22: Rows,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEntry {
    plant: RawMatrices,
    nx: usize,
    nmeas: usize,
    ncon: usize,
    regular: bool,
    flags: Flags,
    gamma_ref: Option<Real>,
    ref_basis: Option<String>,
    gamma_sb10ad: Option<Real>,
    sb10ad_controller_norm: Option<Real>,
    gamma_lmi: Option<Real>,
    lmi_status: Option<String>,
    gamma_regularized: Option<std::collections::BTreeMap<String, Option<Real>>>,
    gamma_singular_est: Option<Real>,
}

/// Reads the benchmark file (see [`parse`]).
pub fn load(path: &Path) -> Result<Vec<BenchmarkPlant>, CompleibError> {
    let text = std::fs::read_to_string(path).map_err(|source| CompleibError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text)
}

/// Parses the benchmark data: a JSON object keyed by plant name (in the order of the keys),
/// where `Infinity`, `-Infinity` and `NaN` may stand for numbers. Every matrix is checked
/// against `nx`, `nmeas`, `ncon` and the sizes of `w` and `z` read from `B1` and `C1`
/// (from `D11` when `nx = 0`).
pub fn parse(text: &str) -> Result<Vec<BenchmarkPlant>, CompleibError> {
    let quoted = quote_non_finite(text);
    let entries: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(&quoted).map_err(|source| CompleibError::Json { source })?;
    entries
        .into_iter()
        .map(|(name, value)| {
            let raw: RawEntry = serde_json::from_value(value).map_err(|source| CompleibError::Entry {
                plant: name.clone(),
                source,
            })?;
            build(name, raw)
        })
        .collect()
}

fn build(name: String, raw: RawEntry) -> Result<BenchmarkPlant, CompleibError> {
    let plant = assemble(&name, &raw)?;
    let real = |r: Option<Real>| r.map(|Real(v)| v);
    let gamma_ref = real(raw.gamma_ref);
    let mut gamma_regularized = Vec::new();
    for (key, gamma) in raw.gamma_regularized.clone().unwrap_or_default() {
        match key.parse::<f64>() {
            Ok(eps) if eps.is_finite() && eps > 0.0 => gamma_regularized.push((eps, real(gamma))),
            _ => return Err(CompleibError::Epsilon { plant: name, key }),
        }
    }
    gamma_regularized.sort_by(|a, b| b.0.total_cmp(&a.0));
    let gamma_lmi = real(raw.gamma_lmi);
    let gamma_singular_est = real(raw.gamma_singular_est);
    let class = if !raw.flags.stabilizable {
        PlantClass::Uncontrollable
    } else if !raw.regular {
        PlantClass::Singular {
            bound: singular_bound(
                gamma_singular_est,
                &gamma_regularized,
                gamma_lmi.filter(|_| raw.lmi_status.as_deref() == Some("optimal")),
            ),
        }
    } else {
        match gamma_ref {
            Some(g) if g.is_finite() && g > 0.0 => PlantClass::Regular { gamma_ref: g },
            found => {
                return Err(CompleibError::MissingReference { plant: name, found });
            }
        }
    };
    Ok(BenchmarkPlant {
        name,
        nx: raw.nx,
        nmeas: raw.nmeas,
        ncon: raw.ncon,
        regular: raw.regular,
        flags: raw.flags,
        class,
        gamma_ref,
        ref_basis: raw.ref_basis,
        gamma_sb10ad: real(raw.gamma_sb10ad),
        sb10ad_controller_norm: real(raw.sb10ad_controller_norm),
        gamma_lmi,
        lmi_status: raw.lmi_status,
        gamma_regularized,
        gamma_singular_est,
        plant,
    })
}

/// The bound on γ_opt of a singular plant: `gamma_singular_est (1 + 1e-3)` where there is an
/// estimate; otherwise 1.05 times the smallest valid `gamma_regularized` and, where the LMI
/// solve was `optimal`, 1.05 times `gamma_lmi`, whichever is smaller; `None` when the data
/// hold neither.
fn singular_bound(
    estimate: Option<f64>,
    regularized: &[(f64, Option<f64>)],
    lmi_optimal: Option<f64>,
) -> Option<SingularBound> {
    if let Some(est) = estimate.filter(|g| g.is_finite() && *g > 0.0) {
        return Some(SingularBound {
            gamma_max: est * (1.0 + SINGULAR_EST_REL_TOL),
            basis: format!("gamma_singular_est {est:.6e} + {SINGULAR_EST_REL_TOL:.0e} relative"),
        });
    }
    let smallest_regularized = regularized
        .iter()
        .filter_map(|&(_, g)| g.filter(|g| g.is_finite() && *g > 0.0))
        .fold(f64::INFINITY, f64::min);
    let candidates = [
        (smallest_regularized, "the smallest gamma_regularized"),
        (lmi_optimal.unwrap_or(f64::INFINITY), "gamma_lmi (optimal)"),
    ];
    let (value, what) = candidates
        .into_iter()
        .filter(|(g, _)| g.is_finite() && *g > 0.0)
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    Some(SingularBound {
        gamma_max: value * SINGULAR_REFERENCE_FACTOR,
        basis: format!("{SINGULAR_REFERENCE_FACTOR}× {what} {value:.6e}"),
    })
}

/// Checks every block's shape and entries and assembles `P` in the `hinfsyn` partition.
fn assemble(name: &str, raw: &RawEntry) -> Result<StateSpace, CompleibError> {
    let m = &raw.plant;
    let (nx, nmeas, ncon) = (raw.nx, raw.nmeas, raw.ncon);
    let first_len = |rows: &Rows| rows.first().map_or(0, Vec::len);
    let (nw, nz) = if nx > 0 {
        (first_len(&m.B1), m.C1.len())
    } else {
        (first_len(&m.D11), m.D11.len())
    };
    let block = |matrix: &str, rows: &Rows, nrows: usize, ncols: usize| {
        let values: Vec<Vec<f64>> = rows.iter().map(|r| r.iter().map(|x| x.0).collect()).collect();
        lti::linalg::from_rows(matrix, &values, nrows, ncols).map_err(|source| CompleibError::Matrix {
            plant: name.to_string(),
            source,
        })
    };
    let a = block("A", &m.A, nx, nx)?;
    let b1 = block("B1", &m.B1, nx, nw)?;
    let b2 = block("B2", &m.B2, nx, ncon)?;
    let c1 = block("C1", &m.C1, nz, nx)?;
    let c2 = block("C2", &m.C2, nmeas, nx)?;
    let d11 = block("D11", &m.D11, nz, nw)?;
    let d12 = block("D12", &m.D12, nz, ncon)?;
    let d21 = block("D21", &m.D21, nmeas, nw)?;
    let d22 = block("D22", &m.D22, nmeas, ncon)?;
    let cat = |blocks: [&Matrix; 2]| lti::linalg::hcat(&[blocks[0].as_ref(), blocks[1].as_ref()]);
    let b = cat([&b1, &b2]);
    let c = lti::linalg::vcat(&[c1.as_ref(), c2.as_ref()]);
    let d = lti::linalg::vcat(&[cat([&d11, &d12]).as_ref(), cat([&d21, &d22]).as_ref()]);
    StateSpace::new(a, b, c, d).map_err(|source| CompleibError::Matrix {
        plant: name.to_string(),
        source,
    })
}

/// Quotes the non-standard literals `Infinity`, `-Infinity` and `NaN` that Python's `json`
/// writes, outside strings, so that a JSON parser accepts them (as strings, which [`Real`]
/// reads back as numbers). Outside strings no other JSON token contains those letters.
fn quote_non_finite(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.contains("Infinity") && !text.contains("NaN") {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 16);
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            match c {
                _ if escaped => escaped = false,
                '\\' => escaped = true,
                '"' => in_string = false,
                _ => {}
            }
        } else if c == '"' {
            in_string = true;
        } else if let Some(token) = ["-Infinity", "Infinity", "NaN"]
            .into_iter()
            .find(|t| rest.starts_with(t))
        {
            out.push('"');
            out.push_str(token);
            out.push('"');
            rest = &rest[token.len()..];
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    std::borrow::Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: &str = r#"{
        "T1": {
            "plant": {
                "A": [[-1.0]], "B1": [[1.0, 0.0]], "B2": [[1.0]],
                "C1": [[1.0], [0.0]], "C2": [[1.0]],
                "D11": [[0.0, 0.0], [0.0, 0.0]], "D12": [[0.0], [1.0]],
                "D21": [[0.0, 1.0]], "D22": [[0.0]]
            },
            "nx": 1, "nmeas": 1, "ncon": 1, "regular": true,
            "flags": {
                "d12_full_col_rank": true, "d21_full_row_rank": true, "stabilizable": true,
                "detectable": true, "a3_imag_axis_ok": true, "a3_min_rel_sv": 0.5,
                "a4_imag_axis_ok": true, "a4_min_rel_sv": 0.5, "d11_zero": true, "a_stable": true
            },
            "gamma_ref": 1.5, "ref_basis": "sb10ad+riccati", "gamma_sb10ad": 1.0,
            "sb10ad_controller_norm": Infinity, "gamma_lmi": null, "lmi_status": null,
            "gamma_regularized": {"1e-06": null, "0.01": 2.0}, "gamma_singular_est": null
        }
    }"#;

    #[test]
    fn loads_the_partition_and_non_finite_literals() {
        let plants = parse(TINY).unwrap();
        let p = &plants[0];
        assert_eq!(p.name, "T1");
        assert_eq!(p.class, PlantClass::Regular { gamma_ref: 1.5 });
        assert_eq!(
            (p.plant.ninputs(), p.plant.noutputs(), p.plant.nstates()),
            (3, 3, 1)
        );
        assert_eq!(p.plant.d()[(1, 2)], 1.0);
        assert_eq!(p.plant.d()[(2, 1)], 1.0);
        assert_eq!(p.sb10ad_controller_norm, Some(f64::INFINITY));
        assert_eq!(p.gamma_regularized, vec![(0.01, Some(2.0)), (1e-6, None)]);
        let notes = p.sb10ad_notes();
        assert!(matches!(notes[0], Sb10adNote::BelowOptimum { .. }));
        assert!(notes[1].to_string().contains("does not stabilise"));
    }

    #[test]
    fn malformed_matrices_name_plant_matrix_and_shape() {
        let bad = TINY.replace(r#""B2": [[1.0]]"#, r#""B2": [[1.0, 2.0]]"#);
        let e = formats::error_chain(&parse(&bad).unwrap_err());
        assert!(
            e.contains("T1") && e.contains("B2") && e.contains("1×2") && e.contains("1×1"),
            "{e}"
        );
        let inf = TINY.replace(r#""A": [[-1.0]]"#, r#""A": [[NaN]]"#);
        let e = formats::error_chain(&parse(&inf).unwrap_err());
        assert!(
            e.contains("T1") && e.contains("matrix A") && e.contains("non-finite"),
            "{e}"
        );
        let missing = TINY.replace(r#""gamma_ref": 1.5"#, r#""gamma_ref": null"#);
        assert!(matches!(
            parse(&missing),
            Err(CompleibError::MissingReference { .. })
        ));
        let unknown = TINY.replace(r#""nx": 1"#, r#""nx": 1, "nz": 2"#);
        let e = formats::error_chain(&parse(&unknown).unwrap_err());
        assert!(e.contains("T1") && e.contains("nz"), "{e}");
    }

    #[test]
    fn literals_inside_strings_are_left_alone() {
        assert_eq!(
            quote_non_finite(r#"{"a\"NaN": -Infinity, "b": "Infinity"}"#),
            r#"{"a\"NaN": "-Infinity", "b": "Infinity"}"#
        );
    }
}
