//! Derivation time per robot: parse, derive and simplify every T0i; the inverse kinematics; the
//! whole model; the model and its Rust module (FK, frames, Jacobians, IK); and everything, the
//! LaTeX report included.
//!
//! `cargo bench -p dhgen --bench derive`.

use criterion::{Criterion, criterion_group, criterion_main};
use dhgen::{Kinematics, Model, Robot};
use std::hint::black_box;
use std::path::Path;

fn derive(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    for path in files.iter().filter(|p| p.extension().is_some_and(|e| e == "toml")) {
        let text = std::fs::read_to_string(path).unwrap();
        let robot = Robot::from_toml(&text, "bench").unwrap();
        let mut g = c.benchmark_group(format!("derive/{}", robot.name));
        g.bench_function("parse+fk", |b| {
            b.iter(|| Kinematics::derive(&Robot::from_toml(black_box(&text), "bench").unwrap()).unwrap())
        });
        g.bench_function("parse+fk+ik", |b| {
            b.iter(|| {
                let mut kin = Kinematics::derive(&Robot::from_toml(black_box(&text), "bench").unwrap()).unwrap();
                dhgen::ik::Ik::derive(&mut kin)
            })
        });
        g.bench_function("parse+model", |b| {
            b.iter(|| Model::derive(&Robot::from_toml(black_box(&text), "bench").unwrap()).unwrap())
        });
        g.bench_function("parse+model+rust", |b| {
            b.iter(|| {
                let model = Model::derive(&Robot::from_toml(black_box(&text), "bench").unwrap()).unwrap();
                dhgen::emit::rust::module(&model)
            })
        });
        g.bench_function("everything", |b| {
            b.iter(|| {
                // Derived once for both, as `dhgen generate` does.
                let model = Model::derive(&Robot::from_toml(black_box(&text), "bench").unwrap()).unwrap();
                let rust = dhgen::emit::rust::module(&model);
                let report = dhgen::emit::latex::report(&model, dhgen::emit::latex::Lang::En);
                (rust, report)
            })
        });
        g.finish();
    }
}

criterion_group!(benches, derive);
criterion_main!(benches);
