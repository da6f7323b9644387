//! dhgen: exact symbolic kinematics from Denavit-Hartenberg tables, and fast generated Rust.
//!
//! The pipeline, one module a stage:
//!
//! 1. [`robot`] reads a robot file (TOML) into a validated [`Robot`], reporting every error of
//!    the file at once, located ([`diag`]).
//! 2. [`Kinematics::derive`] builds every `T(i-1,i)` and every simplified `T0i` with the
//!    symbolic engine [`sym`] (exact rationals, angles as linear combinations, trigonometric
//!    merges, factoring).
//! 3. [`emit`] writes them: plain text ([`emit::text`]) and Rust modules ([`emit::rust`]).
//! 4. [`numeric`] is the independent numeric oracle, a product of nalgebra DH matrices.
//!
//! The `dhgen` binary is a thin layer over these same functions.
//!
//! ```
//! use dhgen::{Kinematics, Robot};
//!
//! let robot = Robot::from_toml(dhgen::DEFAULT_ROBOT_TOML, "rh5ah55.toml").unwrap();
//! let kin = Kinematics::derive(&robot).unwrap();
//! // T04 of the seed's SCARA, simplified as the seed does by hand:
//! let px = dhgen::emit::text::poly_text(&robot, &kin.ctx, &kin.end().p[0]);
//! assert_eq!(px, "a1*c1 + a2*c12");
//! // The numbers agree with the plain product of DH matrices.
//! let q = [0.3, -1.2, 0.05, 2.0];
//! let symbolic = kin.eval_frame(4, &q, &robot.defaults()).unwrap();
//! let oracle = dhgen::numeric::Chain::new(&robot, &robot.defaults()).unwrap().fk(&q);
//! assert!((symbolic[0][3] - oracle[(0, 3)]).abs() < 1e-12);
//! // And the generated module is plain Rust with no dependency.
//! let code = dhgen::emit::rust::module(&kin);
//! assert!(code.contains("pub fn fk(q: &[f64; DOF]) -> [[f64; 4]; 4]"));
//! ```
#![warn(missing_docs)]

pub mod builder;
pub mod diag;
pub mod emit;
pub mod kinematics;
pub mod numeric;
pub mod output;
pub mod robot;
pub mod sym;

pub use builder::Builder;
pub use diag::{Diagnostic, Diagnostics};
pub use kinematics::{Kinematics, Transform};
pub use robot::Robot;

/// The errors of dhgen's library functions. `Debug` prints the rendered message too, so that
/// `build.rs` users who `unwrap()` see the located errors.
#[derive(thiserror::Error)]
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

impl std::fmt::Debug for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "\n{self}")
    }
}

impl From<Diagnostics> for Error {
    fn from(d: Diagnostics) -> Self {
        Error::Input(d)
    }
}

/// The robot file of the default robot, the seed's Mitsubishi RH-5AH55 SCARA (RRPR).
pub const DEFAULT_ROBOT_TOML: &str = include_str!("../../robots/rh5ah55.toml");
