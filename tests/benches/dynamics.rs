//! Generated dynamics against the numeric oracle (`dhgen::dynamics::Dynamics`, a plain
//! recursive Newton–Euler in frame 0 on nalgebra vectors), side by side in one run.
//!
//! `cargo bench -p dhgen-tests --bench dynamics`. For the Panda, the PUMA 560 and the UR5 (the
//! robots of `robots/` with inertial data): `inverse_dynamics` (`τ` at a state where every
//! velocity and acceleration is non-zero), and `mass_matrix` (the generated one runs one
//! customized recursion a column, each specialized to `q̇ = 0`, `q̈ = eₖ`; the oracle runs its
//! whole recursion `n + 1` times). And the batch functions: `inverse_dynamics_many`,
//! `mass_matrix_many` and `forward_dynamics_many` on 1024 states against the scalar functions in a loop over the same
//! states (criterion's throughput: time per state). And `forward_dynamics` against the oracle's
//! articulated-body algorithm and against the generated `M` and `c + g` with nalgebra's
//! Cholesky; `inverse_dynamics_derivatives`, `forward_dynamics_derivatives` and `coriolis_matrix` beside τ (the oracle's
//! central differences of `∂τ/∂q` too). `tests/peers/pinocchio/run.sh` times Pinocchio's
//! RNEA, CRBA, ABA and `computeRNEADerivatives` for the Panda at the states of the batch
//! group, to read beside these.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dhgen::Robot;
use dhgen::dynamics::Dynamics;
use std::hint::black_box;

fn oracle(name: &str) -> Dynamics {
    let robot = Robot::from_file(dhgen_tests::root().join(format!("robots/{name}.toml"))).unwrap();
    Dynamics::new(&robot, &robot.defaults()).unwrap()
}

/// A state `(q, q̇, q̈)` with no zero entry.
fn state<const N: usize>() -> ([f64; N], [f64; N], [f64; N]) {
    (
        std::array::from_fn(|i| 0.3 - 0.17 * i as f64),
        std::array::from_fn(|i| 0.5 + 0.1 * i as f64),
        std::array::from_fn(|i| -0.4 + 0.2 * i as f64),
    )
}

macro_rules! inverse_dynamics {
    ($g:expr, $m:ident, $n:literal) => {{
        let (q, qd, qdd) = state::<$n>();
        let d = oracle(stringify!($m));
        $g.bench_function(concat!(stringify!($m), "_generated"), |b| {
            b.iter(|| generated::$m::inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        $g.bench_function(concat!(stringify!($m), "_oracle"), |b| {
            b.iter(|| d.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
    }};
}

/// The generated `forward_dynamics` (one body for `M` and `c + g`, an unrolled `L D Lᵀ`)
/// against the oracle's articulated-body algorithm, and against the generated `mass_matrix` and
/// `inverse_dynamics` at `q̈ = 0` with a dense Cholesky over them (what a user without it would
/// write), at the torques of the state's `q̈`.
macro_rules! forward_dynamics {
    ($g:expr, $m:ident, $n:literal) => {{
        use generated::$m as m;
        let (q, qd, qdd) = state::<$n>();
        let tau = m::inverse_dynamics(&q, &qd, &qdd);
        let d = oracle(stringify!($m));
        $g.bench_function(concat!(stringify!($m), "_generated"), |b| {
            b.iter(|| m::forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
        });
        $g.bench_function(concat!(stringify!($m), "_two_calls_cholesky"), |b| {
            b.iter(|| {
                let mass = m::mass_matrix(black_box(&q));
                let h = m::inverse_dynamics(black_box(&q), black_box(&qd), &[0.0; $n]);
                let mass = nalgebra::SMatrix::<f64, $n, $n>::from_fn(|i, j| mass[i][j]);
                let rhs = nalgebra::SVector::<f64, $n>::from_fn(|i, _| tau[i] - h[i]);
                mass.cholesky().map(|c| c.solve(&rhs))
            })
        });
        $g.bench_function(concat!(stringify!($m), "_oracle"), |b| {
            b.iter(|| d.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
        });
    }};
}

/// The generated `inverse_dynamics_derivatives` (`∂τ/∂q`, `∂τ/∂q̇`) and `coriolis_matrix`,
/// beside the generated `inverse_dynamics` at the same state (the cost of τ itself, the
/// baseline), and the oracle's central differences (`4n` of its Newton–Euler runs: what a user
/// without the derivatives would do).
macro_rules! derivatives {
    ($g:expr, $m:ident, $n:literal) => {{
        use generated::$m as m;
        let (q, qd, qdd) = state::<$n>();
        let d = oracle(stringify!($m));
        $g.bench_function(concat!(stringify!($m), "_generated"), |b| {
            b.iter(|| m::inverse_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        $g.bench_function(concat!(stringify!($m), "_tau"), |b| {
            b.iter(|| m::inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        $g.bench_function(concat!(stringify!($m), "_forward_dynamics_derivatives"), |b| {
            b.iter(|| m::forward_dynamics_derivatives(black_box(&q), black_box(&qd), black_box(&qdd)))
        });
        $g.bench_function(concat!(stringify!($m), "_coriolis_matrix"), |b| {
            b.iter(|| m::coriolis_matrix(black_box(&q), black_box(&qd)))
        });
        $g.bench_function(concat!(stringify!($m), "_oracle_differences"), |b| {
            b.iter(|| {
                let h = 1e-6;
                let mut out = [[0.0; $n]; $n];
                for j in 0..$n {
                    let (mut up, mut down) = (q, q);
                    up[j] += h;
                    down[j] -= h;
                    let (a, b) = (d.inverse_dynamics(&up, &qd, &qdd), d.inverse_dynamics(&down, &qd, &qdd));
                    for i in 0..$n {
                        out[i][j] = (a[i] - b[i]) / (2.0 * h);
                    }
                }
                out
            })
        });
    }};
}

macro_rules! mass_matrix {
    ($g:expr, $m:ident, $n:literal) => {{
        let (q, _, _) = state::<$n>();
        let d = oracle(stringify!($m));
        $g.bench_function(concat!(stringify!($m), "_generated"), |b| {
            b.iter(|| generated::$m::mass_matrix(black_box(&q)))
        });
        $g.bench_function(concat!(stringify!($m), "_oracle"), |b| b.iter(|| d.mass_matrix(black_box(&q))));
    }};
}

/// The number of states of a batch.
const BATCH: usize = 1024;

/// A batch's joint values, rates or accelerations, one row a state.
type Column<const N: usize> = Vec<[f64; N]>;

/// `BATCH` states `(q, q̇, q̈)`, all different.
fn states<const N: usize>() -> (Column<N>, Column<N>, Column<N>) {
    let at = |k: usize, i: usize, w: f64| ((k * 7 + i * 13) % 97) as f64 * w - 48.0 * w;
    (
        (0..BATCH).map(|k| std::array::from_fn(|i| at(k, i, 0.065))).collect(),
        (0..BATCH).map(|k| std::array::from_fn(|i| at(k + 3, i, 0.02))).collect(),
        (0..BATCH).map(|k| std::array::from_fn(|i| at(k + 5, i, 0.04))).collect(),
    )
}

macro_rules! batch {
    ($g:expr, $m:ident, $n:literal) => {{
        use generated::$m as m;
        let (q, qd, qdd) = states::<$n>();
        let mut tau = vec![[0.0; $n]; BATCH];
        let mut mass = vec![[[0.0; $n]; $n]; BATCH];
        $g.bench_function(concat!(stringify!($m), "_tau_many"), |b| {
            b.iter(|| m::inverse_dynamics_many(black_box(&q), black_box(&qd), black_box(&qdd), &mut tau))
        });
        $g.bench_function(concat!(stringify!($m), "_tau_scalar"), |b| {
            b.iter(|| {
                for (k, t) in tau.iter_mut().enumerate() {
                    *t = m::inverse_dynamics(black_box(&q[k]), black_box(&qd[k]), black_box(&qdd[k]));
                }
            })
        });
        $g.bench_function(concat!(stringify!($m), "_mass_many"), |b| {
            b.iter(|| m::mass_matrix_many(black_box(&q), &mut mass))
        });
        $g.bench_function(concat!(stringify!($m), "_mass_scalar"), |b| {
            b.iter(|| {
                for (k, x) in mass.iter_mut().enumerate() {
                    *x = m::mass_matrix(black_box(&q[k]));
                }
            })
        });
        // The forward dynamics, the states' q̈ taken as torques.
        let mut qdd_out = vec![[0.0; $n]; BATCH];
        $g.bench_function(concat!(stringify!($m), "_forward_many"), |b| {
            b.iter(|| m::forward_dynamics_many(black_box(&q), black_box(&qd), black_box(&qdd), &mut qdd_out))
        });
        $g.bench_function(concat!(stringify!($m), "_forward_scalar"), |b| {
            b.iter(|| {
                for (k, x) in qdd_out.iter_mut().enumerate() {
                    *x = m::forward_dynamics(black_box(&q[k]), black_box(&qd[k]), black_box(&qdd[k]));
                }
            })
        });
        black_box((&tau, &mass, &qdd_out));
    }};
}

fn dynamics(c: &mut Criterion) {
    let mut g = c.benchmark_group("dynamics/inverse_dynamics");
    inverse_dynamics!(g, panda, 7);
    inverse_dynamics!(g, puma560, 6);
    inverse_dynamics!(g, ur5, 6);
    g.finish();
    let mut g = c.benchmark_group("dynamics/forward_dynamics");
    forward_dynamics!(g, panda, 7);
    forward_dynamics!(g, puma560, 6);
    forward_dynamics!(g, ur5, 6);
    g.finish();
    let mut g = c.benchmark_group("dynamics/derivatives");
    derivatives!(g, panda, 7);
    derivatives!(g, puma560, 6);
    derivatives!(g, ur5, 6);
    g.finish();
    let mut g = c.benchmark_group("dynamics/mass_matrix");
    mass_matrix!(g, panda, 7);
    mass_matrix!(g, puma560, 6);
    mass_matrix!(g, ur5, 6);
    g.finish();
    let mut g = c.benchmark_group("dynamics/batch");
    g.throughput(Throughput::Elements(BATCH as u64));
    batch!(g, panda, 7);
    batch!(g, puma560, 6);
    batch!(g, ur5, 6);
    g.finish();
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
