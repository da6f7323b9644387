//! The batch functions, per configuration: `fk_many` in `f64` and `f32` (a batch of 1024),
//! beside the scalar `fk`, the const-table DH loop and `k`, for the PUMA 560, the UR5 and the
//! Panda, in one run.
//!
//! `cargo bench -p dhgen-tests --bench batch`; every figure is the time of one configuration
//! (criterion's throughput is one element a configuration). The README's Performance section
//! gives the medians and the ratios against the const-table loop of the same run.
//!
//! - `generated_fk`: the scalar `fk`, one configuration a call, over the same 1024;
//! - `fk_many_f64`, `fk_many_f64_portable`, `fk_many_f64_avx2`: `fk_many` as dispatched at run
//!   time (the AVX-512 body, eight lanes, where the CPU has AVX-512F and VL), and its portable
//!   and AVX2 (four lanes) bodies;
//! - `fk_many_f32`, `fk_many_f32_portable`, `fk_many_f32_avx2`: the same in `f32` (sixteen
//!   lanes dispatched on AVX-512, eight in the AVX2 body), from the test crate's `build.rs`;
//! - `const_table_loop`: `peers::fk_const`, the DH loop over a `const` table, one a call;
//! - `k`: a `k::SerialChain`, setting the joints and taking `end_transform`, one a call;
//! - `batch/panda_spheres`: the Panda with 59 points (the test crate's `spheres` sets),
//!   `points_many` in `f64` and `f32`, and each one's AVX2 body.

#[path = "../peers/mod.rs"]
mod peers;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dhgen_tests::generated::single;
use dhgen_tests::{derive, root};
use peers::{fk_const, k_chain, tables};
use std::hint::black_box;
use std::time::Duration;

/// The batch size.
const N: usize = 1024;

macro_rules! robots {
    ($c:expr, $($name:ident),*) => {$(
        {
            let kin = derive(&root().join(concat!("robots/", stringify!($name), ".toml")));
            let params = kin.robot.defaults();
            let kc = k_chain(&kin.robot, &params, true);
            const DOF: usize = generated::$name::DOF;
            let q: Vec<[f64; DOF]> = (0..N)
                .map(|k| std::array::from_fn(|i| ((k * 7 + i * 13) % 97) as f64 * 0.065 - 3.1))
                .collect();
            let q32: Vec<[f32; DOF]> = q.iter().map(|q| q.map(|x| x as f32)).collect();
            let mut out = vec![[[0.0; 4]; 4]; N];
            let mut out32 = vec![[[0.0f32; 4]; 4]; N];
            let mut g = $c.benchmark_group(concat!("batch/", stringify!($name)));
            g.throughput(Throughput::Elements(N as u64));
            g.bench_function("generated_fk", |b| {
                b.iter(|| {
                    for (q, o) in black_box(&q).iter().zip(out.iter_mut()) {
                        *o = generated::$name::fk(q);
                    }
                })
            });
            g.bench_function("fk_many_f64", |b| b.iter(|| generated::$name::fk_many(black_box(&q), &mut out)));
            g.bench_function("fk_many_f64_portable", |b| {
                b.iter(|| generated::$name::fk_many_portable(black_box(&q), &mut out))
            });
            if dhgen_tests::avx2() {
                g.bench_function("fk_many_f64_avx2", |b| {
                    // SAFETY: the CPU has AVX2 and FMA.
                    b.iter(|| unsafe { generated::$name::fk_many_avx2(black_box(&q), &mut out) })
                });
                g.bench_function("fk_many_f32_avx2", |b| {
                    // SAFETY: as above.
                    b.iter(|| unsafe { single::$name::fk_many_avx2(black_box(&q32), &mut out32) })
                });
            }
            g.bench_function("fk_many_f32", |b| b.iter(|| single::$name::fk_many(black_box(&q32), &mut out32)));
            g.bench_function("fk_many_f32_portable", |b| {
                b.iter(|| single::$name::fk_many_portable(black_box(&q32), &mut out32))
            });
            g.bench_function("const_table_loop", |b| {
                b.iter(|| {
                    for (q, o) in black_box(&q).iter().zip(out.iter_mut()) {
                        *o = fk_const(&tables::$name::TABLE, q);
                    }
                })
            });
            g.bench_function("k", |b| {
                b.iter(|| {
                    for (q, o) in black_box(&q).iter().zip(out.iter_mut()) {
                        kc.set_joint_positions_unchecked(q);
                        let t = kc.end_transform().to_homogeneous();
                        *o = std::array::from_fn(|i| std::array::from_fn(|j| t[(i, j)]));
                    }
                })
            });
            g.finish();
            black_box((&out, &out32));
        }
    )*};
}

/// The Panda with 59 points (VAMP's count of collision spheres): `points_many` in `f64` (as
/// dispatched, its portable and its AVX2 body) and in `f32` (as dispatched, and its AVX2 body),
/// per configuration.
fn spheres(c: &mut Criterion) {
    use dhgen_tests::generated::{spheres::panda_spheres as g, spheres_single::panda_spheres as s};
    let q: Vec<[f64; 7]> =
        (0..N).map(|k| std::array::from_fn(|i| ((k * 7 + i * 13) % 97) as f64 * 0.065 - 3.1)).collect();
    let q32: Vec<[f32; 7]> = q.iter().map(|q| q.map(|x| x as f32)).collect();
    let mut out = vec![[[0.0; 3]; 59]; N];
    let mut out32 = vec![[[0.0f32; 3]; 59]; N];
    let mut group = c.benchmark_group("batch/panda_spheres");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function("points_many_f64", |b| b.iter(|| g::points_many(black_box(&q), &mut out)));
    group.bench_function("points_many_f32", |b| b.iter(|| s::points_many(black_box(&q32), &mut out32)));
    group.bench_function("points_many_f64_portable", |b| b.iter(|| g::points_many_portable(black_box(&q), &mut out)));
    if dhgen_tests::avx2() {
        // SAFETY: the CPU has AVX2 and FMA.
        group.bench_function("points_many_f64_avx2", |b| {
            b.iter(|| unsafe { g::points_many_avx2(black_box(&q), &mut out) })
        });
        // SAFETY: as above.
        group.bench_function("points_many_f32_avx2", |b| {
            b.iter(|| unsafe { s::points_many_avx2(black_box(&q32), &mut out32) })
        });
    }
    group.finish();
    black_box((&out, &out32));
}

fn batch(c: &mut Criterion) {
    robots!(c, puma560, ur5, panda);
    spheres(c);
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = batch
}
criterion_main!(benches);
