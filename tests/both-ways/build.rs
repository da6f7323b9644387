fn main() {
    dhgen::Builder::new().robot("../../robots/rh5ah55.toml").robot("../../robots/puma560.toml").compile().unwrap();
    // The same settings as `via_macro::f32` gives `dh_robot!`.
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").unwrap()).join("f32");
    dhgen::Builder::new()
        .robot("../../robots/rh5ah55.toml")
        .out_dir(out)
        .settings(dhgen::Settings::new().with_f32(true).with_fold_params(true))
        .compile()
        .unwrap();
}
