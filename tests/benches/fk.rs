//! Generated forward kinematics against the numeric nalgebra product, per robot, in one run.
//!
//! `cargo bench -p dhgen-tests --bench fk`; the README's Performance section gives the ratios.

use criterion::{Criterion, criterion_group, criterion_main};
use dhgen_tests::{derive, oracle, root};
use std::hint::black_box;

macro_rules! robots {
    ($c:expr, $($name:ident),*) => {$(
        {
            let kin = derive(&root().join(concat!("robots/", stringify!($name), ".toml")));
            let chain = oracle(&kin.robot, &kin.robot.defaults());
            let q: [f64; generated::$name::DOF] = std::array::from_fn(|i| 0.3 + 0.17 * i as f64);
            let mut g = $c.benchmark_group(concat!("fk/", stringify!($name)));
            g.bench_function("generated", |b| b.iter(|| generated::$name::fk(black_box(&q))));
            g.bench_function("nalgebra_product", |b| b.iter(|| chain.fk(black_box(&q))));
            g.finish();
        }
    )*};
}

fn fk(c: &mut Criterion) {
    robots!(c, rh5ah55, puma560, stanford, ur5, panda);
}

criterion_group!(benches, fk);
criterion_main!(benches);
