dhgen_macros::dh_robot!("robots/nope.toml", f32, fold_parms, trig = fast);

dhgen_macros::dh_robot! {
    name = "arm";
    convention = modified;
    settings { nostd, f32, f32 = false, ik = 0 }
    joint revolute {}
}

fn main() {
    let _ = nope::fk(&[0.0]);
    let _ = arm::fk(&[0.0]);
}
