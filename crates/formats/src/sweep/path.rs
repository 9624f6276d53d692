//! Setting one value inside a design by its path through the design's fields, on the design
//! as a generic value (`serde_json::Value`, the design's own serde form).
//!
//! A path is field names and list indices separated by dots: `plant.weights.w_e.weight.gain`,
//! `plant.weights.w_n.0.pole` (entry 0 of a `Diagonal([…])` block), `plant.a.1.0` (row 1,
//! column 0 of a matrix). An enum value (`MbPdHinf(…)`, `Repeat(…)`, `Gain(1000.0)`) is passed
//! through: the path goes on with the fields (or the single value) inside the variant, whichever
//! variant it is; naming the variant as a step (`plant.MbPdHinf.weights`) is allowed and checks
//! it. A sweep sets values, never changes a variant.

use serde_json::{Map, Number, Value};
use thiserror::Error;

use super::ParameterValue;

/// Why a path does not lead to a settable value, or a value does not fit there.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PathError {
    /// The path is empty or has an empty step (`a..b`).
    #[error("`{path}` has an empty step: write field names and list indices separated by single dots")]
    EmptyStep {
        /// The path.
        path: String,
    },
    /// A structure has no field of that name.
    #[error("{at} has no field `{field}`; its fields are {}", fields.join(", "))]
    NoField {
        /// The valid part of the path (with the variant it passed through, if any).
        at: String,
        /// The missing field.
        field: String,
        /// The fields that exist there.
        fields: Vec<String>,
    },
    /// A list step that is not an index within the list.
    #[error("{at} is a list of {len}; `{step}` is not an index (0 to {})", len.saturating_sub(1))]
    NotAnIndex {
        /// The valid part of the path.
        at: String,
        /// The step.
        step: String,
        /// The list's length.
        len: usize,
    },
    /// A variant named as a step that is not the variant there.
    #[error("{at} is `{found}`, not `{step}`")]
    OtherVariant {
        /// The valid part of the path.
        at: String,
        /// The variant named.
        step: String,
        /// The variant the design has.
        found: String,
    },
    /// A step below a single value.
    #[error("{at} is a single value ({found}); it has no `{step}`")]
    BelowValue {
        /// The valid part of the path.
        at: String,
        /// The step.
        step: String,
        /// The value there.
        found: String,
    },
    /// An optional section that the design leaves out.
    #[error("{at} is not set in the base design (an optional part left out): set it there first")]
    Unset {
        /// The valid part of the path.
        at: String,
    },
    /// The path ends at a structure or a list, not at a single value.
    #[error("{at} is {what}, not a single value: name one of its {parts}")]
    NotAValue {
        /// The path.
        at: String,
        /// `a structure` or `a list of N`.
        what: String,
        /// What to name: its fields or its indices.
        parts: String,
    },
    /// The value has another type than the one at the path.
    #[error("{at} holds {expected} ({found}); {value} is not {expected}")]
    WrongType {
        /// The path.
        at: String,
        /// The type there.
        expected: &'static str,
        /// The value there.
        found: String,
        /// The value given.
        value: String,
    },
}

/// The variant of an externally tagged enum value (`{"Variant": inner}`): field names are
/// snake_case in every file format, variant names CamelCase.
fn as_variant(value: &Value) -> Option<&str> {
    match value {
        Value::Object(map) if map.len() == 1 => map
            .keys()
            .next()
            .filter(|k| k.starts_with(|c: char| c.is_ascii_uppercase()))
            .map(String::as_str),
        _ => None,
    }
}

/// `at` for messages: the path so far, or `the design` at the root, with the variant.
fn place(steps: &[&str], variant: Option<&str>) -> String {
    let at = if steps.is_empty() {
        "the design".to_string()
    } else {
        steps.join(".")
    };
    match variant {
        Some(v) => format!("{at} ({v})"),
        None => at,
    }
}

fn describe(value: &Value) -> String {
    match value {
        Value::Object(_) => "a structure".into(),
        Value::Array(items) => format!("a list of {}", items.len()),
        other => other.to_string(),
    }
}

/// Passes `value` through any enum variants, adding their keys to `pointer`; returns the
/// innermost value and the last variant passed.
fn pass_through<'v>(mut value: &'v Value, pointer: &mut Vec<String>) -> (&'v Value, Option<&'v str>) {
    let mut variant = None;
    while let (Some(v), Value::Object(map)) = (as_variant(value), value) {
        let Some(inner) = map.get(v) else { break };
        pointer.push(v.to_string());
        variant = Some(v);
        value = inner;
    }
    (value, variant)
}

/// Sets the value at `path` in `root` to `new`, checking that the path exists and that `new`
/// has the type of the value there (an integral number fits an integer, any number a float).
pub fn set(root: &mut Value, path: &str, new: &ParameterValue) -> Result<(), PathError> {
    let (pointer, replacement) = {
        let mut pointer = Vec::new();
        let leaf = resolve(root, path, &mut pointer)?;
        (pointer, fitted(leaf, path, new)?)
    };
    let pointer: String = pointer
        .iter()
        .map(|token| format!("/{}", token.replace('~', "~0").replace('/', "~1")))
        .collect();
    if let Some(slot) = root.pointer_mut(&pointer) {
        *slot = replacement;
    }
    Ok(())
}

/// The single value at `path` in `root` (variants passed through).
pub fn get<'v>(root: &'v Value, path: &str) -> Result<&'v Value, PathError> {
    resolve(root, path, &mut Vec::new())
}

/// The single value at `path` in `root` (variants passed through), with the JSON pointer
/// tokens that lead to it pushed onto `pointer`.
fn resolve<'v>(root: &'v Value, path: &str, pointer: &mut Vec<String>) -> Result<&'v Value, PathError> {
    let steps: Vec<&str> = path.split('.').collect();
    if steps.iter().any(|s| s.is_empty()) {
        return Err(PathError::EmptyStep { path: path.into() });
    }
    let mut current = root;
    for (i, step) in steps.iter().enumerate() {
        let done = &steps[..i];
        if let (Some(v), Value::Object(map)) = (as_variant(current), current)
            && v == *step
            && let Some(inner) = map.get(v)
        {
            pointer.push(v.to_string());
            current = inner;
            continue;
        }
        let (inner, variant) = pass_through(current, pointer);
        if step.starts_with(|c: char| c.is_ascii_uppercase())
            && let Some(found) = variant
        {
            return Err(PathError::OtherVariant {
                at: place(done, None),
                step: (*step).into(),
                found: found.into(),
            });
        }
        current = step_into(inner, done, step, variant)?;
        pointer.push((*step).to_string());
    }
    Ok(pass_through(current, pointer).0)
}

/// The value of `step` inside `value` (the part of the path before it is `done`).
fn step_into<'v>(
    value: &'v Value,
    done: &[&str],
    step: &str,
    variant: Option<&str>,
) -> Result<&'v Value, PathError> {
    match value {
        Value::Object(map) => map.get(step).ok_or_else(|| PathError::NoField {
            at: place(done, variant),
            field: step.into(),
            fields: field_names(map),
        }),
        Value::Array(items) => step
            .parse::<usize>()
            .ok()
            .and_then(|i| items.get(i))
            .ok_or_else(|| PathError::NotAnIndex {
                at: place(done, variant),
                step: step.into(),
                len: items.len(),
            }),
        Value::Null => Err(PathError::Unset {
            at: place(done, None),
        }),
        other => Err(PathError::BelowValue {
            at: place(done, variant),
            step: step.into(),
            found: other.to_string(),
        }),
    }
}

fn field_names(map: &Map<String, Value>) -> Vec<String> {
    map.keys().cloned().collect()
}

/// `new` as the value to put in place of `old` at `path`, or why it does not fit.
fn fitted(old: &Value, path: &str, new: &ParameterValue) -> Result<Value, PathError> {
    let wrong = |expected: &'static str| PathError::WrongType {
        at: path.into(),
        expected,
        found: old.to_string(),
        value: new.to_string(),
    };
    match (old, new) {
        (Value::Object(map), _) => Err(PathError::NotAValue {
            at: path.into(),
            what: describe(old),
            parts: format!("fields ({})", field_names(map).join(", ")),
        }),
        (Value::Array(items), _) => Err(PathError::NotAValue {
            at: path.into(),
            what: describe(old),
            parts: format!("indices (0 to {})", items.len().saturating_sub(1)),
        }),
        (Value::Number(n), ParameterValue::Number(x)) if n.is_f64() => Number::from_f64(*x)
            .map(Value::Number)
            .ok_or_else(|| wrong("a finite number")),
        (Value::Number(_), ParameterValue::Number(x)) => integer(*x).ok_or_else(|| wrong("an integer")),
        (Value::Number(n), _) if n.is_f64() => Err(wrong("a number")),
        (Value::Number(_), _) => Err(wrong("an integer")),
        (Value::Bool(_), ParameterValue::Bool(b)) => Ok(Value::Bool(*b)),
        (Value::Bool(_), _) => Err(wrong("true or false")),
        (Value::String(_), ParameterValue::Text(t)) => Ok(Value::String(t.clone())),
        (Value::String(_), _) => Err(wrong("a string")),
        (Value::Null, ParameterValue::Number(x)) => integer(*x)
            .or_else(|| Number::from_f64(*x).map(Value::Number))
            .ok_or_else(|| wrong("a finite number")),
        (Value::Null, ParameterValue::Bool(b)) => Ok(Value::Bool(*b)),
        (Value::Null, ParameterValue::Text(t)) => Ok(Value::String(t.clone())),
    }
}

/// `x` as a JSON integer, if it is integral and within ±2⁵³ (where f64 holds every integer).
fn integer(x: f64) -> Option<Value> {
    const EXACT: f64 = 9_007_199_254_740_992.0;
    if x.fract() != 0.0 || !x.is_finite() || x.abs() > EXACT {
        return None;
    }
    Some(if x >= 0.0 {
        Value::from(x as u64)
    } else {
        Value::from(x as i64)
    })
}
