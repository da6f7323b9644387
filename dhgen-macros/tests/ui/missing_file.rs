dhgen_macros::dh_robot!("robots/nope.toml");

fn main() {
    let _ = nope::fk(&[0.0]);
}
