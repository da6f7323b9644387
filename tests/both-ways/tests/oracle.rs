//! Both ways in, against the numeric oracle and against the committed `generated/`.

use dhgen::Robot;
use dhgen::numeric::Chain;
use dhgen_both_ways::{OUT_DIR, via_build, via_macro};
use proptest::prelude::*;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn chain(name: &str) -> Chain {
    let robot = Robot::from_file(root().join(format!("robots/{name}.toml"))).unwrap();
    Chain::new(&robot, &robot.defaults()).unwrap()
}

fn close(a: &[[f64; 4]; 4], b: &nalgebra::Matrix4<f64>) -> bool {
    (0..4).all(|i| (0..4).all(|j| (a[i][j] - b[(i, j)]).abs() < 1e-12))
}

#[test]
fn build_rs_writes_exactly_what_generate_commits() {
    for name in ["rh5ah55", "puma560"] {
        let built = std::fs::read_to_string(Path::new(OUT_DIR).join(format!("{name}.rs"))).unwrap();
        let committed = std::fs::read_to_string(root().join(format!("generated/src/{name}.rs"))).unwrap();
        assert_eq!(built, committed, "{name}");
        let robot = Robot::from_file(root().join(format!("robots/{name}.toml"))).unwrap();
        assert_eq!(dhgen::emit::rust::module(&dhgen::Model::derive(&robot).unwrap()), committed);
    }
}

#[test]
fn build_rs_writes_what_the_settings_say() {
    let built = std::fs::read_to_string(Path::new(OUT_DIR).join("f32/rh5ah55.rs")).unwrap();
    let robot = Robot::from_file(root().join("robots/rh5ah55.toml")).unwrap();
    let settings = dhgen::Settings::new().with_f32(true).with_fold_params(true);
    assert_eq!(built, dhgen::emit::rust::module_with(&dhgen::Model::derive(&robot).unwrap(), &settings));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn scara_both_ways(q in prop::array::uniform4(-4.0..4.0f64)) {
        let want = chain("rh5ah55").fk(&q);
        prop_assert!(close(&via_build::rh5ah55::fk(&q), &want));
        prop_assert!(close(&via_macro::rh5ah55::fk(&q), &want));
        prop_assert_eq!(via_build::rh5ah55::object_in_4(&q), via_macro::rh5ah55::object_in_4(&q));
    }

    #[test]
    fn scara_f32_both_ways(q in prop::array::uniform4(-4.0..4.0f32)) {
        let want = chain("rh5ah55").fk(&q.map(f64::from));
        let (built, expanded) = (via_build::f32::rh5ah55::fk(&q), via_macro::f32::rh5ah55::fk(&q));
        prop_assert_eq!(built, expanded);
        prop_assert!((0..4).all(|i| (0..4).all(|j| (f64::from(built[i][j]) - want[(i, j)]).abs() < 1e-5)));
    }

    #[test]
    fn puma_both_ways(q in prop::array::uniform6(-4.0..4.0f64)) {
        let want = chain("puma560").fk(&q);
        prop_assert!(close(&via_build::puma560::fk(&q), &want));
        prop_assert!(close(&via_macro::puma560::fk(&q), &want));
    }
}
