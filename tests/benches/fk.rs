//! Generated kinematics against the numeric products and a published peer, per robot, in one run.
//!
//! `cargo bench -p dhgen-tests --bench fk`; the README's Performance section gives the medians
//! and the ratios.
//!
//! - `fk/<robot>`: the generated `fk` (`base · T0n · tool`), the numeric oracle
//!   (`dhgen::numeric::Chain::fk_end`, a product of nalgebra DH matrices), a plain DH loop on
//!   `[[f64; 4]; 4]` arrays and a `k::SerialChain` built from the same table (setting the joint
//!   positions, then `end_transform`). For the PUMA 560, `trig_floor` is the time of the
//!   `sin_cos` calls alone that the generated `fk` makes, on the same inputs.
//! - `jacobian/<robot>`: the generated `jacobian`, the oracle's `Chain::jacobian` and
//!   `k::jacobian` (the same geometric Jacobian in frame 0).
//!
//! `tests/peers.rs` checks that the peers agree with the oracle to 1e-12.

#[path = "../peers/mod.rs"]
mod peers;

use criterion::{Criterion, criterion_group, criterion_main};
use dhgen_tests::{derive, oracle, root};
use peers::{ArrayChain, k_chain};
use std::hint::black_box;
use std::time::Duration;

macro_rules! robots {
    ($c:expr, $($name:ident),*) => {$(
        {
            let kin = derive(&root().join(concat!("robots/", stringify!($name), ".toml")));
            let params = kin.robot.defaults();
            let chain = oracle(&kin.robot, &params);
            let array = ArrayChain::new(&kin.robot, &params);
            let kc = k_chain(&kin.robot, &params, true);
            let q: [f64; generated::$name::DOF] = std::array::from_fn(|i| 0.3 + 0.17 * i as f64);
            let mut g = $c.benchmark_group(concat!("fk/", stringify!($name)));
            g.bench_function("generated", |b| b.iter(|| generated::$name::fk(black_box(&q))));
            if stringify!($name) == "puma560" {
                let q6: [f64; 6] = q[..].try_into().expect("six joints");
                g.bench_function("trig_floor", |b| b.iter(|| puma_trig(black_box(&q6))));
            }
            g.bench_function("nalgebra_product", |b| b.iter(|| chain.fk_end(black_box(&q))));
            g.bench_function("array_loop", |b| b.iter(|| array.fk(black_box(&q))));
            g.bench_function("k", |b| {
                b.iter(|| {
                    kc.set_joint_positions_unchecked(black_box(&q));
                    kc.end_transform()
                })
            });
            g.finish();

            // Without `[base]`: `k::jacobian` is then in frame 0, as the others.
            let kj = k_chain(&kin.robot, &params, false);
            let p = generated::$name::Params::DEFAULT;
            let mut g = $c.benchmark_group(concat!("jacobian/", stringify!($name)));
            g.bench_function("generated", |b| b.iter(|| generated::$name::jacobian(black_box(&q), black_box(&p))));
            g.bench_function("nalgebra_oracle", |b| b.iter(|| chain.jacobian(black_box(&q))));
            g.bench_function("k", |b| {
                b.iter(|| {
                    kj.set_joint_positions_unchecked(black_box(&q));
                    k::jacobian(&kj)
                })
            });
            g.finish();
        }
    )*};
}

/// The trigonometry of the PUMA 560's generated `fk`, alone: one `sin_cos` each of q1, q2,
/// q2 + q3, q4, q5 and q6 (`tests/peers.rs` checks that these are its calls), on inputs the
/// optimizer cannot see, every result kept.
#[inline]
fn puma_trig(q: &[f64; 6]) -> [(f64, f64); 6] {
    let [q1, q2, q3, q4, q5, q6] = *q;
    [q1.sin_cos(), q2.sin_cos(), (q2 + q3).sin_cos(), q4.sin_cos(), q5.sin_cos(), q6.sin_cos()]
}

fn fk(c: &mut Criterion) {
    robots!(c, rh5ah55, puma560, stanford, ur5, panda, planar3r, irb2400);
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(2)).measurement_time(Duration::from_secs(5));
    targets = fk
}
criterion_main!(benches);
