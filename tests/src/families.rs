//! Random arms dhgen has never seen, of the families the closed form covers: 6R with a
//! spherical wrist (both conventions), UR-type with three parallel axes, Stanford-type with a
//! prismatic joint, SCARAs, planar arms and cylindrical arms, with random lengths, signs and
//! offsets. Shared by the family tests of the inverse kinematics.

/// A deterministic generator, so a failure names a reproducible table.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A length in ±[0.05, 0.6].
    pub fn length(&mut self) -> f64 {
        let x = 0.05 + 0.55 * self.uniform();
        if self.uniform() < 0.5 { -x } else { x }
    }

    /// `±pi/2`.
    pub fn quarter(&mut self) -> &'static str {
        if self.uniform() < 0.5 { "pi/2" } else { "-pi/2" }
    }

    /// `0` or `pi`.
    pub fn parallel(&mut self) -> &'static str {
        if self.uniform() < 0.5 { "0" } else { "pi" }
    }

    /// A θ offset: 0 most of the time, else ±π/2 or a small real.
    pub fn offset(&mut self) -> String {
        let r = self.uniform();
        if r < 0.6 {
            "0".into()
        } else if r < 0.8 {
            self.quarter().into()
        } else {
            format!("{:.3}", self.uniform() - 0.5)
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

/// A random general 6R arm (no closed form), named `g{i}`, standard DH for even `i` and modified
/// for odd: every α at least 0.2 rad from 0 and π, every a at least 0.05, d in ±0.4, offsets in
/// ±0.3.
pub fn general_6r(rng: &mut Rng, i: usize) -> String {
    let convention = if i.is_multiple_of(2) { "standard" } else { "modified" };
    let rows: Vec<Row> = (0..6)
        .map(|_| {
            let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            let alpha = (0.2 + (std::f64::consts::PI - 0.4) * rng.uniform()) * sign;
            let a = 0.05 + 0.5 * rng.uniform();
            let d = 0.8 * rng.uniform() - 0.4;
            let theta = 0.6 * rng.uniform() - 0.3;
            ("revolute", num(a), num(alpha), num(d), num(theta))
        })
        .collect();
    toml(&format!("g{i}"), convention, &rows)
}

/// The number of families.
pub const FAMILIES: usize = 7;

/// A random arm of family `f` (0..FAMILIES): what it is, and its robot file.
pub fn family(f: usize, rng: &mut Rng) -> (String, String) {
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
