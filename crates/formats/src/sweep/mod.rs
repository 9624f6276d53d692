//! Sweep files (`designs/sweep_*.ron`): a trade-off analysis over the weights of a design.
//!
//! ```ron
//! (
//!     base: "mbpd_hinf.ron",          // the design to vary, relative to this file
//!     scenario: "scenario.ron",       // optional (default "scenario.ron" next to this file)
//!     monte_carlo: 0,                 // optional: uncertainty and noise draws per variant
//!     parameters: [
//!         (path: "plant.weights.w_e.weight.gain", values: [100.0, 300.0, 1000.0, 3000.0]),
//!         (path: "plant.weights.w_u.weight.pole", values: [20.0, 50.0, 100.0]),
//!     ],
//! )
//! ```
//!
//! The variants are the full grid over the parameters' values, numbered from 0 with the first
//! parameter varying slowest (as nested loops in the order written): above, variant 0 is
//! (100, 20), 1 is (100, 50), 3 is (300, 20), 11 is (3000, 100). Variant k of the design
//! `NAME` is the design `NAME_sweep_k` ([`Sweep::variant`]); a path is described in [`path`].

mod error;
pub mod path;

use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use error::SweepError;

use crate::design::{Design, DesignFile};
use crate::ron_text::parse_ron;

/// The most variants a sweep may have: each is a synthesis and at least one full run.
pub const MAX_VARIANTS: usize = 10_000;

/// A sweep file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// The base design, relative to the sweep file.
    pub base: PathBuf,
    /// The scenario every variant runs on, relative to the sweep file.
    #[serde(default = "default_scenario")]
    pub scenario: PathBuf,
    /// Uncertainty and noise draws per variant besides the nominal run (0: the nominal run
    /// only); draw i uses the scenario's seeds plus i, as `evaluate --monte-carlo` does.
    #[serde(default)]
    pub monte_carlo: usize,
    /// The parameters and their values; the variants are the grid over them.
    pub parameters: Vec<Parameter>,
}

fn default_scenario() -> PathBuf {
    PathBuf::from("scenario.ron")
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Its path through the design's fields ([`path`]).
    pub path: String,
    /// The values it takes, in order.
    pub values: Vec<ParameterValue>,
}

/// A value a parameter takes: a number (integral numbers also fit integer fields), a bool or
/// a string (e.g. a unit variant such as `"Lmi"`, written as a string).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParameterValue {
    /// `true` or `false`.
    Bool(bool),
    /// A number.
    Number(f64),
    /// A string.
    Text(String),
}

impl fmt::Display for ParameterValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Bool(b) => write!(f, "{b}"),
            Self::Number(x) => write!(f, "{x}"),
            Self::Text(t) => write!(f, "{t:?}"),
        }
    }
}

/// One parameter's value in one variant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetValue {
    /// The parameter's path.
    pub path: String,
    /// The value.
    pub value: ParameterValue,
}

/// Where a sweep variant's design came from: the `sweep` field of its design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepOrigin {
    /// The sweep file, as it was given.
    pub file: PathBuf,
    /// The base design.
    pub base: PathBuf,
    /// The variant's number k.
    pub variant: usize,
    /// The values its parameters took.
    pub values: Vec<SetValue>,
}

/// A sweep file read and checked, with its base design.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Where it was read from.
    pub path: PathBuf,
    /// Its content.
    pub file: SweepFile,
    /// The base design.
    pub base: Design,
    /// The base design as a generic value, its file references made absolute.
    base_value: serde_json::Value,
}

impl Sweep {
    /// Reads a sweep file and its base design, and checks every parameter: its path exists in
    /// the base design, and each of its values fits there and gives a valid design file.
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        let source = std::fs::read_to_string(path).map_err(|source| SweepError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let file: SweepFile = parse_ron(path, &source)?;
        let base_path = crate::physical::resolve_reference(path, &file.base);
        let base = Design::load(&base_path).map_err(|source| SweepError::Base {
            sweep: path.to_path_buf(),
            source,
        })?;
        let mut absolute = base.file.clone();
        absolute_references(&mut absolute, &base.path, path)?;
        let base_value = serde_json::to_value(&absolute).map_err(|e| SweepError::Generic {
            sweep: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let sweep = Self {
            path: path.to_path_buf(),
            file,
            base,
            base_value,
        };
        sweep.check()?;
        Ok(sweep)
    }

    fn check(&self) -> Result<(), SweepError> {
        let sweep = || self.path.clone();
        if self.file.parameters.is_empty() {
            return Err(SweepError::NoParameters { sweep: sweep() });
        }
        let mut count: usize = 1;
        for (i, p) in self.file.parameters.iter().enumerate() {
            if let Some(first) = self.file.parameters[..i].iter().position(|q| q.path == p.path) {
                return Err(SweepError::DuplicatePath {
                    sweep: sweep(),
                    path: p.path.clone(),
                    first,
                    again: i,
                });
            }
            let root = p.path.split('.').next().unwrap_or_default();
            if root == "name" || root == "sweep" {
                return Err(SweepError::Reserved {
                    sweep: sweep(),
                    path: p.path.clone(),
                });
            }
            if p.values.is_empty() {
                return Err(SweepError::NoValues {
                    sweep: sweep(),
                    path: p.path.clone(),
                });
            }
            count = count.saturating_mul(p.values.len());
            for value in &p.values {
                let mut v = self.base_value.clone();
                self.set(&mut v, p, value)?;
                self.design_file(v, &format!("parameter `{}`", p.path), Some(value))?;
            }
        }
        if count > MAX_VARIANTS {
            return Err(SweepError::TooMany {
                sweep: sweep(),
                count,
                limit: MAX_VARIANTS,
            });
        }
        Ok(())
    }

    fn set(
        &self,
        root: &mut serde_json::Value,
        p: &Parameter,
        value: &ParameterValue,
    ) -> Result<(), SweepError> {
        path::set(root, &p.path, value).map_err(|source| SweepError::Path {
            sweep: self.path.clone(),
            path: p.path.clone(),
            source: Box::new(source),
        })
    }

    /// The design file of a generic value, or the error naming the parameter that made it
    /// invalid.
    fn design_file(
        &self,
        value: serde_json::Value,
        what: &str,
        given: Option<&ParameterValue>,
    ) -> Result<DesignFile, SweepError> {
        serde_json::from_value(value).map_err(|e| SweepError::InvalidValue {
            sweep: self.path.clone(),
            what: what.into(),
            value: given.map_or_else(String::new, |v| format!(" = {v}")),
            message: e.to_string(),
        })
    }

    /// The base design's own values at the parameters' paths (`None` where it holds no single
    /// number, bool or string there, e.g. an optional value left out).
    pub fn base_values(&self) -> Vec<(String, Option<ParameterValue>)> {
        self.file
            .parameters
            .iter()
            .map(|p| {
                let value = path::get(&self.base_value, &p.path).ok().and_then(|v| match v {
                    serde_json::Value::Bool(b) => Some(ParameterValue::Bool(*b)),
                    serde_json::Value::Number(n) => n.as_f64().map(ParameterValue::Number),
                    serde_json::Value::String(t) => Some(ParameterValue::Text(t.clone())),
                    _ => None,
                });
                (p.path.clone(), value)
            })
            .collect()
    }

    /// The number of variants (the product of the parameters' value counts).
    pub fn len(&self) -> usize {
        self.file.parameters.iter().map(|p| p.values.len()).product()
    }

    /// Whether the sweep has no variant (never, once loaded: every parameter has a value).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The scenario file, resolved.
    pub fn scenario_path(&self) -> PathBuf {
        crate::physical::resolve_reference(&self.path, &self.file.scenario)
    }

    /// The name of variant `k`: `NAME_sweep_k` for the base design `NAME`.
    pub fn variant_name(&self, k: usize) -> String {
        format!("{}_sweep_{k}", self.base.file.name)
    }

    /// The parameters' values in variant `k` (first parameter slowest).
    pub fn values(&self, k: usize) -> Result<Vec<SetValue>, SweepError> {
        if k >= self.len() {
            return Err(SweepError::NoSuchVariant {
                sweep: self.path.clone(),
                k,
                count: self.len(),
            });
        }
        let mut rest = k;
        let mut values: Vec<SetValue> = self
            .file
            .parameters
            .iter()
            .rev()
            .map(|p| {
                let i = rest % p.values.len();
                rest /= p.values.len();
                SetValue {
                    path: p.path.clone(),
                    value: p.values[i].clone(),
                }
            })
            .collect();
        values.reverse();
        Ok(values)
    }

    /// Variant `k`: the base design with the values of [`Self::values`], named
    /// [`Self::variant_name`], its `sweep` field recording them, its file references absolute
    /// (so that it resolves wherever it is written), as the text of its design file (with a
    /// header comment) parsed back. Its `path`, for messages, is `<name>.ron` next to the sweep
    /// file; the sweep writes it into its output directory.
    pub fn variant(&self, k: usize) -> Result<Design, SweepError> {
        let values = self.values(k)?;
        let mut v = self.base_value.clone();
        for (p, set) in self.file.parameters.iter().zip(&values) {
            self.set(&mut v, p, &set.value)?;
        }
        let mut file = self.design_file(v, &format!("variant {k}"), None)?;
        absolute_references(&mut file, &self.base.path, &self.path)?;
        let name = self.variant_name(k);
        file.name = name.clone();
        file.sweep = Some(SweepOrigin {
            file: self.path.clone(),
            base: self.base.path.clone(),
            variant: k,
            values,
        });
        let path = self.path.with_file_name(format!("{name}.ron"));
        let source = format!(
            "{}{}\n",
            self.header(k, &file),
            crate::ron_text::to_ron_text(&file).map_err(|e| SweepError::Generic {
                sweep: self.path.clone(),
                message: e.to_string(),
            })?
        );
        let parsed = parse_ron(&path, &source)?;
        Ok(Design {
            path,
            source,
            file: parsed,
        })
    }

    fn header(&self, k: usize, file: &DesignFile) -> String {
        let mut text = format!(
            "// Variant {k} of the trade-off sweep {}: the base design {} with\n",
            self.path.display(),
            self.base.path.display()
        );
        for set in file.sweep.iter().flat_map(|s| &s.values) {
            text.push_str(&format!("//   {} = {}\n", set.path, set.value));
        }
        text.push_str(
            "// (recorded in the `sweep` field). File references are absolute, so that this file\n\
             // resolves wherever it is written.\n",
        );
        text
    }
}

/// Makes the file references of `file` (relative to `design`) absolute and canonical.
fn absolute_references(file: &mut DesignFile, design: &Path, sweep: &Path) -> Result<(), SweepError> {
    for reference in file.references_mut() {
        let resolved = crate::physical::resolve_reference(design, reference);
        *reference = std::fs::canonicalize(&resolved).map_err(|source| SweepError::Reference {
            sweep: sweep.to_path_buf(),
            design: design.to_path_buf(),
            file: resolved.clone(),
            source,
        })?;
    }
    Ok(())
}
