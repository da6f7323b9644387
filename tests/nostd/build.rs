fn main() {
    dhgen::Builder::new()
        .robot("../../robots/puma560.toml")
        .robot("../../robots/rh5ah55.toml")
        .no_std(true)
        .compile()
        .unwrap();
    dhgen::Builder::new()
        .robot("../../robots/rh5ah55.toml")
        .out_dir(std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("f32"))
        .no_std(true)
        .f32(true)
        .fold_params(true)
        .compile()
        .unwrap();
}
