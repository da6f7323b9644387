fn main() {
    dhgen::Builder::new().robot("../../robots/rh5ah55.toml").robot("../../robots/puma560.toml").compile().unwrap();
}
