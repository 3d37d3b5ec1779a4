//! The one error type of the model layer and of everything built on it (track tables, the
//! time-domain loop, the frequency-domain model, the reports): why a computation produced no result.

use crate::params::ParamError;

/// Why a run produced no result.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The progress callback asked to stop.
    Cancelled,
    /// A parameter is invalid (the message names the field, its unit and the allowed range).
    Params(ParamError),
    /// The Newton iteration failed at `step`.
    NoConvergence { step: usize, message: String },
    /// NaN or infinity appeared at `step`.
    NotFinite { step: usize },
    /// The wheel lost contact for the whole recorded run.
    ContactLostForWholeRun,
    /// The inputs could not be set up (message says which).
    Setup(String),
    /// The run finished but its result cannot be physics (message says what and why).
    Implausible(String),
    /// The run would exceed the platform's time or memory budget (message says which settings to lower).
    TooExpensive(String),
    /// The inputs are valid one by one but outside what the time-domain model can represent (message
    /// says why and what to change).
    ModelLimit(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Cancelled => write!(f, "cancelled"),
            Error::Params(e) => write!(f, "{e}"),
            Error::NoConvergence { step, message } => {
                write!(f, "contact force did not converge at step {step}: {message}")
            }
            Error::NotFinite { step } => write!(f, "numerical trouble: a non-finite value at step {step}"),
            Error::ContactLostForWholeRun => write!(f, "the wheel lost contact for the whole run"),
            Error::Setup(m) => write!(f, "{m}"),
            Error::Implausible(m) => write!(f, "implausible result: {m}"),
            Error::TooExpensive(m) => write!(f, "{m}"),
            Error::ModelLimit(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<ParamError> for Error {
    fn from(e: ParamError) -> Self {
        Error::Params(e)
    }
}
