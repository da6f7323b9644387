//! The numeric oracle: a plain product of nalgebra DH matrices, in both conventions.
//!
//! It reads the robot's expressions numerically and multiplies 4×4 matrices, sharing no code
//! with the symbolic engine, so that every test of the engine and of the generated code can be
//! checked against it.

use crate::diag::Diagnostics;
use crate::robot::{Convention, JointKind, Robot};
use nalgebra::Matrix4;

/// The DH matrix of one row: `Rx(α) Tx(a) Rz(θ) Tz(d)` (modified) or `Rz(θ) Tz(d) Tx(a) Rx(α)`
/// (standard), built as a product of the four elementary matrices.
pub fn dh_matrix(convention: Convention, a: f64, alpha: f64, d: f64, theta: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    #[rustfmt::skip]
    let rz = Matrix4::new(
        ct, -st, 0.0, 0.0,
        st, ct, 0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    #[rustfmt::skip]
    let rx = Matrix4::new(
        1.0, 0.0, 0.0, 0.0,
        0.0, ca, -sa, 0.0,
        0.0, sa, ca, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    let tz = Matrix4::new_translation(&nalgebra::Vector3::new(0.0, 0.0, d));
    let tx = Matrix4::new_translation(&nalgebra::Vector3::new(a, 0.0, 0.0));
    match convention {
        Convention::Modified => rx * tx * rz * tz,
        Convention::Standard => rz * tz * tx * rx,
    }
}

/// One row of the table, with its constants evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Row {
    kind: JointKind,
    a: f64,
    alpha: f64,
    d: f64,
    theta: f64,
}

/// A robot's DH table with numeric values, ready to multiply.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    convention: Convention,
    rows: Vec<Row>,
}

impl Chain {
    /// Evaluates the table of `robot` with these parameter values (in the file's order).
    ///
    /// # Errors
    /// When `params` does not hold one value per parameter, or a cell is not finite.
    pub fn new(robot: &Robot, params: &[f64]) -> Result<Chain, Diagnostics> {
        let fail = |d| Diagnostics {
            path: robot.path.clone(),
            source: robot.source.clone(),
            items: vec![d],
        };
        if params.len() != robot.params.len() {
            return Err(fail(crate::diag::Diagnostic::unlocated(format!(
                "expected {} parameter values, found {}",
                robot.params.len(),
                params.len()
            ))));
        }
        let scope = robot.scope();
        let rows = robot
            .joints
            .iter()
            .map(|j| {
                Ok(Row {
                    kind: j.kind,
                    a: scope.value(&j.a, params)?,
                    alpha: scope.value(&j.alpha, params)?,
                    d: scope.value(&j.d, params)?,
                    theta: scope.value(&j.theta, params)?,
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(fail)?;
        Ok(Chain {
            convention: robot.convention,
            rows,
        })
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.rows.len()
    }

    /// The matrix of row `i` at joint value `q`.
    fn link(&self, i: usize, q: f64) -> Matrix4<f64> {
        let r = &self.rows[i];
        match r.kind {
            JointKind::Revolute => dh_matrix(self.convention, r.a, r.alpha, r.d, r.theta + q),
            JointKind::Prismatic => dh_matrix(self.convention, r.a, r.alpha, r.d + q, r.theta),
        }
    }

    /// `T0n` at `q`.
    ///
    /// # Panics
    /// When `q` does not hold one value per joint.
    pub fn fk(&self, q: &[f64]) -> Matrix4<f64> {
        assert_eq!(q.len(), self.dof(), "one joint value per joint");
        (0..self.dof()).fold(Matrix4::identity(), |acc, i| acc * self.link(i, q[i]))
    }

    /// `T01, T02, ..., T0n` at `q`.
    ///
    /// # Panics
    /// When `q` does not hold one value per joint.
    pub fn fk_all(&self, q: &[f64]) -> Vec<Matrix4<f64>> {
        assert_eq!(q.len(), self.dof(), "one joint value per joint");
        let mut acc = Matrix4::identity();
        (0..self.dof())
            .map(|i| {
                acc *= self.link(i, q[i]);
                acc
            })
            .collect()
    }

    /// A length scale of the arm (1 + the sum of |a| and |d|), for relative tolerances.
    pub fn scale(&self) -> f64 {
        1.0 + self.rows.iter().map(|r| r.a.abs() + r.d.abs()).sum::<f64>()
    }
}
