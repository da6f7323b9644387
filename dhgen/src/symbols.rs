//! The families of symbols that dhgen's derivations add to the engine's joints and parameters
//! ([`Var::Of`]): what each means, and where it is written in a product. The engine
//! ([`crate::sym`]) only orders them.

use crate::sym::{Angle, AngleTerm, Family, Place, Var, num};

impl Family {
    /// The `k`-th standard inertial parameter of the dynamic model (Khalil's `XX1 ... FS1`,
    /// thirteen a link), for the regressor and the model with every inertial parameter a
    /// symbol; written like a parameter: `ZZ2 qdd2`.
    pub const STANDARD: Family = Family::new(Place::WithParams, 0);
    /// Entry `k` (row-major, `0..12`) of the pose in frame 0 of frame `f` (numbered as
    /// `Robot::frame_names`: links `0..=n`, then the fixed frames), computed once and named, so
    /// that a long chain's later frames are products of named entries rather than expanded ones
    /// (SYMORO's customized symbols): `Var::Of(Family::ENTRY, f, k)`. Always
    /// [defined](crate::sym::Ctx::definition).
    pub const ENTRY: Family = Family::new(Place::WithParams, 1);
    /// The `k`-th intermediate symbol of a recursion (the dynamic model's `W1_3`, `F2_1`...):
    /// always [defined](crate::sym::Ctx::define), so that each quantity is computed once and
    /// named, as SYMORO's customized symbols.
    pub const TEMP: Family = Family::new(Place::WithParams, 2);
    /// The velocity `q̇_i` of joint `i`, for the dynamic model: `c2 qd1 qd2`.
    pub const VELOCITY: Family = Family::new(Place::AfterTrig, 0);
    /// The acceleration `q̈_i` of joint `i`.
    pub const ACCELERATION: Family = Family::new(Place::AfterTrig, 1);
    /// `sign(q̇_i)`, the direction of joint `i`'s Coulomb friction.
    pub const DIRECTION: Family = Family::new(Place::AfterTrig, 2);
    /// Entry `k` (row-major, `0..12`) of the 3×4 upper part of a target pose, for inverse
    /// kinematics: `r11 r12 r13 px r21 ... pz`, written as in `c1 px + s1 py`.
    pub const POSE: Family = Family::new(Place::AfterTrig, 3);
    /// The value of the `m`-th unknown solved by an inverse-kinematics derivation (a joint
    /// variable, or a combination of joint angles such as `q2 + q3 + q4`).
    pub const SOLVED: Family = Family::new(Place::AfterTrig, 4);
}

/// `u_m`, the `m`-th unknown of an inverse-kinematics derivation ([`Family::SOLVED`]).
pub fn solved(m: usize) -> Var {
    Var::Of(Family::SOLVED, m, 0)
}

/// [`solved`] `u_m` as an angle, by itself.
pub fn solved_angle(m: usize) -> Angle {
    Angle::term(AngleTerm::Var(solved(m)), num::one())
}

/// `q̇_i`.
pub fn velocity(i: usize) -> Var {
    Var::Of(Family::VELOCITY, i, 0)
}

/// `q̈_i`.
pub fn acceleration(i: usize) -> Var {
    Var::Of(Family::ACCELERATION, i, 0)
}
