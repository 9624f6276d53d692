use std::path::PathBuf;

use thiserror::Error;

/// Errors of the simulator and the study.
#[derive(Debug, Error)]
pub enum SimError {
    /// A file or directory cannot be read or written.
    #[error("{}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A scenario file is not valid RON or has a missing or unknown field.
    #[error("{path}:{line}:{col}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        col: usize,
        /// What is wrong.
        message: String,
    },
    /// A setting parsed but is out of range.
    #[error("{path}: {field} = {value}: {reason}")]
    Invalid {
        /// The file the setting came from (or the command-line option).
        path: PathBuf,
        /// The setting.
        field: String,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A run would have more control samples than its record may hold.
    #[error(
        "a run of {duration_s} s at {rate_hz} Hz ({origin}) has {samples:.3e} control samples, more than the \
         limit of {limit}; the record keeps every sample in memory: shorten the duration or lower the \
         control rate"
    )]
    TooManySamples {
        /// Where the duration and the rate came from.
        origin: String,
        /// The run's duration (s).
        duration_s: f64,
        /// The control rate (Hz).
        rate_hz: f64,
        /// Control samples the run would have.
        samples: f64,
        /// The largest number allowed.
        limit: usize,
    },
    /// A run would take more integration steps than allowed.
    #[error(
        "a run of {duration_s} s at {rate_hz} Hz with integration steps of at most {max_step_s} s ({origin}) \
         takes {steps:.3e} integration steps, more than the limit of {limit}: shorten the duration or raise the control \
         rate or integrator.max_step_s"
    )]
    TooManySteps {
        /// Where the settings came from.
        origin: String,
        /// The run's duration (s).
        duration_s: f64,
        /// The control rate (Hz).
        rate_hz: f64,
        /// The largest integration step (s).
        max_step_s: f64,
        /// Integration steps the run would take.
        steps: f64,
        /// The largest number allowed.
        limit: usize,
    },
    /// A setting of a spatial scenario (or its command-line override) is out of range or of
    /// the wrong length.
    #[error("{}: {field}: {message}", path.display())]
    Setting {
        /// The file the setting came from (or the command-line option).
        path: PathBuf,
        /// The setting.
        field: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// A spatial scenario's robot cannot be read.
    #[error("the robot {}", path.display())]
    Robot {
        /// The URDF.
        path: PathBuf,
        /// Why.
        source: ffsms::spatial::RobotError,
    },
    /// The plant description cannot be read or turned into model parameters.
    #[error(transparent)]
    Physical(#[from] formats::PhysicalError),
    /// The model rejected a parameter or a state.
    #[error(transparent)]
    Model(#[from] ffsms::ModelError),
    /// A design or controller file cannot be read, parsed or checked.
    #[error(transparent)]
    Format(#[from] formats::FormatError),
    /// A sweep file cannot be read, or one of its variants not built.
    #[error(transparent)]
    Sweep(#[from] formats::sweep::SweepError),
    /// Sweep results handed to the report out of k order, or repeated.
    #[error("sweep results out of order: {found} after {after}; give each variant once, in k order")]
    SweepOrder {
        /// The previous result's k.
        after: String,
        /// The result that follows it.
        found: String,
    },
    /// An output directory that already holds files.
    #[error("{} exists and is not empty: choose another directory or remove it", path.display())]
    OutputExists {
        /// The directory.
        path: PathBuf,
    },
    /// A controller file is missing or out of date with its design.
    #[error(
        "{}: {reason}: synthesise it again (`cargo xtask synth {}`, or `cargo xtask evaluate`, which synthesises stale controllers)",
        controller.display(),
        design.display()
    )]
    StaleController {
        /// The design file.
        design: PathBuf,
        /// The controller file.
        controller: PathBuf,
        /// Why it cannot be used.
        reason: String,
    },
    /// A controller file holds a kind the simulator cannot run.
    #[error(
        "{name}: controller kind {kind:?} has no on-board law for this scenario: a planar scenario runs \
         mbpd, mbpd_hinf and lpv_hinf; a spatial scenario (one that names a robot, e.g. \
         designs/spatial_scenario.ron) runs spatial_mbpd and spatial_mbpd_hinf"
    )]
    UnsupportedController {
        /// The controller's name.
        name: String,
        /// Its kind.
        kind: &'static str,
    },
    /// A controller file's law cannot be built.
    #[error("{name}: cannot build the control law: {message}")]
    Law {
        /// The controller's name.
        name: String,
        /// Why.
        message: String,
    },
    /// The closed loop diverged (a non-finite state).
    #[error(
        "{name}: the closed loop diverged at t = {t} s (the state left the model's domain: a faster \
         trajectory than the gains can follow, or a plant far from the law's model)"
    )]
    Diverged {
        /// The controller's name.
        name: String,
        /// When.
        t: f64,
    },
    /// A sharded campaign cannot be run or merged.
    #[error(transparent)]
    Campaign(#[from] crate::campaign::CampaignError),
    /// A plot could not be drawn.
    #[error("plot {path}: {message}")]
    Plot {
        /// The SVG file.
        path: PathBuf,
        /// The drawing error.
        message: String,
    },
}

/// `SimError::Io` for `path`, for `map_err`.
pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> SimError {
    let path = path.into();
    move |source| SimError::Io { path, source }
}
