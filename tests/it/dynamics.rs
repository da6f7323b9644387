//! The numeric inverse dynamics (`dhgen::dynamics`, the oracle of the dynamic model) against
//! what it must equal and is computed otherwise: the gradient of the potential energy (finite
//! differences), the kinetic energy from finite differences of the link poses, a pendulum's
//! closed form, and a symmetric mass matrix.

// Index loops read as the sums they compute.
#![allow(clippy::needless_range_loop)]

use dhgen::Robot;
use dhgen::dynamics::Dynamics;
use dhgen::robot::{FrameRef, JointKind};
use dhgen::urdf::UrdfOptions;
use dhgen_tests::{root, sign, state};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRng, TestRunner};

fn robots() -> Vec<Robot> {
    let tree = root().join("tests/urdf/tree.urdf");
    vec![
        Robot::from_file(root().join("tests/robots_extra/inertial_arm.toml")).unwrap(),
        Robot::open(&tree, &UrdfOptions::new().with_tip("left_finger")).unwrap(),
        Robot::open(
            &tree,
            &UrdfOptions::new().with_tip("left_finger").with_convention(dhgen::robot::Convention::Standard),
        )
        .unwrap(),
    ]
}

/// [`robots`], and bodies whose products of inertia are large and distinct (so that a product
/// put in another's place changes the energy): the Panda's own, and a random arm's
/// ([`products_arm`]). The kinetic energy and Lagrange's equations are checked on them.
fn robots_with_products() -> Vec<Robot> {
    let mut out = robots();
    out.push(Robot::from_file(root().join("robots/panda.toml")).unwrap());
    out.push(products_arm(0x1a9_0e55));
    out
}

/// A random arm of four joints (the third prismatic), each body's inertia about its centre
/// `R diag(I₁, I₂, I₃) Rᵀ` for a random rotation `R` and principal moments that make a body:
/// products of inertia of the size of the moments, each a different one.
fn products_arm(seed: u64) -> Robot {
    use std::fmt::Write;
    let mut rng = dhgen_tests::families::Rng(seed);
    let mut text = String::from("name = \"products\"\nconvention = \"modified\"\ngravity = [0.5, -1.0, -9.81]\n");
    for k in 0..4 {
        let mut u = || 2.0 * rng.uniform() - 1.0;
        let (a, alpha, d) = (0.3 * u(), 1.5 * u(), 0.2 * u());
        let com = [0.2 * u(), 0.2 * u(), 0.2 * u()];
        let mass = 1.5 + u();
        // Principal moments of a body (each at most the sum of the other two), far apart.
        let principal = Vector3::new(0.035 + 0.005 * u(), 0.085 + 0.005 * u(), 0.105 + 0.005 * u());
        // A random rotation, drawn again until the products are large (above 0.005, of 0.035 at
        // most) and far apart.
        let i = loop {
            let axis = Vector3::new(u(), u(), u() + 0.1);
            let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 2.0 + u()).into_inner();
            let i = r * Matrix3::from_diagonal(&principal) * r.transpose();
            let p = [i[(0, 1)], i[(0, 2)], i[(1, 2)]];
            if p.iter().all(|x| x.abs() > 0.005) && (p[0] - p[1]).abs() > 0.005 && (p[0] - p[2]).abs() > 0.002 {
                break i;
            }
        };
        let kind = if k == 2 { "prismatic" } else { "revolute" };
        write!(
            text,
            "\n[[joints]]\ntype = \"{kind}\"\na = {a:?}\nalpha = {alpha:?}\nd = {d:?}\nmass = {mass:?}\n\
             com = [{:?}, {:?}, {:?}]\ninertia = [{:?}, {:?}, {:?}, {:?}, {:?}, {:?}]\n",
            com[0],
            com[1],
            com[2],
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 2)],
        )
        .expect("a String takes text");
    }
    let robot = Robot::from_toml(&text, "products.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
    for j in &robot.joints {
        let b = j.inertial.as_ref().expect("inertial data");
        let p: Vec<f64> = b.inertia[3..].iter().map(|f| robot.scope().value(f, &[]).unwrap()).collect();
        let m: f64 = b.inertia[..3].iter().map(|f| robot.scope().value(f, &[]).unwrap()).fold(0.0, f64::max);
        assert!(p.iter().all(|x| x.abs() > 0.04 * m) && (p[0] - p[1]).abs() > 0.04 * m, "large, distinct: {p:?}");
    }
    robot
}

/// A body placed in frame 0: its mass, centre of mass, rotation and inertia about the centre
/// (in its link frame's axes).
type Placed = (f64, Vector3<f64>, Matrix3<f64>, Matrix3<f64>);

/// Each link's body in frame 0, at `q`.
fn bodies(robot: &Robot, d: &Dynamics, q: &[f64]) -> Vec<Placed> {
    let scope = robot.scope();
    let v = |f| scope.value(f, &robot.defaults()).unwrap();
    robot
        .joints
        .iter()
        .enumerate()
        .filter_map(|(i, j)| {
            let b = j.inertial.as_ref()?;
            let t = d.chain().frame(q, &FrameRef::Link(i + 1)).unwrap();
            let r = t.fixed_view::<3, 3>(0, 0).into_owned();
            let c =
                t.fixed_view::<3, 1>(0, 3).into_owned() + r * Vector3::new(v(&b.com[0]), v(&b.com[1]), v(&b.com[2]));
            let k: Vec<f64> = b.inertia.iter().map(v).collect();
            let ic = Matrix3::new(k[0], k[3], k[4], k[3], k[1], k[5], k[4], k[5], k[2]);
            Some((v(&b.mass), c, r, ic))
        })
        .collect()
}

fn states(robot: &Robot) -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> + use<> {
    let n = robot.dof();
    let q: Vec<BoxedStrategy<f64>> = robot
        .joints
        .iter()
        .map(|j| if j.kind == JointKind::Revolute { (-3.0..3.0f64).boxed() } else { (-0.05..0.05f64).boxed() })
        .collect();
    (q, proptest::collection::vec(-2.0..2.0f64, n))
}

fn runner() -> TestRunner {
    let config = Config { cases: 40, failure_persistence: None, ..Config::default() };
    TestRunner::new_with_rng(config.clone(), TestRng::deterministic_rng(config.rng_algorithm))
}

#[test]
fn gravity_torques_are_the_gradient_of_the_potential_energy() {
    for robot in robots() {
        let d = Dynamics::new(&robot, &robot.defaults()).unwrap();
        let g = {
            let s = robot.scope();
            let v = |f| s.value(f, &robot.defaults()).unwrap();
            Vector3::new(v(&robot.gravity[0]), v(&robot.gravity[1]), v(&robot.gravity[2]))
        };
        let potential = |q: &[f64]| -> f64 { bodies(&robot, &d, q).iter().map(|(m, c, _, _)| -m * g.dot(c)).sum() };
        runner()
            .run(&states(&robot), |(q, _)| {
                let tau = d.gravity_torques(&q);
                for k in 0..q.len() {
                    let h = 1e-6;
                    let (mut a, mut b) = (q.clone(), q.clone());
                    a[k] += h;
                    b[k] -= h;
                    let grad = (potential(&a) - potential(&b)) / (2.0 * h);
                    prop_assert!(
                        (tau[k] - grad).abs() <= 1e-6 * (1.0 + grad.abs()),
                        "{}: τ{} = {} vs {grad}",
                        robot.name,
                        k + 1,
                        tau[k]
                    );
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// On [`robots_with_products`]: a product of inertia in another's place (in the oracle, and
/// in the symbolic model that `the_symbolic_model_equals_the_numeric_oracle` ties to it) gives
/// another energy.
#[test]
fn the_mass_matrix_is_symmetric_and_gives_the_kinetic_energy() {
    for robot in robots_with_products() {
        let d = Dynamics::new(&robot, &robot.defaults()).unwrap();
        runner()
            .run(&states(&robot), |(q, qd)| {
                let m = d.mass_matrix(&q);
                let n = q.len();
                for i in 0..n {
                    for j in 0..n {
                        prop_assert!(
                            (m[i][j] - m[j][i]).abs() <= 1e-12 * (1.0 + m[i][j].abs()),
                            "{}: M not symmetric",
                            robot.name
                        );
                    }
                }
                let quad: f64 = (0..n).map(|i| (0..n).map(|j| qd[i] * m[i][j] * qd[j]).sum::<f64>()).sum();
                // The kinetic energy from the motion of the bodies along q + t q̇.
                let h = 1e-6;
                let at = |t: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + t * b).collect() };
                let (plus, minus) = (bodies(&robot, &d, &at(h)), bodies(&robot, &d, &at(-h)));
                let now = bodies(&robot, &d, &q);
                let mut kinetic = 0.0;
                for ((p, mi), (mass, _, r, ic)) in plus.iter().zip(&minus).zip(&now) {
                    let vc = (p.1 - mi.1) / (2.0 * h);
                    let rdot = (p.2 - mi.2) / (2.0 * h);
                    let s = rdot * r.transpose();
                    let w = Vector3::new(s[(2, 1)] - s[(1, 2)], s[(0, 2)] - s[(2, 0)], s[(1, 0)] - s[(0, 1)]) / 2.0;
                    let i_world = r * ic * r.transpose();
                    kinetic += 0.5 * mass * vc.norm_squared() + 0.5 * w.dot(&(i_world * w));
                }
                let motors: f64 = robot
                    .joints
                    .iter()
                    .zip(&qd)
                    .filter_map(|(j, v)| j.inertial.as_ref()?.motor_inertia.as_ref().map(|f| (f, v)))
                    .map(|(f, v)| 0.5 * robot.scope().value(f, &robot.defaults()).unwrap() * v * v)
                    .sum();
                prop_assert!(
                    (0.5 * quad - kinetic - motors).abs() <= 1e-6 * (1.0 + kinetic),
                    "{}: ½q̇ᵀMq̇ = {} vs {}",
                    robot.name,
                    0.5 * quad,
                    kinetic + motors
                );
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// One revolute link (a pendulum about z, gravity along -y): τ = (Izz + m l²) q̈ + m g l cos q.
#[test]
fn a_pendulum_has_its_closed_form() {
    let text = r#"
name = "pendulum"
convention = "modified"
gravity = [0, -9.81, 0]
[[joints]]
type = "revolute"
mass = 2.0
com = [0.5, 0, 0]
inertia = [0.01, 0.02, 0.03, 0, 0, 0]
friction = { viscous = 0.1, coulomb = 0.2 }
motor_inertia = 0.004
"#;
    let robot = Robot::from_toml(text, "pendulum.toml").unwrap();
    let d = Dynamics::new(&robot, &[]).unwrap();
    for (q, qd, qdd) in [(0.3, 0.0, 0.0), (-1.2, 0.7, 2.5), (2.0, -1.0, -0.3)] {
        let tau = d.inverse_dynamics(&[q], &[qd], &[qdd])[0];
        let want = (0.03 + 2.0 * 0.25 + 0.004) * qdd + 2.0 * 9.81 * 0.5 * f64::cos(q) + 0.1 * qd + 0.2 * sign(qd);
        assert!((tau - want).abs() < 1e-12, "q = {q}: {tau} vs {want}");
    }
}

/// The whole τ(q, q̇, q̈) against Lagrange's equations on the mass matrix (itself checked against
/// the kinetic energy above): τᵢ = (M q̈)ᵢ + Σⱼₖ ∂Mᵢⱼ/∂qₖ q̇ⱼ q̇ₖ − ½ Σⱼₖ ∂Mⱼₖ/∂qᵢ q̇ⱼ q̇ₖ + gᵢ
/// + friction, the derivatives by central differences. On [`robots_with_products`].
#[test]
fn inverse_dynamics_follows_lagranges_equations() {
    for robot in robots_with_products() {
        let d = Dynamics::new(&robot, &robot.defaults()).unwrap();
        let n = robot.dof();
        let s = robot.scope();
        let friction: Vec<(f64, f64)> = robot
            .joints
            .iter()
            .map(|j| match j.inertial.as_ref().and_then(|b| b.friction.as_ref()) {
                Some(f) => {
                    (s.value(&f.viscous, &robot.defaults()).unwrap(), s.value(&f.coulomb, &robot.defaults()).unwrap())
                }
                None => (0.0, 0.0),
            })
            .collect();
        let strategy = (states(&robot), proptest::collection::vec(-2.0..2.0f64, n));
        runner()
            .run(&strategy, |((q, qd), qdd)| {
                let tau = d.inverse_dynamics(&q, &qd, &qdd);
                let m = d.mass_matrix(&q);
                let g = d.gravity_torques(&q);
                let h = 1e-6;
                let dm: Vec<Vec<Vec<f64>>> = (0..n)
                    .map(|k| {
                        let (mut a, mut b) = (q.clone(), q.clone());
                        a[k] += h;
                        b[k] -= h;
                        let (ma, mb) = (d.mass_matrix(&a), d.mass_matrix(&b));
                        (0..n).map(|i| (0..n).map(|j| (ma[i][j] - mb[i][j]) / (2.0 * h)).collect()).collect()
                    })
                    .collect();
                for i in 0..n {
                    let mut want = g[i];
                    for j in 0..n {
                        want += m[i][j] * qdd[j];
                        for k in 0..n {
                            want += dm[k][i][j] * qd[j] * qd[k] - 0.5 * dm[i][j][k] * qd[j] * qd[k];
                        }
                    }
                    let (viscous, coulomb) = friction[i];
                    want += viscous * qd[i] + coulomb * sign(qd[i]);
                    prop_assert!(
                        (tau[i] - want).abs() <= 1e-5 * (1.0 + want.abs()),
                        "{}: τ{} = {} vs {want}",
                        robot.name,
                        i + 1,
                        tau[i]
                    );
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The symbolic model (`Model::dynamics`, the customized Newton–Euler) evaluated at random
/// states equals the numeric oracle: τ, g, c and M.
#[test]
fn the_symbolic_model_equals_the_numeric_oracle() {
    for robot in robots() {
        let model = dhgen::Model::derive(&robot).unwrap();
        let dm = model.dynamics().expect("inertial data");
        let ctx = &model.kinematics().ctx;
        let d = Dynamics::new(&robot, &robot.defaults()).unwrap();
        let n = robot.dof();
        let params = robot.defaults();
        let strategy = (states(&robot), proptest::collection::vec(-2.0..2.0f64, n));
        runner()
            .run(&strategy, |((q, qd), qdd)| {
                let env = state(&q, &qd, &qdd, &params, &[]);
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
                let tau = d.inverse_dynamics(&q, &qd, &qdd);
                let g = d.gravity_torques(&q);
                let zero = vec![0.0; n];
                let c: Vec<f64> = d.inverse_dynamics(&q, &qd, &zero).iter().zip(&g).map(|(t, g)| t - g).collect();
                let m = d.mass_matrix(&q);
                for i in 0..n {
                    let got = ctx.eval(&dm.tau[i], &env);
                    prop_assert!(close(got, tau[i]), "{}: τ{} = {got} vs {}", robot.name, i + 1, tau[i]);
                    let got = ctx.eval(&dm.gravity[i], &env);
                    prop_assert!(close(got, g[i]), "{}: g{} = {got} vs {}", robot.name, i + 1, g[i]);
                    let got = ctx.eval(&dm.coriolis[i], &env);
                    prop_assert!(close(got, c[i]), "{}: c{} = {got} vs {}", robot.name, i + 1, c[i]);
                    for j in 0..n {
                        let got = ctx.eval(&dm.mass[i][j], &env);
                        prop_assert!(close(got, m[i][j]), "{}: M{}{} = {got} vs {}", robot.name, i + 1, j + 1, m[i][j]);
                    }
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// A generated dynamics function over slices `(q, qd, qdd, p)`.
type Four = Box<dyn Fn(&[f64], &[f64], &[f64], &[f64]) -> Option<Vec<f64>>>;

/// The robot file or URDF a generated module comes from, by its name.
fn source(name: &str) -> Robot {
    match name {
        "arm" => Robot::from_file(root().join("tests/robots_extra/inertial_arm.toml")).unwrap(),
        "rx90" => Robot::from_file(root().join("tests/robots_extra/rx90.toml")).unwrap(),
        "two_arms" => {
            Robot::open(root().join("tests/urdf/tree.urdf"), &UrdfOptions::new().with_tip("left_finger")).unwrap()
        }
        _ => Robot::from_file(root().join(format!("robots/{name}.toml"))).unwrap(),
    }
}

/// The generated `inverse_dynamics_with`, `gravity_with`, `coriolis_with` and
/// `mass_matrix_with` of every robot with inertial data (those of `robots/`, checked in under
/// `generated/`, and the build script's `dynamics` set) against the numeric oracle, at random
/// states and parameters.
#[test]
fn generated_dynamics_equal_the_numeric_oracle() {
    // The two indexes' tables are distinct types with the same function pointers: each robot
    // as (name, τ, g, c, M), all four over (q, qd, qdd, p).
    macro_rules! four {
        ($table:expr) => {
            $table.iter().filter_map(|r| {
                let d = r.dynamics?;
                let f: [Four; 4] = [
                    Box::new(move |q, qd, qdd, p| (d.inverse_dynamics)(q, qd, qdd, p)),
                    Box::new(move |q, _, _, p| (d.gravity)(q, p)),
                    Box::new(move |q, qd, _, p| (d.coriolis)(q, qd, p)),
                    Box::new(move |q, _, _, p| (d.mass_matrix)(q, p)),
                ];
                Some((r.name, f))
            })
        };
    }
    let with: Vec<(&str, [Four; 4])> =
        four!(generated::ROBOTS).chain(four!(dhgen_tests::generated::dynamics::ROBOTS)).collect();
    let names: Vec<&str> = with.iter().map(|r| r.0).collect();
    assert_eq!(
        names,
        ["panda", "puma560", "rh5ah55", "ur5", "arm", "rx90", "two_arms"],
        "the robots with inertial data"
    );
    for (name, functions) in with {
        let robot = source(name);
        let n = robot.dof();
        let strategy = (
            dhgen_tests::inputs(&robot),
            proptest::collection::vec(-2.0..2.0f64, n),
            proptest::collection::vec(-2.0..2.0f64, n),
        );
        runner()
            .run(&strategy, |((q, params), qd, qdd)| {
                // Masses and lengths keep their sign.
                let params: Vec<f64> =
                    params.iter().zip(robot.defaults()).map(|(p, d)| if d > 0.0 { p.abs() } else { *p }).collect();
                let d = Dynamics::new(&robot, &params).unwrap();
                let zero = vec![0.0; n];
                let g = d.gravity_torques(&q);
                let c: Vec<f64> = d.inverse_dynamics(&q, &qd, &zero).iter().zip(&g).map(|(t, g)| t - g).collect();
                let m: Vec<f64> = d.mass_matrix(&q).concat();
                let want = [d.inverse_dynamics(&q, &qd, &qdd), g, c, m];
                for ((what, f), want) in ["τ", "g", "c", "M"].iter().zip(&functions).zip(want) {
                    let got = f(&q, &qd, &qdd, &params).unwrap();
                    let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                        prop_assert!((a - b).abs() <= 1e-10 * scale, "{name}: {what}[{k}] = {a} vs {b}");
                    }
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The generated `forward_dynamics_with` of every robot with inertial data (its unrolled
/// `L D Lᵀ` of `M`) against the oracle's articulated-body algorithm, itself checked against the
/// oracle's Newton–Euler (`τ(q, q̇, ABA(q, q̇, τ)) = τ`: two algorithms that share no step), at
/// random states, torques and parameters.
#[test]
fn generated_forward_dynamics_equal_the_articulated_body_algorithm() {
    type Forward = Box<dyn Fn(&[f64], &[f64], &[f64], &[f64]) -> Option<Vec<f64>>>;
    macro_rules! forward {
        ($table:expr) => {
            $table.iter().filter_map(|r| {
                let d = r.dynamics?;
                let f: Forward = Box::new(move |q, qd, tau, p| (d.forward_dynamics)(q, qd, tau, p));
                Some((r.name, f))
            })
        };
    }
    let all: Vec<(&str, Forward)> =
        forward!(generated::ROBOTS).chain(forward!(dhgen_tests::generated::dynamics::ROBOTS)).collect();
    assert_eq!(all.len(), 7, "the robots with inertial data");
    for (name, forward) in all {
        let robot = source(name);
        let n = robot.dof();
        let strategy = (
            dhgen_tests::inputs(&robot),
            proptest::collection::vec(-2.0..2.0f64, n),
            proptest::collection::vec(-20.0..20.0f64, n),
        );
        runner()
            .run(&strategy, |((q, params), qd, tau)| {
                let params: Vec<f64> =
                    params.iter().zip(robot.defaults()).map(|(p, d)| if d > 0.0 { p.abs() } else { *p }).collect();
                let d = Dynamics::new(&robot, &params).unwrap();
                let want = d.forward_dynamics(&q, &qd, &tau);
                let back = d.inverse_dynamics(&q, &qd, &want);
                let scale = 1.0 + tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for k in 0..n {
                    prop_assert!(
                        (back[k] - tau[k]).abs() <= 1e-9 * scale,
                        "{name}: τ(ABA)[{k}] = {} vs {}",
                        back[k],
                        tau[k]
                    );
                }
                let got = forward(&q, &qd, &tau, &params).unwrap();
                let size = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                    prop_assert!((a - b).abs() <= 1e-9 * size, "{name}: q̈[{k}] = {a} vs {b}");
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The generated `inverse_dynamics_derivatives_with` of every robot with inertial data against
/// central differences of the oracle's Newton–Euler τ (step 1e-6: within 1e-6 of the largest
/// derivative, the differences' own error), at random states and parameters.
#[test]
fn generated_derivatives_of_tau_equal_central_differences_of_the_oracle() {
    macro_rules! derivatives {
        ($table:expr) => {
            $table.iter().filter_map(|r| {
                let d = r.dynamics?;
                let f: Four = Box::new(move |q, qd, qdd, p| (d.inverse_dynamics_derivatives)(q, qd, qdd, p));
                Some((r.name, f))
            })
        };
    }
    let all: Vec<(&str, Four)> =
        derivatives!(generated::ROBOTS).chain(derivatives!(dhgen_tests::generated::dynamics::ROBOTS)).collect();
    assert_eq!(all.len(), 7, "the robots with inertial data");
    for (name, derivatives) in all {
        let robot = source(name);
        let n = robot.dof();
        let strategy = (
            dhgen_tests::inputs(&robot),
            proptest::collection::vec(-2.0..2.0f64, n),
            proptest::collection::vec(-2.0..2.0f64, n),
        );
        runner()
            .run(&strategy, |((q, params), qd, qdd)| {
                let params: Vec<f64> =
                    params.iter().zip(robot.defaults()).map(|(p, d)| if d > 0.0 { p.abs() } else { *p }).collect();
                // Away from q̇ = 0, where the Coulomb friction jumps.
                prop_assume!(qd.iter().all(|x| x.abs() > 1e-3));
                let d = Dynamics::new(&robot, &params).unwrap();
                let got = derivatives(&q, &qd, &qdd, &params).unwrap();
                let h = 1e-6;
                let mut want = vec![0.0; 2 * n * n];
                for j in 0..n {
                    let shift = |x: &[f64], by: f64| {
                        let mut x = x.to_vec();
                        x[j] += by;
                        x
                    };
                    let dq: Vec<f64> = d
                        .inverse_dynamics(&shift(&q, h), &qd, &qdd)
                        .iter()
                        .zip(d.inverse_dynamics(&shift(&q, -h), &qd, &qdd))
                        .map(|(a, b)| (a - b) / (2.0 * h))
                        .collect();
                    let dqd: Vec<f64> = d
                        .inverse_dynamics(&q, &shift(&qd, h), &qdd)
                        .iter()
                        .zip(d.inverse_dynamics(&q, &shift(&qd, -h), &qdd))
                        .map(|(a, b)| (a - b) / (2.0 * h))
                        .collect();
                    for i in 0..n {
                        want[i * n + j] = dq[i];
                        want[n * n + i * n + j] = dqd[i];
                    }
                }
                let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                    let (what, i, j) =
                        if k < n * n { ("∂τ/∂q", k / n, k % n) } else { ("∂τ/∂q̇", (k - n * n) / n, k % n) };
                    prop_assert!(
                        (a - b).abs() <= 1e-6 * scale,
                        "{name}: {what}[{}][{}] = {a} vs {b} (differences)",
                        i + 1,
                        j + 1
                    );
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The generated `forward_dynamics_derivatives_with` of every robot with inertial data against
/// central differences of the oracle's articulated-body algorithm in `q`, `q̇` and `τ` (step
/// 1e-6: within 1e-6 of the largest derivative), at random states and parameters, at the
/// torques that give random accelerations.
#[test]
fn generated_derivatives_of_the_forward_dynamics_equal_central_differences_of_the_oracle() {
    macro_rules! derivatives {
        ($table:expr) => {
            $table.iter().filter_map(|r| {
                let d = r.dynamics?;
                let f: Four = Box::new(move |q, qd, tau, p| (d.forward_dynamics_derivatives)(q, qd, tau, p));
                Some((r.name, f))
            })
        };
    }
    let all: Vec<(&str, Four)> =
        derivatives!(generated::ROBOTS).chain(derivatives!(dhgen_tests::generated::dynamics::ROBOTS)).collect();
    assert_eq!(all.len(), 7, "the robots with inertial data");
    for (name, derivatives) in all {
        let robot = source(name);
        let n = robot.dof();
        let strategy = (
            dhgen_tests::inputs(&robot),
            proptest::collection::vec(-2.0..2.0f64, n),
            proptest::collection::vec(-2.0..2.0f64, n),
        );
        runner()
            .run(&strategy, |((q, params), qd, qdd)| {
                let params: Vec<f64> =
                    params.iter().zip(robot.defaults()).map(|(p, d)| if d > 0.0 { p.abs() } else { *p }).collect();
                // Away from q̇ = 0, where the Coulomb friction jumps.
                prop_assume!(qd.iter().all(|x| x.abs() > 1e-3));
                let d = Dynamics::new(&robot, &params).unwrap();
                // Torques that give moderate accelerations, so that the differences' rounding
                // stays small (random torques on the SCARA's light tool give q̈ ~ 1e5).
                let tau = d.inverse_dynamics(&q, &qd, &qdd);
                let got = derivatives(&q, &qd, &tau, &params).unwrap();
                prop_assert_eq!(got.len(), 3 * n * n);
                let h = 1e-6;
                let mut want = vec![0.0; 3 * n * n];
                let difference = |up: Vec<f64>, down: Vec<f64>| -> Vec<f64> {
                    up.iter().zip(&down).map(|(a, b)| (a - b) / (2.0 * h)).collect()
                };
                for j in 0..n {
                    let shift = |x: &[f64], by: f64| {
                        let mut x = x.to_vec();
                        x[j] += by;
                        x
                    };
                    let columns = [
                        difference(
                            d.forward_dynamics(&shift(&q, h), &qd, &tau),
                            d.forward_dynamics(&shift(&q, -h), &qd, &tau),
                        ),
                        difference(
                            d.forward_dynamics(&q, &shift(&qd, h), &tau),
                            d.forward_dynamics(&q, &shift(&qd, -h), &tau),
                        ),
                        difference(
                            d.forward_dynamics(&q, &qd, &shift(&tau, h)),
                            d.forward_dynamics(&q, &qd, &shift(&tau, -h)),
                        ),
                    ];
                    for (m, column) in columns.iter().enumerate() {
                        for i in 0..n {
                            want[m * n * n + i * n + j] = column[i];
                        }
                    }
                }
                let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                    let what = ["∂q̈/∂q", "∂q̈/∂q̇", "∂q̈/∂τ"][k / (n * n)];
                    let (i, j) = ((k % (n * n)) / n, k % n);
                    prop_assert!(
                        (a - b).abs() <= 1e-6 * scale,
                        "{name}: {what}[{}][{}] = {a} vs {b} (differences)",
                        i + 1,
                        j + 1
                    );
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The generated `coriolis_matrix_with` of every robot with inertial data: `C q̇` is the
/// oracle's Coriolis and centrifugal torques without the friction (the even part in `q̇` of
/// `τ(q, q̇, 0) − g(q)`: `(c(q, q̇) + c(q, −q̇)) / 2`, the friction being odd), and `Ṁ − 2C` is
/// skew-symmetric, `Ṁ` by central differences of the oracle's `M` along `q̇` (within 1e-6).
#[test]
fn generated_coriolis_matrix_gives_the_coriolis_torques_and_passivity() {
    type Pair = Box<dyn Fn(&[f64], &[f64], &[f64]) -> Option<Vec<f64>>>;
    macro_rules! matrices {
        ($table:expr) => {
            $table.iter().filter_map(|r| {
                let d = r.dynamics?;
                let f: Pair = Box::new(move |q, qd, p| (d.coriolis_matrix)(q, qd, p));
                Some((r.name, f))
            })
        };
    }
    let all: Vec<(&str, Pair)> =
        matrices!(generated::ROBOTS).chain(matrices!(dhgen_tests::generated::dynamics::ROBOTS)).collect();
    assert_eq!(all.len(), 7, "the robots with inertial data");
    for (name, coriolis_matrix) in all {
        let robot = source(name);
        let n = robot.dof();
        let strategy = (dhgen_tests::inputs(&robot), proptest::collection::vec(-2.0..2.0f64, n));
        runner()
            .run(&strategy, |((q, params), qd)| {
                let params: Vec<f64> =
                    params.iter().zip(robot.defaults()).map(|(p, d)| if d > 0.0 { p.abs() } else { *p }).collect();
                let d = Dynamics::new(&robot, &params).unwrap();
                let c = coriolis_matrix(&q, &qd, &params).unwrap();
                let zero = vec![0.0; n];
                let g = d.gravity_torques(&q);
                let back: Vec<f64> = qd.iter().map(|x| -x).collect();
                let (up, down) = (d.inverse_dynamics(&q, &qd, &zero), d.inverse_dynamics(&q, &back, &zero));
                let want: Vec<f64> = (0..n).map(|i| (up[i] - g[i] + down[i] - g[i]) / 2.0).collect();
                let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for i in 0..n {
                    let cqd: f64 = (0..n).map(|j| c[i * n + j] * qd[j]).sum();
                    prop_assert!(
                        (cqd - want[i]).abs() <= 1e-9 * scale,
                        "{name}: (C q̇){} = {cqd} vs {}",
                        i + 1,
                        want[i]
                    );
                }
                let h = 1e-6;
                let along = |by: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(q, v)| q + by * v).collect() };
                let (m_up, m_down) = (d.mass_matrix(&along(h)), d.mass_matrix(&along(-h)));
                let mdot = |i: usize, j: usize| (m_up[i][j] - m_down[i][j]) / (2.0 * h);
                let size = 1.0 + c.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for i in 0..n {
                    for j in 0..=i {
                        let (nij, nji) = (mdot(i, j) - 2.0 * c[i * n + j], mdot(j, i) - 2.0 * c[j * n + i]);
                        prop_assert!(
                            (nij + nji).abs() <= 1e-6 * size,
                            "{name}: Ṁ − 2C is not skew at ({}, {}): {nij} and {nji}",
                            i + 1,
                            j + 1
                        );
                    }
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The regressor of the base parameters times their values is τ, and the inverse dynamics with
/// the standard parameters as an argument, given the file's, is τ too: generated, at random
/// states and parameters, on every robot with inertial data.
#[test]
fn the_regressor_times_the_base_parameters_is_tau() {
    // The same function pointers under the two indexes' types: compare through closures.
    type Row = (&'static str, Box<dyn Fn(&[f64], &[f64], &[f64], &[f64]) -> [Vec<f64>; 3]>);
    macro_rules! rows {
        ($table:expr) => {
            $table.iter().filter_map(|r| {
                let d = r.dynamics?;
                let f: Row = (
                    r.name,
                    Box::new(move |q, qd, qdd, p| {
                        let tau = (d.inverse_dynamics)(q, qd, qdd, p).unwrap();
                        [tau, (d.regressor)(q, qd, qdd, p).unwrap(), d.base_values.to_vec()]
                    }),
                );
                Some(f)
            })
        };
    }
    let rows: Vec<Row> = rows!(generated::ROBOTS).chain(rows!(dhgen_tests::generated::dynamics::ROBOTS)).collect();
    assert_eq!(rows.len(), 7);
    for (name, f) in rows {
        let robot = source(name);
        let n = robot.dof();
        let params = robot.defaults();
        let strategy = (
            dhgen_tests::inputs(&robot),
            proptest::collection::vec(-2.0..2.0f64, n),
            proptest::collection::vec(-2.0..2.0f64, n),
        );
        runner()
            .run(&strategy, |((q, _), qd, qdd)| {
                let [tau, y, beta] = f(&q, &qd, &qdd, &params);
                let b = beta.len();
                let scale = 1.0 + tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for i in 0..n {
                    let yb: f64 = (0..b).map(|k| y[i * b + k] * beta[k]).sum();
                    prop_assert!(
                        (yb - tau[i]).abs() <= 1e-9 * scale,
                        "{name}: (Y β){} = {yb} vs τ = {}",
                        i + 1,
                        tau[i]
                    );
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The Slotine–Li regressor times the base parameters is `M q̈r + C(q, q̇) q̇r + g` plus the
/// friction at `q̇`, every term from the oracle: `M` and `g` its own, `C(q, q̇) q̇r` by polarizing
/// its Coriolis torques `E(v)` (the even part in `v` of `τ(q, v, 0) − g`, bilinear and symmetric
/// in the Christoffel symbols), `¼ (E(q̇ + q̇r) − E(q̇ − q̇r))`, and `g` plus the friction as
/// `τ(q, q̇, 0) − E(q̇)`; and at `q̇r = q̇`, `q̈r = q̈` it is `τ`. Generated, at random states, on
/// every robot with inertial data.
#[test]
fn the_slotine_li_regressor_times_the_base_parameters_is_the_reference_torque() {
    type Row = (&'static str, Box<dyn Fn(&[f64], &[f64], &[f64], &[f64], &[f64]) -> [Vec<f64>; 2]>);
    macro_rules! rows {
        ($table:expr) => {
            $table.iter().filter_map(|r| {
                let d = r.dynamics?;
                let f: Row = (
                    r.name,
                    Box::new(move |q, qd, qdr, qddr, p| {
                        [(d.slotine_li_regressor)(q, qd, qdr, qddr, p).unwrap(), d.base_values.to_vec()]
                    }),
                );
                Some(f)
            })
        };
    }
    let rows: Vec<Row> = rows!(generated::ROBOTS).chain(rows!(dhgen_tests::generated::dynamics::ROBOTS)).collect();
    assert_eq!(rows.len(), 7);
    for (name, f) in rows {
        let robot = source(name);
        let n = robot.dof();
        let params = robot.defaults();
        let d = Dynamics::new(&robot, &params).unwrap();
        let vector = || proptest::collection::vec(-2.0..2.0f64, n);
        let strategy = (dhgen_tests::inputs(&robot), vector(), vector(), vector());
        runner()
            .run(&strategy, |((q, _), qd, qdr, qddr)| {
                let zero = vec![0.0; n];
                let g = d.gravity_torques(&q);
                let even = |v: &[f64]| -> Vec<f64> {
                    let back: Vec<f64> = v.iter().map(|x| -x).collect();
                    let (up, down) = (d.inverse_dynamics(&q, v, &zero), d.inverse_dynamics(&q, &back, &zero));
                    (0..n).map(|i| (up[i] + down[i]) / 2.0 - g[i]).collect()
                };
                let plus: Vec<f64> = qd.iter().zip(&qdr).map(|(a, b)| a + b).collect();
                let minus: Vec<f64> = qd.iter().zip(&qdr).map(|(a, b)| a - b).collect();
                let (e_plus, e_minus, e) = (even(&plus), even(&minus), even(&qd));
                let rest = d.inverse_dynamics(&q, &qd, &zero);
                let m = d.mass_matrix(&q);
                let want: Vec<f64> = (0..n)
                    .map(|i| {
                        let mq: f64 = (0..n).map(|j| m[i][j] * qddr[j]).sum();
                        mq + (e_plus[i] - e_minus[i]) / 4.0 + rest[i] - e[i]
                    })
                    .collect();
                let tau = d.inverse_dynamics(&q, &qd, &qddr);
                for (what, (qdr, want)) in
                    [("M q̈r + C q̇r + g + friction", (&qdr, &want)), ("τ (at q̇r = q̇)", (&qd, &tau))]
                {
                    let [y, beta] = f(&q, &qd, qdr, &qddr, &params);
                    let b = beta.len();
                    let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    for i in 0..n {
                        let yb: f64 = (0..b).map(|k| y[i * b + k] * beta[k]).sum();
                        prop_assert!(
                            (yb - want[i]).abs() <= 1e-9 * scale,
                            "{name}: (Y β){} = {yb} vs {what} = {}",
                            i + 1,
                            want[i]
                        );
                    }
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The standard model: τ with the standard parameters as symbols, at the file's values, is τ.
#[test]
fn the_standard_model_at_the_files_values_is_tau() {
    for robot in robots().into_iter().chain([source("rx90")]) {
        let model = dhgen::Model::derive(&robot).unwrap();
        let dm = model.dynamics().unwrap();
        let ctx = &model.kinematics().ctx;
        let d = Dynamics::new(&robot, &robot.defaults()).unwrap();
        let params = robot.defaults();
        let n = robot.dof();
        let strategy = (states(&robot), proptest::collection::vec(-2.0..2.0f64, n));
        runner()
            .run(&strategy, |((q, qd), qdd)| {
                let env = state(&q, &qd, &qdd, &params, &dm.standard_values);
                let tau = d.inverse_dynamics(&q, &qd, &qdd);
                for i in 0..n {
                    let got = ctx.eval(&dm.tau_standard[i], &env);
                    prop_assert!(
                        (got - tau[i]).abs() <= 1e-9 * (1.0 + tau[i].abs()),
                        "{}: τ{} = {got} vs {}",
                        robot.name,
                        i + 1,
                        tau[i]
                    );
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The Stäubli RX-90 has the base parameters of SYMORO's table: 40 of its 66 standard
/// parameters without friction (52 of 78 with it), regrouped by Khalil's rules.
#[test]
fn the_rx90_has_symoros_base_parameters() {
    let model = dhgen::Model::derive(&source("rx90")).unwrap();
    let base = &model.dynamics().unwrap().base;
    let friction = base.columns.iter().filter(|&&k| dhgen::dynamics::newton_euler::is_friction(k)).count();
    assert_eq!((base.columns.len(), base.columns.len() - friction), (52, 40));
    let find =
        |name: &str| base.names.iter().position(|n| n == name).unwrap_or_else(|| panic!("{name} in {:?}", base.names));
    // ZZ1R = ZZ1 + IA1 + YY2 + YY3 + D3² (M3 + M4 + M5 + M6).
    let zz1 = &base.absorbed[find("ZZ1R")];
    let names: Vec<String> = zz1.iter().map(|(k, _)| dhgen::dynamics::newton_euler::standard_name(*k)).collect();
    assert_eq!(names, ["IA1", "YY2", "YY3", "M3", "M4", "M5", "M6"]);
    assert!(zz1.iter().skip(3).all(|(_, c)| (c - 0.2025).abs() < 1e-9), "{zz1:?}");
    // MX2R = MX2 + D3 (M3 + M4 + M5 + M6).
    assert!(base.absorbed[find("MX2R")].iter().all(|(_, c)| (c - 0.45).abs() < 1e-9));
    // In the lengths, as Khalil and Dombre's table prints them.
    let robot = model.robot();
    let ctx = &model.kinematics().ctx;
    let text = |name: &str| {
        let p = base.symbolic[find(name)].as_ref().unwrap_or_else(|| panic!("{name} in the lengths"));
        dhgen::emit::text::poly_text(robot, ctx, p)
    };
    for (name, form) in [
        ("ZZ1R", "ZZ1 + IA1 + YY2 + YY3 + D3^2*(M3 + M4 + M5 + M6)"),
        ("XX2R", "XX2 - YY2 - D3^2*(M3 + M4 + M5 + M6)"),
        ("XZ2R", "XZ2 - D3*MZ3"),
        ("MX2R", "MX2 + D3*(M3 + M4 + M5 + M6)"),
        ("XX3R", "XX3 - YY3 + YY4 + RL4*(2*MZ4 + RL4*(M4 + M5 + M6))"),
        ("MY3R", "MY3 - MZ4 - RL4*(M4 + M5 + M6)"),
        ("ZZ4R", "ZZ4 + YY5"),
        ("MY5R", "MY5 - MZ6"),
        ("XX6R", "XX6 - YY6"),
    ] {
        assert_eq!(text(name), form, "{name}");
    }
}

/// Khalil's grouping rules, derived for each robot from the bodies a joint's motion leaves
/// unchanged or its link's motion does not see, are relations between the regressor's columns
/// (`Σ c Y_k = 0`, and once reduced `Y_k = Σ c Y_i`, at random states: the rules are derived
/// without the regressor); with right-angle twists they give the whole minimal set; and every
/// base parameter of the numeric regrouping has its form in the lengths, which equals it at the
/// default parameters.
#[test]
fn khalils_rules_hold_and_agree_with_the_numeric_regrouping() {
    let mut robots = robots();
    robots.extend(["puma560", "ur5", "panda", "rh5ah55", "rx90"].map(source));
    for robot in robots {
        let model = dhgen::Model::derive(&robot).unwrap();
        let dm = model.dynamics().unwrap();
        let mut ctx = model.kinematics().ctx.clone();
        let relations = dhgen::dynamics::grouping::relations(&mut ctx, &robot);
        let n = robot.dof();
        let rules = dhgen::dynamics::grouping::reduce(&relations, 13 * n);
        // Three a revolute joint at least (the transfers), six a prismatic one, when the twists
        // are right angles (others can leave a coefficient that is not a number: `cos(0.3)`).
        let scope = robot.scope();
        let square = robot.joints.iter().all(|j| {
            let k = scope.value(&j.alpha, &robot.defaults()).unwrap() / std::f64::consts::FRAC_PI_2;
            (k - k.round()).abs() < 1e-12
        });
        let least: usize = robot.joints.iter().map(|j| if j.kind == JointKind::Revolute { 3 } else { 6 }).sum();
        assert!(
            !square || rules.len() >= least,
            "{}: {} rules of {} relations",
            robot.name,
            rules.len(),
            relations.len()
        );
        let params = robot.defaults();
        let strategy = (states(&robot), proptest::collection::vec(-2.0..2.0f64, n));
        runner()
            .run(&strategy, |((q, qd), qdd)| {
                let env = state(&q, &qd, &qdd, &params, &[]);
                let y: Vec<Vec<f64>> =
                    dm.regressor.iter().map(|row| row.iter().map(|e| ctx.eval(e, &env)).collect()).collect();
                for (i, row) in y.iter().enumerate() {
                    let scale = 1.0 + row.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    for relation in &relations {
                        let sum: f64 = relation.iter().map(|(k, c)| ctx.eval(c, &env) * row[*k]).sum();
                        prop_assert!(sum.abs() <= 1e-9 * scale, "{}: {relation:?} on τ{}: {sum}", robot.name, i + 1);
                    }
                }
                for rule in &rules {
                    for (i, row) in y.iter().enumerate() {
                        let combination: f64 = rule.into.iter().map(|(k, c)| ctx.eval(c, &env) * row[*k]).sum();
                        let scale = 1.0 + row.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                        prop_assert!(
                            (row[rule.eliminated] - combination).abs() <= 1e-9 * scale,
                            "{}: the rule for {} fails on τ{}: {} vs {combination}",
                            robot.name,
                            dhgen::dynamics::newton_euler::standard_name(rule.eliminated),
                            i + 1,
                            row[rule.eliminated]
                        );
                    }
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
        // With right-angle twists the rules alone give the minimal set: the numeric regrouping
        // drops no parameter they keep.
        assert!(!square || dm.base.by_rules, "{}: the numeric regrouping goes past the rules", robot.name);
        for (name, symbolic) in dm.base.names.iter().zip(&dm.base.symbolic) {
            assert!(symbolic.is_some(), "{}: {name} has no form in the lengths", robot.name);
        }
    }
}

/// The generated functions agree with each other and with physics, on every robot of
/// `generated/` with inertial data: τ = M q̈ + c + g; M is symmetric positive definite
/// (Cholesky); and the power balance q̇ᵀ(τ − friction) = d(½ q̇ᵀ M q̇)/dt + q̇ᵀ g along
/// q(t) = q + t q̇ + ½ t² q̈, by central differences.
#[test]
fn tau_is_m_qdd_plus_c_plus_g_m_is_positive_definite_and_power_balances() {
    for r in generated::ROBOTS {
        let Some(d) = r.dynamics else { continue };
        let robot = source(r.name);
        let n = robot.dof();
        let p = robot.defaults();
        let s = robot.scope();
        let friction: Vec<(f64, f64)> = robot
            .joints
            .iter()
            .map(|j| match j.inertial.as_ref().and_then(|b| b.friction.as_ref()) {
                Some(f) => (s.value(&f.viscous, &p).unwrap(), s.value(&f.coulomb, &p).unwrap()),
                None => (0.0, 0.0),
            })
            .collect();
        let strategy = (states(&robot), proptest::collection::vec(-2.0..2.0f64, n));
        runner()
            .run(&strategy, |((q, qd), qdd)| {
                let tau = (d.inverse_dynamics)(&q, &qd, &qdd, &p).unwrap();
                let m = nalgebra::DMatrix::from_row_slice(n, n, &(d.mass_matrix)(&q, &p).unwrap());
                let c = (d.coriolis)(&q, &qd, &p).unwrap();
                let g = (d.gravity)(&q, &p).unwrap();
                let mq = &m * nalgebra::DVector::from_column_slice(&qdd);
                let scale = 1.0 + tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for i in 0..n {
                    let sum = mq[i] + c[i] + g[i];
                    prop_assert!(
                        (sum - tau[i]).abs() <= 1e-9 * scale,
                        "{}: M q̈ + c + g = {sum} vs τ{} = {}",
                        r.name,
                        i + 1,
                        tau[i]
                    );
                }
                prop_assert!(
                    (&m - m.transpose()).abs().max() <= 1e-12 * (1.0 + m.abs().max()),
                    "{}: M is not symmetric",
                    r.name
                );
                prop_assert!(m.clone().cholesky().is_some(), "{}: M is not positive definite at {q:?}", r.name);
                let kinetic = |t: f64| {
                    let qt: Vec<f64> = (0..n).map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i]).collect();
                    let vt = nalgebra::DVector::from_iterator(n, (0..n).map(|i| qd[i] + t * qdd[i]));
                    let mt = nalgebra::DMatrix::from_row_slice(n, n, &(d.mass_matrix)(&qt, &p).unwrap());
                    0.5 * vt.dot(&(&mt * &vt))
                };
                let h = 1e-5;
                let dk = (kinetic(h) - kinetic(-h)) / (2.0 * h);
                let power: f64 =
                    (0..n).map(|i| qd[i] * (tau[i] - friction[i].0 * qd[i] - friction[i].1 * sign(qd[i]))).sum();
                let gravity: f64 = (0..n).map(|i| qd[i] * g[i]).sum();
                prop_assert!(
                    (power - dk - gravity).abs() <= 1e-5 * (1.0 + power.abs()),
                    "{}: q̇ᵀτ = {power} vs dK/dt + q̇ᵀg = {}",
                    r.name,
                    dk + gravity
                );
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}
