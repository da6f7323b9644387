//! Any text as an expression: parsed or a located error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(f) = dhgen::robot::Formula::parse(text, 0) {
        let _ = f.eval(&|_| Some(1.0));
    }
});
