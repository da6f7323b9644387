//! Any bytes as a robot file: `Ok` or located errors, never a panic; a valid robot derives,
//! emits Rust and prints.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match dhgen::Robot::from_toml(text, "fuzz.toml") {
        Ok(robot) => {
            if let Ok(mut kin) = dhgen::Kinematics::derive(&robot) {
                let _ = dhgen::emit::rust::module(&kin);
                let _ = dhgen::emit::text::show(&mut kin);
            }
        }
        Err(d) => {
            assert!(!d.items.is_empty());
            let _ = d.to_string();
        }
    }
});
