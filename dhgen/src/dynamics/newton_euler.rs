//! The symbolic inverse dynamics: the recursive Newton–Euler algorithm, customized as Khalil
//! and Kleinfinger do (SYMORO).
//!
//! Everything is written in the link frames, where the inertial data is given and where the
//! rotations `R(i-1,i)` have the joint's sine and cosine and the table's constants as entries:
//!
//! - forward, base to tip: the angular velocity `ω` and acceleration `ω̇` of each link, the
//!   acceleration `a` of its frame's origin (gravity enters as the base's acceleration `-g`),
//!   and `U = [ω̇]× + [ω]×[ω]×`, which gives the acceleration of any point of the link,
//!   `a + U r`;
//! - the wrench that moves each link so, at its frame's origin, from its standard inertial
//!   parameters (mass `M`, first moments `MS = M c`, inertia `J` about the origin): the force
//!   `F = M a + U MS` and the moment `N = J ω̇ + ω × J ω + MS × a`;
//! - backward, tip to base: the wrench `(f, n)` each joint carries, `f = F + R f'`,
//!   `n = N + R n' + P × R f'`, and the joint torque (or force) as its component on the joint's
//!   axis, plus the rotor's `Ia q̈` and the friction `Fv q̇ + Fs sign(q̇)`.
//!
//! For the modified convention the joint's axis is the link frame's own `z` through its origin,
//! which is fixed in the previous link (for a revolute joint): `a_i = R(a + U P)`. For the
//! standard convention it is the previous frame's `z` through the previous origin, and the
//! origin moves with the link: `a_i = R a + U_i p*` with `p* = (a, d sα, d cα)` (Luh, Walker
//! and Paul).
//!
//! Products and sums are expanded exactly, so a term that is zero is never formed (a `ω` with
//! a zero component costs nothing), and every quantity that is not a single factor is named
//! once ([`Family::TEMP`]), so nothing is expanded twice.

use crate::kinematics::Kinematics;
use crate::robot::{Convention, JointKind};
use crate::sym::{Ctx, Family, Poly, Var, num};

/// The dynamic model: `τ = M(q) q̈ + c(q, q̇) + g(q)`, each entry an exact expression of the
/// joint variables, their velocities and accelerations ([`Family::VELOCITY`],
/// [`Family::ACCELERATION`], [`Family::DIRECTION`] for the Coulomb friction) and the parameters,
/// through named intermediate symbols ([`Family::TEMP`], defined in the kinematics' context).
#[derive(Clone, Debug)]
pub struct DynamicModel {
    /// `τ(q, q̇, q̈)`, one a joint: the inverse dynamics, with the rotors and the friction.
    pub tau: Vec<Poly>,
    /// `g(q)`: the torques that hold the arm at rest.
    pub gravity: Vec<Poly>,
    /// `c(q, q̇) = τ(q, q̇, 0) − g(q)`: the Coriolis and centrifugal torques, and the friction.
    pub coriolis: Vec<Poly>,
    /// `M(q)`, row-major, symmetric (with the rotors' inertia on the diagonal).
    pub mass: Vec<Vec<Poly>>,
    /// `∂τ/∂q`, row `i` the torque of joint `i`, column `j` the joint `q_j`: the derivative of
    /// the recursion, each named quantity's derivative named in its turn
    /// ([`Ctx::diff_naming`](crate::sym::Ctx::diff_naming)), so that it is as long as `τ`'s.
    pub d_tau_dq: Vec<Vec<Poly>>,
    /// `∂τ/∂q̇`, as [`DynamicModel::d_tau_dq`] (the Coulomb friction's `sign(q̇)` counts as
    /// constant: its derivative is zero wherever it is defined).
    pub d_tau_dqd: Vec<Vec<Poly>>,
    /// `C(q, q̇)`, row-major: the Coriolis matrix of the Christoffel symbols of `M`, so that
    /// `C q̇` is the Coriolis and centrifugal torques (`c` without the friction) and `Ṁ − 2C`
    /// is skew-symmetric (passivity-based and adaptive control).
    pub coriolis_matrix: Vec<Vec<Poly>>,
    /// `h(q, q̇) = τ(q, q̇, 0) = c(q, q̇) + g(q)`: what the torques must overcome before they
    /// accelerate the arm (the forward dynamics solve `M q̈ = τ − h`).
    pub bias: Vec<Poly>,
    /// The intermediate symbols of `τ`'s recursion, in the order defined, with their names
    /// (`w2_z`, `F3_x`...): what a derivation prints.
    pub steps: Vec<(Var, String)>,
    /// `M`, `c` and `g` expanded and simplified, as a textbook prints them, when every entry
    /// stays within [`EXPANDED_TERMS`] terms (the seed's SCARA; not a 6R arm's).
    pub expanded: Option<Expanded>,
    /// `τ` with every standard inertial parameter a symbol ([`Family::STANDARD`], named by
    /// [`standard_name`]): the same recursion, for any inertial data.
    pub tau_standard: Vec<Poly>,
    /// The standard parameters' values, from the robot file's inertial data at the default
    /// parameters (`MS = M c`, `J` about the origin).
    pub standard_values: Vec<f64>,
    /// `τ = Y(q, q̇, q̈) β`: the regressor of the standard parameters, one row a joint, one
    /// column a parameter (`13` a link).
    pub regressor: Vec<Vec<Poly>>,
    /// The base parameters: the standard ones regrouped into a minimal set.
    pub base: BaseParameters,
}

impl DynamicModel {
    /// `[∂τ/∂q, ∂τ/∂q̇, C]` at a state and parameter values, evaluated from the model's
    /// expressions (those the generated `inverse_dynamics_derivatives` and `coriolis_matrix`
    /// compute), row `i` the torque of joint `i`.
    pub fn derivatives_at(
        &self,
        ctx: &crate::sym::Ctx,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        params: &[f64],
    ) -> [Vec<Vec<f64>>; 3] {
        let env = |v: Var| match v {
            Var::Joint(i) => q[i],
            Var::Param(k) => params[k],
            Var::Of(Family::VELOCITY, i, 0) => qd[i],
            Var::Of(Family::ACCELERATION, i, 0) => qdd[i],
            Var::Of(Family::DIRECTION, i, 0) => super::numeric::sign(qd[i]),
            _ => 0.0,
        };
        let all: Vec<&Poly> =
            self.d_tau_dq.iter().chain(&self.d_tau_dqd).chain(&self.coriolis_matrix).flatten().collect();
        let values = ctx.eval_many(&all, &env);
        let n = self.d_tau_dq.len();
        let rows = |m: &[f64]| m.chunks(n.max(1)).map(<[f64]>::to_vec).collect::<Vec<_>>();
        let (a, rest) = values.split_at(n * n);
        let (b, c) = rest.split_at(n * n);
        [rows(a), rows(b), rows(c)]
    }

    /// The structure of `M = L D Lᵀ` (`L` unit lower triangular, `D` diagonal), which the
    /// forward dynamics factor: `lower[i][k]` (for `k < i`) says whether `L[i][k]` can be
    /// other than zero. `M[i][k]` identically zero (joints whose axes are parallel or
    /// perpendicular in the right way: the SCARA's vertical stroke and its turning joints)
    /// leaves `L[i][k]` zero unless an earlier column fills it in (`L[i][j] L[k][j]` for some
    /// `j < k`): the factorization skips every zero.
    pub fn factor_structure(&self) -> Vec<Vec<bool>> {
        let n = self.mass.len();
        let mut lower = vec![vec![false; n]; n];
        for i in 0..n {
            for k in 0..i {
                lower[i][k] = !self.mass[i][k].is_zero() || (0..k).any(|j| lower[i][j] && lower[k][j]);
            }
        }
        lower
    }

    /// How many entries of `L` below its diagonal are zero whatever `q`
    /// ([`DynamicModel::factor_structure`]): those the factorization skips.
    pub fn factor_zeros(&self) -> usize {
        self.factor_structure().iter().enumerate().map(|(i, row)| row[..i].iter().filter(|x| !**x).count()).sum()
    }
}

/// The standard inertial parameters of a link, in Khalil's order and names.
pub const STANDARD: [&str; 13] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FV", "FS"];

/// The name of standard parameter `k` (`XX1`, ..., `FS1`, `XX2`, ...).
pub fn standard_name(k: usize) -> String {
    format!("{}{}", STANDARD[k % 13], k / 13 + 1)
}

/// The base inertial parameters: the independent columns of the regressor (in the order link
/// 1 to n, each link's parameters in [`STANDARD`]'s order, a column kept when it is not a
/// combination of the columns kept before it), found numerically by orthogonalizing the
/// regressor sampled at many states (Gautier's method). Each base parameter is its standard
/// parameter plus the combination of the dropped ones it absorbs (`ZZ1R = ZZ1 + IA1 + ...`);
/// a dropped parameter with no effect on `τ` is absorbed by none.
#[derive(Clone, Debug)]
pub struct BaseParameters {
    /// The standard parameter each base parameter starts from (an index of the regressor's
    /// columns).
    pub columns: Vec<usize>,
    /// Each base parameter's name: its standard parameter's, with `R` when it absorbs others.
    pub names: Vec<String>,
    /// What each absorbs: `(standard parameter, coefficient)` at the default parameters.
    pub absorbed: Vec<Vec<(usize, f64)>>,
    /// Each base parameter's value, from the robot file's inertial data.
    pub values: Vec<f64>,
    /// Each base parameter in the lengths: a combination of the standard parameters (symbols
    /// of [`Family::STANDARD`]) whose coefficients are the robot's parameters, from Khalil's
    /// grouping rules ([`super::grouping`]) and the numeric regrouping of what they leave;
    /// `None` where the two disagree at the default parameters (never seen: a test holds it on
    /// every robot with inertial data).
    pub symbolic: Vec<Option<Poly>>,
    /// Whether Khalil's rules alone give the minimal set (the numeric regrouping drops no
    /// parameter they keep): so with right-angle twists.
    pub by_rules: bool,
}

/// The most terms an entry of [`Expanded`] may have.
pub const EXPANDED_TERMS: usize = 24;

/// The dynamic model's `M`, `c` and `g` written out, without intermediate symbols.
#[derive(Clone, Debug)]
pub struct Expanded {
    /// `M(q)`, row-major.
    pub mass: Vec<Vec<Poly>>,
    /// `c(q, q̇)`.
    pub coriolis: Vec<Poly>,
    /// `g(q)`.
    pub gravity: Vec<Poly>,
}

/// A link's standard inertial parameters, in its link frame, and its joint's.
#[derive(Clone, Debug)]
struct Body {
    mass: Poly,
    /// `M c`.
    ms: [Poly; 3],
    /// About the frame's origin, symmetric.
    j: [[Poly; 3]; 3],
    motor: Poly,
    viscous: Poly,
    coulomb: Poly,
}

type V3 = [Poly; 3];

fn zero3() -> V3 {
    [Poly::zero(), Poly::zero(), Poly::zero()]
}

fn add3(a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| a[i].add(&b[i]))
}

pub(super) fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

pub(super) fn mat_vec(m: &[[Poly; 3]; 3], v: &V3) -> V3 {
    std::array::from_fn(|i| (0..3).fold(Poly::zero(), |acc, k| acc.add(&m[i][k].mul(&v[k]))))
}

pub(super) fn transpose(m: &[[Poly; 3]; 3]) -> [[Poly; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i].clone()))
}

pub(super) fn dot(a: &V3, b: &V3) -> Poly {
    (0..3).fold(Poly::zero(), |acc, k| acc.add(&a[k].mul(&b[k])))
}

/// `(0, 0, x)`.
fn along_z(x: &Poly) -> V3 {
    [Poly::zero(), Poly::zero(), x.clone()]
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// What one pass of the recursion is given: the joints' velocities and accelerations (symbols,
/// or 0 and 1 for the columns of `M`) and gravity.
struct Inputs {
    qd: Vec<Poly>,
    qdd: Vec<Poly>,
    gravity: V3,
}

/// The derivation's state: the context it names its symbols in.
struct Ne<'a> {
    ctx: &'a mut Ctx,
    next: usize,
    /// Whether the names are recorded (for `τ`, which the derivation prints).
    record: bool,
    steps: Vec<(Var, String)>,
    /// The symbol already named for a value: a quantity met twice (the passes' equal
    /// quantities, or one and its opposite) is named once.
    named: std::collections::HashMap<Poly, Poly>,
}

impl Ne<'_> {
    /// `p` itself when it is a constant or one factor (`c2`, `-qd1`, `0.3`), else a new named
    /// symbol defined as `p`.
    fn name(&mut self, label: impl FnOnce() -> String, p: Poly) -> Poly {
        if p.is_simple() {
            return p;
        }
        if let Some(s) = self.named.get(&p) {
            return s.clone();
        }
        if let Some(s) = self.named.get(&p.neg()) {
            return s.neg();
        }
        let v = Var::Of(Family::TEMP, self.next, 0);
        self.next += 1;
        if self.record {
            self.steps.push((v, label()));
        }
        let s = self.ctx.define(v, p.clone());
        self.named.insert(p, s.clone());
        s
    }

    fn name3(&mut self, label: &str, link: usize, v: V3) -> V3 {
        let [x, y, z] = v;
        [
            self.name(|| format!("{label}{}_{}", link, AXES[0]), x),
            self.name(|| format!("{label}{}_{}", link, AXES[1]), y),
            self.name(|| format!("{label}{}_{}", link, AXES[2]), z),
        ]
    }

    /// `U = [ω̇]× + [ω]×[ω]×`, its entries named.
    fn u_matrix(&mut self, link: usize, w: &V3, dw: &V3) -> [[Poly; 3]; 3] {
        let sq: V3 = std::array::from_fn(|i| w[i].mul(&w[i]));
        let mut u: [[Poly; 3]; 3] = Default::default();
        for (i, row) in u.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                let value = if i == j {
                    // -(ω_k² + ω_l²) for the other two axes.
                    sq[(i + 1) % 3].add(&sq[(i + 2) % 3]).neg()
                } else {
                    // ω_i ω_j ∓ ω̇_k: [ω̇]× has -ω̇_z at (0, 1), +ω̇_y at (0, 2), -ω̇_x at (1, 2).
                    let k = 3 - i - j;
                    let sign = if (j + 3 - i) % 3 == 1 { -1 } else { 1 };
                    w[i].mul(&w[j]).add(&dw[k].scale(&num::int(sign)))
                };
                *e = self.name(|| format!("U{link}_{}{}", i + 1, j + 1), value);
            }
        }
        u
    }
}

/// Derives the dynamic model of `kin`'s robot, when a joint has inertial data (`None` when
/// none has).
pub fn derive(kin: &mut Kinematics) -> Option<DynamicModel> {
    let Kinematics { robot, ctx, links, rows, .. } = kin;
    if robot.joints.iter().all(|j| j.inertial.is_none()) {
        return None;
    }
    let bodies = bodies(robot);
    let gravity = robot.exact().gravity().clone();
    let n = robot.dof();
    let next = ctx.definitions().iter().filter(|(v, _)| matches!(v, Var::Of(Family::TEMP, _, 0))).count();
    let mut ne = Ne { ctx, next, record: true, steps: Vec::new(), named: Default::default() };
    let symbols = |ne: &mut Ne<'_>, f: fn(usize) -> Var| (0..n).map(|i| ne.ctx.var(f(i))).collect::<Vec<_>>();
    let (qd, qdd) = (symbols(&mut ne, crate::symbols::velocity), symbols(&mut ne, crate::symbols::acceleration));
    let zeros = vec![Poly::zero(); n];
    // τ, from the motion at (q, q̇, q̈) with gravity: the standard model and the regressor's
    // columns are computed from the same motion below.
    let full = Inputs { qd: qd.clone(), qdd, gravity: gravity.clone() };
    let motion = forward(&mut ne, robot, links, rows, &full);
    let tau = backward(&mut ne, robot, links, &motion, &bodies, &full);
    ne.record = false;
    let pass = |ne: &mut Ne<'_>, inputs: &Inputs| {
        let m = forward(ne, robot, links, rows, inputs);
        backward(ne, robot, links, &m, &bodies, inputs)
    };
    let gravity_torques = pass(&mut ne, &Inputs { qd: zeros.clone(), qdd: zeros.clone(), gravity: gravity.clone() });
    let coriolis = pass(&mut ne, &Inputs { qd: qd.clone(), qdd: zeros.clone(), gravity: zero3() });
    let bias = pass(&mut ne, &Inputs { qd: qd.clone(), qdd: zeros.clone(), gravity });
    let mut mass = vec![vec![Poly::zero(); n]; n];
    for k in 0..n {
        let mut e = zeros.clone();
        e[k] = Poly::one();
        let column = pass(&mut ne, &Inputs { qd: zeros.clone(), qdd: e, gravity: zero3() });
        for (i, x) in column.into_iter().enumerate().take(k + 1) {
            mass[k][i] = x.clone();
            mass[i][k] = x;
        }
    }
    // Every standard parameter a symbol: τ, and the regressor's columns (τ with one parameter
    // 1 and the others 0: τ is linear in them).
    let symbolic: Vec<Body> =
        (0..n).map(|j| Body::from_standard(|m| ne.ctx.var(Var::Of(Family::STANDARD, 13 * j + m, 0)))).collect();
    let tau_standard = backward(&mut ne, robot, links, &motion, &symbolic, &full);
    let mut regressor = vec![Vec::with_capacity(13 * n); n];
    for k in 0..13 * n {
        let unit: Vec<Body> =
            (0..n).map(|j| Body::from_standard(|m| if k == 13 * j + m { Poly::one() } else { Poly::zero() })).collect();
        let column = backward(&mut ne, robot, links, &motion, &unit, &full);
        for (row, x) in regressor.iter_mut().zip(column) {
            row.push(x);
        }
    }
    let standard_values = standard_values(ne.ctx, &bodies, &robot.defaults());
    let relations = super::grouping::relations(ne.ctx, robot);
    let rules = super::grouping::reduce(&relations, 13 * n);
    let grouped = super::grouping::grouped(ne.ctx, &rules, 13 * n);
    let base = base_parameters(ne.ctx, robot, &regressor, &standard_values, &grouped);
    // ∂τ/∂q and ∂τ/∂q̇, a column a variable, and the Christoffel symbols of M, every new
    // derivative a named quantity.
    let (d_tau_dq, d_tau_dqd, coriolis_matrix) = {
        let mut next = ne.next;
        let mut fresh = || {
            next += 1;
            Var::Of(Family::TEMP, next - 1, 0)
        };
        let taus: Vec<&Poly> = tau.iter().collect();
        let mut columns = |v: fn(usize) -> Var, fresh: &mut dyn FnMut() -> Var| -> Vec<Vec<Poly>> {
            let cols: Vec<Vec<Poly>> = (0..n).map(|j| ne.ctx.diff_naming(&taus, v(j), fresh)).collect();
            (0..n).map(|i| (0..n).map(|j| cols[j][i].clone()).collect()).collect()
        };
        let d_tau_dq = columns(Var::Joint, &mut fresh);
        let d_tau_dqd = columns(crate::symbols::velocity, &mut fresh);
        // C_ij = Σ_k Γ_ijk q̇_k, Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i): so that
        // C q̇ is the Coriolis and centrifugal torques and Ṁ − 2C is skew-symmetric.
        let entries: Vec<&Poly> = mass.iter().flatten().collect();
        let dm: Vec<Vec<Poly>> = (0..n).map(|k| ne.ctx.diff_naming(&entries, Var::Joint(k), &mut fresh)).collect();
        let half = num::ratio(1, 2);
        let c: Vec<Vec<Poly>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let mut sum = Poly::zero();
                        for (k, qdk) in qd.iter().enumerate() {
                            let gamma = dm[k][i * n + j].add(&dm[j][i * n + k]).sub(&dm[i][j * n + k]);
                            sum = sum.add(&gamma.mul(qdk));
                        }
                        sum.scale(&half)
                    })
                    .collect()
            })
            .collect();
        (d_tau_dq, d_tau_dqd, c)
    };
    let steps = ne.steps;
    let expanded = expand(ctx, &mass, &coriolis, &gravity_torques);
    Some(DynamicModel {
        tau,
        gravity: gravity_torques,
        coriolis,
        mass,
        bias,
        d_tau_dq,
        d_tau_dqd,
        coriolis_matrix,
        steps,
        expanded,
        tau_standard,
        standard_values,
        regressor,
        base,
    })
}

impl Body {
    /// The body of thirteen standard parameters, in [`STANDARD`]'s order.
    fn from_standard(mut s: impl FnMut(usize) -> Poly) -> Body {
        let (xx, xy, xz, yy, yz, zz) = (s(0), s(1), s(2), s(3), s(4), s(5));
        Body {
            j: [[xx, xy.clone(), xz.clone()], [xy, yy, yz.clone()], [xz, yz, zz]],
            ms: [s(6), s(7), s(8)],
            mass: s(9),
            motor: s(10),
            viscous: s(11),
            coulomb: s(12),
        }
    }

    /// Its thirteen standard parameters, in [`STANDARD`]'s order.
    fn standard(&self) -> [&Poly; 13] {
        let j = &self.j;
        let [mx, my, mz] = &self.ms;
        [
            &j[0][0],
            &j[0][1],
            &j[0][2],
            &j[1][1],
            &j[1][2],
            &j[2][2],
            mx,
            my,
            mz,
            &self.mass,
            &self.motor,
            &self.viscous,
            &self.coulomb,
        ]
    }
}

/// The standard parameters' values of the bodies, at these parameter values.
fn standard_values(ctx: &Ctx, bodies: &[Body], params: &[f64]) -> Vec<f64> {
    let env = crate::sym::values(&[], params);
    bodies.iter().flat_map(|b| b.standard().map(|p| ctx.eval(p, &env))).collect()
}

/// Whether standard parameter `k` is a friction coefficient (`FV`, `FS`).
pub fn is_friction(k: usize) -> bool {
    matches!(STANDARD[k % 13], "FV" | "FS")
}

/// How small a regressor column may be, relative to the largest, and still act on `τ`.
const NO_EFFECT: f64 = 1e-12;

/// How far from dependent a regressor column must be to be kept: its part orthogonal to the
/// columns kept before it, relative to its norm.
const INDEPENDENT: f64 = 1e-7;

/// The base parameters, from the regressor sampled at deterministic states spread over the
/// joints' ranges (a Halton sequence), at the default parameters.
fn base_parameters(
    ctx: &mut Ctx,
    robot: &crate::robot::Robot,
    regressor: &[Vec<Poly>],
    values: &[f64],
    grouped: &[Option<Poly>],
) -> BaseParameters {
    let n = regressor.len();
    let p = 13 * n;
    let params = robot.defaults();
    let samples = (3 * p).div_ceil(n).max(8);
    let limits = crate::numeric::bounds(&robot.joints.iter().map(|j| j.limits).collect::<Vec<_>>());
    let revolute: Vec<bool> = robot.revolute_mask();
    let (origin, mut q) = (vec![0.0; n], vec![0.0; n]);
    let entries: Vec<&Poly> = regressor.iter().flatten().collect();
    // Columns of W, the regressor stacked over the samples.
    let mut w = vec![Vec::with_capacity(samples * n); p];
    for s in 0..samples {
        // q: the numeric IK's restart seeds, spread over the limits (prismatic joints without
        // limits over ±0.5); q̇ and q̈ over ±2, on the next primes of the same Halton sequence.
        crate::ik::runtime::ik_seed(s + 1, &origin, &limits, &revolute, 0.5, &mut q);
        let h = |d: usize| crate::ik::runtime::ik_halton(s + 1, crate::ik::runtime::ik_prime(d)) * 2.0 - 1.0;
        let qd: Vec<f64> = (0..n).map(|i| 2.0 * h(n + i)).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 2.0 * h(2 * n + i)).collect();
        let env = |v: Var| match v {
            Var::Joint(i) => q[i],
            Var::Param(k) => params[k],
            Var::Of(Family::VELOCITY, i, 0) => qd[i],
            Var::Of(Family::ACCELERATION, i, 0) => qdd[i],
            Var::Of(Family::DIRECTION, i, 0) => qd[i].signum(),
            _ => 0.0,
        };
        let y = ctx.eval_many(&entries, &env);
        for (k, col) in w.iter_mut().enumerate() {
            col.extend((0..n).map(|row| y[row * p + k]));
        }
    }
    // Gram–Schmidt in column order (twice, for the rounding): kept columns and their
    // orthonormal basis.
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut columns = Vec::new();
    // A column this small beside the largest is rounding: a parameter with no effect (the
    // products of inertia of a link turning about a fixed axis, which is not one of its own).
    let largest = w.iter().map(|col| dot(col, col).sqrt()).fold(0.0, f64::max);
    for (k, col) in w.iter().enumerate() {
        let norm = dot(col, col).sqrt();
        if norm <= NO_EFFECT * largest {
            continue;
        }
        let mut r = col.clone();
        for _ in 0..2 {
            for b in &basis {
                let c = dot(&r, b);
                r.iter_mut().zip(b).for_each(|(x, y)| *x -= c * y);
            }
        }
        let rest = dot(&r, &r).sqrt();
        if rest > INDEPENDENT * norm {
            r.iter_mut().for_each(|x| *x /= rest);
            basis.push(r);
            columns.push(k);
        }
    }
    // Each dropped column as a combination of the kept ones: least squares, W_kept K = W_k.
    let rows = samples * n;
    let kept = nalgebra::DMatrix::from_fn(rows, columns.len(), |r, c| w[columns[c]][r]);
    let svd = kept.svd(true, true);
    let mut absorbed = vec![Vec::new(); columns.len()];
    for k in (0..p).filter(|k| !columns.contains(k)) {
        if dot(&w[k], &w[k]).sqrt() <= NO_EFFECT * largest {
            continue;
        }
        let rhs = nalgebra::DVector::from_column_slice(&w[k]);
        let Ok(coef) = svd.solve(&rhs, 1e-12) else { continue };
        for (b, c) in coef.iter().enumerate() {
            if c.abs() > 1e-9 {
                absorbed[b].push((k, round(*c)));
            }
        }
    }
    let names = columns
        .iter()
        .zip(&absorbed)
        .map(|(&k, a)| if a.is_empty() { standard_name(k) } else { format!("{}R", standard_name(k)) })
        .collect();
    let values = columns
        .iter()
        .zip(&absorbed)
        .map(|(&k, a)| values[k] + a.iter().map(|(d, c)| c * values[*d]).sum::<f64>())
        .collect();
    let symbolic = columns
        .iter()
        .zip(&absorbed)
        .map(|(&k, a)| {
            let p = in_lengths(ctx, &params, grouped, k, a)?;
            Some(ctx.simplify(&p))
        })
        .collect();
    let by_rules = absorbed.iter().flatten().all(|(k, _)| grouped[*k].is_none());
    BaseParameters { columns, names, absorbed, values, symbolic, by_rules }
}

/// A base parameter in the lengths: its standard parameter as Khalil's rules group it, plus
/// the grouped parameters the numeric regrouping adds to it (with their numeric coefficients,
/// read as decimals). `None` unless it equals the numeric combination `absorbed` at the
/// default parameters, coefficient by coefficient: the two methods checked against each other.
fn in_lengths(
    ctx: &Ctx,
    params: &[f64],
    grouped: &[Option<Poly>],
    k: usize,
    absorbed: &[(usize, f64)],
) -> Option<Poly> {
    let mut total = grouped[k].clone()?;
    for &(d, c) in absorbed {
        if let Some(g) = &grouped[d] {
            total = total.add(&g.scale(&crate::sym::num::parse_decimal(&format!("{c:e}"))?));
        }
    }
    let numeric = |i: usize| if i == k { 1.0 } else { absorbed.iter().find(|(d, _)| *d == i).map_or(0.0, |(_, c)| *c) };
    let agrees = (0..grouped.len()).all(|i| {
        let env = |v: Var| match v {
            Var::Param(p) => params[p],
            Var::Of(Family::STANDARD, s, 0) => f64::from(u8::from(s == i)),
            _ => f64::NAN,
        };
        let (ours, theirs) = (ctx.eval(&total, &env), numeric(i));
        (ours - theirs).abs() <= 1e-9 * (1.0 + theirs.abs())
    });
    agrees.then_some(total)
}

/// A coefficient to 12 significant digits (the least squares leave rounding noise).
fn round(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// `M`, `c` and `g` with every intermediate symbol replaced by its value, simplified; `None`
/// when an entry passes [`EXPANDED_TERMS`] terms (checked as the symbols are replaced, so a
/// long chain gives up early).
fn expand(ctx: &mut Ctx, mass: &[Vec<Poly>], coriolis: &[Poly], gravity: &[Poly]) -> Option<Expanded> {
    let n = gravity.len();
    let all: Vec<&Poly> = mass.iter().flatten().chain(coriolis).chain(gravity).collect();
    let limit = 8 * EXPANDED_TERMS;
    let out = ctx.rewrite(&all, &mut |_, _, value| (value.term_count() <= limit).then(|| value.clone()))?;
    let out: Vec<Poly> = out.iter().map(|p| ctx.simplify(p)).collect();
    if out.iter().any(|p| p.term_count() > EXPANDED_TERMS) {
        return None;
    }
    let mut it = out.into_iter();
    let mass = (0..n).map(|_| it.by_ref().take(n).collect()).collect();
    let coriolis = it.by_ref().take(n).collect();
    let gravity = it.collect();
    Some(Expanded { mass, coriolis, gravity })
}

/// Each link's standard inertial parameters, from the robot file's `mass`, `com` and `inertia`
/// (about the centre of mass): `MS = M c`, `J = I_c + M (|c|² 1 − c cᵀ)`.
fn bodies(robot: &crate::robot::Robot) -> Vec<Body> {
    let mut out = Vec::with_capacity(robot.dof());
    for b in robot.exact().bodies() {
        let Some(b) = b else {
            out.push(Body::from_standard(|_| Poly::zero()));
            continue;
        };
        let crate::robot::ExactBody { mass, com: c, inertia: i6, motor_inertia: motor, friction } = b.clone();
        let [viscous, coulomb] = friction;
        // [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] as a matrix.
        let ic = [[&i6[0], &i6[3], &i6[4]], [&i6[3], &i6[1], &i6[5]], [&i6[4], &i6[5], &i6[2]]];
        let sq = dot(&c, &c);
        let j = std::array::from_fn(|r| {
            std::array::from_fn(|s| {
                let shift = if r == s { sq.sub(&c[r].mul(&c[s])) } else { c[r].mul(&c[s]).neg() };
                ic[r][s].add(&mass.mul(&shift))
            })
        });
        let ms = std::array::from_fn(|k| mass.mul(&c[k]));
        out.push(Body { mass, ms, j, motor, viscous, coulomb });
    }
    out
}

/// A link's motion, in its frame: `ω`, `ω̇`, its origin's acceleration `a`, `U`, and (standard
/// convention) `p*`, its origin from the previous one.
struct Motion {
    w: V3,
    dw: V3,
    a: V3,
    u: [[Poly; 3]; 3],
    p_star: V3,
}

/// The forward recursion: each link's motion, base to tip.
fn forward(
    ne: &mut Ne<'_>,
    robot: &crate::robot::Robot,
    links: &[crate::kinematics::Transform],
    rows: &[crate::kinematics::DhRow],
    inputs: &Inputs,
) -> Vec<Motion> {
    let n = links.len();
    let modified = robot.convention == Convention::Modified;
    // The previous link's ω, ω̇, origin acceleration and U, in its frame (the base: at rest,
    // accelerated by -g).
    let (mut w, mut dw) = (zero3(), zero3());
    let mut a: V3 = std::array::from_fn(|k| inputs.gravity[k].neg());
    let mut u_prev: [[Poly; 3]; 3] = Default::default();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let link = i + 1;
        let rt = transpose(&links[i].r);
        let revolute = robot.joints[i].kind == JointKind::Revolute;
        let (qd, qdd) = (&inputs.qd[i], &inputs.qdd[i]);
        let (ui, ai, p_star);
        if modified {
            let wr = ne.name3("wr", link, mat_vec(&rt, &w));
            let dwr = mat_vec(&rt, &dw);
            let (wi, dwi) = if revolute {
                (add3(&wr, &along_z(qd)), add3(&add3(&dwr, &along_z(qdd)), &cross(&wr, &along_z(qd))))
            } else {
                (wr.clone(), dwr)
            };
            let (wi, dwi) = (ne.name3("w", link, wi), ne.name3("dw", link, dwi));
            let base = ne.name3("ap", link, add3(&a, &mat_vec(&u_prev, &links[i].p)));
            let mut acc = mat_vec(&rt, &base);
            if !revolute {
                let two = Poly::constant(num::int(2));
                acc = add3(&add3(&acc, &cross(&wr, &along_z(&qd.mul(&two)))), &along_z(qdd));
            }
            ai = ne.name3("a", link, acc);
            ui = ne.u_matrix(link, &wi, &dwi);
            p_star = zero3();
            (w, dw) = (wi, dwi);
        } else {
            let (w_in, dw_in) = if revolute {
                (add3(&w, &along_z(qd)), add3(&add3(&dw, &along_z(qdd)), &cross(&w, &along_z(qd))))
            } else {
                (w.clone(), dw.clone())
            };
            let wn = ne.name3("w", link, mat_vec(&rt, &w_in));
            let dwn = ne.name3("dw", link, mat_vec(&rt, &dw_in));
            ui = ne.u_matrix(link, &wn, &dwn);
            let row = &rows[i];
            let (sa, ca) = (ne.ctx.sin(&row.alpha), ne.ctx.cos(&row.alpha));
            p_star = [row.a.clone(), row.d.mul(&sa), row.d.mul(&ca)];
            let mut base = a.clone();
            if !revolute {
                let two = Poly::constant(num::int(2));
                base = add3(&add3(&base, &along_z(qdd)), &cross(&w, &along_z(&qd.mul(&two))));
            }
            let base = ne.name3("ap", link, base);
            ai = ne.name3("a", link, add3(&mat_vec(&rt, &base), &mat_vec(&ui, &p_star)));
            (w, dw) = (wn, dwn);
        }
        a = ai.clone();
        u_prev = ui.clone();
        out.push(Motion { w: w.clone(), dw: dw.clone(), a: ai, u: ui, p_star });
    }
    out
}

/// Each link's wrench from its motion, then the backward recursion: the joint torques.
fn backward(
    ne: &mut Ne<'_>,
    robot: &crate::robot::Robot,
    links: &[crate::kinematics::Transform],
    motion: &[Motion],
    bodies: &[Body],
    inputs: &Inputs,
) -> Vec<Poly> {
    let n = links.len();
    let modified = robot.convention == Convention::Modified;
    let mut wrenches = Vec::with_capacity(n);
    for (i, (m, b)) in motion.iter().zip(bodies).enumerate() {
        let link = i + 1;
        let force = add3(&m.a.clone().map(|x| x.mul(&b.mass)), &mat_vec(&m.u, &b.ms));
        let jw = ne.name3("Jw", link, mat_vec(&b.j, &m.w));
        let moment = add3(&add3(&mat_vec(&b.j, &m.dw), &cross(&m.w, &jw)), &cross(&b.ms, &m.a));
        let force = ne.name3("F", link, force);
        let moment = ne.name3("N", link, moment);
        wrenches.push((force, moment));
    }
    // Backward: the wrench each joint carries, at its link frame's origin.
    let mut tau = vec![Poly::zero(); n];
    let (mut f_next, mut n_next) = (zero3(), zero3());
    for i in (0..n).rev() {
        let link = i + 1;
        let (mut f, mut m) = wrenches[i].clone();
        if i + 1 < n {
            let next = &links[i + 1];
            let fr = ne.name3("fr", link + 1, mat_vec(&next.r, &f_next));
            f = add3(&f, &fr);
            m = add3(&add3(&m, &mat_vec(&next.r, &n_next)), &cross(&next.p, &fr));
        }
        let f = ne.name3("f", link, f);
        let m = ne.name3("n", link, m);
        let revolute = robot.joints[i].kind == JointKind::Revolute;
        let mut t = if modified {
            if revolute { m[2].clone() } else { f[2].clone() }
        } else {
            // The joint's axis, z(i-1) in frame i: the last row of R(i-1,i).
            let r = &links[i].r;
            let axis = [r[2][0].clone(), r[2][1].clone(), r[2][2].clone()];
            if revolute { dot(&axis, &add3(&m, &cross(&motion[i].p_star, &f))) } else { dot(&axis, &f) }
        };
        let b = &bodies[i];
        let (qd, qdd) = (&inputs.qd[i], &inputs.qdd[i]);
        t = t.add(&b.motor.mul(qdd)).add(&b.viscous.mul(qd));
        if !qd.is_zero() && !b.coulomb.is_zero() {
            let sign = ne.ctx.var(Var::Of(Family::DIRECTION, i, 0));
            t = t.add(&b.coulomb.mul(&sign));
        }
        tau[i] = t;
        (f_next, n_next) = (f, m);
    }
    tau
}
