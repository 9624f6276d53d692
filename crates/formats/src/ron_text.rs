//! RON text: parsing with positions, the extensions our files use, finding a field's place
//! for error messages, and atomic writes.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{FormatError, Position, io};

/// Parses RON text into `T`, turning errors into [`FormatError::Parse`] with line and column.
pub fn parse_ron<T: serde::de::DeserializeOwned>(path: &Path, source: &str) -> Result<T, FormatError> {
    ron::Options::default()
        .with_default_extension(ron_extensions())
        .from_str(source)
        .map_err(|e: ron::error::SpannedError| FormatError::Parse {
            path: path.to_path_buf(),
            position: Position {
                line: e.span.start.line,
                col: e.span.start.col,
            },
            message: format!("{}{}", e.code, hint_for(&e.code)),
        })
}

/// The RON extensions our files use: `Kind(field: …)` for enum variants that hold a struct
/// (instead of `Kind((field: …))`), and `field: value` for optional fields (instead of
/// `field: Some(value)`).
pub fn ron_extensions() -> ron::extensions::Extensions {
    ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES | ron::extensions::Extensions::IMPLICIT_SOME
}

fn hint_for(code: &ron::Error) -> &'static str {
    match code {
        ron::Error::NoSuchStructField { .. } => {
            " (check the spelling; the file formats are in ARCHITECTURE.md)"
        }
        ron::Error::MissingStructField { .. } => " (add the field)",
        _ => "",
    }
}

/// Line and column of the first `field:` in the text (outside comments), for error messages
/// about values that parsed but do not fit together.
pub fn locate_field(source: &str, field: &str) -> Option<Position> {
    locate_field_occurrence(source, field, 0)
}

/// Line and column of the `occurrence`-th (from 0) `field:` in the text, outside comments:
/// the fields of the k-th vertex of a `Polytope` design.
pub fn locate_field_occurrence(source: &str, field: &str, occurrence: usize) -> Option<Position> {
    let mut seen = 0;
    for (i, line) in source.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut start = 0;
        while let Some(off) = code[start..].find(field) {
            let at = start + off;
            let before_ok = at == 0
                || !code[..at]
                    .chars()
                    .next_back()
                    .is_some_and(|c| c.is_alphanumeric() || c == '_');
            let rest = code[at + field.len()..].trim_start();
            if before_ok && rest.starts_with(':') {
                if seen == occurrence {
                    return Some(Position {
                        line: i + 1,
                        col: code[..at].chars().count() + 1,
                    });
                }
                seen += 1;
            }
            start = at + field.len();
        }
    }
    None
}

/// `value` as pretty RON in the style of our files (no struct names, the extensions of
/// [`ron_extensions`]).
pub fn to_ron_text<T: Serialize>(value: &T) -> Result<String, ron::Error> {
    ron::ser::to_string_pretty(
        value,
        ron::ser::PrettyConfig::default()
            .struct_names(false)
            .compact_arrays(true)
            .extensions(ron_extensions()),
    )
}

/// Writes `value` as pretty RON to `path` atomically: a temporary file in the same directory,
/// synced, then renamed, so a reader never sees a partial file and a failure leaves none.
pub fn write_ron_atomically<T: Serialize>(value: &T, path: &Path) -> Result<PathBuf, FormatError> {
    let text = to_ron_text(value).map_err(|e| FormatError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    })?;
    write_text_atomically(&format!("{text}\n"), path)
}

/// Writes `text` to `path` atomically, as [`write_ron_atomically`] does.
pub fn write_text_atomically(text: &str, path: &Path) -> Result<PathBuf, FormatError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let mut tmp = tempfile::NamedTempFile::new_in(&dir).map_err(io(&dir))?;
    tmp.write_all(text.as_bytes()).map_err(io(path))?;
    tmp.as_file().sync_all().map_err(io(path))?;
    tmp.persist(path).map_err(|e| FormatError::Io {
        path: path.to_path_buf(),
        source: e.error,
    })?;
    Ok(path.to_path_buf())
}
