//! The functions of the tasks a robot file asks for (`[ik] tasks`, [`Model::tasks`]):
//! `ik_position`, `ik_direction`, `ik_position_direction` (the closed form of
//! [`Model::task_iks`] with every branch, else the numeric solver of the task), and
//! `ik_position_yaw` (a pose, solved by `ik`). Each solves as `dhgen ik` does
//! ([`crate::ik::Ik::solve_goal`]): the joints the task leaves free at their values in `q0`, each
//! candidate checked against the goal and polished by the runtime's `ik_task_lm` where rounding
//! left it short.

use super::RustOptions;
use super::ik::analytic_body;
use crate::ik::{Ik, Method, Task};
use crate::model::Model;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeSet;

/// The task functions and their constants, and the most solutions one returns.
pub(super) fn task_entries(
    model: &Model,
    opts: &RustOptions,
    used: &mut BTreeSet<&'static str>,
) -> (TokenStream, usize) {
    let kin = model.kinematics();
    let robot = &kin.robot;
    let ty = opts.ty();
    let (pdecl, pass) = if opts.fold_params { (quote!(), quote!()) } else { (quote!(, p: &Params), quote!(, p)) };
    let (fk_call, jac_call) = if opts.fold_params {
        (quote!(fk(&q)), quote!(jacobian_end(&q)))
    } else {
        (quote!(fk_with(&q, p)), quote!(jacobian_end_with(&q, p)))
    };
    let mut out = TokenStream::new();
    let mut max = 0;
    let partial: Vec<&Ik> = model.task_iks().iter().collect();
    if !partial.is_empty() {
        used.insert("task");
    }
    // The numeric polish of the task's equations, but for a task solved as the pose.
    if partial.iter().any(|ik| ik.completion.is_none()) {
        used.insert("task_lm");
        out.extend(quote! {
            /// The runtime's `ik_task_lm` from `q` (as `dhgen ik` runs it): the goal's equations,
            /// each joint within `limits` (a joint held at a value has both at it).
            #[inline(never)]
            fn ik_task_refine(goal: &IkGoal, q: &mut [#ty; DOF], limits: &[(#ty, #ty); DOF] #pdecl, iterations: usize) -> bool {
                let mut work = [0.0; ik_task_work(DOF)];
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
                ik_task_lm(goal, q, fk, jacobian, limits, (IK_SCALE, IK_CONVERGED, iterations), work.as_mut_slice())
            }
        });
    }
    for ik in partial {
        let task = ik.task;
        let name = task.name();
        let func = if opts.fold_params { format_ident!("ik_{name}") } else { format_ident!("ik_{name}_with") };
        let accept = format_ident!("ik_accept_{name}");
        let free_const = format_ident!("IK_{}_FREE", name.to_uppercase());
        let free: Vec<usize> = ik.free_joints().to_vec();
        let nfree = Literal::usize_unsuffixed(free.len());
        let indices: Vec<Literal> = free.iter().map(|&i| Literal::usize_unsuffixed(i)).collect();
        let free_names: Vec<String> = free.iter().map(|i| format!("`{}`", robot.joints[*i].name)).collect();
        let (args, (unit, goal_of_args), goal_of_target) = match task {
            Task::Position => (
                vec![quote!(position: &[#ty; 3])],
                (quote!(), quote!(let goal: IkGoal = (Some(*position), None);)),
                quote!(let goal: IkGoal = (Some([target[0][3], target[1][3], target[2][3]]), None);),
            ),
            Task::Direction(a) | Task::PositionDirection(a) => {
                let axis = Literal::usize_unsuffixed(a.index());
                let position = matches!(task, Task::PositionDirection(_));
                let unit = quote! {
                    let n = ik_sqrt(direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
                    if !n.is_finite() || n <= 0.0 {
                        return IkSolutions::EMPTY;
                    }
                    let d = [direction[0] / n, direction[1] / n, direction[2] / n];
                };
                let p_arg = position.then(|| quote!(Some(*position))).unwrap_or(quote!(None));
                let p_target =
                    position.then(|| quote!(Some([target[0][3], target[1][3], target[2][3]]))).unwrap_or(quote!(None));
                let mut args = Vec::new();
                if position {
                    args.push(quote!(position: &[#ty; 3]));
                }
                args.push(quote!(direction: &[#ty; 3]));
                (
                    args,
                    (unit, quote!(let goal: IkGoal = (#p_arg, Some((#axis, d)));)),
                    quote!(let goal: IkGoal = (#p_target, Some((#axis, [target[0][#axis], target[1][#axis], target[2][#axis]])));),
                )
            }
            Task::Pose | Task::PositionYaw => continue,
        };
        let what = match task {
            Task::Position => "puts the frame's origin at `position`".to_string(),
            Task::Direction(a) => {
                format!("turns the frame's `{}` axis along `direction` (any length but zero)", a.name())
            }
            Task::PositionDirection(a) => format!(
                "puts the frame's origin at `position` and its `{}` axis along `direction` (any length but zero)",
                a.name()
            ),
            _ => unreachable!("tasks of some entries"),
        };
        let (body, how, task_max) = match &ik.method {
            Method::Analytic(a) if let Some(c) = &ik.completion => {
                // The pose the direction completes to, every branch of its closed form kept
                // without the limits; then the joint that turns the frame about the axis at its
                // value in q0, and the limits.
                used.insert("complete");
                let Task::PositionDirection(axis) = task else {
                    unreachable!("a completion is of a position and a direction")
                };
                let axis = Literal::usize_unsuffixed(axis.index());
                let joint = Literal::usize_unsuffixed(c.joint);
                let pose_accept = format_ident!("ik_accept_{name}_pose");
                let body = analytic_body(kin, a, opts, used, &pose_accept, false);
                let own: Vec<TokenStream> = a
                    .free
                    .iter()
                    .map(|&i| {
                        let i = Literal::usize_unsuffixed(i);
                        quote!(q0[#i])
                    })
                    .collect();
                let free_binding = if own.is_empty() { quote!() } else { quote!(let free = &[#(#own),*];) };
                let body = quote! {
                    #unit
                    let target = &ik_complete_pose(position, #axis, &d);
                    #free_binding
                    let full = { #body };
                    let goal: IkGoal = (Some(*position), Some((#axis, d)));
                    let mut out = IkSolutions::EMPTY;
                    for k in 0..full.len {
                        let mut q = full.q[k];
                        q[#joint] = q0[#joint];
                        let residual = ik_task_residual(&goal, &#fk_call);
                        ik_keep(&mut out, q, full.branch[k], residual);
                    }
                    ik_nearest_first(&mut out, q0);
                    out
                };
                out.extend(quote! {
                    /// Keeps `q` if it reproduces the completed pose `target` (when `check`ed;
                    /// after polishing, if rounding left it short), whatever the limits.
                    #[inline(always)]
                    fn #pose_accept(out: &mut IkSolutions, q: [#ty; DOF], branch: u8, check: bool, target: &[[#ty; 4]; 4] #pdecl) {
                        let mut q = q;
                        if check && ik_pose_error(&#fk_call, target, IK_SCALE) > IK_TOLERANCE {
                            match ik_refine(target, &q #pass, 30) {
                                Some(r) => q = r,
                                None => return,
                            }
                        }
                        if out.len < IK_MAX {
                            out.q[out.len] = q;
                            out.branch[out.len] = branch;
                            out.len += 1;
                        }
                    }
                });
                let how = format!(
                    " `\"analytic\"`: every branch of the pose's closed form (`ik`) at the direction completed to a rotation (`ik_complete_pose`; `{}` turns the frame about the axis and absorbs the choice), at most {} solutions, each checked against `fk`.",
                    robot.joints[c.joint].name,
                    a.max_solutions()
                );
                (body, how, a.max_solutions())
            }
            Method::Analytic(a) => {
                let body = analytic_body(kin, a, opts, used, &accept, false);
                // The target's entries the closed form reads: the task's; the others are NaN.
                let known = task.known().expect("a task of some entries");
                let entry = |k: usize| -> TokenStream {
                    let (r, c) = (Literal::usize_unsuffixed(k / 4), Literal::usize_unsuffixed(k % 4));
                    match (known[k], k % 4) {
                        (false, _) => quote!(#ty::NAN),
                        (true, 3) => quote!(position[#r]),
                        (true, _) => {
                            let _ = c;
                            quote!(d[#r])
                        }
                    }
                };
                let rows: Vec<TokenStream> = (0..3)
                    .map(|i| {
                        let e: Vec<TokenStream> = (0..4).map(|j| entry(4 * i + j)).collect();
                        quote!([#(#e),*])
                    })
                    .collect();
                let free_values: Vec<TokenStream> = indices.iter().map(|i| quote!(q0[#i])).collect();
                let free_binding = if free.is_empty() { quote!() } else { quote!(let free = &[#(#free_values),*];) };
                let body = quote! {
                    #unit
                    let target = &[#(#rows),*, [0.0, 0.0, 0.0, 1.0]];
                    #free_binding
                    let mut out = { #body };
                    ik_nearest_first(&mut out, q0);
                    out
                };
                let how = format!(
                    " `\"analytic\"`: every branch in closed form (Paul's method over the task's equations), at most {} solutions, each checked against `fk`.",
                    a.max_solutions()
                );
                (body, how, a.max_solutions())
            }
            Method::Numeric(why) => {
                used.insert("restarts");
                let restarts = Literal::usize_unsuffixed(crate::ik::RESTARTS);
                let iterations = Literal::usize_unsuffixed(crate::ik::RESTART_ITERATIONS);
                let body = quote! {
                    #unit
                    #goal_of_args
                    let mut out = IkSolutions::EMPTY;
                    let mut seed = *q0;
                    let budget = (#restarts, 200, #iterations, 1);
                    ik_search(q0, (&LIMITS, &IK_REVOLUTE, IK_SCALE), budget, &mut seed, |s, iterations| {
                        let mut q: [#ty; DOF] = s.try_into().expect("DOF joints");
                        if !ik_task_refine(&goal, &mut q, &LIMITS #pass, iterations) {
                            return 0;
                        }
                        let residual = ik_task_residual(&goal, &#fk_call);
                        ik_keep(&mut out, q, 0, residual);
                        1
                    });
                    out
                };
                let how = format!(
                    " `\"numeric\"`: Levenberg-Marquardt on the task's equations from `q0`, then from {} seeds spread over the joint limits, the first solution (no closed form: {why}).",
                    crate::ik::RESTARTS
                );
                (body, how, 1)
            }
        };
        max = max.max(task_max);
        // A closed form with free joints searches them outward from q0, as `dhgen ik` does
        // (`Ik::solve_goal_search`): the body is the closed form at given values.
        let search = ik.is_analytic() && !free.is_empty();
        let free_doc = if free.is_empty() {
            " The task leaves no joint free; `q0` seeds the numeric solver.".to_string()
        } else {
            format!(
                " The joints the task leaves free ({}, [`{free_const}`]) are searched outward from their values in `q0` (moved into the limits): steps of the limits' span divided by {sweep} (2π for a revolute joint without limits), `q0`'s value, then one step above, one below, two above..., at most {} closed forms; every solution at the first values that give one within the limits, nearest to those values first.",
                free_names.join(", "),
                2 * crate::ik::SWEEP + 1,
                sweep = crate::ik::SWEEP,
            )
        };
        let arg_names: Vec<TokenStream> = match task {
            Task::Position => vec![quote!(position)],
            Task::Direction(_) => vec![quote!(direction)],
            _ => vec![quote!(position), quote!(direction)],
        };
        let body = if search {
            used.insert("free");
            let at = format_ident!("ik_{name}_at");
            let sweep = Literal::usize_unsuffixed(crate::ik::SWEEP);
            out.extend(quote! {
                /// The task's closed form with the joints it leaves free at their values in `q0`.
                fn #at(#(#args,)* q0: &[#ty; DOF] #pdecl) -> IkSolutions {
                    #body
                }
            });
            quote! {
                let mut out = IkSolutions::EMPTY;
                let mut values = [0.0; #nfree];
                ik_free_search(q0, &#free_const, (&LIMITS, &IK_REVOLUTE, IK_SCALE), #sweep, &mut values, |v| {
                    let mut at = *q0;
                    for (&j, x) in #free_const.iter().zip(v) {
                        at[j] = *x;
                    }
                    out = #at(#(#arg_names,)* &at #pass);
                    !out.is_empty()
                });
                out
            }
        } else {
            body
        };
        let doc = format!(
            " Inverse kinematics of the `{name}` task: every joint vector whose `fk` {what}, within `IK_TOLERANCE`. No allocation."
        );
        let with_doc =
            if opts.fold_params { quote!() } else { quote!(#[doc = ""] #[doc = " With the given parameters."]) };
        out.extend(quote! {
            /// The joints (0-based) the task leaves free, searched outward from their values in `q0`.
            pub const #free_const: [usize; #nfree] = [#(#indices),*];

            #[doc = #doc]
            #[doc = ""]
            #[doc = #free_doc]
            #[doc = ""]
            #[doc = #how]
            #with_doc
            pub fn #func(#(#args,)* q0: &[#ty; DOF] #pdecl) -> IkSolutions {
                #body
            }
        });
        // A completion's candidates are the pose's, kept by its own accept.
        if ik.completion.is_none() {
            out.extend(quote! {
            /// Keeps `q` if it is on the goal the target's entries give (polished, the free joints
            /// held, where rounding left it short).
            #[inline(always)]
            #[allow(dead_code)]
            fn #accept(out: &mut IkSolutions, q: [#ty; DOF], branch: u8, _check: bool, target: &[[#ty; 4]; 4] #pdecl) {
                #goal_of_target
                let mut q = q;
                let m = #fk_call;
                if ik_task_error(&goal, &m, IK_SCALE) > IK_TOLERANCE {
                    let mut held = LIMITS;
                    for j in #free_const {
                        held[j] = (q[j], q[j]);
                    }
                    if !ik_task_refine(&goal, &mut q, &held #pass, 30) {
                        return;
                    }
                }
                let residual = ik_task_residual(&goal, &#fk_call);
                ik_keep(out, q, branch, residual);
            }
            });
        }
        if !opts.fold_params {
            let plain = format_ident!("ik_{name}");
            let names = &arg_names;
            let doc2 = format!(" [`{func}`] at the default parameters.");
            out.extend(quote! {
                #[doc = #doc2]
                #[inline]
                pub fn #plain(#(#args,)* q0: &[#ty; DOF]) -> IkSolutions {
                    #func(#(#names,)* q0, &Params::DEFAULT)
                }
            });
        }
    }
    if model.tasks().contains(&Task::PositionYaw) {
        // The rotation at q = 0: the constant at the default parameters, else at `p`'s.
        let (func, call, home_of) = if opts.fold_params {
            (format_ident!("ik_position_yaw"), quote!(ik(&target, q0)), quote!(let h = IK_YAW_HOME;))
        } else {
            (
                format_ident!("ik_position_yaw_with"),
                quote!(ik_with(&target, q0, p)),
                quote! {
                    let m = fk_with(&[0.0; DOF], p);
                    let h = [[m[0][0], m[0][1], m[0][2]], [m[1][0], m[1][1], m[1][2]], [m[2][0], m[2][1], m[2][2]]];
                },
            )
        };
        used.insert("pair");
        let home = model.yaw_home();
        let h: Vec<TokenStream> = home.iter().flatten().map(|&x| opts.float(x)).collect();
        let (h0, h1, h2) = (&h[0..3], &h[3..6], &h[6..9]);
        out.extend(quote! {
            /// The frame's rotation at `q = 0` (at the default parameters), which `ik_position_yaw`
            /// turns about the base's `z`.
            pub const IK_YAW_HOME: [[#ty; 3]; 3] = [[#(#h0),*], [#(#h1),*], [#(#h2),*]];

            /// Inverse kinematics of the `position_yaw` task: the frame's origin at `position`, its
            /// rotation `Rz(yaw)` times its rotation at `q = 0` (with the parameters given;
            /// [`IK_YAW_HOME`] at the default ones); the pose's [`ik`]. No allocation.
            pub fn #func(position: &[#ty; 3], yaw: #ty, q0: &[#ty; DOF] #pdecl) -> IkSolutions {
                let (s, c) = ik_sin_cos(yaw);
                #home_of
                let mut target = [[0.0; 4]; 4];
                for j in 0..3 {
                    target[0][j] = c * h[0][j] - s * h[1][j];
                    target[1][j] = s * h[0][j] + c * h[1][j];
                    target[2][j] = h[2][j];
                }
                for i in 0..3 {
                    target[i][3] = position[i];
                }
                target[3][3] = 1.0;
                #call
            }
        });
        if !opts.fold_params {
            out.extend(quote! {
                /// [`ik_position_yaw_with`] at the default parameters.
                #[inline]
                pub fn ik_position_yaw(position: &[#ty; 3], yaw: #ty, q0: &[#ty; DOF]) -> IkSolutions {
                    ik_position_yaw_with(position, yaw, q0, &Params::DEFAULT)
                }
            });
        }
    }
    (out, max)
}
