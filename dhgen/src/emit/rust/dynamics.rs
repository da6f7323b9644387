//! The dynamic model's functions: `inverse_dynamics`, `gravity`, `coriolis`, `mass_matrix`
//! (and their `_with` forms, with the parameters), from the model's Newton–Euler expressions.

use super::RustOptions;
use super::items::{at_defaults, destructure, with_params};
use super::lower::body_entries_vars;
use crate::dynamics::DynamicModel;
use crate::kinematics::Kinematics;
use crate::sym::{Poly, Var};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// What a function of the dynamic model reads and returns.
struct Function<'a> {
    name: &'static str,
    doc: String,
    /// Whether it takes `qd`, then `qdd`.
    rates: (bool, bool),
    /// A vector (one a joint), or the rows of a matrix.
    entries: Vec<&'a Poly>,
    /// The columns of a matrix (`None`: a vector).
    columns: Option<TokenStream>,
    /// Whether it takes the standard parameters `beta`.
    beta: bool,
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
            columns: None,
            beta: false,
        },
        Function {
            name: "gravity",
            doc: " The gravity torques `g(q)`: what holds the arm at rest at `q`.".into(),
            rates: (false, false),
            entries: dm.gravity.iter().collect(),
            columns: None,
            beta: false,
        },
        Function {
            name: "coriolis",
            doc: " The Coriolis and centrifugal torques, with the friction: `c(q, q̇) = τ(q, q̇, 0) − g(q)`.".into(),
            rates: (true, false),
            entries: dm.coriolis.iter().collect(),
            columns: None,
            beta: false,
        },
        Function {
            name: "mass_matrix",
            doc: " The mass matrix `M(q)` (symmetric, positive definite; the rotors' inertia on the \
                  diagonal), row-major."
                .into(),
            rates: (false, false),
            entries: dm.mass.iter().flatten().collect(),
            columns: Some(quote!(DOF)),
            beta: false,
        },
        Function {
            name: "inverse_dynamics_standard",
            doc: " The inverse dynamics with the standard inertial parameters `beta` \
                  ([`STANDARD_PARAMETERS`], thirteen a link) in place of the robot file's inertial data."
                .into(),
            rates: (true, true),
            entries: dm.tau_standard.iter().collect(),
            columns: None,
            beta: true,
        },
        Function {
            name: "regressor",
            doc: " The regressor of the base parameters: `τ = Y(q, q̇, q̈) β`, with `β` the \
                  [`BASE_PARAMETERS`] (at the robot file's inertial data, [`BASE_VALUES`]), one row a joint."
                .into(),
            rates: (true, true),
            entries: dm.regressor.iter().flat_map(|row| dm.base.columns.iter().map(|&k| &row[k])).collect(),
            columns: Some(quote!(BASE)),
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
    let (value, ret) = match &f.columns {
        Some(cols) => {
            let width = entries.len() / dof;
            let rows = entries.chunks(width.max(1)).map(|r| quote!([#(#r),*]));
            (quote!([#(#rows),*]), quote!([[#ty; #cols]; DOF]))
        }
        None => (quote!([#(#entries),*]), quote!([#ty; DOF])),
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
    let name = format_ident!("{}", f.name);
    let doc = &f.doc;
    let lint = quote!(#[allow(clippy::approx_constant, clippy::too_many_lines)]);
    if opts.fold_params {
        return quote! {
            #[doc = #doc]
            #lint
            pub fn #name(#(#args),*) -> #ret {
                #(#lets)*
                #stmts
                #value
            }
        };
    }
    let with = with_params(&name);
    let p = if vars.iter().any(|v| matches!(v, Var::Param(_))) { format_ident!("p") } else { format_ident!("_p") };
    let defaults = at_defaults(&name, &[&format!("{doc} At the default parameters.")], &args, &names, &ret);
    let doc_with = format!("{doc} With the given parameters.");
    quote! {
        #defaults

        #[doc = #doc_with]
        #lint
        pub fn #with(#(#args,)* #p: &Params) -> #ret {
            #(#lets)*
            #stmts
            #value
        }
    }
}
