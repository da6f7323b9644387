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
//!   `points_many` in `f64` and `f32`, and each one's AVX2 body;
//! - `batch/scaling`: `fk_many` and the scalar `fk` of the random chains of 8, 16 and 32 joints
//!   (both families of `tests/src/chains.rs`), per configuration: the scaling line;
//! - then, side by side (`batch/side_by_side`, not a criterion group): the const-table loop,
//!   the scalar `fk` and `fk_many` in `f64` and `f32`, taking turns for 31 rounds of 10 ms a
//!   row, with the median, least and greatest ratio against the loop over the rounds.

#[path = "../peers/mod.rs"]
mod peers;

use criterion::{Criterion, Throughput, criterion_group};
use dhgen_tests::generated::single;
use dhgen_tests::{derive, root};
use peers::{fk_const, k_chain, tables};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// The batch size.
const N: usize = 1024;

/// The `N` configurations every row times: each joint through [-3.1, 3.2], in a pattern the
/// compiler cannot fold.
fn configs<const D: usize>() -> Vec<[f64; D]> {
    (0..N).map(|k| std::array::from_fn(|i| ((k * 7 + i * 13) % 97) as f64 * 0.065 - 3.1)).collect()
}

macro_rules! robots {
    ($c:expr, $($name:ident),*) => {$(
        {
            let kin = derive(&root().join(concat!("robots/", stringify!($name), ".toml")));
            let params = kin.robot.defaults();
            let kc = k_chain(&kin.robot, &params, true);
            const DOF: usize = generated::$name::DOF;
            let q: Vec<[f64; DOF]> = configs();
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
    let q: Vec<[f64; 7]> = configs();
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

/// The scaling line: `fk_many` (dispatched) of the random chains of 8, 16 and 32 joints
/// (`tests/src/chains.rs`, both families), per configuration, beside their scalar `fk` one a
/// call.
fn scaling(c: &mut Criterion) {
    use dhgen_tests::generated::chains;
    let mut g = c.benchmark_group("batch/scaling");
    g.throughput(Throughput::Elements(N as u64));
    macro_rules! chains {
        ($($m:ident),*) => {$(
            {
                const DOF: usize = chains::$m::DOF;
                let q: Vec<[f64; DOF]> = configs();
                let mut out = vec![[[0.0; 4]; 4]; N];
                g.bench_function(concat!("fk_many/", stringify!($m)), |b| {
                    b.iter(|| chains::$m::fk_many(black_box(&q), &mut out))
                });
                g.bench_function(concat!("fk/", stringify!($m)), |b| {
                    b.iter(|| {
                        for (q, o) in black_box(&q).iter().zip(out.iter_mut()) {
                            *o = chains::$m::fk(q);
                        }
                    })
                });
                black_box(&out);
            }
        )*};
    }
    chains!(chain8, chain16, chain32, chain8g, chain16g, chain32g);
    g.finish();
}

fn batch(c: &mut Criterion) {
    robots!(c, puma560, ur5, panda);
    spheres(c);
    scaling(c);
}

/// Rounds of the side-by-side comparison, and how long each row runs in a round.
const ROUNDS: usize = 31;
const ROUND: Duration = Duration::from_millis(10);

/// The time of one configuration of `run` (which does `N`), over as many runs as fill `ROUND`.
fn per_config(run: &mut dyn FnMut()) -> f64 {
    let start = Instant::now();
    let mut runs = 0u32;
    while start.elapsed() < ROUND {
        run();
        runs += 1;
    }
    start.elapsed().as_secs_f64() * 1e9 / f64::from(runs) / N as f64
}

/// The median, least and greatest of `x`.
fn spread(mut x: Vec<f64>) -> (f64, f64, f64) {
    x.sort_by(f64::total_cmp);
    (x[x.len() / 2], x[0], x[x.len() - 1])
}

/// The ratios against the const-table loop side by side: the const-table loop, the scalar `fk`
/// and `fk_many` in `f64` and `f32` (as dispatched) take turns, round after round, so that
/// each ratio is of two rows timed within milliseconds of each other, on the same state of a
/// noisy machine (criterion's groups above time each row over seconds, one after the other).
/// Prints each row's median time a configuration, and the median, least and greatest of the
/// rounds' ratios.
macro_rules! side_by_side {
    ($($name:ident),*) => {$(
        {
            const DOF: usize = generated::$name::DOF;
            let q: Vec<[f64; DOF]> = configs();
            let q32: Vec<[f32; DOF]> = q.iter().map(|q| q.map(|x| x as f32)).collect();
            let (mut loop_out, mut fk_out, mut many_out) =
                (vec![[[0.0; 4]; 4]; N], vec![[[0.0; 4]; 4]; N], vec![[[0.0; 4]; 4]; N]);
            let mut out32 = vec![[[0.0f32; 4]; 4]; N];
            let mut times = [const { Vec::new() }; 4];
            for _ in 0..ROUNDS {
                let rows: [&mut dyn FnMut(); 4] = [
                    &mut || {
                        for (q, o) in black_box(&q).iter().zip(loop_out.iter_mut()) {
                            *o = fk_const(&tables::$name::TABLE, q);
                        }
                    },
                    &mut || {
                        for (q, o) in black_box(&q).iter().zip(fk_out.iter_mut()) {
                            *o = generated::$name::fk(q);
                        }
                    },
                    &mut || generated::$name::fk_many(black_box(&q), &mut many_out),
                    &mut || single::$name::fk_many(black_box(&q32), &mut out32),
                ];
                for (row, run) in rows.into_iter().enumerate() {
                    times[row].push(per_config(run));
                }
            }
            black_box((&loop_out, &fk_out, &many_out, &out32));
            let names = ["const-table loop", "scalar fk", "fk_many f64", "fk_many f32"];
            for (row, name) in names.iter().enumerate() {
                let (t, lo, hi) = spread(times[row].clone());
                let ratios = times[0].iter().zip(&times[row]).map(|(c, x)| c / x).collect();
                let (r, rlo, rhi) = spread(ratios);
                println!(
                    "side by side {:<8} {name:<16} {t:7.2} ns ({lo:.2}-{hi:.2})  const / this {r:5.2}x ({rlo:.2}-{rhi:.2})",
                    stringify!($name)
                );
            }
        }
    )*};
}

/// Whether this run times `name`: no filter among the arguments, or one that `name` contains
/// (as criterion filters its benchmarks); never in `cargo test`'s quick run (`--test`).
fn selected(name: &str) -> bool {
    // Criterion's options that take a value (`--measurement-time 3`): the value is no filter.
    const VALUED: [&str; 14] = [
        "--warm-up-time",
        "--measurement-time",
        "--sample-size",
        "--save-baseline",
        "--baseline",
        "--baseline-lenient",
        "--load-baseline",
        "--noise-threshold",
        "--confidence-level",
        "--significance-level",
        "--nresamples",
        "--profile-time",
        "--output-format",
        "--color",
    ];
    let mut filters = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--test" | "--list" => return false,
            a if VALUED.contains(&a) => {
                args.next();
            }
            a if a.starts_with('-') => {}
            _ => filters.push(arg),
        }
    }
    filters.is_empty() || filters.iter().any(|f| name.contains(f.as_str()))
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = batch
}

fn main() {
    benches();
    if selected("batch/side_by_side") {
        println!("\nSide by side: {ROUNDS} rounds of {} ms a row, per configuration (batch of {N})", ROUND.as_millis());
        side_by_side!(puma560, ur5, panda);
    }
    Criterion::default().configure_from_args().final_summary();
}
