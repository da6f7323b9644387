//! The generated modules' smaller entry points: `branch_label`, which prints a branch of `ik`
//! exactly as `dhgen ik` labels it, and the frame and point functions (`t_c_4`, the inverse of
//! `t_4_c`; each at the default parameters and `_with` given ones, as `fk` and `fk_with`).

use dhgen_tests::{model, root};
use generated::{iiwa, irb2400, panda, planar3r, puma560, rh5ah55, stanford, ur5};

/// `branch_label(b)` of each generated module, for every branch `b` its `ik` can return, is the
/// label `dhgen ik` prints (`Ik::branch_label`).
#[test]
fn branch_labels_are_the_cli_labels() {
    type Label = fn(u8) -> String;
    let modules: [(&str, Label, usize); 8] = [
        ("iiwa", |b| iiwa::branch_label(b).to_string(), iiwa::IK_BRANCHES.len()),
        ("irb2400", |b| irb2400::branch_label(b).to_string(), irb2400::IK_BRANCHES.len()),
        ("panda", |b| panda::branch_label(b).to_string(), panda::IK_BRANCHES.len()),
        ("planar3r", |b| planar3r::branch_label(b).to_string(), planar3r::IK_BRANCHES.len()),
        ("puma560", |b| puma560::branch_label(b).to_string(), puma560::IK_BRANCHES.len()),
        ("rh5ah55", |b| rh5ah55::branch_label(b).to_string(), rh5ah55::IK_BRANCHES.len()),
        ("stanford", |b| stanford::branch_label(b).to_string(), stanford::IK_BRANCHES.len()),
        ("ur5", |b| ur5::branch_label(b).to_string(), ur5::IK_BRANCHES.len()),
    ];
    for (name, label, n) in modules {
        let m = model(&root().join(format!("robots/{name}.toml")));
        for b in 0..1u8 << n {
            assert_eq!(label(b), m.ik().branch_label(m.robot(), u32::from(b)), "{name}, branch {b:#b}");
        }
    }
    assert_eq!(puma560::branch_label(0b010).to_string(), "q1+ q3- q5+");
    assert_eq!(panda::branch_label(0).to_string(), "q4+ q5+ q2+");
    // Every solution's label, written without allocating into a fixed buffer.
    let q = [0.3, -0.6, 0.4, 0.2, 0.7, -0.1];
    let mut buf = [0u8; 32];
    for (s, b) in puma560::ik(&puma560::fk(&q), &q).iter() {
        let mut w = Buf { buf: &mut buf, len: 0 };
        core::fmt::write(&mut w, format_args!("{}", puma560::branch_label(b))).unwrap();
        let len = w.len;
        let text = core::str::from_utf8(&buf[..len]).unwrap();
        assert_eq!(text.len(), "q1+ q3+ q5+".len(), "{text} for {s:?}");
    }
}

struct Buf<'a> {
    buf: &'a mut [u8],
    len: usize,
}

impl core::fmt::Write for Buf<'_> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let end = self.len + s.len();
        self.buf.get_mut(self.len..end).ok_or(core::fmt::Error)?.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

fn product(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

fn assert_identity(m: &[[f64; 4]; 4], what: &str) {
    for (i, row) in m.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((x - want).abs() < 1e-12, "{what}: [{i}][{j}] = {x}");
        }
    }
}

/// `t_c_4` is the inverse of `t_4_c` (a frame seen from the last link, and back), and each
/// frame and point function at the default parameters is its `_with` variant at
/// `Params::DEFAULT`.
#[test]
fn frame_functions_both_ways_and_with_default_parameters() {
    let q = [0.4, -1.1, -0.05, 0.7];
    let p = rh5ah55::Params::DEFAULT;
    assert_identity(&product(&rh5ah55::t_4_c(&q), &rh5ah55::t_c_4(&q)), "T(4,C)·T(C,4)");
    assert_identity(&product(&rh5ah55::t0_c(&q), &rh5ah55::t_c_0(&q)), "T(0,C)·T(C,0)");
    assert_eq!(rh5ah55::t_c_4(&q), rh5ah55::t_c_4_with(&q, &p));
    assert_eq!(rh5ah55::t0_c(&q), rh5ah55::t0_c_with(&q, &p));
    assert_eq!(rh5ah55::object_in_0(&q), rh5ah55::object_in_0_with(&q, &p));
    assert_eq!(rh5ah55::object_in_4(&q), rh5ah55::object_in_4_with(&q, &p));
    // The index lists the new transform too, and calls the `_with` variants.
    let r = generated::ROBOTS.iter().find(|r| r.name == "rh5ah55").unwrap();
    let t = r.transforms.iter().find(|(a, b, _)| (*a, *b) == ("C", "4")).expect("T(C,4) in the index").2;
    assert_eq!(t(&q, &p.to_array()), Some(rh5ah55::t_c_4(&q)));
}

/// The module's API at the default parameters (#37): `LIMITS` are the robot file's limits
/// (infinite where it gives none), public, in joint order; `jacobian(q)` and `fk_all(q)` are
/// their `_with` forms at `Params::DEFAULT`, entry for entry.
#[test]
fn limits_jacobian_and_fk_all_at_the_default_parameters() {
    let check = |name: &str, limits: &[(f64, f64)]| {
        let m = model(&root().join(format!("robots/{name}.toml")));
        assert_eq!(m.robot().joints.len(), limits.len(), "{name}");
        for (j, l) in m.robot().joints.iter().zip(limits) {
            let want = j.limits.map_or((f64::NEG_INFINITY, f64::INFINITY), |[lo, hi]| (lo, hi));
            assert_eq!(*l, want, "{name}: {}", j.name);
        }
    };
    check("panda", &panda::LIMITS);
    check("puma560", &puma560::LIMITS);
    check("rh5ah55", &rh5ah55::LIMITS);
    assert!(panda::LIMITS.iter().all(|(lo, hi)| lo.is_finite() && hi.is_finite() && lo < hi));
    let q = [0.3, -0.5, 0.2, -1.9, 0.1, 1.6, 0.4];
    assert_eq!(panda::jacobian(&q), panda::jacobian_with(&q, &panda::Params::DEFAULT));
    assert_eq!(panda::fk_all(&q), panda::fk_all_with(&q, &panda::Params::DEFAULT));
    let q = [0.3, -0.5, 0.2, 0.7, 0.1, 1.6];
    assert_eq!(puma560::jacobian(&q), puma560::jacobian_with(&q, &puma560::Params::DEFAULT));
    assert_eq!(puma560::fk_all(&q), puma560::fk_all_with(&q, &puma560::Params::DEFAULT));
}
