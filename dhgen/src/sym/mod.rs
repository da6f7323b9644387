//! The symbolic engine: exact angles, polynomials in trigonometric atoms, the simplifier and
//! factored trees. It knows nothing of robot files, Rust or LaTeX.

pub mod angle;
pub mod expr;
pub mod num;
pub mod poly;
mod simplify;

pub use angle::{Angle, AngleTerm, Family, Place, Var, values};
pub use expr::Expr;
pub use num::Rat;
pub use poly::{Atom, AtomId, AtomKey, Ctx, Identity, Monomial, Poly};
