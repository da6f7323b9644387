//! Inverse kinematics derived in closed form, by Paul's method over the symbolic model.
//!
//! The target pose `U` of link frame `L` is written with one symbol an entry (`r11 ... pz`).
//! For pairs `j < k` of frames, both sides of
//!
//! ```text
//! T(0,j)⁻¹ · U · T(k,L)⁻¹ = T(j,k)
//! ```
//!
//! give equations: the rotation and position entries, and the squared distance `|O_j O_k|²`
//! (invariant under the rotations about axes through `O_j`, which eliminates a joint the way the
//! textbooks square and add). The derivation then repeats: find an equation with a single
//! unknown, recognise its type, solve it, and add the unknown to what is known. An unknown is a
//! joint variable or a combination of joint angles (`q2 + q3 + q4` when parallel axes merge
//! them); what is known is kept as a basis of such combinations, so `q4 = u1 - q1 - q2` comes
//! out of linear algebra, not of a per-robot rule. The types are Khalil's:
//!
//! | type | equation                                   | solutions              |
//! |------|--------------------------------------------|------------------------|
//! | 2    | `X sin u + Y cos u = W`                    | two (`atan2` and `√`)  |
//! | 3    | two of them, solved for `sin u` and `cos u` | one (`atan2`)          |
//! | 1    | `X r = W` (prismatic)                      | one                    |
//! | 1'   | `A r² + B r + C = 0` (prismatic)           | two                    |
//!
//! Every choice is checked at random consistent points (a random `q`, its pose, the values of the
//! unknowns), so an equation that only looks generic (`r11² + r21² + r31² - 1`) is never used
//! as a divisor, and the finished plan is validated by solving poses of random `q` and finding `q`
//! among the solutions. Arms the method does not solve (redundant ones, general 6R) get the
//! numeric solver instead: Levenberg-Marquardt on the forward kinematics and the Jacobian.
//!
//! The derivation is data ([`Analytic`]): the CLI interprets it, the Rust emitter writes it as
//! code, the report prints it.

use crate::kinematics::{Kinematics, Transform};
use crate::numeric::Chain;
use crate::robot::{FrameRef, JointKind, Robot};
use crate::sym::{Angle, AngleTerm, Atom, AtomId, Ctx, Poly, Var, num};
use nalgebra::{DMatrix, DVector, Matrix4, Vector3};
use num_traits::{One, Signed, Zero};
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// At most this many equations solve an unknown of a [`Solve::SinCosSystem`].
const SYSTEM_EQUATIONS: usize = 8;

/// At most this many joints sit on the known side of an equation with rotation entries (the
/// equations of the pairs further apart are only computed for their position part, when that is
/// cheap).
const MAX_KNOWN_SIDE: usize = 3;

/// Where an equation comes from: the pair `(j, k)` of `T(0,j)⁻¹ U T(k,L)⁻¹ = T(j,k)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// Entry `(row, col)` of the 3×4 upper part (`col == 3`: position).
    Entry {
        /// The frame premultiplied away.
        j: usize,
        /// The frame postmultiplied away.
        k: usize,
        /// Row, 0-based.
        row: usize,
        /// Column, 0-based.
        col: usize,
    },
    /// The squared distance between the origins `O_j` and `O_k`.
    Distance {
        /// First frame.
        j: usize,
        /// Second frame.
        k: usize,
    },
}

/// One scalar equation `lhs = rhs`.
#[derive(Clone, Debug)]
pub struct Equation {
    /// Where it comes from.
    pub source: Source,
    /// The side that holds the pose.
    pub lhs: Poly,
    /// The side `T(j,k)`.
    pub rhs: Poly,
}

/// How a step solves its unknown `u` (the equations are given by index in
/// [`Analytic::equations`]; the coefficients are polynomials in the pose, the parameters and the
/// unknowns solved before).
#[derive(Clone, Debug)]
pub enum Solve {
    /// `x sin u + y cos u = w`: `u = atan2(w, ±√(x² + y² - w²)) - atan2(y, x)`, two branches.
    SinCos {
        /// The equation.
        eq: usize,
        /// Coefficient of `sin u`.
        x: Poly,
        /// Coefficient of `cos u`.
        y: Poly,
        /// Right-hand side.
        w: Poly,
    },
    /// Equations `x_i sin u + y_i cos u = w_i`, solved together for `sin u` and `cos u` (in
    /// least squares, each weighted by its length dimension), one solution: the first two are
    /// a pair whose determinant is generically non-zero (Khalil's type 3), the others keep the
    /// root where that pair degenerates at a pose that is not singular (a tool pointing down
    /// zeroes `r31` and `r32`).
    SinCosSystem {
        /// The equations, the pair first.
        eqs: Vec<SinCosEq>,
    },
    /// `x u = w` (prismatic): `u = w / x`.
    Linear {
        /// The equation.
        eq: usize,
        /// Coefficient of `u`.
        x: Poly,
        /// Right-hand side.
        w: Poly,
    },
    /// `a u² + b u + c = 0` (prismatic), two branches.
    Quadratic {
        /// The equation.
        eq: usize,
        /// Coefficient of `u²`.
        a: Poly,
        /// Coefficient of `u`.
        b: Poly,
        /// Constant.
        c: Poly,
    },
}

impl Solve {
    /// How many solutions the step gives.
    pub fn branches(&self) -> usize {
        match self {
            Solve::SinCos { .. } | Solve::Quadratic { .. } => 2,
            Solve::SinCosSystem { .. } | Solve::Linear { .. } => 1,
        }
    }

    /// Khalil's type of the equation(s).
    pub fn kind(&self) -> &'static str {
        match self {
            Solve::SinCos { .. } => "X sin u + Y cos u = W",
            Solve::SinCosSystem { .. } => "X1 sin u + Y1 cos u = W1, X2 sin u + Y2 cos u = W2",
            Solve::Linear { .. } => "X u = W",
            Solve::Quadratic { .. } => "A u^2 + B u + C = 0",
        }
    }

    /// The equations used.
    pub fn equations(&self) -> Vec<usize> {
        match self {
            Solve::SinCos { eq, .. } | Solve::Linear { eq, .. } | Solve::Quadratic { eq, .. } => vec![*eq],
            Solve::SinCosSystem { eqs } => eqs.iter().map(|e| e.eq).collect(),
        }
    }
}

/// One equation `x sin u + y cos u = w` of a [`Solve::SinCosSystem`].
#[derive(Clone, Debug)]
pub struct SinCosEq {
    /// The equation, by index in [`Analytic::equations`].
    pub eq: usize,
    /// Coefficient of `sin u`.
    pub x: Poly,
    /// Coefficient of `cos u`.
    pub y: Poly,
    /// Right-hand side.
    pub w: Poly,
    /// Its length dimension: 0 for a rotation entry, 1 for a position entry, 2 for a squared
    /// distance. The solver divides it by the arm's size to this power, so that every
    /// equation weighs alike.
    pub dim: i32,
}

/// One step of the derivation: the unknown `u_m` (`Var::Solved(m)`) and how it is solved.
#[derive(Clone, Debug)]
pub struct Step {
    /// `m`: the unknown is `Var::Solved(m)`.
    pub unknown: usize,
    /// What it stands for, in joint variables (`q1`, `q2 + q3 + q4`).
    pub form: Angle,
    /// Whether it is a prismatic joint's variable.
    pub prismatic: bool,
    /// How.
    pub solve: Solve,
}

/// How a joint's value is obtained from the solved unknowns.
#[derive(Clone, Debug, PartialEq)]
pub enum JointValue {
    /// A revolute joint: a combination of the unknowns (`u3 - u1 - u2`).
    Angle(Angle),
    /// A prismatic joint: the unknown `u_m`.
    Prismatic(usize),
    /// A joint that does not move the target frame: kept at its value in `q0`.
    Free,
}

/// A closed-form inverse kinematics.
#[derive(Clone, Debug)]
pub struct Analytic {
    /// The equations the steps use (and the others of the same pairs, for the report).
    pub equations: Vec<Equation>,
    /// The steps, in order.
    pub steps: Vec<Step>,
    /// One value a joint.
    pub joints: Vec<JointValue>,
    /// Whether every branch's candidate reproduces a reachable pose without being checked: six
    /// joints move the frame, and at random poses every candidate of every branch did (a root
    /// taken where the equations were singular still gets checked).
    pub exact: bool,
}

impl Analytic {
    /// The number of solutions at most (the product of the branches).
    pub fn max_solutions(&self) -> usize {
        self.steps.iter().map(|s| s.solve.branches()).product()
    }

    /// The steps that branch, in order: bit `b` of a solution's branch number is the choice
    /// made at the `b`-th of them (0: `+√`, 1: `-√`).
    pub fn branching_steps(&self) -> Vec<&Step> {
        self.steps.iter().filter(|s| s.solve.branches() == 2).collect()
    }
}

/// How the inverse kinematics of a frame is solved.
#[derive(Clone, Debug)]
pub enum Method {
    /// In closed form, every branch.
    Analytic(Analytic),
    /// Numerically from a seed, with the reason the closed form is not available.
    Numeric(String),
}

/// The inverse kinematics of one frame of a robot.
#[derive(Clone, Debug)]
pub struct Ik {
    /// The frame whose pose is given.
    pub frame: FrameRef,
    /// Whether the pose is given in the world (`base · T0F`, as `fk` returns it) rather than
    /// in frame 0.
    pub world: bool,
    /// The link the frame is fixed to: joints past it do not move it.
    pub link: usize,
    /// The pose of link frame `link` in frame 0 in terms of the target's entries
    /// (`base⁻¹ · target · T(link,F)⁻¹`).
    pub target: Transform,
    /// Closed form or numeric.
    pub method: Method,
}

/// A solution of [`Ik::solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The joint values.
    pub q: Vec<f64>,
    /// The branch number (see [`Analytic::branching_steps`]); 0 for the numeric solver.
    pub branch: u32,
}

/// What [`Ik::solve`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct Solutions {
    /// Every solution that reproduces the pose, within the joint limits: a revolute joint
    /// whose limits span more than a turn gives one solution a turn inside them (`q6` and
    /// `q6 + 2π`).
    pub solutions: Vec<Solution>,
    /// The solutions that reproduce the pose but break the joint limits at every turn (empty
    /// with [`Limits::Ignore`]).
    pub outside_limits: Vec<Solution>,
    /// `"analytic"` or `"numeric"`.
    pub method: &'static str,
}

/// Whether [`Ik::solve_with`] keeps the solutions to the joint limits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limits {
    /// Only the solutions within the limits (the others are counted apart).
    Keep,
    /// Every solution, each revolute joint in `(-π, π]`.
    Ignore,
}

/// Accepts a solution when it reproduces the pose this closely (rotation entries; position
/// relative to the arm's length scale).
pub const TOLERANCE: f64 = 1e-9;

impl Ik {
    /// Derives the inverse kinematics of the frame `fk` returns (the tool, else the last link,
    /// in the world when the file has a `[base]`).
    pub fn derive(kin: &mut Kinematics) -> Ik {
        let end = kin.robot.end_frame();
        Ik::derive_for(kin, &end, true)
    }

    /// Derives the inverse kinematics of frame `frame`, its pose given in the world (`world`,
    /// `base · T0F`) or in frame 0.
    ///
    /// # Panics
    /// When `frame` is not a frame of the robot.
    pub fn derive_for(kin: &mut Kinematics, frame: &FrameRef, world: bool) -> Ik {
        let (link, local) = kin.from_link(frame);
        let world = world && kin.base.is_some();
        let pose = Transform {
            r: std::array::from_fn(|i| std::array::from_fn(|j| kin.ctx.var(Var::Pose(4 * i + j)))),
            p: std::array::from_fn(|i| kin.ctx.var(Var::Pose(4 * i + 3))),
        };
        let mut u = pose.mul(&local.inverse());
        if world {
            let b = kin.base.clone().expect("checked");
            u = b.inverse().mul(&u);
        }
        let target = kin.simplify(&u);
        let method = if link == 0 {
            Method::Numeric("no joint moves this frame".into())
        } else if link > 6 {
            Method::Numeric(format!("{link} joints move this frame: a redundant arm has no finite set of solutions"))
        } else {
            match Deriver::new(kin, link, &target).run() {
                Ok(a) => {
                    let mut ik =
                        Ik { frame: frame.clone(), world, link, target: target.clone(), method: Method::Analytic(a) };
                    match ik.validate(kin) {
                        Ok(exact) => {
                            if let Method::Analytic(a) = &mut ik.method {
                                a.exact = exact;
                            }
                            return ik;
                        }
                        Err(why) => Method::Numeric(why),
                    }
                }
                Err(why) => Method::Numeric(why),
            }
        };
        Ik { frame: frame.clone(), world, link, target, method }
    }

    /// A solution's branch in words: the root taken at each branching step (`q1+ q3- q5+`), or
    /// `numeric`.
    pub fn branch_label(&self, robot: &Robot, branch: u32) -> String {
        match &self.method {
            Method::Analytic(a) => {
                let steps = a.branching_steps();
                if steps.is_empty() {
                    return "unique".into();
                }
                steps
                    .iter()
                    .enumerate()
                    .map(|(b, s)| {
                        let sign = if branch >> b & 1 == 0 { '+' } else { '-' };
                        format!("{}{sign}", crate::emit::names::angle_text(robot, &s.form).replace(' ', ""))
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            }
            Method::Numeric(_) => "numeric".into(),
        }
    }

    /// Whether the closed form is available.
    pub fn is_analytic(&self) -> bool {
        matches!(self.method, Method::Analytic(_))
    }

    /// Solves every random pose of a few random `q` and checks `q` is among the solutions.
    /// Solves the poses of a few random `q` and checks `q` is among the solutions; returns
    /// whether every candidate of every branch reproduced its pose (see [`Analytic::exact`]).
    fn validate(&self, kin: &Kinematics) -> Result<bool, String> {
        let robot = &kin.robot;
        let params = robot.defaults();
        let chain = Chain::new(robot, &params).map_err(|e| e.to_string())?;
        let Method::Analytic(a) = &self.method else { return Ok(false) };
        let mut rng = Rng(0x5eed_1234_abcd_0042);
        let mut misses = 0;
        let mut all_exact = self.link == 6;
        let scale = chain.scale();
        for _ in 0..8 {
            let q = random_q(robot, &mut rng);
            let pose = self.pose_of(&chain, &q);
            let flat: [f64; 12] = std::array::from_fn(|k| pose[(k / 4, k % 4)]);
            let candidates = a.candidates(&kin.ctx, &flat, &params, &q, scale);
            let hit = candidates.iter().any(|(s, _)| same_q(robot, &s[..self.link], &q[..self.link], scale));
            if !hit {
                misses += 1;
            }
            // (A branch may have no root at a pose, beyond reach: that is not a wrong candidate.)
            all_exact &=
                candidates.iter().all(|(s, _)| pose_error(&self.pose_of(&chain, s), &pose, scale) <= TOLERANCE);
        }
        // A random q near a singularity may be missed by rounding; two misses are not chance.
        if misses > 1 {
            return Err(format!("the closed form missed the original joint values in {misses} of 8 random poses"));
        }
        Ok(all_exact && misses == 0)
    }

    /// The pose of the target frame at `q`, as given to [`Ik::solve`].
    pub fn pose_of(&self, chain: &Chain, q: &[f64]) -> Matrix4<f64> {
        let t = chain.frame(q, &self.frame).expect("the frame exists");
        match (self.world, chain.base()) {
            (true, Some(b)) => b * t,
            _ => t,
        }
    }

    /// Every solution for the pose `target` (row-major 4×4), with the parameters `params` (in
    /// the file's order); `q0` seeds the numeric solver and gives the joints the pose leaves
    /// free (at a singularity, or past the frame's link).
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
        let chain = Chain::new(robot, params).expect("the parameters were checked");
        let scale = chain.scale();
        let fk = |q: &[f64]| self.pose_of(&chain, q);
        let jac = |q: &[f64]| self.jacobian(&chain, q);
        let bounds: Vec<Option<[f64; 2]>> = match limits {
            Limits::Keep => robot.joints.iter().map(|j| j.limits).collect(),
            Limits::Ignore => vec![None; robot.dof()],
        };
        // Every pose-reproducing solution, once.
        let mut found: Vec<Solution> = Vec::new();
        let mut push = |q: Vec<f64>, branch: u32| {
            if !found.iter().any(|s| same_q(robot, &s.q, &q, scale)) {
                found.push(Solution { q, branch });
            }
        };
        let method = match &self.method {
            Method::Analytic(a) => {
                let pose: [f64; 12] = std::array::from_fn(|k| target[(k / 4, k % 4)]);
                let free = vec![None; robot.dof()];
                for (q, branch) in a.candidates(&kin.ctx, &pose, params, q0, scale) {
                    if pose_error(&fk(&q), target, scale) <= TOLERANCE {
                        push(q, branch);
                    } else if let Some(q) = levenberg_marquardt(&fk, &jac, target, &q, &free, scale, 30) {
                        push(q, branch);
                    }
                }
                "analytic"
            }
            Method::Numeric(_) => {
                if let Some(q) = levenberg_marquardt(&fk, &jac, target, q0, &bounds, scale, 200) {
                    push(q, 0);
                }
                "numeric"
            }
        };
        let mut out = Solutions { solutions: Vec::new(), outside_limits: Vec::new(), method };
        for s in found {
            let turns = turns_within(robot, &s.q, &bounds);
            for q in &turns {
                if !out.solutions.iter().any(|t| same_turn(robot, &t.q, q, scale)) {
                    out.solutions.push(Solution { q: q.clone(), branch: s.branch });
                }
            }
            if turns.is_empty() {
                out.outside_limits.push(s);
            }
        }
        out
    }

    /// The geometric Jacobian of the target frame, in the frame its pose is given in.
    fn jacobian(&self, chain: &Chain, q: &[f64]) -> Vec<[f64; 6]> {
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
            let env = env(pose, params, solved);
            let q = self
                .joints
                .iter()
                .enumerate()
                .map(|(i, j)| match j {
                    JointValue::Angle(a) => wrap(a.eval(&env)),
                    JointValue::Prismatic(m) => solved[*m],
                    JointValue::Free => q0[i],
                })
                .collect();
            out.push((q, bits));
            return;
        }
        let s = &self.steps[step];
        let values = {
            let env = env(pose, params, solved);
            let ev = |p: &Poly| ctx.eval(p, &env);
            let free = || s.form.eval(&crate::sym::values(q0, params));
            match &s.solve {
                Solve::SinCos { x, y, w, .. } => sin_cos_roots(ev(x), ev(y), ev(w)).map(|r| r.to_vec()),
                Solve::SinCosSystem { eqs } => {
                    let rows: Vec<[f64; 3]> = eqs
                        .iter()
                        .map(|e| {
                            let k = scale.powi(-e.dim);
                            [k * ev(&e.x), k * ev(&e.y), k * ev(&e.w)]
                        })
                        .collect();
                    Some(vec![sin_cos_system(&rows).map_or_else(free, |r| r.0)])
                }
                Solve::Linear { x, w, .. } => {
                    let (x, w) = (ev(x), ev(w));
                    Some(vec![if x.abs() > 1e-12 { w / x } else { free() }])
                }
                Solve::Quadratic { a, b, c, .. } => quadratic_roots(ev(a), ev(b), ev(c)).map(|r| r.to_vec()),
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

/// The environment of an evaluation inside the derivation.
fn env<'a>(pose: &'a [f64; 12], params: &'a [f64], solved: &'a [f64]) -> impl Fn(Var) -> f64 + 'a {
    move |v| match v {
        Var::Pose(k) => pose[k],
        Var::Param(k) => params[k],
        Var::Solved(m) => solved[m],
        Var::Joint(_) | Var::Entry(..) => f64::NAN,
    }
}

/// The two roots of `x sin u + y cos u = w`, or `None` when `x² + y² < w²` (beyond reach).
/// At `x² + y² = w²` (a stretched arm) both roots are the same. When `x` and `y` vanish the
/// equation says nothing of `u`, and 0 is returned twice.
pub fn sin_cos_roots(x: f64, y: f64, w: f64) -> Option<[f64; 2]> {
    let rho2 = x * x + y * y;
    if rho2 <= 1e-24 {
        return if w.abs() <= 1e-9 { Some([0.0, 0.0]) } else { None };
    }
    let d = rho2 - w * w;
    if d < -1e-10 * rho2 {
        return None;
    }
    let r = d.max(0.0).sqrt();
    let base = y.atan2(x);
    Some([wrap(w.atan2(r) - base), wrap(w.atan2(-r) - base)])
}

/// The solution `u` of the equations `x_i sin u + y_i cos u = w_i` (rows `[x_i, y_i, w_i]`), in
/// least squares for `(sin u, cos u)`, and whether it is weak: the system is ill-conditioned
/// (its smallest singular value under [`WEAK_SYSTEM`] of its largest: nearly parallel
/// equations, or one nearly empty beside the others), or inconsistent (the least-squares
/// `(sin u, cos u)` off the unit circle by more than 1e-6). `None` when the system is singular
/// (all the equations parallel, or empty).
pub fn sin_cos_system(rows: &[[f64; 3]]) -> Option<(f64, bool)> {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for [x, y, w] in rows {
        a11 += x * x;
        a12 += x * y;
        a22 += y * y;
        b1 += x * w;
        b2 += y * w;
    }
    let trace = a11 + a22;
    let det = a11 * a22 - a12 * a12;
    if det.is_nan() || det <= 1e-24 * trace * trace {
        return None;
    }
    let s = (a22 * b1 - a12 * b2) / det;
    let c = (a11 * b2 - a12 * b1) / det;
    let n = s.hypot(c);
    if n == 0.0 {
        return None;
    }
    // λmin/λmax of the normal matrix is σmin²/σmax²; det/trace² is about λmin/λmax when small.
    let weak = det < WEAK_SYSTEM * WEAK_SYSTEM * trace * trace || (n - 1.0).abs() > 1e-6;
    Some((s.atan2(c), weak))
}

/// A system of [`sin_cos_system`] whose smallest singular value is under this fraction of its
/// largest is checked against the forward model: rounding there is amplified.
pub const WEAK_SYSTEM: f64 = 5e-3;

/// The real roots of `a u² + b u + c = 0` (one root twice when `a` vanishes).
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> Option<[f64; 2]> {
    let size = a.abs() + b.abs() + c.abs();
    if a.abs() <= 1e-12 * size {
        return if b.abs() > 1e-12 * size { Some([-c / b, -c / b]) } else { None };
    }
    let d = b * b - 4.0 * a * c;
    if d < -1e-10 * (b * b + (4.0 * a * c).abs()) {
        return None;
    }
    let r = d.max(0.0).sqrt();
    // The numerically stable pair of roots.
    let sign = if b >= 0.0 { 1.0 } else { -1.0 };
    let t = -0.5 * (b + sign * r);
    if t == 0.0 {
        return Some([0.0, 0.0]);
    }
    Some([t / a, c / t])
}

/// An angle in `(-π, π]`.
pub fn wrap(x: f64) -> f64 {
    let y = x.sin().atan2(x.cos());
    if y <= -std::f64::consts::PI { y + 2.0 * std::f64::consts::PI } else { y }
}

/// Whether two joint vectors are the same configuration (revolute joints modulo 2π).
fn same_q(robot: &Robot, a: &[f64], b: &[f64], scale: f64) -> bool {
    a.iter().zip(b).zip(&robot.joints).all(|((x, y), j)| match j.kind {
        JointKind::Revolute => wrap(x - y).abs() < 1e-6,
        JointKind::Prismatic => (x - y).abs() < 1e-6 * scale,
    })
}

/// Every copy of `q` within `limits` by whole turns of its revolute joints (in `(-π, π]` where a
/// joint has none), in increasing order of the turns; empty when no turn of some joint fits.
fn turns_within(robot: &Robot, q: &[f64], limits: &[Option<[f64; 2]>]) -> Vec<Vec<f64>> {
    let tau = 2.0 * std::f64::consts::PI;
    let mut out: Vec<Vec<f64>> = vec![Vec::with_capacity(q.len())];
    for ((x, j), l) in q.iter().zip(&robot.joints).zip(limits) {
        let values: Vec<f64> = match (j.kind, l) {
            (JointKind::Prismatic, None) => vec![*x],
            (JointKind::Prismatic, Some([lo, hi])) => {
                let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
                if (lo - slack..=hi + slack).contains(x) { vec![*x] } else { vec![] }
            }
            (JointKind::Revolute, None) => vec![wrap(*x)],
            (JointKind::Revolute, Some([lo, hi])) => {
                let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
                // The first turn at or above lo, then every turn up to hi.
                let mut v = x + tau * ((lo - slack - x) / tau).ceil();
                let mut vs = Vec::new();
                while v <= hi + slack {
                    vs.push(v);
                    v += tau;
                }
                vs
            }
        };
        out = out
            .into_iter()
            .flat_map(|prefix| {
                values.iter().map(move |v| {
                    let mut p = prefix.clone();
                    p.push(*v);
                    p
                })
            })
            .collect();
        if out.is_empty() {
            break;
        }
    }
    out
}

/// Whether two joint vectors are the same, turn for turn.
fn same_turn(robot: &Robot, a: &[f64], b: &[f64], scale: f64) -> bool {
    a.iter().zip(b).zip(&robot.joints).all(|((x, y), j)| match j.kind {
        JointKind::Revolute => (x - y).abs() < 1e-6,
        JointKind::Prismatic => (x - y).abs() < 1e-6 * scale,
    })
}

/// The pose error: the largest of the rotation entries' differences and the position
/// difference relative to the arm's length scale.
pub fn pose_error(a: &Matrix4<f64>, b: &Matrix4<f64>, scale: f64) -> f64 {
    let mut e: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            e = e.max((a[(i, j)] - b[(i, j)]).abs());
        }
        e = e.max((a[(i, 3)] - b[(i, 3)]).abs() / scale);
    }
    e
}

/// The 6-vector from pose `a` to pose `b`: the position difference and the rotation vector
/// `½ Σ a_k × b_k` of the columns (small-angle), in the frame both are given in.
fn twist_error(a: &Matrix4<f64>, b: &Matrix4<f64>) -> [f64; 6] {
    let col = |m: &Matrix4<f64>, k: usize| Vector3::new(m[(0, k)], m[(1, k)], m[(2, k)]);
    let w = (0..3).fold(Vector3::zeros(), |acc, k| acc + col(a, k).cross(&col(b, k))) * 0.5;
    let p = col(b, 3) - col(a, 3);
    [p[0], p[1], p[2], w[0], w[1], w[2]]
}

/// Levenberg-Marquardt from `q0` towards `target`, with the geometric Jacobian `jac` (columns
/// `[v; ω]`), each step kept within the joint `limits`; `Some(q)` once the pose error is below
/// `1e-12`, `None` if it does not get there within `iterations`.
pub fn levenberg_marquardt(
    fk: &dyn Fn(&[f64]) -> Matrix4<f64>,
    jac: &dyn Fn(&[f64]) -> Vec<[f64; 6]>,
    target: &Matrix4<f64>,
    q0: &[f64],
    limits: &[Option<[f64; 2]>],
    scale: f64,
    iterations: usize,
) -> Option<Vec<f64>> {
    let n = q0.len();
    let mut q = q0.to_vec();
    let cost = |e: &[f64; 6]| {
        e[..3].iter().map(|x| (x / scale).powi(2)).sum::<f64>() + e[3..].iter().map(|x| x * x).sum::<f64>()
    };
    let mut t = fk(&q);
    let mut e = twist_error(&t, target);
    let mut c = cost(&e);
    let mut lambda = 1e-3;
    for _ in 0..iterations {
        if pose_error(&t, target, scale) <= 1e-12 {
            return Some(q);
        }
        let j = jac(&q);
        // Rows weighted like the cost: position by 1/scale.
        let jm = DMatrix::from_fn(6, n, |r, k| if r < 3 { j[k][r] / scale } else { j[k][r] });
        let ev = DVector::from_fn(6, |r, _| if r < 3 { e[r] / scale } else { e[r] });
        let jtj = jm.transpose() * &jm;
        let g = jm.transpose() * ev;
        let mut improved = false;
        for _ in 0..12 {
            let mut a = jtj.clone();
            for k in 0..n {
                a[(k, k)] += lambda * (1.0 + jtj[(k, k)]);
            }
            let Some(dq) = a.lu().solve(&g) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = q
                .iter()
                .zip(dq.iter())
                .zip(limits)
                .map(|((x, d), l)| match l {
                    Some([lo, hi]) => (x + d).clamp(*lo, *hi),
                    None => x + d,
                })
                .collect();
            let tt = fk(&trial);
            let et = twist_error(&tt, target);
            let ct = cost(&et);
            if ct < c {
                q = trial;
                t = tt;
                e = et;
                c = ct;
                lambda = (lambda * 0.2).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    (pose_error(&t, target, scale) <= 1e-12).then_some(q)
}

/// A small deterministic generator (splitmix64), so derivations do not depend on a seed source.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A random joint vector within the limits (revolute: a full turn; prismatic: ±0.5).
fn random_q(robot: &Robot, rng: &mut Rng) -> Vec<f64> {
    robot
        .joints
        .iter()
        .map(|j| match (j.limits, j.kind) {
            (Some([lo, hi]), _) => rng.range(lo, hi),
            (None, JointKind::Revolute) => rng.range(-std::f64::consts::PI, std::f64::consts::PI),
            (None, JointKind::Prismatic) => rng.range(-0.5, 0.5),
        })
        .collect()
}

/// What an atom depends on, given what is known.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Sig {
    Known,
    /// The trigonometric function of `±r + known` with `r` the canonical residual.
    Rev(Angle),
    /// A prismatic joint's variable.
    Pris(usize),
    /// Something the method cannot use (`cos(2 q1)`).
    Bad,
}

/// The known combinations of joint angles, in reduced echelon form.
#[derive(Clone, Debug, Default)]
struct Basis {
    /// `(pivot joint, form with pivot coefficient 1, value in solved unknowns)`.
    rows: Vec<(usize, Angle, Angle)>,
}

impl Basis {
    /// Splits `a` into its unknown joint part (free of pivots) and its known part (unknowns
    /// solved, parameters, constants).
    fn reduce(&self, a: &Angle) -> (Angle, Angle) {
        let (joints, rest): (Vec<_>, Vec<_>) =
            a.terms().iter().cloned().partition(|(t, _)| matches!(t, AngleTerm::Var(Var::Joint(_))));
        let mut res = Angle::from_terms(joints);
        let mut known = Angle::from_terms(rest);
        for (pivot, form, value) in &self.rows {
            let c = res.coeff(AngleTerm::Var(Var::Joint(*pivot)));
            if !c.is_zero() {
                res = res.sub(&form.scale(&c));
                known = known.add(&value.scale(&c));
            }
        }
        (res, known)
    }

    /// Adds `form = value`, `form` free of pivots.
    fn add(&mut self, form: &Angle, value: &Angle) {
        let (t, c) = form.terms().last().cloned().expect("a non-zero form");
        let AngleTerm::Var(Var::Joint(pivot)) = t else { unreachable!("forms hold joints only") };
        let inv = num::one() / c;
        let (form, value) = (form.scale(&inv), value.scale(&inv));
        for (_, f, v) in &mut self.rows {
            let d = f.coeff(t);
            if !d.is_zero() {
                *f = f.sub(&form.scale(&d));
                *v = v.sub(&value.scale(&d));
            }
        }
        self.rows.push((pivot, form, value));
    }
}

/// `(k, r)` with `a = k r` and `r` leading with coefficient 1.
fn canonical(a: &Angle) -> (crate::sym::Rat, Angle) {
    let k = a.terms()[0].1.clone();
    (k.clone(), a.scale(&(num::one() / k)))
}

/// A test point: the values of every variable at a random `q`.
struct Point {
    q: Vec<f64>,
    params: Vec<f64>,
    pose: [f64; 12],
}

impl Point {
    fn env<'a>(&'a self, solved: &'a [Angle]) -> impl Fn(Var) -> f64 + 'a {
        move |v| match v {
            Var::Joint(i) => self.q[i],
            Var::Param(k) => self.params[k],
            Var::Pose(k) => self.pose[k],
            Var::Solved(m) => solved[m].eval(&crate::sym::values(&self.q, &self.params)),
            Var::Entry(..) => f64::NAN,
        }
    }
}

/// One way to solve an unknown, found during a pass.
struct Candidate {
    /// 0: one solution; 1: two.
    priority: u8,
    score: usize,
    sig: Sig,
    solve: Solve,
}

/// `x sin u + y cos u = w` from equation `.0`, with its size in terms `.4`.
type LinearEq = (usize, Poly, Poly, Poly, usize);

/// The derivation's state.
struct Deriver<'k> {
    kin: &'k mut Kinematics,
    link: usize,
    equations: Vec<Equation>,
    basis: Basis,
    /// Prismatic joints solved: joint → unknown.
    prismatic: BTreeMap<usize, usize>,
    /// The forms of the unknowns solved so far.
    solved: Vec<Angle>,
    steps: Vec<Step>,
    points: Vec<Point>,
}

impl<'k> Deriver<'k> {
    // The loops run over frame numbers, which index several tables at once.
    #[allow(clippy::needless_range_loop)]
    fn new(kin: &'k mut Kinematics, link: usize, target: &Transform) -> Self {
        let robot = kin.robot.clone();
        let n = link;
        // seg[j][k - j - 1] = T(j,k), simplified.
        let mut seg: Vec<Vec<Transform>> = Vec::with_capacity(n);
        for j in 0..n {
            let mut row = Vec::with_capacity(n - j);
            let mut acc = kin.links[j].clone();
            row.push(acc.clone());
            for k in j + 2..=n {
                // T0k is reused unless its frames are named: the equations need expanded entries.
                acc = if j == 0 && !kin.is_named() {
                    kin.frames[k - 1].clone()
                } else {
                    kin.simplify(&acc.mul(&kin.links[k - 1]))
                };
                row.push(acc.clone());
            }
            seg.push(row);
        }
        let t = |j: usize, k: usize| &seg[j][k - j - 1];
        // T(0,j)⁻¹ and T(k,L)⁻¹ (None for the identity).
        let inv0: Vec<Option<Transform>> = (0..n).map(|j| (j > 0).then(|| kin.simplify(&t(0, j).inverse()))).collect();
        let invk: Vec<Option<Transform>> = (0..=n).map(|k| (k < n).then(|| kin.simplify(&t(k, n).inverse()))).collect();
        let mut equations = Vec::new();
        for j in 0..n {
            for k in j + 1..=n {
                let full = j + (n - k) <= MAX_KNOWN_SIDE;
                let tk: [Poly; 3] = match &invk[k] {
                    Some(x) => x.p.clone(),
                    None => std::array::from_fn(|_| Poly::zero()),
                };
                let joint_free = tk.iter().all(|e| !mentions_joint(&kin.ctx, e));
                if !full && !joint_free {
                    continue;
                }
                let rhs = t(j, k).clone();
                // O_k in frame 0.
                let wk = kin.simplify_vec(&target.apply(&tk));
                if full {
                    let mut m = target.clone();
                    if let Some(b) = &invk[k] {
                        m = m.mul(b);
                    }
                    if let Some(a) = &inv0[j] {
                        m = a.mul(&m);
                    }
                    let m = kin.simplify(&m);
                    for row in 0..3 {
                        for col in 0..4 {
                            equations.push(Equation {
                                source: Source::Entry { j, k, row, col },
                                lhs: m.entry(row, col).clone(),
                                rhs: rhs.entry(row, col).clone(),
                            });
                        }
                    }
                } else {
                    let lhs = match &inv0[j] {
                        Some(a) => kin.simplify_vec(&a.apply(&wk)),
                        None => wk.clone(),
                    };
                    for (row, l) in lhs.into_iter().enumerate() {
                        equations.push(Equation {
                            source: Source::Entry { j, k, row, col: 3 },
                            lhs: l,
                            rhs: rhs.p[row].clone(),
                        });
                    }
                }
                // |O_k - O_j|², in frame 0 on the pose's side: with O_k = p + R t and R a
                // rotation, |p - O_j|² + 2 (p - O_j)·(R t) + |t|², which keeps r11² + r21² + r31²
                // (= 1) out of the equation.
                let oj: [Poly; 3] = if j == 0 { std::array::from_fn(|_| Poly::zero()) } else { t(0, j).p.clone() };
                let d0: [Poly; 3] = std::array::from_fn(|i| target.p[i].sub(&oj[i]));
                let rt: [Poly; 3] =
                    std::array::from_fn(|i| (0..3).fold(Poly::zero(), |acc, m| acc.add(&target.r[i][m].mul(&tk[m]))));
                let dot = |a: &[Poly; 3], b: &[Poly; 3]| (0..3).fold(Poly::zero(), |acc, i| acc.add(&a[i].mul(&b[i])));
                let lhs = dot(&d0, &d0).add(&dot(&d0, &rt).scale(&num::int(2))).add(&dot(&tk, &tk));
                let rhs2 = dot(&rhs.p, &rhs.p);
                let (lhs, rhs2) = (kin.ctx.simplify(&lhs), kin.ctx.simplify(&rhs2));
                equations.push(Equation { source: Source::Distance { j, k }, lhs, rhs: rhs2 });
            }
        }
        equations.retain(|e| !e.lhs.sub(&e.rhs).is_zero());
        // Test points.
        let params = robot.defaults();
        let chain = Chain::new(&robot, &params).ok();
        let mut rng = Rng(0x0dd_ba11_cafe_f00d);
        let mut points = Vec::new();
        if let Some(chain) = &chain {
            for _ in 0..3 {
                let q = random_q(&robot, &mut rng);
                let m = chain.frame(&q, &FrameRef::Link(n)).expect("a link frame");
                // The target's entries such that `target` evaluates to T0L: solve back through
                // the same expressions (the pose symbols enter linearly).
                let pose = pose_for(&kin.ctx, target, &m, &params);
                points.push(Point { q, params: params.clone(), pose });
            }
        }
        Deriver {
            kin,
            link,
            equations,
            basis: Basis::default(),
            prismatic: BTreeMap::new(),
            solved: Vec::new(),
            steps: Vec::new(),
            points,
        }
    }

    fn run(mut self) -> Result<Analytic, String> {
        if self.points.is_empty() {
            return Err("the parameters do not evaluate".into());
        }
        // Drop equations that do not hold at the test points (none should).
        let ok: Vec<bool> = self
            .equations
            .iter()
            .map(|e| {
                self.points.iter().all(|pt| {
                    let env = pt.env(&[]);
                    let (l, r) = (self.kin.ctx.eval(&e.lhs, &env), self.kin.ctx.eval(&e.rhs, &env));
                    (l - r).abs() <= 1e-8 * (1.0 + l.abs() + r.abs())
                })
            })
            .collect();
        let mut keep = ok.iter();
        self.equations.retain(|_| *keep.next().expect("one flag an equation"));
        loop {
            if self.all_known() {
                break;
            }
            let Some(c) = self.best_candidate() else {
                let missing: Vec<String> = (0..self.link)
                    .filter(|&i| !self.joint_known(i))
                    .map(|i| self.kin.robot.joints[i].name.clone())
                    .collect();
                return Err(format!(
                    "no equation with a single unknown is left for {} (not a family Paul's method solves)",
                    missing.join(", ")
                ));
            };
            self.apply(c);
        }
        let n = self.kin.dof();
        let joints = (0..n)
            .map(|i| {
                if i >= self.link {
                    return JointValue::Free;
                }
                match self.kin.robot.joints[i].kind {
                    JointKind::Prismatic => JointValue::Prismatic(self.prismatic[&i]),
                    JointKind::Revolute => {
                        let (res, known) = self.basis.reduce(&Angle::joint(i));
                        debug_assert!(res.is_zero());
                        JointValue::Angle(known)
                    }
                }
            })
            .collect();
        Ok(Analytic { equations: self.equations, steps: self.steps, joints, exact: false })
    }

    fn joint_known(&self, i: usize) -> bool {
        match self.kin.robot.joints[i].kind {
            JointKind::Prismatic => self.prismatic.contains_key(&i),
            JointKind::Revolute => self.basis.reduce(&Angle::joint(i)).0.is_zero(),
        }
    }

    fn all_known(&self) -> bool {
        (0..self.link).all(|i| self.joint_known(i))
    }

    /// What atom `id` depends on.
    fn sig(&self, id: AtomId) -> Sig {
        match self.kin.ctx.atom(id) {
            Atom::Sym(Var::Joint(i)) if self.prismatic.contains_key(i) => Sig::Known,
            Atom::Sym(Var::Joint(i)) => Sig::Pris(*i),
            Atom::Sym(_) => Sig::Known,
            Atom::Cos(a) | Atom::Sin(a) => {
                let (res, _) = self.basis.reduce(a);
                if res.is_zero() {
                    return Sig::Known;
                }
                let (k, r) = canonical(&res);
                if k.abs().is_one() { Sig::Rev(r) } else { Sig::Bad }
            }
        }
    }

    /// Rewrites `p` in the unknowns solved so far and, for the unknown `sig`, in the atoms
    /// `cos r`, `sin r` (revolute) or the joint symbol (prismatic). `None` if another unknown
    /// occurs.
    fn rewrite(&mut self, p: &Poly, sig: &Sig) -> Option<Poly> {
        let (basis, prismatic) = (&self.basis, &self.prismatic);
        self.kin.ctx.map_atoms(p, &mut |ctx, id| rewrite_atom(ctx, basis, prismatic, id, sig))
    }

    fn best_candidate(&mut self) -> Option<Candidate> {
        // Group the equations with a single unknown by that unknown.
        let mut sig_cache: HashMap<AtomId, Sig> = HashMap::new();
        let mut by_sig: BTreeMap<Sig, Vec<usize>> = BTreeMap::new();
        for (i, e) in self.equations.iter().enumerate() {
            let mut sigs: BTreeSet<Sig> = BTreeSet::new();
            for id in e.lhs.atoms().into_iter().chain(e.rhs.atoms()) {
                let s = sig_cache.entry(id).or_insert_with(|| self.sig(id)).clone();
                if s != Sig::Known {
                    sigs.insert(s);
                }
            }
            if sigs.len() == 1 {
                let s = sigs.into_iter().next().expect("one");
                if s != Sig::Bad {
                    by_sig.entry(s).or_default().push(i);
                }
            }
        }
        let mut best: Option<Candidate> = None;
        for (sig, eqs) in by_sig {
            for c in self.candidates_for(&sig, &eqs) {
                let better = match &best {
                    None => true,
                    Some(b) => (c.priority, c.score) < (b.priority, b.score),
                };
                if better {
                    best = Some(c);
                }
            }
        }
        best
    }

    /// The ways to solve `sig` from these equations: the best one-solution way and the best
    /// two-solution way.
    fn candidates_for(&mut self, sig: &Sig, eqs: &[usize]) -> Vec<Candidate> {
        let mut out = Vec::new();
        match sig {
            Sig::Rev(r) => {
                let (cid, sid) = {
                    let ctx = &mut self.kin.ctx;
                    let c = ctx.cos(r);
                    let s = ctx.sin(r);
                    (c.atoms()[0], s.atoms()[0])
                };
                // (eq, x, y, w, terms)
                let mut lin: Vec<LinearEq> = Vec::new();
                for &i in eqs {
                    let e = self.equations[i].lhs.sub(&self.equations[i].rhs);
                    let Some(p) = self.rewrite(&e, sig) else { continue };
                    let Some((x, y, z)) = self.sin_cos_coefficients(&p, sid, cid) else { continue };
                    let w = z.neg();
                    let terms = x.term_count() + y.term_count() + w.term_count();
                    lin.push((i, x, y, w, terms));
                }
                // Keep the equations whose coefficients do not vanish at the test points
                // (`r13 sin u + ...` vanishes for every pose of a planar arm), simplest first.
                let numeric = |x: &Poly, y: &Poly, this: &Self| -> Vec<(f64, f64)> {
                    this.points
                        .iter()
                        .map(|pt| {
                            let env = pt.env(&this.solved);
                            (this.kin.ctx.eval(x, &env), this.kin.ctx.eval(y, &env))
                        })
                        .collect()
                };
                let mut lin: Vec<(LinearEq, Vec<(f64, f64)>)> = lin
                    .into_iter()
                    .map(|l| {
                        let v = numeric(&l.1, &l.2, self);
                        (l, v)
                    })
                    .filter(|(_, v)| v.iter().all(|(x, y)| x.hypot(*y) > 1e-7))
                    .collect();
                lin.sort_by_key(|(l, _)| (l.4, l.0));
                lin.truncate(16);
                let (lin, vals): (Vec<_>, Vec<_>) = lin.into_iter().unzip();
                // One solution: a pair with a determinant that is generically non-zero.
                let mut pair: Option<(usize, usize, usize)> = None;
                for a in 0..lin.len() {
                    for b in a + 1..lin.len() {
                        let generic = vals[a].iter().zip(&vals[b]).all(|((x1, y1), (x2, y2))| {
                            let det = x1 * y2 - x2 * y1;
                            det.abs() > 1e-7 * (x1.abs() + y1.abs()) * (x2.abs() + y2.abs()) && det.abs() > 1e-9
                        });
                        if !generic {
                            continue;
                        }
                        let det = lin[a].1.mul(&lin[b].2).sub(&lin[b].1.mul(&lin[a].2));
                        let det = self.kin.ctx.simplify(&det);
                        let constant = det.as_constant().is_some();
                        let score = lin[a].4 + lin[b].4 + if constant { 0 } else { 1000 + det.term_count() };
                        if pair.is_none_or(|p| score < p.2) {
                            pair = Some((a, b, score));
                        }
                    }
                }
                if let Some((a, b, score)) = pair {
                    // The pair, then the other equations of the unknown, simplest first: where the
                    // pair degenerates at a pose that is not singular, they keep the root.
                    let order = [a, b].into_iter().chain((0..lin.len()).filter(|&i| i != a && i != b));
                    // An equation the same as one taken (up to sign) adds nothing.
                    let mut taken: Vec<usize> = Vec::new();
                    for i in order {
                        let same = |j: &usize| {
                            let (p, q) = (&lin[i], &lin[*j]);
                            (p.1 == q.1 && p.2 == q.2 && p.3 == q.3)
                                || (p.1 == q.1.neg() && p.2 == q.2.neg() && p.3 == q.3.neg())
                        };
                        if taken.len() < SYSTEM_EQUATIONS && !taken.iter().any(same) {
                            taken.push(i);
                        }
                    }
                    let eqs = taken
                        .into_iter()
                        .map(|i| {
                            let l = &lin[i];
                            let dim = match self.equations[l.0].source {
                                Source::Entry { col: 3, .. } => 1,
                                Source::Entry { .. } => 0,
                                Source::Distance { .. } => 2,
                            };
                            SinCosEq { eq: l.0, x: l.1.clone(), y: l.2.clone(), w: l.3.clone(), dim }
                        })
                        .collect();
                    out.push(Candidate { priority: 0, score, sig: sig.clone(), solve: Solve::SinCosSystem { eqs } });
                }
                // Two solutions: one equation with x² + y² generically non-zero.
                if let Some(l) = lin.first() {
                    out.push(Candidate {
                        priority: 1,
                        score: l.4,
                        sig: sig.clone(),
                        solve: Solve::SinCos { eq: l.0, x: l.1.clone(), y: l.2.clone(), w: l.3.clone() },
                    });
                }
            }
            Sig::Pris(i) => {
                let id = self.kin.ctx.var(Var::Joint(*i)).atoms()[0];
                let mut found: Vec<Candidate> = Vec::new();
                for &k in eqs {
                    let e = self.equations[k].lhs.sub(&self.equations[k].rhs);
                    let Some(p) = self.rewrite(&e, sig) else { continue };
                    let mut coef = [Poly::zero(), Poly::zero(), Poly::zero()];
                    let mut ok = true;
                    for (m, c) in p.terms() {
                        let d = m.exponent(id) as usize;
                        if d > 2 {
                            ok = false;
                            break;
                        }
                        let rest = m.div_atom(id, d as u32).unwrap_or_else(|| m.clone());
                        coef[d].add_term(rest, c.clone());
                    }
                    if !ok {
                        continue;
                    }
                    let coef = coef.map(|c| self.kin.ctx.simplify(&c));
                    let generic = |p: &Poly, this: &Self| {
                        this.points.iter().all(|pt| this.kin.ctx.eval(p, &pt.env(&this.solved)).abs() > 1e-7)
                    };
                    let terms: usize = coef.iter().map(Poly::term_count).sum();
                    if !coef[2].is_zero() {
                        if generic(&coef[2], self) {
                            let [c, b, a] = coef;
                            found.push(Candidate {
                                priority: 1,
                                score: terms,
                                sig: sig.clone(),
                                solve: Solve::Quadratic { eq: k, a, b, c },
                            });
                        }
                    } else if generic(&coef[1], self) {
                        let [z, x, _] = coef;
                        found.push(Candidate {
                            priority: 0,
                            score: terms,
                            sig: sig.clone(),
                            solve: Solve::Linear { eq: k, x, w: z.neg() },
                        });
                    }
                }
                found.sort_by_key(|c| (c.priority, c.score));
                out.extend(found.into_iter().take(1));
            }
            Sig::Known | Sig::Bad => {}
        }
        out
    }

    /// `p = x sin + y cos + z`, with `x`, `y`, `z` free of the unknown's atoms; `None` when `p`
    /// is not linear in them (after `s² = 1 - c²`).
    fn sin_cos_coefficients(&mut self, p: &Poly, sid: AtomId, cid: AtomId) -> Option<(Poly, Poly, Poly)> {
        let (mut x, mut y, mut z) = (Poly::zero(), Poly::zero(), Poly::zero());
        let mut c2 = Poly::zero();
        for (m, k) in p.terms() {
            let (ds, dc) = (m.exponent(sid), m.exponent(cid));
            let rest = m.div_atom(sid, ds).unwrap_or_else(|| m.clone());
            let rest = rest.div_atom(cid, dc).unwrap_or(rest);
            match (ds, dc) {
                (0, 0) => z.add_term(rest, k.clone()),
                (1, 0) => x.add_term(rest, k.clone()),
                (0, 1) => y.add_term(rest, k.clone()),
                // s² = 1 - c²
                (2, 0) => {
                    z.add_term(rest.clone(), k.clone());
                    c2.add_term(rest, -k.clone());
                }
                (0, 2) => c2.add_term(rest, k.clone()),
                _ => return None,
            }
        }
        let ctx = &mut self.kin.ctx;
        if !ctx.simplify(&c2).is_zero() {
            return None;
        }
        Some((ctx.simplify(&x), ctx.simplify(&y), ctx.simplify(&z)))
    }

    fn apply(&mut self, c: Candidate) {
        let m = self.solved.len();
        let (form, prismatic) = match &c.sig {
            Sig::Rev(r) => {
                self.basis.add(r, &Angle::term(AngleTerm::Var(Var::Solved(m)), num::one()));
                (r.clone(), false)
            }
            Sig::Pris(i) => {
                self.prismatic.insert(*i, m);
                (Angle::joint(*i), true)
            }
            Sig::Known | Sig::Bad => unreachable!("candidates have an unknown"),
        };
        self.solved.push(form.clone());
        self.steps.push(Step { unknown: m, form, prismatic, solve: c.solve });
    }
}

/// The image of atom `id` under [`Deriver::rewrite`].
fn rewrite_atom(
    ctx: &mut Ctx,
    basis: &Basis,
    prismatic: &BTreeMap<usize, usize>,
    id: AtomId,
    sig: &Sig,
) -> Option<Poly> {
    match ctx.atom(id).clone() {
        Atom::Sym(Var::Joint(i)) => match prismatic.get(&i) {
            Some(m) => Some(ctx.var(Var::Solved(*m))),
            None if *sig == Sig::Pris(i) => Some(Poly::atom(id)),
            None => None,
        },
        Atom::Sym(_) => Some(Poly::atom(id)),
        atom @ (Atom::Cos(_) | Atom::Sin(_)) => {
            let is_cos = matches!(atom, Atom::Cos(_));
            let a = atom.angle().expect("trig").clone();
            let (res, known) = basis.reduce(&a);
            if res.is_zero() {
                return Some(if is_cos { ctx.cos(&known) } else { ctx.sin(&known) });
            }
            let (k, r) = canonical(&res);
            match sig {
                Sig::Rev(r0) if *r0 == r && k.abs().is_one() => {
                    let c = ctx.cos(&r);
                    let s = ctx.sin(&r);
                    let (ck, sk) = (ctx.cos(&known), ctx.sin(&known));
                    let sign = if k.is_negative() { -num::one() } else { num::one() };
                    // cos(±r + K) = c cK ∓ s sK; sin(±r + K) = ±s cK + c sK.
                    Some(if is_cos {
                        c.mul(&ck).sub(&s.mul(&sk).scale(&sign))
                    } else {
                        s.mul(&ck).scale(&sign).add(&c.mul(&sk))
                    })
                }
                _ => None,
            }
        }
    }
}

/// Whether `p` depends on a joint variable.
fn mentions_joint(ctx: &Ctx, p: &Poly) -> bool {
    p.atoms().into_iter().any(|id| match ctx.atom(id) {
        Atom::Sym(v) => matches!(v, Var::Joint(_)),
        Atom::Cos(a) | Atom::Sin(a) => !a.is_joint_free(),
    })
}

/// The values of the pose symbols for which `target` (affine in them) evaluates to `m`.
fn pose_for(ctx: &Ctx, target: &Transform, m: &Matrix4<f64>, params: &[f64]) -> [f64; 12] {
    // target = A · P · B with constant A, B (base⁻¹ and T(L,F)⁻¹).
    let eval = |pose: &[f64; 12]| -> Matrix4<f64> {
        let env = |v: Var| match v {
            Var::Pose(k) => pose[k],
            Var::Param(k) => params[k],
            _ => 0.0,
        };
        let mut out = Matrix4::identity();
        for i in 0..3 {
            for j in 0..4 {
                out[(i, j)] = ctx.eval(target.entry(i, j), &env);
            }
        }
        out
    };
    // P ↦ A P B is affine in the 12 entries: sample it at 0 and the unit entries, and solve.
    let mut cols = DMatrix::zeros(12, 12);
    let zero = eval(&[0.0; 12]);
    for k in 0..12 {
        let mut e = [0.0; 12];
        e[k] = 1.0;
        let v = eval(&e);
        for r in 0..12 {
            cols[(r, k)] = v[(r / 4, r % 4)] - zero[(r / 4, r % 4)];
        }
    }
    let rhs = DVector::from_fn(12, |r, _| m[(r / 4, r % 4)] - zero[(r / 4, r % 4)]);
    let sol = cols.lu().solve(&rhs).unwrap_or_else(|| DVector::zeros(12));
    std::array::from_fn(|k| sol[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_turn_within_wide_limits() {
        let text = "name = \"r\"\nconvention = \"modified\"\n[[joints]]\ntype = \"revolute\"\nlimits = [-6.3, 6.3]\n\
                    [[joints]]\ntype = \"revolute\"\nlimits = [0.5, 2.0]\n[[joints]]\ntype = \"prismatic\"\nlimits = [0, 1]\n";
        let robot = Robot::from_toml(text, "r.toml").expect("a robot");
        let limits: Vec<_> = robot.joints.iter().map(|j| j.limits).collect();
        let tau = std::f64::consts::TAU;
        // q1 = 1 fits at 1 - 2π and 1; q2 = 1 + 2π only at 1.
        let t = turns_within(&robot, &[1.0, 1.0 + tau, 0.5], &limits);
        assert_eq!(t.len(), 2);
        assert!((t[0][0] - (1.0 - tau)).abs() < 1e-12 && (t[1][0] - 1.0).abs() < 1e-12, "{t:?}");
        assert!(t.iter().all(|q| (q[1] - 1.0).abs() < 1e-12 && q[2] == 0.5));
        // Outside: q2 = 3 has no turn in [0.5, 2]; the stroke 1.5 none in [0, 1].
        assert!(turns_within(&robot, &[1.0, 3.0, 0.5], &limits).is_empty());
        assert!(turns_within(&robot, &[1.0, 1.0, 1.5], &limits).is_empty());
        // No limits: revolute joints wrapped into (-π, π].
        let t = turns_within(&robot, &[1.0 + tau, 3.0, 7.0], &[None, None, None]);
        assert_eq!(t.len(), 1);
        assert!((t[0][0] - 1.0).abs() < 1e-12 && (t[0][1] - 3.0).abs() < 1e-12 && t[0][2] == 7.0);
    }

    #[test]
    fn a_system_keeps_its_root_where_its_pair_degenerates() {
        // The pair alone (the PUMA's q6 with the tool pointing down: both rows vanish) says
        // nothing; a third row determines the root.
        let u: f64 = 0.7;
        let (s, c) = u.sin_cos();
        assert!(sin_cos_system(&[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]).is_none());
        let (r, weak) = sin_cos_system(&[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [c, -s, 0.0], [s, c, 1.0]]).expect("a root");
        assert!((r - u).abs() < 1e-15 && !weak);
        // Nearly parallel rows, or a row tiny beside the other: weak.
        assert!(sin_cos_system(&[[1.0, 0.0, c], [1.0, 1e-4, c + 1e-4 * s]]).expect("a root").1);
        assert!(sin_cos_system(&[[1.0, 0.0, s], [0.0, 1e-4, 1e-4 * c]]).expect("a root").1);
        // Inconsistent rows (no angle satisfies both): weak.
        assert!(sin_cos_system(&[[1.0, 0.0, 0.9], [0.0, 1.0, 0.9]]).expect("a root").1);
    }

    #[test]
    fn roots_of_the_equation_types() {
        // 2 sin u + 0 cos u = 1 → u = π/6, 5π/6.
        let [a, b] = sin_cos_roots(2.0, 0.0, 1.0).unwrap();
        assert!((a - std::f64::consts::FRAC_PI_6).abs() < 1e-12);
        assert!((b - 5.0 * std::f64::consts::FRAC_PI_6).abs() < 1e-12);
        assert!(sin_cos_roots(1.0, 1.0, 2.0).is_none());
        let u = 0.7f64;
        let (x1, y1, x2, y2) = (1.5, -0.3, 0.2, 2.0);
        let w1 = x1 * u.sin() + y1 * u.cos();
        let w2 = x2 * u.sin() + y2 * u.cos();
        assert!((sin_cos_system(&[[x1, y1, w1], [x2, y2, w2]]).unwrap().0 - u).abs() < 1e-12);
        let [r1, r2] = quadratic_roots(1.0, -3.0, 2.0).unwrap();
        assert!((r1 - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
        assert!(quadratic_roots(1.0, 0.0, 1.0).is_none());
    }
}
