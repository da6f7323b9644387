//! The batch functions (`fk_many`, `fk_with_many`, `jacobian_many`, `points_many`,
//! `points_with_many`) of every robot of `robots/`, in `f64` (`generated/`) and `f32` (the test
//! crate's `single` set), against the numeric oracle and against the scalar functions, at random
//! configurations and parameters. Each body runs explicitly: the portable one, and the AVX2 and
//! FMA one and the AVX-512 one (`2 * LANES` lanes) where the CPU has them, as well as the
//! dispatched function; the three bodies (portable, AVX2, AVX-512) of the scalar `fk_with`,
//! `jacobian` and `jacobian_end` too. Batches of 0, 1, `LANES ± 1`, `2 * LANES ± 1` and 1000
//! configurations (with a tail shorter than a group), and a length mismatch panics. The dynamic
//! model's batch functions (`inverse_dynamics_many`, `gravity_many`, `mass_matrix_many`,
//! `forward_dynamics_many` and their `_with_many` forms) likewise, against the numeric RNEA (the
//! articulated-body algorithm for `q̈`) and the scalar functions, on
//! every robot with inertial data. Angles beyond the kernel's limit go to the library,
//! configuration by configuration.
use dhgen::robot::FrameRef;
use dhgen_tests::generated::single;
use dhgen_tests::{avx2, avx512, derive, inputs, oracle, root, stroke};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

/// The batch lengths checked for a module's `LANES`: a group's width less one and plus one for
/// the portable and AVX2 bodies (`LANES`) and for the AVX-512 one (`2 * LANES`).
fn lengths(lanes: usize) -> [usize; 8] {
    [0, 1, lanes - 1, lanes + 1, 2 * lanes - 1, 2 * lanes + 1, 4 * lanes + 3, 1000]
}

/// The entries of a matrix given by its rows, one after the other.
fn flat<R: AsRef<[f64]>>(rows: &[R]) -> Vec<f64> {
    rows.iter().flat_map(|r| r.as_ref().iter().copied()).collect()
}

/// `a` and `b` agree within `tol + 4 ulp` entry by entry.
fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol + 4.0 * f64::EPSILON * x.abs().max(y.abs()))
}

macro_rules! robot_test {
    ($test:ident, $name:ident $(, $points:ident)?) => {
        #[test]
        fn $test() {
            use generated::$name as g;
            use single::$name as s;
            const DOF: usize = g::DOF;
            let kin = derive(&root().join(concat!("robots/", stringify!($name), ".toml")));
            let robot = kin.robot.clone();
            let configs = proptest::collection::vec(inputs(&robot), 1000);
            let mut runner = TestRunner::new(Config { cases: 4, failure_persistence: None, ..Config::default() });
            runner
                .run(&configs, |inputs| {
                    let p: Vec<f64> = inputs[0].1.clone();
                    let q: Vec<[f64; DOF]> = inputs.iter().map(|(q, _)| q.clone().try_into().unwrap()).collect();
                    let chain = oracle(&robot, &p);
                    let params = g::Params::from_array(p.clone().try_into().unwrap());
                    let tols: Vec<f64> = q.iter().map(|q| chain.scale() + stroke(&robot, q)).collect();

                    // The scalar bodies of `fk_with`, `jacobian` and `jacobian_end`: portable, and
                    // AVX2 and AVX-512 (their angles in vector registers, their products fused)
                    // where the CPU has them. The portable `fk_with` and `jacobian` against the
                    // oracle, the portable `jacobian_end` against the dispatched one (which
                    // `tests/oracle.rs` checks against the oracle), and every other body against
                    // the oracle (`fk_with`) and the portable one.
                    type Fk = fn(&[f64; DOF], &g::Params) -> [[f64; 4]; 4];
                    type Jac = fn(&[f64; DOF], &g::Params) -> [[f64; DOF]; 6];
                    let mut scalar_bodies: Vec<(&str, Fk, Jac, Jac)> = Vec::new();
                    #[cfg(target_arch = "x86_64")]
                    if avx2() {
                        // SAFETY (each): the CPU has AVX2 and FMA.
                        scalar_bodies.push((
                            "avx2",
                            |q, p| unsafe { g::fk_with_avx2(q, p) },
                            |q, p| unsafe { g::jacobian_with_avx2(q, p) },
                            |q, p| unsafe { g::jacobian_end_with_avx2(q, p) },
                        ));
                    }
                    #[cfg(target_arch = "x86_64")]
                    if avx512() {
                        // SAFETY (each): the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                        scalar_bodies.push((
                            "avx512",
                            |q, p| unsafe { g::fk_with_avx512(q, p) },
                            |q, p| unsafe { g::jacobian_with_avx512(q, p) },
                            |q, p| unsafe { g::jacobian_end_with_avx512(q, p) },
                        ));
                    }
                    for (i, qi) in q.iter().enumerate().take(200) {
                        let want: Vec<f64> = chain.fk_end(qi).transpose().iter().copied().collect();
                        let portable = flat(&g::fk_with_portable(qi, &params));
                        prop_assert!(close(&portable, &want, 1e-12 * tols[i]), "fk_with_portable #{i}: {portable:?} vs {want:?}");
                        let want_jacobian: Vec<f64> = {
                            let columns = chain.jacobian(qi);
                            (0..6).flat_map(|r| columns.iter().map(move |c| c[r])).collect()
                        };
                        let (base, end) = (flat(&g::jacobian_with_portable(qi, &params)), flat(&g::jacobian_end_with_portable(qi, &params)));
                        prop_assert!(close(&base, &want_jacobian, 1e-12 * tols[i]), "jacobian_portable #{i}: {base:?} vs {want_jacobian:?}");
                        prop_assert!(close(&end, &flat(&g::jacobian_end_with(qi, &params)), 1e-15 * tols[i]), "jacobian_end_portable #{i}");
                        for (body, fk, j, je) in &scalar_bodies {
                            let got = flat(&fk(qi, &params));
                            prop_assert!(close(&got, &want, 1e-12 * tols[i]), "fk_with_{body} #{i}: {got:?} vs {want:?}");
                            prop_assert!(close(&got, &portable, 1e-15 * tols[i]), "fk_with_{body} #{i} vs portable");
                            prop_assert!(close(&flat(&j(qi, &params)), &base, 1e-15 * tols[i]), "jacobian_{body} #{i} vs portable");
                            prop_assert!(close(&flat(&je(qi, &params)), &end, 1e-15 * tols[i]), "jacobian_end_{body} #{i} vs portable");
                        }
                    }

                    // f64: every body, every length, against the oracle and the scalar functions.
                    let mut bodies: Vec<(&str, fn(&[[f64; DOF]], &g::Params, &mut [[[f64; 4]; 4]]))> =
                        vec![("dispatched", g::fk_with_many), ("portable", g::fk_with_many_portable)];
                    let mut jacobians: Vec<(&str, fn(&[[f64; DOF]], &g::Params, &mut [[[f64; DOF]; 6]]))> =
                        vec![("dispatched", g::jacobian_many), ("portable", g::jacobian_many_portable)];
                    #[cfg(target_arch = "x86_64")]
                    if avx2() {
                        // SAFETY: the CPU has AVX2 and FMA.
                        bodies.push(("avx2", |q, p, o| unsafe { g::fk_with_many_avx2(q, p, o) }));
                        // SAFETY: as above.
                        jacobians.push(("avx2", |q, p, o| unsafe { g::jacobian_many_avx2(q, p, o) }));
                    }
                    #[cfg(target_arch = "x86_64")]
                    if avx512() {
                        // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                        bodies.push(("avx512", |q, p, o| unsafe { g::fk_with_many_avx512(q, p, o) }));
                        // SAFETY: as above.
                        jacobians.push(("avx512", |q, p, o| unsafe { g::jacobian_many_avx512(q, p, o) }));
                    }
                    for n in lengths(g::LANES) {
                        let q = &q[..n];
                        for (body, f) in &bodies {
                            let mut out = vec![[[f64::NAN; 4]; 4]; n];
                            f(q, &params, &mut out);
                            for (i, (qi, got)) in q.iter().zip(&out).enumerate() {
                                let want = chain.fk_end(qi);
                                let want: Vec<f64> = want.transpose().iter().copied().collect();
                                let got = flat(got.as_slice());
                                prop_assert!(close(&got, &want, 1e-12 * tols[i]), "fk {body} n={n} #{i}: {got:?} vs {want:?}");
                                let scalar = flat(&g::fk_with(qi, &params));
                                prop_assert!(close(&got, &scalar, 1e-15 * tols[i]), "fk {body} n={n} #{i} vs fk_with");
                            }
                        }
                        for (body, f) in &jacobians {
                            let mut out = vec![[[f64::NAN; DOF]; 6]; n];
                            f(q, &params, &mut out);
                            for (i, (qi, got)) in q.iter().zip(&out).enumerate() {
                                let want = chain.jacobian(qi);
                                for (col, w) in want.iter().enumerate() {
                                    for row in 0..6 {
                                        let x = got[row][col];
                                        prop_assert!((x - w[row]).abs() <= 1e-12 * tols[i], "jacobian {body} n={n} #{i} [{row}][{col}] {x} vs {}", w[row]);
                                    }
                                }
                                let scalar = flat(&g::jacobian_with(qi, &params));
                                prop_assert!(close(&flat(got.as_slice()), &scalar, 1e-15 * tols[i]), "jacobian {body} n={n} #{i} vs jacobian");
                            }
                        }
                        // At the default parameters.
                        let mut out = vec![[[0.0; 4]; 4]; n];
                        g::fk_many(q, &mut out);
                        for (qi, got) in q.iter().zip(&out) {
                            prop_assert!(close(&flat(got.as_slice()), &flat(&g::fk(qi)), 1e-15 * (chain.scale() + stroke(&robot, qi)) * 2.0), "fk_many n={n}");
                        }
                        $(
                            let _ = stringify!($points);
                            type PointsMany = fn(&[[f64; DOF]], &g::Params, &mut [[[f64; 3]; g::POINTS.len()]]);
                            let mut points: Vec<(&str, PointsMany)> =
                                vec![("dispatched", g::points_with_many), ("portable", g::points_with_many_portable)];
                            #[cfg(target_arch = "x86_64")]
                            if avx2() {
                                // SAFETY: the CPU has AVX2 and FMA.
                                points.push(("avx2", |q, p, o| unsafe { g::points_with_many_avx2(q, p, o) }));
                            }
                            #[cfg(target_arch = "x86_64")]
                            if avx512() {
                                // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                                points.push(("avx512", |q, p, o| unsafe { g::points_with_many_avx512(q, p, o) }));
                            }
                            let mut portable = vec![[[f64::NAN; 3]; g::POINTS.len()]; n];
                            g::points_with_many_portable(q, &params, &mut portable);
                            for (body, f) in &points {
                                let mut out = vec![[[f64::NAN; 3]; g::POINTS.len()]; n];
                                f(q, &params, &mut out);
                                for (i, (qi, got)) in q.iter().zip(&out).enumerate() {
                                    for (k, name) in g::POINTS.iter().enumerate() {
                                        let want = chain.point(qi, name, &FrameRef::Link(0)).unwrap();
                                        prop_assert!(close(&got[k], &want, 1e-12 * tols[i]), "points {body} n={n} #{i} {name}: {:?} vs {want:?}", got[k]);
                                        prop_assert!(close(&got[k], &portable[i][k], 1e-15 * tols[i]), "points {body} n={n} #{i} {name} vs portable");
                                    }
                                }
                            }
                            let mut defaults = vec![[[0.0; 3]; g::POINTS.len()]; n];
                            g::points_many(q, &mut defaults);
                        )?
                    }

                    // f32: eight lanes, against the oracle at the rounded inputs and the scalar `fk_with`.
                    let p32: Vec<f32> = p.iter().map(|x| *x as f32).collect();
                    let params32 = s::Params::from_array(p32.clone().try_into().unwrap());
                    let p_rounded: Vec<f64> = p32.iter().map(|x| f64::from(*x)).collect();
                    let chain32 = oracle(&robot, &p_rounded);
                    let q32: Vec<[f32; DOF]> = q.iter().map(|q| q.map(|x| x as f32)).collect();
                    let mut bodies32: Vec<(&str, fn(&[[f32; DOF]], &s::Params, &mut [[[f32; 4]; 4]]))> =
                        vec![("dispatched", s::fk_with_many), ("portable", s::fk_with_many_portable)];
                    #[cfg(target_arch = "x86_64")]
                    if avx2() {
                        // SAFETY: the CPU has AVX2 and FMA.
                        bodies32.push(("avx2", |q, p, o| unsafe { s::fk_with_many_avx2(q, p, o) }));
                    }
                    #[cfg(target_arch = "x86_64")]
                    if avx512() {
                        // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                        bodies32.push(("avx512", |q, p, o| unsafe { s::fk_with_many_avx512(q, p, o) }));
                    }
                    assert_eq!(s::LANES, 8);
                    for n in lengths(s::LANES) {
                        let q32 = &q32[..n];
                        for (body, f) in &bodies32 {
                            let mut out = vec![[[f32::NAN; 4]; 4]; n];
                            f(q32, &params32, &mut out);
                            let mut jac = vec![[[f32::NAN; DOF]; 6]; n];
                            s::jacobian_many(q32, &params32, &mut jac);
                            for (i, (qi, got)) in q32.iter().zip(&out).enumerate() {
                                let qd: Vec<f64> = qi.iter().map(|x| f64::from(*x)).collect();
                                let tol = 1e-5 * (chain32.scale() + stroke(&robot, &qd));
                                let want = chain32.fk_end(&qd);
                                let scalar = s::fk_with(qi, &params32);
                                for r in 0..4 {
                                    for c in 0..4 {
                                        let x = f64::from(got[r][c]);
                                        prop_assert!((x - want[(r, c)]).abs() <= tol, "f32 fk {body} n={n} #{i} [{r}][{c}] {x} vs {}", want[(r, c)]);
                                        prop_assert!((x - f64::from(scalar[r][c])).abs() <= tol, "f32 fk {body} n={n} #{i} vs fk_with");
                                    }
                                }
                                for (col, w) in chain32.jacobian(&qd).iter().enumerate() {
                                    for row in 0..6 {
                                        let x = f64::from(jac[i][row][col]);
                                        prop_assert!((x - w[row]).abs() <= tol, "f32 jacobian n={n} #{i} [{row}][{col}] {x} vs {}", w[row]);
                                    }
                                }
                            }
                        }
                    }
                    Ok(())
                })
                .unwrap_or_else(|e| panic!("{}: {e}", stringify!($name)));
        }
    };
}

robot_test!(rh5ah55_batches_match_the_oracle, rh5ah55, points);
robot_test!(puma560_batches_match_the_oracle, puma560);
robot_test!(stanford_batches_match_the_oracle, stanford);
robot_test!(ur5_batches_match_the_oracle, ur5);
robot_test!(panda_batches_match_the_oracle, panda, points);
robot_test!(planar3r_batches_match_the_oracle, planar3r);
robot_test!(irb2400_batches_match_the_oracle, irb2400);

macro_rules! dynamics_test {
    ($test:ident, $name:ident $(, $single:ident)?) => {
        #[test]
        fn $test() {
            use generated::$name as g;
            const DOF: usize = g::DOF;
            type Tau = fn(&[[f64; DOF]], &[[f64; DOF]], &[[f64; DOF]], &g::Params, &mut [[f64; DOF]]);
            type Gravity = fn(&[[f64; DOF]], &g::Params, &mut [[f64; DOF]]);
            type Mass = fn(&[[f64; DOF]], &g::Params, &mut [[[f64; DOF]; DOF]]);
            let robot = derive(&root().join(concat!("robots/", stringify!($name), ".toml"))).robot;
            let rates = proptest::collection::vec(-2.0..2.0f64, 2 * DOF);
            let states = proptest::collection::vec((inputs(&robot), rates), 1000);
            let mut runner = TestRunner::new(Config { cases: 2, failure_persistence: None, ..Config::default() });
            runner
                .run(&states, |states| {
                    // Masses and lengths keep their sign.
                    let p: Vec<f64> = states[0]
                        .0
                        .1
                        .iter()
                        .zip(robot.defaults())
                        .map(|(p, d)| if d > 0.0 { p.abs() } else { *p })
                        .collect();
                    let params = g::Params::from_array(p.clone().try_into().unwrap());
                    let oracle = dhgen::dynamics::Dynamics::new(&robot, &p).unwrap();
                    let q: Vec<[f64; DOF]> = states.iter().map(|((q, _), _)| q.clone().try_into().unwrap()).collect();
                    let qd: Vec<[f64; DOF]> = states.iter().map(|(_, r)| r[..DOF].try_into().unwrap()).collect();
                    let qdd: Vec<[f64; DOF]> = states.iter().map(|(_, r)| r[DOF..].try_into().unwrap()).collect();
                    let mut taus: Vec<(&str, Tau)> = vec![
                        ("dispatched", g::inverse_dynamics_with_many),
                        ("portable", g::inverse_dynamics_with_many_portable),
                    ];
                    let mut gravities: Vec<(&str, Gravity)> =
                        vec![("dispatched", g::gravity_with_many), ("portable", g::gravity_with_many_portable)];
                    let mut masses: Vec<(&str, Mass)> =
                        vec![("dispatched", g::mass_matrix_with_many), ("portable", g::mass_matrix_with_many_portable)];
                    let mut forwards: Vec<(&str, Tau)> = vec![
                        ("dispatched", g::forward_dynamics_with_many),
                        ("portable", g::forward_dynamics_with_many_portable),
                    ];
                    #[cfg(target_arch = "x86_64")]
                    if avx2() {
                        // SAFETY: the CPU has AVX2 and FMA.
                        forwards.push(("avx2", |q, qd, tau, p, o| unsafe {
                            g::forward_dynamics_with_many_avx2(q, qd, tau, p, o)
                        }));
                    }
                    #[cfg(target_arch = "x86_64")]
                    if avx512() {
                        // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                        forwards.push(("avx512", |q, qd, tau, p, o| unsafe {
                            g::forward_dynamics_with_many_avx512(q, qd, tau, p, o)
                        }));
                    }
                    #[cfg(target_arch = "x86_64")]
                    if avx2() {
                        // SAFETY: the CPU has AVX2 and FMA.
                        taus.push(("avx2", |q, qd, qdd, p, o| unsafe {
                            g::inverse_dynamics_with_many_avx2(q, qd, qdd, p, o)
                        }));
                        // SAFETY: as above.
                        gravities.push(("avx2", |q, p, o| unsafe { g::gravity_with_many_avx2(q, p, o) }));
                        // SAFETY: as above.
                        masses.push(("avx2", |q, p, o| unsafe { g::mass_matrix_with_many_avx2(q, p, o) }));
                    }
                    #[cfg(target_arch = "x86_64")]
                    if avx512() {
                        // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
                        taus.push(("avx512", |q, qd, qdd, p, o| unsafe {
                            g::inverse_dynamics_with_many_avx512(q, qd, qdd, p, o)
                        }));
                        // SAFETY: as above.
                        gravities.push(("avx512", |q, p, o| unsafe { g::gravity_with_many_avx512(q, p, o) }));
                        // SAFETY: as above.
                        masses.push(("avx512", |q, p, o| unsafe { g::mass_matrix_with_many_avx512(q, p, o) }));
                    }
                    // Within `tol` of the largest entry (and 1 N m), the oracle and the scalar function.
                    let check = |what: &str,
                                 got: &[f64],
                                 oracle: &[f64],
                                 scalar: &[f64]|
                     -> Result<(), TestCaseError> {
                        let scale = 1.0 + oracle.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                        prop_assert!(close(got, oracle, 1e-10 * scale), "{what}: {got:?} vs the oracle's {oracle:?}");
                        prop_assert!(close(got, scalar, 1e-13 * scale), "{what}: {got:?} vs the scalar {scalar:?}");
                        Ok(())
                    };
                    for n in lengths(g::LANES) {
                        let (q, qd, qdd) = (&q[..n], &qd[..n], &qdd[..n]);
                        for (body, f) in &taus {
                            let mut out = vec![[f64::NAN; DOF]; n];
                            f(q, qd, qdd, &params, &mut out);
                            for i in 0..n {
                                let want = oracle.inverse_dynamics(&q[i], &qd[i], &qdd[i]);
                                let scalar = g::inverse_dynamics_with(&q[i], &qd[i], &qdd[i], &params);
                                check(&format!("τ {body} n={n} #{i}"), &out[i], &want, &scalar)?;
                            }
                        }
                        for (body, f) in &gravities {
                            let mut out = vec![[f64::NAN; DOF]; n];
                            f(q, &params, &mut out);
                            for i in 0..n {
                                check(
                                    &format!("g {body} n={n} #{i}"),
                                    &out[i],
                                    &oracle.gravity_torques(&q[i]),
                                    &g::gravity_with(&q[i], &params),
                                )?;
                            }
                        }
                        for (body, f) in &masses {
                            let mut out = vec![[[f64::NAN; DOF]; DOF]; n];
                            f(q, &params, &mut out);
                            for i in 0..n {
                                let want = oracle.mass_matrix(&q[i]).concat();
                                check(
                                    &format!("M {body} n={n} #{i}"),
                                    &flat(&out[i]),
                                    &want,
                                    &flat(&g::mass_matrix_with(&q[i], &params)),
                                )?;
                            }
                        }
                        // The forward dynamics, the states' q̈ taken as torques: M's conditioning
                        // scales the differences, so 1e-9 of the largest acceleration (and 1).
                        for (body, f) in &forwards {
                            let tau = qdd;
                            let mut out = vec![[f64::NAN; DOF]; n];
                            f(q, qd, tau, &params, &mut out);
                            for i in 0..n {
                                let want = oracle.forward_dynamics(&q[i], &qd[i], &tau[i]);
                                let scalar = g::forward_dynamics_with(&q[i], &qd[i], &tau[i], &params);
                                let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                                prop_assert!(
                                    close(&out[i], &want, 1e-9 * scale),
                                    "q̈ {body} n={n} #{i}: {:?} vs the oracle's {want:?}",
                                    out[i]
                                );
                                prop_assert!(
                                    close(&out[i], &scalar, 1e-11 * scale),
                                    "q̈ {body} n={n} #{i}: {:?} vs the scalar {scalar:?}",
                                    out[i]
                                );
                            }
                        }
                        let mut forward = vec![[0.0; DOF]; n];
                        g::forward_dynamics_many(q, qd, qdd, &mut forward);
                        for i in 0..n {
                            prop_assert!(
                                forward[i].iter().zip(g::forward_dynamics(&q[i], &qd[i], &qdd[i])).all(|(a, b)| (a - b).abs()
                                    <= 1e-11 * (1.0 + b.abs())),
                                "forward_dynamics_many n={n} #{i}"
                            );
                        }
                        // At the default parameters.
                        let (mut tau, mut grav, mut mass) =
                            (vec![[0.0; DOF]; n], vec![[0.0; DOF]; n], vec![[[0.0; DOF]; DOF]; n]);
                        g::inverse_dynamics_many(q, qd, qdd, &mut tau);
                        g::gravity_many(q, &mut grav);
                        g::mass_matrix_many(q, &mut mass);
                        for i in 0..n {
                            let scale = 1.0
                                + flat(&g::mass_matrix(&q[i]))
                                    .iter()
                                    .chain(&g::inverse_dynamics(&q[i], &qd[i], &qdd[i]))
                                    .fold(0.0f64, |a, x| a.max(x.abs()));
                            prop_assert!(
                                close(&tau[i], &g::inverse_dynamics(&q[i], &qd[i], &qdd[i]), 1e-13 * scale),
                                "inverse_dynamics_many n={n} #{i}"
                            );
                            prop_assert!(close(&grav[i], &g::gravity(&q[i]), 1e-13 * scale), "gravity_many n={n} #{i}");
                            prop_assert!(
                                close(&flat(&mass[i]), &flat(&g::mass_matrix(&q[i])), 1e-13 * scale),
                                "mass_matrix_many n={n} #{i}"
                            );
                        }
                    }

                    // f32, eight lanes (the PUMA 560 and the SCARA): against the scalar f32
                    // functions and the oracle.
                    $(
                    use dhgen_tests::generated::single_dynamics::$single as s;
                    let p32: Vec<f32> = p.iter().map(|x| *x as f32).collect();
                    let params32 = s::Params::from_array(p32.try_into().unwrap());
                    let to32 =
                        |v: &[[f64; DOF]]| -> Vec<[f32; DOF]> { v.iter().map(|x| x.map(|x| x as f32)).collect() };
                    let (q32, qd32, qdd32) = (to32(&q), to32(&qd), to32(&qdd));
                    for n in lengths(s::LANES) {
                        let mut tau = vec![[f32::NAN; DOF]; n];
                        s::inverse_dynamics_with_many(&q32[..n], &qd32[..n], &qdd32[..n], &params32, &mut tau);
                        let mut mass = vec![[[f32::NAN; DOF]; DOF]; n];
                        s::mass_matrix_with_many(&q32[..n], &params32, &mut mass);
                        for i in 0..n {
                            let want = oracle.inverse_dynamics(&q[i], &qd[i], &qdd[i]);
                            let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                            let scalar = s::inverse_dynamics_with(&q32[i], &qd32[i], &qdd32[i], &params32);
                            for k in 0..DOF {
                                let x = f64::from(tau[i][k]);
                                prop_assert!(
                                    (x - want[k]).abs() <= 1e-3 * scale,
                                    "f32 τ n={n} #{i} [{k}] {x} vs {}",
                                    want[k]
                                );
                                prop_assert!(
                                    (x - f64::from(scalar[k])).abs() <= 1e-4 * scale,
                                    "f32 τ n={n} #{i} [{k}] vs the scalar"
                                );
                            }
                            let want = oracle.mass_matrix(&q[i]).concat();
                            let scale = 1.0 + want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                            for (x, w) in mass[i].as_flattened().iter().zip(&want) {
                                prop_assert!((f64::from(*x) - w).abs() <= 1e-3 * scale, "f32 M n={n} #{i} {x} vs {w}");
                            }
                        }
                    }
                    )?
                    Ok(())
                })
                .unwrap_or_else(|e| panic!("{}: {e}", stringify!($name)));
        }
    };
}

dynamics_test!(panda_dynamics_batches_match_the_oracle, panda);
dynamics_test!(puma560_dynamics_batches_match_the_oracle, puma560, puma560);
dynamics_test!(rh5ah55_dynamics_batches_match_the_oracle, rh5ah55, rh5ah55);
dynamics_test!(ur5_dynamics_batches_match_the_oracle, ur5);

#[test]
#[should_panic(expected = "a batch function takes one output a state")]
fn states_of_lengths_that_differ_panic() {
    let (q, qd, qdd) = ([[0.0; 6]; 3], [[0.0; 6]; 2], [[0.0; 6]; 3]);
    let mut out = [[0.0; 6]; 3];
    generated::puma560::inverse_dynamics_many(&q, &qd, &qdd, &mut out);
}

/// The Panda with 59 points (the test crate's `spheres` set): `points_many`, each body, against
/// the scalar functions (`tcp_in_0`, and `fk_all`'s link frame applied to each sphere's
/// position, as `build.rs` places them) within 1e-15 of the arm's size, at every batch length.
#[test]
fn fifty_nine_points_match_the_scalar_functions() {
    use dhgen_tests::generated::spheres::panda_spheres as g;
    assert_eq!(g::POINTS.len(), 59);
    type PointsMany = fn(&[[f64; 7]], &mut [[[f64; 3]; 59]]);
    let mut bodies: Vec<(&str, PointsMany)> =
        vec![("dispatched", g::points_many), ("portable", g::points_many_portable)];
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 and FMA.
        bodies.push(("avx2", |q, o| unsafe { g::points_many_avx2(q, o) }));
    }
    #[cfg(target_arch = "x86_64")]
    if avx512() {
        // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
        bodies.push(("avx512", |q, o| unsafe { g::points_many_avx512(q, o) }));
    }
    let q: Vec<[f64; 7]> =
        (0..1000).map(|k| std::array::from_fn(|i| ((k * 7 + i * 13) % 97) as f64 * 0.065 - 3.1)).collect();
    // The sphere `s{k}`: on link `1 + 7k/58`, at the position `build.rs` gives it.
    let sphere = |k: usize| {
        let j = k % 9;
        (1 + k * 7 / 58, [0.01 * j as f64 - 0.04, 0.02 * ((3 * j) % 5) as f64 - 0.04, 0.03 * j as f64 - 0.12])
    };
    let scale = 1.0 + 0.333 + 0.316 + 0.384 + 0.0825 * 2.0 + 0.088 + 0.107 + 0.1034;
    // Every point at `q`, by the scalar functions.
    let want = |q: &[f64; 7]| -> Vec<[f64; 3]> {
        let frames = g::fk_all(q);
        g::POINTS
            .iter()
            .map(|name| match name.strip_prefix('s') {
                Some(s) => {
                    let (link, p) = sphere(s.parse().expect("s and a number"));
                    let t = frames[link - 1];
                    std::array::from_fn(|r| t[r][0] * p[0] + t[r][1] * p[1] + t[r][2] * p[2] + t[r][3])
                }
                None => g::tcp_in_0(q),
            })
            .collect()
    };
    for n in lengths(g::LANES) {
        for (body, f) in &bodies {
            let mut out = vec![[[f64::NAN; 3]; 59]; n];
            f(&q[..n], &mut out);
            for (i, got) in out.iter().enumerate() {
                for (k, (name, want)) in g::POINTS.iter().zip(want(&q[i])).enumerate() {
                    assert!(close(&got[k], &want, 1e-15 * scale), "{body} n={n} #{i} {name}: {:?} vs {want:?}", got[k]);
                }
            }
        }
    }
    // f32 (eight lanes), each body, at the same configurations rounded to f32: within f32's
    // rounding of the scalar f64 points there.
    use dhgen_tests::generated::spheres_single::panda_spheres as s;
    type PointsMany32 = fn(&[[f32; 7]], &mut [[[f32; 3]; 59]]);
    let mut bodies32: Vec<(&str, PointsMany32)> =
        vec![("dispatched", s::points_many), ("portable", s::points_many_portable)];
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 and FMA.
        bodies32.push(("avx2", |q, o| unsafe { s::points_many_avx2(q, o) }));
    }
    #[cfg(target_arch = "x86_64")]
    if avx512() {
        // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
        bodies32.push(("avx512", |q, o| unsafe { s::points_many_avx512(q, o) }));
    }
    let q32: Vec<[f32; 7]> = q.iter().map(|q| q.map(|x| x as f32)).collect();
    for n in lengths(s::LANES) {
        for (body, f) in &bodies32 {
            let mut out = vec![[[f32::NAN; 3]; 59]; n];
            f(&q32[..n], &mut out);
            for (i, got) in out.iter().enumerate() {
                for (k, (name, want)) in s::POINTS.iter().zip(want(&q32[i].map(f64::from))).enumerate() {
                    let got = got[k].map(f64::from);
                    assert!(close(&got, &want, 2e-6 * scale), "f32 {body} n={n} #{i} {name}: {got:?} vs {want:?}");
                }
            }
        }
    }
}

#[test]
#[should_panic(expected = "a batch function takes one output a configuration")]
fn lengths_that_differ_panic() {
    let q = [[0.0; 6]; 3];
    let mut out = [[[0.0; 4]; 4]; 2];
    generated::puma560::fk_many(&q, &mut out);
}

/// Angles beyond the kernel's limit (1e5), infinite or NaN go to the library, angle by angle:
/// a configuration with one gets what the scalar `fk` gives it (which sends all its angles to
/// the library), within the two trigonometries' rounding, and leaves the other configurations of
/// its group as they were, whichever lane it is in and whichever body runs.
#[test]
fn angles_beyond_the_kernel_go_to_the_library_lane_by_lane() {
    use generated::puma560 as g;
    type Body = fn(&[[f64; 6]], &mut [[[f64; 4]; 4]]);
    let mut bodies: Vec<(&str, Body)> = vec![("dispatched", g::fk_many), ("portable", g::fk_many_portable)];
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2 and FMA.
        bodies.push(("avx2", |q, o| unsafe { g::fk_many_avx2(q, o) }));
    }
    #[cfg(target_arch = "x86_64")]
    if avx512() {
        // SAFETY: the CPU has AVX2, FMA, AVX-512F and AVX-512VL.
        bodies.push(("avx512", |q, o| unsafe { g::fk_many_avx512(q, o) }));
    }
    // Two groups of the AVX-512 body (four of the others) and a tail.
    let base: Vec<[f64; 6]> =
        (0..4 * g::LANES + 1).map(|i| std::array::from_fn(|j| 0.37 * (i as f64 + 1.0) - 0.61 * j as f64)).collect();
    for (name, body) in &bodies {
        for odd in [2.5e5, -1.0e5, 3.0e7, f64::INFINITY, f64::NAN] {
            for at in [0, 1, g::LANES - 1, g::LANES, 2 * g::LANES - 1, 2 * g::LANES, 4 * g::LANES] {
                let mut q = base.clone();
                q[at][2] = odd;
                let mut out = vec![[[0.0; 4]; 4]; q.len()];
                body(&q, &mut out);
                for (i, (q, m)) in q.iter().zip(&out).enumerate() {
                    let expected = flat(&g::fk(q));
                    let got = flat(m);
                    if odd.is_finite() || i != at {
                        assert!(
                            close(&got, &expected, 1e-15),
                            "{name}: q3 = {odd} at {at}, configuration {i}: {got:?} against {expected:?}"
                        );
                    } else {
                        assert!(got[..12].iter().any(|x| x.is_nan()), "{name}: q3 = {odd} at {at}: {got:?}");
                    }
                }
            }
        }
    }
}
