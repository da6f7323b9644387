//! Shared helpers of the integration tests: the robots of `robots/`, loaded and derived, and
//! comparisons against the numeric oracle.

use dhgen::numeric::Chain;
use dhgen::robot::JointKind;
use dhgen::{Kinematics, Robot};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

include!("chains.rs");

/// The generated modules of the random chains ([`CHAINS`]), by the build script, with their
/// index (`chains::ROBOTS`).
pub mod generated {
    include!(concat!(env!("OUT_DIR"), "/chains_mod.rs"));
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ is in the workspace").to_path_buf()
}

/// Every robot file of `robots/`, sorted by path.
pub fn robot_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("robots"))
        .expect("robots/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "robots/ holds robot files");
    files
}

/// Loads and derives a robot file, panicking with the rendered errors if it is invalid.
pub fn derive(path: &Path) -> Kinematics {
    let robot = Robot::from_file(path).unwrap_or_else(|e| panic!("{e}"));
    Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}"))
}

/// The largest absolute difference between two 4×4 matrices.
pub fn max_diff(a: &[[f64; 4]; 4], b: &nalgebra::Matrix4<f64>) -> f64 {
    let mut m: f64 = 0.0;
    for i in 0..4 {
        for j in 0..4 {
            m = m.max((a[i][j] - b[(i, j)]).abs());
        }
    }
    m
}

/// The oracle for `robot` with these parameter values.
pub fn oracle(robot: &Robot, params: &[f64]) -> Chain {
    Chain::new(robot, params).unwrap_or_else(|e| panic!("{e}"))
}

/// The total stroke of the prismatic joints at `q`: added to the arm's size, it scales the
/// position tolerances.
pub fn stroke(robot: &Robot, q: &[f64]) -> f64 {
    robot.joints.iter().zip(q).filter(|(j, _)| j.kind == JointKind::Prismatic).map(|(_, x)| x.abs()).sum()
}

/// Random joint vectors (revolute: several turns; prismatic: ±1.5) and parameter values (each
/// within ±50% of its default, or ±1 when the default is 0), for the property tests.
pub fn inputs(robot: &Robot) -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> + use<> {
    let q: Vec<BoxedStrategy<f64>> = robot
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => (-7.0..7.0f64).boxed(),
            JointKind::Prismatic => (-1.5..1.5f64).boxed(),
        })
        .collect();
    let p: Vec<BoxedStrategy<f64>> = robot
        .params
        .iter()
        .map(|p| {
            let d = p.default;
            let (lo, hi) = (0.5 * d, 1.5 * d);
            if d == 0.0 { (-1.0..1.0f64).boxed() } else { (lo.min(hi)..lo.max(hi)).boxed() }
        })
        .collect();
    (q, p)
}
