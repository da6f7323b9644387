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

mod derive;
pub mod runtime;
mod solve;
mod task;

pub use crate::numeric::pose_error;

use crate::kinematics::{Kinematics, Transform};
use crate::numeric::Chain;
use crate::robot::{FrameRef, Robot};
use crate::sym::{Angle, Ctx, Family, Poly, Rat, Var, num};
use derive::{Deriver, Partial};
use nalgebra::Matrix4;
pub use task::{Axis, Goal, Task, combinations_from_tip};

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

/// A step's root in the form a textbook prints it, where its coefficients allow
/// ([`Solve::textbook`]). Each ratio is `num / den`, `den` a positive constant `1` when the
/// division comes out, else with a positive leading coefficient.
#[derive(Clone, Debug, PartialEq)]
pub enum Textbook {
    /// `u = num / den`: a prismatic unknown (`X u = W`).
    Value {
        /// The numerator.
        num: Poly,
        /// The denominator.
        den: Poly,
    },
    /// `cos u = num / den` (`X = 0` in `X sin u + Y cos u = W`): `u = ±acos(num / den)`.
    Cos {
        /// The numerator.
        num: Poly,
        /// The denominator.
        den: Poly,
    },
    /// `sin u = num / den` (`Y = 0`): `u = asin(num / den)` or `π - asin(num / den)`.
    Sin {
        /// The numerator.
        num: Poly,
        /// The denominator.
        den: Poly,
    },
    /// `u = atan2(s, c)`: a pair whose coefficients `X`, `Y` are constants (`s` and `c` are
    /// `sin u` and `cos u`).
    Atan2 {
        /// `sin u`.
        s: Poly,
        /// `cos u`.
        c: Poly,
    },
}

/// `num / den` with the division done when `den` is a constant, else `den`'s leading
/// coefficient made positive.
fn ratio(top: &Poly, den: &Poly) -> (Poly, Poly) {
    if let Some(k) = den.as_constant() {
        return (top.scale(&(num::one() / k)), Poly::constant(num::one()));
    }
    let negative = den.terms().next().is_some_and(|(_, k)| *k < num::zero());
    if negative { (top.neg(), den.neg()) } else { (top.clone(), den.clone()) }
}

impl Solve {
    /// The root in the form a textbook prints it, when the coefficients allow: `u = W / X` of
    /// a prismatic unknown; `cos u = W / Y` when `X` vanishes (`sin u = W / X` when `Y` does);
    /// `u = atan2(s, c)` for a pair with constant `X` and `Y`, `s` and `c` solved out
    /// (Cramer's rule). `None` for the general forms.
    pub fn textbook(&self) -> Option<Textbook> {
        match self {
            Solve::Linear { x, w, .. } => {
                let (num, den) = ratio(w, x);
                Some(Textbook::Value { num, den })
            }
            Solve::SinCos { x, y, w, .. } if x.is_zero() && !y.is_zero() => {
                let (num, den) = ratio(w, y);
                Some(Textbook::Cos { num, den })
            }
            Solve::SinCos { x, y, w, .. } if y.is_zero() && !x.is_zero() => {
                let (num, den) = ratio(w, x);
                Some(Textbook::Sin { num, den })
            }
            Solve::SinCosSystem { eqs } => {
                let (e1, e2) = (&eqs[0], &eqs[1]);
                let k = |p: &Poly| p.as_constant();
                let (x1, y1, x2, y2) = (k(&e1.x)?, k(&e1.y)?, k(&e2.x)?, k(&e2.y)?);
                let det = x1.clone() * &y2 - x2.clone() * &y1;
                if det == num::zero() {
                    return None;
                }
                let inv: Rat = num::one() / det;
                let s = e1.w.scale(&y2).sub(&e2.w.scale(&y1)).scale(&inv);
                let c = e2.w.scale(&x1).sub(&e1.w.scale(&x2)).scale(&inv);
                Some(Textbook::Atan2 { s, c })
            }
            _ => None,
        }
    }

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

    /// The equations a derivation shows in full: all of them, but only the pair of a
    /// [`Solve::SinCosSystem`] (its other equations are listed by source).
    pub fn shown_equations(&self) -> Vec<usize> {
        let mut eqs = self.equations();
        if matches!(self, Solve::SinCosSystem { .. }) {
            eqs.truncate(2);
        }
        eqs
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
    pub dim: u8,
}

/// One step of the derivation: the unknown `u_m` (`Var::Of(Family::SOLVED, m, 0)`) and how it is solved.
#[derive(Clone, Debug)]
pub struct Step {
    /// `m`: the unknown is `Var::Of(Family::SOLVED, m, 0)`.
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
    /// A free joint of a redundant arm ([`Analytic::free`]): its value is given.
    Given,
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
    /// The free joints of a redundant arm (0-based, increasing): given values, known quantities
    /// of the derivation like the parameters (their variables appear in the coefficients); the
    /// other joints are solved in closed form, every branch. Empty for six joints or fewer.
    pub free: Vec<usize>,
    /// Whether dhgen chose [`Analytic::free`] (the file has no `[ik] free`): the first choice
    /// in [`free_choices`]' order whose other joints have a closed form.
    pub chosen: bool,
    /// The second root of the last branching step, when it gives every later unknown from the
    /// first root's without solving them (a spherical wrist's `q5' = -q5`, `q4' = q4 + π`,
    /// `q6' = q6 + π`).
    pub mirror: Option<Mirror>,
}

/// A branching step whose second root carries the steps after it along: their equations at the
/// second root are those at the first (each up to its sign), with every unknown replaced by an
/// image of itself (`u`, `u + π`, `-u` or `π - u`), so the second branch is the first's images.
/// Proven on the equations, symbolically ([`Analytic::mirror`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    /// The branching step, by index in [`Analytic::steps`]: `X sin u + Y cos u = W` with `X = 0`
    /// (roots `u` and `-u`) or `Y = 0` (roots `u` and `π - u`); every later step has one solution.
    pub step: usize,
    /// The unknowns of that step and of the later ones, in step order, each with its value at the
    /// second root as an angle of its value at the first (`(5, -u5)`, `(4, u4 + π)`).
    pub images: Vec<(usize, Angle)>,
}

impl Mirror {
    /// `angle` (of the unknowns) at the second root: each unknown replaced by its image.
    pub fn image(&self, angle: &Angle) -> Angle {
        // Every image is of its own unknown only, so the replacements commute.
        self.images.iter().fold(angle.clone(), |a, (m, image)| a.subst(crate::symbols::solved(*m), image))
    }
}

impl Analytic {
    /// The number of solutions at most (the product of the branches).
    pub fn max_solutions(&self) -> usize {
        self.steps.iter().map(|s| s.solve.branches()).product()
    }

    /// The joint whose value the unknown `u` is by itself (`q4 = u4`, or a prismatic joint's
    /// `u_m`), not within a sum (`q4 = u124 - u1 - u2`).
    pub fn joint_of(&self, u: usize) -> Option<usize> {
        let alone = crate::symbols::solved_angle(u);
        self.joints.iter().position(|j| match j {
            JointValue::Angle(x) => *x == alone,
            JointValue::Prismatic(m) => *m == u,
            JointValue::Free | JointValue::Given => false,
        })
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
    Numeric(NoClosedForm),
}

/// Why a frame gets the numeric solver instead of a closed form. `Display` says it in English;
/// the report words it in its own language.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum NoClosedForm {
    /// No joint moves the frame.
    NoJoint,
    /// More than six joints move the frame: a redundant arm has no finite set of solutions.
    Redundant {
        /// How many joints move the frame.
        joints: usize,
    },
    /// Paul's method found no equation with a single unknown for these joints.
    NoSingleUnknown {
        /// The joints left unsolved, by name.
        joints: Vec<String>,
    },
    /// The plan did not find the joint values of random poses again.
    Missed {
        /// In how many of the poses.
        misses: usize,
        /// Of how many.
        of: usize,
    },
    /// The parameters do not evaluate to a numeric table.
    Unevaluable,
    /// Six revolute joints, no three consecutive axes meeting in a point or parallel (Pieper's
    /// condition, which every arm Paul's method solves meets): a general 6R arm.
    NotPieper,
    /// A redundant arm for which no choice of free joints tried leaves a closed form.
    NoFreeJoints {
        /// How many joints move the frame.
        joints: usize,
        /// The choices tried (each its joints' names, space-separated).
        tried: Vec<String>,
    },
}

impl std::fmt::Display for NoClosedForm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoClosedForm::NoJoint => write!(f, "no joint moves this frame"),
            NoClosedForm::Redundant { joints } => {
                write!(f, "{joints} joints move this frame: a redundant arm has no finite set of solutions")
            }
            NoClosedForm::NoSingleUnknown { joints } => write!(
                f,
                "no equation with a single unknown is left for {} (not a family Paul's method solves)",
                joints.join(", ")
            ),
            NoClosedForm::Missed { misses, of } => {
                write!(f, "the closed form missed the original joint values in {misses} of {of} random poses")
            }
            NoClosedForm::Unevaluable => write!(f, "the parameters do not evaluate"),
            NoClosedForm::NotPieper => {
                write!(f, "six revolute joints, and no three consecutive axes meet in a point or are parallel")
            }
            NoClosedForm::NoFreeJoints { joints, tried } => write!(
                f,
                "{joints} joints move this frame, and no free joint tried ({}) leaves the others a closed form",
                tried.join(", ")
            ),
        }
    }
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
    /// Raghavan and Roth's elimination, for six revolute joints without a closed form: every
    /// real solution, before the numeric solver's restarts (which then only run where it
    /// degenerates).
    pub elimination: Option<Elimination>,
    /// Why six revolute joints left to solve get no closed form, in words, where the geometry
    /// says it ([`pieper_obstacle`]): `d6 = 0.00035 keeps axes 5, 6, 7 from meeting`.
    pub obstacle: Option<String>,
    /// What of the frame's pose this solves for ([`Ik::derive_task`]): [`Task::Pose`] but for a
    /// task's own derivation.
    pub task: Task,
    /// A position and a direction solved as a pose ([`Completion`]), where a joint turns the
    /// frame about that axis alone.
    pub completion: Option<Completion>,
    /// The joints a numeric solver keeps at their values in `q0`: those given (`dhgen ik
    /// --free`) where neither a closed form nor an elimination is left in the others.
    pub held: Vec<usize>,
}

/// How a position and a direction are solved where one joint turns the frame about the
/// direction's axis without moving its origin (a wrist's roll about the tool's axis, an offset
/// wrist's as a spherical one's): the direction completed to a rotation
/// ([`runtime::ik_complete_pose`]) is a pose the arm reaches whenever it reaches the task (that
/// joint absorbs the choice), so the pose's closed form ([`Ik::method`]) gives every branch, and
/// that joint then takes its given value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    /// The joint (0-based) that turns the frame about the axis.
    pub joint: usize,
    /// The joints the task leaves free: the pose's own and [`Completion::joint`], increasing.
    pub free: Vec<usize>,
}

/// The general 6R inverse kinematics by Raghavan and Roth's elimination
/// ([`runtime::ik_general_6r`], the same source in `dhgen ik` and the generated modules): every
/// real solution (up to 16), each candidate checked against the forward model. It needs the arm
/// as `T(0,n) = B0 Rz(q1) B1 Rz(q2) ... Rz(qn) Bn`: each joint's turn about the `z` axis of a
/// frame, between constant factors. On a 7R arm one joint is given ([`Elimination::free`]): its
/// turn is folded into the factors around it (`B(k-1) Rz(qk) Bk`, in terms of its variable), which
/// leaves six.
#[derive(Clone, Debug)]
pub struct Elimination {
    /// `B0 ... B6`, in terms of the parameters (and of the free joints' variables): the standard
    /// convention's `B0 = I`, `Bi = Rz(θi) Tz(di) Tx(ai) Rx(αi)` (the joint's constant offset
    /// `θi` in it); the modified convention's `B0 = Rx(α0) Tx(a0) Rz(θ1)`,
    /// `Bi = Tz(di) Rx(αi) Tx(ai) Rz(θi+1)`, `Bn = Tz(dn)`; a free joint's `B(k-1) Rz(qk) Bk` as one.
    pub factors: Vec<Transform>,
    /// The joint the elimination starts from (0: the first of [`Elimination::joints`]): the first
    /// whose order does not degenerate at a random pose. The Jaco's second and third axes are
    /// parallel, and its equations taken from joints 1 to 5 are dependent; from joint 6
    /// (`order = 5`) they are not.
    pub order: usize,
    /// The six joints solved (0-based, increasing): `0..6` on a 6R arm, the others than
    /// [`Elimination::free`] on a 7R arm.
    pub joints: Vec<usize>,
    /// The given joints (0-based, increasing): empty on a 6R arm.
    pub free: Vec<usize>,
    /// How many of the poses of random joint vectors (of [`Elimination::TRIALS`]) the candidates
    /// missed: the conditioning by which dhgen picks a 7R arm's free joint (fewest first).
    pub misses: usize,
    /// Whether dhgen chose [`Elimination::free`] (the file has no `[ik] free`): the fewest
    /// misses of [`free_choices`].
    pub chosen: bool,
}

impl Elimination {
    /// The random poses `Elimination::derive` checks the elimination on.
    pub const TRIALS: usize = 8;

    /// The elimination of the six revolute joints but `free` among `0..link` that move a frame on
    /// link `link`, or `None` for another arm, or when it misses the joint values of random poses
    /// (a geometry where the elimination degenerates).
    pub(crate) fn derive(kin: &mut Kinematics, link: usize, free: &[usize]) -> Option<Elimination> {
        use crate::robot::{Convention, JointKind};
        if link < 6
            || link - free.len() != 6
            || free.iter().any(|&k| k >= link)
            || kin.robot.joints[..link].iter().any(|j| j.kind != JointKind::Revolute)
        {
            return None;
        }
        let (zero, none) = (Poly::zero(), Angle::zero());
        let rows: Vec<_> = kin.rows[..link].to_vec();
        let theta = |i: usize| rows[i].theta.sub(&Angle::joint(i));
        let conv = kin.robot.convention;
        let dh = |ctx: &mut Ctx, a: &Poly, alpha: &Angle, d: &Poly, theta: &Angle| {
            crate::kinematics::dh_transform(ctx, conv, a, alpha, d, theta)
        };
        let mut factors = Vec::with_capacity(link + 1);
        match conv {
            Convention::Standard => {
                factors.push(Transform::identity());
                for (i, r) in rows.iter().enumerate() {
                    factors.push(dh(&mut kin.ctx, &r.a, &r.alpha, &r.d, &theta(i)));
                }
            }
            Convention::Modified => {
                let r0 = &rows[0];
                factors.push(dh(&mut kin.ctx, &r0.a, &r0.alpha, &zero, &theta(0)));
                for i in 0..link {
                    let tz = dh(&mut kin.ctx, &zero, &none, &rows[i].d, &none);
                    factors.push(match rows.get(i + 1) {
                        Some(next) => tz.mul(&dh(&mut kin.ctx, &next.a, &next.alpha, &zero, &theta(i + 1))),
                        None => tz,
                    });
                }
            }
        }
        // A free joint k (0-based) turns between factors k and k + 1: the three become one.
        for &k in free.iter().rev() {
            let turn = dh(&mut kin.ctx, &zero, &none, &zero, &Angle::joint(k));
            let after = factors.remove(k + 1);
            factors[k] = factors[k].mul(&turn).mul(&after);
        }
        let factors = factors.iter().map(|t| kin.simplify(t)).collect();
        let joints = (0..link).filter(|i| !free.contains(i)).collect();
        let mut e = Elimination { factors, order: 0, joints, free: free.to_vec(), misses: 0, chosen: false };
        let params = kin.robot.defaults();
        let chain = Chain::new(&kin.robot, &params).ok()?;
        // The first order that does not degenerate at a random pose, then the check.
        let mut out = [[0.0; 6]; 24];
        let (q, link_pose) = random_pose(&chain, &kin.robot, link, &mut derive::Rng(0x0de7_a11e_d000_0006))?;
        let b = e.factors_at(&kin.ctx, &params, &q);
        (_, e.order) = runtime::ik_general_6r(&b, &link_pose, chain.scale(), 0, &mut out)?;
        e.misses = e.missed_random_poses(&kin.ctx, &chain, &kin.robot, &params, link)?;
        // A random q near a singularity may be missed by rounding: two misses are not chance.
        (e.misses <= 1).then_some(e)
    }

    /// The factors at the parameters `params`, the free joints at their values in `q` (one value
    /// a joint).
    pub fn factors_at(&self, ctx: &Ctx, params: &[f64], q: &[f64]) -> [[[f64; 4]; 4]; 7] {
        let env = |v: Var| match v {
            Var::Param(k) => params[k],
            Var::Joint(i) => q.get(i).copied().unwrap_or(f64::NAN),
            _ => f64::NAN,
        };
        std::array::from_fn(|i| self.factors[i].eval(ctx, &env))
    }

    /// The candidates ([`runtime::ik_general_6r`]) for the pose `link_pose` of the last link frame
    /// that moves the target in frame 0, the free joints at their values in `q0`, each the whole
    /// joint vector (`q0`'s values but at [`Elimination::joints`]); or `None` where the
    /// elimination degenerates.
    pub fn candidates(
        &self,
        ctx: &Ctx,
        params: &[f64],
        link_pose: &[[f64; 4]; 4],
        scale: f64,
        q0: &[f64],
    ) -> Option<Vec<Vec<f64>>> {
        let mut out = [[0.0; 6]; 24];
        let b = self.factors_at(ctx, params, q0);
        let (n, _) = runtime::ik_general_6r(&b, link_pose, scale, self.order, &mut out)?;
        Some(
            out[..n]
                .iter()
                .map(|c| {
                    let mut q = q0.to_vec();
                    for (&j, v) in self.joints.iter().zip(c) {
                        q[j] = *v;
                    }
                    q
                })
                .collect(),
        )
    }

    /// How many of [`Elimination::TRIALS`] poses of random joint vectors the candidates miss
    /// (the free joints at the vector's values); `None` when a pose cannot be computed.
    fn missed_random_poses(
        &self,
        ctx: &Ctx,
        chain: &Chain,
        robot: &Robot,
        params: &[f64],
        link: usize,
    ) -> Option<usize> {
        let (scale, revolute) = (chain.scale(), robot.revolute_mask());
        let mut rng = derive::Rng(0x6e11_4a7c_90d2_33b1);
        let mut misses = 0;
        for _ in 0..Self::TRIALS {
            let (q, link_pose) = random_pose(chain, robot, link, &mut rng)?;
            let hit = self
                .candidates(ctx, params, &link_pose, scale, &q)
                .is_some_and(|c| c.iter().any(|s| runtime::ik_same(&s[..link], &q[..link], &revolute[..link], scale)));
            misses += usize::from(!hit);
        }
        Some(misses)
    }
}

/// A random joint vector of `robot` (within the limits) and the pose of link frame `link` there.
fn random_pose(chain: &Chain, robot: &Robot, link: usize, rng: &mut derive::Rng) -> Option<(Vec<f64>, [[f64; 4]; 4])> {
    let q = derive::random_q(robot, rng);
    let pose = chain.frame(&q, &FrameRef::Link(link))?;
    Some((q, std::array::from_fn(|i| std::array::from_fn(|j| pose[(i, j)]))))
}

/// The target pose as symbols, one an entry of its 3×4 upper part (`r11 ... pz`, [`Family::POSE`]).
fn pose_symbols(kin: &mut Kinematics) -> Transform {
    Transform {
        r: std::array::from_fn(|i| std::array::from_fn(|j| kin.ctx.var(Var::Of(Family::POSE, 4 * i + j, 0)))),
        p: std::array::from_fn(|i| kin.ctx.var(Var::Of(Family::POSE, 4 * i + 3, 0))),
    }
}

/// How the pose of a fixed frame in frame 0 gives the joints, for a frame other than the one
/// [`Ik::derive`] solves ([`FrameIk::derive`]).
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant, reason = "one a fixed frame, built once a model")]
pub enum FrameIk {
    /// The frame is fixed to the last link, as the end frame is: its pose gives the end frame's,
    /// which the model's [`Ik`] solves. This is the end frame's pose as that solver takes it (in
    /// the world when the file has a `[base]`, `base · X · T(F,n) · T(n,end)`) in terms of the
    /// frame's pose `X` in frame 0 ([`Family::POSE`] and the parameters).
    End(Transform),
    /// The frame is fixed to an earlier link: its own inverse kinematics, the pose in frame 0
    /// ([`Ik::derive_for`]). The joints past its link keep `q0`'s values.
    Own(Ik),
}

impl FrameIk {
    /// The inverse kinematics of the fixed frame `frame` from its pose in frame 0; `None` for the
    /// end frame itself (the model's [`Ik`]) and for a frame no joint moves.
    ///
    /// # Panics
    /// When `frame` is not a frame of the robot.
    pub fn derive(kin: &mut Kinematics, frame: &FrameRef) -> Option<FrameIk> {
        let end = kin.robot.end_frame();
        let (link, local) = kin.from_link(frame);
        if *frame == end || link == 0 {
            return None;
        }
        if link < kin.dof() {
            return Some(FrameIk::Own(Ik::derive_for(kin, frame, false)));
        }
        let (_, to_end) = kin.from_link(&end);
        let mut u = pose_symbols(kin).mul(&local.inverse()).mul(&to_end);
        if let Some(b) = kin.base.clone() {
            u = b.mul(&u);
        }
        Some(FrameIk::End(kin.simplify(&u)))
    }

    /// The solver of this frame's pose `target` (in frame 0) and the pose to give it: `end` (the
    /// model's [`Ik`]) with the end frame's pose for [`FrameIk::End`], the frame's own solver
    /// and `target` for [`FrameIk::Own`]. `params` holds the parameters in the file's order.
    pub fn solver<'a>(
        &'a self,
        end: &'a Ik,
        ctx: &Ctx,
        target: &Matrix4<f64>,
        params: &[f64],
    ) -> (&'a Ik, Matrix4<f64>) {
        match self {
            FrameIk::End(t) => {
                let env = |v: Var| match v {
                    Var::Of(Family::POSE, k, 0) => target[(k / 4, k % 4)],
                    Var::Param(k) => params[k],
                    _ => f64::NAN,
                };
                let m = Matrix4::from_fn(|i, j| match (i, j) {
                    (3, 3) => 1.0,
                    (3, _) => 0.0,
                    (_, 3) => ctx.eval(&t.p[i], &env),
                    _ => ctx.eval(&t.r[i][j], &env),
                });
                (end, m)
            }
            FrameIk::Own(ik) => (ik, *target),
        }
    }

    /// The closed form of a frame on an earlier link, when it gives every joint that moves the
    /// frame (no free joints); `None` for a frame on the last link ([`FrameIk::End`]) and for one
    /// without such a closed form.
    pub fn own_closed_form(&self) -> Option<&Analytic> {
        match self {
            FrameIk::Own(Ik { method: Method::Analytic(a), .. }) if a.free.is_empty() => Some(a),
            _ => None,
        }
    }
}

/// The sets of free joints dhgen tries on a redundant arm of `link` joints when the file names
/// none, in order: one free joint, nearest the tip first (`q7`, then `q6`, ... `q1`), for
/// seven joints. The first whose other joints have a closed form is taken; where none has, the
/// one whose general 6R elimination ([`Elimination`]) misses fewest random poses. A longer arm gets
/// none (its combinations grow too fast to try: 28 for eight joints, 906192 for 32): its file
/// names them with `[ik] free`, else it is solved numerically.
pub fn free_choices(link: usize) -> Vec<Vec<usize>> {
    if link != 7 {
        return Vec::new();
    }
    (0..link).rev().map(|i| vec![i]).collect()
}

/// What keeps the revolute joints `0..link` but `free` from Pieper's condition, in words: of the
/// windows of three consecutive joints (none given between them), the one nearest to meeting in
/// a point, and the DH lengths (at the default parameters) that keep its axes apart
/// (`d6 = 0.00035 keeps axes 5, 6, 7 from meeting`). `None` when there is no such window, or one
/// meets.
pub fn pieper_obstacle(robot: &Robot, link: usize, free: &[usize]) -> Option<String> {
    obstacle_sized(robot, link, free).map(|(_, text)| text)
}

/// [`pieper_obstacle`] with the sum of the lengths it names.
fn obstacle_sized(robot: &Robot, link: usize, free: &[usize]) -> Option<(f64, String)> {
    use crate::robot::JointKind;
    if pieper(robot, link, free) {
        return None;
    }
    let params = robot.defaults();
    let scope = robot.scope();
    let value = |f| scope.value(f, &params).ok();
    let modified = robot.convention == crate::robot::Convention::Modified;
    let mut best: Option<(f64, String)> = None;
    for i in 0..link.saturating_sub(2) {
        let w = [i, i + 1, i + 2];
        if w.iter().any(|j| free.contains(j) || robot.joints[*j].kind != JointKind::Revolute) {
            continue;
        }
        // The lengths between the axes: the common normals' (a) on either side of the middle
        // axis, and the offset along it between them (d); named as the table's rows name them.
        let (a_first, a_second) = if modified { (i + 1, i + 2) } else { (i, i + 1) };
        let lengths = [
            (format!("a{}", i + 1), robot.joints.get(a_first).map(|j| &j.a)),
            (format!("a{}", i + 2), robot.joints.get(a_second).map(|j| &j.a)),
            (format!("d{}", i + 2), Some(&robot.joints[i + 1].d)),
        ];
        let mut named = Vec::new();
        let mut size = 0.0;
        for (name, f) in lengths {
            let Some(v) = f.and_then(value) else { continue };
            if v.abs() > 1e-12 {
                named.push(format!("{name} = {v}"));
                size += v.abs();
            }
        }
        if named.is_empty() {
            continue;
        }
        let verb = if named.len() == 1 { "keeps" } else { "keep" };
        let text = format!("{} {verb} axes {}, {}, {} from meeting", named.join(" and "), i + 1, i + 2, i + 3);
        if best.as_ref().is_none_or(|(b, _)| size < *b) {
            best = Some((size, text));
        }
    }
    best
}

/// Whether the joints `0..link` but `free`, all revolute, have three consecutive axes that meet
/// in a point or are parallel, at a random configuration (the free joints turned too). Any
/// prismatic joint among them: `true` (the derivation decides).
fn pieper(robot: &Robot, link: usize, free: &[usize]) -> bool {
    use crate::robot::JointKind;
    use nalgebra::Vector3;
    let rest: Vec<usize> = (0..link).filter(|i| !free.contains(i)).collect();
    if rest.iter().any(|&i| robot.joints[i].kind != JointKind::Revolute) {
        return true;
    }
    let Ok(chain) = Chain::new(robot, &robot.defaults()) else { return true };
    let q: Vec<f64> = (0..robot.dof()).map(|i| 0.3 + 0.37 * i as f64).collect();
    let tol = 1e-9 * chain.scale();
    let axis = |i: usize| {
        let t = chain.frame(&q, &FrameRef::Link(chain.axis_frame(i))).expect("a link frame");
        (Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]), Vector3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]))
    };
    let axes: Vec<(Vector3<f64>, Vector3<f64>)> = rest.iter().map(|&i| axis(i)).collect();
    let parallel = |a: &Vector3<f64>, b: &Vector3<f64>| a.cross(b).norm() < 1e-9;
    // The point where two lines meet, if they do.
    let meet = |(p1, d1): &(Vector3<f64>, Vector3<f64>), (p2, d2): &(Vector3<f64>, Vector3<f64>)| {
        let n = d1.cross(d2);
        if n.norm() < 1e-9 || (p2 - p1).dot(&n).abs() / n.norm() > tol {
            return None;
        }
        // p1 + s d1 = p2 + t d2: s from the component along (d2 × n).
        let s = (p2 - p1).dot(&d2.cross(&n)) / n.norm_squared();
        Some(p1 + d1 * s)
    };
    let on = |x: &Vector3<f64>, (p, d): &(Vector3<f64>, Vector3<f64>)| (x - p).cross(d).norm() < tol;
    axes.windows(3).any(|w| {
        (parallel(&w[0].1, &w[1].1) && parallel(&w[1].1, &w[2].1)) || meet(&w[0], &w[1]).is_some_and(|x| on(&x, &w[2]))
    })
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
    /// `"analytic"`, `"elimination"` (every real solution of a general 6R arm, [`Elimination`])
    /// or `"numeric"`.
    pub method: &'static str,
    /// How far the solutions' poses are from the target, the largest over [`Solutions::solutions`]
    /// (rounding for a reachable pose; an arm with fewer than six joints given a rotation it
    /// cannot take reaches the position and the nearest rotation it can).
    pub residual: Residual,
    /// How far the target's rotation was off orthonormal before it was projected onto the
    /// nearest rotation ([`ORTHONORMAL`]); rounding size for an exact one.
    pub projected: f64,
}

/// How far a pose reached is from the pose asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Residual {
    /// The distance between the frame's origins, in the robot's length unit.
    pub position: f64,
    /// The angle of the rotation between the frames, in radians.
    pub orientation: f64,
}

impl Residual {
    /// The residual of the pose `reached` against `target` ([`runtime::ik_residual`]).
    pub fn of(reached: &Matrix4<f64>, target: &Matrix4<f64>) -> Residual {
        let a = |m: &Matrix4<f64>| -> [[f64; 4]; 4] { std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])) };
        let (position, orientation) = runtime::ik_residual(&a(reached), &a(target));
        Residual { position, orientation }
    }

    /// The larger of each part.
    pub fn max(self, other: Residual) -> Residual {
        Residual { position: self.position.max(other.position), orientation: self.orientation.max(other.orientation) }
    }
}

/// A target whose rotation is off orthonormal by at most this (the largest entry of `RᵀR - I`)
/// is projected onto the nearest rotation, in `dhgen ik`, [`Ik::solve`] and the generated `ik`
/// alike; beyond it, the target is no pose (the CLI refuses it, the generated `ik` returns no
/// solution).
pub const ORTHONORMAL: f64 = 1e-3;

/// The iterations of [`runtime::ik_closest`] from each candidate of an arm with fewer than six
/// joints whose pose it does not reproduce.
pub const CLOSEST_ITERATIONS: usize = 30;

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

/// The numeric solver's budget: Levenberg-Marquardt from `q0`, then from at most this many more
/// seeds ([`runtime::ik_seed`]: a Halton sequence over the joint limits), in passes of
/// [`runtime::IK_PASS`] seeds (`q0`'s included): the search ends after the first pass that found
/// a solution. Every distinct solution found is kept (up to [`NUMERIC_MAX`]), nearest to `q0`
/// first.
pub const RESTARTS: usize = 48;

/// The most distinct solutions the numeric solver keeps (before the copies by whole turns inside
/// wide limits): a general 6R arm has up to 16; a redundant arm, a continuum.
pub const NUMERIC_MAX: usize = 16;

/// The free joints' search of a redundant arm without given free values
/// ([`runtime::ik_free_search`]): steps of the limits' span divided by this, outward from `q0`'s
/// values, at most `2 SWEEP + 1` closed forms, until one gives a solution within the limits.
pub const SWEEP: usize = 64;

/// The iterations of each run of the numeric solver (the first, from `q0`, has 200).
pub const RESTART_ITERATIONS: usize = 60;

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
        let (link, _) = kin.from_link(frame);
        if link <= 6 {
            return Ik::derive_free(kin, frame, world, &[]);
        }
        // A redundant arm: the file's free joints, else the first choice that works.
        let given = kin.robot.ik_free.clone().filter(|f| f.len() + 6 == link && f.iter().all(|&i| i < link));
        if let Some(f) = given {
            return Ik::derive_free(kin, frame, world, &f);
        }
        let choices = free_choices(link);
        if choices.is_empty() {
            return Ik::derive_free(kin, frame, world, &[]);
        }
        let tried: Vec<String> = choices
            .iter()
            .map(|f| f.iter().map(|&i| kin.robot.joints[i].name.clone()).collect::<Vec<_>>().join(" "))
            .collect();
        for free in &choices {
            // Paul's method solves six revolute joints when three consecutive axes meet or are
            // parallel (Pieper's arms); a choice without them is not worth a derivation.
            if !pieper(&kin.robot, link, free) {
                continue;
            }
            let mut ik = Ik::derive_free(kin, frame, world, free);
            if let Method::Analytic(a) = &mut ik.method {
                a.chosen = true;
                return ik;
            }
        }
        // No closed form: the free joint whose remaining 6R arm the elimination solves best (the
        // fewest misses at random poses, the first in `free_choices`' order of those).
        let mut ik = Ik::derive_free(kin, frame, world, &[]);
        ik.method = Method::Numeric(NoClosedForm::NoFreeJoints { joints: link, tried });
        for free in &choices {
            if let Some(mut e) = Elimination::derive(kin, link, free) {
                e.chosen = true;
                if ik.elimination.as_ref().is_none_or(|b| e.misses < b.misses) {
                    ik.elimination = Some(e);
                }
            }
        }
        // What keeps the closed form away: the smallest lengths in the way over every choice
        // (a vendor's sub-millimetre offset at the wrist, not the shoulder's real one).
        ik.obstacle = choices
            .iter()
            .filter_map(|f| obstacle_sized(&kin.robot, link, f))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, text)| text);
        ik
    }

    /// The inverse kinematics of frame `frame` (its pose in the world or in frame 0, as
    /// [`Ik::derive_for`]) with the joints `free` (0-based, increasing) given: a closed form in
    /// the others where Paul's method gives one, else, for six revolute joints left, the
    /// elimination ([`Elimination`]), else the numeric solver. `dhgen ik --free` derives it for
    /// a choice other than the model's.
    ///
    /// # Panics
    /// When `frame` is not a frame of the robot.
    pub fn derive_with(kin: &mut Kinematics, frame: &FrameRef, world: bool, free: &[usize]) -> Ik {
        let mut free = free.to_vec();
        free.sort_unstable();
        free.dedup();
        Ik::derive_free(kin, frame, world, &free)
    }

    /// [`Ik::derive_for`] with the joints `free` given (six joints or fewer left to solve).
    fn derive_free(kin: &mut Kinematics, frame: &FrameRef, world: bool, free: &[usize]) -> Ik {
        let (link, local) = kin.from_link(frame);
        let world = world && kin.base.is_some();
        let mut u = pose_symbols(kin).mul(&local.inverse());
        if world {
            let b = kin.base.clone().expect("checked");
            u = b.inverse().mul(&u);
        }
        let target = kin.simplify(&u);
        let method = if link == 0 {
            Method::Numeric(NoClosedForm::NoJoint)
        } else if link - free.len() > 6 {
            Method::Numeric(NoClosedForm::Redundant { joints: link })
        } else if link - free.len() == 6 && !pieper(&kin.robot, link, free) {
            // Not worth a derivation (with irrational angles, minutes of it).
            Method::Numeric(NoClosedForm::NotPieper)
        } else {
            // Paul's method on the forward equations; where it finds no single unknown, again
            // with the positions of the origins in the frames further out too.
            let derived = match Deriver::new(kin, link, &target, free, false, None).run() {
                Err(NoClosedForm::NoSingleUnknown { .. }) => Deriver::new(kin, link, &target, free, true, None).run(),
                other => other,
            };
            match derived {
                Ok(a) => {
                    let mut ik = Ik {
                        frame: frame.clone(),
                        world,
                        link,
                        target: target.clone(),
                        method: Method::Analytic(a),
                        elimination: None,
                        obstacle: None,
                        task: Task::Pose,
                        completion: None,
                        held: Vec::new(),
                    };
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
        let obstacle = match method {
            Method::Numeric(NoClosedForm::NotPieper) => pieper_obstacle(&kin.robot, link, free),
            _ => None,
        };
        let mut ik = Ik {
            frame: frame.clone(),
            world,
            link,
            target,
            method,
            elimination: None,
            obstacle,
            task: Task::Pose,
            completion: None,
            held: Vec::new(),
        };
        if matches!(ik.method, Method::Numeric(_)) {
            ik.elimination = Elimination::derive(kin, link, free);
        }
        ik
    }

    /// The closed form over the equations of a task that gives the pose's entries `known`
    /// (row-major, [`Task::known`]), with the joints `free` given; else the numeric solver.
    fn derive_partial(kin: &mut Kinematics, frame: &FrameRef, world: bool, free: &[usize], known: [bool; 12]) -> Ik {
        let (link, local) = kin.from_link(frame);
        let world = world && kin.base.is_some();
        let mut u = pose_symbols(kin);
        if world {
            let b = kin.base.clone().expect("checked");
            u = b.inverse().mul(&u);
        }
        let target = kin.simplify(&u);
        let partial = Partial { tail: local, frame: frame.clone(), known };
        let method = if link == 0 {
            Method::Numeric(NoClosedForm::NoJoint)
        } else {
            let derived = match Deriver::new(kin, link, &target, free, false, Some(&partial)).run() {
                Err(NoClosedForm::NoSingleUnknown { .. }) => {
                    Deriver::new(kin, link, &target, free, true, Some(&partial)).run()
                }
                other => other,
            };
            match derived {
                Ok(a) => Method::Analytic(a),
                Err(why) => Method::Numeric(why),
            }
        };
        let mut ik = Ik {
            frame: frame.clone(),
            world,
            link,
            target,
            method,
            elimination: None,
            obstacle: None,
            task: Task::Position,
            completion: None,
            held: Vec::new(),
        };
        if ik.is_analytic() {
            match ik.validate(kin) {
                Ok(_) => {}
                Err(why) => ik.method = Method::Numeric(why),
            }
        }
        ik
    }

    /// A solution's branch in words: the root taken at each branching step (`q1+ q3- q5+`), or
    /// `unique`, `elimination` or `numeric` ([`Ik::unbranched_label`]). Made of [`Ik::branch_unknowns`], as the
    /// generated `branch_label` is.
    pub fn branch_label(&self, robot: &Robot, branch: u32) -> String {
        let unknowns = self.branch_unknowns(robot);
        if unknowns.is_empty() {
            return self.unbranched_label().into();
        }
        unknowns
            .iter()
            .enumerate()
            .map(|(b, u)| format!("{u}{}", if branch >> b & 1 == 0 { '+' } else { '-' }))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The unknown of each branching step, as branch labels write it (`q1`, `q2+q3`): bit `b` of
    /// a branch is the root taken for the `b`-th (0: `+√`, 1: `-√`). Empty for a numeric solver.
    pub fn branch_unknowns(&self, robot: &Robot) -> Vec<String> {
        match &self.method {
            Method::Analytic(a) => a
                .branching_steps()
                .iter()
                .map(|s| crate::emit::names::angle_text(robot, &s.form).replace(' ', ""))
                .collect(),
            Method::Numeric(_) => Vec::new(),
        }
    }

    /// The label of every branch when there is no branching step: `unique` (closed form),
    /// `elimination` (a general 6R arm's, [`Elimination`]) or `numeric`.
    pub fn unbranched_label(&self) -> &'static str {
        match &self.method {
            Method::Analytic(_) => "unique",
            Method::Numeric(_) if self.elimination.is_some() => "elimination",
            Method::Numeric(_) => "numeric",
        }
    }

    /// Whether the closed form is available.
    pub fn is_analytic(&self) -> bool {
        matches!(self.method, Method::Analytic(_))
    }

    /// The pose of the target frame at `q`, as given to [`Ik::solve`].
    pub fn pose_of(&self, chain: &Chain, q: &[f64]) -> Matrix4<f64> {
        let t = chain.frame(q, &self.frame).expect("the frame exists");
        match (self.world, chain.base()) {
            (true, Some(b)) => b * t,
            _ => t,
        }
    }
}
