//! The scaling curve: random serial chains of 2 to 32 joints (`dhgen_tests::CHAINS`), derived
//! and emitted, with the derivation time, the size of `T0n`, the operation count of the
//! generated `fk` and its run time (the module the build script generated), beside a plain
//! array DH loop, and the run time a configuration of the generated `fk_many` (a batch of
//! 1024, in SIMD lanes).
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
use dhgen_tests::generated::chains::{self, ROBOTS};
use dhgen_tests::{CHAINS, chain, chain_name};
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// One point of the curve.
struct Point {
    n: usize,
    general: bool,
    /// Derivation (parse, every T0i), emission of `fk` alone, terms of T0n, `fk` operations,
    /// frames named, generated `fk` time, array-loop time, `fk_many` time a configuration.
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
    /// Seconds (a few nanoseconds: finer than a `Duration`'s).
    many: f64,
}

/// The best time a call of `f`, in seconds, over 7 runs of `calls` calls.
fn seconds_per_call(calls: u32, mut f: impl FnMut()) -> f64 {
    (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..calls {
                f();
            }
            t.elapsed().as_secs_f64() / f64::from(calls)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The best per-call time of `f` over a few batches of calls.
fn time_per_call(f: impl FnMut()) -> Duration {
    Duration::from_secs_f64(seconds_per_call(20_000, f))
}

/// The batch of `fk_many`.
const BATCH: usize = 1024;

/// A chain's `fk_many`.
type FkMany<const D: usize> = fn(&[[f64; D]], &mut [[[f64; 4]; 4]]);

/// The best time a configuration of `fk_many` over a few runs of a batch of `BATCH`
/// configurations near `q`.
fn time_per_config<const D: usize>(q: &[f64], fk_many: FkMany<D>) -> f64 {
    let qs: Vec<[f64; D]> = (0..BATCH).map(|k| std::array::from_fn(|i| q[i] + 1e-3 * k as f64)).collect();
    let mut out = vec![[[0.0; 4]; 4]; BATCH];
    seconds_per_call(200, || {
        fk_many(black_box(&qs), &mut out);
        black_box(&out);
    }) / BATCH as f64
}

/// `time_per_config` of the chain `name`'s `fk_many` (each module has its own `DOF`: one arm a
/// chain), `None` for a chain not listed here.
fn fk_many_per_config(name: &str, q: &[f64]) -> Option<f64> {
    macro_rules! chains {
        ($($m:ident),*) => {
            match name {
                $(stringify!($m) => Some(time_per_config(q, chains::$m::fk_many)),)*
                _ => None,
            }
        };
    }
    chains!(
        chain2, chain4, chain8, chain12, chain16, chain24, chain32, chain2g, chain4g, chain8g, chain12g, chain16g,
        chain24g, chain32g
    )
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
        // The body `fk_with`'s forms share (`fk_with` itself only dispatches), or `fk_with`
        // where it has one body.
        let stats = dhgen::emit::stats::source_stats(&source).map_err(|e| e.to_string())?;
        let ops = ["fk_with_body", "fk_with"]
            .iter()
            .find_map(|name| stats.iter().find(|f| f.name == *name))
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
        let many = fk_many_per_config(&name, &q).ok_or("no fk_many listed for this chain")?;
        Ok(Measured { derive, emit, terms, ops, named: kin.named_frames().len(), fk, array, many })
    });
    Point { n, general, result }
}

fn svg(points: &[Point]) -> String {
    let (w, h, left, bottom) = (640.0, 420.0, 70.0, 50.0);
    let x = |n: usize| left + (n as f64).log2() / 5.0 * (w - left - 20.0);
    // y: log10 of seconds, from 1 ns to 10 s.
    let y = |secs: f64| h - bottom - (secs.log10() + 9.0) / 10.0 * (h - bottom - 110.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let labels = ["1 ns", "10 ns", "100 ns", "1 µs", "10 µs", "100 µs", "1 ms", "10 ms", "100 ms", "1 s", "10 s"];
    for (k, label) in labels.iter().enumerate() {
        let yy = y(10f64.powi(k as i32 - 9));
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
    /// What a line shows.
    #[derive(Clone, Copy)]
    enum Shown {
        Derivation,
        Fk,
        FkMany,
    }
    let series: [(bool, Shown, &str, &str); 6] = [
        (false, Shown::Derivation, "#1f77b4", "derivation, alpha in {0, ±pi/2}"),
        (true, Shown::Derivation, "#d62728", "derivation, alpha arbitrary"),
        (false, Shown::Fk, "#1f77b4", "generated fk, alpha in {0, ±pi/2}"),
        (true, Shown::Fk, "#d62728", "generated fk, alpha arbitrary"),
        (false, Shown::FkMany, "#1f77b4", "generated fk_many a configuration, alpha in {0, ±pi/2}"),
        (true, Shown::FkMany, "#d62728", "generated fk_many a configuration, alpha arbitrary"),
    ];
    for (k, (general, shown, colour, name)) in series.iter().enumerate() {
        let value = |m: &Measured| match shown {
            Shown::Derivation => m.derive.as_secs_f64(),
            Shown::Fk => m.fk.as_secs_f64(),
            Shown::FkMany => m.many,
        };
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.general == *general)
            .filter_map(|p| p.result.as_ref().ok().map(|m| (x(p.n), y(value(m)))))
            .collect();
        let dash = match shown {
            Shown::Derivation => "",
            Shown::Fk => " stroke-dasharray=\"6 4\"",
            Shown::FkMany => " stroke-dasharray=\"2 3\"",
        };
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
        "<text x=\"{}\" y=\"14\" text-anchor=\"middle\">dhgen: time to derive every T0i, and generated fk and fk_many run time</text>\n</svg>",
        (w + left) / 2.0
    );
    s
}

fn main() {
    let mut points = Vec::new();
    println!(
        "| joints | α | derive every T0i | emit `fk` | terms of T0n | frames named | `fk` ops | `fk` | array loop | `fk_many` a configuration |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (n, general) in CHAINS {
        let p = measure(n, general);
        let family = if general { "arbitrary" } else { "0, ±π/2" };
        match &p.result {
            Ok(m) => println!(
                "| {n} | {family} | {:.2} ms | {:.2} ms | {} | {} | {} | {:.0} ns | {:.0} ns | {:.1} ns |",
                m.derive.as_secs_f64() * 1e3,
                m.emit.as_secs_f64() * 1e3,
                m.terms,
                m.named,
                m.ops,
                m.fk.as_secs_f64() * 1e9,
                m.array.as_secs_f64() * 1e9,
                m.many * 1e9
            ),
            Err(why) => println!("| {n} | {family} | {why} | | | | | | | |"),
        }
        points.push(p);
    }
    if let Some(path) = std::env::args().nth(1) {
        std::fs::write(&path, svg(&points)).expect("the SVG is written");
        eprintln!("wrote {path}");
    }
}
