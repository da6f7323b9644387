//! The generated inverse kinematics: the derivation's steps as straight-line code, one nested
//! loop a branching step (but a [`crate::ik::Mirror`]'s, whose second branch is written from the
//! first), every candidate checked against `fk` (and polished by Levenberg-Marquardt when
//! rounding left it short), into a fixed-capacity array.

use super::dag::Dag;
use super::items::at_defaults;
use super::lower::{Body, angle_tokens, angles_of, bind_angle};
use super::{RustOptions, Scalar, Spelling, trig};
use crate::emit::names;
use crate::ik::{Analytic, FrameIk, Ik, JointValue, Method, Solve};
use crate::kinematics::Kinematics;
use crate::model::Model;
use crate::robot::JointKind;
use crate::sym::{Atom, AtomId, Family, Poly, Var, num};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// What the generation of the steps has used so far.
struct Scope {
    /// The trigonometric atoms already bound, and their names.
    trig: BTreeMap<AtomId, Ident>,
    /// Pose entries read.
    pose: BTreeSet<usize>,
    /// Joints of `q0` read.
    q0: BTreeSet<usize>,
    /// Temporaries so far (names stay unique across steps).
    temps: usize,
    /// Generic trigonometric names so far.
    generic: usize,
    /// The root-finding helpers called.
    used: BTreeSet<&'static str>,
    /// The trigonometric atoms read by some expression.
    read: BTreeSet<AtomId>,
    /// The steps (numbered from 1) that flag a root taken at a singularity.
    singular: Vec<usize>,
    /// The names of the seed's joints and of the unknowns.
    spelling: Spelling,
    /// The function each candidate goes to (`ik_accept`, or a frame's `ik_accept_camera`).
    accept: Ident,
    /// Inside the first root of a [`crate::ik::Mirror`]'s step: the branch bit of its second root,
    /// whose candidate each leaf accepts too, from the images.
    mirror: Option<u32>,
    /// The names of the sine and cosine of each revolute unknown solved so far, which its step
    /// binds (the solvers return them with the root).
    roots: BTreeMap<usize, (Ident, Ident)>,
    /// The unknowns whose sine and cosine the sine or cosine of a sum read.
    roots_read: BTreeSet<usize>,
}

impl Scope {
    fn new(spelling: Spelling, accept: Ident) -> Scope {
        Scope {
            trig: BTreeMap::new(),
            pose: BTreeSet::new(),
            q0: BTreeSet::new(),
            temps: 0,
            generic: 0,
            used: BTreeSet::new(),
            read: BTreeSet::new(),
            singular: Vec::new(),
            spelling,
            accept,
            mirror: None,
            roots: BTreeMap::new(),
            roots_read: BTreeSet::new(),
        }
    }
}

/// The items of `ik`, and the robot-independent helpers it calls (for the module's `support`).
/// `branch_label` and its `Display` type: a branch in words, as `dhgen ik` labels it, from the
/// same parts ([`Ik::branch_unknowns`], [`Ik::unbranched_label`]); no allocation.
fn branch_label_tokens(unknowns: &[String], unbranched: &str) -> TokenStream {
    let body = if unknowns.is_empty() {
        quote!(f.write_str(#unbranched))
    } else {
        quote! {
            for (b, unknown) in IK_BRANCHES.iter().enumerate() {
                if b > 0 {
                    f.write_str(" ")?;
                }
                f.write_str(unknown)?;
                f.write_str(if self.0 >> b & 1 == 0 { "+" } else { "-" })?;
            }
            Ok(())
        }
    };
    let doc = if unknowns.is_empty() {
        format!(" A branch of [`ik`] in words, as `dhgen ik` labels it: `{unbranched}` (there is no choice of root).")
    } else {
        let example: Vec<String> =
            unknowns.iter().enumerate().map(|(b, u)| format!("{u}{}", if b % 2 == 0 { '+' } else { '-' })).collect();
        format!(
            " A branch of [`ik`] in words, as `dhgen ik` labels it: the root taken for each of [`IK_BRANCHES`] (`{}` is branch `0b{}`).",
            example.join(" "),
            (0..unknowns.len()).rev().map(|b| if b % 2 == 0 { '0' } else { '1' }).collect::<String>()
        )
    };
    quote! {
        #[doc = #doc]
        ///
        /// It writes into any formatter without allocating: `write!(out, "{}", branch_label(b))`.
        pub fn branch_label(branch: u8) -> BranchLabel {
            BranchLabel(branch)
        }

        /// A branch of [`ik`], displayed as [`branch_label`] says.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct BranchLabel(pub u8);

        impl core::fmt::Display for BranchLabel {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                #body
            }
        }
    }
}

pub(super) fn ik_tokens(model: &Model, opts: &RustOptions) -> (TokenStream, TokenStream) {
    let (kin, ik, arm_scale) = (model.kinematics(), model.ik(), model.arm_scale());
    let ty = opts.ty();
    let robot = &kin.robot;
    let mut used = BTreeSet::new();
    // An arm with fewer than six joints moving the frame: the position reached, the rotation as
    // near as the joints allow (the runtime's `ik_closest`), as `dhgen ik` solves it.
    let closest = ik.link < 6 && matches!(&ik.method, Method::Analytic(a) if a.free.is_empty());
    let pass_p = if opts.fold_params { quote!() } else { quote!(, p) };
    let pdecl_p = if opts.fold_params { quote!() } else { quote!(, p: &Params) };
    let mut branches_fn = quote!();
    let (method, max, branch_names, body) = match &ik.method {
        Method::Analytic(a) if closest => {
            used.insert("closest");
            used.insert("restarts");
            let inner = analytic_body(kin, a, opts, &mut used, &format_ident!("ik_accept"), true);
            let fk_seed = if opts.fold_params { quote!(fk(&seed)) } else { quote!(fk_with(&seed, p)) };
            let restarts = proc_macro2::Literal::usize_unsuffixed(crate::ik::RESTARTS);
            let iterations = proc_macro2::Literal::usize_unsuffixed(crate::ik::CLOSEST_ITERATIONS);
            branches_fn = quote! {
                /// Every branch of the closed form at the pose `target`, each candidate accepted
                /// ([`ik_accept`]) against `goal`, into `acc`.
                fn ik_branches(acc: &mut IkSolutions, target: &[[#ty; 4]; 4], goal: &[[#ty; 4]; 4], q0: &[#ty; DOF] #pdecl_p) {
                    #inner
                }
            };
            let body = quote! {
                let mut out = IkSolutions::EMPTY;
                ik_branches(&mut out, target, target, q0 #pass_p);
                if out.len == 0 || out.residual.0 > IK_TOLERANCE * IK_SCALE || out.residual.1 > IK_TOLERANCE {
                    // The pose is not reached: every branch at the pose of the first solution
                    // (else of the search's from q0 and the restarts' seeds), which has the
                    // position, each taken to the nearest rotation.
                    let mut seed = if out.len > 0 { Some(out.q[0]) } else { None };
                    if seed.is_none() {
                        let mut s = *q0;
                        let budget = (#restarts, #iterations, #iterations, 1);
                        ik_search(q0, (&LIMITS, &IK_REVOLUTE, IK_SCALE), budget, &mut s, |s, iterations| {
                            let s: &[#ty; DOF] = s.try_into().expect("DOF joints");
                            seed = ik_closest_refine(target, s #pass_p, iterations);
                            usize::from(seed.is_some())
                        });
                    }
                    if let Some(seed) = seed {
                        let reached = #fk_seed;
                        ik_branches(&mut out, &reached, target, q0 #pass_p);
                        ik_accept(&mut out, seed, 0, true, target #pass_p);
                    }
                }
                out
            };
            ("analytic", a.max_solutions(), ik.branch_unknowns(robot), body)
        }
        Method::Analytic(a) => {
            let body = analytic_body(kin, a, opts, &mut used, &format_ident!("ik_accept"), false);
            ("analytic", a.max_solutions(), ik.branch_unknowns(robot), body)
        }
        Method::Numeric(_) => {
            let pass = if opts.fold_params { quote!() } else { quote!(, p) };
            let restarts = proc_macro2::Literal::usize_unsuffixed(crate::ik::RESTARTS);
            let iterations = proc_macro2::Literal::usize_unsuffixed(crate::ik::RESTART_ITERATIONS);
            // A 7R arm's elimination with a joint given has no numeric fallback (it would move it).
            if ik.elimination.as_ref().is_none_or(|e| e.free.is_empty()) {
                used.insert("restarts");
            }
            let search = quote! {
                // q0 first, then the restarts' seeds (a Halton sequence over the limits), a pass
                // of IK_PASS at a time: each distinct solution, until a pass found one or there
                // is no room for more.
                let mut seed = *q0;
                let budget = (#restarts, 200, #iterations, IK_MAX);
                ik_search(q0, (&LIMITS, &IK_REVOLUTE, IK_SCALE), budget, &mut seed, |s, iterations| {
                    let s: &[#ty; DOF] = s.try_into().expect("DOF joints");
                    if let Some(q) = ik_refine(target, s #pass, iterations) {
                        ik_accept(&mut out, q, 0, true, target #pass);
                    }
                    out.len
                });
            };
            let (label, search) = match &ik.elimination {
                Some(e) => {
                    used.insert("general6r");
                    ("elimination", elimination_body(kin, ik, e, opts, &search))
                }
                None => ("numeric", search),
            };
            let body = quote! {
                let mut out = IkSolutions::EMPTY;
                #search
                ik_nearest_first(&mut out, q0);
                out
            };
            (label, crate::ik::NUMERIC_MAX, Vec::new(), body)
        }
    };
    // A rotation off orthonormal by rounding is projected onto the nearest rotation, as
    // `dhgen ik` projects it; one further off is no pose.
    let body = quote! {
        let mut projected = *target;
        if ik_orthonormalize(&mut projected, IK_ORTHONORMAL) > IK_ORTHONORMAL {
            return IkSolutions::EMPTY;
        }
        let target = &projected;
        #body
    };
    // A revolute joint whose limits span more than a turn gives a solution a turn inside them.
    let turns: Vec<usize> = robot
        .joints
        .iter()
        .map(|j| match (j.kind, j.limits) {
            (JointKind::Revolute, Some([lo, hi])) => ((hi - lo) / std::f64::consts::TAU).floor() as usize + 1,
            _ => 1,
        })
        .collect();
    let copies: usize = turns.iter().product();
    // The fixed frames' `ik_<frame>` (with the frame functions they check against).
    let frames = if opts.frames { frame_ik_fns(model) } else { Vec::new() };
    let max = frames.iter().filter_map(|(_, _, f)| f.own_closed_form()).fold(max, |m, a| m.max(a.max_solutions()));
    let frame_entries = frame_entries(model, &frames, opts, &mut used);
    let (task_entries, task_max) = super::tasks::task_entries(model, opts, &mut used);
    let max = max.max(task_max);
    let doc_max = if frames.is_empty() {
        " The most solutions [`ik`] returns."
    } else {
        " The most solutions [`ik`] (or a frame's `ik_<frame>`) returns."
    };
    let max_lit = proc_macro2::Literal::usize_unsuffixed(max.max(1) * copies);
    let n_branch = proc_macro2::Literal::usize_unsuffixed(branch_names.len());
    let branch_label = branch_label_tokens(&branch_names, ik.unbranched_label());
    let why = match &ik.method {
        Method::Analytic(_) => format!(
            " `\"analytic\"`: every branch in closed form (Paul's method), for the frame `fk` returns; at most {max} solutions."
        ),
        Method::Numeric(why) if ik.elimination.is_some() => format!(
            " `\"elimination\"`: every real solution (up to {}) by Raghavan and Roth's elimination (the eigenvalues of a 24 × 24 companion matrix), each checked against `fk` and polished by Levenberg-Marquardt where rounding left it short, nearest to `q0` first; where the elimination degenerates, the numeric solver from {} seeds (no closed form: {why}).",
            crate::ik::NUMERIC_MAX,
            crate::ik::RESTARTS
        ),
        Method::Numeric(why) => format!(
            " `\"numeric\"`: Levenberg-Marquardt on `fk` and `jacobian_end` from `q0`, then from up to {} seeds spread over the joint limits, {} a pass (`q0`'s included): every distinct solution found (up to {}) by the end of the first pass that found one, nearest to `q0` first (no closed form: {why}).",
            crate::ik::RESTARTS,
            crate::ik::runtime::IK_PASS,
            crate::ik::NUMERIC_MAX
        ),
    };
    let (tol, conv) = match opts.scalar {
        Scalar::F64 => (opts.float(crate::ik::TOLERANCE), opts.float(1e-12)),
        Scalar::F32 => (opts.float(1e-4), opts.float(2e-5)),
    };
    let scale = opts.float(arm_scale);
    let ortho = opts.float(crate::ik::ORTHONORMAL);
    let polish = if closest {
        quote!(ik_closest_refine(target, &q #pass_p, 30))
    } else {
        quote!(ik_refine(target, &q #pass_p, 30))
    };
    let (pdecl, fk_call, jac_call) = if opts.fold_params {
        (quote!(), quote!(fk(&q)), quote!(jacobian_end(&q)))
    } else {
        (quote!(, p: &Params), quote!(fk_with(&q, p)), quote!(jacobian_end_with(&q, p)))
    };
    let closest_refine = if closest {
        quote! {
            /// The runtime's `ik_closest` from `q0` (as `dhgen ik` runs it): the position of
            /// `target` reached, its rotation as nearly as the joints allow.
            #[inline(never)]
            fn ik_closest_refine(target: &[[#ty; 4]; 4], q0: &[#ty; DOF] #pdecl_p, iterations: usize) -> Option<[#ty; DOF]> {
                let mut found = *q0;
                let mut work = [0.0; ik_closest_work(DOF)];
                let fk = |q: &[#ty]| {
                    let q: [#ty; DOF] = q.try_into().expect("DOF joints");
                    #fk_call
                };
                let jacobian = |q: &[#ty], out: &mut [#ty]| {
                    let q: [#ty; DOF] = q.try_into().expect("DOF joints");
                    for (row, j) in out.chunks_exact_mut(DOF).zip(#jac_call) {
                        row.copy_from_slice(&j);
                    }
                };
                ik_closest(target, &mut found, fk, jacobian, (IK_SCALE, IK_CONVERGED, iterations), &mut work).then_some(found)
            }
        }
    } else {
        quote!()
    };

    let revolute: Vec<bool> = robot.revolute_mask();
    // With copies, every turn inside the limits, one after the other.
    let turns = if copies == 1 {
        quote!()
    } else {
        used.insert("turns");
        quote! {
            while ik_next_turn(&mut q, &IK_BOUNDS, &IK_REVOLUTE) {
                if out.len < IK_MAX {
                    out.q[out.len] = q;
                    out.branch[out.len] = branch;
                    out.len += 1;
                }
            }
        }
    };
    // The numeric solver's solutions and the free joints' search's, nearest to q0 first.
    let nearest =
        if matches!(ik.method, Method::Numeric(_)) || !ik.free_joints().is_empty() || !model.task_iks().is_empty() {
            quote! {
                /// Sorts the solutions by their squared distance to `q0` in joint space, nearest first
                /// (an insertion sort, stable, as `dhgen ik` sorts them: a few solutions, no
                /// allocation).
                fn ik_nearest_first(out: &mut IkSolutions, q0: &[#ty; DOF]) {
                    let d = |q: &[#ty; DOF]| q.iter().zip(q0).map(|(a, b)| (a - b) * (a - b)).sum::<#ty>();
                    for i in 1..out.len {
                        let mut j = i;
                        while j > 0 && d(&out.q[j]) < d(&out.q[j - 1]) {
                            out.q.swap(j, j - 1);
                            out.branch.swap(j, j - 1);
                            j -= 1;
                        }
                    }
                }
            }
        } else {
            quote!()
        };
    let doc_frame = format!(
        " Inverse kinematics of the frame [`fk`] returns: every joint vector whose `fk` is `target`, within {:e} (rotation entries; position relative to the arm's size, {arm_scale}: 1 plus the sum of the table's |a| and |d| and of the fixed offsets, at the default parameters).",
        crate::ik::TOLERANCE
    );
    let free: &[usize] = ik.free_joints();
    let entry = if !free.is_empty() {
        used.insert("free");
        free_entries(robot, free, opts, &doc_frame, &body)
    } else if opts.fold_params {
        quote! {
            #[doc = #doc_frame]
            ///
            /// `q0` gives the joints the pose leaves free (at a singularity) and seeds the
            /// numeric solver. No allocation.
            pub fn ik(target: &[[#ty; 4]; 4], q0: &[#ty; DOF]) -> IkSolutions {
                #body
            }
        }
    } else {
        let doc = [
            doc_frame.as_str(),
            "",
            " `q0` gives the joints the pose leaves free (at a singularity) and seeds the",
            " numeric solver. No allocation. At the default parameters; see [`ik_with`].",
        ];
        let (args, names) = ik_signature(opts, false);
        let defaults = at_defaults(&format_ident!("ik"), &doc, &args, &names, &quote!(IkSolutions));
        quote! {
            #defaults

            /// [`ik`] with the given parameters.
            pub fn ik_with(target: &[[#ty; 4]; 4], q0: &[#ty; DOF], p: &Params) -> IkSolutions {
                #body
            }
        }
    };
    let support = helpers(opts, &used);
    let numeric_entry = if opts.fold_params {
        quote! {
            /// Numeric inverse kinematics from the seed `q0` (Levenberg-Marquardt on [`fk`] and
            /// [`jacobian_end`]): `Some(q)` once the pose error is below the convergence
            /// threshold, else `None`.
            pub fn ik_numeric(target: &[[#ty; 4]; 4], q0: &[#ty; DOF]) -> Option<[#ty; DOF]> {
                ik_refine(target, q0, 200)
            }
        }
    } else {
        quote! {
            /// Numeric inverse kinematics from the seed `q0` (Levenberg-Marquardt on [`fk_with`]
            /// and [`jacobian_end`]): `Some(q)` once the pose error is below the convergence
            /// threshold, else `None`.
            pub fn ik_numeric(target: &[[#ty; 4]; 4], q0: &[#ty; DOF]) -> Option<[#ty; DOF]> {
                ik_refine(target, q0, &Params::DEFAULT, 200)
            }

            /// [`ik_numeric`] with the given parameters.
            pub fn ik_numeric_with(target: &[[#ty; 4]; 4], q0: &[#ty; DOF], p: &Params) -> Option<[#ty; DOF]> {
                ik_refine(target, q0, p, 200)
            }
        }
    };
    let items = quote! {
        #[doc = #why]
        pub const IK_METHOD: &str = #method;
        #[doc = #doc_max]
        pub const IK_MAX: usize = #max_lit;
        /// The unknowns whose root is chosen: bit `b` of a solution's branch is the root taken for
        /// `IK_BRANCHES[b]` (0: `+√`, 1: `-√`).
        pub const IK_BRANCHES: [&str; #n_branch] = [#(#branch_names),*];
        #branch_label
        /// How closely a solution reproduces the pose.
        pub const IK_TOLERANCE: #ty = #tol;
        /// A target whose rotation is off orthonormal by at most this is projected onto the
        /// nearest rotation; one further off is no pose (no solution).
        const IK_ORTHONORMAL: #ty = #ortho;
        const IK_CONVERGED: #ty = #conv;
        const IK_SCALE: #ty = #scale;
        /// The limits as `ik_keep` tests them (the runtime's `ik_bounds`: widened by a slack
        /// relative to their size), computed by the compiler.
        const IK_BOUNDS: [(#ty, #ty); DOF] = ik_bounds(LIMITS);
        const IK_REVOLUTE: [bool; DOF] = [#(#revolute),*];

        /// The solutions of [`ik`]: a fixed-capacity array and a count.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct IkSolutions {
            /// The joint vectors; the first `len` are solutions.
            q: [[#ty; DOF]; IK_MAX],
            /// The branch of each (see [`IK_BRANCHES`]).
            branch: [u8; IK_MAX],
            /// How many there are.
            len: usize,
            /// The largest distance of a solution's frame origin from the target's, and the
            /// largest angle between their rotations.
            residual: (#ty, #ty),
        }

        impl IkSolutions {
            /// No solution.
            pub const EMPTY: Self =
                Self { q: [[0.0; DOF]; IK_MAX], branch: [0; IK_MAX], len: 0, residual: (0.0, 0.0) };

            /// How far the solutions' poses are from the target: `(position, orientation)`, the
            /// largest distance between the frames' origins (in the robot's length unit) and the
            /// largest angle between their rotations (radians), over the solutions checked
            /// against `fk` (a candidate the closed form gives unchecked reproduces the pose to
            /// rounding). Rounding size for a reachable pose; an arm with fewer than six joints
            /// given a rotation it cannot take reaches the position and the nearest rotation it
            /// can.
            pub fn residual(&self) -> (#ty, #ty) {
                self.residual
            }

            /// The number of solutions.
            pub fn len(&self) -> usize {
                self.len
            }

            /// Whether there is none (the pose is out of reach).
            pub fn is_empty(&self) -> bool {
                self.len == 0
            }

            /// The solutions with their branches.
            pub fn iter(&self) -> impl Iterator<Item = (&[#ty; DOF], u8)> + '_ {
                self.q[..self.len].iter().zip(self.branch[..self.len].iter().copied())
            }

            /// The joint vectors, one a solution.
            pub fn solutions(&self) -> &[[#ty; DOF]] {
                &self.q[..self.len]
            }

            /// The branch of each solution (bit `b`: the root taken for `IK_BRANCHES[b]`).
            pub fn branches(&self) -> &[u8] {
                &self.branch[..self.len]
            }

            /// Solution `i` with its branch.
            pub fn get(&self, i: usize) -> Option<(&[#ty; DOF], u8)> {
                (i < self.len).then(|| (&self.q[i], self.branch[i]))
            }
        }

        #entry
        #frame_entries
        #task_entries
        #numeric_entry

        /// [`ik_keep`]s `q` if it reproduces `target` (when `check`ed; after polishing, if
        /// rounding left it short). Inlined at its few call sites (a closed form's leaves), where
        /// `q` stays in registers: passed through memory, its reload waited on the stores.
        #[inline(always)]
        fn ik_accept(out: &mut IkSolutions, q: [#ty; DOF], branch: u8, check: bool, target: &[[#ty; 4]; 4] #pdecl) {
            let mut q = q;
            let mut residual = (0.0, 0.0);
            if check {
                let m = #fk_call;
                if ik_pose_error(&m, target, IK_SCALE) > IK_TOLERANCE {
                    match #polish {
                        Some(r) => q = r,
                        None => return,
                    }
                    residual = ik_residual(&#fk_call, target);
                } else {
                    residual = ik_residual(&m, target);
                }
            }
            ik_keep(out, q, branch, residual);
        }

        /// Adds the solution `q` if it is new (revolute joints modulo whole turns) and fits the
        /// joint limits by whole turns of its revolute joints, at every turn that fits (the
        /// runtime's `ik_same`, `ik_into_limits` and `ik_next_turn`, as `dhgen ik` runs them).
        fn ik_keep(out: &mut IkSolutions, q: [#ty; DOF], branch: u8, residual: (#ty, #ty)) {
            let mut q = q;
            if !ik_into_limits(&mut q, &IK_BOUNDS, &IK_REVOLUTE)
                || out.q[..out.len].iter().any(|s| ik_same(s, &q, &IK_REVOLUTE, IK_SCALE))
            {
                return;
            }
            out.residual = (out.residual.0.max(residual.0), out.residual.1.max(residual.1));
            if out.len < IK_MAX {
                out.q[out.len] = q;
                out.branch[out.len] = branch;
                out.len += 1;
            }
            #turns
        }

        #nearest
        #branches_fn
        #closest_refine

        /// Levenberg-Marquardt from `q0` on the end-frame Jacobian (the runtime's
        /// `ik_levenberg_marquardt`, as `dhgen ik` runs it). Kept out of line: it is the rare
        /// path of `ik`, whose closed form it would otherwise swell.
        #[inline(never)]
        fn ik_refine(target: &[[#ty; 4]; 4], q0: &[#ty; DOF] #pdecl, iterations: usize) -> Option<[#ty; DOF]> {
            let mut found = *q0;
            let mut work = [0.0; ik_work(DOF)];
            let fk = |q: &[#ty]| {
                let q: [#ty; DOF] = q.try_into().expect("DOF joints");
                #fk_call
            };
            let jacobian = |q: &[#ty], out: &mut [#ty]| {
                let q: [#ty; DOF] = q.try_into().expect("DOF joints");
                for (row, j) in out.chunks_exact_mut(DOF).zip(#jac_call) {
                    row.copy_from_slice(&j);
                }
            };
            let settings = (IK_SCALE, IK_CONVERGED, iterations);
            let converged = ik_levenberg_marquardt(target, &mut found, fk, jacobian, &LIMITS, settings, &mut work);
            converged.then_some(found)
        }
    };
    (items, support)
}

/// The general 6R arm's candidates ([`crate::ik::Elimination`]): the pose of link frame 6 and
/// the factors `B0 ... B6` (constants, or in terms of the parameters), the runtime's
/// `ik_general_6r`, each candidate accepted as `dhgen ik` does; `search` (the numeric solver)
/// where the elimination degenerates.
fn elimination_body(
    kin: &Kinematics,
    ik: &Ik,
    e: &crate::ik::Elimination,
    opts: &RustOptions,
    search: &TokenStream,
) -> TokenStream {
    let pass = if opts.fold_params { quote!() } else { quote!(, p) };
    let polys: Vec<&Poly> = ik.target.entries().chain(e.factors.iter().flat_map(|f| f.entries())).collect();
    let spelling = Spelling { seeds: true, free: e.free.clone(), ..Spelling::default() };
    let mut scope = Scope::new(spelling, format_ident!("ik_accept"));
    // A 7R arm's free joint (given, `free`): its sine and cosine, bound once, in the factors.
    let mut free_trig = Vec::new();
    for &i in &e.free {
        let angle = crate::sym::Angle::joint(i);
        let ids = (kin.ctx.lookup(&Atom::Cos(angle.clone())), kin.ctx.lookup(&Atom::Sin(angle.clone())));
        let (s, c) = trig_names(&format!("q{}", i + 1));
        free_trig.push(bind_angle(kin, opts, &scope.spelling, &angle, ids, (c, s), &mut scope.trig));
    }
    let (stmts, exprs) = expressions(kin, opts, &polys, &mut scope);
    let free_trig = trig::bind(opts, &free_trig);
    let free_names: Vec<Ident> = e.free.iter().map(|&i| scope.spelling.joint(i)).collect();
    let destructure_free = if e.free.is_empty() { quote!() } else { quote!(let [#(#free_names),*] = *free;) };
    let exprs: Vec<TokenStream> = exprs.iter().map(strip_parens).collect();
    let mut poses = exprs.chunks_exact(12).map(pose_tokens);
    let link = poses.next().expect("the link frame's pose");
    let factors: Vec<TokenStream> = poses.collect();
    let destructure = destructure_pose(&scope.pose);
    let order = proc_macro2::Literal::usize_unsuffixed(e.order);
    // An `f32` module's elimination runs in `f64` (`helpers`): its candidates are narrowed.
    let (solve, copy) = if !e.free.is_empty() {
        // The six joints solved and the free ones given.
        let narrow = if opts.scalar == Scalar::F32 { quote!(as f32) } else { quote!() };
        let sets = e.joints.iter().enumerate().map(|(k, &j)| {
            let (j, k) = (proc_macro2::Literal::usize_unsuffixed(j), proc_macro2::Literal::usize_unsuffixed(k));
            quote!(q[#j] = c[#k] #narrow;)
        });
        let given = e.free.iter().zip(&free_names).map(|(&j, n)| {
            let j = proc_macro2::Literal::usize_unsuffixed(j);
            quote!(q[#j] = #n;)
        });
        let solve = if opts.scalar == Scalar::F32 { quote!(ik_general_6r_wide) } else { quote!(ik_general_6r) };
        (solve, quote!(#(#sets)* #(#given)*))
    } else if opts.scalar == Scalar::F32 {
        (
            quote!(ik_general_6r_wide),
            quote!(for (x, y) in q.iter_mut().zip(c) {
                *x = *y as f32;
            }),
        )
    } else {
        (quote!(ik_general_6r), quote!(q[..6].copy_from_slice(c);))
    };
    // With free joints given, no numeric fallback (it would move them): where the elimination
    // degenerates, no solution at these values (the search tries the next).
    let fallback = if e.free.is_empty() { quote!(else { #search }) } else { quote!() };
    quote! {
        #destructure
        #destructure_free
        #free_trig
        #stmts
        // Every real solution of the general 6R arm, each checked (and polished where rounding
        // left it short).
        let link = #link;
        let factors = [#(#factors),*];
        let mut candidates = [[0.0; 6]; 24];
        if let Some((n, _)) = #solve(&factors, &link, IK_SCALE, #order, &mut candidates) {
            for c in &candidates[..n] {
                let mut q = *q0;
                #copy
                ik_accept(&mut out, q, 0, true, target #pass);
            }
        } #fallback
    }
}

/// A pose's expression, `[[..], [..], [..], [0, 0, 0, 1]]`, from its twelve entries row-major.
fn pose_tokens(e: &[TokenStream]) -> TokenStream {
    let (e0, e1, e2) = (&e[0..4], &e[4..8], &e[8..12]);
    quote!([[#(#e0),*], [#(#e1),*], [#(#e2),*], [0.0, 0.0, 0.0, 1.0]])
}

/// The fixed frames that get an `ik_<frame>`: every one a joint moves but the end frame, through
/// [`ik`](crate::ik::Ik) when it is on the last link, else by its own closed form when that
/// determines every joint that moves it (no free joints): `(frame, function, how)`.
pub(super) fn frame_ik_fns(model: &Model) -> Vec<(&str, Ident, &FrameIk)> {
    model
        .frame_iks()
        .iter()
        .filter(|(_, f)| matches!(f, FrameIk::End(_)) || f.own_closed_form().is_some())
        .map(|(n, f)| (n.as_str(), format_ident!("ik_{}", n.to_lowercase()), f))
        .collect()
}

/// The arguments of `ik` (`target`, `q0`) or of `ik_free` (`target`, `free`, `q0`) at the default
/// parameters, and their names, for [`at_defaults`].
fn ik_signature(opts: &RustOptions, free: bool) -> (Vec<TokenStream>, Vec<Ident>) {
    let ty = opts.ty();
    let mut args = vec![quote!(target: &[[#ty; 4]; 4])];
    let mut names = vec![format_ident!("target")];
    if free {
        args.push(quote!(free: &[#ty; NFREE]));
        names.push(format_ident!("free"));
    }
    args.push(quote!(q0: &[#ty; DOF]));
    names.push(format_ident!("q0"));
    (args, names)
}

/// `let [[r11, _, ...], ..., _] = *target;` for the pose entries a body reads.
fn destructure_pose(pose: &BTreeSet<usize>) -> TokenStream {
    if pose.is_empty() {
        return quote!();
    }
    let pats: Vec<TokenStream> = (0..12)
        .map(|k| {
            if pose.contains(&k) {
                let n = format_ident!("{}", names::POSE_NAMES[k]);
                quote!(#n)
            } else {
                quote!(_)
            }
        })
        .collect();
    let (r0, r1, r2) = (&pats[0..4], &pats[4..8], &pats[8..12]);
    quote!(let [[#(#r0),*], [#(#r1),*], [#(#r2),*], _] = *target;)
}

/// `ik_<frame>` (and `ik_<frame>_with`) of each of `frames` ([`frame_ik_fns`]): on the last
/// link, the end frame's pose its pose gives, then `ik`; on an earlier link, its own closed form,
/// each candidate checked against `t0_<frame>`.
fn frame_entries(
    model: &Model,
    frames: &[(&str, Ident, &FrameIk)],
    opts: &RustOptions,
    used: &mut BTreeSet<&'static str>,
) -> TokenStream {
    let kin = model.kinematics();
    let ty = opts.ty();
    let (pdecl, pass) = if opts.fold_params { (quote!(), quote!()) } else { (quote!(, p: &Params), quote!(, p)) };
    let mut out = TokenStream::new();
    for (frame, name, how) in frames {
        let t0 = super::items::t0_name(frame);
        let t0_call = if opts.fold_params {
            quote!(#t0(&q))
        } else {
            let t0w = super::items::with_params(&t0);
            quote!(#t0w(&q, p))
        };
        let (what, body) = match how {
            FrameIk::End(t) => {
                let polys: Vec<&Poly> = t.entries().collect();
                let spelling = Spelling { seeds: true, ..Spelling::default() };
                let mut scope = Scope::new(spelling, format_ident!("ik_accept"));
                let (stmts, exprs) = expressions(kin, opts, &polys, &mut scope);
                let exprs: Vec<TokenStream> = exprs.iter().map(strip_parens).collect();
                let end = pose_tokens(&exprs);
                let destructure = destructure_pose(&scope.pose);
                let ik = if opts.fold_params { quote!(ik) } else { quote!(ik_with) };
                let body = quote! {
                    #destructure
                    #stmts
                    let end = #end;
                    #ik(&end, q0 #pass)
                };
                let search = if model.ik().free_joints().is_empty() { "" } else { ", its free joints searched" };
                (
                    format!(
                        "Fixed to the last link, its pose gives the pose of the frame [`fk`] returns, which [`ik`] solves{search}."
                    ),
                    body,
                )
            }
            FrameIk::Own(Ik { method: Method::Analytic(a), link, .. }) => {
                let accept = format_ident!("ik_accept_{}", frame.to_lowercase());
                let body = analytic_body(kin, a, opts, used, &accept, false);
                let doc = format!(
                    " [`ik_keep`]s `q` if (when `check`ed) [`{t0}`] at `q` is `target` (frame `{frame}`'s closed form)."
                );
                out.extend(quote! {
                    #[doc = #doc]
                    #[inline(always)]
                    fn #accept(out: &mut IkSolutions, q: [#ty; DOF], branch: u8, check: bool, target: &[[#ty; 4]; 4] #pdecl) {
                        if !check || ik_pose_error(&#t0_call, target, IK_SCALE) <= IK_TOLERANCE {
                            ik_keep(out, q, branch, (0.0, 0.0));
                        }
                    }
                });
                let moving: Vec<&str> = kin.robot.joints[..*link].iter().map(|j| j.name.as_str()).collect();
                let max = a.max_solutions();
                let what = format!(
                    "Fixed to link {link}, its pose gives {} in closed form (Paul's method; at most {max} solution{}); the joints past link {link} keep `q0`'s values.",
                    moving.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "),
                    if max == 1 { "" } else { "s" }
                );
                (what, body)
            }
            FrameIk::Own(_) => continue,
        };
        let doc = format!(
            " Inverse kinematics of frame `{frame}`: every joint vector whose [`{t0}`] is `target` (the frame's pose in frame 0), within [`IK_TOLERANCE`]. {what}"
        );
        if opts.fold_params {
            out.extend(quote! {
                #[doc = #doc]
                ///
                /// `q0` gives the joints the pose leaves free (at a singularity). No allocation.
                pub fn #name(target: &[[#ty; 4]; 4], q0: &[#ty; DOF]) -> IkSolutions {
                    #body
                }
            });
        } else {
            let with = super::items::with_params(name);
            let doc_with = format!(" [`{name}`] with the given parameters.");
            let doc_defaults = format!(
                " `q0` gives the joints the pose leaves free (at a singularity). No allocation. At the default parameters; see [`{with}`]."
            );
            let (args, names) = ik_signature(opts, false);
            out.extend(at_defaults(name, &[&doc, "", &doc_defaults], &args, &names, &quote!(IkSolutions)));
            out.extend(quote! {
                #[doc = #doc_with]
                pub fn #with(target: &[[#ty; 4]; 4], q0: &[#ty; DOF], p: &Params) -> IkSolutions {
                    #body
                }
            });
        }
    }
    out
}

/// The entry points of a redundant arm's closed form: `ik_free` (every branch at given values
/// of the free joints, the closed form's `body`), `ik` (the free joints searched outward from
/// `q0`, [`crate::ik::runtime::ik_free_search`]), their `_with` forms, and the constants that
/// name the free joints.
fn free_entries(
    robot: &crate::robot::Robot,
    free: &[usize],
    opts: &RustOptions,
    doc_frame: &str,
    body: &TokenStream,
) -> TokenStream {
    let ty = opts.ty();
    let nfree = proc_macro2::Literal::usize_unsuffixed(free.len());
    let indices = free.iter().map(|&i| proc_macro2::Literal::usize_unsuffixed(i));
    let names: Vec<&str> = free.iter().map(|&i| robot.joints[i].name.as_str()).collect();
    let sweep = proc_macro2::Literal::usize_unsuffixed(crate::ik::SWEEP);
    let list = names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
    let doc_free = format!(
        " [`ik`] at given values of the free joints ({list}, in the order of [`IK_FREE`]): every branch of the closed form, each joint vector with the free joints at those values."
    );
    let doc_search = format!(
        " The free joints ({list}) are searched outward from their values in `q0` (moved into the limits): steps of the limits' span divided by {sweep} (2π for a revolute joint without limits), `q0`'s value, then one step above, one below, two above..., at most {} closed forms ([`ik_free`]). `ik` returns every solution at the first values that give one within the limits, nearest to `q0` first. No allocation.",
        2 * crate::ik::SWEEP + 1
    );
    let (pdecl, pass) = if opts.fold_params { (quote!(), quote!()) } else { (quote!(, p: &Params), quote!(, p)) };
    let (search_fn, free_fn) =
        if opts.fold_params { (quote!(ik), quote!(ik_free)) } else { (quote!(ik_with), quote!(ik_free_with)) };
    let defaults = if opts.fold_params {
        quote!()
    } else {
        let (ik_args, ik_names) = ik_signature(opts, false);
        let (free_args, free_names) = ik_signature(opts, true);
        let ret = quote!(IkSolutions);
        let search = [doc_frame, "", doc_search.as_str(), " At the default parameters; see [`ik_with`]."];
        let free = [doc_free.as_str(), " At the default parameters; see [`ik_free_with`]."];
        let ik = at_defaults(&format_ident!("ik"), &search, &ik_args, &ik_names, &ret);
        let ik_free = at_defaults(&format_ident!("ik_free"), &free, &free_args, &free_names, &ret);
        quote!(#ik #ik_free)
    };
    let search_doc = if opts.fold_params {
        quote!(#[doc = #doc_frame] #[doc = ""] #[doc = #doc_search])
    } else {
        quote!(#[doc = " [`ik`] with the given parameters."])
    };
    let free_doc = if opts.fold_params {
        let more = " `q0` gives the joints the pose leaves free (at a singularity). No allocation.";
        quote!(#[doc = #doc_free] #[doc = ""] #[doc = #more])
    } else {
        quote!(#[doc = " [`ik_free`] with the given parameters."])
    };
    quote! {
        /// How many free joints the closed form takes as given.
        pub const NFREE: usize = #nfree;
        /// The free joints (0-based): [`ik_free`] takes their values, [`ik`] searches them.
        pub const IK_FREE: [usize; NFREE] = [#(#indices),*];
        /// The names of the free joints.
        pub const IK_FREE_NAMES: [&str; NFREE] = [#(#names),*];

        #defaults

        #search_doc
        pub fn #search_fn(target: &[[#ty; 4]; 4], q0: &[#ty; DOF] #pdecl) -> IkSolutions {
            let mut out = IkSolutions::EMPTY;
            let mut values = [0.0; NFREE];
            ik_free_search(q0, &IK_FREE, (&LIMITS, &IK_REVOLUTE, IK_SCALE), #sweep, &mut values, |v| {
                let v: &[#ty; NFREE] = v.try_into().expect("NFREE values");
                out = #free_fn(target, v, q0 #pass);
                !out.is_empty()
            });
            ik_nearest_first(&mut out, q0);
            out
        }

        #free_doc
        pub fn #free_fn(target: &[[#ty; 4]; 4], free: &[#ty; NFREE], q0: &[#ty; DOF] #pdecl) -> IkSolutions {
            #body
        }
    }
}

/// `pub const LIMITS`: each joint's limits, `(lower, upper)`, as the robot file gives them
/// (infinite where it gives none), which `ik` keeps to.
pub(super) fn limits_tokens(robot: &crate::robot::Robot, opts: &RustOptions) -> TokenStream {
    let ty = opts.ty();
    let limits: Vec<TokenStream> = robot
        .joints
        .iter()
        .map(|j| match j.limits {
            Some([lo, hi]) => {
                let (lo, hi) = (signed(opts, lo), signed(opts, hi));
                quote!((#lo, #hi))
            }
            None => quote!((#ty::NEG_INFINITY, #ty::INFINITY)),
        })
        .collect();
    quote! {
        /// Each joint's limits, `(lower, upper)` (radians or length units), base to tip, as the
        /// robot file gives them (infinite where it gives none): `ik` keeps to them.
        // Limits are the file's numbers: `3.14` is a limit, not an approximation of π.
        #[allow(clippy::approx_constant)]
        pub const LIMITS: [(#ty, #ty); DOF] = [#(#limits),*];
    }
}

fn signed(opts: &RustOptions, x: f64) -> TokenStream {
    if x < 0.0 {
        let f = opts.float(-x);
        quote!(-#f)
    } else {
        opts.float(x)
    }
}

/// Every root solver and its prelude, for a file of helpers that modules share.
pub(super) fn all_helpers(opts: &RustOptions) -> TokenStream {
    let all = [
        "roots",
        "pair",
        "quadratic",
        "wrap",
        "restarts",
        "free",
        "turns",
        "closest",
        "task",
        "task_lm",
        "complete",
        "says_nothing",
    ];
    helpers(opts, &all.into_iter().collect())
}

/// The source of the root solvers, shared with the interpreter: the items after its marker are
/// emitted into every module.
const RUNTIME: &str = include_str!("../../ik/runtime.rs");

/// The math helpers: a prelude that sets the scalar, the thresholds for it and the elementary
/// functions (through `libm` for `no_std`, and the module's `sin_cos` kernel where it applies),
/// then the root solvers the body uses, from [`crate::ik::runtime`] as written there.
fn helpers(opts: &RustOptions, used: &BTreeSet<&'static str>) -> TokenStream {
    if opts.scalar != Scalar::F32 || !used.contains("general6r") {
        return support_items(opts, used, true);
    }
    // An `f32` module runs the general 6R elimination in `f64` (in `f32`, the 24 × 24
    // eigenvalues lose one pose in fifteen): the same items, in a module of their own.
    let mut rest = used.clone();
    rest.remove("general6r");
    let outer = support_items(opts, &rest, true);
    let mut wide = opts.clone();
    wide.scalar = Scalar::F64;
    let inner = support_items(&wide, &BTreeSet::from(["general6r"]), false);
    quote! {
        #outer

        /// The general 6R elimination in `f64`, for this `f32` module's `ik`.
        mod rr64 {
            #inner
        }

        /// The general 6R elimination's candidates in `f64` (see `rr64::ik_general_6r`), for the
        /// factors and the pose in `f32`.
        #[inline]
        pub(super) fn ik_general_6r_wide(
            b: &[[[f32; 4]; 4]; 7],
            target: &[[f32; 4]; 4],
            scale: f32,
            order: usize,
            out: &mut [[f64; 6]; 24],
        ) -> Option<(usize, usize)> {
            let wide = |m: &[[f32; 4]; 4]| m.map(|row| row.map(f64::from));
            rr64::ik_general_6r(&b.map(|f| wide(&f)), &wide(target), f64::from(scale), order, out)
        }
    }
}

/// The support items of `used` (and, with `numeric`, Levenberg-Marquardt and the acceptance of
/// candidates), after a prelude in the scalar of `opts`.
fn support_items(opts: &RustOptions, used: &BTreeSet<&'static str>, numeric: bool) -> TokenStream {
    let ty = opts.ty();
    let f32 = opts.scalar == Scalar::F32;
    // In a file that every module shares, a module need not use every helper.
    let allow = if opts.shared_support { quote!(#[allow(dead_code)]) } else { quote!() };
    let (sqrt, atan2, sincos) = match (opts.no_std, f32) {
        (false, _) => (quote!(x.sqrt()), quote!(y.atan2(x)), quote!(x.sin_cos())),
        (true, false) => (quote!(libm::sqrt(x)), quote!(libm::atan2(y, x)), quote!(libm::sincos(x))),
        (true, true) => (quote!(libm::sqrtf(x)), quote!(libm::atan2f(y, x)), quote!(libm::sincosf(x))),
    };
    let sincos = if opts.inline_trig() { quote!(let ([s], [c]) = sin_cos([x]); (s, c)) } else { sincos };
    let atan2 = if opts.inline_trig() { quote!(atan2(y, x)) } else { atan2 };
    // The thresholds of `ik::runtime` (for f64 as there; looser for f32).
    let consts: [(&str, f64, f64); 10] = [
        ("IK_SLACK", crate::ik::runtime::IK_SLACK, 1e-5),
        ("IK_SAME", crate::ik::runtime::IK_SAME, 1e-4),
        ("IK_TINY", crate::ik::runtime::IK_TINY, 1e-12),
        ("IK_REL", crate::ik::runtime::IK_REL, 1e-5),
        ("IK_NEAR", crate::ik::runtime::IK_NEAR, 1e-2),
        ("IK_WEAK", crate::ik::runtime::IK_WEAK, 1e-3),
        ("IK_SINGULAR", crate::ik::runtime::IK_SINGULAR, 1e-12),
        ("IK_COND", crate::ik::runtime::IK_COND, crate::ik::runtime::IK_COND),
        ("IK_REAL", crate::ik::runtime::IK_REAL, 2e-2),
        ("IK_LEAD", crate::ik::runtime::IK_LEAD, 1e-5),
    ];
    let wanted: Vec<&str> = [
        ("roots", "ik_sincos_roots"),
        ("says_nothing", "ik_says_nothing"),
        ("pair", "ik_sincos_system"),
        ("quadratic", "ik_quadratic_roots"),
        ("wrap", "ik_wrap"),
        ("restarts", "IK_PASS"),
        ("restarts", "ik_search"),
        ("restarts", "ik_seed"),
        ("restarts", "ik_halton"),
        ("restarts", "ik_prime"),
        ("free", "ik_free_search"),
        ("general6r", "IK_OFFSETS"),
        ("general6r", "IkPose"),
        ("general6r", "IK_IDENTITY"),
        ("general6r", "ik_pose_mul"),
        ("general6r", "ik_pose_inverse"),
        ("general6r", "ik_pose_rz"),
        ("general6r", "ik_rr_quantities"),
        ("general6r", "ik_rr_coefficients"),
        ("general6r", "ik_half_angle"),
        ("general6r", "ik_eigenvalues"),
        ("general6r", "ik_lu12"),
        ("general6r", "ik_lu12_solve"),
        ("general6r", "ik_null_vector"),
        ("general6r", "ik_offset_half_angle"),
        ("general6r", "ik_unit"),
        ("general6r", "ik_general_6r"),
        ("general6r", "ik_rr_eliminate"),
        ("turns", "ik_next_turn"),
        ("closest", "ik_closest"),
        ("closest", "ik_closest_work"),
        ("task", "IkGoal"),
        ("complete", "ik_complete_pose"),
        ("task", "ik_task_residual"),
        ("task_lm", "ik_task_error"),
        ("task_lm", "ik_task_work"),
        ("task_lm", "ik_task_lm"),
        ("task_lm", "ik_hold"),
        ("task_lm", "ik_hold_columns"),
        ("fits", "ik_fits"),
        ("fits", "ik_into_bound"),
        ("fits", "ik_wrap"),
    ]
    .iter()
    .filter(|(u, _)| used.contains(u))
    .map(|(_, f)| *f)
    .collect();
    // Levenberg-Marquardt, which every `ik` may call.
    // and the acceptance of its candidates.
    let numeric: &[&str] = if !numeric {
        &[]
    } else {
        &[
            "ik_pose_error",
            "ik_residual",
            "ik_orthonormalize",
            "ik_twist",
            "ik_solve",
            "ik_work",
            "ik_levenberg_marquardt",
            "ik_hold",
            "ik_hold_columns",
            "ik_same",
            "ik_bound",
            "ik_bounds",
            "ik_into_limits",
            "ik_into_bound",
            "ik_wrap",
        ]
    };
    let roots = wanted.iter().any(|f| ["ik_sincos_roots", "ik_sincos_system", "ik_quadratic_roots"].contains(f));
    let (_, emitted) = RUNTIME.split_once("\n// Emitted:\n").expect("the runtime has its marker");
    let file = syn::parse_file(emitted).expect("the runtime parses");
    let items: Vec<syn::Item> = file
        .items
        .into_iter()
        .filter_map(|mut item| {
            // Visible to the module that uses them (and, shared, to its siblings), but not
            // exported: LLVM inlines a helper called once only if it is not exported.
            let (vis, attrs) = match &mut item {
                syn::Item::Fn(f) => {
                    let name = f.sig.ident.to_string();
                    if !(wanted.contains(&name.as_str()) || numeric.contains(&name.as_str())) {
                        return None;
                    }
                    // The module is a codegen unit of its own: without `#[inline]`, the robot's
                    // `ik` could not inline them (50% slower, measured).
                    f.attrs.push(syn::parse_quote!(#[inline]));
                    (&mut f.vis, &mut f.attrs)
                }
                // `IkRoot`, for the root solvers; `IkPose`, for the general 6R elimination.
                syn::Item::Type(t)
                    if (roots && t.ident == "IkRoot") || wanted.contains(&t.ident.to_string().as_str()) =>
                {
                    (&mut t.vis, &mut t.attrs)
                }
                syn::Item::Const(c) if wanted.contains(&c.ident.to_string().as_str()) => (&mut c.vis, &mut c.attrs),
                // The runtime's own tests.
                _ => return None,
            };
            *vis = syn::parse_quote!(pub(super));
            if opts.shared_support {
                attrs.push(syn::parse_quote!(#[allow(dead_code)]));
            }
            Some(item)
        })
        .collect();
    let solvers = quote!(#(#items)*);
    // The prelude items the solvers name.
    let text = solvers.to_string();
    let names = |n: &str| text.split(|c: char| !(c.is_alphanumeric() || c == '_')).any(|w| w == n);
    let mut prelude = quote! {
        /// The scalar of the root solvers.
        #allow pub(super) type IkFloat = #ty;
    };
    for (name, f64_value, f32_value) in consts {
        if names(name) {
            let n = format_ident!("{name}");
            let v = opts.float(if f32 { f32_value } else { f64_value });
            let doc = format!(" The threshold `{name}` of the root solvers (see dhgen's `ik::runtime`).");
            prelude.extend(quote!(#[doc = #doc] #allow pub(super) const #n: IkFloat = #v;));
        }
    }
    if names("IK_PI") {
        prelude.extend(quote!(/// π. 
            #allow pub(super) const IK_PI: IkFloat = core::#ty::consts::PI;));
    }
    prelude.extend(quote! {
        /// `|x|`.
        #allow #[inline] pub(super) fn ik_abs(x: IkFloat) -> IkFloat {
            if x < 0.0 { -x } else { x }
        }
    });
    if names("ik_sqrt") {
        prelude.extend(quote!(/// `√x`.
            #allow #[inline] pub(super) fn ik_sqrt(x: IkFloat) -> IkFloat { #sqrt }));
    }
    if names("ik_atan2") {
        prelude.extend(quote!(/// `atan2(y, x)`.
            #allow #[inline] pub(super) fn ik_atan2(y: IkFloat, x: IkFloat) -> IkFloat { #atan2 }));
        if opts.inline_trig() {
            let kernel = trig::atan2_kernel(opts);
            prelude.extend(if opts.shared_support { quote!(#[allow(dead_code)] #kernel) } else { kernel });
        }
    }
    if used.contains("pair") {
        prelude.extend(quote! {
            /// `(sin x, cos x)`.
            #allow #[inline] pub(super) fn ik_sin_cos(x: IkFloat) -> (IkFloat, IkFloat) {
                #sincos
            }

            /// `(u, sin u, cos u)`.
            #allow #[inline] pub(super) fn ik_angle(u: IkFloat) -> IkRoot {
                let (s, c) = ik_sin_cos(u);
                (u, s, c)
            }
        });
    }
    quote!(#prelude #solvers)
}

/// The body of `ik_with` for a closed form, each candidate given to `accept`.
pub(super) fn analytic_body(
    kin: &Kinematics,
    a: &Analytic,
    opts: &RustOptions,
    used: &mut BTreeSet<&'static str>,
    accept: &Ident,
    closest: bool,
) -> TokenStream {
    let spelling = Spelling { seeds: true, solved: unknown_names(a), free: a.free.clone() };
    let mut scope = Scope::new(spelling, accept.clone());
    // The sines and cosines of the free joints, bound once before the steps (those read).
    let mut free_trig = Vec::new();
    for &i in &a.free {
        if kin.robot.joints[i].kind != JointKind::Revolute {
            continue;
        }
        let angle = crate::sym::Angle::joint(i);
        let ids = (kin.ctx.lookup(&Atom::Cos(angle.clone())), kin.ctx.lookup(&Atom::Sin(angle.clone())));
        let (s, c) = trig_names(&format!("q{}", i + 1));
        let b = bind_angle(kin, opts, &scope.spelling, &angle, ids, (c, s), &mut scope.trig);
        free_trig.push((b, ids));
    }
    let inner = steps(kin, a, opts, 0, 0, None, &mut scope);
    let free_trig: Vec<super::trig::Binding> = free_trig
        .into_iter()
        .map(|(mut b, (c, s))| {
            if !c.is_some_and(|id| scope.read.contains(&id)) {
                b.cos = None;
            }
            if !s.is_some_and(|id| scope.read.contains(&id)) {
                b.sin = None;
            }
            b
        })
        .filter(|b| b.sin.is_some() || b.cos.is_some())
        .collect();
    let free_trig = trig::bind(opts, &free_trig);
    let destructure_pose = destructure_pose(&scope.pose);
    let q0_pats: Vec<TokenStream> = (0..kin.dof())
        .map(|i| {
            if scope.q0.contains(&i) {
                let q = scope.spelling.joint(i);
                quote!(#q)
            } else {
                quote!(_)
            }
        })
        .collect();
    used.extend(scope.used.iter().copied());
    // A closed form that never falls back to `q0` (every step a division by a constant) does
    // not read it.
    let destructure_q0 = if scope.q0.is_empty() { quote!(let _ = q0;) } else { quote!(let [#(#q0_pats),*] = *q0;) };
    let free_names: Vec<Ident> = a.free.iter().map(|&i| scope.spelling.joint(i)).collect();
    let destructure_free = if a.free.is_empty() { quote!() } else { quote!(let [#(#free_names),*] = *free;) };
    if closest {
        // `ik_branches`: the branches at the pose `target`, each candidate accepted against
        // `goal`, into `acc`.
        return quote! {
            #destructure_pose
            let target = goal;
            #destructure_free
            #free_trig
            #destructure_q0
            let mut out = *acc;
            #inner
            *acc = out;
        };
    }
    quote! {
        #destructure_pose
        #destructure_free
        #free_trig
        #destructure_q0
        let mut out = IkSolutions::EMPTY;
        #inner
        out
    }
}

/// The code of steps `k..`: each step's coefficients, then its root(s), then the next steps.
fn steps(
    kin: &Kinematics,
    a: &Analytic,
    opts: &RustOptions,
    k: usize,
    bit: u32,
    branch: Option<Ident>,
    scope: &mut Scope,
) -> TokenStream {
    if k == a.steps.len() {
        let first = leaf(kin, a, opts, branch.as_ref().map_or_else(|| quote!(0), |b| quote!(#b)), None, scope);
        // Under a mirror's first root, its second root's candidate too.
        let (Some(m), Some(bit)) = (&a.mirror, scope.mirror) else { return first };
        let bit = proc_macro2::Literal::u8_unsuffixed(1 << bit);
        let b = branch.map_or_else(|| quote!(#bit), |b| quote!(#b | #bit));
        let second = leaf(kin, a, opts, b, Some(m), scope);
        return quote!(#first #second);
    }
    let s = &a.steps[k];
    let u = scope.spelling.solved(s.unknown);
    let n = k + 1;
    let mirror_here = a.mirror.as_ref().is_some_and(|m| m.step == k);
    // The branching steps that are loops: all but a mirror's, whose second root is written from
    // its first.
    let looping = |i: usize| a.mirror.as_ref().is_none_or(|m| m.step != i);
    let in_loop = a.steps[..k].iter().enumerate().any(|(i, s)| s.solve.branches() == 2 && looping(i));
    let polys: Vec<&Poly> = match &s.solve {
        Solve::SinCos { x, y, w, .. } => vec![x, y, w],
        Solve::SinCosSystem { eqs } => eqs.iter().flat_map(|e| [&e.x, &e.y, &e.w]).collect(),
        Solve::Linear { x, w, .. } => vec![x, w],
        Solve::Quadratic { a, b, c, .. } => vec![a, b, c],
    };
    let (stmts, exprs) = expressions(kin, opts, &polys, scope);
    let names: Vec<Ident> = match &s.solve {
        Solve::SinCos { .. } => vec![format_ident!("x{n}"), format_ident!("y{n}"), format_ident!("w{n}")],
        Solve::SinCosSystem { .. } => vec![format_ident!("rows{n}")],
        Solve::Linear { .. } => vec![format_ident!("x{n}"), format_ident!("w{n}")],
        Solve::Quadratic { .. } => vec![format_ident!("qa{n}"), format_ident!("qb{n}"), format_ident!("qc{n}")],
    };
    let lets: Vec<TokenStream> = match &s.solve {
        Solve::SinCosSystem { .. } => {
            let rows = exprs.chunks(3).map(|r| {
                let r = r.iter().map(strip_parens);
                quote!([#(#r),*])
            });
            let name = &names[0];
            vec![quote!(let #name = [#(#rows),*];)]
        }
        // A constant coefficient is written where it is used, not bound (no `let x4 = 0.0;`).
        _ => names
            .iter()
            .zip(&exprs)
            .zip(&polys)
            .filter(|(_, p)| p.as_constant().is_none())
            .map(|((n, e), _)| {
                let e = strip_parens(e);
                quote!(let #n = #e;)
            })
            .collect(),
    };
    let args: Vec<TokenStream> = names
        .iter()
        .zip(&exprs)
        .zip(&polys)
        .map(|((n, e), p)| if p.as_constant().is_some() { strip_parens(e) } else { quote!(#n) })
        .collect();
    // The roots come with their sine and cosine: later steps read them as `s_u3`, `c_u3`
    // instead of calling `sin_cos` again.
    let unknown_angle = crate::symbols::solved_angle(s.unknown);
    let (su, cu) = trig_names(&u.to_string());
    let ids = [kin.ctx.lookup(&Atom::Sin(unknown_angle.clone())), kin.ctx.lookup(&Atom::Cos(unknown_angle.clone()))];
    if !s.prismatic {
        for (id, name) in ids.iter().zip([&su, &cu]) {
            if let Some(id) = id {
                scope.trig.insert(*id, name.clone());
            }
        }
        scope.roots.insert(s.unknown, (su.clone(), cu.clone()));
    }
    let bound = |scope: &Scope, k: usize, name: &Ident| -> TokenStream {
        let read = ids[k].is_some_and(|id| scope.read.contains(&id)) || scope.roots_read.contains(&s.unknown);
        if read { quote!(#name) } else { quote!(_) }
    };
    // A joint with limits, solved by itself, that fits none of its turns within them ends its
    // branch there (`ik_keep` would drop every solution under it), unless a root on the way was
    // taken at a singularity (polishing may move it): on to the next root, or to the end when no
    // loop encloses the step. Only in exact closed forms, whose flags say which roots were
    // singular, and not at the last step, where `ik_keep` asks the same.
    let prune = |scope: &mut Scope, in_loop: bool| -> TokenStream {
        let limited = |i: &usize| kin.robot.joints[*i].limits.is_some();
        let Some(i) = a.joint_of(s.unknown).filter(limited).filter(|_| a.exact && n < a.steps.len()) else {
            return quote!();
        };
        scope.used.insert("fits");
        let flags: Vec<Ident> = scope.singular.iter().map(|n| format_ident!("singular{n}")).collect();
        let i = proc_macro2::Literal::usize_unsuffixed(i);
        let leave = if in_loop { quote!(continue;) } else { quote!(return out;) };
        // Below a mirror's first root, the value at its second root may fit instead.
        let image = a
            .mirror
            .as_ref()
            .filter(|_| scope.mirror.is_some())
            .map(|m| m.image(&unknown_angle))
            .filter(|x| *x != unknown_angle)
            .map(|x| {
                let x = angle_tokens(kin, opts, &scope.spelling, &x);
                quote!(|| ik_fits(#x, IK_BOUNDS[#i], IK_REVOLUTE[#i]))
            });
        // `!(singular1 || ... || fits)`: no singular root and no turn that fits.
        quote! {
            if !(#(#flags ||)* ik_fits(#u, IK_BOUNDS[#i], IK_REVOLUTE[#i]) #image) {
                #leave
            }
        }
    };
    match &s.solve {
        Solve::SinCos { .. } | Solve::Quadratic { .. } => {
            // The index of the root taken (0: `+√`, 1: `-√`), not named like a cosine.
            let c = format_ident!("root{n}");
            let br = format_ident!("br{n}");
            let this = if bit == 0 { quote!(#c as u8) } else { quote!((#c as u8) << #bit) };
            let value = match &branch {
                Some(prev) => quote!(#prev | #this),
                None => this,
            };
            let flag = format_ident!("singular{n}");
            if a.exact {
                scope.singular.push(n);
            }
            // A mirror's step: its first root only, each leaf under it accepting the second's
            // candidate too (the branch bit stays 0 for the first).
            if mirror_here {
                scope.mirror = Some(bit);
            }
            let fits = prune(scope, !mirror_here || in_loop);
            let below = if mirror_here { branch.clone() } else { Some(br.clone()) };
            let inner = steps(kin, a, opts, k + 1, bit + 1, below, scope);
            scope.mirror = None;
            if a.exact {
                scope.singular.pop();
            }
            let f = if a.exact { quote!(#flag) } else { quote!(_) };
            scope.used.insert(if matches!(s.solve, Solve::SinCos { .. }) { "roots" } else { "quadratic" });
            let call = match &s.solve {
                // Where x or y is a constant other than 0 the equation always says something;
                // elsewhere `0 = 0` (a free unknown at a singular pose) takes q0's value.
                Solve::SinCos { .. }
                    if !polys[..2]
                        .iter()
                        .any(|p| p.as_constant().is_some_and(|c| crate::sym::num::to_f64(&c) != 0.0)) =>
                {
                    let [x, y, w] = [&args[0], &args[1], &args[2]];
                    read_seeds(scope, &s.form);
                    let fallback = angle_tokens(kin, opts, &scope.spelling, &s.form);
                    scope.used.insert("says_nothing");
                    quote!(ik_sincos_roots(#x, #y, #w).or_else(|| {
                        ik_says_nothing(#x, #y, #w).then(|| {
                            let r = ik_angle(#fallback);
                            ([r, r], true)
                        })
                    }))
                }
                Solve::SinCos { .. } => {
                    let [x, y, w] = [&args[0], &args[1], &args[2]];
                    quote!(ik_sincos_roots(#x, #y, #w))
                }
                _ => {
                    let [a2, b2, c2] = [&args[0], &args[1], &args[2]];
                    quote!(ik_quadratic_roots(#a2, #b2, #c2))
                }
            };
            let pattern = if s.prismatic {
                quote!(#u)
            } else {
                let (bs, bc) = (bound(scope, 0, &su), bound(scope, 1, &cu));
                quote!((#u, #bs, #bc))
            };
            if mirror_here {
                return quote! {
                    #stmts
                    #(#lets)*
                    if let Some(([#pattern, _], #f)) = #call {
                        #fits
                        #inner
                    }
                };
            }
            quote! {
                #stmts
                #(#lets)*
                if let Some((roots, #f)) = #call {
                    for (#c, #pattern) in roots.into_iter().enumerate() {
                        #fits
                        let #br = #value;
                        #inner
                    }
                }
            }
        }
        Solve::SinCosSystem { .. } | Solve::Linear { .. } => {
            // `X u = W` with a constant, non-zero X never falls back to q0.
            let divisor = match &s.solve {
                Solve::Linear { .. } => polys[0].as_constant().map(|c| crate::sym::num::to_f64(&c)),
                _ => None,
            };
            let constant = divisor.is_some_and(|c| c.abs() > 1e-12);
            if !constant {
                read_seeds(scope, &s.form);
            }
            let fallback = angle_tokens(kin, opts, &scope.spelling, &s.form);
            let flag = format_ident!("singular{n}");
            if a.exact {
                scope.singular.push(n);
            }
            let fits = prune(scope, in_loop);
            let inner = steps(kin, a, opts, k + 1, bit, branch, scope);
            if a.exact {
                scope.singular.pop();
            }
            let f = if a.exact { quote!(#flag) } else { quote!(_) };
            let (pattern, value) = match &s.solve {
                Solve::SinCosSystem { eqs } => {
                    scope.used.insert("pair");
                    let rows = &names[0];
                    let dims = eqs.iter().map(|e| {
                        let d = proc_macro2::Literal::u8_unsuffixed(e.dim);
                        quote!(#d)
                    });
                    let (bs, bc) = (bound(scope, 0, &su), bound(scope, 1, &cu));
                    (
                        quote!((#u, #bs, #bc, #f)),
                        quote!(match ik_sincos_system(&#rows, &[#(#dims),*], IK_SCALE) {
                            Some(((u, s, c), weak)) => (u, s, c, weak),
                            None => {
                                let (u, s, c) = ik_angle(#fallback);
                                (u, s, c, true)
                            }
                        }),
                    )
                }
                _ => {
                    let (x, w) = (&args[0], &args[1]);
                    match divisor {
                        // A constant, non-zero coefficient: a plain division (by ±1, a sign).
                        Some(c) if constant => {
                            let v = if c == 1.0 {
                                quote!(#w)
                            } else if c == -1.0 {
                                quote!(-#w)
                            } else {
                                quote!(#w / #x)
                            };
                            if a.exact { (quote!((#u, #f)), quote!((#v, false))) } else { (quote!(#u), v) }
                        }
                        _ => (
                            quote!((#u, #f)),
                            quote!(if ik_abs(#x) > 1e-12 { (#w / #x, false) } else { (#fallback, true) }),
                        ),
                    }
                }
            };
            quote! {
                #stmts
                #(#lets)*
                let #pattern = #value;
                #fits
                #inner
            }
        }
    }
}

/// The accepting call of one leaf: the joints from the unknowns (from their images at a
/// [`crate::ik::Mirror`]'s second root), the branch number `b`, whether to check.
fn leaf(
    kin: &Kinematics,
    a: &Analytic,
    opts: &RustOptions,
    b: TokenStream,
    mirror: Option<&crate::ik::Mirror>,
    scope: &mut Scope,
) -> TokenStream {
    let pass = if opts.fold_params { quote!() } else { quote!(, p) };
    let q: Vec<TokenStream> = a
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| match j {
            JointValue::Angle(x) => {
                let x = mirror.map_or_else(|| x.clone(), |m| m.image(x));
                let simple = x.terms().len() == 1 && num_traits::One::is_one(&x.terms()[0].1);
                let t = angle_tokens(kin, opts, &scope.spelling, &x);
                if simple {
                    t
                } else {
                    scope.used.insert("wrap");
                    quote!(ik_wrap(#t))
                }
            }
            JointValue::Prismatic(m) => {
                let u = scope.spelling.solved(*m);
                quote!(#u)
            }
            JointValue::Given => {
                let q = scope.spelling.joint(i);
                quote!(#q)
            }
            JointValue::Free => {
                scope.q0.insert(i);
                let q = scope.spelling.joint(i);
                quote!(#q)
            }
        })
        .collect();
    // A closed form whose every branch reproduces its pose skips the check, unless a root was
    // taken at a singularity on the way.
    let check = if a.exact {
        let flags: Vec<Ident> = scope.singular.iter().map(|n| format_ident!("singular{n}")).collect();
        if flags.is_empty() { quote!(false) } else { quote!(#(#flags)||*) }
    } else {
        quote!(true)
    };
    let accept = &scope.accept;
    quote!(#accept(&mut out, [#(#q),*], #b, #check, target #pass);)
}

/// The statements binding the new trigonometric atoms and shared subexpressions of `polys`,
/// and their expressions.
fn expressions(
    kin: &Kinematics,
    opts: &RustOptions,
    polys: &[&Poly],
    scope: &mut Scope,
) -> (TokenStream, Vec<TokenStream>) {
    let ctx = &kin.ctx;
    let mut dag = Dag::default();
    let factored: Vec<crate::sym::Expr> = polys.iter().map(|p| ctx.factor(p)).collect();
    let roots: Vec<usize> = factored.iter().map(|e| dag.expr(ctx, e)).collect();
    dag.share_products(&roots);
    let mut vars = Vec::new();
    for e in &factored {
        ctx.vars_of(e, &mut vars);
    }
    for v in vars {
        if let Var::Of(Family::POSE, k, 0) = v {
            scope.pose.insert(k);
        }
    }
    // New trigonometric atoms, grouped by angle.
    let mut atoms: BTreeSet<AtomId> = BTreeSet::new();
    for p in polys {
        atoms.extend(p.atoms());
    }
    let fresh: Vec<AtomId> = atoms
        .into_iter()
        .filter(|id| {
            let bound = scope.trig.contains_key(id);
            if bound {
                scope.read.insert(*id);
            }
            !bound
        })
        .collect();
    let mut bound = Vec::new();
    let mut sums = Vec::new();
    for (angle, (c, s)) in angles_of(kin, opts, fresh) {
        let base = match angle.terms() {
            [(crate::sym::AngleTerm::Var(Var::Of(Family::SOLVED, m, 0)), k)] if num_traits::One::is_one(k) => {
                scope.spelling.solved(*m).to_string()
            }
            // A free joint: `s7`, `c7`.
            [(crate::sym::AngleTerm::Var(Var::Joint(i)), k)] if num_traits::One::is_one(k) => format!("q{}", i + 1),
            terms => match joint_sum(&scope.spelling, terms) {
                // `q2 + q3` of the unknowns `q2` and `q3`: `s23`, `c23`.
                Some(name) => name,
                None => {
                    scope.generic += 1;
                    format!("k{}", scope.generic)
                }
            },
        };
        let (sname, cname) = trig_names(&base);
        // The sine and cosine of a sum or difference of two roots, from theirs: four products
        // where the kernel would be called.
        if let Some(sum) = root_sum(&angle, (c, s), (&cname, &sname), scope) {
            sums.push(sum);
            continue;
        }
        bound.push(bind_angle(kin, opts, &scope.spelling, &angle, (c, s), (cname, sname), &mut scope.trig));
    }
    let stmts = trig::bind(opts, &bound);
    let stmts = quote!(#stmts #(#sums)*);
    let trig = scope.trig.clone();
    let spelling = &scope.spelling;
    let mut b = Body {
        kin,
        spelling,
        dag,
        uses: vec![],
        bound: HashMap::new(),
        stmts: vec![],
        temps: scope.temps,
        trig: &trig,
        opts,
        mode: super::lower::Mode::Scalar,
    };
    b.count_uses(&roots);
    let exprs: Vec<TokenStream> = roots.iter().map(|&r| b.tokens(r)).collect();
    scope.temps = b.temps;
    let body = b.stmts;
    (quote!(#stmts #(#body)*), exprs)
}

/// `let s23 = s2 * c3 + c2 * s3; let c23 = ...` for an angle `u ± v` of two revolute unknowns
/// already solved, whose sine and cosine the solvers returned: the atoms present (`(c, s)`) named
/// `(cname, sname)` in the scope, the roots' sines and cosines read.
fn root_sum(
    angle: &crate::sym::Angle,
    (c, s): (Option<AtomId>, Option<AtomId>),
    (cname, sname): (&Ident, &Ident),
    scope: &mut Scope,
) -> Option<TokenStream> {
    use crate::sym::AngleTerm;
    let [(AngleTerm::Var(Var::Of(Family::SOLVED, u, 0)), ku), (AngleTerm::Var(Var::Of(Family::SOLVED, v, 0)), kv)] =
        angle.terms()
    else {
        return None;
    };
    let one = num::one();
    let (plus, minus) = (*ku == one && *kv == one, *ku == one && *kv == -one.clone());
    if !(plus || minus) {
        return None;
    }
    let ((su, cu), (sv, cv)) = (scope.roots.get(u)?.clone(), scope.roots.get(v)?.clone());
    let mut out = TokenStream::new();
    if let Some(id) = s {
        // sin(u ± v) = su cv ± cu sv
        out.extend(if plus {
            quote!(let #sname = #su * #cv + #cu * #sv;)
        } else {
            quote!(let #sname = #su * #cv - #cu * #sv;)
        });
        scope.trig.insert(id, sname.clone());
    }
    if let Some(id) = c {
        // cos(u ± v) = cu cv ∓ su sv
        out.extend(if plus {
            quote!(let #cname = #cu * #cv - #su * #sv;)
        } else {
            quote!(let #cname = #cu * #cv + #su * #sv;)
        });
        scope.trig.insert(id, cname.clone());
    }
    scope.roots_read.extend([*u, *v]);
    Some(out)
}

/// The name of each unknown, after the joints it stands for: `q1` for `q1`, `q23` for `q2 + q3`
/// (the seed's notation, joints 1 to 9); `u1`, `u2`... when some form has no such name.
fn unknown_names(a: &Analytic) -> Vec<String> {
    let n = a.steps.iter().map(|s| s.unknown + 1).max().unwrap_or(0);
    let mut names: Vec<Option<String>> = vec![None; n];
    for s in &a.steps {
        let terms = s.form.terms();
        let joints: Option<Vec<usize>> = terms
            .iter()
            .map(|(t, k)| match t {
                crate::sym::AngleTerm::Var(Var::Joint(i)) if num_traits::One::is_one(k) => Some(i + 1),
                _ => None,
            })
            .collect();
        names[s.unknown] = joints.and_then(|js| joints_name(&js));
    }
    let distinct = names.iter().flatten().collect::<BTreeSet<_>>().len() == names.iter().flatten().count();
    if names.iter().all(Option::is_some) && distinct {
        names.into_iter().flatten().collect()
    } else {
        (1..=n).map(|m| format!("u{m}")).collect()
    }
}

/// `q1` for joint 1; `q23` for joints 2 and 3, each once, of 1 to 9 (the seed's `c23`).
fn joints_name(joints: &[usize]) -> Option<String> {
    match joints {
        [j] => Some(format!("q{j}")),
        _ if joints.len() > 1 && joints.iter().all(|j| (1..=9).contains(j)) => {
            let mut js = joints.to_vec();
            js.sort_unstable();
            js.dedup();
            (js.len() == joints.len()).then(|| js.iter().fold("q".to_string(), |acc, j| format!("{acc}{j}")))
        }
        _ => None,
    }
}

/// `q23` for a sum of unknowns named after single joints 1 to 9 (`q2 + q3`), each once.
fn joint_sum(spelling: &Spelling, terms: &[(crate::sym::AngleTerm, crate::sym::num::Rat)]) -> Option<String> {
    let mut joints = Vec::with_capacity(terms.len());
    for (t, k) in terms {
        let crate::sym::AngleTerm::Var(Var::Of(Family::SOLVED, m, 0)) = t else { return None };
        let name = spelling.solved(*m).to_string();
        let j: usize = name.strip_prefix('q').filter(|d| d.len() == 1 && num_traits::One::is_one(k))?.parse().ok()?;
        joints.push(j);
    }
    if joints.len() > 1 { joints_name(&joints) } else { None }
}

/// The names of the sine and cosine of a named angle: `s1`, `c1` for `q1` and `s23`, `c23` for
/// `q23` (the seed's notation), else `s_u1`, `c_u1`, `s_k1`...
fn trig_names(angle: &str) -> (Ident, Ident) {
    match angle.strip_prefix('q').filter(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit())) {
        Some(d) => (format_ident!("s{d}"), format_ident!("c{d}")),
        None => (format_ident!("s_{angle}"), format_ident!("c_{angle}")),
    }
}

/// `(x)` as `x`: a negative constant stands alone on the right of a `let`.
fn strip_parens(ts: &TokenStream) -> TokenStream {
    let mut it = ts.clone().into_iter();
    match (it.next(), it.next()) {
        (Some(proc_macro2::TokenTree::Group(g)), None) if g.delimiter() == proc_macro2::Delimiter::Parenthesis => {
            g.stream()
        }
        _ => ts.clone(),
    }
}

/// Records that the body reads `q0`'s value of each joint of `form` (a step's fallback where its
/// equations say nothing of the unknown): those `seedN` are bound.
fn read_seeds(scope: &mut Scope, form: &crate::sym::Angle) {
    for (t, _) in form.terms() {
        if let crate::sym::AngleTerm::Var(Var::Joint(i)) = t {
            scope.q0.insert(*i);
        }
    }
}
