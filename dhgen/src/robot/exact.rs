//! The robot file's expressions in the engine's exact forms, lowered once, by the loader.
//!
//! The loader reads each expression with [`Scope`](super::Scope) to validate it and keeps what it
//! read here, so that the derivation starts from these forms and never reads a formula again.

use crate::sym::{Angle, Ctx, Poly};

/// Every expression of a [`Robot`](super::Robot), exact: the table, the inertial data, gravity,
/// the configurations, the poses of the fixed frames and of the base, and the points.
///
/// The lengths are polynomials over the atoms of [`Exact::ctx`]: a derivation starts from a clone
/// of that context. They are a function of the robot's formulas; a robot whose formulas are
/// changed after loading must be read again.
#[derive(Clone, Debug)]
pub struct Exact {
    ctx: Ctx,
    pub(super) rows: Vec<ExactRow>,
    pub(super) bodies: Vec<Option<ExactBody>>,
    pub(super) gravity: [Poly; 3],
    pub(super) configurations: Vec<Vec<JointValue>>,
    pub(super) frames: Vec<ExactPose>,
    pub(super) base: Option<ExactPose>,
    pub(super) points: Vec<[Poly; 3]>,
}

/// One row of the DH table as the file writes it: the joint variable is not added yet.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactRow {
    /// `a` (standard) or `a(i-1)` (modified).
    pub a: Poly,
    /// `α`.
    pub alpha: Angle,
    /// `d`.
    pub d: Poly,
    /// `θ`.
    pub theta: Angle,
}

/// A joint value of a configuration: an angle (revolute) or a length (prismatic).
#[derive(Clone, Debug, PartialEq)]
pub enum JointValue {
    /// A revolute joint's angle.
    Angle(Angle),
    /// A prismatic joint's stroke.
    Length(Poly),
}

/// A fixed pose, as the file writes it.
#[derive(Clone, Debug, PartialEq)]
pub enum ExactPose {
    /// `matrix`: the upper 3×4 part.
    Matrix(Box<[[Poly; 4]; 3]>),
    /// `xyz` and `rpy` (roll about x, then pitch about y, then yaw about z, in the fixed axes).
    XyzRpy {
        /// The origin.
        xyz: Box<[Poly; 3]>,
        /// Roll, pitch and yaw.
        rpy: Box<[Angle; 3]>,
    },
}

/// A link's inertial data, exact.
#[derive(Clone, Debug, PartialEq)]
pub struct ExactBody {
    /// The mass.
    pub mass: Poly,
    /// The centre of mass in the link frame.
    pub com: [Poly; 3],
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` about the centre of mass.
    pub inertia: [Poly; 6],
    /// The reflected rotor inertia (zero when the file has none).
    pub motor_inertia: Poly,
    /// Viscous and Coulomb friction (zero when the file has none).
    pub friction: [Poly; 2],
}

impl Exact {
    pub(super) fn new() -> Self {
        Self {
            ctx: Ctx::new(),
            rows: Vec::new(),
            bodies: Vec::new(),
            gravity: std::array::from_fn(|_| Poly::zero()),
            configurations: Vec::new(),
            frames: Vec::new(),
            base: None,
            points: Vec::new(),
        }
    }

    /// The context of the lengths' atoms (the parameters): a derivation starts from a clone.
    pub fn ctx(&self) -> &Ctx {
        &self.ctx
    }

    pub(super) fn ctx_mut(&mut self) -> &mut Ctx {
        &mut self.ctx
    }

    /// The DH table, one row a joint.
    pub fn rows(&self) -> &[ExactRow] {
        &self.rows
    }

    /// Each joint's inertial data (`None`: the link has no mass).
    pub fn bodies(&self) -> &[Option<ExactBody>] {
        &self.bodies
    }

    /// The acceleration of gravity in frame 0.
    pub fn gravity(&self) -> &[Poly; 3] {
        &self.gravity
    }

    /// The joint values of each configuration, in the robot's order.
    pub fn configurations(&self) -> &[Vec<JointValue>] {
        &self.configurations
    }

    /// The pose of each fixed frame in its parent, in the robot's order (the tool last).
    pub fn frames(&self) -> &[ExactPose] {
        &self.frames
    }

    /// The pose of frame 0 in the world.
    pub fn base(&self) -> Option<&ExactPose> {
        self.base.as_ref()
    }

    /// Each point's position in its frame.
    pub fn points(&self) -> &[[Poly; 3]] {
        &self.points
    }
}
