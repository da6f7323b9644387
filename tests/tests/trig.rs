//! The generated modules' own sine and cosine (`sin_cos`, `Trig::Inline`, the default) against
//! the standard library's, and the modules built with the library's trigonometry
//! (`Trig::Library`, by the build script) against the default modules and the oracle.

use dhgen::ik::pose_error;
use dhgen_tests::generated::library;
use dhgen_tests::{derive, inputs, oracle, robot_files, stroke};
use generated::puma560::sin_cos;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// The largest absolute difference from the standard library's sine and cosine that the kernel
/// documents (two units in the last place of values in `[0.5, 1)`, one of values near 1).
const ABS: f64 = 2.3e-16;

/// The kernel's result for one angle.
fn one(x: f64) -> (f64, f64) {
    let ([s], [c]) = sin_cos([x]);
    (s, c)
}

/// The kernel's errors at `x`, absolute, against `x.sin_cos()`.
fn errors(x: f64) -> (f64, f64) {
    let ((s, c), (s0, c0)) = (one(x), x.sin_cos());
    ((s - s0).abs(), (c - c0).abs())
}

/// Units in the last place of `b` between `a` and `b`.
fn ulps(a: f64, b: f64) -> f64 {
    if a == b { 0.0 } else { (a - b).abs() / (b.abs() * f64::EPSILON / 2.0).max(f64::MIN_POSITIVE) }
}

/// A million angles, deterministic: uniform on [-8, 8] (every quadrant of the joint ranges),
/// then log-uniform magnitudes from 1e-12 to the kernel's limit, both signs.
fn angles() -> impl Iterator<Item = f64> {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..1_000_000).map(move |i| {
        let u = next();
        if i % 2 == 0 {
            16.0 * u - 8.0
        } else {
            let m = 10f64.powf(-12.0 + 17.0 * u).min(0.999_999 * 1e5);
            if next() < 0.5 { -m } else { m }
        }
    })
}

#[test]
fn the_kernel_is_within_its_bound_of_the_standard_library() {
    let (mut worst_s, mut worst_c) = ((0.0, 0.0), (0.0, 0.0));
    let mut worst_ulps: f64 = 0.0;
    for x in angles() {
        let (es, ec) = errors(x);
        if es > worst_s.0 {
            worst_s = (es, x);
        }
        if ec > worst_c.0 {
            worst_c = (ec, x);
        }
        if x.abs() <= std::f64::consts::FRAC_PI_4 {
            let (s, c) = one(x);
            worst_ulps = worst_ulps.max(ulps(s, x.sin())).max(ulps(c, x.cos()));
        }
    }
    assert!(worst_s.0 <= ABS, "sin: {:e} at {}", worst_s.0, worst_s.1);
    assert!(worst_c.0 <= ABS, "cos: {:e} at {}", worst_c.0, worst_c.1);
    assert!(worst_ulps <= 2.0, "{worst_ulps} ulps on [-π/4, π/4]");
}

#[test]
fn every_finite_angle_is_within_the_bound() {
    let mut runner = TestRunner::new(Config { cases: 20_000, failure_persistence: None, ..Config::default() });
    runner
        .run(&(prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO), |x| {
            let (es, ec) = errors(x);
            prop_assert!(es <= ABS && ec <= ABS, "{x}: {es:e} {ec:e}");
            Ok(())
        })
        .unwrap();
}

#[test]
fn edges_quadrant_boundaries_and_the_fallback() {
    // Exact values (the sign of a zero sine is not kept: `sin(-0.0)` is `0.0`).
    assert_eq!(one(0.0), (0.0, 1.0));
    assert_eq!(one(-0.0), (0.0, 1.0));
    assert_eq!(one(5e-324).0, 5e-324);
    assert_eq!(one(f64::MIN_POSITIVE).0, f64::MIN_POSITIVE);
    // Near every multiple of π/4 up to 1000π, and a few units in the last place either side,
    // where the quadrant changes and where sin or cos is near 0.
    for k in -4000..=4000 {
        let x = k as f64 * std::f64::consts::FRAC_PI_4;
        let mut y = x;
        for _ in 0..4 {
            y = y.next_up();
        }
        for _ in 0..8 {
            let (es, ec) = errors(y);
            assert!(es <= ABS && ec <= ABS, "{y}: {es:e} {ec:e}");
            y = y.next_down();
        }
    }
    // At and beyond the limit, infinities and NaN: the standard library's values, bit for bit.
    for x in [1e5, -1e5, 1e5f64.next_up(), 1e300, -1e300, f64::MAX, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        let ((s, c), (s0, c0)) = (one(x), (x.sin(), x.cos()));
        assert!(s.to_bits() == s0.to_bits() || (s.is_nan() && s0.is_nan()), "sin {x}: {s} {s0}");
        assert!(c.to_bits() == c0.to_bits() || (c.is_nan() && c0.is_nan()), "cos {x}: {c} {c0}");
    }
    let (es, ec) = errors(1e5f64.next_down());
    assert!(es <= ABS && ec <= ABS, "just below the limit: {es:e} {ec:e}");
}

#[test]
fn lanes_compute_what_single_calls_compute() {
    let xs = [
        0.3,
        -2.9,
        7.1,
        1e-9,
        -0.0,
        3.0 * std::f64::consts::FRAC_PI_2,
        41.7,
        -1234.5,
        std::f64::consts::FRAC_PI_4.next_up(),
    ];
    let (s, c) = sin_cos(xs);
    for (i, &x) in xs.iter().enumerate() {
        assert_eq!((s[i].to_bits(), c[i].to_bits()), (one(x).0.to_bits(), one(x).1.to_bits()), "lane {i}: {x}");
    }
    // One angle beyond the limit sends every lane to the standard library.
    let (s, c) = sin_cos([0.3, 2e5, -2.9]);
    for (i, x) in [0.3f64, 2e5, -2.9].into_iter().enumerate() {
        assert_eq!((s[i], c[i]), (x.sin(), x.cos()), "lane {i}: {x}");
    }
    let (s, c) = sin_cos::<0>([]);
    assert!(s.is_empty() && c.is_empty());
}

/// The modules with `Trig::Library` agree with the default ones (the kernel) and the oracle: fk,
/// every frame, the transforms, both Jacobians, and the IK, on every robot of `robots/`.
#[test]
fn library_trigonometry_modules_agree_with_the_kernel_modules_and_the_oracle() {
    assert_eq!(library::ROBOTS.len(), generated::ROBOTS.len(), "one library module a robot");
    for path in robot_files() {
        let kin = derive(&path);
        let name = kin.robot.name.clone();
        let lib = library::ROBOTS.iter().find(|r| r.name == name).expect("a library module");
        let inline = generated::ROBOTS.iter().find(|r| r.name == name).expect("a generated module");
        let mut runner = TestRunner::new(Config { cases: 200, failure_persistence: None, ..Config::default() });
        runner
            .run(&inputs(&kin.robot), |(q, p)| {
                let chain = oracle(&kin.robot, &p);
                let tol = 1e-12 * (chain.scale() + stroke(&kin.robot, &q));
                let close = |a: &[f64], b: &[f64], what: &str| -> Result<(), TestCaseError> {
                    let d = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                    prop_assert!(a.len() == b.len() && d <= tol, "{name} {what}: {d:e} at q = {q:?}");
                    Ok(())
                };
                let flat = |m: [[f64; 4]; 4]| m.concat();
                let t = (lib.fk)(&q, &p).expect("lengths");
                close(&flat(t), &flat((inline.fk)(&q, &p).expect("lengths")), "fk")?;
                let o = chain.fk_end(&q);
                close(&flat(t), &(0..16).map(|k| o[(k / 4, k % 4)]).collect::<Vec<_>>(), "fk vs oracle")?;
                let (a, b) = ((lib.fk_all)(&q, &p).expect("lengths"), (inline.fk_all)(&q, &p).expect("lengths"));
                close(&a.concat().concat(), &b.concat().concat(), "fk_all")?;
                for ((what, _, f), (_, _, g)) in lib.transforms.iter().zip(inline.transforms) {
                    close(&flat(f(&q, &p).expect("lengths")), &flat(g(&q, &p).expect("lengths")), what)?;
                }
                close(
                    &(lib.jacobian)(&q, &p).expect("lengths"),
                    &(inline.jacobian)(&q, &p).expect("lengths"),
                    "jacobian",
                )?;
                let (a, b) =
                    ((lib.jacobian_end)(&q, &p).expect("lengths"), (inline.jacobian_end)(&q, &p).expect("lengths"));
                close(&a, &b, "jacobian_end")?;
                // Every IK solution of the library module reaches the target (by the oracle),
                // and it finds one wherever the kernel module does.
                let target = flat(t);
                let (sols, others) =
                    ((lib.ik)(&target, &q, &p).expect("lengths"), (inline.ik)(&target, &q, &p).expect("lengths"));
                prop_assert!(others.is_empty() || !sols.is_empty(), "{name}: no IK solution at q = {q:?}");
                for (s, _) in &sols {
                    let e = pose_error(&chain.fk_end(s), &nalgebra::Matrix4::from_fn(|i, j| t[i][j]), chain.scale());
                    prop_assert!(e <= 1e-9, "{name}: IK solution {s:?} off by {e:e}");
                }
                Ok(())
            })
            .unwrap();
    }
}
