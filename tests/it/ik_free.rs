//! Redundant arms in closed form (#16): the 7-joint iiwa (an SRS arm, `q3` free by its file) and
//! the Panda (`q7`, chosen by dhgen). At poses of random joint vectors within the limits, every
//! branch of the interpreter and of the generated `ik_free` reproduces the pose under the plain
//! DH product (which no solver uses), the original `q` is among them when the free joint is at
//! its value, and the generated `ik`, which searches the free joint from zeros, finds a solution.

use dhgen::ik::{Ik, Limits, Method};
use dhgen::robot::Robot;
use dhgen_tests::plain::Plain;
use dhgen_tests::{derive, oracle};
use nalgebra::Matrix4;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn flat(m: &Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// Random joint vectors within the limits, 2% away from them.
fn joints(robot: &Robot) -> impl Strategy<Value = Vec<f64>> + use<> {
    let q: Vec<BoxedStrategy<f64>> = robot
        .joints
        .iter()
        .map(|j| {
            let [lo, hi] = j.limits.expect("the arms have limits");
            (lo + 0.02 * (hi - lo)..hi - 0.02 * (hi - lo)).boxed()
        })
        .collect();
    q
}

/// Solutions with their branches.
type Found = Vec<([f64; 7], u8)>;
/// A pose, row-major.
type Pose = [[f64; 4]; 4];

/// The generated module's entry points, over arrays of 7.
struct Generated {
    ik_free: fn(&Pose, &[f64; 1], &[f64; 7]) -> Found,
    ik: fn(&Pose, &[f64; 7]) -> Found,
}

fn generated(name: &str) -> Generated {
    match name {
        "iiwa" => Generated {
            ik_free: |t, f, q0| generated::iiwa::ik_free(t, f, q0).iter().map(|(q, b)| (*q, b)).collect(),
            ik: |t, q0| generated::iiwa::ik(t, q0).iter().map(|(q, b)| (*q, b)).collect(),
        },
        "panda" => Generated {
            ik_free: |t, f, q0| generated::panda::ik_free(t, f, q0).iter().map(|(q, b)| (*q, b)).collect(),
            ik: |t, q0| generated::panda::ik(t, q0).iter().map(|(q, b)| (*q, b)).collect(),
        },
        _ => unreachable!(),
    }
}

/// (robot, its free joint, whether dhgen chose it)
const ARMS: &[(&str, usize, bool)] = &[("iiwa", 2, false), ("panda", 6, true)];

#[test]
fn the_redundant_arms_have_a_closed_form_in_their_free_joint() {
    for &(name, free, chosen) in ARMS {
        let mut kin = derive(&dhgen_tests::root().join(format!("robots/{name}.toml")));
        let ik = Ik::derive(&mut kin);
        let Method::Analytic(a) = &ik.method else { panic!("{name}: {:?}", ik.method) };
        assert_eq!(a.free, [free], "{name}");
        assert_eq!(a.chosen, chosen, "{name}");
        assert_eq!(a.max_solutions(), 8, "{name}");
        assert_eq!(ik.free_joints(), [free]);
        assert_eq!(if name == "iiwa" { generated::iiwa::IK_FREE } else { generated::panda::IK_FREE }, [free]);
    }
}

#[test]
fn every_branch_reproduces_the_pose_and_q_is_among_them() {
    for &(name, free, _) in ARMS {
        let mut kin = derive(&dhgen_tests::root().join(format!("robots/{name}.toml")));
        let robot = kin.robot.clone();
        let ik = Ik::derive(&mut kin);
        let params = robot.defaults();
        let chain = oracle(&robot, &params);
        let plain = Plain::new(&robot, &params);
        let g = generated(name);
        let config = Config { cases: 100, failure_persistence: None, ..Config::default() };
        let rng = proptest::test_runner::TestRng::deterministic_rng(config.rng_algorithm);
        let counts = std::cell::Cell::new((0usize, 0usize, 0usize));
        TestRunner::new_with_rng(config, rng)
            .run(&joints(&robot), |q| {
                let target = chain.fk_end(&q);
                let t = flat(&target);
                let q7: [f64; 7] = q.clone().try_into().expect("7 joints");
                // The interpreter at q's free value (from q0), every branch.
                let all = ik.solve_with(&kin, &target, &params, &q, Limits::Ignore);
                prop_assert_eq!(all.method, "analytic");
                for s in &all.solutions {
                    prop_assert!(plain.error(&plain.fk(&s.q), &t) <= 1e-9, "{}: interpreter {:?}", name, s.q);
                    prop_assert!((s.q[free] - q[free]).abs() < 1e-12, "the free joint keeps its value");
                }
                prop_assert!(
                    all.solutions.iter().any(|s| dhgen_tests::same_q(&robot, &s.q, &q, 1e-6)),
                    "{}: interpreter lost q = {:?}",
                    name,
                    q
                );
                let kept = ik.solve(&kin, &target, &params, &q);
                prop_assert!(kept.solutions.iter().any(|s| dhgen_tests::same_q(&robot, &s.q, &q, 1e-6)));
                // The generated ik_free at that value.
                let gen_free = (g.ik_free)(&t, &[q[free]], &q7);
                for (s, _) in &gen_free {
                    prop_assert!(plain.error(&plain.fk(s), &t) <= 1e-9, "{}: ik_free {:?}", name, s);
                }
                prop_assert!(
                    gen_free.iter().any(|(s, _)| dhgen_tests::same_q(&robot, s, &q, 1e-6)),
                    "{}: ik_free lost q = {:?}",
                    name,
                    q
                );
                prop_assert_eq!(gen_free.len(), kept.solutions.len());
                // The generated ik from zeros: the free joint searched, a solution found.
                let searched = (g.ik)(&t, &[0.0; 7]);
                prop_assert!(!searched.is_empty(), "{}: ik from zeros found nothing for q = {:?}", name, q);
                for (s, _) in &searched {
                    prop_assert!(plain.error(&plain.fk(s), &t) <= 1e-9, "{}: ik {:?}", name, s);
                }
                let d = |s: &[f64; 7]| s.iter().map(|x| x * x).sum::<f64>();
                prop_assert!(searched.windows(2).all(|w| d(&w[0].0) <= d(&w[1].0)), "nearest to q0 first");
                let (lib, values) = ik.solve_search(&kin, &target, &params, &[0.0; 7], Limits::Keep);
                prop_assert!(!lib.solutions.is_empty() && values.len() == 1);
                prop_assert_eq!(lib.solutions.len(), searched.len(), "the interpreter searches as the generated ik");
                let (b, w, n) = counts.get();
                counts.set((b + all.solutions.len(), w + kept.solutions.len(), n + 1));
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (branches, within, poses) = counts.get();
        println!(
            "{name}: {:.2} branches a pose, {:.2} within the limits ({poses} poses)",
            branches as f64 / poses as f64,
            within as f64 / poses as f64
        );
    }
}

#[test]
fn unreachable_poses_give_no_solution() {
    for &(name, _, _) in ARMS {
        let mut kin = derive(&dhgen_tests::root().join(format!("robots/{name}.toml")));
        let robot = kin.robot.clone();
        let ik = Ik::derive(&mut kin);
        let params = robot.defaults();
        let chain = oracle(&robot, &params);
        let q = [0.3; 7];
        let mut target = chain.fk_end(&q);
        target[(0, 3)] += 5.0;
        let t = flat(&target);
        assert!((generated(name).ik)(&t, &q).is_empty(), "{name}");
        assert!((generated(name).ik_free)(&t, &[0.3], &q).is_empty(), "{name}");
        let (lib, _) = ik.solve_search(&kin, &target, &params, &q, Limits::Ignore);
        assert!(lib.solutions.is_empty(), "{name}");
    }
}

/// The iiwa stretched straight up (q2 = q4 = q6 = 0: the axes of q1, q3, q5 and q7 on one line),
/// where a redundant arm has infinitely many solutions and an equation of the closed form says
/// nothing of its unknown (`0 = 0`): that unknown takes its value in q0 (`ik_says_nothing`;
/// before it, no solution at all), and the interpreter,
/// the generated `ik_free` at q3's value and `ik` each give solutions, every one on the pose (at
/// q = 0, q itself; with q1, q5 and q7 turned, the same line, the turn shared among them). A hair
/// away (every joint 1e-9 to 1e-5 rad from 0, or q1, q2, q4, q6 alone), each finds q again.
#[test]
fn the_stretched_iiwa_is_solved_on_its_line() {
    let mut kin = derive(&dhgen_tests::root().join("robots/iiwa.toml"));
    let robot = kin.robot.clone();
    let ik = Ik::derive(&mut kin);
    let params = robot.defaults();
    let chain = oracle(&robot, &params);
    let plain = Plain::new(&robot, &params);
    let g = generated("iiwa");
    let solve = |q: &[f64; 7]| {
        let target = chain.fk_end(q);
        let t = flat(&target);
        let lib: Vec<[f64; 7]> = ik
            .solve_with(&kin, &target, &params, q, Limits::Ignore)
            .solutions
            .iter()
            .map(|s| s.q.clone().try_into().expect("7 joints"))
            .collect();
        let free: Vec<[f64; 7]> = (g.ik_free)(&t, &[q[2]], q).into_iter().map(|(s, _)| s).collect();
        let searched: Vec<[f64; 7]> = (g.ik)(&t, q).into_iter().map(|(s, _)| s).collect();
        (t, [lib, free, searched])
    };
    for q in [[0.0; 7], [0.3, 0.0, 0.0, 0.0, 0.2, 0.0, -0.4]] {
        let (t, found) = solve(&q);
        for (what, solutions) in ["interpreter", "ik_free", "ik"].iter().zip(&found) {
            assert!(!solutions.is_empty(), "{what}: no solution at q = {q:?}");
            for s in solutions {
                assert!(plain.error(&plain.fk(s), &t) <= 1e-9, "{what}: {s:?} at q = {q:?}");
            }
            if q == [0.0; 7] {
                assert!(solutions.iter().any(|s| dhgen_tests::same_q(&robot, s, &q, 1e-9)), "{what}: {solutions:?}");
            }
        }
    }
    for eps in [1e-9, 1e-7, 1e-5] {
        for q in [[eps; 7], [eps, -eps, 0.0, eps, 0.0, -eps, 0.0]] {
            let (t, found) = solve(&q);
            for (what, solutions) in ["interpreter", "ik_free", "ik"].iter().zip(&found) {
                assert!(
                    solutions.iter().any(|s| dhgen_tests::same_q(&robot, s, &q, 1e-6)),
                    "{what} lost q = {q:?}: {solutions:?}"
                );
                for s in solutions {
                    assert!(plain.error(&plain.fk(s), &t) <= 1e-9, "{what}: {s:?} at q = {q:?}");
                }
            }
        }
    }
}
