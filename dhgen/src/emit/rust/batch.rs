//! The batch functions (`fk_many`, `fk_with_many`, `jacobian_many`, `points_many`): many
//! configurations a call, a group of `LANES` at a time in structure-of-arrays form.
//!
//! Each batch function has one lanes body (`fk_lanes`): the group's configurations transposed
//! into lanes (`Lanes<LANES>`, one value a configuration), the function's own expression DAG
//! lowered once in [`Mode::Lanes`] (the same statements as the scalar function, on lanes, with
//! the trigonometry through the kernel's `sin_cos_lanes`), and the entries transposed back
//! out. The support module's `batch` runs it on every group, padding the last one with copies
//! of its last configuration. On x86-64, `std` modules carry that body twice: compiled for
//! AVX2 and FMA, chosen at run time when the CPU has them (detected once), and portable (SSE2)
//! otherwise; `no_std` modules and other targets have the portable body only.

use super::RustOptions;
use super::Scalar;
use super::items::Output;
use super::lower::body_lanes;
use crate::kinematics::Kinematics;
use crate::model::Model;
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
    items.extend(lanes_fn(kin, opts, &format_ident!("fk_lanes"), Output::Matrix(model.fk())));
    let matrix = quote!([[#ty; 4]; 4]);
    items.extend(entry(opts, "fk_many", &doc_fk, &matrix, "fk_lanes", false));
    if !opts.fold_params {
        items.extend(entry(opts, "fk_with_many", &doc_fk_with, &matrix, "fk_lanes", true));
    }
    if opts.jacobian || opts.ik {
        let end = model.robot().end_frame().name();
        let doc = format!(
            " The geometric Jacobian of frame {end} in the base frame 0 (as [`jacobian`]), for each configuration of `q`, into `out`."
        );
        items.extend(lanes_fn(kin, opts, &format_ident!("jacobian_lanes"), Output::Jacobian(model.jacobian())));
        items.extend(entry(opts, "jacobian_many", &doc, &quote!([[#ty; DOF]; 6]), "jacobian_lanes", !opts.fold_params));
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
        let vs: Vec<&[crate::sym::Poly; 3]> = points.iter().map(|(_, v)| *v).collect();
        items.extend(lanes_fn(kin, opts, &format_ident!("points_lanes"), Output::Points(vs)));
        let out = quote!([[#ty; 3]; #n]);
        let doc = " The position of every point of [`POINTS`] in frame 0, for each configuration of `q`, into `out`";
        let doc_default = format!("{doc}, at the default parameters.");
        items.extend(entry(opts, "points_many", &doc_default, &out, "points_lanes", false));
        if !opts.fold_params {
            let doc_with = format!("{doc}, with the given parameters.");
            items.extend(entry(opts, "points_with_many", &doc_with, &out, "points_lanes", true));
        }
    }
    items
}

/// The lanes body of a batch function: a group of `LANES` configurations in, their outputs out.
fn lanes_fn(kin: &Kinematics, opts: &RustOptions, name: &Ident, out: Output<'_>) -> TokenStream {
    let dof = kin.dof();
    let ty = opts.ty();
    let groups: Vec<Vec<&crate::sym::Poly>> = match &out {
        Output::Matrix(t) => vec![t.entries().collect()],
        Output::Jacobian(cols) => vec![(0..6).flat_map(|r| cols.iter().map(move |c| &c[r])).collect()],
        Output::Points(vs) => vs.iter().map(|v| v.iter().collect()).collect(),
        Output::Matrices(_) | Output::Point(_) => unreachable!("no batch function returns these"),
    };
    let (stmts, entries, used, lanes) = body_lanes(kin, opts, &groups);
    // The entries that are lanes go into `e`, read lane by lane; the others (constants and
    // parameters) are one value for every lane.
    let mut in_e = Vec::new();
    let mut k = 0usize;
    let cells: Vec<Vec<TokenStream>> = entries
        .iter()
        .zip(&lanes)
        .map(|(g, flags)| {
            g.iter()
                .zip(flags)
                .map(|(t, &lane)| {
                    if lane {
                        in_e.push(t.clone());
                        let i = proc_macro2::Literal::usize_unsuffixed(k);
                        k += 1;
                        quote!(e[#i][l])
                    } else {
                        t.clone()
                    }
                })
                .collect()
        })
        .collect();
    let (z, o) = (opts.float(0.0), opts.float(1.0));
    let (ret, value) = match &out {
        Output::Matrix(_) => {
            let e = &cells[0];
            let (r0, r1, r2) = (&e[0..4], &e[4..8], &e[8..12]);
            (quote!([[#ty; 4]; 4]), quote!([[#(#r0),*], [#(#r1),*], [#(#r2),*], [#z, #z, #z, #o]]))
        }
        Output::Jacobian(_) => {
            let rows = cells[0].chunks(dof).map(|r| quote!([#(#r),*]));
            (quote!([[#ty; DOF]; 6]), quote!([#(#rows),*]))
        }
        Output::Points(_) => {
            let n = proc_macro2::Literal::usize_unsuffixed(cells.len());
            let ps = cells.iter().map(|c| quote!([#(#c),*]));
            (quote!([[#ty; 3]; #n]), quote!([#(#ps),*]))
        }
        Output::Matrices(_) | Output::Point(_) => unreachable!("no batch function returns these"),
    };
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
    let q_in =
        if used[..dof].iter().any(|u| *u) { quote!(let [#(#pats),*] = transpose(q);) } else { quote!(let _ = q;) };
    let args = if opts.fold_params {
        quote!(q: &[[#ty; DOF]; LANES], out: &mut [#ret; LANES])
    } else {
        let p = if used[dof] { format_ident!("p") } else { format_ident!("_p") };
        quote!(q: &[[#ty; DOF]; LANES], #p: &Params, out: &mut [#ret; LANES])
    };
    let (e, fill) = if in_e.is_empty() {
        (quote!(), quote!(for o in out.iter_mut() { *o = #value; }))
    } else {
        (quote!(let e = [#(#in_e),*];), quote!(for (l, o) in out.iter_mut().enumerate() { *o = #value; }))
    };
    let doc = " The body of a batch function on one group of `LANES` configurations: every entry computed on lanes, then written out a configuration at a time.";
    quote! {
        #[doc = #doc]
        #[inline(always)]
        #[allow(clippy::approx_constant)]
        fn #name(#args) {
            #q_in
            #stmts
            #e
            #fill
        }
    }
}

/// A batch function `name(q, [p,] out)` over the lanes body `body`, with its portable and AVX2
/// bodies and the run-time choice between them (`std` on x86-64), or the portable body alone.
fn entry(opts: &RustOptions, name: &str, doc: &str, out: &TokenStream, body: &str, with_params: bool) -> TokenStream {
    let ty = opts.ty();
    let name = format_ident!("{name}");
    let body = format_ident!("{body}");
    let (args, pass, call) = match (opts.fold_params, with_params) {
        (true, _) => (quote!(q: &[[#ty; DOF]], out: &mut [#out]), quote!(q, out), quote!(#body)),
        (false, true) => {
            (quote!(q: &[[#ty; DOF]], p: &Params, out: &mut [#out]), quote!(q, p, out), quote!(|q, o| #body(q, p, o)))
        }
        (false, false) => {
            (quote!(q: &[[#ty; DOF]], out: &mut [#out]), quote!(q, out), quote!(|q, o| #body(q, &Params::DEFAULT, o)))
        }
    };
    let docs = quote! {
        #[doc = #doc]
        ///
        /// The configurations go `LANES` at a time, side by side in SIMD lanes; on x86-64 a body
        /// compiled for AVX2 and FMA runs when the CPU has them.
        ///
        /// # Panics
        /// If `q` and `out` differ in length (as `copy_from_slice`).
    };
    if opts.no_std {
        return quote! {
            #docs
            pub fn #name(#args) {
                batch(q, out, #call);
            }
        };
    }
    let portable = format_ident!("{name}_portable");
    let avx2 = format_ident!("{name}_avx2");
    let doc_portable = format!(" [`{name}`] with its portable body (SSE2 on x86-64), whatever the CPU.");
    let doc_avx2 = format!(
        " [`{name}`] with its body compiled for AVX2 and FMA: call it only where the CPU has both (`is_x86_feature_detected!`)."
    );
    quote! {
        #docs
        #[inline]
        pub fn #name(#args) {
            #[cfg(target_arch = "x86_64")]
            if avx2_fma() {
                return unsafe { #avx2(#pass) };
            }
            #portable(#pass)
        }

        #[doc = #doc_portable]
        #[doc(hidden)]
        pub fn #portable(#args) {
            batch(q, out, #call);
        }

        #[doc = #doc_avx2]
        #[doc(hidden)]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        pub fn #avx2(#args) {
            batch(q, out, #call);
        }
    }
}

/// The support of the batch functions: `Lanes` and its arithmetic, `transpose`, the `batch`
/// driver and, for `std`, the detection of AVX2 and FMA (nothing unless the batch functions are
/// emitted). The kernel's `sin_cos_lanes` is the trigonometry's.
pub(super) fn support(opts: &RustOptions) -> TokenStream {
    if !opts.batch {
        return TokenStream::new();
    }
    let ty = opts.ty();
    let zero = opts.float(0.0);
    let mut out = quote! {
        /// `L` values, one a configuration of a group of a batch function (structure of arrays):
        /// its arithmetic is the scalar one lane by lane, in loops the compiler turns into
        /// vector instructions.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Lanes<const L: usize>(pub [#ty; L]);

        impl<const L: usize> Lanes<L> {
            /// The same value in every lane.
            #[inline(always)]
            pub fn splat(x: #ty) -> Self {
                Self([x; L])
            }
        }

        impl<const L: usize> core::ops::Index<usize> for Lanes<L> {
            type Output = #ty;

            #[inline(always)]
            fn index(&self, l: usize) -> &#ty {
                &self.0[l]
            }
        }

        impl<const L: usize> core::ops::Neg for Lanes<L> {
            type Output = Self;

            #[inline(always)]
            fn neg(mut self) -> Self {
                for l in 0..L {
                    self.0[l] = -self.0[l];
                }
                self
            }
        }
    };
    for (tr, method, assign) in [("Add", "add", "+="), ("Sub", "sub", "-="), ("Mul", "mul", "*="), ("Div", "div", "/=")]
    {
        let tr = format_ident!("{tr}");
        let method = format_ident!("{method}");
        let assign: TokenStream = assign.parse().expect("an operator");
        let op: TokenStream = assign.to_string()[..1].parse().expect("an operator");
        // `x op lanes`, in place in the lanes: `+` and `*` commute (exactly, in IEEE arithmetic).
        let scalar_first = if matches!(method.to_string().as_str(), "add" | "mul") {
            quote!(rhs.0[l] #assign self;)
        } else {
            quote!(rhs.0[l] = self #op rhs.0[l];)
        };
        out.extend(quote! {
            impl<const L: usize> core::ops::#tr for Lanes<L> {
                type Output = Self;

                #[inline(always)]
                fn #method(mut self, rhs: Self) -> Self {
                    for l in 0..L {
                        self.0[l] #assign rhs.0[l];
                    }
                    self
                }
            }

            impl<const L: usize> core::ops::#tr<#ty> for Lanes<L> {
                type Output = Self;

                #[inline(always)]
                fn #method(mut self, rhs: #ty) -> Self {
                    for l in 0..L {
                        self.0[l] #assign rhs;
                    }
                    self
                }
            }

            impl<const L: usize> core::ops::#tr<Lanes<L>> for #ty {
                type Output = Lanes<L>;

                #[inline(always)]
                fn #method(self, mut rhs: Lanes<L>) -> Lanes<L> {
                    for l in 0..L {
                        #scalar_first
                    }
                    rhs
                }
            }
        });
    }
    out.extend(quote! {
        /// A group of `L` configurations of `D` joints as `D` lanes (one a joint).
        #[inline(always)]
        pub fn transpose<const D: usize, const L: usize>(q: &[[#ty; D]; L]) -> [Lanes<L>; D] {
            let mut out = [Lanes([#zero; L]); D];
            for (l, q) in q.iter().enumerate() {
                for (o, x) in out.iter_mut().zip(q) {
                    o.0[l] = *x;
                }
            }
            out
        }

        /// Runs `f` on each group of `L` configurations of `q` and the group of `out` it fills.
        /// The last group, if shorter, is padded with copies of its last configuration, and only
        /// its own outputs are kept.
        ///
        /// # Panics
        /// If `q` and `out` differ in length.
        #[inline(always)]
        pub fn batch<I: Copy, O: Copy, const L: usize>(q: &[I], out: &mut [O], f: impl Fn(&[I; L], &mut [O; L])) {
            assert_eq!(q.len(), out.len(), "a batch function takes one output a configuration");
            let (groups, rest) = q.as_chunks::<L>();
            let (outs, rest_out) = out.as_chunks_mut::<L>();
            for (q, o) in groups.iter().zip(outs) {
                f(q, o);
            }
            if let (Some(&last), Some(&filler)) = (rest.last(), rest_out.first()) {
                let mut group = [last; L];
                group[..rest.len()].copy_from_slice(rest);
                let mut o = [filler; L];
                f(&group, &mut o);
                rest_out.copy_from_slice(&o[..rest.len()]);
            }
        }
    });
    if !opts.no_std {
        out.extend(quote! {
            /// Whether the CPU has AVX2 and FMA, detected on the first call and remembered.
            #[cfg(target_arch = "x86_64")]
            #[inline]
            pub fn avx2_fma() -> bool {
                use core::sync::atomic::{AtomicU8, Ordering};
                // 0: not detected yet; 1: no; 2: yes.
                static DETECTED: AtomicU8 = AtomicU8::new(0);
                match DETECTED.load(Ordering::Relaxed) {
                    0 => {
                        let yes = std::arch::is_x86_feature_detected!("avx2")
                            && std::arch::is_x86_feature_detected!("fma");
                        DETECTED.store(if yes { 2 } else { 1 }, Ordering::Relaxed);
                        yes
                    }
                    state => state == 2,
                }
            }
        });
    }
    out
}
