//! Whether a design's controller file can be reused: its cache key is the format version, the
//! design hash (the design file and the files it refers to) and the [`Toolchain`] that wrote
//! it.

use std::path::{Path, PathBuf};

use crate::controller_file::{ControllerFile, FORMAT, Toolchain};
use crate::design::Design;
use crate::error::FormatError;

/// Why a controller file cannot be reused for a design.
#[derive(Debug)]
pub enum Stale {
    /// There is no controller file.
    Missing,
    /// It was written in another format version.
    OutdatedFormat {
        /// Its format tag.
        found: String,
    },
    /// It cannot be read or parsed.
    Unreadable(FormatError),
    /// The design (or a file it refers to) changed since.
    DesignChanged,
    /// Another build of the toolchain wrote it.
    ToolchainChanged {
        /// The toolchain that wrote it.
        found: Toolchain,
    },
}

impl std::fmt::Display for Stale {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Missing => write!(f, "no controller file"),
            Self::OutdatedFormat { found } => write!(f, "format {found:?} is not {FORMAT:?}"),
            // The cause (an I/O error under a path) is part of what the user must fix.
            Self::Unreadable(e) => write!(f, "unreadable: {}", crate::error_chain(e)),
            Self::DesignChanged => write!(f, "the design changed"),
            Self::ToolchainChanged { found } => write!(
                f,
                "written by another build of the toolchain ({} at {})",
                found.version,
                found.commit.as_deref().unwrap_or("an unknown commit"),
            ),
        }
    }
}

/// The controller file of `design` in `dir`: its path, and the file when `toolchain` can reuse
/// it.
pub fn current_controller(
    design: &Design,
    dir: &Path,
    toolchain: &Toolchain,
) -> Result<(PathBuf, Result<ControllerFile, Stale>), FormatError> {
    let path = ControllerFile::path_in(dir, &design.file.name);
    let hash = design.hash()?;
    let found = if !path.exists() {
        Err(Stale::Missing)
    } else {
        match ControllerFile::load(&path) {
            Err(FormatError::OutdatedFormat { found, .. }) => Err(Stale::OutdatedFormat { found }),
            Err(e) => Err(Stale::Unreadable(e)),
            Ok(file) if file.design_hash != hash => Err(Stale::DesignChanged),
            Ok(file) if file.toolchain != *toolchain => Err(Stale::ToolchainChanged {
                found: file.toolchain,
            }),
            Ok(file) => Ok(file),
        }
    };
    Ok((path, found))
}
