dhgen_macros::dh_robot! {
    name = "arm";
    convention = standard;
    joint revolute { alpha = ninety }
}

fn main() {
    let _ = arm::fk(&[0.0]);
}
