#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod diag;
pub mod emit;
pub mod kinematics;
pub mod numeric;
pub mod output;
pub mod robot;
pub mod sym;

pub use diag::{Diagnostic, Diagnostics};
pub use kinematics::{Kinematics, Transform};
pub use robot::Robot;

/// The errors of dhgen's library functions.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An input (robot file, argument) is invalid; every error of it, located.
    #[error("{0}")]
    Input(Diagnostics),
    /// A file could not be read or written.
    #[error("error: cannot access {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

impl From<Diagnostics> for Error {
    fn from(d: Diagnostics) -> Self {
        Error::Input(d)
    }
}

/// The robot file of the default robot, the seed's Mitsubishi RH-5AH55 SCARA (RRPR).
pub const DEFAULT_ROBOT_TOML: &str = include_str!("../../robots/rh5ah55.toml");
