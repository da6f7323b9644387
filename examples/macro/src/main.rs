//! Two robots with `dh_robot!`: the PUMA 560 from its robot file, and a SCARA written inline.

// The path is relative to this crate's Cargo.toml.
dhgen_macros::dh_robot!("../../robots/puma560.toml");

dhgen_macros::dh_robot! {
    name = "scara";
    title = "A SCARA written inline";
    convention = modified;
    parameters { a1 = 0.325, a2 = 0.225 }
    joint revolute {}
    joint revolute { a = a1 }
    joint prismatic { a = a2, limits = [-0.5, 0] }
    joint revolute {}
    configuration home = [0, pi / 2, 0, 0];
}

fn main() {
    let t = puma560::fk(&[0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0]);
    println!("PUMA 560 ready pose: position = [{:.4}, {:.4}, {:.4}]", t[0][3], t[1][3], t[2][3]);
    let t = scara::fk(&[0.3, -0.4, -0.1, 0.2]);
    println!("{}: position = [{:.4}, {:.4}, {:.4}]", scara::TITLE, t[0][3], t[1][3], t[2][3]);
    let folded = scara::fk_with(&[0.3, -0.4, -0.1, 0.2], &scara::Params { a1: 0.4, a2: 0.3 });
    println!("with a1 = 0.4, a2 = 0.3: position = [{:.4}, {:.4}, {:.4}]", folded[0][3], folded[1][3], folded[2][3]);
    // Inverse kinematics: every branch of the PUMA (up to 8) at a pose, and the SCARA's two.
    let q = [0.3, -0.5, 0.4, 0.8, -0.6, 1.1];
    let pose = puma560::fk(&q);
    let solutions = puma560::ik(&pose, &[0.0; 6]);
    println!("PUMA 560 ik ({}): {} solutions", puma560::IK_METHOD, solutions.len());
    for (s, branch) in solutions.iter() {
        let s: Vec<String> = s.iter().map(|x| format!("{x:.4}")).collect();
        println!("  branch {branch:03b}: q = [{}]", s.join(", "));
    }
    let pose = scara::fk(&[0.3, -0.4, -0.1, 0.2]);
    for (s, branch) in scara::ik(&pose, &[0.0; 4]).iter() {
        println!("{} ik, branch {branch}: q = [{:.4}, {:.4}, {:.4}, {:.4}]", scara::TITLE, s[0], s[1], s[2], s[3]);
    }
}
