// Generates `$OUT_DIR/rh5ah55.rs` from the robot file; Cargo reruns this when the file changes.
fn main() {
    dhgen::Builder::new().robot("../../robots/rh5ah55.toml").compile().unwrap();
}
