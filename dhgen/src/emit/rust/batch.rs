//! The batch functions (`fk_many`, `fk_with_many`, `jacobian_many`, `points_many`): many
//! configurations a call, a group of `LANES` at a time in structure-of-arrays form.
//!
//! Each batch function has one lanes body (`fk_lanes::<V>`), generic over the lane type `V`
//! (the support's `Lane`): the group's configurations transposed into lanes (one value a
//! configuration), the function's own expression DAG lowered once in [`Mode::Lanes`] (the
//! statements of the scalar function on lanes, each product added to a sum fused into it by
//! `Lane::mul_add`, the trigonometry by `Lane::sin_cos`), and the entries transposed back out.
//! The support module's `batch` runs it on every group, padding the last one with copies of
//! its last configuration. Two lane types implement `Lane`: `Portable`, an array whose
//! arithmetic is the scalar one lane by lane, and, on x86-64 `std` modules, `Avx`, one AVX
//! register (`__m256d`, or `__m256` in `f32`) whose arithmetic, fused multiply-adds and
//! branch-free `sin_cos` are written with `core::arch` intrinsics. The body over `Avx` is
//! compiled for AVX2 and FMA and chosen at run time when the CPU has them (detected once);
//! `no_std` modules and other targets have the portable body only.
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

/// The lane width: four `f64` or eight `f32` fill one AVX2 register.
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
        /// SIMD lane: a group of `LANES` at a time.
        pub const LANES: usize = #width;
    };
    let doc_fk = format!(" {what} (as [`fk`]), for each configuration of `q`, into `out`.");
    let doc_fk_with = format!(" {what} (as [`fk_with`]), for each configuration of `q`, into `out`.");
    items.extend(lanes_fn(kin, opts, &format_ident!("fk_lanes"), Shape::Matrix(model.fk()), false));
    let matrix = quote!([[#ty; 4]; 4]);
    items.extend(entry(opts, "fk_many", &doc_fk, &matrix, "fk_lanes", false, false));
    if !opts.fold_params {
        items.extend(entry(opts, "fk_with_many", &doc_fk_with, &matrix, "fk_lanes", true, false));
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
            false,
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
        items.extend(entry(opts, "points_many", &doc_default, &out, "points_lanes", false, false));
        if !opts.fold_params {
            let doc_with = format!("{doc}, with the given parameters.");
            items.extend(entry(opts, "points_with_many", &doc_with, &out, "points_lanes", true, false));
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
        items.extend(entry(opts, &format!("{name}_many"), &doc, out, &body, false, states));
        if !opts.fold_params {
            let doc = format!(" {what}, for {inputs}, into `out`, with the given parameters.");
            items.extend(entry(opts, &format!("{name}_with_many"), &doc, out, &body, true, states));
        }
    }
    items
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
            for l in 0..LANES {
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
        (quote!(#arg: &[[#ty; DOF]; LANES],), quote!(#(#loads)*))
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
        quote!(#inputs out: &mut [#ret; LANES])
    } else {
        let p = if used[dof] { format_ident!("p") } else { format_ident!("_p") };
        quote!(#inputs #p: &Params, out: &mut [#ret; LANES])
    };
    // Each configuration's output as one run of entries: a vector is flattened once, a matrix twice.
    let flatten = match &shape {
        Shape::Flat(_, _, false) => quote!(.as_flattened_mut()),
        _ => quote!(.as_flattened_mut().as_flattened_mut()),
    };
    let doc = format!(
        " The body of a batch function on one group of `LANES` configurations: every entry computed on lanes, then written out {} at a time.",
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
        fn #name<V: Lane>(#args) {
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
    states: bool,
) -> TokenStream {
    let ty = opts.ty();
    let name = format_ident!("{name}");
    let body = format_ident!("{body}");
    // The inputs: q alone, or q, q̇ and q̈, a state's in the same place of each slice.
    let names: Vec<Ident> =
        if states { ["q", "qd", "qdd"].map(|n| format_ident!("{n}")).to_vec() } else { vec![format_ident!("q")] };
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
    let call = |lane: TokenStream| match (states, opts.fold_params) {
        (false, true) => quote!(#body::<#lane>),
        (false, false) => quote!(|q, o| #body::<#lane>(q, #params o)),
        (true, _) => quote!(|[#(#names),*], o| #body::<#lane>(#(#names,)* #params o)),
    };
    let run = |call: TokenStream| {
        if states { quote!(batch_states([#(#names),*], out, #call);) } else { quote!(batch(q, out, #call);) }
    };
    let (portable_run, avx_run) = (run(call(quote!(Portable))), run(call(quote!(Avx))));
    let panics = if states {
        format!(
            " If {} and `out` differ in length.",
            names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
        )
    } else {
        " If `q` and `out` differ in length (as `copy_from_slice`).".to_string()
    };
    // `f32` modules have a third body, the AVX2 one compiled for AVX-512F and VL too: measured,
    // its thirty-two registers made the Panda's `f32` 59 points 25-40% faster in every run (its
    // `fk_many` gains were within the noise), where in `f64` they gained 4-9% on the PUMA and the
    // UR5 and lost 12% on the points.
    let wide = opts.scalar == Scalar::F32;
    let lanes_doc: &[&str] = if wide {
        &[
            " The configurations go `LANES` at a time, side by side in SIMD lanes; on x86-64 a body",
            " compiled for AVX2 and FMA runs when the CPU has them (in AVX-512's thirty-two registers",
            " when it has AVX-512F and VL too).",
        ]
    } else {
        &[
            " The configurations go `LANES` at a time, side by side in SIMD lanes; on x86-64 a body",
            " compiled for AVX2 and FMA runs when the CPU has them.",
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
        " [`{name}`] with its AVX2 body compiled for AVX-512F and VL too (the same 256-bit lanes, in thirty-two registers where AVX2 has sixteen): call it only where the CPU has AVX2, FMA, AVX-512F and AVX-512VL (`is_x86_feature_detected!`)."
    );
    let dispatch = if wide {
        quote! {
            #[cfg(target_arch = "x86_64")]
            match simd() {
                Simd::Avx512 => return unsafe { #avx512(#pass) },
                Simd::Avx2 => return unsafe { #avx2(#pass) },
                Simd::Portable => {}
            }
        }
    } else {
        quote! {
            #[cfg(target_arch = "x86_64")]
            if simd() != Simd::Portable {
                return unsafe { #avx2(#pass) };
            }
        }
    };
    let wide_body = wide.then(|| {
        quote! {
            #[doc = #doc_avx512]
            #[doc(hidden)]
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
            pub fn #avx512(#args) {
                #avx_run
            }
        }
    });
    quote! {
        #docs
        #[inline]
        pub fn #name(#args) {
            #dispatch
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

        #wide_body
    }
}

/// The support of the batch functions: the `Lane` trait, its `Portable` and (x86-64, `std`)
/// `Avx` lane types, `column`, the `batch` driver and the detection of AVX2 and FMA (nothing
/// unless the batch functions are emitted). The portable lanes' `sin_cos` is the kernel's
/// `sin_cos_one`, lane by lane.
pub(super) fn support(opts: &RustOptions) -> TokenStream {
    if !opts.batch {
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
        " The sine and cosine of every lane of every angle, by the kernel; an angle with a lane of magnitude {limit_value:e} or more, infinite or NaN goes to the library's `sin` and `cos` (tested after the kernel's arithmetic of all angles, out of line: the results stay in registers)."
    );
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
        pub trait Lane:
            Copy
            + core::ops::Add<Output = Self>
            + core::ops::Sub<Output = Self>
            + core::ops::Mul<Output = Self>
            + core::ops::Neg<Output = Self>
        {
            /// The same value in every lane.
            fn splat(x: #ty) -> Self;
            /// The lanes of an array.
            fn load(x: [#ty; #w]) -> Self;
            /// The lanes as an array.
            fn store(self) -> [#ty; #w];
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
                for k in 0..N {
                    if !x[k].small() {
                        (s[k], c[k]) = sin_cos_cold(x[k]);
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
        pub fn sin_cos_cold<V: Lane>(x: V) -> (V, V) {
            x.sin_cos_library()
        }

        /// Lanes as an array, whose arithmetic is the scalar one lane by lane (any target).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Portable(pub [#ty; #w]);

        impl Lane for Portable {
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
    for (tr, method, op) in [("Add", "add", quote!(+)), ("Sub", "sub", quote!(-)), ("Mul", "mul", quote!(*))] {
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
    out.extend(quote! {
        /// Joint `j` of a group of configurations, as lanes.
        #[inline(always)]
        pub fn column<V: Lane, const D: usize>(q: &[[#ty; D]; #w], j: usize) -> V {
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
            for (g, o) in outs.iter_mut().enumerate() {
                f(core::array::from_fn(|k| &groups[k].0[g]), o);
            }
            if let Some(&filler) = rest_out.first() {
                let padded: [[I; L]; K] = core::array::from_fn(|k| {
                    let rest = groups[k].1;
                    let mut group = [rest[rest.len() - 1]; L];
                    group[..rest.len()].copy_from_slice(rest);
                    group
                });
                let mut o = [filler; L];
                f(core::array::from_fn(|k| &padded[k]), &mut o);
                rest_out.copy_from_slice(&o[..rest_out.len()]);
            }
        }
    });
    if !opts.no_std {
        out.extend(avx(opts));
        out.extend(quote! {
            /// What the CPU has for the batch bodies, widest first.
            #[cfg(target_arch = "x86_64")]
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub enum Simd {
                /// Neither AVX2 nor FMA: the `_portable` bodies (SSE2).
                Portable,
                /// AVX2 and FMA: the `_avx2` bodies.
                Avx2,
                /// AVX2, FMA, AVX-512F and AVX-512VL: the `_avx512` bodies of an `f32` module,
                /// the `_avx2` ones of an `f64` module (which has no other).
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

/// The `Avx` lane type: one AVX register of lanes (`__m256d`, or `__m256` in `f32`), its
/// arithmetic by intrinsics, and a branch-free `sin_cos`: the kernel's reduction with rounding
/// by the shift constant, its polynomials by fused multiply-adds, the quadrant's swap by a
/// blend on a mask and its signs by an exclusive or.
fn avx(opts: &RustOptions) -> TokenStream {
    let ty = opts.ty();
    let f32 = opts.scalar == Scalar::F32;
    let f = |x: f64| opts.float(x);
    let (vt, sx, ix) = if f32 { ("__m256", "ps", "epi32") } else { ("__m256d", "pd", "epi64") };
    let vt = format_ident!("{vt}");
    let op = |name: &str| format_ident!("_mm256_{name}_{sx}");
    let iop = |name: &str| format_ident!("_mm256_{name}_{ix}");
    let (add, sub, mul, xor, set1, loadu, storeu) =
        (op("add"), op("sub"), op("mul"), op("xor"), op("set1"), op("loadu"), op("storeu"));
    let (fmadd, fnmadd, blendv, andnot, cmp, movemask) =
        (op("fmadd"), op("fnmadd"), op("blendv"), op("andnot"), op("cmp"), op("movemask"));
    let (cast_i, cast_f) = if f32 {
        (format_ident!("_mm256_castps_si256"), format_ident!("_mm256_castsi256_ps"))
    } else {
        (format_ident!("_mm256_castpd_si256"), format_ident!("_mm256_castsi256_pd"))
    };
    let slli = iop("slli");
    let set1i = if f32 { format_ident!("_mm256_set1_epi32") } else { format_ident!("_mm256_set1_epi64x") };
    let width = lanes(opts);
    let w = proc_macro2::Literal::usize_unsuffixed(width);
    let all = proc_macro2::Literal::i32_unsuffixed((1 << width) - 1);
    let sign_shift = proc_macro2::Literal::i32_unsuffixed(if f32 { 30 } else { 62 });
    let odd_shift = proc_macro2::Literal::i32_unsuffixed(if f32 { 31 } else { 63 });
    let zero = f(0.0);
    let and = op("and");
    let limit = f(if f32 { trig::LIMIT_F32 } else { trig::LIMIT });
    let c = |x: f64| {
        let v = f(x.abs());
        if x < 0.0 { quote!(#set1(-#v)) } else { quote!(#set1(#v)) }
    };
    let frac_2_pi = if f32 { quote!(core::f32::consts::FRAC_2_PI) } else { quote!(core::f64::consts::FRAC_2_PI) };
    let (shift, pio2) = if f32 { (12582912.0, trig::PIO2_F32) } else { (trig::SHIFT, trig::PIO2) };
    let shift = c(shift);
    let [p0, p1, p2] = pio2.map(c);
    let polys = if f32 {
        let [s0, s1, s2] = trig::SIN_F32.map(c);
        let [c0, c1, c2] = trig::COS_F32.map(c);
        quote! {
            let z2 = #mul(z, z);
            let ps = #fmadd(#fmadd(#s0, z, #s1), z, #s2);
            let pc = #fmadd(#fmadd(#c0, z, #c1), z, #c2);
        }
    } else {
        let [s0, s1, s2, s3, s4, s5] = trig::SIN.map(c);
        let [c0, c1, c2, c3, c4, c5] = trig::COS.map(c);
        quote! {
            let z2 = #mul(z, z);
            let z4 = #mul(z2, z2);
            let ps = #fmadd(#fmadd(#s0, z, #s1), z4, #fmadd(#fmadd(#s2, z, #s3), z2, #fmadd(#s4, z, #s5)));
            let pc = #fmadd(#fmadd(#c0, z, #c1), z4, #fmadd(#fmadd(#c2, z, #c3), z2, #fmadd(#c4, z, #c5)));
        }
    };
    let (half, one, minus_zero) = (c(0.5), c(1.0), quote!(#set1(-#zero)));
    let transpose: TokenStream = if f32 { F32_TRANSPOSE } else { F64_TRANSPOSE }.parse().expect("Rust tokens");
    let mut impls = TokenStream::new();
    for (tr, method, intr) in [("Add", "add", &add), ("Sub", "sub", &sub), ("Mul", "mul", &mul)] {
        let tr = format_ident!("{tr}");
        let method = format_ident!("{method}");
        impls.extend(quote! {
            impl core::ops::#tr for Avx {
                type Output = Self;

                #[inline(always)]
                fn #method(self, rhs: Self) -> Self {
                    // SAFETY: an `Avx` is made only where the CPU has AVX2 and FMA.
                    unsafe { Self(#intr(self.0, rhs.0)) }
                }
            }
        });
    }
    quote! {
        /// The lane type of the bodies compiled for AVX2 and FMA (x86-64): one AVX register.
        #[cfg(target_arch = "x86_64")]
        pub use avx::Avx;

        /// The `Avx` lanes: their arithmetic by `core::arch` intrinsics.
        #[cfg(target_arch = "x86_64")]
        mod avx {
            use super::Lane;
            use core::arch::x86_64::*;

            /// Lanes in one AVX register. Its methods run AVX2 and FMA instructions: make one
            /// only in a function compiled for them, on a CPU that has them (the `_avx2` bodies).
            #[derive(Clone, Copy, Debug)]
            pub struct Avx(#vt);

            #impls

            impl core::ops::Neg for Avx {
                type Output = Self;

                #[inline(always)]
                fn neg(self) -> Self {
                    // SAFETY: as for the arithmetic.
                    unsafe { Self(#xor(self.0, #minus_zero)) }
                }
            }

            impl Lane for Avx {
                #[inline(always)]
                fn splat(x: #ty) -> Self {
                    // SAFETY: as for the arithmetic.
                    unsafe { Self(#set1(x)) }
                }

                #[inline(always)]
                fn load(x: [#ty; #w]) -> Self {
                    // SAFETY: as for the arithmetic; `x` holds a register's lanes.
                    unsafe { Self(#loadu(x.as_ptr())) }
                }

                #[inline(always)]
                fn store(self) -> [#ty; #w] {
                    let mut out = [#zero; #w];
                    // SAFETY: as for the arithmetic; `out` holds a register's lanes.
                    unsafe { #storeu(out.as_mut_ptr(), self.0) };
                    out
                }

                #[inline(always)]
                fn mul_add(a: Self, b: Self, c: Self) -> Self {
                    // SAFETY: as for the arithmetic.
                    unsafe { Self(#fmadd(a.0, b.0, c.0)) }
                }

                #[inline(always)]
                fn neg_mul_add(a: Self, b: Self, c: Self) -> Self {
                    // SAFETY: as for the arithmetic.
                    unsafe { Self(#fnmadd(a.0, b.0, c.0)) }
                }

                #transpose

                #[inline(always)]
                fn small(self) -> bool {
                    // SAFETY: as for the arithmetic.
                    unsafe { #movemask(#cmp::<_CMP_LT_OQ>(#andnot(#minus_zero, self.0), #set1(#limit))) == #all }
                }

                #[inline(always)]
                fn sign(self) -> Self {
                    // SAFETY: as for the arithmetic.
                    unsafe {
                        let (zero, one) = (#set1(#zero), #one);
                        let above = #and(#cmp::<_CMP_GT_OQ>(self.0, zero), one);
                        let below = #and(#cmp::<_CMP_LT_OQ>(self.0, zero), one);
                        Self(#sub(above, below))
                    }
                }

                #[inline(always)]
                fn sin_cos_library(self) -> (Self, Self) {
                    let x = self.store();
                    (Self::load(x.map(#ty::sin)), Self::load(x.map(#ty::cos)))
                }

                #[inline(always)]
                fn sin_cos(self) -> (Self, Self) {
                    // SAFETY: as for the arithmetic.
                    unsafe {
                        let x = self.0;
                        // `k` = `x·2/π` rounded (the quadrant in the low bits of `shifted`),
                        // `r = x − k·π/2` in three parts.
                        let shifted = #fmadd(x, #set1(#frac_2_pi), #shift);
                        let k = #sub(shifted, #shift);
                        let r = #fnmadd(k, #p2, #fnmadd(k, #p1, #fnmadd(k, #p0, x)));
                        let z = #mul(r, r);
                        #polys
                        let rs = #fmadd(#mul(r, z), ps, r);
                        let rc = #fmadd(z2, pc, #fnmadd(#half, z, #one));
                        // Odd quadrants swap the two (the mask: bit 0 of `k` moved to the sign
                        // bit, all `blendv` reads); quadrants 2, 3 negate the sine (bit 1) and
                        // 1, 2 the cosine (bit 1 of `k + 1`: the two bits' exclusive or).
                        let quadrant = #cast_i(shifted);
                        let odd = #cast_f(#slli::<#odd_shift>(quadrant));
                        let sin_sign = #cast_f(#slli::<#sign_shift>(_mm256_and_si256(quadrant, #set1i(2))));
                        let cos_sign = #xor(sin_sign, odd);
                        (
                            Self(#xor(#blendv(rs, rc, odd), sin_sign)),
                            Self(#xor(#blendv(rc, rs, odd), cos_sign)),
                        )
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
                    // SAFETY: as for the arithmetic; each store writes the four entries of a slice.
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
                    // SAFETY: as for the arithmetic; each store writes the four entries of a slice.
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
                    // SAFETY: as for the arithmetic; each store writes the eight entries of a slice.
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
