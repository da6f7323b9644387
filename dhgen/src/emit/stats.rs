//! Operation counts of generated Rust: what each function of a module computes, read back from
//! its source with `syn`, so the counts do not depend on how the emitter built the code.
//!
//! Per top-level `fn` of the module (the methods of `Params` are left out), [`FnStats`] counts:
//!
//! - `add` and `sub`: binary `+` and `-` (and `+=`, `-=`), including the sums of joint values
//!   that trigonometric calls take (`(q1 + q2).sin_cos()`);
//! - `neg`: unary `-` of a value (`-s1`), counted apart from `add`/`sub`; the minus of a
//!   negative literal (`-1.0`) or named constant (`-core::f64::consts::FRAC_1_SQRT_2`) is a
//!   constant, not an operation, and is not counted;
//! - `mul`, `div`: binary `*` and `/` (and `*=`, `/=`), by constants too;
//! - the fused forms of the kernel and the lanes, `K::mul_add(a, b, c)` and
//!   `V::neg_mul_add(a, b, c)` (`a·b + c`, `c − a·b`): the product and the sum they compute, one
//!   `mul` and one `add` or `sub` (fused in the AVX2 bodies, apart in the portable ones);
//! - `sqrt`, `mul_add` and the trigonometric calls `sin`, `cos`, `sin_cos`, `atan2`, `acos`,
//!   `asin`, as methods (`x.sin_cos()`) or functions (`libm::sincos(x)`, `f64::sin(x)`); one
//!   `sin_cos` is one call, and one call of the module's own kernel on an array of angles
//!   (`sin_cos([q1, q2 + q3])`) counts one `sin_cos` an angle (its own work is counted in the
//!   kernel's row, `sin_cos`);
//! - `temps`: the `let`s that name an intermediate result (`let t0 = ...;`); the destructuring
//!   of the joint vector (`let [q1, q2] = *q;`) and the `let`s that bind the results of a
//!   trigonometric call are not temporaries (the trigonometric counts show those).
//!
//! Calls to anything else (`fk` calls `fk_with`) are listed in [`FnStats::calls`].
//!
//! ```
//! let src = "pub fn f(q: &[f64; 2]) -> f64 { let [q1, q2] = *q; let (s, c) = (q1 + q2).sin_cos(); let t0 = s * c; -t0 + 2.0 * t0 - 1.0 }";
//! let f = &dhgen::emit::stats::source_stats(src).unwrap()[0];
//! assert_eq!((f.add, f.sub, f.neg, f.mul, f.sin_cos, f.temps), (2, 1, 1, 2, 1, 1));
//! assert_eq!(f.ops(), 7);
//! ```

use crate::model::Model;
use quote::ToTokens;
use syn::visit::{self, Visit};
use syn::{BinOp, Expr, Pat, UnOp};

/// The operation counts of one generated function.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FnStats {
    /// The function's name.
    pub name: String,
    /// Binary `+` (and `+=`).
    pub add: usize,
    /// Binary `-` (and `-=`).
    pub sub: usize,
    /// Unary `-` of a value (not of a literal).
    pub neg: usize,
    /// `*` (and `*=`).
    pub mul: usize,
    /// `/` (and `/=`).
    pub div: usize,
    /// `sqrt` calls.
    pub sqrt: usize,
    /// `sin` calls.
    pub sin: usize,
    /// `cos` calls.
    pub cos: usize,
    /// `sin_cos` calls (`sincos` through `libm`).
    pub sin_cos: usize,
    /// `atan2` calls.
    pub atan2: usize,
    /// `acos` calls.
    pub acos: usize,
    /// `asin` calls.
    pub asin: usize,
    /// `mul_add` calls (`fma` through `libm`).
    pub mul_add: usize,
    /// `let` temporaries (see the module's documentation).
    pub temps: usize,
    /// The arguments of the trigonometric calls, as written, in order.
    pub trig_args: Vec<String>,
    /// The functions of the same source it calls (`fk_with` from `fk`), each once, in the order
    /// of their first call; not the standard library's (`iter`, `zip`).
    pub calls: Vec<String>,
}

impl FnStats {
    /// `add + sub`.
    pub fn adds(&self) -> usize {
        self.add + self.sub
    }

    /// Every trigonometric call: `sin + cos + sin_cos + atan2 + acos + asin`.
    pub fn trig_calls(&self) -> usize {
        self.sin + self.cos + self.sin_cos + self.atan2 + self.acos + self.asin
    }

    /// The arithmetic operations: `add + sub + neg + mul + div`.
    pub fn arithmetic(&self) -> usize {
        self.adds() + self.neg + self.mul + self.div
    }

    /// Every operation: the arithmetic, `sqrt`, `mul_add` and the trigonometric calls.
    pub fn ops(&self) -> usize {
        self.arithmetic() + self.sqrt + self.mul_add + self.trig_calls()
    }

    /// The counts by name, in the order of [`table`]'s columns and of `dhgen stats --json`.
    pub fn counts(&self) -> [(&'static str, usize); 16] {
        [
            ("add", self.add),
            ("sub", self.sub),
            ("neg", self.neg),
            ("mul", self.mul),
            ("div", self.div),
            ("sqrt", self.sqrt),
            ("sin", self.sin),
            ("cos", self.cos),
            ("sin_cos", self.sin_cos),
            ("atan2", self.atan2),
            ("acos", self.acos),
            ("asin", self.asin),
            ("mul_add", self.mul_add),
            ("temps", self.temps),
            ("trig", self.trig_calls()),
            ("ops", self.ops()),
        ]
    }
}

/// The name a call is known by: the last segment of a path (`libm::sincos` is `sincos`).
fn callee(e: &Expr) -> Option<String> {
    match e {
        Expr::Path(p) => p.path.segments.last().map(|s| s.ident.to_string()),
        _ => None,
    }
}

/// Whether `e` is a literal or a named constant (`core::f64::consts::FRAC_1_SQRT_2`), possibly
/// parenthesized.
fn is_literal(e: &Expr) -> bool {
    match e {
        Expr::Lit(_) => true,
        Expr::Path(p) => p.path.segments.iter().any(|s| s.ident == "consts"),
        Expr::Paren(p) => is_literal(&p.expr),
        _ => false,
    }
}

/// Whether `e` is a call to a trigonometric function.
fn is_trig_call(e: &Expr) -> bool {
    let name = match e {
        Expr::MethodCall(m) => m.method.to_string(),
        Expr::Call(c) => callee(&c.func).unwrap_or_default(),
        _ => return false,
    };
    matches!(Counter::kind(&name), Some(Kind::Trig(_)))
}

enum Kind {
    Trig(fn(&mut FnStats) -> &mut usize),
    Other(fn(&mut FnStats) -> &mut usize),
}

struct Counter {
    stats: FnStats,
}

impl Counter {
    /// What a call to `name` is: `f32` (`sinf`) and `libm` (`sincos`, `fma`) spellings too.
    fn kind(name: &str) -> Option<Kind> {
        Some(match name {
            "sin" | "sinf" => Kind::Trig(|s| &mut s.sin),
            "cos" | "cosf" => Kind::Trig(|s| &mut s.cos),
            "sin_cos" | "sincos" | "sincosf" => Kind::Trig(|s| &mut s.sin_cos),
            "atan2" | "atan2f" => Kind::Trig(|s| &mut s.atan2),
            "acos" | "acosf" => Kind::Trig(|s| &mut s.acos),
            "asin" | "asinf" => Kind::Trig(|s| &mut s.asin),
            "sqrt" | "sqrtf" => Kind::Other(|s| &mut s.sqrt),
            "mul_add" | "fma" | "fmaf" => Kind::Other(|s| &mut s.mul_add),
            _ => return None,
        })
    }

    /// Counts a call to `name` whose first operand is `arg`.
    fn call(&mut self, name: String, arg: Option<&Expr>) {
        match Self::kind(&name) {
            Some(Kind::Trig(field)) => {
                let text = |e: &Expr| e.to_token_stream().to_string();
                // The module's kernel, `sin_cos([x, y, ...])`, computes one `sin_cos` an angle.
                let angles: Vec<String> = match arg {
                    Some(Expr::Array(xs)) => xs.elems.iter().map(text).collect(),
                    _ => vec![arg.map(text).unwrap_or_default()],
                };
                *field(&mut self.stats) += angles.len();
                self.stats.trig_args.extend(angles);
            }
            Some(Kind::Other(field)) => *field(&mut self.stats) += 1,
            None => self.stats.calls.push(name),
        }
    }
}

impl<'ast> Visit<'ast> for Counter {
    fn visit_expr_binary(&mut self, e: &'ast syn::ExprBinary) {
        let s = &mut self.stats;
        match e.op {
            BinOp::Add(_) | BinOp::AddAssign(_) => s.add += 1,
            BinOp::Sub(_) | BinOp::SubAssign(_) => s.sub += 1,
            BinOp::Mul(_) | BinOp::MulAssign(_) => s.mul += 1,
            BinOp::Div(_) | BinOp::DivAssign(_) => s.div += 1,
            _ => {}
        }
        visit::visit_expr_binary(self, e);
    }

    fn visit_expr_unary(&mut self, e: &'ast syn::ExprUnary) {
        if matches!(e.op, UnOp::Neg(_)) && !is_literal(&e.expr) {
            self.stats.neg += 1;
        }
        visit::visit_expr_unary(self, e);
    }

    fn visit_expr_method_call(&mut self, e: &'ast syn::ExprMethodCall) {
        self.call(e.method.to_string(), Some(&e.receiver));
        visit::visit_expr_method_call(self, e);
    }

    fn visit_expr_call(&mut self, e: &'ast syn::ExprCall) {
        let name = callee(&e.func).unwrap_or_else(|| e.func.to_token_stream().to_string());
        // The kernel's and the lanes' `K::mul_add(a, b, c)` and `V::neg_mul_add(a, b, c)`: the
        // product and the sum they compute, fused or not.
        let unit = match &*e.func {
            Expr::Path(p) if p.path.segments.len() == 2 => {
                let first = p.path.segments[0].ident.to_string();
                first == "K" || first == "V"
            }
            _ => false,
        };
        match name.as_str() {
            "mul_add" if unit => (self.stats.mul, self.stats.add) = (self.stats.mul + 1, self.stats.add + 1),
            "neg_mul_add" if unit => (self.stats.mul, self.stats.sub) = (self.stats.mul + 1, self.stats.sub + 1),
            _ => self.call(name, e.args.first()),
        }
        visit::visit_expr_call(self, e);
    }

    fn visit_local(&mut self, l: &'ast syn::Local) {
        let single =
            matches!(&l.pat, Pat::Ident(_)) || matches!(&l.pat, Pat::Type(t) if matches!(*t.pat, Pat::Ident(_)));
        if single && l.init.as_ref().is_some_and(|i| !is_trig_call(&i.expr)) {
            self.stats.temps += 1;
        }
        visit::visit_local(self, l);
    }

    // Items nested in a body (none are generated) are not part of the function's work.
    fn visit_item(&mut self, _: &'ast syn::Item) {}
}

/// The counts of every function of a Rust source file, in order: the top-level ones, then those
/// of its inline modules (a generated module's `support`), by their plain names.
///
/// # Errors
/// When `source` does not parse as a Rust file.
pub fn source_stats(source: &str) -> syn::Result<Vec<FnStats>> {
    fn functions(items: &[syn::Item], out: &mut Vec<FnStats>) {
        for item in items {
            if let syn::Item::Fn(f) = item {
                let mut c = Counter { stats: FnStats { name: f.sig.ident.to_string(), ..FnStats::default() } };
                c.visit_block(&f.block);
                out.push(c.stats);
            }
        }
        for item in items {
            if let syn::Item::Mod(syn::ItemMod { content: Some((_, inner)), .. }) = item {
                functions(inner, out);
            }
        }
    }
    let file = syn::parse_file(source)?;
    let mut out = Vec::new();
    functions(&file.items, &mut out);
    let own: std::collections::HashSet<String> = out.iter().map(|s| s.name.clone()).collect();
    for s in &mut out {
        let mut seen = std::collections::HashSet::new();
        s.calls.retain(|c| own.contains(c) && seen.insert(c.clone()));
    }
    Ok(out)
}

/// The counts of every function of the module that `dhgen generate` writes for `kin` (with the
/// default options).
pub fn module_stats(model: &Model) -> Vec<FnStats> {
    source_stats(&super::rust::module(model)).expect("the generated module parses")
}

/// A plain-text table of `stats`: one row a function, one column a count (as
/// [`FnStats::counts`]), then the calls to other functions.
pub fn table(stats: &[FnStats]) -> String {
    let width = stats.iter().map(|s| s.name.len()).max().unwrap_or(0).max("function".len());
    let mut out = format!("{:<width$}", "function");
    for (name, _) in FnStats::default().counts() {
        out.push_str(&format!(" {name:>w$}", w = name.len().max(3)));
    }
    out.push('\n');
    for s in stats {
        out.push_str(&format!("{:<width$}", s.name));
        for (name, n) in s.counts() {
            out.push_str(&format!(" {n:>w$}", w = name.len().max(3)));
        }
        if !s.calls.is_empty() {
            out.push_str(&format!("  calls {}", s.calls.join(", ")));
        }
        out.push('\n');
    }
    out
}
