//! The robot model: what a robot file says, validated.
//!
//! [`Robot::from_toml`] reads the TOML file format (documented in the README) and reports every
//! error of a file at once, each located at its place in the file.

mod formula;
mod load;
mod lower;

pub use formula::{Formula, FormulaKind, Op};
pub use lower::Scope;

use std::ops::Range;

/// The Denavit-Hartenberg convention of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Khalil-Kleinfinger / Craig (proximal): `T(i-1,i) = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(r_i)`,
    /// where row `i` of the table carries `a_{i-1}` and `α_{i-1}` (the seed's `dhmatrix`).
    Modified,
    /// Standard (distal): `A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`.
    Standard,
}

impl Convention {
    /// The name used in robot files.
    pub fn name(self) -> &'static str {
        match self {
            Convention::Modified => "modified",
            Convention::Standard => "standard",
        }
    }
}

/// The type of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// σ = 0: the joint variable is added to θ.
    Revolute,
    /// σ = 1: the joint variable is added to d (r).
    Prismatic,
}

impl JointKind {
    /// σ, as in the seed's table.
    pub fn sigma(self) -> u8 {
        match self {
            JointKind::Revolute => 0,
            JointKind::Prismatic => 1,
        }
    }

    /// The name used in robot files.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// A symbolic parameter, with its default value.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Its name: an identifier, used as is in expressions and in generated code.
    pub name: String,
    /// Its default value.
    pub default: f64,
    /// Where it is defined.
    pub span: Range<usize>,
}

/// One row of the DH table.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The name of its variable (`q1` by default).
    pub name: String,
    /// `a` (`a_{i-1}` in the modified convention).
    pub a: Formula,
    /// `α` (`α_{i-1}` in the modified convention).
    pub alpha: Formula,
    /// `d`, the seed's `r`: the constant part for a prismatic joint.
    pub d: Formula,
    /// `θ`: the constant part (offset) for a revolute joint.
    pub theta: Formula,
    /// Joint limits `[lo, hi]`, when given.
    pub limits: Option<[f64; 2]>,
    /// The `[[joints]]` table.
    pub span: Range<usize>,
}

/// A named joint vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// Its name.
    pub name: String,
    /// One value a joint, exact.
    pub values: Vec<Formula>,
    /// Where it is defined.
    pub span: Range<usize>,
}

/// A validated robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The Rust module name: lower snake case, not a keyword.
    pub name: String,
    /// A human title.
    pub title: String,
    /// The DH convention.
    pub convention: Convention,
    /// The symbolic parameters, in file order.
    pub params: Vec<Param>,
    /// The joints, base to tip.
    pub joints: Vec<Joint>,
    /// The named configurations, in file order.
    pub configurations: Vec<Configuration>,
    /// The file's path as given, for messages and `@generated` headers.
    pub path: String,
    /// The file's text.
    pub source: String,
}

impl Robot {
    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The default parameter values, in order.
    pub fn defaults(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.default).collect()
    }

    /// The index of the parameter `name`.
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// The configuration `name`.
    pub fn configuration(&self, name: &str) -> Option<&Configuration> {
        self.configurations.iter().find(|c| c.name == name)
    }

    /// The scope in which the robot's expressions are read.
    pub fn scope(&self) -> Scope<'_> {
        Scope::new(&self.params, &self.joints)
    }
}
