//! The interpreter behind `dhgen ik`: every branch of a closed form evaluated at a pose, with
//! the root solvers of [`super::runtime`] (the same source the generated modules carry), each
//! candidate checked against the numeric chain and polished where rounding left it short; or
//! the numeric solver. Then the joint limits.

use super::runtime::{
    ik_orthonormalize, ik_quadratic_roots, ik_same, ik_says_nothing, ik_sincos_roots, ik_sincos_system, ik_wrap,
};
use super::{Analytic, Ik, JointValue, Limits, Method, ORTHONORMAL, Residual, Solution, Solutions, Solve, TOLERANCE};
use crate::kinematics::Kinematics;
use crate::numeric::{Chain, levenberg_marquardt, pose_error};
use crate::sym::{Ctx, Family, Poly, Var};
use nalgebra::{Matrix4, Vector3};

impl Ik {
    /// Every solution for the pose `target` (row-major 4×4), with the parameters `params` (in
    /// the file's order); `q0` seeds the numeric solver and gives the joints the pose leaves
    /// free (at a singularity, or past the frame's link), and a redundant arm's free joints
    /// their values (every branch there; `solve_search` searches them instead).
    ///
    /// # Panics
    /// When `params` or `q0` do not have one value per parameter and per joint.
    pub fn solve(&self, kin: &Kinematics, target: &Matrix4<f64>, params: &[f64], q0: &[f64]) -> Solutions {
        self.solve_with(kin, target, params, q0, Limits::Keep)
    }

    /// [`Ik::solve`], keeping to the joint limits or not.
    ///
    /// # Panics
    /// When `params` or `q0` do not have one value per parameter and per joint.
    pub fn solve_with(
        &self,
        kin: &Kinematics,
        target: &Matrix4<f64>,
        params: &[f64],
        q0: &[f64],
        limits: Limits,
    ) -> Solutions {
        let robot = &kin.robot;
        assert_eq!(q0.len(), robot.dof(), "one seed value per joint");
        // A rotation off orthonormal by rounding (a pose pasted with 6 decimals, or carried in
        // f32) is projected onto the nearest rotation, as the generated `ik` projects it.
        let mut t: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| target[(i, j)]));
        let projected = ik_orthonormalize(&mut t, ORTHONORMAL);
        let method_name = match &self.method {
            Method::Analytic(_) => "analytic",
            Method::Numeric(_) if self.elimination.is_some() => "elimination",
            Method::Numeric(_) => "numeric",
        };
        let mut out = Solutions {
            solutions: Vec::new(),
            outside_limits: Vec::new(),
            method: method_name,
            residual: Residual::default(),
            projected,
        };
        if !projected.is_finite() {
            return out;
        }
        let target = &Matrix4::from_fn(|i, j| t[i][j]);
        let chain = Chain::new(robot, params).expect("the parameters were checked");
        let scale = chain.scale();
        let fk = |q: &[f64]| self.pose_of(&chain, q);
        let jac = |q: &[f64]| self.jacobian(&chain, q);
        let bounds: Vec<Option<[f64; 2]>> = match limits {
            Limits::Keep => robot.joints.iter().map(|j| j.limits).collect(),
            Limits::Ignore => vec![None; robot.dof()],
        };
        let flat = crate::numeric::bounds(&bounds);
        let revolute: Vec<bool> = robot.revolute_mask();
        // An arm with fewer than six joints moving the frame reaches the position and the
        // nearest rotation it can, every branch.
        let closest = self.link < 6 && matches!(self.method, Method::Analytic(_));
        let keep = |out: &mut Solutions, q: Vec<f64>, branch: u32, residual: Residual| {
            keep_solution(out, q, branch, residual, (&revolute, &flat, scale));
        };
        // A candidate of the closed form or of the elimination: kept if it reproduces the pose,
        // else polished (without limits: they are applied by `keep`) where rounding left it
        // short; with fewer than six joints, the position reached and the rotation as near as
        // the joints allow.
        // The given free joints held at their values (the polish moves only the solved joints).
        let mut unbounded = vec![None; robot.dof()];
        for &j in self.own_free() {
            unbounded[j] = Some([q0[j], q0[j]]);
        }
        let accept = |out: &mut Solutions, q: Vec<f64>, branch: u32| {
            let m = fk(&q);
            let polished = if pose_error(&m, target, scale) <= TOLERANCE {
                return keep(out, q, branch, Residual::of(&m, target));
            } else if closest {
                crate::numeric::closest(&fk, &jac, target, &q, scale, super::CLOSEST_ITERATIONS)
            } else {
                levenberg_marquardt(&fk, &jac, target, &q, &unbounded, scale, 30)
            };
            if let Some(q) = polished {
                let r = Residual::of(&fk(&q), target);
                keep(out, q, branch, r);
            }
        };
        match &self.method {
            Method::Analytic(a) => {
                let pose: [f64; 12] = std::array::from_fn(|k| target[(k / 4, k % 4)]);
                for (q, branch) in a.candidates(&kin.ctx, &pose, params, q0, scale) {
                    accept(&mut out, q, branch);
                }
                let short = |r: &Residual| r.position > TOLERANCE * scale || r.orientation > TOLERANCE;
                if closest && (out.solutions.is_empty() || short(&out.residual)) {
                    // The pose is not reached: every branch at the pose of the first solution
                    // (else of the search's from q0 and the restarts' seeds), which has the
                    // position, each taken to the nearest rotation.
                    let mut seed = out.solutions.first().map(|s| s.q.clone());
                    if seed.is_none() {
                        let budget = (super::RESTARTS, super::CLOSEST_ITERATIONS, super::CLOSEST_ITERATIONS, 1);
                        let mut s = q0.to_vec();
                        super::runtime::ik_search(q0, (&flat, &revolute, scale), budget, &mut s, |s, iterations| {
                            seed = crate::numeric::closest(&fk, &jac, target, s, scale, iterations);
                            usize::from(seed.is_some())
                        });
                    }
                    if let Some(seed) = seed {
                        let reached = fk(&seed);
                        let pose: [f64; 12] = std::array::from_fn(|k| reached[(k / 4, k % 4)]);
                        for (q, branch) in a.candidates(&kin.ctx, &pose, params, q0, scale) {
                            accept(&mut out, q, branch);
                        }
                        accept(&mut out, seed, 0);
                    }
                }
            }
            Method::Numeric(_) if let Some(c) = self.eliminated(kin, target, params, scale, q0) => {
                // Every real solution of the general 6R arm (a 7R arm's free joint at q0's value).
                for q in c {
                    accept(&mut out, q, 0);
                }
            }
            Method::Numeric(_) => {
                // q0 first, then the restarts' seeds, a pass at a time: each distinct solution,
                // until a pass found one or there are NUMERIC_MAX.
                let budget = (super::RESTARTS, 200, super::RESTART_ITERATIONS, super::NUMERIC_MAX);
                let mut seed = q0.to_vec();
                let mut distinct: Vec<Vec<f64>> = Vec::new();
                // The joints given to the numeric solver held at their values.
                let mut bounds = bounds.clone();
                for &j in &self.held {
                    bounds[j] = Some([q0[j], q0[j]]);
                }
                super::runtime::ik_search(q0, (&flat, &revolute, scale), budget, &mut seed, |s, iterations| {
                    if let Some(q) = levenberg_marquardt(&fk, &jac, target, s, &bounds, scale, iterations)
                        && !distinct.iter().any(|d| ik_same(d, &q, &revolute, scale))
                    {
                        distinct.push(q.clone());
                        let r = Residual::of(&fk(&q), target);
                        keep(&mut out, q, 0, r);
                    }
                    distinct.len()
                });
            }
        }
        if method_name != "analytic" {
            nearest_first(&mut out.solutions, q0);
        }
        out
    }

    /// The candidates of the elimination ([`super::Elimination`]) for the pose `target` (its
    /// free joints at their values in `q0`), or `None` without one, or where it degenerates.
    fn eliminated(
        &self,
        kin: &Kinematics,
        target: &Matrix4<f64>,
        params: &[f64],
        scale: f64,
        q0: &[f64],
    ) -> Option<Vec<Vec<f64>>> {
        let e = self.elimination.as_ref()?;
        let pose: [f64; 12] = std::array::from_fn(|k| target[(k / 4, k % 4)]);
        let link_pose = self.target.eval(&kin.ctx, &env(&pose, params, &[], &[]));
        e.candidates(&kin.ctx, params, &link_pose, scale, q0)
    }

    /// The free joints, given values, of the closed form or of a 7R arm's elimination (empty for
    /// six joints or fewer, or a numeric solver), and for a task solved as a pose
    /// ([`super::Completion`]) the joint that turns the frame about the axis.
    pub fn free_joints(&self) -> &[usize] {
        match &self.completion {
            Some(c) => &c.free,
            None => self.own_free(),
        }
    }

    /// The free joints of the pose's closed form or elimination (a task's
    /// [`super::Completion`] adds the joint that turns the frame about the axis).
    fn own_free(&self) -> &[usize] {
        match (&self.method, &self.elimination) {
            (Method::Analytic(a), _) => &a.free,
            (Method::Numeric(_), Some(e)) => &e.free,
            (Method::Numeric(_), None) => &self.held,
        }
    }

    /// On a redundant arm with a closed form or an elimination, the free joints searched
    /// ([`super::runtime::ik_free_search`], [`super::SWEEP`]) outward from their values in `q0`:
    /// every solution at the first free values that give one within the limits (or, with
    /// [`Limits::Ignore`], any), nearest to `q0` first, with those free values. Elsewhere
    /// [`Ik::solve_with`] and no free values.
    ///
    /// # Panics
    /// When `params` or `q0` do not have one value per parameter and per joint.
    pub fn solve_search(
        &self,
        kin: &Kinematics,
        target: &Matrix4<f64>,
        params: &[f64],
        q0: &[f64],
        limits: Limits,
    ) -> (Solutions, Vec<f64>) {
        let free = self.free_joints().to_vec();
        if free.is_empty() {
            return (self.solve_with(kin, target, params, q0, limits), Vec::new());
        }
        let robot = &kin.robot;
        let chain = Chain::new(robot, params).expect("the parameters were checked");
        let bounds: Vec<Option<[f64; 2]>> = robot.joints.iter().map(|j| j.limits).collect();
        let flat = crate::numeric::bounds(&bounds);
        let revolute: Vec<bool> = robot.revolute_mask();
        let mut values = vec![0.0; free.len()];
        let mut best: Option<(Solutions, Vec<f64>)> = None;
        let mut first_outside: Option<(Solutions, Vec<f64>)> = None;
        super::runtime::ik_free_search(q0, &free, (&flat, &revolute, chain.scale()), super::SWEEP, &mut values, |v| {
            let mut at = q0.to_vec();
            for (&j, x) in free.iter().zip(v) {
                at[j] = *x;
            }
            let found = self.solve_with(kin, target, params, &at, limits);
            if found.solutions.is_empty() {
                if first_outside.is_none() && !found.outside_limits.is_empty() {
                    first_outside = Some((found, v.to_vec()));
                }
                return false;
            }
            best = Some((found, v.to_vec()));
            true
        });
        let Some((mut found, v)) = best else {
            let method = if self.is_analytic() { "analytic" } else { "elimination" };
            let empty = Solutions {
                solutions: Vec::new(),
                outside_limits: Vec::new(),
                method,
                residual: Residual::default(),
                projected: 0.0,
            };
            return first_outside.unwrap_or((empty, Vec::new()));
        };
        nearest_first(&mut found.solutions, q0);
        (found, v)
    }

    /// The geometric Jacobian of the target frame, in the frame its pose is given in.
    pub(super) fn jacobian(&self, chain: &Chain, q: &[f64]) -> Vec<[f64; 6]> {
        let j = chain.jacobian_of(q, &self.frame).expect("the frame exists");
        match (self.world, chain.base()) {
            (true, Some(b)) => {
                let r = b.fixed_view::<3, 3>(0, 0).into_owned();
                j.iter()
                    .map(|c| {
                        let v = r * Vector3::new(c[0], c[1], c[2]);
                        let w = r * Vector3::new(c[3], c[4], c[5]);
                        [v[0], v[1], v[2], w[0], w[1], w[2]]
                    })
                    .collect()
            }
            _ => j,
        }
    }
}

impl Analytic {
    /// The joint vectors of every branch, before they are checked against the pose: `pose` is
    /// the target's 3×4 upper part, row-major.
    ///
    /// `scale` is the arm's size, by which the equations of a [`Solve::SinCosSystem`] are
    /// weighted.
    pub fn candidates(
        &self,
        ctx: &Ctx,
        pose: &[f64; 12],
        params: &[f64],
        q0: &[f64],
        scale: f64,
    ) -> Vec<(Vec<f64>, u32)> {
        let mut out = Vec::new();
        let mut solved = vec![0.0; self.steps.len()];
        let at = At { ctx, pose, params, q0, scale };
        self.branch(&at, 0, 0, 0, &mut solved, &mut out);
        out
    }

    fn branch(&self, at: &At, step: usize, bit: u32, bits: u32, solved: &mut Vec<f64>, out: &mut Vec<(Vec<f64>, u32)>) {
        let At { ctx, pose, params, q0, scale } = *at;
        if step == self.steps.len() {
            let env = env(pose, params, solved, q0);
            let q = self
                .joints
                .iter()
                .enumerate()
                .map(|(i, j)| match j {
                    JointValue::Angle(a) => ik_wrap(a.eval(&env)),
                    JointValue::Prismatic(m) => solved[*m],
                    JointValue::Free | JointValue::Given => q0[i],
                })
                .collect();
            out.push((q, bits));
            return;
        }
        let s = &self.steps[step];
        let values = {
            let env = env(pose, params, solved, q0);
            let ev = |p: &Poly| ctx.eval(p, &env);
            let free = || s.form.eval(&crate::sym::values(q0, params));
            match &s.solve {
                Solve::SinCos { x, y, w, .. } => {
                    let (x, y, w) = (ev(x), ev(y), ev(w));
                    match ik_sincos_roots(x, y, w) {
                        Some((r, _)) => Some(r.iter().map(|root| root.0).collect()),
                        // `0 = 0`: the unknown is free, at its value in q0 (both roots).
                        None if ik_says_nothing(x, y, w) => Some(vec![free(); 2]),
                        None => None,
                    }
                }
                Solve::SinCosSystem { eqs } => {
                    let rows: Vec<[f64; 3]> = eqs.iter().map(|e| [ev(&e.x), ev(&e.y), ev(&e.w)]).collect();
                    let dims: Vec<u8> = eqs.iter().map(|e| e.dim).collect();
                    Some(vec![ik_sincos_system(&rows, &dims, scale).map_or_else(free, |(root, _)| root.0)])
                }
                Solve::Linear { x, w, .. } => {
                    let (x, w) = (ev(x), ev(w));
                    Some(vec![if x.abs() > 1e-12 { w / x } else { free() }])
                }
                Solve::Quadratic { a, b, c, .. } => ik_quadratic_roots(ev(a), ev(b), ev(c)).map(|(r, _)| r.to_vec()),
            }
        };
        let Some(values) = values else { return };
        let branching = s.solve.branches() == 2;
        for (choice, v) in values.into_iter().enumerate() {
            solved[step] = v;
            let bits = if branching { bits | (u32::try_from(choice).unwrap_or(0) << bit) } else { bits };
            let next_bit = if branching { bit + 1 } else { bit };
            self.branch(at, step + 1, next_bit, bits, solved, out);
        }
    }
}

/// What [`Analytic::candidates`] solves for.
#[derive(Clone, Copy)]
struct At<'a> {
    ctx: &'a Ctx,
    pose: &'a [f64; 12],
    params: &'a [f64],
    q0: &'a [f64],
    scale: f64,
}

/// The environment of an evaluation inside the derivation: a joint variable is a free joint's,
/// given in `q0`.
fn env<'a>(pose: &'a [f64; 12], params: &'a [f64], solved: &'a [f64], q0: &'a [f64]) -> impl Fn(Var) -> f64 + 'a {
    move |v| match v {
        Var::Of(Family::POSE, k, 0) => pose[k],
        Var::Param(k) => params[k],
        Var::Of(Family::SOLVED, m, 0) => solved[m],
        Var::Joint(i) => q0[i],
        _ => f64::NAN,
    }
}

/// The one acceptance, as the generated `ik_keep`: `q` within the limits `flat` (every turn
/// that fits) else counted apart, then once (modulo whole turns); the residual of a solution
/// kept raises [`Solutions::residual`].
pub(super) fn keep_solution(
    out: &mut Solutions,
    q: Vec<f64>,
    branch: u32,
    residual: Residual,
    (revolute, flat, scale): (&[bool], &[(f64, f64)], f64),
) {
    let turns = turns_within(revolute, &q, flat);
    let Some(first) = turns.first() else {
        if !out.outside_limits.iter().any(|s| ik_same(&s.q, &q, revolute, scale)) {
            out.outside_limits.push(Solution { q, branch });
        }
        return;
    };
    if out.solutions.iter().any(|s| ik_same(&s.q, first, revolute, scale)) {
        return;
    }
    out.residual = out.residual.max(residual);
    out.solutions.extend(turns.into_iter().map(|q| Solution { q, branch }));
}

/// Sorts solutions by their squared distance to `q0` in joint space, nearest first (stable, as
/// the generated `ik_nearest_first`).
pub(super) fn nearest_first(solutions: &mut [Solution], q0: &[f64]) {
    let d = |q: &[f64]| q.iter().zip(q0).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
    solutions.sort_by(|a, b| d(&a.q).total_cmp(&d(&b.q)));
}

/// Every copy of `q` within `limits` by whole turns of its revolute joints (in `(-π, π]` where a
/// joint has none), from the lowest turns up; empty when no turn of some joint fits: the
/// runtime's [`ik_into_limits`](super::runtime::ik_into_limits) and
/// [`ik_next_turn`](super::runtime::ik_next_turn), as the generated modules run them.
fn turns_within(revolute: &[bool], q: &[f64], limits: &[(f64, f64)]) -> Vec<Vec<f64>> {
    let bounds: Vec<(f64, f64)> = limits.iter().map(|&l| super::runtime::ik_bound(l)).collect();
    let mut q = q.to_vec();
    if !super::runtime::ik_into_limits(&mut q, &bounds, revolute) {
        return Vec::new();
    }
    let mut out = vec![q.clone()];
    while super::runtime::ik_next_turn(&mut q, &bounds, revolute) {
        out.push(q.clone());
    }
    out
}
