// Random serial chains for the scaling curve and the long-chain tests: shared, by `include!`,
// between the build script (which generates their modules) and the test helpers.

/// The chains the build script generates: `(joints, general α)`.
pub const CHAINS: [(usize, bool); 14] = [
    (2, false),
    (4, false),
    (8, false),
    (12, false),
    (16, false),
    (24, false),
    (32, false),
    (2, true),
    (4, true),
    (8, true),
    (12, true),
    (16, true),
    (24, true),
    (32, true),
];

/// The robot name of a chain: `chain8` (α in {0, ±π/2}) or `chain8g` (α arbitrary).
pub fn chain_name(n: usize, general: bool) -> String {
    format!("chain{n}{}", if general { "g" } else { "" })
}

/// A deterministic random chain as a robot file: modified DH, one prismatic joint in five,
/// random lengths and offsets, one length in four (and at least one) the symbolic parameter
/// `l`; α in {0, ±π/2} (the arms of practice) or an arbitrary real (`general`).
pub fn chain(n: usize, general: bool) -> String {
    let mut s = 42 + n as u64 + if general { 1000 } else { 0 };
    let mut r = || {
        s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut t = format!(
        "name = \"{}\"\nconvention = \"modified\"\n\n[parameters]\nl = 0.25\n\n",
        chain_name(n, general)
    );
    let mut uses_l = false;
    for i in 0..n {
        let alpha = if general {
            format!("{:.3}", r() * 3.0 - 1.5)
        } else {
            ["0", "pi/2", "-pi/2"][(r() * 3.0) as usize % 3].to_string()
        };
        let kind = if i > 0 && r() < 0.2 { "prismatic" } else { "revolute" };
        // The last joint's `a` is `l` if no other is (a parameter no joint uses is a warning).
        let a = if r() < 0.25 || (i == n - 1 && !uses_l) {
            uses_l = true;
            "l".to_string()
        } else {
            format!("{:.3}", r() * 0.5)
        };
        let offset = if kind == "revolute" {
            format!("d = \"{:.3}\"\ntheta = \"{:.3}\"", r() * 0.3, r() - 0.5)
        } else {
            format!("d = \"{:.3}\"\ntheta = \"0\"", r() * 0.3)
        };
        t.push_str(&format!("[[joints]]\ntype = \"{kind}\"\na = \"{a}\"\nalpha = \"{alpha}\"\n{offset}\n\n"));
    }
    t
}
