//! Specialized Rust: one module per robot, with no dependency on dhgen and no allocation.
//!
//! Every entry is built from the simplified, factored expressions; equal subtrees across the
//! twelve entries (and, in `fk_all`, across frames) are hash-consed into one DAG, and every node
//! used twice becomes a `let`. The distinct angles of a function go through one call of the
//! module's own `sin_cos` kernel, or one library call each (see [`Trig`]).

mod ik;
mod trig;

pub use trig::Trig;

use super::names;
use crate::Settings;
use crate::kinematics::{Kinematics, Transform};
use crate::model::Model;
use crate::sym::{Angle, AngleTerm, Atom, AtomId, Expr, Var, num};
use num_traits::{One, Signed};
use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::{BTreeMap, HashMap};

/// The floating-point type of generated code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scalar {
    /// `f64` (the default).
    #[default]
    F64,
    /// `f32`, for embedded targets.
    F32,
}

/// The emitters' name for [`Settings`]: what the generated module holds and how it computes.
pub(crate) type RustOptions = Settings;

impl RustOptions {
    /// The scalar type's tokens.
    fn ty(&self) -> TokenStream {
        match self.scalar {
            Scalar::F64 => quote!(f64),
            Scalar::F32 => quote!(f32),
        }
    }

    /// A float literal of the scalar type: shortest round-trip digits, always with a `.` or an
    /// exponent.
    fn float(&self, x: f64) -> TokenStream {
        let text = match self.scalar {
            Scalar::F64 if x.fract() == 0.0 && x.abs() < 1e15 => format!("{x:.1}"),
            Scalar::F64 => format!("{x:?}"),
            Scalar::F32 => {
                let y = x as f32;
                if y.fract() == 0.0 && y.abs() < 1e7 { format!("{y:.1}") } else { format!("{y:?}") }
            }
        };
        let lit = syn::LitFloat::new(&text, Span::call_site());
        quote!(#lit)
    }
}

/// The version written in `@generated` headers.
const VERSION: &str = env!("CARGO_PKG_VERSION");

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Node {
    /// A non-negative constant (its bits).
    Num(u64),
    Atom(AtomId),
    Add(Vec<usize>),
    Mul(Vec<usize>),
    Neg(usize),
}

/// A hash-consed DAG of the expressions of one function.
#[derive(Default)]
struct Dag {
    nodes: Vec<Node>,
    index: HashMap<Node, usize>,
    /// The node of each defined symbol met (a named entry of a long chain's frame): its
    /// definition, built into the DAG once and shared like any subexpression.
    defined: HashMap<AtomId, usize>,
}

impl Dag {
    fn add(&mut self, n: Node) -> usize {
        if let Some(&i) = self.index.get(&n) {
            return i;
        }
        self.nodes.push(n.clone());
        self.index.insert(n, self.nodes.len() - 1);
        self.nodes.len() - 1
    }

    /// Shares sub-products: while two factors occur together in more than one product
    /// reachable from `roots` (`c5 c6 c7` and `c5 c6 s7`), the most frequent such pair becomes
    /// one product node (`c5 c6`) that replaces them in each (ties go to the pair of the lowest
    /// node ids, so the output is deterministic). Each replacement saves a multiplication; the
    /// shared node is used twice or more, so it becomes a `let`.
    fn share_products(&mut self, roots: &[usize]) {
        loop {
            let muls = self.reachable_products(roots);
            let mut count: BTreeMap<(usize, usize), usize> = BTreeMap::new();
            for &n in &muls {
                let Node::Mul(f) = &self.nodes[n] else { continue };
                let mut distinct: Vec<usize> = f.clone();
                distinct.sort_unstable();
                distinct.dedup();
                for (i, &a) in distinct.iter().enumerate() {
                    for &b in &distinct[i + 1..] {
                        *count.entry((a, b)).or_default() += 1;
                    }
                }
            }
            // The most frequent pair, the first in key order among equals.
            let Some((&(a, b), &c)) = count.iter().rev().max_by_key(|(_, c)| **c) else { return };
            if c < 2 {
                return;
            }
            // In the order the first product containing them writes them (`s4 c5`).
            let first_order = muls.iter().find_map(|&n| match &self.nodes[n] {
                Node::Mul(f) => Some((f.iter().position(|&x| x == a)?, f.iter().position(|&x| x == b)?)),
                _ => None,
            });
            let factors = match first_order {
                Some((i, j)) if j < i => vec![b, a],
                _ => vec![a, b],
            };
            let pair = self.add(Node::Mul(factors));
            for &n in &muls {
                if n == pair {
                    continue;
                }
                let Node::Mul(f) = &self.nodes[n] else { continue };
                let (Some(i), Some(j)) = (f.iter().position(|&x| x == a), f.iter().position(|&x| x == b)) else {
                    continue;
                };
                let mut f = f.clone();
                let first = i.min(j);
                f.remove(i.max(j));
                f[first] = pair;
                // Keep the hash-consing index true to the nodes' new contents.
                let old = std::mem::replace(&mut self.nodes[n], Node::Mul(f));
                if self.index.get(&old) == Some(&n) {
                    self.index.remove(&old);
                }
                self.index.entry(self.nodes[n].clone()).or_insert(n);
            }
        }
    }

    /// The product nodes reachable from `roots`, in id order.
    fn reachable_products(&self, roots: &[usize]) -> Vec<usize> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = roots.to_vec();
        while let Some(n) = stack.pop() {
            if std::mem::replace(&mut seen[n], true) {
                continue;
            }
            match &self.nodes[n] {
                Node::Add(c) | Node::Mul(c) => stack.extend(c),
                Node::Neg(c) => stack.push(*c),
                Node::Num(_) | Node::Atom(_) => {}
            }
        }
        (0..self.nodes.len()).filter(|&n| seen[n] && matches!(self.nodes[n], Node::Mul(_))).collect()
    }

    fn num(&mut self, x: f64) -> usize {
        if x < 0.0 {
            let inner = self.num(-x);
            return self.add(Node::Neg(inner));
        }
        self.add(Node::Num(x.to_bits()))
    }

    /// The node of an atom: a leaf, or a defined symbol's definition.
    fn atom(&mut self, ctx: &crate::sym::Ctx, id: AtomId) -> usize {
        if let Some(&n) = self.defined.get(&id) {
            return n;
        }
        if let Atom::Sym(v) = ctx.atom(id)
            && let Some(def) = ctx.definition(*v)
        {
            let n = self.expr(ctx, &ctx.factor(def));
            self.defined.insert(id, n);
            return n;
        }
        self.add(Node::Atom(id))
    }

    fn expr(&mut self, ctx: &crate::sym::Ctx, e: &Expr) -> usize {
        match e {
            Expr::Num(k) => self.num(num::to_f64(k)),
            Expr::Pow(id, n) => {
                let a = self.atom(ctx, *id);
                if *n == 1 { a } else { self.add(Node::Mul(vec![a; *n as usize])) }
            }
            Expr::Mul(k, factors) => {
                let mut ids = Vec::with_capacity(factors.len() + 1);
                let mag = k.abs();
                if !mag.is_one() {
                    ids.push(self.num(num::to_f64(&mag)));
                }
                for f in factors {
                    match f {
                        Expr::Pow(id, n) => {
                            let a = self.atom(ctx, *id);
                            ids.extend(std::iter::repeat_n(a, *n as usize));
                        }
                        other => ids.push(self.expr(ctx, other)),
                    }
                }
                let m = if ids.len() == 1 { ids[0] } else { self.add(Node::Mul(ids)) };
                if k.is_negative() { self.add(Node::Neg(m)) } else { m }
            }
            Expr::Add(terms) => {
                let ids = terms.iter().map(|t| self.expr(ctx, t)).collect();
                self.add(Node::Add(ids))
            }
        }
    }
}

/// How a function body spells the variables: the joints (`q1`, or `seed1` in the inverse
/// kinematics, where `q0` gives them), and the unknowns the inverse kinematics solves for.
#[derive(Clone, Debug, Default)]
pub(super) struct Spelling {
    /// Whether the joints are the seed's.
    seeds: bool,
    /// The name of each unknown (`Var::Solved`), by index.
    solved: Vec<String>,
}

impl Spelling {
    /// The spelling of the forward functions: joints `q1`, `q2`...
    const FORWARD: Spelling = Spelling { seeds: false, solved: Vec::new() };

    /// The joint variable `i` (0-based).
    fn joint(&self, i: usize) -> Ident {
        if self.seeds { format_ident!("seed{}", i + 1) } else { format_ident!("q{}", i + 1) }
    }

    /// The unknown `m` (0-based).
    fn solved(&self, m: usize) -> Ident {
        match self.solved.get(m) {
            Some(name) => format_ident!("{name}"),
            None => format_ident!("u{}", m + 1),
        }
    }
}

/// Names and statements of one function body.
struct Body<'a> {
    kin: &'a Kinematics,
    spelling: &'a Spelling,
    dag: Dag,
    uses: Vec<usize>,
    bound: HashMap<usize, Ident>,
    stmts: Vec<TokenStream>,
    temps: usize,
    trig: &'a BTreeMap<AtomId, Ident>,
    opts: &'a RustOptions,
}

impl Body<'_> {
    fn count_uses(&mut self, roots: &[usize]) {
        self.uses = vec![0; self.dag.nodes.len()];
        let mut seen = vec![false; self.dag.nodes.len()];
        let mut stack: Vec<usize> = roots.to_vec();
        for &r in roots {
            self.uses[r] += 1;
        }
        while let Some(n) = stack.pop() {
            if seen[n] {
                continue;
            }
            seen[n] = true;
            let children: Vec<usize> = match &self.dag.nodes[n] {
                Node::Add(c) | Node::Mul(c) => c.clone(),
                Node::Neg(c) => vec![*c],
                _ => vec![],
            };
            for c in children {
                self.uses[c] += 1;
                stack.push(c);
            }
        }
    }

    /// The tokens of node `n`, binding shared subexpressions to `let`s first.
    fn tokens(&mut self, n: usize) -> TokenStream {
        if let Some(id) = self.bound.get(&n) {
            return quote!(#id);
        }
        let node = self.dag.nodes[n].clone();
        let ts = match node {
            Node::Num(bits) => self.opts.float(f64::from_bits(bits)),
            Node::Atom(id) => self.atom(id),
            Node::Neg(c) => {
                let inner = self.tokens(c);
                if matches!(self.dag.nodes[c], Node::Add(_)) && !self.bound.contains_key(&c) {
                    quote!(-(#inner))
                } else {
                    quote!(-#inner)
                }
            }
            Node::Mul(factors) => {
                let parts: Vec<TokenStream> = factors
                    .iter()
                    .map(|&f| {
                        let t = self.tokens(f);
                        let needs_parens =
                            !self.bound.contains_key(&f) && matches!(self.dag.nodes[f], Node::Add(_) | Node::Neg(_));
                        if needs_parens { quote!((#t)) } else { t }
                    })
                    .collect();
                join(&parts, quote!(*))
            }
            Node::Add(terms) => {
                let mut out = TokenStream::new();
                for (k, &t) in terms.iter().enumerate() {
                    let negated = match self.dag.nodes[t] {
                        Node::Neg(inner) if !self.bound.contains_key(&t) => Some(inner),
                        _ => None,
                    };
                    match (k, negated) {
                        (0, _) => out.extend(self.tokens(t)),
                        (_, Some(inner)) => {
                            let x = self.tokens(inner);
                            let x = if matches!(self.dag.nodes[inner], Node::Add(_)) && !self.bound.contains_key(&inner)
                            {
                                quote!((#x))
                            } else {
                                x
                            };
                            out.extend(quote!(- #x));
                        }
                        _ => {
                            let x = self.tokens(t);
                            out.extend(quote!(+ #x));
                        }
                    }
                }
                out
            }
        };
        let shared = self.uses[n] >= 2 && matches!(self.dag.nodes[n], Node::Add(_) | Node::Mul(_));
        if shared {
            let id = format_ident!("t{}", self.temps);
            self.temps += 1;
            self.stmts.push(quote!(let #id = #ts;));
            self.bound.insert(n, id.clone());
            return quote!(#id);
        }
        ts
    }

    fn atom(&self, id: AtomId) -> TokenStream {
        match self.kin.ctx.atom(id) {
            Atom::Sym(Var::Joint(i)) => {
                let q = self.spelling.joint(*i);
                quote!(#q)
            }
            Atom::Sym(Var::Solved(m)) => {
                let u = self.spelling.solved(*m);
                quote!(#u)
            }
            Atom::Sym(Var::Pose(k)) => {
                let r = format_ident!("{}", names::POSE_NAMES[*k]);
                quote!(#r)
            }
            Atom::Sym(Var::Param(k)) if self.opts.fold_params => {
                let v = self.kin.robot.params[*k].default;
                if v < 0.0 {
                    let f = self.opts.float(-v);
                    quote!((-#f))
                } else {
                    self.opts.float(v)
                }
            }
            Atom::Sym(Var::Param(k)) => {
                let p = format_ident!("{}", self.kin.robot.params[*k].name);
                quote!(p.#p)
            }
            Atom::Cos(a) | Atom::Sin(a) if a.is_constant() || (self.opts.fold_params && a.is_param_only()) => {
                let defaults = self.kin.robot.defaults();
                let x = a.eval(&|v| match v {
                    Var::Param(k) => defaults[k],
                    Var::Joint(_) | Var::Pose(_) | Var::Solved(_) | Var::Entry(..) => 0.0,
                });
                let v = if matches!(self.kin.ctx.atom(id), Atom::Cos(_)) { x.cos() } else { x.sin() };
                if v < 0.0 {
                    let f = self.opts.float(-v);
                    quote!((-#f))
                } else {
                    self.opts.float(v)
                }
            }
            Atom::Sym(Var::Entry(..)) => unreachable!("a named entry is built from its definition"),
            _ => {
                let name = &self.trig[&id];
                quote!(#name)
            }
        }
    }
}

fn join(parts: &[TokenStream], sep: TokenStream) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, p) in parts.iter().enumerate() {
        if i > 0 {
            out.extend(sep.clone());
        }
        out.extend(p.clone());
    }
    out
}

/// The tokens of an angle: `q1 + q2`, `q2 + 0.1`, `2.0 * q1 - p.beta`.
fn angle_tokens(kin: &Kinematics, opts: &RustOptions, spelling: &Spelling, a: &Angle) -> TokenStream {
    let mut out = TokenStream::new();
    let mut constant = 0.0;
    let mut first = true;
    for (t, k) in a.terms() {
        let var = match t {
            AngleTerm::Var(Var::Joint(i)) => {
                let q = spelling.joint(*i);
                quote!(#q)
            }
            AngleTerm::Var(Var::Solved(m)) => {
                let u = spelling.solved(*m);
                quote!(#u)
            }
            AngleTerm::Var(Var::Pose(k)) => {
                let r = format_ident!("{}", names::POSE_NAMES[*k]);
                quote!(#r)
            }
            AngleTerm::Var(Var::Entry(..)) => unreachable!("an angle is a combination of joints and parameters"),
            AngleTerm::Var(Var::Param(p)) if opts.fold_params => {
                constant += num::to_f64(k) * kin.robot.params[*p].default;
                continue;
            }
            AngleTerm::Var(Var::Param(p)) => {
                let p = format_ident!("{}", kin.robot.params[*p].name);
                quote!(p.#p)
            }
            AngleTerm::One => {
                constant += num::to_f64(k);
                continue;
            }
            AngleTerm::Pi => {
                constant += num::to_f64(k) * std::f64::consts::PI;
                continue;
            }
        };
        let mag = k.abs();
        let term = if mag.is_one() {
            var
        } else {
            let c = opts.float(num::to_f64(&mag));
            quote!(#c * #var)
        };
        match (first, k.is_negative()) {
            (true, false) => out.extend(term),
            (true, true) => out.extend(quote!(-#term)),
            (false, false) => out.extend(quote!(+ #term)),
            (false, true) => out.extend(quote!(- #term)),
        }
        first = false;
    }
    if constant != 0.0 {
        let c = opts.float(constant.abs());
        if constant < 0.0 { out.extend(quote!(- #c)) } else { out.extend(quote!(+ #c)) }
    }
    out
}

/// Statements that define every trigonometric atom used in `roots`, and their identifiers.
fn trig_setup(
    kin: &Kinematics,
    opts: &RustOptions,
    dag: &Dag,
    roots: &[usize],
) -> (TokenStream, BTreeMap<AtomId, Ident>) {
    let ctx = &kin.ctx;
    // Atoms reachable from the roots.
    let mut used = vec![false; dag.nodes.len()];
    let mut stack = roots.to_vec();
    let mut atoms = Vec::new();
    while let Some(n) = stack.pop() {
        if std::mem::replace(&mut used[n], true) {
            continue;
        }
        match &dag.nodes[n] {
            Node::Atom(id) => atoms.push(*id),
            Node::Add(c) | Node::Mul(c) => stack.extend(c),
            Node::Neg(c) => stack.push(*c),
            Node::Num(_) => {}
        }
    }
    let mut names = BTreeMap::new();
    let mut bound = Vec::new();
    let mut generic = 0usize;
    for (angle, (c, s)) in angles_of(kin, opts, atoms) {
        let (cname, sname) = match names::trig_ident(ctx, c.or(s).expect("one of them")) {
            Some(n) => {
                let base = n[1..].to_string();
                (format_ident!("c{}", base), format_ident!("s{}", base))
            }
            None => {
                generic += 1;
                (format_ident!("c_{}", generic), format_ident!("s_{}", generic))
            }
        };
        bound.push(bind_angle(kin, opts, &Spelling::FORWARD, &angle, (c, s), (cname, sname), &mut names));
    }
    (trig::bind(opts, &bound), names)
}

/// The angles computed at run time of the cosine and sine atoms among `atoms` (not constants,
/// nor, with the parameters folded, parameter-only angles), each with its cosine's and sine's
/// atom: one `sin_cos` an angle.
fn angles_of(
    kin: &Kinematics,
    opts: &RustOptions,
    atoms: impl IntoIterator<Item = AtomId>,
) -> BTreeMap<Angle, (Option<AtomId>, Option<AtomId>)> {
    let mut angles: BTreeMap<Angle, (Option<AtomId>, Option<AtomId>)> = BTreeMap::new();
    let runtime = |a: &Angle| !(a.is_constant() || (opts.fold_params && a.is_param_only()));
    for id in atoms {
        match kin.ctx.atom(id) {
            Atom::Cos(a) if runtime(a) => angles.entry(a.clone()).or_default().0 = Some(id),
            Atom::Sin(a) if runtime(a) => angles.entry(a.clone()).or_default().1 = Some(id),
            _ => {}
        }
    }
    angles
}

/// The binding of `angle`'s cosine and sine atoms `(c, s)` to `(cname, sname)`, for those
/// present; their names go into `names`.
fn bind_angle(
    kin: &Kinematics,
    opts: &RustOptions,
    spelling: &Spelling,
    angle: &Angle,
    (c, s): (Option<AtomId>, Option<AtomId>),
    (cname, sname): (Ident, Ident),
    names: &mut BTreeMap<AtomId, Ident>,
) -> trig::Binding {
    let (sin, cos) = (s.map(|_| sname), c.map(|_| cname));
    if let (Some(id), Some(n)) = (c, &cos) {
        names.insert(id, n.clone());
    }
    if let (Some(id), Some(n)) = (s, &sin) {
        names.insert(id, n.clone());
    }
    trig::Binding { x: angle_tokens(kin, opts, spelling, angle), simple: is_simple(angle), sin, cos }
}

/// Whether an angle is a single variable (a method can be called on it without parentheses).
fn is_simple(angle: &Angle) -> bool {
    angle.terms().len() == 1 && angle.terms()[0].1.is_one()
}

/// The statements and the entry expressions of a function computing these groups of entries,
/// with one DAG for all (shared subexpressions across groups), and which joints (then whether
/// the parameters) it reads.
fn body_entries(
    kin: &Kinematics,
    opts: &RustOptions,
    groups: &[Vec<&crate::sym::Poly>],
) -> (TokenStream, Vec<Vec<TokenStream>>, Vec<bool>) {
    let mut dag = Dag::default();
    let factored: Vec<Vec<Expr>> = groups.iter().map(|g| g.iter().map(|p| kin.ctx.factor(p)).collect()).collect();
    let roots: Vec<Vec<usize>> = factored.iter().map(|g| g.iter().map(|e| dag.expr(&kin.ctx, e)).collect()).collect();
    let flat: Vec<usize> = roots.iter().flatten().copied().collect();
    dag.share_products(&flat);
    let (trig_stmts, trig) = trig_setup(kin, opts, &dag, &flat);
    let spelling = &Spelling::FORWARD;
    let mut b =
        Body { kin, spelling, dag, uses: vec![], bound: HashMap::new(), stmts: vec![], temps: 0, trig: &trig, opts };
    b.count_uses(&flat);
    let entries: Vec<Vec<TokenStream>> = roots.iter().map(|r| r.iter().map(|&n| b.tokens(n)).collect()).collect();
    let mut vars = Vec::new();
    for e in factored.iter().flatten() {
        kin.ctx.vars_of(e, &mut vars);
    }
    let mut used: Vec<bool> = (0..kin.dof()).map(|i| vars.contains(&Var::Joint(i))).collect();
    used.push(!opts.fold_params && vars.iter().any(|v| matches!(v, Var::Param(_))));
    let stmts = b.stmts;
    (quote!(#trig_stmts #(#stmts)*), entries, used)
}

/// A homogeneous matrix from its 12 upper entries.
fn matrix_tokens(e: &[TokenStream], opts: &RustOptions) -> TokenStream {
    let (r0, r1, r2) = (&e[0..4], &e[4..8], &e[8..12]);
    let (z, o) = (opts.float(0.0), opts.float(1.0));
    quote!([[#(#r0),*], [#(#r1),*], [#(#r2),*], [#z, #z, #z, #o]])
}

/// What a function of the module returns.
enum Output<'t> {
    /// One homogeneous matrix.
    Matrix(&'t Transform),
    /// One matrix per transform.
    Matrices(Vec<&'t Transform>),
    /// One point.
    Point(&'t [crate::sym::Poly; 3]),
    /// A 6×n matrix given by its columns, returned row-major.
    Jacobian(&'t [[crate::sym::Poly; 6]]),
}

/// One function of `(q[, p])`: its doc, its name, what it returns.
fn function(kin: &Kinematics, opts: &RustOptions, name: &Ident, doc: &str, out: Output<'_>) -> TokenStream {
    function_with(kin, opts, name, doc, TokenStream::new(), out)
}

/// [`function`] with extra attributes after the doc.
fn function_with(
    kin: &Kinematics,
    opts: &RustOptions,
    name: &Ident,
    doc: &str,
    attrs: TokenStream,
    out: Output<'_>,
) -> TokenStream {
    let dof = kin.dof();
    let ty = opts.ty();
    let groups: Vec<Vec<&crate::sym::Poly>> = match &out {
        Output::Matrix(t) => vec![t.entries().collect()],
        Output::Matrices(ts) => ts.iter().map(|t| t.entries().collect()).collect(),
        Output::Point(v) => vec![v.iter().collect()],
        Output::Jacobian(cols) => vec![(0..6).flat_map(|r| cols.iter().map(move |c| &c[r])).collect()],
    };
    let (stmts, entries, used) = body_entries(kin, opts, &groups);
    let q = destructure(dof, &used);
    let (ret, value) = match &out {
        Output::Matrix(_) => (quote!([[#ty; 4]; 4]), matrix_tokens(&entries[0], opts)),
        Output::Matrices(_) => {
            let ms = entries.iter().map(|e| matrix_tokens(e, opts));
            (quote!([[[#ty; 4]; 4]; DOF]), quote!([#(#ms),*]))
        }
        Output::Point(_) => {
            let e = &entries[0];
            (quote!([#ty; 3]), quote!([#(#e),*]))
        }
        Output::Jacobian(_) => {
            let rows = entries[0].chunks(dof).map(|r| quote!([#(#r),*]));
            (quote!([[#ty; DOF]; 6]), quote!([#(#rows),*]))
        }
    };
    let args = if opts.fold_params {
        quote!(q: &[#ty; DOF])
    } else {
        let p = if used[dof] { format_ident!("p") } else { format_ident!("_p") };
        quote!(q: &[#ty; DOF], #p: &Params)
    };
    quote! {
        #[doc = #doc]
        #attrs
        #[allow(clippy::approx_constant)]
        pub fn #name(#args) -> #ret {
            #q
            #stmts
            #value
        }
    }
}

/// The transform functions of the fixed frames (`t0_c`, `t_c_0`, `t_4_c`): `(from, to, name)`.
fn frame_fn_names(robot: &crate::robot::Robot) -> Vec<(crate::robot::FrameRef, crate::robot::FrameRef, Ident)> {
    use crate::robot::FrameRef;
    let n = robot.dof();
    let mut out = Vec::new();
    for f in &robot.frames {
        let me = FrameRef::Named(f.name.clone());
        let lower = f.name.to_lowercase();
        out.push((FrameRef::Link(0), me.clone(), format_ident!("t0_{}", lower)));
        out.push((me.clone(), FrameRef::Link(0), format_ident!("t_{}_0", lower)));
        out.push((FrameRef::Link(n), me, format_ident!("t_{}_{}", n, lower)));
    }
    out
}

/// The point functions (`object_in_0`): `(point, frame, name)`.
fn point_fn_names(robot: &crate::robot::Robot) -> Vec<(String, crate::robot::FrameRef, Ident)> {
    let mut out = Vec::new();
    for p in &robot.points {
        for f in &p.express_in {
            let name = format_ident!("{}_in_{}", p.name.to_lowercase(), f.name().to_lowercase());
            out.push((p.name.clone(), f.clone(), name));
        }
    }
    out
}

/// The functions of the fixed frames and points.
fn frame_fns(model: &Model, opts: &RustOptions) -> TokenStream {
    let kin = model.kinematics();
    let mut out = TokenStream::new();
    for (a, b, name) in frame_fn_names(model.robot()) {
        let Some(t) = model.between(&a, &b) else { continue };
        let doc = format!(" `T({},{})`: the pose of frame {} in frame {}.", a.name(), b.name(), b.name(), a.name());
        out.extend(function(kin, opts, &name, &doc, Output::Matrix(t)));
    }
    for (point, f, name) in point_fn_names(model.robot()) {
        let p = model.points().iter().find(|p| p.name == point).expect("listed from the robot");
        let Some((_, v)) = p.in_frames.iter().find(|(g, _)| *g == f) else { continue };
        let doc = format!(" The position of point `{point}` in frame {}.", f.name());
        out.extend(function(kin, opts, &name, &doc, Output::Point(v)));
    }
    out
}

/// `let [q1, _, q3] = *q;`, with `_` for joints the body does not read.
fn destructure(dof: usize, used: &[bool]) -> TokenStream {
    let pats: Vec<TokenStream> = (0..dof)
        .map(|i| {
            if used[i] {
                let q = format_ident!("q{}", i + 1);
                quote!(#q)
            } else {
                quote!(_)
            }
        })
        .collect();
    if used[..dof].iter().any(|u| *u) { quote!(let [#(#pats),*] = *q;) } else { quote!(let _ = q;) }
}

/// Removes control characters from user text placed in `//` comments.
fn comment_text(s: &str) -> String {
    s.chars().map(|c| if c.is_control() { ' ' } else { c }).collect()
}

/// The source file name of the robot (no directories, so output does not depend on where the
/// command ran).
fn file_name(path: &str) -> String {
    std::path::Path::new(path).file_name().map_or_else(|| path.to_string(), |f| f.to_string_lossy().into_owned())
}

/// The `Params` struct and its impls.
fn params_tokens(kin: &Kinematics, opts: &RustOptions) -> TokenStream {
    let robot = &kin.robot;
    let ty = opts.ty();
    let n_params = robot.params.len();
    let fields: Vec<Ident> = robot.params.iter().map(|p| format_ident!("{}", p.name)).collect();
    let defaults: Vec<TokenStream> = robot
        .params
        .iter()
        .map(|p| {
            if p.default < 0.0 {
                let f = opts.float(-p.default);
                quote!(-#f)
            } else {
                opts.float(p.default)
            }
        })
        .collect();
    let field_docs: Vec<String> =
        robot.params.iter().map(|p| format!(" `{}` (default {}).", p.name, p.default)).collect();
    let param_names = robot.params.iter().map(|p| p.name.as_str());
    let idx: Vec<proc_macro2::Literal> = (0..n_params).map(proc_macro2::Literal::usize_unsuffixed).collect();
    let n_lit = proc_macro2::Literal::usize_unsuffixed(n_params);
    let v = if n_params == 0 { format_ident!("_v") } else { format_ident!("v") };
    quote! {
        /// The symbolic parameters of the robot file; `Default` gives the file's values.
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(non_snake_case)]
        pub struct Params {
            #(#[doc = #field_docs] pub #fields: #ty,)*
        }

        impl Params {
            /// The robot file's values.
            pub const DEFAULT: Self = Self { #(#fields: #defaults),* };
            /// The parameter names, in the order of [`Params::to_array`].
            pub const NAMES: [&'static str; #n_lit] = [#(#param_names),*];

            /// The parameters from their values, in the order of [`Params::NAMES`].
            pub const fn from_array(#v: [#ty; #n_lit]) -> Self {
                Self { #(#fields: #v[#idx]),* }
            }

            /// The values, in the order of [`Params::NAMES`].
            pub const fn to_array(self) -> [#ty; #n_lit] {
                [#(self.#fields),*]
            }
        }

        impl Default for Params {
            fn default() -> Self {
                Self::DEFAULT
            }
        }
    }
}

/// The tokens of the module of one robot (its items, without the `mod` around them). The CLI,
/// the builder and the `dh_robot!` macro all emit these, with the same [`Settings`].
pub fn module_tokens(model: &Model, opts: &Settings) -> TokenStream {
    let kin = model.kinematics();
    let robot = &kin.robot;
    let dof = kin.dof();
    let ty = opts.ty();
    let title = &robot.title;
    let joint_names = robot.joints.iter().map(|j| j.name.as_str());
    let dof_lit = proc_macro2::Literal::usize_unsuffixed(dof);
    let convention = robot.convention.name();
    let doc_module = format!(" {title}: {convention} DH convention, {dof} joints.");
    let what = match (&robot.base, robot.frame("tool")) {
        (None, None) => format!("`T0{dof}`: the pose of link frame {dof} in the base frame 0"),
        (None, Some(_)) => "`T(0,tool)`: the pose of the tool (fixed to the last link) in the base frame 0".to_string(),
        (Some(_), None) => format!("`base · T0{dof}`: the pose of link frame {dof} in the world"),
        (Some(_), Some(_)) => format!("`base · T0{dof} · tool`: the pose of the tool in the world"),
    };
    let end = model.fk();
    let mut items = quote! {
        #[doc = #doc_module]
        pub const TITLE: &str = #title;
        /// The number of joints.
        pub const DOF: usize = #dof_lit;
        /// The names of the joint variables, base to tip.
        pub const JOINTS: [&str; DOF] = [#(#joint_names),*];
    };
    let all: Vec<&Transform> = kin.frames.iter().collect();
    let doc_all = format!(" `T01`, `T02`, ..., `T0{dof}`: every link frame in the base frame.");
    if opts.fold_params {
        let doc = format!(" {what}, with the robot file's parameter values folded in.");
        items.extend(function(kin, opts, &format_ident!("fk"), &doc, Output::Matrix(end)));
        if opts.fk_all {
            items.extend(function(kin, opts, &format_ident!("fk_all"), &doc_all, Output::Matrices(all)));
        }
    } else {
        items.extend(params_tokens(kin, opts));
        let doc_fk = format!(" {what}, at the default parameters.");
        items.extend(quote! {
            #[doc = #doc_fk]
            ///
            /// Row-major homogeneous matrix; `q` holds the joint variables (radians for revolute joints).
            #[inline]
            pub fn fk(q: &[#ty; DOF]) -> [[#ty; 4]; 4] {
                fk_with(q, &Params::DEFAULT)
            }
        });
        let doc = format!(" {what}, with the given parameters.");
        items.extend(function_with(kin, opts, &format_ident!("fk_with"), &doc, quote!(#[inline]), Output::Matrix(end)));
        if opts.fk_all {
            items.extend(function(kin, opts, &format_ident!("fk_all"), &doc_all, Output::Matrices(all)));
        }
    }
    if opts.jacobian || opts.ik {
        let (j0, je) = (model.jacobian(), model.jacobian_end());
        let end = robot.end_frame().name();
        let doc0 = format!(
            " The geometric Jacobian of frame {end} in the base frame 0: rows `vx, vy, vz, wx, wy, wz`, one column a joint."
        );
        let doce = format!(" The geometric Jacobian of frame {end}, expressed in frame {end}.");
        items.extend(function(kin, opts, &format_ident!("jacobian"), &doc0, Output::Jacobian(j0)));
        items.extend(function(kin, opts, &format_ident!("jacobian_end"), &doce, Output::Jacobian(je)));
    }
    let mut support = TokenStream::new();
    if opts.ik {
        let (ik_items, ik_support) = ik::ik_tokens(kin, model.ik(), opts);
        items.extend(ik_items);
        support.extend(ik_support);
    }
    if opts.frames {
        items.extend(frame_fns(model, opts));
    }
    support.extend(trig::kernel(opts));
    if opts.nalgebra {
        let args = if opts.fold_params { quote!(q) } else { quote!(q, &Params::DEFAULT) };
        let call = if opts.fold_params { quote!(fk) } else { quote!(fk_with) };
        items.extend(quote! {
            /// [`fk`] as a `nalgebra::Matrix4`.
            pub fn fk_matrix(q: &[#ty; DOF]) -> nalgebra::Matrix4<#ty> {
                let m = #call(#args);
                nalgebra::Matrix4::new(
                    m[0][0], m[0][1], m[0][2], m[0][3],
                    m[1][0], m[1][1], m[1][2], m[1][3],
                    m[2][0], m[2][1], m[2][2], m[2][3],
                    m[3][0], m[3][1], m[3][2], m[3][3],
                )
            }
        });
    }
    items.extend(support_tokens(opts, support));
    items
}

/// The helpers that are the same in every generated module (the trigonometric kernel, the root
/// solvers of the inverse kinematics), after the robot's own functions, in one `#[doc(hidden)]`
/// module that the robot's functions import.
fn support_tokens(opts: &RustOptions, support: TokenStream) -> TokenStream {
    if support.is_empty() {
        return support;
    }
    if opts.shared_support {
        // One file beside the modules holds them (`support.rs`, declared by the index).
        let sin_cos = if opts.inline_trig() {
            quote!(
                #[allow(unused_imports)]
                pub use super::support::sin_cos;
            )
        } else {
            quote!()
        };
        return quote! {
            #sin_cos

            #[allow(unused_imports)]
            use super::support::*;
        };
    }
    let sin_cos = if opts.inline_trig() {
        quote!(
            #[allow(unused_imports)]
            pub use self::support::sin_cos;
        )
    } else {
        quote!()
    };
    quote! {
        #sin_cos

        #[allow(unused_imports)]
        use self::support::*;

        /// The helpers every generated module has alike: the trigonometric kernel and the root
        /// solvers of the inverse kinematics (the same source as dhgen's own `ik::runtime`).
        #[doc(hidden)]
        pub mod support {
            #support
        }
    }
}

/// The file of helpers that modules generated with
/// [`Builder::shared_support`](crate::Builder::shared_support) share (`support.rs`, beside
/// them): every root solver of the inverse kinematics and the trigonometric kernel, for these
/// settings.
pub fn support_file(settings: &Settings) -> String {
    let mut items = if settings.ik { ik::all_helpers(settings) } else { TokenStream::new() };
    items.extend(trig::kernel(settings));
    format!(
        "// @generated by dhgen {VERSION}: do not edit; run `dhgen generate`.\n// The helpers the generated modules beside it share (`super::support`).\n\n{}",
        format_tokens(items)
    )
}

/// The `@generated` header of a module file.
pub fn header(model: &Model) -> String {
    let robot = model.robot();
    format!(
        "// @generated by dhgen {VERSION} from {}: do not edit; run `dhgen generate`.\n// {}: {} DH convention, {} joints.\n\n",
        comment_text(&file_name(&robot.path)),
        comment_text(&robot.title),
        robot.convention.name(),
        model.dof()
    )
}

/// Generates the module of one robot with the default settings: formatted Rust source.
pub fn module(model: &Model) -> String {
    module_with(model, &Settings::default())
}

/// Generates the module of one robot: formatted Rust source with an `@generated` header.
pub fn module_with(model: &Model, opts: &Settings) -> String {
    header(model) + &format_tokens(module_tokens(model, opts))
}

/// Formats items with prettyplease, with a blank line between items (of the file, and of its
/// `impl` blocks), as a person would write them.
pub fn format_tokens(tokens: TokenStream) -> String {
    let file: syn::File = syn::parse2(tokens).expect("generated tokens parse as a file");
    space_items(&prettyplease::unparse(&file))
}

/// A blank line before each item that follows the end of another at the same depth (a line
/// `}` or ending in `;`), at the top level and one level in (the items of an `impl`).
fn space_items(source: &str) -> String {
    let starts_item = |body: &str| {
        ["///", "#[", "pub ", "fn ", "const ", "impl", "struct ", "type ", "mod ", "static "]
            .iter()
            .any(|p| body.starts_with(p))
    };
    let mut out = String::with_capacity(source.len() + source.len() / 16);
    let mut previous: Option<&str> = None;
    for line in source.lines() {
        if let Some(prev) = previous {
            for indent in ["", "    "] {
                let (Some(body), Some(before)) = (line.strip_prefix(indent), prev.strip_prefix(indent)) else {
                    continue;
                };
                let ended = before == "}" || (!before.starts_with(' ') && before.ends_with(';'));
                if !body.starts_with(' ') && starts_item(body) && ended && !before.starts_with("//") {
                    out.push('\n');
                    break;
                }
            }
        }
        out.push_str(line);
        out.push('\n');
        previous = Some(line);
    }
    out
}

/// The index of a directory of generated modules: `pub mod` for each (by `#[path]`, so it can be
/// declared from any file beside them), and a table of entry points for generic callers (tests,
/// benchmarks). It is [`index_with`] for the default settings.
pub fn index(models: &[&Model]) -> String {
    index_table(models, &Settings::default())
}

/// [`index`], declaring `support` too when the modules share it.
fn index_table(models: &[&Model], settings: &Settings) -> String {
    let support = support_decl(settings);
    let (sorted, mods, files) = index_modules(models);
    let names: Vec<&str> = sorted.iter().map(|k| k.robot().name.as_str()).collect();
    let transforms: Vec<TokenStream> = sorted
        .iter()
        .zip(&mods)
        .map(|(k, m)| {
            let items = frame_fn_names(k.robot()).into_iter().map(|(a, b, f)| {
                let (a, b) = (a.name(), b.name());
                quote!((#a, #b, |q, p| Some(#m::#f(q.try_into().ok()?, &#m::Params::from_array(p.try_into().ok()?)))))
            });
            quote!(&[#(#items),*])
        })
        .collect();
    let points: Vec<TokenStream> = sorted
        .iter()
        .zip(&mods)
        .map(|(k, m)| {
            let items = point_fn_names(k.robot()).into_iter().map(|(pt, fr, f)| {
                let fr = fr.name();
                quote!((#pt, #fr, |q, p| Some(#m::#f(q.try_into().ok()?, &#m::Params::from_array(p.try_into().ok()?)))))
            });
            quote!(&[#(#items),*])
        })
        .collect();
    let tokens = quote! {
        #support
        #(#[path = #files] pub mod #mods;)*

        /// A module's `fk_with` over slices (joint values, parameter values); `None` when a
        /// slice has the wrong length.
        pub type FkFn = fn(&[f64], &[f64]) -> Option<[[f64; 4]; 4]>;
        /// A module's `fk_all` over slices; `None` when a slice has the wrong length.
        pub type FkAllFn = fn(&[f64], &[f64]) -> Option<Vec<[[f64; 4]; 4]>>;
        /// A point function over slices.
        pub type PointFn = fn(&[f64], &[f64]) -> Option<[f64; 3]>;
        /// A Jacobian over slices, row-major (6 rows, one column a joint).
        pub type JacobianFn = fn(&[f64], &[f64]) -> Option<Vec<f64>>;
        /// A module's `ik_with` over slices (the target's 16 entries row-major, the seed, the
        /// parameter values): the solutions with their branches.
        pub type IkFn = fn(&[f64], &[f64], &[f64]) -> Option<Vec<(Vec<f64>, u8)>>;

        /// The entry points of one generated module, with slices for arguments.
        #[derive(Clone, Copy, Debug)]
        pub struct Robot {
            /// The module name.
            pub name: &'static str,
            /// The number of joints.
            pub dof: usize,
            /// The parameter names.
            pub params: &'static [&'static str],
            /// The default parameter values.
            pub defaults: fn() -> Vec<f64>,
            /// `fk_with`.
            pub fk: FkFn,
            /// `fk_all`.
            pub fk_all: FkAllFn,
            /// The fixed-frame transforms: `(from, to, T(from,to))`.
            pub transforms: &'static [(&'static str, &'static str, FkFn)],
            /// The points: `(point, frame, position in frame)`.
            pub points: &'static [(&'static str, &'static str, PointFn)],
            /// `jacobian` (base frame).
            pub jacobian: JacobianFn,
            /// `jacobian_end` (end frame).
            pub jacobian_end: JacobianFn,
            /// `ik_with`.
            pub ik: IkFn,
            /// `IK_METHOD`: `"analytic"` or `"numeric"`.
            pub ik_method: &'static str,
        }

        /// Every generated module, by name.
        pub static ROBOTS: &[Robot] = &[
            #(Robot {
                name: #names,
                dof: #mods::DOF,
                params: &#mods::Params::NAMES,
                defaults: || #mods::Params::DEFAULT.to_array().to_vec(),
                fk: |q, p| Some(#mods::fk_with(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?))),
                fk_all: |q, p| Some(#mods::fk_all(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?)).to_vec()),
                transforms: #transforms,
                points: #points,
                jacobian: |q, p| Some(#mods::jacobian(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?)).concat()),
                jacobian_end: |q, p| Some(#mods::jacobian_end(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?)).concat()),
                ik: |t, q0, p| {
                    let t: [f64; 16] = t.try_into().ok()?;
                    let t = [[t[0], t[1], t[2], t[3]], [t[4], t[5], t[6], t[7]], [t[8], t[9], t[10], t[11]], [t[12], t[13], t[14], t[15]]];
                    let s = #mods::ik_with(&t, q0.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?));
                    Some(s.iter().map(|(q, b)| (q.to_vec(), b)).collect())
                },
                ik_method: #mods::IK_METHOD,
            },)*
        ];
    };
    index_file(tokens)
}

/// The index of a directory of modules generated with `settings` (what `dhgen generate --index`
/// and [`Builder::include_file`](crate::Builder::include_file) write): [`index`] when the
/// modules have what its table of entry points calls (`f64`, symbolic parameters, `std`,
/// `fk_all`, the frame and point functions and `ik`), else only the `pub mod` of each module.
pub fn index_with(models: &[&Model], settings: &Settings) -> String {
    if settings.index_table() {
        return index_table(models, settings);
    }
    let support = support_decl(settings);
    let (_, mods, files) = index_modules(models);
    index_file(quote!(#support #(#[path = #files] pub mod #mods;)*))
}

/// `mod support` in an index, when the modules share their helpers.
fn support_decl(settings: &Settings) -> TokenStream {
    if settings.shared_support {
        quote! {
            /// The helpers the modules share.
            #[doc(hidden)]
            #[path = "support.rs"]
            pub mod support;
        }
    } else {
        quote!()
    }
}

/// The robots of an index by name, with their module names and file names.
fn index_modules<'a>(models: &'a [&'a Model]) -> (Vec<&'a Model>, Vec<Ident>, Vec<String>) {
    let mut sorted: Vec<&Model> = models.to_vec();
    sorted.sort_by(|a, b| a.robot().name.cmp(&b.robot().name));
    let mods: Vec<Ident> = sorted.iter().map(|k| format_ident!("{}", k.robot().name)).collect();
    let files: Vec<String> = sorted.iter().map(|k| format!("{}.rs", k.robot().name)).collect();
    (sorted, mods, files)
}

/// An index's items, formatted, with its `@generated` header.
fn index_file(tokens: TokenStream) -> String {
    let file: syn::File = syn::parse2(tokens).expect("generated tokens parse as a file");
    format!(
        "// @generated by dhgen {VERSION}: do not edit; run `dhgen generate`.\n// The index of the generated modules, beside them in one directory.\n\n{}",
        space_items(&prettyplease::unparse(&file))
    )
}
