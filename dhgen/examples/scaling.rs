//! The scaling curve: random serial chains of 2 to 32 joints, derived and emitted, with the
//! derivation time, the size of the expanded `T0n` and the operation count of the generated `fk`.
//!
//! `cargo run --release -p dhgen --example scaling [-- OUT.svg]` prints a table (Markdown) and,
//! given a path, draws the curve as an SVG (log scale).
//!
//! Two families: α in {0, ±π/2} (the arms of practice) and α an arbitrary real (where the
//! expanded entries swell exponentially, and dhgen refuses a chain once an entry passes
//! `MAX_ENTRY_TERMS`).

use dhgen::{Kinematics, Robot};
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// A deterministic random chain: modified DH, one prismatic joint in five, random lengths.
fn chain(n: usize, general: bool, seed: u64) -> String {
    let mut s = seed;
    let mut r = || {
        s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut t = format!("name = \"chain{n}\"\nconvention = \"modified\"\n");
    for i in 0..n {
        let alpha = if general {
            format!("{:.3}", r() * 3.0 - 1.5)
        } else {
            ["0", "pi/2", "-pi/2"][(r() * 3.0) as usize % 3].to_string()
        };
        let kind = if i > 0 && r() < 0.2 { "prismatic" } else { "revolute" };
        let (a, d) = (r() * 0.5, r() * 0.3);
        let _ = write!(t, "[[joints]]\ntype = \"{kind}\"\na = \"{a:.3}\"\nalpha = \"{alpha}\"\nd = \"{d:.3}\"\n");
    }
    t
}

/// One point of the curve.
struct Point {
    n: usize,
    general: bool,
    /// Derivation (parse, every T0i) and emission of `fk` alone, or the refusal.
    result: Result<(Duration, Duration, usize, usize), String>,
}

fn measure(n: usize, general: bool) -> Point {
    let text = chain(n, general, 42 + n as u64);
    let robot = Robot::from_toml(&text, "chain.toml").expect("a valid chain");
    let t = Instant::now();
    let result = match Kinematics::derive(&robot) {
        Ok(kin) => {
            let derive = t.elapsed();
            let terms: usize = kin.end().entries().map(|e| e.term_count()).sum();
            let opts = dhgen::emit::rust::RustOptions {
                fk_all: false,
                frames: false,
                jacobian: false,
                ik: false,
                ..Default::default()
            };
            let t = Instant::now();
            let source = dhgen::emit::rust::module_with(&kin, &opts);
            let emit = t.elapsed();
            let ops = dhgen::emit::stats::source_stats(&source)
                .expect("generated code parses")
                .iter()
                .find(|f| f.name == "fk_with")
                .map_or(0, |f| f.ops());
            Ok((derive, emit, terms, ops))
        }
        Err(_) => Err(format!("refused after {:.1} s", t.elapsed().as_secs_f64())),
    };
    Point { n, general, result }
}

fn svg(points: &[Point]) -> String {
    let (w, h, left, bottom) = (640.0, 400.0, 70.0, 50.0);
    let x = |n: usize| left + (n as f64).log2() / 5.0 * (w - left - 20.0);
    // y: log10 of milliseconds, from 0.01 ms to 10 s.
    let y = |ms: f64| h - bottom - (ms.log10() + 2.0) / 6.0 * (h - bottom - 20.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    for e in -2..=4 {
        let yy = y(10f64.powi(e));
        let label = match e {
            -2 => "0.01 ms".to_string(),
            -1 => "0.1 ms".to_string(),
            0 => "1 ms".to_string(),
            1 => "10 ms".to_string(),
            2 => "100 ms".to_string(),
            3 => "1 s".to_string(),
            _ => "10 s".to_string(),
        };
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
    for (general, colour, name) in [(false, "#1f77b4", "alpha in {0, ±pi/2}"), (true, "#d62728", "alpha arbitrary")] {
        let pts: Vec<String> = points
            .iter()
            .filter(|p| p.general == general)
            .filter_map(|p| p.result.as_ref().ok().map(|r| format!("{:.1},{:.1}", x(p.n), y(r.0.as_secs_f64() * 1e3))))
            .collect();
        let _ = writeln!(
            s,
            "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" points=\"{}\"/>",
            pts.join(" ")
        );
        for p in points.iter().filter(|p| p.general == general) {
            if let Ok(r) = &p.result {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{colour}\"/>",
                    x(p.n),
                    y(r.0.as_secs_f64() * 1e3)
                );
            } else {
                let _ = writeln!(
                    s,
                    "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{colour}\" text-anchor=\"middle\">refused</text>",
                    x(p.n),
                    y(if general { 3000.0 } else { 1500.0 })
                );
            }
        }
        let ly = if general { 40.0 } else { 22.0 };
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{colour}\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">{name}</text>",
            left + 10.0,
            left + 40.0,
            left + 46.0,
            ly + 4.0
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"14\" text-anchor=\"middle\">dhgen: derivation time of every T0i (expanded, simplified)</text>\n</svg>",
        (w + left) / 2.0
    );
    s
}

fn main() {
    let mut points = Vec::new();
    println!("| joints | α | derive every T0i | emit `fk` | terms of T0n | `fk` ops |");
    println!("|---|---|---|---|---|---|");
    for general in [false, true] {
        for n in [2, 4, 8, 12, 16, 24, 32] {
            let p = measure(n, general);
            let family = if general { "arbitrary" } else { "0, ±π/2" };
            match &p.result {
                Ok((d, e, terms, ops)) => println!(
                    "| {n} | {family} | {:.2} ms | {:.2} ms | {terms} | {ops} |",
                    d.as_secs_f64() * 1e3,
                    e.as_secs_f64() * 1e3
                ),
                Err(why) => println!("| {n} | {family} | {why} | | | |"),
            }
            points.push(p);
        }
    }
    if let Some(path) = std::env::args().nth(1) {
        std::fs::write(&path, svg(&points)).expect("the SVG is written");
        eprintln!("wrote {path}");
    }
}
