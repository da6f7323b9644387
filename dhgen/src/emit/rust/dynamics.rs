//! The dynamic model's functions: `inverse_dynamics`, `gravity`, `coriolis`,
//! `coriolis_matrix`, `mass_matrix`, `inverse_dynamics_derivatives`, `forward_dynamics` (and
//! their `_with` forms, with the parameters), from the model's Newton–Euler expressions.

use super::RustOptions;
use super::items::{at_defaults, destructure, with_params};
use super::lower::body_entries_vars;
use crate::dynamics::DynamicModel;
use crate::kinematics::Kinematics;
use crate::sym::{Poly, Var};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// What a function of the dynamic model reads and returns.
struct Function<'a> {
    name: &'static str,
    doc: String,
    /// Whether it takes `qd`, then `qdd`.
    rates: (bool, bool),
    /// A vector (one a joint), or the rows of a matrix.
    entries: Vec<&'a Poly>,
    /// What it returns.
    shape: Shape,
    /// Whether it takes the standard parameters `beta`.
    beta: bool,
}

/// What a function of the dynamic model returns.
enum Shape {
    /// One value a joint.
    Vector,
    /// A row a joint, with these columns.
    Matrix(TokenStream),
    /// Two `DOF × DOF` matrices (the entries of the first, then of the second).
    Pair,
}

/// The items of the dynamic model.
pub(super) fn dynamics_tokens(kin: &Kinematics, dm: &DynamicModel, opts: &RustOptions) -> TokenStream {
    let functions = [
        Function {
            name: "inverse_dynamics",
            doc: " The inverse dynamics `τ = M(q) q̈ + c(q, q̇) + g(q)`: the joint torques (forces, for \
                  prismatic joints) that give the accelerations `qdd` at `q` and `qd`, with the rotors' \
                  inertia and the friction."
                .into(),
            rates: (true, true),
            entries: dm.tau.iter().collect(),
            shape: Shape::Vector,
            beta: false,
        },
        Function {
            name: "gravity",
            doc: " The gravity torques `g(q)`: what holds the arm at rest at `q`.".into(),
            rates: (false, false),
            entries: dm.gravity.iter().collect(),
            shape: Shape::Vector,
            beta: false,
        },
        Function {
            name: "coriolis",
            doc: " The Coriolis and centrifugal torques, with the friction: `c(q, q̇) = τ(q, q̇, 0) − g(q)`.".into(),
            rates: (true, false),
            entries: dm.coriolis.iter().collect(),
            shape: Shape::Vector,
            beta: false,
        },
        Function {
            name: "coriolis_matrix",
            doc: " The Coriolis matrix `C(q, q̇)` of the Christoffel symbols of `M`, row-major: `C q̇` is \
                  the Coriolis and centrifugal torques (`coriolis` without the friction) and `Ṁ − 2C` is \
                  skew-symmetric."
                .into(),
            rates: (true, false),
            entries: dm.coriolis_matrix.iter().flatten().collect(),
            shape: Shape::Matrix(quote!(DOF)),
            beta: false,
        },
        Function {
            name: "mass_matrix",
            doc: " The mass matrix `M(q)` (symmetric, positive definite; the rotors' inertia on the \
                  diagonal), row-major."
                .into(),
            rates: (false, false),
            entries: dm.mass.iter().flatten().collect(),
            shape: Shape::Matrix(quote!(DOF)),
            beta: false,
        },
        Function {
            name: "inverse_dynamics_derivatives",
            doc: " The derivatives of the inverse dynamics at `(q, q̇, q̈)`: `(∂τ/∂q, ∂τ/∂q̇)`, row `i` \
                  the torque of joint `i`, column `j` the joint `j` (the Coulomb friction's `sign(q̇)` \
                  counted constant), derived from `τ`'s recursion and computed in one body."
                .into(),
            rates: (true, true),
            entries: dm.d_tau_dq.iter().flatten().chain(dm.d_tau_dqd.iter().flatten()).collect(),
            shape: Shape::Pair,
            beta: false,
        },
        Function {
            name: "inverse_dynamics_standard",
            doc: " The inverse dynamics with the standard inertial parameters `beta` \
                  ([`STANDARD_PARAMETERS`], thirteen a link) in place of the robot file's inertial data."
                .into(),
            rates: (true, true),
            entries: dm.tau_standard.iter().collect(),
            shape: Shape::Vector,
            beta: true,
        },
        Function {
            name: "regressor",
            doc: " The regressor of the base parameters: `τ = Y(q, q̇, q̈) β`, with `β` the \
                  [`BASE_PARAMETERS`] (at the robot file's inertial data, [`BASE_VALUES`]), one row a joint."
                .into(),
            rates: (true, true),
            entries: dm.regressor.iter().flat_map(|row| dm.base.columns.iter().map(|&k| &row[k])).collect(),
            shape: Shape::Matrix(quote!(BASE)),
            beta: false,
        },
    ];
    let ty = opts.ty();
    let standard: Vec<String> =
        (0..dm.standard_values.len()).map(crate::dynamics::newton_euler::standard_name).collect();
    let base = &dm.base.names;
    let base_len = proc_macro2::Literal::usize_unsuffixed(base.len());
    let base_values = dm.base.values.iter().map(|x| opts.float(*x));
    let how = crate::emit::text::regrouped(&dm.base);
    let mut doc_base = vec![
        format!(
            " The base inertial parameters ({} of the {} standard ones): each standard parameter kept, \
             with `R` when it absorbs others, regrouped {how}:",
            base.len(),
            standard.len()
        ),
        String::new(),
    ];
    for ((name, absorbed), symbolic) in base.iter().zip(&dm.base.absorbed).zip(&dm.base.symbolic) {
        if let (false, Some(p)) = (absorbed.is_empty(), symbolic) {
            doc_base.push(format!(" - `{name} = {}`", crate::emit::text::poly_text(&kin.robot, &kin.ctx, p)));
        }
    }
    let mut items = quote! {
        /// The standard inertial parameters, thirteen a link, in Khalil's names: the inertia about
        /// the link frame's origin `XX XY XZ YY YZ ZZ`, the first moments `MX MY MZ`, the mass `M`,
        /// the rotor's inertia `IA`, the viscous and Coulomb friction `FV FS`.
        pub const STANDARD_PARAMETERS: [&str; 13 * DOF] = [#(#standard),*];

        /// The number of base inertial parameters.
        pub const BASE: usize = #base_len;

        #(#[doc = #doc_base])*
        pub const BASE_PARAMETERS: [&str; BASE] = [#(#base),*];

        /// The base parameters' values, from the robot file's inertial data.
        pub const BASE_VALUES: [#ty; BASE] = [#(#base_values),*];
    };
    for f in &functions {
        items.extend(function(kin, opts, f));
    }
    items.extend(forward_dynamics(kin, dm, opts));
    items.extend(forward_dynamics_derivatives(opts));
    items.extend(slotine_li_regressor(dm, opts));
    // The standard model and the regressor read sign(q̇) (FS), whatever the file's friction.
    items.extend(quote! {
        /// `sign(x)`: 1, -1, or 0 at 0 (the direction of a Coulomb friction).
        fn sign(x: #ty) -> #ty {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        }
    });
    items
}

/// One function, and its `_with` form when the parameters are symbolic.
fn function(kin: &Kinematics, opts: &RustOptions, f: &Function<'_>) -> TokenStream {
    let ty = opts.ty();
    let dof = kin.dof();
    let (stmts, entries, vars) = body_entries_vars(kin, opts, std::slice::from_ref(&f.entries));
    let entries = &entries[0];
    let rows = |entries: &[TokenStream]| {
        let width = entries.len() / dof;
        let rows = entries.chunks(width.max(1)).map(|r| quote!([#(#r),*]));
        quote!([#(#rows),*])
    };
    let (value, ret) = match &f.shape {
        Shape::Matrix(cols) => (rows(entries), quote!([[#ty; #cols]; DOF])),
        Shape::Vector => (quote!([#(#entries),*]), quote!([#ty; DOF])),
        Shape::Pair => {
            let (a, b) = entries.split_at(entries.len() / 2);
            let (a, b) = (rows(a), rows(b));
            (quote!((#a, #b)), quote!(([[#ty; DOF]; DOF], [[#ty; DOF]; DOF])))
        }
    };
    let read = |v: fn(usize) -> Var, name: &str| destructure(dof, name, &|i| vars.contains(&v(i)));
    let mut args = vec![quote!(q: &[#ty; DOF])];
    let mut names = vec![format_ident!("q")];
    let mut lets = vec![read(Var::Joint, "q")];
    for (takes, name, v) in [
        (f.rates.0, "qd", crate::symbols::velocity as fn(usize) -> Var),
        (f.rates.1, "qdd", crate::symbols::acceleration),
    ] {
        if takes {
            let id = format_ident!("{name}");
            args.push(quote!(#id: &[#ty; DOF]));
            names.push(id);
            lets.push(read(v, name));
        }
    }
    if f.beta {
        args.push(quote!(beta: &[#ty; 13 * DOF]));
        names.push(format_ident!("beta"));
    }
    let body = quote! {
        #(#lets)*
        #stmts
        #value
    };
    with_and_defaults(opts, &format_ident!("{}", f.name), &f.doc, (&args, &names, &ret), reads_params(&vars), &body)
}

/// Whether a body that reads `vars` reads a parameter (its `_with` form names its `p`).
fn reads_params(vars: &[Var]) -> bool {
    vars.iter().any(|v| matches!(v, Var::Param(_)))
}

/// `name(args) -> ret` with `body`: with folded parameters that one function, else `name`
/// at the default parameters calling `name_with(args, p)`, whose `p` is `_p` unless `uses_p`
/// (the body reads a parameter).
fn with_and_defaults(
    opts: &RustOptions,
    name: &Ident,
    doc: &str,
    (args, names, ret): (&[TokenStream], &[Ident], &TokenStream),
    uses_p: bool,
    body: &TokenStream,
) -> TokenStream {
    let lint = quote!(#[allow(clippy::approx_constant, clippy::too_many_lines)]);
    if opts.fold_params {
        return quote! {
            #[doc = #doc]
            #lint
            pub fn #name(#(#args),*) -> #ret {
                #body
            }
        };
    }
    let with = with_params(name);
    let p = if uses_p { format_ident!("p") } else { format_ident!("_p") };
    let defaults = at_defaults(name, &[&format!("{doc} At the default parameters.")], args, names, ret);
    let doc_with = format!("{doc} With the given parameters.");
    quote! {
        #defaults

        #[doc = #doc_with]
        #lint
        pub fn #with(#(#args,)* #p: &Params) -> #ret {
            #body
        }
    }
}

/// `forward_dynamics` (and `_with`): `M(q)` (its lower triangle) and the bias `h = c + g` from
/// one body, so that they share their subexpressions, then `M q̈ = τ − h` solved by `M = L D Lᵀ`
/// unrolled over the model's [`DynamicModel::factor_structure`]: an entry of `L` that is zero
/// is neither computed nor read.
fn forward_dynamics(kin: &Kinematics, dm: &DynamicModel, opts: &RustOptions) -> TokenStream {
    let ty = opts.ty();
    let n = kin.dof();
    let (stmts, entries, vars) = body_entries_vars(kin, opts, &factor_inputs(dm));
    let (m_names, h_names) = factor_names(dm);
    let (m_values, h_values) = (&entries[0], &entries[1]);
    let (steps, xs) = ldlt_steps(dm, &opts.float(1.0), &opts.float(0.0), &|i| {
        let at = proc_macro2::Literal::usize_unsuffixed(i);
        quote!(tau[#at])
    });
    let read = |v: fn(usize) -> Var, name: &str| destructure(n, name, &|i| vars.contains(&v(i)));
    let (read_q, read_qd) = (read(Var::Joint, "q"), read(crate::symbols::velocity, "qd"));
    let structure = match dm.factor_zeros() {
        0 => String::new(),
        1 => " One entry of `L` is zero whatever `q` (the structure of `M`) and is skipped.".into(),
        k => format!(" {k} entries of `L` are zero whatever `q` (the structure of `M`) and are skipped."),
    };
    let doc = format!(
        " The forward dynamics: the accelerations `q̈` that the torques `tau` (forces, for prismatic \
         joints) give at `q` and `qd`, with the rotors' inertia and the friction: `M(q) q̈ = τ − c(q, q̇) − g(q)`, \
         `M` and `c + g` computed together, `M` factored as `L D Lᵀ`.{structure} Not finite where `M` is \
         singular (a joint that moves no inertia)."
    );
    let args = [quote!(q: &[#ty; DOF]), quote!(qd: &[#ty; DOF]), quote!(tau: &[#ty; DOF])];
    let names = [format_ident!("q"), format_ident!("qd"), format_ident!("tau")];
    let ret = quote!([#ty; DOF]);
    let body = quote! {
        #read_q
        #read_qd
        #stmts
        let [#(#m_names),*] = [#(#m_values),*];
        let [#(#h_names),*] = [#(#h_values),*];
        #steps
        [#(#xs),*]
    };
    with_and_defaults(opts, &format_ident!("forward_dynamics"), &doc, (&args, &names, &ret), reads_params(&vars), &body)
}

/// The entries of `M` that the forward dynamics' factorization reads: on and below the
/// diagonal, and not zero whatever `q`, row by row.
pub(super) fn factor_reads(dm: &DynamicModel) -> Vec<(usize, usize)> {
    let n = dm.mass.len();
    (0..n).flat_map(|i| (0..=i).map(move |k| (i, k))).filter(|&(i, k)| i == k || !dm.mass[i][k].is_zero()).collect()
}

/// What the forward dynamics compute before they factor: the entries of [`factor_reads`], then
/// the bias `h = c + g`, as two groups of one body (they share their subexpressions).
pub(super) fn factor_inputs(dm: &DynamicModel) -> Vec<Vec<&Poly>> {
    vec![factor_reads(dm).into_iter().map(|(i, k)| &dm.mass[i][k]).collect(), dm.bias.iter().collect()]
}

/// The names [`ldlt_steps`] reads: `m{i}_{k}` for each of [`factor_reads`], `h{i}` for the bias.
pub(super) fn factor_names(dm: &DynamicModel) -> (Vec<Ident>, Vec<Ident>) {
    let m = factor_reads(dm).iter().map(|&(i, k)| format_ident!("m{}_{}", i + 1, k + 1)).collect();
    let h = (0..dm.mass.len()).map(|i| format_ident!("h{}", i + 1)).collect();
    (m, h)
}

/// The statements of `M q̈ = τ − h` by `M = L D Lᵀ` unrolled over the model's
/// [`DynamicModel::factor_structure`] (an entry of `L` that is zero is neither computed nor
/// read), on values named as [`factor_names`] says, `tau(i)` the expression of torque `i`,
/// `one` and `zero` the constants; and the names of the accelerations. The operations are `+`,
/// `−`, `*` and `/` only, so that scalars and lanes alike run them.
pub(super) fn ldlt_steps(
    dm: &DynamicModel,
    one: &TokenStream,
    zero: &TokenStream,
    tau: &dyn Fn(usize) -> TokenStream,
) -> (TokenStream, Vec<Ident>) {
    let n = dm.mass.len();
    let lower = dm.factor_structure();
    let kept = factor_reads(dm);
    let id = |prefix: &str, i: usize, k: Option<usize>| match k {
        Some(k) => format_ident!("{prefix}{}_{}", i + 1, k + 1),
        None => format_ident!("{prefix}{}", i + 1),
    };
    let mut steps = TokenStream::new();
    // Column by column: the pivot `d_j = m_jj − Σ u_jk l_jk`, its reciprocal, then each
    // `u_ij = L_ij d_j = m_ij − Σ u_ik l_jk` below it and `l_ij = u_ij / d_j`.
    let is_m = |i: usize, k: usize| kept.contains(&(i, k));
    let less = |start: TokenStream, terms: Vec<TokenStream>| -> TokenStream {
        let mut e = start;
        for t in terms {
            e = if e.is_empty() { quote!(-(#t)) } else { quote!(#e - #t) };
        }
        if e.is_empty() { zero.clone() } else { e }
    };
    for j in 0..n {
        let (d, r) = (id("d", j, None), id("r", j, None));
        let terms = (0..j).filter(|&k| lower[j][k]).map(|k| {
            let (u, l) = (id("u", j, Some(k)), id("l", j, Some(k)));
            quote!(#u * #l)
        });
        let m = id("m", j, Some(j));
        let value = less(quote!(#m), terms.collect());
        steps.extend(quote! {
            let #d = #value;
            let #r = #one / #d;
        });
        for i in j + 1..n {
            if !lower[i][j] {
                continue;
            }
            let (u, l) = (id("u", i, Some(j)), id("l", i, Some(j)));
            let terms = (0..j).filter(|&k| lower[i][k] && lower[j][k]).map(|k| {
                let (u, l) = (id("u", i, Some(k)), id("l", j, Some(k)));
                quote!(#u * #l)
            });
            let start = if is_m(i, j) {
                let m = id("m", i, Some(j));
                quote!(#m)
            } else {
                TokenStream::new()
            };
            let value = less(start, terms.collect());
            steps.extend(quote! {
                let #u = #value;
                let #l = #u * #r;
            });
        }
    }
    // `L z = τ − h`, then `Lᵀ x = D⁻¹ z`.
    for (i, row) in lower.iter().enumerate() {
        let (z, h) = (id("z", i, None), id("h", i, None));
        let terms = (0..i).filter(|&k| row[k]).map(|k| {
            let (l, z) = (id("l", i, Some(k)), id("z", k, None));
            quote!(#l * #z)
        });
        let t = tau(i);
        let value = less(quote!(#t - #h), terms.collect());
        steps.extend(quote!(let #z = #value;));
    }
    for i in (0..n).rev() {
        let (x, z, r) = (id("x", i, None), id("z", i, None), id("r", i, None));
        let terms = (i + 1..n).filter(|&k| lower[k][i]).map(|k| {
            let (l, x) = (id("l", k, Some(i)), id("x", k, None));
            quote!(#l * #x)
        });
        let value = less(quote!(#z * #r), terms.collect());
        steps.extend(quote!(let #x = #value;));
    }
    (steps, (0..n).map(|i| id("x", i, None)).collect())
}

/// A call, from a function of the module with its parameters `p` in scope, of the generated
/// `name` on `args`: `name_with(args, p)`, or `name(args)` where the parameters are folded in.
fn call_generated(opts: &RustOptions, name: &str, args: TokenStream) -> TokenStream {
    if opts.fold_params {
        let name = format_ident!("{name}");
        quote!(#name(#args))
    } else {
        let name = with_params(&format_ident!("{name}"));
        quote!(#name(#args, p))
    }
}

/// `forward_dynamics_derivatives` (and `_with`): `[∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ]` at `(q, q̇, τ)`, from
/// the generated `forward_dynamics`, `inverse_dynamics_derivatives` and `mass_matrix`:
/// `∂q̈/∂τ = M⁻¹` and `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = forward_dynamics(q, q̇, τ)`, `M⁻¹` by an
/// `L D Lᵀ` factorization in loops over `DOF`.
fn forward_dynamics_derivatives(opts: &RustOptions) -> TokenStream {
    let ty = opts.ty();
    let call = |name: &str, args: TokenStream| call_generated(opts, name, args);
    let (fd, derivatives, mass) = (
        call("forward_dynamics", quote!(q, qd, tau)),
        call("inverse_dynamics_derivatives", quote!(q, qd, &qdd)),
        call("mass_matrix", quote!(q)),
    );
    let doc = " The derivatives of the forward dynamics at `(q, q̇, τ)`: `[∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ]`, row `i` \
               the acceleration of joint `i`, column `j` the joint `j`: `∂q̈/∂τ = M⁻¹` and \
               `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = forward_dynamics(q, q̇, τ)` (the Coulomb friction's \
               `sign(q̇)` counted constant), from [`inverse_dynamics_derivatives`] and \
               [`mass_matrix`], `M` factored as `L D Lᵀ`.";
    let zero = opts.float(0.0);
    let one = opts.float(1.0);
    let args = [quote!(q: &[#ty; DOF]), quote!(qd: &[#ty; DOF]), quote!(tau: &[#ty; DOF])];
    let names = [format_ident!("q"), format_ident!("qd"), format_ident!("tau")];
    let matrix = quote!([[#ty; DOF]; DOF]);
    let ret = quote!([#matrix; 3]);
    let body = quote! {
        let qdd = #fd;
        let (dq, dqd) = #derivatives;
        let m = #mass;
        let minv = inverse_ldlt(&m);
        [neg_product(&minv, &dq), neg_product(&minv, &dqd), minv]
    };
    let mut items = with_and_defaults(
        opts,
        &format_ident!("forward_dynamics_derivatives"),
        doc,
        (&args, &names, &ret),
        true,
        &body,
    );
    items.extend(quote! {
        /// The inverse of a symmetric positive definite `m`, by `m = L D Lᵀ` (`L` unit lower
        /// triangular), then `L z = e_c` and `Lᵀ x = D⁻¹ z` for each column `c`.
        #[allow(clippy::needless_range_loop)]
        fn inverse_ldlt(m: &#matrix) -> #matrix {
            let mut l = *m;
            let mut d = [#zero; DOF];
            for j in 0..DOF {
                let mut dj = m[j][j];
                for k in 0..j {
                    dj -= l[j][k] * l[j][k] * d[k];
                }
                d[j] = dj;
                for i in j + 1..DOF {
                    let mut u = m[i][j];
                    for k in 0..j {
                        u -= l[i][k] * l[j][k] * d[k];
                    }
                    l[i][j] = u / dj;
                }
            }
            let mut minv = [[#zero; DOF]; DOF];
            for c in 0..DOF {
                let mut x = [#zero; DOF];
                for i in 0..DOF {
                    let mut z = if i == c { #one } else { #zero };
                    for k in 0..i {
                        z -= l[i][k] * x[k];
                    }
                    x[i] = z;
                }
                for i in (0..DOF).rev() {
                    let mut v = x[i] / d[i];
                    for k in i + 1..DOF {
                        v -= l[k][i] * x[k];
                    }
                    x[i] = v;
                }
                for i in 0..DOF {
                    minv[i][c] = x[i];
                }
            }
            minv
        }

        /// `−a b`.
        #[allow(clippy::needless_range_loop)]
        fn neg_product(a: &#matrix, b: &#matrix) -> #matrix {
            let mut out = [[#zero; DOF]; DOF];
            for i in 0..DOF {
                for j in 0..DOF {
                    let mut x = #zero;
                    for k in 0..DOF {
                        x -= a[i][k] * b[k][j];
                    }
                    out[i][j] = x;
                }
            }
            out
        }
    });
    items
}

/// `slotine_li_regressor` (and `_with`): `Y(q, q̇, q̇r, q̈r)` with `Y β = M(q) q̈r + C(q, q̇) q̇r +
/// g(q)` plus the friction at `q̇`, `C` the Christoffel matrix of `coriolis_matrix`, from three
/// calls of the generated `regressor`: `C(q, v) w` is bilinear and symmetric in `(v, w)` (its
/// symbols `Γ_ijk` are symmetric in `j, k`), so `C(q, q̇) q̇r = ¼ (c(q̇ + q̇r) − c(q̇ − q̇r))` with
/// `c(v) = C(q, v) v`, the regressor's part quadratic in the velocities. The friction columns
/// (each its own base parameter: no other parameter acts as they do) are then set to `q̇` and
/// `sign(q̇)`.
fn slotine_li_regressor(dm: &DynamicModel, opts: &RustOptions) -> TokenStream {
    let ty = opts.ty();
    let call = |args: TokenStream| call_generated(opts, "regressor", args);
    let (accelerations, up, down) =
        (call(quote!(q, &zero, qddr)), call(quote!(q, &plus, &zero)), call(quote!(q, &minus, &zero)));
    let zero = opts.float(0.0);
    let quarter = opts.float(0.25);
    // The friction columns: the joint, the column, whether Coulomb's (else viscous). Each is
    // zero but in its joint's row.
    let friction: Vec<TokenStream> = dm
        .base
        .columns
        .iter()
        .enumerate()
        .filter(|(_, k)| crate::dynamics::newton_euler::is_friction(**k))
        .map(|(b, &k)| {
            let (joint, b) =
                (proc_macro2::Literal::usize_unsuffixed(k / 13), proc_macro2::Literal::usize_unsuffixed(b));
            let coulomb = crate::dynamics::newton_euler::STANDARD[k % 13] == "FS";
            quote!((#joint, #b, #coulomb))
        })
        .collect();
    let count = proc_macro2::Literal::usize_unsuffixed(friction.len());
    let doc = " The Slotine–Li regressor of the base parameters, for adaptive control: `Y(q, q̇, q̇r, q̈r) β = \
               M(q) q̈r + C(q, q̇) q̇r + g(q)` plus the friction at `q̇`, with `β` the [`BASE_PARAMETERS`] \
               and `C` the Christoffel matrix of [`coriolis_matrix`] (so that `Ṁ − 2C` is skew-symmetric); \
               at `q̇r = q̇`, `q̈r = q̈` it is [`regressor`]. From three calls of [`regressor`], by \
               `C(q, q̇) q̇r = ¼ (c(q̇ + q̇r) − c(q̇ − q̇r))`, `c(v) = C(q, v) v` (symmetric in its two \
               velocities).";
    let args = [quote!(q: &[#ty; DOF]), quote!(qd: &[#ty; DOF]), quote!(qdr: &[#ty; DOF]), quote!(qddr: &[#ty; DOF])];
    let names = [format_ident!("q"), format_ident!("qd"), format_ident!("qdr"), format_ident!("qddr")];
    let ret = quote!([[#ty; BASE]; DOF]);
    let body = quote! {
        let zero = [#zero; DOF];
        let plus: [#ty; DOF] = core::array::from_fn(|i| qd[i] + qdr[i]);
        let minus: [#ty; DOF] = core::array::from_fn(|i| qd[i] - qdr[i]);
        let mut y = #accelerations;
        let (up, down) = (#up, #down);
        for ((row, up), down) in y.iter_mut().zip(&up).zip(&down) {
            for ((x, a), b) in row.iter_mut().zip(up).zip(down) {
                *x += #quarter * (a - b);
            }
        }
        // The friction at q̇ (the polarization gave it at q̇r), in its columns: (joint, column,
        // Coulomb's).
        const FRICTION: [(usize, usize, bool); #count] = [#(#friction),*];
        for (joint, column, coulomb) in FRICTION {
            y[joint][column] = if coulomb { sign(qd[joint]) } else { qd[joint] };
        }
        y
    };
    with_and_defaults(opts, &format_ident!("slotine_li_regressor"), doc, (&args, &names, &ret), true, &body)
}
