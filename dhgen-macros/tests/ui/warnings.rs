// The robot file's warnings are compiler warnings (here denied, so that this test sees them).
#![deny(deprecated)]

dhgen_macros::dh_robot! {
    name = "arm";
    convention = standard;
    parameters { l1 = 0.5, d2 = 0.1 }
    joint revolute { a = l1, alpha = 90 }
    joint revolute { alpha = "90 deg", limits = ["-170 deg", 170] }
}

fn main() {
    let _ = arm::fk(&[0.0, 0.0]);
}
