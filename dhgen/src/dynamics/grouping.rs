//! Khalil's grouping rules, derived for the robot: which standard inertial parameters have the
//! effect on `τ` of others, in closed form in the lengths.
//!
//! Each rule comes from a body whose standard parameters in two places give the same torques:
//! `Y n = 0` for the difference `n` of their parameter vectors.
//!
//! - **Transfers.** A body that joint `j`'s motion leaves unchanged moves as if it were fixed to
//!   link `j - 1`. For a revolute joint three such bodies span the others: a unit mass on its
//!   axis, a unit first moment along it, and the inertia `diag(1, 1, 0)` about it (a body of
//!   revolution about the axis, which does not spin with it). For a prismatic joint, a body of
//!   inertia only (no mass) keeps its orientation: six bodies, one an entry of the tensor; and
//!   when link `j - 1` only turns about the joint's axis, a first moment across the axis too.
//!   A body fixed to the base (link 0) has no effect.
//! - **What a restricted motion does not see.** A link that does not turn (only prismatic joints
//!   before it) feels neither its inertia nor its first moment; a link that only turns about one
//!   fixed direction `u` (every revolute joint before it parallel) feels its inertia only through
//!   `uᵀ J u` and not its first moment along `u`; the first link, when it turns about the
//!   vertical, does not feel its first moment across the axis either.
//! - **Rotors.** When link `j - 1` never turns about joint `j`'s axis (it does not turn, or turns
//!   about a perpendicular direction), the rotor's inertia and the link's inertia about the axis
//!   act alike.
//!
//! The relations are reduced as they come, from the tip down, each eliminating its parameter of
//! highest index (`M`, `MZ`, `YY` of a link in the modified convention, as Khalil and SYMORO
//! do), which the others absorb. The numeric regrouping
//! ([`super::newton_euler::BaseParameters`]) finds whatever the rules leave and is checked
//! against them.

use super::newton_euler::{cross, dot, mat_vec, transpose};
use crate::kinematics::{Transform, dh_transform};
use crate::robot::{Convention, JointKind, Robot};
use crate::sym::{Ctx, Family, Poly, Var, num};

/// A body's ten standard parameters in a frame: the inertia about its origin, the first moment
/// and the mass.
#[derive(Clone, Debug)]
struct Body {
    j: [[Poly; 3]; 3],
    ms: [Poly; 3],
    m: Poly,
}

impl Body {
    fn zero() -> Body {
        Body { j: Default::default(), ms: Default::default(), m: Poly::zero() }
    }

    /// The same body in a frame where this one's pose is `t`:
    /// `J' = R J Rᵀ + M (|p|² I - p pᵀ) + 2 (p·c) I - p cᵀ - c pᵀ` with `c = R MS`,
    /// `MS' = c + M p`, `M' = M`.
    fn moved(&self, t: &Transform) -> Body {
        let (r, p) = (&t.r, &t.p);
        let c = mat_vec(r, &self.ms);
        let (pp, pc) = (dot(p, p), dot(p, &c));
        let j = std::array::from_fn(|a| {
            std::array::from_fn(|b| {
                let mut x = Poly::zero();
                for k in 0..3 {
                    for l in 0..3 {
                        x = x.add(&r[a][k].mul(&self.j[k][l]).mul(&r[b][l]));
                    }
                }
                if a == b {
                    x = x.add(&self.m.mul(&pp)).add(&pc.scale(&num::int(2)));
                }
                x.sub(&self.m.mul(&p[a]).mul(&p[b])).sub(&p[a].mul(&c[b])).sub(&c[a].mul(&p[b]))
            })
        });
        let ms = std::array::from_fn(|i| c[i].add(&self.m.mul(&p[i])));
        Body { j, ms, m: self.m.clone() }
    }

    /// Its parameters in [`STANDARD`]'s order (the rotor and the friction are 0).
    fn standard(&self) -> [Poly; 13] {
        let j = &self.j;
        let z = Poly::zero;
        let [mx, my, mz] = self.ms.clone();
        [
            j[0][0].clone(),
            j[0][1].clone(),
            j[0][2].clone(),
            j[1][1].clone(),
            j[1][2].clone(),
            j[2][2].clone(),
            mx,
            my,
            mz,
            self.m.clone(),
            z(),
            z(),
            z(),
        ]
    }
}

/// A relation between the regressor's columns, `Σ c Y_k = 0`: standard parameter indices with
/// their coefficients (in the lengths).
pub type Relation = Vec<(usize, Poly)>;

/// One rule, once reduced: standard parameter `eliminated` acts on `τ` as the combination
/// `into` of parameters the rules keep (`Y_eliminated = Σ c Y_k`).
#[derive(Clone, Debug)]
pub struct Rule {
    /// The standard parameter the rule removes.
    pub eliminated: usize,
    /// The parameters kept, each with its coefficient (in the lengths).
    pub into: Vec<(usize, Poly)>,
}

/// How a link turns, in its own frame.
#[derive(Clone, Debug)]
enum Turning {
    /// It does not (only prismatic joints before it).
    Not,
    /// Only about this direction, fixed in the base.
    About([Poly; 3]),
    /// Freely.
    Free,
}

fn parallel(a: &[Poly; 3], b: &[Poly; 3]) -> bool {
    cross(a, b).iter().all(Poly::is_zero)
}

/// The coordinate axis `u` lies along, when it is one (`±1` there, `0` elsewhere).
fn coordinate(u: &[Poly; 3]) -> Option<usize> {
    let nonzero: Vec<usize> = (0..3).filter(|&i| !u[i].is_zero()).collect();
    match nonzero[..] {
        [c] if u[c].as_constant().is_some_and(|k| k == num::one() || k == -num::one()) => Some(c),
        _ => None,
    }
}

fn unit(i: usize, k: usize) -> Poly {
    Poly::constant(num::int(i64::from(i == k)))
}

/// The symmetric tensor with 1 at `(a, b)` and `(b, a)`.
fn tensor_entry(a: usize, b: usize) -> [[Poly; 3]; 3] {
    std::array::from_fn(|r| {
        std::array::from_fn(|c| Poly::constant(num::int(i64::from((r, c) == (a, b) || (r, c) == (b, a)))))
    })
}

/// The entries of a symmetric tensor, in [`STANDARD`](super::newton_euler::STANDARD)'s order.
const ENTRIES: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// The relations of `robot`, in the order they are reduced (from the tip down).
pub fn relations(ctx: &mut Ctx, robot: &Robot) -> Vec<Relation> {
    let n = robot.dof();
    let modified = robot.convention == Convention::Modified;
    // T(j-1, j) at q_j = 0: the joint's motion is about or along z between its factors.
    let x: Vec<Transform> = robot
        .exact()
        .rows()
        .iter()
        .map(|row| dh_transform(ctx, robot.convention, &row.a, &row.alpha, &row.d, &row.theta))
        .collect();
    let z = || [Poly::zero(), Poly::zero(), Poly::one()];
    // Joint j's axis in link j's frame and in link j-1's: z of frame j (modified) or j-1.
    let axis_in_j = |j: usize| if modified { z() } else { std::array::from_fn(|i| x[j].r[2][i].clone()) };
    let axis_in_prev = |j: usize| if modified { std::array::from_fn(|i| x[j].r[i][2].clone()) } else { z() };
    // A frame A on joint j's axis (z along it), in link j's frame and in link j-1's: frame j
    // itself (modified) or frame j-1 (standard), at q_j = 0.
    let frames = |j: usize| {
        if modified { (Transform::identity(), x[j].clone()) } else { (x[j].inverse(), Transform::identity()) }
    };
    let mut turning: Vec<Turning> = Vec::with_capacity(n);
    for j in 0..n {
        let prev = if j == 0 { Turning::Not } else { turning[j - 1].clone() };
        turning.push(match (robot.joints[j].kind, prev) {
            (JointKind::Revolute, Turning::Not) => Turning::About(axis_in_j(j)),
            (JointKind::Revolute, Turning::About(u)) if parallel(&u, &axis_in_prev(j)) => Turning::About(axis_in_j(j)),
            (JointKind::Prismatic, Turning::About(u)) => Turning::About(mat_vec(&transpose(&x[j].r), &u)),
            (JointKind::Prismatic, Turning::Not) => Turning::Not,
            _ => Turning::Free,
        });
    }
    let gravity = robot.exact().gravity().clone();
    let mut out = Vec::new();
    let single = |k: usize| vec![(k, Poly::one())];
    for j in (0..n).rev() {
        let base = 13 * j;
        let revolute = robot.joints[j].kind == JointKind::Revolute;
        let (in_j, in_prev) = frames(j);
        let prev = if j == 0 { Turning::Not } else { turning[j - 1].clone() };
        // What the link's motion does not see.
        match &turning[j] {
            Turning::Not => out.extend((0..9).map(|m| single(base + m))),
            Turning::About(u) => {
                if let Some(c) = coordinate(u) {
                    out.extend(
                        ENTRIES.iter().enumerate().filter(|(_, e)| **e != (c, c)).map(|(m, _)| single(base + m)),
                    );
                    out.push(single(base + 6 + c));
                }
            }
            Turning::Free => {}
        }
        let relation = |body: &Body, with_prev: bool| -> Relation {
            let mut r: Relation =
                body.moved(&in_j).standard().into_iter().enumerate().map(|(m, p)| (base + m, p)).collect();
            if with_prev && j > 0 {
                r.extend(
                    body.moved(&in_prev).standard().into_iter().enumerate().map(|(m, p)| (base - 13 + m, p.neg())),
                );
            }
            r.retain(|(_, p)| !p.is_zero());
            r
        };
        let across =
            || (0..2).map(|c| Body { ms: std::array::from_fn(|i| unit(i, c)), ..Body::zero() }).collect::<Vec<_>>();
        // The rotor, when link j-1 never turns about the joint's axis.
        let still_about_axis = match &prev {
            Turning::Not => true,
            Turning::About(u) => dot(u, &axis_in_prev(j)).is_zero(),
            Turning::Free => false,
        };
        if revolute && still_about_axis {
            let mut r = relation(&Body { j: tensor_entry(2, 2), ..Body::zero() }, false);
            r.push((base + 10, Poly::one().neg()));
            out.push(r);
        }
        // The first link turning about the vertical: its first moment across the axis.
        if revolute && j == 0 && parallel(&gravity, &axis_in_prev(0)) {
            out.extend(across().iter().map(|b| relation(b, false)));
        }
        // The transfers to link j-1.
        let bodies: Vec<Body> = if revolute {
            let mass = Body { m: Poly::one(), ..Body::zero() };
            let moment = Body { ms: std::array::from_fn(|i| unit(i, 2)), ..Body::zero() };
            let round = Body {
                j: std::array::from_fn(|a| {
                    std::array::from_fn(|b| if a == b && a < 2 { Poly::one() } else { Poly::zero() })
                }),
                ..Body::zero()
            };
            vec![mass, moment, round]
        } else {
            let mut bodies: Vec<Body> =
                ENTRIES.iter().map(|&(a, b)| Body { j: tensor_entry(a, b), ..Body::zero() }).collect();
            if matches!(&prev, Turning::About(u) if parallel(u, &axis_in_prev(j))) {
                bodies.extend(across());
            }
            bodies
        };
        out.extend(bodies.iter().map(|b| relation(b, true)));
    }
    out
}

/// Reduces the relations in order: each, once the parameters already eliminated are replaced
/// by what they equal, eliminates its parameter of highest index, when its coefficient is a
/// number (a relation whose coefficient there is not, such as an `α` that is a parameter, is
/// left to the numeric regrouping). Returns the rules, each in the parameters kept.
pub fn reduce(relations: &[Relation], count: usize) -> Vec<Rule> {
    let mut rules: Vec<Option<Vec<(usize, Poly)>>> = vec![None; count];
    let mut order = Vec::new();
    for relation in relations {
        // In the parameters still kept.
        let mut terms: Vec<Poly> = vec![Poly::zero(); count];
        for (k, c) in relation {
            match &rules[*k] {
                Some(into) => into.iter().for_each(|(i, r)| terms[*i] = terms[*i].add(&c.mul(r))),
                None => terms[*k] = terms[*k].add(c),
            }
        }
        let Some(pivot) = (0..count).rev().find(|&k| !terms[k].is_zero()) else { continue };
        let Some(c) = terms[pivot].as_constant() else { continue };
        let scale = -num::one() / c;
        let into: Vec<(usize, Poly)> =
            (0..count).filter(|&k| k != pivot && !terms[k].is_zero()).map(|k| (k, terms[k].scale(&scale))).collect();
        // The rules before it, in the parameters kept now.
        for rule in rules.iter_mut().flatten() {
            if let Some(at) = rule.iter().position(|(k, _)| *k == pivot) {
                let (_, r) = rule.remove(at);
                for (k, c) in &into {
                    match rule.iter_mut().find(|(i, _)| i == k) {
                        Some((_, x)) => *x = x.add(&r.mul(c)),
                        None => rule.push((*k, r.mul(c))),
                    }
                }
                rule.retain(|(_, x)| !x.is_zero());
            }
        }
        rules[pivot] = Some(into);
        order.push(pivot);
    }
    order.into_iter().map(|k| Rule { eliminated: k, into: rules[k].clone().unwrap_or_default() }).collect()
}

/// The standard parameters grouped by the rules: for each parameter they keep, its value as a
/// combination of the standard parameters (symbols of [`Family::STANDARD`]); `None` for those
/// they eliminate.
pub fn grouped(ctx: &mut Ctx, rules: &[Rule], count: usize) -> Vec<Option<Poly>> {
    let mut g: Vec<Option<Poly>> = (0..count).map(|k| Some(ctx.var(Var::Of(Family::STANDARD, k, 0)))).collect();
    for rule in rules {
        g[rule.eliminated] = None;
    }
    for rule in rules {
        let beta = ctx.var(Var::Of(Family::STANDARD, rule.eliminated, 0));
        for (k, c) in &rule.into {
            if let Some(x) = &mut g[*k] {
                *x = x.add(&beta.mul(c));
            }
        }
    }
    g
}
