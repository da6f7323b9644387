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
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("a build script has OUT_DIR")).join("chains");
    std::fs::create_dir_all(&out).expect("OUT_DIR is writable");
    let mut builder = dhgen::Builder::new();
    builder.out_dir(&out);
    let mut kins = Vec::new();
    for (n, general) in CHAINS {
        let path = out.join(format!("{}.toml", chain_name(n, general)));
        let text = chain(n, general);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            std::fs::write(&path, &text).expect("OUT_DIR is writable");
        }
        let robot = dhgen::Robot::from_toml(&text, &path.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
        kins.push(dhgen::Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}")));
        builder.robot(&path);
    }
    builder.compile().unwrap_or_else(|e| panic!("{e}"));
    let refs: Vec<&dhgen::Kinematics> = kins.iter().collect();
    write(&out.join("index.rs"), &dhgen::emit::rust::index(&refs));
    write(&out.join("../chains_mod.rs"), &format!("#[path = {:?}]\npub mod chains;\n", out.join("index.rs")));
    library(&out.join("../library"));
}

/// The robots of `robots/` with `Trig::Library`, and their index, into `out`.
fn library(out: &std::path::Path) {
    println!("cargo:rerun-if-changed=../robots");
    std::fs::create_dir_all(out).expect("OUT_DIR is writable");
    let mut files: Vec<PathBuf> = std::fs::read_dir("../robots")
        .expect("robots/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    let mut builder = dhgen::Builder::new();
    builder.out_dir(out).trig(dhgen::emit::rust::Trig::Library);
    let mut kins = Vec::new();
    for path in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let robot = dhgen::Robot::from_file(path).unwrap_or_else(|e| panic!("{e}"));
        kins.push(dhgen::Kinematics::derive(&robot).unwrap_or_else(|e| panic!("{e}")));
        builder.robot(path);
    }
    builder.compile().unwrap_or_else(|e| panic!("{e}"));
    let refs: Vec<&dhgen::Kinematics> = kins.iter().collect();
    write(&out.join("index.rs"), &dhgen::emit::rust::index(&refs));
    write(&out.join("../library_mod.rs"), &format!("#[path = {:?}]\npub mod library;\n", out.join("index.rs")));
}

fn write(path: &std::path::Path, text: &str) {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).expect("OUT_DIR is writable");
    }
}
