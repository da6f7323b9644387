//! Inverse kinematics of arms dhgen has never seen: random tables of the families the closed
//! form covers (6R with a spherical wrist, UR-type with three parallel axes, Stanford-type with
//! a prismatic joint, SCARAs, planar arms, cylindrical arms), in both conventions, with random
//! lengths, signs and offsets. Each must come out in closed form, and solving the poses of
//! random joint vectors must give those joint vectors back, every solution reproducing the pose.

use dhgen::ik::{Ik, pose_error};
use dhgen::numeric::Chain;
use dhgen::robot::{JointKind, Robot};
use dhgen::{Kinematics, ik::Method};

/// A deterministic generator, so a failure names a reproducible table.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A length in ±[0.05, 0.6].
    fn length(&mut self) -> f64 {
        let x = 0.05 + 0.55 * self.next();
        if self.next() < 0.5 { -x } else { x }
    }

    /// `±pi/2`.
    fn quarter(&mut self) -> &'static str {
        if self.next() < 0.5 { "pi/2" } else { "-pi/2" }
    }

    /// `0` or `pi`.
    fn parallel(&mut self) -> &'static str {
        if self.next() < 0.5 { "0" } else { "pi" }
    }

    /// A θ offset: 0 most of the time, else ±π/2 or a small real.
    fn offset(&mut self) -> String {
        let r = self.next();
        if r < 0.6 {
            "0".into()
        } else if r < 0.8 {
            self.quarter().into()
        } else {
            format!("{:.3}", self.next() - 0.5)
        }
    }
}

/// One row: type, a, alpha, d, theta.
type Row = (&'static str, String, String, String, String);

fn toml(name: &str, convention: &str, rows: &[Row]) -> String {
    let mut s = format!("name = \"{name}\"\nconvention = \"{convention}\"\n");
    for (t, a, alpha, d, theta) in rows {
        s += &format!(
            "\n[[joints]]\ntype = \"{t}\"\na = \"{a}\"\nalpha = \"{alpha}\"\nd = \"{d}\"\ntheta = \"{theta}\"\n"
        );
    }
    s
}

fn num(x: f64) -> String {
    format!("{x:.4}")
}

/// A random arm of family `f` (0..7).
fn family(f: usize, rng: &mut Rng) -> (String, String) {
    let z = || "0".to_string();
    let r =
        |t: &'static str, a: String, alpha: &str, d: String, theta: String| -> Row { (t, a, alpha.into(), d, theta) };
    match f {
        // 6R with a spherical wrist, modified DH (PUMA/ABB/KUKA/Fanuc-type).
        0 => {
            let rows = vec![
                r("revolute", z(), "0", num(rng.length()), rng.offset()),
                r("revolute", num(rng.length()), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", num(rng.length()), rng.parallel(), num(rng.length()), rng.offset()),
                r("revolute", num(rng.length()), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", z(), rng.quarter(), z(), rng.offset()),
                r("revolute", z(), rng.quarter(), num(rng.length()), rng.offset()),
            ];
            ("6R spherical wrist, modified".into(), toml("wrist_m", "modified", &rows))
        }
        // The same family, standard DH.
        1 => {
            let rows = vec![
                r("revolute", num(rng.length()), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", num(rng.length()), rng.parallel(), num(rng.length()), rng.offset()),
                r("revolute", num(rng.length()), rng.quarter(), z(), rng.offset()),
                r("revolute", z(), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", z(), rng.quarter(), z(), rng.offset()),
                r("revolute", z(), "0", num(rng.length()), rng.offset()),
            ];
            ("6R spherical wrist, standard".into(), toml("wrist_s", "standard", &rows))
        }
        // UR-type: three parallel axes, standard DH.
        2 => {
            let rows = vec![
                r("revolute", z(), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", num(rng.length()), "0", z(), rng.offset()),
                r("revolute", num(rng.length()), "0", z(), rng.offset()),
                r("revolute", z(), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", z(), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", z(), "0", num(rng.length()), rng.offset()),
            ];
            ("UR-type, standard".into(), toml("ur_type", "standard", &rows))
        }
        // Stanford-type RRPRRR, standard DH.
        3 => {
            let rows = vec![
                r("revolute", z(), rng.quarter(), num(rng.length()), rng.offset()),
                r("revolute", z(), rng.quarter(), num(rng.length()), rng.offset()),
                r("prismatic", z(), "0", num(rng.length()), z()),
                r("revolute", z(), rng.quarter(), z(), rng.offset()),
                r("revolute", z(), rng.quarter(), z(), rng.offset()),
                r("revolute", z(), "0", num(rng.length()), rng.offset()),
            ];
            ("Stanford-type, standard".into(), toml("stanford_type", "standard", &rows))
        }
        // SCARA RRPR, modified DH.
        4 => {
            let rows = vec![
                r("revolute", z(), "0", num(rng.length()), rng.offset()),
                r("revolute", num(rng.length()), "0", z(), rng.offset()),
                r("prismatic", num(rng.length()), rng.parallel(), num(rng.length()), z()),
                r("revolute", z(), "0", num(rng.length()), rng.offset()),
            ];
            ("SCARA, modified".into(), toml("scara", "modified", &rows))
        }
        // Planar 3R, standard DH.
        5 => {
            let rows = vec![
                r("revolute", num(rng.length()), "0", z(), rng.offset()),
                r("revolute", num(rng.length()), "0", z(), rng.offset()),
                r("revolute", num(rng.length()), "0", z(), rng.offset()),
            ];
            ("planar 3R, standard".into(), toml("planar", "standard", &rows))
        }
        // Cylindrical RPP, modified DH.
        _ => {
            let rows = vec![
                r("revolute", z(), "0", num(rng.length()), rng.offset()),
                r("prismatic", num(rng.length()), "0", num(rng.length()), z()),
                r("prismatic", num(rng.length()), rng.quarter(), num(rng.length()), z()),
            ];
            ("cylindrical RPP, modified".into(), toml("cylindrical", "modified", &rows))
        }
    }
}

fn same(robot: &Robot, a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).zip(&robot.joints).all(|((x, y), j)| match j.kind {
        JointKind::Revolute => (x - y).sin().atan2((x - y).cos()).abs() < 1e-6,
        JointKind::Prismatic => (x - y).abs() < 1e-6,
    })
}

#[test]
fn unseen_arms_of_the_closed_form_families() {
    let mut rng = Rng(0x00c0_ffee_d15e_a5e5);
    for f in 0..7 {
        for trial in 0..6 {
            let (what, text) = family(f, &mut rng);
            let robot = Robot::from_toml(&text, "random.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
            let mut kin = Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}"));
            let ik = Ik::derive(&mut kin);
            if let Method::Numeric(why) = &ik.method {
                panic!("{what} #{trial}: no closed form ({why})\n{text}");
            }
            let params = robot.defaults();
            let chain = Chain::new(&robot, &params).expect("numeric table");
            for _ in 0..6 {
                let q: Vec<f64> = robot
                    .joints
                    .iter()
                    .map(|j| match j.kind {
                        JointKind::Revolute => 6.2 * rng.next() - 3.1,
                        JointKind::Prismatic => rng.next() - 0.5,
                    })
                    .collect();
                let target = chain.fk_end(&q);
                let found = ik.solve(&kin, &target, &params, &vec![0.0; q.len()]);
                assert!(
                    found.solutions.iter().any(|s| same(&robot, &s.q, &q)),
                    "{what} #{trial}: q = {q:?} not found among {:?}\n{text}",
                    found.solutions
                );
                for s in &found.solutions {
                    assert!(pose_error(&chain.fk_end(&s.q), &target, chain.scale()) <= 1e-9, "{what}: {s:?}");
                }
            }
        }
    }
}
