//! The batch functions (`fk_many`, `fk_with_many`, `jacobian_many`, `points_many`): many
//! configurations a call, a group of `LANES` at a time in structure-of-arrays form.
//!
//! Each batch function has one lanes body (`fk_lanes::<V>`), generic over the lane type `V`
//! (the support's `Lane`): the group's configurations transposed into lanes (one value a
//! configuration), the function's own expression DAG lowered once in [`Mode::Lanes`] (the
//! statements of the scalar function on lanes, each product added to a sum fused into it by
//! `Lane::mul_add`, the trigonometry by `Lane::sin_cos`), and the entries transposed back out.
//! The support module's `batch` runs it on every group, padding the last one with copies of
//! its last configuration. Three lane types implement `Lane<L>` (`L` lanes): `Portable`, an
//! array whose arithmetic is the scalar one lane by lane, and, on x86-64 `std` modules, `Avx`,
//! one AVX register (`__m256d`, or `__m256` in `f32`: `LANES` lanes), and `Avx512`, one
//! AVX-512 register of twice as many (`__m512d`, `__m512`), whose arithmetic, fused
//! multiply-adds and branch-free `sin_cos` are written with `core::arch` intrinsics. The body
//! over `Avx` is compiled for AVX2 and FMA, the one over `Avx512` for AVX-512F too, and the
//! widest the CPU has is chosen at run time (detected once); `no_std` modules and other
//! targets have the portable body only.
//!
//! [`Mode::Lanes`]: super::lower::Mode::Lanes

use super::RustOptions;
use super::Scalar;
use super::lower::body_lanes;
use super::trig;
use crate::kinematics::Kinematics;
use crate::model::Model;
use crate::sym::Poly;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// The lane width of the portable and AVX2 bodies (`LANES`): four `f64` or eight `f32` fill one
/// AVX2 register. The AVX-512 bodies take twice as many.
fn lanes(opts: &RustOptions) -> usize {
    match opts.scalar {
        Scalar::F64 => 4,
        Scalar::F32 => 8,
    }
}

/// The robot's batch items: `LANES`, `fk_many` (and `fk_with_many`), `jacobian_many`, and
/// `POINTS` with `points_many` (and `points_with_many`) for a robot with points expressed in
/// frame 0.
pub(super) fn batch_fns(model: &Model, opts: &RustOptions, what: &str) -> TokenStream {
    let kin = model.kinematics();
    let ty = opts.ty();
    let width = proc_macro2::Literal::usize_unsuffixed(lanes(opts));
    let mut items = quote! {
        /// The configurations a batch function (`fk_many`, ...) computes side by side, one a
        /// SIMD lane: a group of `LANES` at a time (`2 * LANES` in its AVX-512 body).
        pub const LANES: usize = #width;
    };
    let doc_fk = format!(" {what} (as [`fk`]), for each configuration of `q`, into `out`.");
    let doc_fk_with = format!(" {what} (as [`fk_with`]), for each configuration of `q`, into `out`.");
    items.extend(lanes_fn(kin, opts, &format_ident!("fk_lanes"), Shape::Matrix(model.fk()), false));
    let matrix = quote!([[#ty; 4]; 4]);
    items.extend(entry(opts, "fk_many", &doc_fk, &matrix, "fk_lanes", false, &["q"]));
    if !opts.fold_params {
        items.extend(entry(opts, "fk_with_many", &doc_fk_with, &matrix, "fk_lanes", true, &["q"]));
    }
    if opts.jacobian || opts.ik {
        let end = model.robot().end_frame().name();
        let doc = format!(
            " The geometric Jacobian of frame {end} in the base frame 0 (as [`jacobian`]), for each configuration of `q`, into `out`."
        );
        items.extend(lanes_fn(kin, opts, &format_ident!("jacobian_lanes"), Shape::Jacobian(model.jacobian()), false));
        items.extend(entry(
            opts,
            "jacobian_many",
            &doc,
            &quote!([[#ty; DOF]; 6]),
            "jacobian_lanes",
            !opts.fold_params,
            &["q"],
        ));
    }
    let points: Vec<(&str, &[crate::sym::Poly; 3])> = model
        .points()
        .iter()
        .filter_map(|p| {
            let (_, v) = p.in_frames.iter().find(|(f, _)| *f == crate::robot::FrameRef::Link(0))?;
            Some((p.name.as_str(), v))
        })
        .collect();
    if !points.is_empty() {
        let names = points.iter().map(|(n, _)| *n);
        let n = proc_macro2::Literal::usize_unsuffixed(points.len());
        items.extend(quote! {
            /// The points of `points_many`, in its order: each one's position in frame 0.
            pub const POINTS: [&str; #n] = [#(#names),*];
        });
        // Each point from the link its frame is fixed to and its position in that link's frame.
        let srcs: Vec<(usize, [Poly; 3])> = points
            .iter()
            .map(|(name, _)| {
                let pm = model.points().iter().find(|p| p.name == *name).expect("a point of the model");
                let frame = &model.robot().points.iter().find(|p| p.name == *name).expect("a point of the robot").frame;
                let (link, up) = kin.from_link(frame);
                let local = std::array::from_fn(|j| {
                    (0..3).fold(up.p[j].clone(), |acc, m| acc.add(&up.r[j][m].mul(&pm.local[m])))
                });
                (link, local)
            })
            .collect();
        items.extend(lanes_fn(kin, opts, &format_ident!("points_lanes"), Shape::Points(srcs), false));
        let out = quote!([[#ty; 3]; #n]);
        let doc = " The position of every point of [`POINTS`] in frame 0, for each configuration of `q`, into `out`";
        let doc_default = format!("{doc}, at the default parameters.");
        items.extend(entry(opts, "points_many", &doc_default, &out, "points_lanes", false, &["q"]));
        if !opts.fold_params {
            let doc_with = format!("{doc}, with the given parameters.");
            items.extend(entry(opts, "points_with_many", &doc_with, &out, "points_lanes", true, &["q"]));
        }
    }
    if let Some(dm) = model.dynamics().filter(|_| opts.dynamics) {
        items.extend(dynamics_many(kin, dm, opts));
    }
    items
}

/// The batch functions of the dynamic model: `inverse_dynamics_many`, `gravity_many` and
/// `mass_matrix_many` (and their `_with_many` forms), each state's inputs in their own slices.
fn dynamics_many(kin: &Kinematics, dm: &crate::dynamics::DynamicModel, opts: &RustOptions) -> TokenStream {
    let ty = opts.ty();
    let vector = quote!([#ty; DOF]);
    let matrix_ty = quote!([[#ty; DOF]; DOF]);
    // No `coriolis_many`: `c = τ(q, q̇, 0) - g(q)` is two of these, and its body costs as much
    // to compile as the inverse dynamics'.
    let functions = [
        (
            "inverse_dynamics",
            "The inverse dynamics `τ` (as [`inverse_dynamics`])",
            true,
            dm.tau.iter().collect::<Vec<&Poly>>(),
            false,
        ),
        ("gravity", "The gravity torques `g(q)` (as [`gravity`])", false, dm.gravity.iter().collect(), false),
        ("mass_matrix", "The mass matrix `M(q)` (as [`mass_matrix`])", false, dm.mass.iter().flatten().collect(), true),
    ];
    let mut items = TokenStream::new();
    // Each function: whether it takes states (q, q̇, q̈) rather than configurations, and whether
    // its entries fill a matrix rather than a vector.
    for (name, what, states, entries, matrix) in functions {
        let body = format!("{name}_lanes");
        let out = if matrix { &matrix_ty } else { &vector };
        items.extend(lanes_fn(kin, opts, &format_ident!("{body}"), Shape::Flat(entries, out.clone(), matrix), states));
        let inputs = if states { "each state `(q[i], qd[i], qdd[i])`" } else { "each configuration of `q`" };
        let doc = format!(" {what}, for {inputs}, into `out`, at the default parameters.");
        let names: &[&str] = if states { &["q", "qd", "qdd"] } else { &["q"] };
        items.extend(entry(opts, &format!("{name}_many"), &doc, out, &body, false, names));
        if !opts.fold_params {
            let doc = format!(" {what}, for {inputs}, into `out`, with the given parameters.");
            items.extend(entry(opts, &format!("{name}_with_many"), &doc, out, &body, true, names));
        }
    }
    items.extend(forward_lanes(kin, dm, opts));
    let what = "The forward dynamics `q̈` (as [`forward_dynamics`])";
    let inputs = "each state `(q[i], qd[i], tau[i])`";
    let doc = format!(" {what}, for {inputs}, into `out`, at the default parameters.");
    let states = ["q", "qd", "tau"];
    items.extend(entry(opts, "forward_dynamics_many", &doc, &vector, "forward_dynamics_lanes", false, &states));
    if !opts.fold_params {
        let doc = format!(" {what}, for {inputs}, into `out`, with the given parameters.");
        items.extend(entry(opts, "forward_dynamics_with_many", &doc, &vector, "forward_dynamics_lanes", true, &states));
    }
    items
}

/// The lanes body of `forward_dynamics_many`: `M`'s entries that the factorization reads and
/// the bias `h = c + g` on lanes from one body (as the scalar `forward_dynamics`), then the same
/// unrolled `L D Lᵀ` ([`super::dynamics::ldlt_steps`]) on lanes.
fn forward_lanes(kin: &Kinematics, dm: &crate::dynamics::DynamicModel, opts: &RustOptions) -> TokenStream {
    use super::dynamics::{factor_inputs, factor_names, ldlt_steps};
    let dof = kin.dof();
    let ty = opts.ty();
    let groups = factor_inputs(dm);
    let (stmts, entries, used, constants, vars) = body_lanes(kin, opts, &groups);
    let value = |g: usize, k: usize| match &constants[g][k] {
        Some(c) => quote!(V::splat(#c)),
        None => entries[g][k].clone(),
    };
    let m_values: Vec<TokenStream> = (0..groups[0].len()).map(|k| value(0, k)).collect();
    let h_values: Vec<TokenStream> = (0..dof).map(|k| value(1, k)).collect();
    let (m_names, h_names) = factor_names(dm);
    let (one, zero) = (opts.float(1.0), opts.float(0.0));
    let (steps, xs) = ldlt_steps(dm, &quote!(V::splat(#one)), &quote!(V::splat(#zero)), &|i| {
        let t = format_ident!("tau{}", i + 1);
        quote!(#t)
    });
    let load = |name: &str, read: &dyn Fn(usize) -> bool| -> TokenStream {
        let id = format_ident!("{name}");
        let loads = (0..dof).filter(|&i| read(i)).map(|i| {
            let v = format_ident!("{name}{}", i + 1);
            let j = proc_macro2::Literal::usize_unsuffixed(i);
            quote!(let #v: V = column(#id, #j);)
        });
        quote!(#(#loads)*)
    };
    let has = |v: crate::sym::Var| vars.contains(&v);
    let loads_q = load("q", &|i| used[i]);
    let loads_qd = load("qd", &|i| {
        has(crate::symbols::velocity(i)) || has(crate::sym::Var::Of(crate::sym::Family::DIRECTION, i, 0))
    });
    let loads_tau = load("tau", &|_| true);
    let arg = |name: &str, loads: &TokenStream| {
        let id = if loads.is_empty() { format_ident!("_{name}") } else { format_ident!("{name}") };
        quote!(#id: &[[#ty; DOF]; L])
    };
    let (q_arg, qd_arg) = (arg("q", &loads_q), arg("qd", &loads_qd));
    let args = if opts.fold_params {
        quote!(#q_arg, #qd_arg, tau: &[[#ty; DOF]; L], out: &mut [[#ty; DOF]; L])
    } else {
        let p = if used[dof] { format_ident!("p") } else { format_ident!("_p") };
        quote!(#q_arg, #qd_arg, tau: &[[#ty; DOF]; L], #p: &Params, out: &mut [[#ty; DOF]; L])
    };
    let doc = " The body of `forward_dynamics_many` on one group of `L` states: `M`, `c + g` and the \
               `L D Lᵀ` solve on lanes.";
    quote! {
        #[doc = #doc]
        #[inline(always)]
        #[allow(clippy::approx_constant)]
        fn forward_dynamics_lanes<V: Lane<L>, const L: usize>(#args) {
            #loads_q
            #loads_qd
            #loads_tau
            #stmts
            let [#(#m_names),*] = [#(#m_values),*];
            let [#(#h_names),*] = [#(#h_values),*];
            #steps
            let e = [#(V::store(#xs)),*];
            for (l, o) in out.iter_mut().enumerate() {
                *o = core::array::from_fn(|i| e[i][l]);
            }
        }
    }
}

/// What a lanes body computes.
enum Shape<'m> {
    /// `fk`'s matrix.
    Matrix(&'m crate::kinematics::Transform),
    /// The Jacobian, given by its columns, written row-major.
    Jacobian(&'m [[Poly; 6]]),
    /// Entries written in order into an output of this type (a vector or a row-major matrix of
    /// the dynamic model), and whether that output is a matrix.
    Flat(Vec<&'m Poly>, TokenStream, bool),
    /// Points in frame 0, each given by a link and its position in that link's frame: the link
    /// frames multiplied out on lanes, `T0i = T0(i-1)·T(i-1,i)` (each once for all its points),
    /// then `T0i·p`.
    Points(Vec<(usize, [Poly; 3])>),
}

/// One output entry of a lanes body: a constant, or lanes.
enum Cell {
    Constant(TokenStream),
    Lanes(TokenStream),
}

/// Whether every cell of a run is a constant (written as it is, not from lanes).
fn all_constant(cells: &[Cell]) -> bool {
    cells.iter().all(|c| matches!(c, Cell::Constant(_)))
}

/// A value of the points' arithmetic: a number known when generating, or lanes.
#[derive(Clone)]
enum Value {
    Num(f64),
    Lanes(TokenStream),
}

/// `Σ a·b (+ plus)` on lanes, products with a zero left out, products of numbers folded into one
/// number, `±1·x` as `±x`, the others fused (`V::mul_add`).
fn dot(opts: &RustOptions, terms: &[(&Value, &Value)], plus: Option<&Value>) -> Value {
    let mut num = 0.0;
    let mut acc: Option<TokenStream> = None;
    let lanes = |x: TokenStream, negated: bool, acc: &mut Option<TokenStream>| {
        *acc = Some(match (acc.take(), negated) {
            (None, false) => x,
            (None, true) => quote!(-#x),
            (Some(a), false) => quote!(#a + #x),
            (Some(a), true) => quote!(#a - #x),
        });
    };
    if let Some(p) = plus {
        match p {
            Value::Num(x) => num += x,
            Value::Lanes(x) => lanes(x.clone(), false, &mut acc),
        }
    }
    for (a, b) in terms {
        match (a, b) {
            (Value::Num(x), Value::Num(y)) => num += x * y,
            (Value::Num(x), _) | (_, Value::Num(x)) if *x == 0.0 => {}
            (Value::Num(x), Value::Lanes(y)) | (Value::Lanes(y), Value::Num(x)) if x.abs() == 1.0 => {
                lanes(y.clone(), *x < 0.0, &mut acc)
            }
            (Value::Num(x), Value::Lanes(y)) | (Value::Lanes(y), Value::Num(x)) => {
                let x = opts.float(*x);
                acc = Some(match acc.take() {
                    None => quote!(V::splat(#x) * #y),
                    Some(a) => quote!(V::mul_add(V::splat(#x), #y, #a)),
                });
            }
            (Value::Lanes(x), Value::Lanes(y)) => {
                acc = Some(match acc.take() {
                    None => quote!(#x * #y),
                    Some(a) => quote!(V::mul_add(#x, #y, #a)),
                });
            }
        }
    }
    match acc {
        None => Value::Num(num),
        Some(a) if num == 0.0 => Value::Lanes(a),
        Some(a) => {
            let n = opts.float(num);
            Value::Lanes(quote!(#a + V::splat(#n)))
        }
    }
}

/// Which entries of the link frames the points read, directly or through later frames: the
/// zeros of the link transforms propagated down the chain `T0i = T0(i-1)·T(i-1,i)`.
struct Plan {
    /// The last link a point is on.
    last: usize,
    /// For each `T(i-1,i)`, `i = 1..=last`, the entries read.
    link: Vec<[bool; 12]>,
    /// For each `T0i`, `i = 0..=last`, the entries read.
    frame: Vec<[bool; 12]>,
}

impl Plan {
    fn of(kin: &Kinematics, points: &[(usize, [Poly; 3])]) -> Plan {
        let last = points.iter().map(|(k, _)| *k).max().unwrap_or(0);
        let links: Vec<[bool; 12]> = kin.links[..last]
            .iter()
            .map(|t| {
                let nz: Vec<bool> = t.entries().map(|e| !e.is_zero()).collect();
                std::array::from_fn(|k| nz[k])
            })
            .collect();
        // Which entries of each T0i are not zero.
        let mut nonzero: Vec<[bool; 12]> = vec![std::array::from_fn(|k| k % 5 == 0)];
        for l in &links {
            let t = nonzero[nonzero.len() - 1];
            nonzero.push(std::array::from_fn(|e| {
                let (r, c) = (e / 4, e % 4);
                (0..3).any(|k| t[4 * r + k] && l[4 * k + c]) || (c == 3 && t[4 * r + 3])
            }));
        }
        let mut frame = vec![[false; 12]; last + 1];
        for (k, p) in points {
            for j in 0..3 {
                frame[*k][4 * j + 3] = true;
                for m in 0..3 {
                    frame[*k][4 * j + m] |= !p[m].is_zero();
                }
            }
        }
        let mut link = vec![[false; 12]; last];
        for i in (1..=last).rev() {
            let t = nonzero[i - 1];
            for e in 0..12 {
                let (r, c) = (e / 4, e % 4);
                if !frame[i][e] || !nonzero[i][e] {
                    frame[i][e] = false;
                    continue;
                }
                for k in 0..3 {
                    if t[4 * r + k] && links[i - 1][4 * k + c] {
                        frame[i - 1][4 * r + k] = true;
                        link[i - 1][4 * k + c] = true;
                    }
                }
                if c == 3 && t[4 * r + 3] {
                    frame[i - 1][4 * r + 3] = true;
                }
            }
        }
        Plan { last, link, frame }
    }
}

/// A value bound to a `let` when it is lanes (a number stays a number).
fn bind(lets: &mut Vec<TokenStream>, v: Value, id: &Ident) -> Value {
    match v {
        Value::Num(_) => v,
        Value::Lanes(x) => {
            lets.push(quote!(let #id = #x;));
            Value::Lanes(quote!(#id))
        }
    }
}

/// The lanes body of a batch function: a group of `LANES` configurations in, their outputs out,
/// four entries at a time through `Lane::write4`, eight through `Lane::write8` in `f32` (each
/// configuration's output is a flat run of entries).
fn lanes_fn(kin: &Kinematics, opts: &RustOptions, name: &Ident, shape: Shape<'_>, states: bool) -> TokenStream {
    let dof = kin.dof();
    let ty = opts.ty();
    let (z, o) = (opts.float(0.0), opts.float(1.0));
    let groups: Vec<Vec<&Poly>> = match &shape {
        Shape::Matrix(t) => vec![t.entries().collect()],
        Shape::Jacobian(cols) => vec![(0..6).flat_map(|r| cols.iter().map(move |c| &c[r])).collect()],
        Shape::Flat(entries, _, _) => vec![entries.clone()],
        Shape::Points(points) => {
            // The entries of the links' transforms that the points need and that are not
            // constants, then the points' positions that are not.
            let plan = Plan::of(kin, points);
            let links = kin.links[..plan.last]
                .iter()
                .enumerate()
                .flat_map(|(i, t)| t.entries().zip(plan.link[i]).filter_map(|(e, n)| n.then_some(e)));
            vec![links.chain(points.iter().flat_map(|(_, l)| l.iter())).filter(|e| e.as_constant().is_none()).collect()]
        }
    };
    let (stmts, entries, used, constants, vars) = body_lanes(kin, opts, &groups);
    let cell = |g: usize, k: usize| match &constants[g][k] {
        Some(c) => Cell::Constant(c.clone()),
        None => Cell::Lanes(entries[g][k].clone()),
    };
    let mut lets = Vec::new();
    // The `let`s of each link frame `T0i` (for the points), each emitted before the first
    // entries that read it, and the frame each entry reads.
    let mut frame_lets: Vec<Vec<TokenStream>> = Vec::new();
    let mut reads_frame: Vec<usize> = Vec::new();
    let (ret, cells): (TokenStream, Vec<Cell>) = match &shape {
        Shape::Matrix(_) => {
            let mut cells: Vec<Cell> = (0..12).map(|k| cell(0, k)).collect();
            cells.extend([z.clone(), z.clone(), z.clone(), o.clone()].map(Cell::Constant));
            (quote!([[#ty; 4]; 4]), cells)
        }
        Shape::Jacobian(_) => (quote!([[#ty; DOF]; 6]), (0..6 * dof).map(|k| cell(0, k)).collect()),
        Shape::Flat(entries, ret, _) => (ret.clone(), (0..entries.len()).map(|k| cell(0, k)).collect()),
        Shape::Points(points) => {
            // Each entry that is not a constant is the next root of the one group, bound once.
            let plan = Plan::of(kin, points);
            let last = plan.last;
            let mut next = 0usize;
            let mut value = |e: &Poly, lets: &mut Vec<TokenStream>, id: Ident| match e.as_constant() {
                Some(c) => Value::Num(crate::sym::num::to_f64(&c)),
                None => {
                    next += 1;
                    bind(lets, Value::Lanes(entries[0][next - 1].clone()), &id)
                }
            };
            // The entries a point does not need stand as zeros (nothing needed reads them).
            let link_values: Vec<Vec<Value>> =
                kin.links[..last]
                    .iter()
                    .enumerate()
                    .map(|(i, t)| {
                        t.entries()
                            .zip(plan.link[i])
                            .enumerate()
                            .map(|(k, (e, n))| {
                                if n { value(e, &mut lets, format_ident!("l{}_{}", i + 1, k)) } else { Value::Num(0.0) }
                            })
                            .collect()
                    })
                    .collect();
            let locals: Vec<[Value; 3]> = points
                .iter()
                .enumerate()
                .map(|(n, (_, l))| std::array::from_fn(|m| value(&l[m], &mut lets, format_ident!("p{}_{}", n, m))))
                .collect();
            // T0i, row-major 3×4, for i = 0..=last: the entries the points need.
            let mut frames: Vec<Vec<Value>> =
                vec![(0..12).map(|k| Value::Num(if k % 5 == 0 { 1.0 } else { 0.0 })).collect()];
            for (i, l) in link_values.iter().enumerate() {
                let t = &frames[i];
                let mut next = Vec::new();
                let mut mine = Vec::new();
                for r in 0..3 {
                    for c in 0..4 {
                        if !plan.frame[i + 1][4 * r + c] {
                            next.push(Value::Num(0.0));
                            continue;
                        }
                        let terms: Vec<(&Value, &Value)> = (0..3).map(|k| (&t[4 * r + k], &l[4 * k + c])).collect();
                        let plus = if c == 3 { Some(&t[4 * r + 3]) } else { None };
                        let v = dot(opts, &terms, plus);
                        next.push(bind(&mut mine, v, &format_ident!("f{}_{}{}", i + 1, r, c)));
                    }
                }
                frames.push(next);
                frame_lets.push(mine);
            }
            let mut cells = Vec::new();
            for ((k, _), l) in points.iter().zip(&locals) {
                let t = &frames[*k];
                reads_frame.extend([*k; 3]);
                for j in 0..3 {
                    let terms: Vec<(&Value, &Value)> = (0..3).map(|m| (&t[4 * j + m], &l[m])).collect();
                    cells.push(match dot(opts, &terms, Some(&t[4 * j + 3])) {
                        Value::Num(x) => Cell::Constant(opts.float(x)),
                        Value::Lanes(x) => Cell::Lanes(x),
                    });
                }
            }
            let n = proc_macro2::Literal::usize_unsuffixed(cells.len() / 3);
            (quote!([[#ty; 3]; #n]), cells)
        }
    };
    // Four entries at a time: transposed into each configuration's run (a block of constants
    // written as it is); the last entries, fewer than four, lane by lane.
    let mut blocks = Vec::new();
    let mut writes = Vec::new();
    let stride = proc_macro2::Literal::usize_unsuffixed(cells.len());
    // Entry `k` of lane `l`'s run.
    let index = |k: usize| {
        let k = proc_macro2::Literal::usize_unsuffixed(k);
        if k.to_string() == "0" { quote!(l * #stride) } else { quote!(l * #stride + #k) }
    };
    let mut tail = Vec::new();
    // Blocks of four entries in the order of the frames they read (the points of a link after
    // its frame); in `f32`, two neighbouring blocks that read the same frames go out together
    // (`Lane::write8`, one 8 × 8 transpose where the lanes are eight).
    let needs = |b: usize| reads_frame.iter().skip(4 * b).take(4).max().copied().unwrap_or(0);
    let count = cells.len().div_ceil(4);
    let mut units: Vec<(usize, usize)> = Vec::new();
    let mut b = 0;
    while b < count {
        let pair = opts.scalar == Scalar::F32
            && 4 * b + 8 <= cells.len()
            && needs(b) == needs(b + 1)
            && !all_constant(&cells[4 * b..4 * b + 8]);
        let n = if pair { 2 } else { 1 };
        units.push((b, n));
        b += n;
    }
    units.sort_by_key(|&(b, _)| needs(b));
    let mut frames_done = 0usize;
    for (b, n) in units {
        let needs = needs(b);
        while frames_done < needs {
            blocks.append(&mut frame_lets[frames_done]);
            frames_done += 1;
        }
        let block = &cells[4 * b..(4 * b + 4 * n).min(cells.len())];
        let lanes = |chunk: &[Cell]| -> Vec<TokenStream> {
            chunk
                .iter()
                .map(|c| match c {
                    Cell::Constant(c) => quote!(V::splat(#c)),
                    Cell::Lanes(x) => x.clone(),
                })
                .collect()
        };
        // A pair (never all constants): one write of eight.
        if n == 2 {
            let a = proc_macro2::Literal::usize_unsuffixed(4 * b);
            let xs = lanes(block);
            blocks.push(quote!(V::write8([#(#xs),*], o, #stride, #a);));
            continue;
        }
        for (m, chunk) in block.chunks(4).enumerate() {
            let first = 4 * (b + m);
            let a = proc_macro2::Literal::usize_unsuffixed(first);
            let n = proc_macro2::Literal::usize_unsuffixed(chunk.len());
            if all_constant(chunk) {
                let cs = chunk.iter().map(|c| match c {
                    Cell::Constant(c) | Cell::Lanes(c) => c,
                });
                let at = index(first);
                writes.push(quote!(o[#at..][..#n].copy_from_slice(&[#(#cs),*]);));
            } else if chunk.len() == 4 {
                let xs = lanes(chunk);
                blocks.push(quote!(V::write4([#(#xs),*], o, #stride, #a);));
            } else {
                for (k, c) in chunk.iter().enumerate() {
                    let at = index(first + k);
                    match c {
                        Cell::Constant(c) => writes.push(quote!(o[#at] = #c;)),
                        Cell::Lanes(x) => {
                            let i = proc_macro2::Literal::usize_unsuffixed(tail.len());
                            tail.push(quote!(V::store(#x)));
                            writes.push(quote!(o[#at] = e[#i][l];));
                        }
                    }
                }
            }
        }
    }
    let e = if tail.is_empty() { quote!() } else { quote!(let e = [#(#tail),*];) };
    let fill = if writes.is_empty() {
        quote!()
    } else {
        quote! {
            for l in 0..L {
                #(#writes)*
            }
        }
    };
    // Each joint's columns the body reads: q, and q̇ (the friction's direction too) and q̈.
    let reads = |name: &str, input: bool, read: &dyn Fn(usize) -> bool| -> (TokenStream, TokenStream) {
        let id = format_ident!("{name}");
        if !input {
            return (TokenStream::new(), TokenStream::new());
        }
        let loads: Vec<TokenStream> = (0..dof)
            .filter(|&i| read(i))
            .map(|i| {
                let v = format_ident!("{name}{}", i + 1);
                let j = proc_macro2::Literal::usize_unsuffixed(i);
                quote!(let #v: V = column(#id, #j);)
            })
            .collect();
        let arg = if loads.is_empty() { format_ident!("_{name}") } else { id };
        (quote!(#arg: &[[#ty; DOF]; L],), quote!(#(#loads)*))
    };
    let has = |v: crate::sym::Var| vars.contains(&v);
    let (q_arg, q_in) = reads("q", true, &|i| used[i]);
    let (qd_arg, qd_in) = reads("qd", states, &|i| {
        has(crate::symbols::velocity(i)) || has(crate::sym::Var::Of(crate::sym::Family::DIRECTION, i, 0))
    });
    let (qdd_arg, qdd_in) = reads("qdd", states, &|i| has(crate::symbols::acceleration(i)));
    let inputs = quote!(#q_arg #qd_arg #qdd_arg);
    let loads = quote!(#q_in #qd_in #qdd_in);
    let args = if opts.fold_params {
        quote!(#inputs out: &mut [#ret; L])
    } else {
        let p = if used[dof] { format_ident!("p") } else { format_ident!("_p") };
        quote!(#inputs #p: &Params, out: &mut [#ret; L])
    };
    // Each configuration's output as one run of entries: a vector is flattened once, a matrix twice.
    let flatten = match &shape {
        Shape::Flat(_, _, false) => quote!(.as_flattened_mut()),
        _ => quote!(.as_flattened_mut().as_flattened_mut()),
    };
    let doc = format!(
        " The body of a batch function on one group of `L` configurations: every entry computed on lanes, then written out {} at a time.",
        if opts.scalar == Scalar::F32 { "eight" } else { "four" }
    );
    // A body whose every entry is a constant (the SCARA's gravity torques) computes nothing on lanes.
    let constant = groups.iter().flatten().all(|e| e.as_constant().is_some());
    let allow = if constant {
        quote!(#[allow(clippy::approx_constant, clippy::extra_unused_type_parameters)])
    } else {
        quote!(#[allow(clippy::approx_constant)])
    };
    quote! {
        #[doc = #doc]
        #[inline(always)]
        #allow
        fn #name<V: Lane<L>, const L: usize>(#args) {
            #loads
            #stmts
            #(#lets)*
            let o = out #flatten;
            #(#blocks)*
            #e
            #fill
        }
    }
}

/// A batch function `name(q, [p,] out)` over the lanes body `body`, with its portable and AVX2
/// bodies and the run-time choice between them (`std` on x86-64), or the portable body alone.
fn entry(
    opts: &RustOptions,
    name: &str,
    doc: &str,
    out: &TokenStream,
    body: &str,
    with_params: bool,
    inputs: &[&str],
) -> TokenStream {
    let ty = opts.ty();
    let name = format_ident!("{name}");
    let body = format_ident!("{body}");
    // The inputs: q alone, or a state's (q, q̇ and q̈, or q, q̇ and τ) in the same place of each slice.
    let states = inputs.len() > 1;
    let names: Vec<Ident> = inputs.iter().map(|n| format_ident!("{n}")).collect();
    let inputs = quote!(#(#names: &[[#ty; DOF]],)*);
    let (args, pass) = match (opts.fold_params, with_params) {
        (false, true) => (quote!(#inputs p: &Params, out: &mut [#out]), quote!(#(#names,)* p, out)),
        _ => (quote!(#inputs out: &mut [#out]), quote!(#(#names,)* out)),
    };
    let params = match (opts.fold_params, with_params) {
        (true, _) => quote!(),
        (false, true) => quote!(p,),
        (false, false) => quote!(&Params::DEFAULT,),
    };
    // The lanes body on a lane type and its width.
    let call = |lane: TokenStream| match (states, opts.fold_params) {
        (false, true) => quote!(#body::<#lane>),
        (false, false) => quote!(|q, o| #body::<#lane>(q, #params o)),
        (true, _) => quote!(|[#(#names),*], o| #body::<#lane>(#(#names,)* #params o)),
    };
    let run = |call: TokenStream| {
        if states { quote!(batch_states([#(#names),*], out, #call);) } else { quote!(batch(q, out, #call);) }
    };
    let (narrow, wide) =
        (proc_macro2::Literal::usize_unsuffixed(lanes(opts)), proc_macro2::Literal::usize_unsuffixed(2 * lanes(opts)));
    let (portable_run, avx_run, avx512_run) =
        (run(call(quote!(Portable, #narrow))), run(call(quote!(Avx, #narrow))), run(call(quote!(Avx512, #wide))));
    let panics = if states {
        format!(
            " If {} and `out` differ in length.",
            names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
        )
    } else {
        " If `q` and `out` differ in length (as `copy_from_slice`).".to_string()
    };
    let lanes_doc: &[&str] = if opts.no_std {
        &[" The configurations go `LANES` at a time, side by side in lanes."]
    } else {
        &[
            " The configurations go `LANES` at a time, side by side in SIMD lanes; on x86-64 a body",
            " compiled for AVX2 and FMA runs when the CPU has them, and one on `2 * LANES` at a time",
            " in AVX-512 registers when it has AVX-512F and VL too.",
        ]
    };
    let docs = quote! {
        #[doc = #doc]
        ///
        #(#[doc = #lanes_doc])*
        ///
        /// # Panics
        #[doc = #panics]
    };
    if opts.no_std {
        return quote! {
            #docs
            pub fn #name(#args) {
                #portable_run
            }
        };
    }
    let portable = format_ident!("{name}_portable");
    let avx2 = format_ident!("{name}_avx2");
    let avx512 = format_ident!("{name}_avx512");
    let doc_portable = format!(" [`{name}`] with its portable body (SSE2 on x86-64), whatever the CPU.");
    let doc_avx2 = format!(
        " [`{name}`] with its body compiled for AVX2 and FMA: call it only where the CPU has both (`is_x86_feature_detected!`)."
    );
    let doc_avx512 = format!(
        " [`{name}`] with its body on 512-bit lanes (`2 * LANES` configurations at a time), compiled for AVX-512F, AVX2 and FMA: call it only where the CPU has AVX2, FMA, AVX-512F and AVX-512VL (`is_x86_feature_detected!`)."
    );
    quote! {
        #docs
        #[inline]
        pub fn #name(#args) {
            #[cfg(target_arch = "x86_64")]
            match simd() {
                Simd::Avx512 => return unsafe { #avx512(#pass) },
                Simd::Avx2 => return unsafe { #avx2(#pass) },
                Simd::Portable => {}
            }
            #portable(#pass)
        }

        #[doc = #doc_portable]
        #[doc(hidden)]
        pub fn #portable(#args) {
            #portable_run
        }

        #[doc = #doc_avx2]
        #[doc(hidden)]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        pub fn #avx2(#args) {
            #avx_run
        }

        #[doc = #doc_avx512]
        #[doc(hidden)]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
        pub fn #avx512(#args) {
            #avx512_run
        }
    }
}

/// The support of the batch functions: the `Lane` trait, its `Portable` and (x86-64, `std`)
/// `Avx` and `Avx512` lane types, `column`, the `batch` driver, the detection of AVX2, FMA
/// and AVX-512, and the scalar bodies' `Kernel` (nothing unless the batch functions or a
/// scalar AVX2 body are emitted). The portable lanes' `sin_cos` is the kernel's
/// `sin_cos_one`, lane by lane.
pub(super) fn support(opts: &RustOptions) -> TokenStream {
    if !opts.batch && !opts.vector_trig() {
        return TokenStream::new();
    }
    let ty = opts.ty();
    let f32 = opts.scalar == Scalar::F32;
    let width = lanes(opts);
    let w = proc_macro2::Literal::usize_unsuffixed(width);
    let (zero, one) = (opts.float(0.0), opts.float(1.0));
    let lane: Vec<proc_macro2::Literal> = (0..width).map(proc_macro2::Literal::usize_unsuffixed).collect();
    let limit_value = if f32 { trig::LIMIT_F32 } else { trig::LIMIT };
    let limit = opts.float(limit_value);
    let lane_doc = format!(
        " The sine and cosine of every lane of every angle, by the kernel; an angle with a lane of magnitude {limit_value:e} or more, infinite or NaN goes to the library's `sin` and `cos` (tested after the kernel's arithmetic of all angles, all at once, then out of line: the results stay in registers)."
    );
    // `sin_cos_all` tests its angles' lanes together, one branch (`&`, not `&&`): a branch an
    // angle made the PUMA 560's AVX-512 `fk_many` 4% slower (the median of 41 interleaved rounds,
    // seven runs: 1.3-7.2%). The scalar bodies' `sin_cos_in` tests each register after its
    // kernel, not through `sin_cos_all`: through it, the PUMA's scalar `fk` took 34-36 against
    // 26-32 ns (the same instructions, the test moved ahead of the kernel).
    let (sin, cos) = match (opts.no_std, f32) {
        (true, true) => (quote!(libm::sinf), quote!(libm::cosf)),
        (true, false) => (quote!(libm::sin), quote!(libm::cos)),
        (false, _) => (quote!(#ty::sin), quote!(#ty::cos)),
    };
    // Eight entries at a time, in `f32` only (the lanes bodies of `f64` write four).
    let write8 = if f32 {
        quote! {
            /// [`Lane::write4`] of eight entries, `x[0..4]` at `at` and `x[4..8]` at `at + 4`.
            #[inline(always)]
            fn write8(x: [Self; 8], out: &mut [#ty], stride: usize, at: usize) {
                let [a, b, c, d, e, f, g, h] = x;
                Self::write4([a, b, c, d], out, stride, at);
                Self::write4([e, f, g, h], out, stride, at + 4);
            }
        }
    } else {
        TokenStream::new()
    };
    let mut out = quote! {
        /// A group of configurations side by side, one value a configuration (a lane): the
        /// arithmetic of the batch functions' lanes bodies.
        pub trait Lane<const L: usize>:
            Copy
            + core::ops::Add<Output = Self>
            + core::ops::Sub<Output = Self>
            + core::ops::Mul<Output = Self>
            + core::ops::Div<Output = Self>
            + core::ops::Neg<Output = Self>
        {
            /// The same value in every lane.
            fn splat(x: #ty) -> Self;
            /// The lanes of an array.
            fn load(x: [#ty; L]) -> Self;
            /// The lanes as an array.
            fn store(self) -> [#ty; L];
            /// `a·b + c`, fused where the lanes are vector registers (FMA).
            fn mul_add(a: Self, b: Self, c: Self) -> Self;
            /// `c − a·b`, fused where the lanes are vector registers (FMA).
            fn neg_mul_add(a: Self, b: Self, c: Self) -> Self;
            /// Whether every lane is of magnitude below the kernel's limit (not infinite nor NaN).
            fn small(self) -> bool;
            /// `sign(x)` of every lane: 1, -1, or 0 at 0 and NaN (the direction of a Coulomb
            /// friction).
            fn sign(self) -> Self;
            /// The sine and cosine of every lane by the module's kernel (as `sin_cos_one`, within
            /// its rounding), for lanes that are [`Lane::small`].
            fn sin_cos(self) -> (Self, Self);
            /// The sine and cosine of every lane by the library.
            fn sin_cos_library(self) -> (Self, Self);
            #[doc = #lane_doc]
            #[inline(always)]
            fn sin_cos_all<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
                let (mut s, mut c) = (x, x);
                for k in 0..N {
                    (s[k], c[k]) = x[k].sin_cos();
                }
                let mut small = true;
                for v in &x {
                    small &= v.small();
                }
                if !small {
                    for k in 0..N {
                        if !x[k].small() {
                            (s[k], c[k]) = sin_cos_cold(x[k]);
                        }
                    }
                }
                (s, c)
            }
            /// Writes four entries of every lane, `[x[0][l], x[1][l], x[2][l], x[3][l]]`, at
            /// `out[l * stride + at..][..4]` for each lane `l` (lane `l`'s output is the run of
            /// `stride` entries from `l * stride`).
            fn write4(x: [Self; 4], out: &mut [#ty], stride: usize, at: usize);
            #write8
        }

        /// [`Lane::sin_cos_library`] out of line, for the rare angles beyond the kernel's limit:
        /// inlined, its calls made the kernel's results of every angle go through memory.
        #[cold]
        #[inline(never)]
        pub fn sin_cos_cold<V: Lane<L>, const L: usize>(x: V) -> (V, V) {
            x.sin_cos_library()
        }

        /// Lanes as an array, whose arithmetic is the scalar one lane by lane (any target).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Portable(pub [#ty; #w]);

        impl Lane<#w> for Portable {
            #[inline(always)]
            fn splat(x: #ty) -> Self {
                Self([x; #w])
            }

            #[inline(always)]
            fn load(x: [#ty; #w]) -> Self {
                Self(x)
            }

            #[inline(always)]
            fn store(self) -> [#ty; #w] {
                self.0
            }

            #[inline(always)]
            fn mul_add(a: Self, b: Self, c: Self) -> Self {
                a * b + c
            }

            #[inline(always)]
            fn neg_mul_add(a: Self, b: Self, c: Self) -> Self {
                c - a * b
            }

            #[inline(always)]
            fn small(self) -> bool {
                self.0.iter().all(|x| x.abs() < #limit)
            }

            #[inline(always)]
            fn sign(self) -> Self {
                Self(self.0.map(|x| if x > #zero { #one } else if x < #zero { -#one } else { #zero }))
            }

            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                let (mut s, mut c) = ([#zero; #w], [#zero; #w]);
                for l in 0..#w {
                    (s[l], c[l]) = sin_cos_one(self.0[l]);
                }
                (Self(s), Self(c))
            }

            #[inline(always)]
            fn sin_cos_library(self) -> (Self, Self) {
                (Self(self.0.map(#sin)), Self(self.0.map(#cos)))
            }

            #[inline(always)]
            fn write4(x: [Self; 4], out: &mut [#ty], stride: usize, at: usize) {
                for l in 0..#w {
                    out[l * stride + at..][..4].copy_from_slice(&[x[0].0[l], x[1].0[l], x[2].0[l], x[3].0[l]]);
                }
            }
        }

        impl core::ops::Neg for Portable {
            type Output = Self;

            #[inline(always)]
            fn neg(self) -> Self {
                let a = self.0;
                Self([#(-a[#lane]),*])
            }
        }
    };
    // Lane by lane, written out: a loop or a `map` per operation, inlined into a body of
    // thousands, takes the compiler several times as long (the Panda's mass matrix, 50 s).
    for (tr, method, op) in
        [("Add", "add", quote!(+)), ("Sub", "sub", quote!(-)), ("Mul", "mul", quote!(*)), ("Div", "div", quote!(/))]
    {
        let tr = format_ident!("{tr}");
        let method = format_ident!("{method}");
        out.extend(quote! {
            impl core::ops::#tr for Portable {
                type Output = Self;

                #[inline(always)]
                fn #method(self, rhs: Self) -> Self {
                    let (a, b) = (self.0, rhs.0);
                    Self([#(a[#lane] #op b[#lane]),*])
                }
            }
        });
    }
    // `batch_states` calls `f` at one place, for the whole groups and the padded last one
    // alike: called at two, the lanes body (hundreds of instructions) stayed out of line, a call
    // and a stack frame a group. Measured on the PUMA 560's AVX-512 `fk_many`: 4.3% faster at
    // the median of 41 interleaved rounds, three runs (1.3-8.8% from the sixth-lowest round to
    // the sixth-highest).
    out.extend(quote! {
        /// Joint `j` of a group of configurations, as lanes.
        #[inline(always)]
        pub fn column<V: Lane<L>, const D: usize, const L: usize>(q: &[[#ty; D]; L], j: usize) -> V {
            V::load(core::array::from_fn(|l| q[l][j]))
        }

        /// Runs `f` on each group of `L` configurations of `q` and the group of `out` it fills
        /// ([`batch_states`] with one input). The last group, if shorter, is padded with copies
        /// of its last configuration, and only its own outputs are kept.
        ///
        /// # Panics
        /// If `q` and `out` differ in length.
        #[inline(always)]
        pub fn batch<I: Copy, O: Copy, const L: usize>(q: &[I], out: &mut [O], f: impl Fn(&[I; L], &mut [O; L])) {
            assert_eq!(q.len(), out.len(), "a batch function takes one output a configuration");
            batch_states([q], out, |[q], o| f(q, o));
        }

        /// Runs `f` on each group of `L` states, a state's parts (`q`, `q̇`, ...) in the same place
        /// of each input, and the group of `out` it fills. The last group, if shorter, is padded
        /// with copies of its last state, and only its own outputs are kept.
        ///
        /// # Panics
        /// If an input and `out` differ in length.
        #[inline(always)]
        pub fn batch_states<I: Copy, O: Copy, const K: usize, const L: usize>(
            inputs: [&[I]; K],
            out: &mut [O],
            f: impl Fn([&[I; L]; K], &mut [O; L]),
        ) {
            for input in inputs {
                assert_eq!(input.len(), out.len(), "a batch function takes one output a state");
            }
            let groups = inputs.map(|input| input.as_chunks::<L>());
            let (outs, rest_out) = out.as_chunks_mut::<L>();
            let mut tail = rest_out.first().map(|&filler| {
                let padded: [[I; L]; K] = core::array::from_fn(|k| {
                    let rest = groups[k].1;
                    let mut group = [rest[rest.len() - 1]; L];
                    group[..rest.len()].copy_from_slice(rest);
                    group
                });
                (padded, [filler; L])
            });
            let whole = outs
                .iter_mut()
                .enumerate()
                .map(|(g, o)| (core::array::from_fn(|k| &groups[k].0[g]), o));
            let padded = tail.as_mut().map(|(i, o)| {
                let i = &*i;
                (core::array::from_fn(move |k| &i[k]), o)
            });
            for (i, o) in whole.chain(padded) {
                f(i, o);
            }
            if let Some((_, o)) = tail {
                rest_out.copy_from_slice(&o[..rest_out.len()]);
            }
        }
    });
    if opts.vector_trig() {
        // `Kernel for Avx`: measured on the PUMA 560's `fk`, 41 against 24 ns; the compiler packs
        // the portable kernel two angles an SSE2 register, with a copy before each destructive
        // operation. `Kernel for Avx512` (its six angles in one register, not two): the same
        // 23.3 ns where the machine was quiet, 24.5 against 29.6 ns where it was loaded.
        out.extend(quote! {
            /// The kernel a scalar function's body (`fk_with_body::<K>`) computes its sines and
            /// cosines with, all its angles in one call, and its products added to sums.
            pub trait Kernel {
                /// The sine and cosine of each angle.
                fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]);

                /// `a·b + c`, fused (one FMA instruction in the bodies compiled for FMA).
                #[inline(always)]
                fn mul_add(a: f64, b: f64, c: f64) -> f64 {
                    a.mul_add(b, c)
                }

                /// `c − a·b`, fused.
                #[inline(always)]
                fn neg_mul_add(a: f64, b: f64, c: f64) -> f64 {
                    (-a).mul_add(b, c)
                }
            }

            /// The module's `sin_cos`, on the scalar unit (vectorised by the compiler as it can);
            /// products and sums apart.
            impl Kernel for Portable {
                #[inline(always)]
                fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
                    sin_cos(x)
                }

                #[inline(always)]
                fn mul_add(a: f64, b: f64, c: f64) -> f64 {
                    a * b + c
                }

                #[inline(always)]
                fn neg_mul_add(a: f64, b: f64, c: f64) -> f64 {
                    c - a * b
                }
            }

            /// The lanes' kernel on all the angles, `L` a register of `V` (the last one padded
            /// with zeros): a register with an angle beyond the kernel's limit goes to the
            /// library, after its kernel.
            #[cfg(target_arch = "x86_64")]
            #[inline(always)]
            fn sin_cos_in<V: Lane<L>, const L: usize, const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
                let (mut s, mut c) = ([0.0; N], [0.0; N]);
                for k in (0..N).step_by(L) {
                    let n = (N - k).min(L);
                    let mut lanes = [0.0; L];
                    lanes[..n].copy_from_slice(&x[k..k + n]);
                    let v = V::load(lanes);
                    let (mut vs, mut vc) = v.sin_cos();
                    if !v.small() {
                        (vs, vc) = sin_cos_cold(v);
                    }
                    s[k..k + n].copy_from_slice(&vs.store()[..n]);
                    c[k..k + n].copy_from_slice(&vc.store()[..n]);
                }
                (s, c)
            }

            /// Four angles a register; products fused.
            #[cfg(target_arch = "x86_64")]
            impl Kernel for Avx {
                #[inline(always)]
                fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
                    sin_cos_in::<Avx, 4, N>(x)
                }
            }

            /// Eight angles a register; products fused.
            #[cfg(target_arch = "x86_64")]
            impl Kernel for Avx512 {
                #[inline(always)]
                fn sin_cos<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
                    sin_cos_in::<Avx512, 8, N>(x)
                }
            }
        });
    }
    if !opts.no_std {
        out.extend(vector(opts, false));
        out.extend(vector(opts, true));
        out.extend(quote! {
            /// What the CPU has for the batch bodies, widest first.
            #[cfg(target_arch = "x86_64")]
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub enum Simd {
                /// Neither AVX2 nor FMA: the `_portable` bodies (SSE2).
                Portable,
                /// AVX2 and FMA: the `_avx2` bodies.
                Avx2,
                /// AVX2, FMA, AVX-512F and AVX-512VL: the `_avx512` bodies.
                Avx512,
            }

            /// The bodies this CPU runs, detected on the first call and remembered.
            #[cfg(target_arch = "x86_64")]
            #[inline]
            pub fn simd() -> Simd {
                use core::sync::atomic::{AtomicU8, Ordering};
                // 0: not detected yet; then 1 + the level.
                static DETECTED: AtomicU8 = AtomicU8::new(0);
                match DETECTED.load(Ordering::Relaxed) {
                    0 => {
                        let avx2 = std::arch::is_x86_feature_detected!("avx2")
                            && std::arch::is_x86_feature_detected!("fma");
                        let avx512 = avx2
                            && std::arch::is_x86_feature_detected!("avx512f")
                            && std::arch::is_x86_feature_detected!("avx512vl");
                        let level = match (avx2, avx512) {
                            (_, true) => Simd::Avx512,
                            (true, false) => Simd::Avx2,
                            (false, false) => Simd::Portable,
                        };
                        DETECTED.store(level as u8 + 1, Ordering::Relaxed);
                        level
                    }
                    1 => Simd::Portable,
                    2 => Simd::Avx2,
                    _ => Simd::Avx512,
                }
            }
        });
    }
    out
}

/// A vector lane type and its module: `Avx`, one AVX register of lanes (`__m256d`, or `__m256`
/// in `f32`), or, `wide`, `Avx512`, one AVX-512 register of twice as many (`__m512d`,
/// `__m512`). Its arithmetic by intrinsics, and a branch-free `sin_cos`: the kernel's reduction
/// with rounding by the shift constant, in two fused parts, its polynomials by Horner's rule in
/// fused multiply-adds, the quadrant's swap by a blend on a mask and its signs by an exclusive or.
fn vector(opts: &RustOptions, wide: bool) -> TokenStream {
    let ty = opts.ty();
    let f32 = opts.scalar == Scalar::F32;
    let f = |x: f64| opts.float(x);
    let bits = if wide { 512 } else { 256 };
    let (vt, sx, ix) = match (f32, wide) {
        (true, false) => ("__m256", "ps", "epi32"),
        (false, false) => ("__m256d", "pd", "epi64"),
        (true, true) => ("__m512", "ps", "epi32"),
        (false, true) => ("__m512d", "pd", "epi64"),
    };
    let vt = format_ident!("{vt}");
    let op = |name: &str| format_ident!("_mm{bits}_{name}_{sx}");
    let iop = |name: &str| format_ident!("_mm{bits}_{name}_{ix}");
    let (add, sub, mul, div) = (op("add"), op("sub"), op("mul"), op("div"));
    let (set1, loadu, storeu) = (op("set1"), op("loadu"), op("storeu"));
    let (fmadd, fnmadd) = (op("fmadd"), op("fnmadd"));
    let (cast_i, cast_f) = (format_ident!("_mm{bits}_cast{sx}_si{bits}"), format_ident!("_mm{bits}_castsi{bits}_{sx}"));
    // The bitwise operations on floats: AVX's own (`_mm256_xor_pd`); AVX-512F has only the
    // integer ones (`_mm512_xor_si512`), so its module defines `xor` on floats from them.
    let (xor, and_i) = if wide {
        (format_ident!("xor"), format_ident!("_mm512_and_si512"))
    } else {
        (op("xor"), format_ident!("_mm256_and_si256"))
    };
    let slli = iop("slli");
    let set1i = match (f32, wide) {
        (true, _) => format_ident!("_mm{bits}_set1_epi32"),
        (false, false) => format_ident!("_mm256_set1_epi64x"),
        (false, true) => format_ident!("_mm512_set1_epi64"),
    };
    let width = lanes(opts) * if wide { 2 } else { 1 };
    let w = proc_macro2::Literal::usize_unsuffixed(width);
    let sign_shift = proc_macro2::Literal::i32_unsuffixed(if f32 { 30 } else { 62 });
    let odd_shift = proc_macro2::Literal::i32_unsuffixed(if f32 { 31 } else { 63 });
    let zero = f(0.0);
    let limit = f(if f32 { trig::LIMIT_F32 } else { trig::LIMIT });
    let c = |x: f64| {
        let v = f(x.abs());
        if x < 0.0 { quote!(#set1(-#v)) } else { quote!(#set1(#v)) }
    };
    let frac_2_pi = if f32 { quote!(core::f32::consts::FRAC_2_PI) } else { quote!(core::f64::consts::FRAC_2_PI) };
    let (shift, pio2) = if f32 { (12582912.0, trig::PIO2_F32_FMA) } else { (trig::SHIFT, trig::PIO2_FMA) };
    let shift = c(shift);
    // π/2 rounded, by its name (the literal fails clippy's `approx_constant`).
    debug_assert!(pio2[0] == if f32 { f64::from(core::f32::consts::FRAC_PI_2) } else { core::f64::consts::FRAC_PI_2 });
    let p0 =
        if f32 { quote!(#set1(core::f32::consts::FRAC_PI_2)) } else { quote!(#set1(core::f64::consts::FRAC_PI_2)) };
    let p1 = c(pio2[1]);
    // The polynomials by Horner's rule: on lanes the work counts, not the chain's length (the
    // scalar kernel's Estrin scheme takes two more products an angle; Horner's made the PUMA's
    // AVX-512 `fk_many` 8% faster, its AVX2 one alike).
    let (sin, cos): (&[f64], &[f64]) = if f32 { (&trig::SIN_F32, &trig::COS_F32) } else { (&trig::SIN, &trig::COS) };
    let horner = |coefficients: &[f64]| {
        let mut terms = coefficients.iter().map(|&x| c(x));
        let first = terms.next().expect("a polynomial has coefficients");
        terms.fold(first, |acc, t| quote!(#fmadd(#acc, z, #t)))
    };
    let (ps, pc) = (horner(sin), horner(cos));
    let (half, one, minus_zero) = (c(-0.5), c(1.0), quote!(#set1(-#zero)));
    let transpose: TokenStream = match (f32, wide) {
        (false, false) => F64_TRANSPOSE,
        (true, false) => F32_TRANSPOSE,
        (false, true) => F64_TRANSPOSE_512,
        (true, true) => F32_TRANSPOSE_512,
    }
    .parse()
    .expect("Rust tokens");
    let name = format_ident!("{}", if wide { "Avx512" } else { "Avx" });
    let module = format_ident!("{}", if wide { "avx512" } else { "avx" });
    let mut impls = TokenStream::new();
    for (tr, method, intr) in [("Add", "add", &add), ("Sub", "sub", &sub), ("Mul", "mul", &mul), ("Div", "div", &div)] {
        let tr = format_ident!("{tr}");
        let method = format_ident!("{method}");
        impls.extend(quote! {
            impl core::ops::#tr for #name {
                type Output = Self;

                #[inline(always)]
                fn #method(self, rhs: Self) -> Self {
                    // SAFETY: see the type's documentation.
                    unsafe { Self(#intr(self.0, rhs.0)) }
                }
            }
        });
    }
    // What differs between the widths: the type's documentation and its features, the float
    // `xor` AVX-512F lacks, the test of every lane (a mask of the sign bits, or a mask
    // register), the sign's selections and the quadrant's blend (on a mask of sign bits, or
    // a mask register).
    let (doc, features) = if wide {
        (
            format!(
                " Lanes in one AVX-512 register, {width} configurations. Its methods run AVX-512F, AVX2 and FMA instructions: make one only in a function compiled for them, on a CPU that has them (the `_avx512` bodies)."
            ),
            "AVX-512F, AVX2 and FMA",
        )
    } else {
        (
            " Lanes in one AVX register. Its methods run AVX2 and FMA instructions: make one only in a function compiled for them, on a CPU that has them (the `_avx2` bodies).".to_string(),
            "AVX2 and FMA",
        )
    };
    let all = proc_macro2::Literal::u32_unsuffixed((1u32 << width) - 1);
    let mut helpers = TokenStream::new();
    if wide {
        helpers.extend(quote! {
            /// The bitwise exclusive or of two registers of floats (AVX-512F's is on integers).
            #[inline(always)]
            unsafe fn xor(a: #vt, b: #vt) -> #vt {
                // SAFETY: see `Avx512`.
                unsafe { #cast_f(_mm512_xor_si512(#cast_i(a), #cast_i(b))) }
            }
        });
    }
    if wide && f32 {
        helpers.extend(quote! {
            /// Four entries of sixteen lanes transposed in each 128-bit block: block `k` of row
            /// `r` holds the four entries of lane `r + 4k`.
            #[inline(always)]
            unsafe fn rows(x: [Avx512; 4]) -> [__m512; 4] {
                // SAFETY: see `Avx512`.
                unsafe {
                    let (t0, t1) = (_mm512_unpacklo_ps(x[0].0, x[1].0), _mm512_unpackhi_ps(x[0].0, x[1].0));
                    let (t2, t3) = (_mm512_unpacklo_ps(x[2].0, x[3].0), _mm512_unpackhi_ps(x[2].0, x[3].0));
                    [
                        _mm512_shuffle_ps::<0x44>(t0, t2),
                        _mm512_shuffle_ps::<0xEE>(t0, t2),
                        _mm512_shuffle_ps::<0x44>(t1, t3),
                        _mm512_shuffle_ps::<0xEE>(t1, t3),
                    ]
                }
            }
        });
    }
    let (small, sign, blend) = if wide {
        let (cmp, abs, maskz_mov, test, blend) = (op("cmp"), op("abs"), op("maskz_mov"), iop("test"), op("mask_blend"));
        let cmp_mask = format_ident!("{cmp}_mask");
        let test_mask = format_ident!("{test}_mask");
        (
            quote!(#cmp_mask::<_CMP_LT_OQ>(#abs(self.0), #set1(#limit)) == #all),
            quote! {
                let (zero, one) = (#set1(#zero), #one);
                let above = #maskz_mov(#cmp_mask::<_CMP_GT_OQ>(self.0, zero), one);
                let below = #maskz_mov(#cmp_mask::<_CMP_LT_OQ>(self.0, zero), one);
                Self(#sub(above, below))
            },
            quote! {
                // Odd quadrants swap the two (the mask: bit 0 of `k`); quadrants 2, 3 negate
                // the sine (bit 1) and 1, 2 the cosine (bit 1 of `k + 1`: the two bits'
                // exclusive or).
                let quadrant = #cast_i(shifted);
                let odd = #test_mask(quadrant, #set1i(1));
                let sin_sign = #cast_f(#slli::<#sign_shift>(#and_i(quadrant, #set1i(2))));
                let cos_sign = xor(sin_sign, #cast_f(#slli::<#odd_shift>(quadrant)));
                (
                    Self(xor(#blend(odd, rs, rc), sin_sign)),
                    Self(xor(#blend(odd, rc, rs), cos_sign)),
                )
            },
        )
    } else {
        let (cmp, andnot, movemask, and, blendv) = (op("cmp"), op("andnot"), op("movemask"), op("and"), op("blendv"));
        (
            quote!(#movemask(#cmp::<_CMP_LT_OQ>(#andnot(#minus_zero, self.0), #set1(#limit))) == #all),
            quote! {
                let (zero, one) = (#set1(#zero), #one);
                let above = #and(#cmp::<_CMP_GT_OQ>(self.0, zero), one);
                let below = #and(#cmp::<_CMP_LT_OQ>(self.0, zero), one);
                Self(#sub(above, below))
            },
            quote! {
                // Odd quadrants swap the two (the mask: bit 0 of `k` moved to the sign bit,
                // all `blendv` reads); quadrants 2, 3 negate the sine (bit 1) and 1, 2 the
                // cosine (bit 1 of `k + 1`: the two bits' exclusive or).
                let quadrant = #cast_i(shifted);
                let odd = #cast_f(#slli::<#odd_shift>(quadrant));
                let sin_sign = #cast_f(#slli::<#sign_shift>(#and_i(quadrant, #set1i(2))));
                let cos_sign = #xor(sin_sign, odd);
                (
                    Self(#xor(#blendv(rs, rc, odd), sin_sign)),
                    Self(#xor(#blendv(rc, rs, odd), cos_sign)),
                )
            },
        )
    };
    let reexport_doc = if wide {
        " The lane type of the bodies compiled for AVX-512F, AVX2 and FMA (x86-64): one AVX-512 register."
    } else {
        " The lane type of the bodies compiled for AVX2 and FMA (x86-64): one AVX register."
    };
    let module_doc = format!(" The `{name}` lanes: their arithmetic by `core::arch` intrinsics.");
    let safety = format!(" SAFETY of every method: a `{name}` is made only where the CPU has {features}.");
    quote! {
        #[doc = #reexport_doc]
        #[cfg(target_arch = "x86_64")]
        pub use #module::#name;

        #[doc = #module_doc]
        #[cfg(target_arch = "x86_64")]
        mod #module {
            use super::Lane;
            use core::arch::x86_64::*;

            #[doc = #doc]
            #[doc = ""]
            #[doc = #safety]
            #[derive(Clone, Copy, Debug)]
            pub struct #name(#vt);

            #helpers

            #impls

            impl core::ops::Neg for #name {
                type Output = Self;

                #[inline(always)]
                fn neg(self) -> Self {
                    // SAFETY: see the type's documentation.
                    unsafe { Self(#xor(self.0, #minus_zero)) }
                }
            }

            impl Lane<#w> for #name {
                #[inline(always)]
                fn splat(x: #ty) -> Self {
                    // SAFETY: see the type's documentation.
                    unsafe { Self(#set1(x)) }
                }

                #[inline(always)]
                fn load(x: [#ty; #w]) -> Self {
                    // SAFETY: see the type's documentation; `x` holds a register's lanes.
                    unsafe { Self(#loadu(x.as_ptr())) }
                }

                #[inline(always)]
                fn store(self) -> [#ty; #w] {
                    let mut out = [#zero; #w];
                    // SAFETY: see the type's documentation; `out` holds a register's lanes.
                    unsafe { #storeu(out.as_mut_ptr(), self.0) };
                    out
                }

                #[inline(always)]
                fn mul_add(a: Self, b: Self, c: Self) -> Self {
                    // SAFETY: see the type's documentation.
                    unsafe { Self(#fmadd(a.0, b.0, c.0)) }
                }

                #[inline(always)]
                fn neg_mul_add(a: Self, b: Self, c: Self) -> Self {
                    // SAFETY: see the type's documentation.
                    unsafe { Self(#fnmadd(a.0, b.0, c.0)) }
                }

                #transpose

                #[inline(always)]
                fn small(self) -> bool {
                    // SAFETY: see the type's documentation.
                    unsafe { #small }
                }

                #[inline(always)]
                fn sign(self) -> Self {
                    // SAFETY: see the type's documentation.
                    unsafe { #sign }
                }

                #[inline(always)]
                fn sin_cos_library(self) -> (Self, Self) {
                    let x = self.store();
                    (Self::load(x.map(#ty::sin)), Self::load(x.map(#ty::cos)))
                }

                #[inline(always)]
                fn sin_cos(self) -> (Self, Self) {
                    // SAFETY: see the type's documentation.
                    unsafe {
                        let x = self.0;
                        // `k` = `x·2/π` rounded (the quadrant in the low bits of `shifted`),
                        // `r = x − k·π/2` in two parts.
                        let shifted = #fmadd(x, #set1(#frac_2_pi), #shift);
                        let k = #sub(shifted, #shift);
                        let r = #fnmadd(k, #p1, #fnmadd(k, #p0, x));
                        let z = #mul(r, r);
                        let (ps, pc) = (#ps, #pc);
                        // `r + r³·S(z)` and `1 + z·(−1/2 + z·C(z))`.
                        let rs = #fmadd(#mul(r, z), ps, r);
                        let rc = #fmadd(z, #fmadd(z, pc, #half), #one);
                        #blend
                    }
                }
            }
        }
    }
}

/// `Avx::write4` in `f64`: two unpacks and a swap of halves, a store a lane.
const F64_TRANSPOSE: &str = r#"
                #[inline(always)]
                fn write4(x: [Self; 4], out: &mut [f64], stride: usize, at: usize) {
                    // SAFETY: see the type's documentation; each store writes the four entries of a slice.
                    unsafe {
                        let (t0, t1) = (_mm256_unpacklo_pd(x[0].0, x[1].0), _mm256_unpackhi_pd(x[0].0, x[1].0));
                        let (t2, t3) = (_mm256_unpacklo_pd(x[2].0, x[3].0), _mm256_unpackhi_pd(x[2].0, x[3].0));
                        _mm256_storeu_pd(out[at..][..4].as_mut_ptr(), _mm256_permute2f128_pd::<0x20>(t0, t2));
                        _mm256_storeu_pd(out[stride + at..][..4].as_mut_ptr(), _mm256_permute2f128_pd::<0x20>(t1, t3));
                        _mm256_storeu_pd(out[2 * stride + at..][..4].as_mut_ptr(), _mm256_permute2f128_pd::<0x31>(t0, t2));
                        _mm256_storeu_pd(out[3 * stride + at..][..4].as_mut_ptr(), _mm256_permute2f128_pd::<0x31>(t1, t3));
                    }
                }
"#;

/// `Avx::write4` in `f32`: two unpacks and a shuffle, each lane's four in half a register.
const F32_TRANSPOSE: &str = r#"
                #[inline(always)]
                fn write4(x: [Self; 4], out: &mut [f32], stride: usize, at: usize) {
                    // SAFETY: see the type's documentation; each store writes the four entries of a slice.
                    unsafe {
                        let (t0, t1) = (_mm256_unpacklo_ps(x[0].0, x[1].0), _mm256_unpackhi_ps(x[0].0, x[1].0));
                        let (t2, t3) = (_mm256_unpacklo_ps(x[2].0, x[3].0), _mm256_unpackhi_ps(x[2].0, x[3].0));
                        let rows = [
                            _mm256_shuffle_ps::<0x44>(t0, t2),
                            _mm256_shuffle_ps::<0xEE>(t0, t2),
                            _mm256_shuffle_ps::<0x44>(t1, t3),
                            _mm256_shuffle_ps::<0xEE>(t1, t3),
                        ];
                        for (l, r) in rows.into_iter().enumerate() {
                            _mm_storeu_ps(out[l * stride + at..][..4].as_mut_ptr(), _mm256_castps256_ps128(r));
                            _mm_storeu_ps(out[(l + 4) * stride + at..][..4].as_mut_ptr(), _mm256_extractf128_ps::<1>(r));
                        }
                    }
                }

                #[inline(always)]
                fn write8(x: [Self; 8], out: &mut [f32], stride: usize, at: usize) {
                    // SAFETY: see the type's documentation; each store writes the eight entries of a slice.
                    // The 8 × 8 transpose: pairs unpacked, fours shuffled (lanes l and l + 4 in the
                    // halves of one register), halves swapped; one 256-bit store a lane, where two
                    // `write4` take two 128-bit stores a lane.
                    unsafe {
                        let t = [
                            _mm256_unpacklo_ps(x[0].0, x[1].0),
                            _mm256_unpackhi_ps(x[0].0, x[1].0),
                            _mm256_unpacklo_ps(x[2].0, x[3].0),
                            _mm256_unpackhi_ps(x[2].0, x[3].0),
                            _mm256_unpacklo_ps(x[4].0, x[5].0),
                            _mm256_unpackhi_ps(x[4].0, x[5].0),
                            _mm256_unpacklo_ps(x[6].0, x[7].0),
                            _mm256_unpackhi_ps(x[6].0, x[7].0),
                        ];
                        let lo = [
                            _mm256_shuffle_ps::<0x44>(t[0], t[2]),
                            _mm256_shuffle_ps::<0xEE>(t[0], t[2]),
                            _mm256_shuffle_ps::<0x44>(t[1], t[3]),
                            _mm256_shuffle_ps::<0xEE>(t[1], t[3]),
                        ];
                        let hi = [
                            _mm256_shuffle_ps::<0x44>(t[4], t[6]),
                            _mm256_shuffle_ps::<0xEE>(t[4], t[6]),
                            _mm256_shuffle_ps::<0x44>(t[5], t[7]),
                            _mm256_shuffle_ps::<0xEE>(t[5], t[7]),
                        ];
                        for l in 0..4 {
                            _mm256_storeu_ps(out[l * stride + at..][..8].as_mut_ptr(), _mm256_permute2f128_ps::<0x20>(lo[l], hi[l]));
                            _mm256_storeu_ps(out[(l + 4) * stride + at..][..8].as_mut_ptr(), _mm256_permute2f128_ps::<0x31>(lo[l], hi[l]));
                        }
                    }
                }
"#;

/// `Avx512::write4` in `f64`: pairs unpacked, then one two-register permutation puts lane `l`'s
/// four entries in the low half and lane `l + 4`'s in the high half; a 256-bit store a lane.
const F64_TRANSPOSE_512: &str = r#"
                #[inline(always)]
                fn write4(x: [Self; 4], out: &mut [f64], stride: usize, at: usize) {
                    // SAFETY: see the type's documentation; each store writes the four entries of a slice.
                    unsafe {
                        // In each 128-bit block b of `t0`: entries 0 and 1 of lane 2b (`t1`: of lane 2b + 1).
                        let (t0, t1) = (_mm512_unpacklo_pd(x[0].0, x[1].0), _mm512_unpackhi_pd(x[0].0, x[1].0));
                        let (t2, t3) = (_mm512_unpacklo_pd(x[2].0, x[3].0), _mm512_unpackhi_pd(x[2].0, x[3].0));
                        let (low, high) = (_mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15));
                        // Lanes (0, 4), (2, 6), (1, 5) and (3, 7).
                        let rows = [
                            _mm512_permutex2var_pd(t0, low, t2),
                            _mm512_permutex2var_pd(t0, high, t2),
                            _mm512_permutex2var_pd(t1, low, t3),
                            _mm512_permutex2var_pd(t1, high, t3),
                        ];
                        for (r, l) in rows.into_iter().zip([0, 2, 1, 3]) {
                            _mm256_storeu_pd(out[l * stride + at..][..4].as_mut_ptr(), _mm512_castpd512_pd256(r));
                            _mm256_storeu_pd(out[(l + 4) * stride + at..][..4].as_mut_ptr(), _mm512_extractf64x4_pd::<1>(r));
                        }
                    }
                }
"#;

/// `Avx512::write4` and `write8` in `f32`: the 256-bit transposes in each 128-bit block (lane
/// `r + 4k` in block `k` of row `r`); `write8` then pairs the blocks of the two halves by one
/// two-register permutation, a 256-bit store a lane.
const F32_TRANSPOSE_512: &str = r#"
                #[inline(always)]
                fn write4(x: [Self; 4], out: &mut [f32], stride: usize, at: usize) {
                    // SAFETY: see the type's documentation; each store writes the four entries of a slice.
                    unsafe {
                        for (r, row) in rows(x).into_iter().enumerate() {
                            _mm_storeu_ps(out[r * stride + at..][..4].as_mut_ptr(), _mm512_castps512_ps128(row));
                            _mm_storeu_ps(out[(r + 4) * stride + at..][..4].as_mut_ptr(), _mm512_extractf32x4_ps::<1>(row));
                            _mm_storeu_ps(out[(r + 8) * stride + at..][..4].as_mut_ptr(), _mm512_extractf32x4_ps::<2>(row));
                            _mm_storeu_ps(out[(r + 12) * stride + at..][..4].as_mut_ptr(), _mm512_extractf32x4_ps::<3>(row));
                        }
                    }
                }

                #[inline(always)]
                fn write8(x: [Self; 8], out: &mut [f32], stride: usize, at: usize) {
                    // SAFETY: see the type's documentation; each store writes the eight entries of a slice.
                    unsafe {
                        let [a, b, c, d, e, f, g, h] = x;
                        let (lo, hi) = (rows([a, b, c, d]), rows([e, f, g, h]));
                        // Blocks k of `lo` and `hi` side by side: lanes r + 4k (low half) and r + 4k + 4.
                        let first = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 4, 5, 6, 7, 20, 21, 22, 23);
                        let second = _mm512_setr_epi32(8, 9, 10, 11, 24, 25, 26, 27, 12, 13, 14, 15, 28, 29, 30, 31);
                        for r in 0..4 {
                            for (k, idx) in [(0, first), (8, second)] {
                                let v = _mm512_permutex2var_ps(lo[r], idx, hi[r]);
                                let upper = _mm256_castpd_ps(_mm512_extractf64x4_pd::<1>(_mm512_castps_pd(v)));
                                _mm256_storeu_ps(out[(r + k) * stride + at..][..8].as_mut_ptr(), _mm512_castps512_ps256(v));
                                _mm256_storeu_ps(out[(r + k + 4) * stride + at..][..8].as_mut_ptr(), upper);
                            }
                        }
                    }
                }
"#;
