//! The robot's items: its functions (forward kinematics, Jacobians, fixed frames and points),
//! its `Params`, and the support module that holds the helpers.

use super::RustOptions;
use super::lower::{Mode, body_entries};
use crate::kinematics::{Kinematics, Transform};
use crate::model::Model;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// A homogeneous matrix from its 12 upper entries.
fn matrix_tokens(e: &[TokenStream], opts: &RustOptions) -> TokenStream {
    let (r0, r1, r2) = (&e[0..4], &e[4..8], &e[8..12]);
    let (z, o) = (opts.float(0.0), opts.float(1.0));
    quote!([[#(#r0),*], [#(#r1),*], [#(#r2),*], [#z, #z, #z, #o]])
}

/// What a function of the module returns.
pub(super) enum Output<'t> {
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
pub(super) fn function(kin: &Kinematics, opts: &RustOptions, name: &Ident, doc: &str, out: Output<'_>) -> TokenStream {
    function_with(kin, opts, name, doc, TokenStream::new(), out)
}

/// [`function`] with extra attributes after the doc.
pub(super) fn function_with(
    kin: &Kinematics,
    opts: &RustOptions,
    name: &Ident,
    doc: &str,
    attrs: TokenStream,
    out: Output<'_>,
) -> TokenStream {
    let Parts { args, ret, body, .. } = parts(kin, opts, &out, Mode::Scalar);
    quote! {
        #[doc = #doc]
        #attrs
        #[allow(clippy::approx_constant)]
        pub fn #name(#args) -> #ret {
            #body
        }
    }
}

/// [`function_with`], with vector bodies chosen at run time where the settings have them
/// ([`RustOptions::vector_trig`]) and the function computes sines, cosines or sums: `name`
/// calls `name_avx512` (compiled for AVX-512F, AVX2 and FMA, its angles in the `Avx512` lanes'
/// kernel, eight a register) or `name_avx2` (AVX2 and FMA, the `Avx` lanes' kernel, four a
/// register), their products fused into their sums, where the CPU has them, else
/// `name_portable`; all are one body generic over the kernel (`name_body::<K>`).
pub(super) fn function_dispatched(
    kin: &Kinematics,
    opts: &RustOptions,
    name: &Ident,
    doc: &str,
    attrs: TokenStream,
    out: Output<'_>,
) -> TokenStream {
    if !opts.vector_trig() {
        return function_with(kin, opts, name, doc, attrs, out);
    }
    let Parts { args, pass, ret, body } = parts(kin, opts, &out, Mode::Kernel);
    // Nothing for a kernel to do (no angle, no sum): one body.
    if !mentions(&body, "K") {
        return function_with(kin, opts, name, doc, attrs, out);
    }
    let (portable, avx2, avx512, generic) = (
        format_ident!("{name}_portable"),
        format_ident!("{name}_avx2"),
        format_ident!("{name}_avx512"),
        format_ident!("{name}_body"),
    );
    let doc_portable = format!(" [`{name}`] with its portable body, whatever the CPU.");
    let doc_avx2 = format!(
        " [`{name}`] with its body compiled for AVX2 and FMA, its sines and cosines four angles a register: call it only where the CPU has both (`is_x86_feature_detected!`)."
    );
    let doc_avx512 = format!(
        " [`{name}`] with its body compiled for AVX-512F, AVX2 and FMA, its sines and cosines eight angles a register: call it only where the CPU has AVX2, FMA, AVX-512F and AVX-512VL (`is_x86_feature_detected!`)."
    );
    let doc_body = format!(
        " The body of [`{name}`], its sines, cosines and fused products by the kernel of `K`: `Portable` (the module's `sin_cos`, products and sums apart), `Avx` or `Avx512`."
    );
    quote! {
        #[doc = #doc]
        #attrs
        pub fn #name(#args) -> #ret {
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
        #[inline]
        pub fn #portable(#args) -> #ret {
            #generic::<Portable>(#pass)
        }

        #[doc = #doc_avx2]
        #[doc(hidden)]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        pub fn #avx2(#args) -> #ret {
            #generic::<Avx>(#pass)
        }

        #[doc = #doc_avx512]
        #[doc(hidden)]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
        pub fn #avx512(#args) -> #ret {
            #generic::<Avx512>(#pass)
        }

        #[doc = #doc_body]
        #[inline(always)]
        #[allow(clippy::approx_constant)]
        fn #generic<K: Kernel>(#args) -> #ret {
            #body
        }
    }
}

/// Whether `tokens` (at any depth) hold the identifier `name`.
fn mentions(tokens: &TokenStream, name: &str) -> bool {
    tokens.clone().into_iter().any(|t| match t {
        proc_macro2::TokenTree::Ident(i) => i == name,
        proc_macro2::TokenTree::Group(g) => mentions(&g.stream(), name),
        _ => false,
    })
}

/// A function's signature and body: its arguments, the same passed on, its return type, and
/// its statements and value.
struct Parts {
    args: TokenStream,
    pass: TokenStream,
    ret: TokenStream,
    body: TokenStream,
}

/// The [`Parts`] of a function returning `out`, lowered in `mode`.
fn parts(kin: &Kinematics, opts: &RustOptions, out: &Output<'_>, mode: Mode) -> Parts {
    let dof = kin.dof();
    let ty = opts.ty();
    let groups: Vec<Vec<&crate::sym::Poly>> = match out {
        Output::Matrix(t) => vec![t.entries().collect()],
        Output::Matrices(ts) => ts.iter().map(|t| t.entries().collect()).collect(),
        Output::Point(v) => vec![v.iter().collect()],
        Output::Jacobian(cols) => vec![(0..6).flat_map(|r| cols.iter().map(move |c| &c[r])).collect()],
    };
    let (stmts, entries, used) = body_entries(kin, opts, &groups, mode);
    let q = destructure(dof, "q", &|i| used[i]);
    let (ret, value) = match out {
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
    let (args, pass) = if opts.fold_params {
        (quote!(q: &[#ty; DOF]), quote!(q))
    } else {
        let p = if used[dof] { format_ident!("p") } else { format_ident!("_p") };
        (quote!(q: &[#ty; DOF], #p: &Params), quote!(q, #p))
    };
    Parts { args, pass, ret, body: quote!(#q #stmts #value) }
}

/// The transform functions of the fixed frames (`t0_c`, `t_c_0`, `t_4_c`, `t_c_4`):
/// `(from, to, name)`. With the parameters kept symbolic, `name` takes the default parameters
/// and [`with_params`]`(name)` takes them as an argument, as `fk` and `fk_with`.
pub(super) fn frame_fn_names(
    robot: &crate::robot::Robot,
) -> Vec<(crate::robot::FrameRef, crate::robot::FrameRef, Ident)> {
    use crate::robot::FrameRef;
    let n = robot.dof();
    let mut out = Vec::new();
    for f in &robot.frames {
        let me = FrameRef::Named(f.name.clone());
        let lower = f.name.to_lowercase();
        out.push((FrameRef::Link(0), me.clone(), t0_name(&f.name)));
        out.push((me.clone(), FrameRef::Link(0), format_ident!("t_{}_0", lower)));
        out.push((FrameRef::Link(n), me.clone(), format_ident!("t_{}_{}", n, lower)));
        out.push((me, FrameRef::Link(n), format_ident!("t_{}_{}", lower, n)));
    }
    out
}

/// The function of `T(0,F)` of the fixed frame `frame` (`t0_camera`).
pub(super) fn t0_name(frame: &str) -> Ident {
    format_ident!("t0_{}", frame.to_lowercase())
}

/// The variant of a frame or point function that takes the parameters (`t0_c_with`), as
/// `fk_with` is `fk`'s.
pub(super) fn with_params(name: &Ident) -> Ident {
    format_ident!("{name}_with")
}

/// The point functions (`object_in_0`): `(point, frame, name)`; as for [`frame_fn_names`],
/// [`with_params`]`(name)` takes the parameters.
pub(super) fn point_fn_names(robot: &crate::robot::Robot) -> Vec<(String, crate::robot::FrameRef, Ident)> {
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
pub(super) fn frame_fns(model: &Model, opts: &RustOptions) -> TokenStream {
    let kin = model.kinematics();
    let mut out = TokenStream::new();
    let ty = opts.ty();
    // With symbolic parameters, `name(q)` at the default parameters and `name_with(q, p)`.
    let mut both = |name: &Ident, doc: &str, ret: TokenStream, body: Output<'_>| {
        if opts.fold_params {
            out.extend(function(kin, opts, name, doc, body));
            return;
        }
        let doc_default = format!("{doc} At the default parameters.");
        out.extend(at_defaults(name, &[&doc_default], &[quote!(q: &[#ty; DOF])], &[format_ident!("q")], &ret));
        out.extend(function(kin, opts, &with_params(name), &format!("{doc} With the given parameters."), body));
    };
    for (a, b, name) in frame_fn_names(model.robot()) {
        let Some(t) = model.between(&a, &b) else { continue };
        let doc = format!(" `T({},{})`: the pose of frame {} in frame {}.", a.name(), b.name(), b.name(), a.name());
        both(&name, &doc, quote!([[#ty; 4]; 4]), Output::Matrix(t));
    }
    for (point, f, name) in point_fn_names(model.robot()) {
        let p = model.points().iter().find(|p| p.name == point).expect("listed from the robot");
        let Some((_, v)) = p.in_frames.iter().find(|(g, _)| *g == f) else { continue };
        let doc = format!(" The position of point `{point}` in frame {}.", f.name());
        both(&name, &doc, quote!([#ty; 3]), Output::Point(v));
    }
    out
}

/// `let [q1, _, q3] = *q;` (for `name` `q`; `qd1`... for `qd`), with `_` for the entries the
/// body does not read, or `let _ = q;` when it reads none.
pub(super) fn destructure(dof: usize, name: &str, used: &dyn Fn(usize) -> bool) -> TokenStream {
    let arg = format_ident!("{name}");
    if !(0..dof).any(used) {
        return quote!(let _ = #arg;);
    }
    let pats = (0..dof).map(|i| {
        if used(i) {
            let v = format_ident!("{name}{}", i + 1);
            quote!(#v)
        } else {
            quote!(_)
        }
    });
    quote!(let [#(#pats),*] = *#arg;)
}

/// `name(args)` at the default parameters: a call of [`with_params`]`(name)` with the same
/// arguments and `&Params::DEFAULT`. `doc` holds its documentation, one attribute a line (`""`
/// for a blank one).
pub(super) fn at_defaults(
    name: &Ident,
    doc: &[&str],
    args: &[TokenStream],
    names: &[Ident],
    ret: &TokenStream,
) -> TokenStream {
    let with = with_params(name);
    quote! {
        #(#[doc = #doc])*
        #[inline]
        pub fn #name(#(#args),*) -> #ret {
            #with(#(#names,)* &Params::DEFAULT)
        }
    }
}

/// Removes control characters from user text placed in `//` comments.
pub(super) fn comment_text(s: &str) -> String {
    s.chars().map(|c| if c.is_control() { ' ' } else { c }).collect()
}

/// The source file name of the robot (no directories, so output does not depend on where the
/// command ran).
pub(super) fn file_name(path: &str) -> String {
    std::path::Path::new(path).file_name().map_or_else(|| path.to_string(), |f| f.to_string_lossy().into_owned())
}

/// The `Params` struct and its impls.
pub(super) fn params_tokens(kin: &Kinematics, opts: &RustOptions) -> TokenStream {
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

        #[allow(clippy::approx_constant)]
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

/// The helpers that are the same in every generated module (the trigonometric kernel, the root
/// solvers of the inverse kinematics), after the robot's own functions, in one `#[doc(hidden)]`
/// module that the robot's functions import.
pub(super) fn support_tokens(opts: &RustOptions, support: TokenStream) -> TokenStream {
    if support.is_empty() {
        return support;
    }
    // Shared, one file beside the modules holds them (`support.rs`, declared by the index);
    // else the module's own `support`, after its functions.
    let (path, own) = if opts.shared_support { (quote!(super), false) } else { (quote!(self), true) };
    let sin_cos = if opts.inline_trig() {
        quote!(
            #[allow(unused_imports)]
            pub use #path::support::sin_cos;
        )
    } else {
        quote!()
    };
    let module = own.then(|| {
        quote! {
            /// The helpers every generated module has alike: the trigonometric kernel and the root
            /// solvers of the inverse kinematics (the same source as dhgen's own `ik::runtime`).
            #[doc(hidden)]
            pub mod support {
                #support
            }
        }
    });
    quote! {
        #sin_cos

        #[allow(unused_imports)]
        use #path::support::*;

        #module
    }
}
