//! The scaling curve: random serial chains of 2 to 32 joints (`dhgen_tests::CHAINS`), derived
//! and emitted, with the derivation time, the size of `T0n`, the operation count of the
//! generated `fk` and its run time (the module the build script generated), beside a plain
//! array DH loop.
//!
//! `cargo run --release -p dhgen-tests --example scaling [-- OUT.svg]` prints a table
//! (Markdown) and, given a path, draws the curve as an SVG (log scale).
//!
//! Two families: α in {0, ±π/2} (the arms of practice) and α an arbitrary real, where expanded
//! entries would swell geometrically; dhgen names a frame's entries once they pass
//! `NAME_TERMS` terms, so that both stay linear.

#[path = "../peers/mod.rs"]
mod peers;

use dhgen::{Kinematics, Robot};
use dhgen_tests::generated::chains::ROBOTS;
use dhgen_tests::{CHAINS, chain, chain_name};
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// One point of the curve.
struct Point {
    n: usize,
    general: bool,
    /// Derivation (parse, every T0i), emission of `fk` alone, terms of T0n, `fk` operations,
    /// frames named, generated `fk` time, array-loop time.
    result: Result<Measured, String>,
}

struct Measured {
    derive: Duration,
    emit: Duration,
    terms: usize,
    ops: usize,
    named: usize,
    fk: Duration,
    array: Duration,
}

/// The best per-call time of `f` over a few batches.
fn time_per_call(mut f: impl FnMut()) -> Duration {
    let calls = 20_000u32;
    (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..calls {
                f();
            }
            t.elapsed() / calls
        })
        .min()
        .expect("batches")
}

fn measure(n: usize, general: bool) -> Point {
    let text = chain(n, general);
    let robot = Robot::from_toml(&text, "chain.toml").expect("a valid chain");
    // The best of three derivations (the first warms the allocator).
    let mut best = None;
    for _ in 0..3 {
        let t = Instant::now();
        let kin = Kinematics::derive(&robot);
        let d = t.elapsed();
        best = match (best, kin) {
            (None, Ok(k)) => Some(Ok((d, k))),
            (Some(Ok((b, k))), Ok(_)) => Some(Ok((d.min(b), k))),
            (_, Err(e)) => Some(Err(e.to_string())),
            (Some(Err(e)), _) => Some(Err(e)),
        };
    }
    let result = best.expect("derived").and_then(|(derive, kin)| {
        let terms: usize = kin.end().entries().map(|e| e.term_count()).sum();
        let opts = dhgen::Settings::new().with_fk_all(false).with_frames(false).with_jacobian(false).with_ik(false);
        // The emitter reads the whole model (Jacobians and IK too), derived once, untimed.
        let model = dhgen::Model::derive(&robot).map_err(|e| e.to_string())?;
        let t = Instant::now();
        let source = dhgen::emit::rust::module_with(&model, &opts);
        let emit = t.elapsed();
        let ops = dhgen::emit::stats::source_stats(&source)
            .map_err(|e| e.to_string())?
            .iter()
            .find(|f| f.name == "fk_with")
            .map_or(0, |f| f.ops());
        let name = chain_name(n, general);
        let entry = ROBOTS.iter().find(|r| r.name == name).ok_or("not generated")?;
        let params = robot.defaults();
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.17 * i as f64).collect();
        let fk = time_per_call(|| {
            black_box((entry.fk)(black_box(&q), black_box(&params)));
        });
        let array = peers::ArrayChain::new(&robot, &params);
        let array = time_per_call(|| {
            black_box(array.fk(black_box(&q)));
        });
        Ok(Measured { derive, emit, terms, ops, named: kin.named_frames().len(), fk, array })
    });
    Point { n, general, result }
}

fn svg(points: &[Point]) -> String {
    let (w, h, left, bottom) = (640.0, 420.0, 70.0, 50.0);
    let x = |n: usize| left + (n as f64).log2() / 5.0 * (w - left - 20.0);
    // y: log10 of seconds, from 10 ns to 10 s.
    let y = |secs: f64| h - bottom - (secs.log10() + 8.0) / 9.0 * (h - bottom - 60.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let labels = ["10 ns", "100 ns", "1 µs", "10 µs", "100 µs", "1 ms", "10 ms", "100 ms", "1 s", "10 s"];
    for (k, label) in labels.iter().enumerate() {
        let yy = y(10f64.powi(k as i32 - 8));
        let _ = writeln!(
            s,
            "<line x1=\"{left}\" y1=\"{yy:.1}\" x2=\"{}\" y2=\"{yy:.1}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{label}</text>",
            w - 20.0,
            left - 6.0,
            yy + 4.0
        );
    }
    for n in [2, 4, 8, 16, 32] {
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{n}</text>", x(n), h - bottom + 18.0);
    }
    let _ = writeln!(s, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">joints</text>", (w + left) / 2.0, h - 8.0);
    let series: [(bool, bool, &str, &str); 4] = [
        (false, false, "#1f77b4", "derivation, alpha in {0, ±pi/2}"),
        (true, false, "#d62728", "derivation, alpha arbitrary"),
        (false, true, "#1f77b4", "generated fk, alpha in {0, ±pi/2}"),
        (true, true, "#d62728", "generated fk, alpha arbitrary"),
    ];
    for (k, (general, run, colour, name)) in series.iter().enumerate() {
        let value = |m: &Measured| if *run { m.fk.as_secs_f64() } else { m.derive.as_secs_f64() };
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.general == *general)
            .filter_map(|p| p.result.as_ref().ok().map(|m| (x(p.n), y(value(m)))))
            .collect();
        let dash = if *run { " stroke-dasharray=\"6 4\"" } else { "" };
        let line: Vec<String> = pts.iter().map(|(a, b)| format!("{a:.1},{b:.1}")).collect();
        let _ = writeln!(
            s,
            "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"{dash} points=\"{}\"/>",
            line.join(" ")
        );
        for (a, b) in &pts {
            let _ = writeln!(s, "<circle cx=\"{a:.1}\" cy=\"{b:.1}\" r=\"3\" fill=\"{colour}\"/>");
        }
        let ly = 30.0 + 16.0 * k as f64;
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{colour}\" stroke-width=\"2\"{dash}/><text x=\"{}\" y=\"{}\">{name}</text>",
            left + 10.0,
            left + 40.0,
            left + 46.0,
            ly + 4.0
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"14\" text-anchor=\"middle\">dhgen: time to derive every T0i, and generated fk run time</text>\n</svg>",
        (w + left) / 2.0
    );
    s
}

fn main() {
    let mut points = Vec::new();
    println!(
        "| joints | α | derive every T0i | emit `fk` | terms of T0n | frames named | `fk` ops | `fk` | array loop |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (n, general) in CHAINS {
        let p = measure(n, general);
        let family = if general { "arbitrary" } else { "0, ±π/2" };
        match &p.result {
            Ok(m) => println!(
                "| {n} | {family} | {:.2} ms | {:.2} ms | {} | {} | {} | {:.0} ns | {:.0} ns |",
                m.derive.as_secs_f64() * 1e3,
                m.emit.as_secs_f64() * 1e3,
                m.terms,
                m.named,
                m.ops,
                m.fk.as_secs_f64() * 1e9,
                m.array.as_secs_f64() * 1e9
            ),
            Err(why) => println!("| {n} | {family} | {why} | | | | | | |"),
        }
        points.push(p);
    }
    if let Some(path) = std::env::args().nth(1) {
        std::fs::write(&path, svg(&points)).expect("the SVG is written");
        eprintln!("wrote {path}");
    }
}
