//! The dynamic model of a robot with inertial data.
//!
//! - [`newton_euler`] derives it symbolically: the recursive Newton–Euler algorithm customized
//!   as Khalil and Kleinfinger do (SYMORO), in the link frames, forming only the terms that are
//!   not zero and naming every quantity it reuses. The [`Model`](crate::Model) keeps the result
//!   ([`DynamicModel`]): `τ(q, q̇, q̈)`, `g(q)`, `c(q, q̇)` and `M(q)`, which the emitters read.
//! - [`Dynamics`] is the numeric oracle: a plain RNEA in frame 0, written to be plainly right,
//!   separate from the symbolic path.

pub mod grouping;
pub mod newton_euler;
mod numeric;

pub use newton_euler::DynamicModel;
pub use numeric::Dynamics;
