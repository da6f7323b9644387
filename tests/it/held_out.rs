//! The held-out check of the dynamics: τ(q, q̇, q̈), g(q) and M(q) of every robot with inertial
//! data, by dhgen's numeric oracle and by its symbolic model, against Pinocchio (an independent
//! library: its own RNEA and CRBA, from PyPI), at deterministic random states; and the
//! derivatives of τ (the symbolic model's, those the generated `inverse_dynamics_derivatives`
//! computes) against Pinocchio's `computeRNEADerivatives`, and those of the forward dynamics
//! (`−M⁻¹ ∂τ/∂x` and `M⁻¹`, as the generated `forward_dynamics_derivatives` forms them) against
//! its `computeABADerivatives`.
//!
//! `tests/held_out/pinocchio_dynamics.py` builds Pinocchio's models: from the DH table at
//! numbers for a robot file (written there, not by dhgen), and by Pinocchio's own URDF reader for
//! a URDF, which dhgen reads on its side and turns into a DH table with the inertial data moved
//! into its link frames. The Python is `DHGEN_PYTHON` (default `python3`). Where it has no
//! Pinocchio the test says so and passes, unless `DHGEN_HELD_OUT=require` (as CI sets it, after
//! installing Pinocchio).

use dhgen::Robot;
use dhgen::dynamics::Dynamics;
use dhgen::robot::{Convention, JointKind};
use dhgen::urdf::UrdfOptions;
use dhgen_tests::{root, state};
use serde_json::{Value, json};
use std::io::Write;
use std::process::{Command, Stdio};

/// A robot to check: dhgen's reading of it, and what the script needs to build Pinocchio's.
struct Case {
    label: String,
    robot: Robot,
    request: Value,
    /// The relative tolerance: 1e-9, more where dhgen snapped the URDF's rounded angles.
    tol: f64,
}

/// Every robot file of `robots/` and `tests/robots_extra/` with inertial data.
fn robot_files() -> Vec<Case> {
    let mut paths: Vec<_> = ["robots", "tests/robots_extra"]
        .iter()
        .flat_map(|dir| std::fs::read_dir(root().join(dir)).unwrap().map(|e| e.unwrap().path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .filter_map(|path| {
            let robot = Robot::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            if robot.joints.iter().all(|j| j.inertial.is_none()) {
                return None;
            }
            let scope = robot.scope();
            let params = robot.defaults();
            let v = |f| scope.value(f, &params).unwrap();
            let joints: Vec<Value> = robot
                .joints
                .iter()
                .map(|j| {
                    let (mass, com, inertia, motor, friction) = match &j.inertial {
                        Some(b) => (
                            v(&b.mass),
                            b.com.iter().map(v).collect(),
                            b.inertia.iter().map(v).collect(),
                            b.motor_inertia.as_ref().map_or(0.0, v),
                            b.friction.as_ref().map_or((0.0, 0.0), |f| (v(&f.viscous), v(&f.coulomb))),
                        ),
                        None => (0.0, vec![0.0; 3], vec![0.0; 6], 0.0, (0.0, 0.0)),
                    };
                    json!({
                        "type": j.kind.name(), "a": v(&j.a), "alpha": v(&j.alpha), "d": v(&j.d),
                        "theta": v(&j.theta), "mass": mass, "com": com, "inertia": inertia,
                        "motor": motor, "viscous": friction.0, "coulomb": friction.1,
                    })
                })
                .collect();
            let convention = match robot.convention {
                Convention::Standard => "standard",
                Convention::Modified => "modified",
            };
            let gravity: Vec<f64> = robot.gravity.iter().map(v).collect();
            let request = json!({"kind": "dh", "convention": convention, "gravity": gravity, "joints": joints});
            Some(Case { label: path.display().to_string(), robot, request, tol: 1e-9 })
        })
        .collect()
}

/// The URDF fixtures with inertial data, read by dhgen in both conventions, snapped (as a user
/// gets them) and not.
fn urdfs() -> Vec<Case> {
    let mut cases = Vec::new();
    for (file, tip) in [("tests/urdf/ur5_inertial.urdf", "tool0"), ("tests/urdf/tree.urdf", "left_finger")] {
        let path = root().join(file);
        for convention in [Convention::Modified, Convention::Standard] {
            for snap in [None, Some(0.0)] {
                let mut options = UrdfOptions::new().with_tip(tip).with_convention(convention);
                if let Some(s) = snap {
                    options = options.with_snap(s);
                }
                let robot = Robot::open(&path, &options).unwrap_or_else(|e| panic!("{e}"));
                let urdf = robot.urdf.as_ref().unwrap();
                let deviation: f64 = urdf.snaps.iter().map(|s| s.deviation.abs()).sum();
                let joints: Vec<&String> =
                    urdf.joints.iter().filter(|(_, kind)| kind.moves()).map(|(name, _)| name).collect();
                let request = json!({"kind": "urdf", "path": path, "joints": joints});
                let label = format!("{file} ({}, snap {snap:?})", convention.name());
                cases.push(Case { label, robot, request, tol: 1e-9 + 20.0 * deviation });
            }
        }
    }
    cases
}

/// A deterministic sequence of numbers in [-1, 1) (SplitMix64).
struct Numbers(u64);

impl Numbers {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// `count` states `(q, q̇, q̈)`: revolute joints within ±3 rad, prismatic ones within ±0.05 m.
fn states(robot: &Robot, numbers: &mut Numbers, count: usize) -> Vec<[Vec<f64>; 3]> {
    (0..count)
        .map(|_| {
            let q = robot
                .joints
                .iter()
                .map(|j| numbers.next() * if j.kind == JointKind::Revolute { 3.0 } else { 0.05 })
                .collect();
            let mut other = || (0..robot.dof()).map(|_| 2.0 * numbers.next()).collect::<Vec<_>>();
            [q, other(), other()]
        })
        .collect()
}

/// Runs the script on the request; `None` when this Python has no Pinocchio.
fn pinocchio(request: &Value) -> Option<Value> {
    let python = std::env::var("DHGEN_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = root().join("tests/held_out/pinocchio_dynamics.py");
    let required = std::env::var("DHGEN_HELD_OUT").is_ok_and(|v| v == "require");
    let probe = Command::new(&python).args(["-c", "import pinocchio"]).output();
    if !probe.as_ref().is_ok_and(|o| o.status.success()) {
        let why = probe.map_or_else(|e| e.to_string(), |o| String::from_utf8_lossy(&o.stderr).into_owned());
        assert!(!required, "DHGEN_HELD_OUT=require, but `{python}` has no Pinocchio: {why}");
        eprintln!("held-out check skipped: `{python}` has no Pinocchio ({}); set DHGEN_PYTHON", why.trim());
        return None;
    }
    let mut child = Command::new(&python)
        .arg(&script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the Python runs");
    child.stdin.take().unwrap().write_all(request.to_string().as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "the script failed: {}", String::from_utf8_lossy(&out.stderr));
    Some(serde_json::from_slice(&out.stdout).expect("the script's answer is JSON"))
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn the_dynamics_agree_with_pinocchio() {
    let cases: Vec<Case> = robot_files().into_iter().chain(urdfs()).collect();
    assert!(cases.len() >= 10, "{} robots with inertial data", cases.len());
    let mut seed = Numbers(18);
    let all_states: Vec<_> = cases.iter().map(|c| states(&c.robot, &mut seed, 25)).collect();
    let robots: Vec<Value> = cases
        .iter()
        .zip(&all_states)
        .map(|(c, states)| {
            let mut r = c.request.clone();
            r["states"] = states.iter().map(|[q, qd, qdd]| json!({"q": q, "qd": qd, "qdd": qdd})).collect();
            r
        })
        .collect();
    let Some(answer) = pinocchio(&json!({ "robots": robots })) else { return };
    eprintln!("Pinocchio {}", answer["pinocchio"]);
    // The states whose forward dynamics' derivatives were compared (every joint on the chain).
    let mut forward = 0;
    for ((case, states), theirs) in cases.iter().zip(&all_states).zip(answer["robots"].as_array().unwrap()) {
        let robot = &case.robot;
        let params = robot.defaults();
        let oracle = Dynamics::new(robot, &params).unwrap();
        let model = dhgen::Model::derive(robot).unwrap();
        let dm = model.dynamics().expect("inertial data");
        let ctx = &model.kinematics().ctx;
        let n = robot.dof();
        for ([q, qd, qdd], theirs) in states.iter().zip(theirs.as_array().unwrap()) {
            let env = state(q, qd, qdd, &params, &[]);
            let tau = numbers(&theirs["tau"]);
            let g = numbers(&theirs["gravity"]);
            let m: Vec<Vec<f64>> = theirs["mass_matrix"].as_array().unwrap().iter().map(numbers).collect();
            let size = |v: &[f64]| v.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            let check = |what: &str, ours: f64, theirs: f64, size: f64| {
                assert!(
                    (ours - theirs).abs() <= case.tol * size,
                    "{}: {what} = {ours} by dhgen, {theirs} by Pinocchio, at q = {q:?}, qd = {qd:?}, qdd = {qdd:?}",
                    case.label
                );
            };
            // The derivatives, relative to the largest entry of Pinocchio's matrix.
            let [dq, dqd, _] = dm.derivatives_at(ctx, q, qd, qdd, &params);
            let matrix = |v: &Value| -> Vec<Vec<f64>> { v.as_array().unwrap().iter().map(numbers).collect() };
            let compare = |what: &str, ours: &[Vec<f64>], theirs: &[Vec<f64>]| {
                let scale = theirs.iter().map(|row| size(row)).fold(1.0, f64::max);
                for i in 0..n {
                    for j in 0..n {
                        check(&format!("{what}[{}][{}]", i + 1, j + 1), ours[i][j], theirs[i][j], scale);
                    }
                }
            };
            compare("∂τ/∂q (symbolic)", &dq, &matrix(&theirs["d_tau_dq"]));
            compare("∂τ/∂q̇ (symbolic)", &dqd, &matrix(&theirs["d_tau_dqd"]));
            if !theirs["d_qdd_dq"].is_null() {
                let minv = nalgebra::DMatrix::from_fn(n, n, |i, j| oracle.mass_matrix(q)[i][j])
                    .try_inverse()
                    .expect("M is invertible");
                let times = |d: &[Vec<f64>]| -> Vec<Vec<f64>> {
                    (0..n)
                        .map(|i| (0..n).map(|j| -(0..n).map(|k| minv[(i, k)] * d[k][j]).sum::<f64>()).collect())
                        .collect()
                };
                let minv_rows: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| minv[(i, j)]).collect()).collect();
                compare("∂q̈/∂q (symbolic)", &times(&dq), &matrix(&theirs["d_qdd_dq"]));
                compare("∂q̈/∂q̇ (symbolic)", &times(&dqd), &matrix(&theirs["d_qdd_dqd"]));
                compare("∂q̈/∂τ (oracle)", &minv_rows, &matrix(&theirs["d_qdd_dtau"]));
                forward += 1;
            }
            let oracle_tau = oracle.inverse_dynamics(q, qd, qdd);
            let oracle_g = oracle.gravity_torques(q);
            let oracle_m = oracle.mass_matrix(q);
            let m_size = m.iter().map(|row| size(row)).fold(1.0, f64::max);
            for i in 0..n {
                check(&format!("τ{} (oracle)", i + 1), oracle_tau[i], tau[i], size(&tau));
                check(&format!("τ{} (symbolic)", i + 1), ctx.eval(&dm.tau[i], &env), tau[i], size(&tau));
                check(&format!("g{} (oracle)", i + 1), oracle_g[i], g[i], size(&g));
                check(&format!("g{} (symbolic)", i + 1), ctx.eval(&dm.gravity[i], &env), g[i], size(&g));
                for j in 0..n {
                    check(&format!("M{}{} (oracle)", i + 1, j + 1), oracle_m[i][j], m[i][j], m_size);
                    check(&format!("M{}{} (symbolic)", i + 1, j + 1), ctx.eval(&dm.mass[i][j], &env), m[i][j], m_size);
                }
            }
        }
    }
    assert!(forward >= 25 * 8, "the forward dynamics' derivatives compared at {forward} states");
}
