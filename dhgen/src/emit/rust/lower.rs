//! Lowering a function's DAG to tokens: its trigonometric setup, its `let`s and its entries.

use super::dag::{Dag, Node};
use super::{RustOptions, Spelling, trig};
use crate::emit::names;
use crate::kinematics::Kinematics;
use crate::sym::{Angle, AngleTerm, Atom, AtomId, Expr, Var, num};
use num_traits::{One, Signed};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use std::collections::{BTreeMap, HashMap};

/// Names and statements of one function body.
pub(super) struct Body<'a> {
    pub(super) kin: &'a Kinematics,
    pub(super) spelling: &'a Spelling,
    pub(super) dag: Dag,
    pub(super) uses: Vec<usize>,
    pub(super) bound: HashMap<usize, Ident>,
    pub(super) stmts: Vec<TokenStream>,
    pub(super) temps: usize,
    pub(super) trig: &'a BTreeMap<AtomId, Ident>,
    pub(super) opts: &'a RustOptions,
}

impl Body<'_> {
    pub(super) fn count_uses(&mut self, roots: &[usize]) {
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
    pub(super) fn tokens(&mut self, n: usize) -> TokenStream {
        if let Some(id) = self.bound.get(&n) {
            return quote!(#id);
        }
        let node = self.dag.nodes[n].clone();
        let ts = match node {
            Node::Num(bits) => self.opts.constant(f64::from_bits(bits)),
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
            Node::Add(mut terms) => {
                // A term that is not negated first: `c - a b`, not `-a b + c` (one negation
                // fewer).
                if let Some(pos) = terms.iter().position(|&t| !matches!(self.dag.nodes[t], Node::Neg(_))) {
                    let first = terms.remove(pos);
                    terms.insert(0, first);
                }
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
                    _ => 0.0,
                });
                let v = if matches!(self.kin.ctx.atom(id), Atom::Cos(_)) { x.cos() } else { x.sin() };
                if v < 0.0 {
                    let f = self.opts.float(-v);
                    quote!((-#f))
                } else {
                    self.opts.float(v)
                }
            }
            Atom::Sym(Var::Velocity(i)) => {
                let v = format_ident!("qd{}", i + 1);
                quote!(#v)
            }
            Atom::Sym(Var::Acceleration(i)) => {
                let v = format_ident!("qdd{}", i + 1);
                quote!(#v)
            }
            Atom::Sym(Var::Direction(i)) => {
                let v = format_ident!("qd{}", i + 1);
                quote!(sign(#v))
            }
            Atom::Sym(Var::Standard(k)) => {
                let k = proc_macro2::Literal::usize_unsuffixed(*k);
                quote!(beta[#k])
            }
            Atom::Sym(Var::Entry(..) | Var::Temp(_)) => unreachable!("a named symbol is built from its definition"),
            Atom::Sqrt2 => self.opts.constant(std::f64::consts::SQRT_2),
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
pub(super) fn angle_tokens(kin: &Kinematics, opts: &RustOptions, spelling: &Spelling, a: &Angle) -> TokenStream {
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
            AngleTerm::Var(
                Var::Entry(..)
                | Var::Velocity(_)
                | Var::Acceleration(_)
                | Var::Direction(_)
                | Var::Standard(_)
                | Var::Temp(_),
            ) => unreachable!("an angle is a combination of joints and parameters"),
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

/// Statements that define every trigonometric atom used in `roots`, and their identifiers; in
/// [`Mode::Lanes`], one call of `sin_cos_lanes` on lanes of angles.
fn trig_setup(
    kin: &Kinematics,
    opts: &RustOptions,
    dag: &Dag,
    roots: &[usize],
    mode: Mode,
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
        let mut binding = bind_angle(kin, opts, &Spelling::FORWARD, &angle, (c, s), (cname, sname), &mut names);
        if mode == Mode::Lanes && !reads_joint(&angle) {
            // The same angle in every lane (of the parameters alone).
            let x = &binding.x;
            binding.x = quote!(Lanes::splat(#x));
        }
        bound.push(binding);
    }
    let stmts = match mode {
        Mode::Scalar => trig::bind(opts, &bound),
        Mode::Lanes => trig::bind_lanes(&bound),
    };
    (stmts, names)
}

/// Whether an angle has a joint variable in it (else it is the same in every lane).
fn reads_joint(angle: &Angle) -> bool {
    angle.terms().iter().any(|(t, _)| matches!(t, AngleTerm::Var(Var::Joint(_))))
}

/// The angles computed at run time of the cosine and sine atoms among `atoms` (not constants,
/// nor, with the parameters folded, parameter-only angles), each with its cosine's and sine's
/// atom: one `sin_cos` an angle.
pub(super) fn angles_of(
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
pub(super) fn bind_angle(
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

/// How a body computes: on scalars, or on lanes of configurations (`Lanes<L>`, whose arithmetic
/// is the scalar one lane by lane: the same tokens, with the trigonometry through
/// `sin_cos_lanes`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Mode {
    /// One configuration.
    Scalar,
    /// A group of configurations, one a lane.
    Lanes,
}

/// The statements and the entry expressions of a function computing these groups of entries,
/// with one DAG for all (shared subexpressions across groups), and which joints (then whether
/// the parameters) it reads.
pub(super) fn body_entries(
    kin: &Kinematics,
    opts: &RustOptions,
    groups: &[Vec<&crate::sym::Poly>],
) -> (TokenStream, Vec<Vec<TokenStream>>, Vec<bool>) {
    let (stmts, entries, vars) = body_entries_vars(kin, opts, groups);
    (stmts, entries, used_of(kin, opts, &vars))
}

/// Which joints (then whether the parameters) these variables read.
fn used_of(kin: &Kinematics, opts: &RustOptions, vars: &[Var]) -> Vec<bool> {
    let mut used: Vec<bool> = (0..kin.dof()).map(|i| vars.contains(&Var::Joint(i))).collect();
    used.push(!opts.fold_params && vars.iter().any(|v| matches!(v, Var::Param(_))));
    used
}

/// [`body_entries`], with every variable the entries read (through the named symbols).
pub(super) fn body_entries_vars(
    kin: &Kinematics,
    opts: &RustOptions,
    groups: &[Vec<&crate::sym::Poly>],
) -> (TokenStream, Vec<Vec<TokenStream>>, Vec<Var>) {
    let (stmts, entries, vars, _) = body(kin, opts, groups, Mode::Scalar);
    (stmts, entries, vars)
}

/// A body's statements, its entries (in groups), which joints (then whether the parameters) it
/// reads, and whether each entry reads a joint.
pub(super) type LaneBody = (TokenStream, Vec<Vec<TokenStream>>, Vec<bool>, Vec<Vec<bool>>);

/// [`body_entries`] in [`Mode::Lanes`], with whether each entry reads a joint (is lanes of
/// values; the others are one scalar for every lane).
pub(super) fn body_lanes(kin: &Kinematics, opts: &RustOptions, groups: &[Vec<&crate::sym::Poly>]) -> LaneBody {
    let (stmts, entries, vars, per_entry) = body(kin, opts, groups, Mode::Lanes);
    (stmts, entries, used_of(kin, opts, &vars), per_entry)
}

/// A body's statements, entries, variables and whether each entry reads a joint, in either mode.
type Body4 = (TokenStream, Vec<Vec<TokenStream>>, Vec<Var>, Vec<Vec<bool>>);

/// [`body_entries`] in either mode, with every variable read and whether each entry reads a joint.
fn body(kin: &Kinematics, opts: &RustOptions, groups: &[Vec<&crate::sym::Poly>], mode: Mode) -> Body4 {
    let mut dag = Dag::default();
    let factored: Vec<Vec<Expr>> = groups.iter().map(|g| g.iter().map(|p| kin.ctx.factor(p)).collect()).collect();
    let roots: Vec<Vec<usize>> = factored.iter().map(|g| g.iter().map(|e| dag.expr(&kin.ctx, e)).collect()).collect();
    let flat: Vec<usize> = roots.iter().flatten().copied().collect();
    dag.share_products(&flat);
    let (trig_stmts, trig) = trig_setup(kin, opts, &dag, &flat, mode);
    let spelling = &Spelling::FORWARD;
    let mut b =
        Body { kin, spelling, dag, uses: vec![], bound: HashMap::new(), stmts: vec![], temps: 0, trig: &trig, opts };
    b.count_uses(&flat);
    let entries: Vec<Vec<TokenStream>> = roots.iter().map(|r| r.iter().map(|&n| b.tokens(n)).collect()).collect();
    let mut vars = Vec::new();
    let mut per_entry = Vec::new();
    for g in &factored {
        let mut flags = Vec::new();
        for e in g {
            let mut mine = Vec::new();
            kin.ctx.vars_of(e, &mut mine);
            flags.push(mine.iter().any(|v| matches!(v, Var::Joint(_))));
            vars.extend(mine);
        }
        per_entry.push(flags);
    }
    let stmts = b.stmts;
    (quote!(#trig_stmts #(#stmts)*), entries, vars, per_entry)
}
