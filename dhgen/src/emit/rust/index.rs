//! The index of a directory of generated modules: their `pub mod`s and a table of entry points.

use super::items::{frame_fn_names, point_fn_names, with_params};
use super::{VERSION, space_items};
use crate::Settings;
use crate::model::Model;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// [`index`], declaring `support` too when the modules share it.
pub(super) fn index_table(models: &[&Model], settings: &Settings) -> String {
    let support = support_decl(settings);
    let (sorted, mods, files) = index_modules(models);
    let names: Vec<&str> = sorted.iter().map(|k| k.robot().name.as_str()).collect();
    let transforms: Vec<TokenStream> = sorted
        .iter()
        .zip(&mods)
        .map(|(k, m)| {
            let items = frame_fn_names(k.robot()).into_iter().map(|(a, b, f)| {
                let (a, b, f) = (a.name(), b.name(), with_params(&f));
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
                let (fr, f) = (fr.name(), with_params(&f));
                quote!((#pt, #fr, |q, p| Some(#m::#f(q.try_into().ok()?, &#m::Params::from_array(p.try_into().ok()?)))))
            });
            quote!(&[#(#items),*])
        })
        .collect();
    let frame_iks: Vec<TokenStream> = sorted
        .iter()
        .zip(&mods)
        .map(|(k, m)| {
            let items = super::ik::frame_ik_fns(k).into_iter().map(|(frame, f, _)| {
                let ik = ik_over_slices(m, &with_params(&f));
                quote!((#frame, #ik))
            });
            quote!(&[#(#items),*])
        })
        .collect();
    let iks: Vec<TokenStream> = mods.iter().map(|m| ik_over_slices(m, &format_ident!("ik_with"))).collect();
    let dynamics: Vec<TokenStream> = sorted
        .iter()
        .zip(&mods)
        .map(|(k, m)| {
            if k.dynamics().is_none() || !settings.dynamics() {
                return quote!(None);
            }
            let p = quote!(&#m::Params::from_array(p.try_into().ok()?));
            quote!(Some(Dynamics {
                inverse_dynamics: |q, qd, qdd, p| Some(#m::inverse_dynamics_with(q.try_into().ok()?, qd.try_into().ok()?, qdd.try_into().ok()?, #p).to_vec()),
                gravity: |q, p| Some(#m::gravity_with(q.try_into().ok()?, #p).to_vec()),
                coriolis: |q, qd, p| Some(#m::coriolis_with(q.try_into().ok()?, qd.try_into().ok()?, #p).to_vec()),
                mass_matrix: |q, p| Some(#m::mass_matrix_with(q.try_into().ok()?, #p).concat()),
                inverse_dynamics_derivatives: |q, qd, qdd, p| {
                    let (dq, dqd) = #m::inverse_dynamics_derivatives_with(q.try_into().ok()?, qd.try_into().ok()?, qdd.try_into().ok()?, #p);
                    Some([dq.concat(), dqd.concat()].concat())
                },
                coriolis_matrix: |q, qd, p| Some(#m::coriolis_matrix_with(q.try_into().ok()?, qd.try_into().ok()?, #p).concat()),
                forward_dynamics: |q, qd, tau, p| Some(#m::forward_dynamics_with(q.try_into().ok()?, qd.try_into().ok()?, tau.try_into().ok()?, #p).to_vec()),
                forward_dynamics_derivatives: |q, qd, tau, p| {
                    let [dq, dqd, minv] = #m::forward_dynamics_derivatives_with(q.try_into().ok()?, qd.try_into().ok()?, tau.try_into().ok()?, #p);
                    Some([dq.concat(), dqd.concat(), minv.concat()].concat())
                },
                regressor: |q, qd, qdd, p| Some(#m::regressor_with(q.try_into().ok()?, qd.try_into().ok()?, qdd.try_into().ok()?, #p).concat()),
                slotine_li_regressor: |q, qd, qdr, qddr, p| Some(#m::slotine_li_regressor_with(q.try_into().ok()?, qd.try_into().ok()?, qdr.try_into().ok()?, qddr.try_into().ok()?, #p).concat()),
                inverse_dynamics_standard: |q, qd, qdd, beta, p| Some(#m::inverse_dynamics_standard_with(q.try_into().ok()?, qd.try_into().ok()?, qdd.try_into().ok()?, beta.try_into().ok()?, #p).to_vec()),
                base_values: &#m::BASE_VALUES,
            }))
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
        /// A Jacobian over slices, row-major (6 rows, one column a joint); also `gravity_with`
        /// and `mass_matrix_with` (row-major), which take the same slices.
        pub type JacobianFn = fn(&[f64], &[f64]) -> Option<Vec<f64>>;
        /// A module's `ik_with` over slices (the target's 16 entries row-major, the seed, the
        /// parameter values): the solutions with their branches.
        pub type IkFn = fn(&[f64], &[f64], &[f64]) -> Option<Vec<(Vec<f64>, u8)>>;

        /// `inverse_dynamics_with` over slices `(q, qd, qdd, p)`; also `forward_dynamics_with`
        /// over `(q, qd, tau, p)`.
        pub type InverseDynamicsFn = fn(&[f64], &[f64], &[f64], &[f64]) -> Option<Vec<f64>>;
        /// `inverse_dynamics_standard_with` over slices `(q, qd, qdd, beta, p)`; also
        /// `slotine_li_regressor_with` over `(q, qd, qdr, qddr, p)`.
        pub type StandardFn = fn(&[f64], &[f64], &[f64], &[f64], &[f64]) -> Option<Vec<f64>>;
        /// `coriolis_with` over slices `(q, qd, p)`.
        pub type CoriolisFn = fn(&[f64], &[f64], &[f64]) -> Option<Vec<f64>>;

        /// A module's dynamic model over slices, each taking the parameter values last; `None`
        /// when a slice has the wrong length.
        #[derive(Clone, Copy, Debug)]
        pub struct Dynamics {
            /// `inverse_dynamics_with(q, qd, qdd, p)`.
            pub inverse_dynamics: InverseDynamicsFn,
            /// `gravity_with(q, p)`.
            pub gravity: JacobianFn,
            /// `coriolis_with(q, qd, p)`.
            pub coriolis: CoriolisFn,
            /// `mass_matrix_with(q, p)`, row-major.
            pub mass_matrix: JacobianFn,
            /// `inverse_dynamics_derivatives_with(q, qd, qdd, p)`: `∂τ/∂q` then `∂τ/∂q̇`, each
            /// row-major.
            pub inverse_dynamics_derivatives: InverseDynamicsFn,
            /// `coriolis_matrix_with(q, qd, p)`, row-major.
            pub coriolis_matrix: CoriolisFn,
            /// `forward_dynamics_with(q, qd, tau, p)`.
            pub forward_dynamics: InverseDynamicsFn,
            /// `forward_dynamics_derivatives_with(q, qd, tau, p)`: `∂q̈/∂q`, `∂q̈/∂q̇` then
            /// `∂q̈/∂τ = M⁻¹`, each row-major.
            pub forward_dynamics_derivatives: InverseDynamicsFn,
            /// `regressor_with(q, qd, qdd, p)`, row-major (a row a joint, a column a base parameter).
            pub regressor: InverseDynamicsFn,
            /// `slotine_li_regressor_with(q, qd, qdr, qddr, p)`, row-major.
            pub slotine_li_regressor: StandardFn,
            /// `inverse_dynamics_standard_with(q, qd, qdd, beta, p)`.
            pub inverse_dynamics_standard: StandardFn,
            /// `BASE_VALUES`.
            pub base_values: &'static [f64],
        }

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
            /// `IK_METHOD`: `"analytic"`, `"elimination"` or `"numeric"`.
            pub ik_method: &'static str,
            /// Each fixed frame's `ik_<frame>_with`, its pose in frame 0: `(frame, ik)`.
            pub frame_iks: &'static [(&'static str, IkFn)],
            /// The dynamic model, for a robot with inertial data.
            pub dynamics: Option<Dynamics>,
        }

        /// Every generated module, by name.
        pub static ROBOTS: &[Robot] = &[
            #(Robot {
                name: #names,
                dof: #mods::DOF,
                params: &#mods::Params::NAMES,
                defaults: || #mods::Params::DEFAULT.to_array().to_vec(),
                fk: |q, p| Some(#mods::fk_with(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?))),
                fk_all: |q, p| Some(#mods::fk_all_with(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?)).to_vec()),
                transforms: #transforms,
                points: #points,
                jacobian: |q, p| Some(#mods::jacobian_with(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?)).concat()),
                jacobian_end: |q, p| Some(#mods::jacobian_end_with(q.try_into().ok()?, &#mods::Params::from_array(p.try_into().ok()?)).concat()),
                ik: #iks,
                ik_method: #mods::IK_METHOD,
                frame_iks: #frame_iks,
                dynamics: #dynamics,
            },)*
        ];
    };
    index_file(tokens)
}

/// An `IkFn` of module `m`: its inverse kinematics `f` (`ik_with`, `ik_camera_with`) over slices.
fn ik_over_slices(m: &Ident, f: &Ident) -> TokenStream {
    quote!(|t, q0, p| {
        let t: [f64; 16] = t.try_into().ok()?;
        let t = [[t[0], t[1], t[2], t[3]], [t[4], t[5], t[6], t[7]], [t[8], t[9], t[10], t[11]], [t[12], t[13], t[14], t[15]]];
        let s = #m::#f(&t, q0.try_into().ok()?, &#m::Params::from_array(p.try_into().ok()?));
        Some(s.iter().map(|(q, b)| (q.to_vec(), b)).collect())
    })
}

/// `mod support` in an index, when the modules share their helpers.
pub(super) fn support_decl(settings: &Settings) -> TokenStream {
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
pub(super) fn index_modules<'a>(models: &'a [&'a Model]) -> (Vec<&'a Model>, Vec<Ident>, Vec<String>) {
    let mut sorted: Vec<&Model> = models.to_vec();
    sorted.sort_by(|a, b| a.robot().name.cmp(&b.robot().name));
    let mods: Vec<Ident> = sorted.iter().map(|k| format_ident!("{}", k.robot().name)).collect();
    let files: Vec<String> = sorted.iter().map(|k| format!("{}.rs", k.robot().name)).collect();
    (sorted, mods, files)
}

/// An index's items, formatted, with its `@generated` header.
pub(super) fn index_file(tokens: TokenStream) -> String {
    let file: syn::File = syn::parse2(tokens).expect("generated tokens parse as a file");
    format!(
        "// @generated by dhgen {VERSION}: do not edit; run `dhgen generate`.\n// The index of the generated modules, beside them in one directory.\n\n{}",
        space_items(&prettyplease::unparse(&file))
    )
}
