//! Generates, through `dhgen::Builder`, each set with its index:
//! - the modules of the random chains (`src/chains.rs`) into `$OUT_DIR/chains`: the long-chain
//!   tests and the scaling curve use them;
//! - the modules of every robot of `robots/` with the library's trigonometry
//!   (`Trig::Library`) into `$OUT_DIR/library`: `tests/trig.rs` checks them against the default
//!   modules of `generated/` (the module's own `sin_cos`) and the oracle.

use std::path::PathBuf;

include!("src/chains.rs");

fn main() {
    println!("cargo:rerun-if-changed=src/chains.rs");
    println!("cargo:rerun-if-changed=../robots");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("a build script has OUT_DIR"));
    let dir = out.join("chains");
    std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
    let chains: Vec<PathBuf> = CHAINS
        .into_iter()
        .map(|(n, general)| {
            let path = dir.join(format!("{}.toml", chain_name(n, general)));
            write(&path, &chain(n, general));
            path
        })
        .collect();
    compile_set(&mut dhgen::Builder::new(), &out, "chains", &chains);

    let mut robots: Vec<PathBuf> = std::fs::read_dir("../robots")
        .expect("robots/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    robots.sort();
    for path in &robots {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    compile_set(dhgen::Builder::new().trig(dhgen::emit::rust::Trig::Library), &out, "library", &robots);
}

/// Compiles the robot files `paths` with `builder` into `$OUT_DIR/<set>`, with their index, and
/// writes `$OUT_DIR/<set>_mod.rs`, which declares that index as `pub mod <set>`.
fn compile_set(builder: &mut dhgen::Builder, out: &std::path::Path, set: &str, paths: &[PathBuf]) {
    let dir = out.join(set);
    std::fs::create_dir_all(&dir).expect("OUT_DIR is writable");
    let mut kins = Vec::new();
    for path in paths {
        let robot = dhgen::Robot::from_file(path).unwrap_or_else(|e| panic!("{e}"));
        kins.push(dhgen::Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}")));
        builder.robot(path);
    }
    builder.out_dir(&dir).compile().unwrap_or_else(|e| panic!("{e}"));
    let refs: Vec<&dhgen::Kinematics> = kins.iter().collect();
    write(&dir.join("index.rs"), &dhgen::emit::rust::index(&refs));
    write(&out.join(format!("{set}_mod.rs")), &format!("#[path = {:?}]\npub mod {set};\n", dir.join("index.rs")));
}

fn write(path: &std::path::Path, text: &str) {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).expect("OUT_DIR is writable");
    }
}
