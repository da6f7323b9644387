//! Symbolic forward kinematics: every `T(i-1,i)` of the table, and every product `T0i`,
//! multiplied exactly and simplified after each product (so `c12` is formed in `T02` and
//! carried into `c124`, as the seed does by hand).

use crate::diag::Diagnostic;
use crate::diag::Diagnostics;
use crate::robot::{Convention, ExactPose, ExactRow, FixedFrame, Formula, FrameRef, JointKind, JointValue, Robot};
use crate::sym::{Angle, Atom, Ctx, Family, Poly, Var};
use std::collections::HashMap;

/// The most terms an entry of a `T0i` may have, expanded; longer chains are refused rather than
/// left to swell without bound.
pub const MAX_ENTRY_TERMS: usize = 4_000;

/// Past this many terms in an entry of a `T0i` (simplified), the frame's entries are *named*:
/// the next frames are multiplied from the symbols `sx_i … Pz_i` ([`Family::ENTRY`]), each defined
/// once as its expression, instead of from the expanded entries (SYMORO's customized symbols).
/// The expanded entries of an `n`-joint chain grow geometrically with `n` (three terms a joint
/// for a general α); the named ones stay bounded, so derivation time and generated code grow
/// linearly. The arms of practice (six or seven joints) never reach it.
pub const NAME_TERMS: usize = 48;

/// A rigid transform `[R p; 0 1]` with symbolic entries.
#[derive(Clone, Debug, PartialEq)]
pub struct Transform {
    /// The rotation, row-major.
    pub r: [[Poly; 3]; 3],
    /// The translation.
    pub p: [Poly; 3],
}

impl Transform {
    /// The identity.
    pub fn identity() -> Self {
        let e = |i: usize, j: usize| if i == j { Poly::one() } else { Poly::zero() };
        Self { r: std::array::from_fn(|i| std::array::from_fn(|j| e(i, j))), p: std::array::from_fn(|_| Poly::zero()) }
    }

    /// `self · other`, expanded (not simplified).
    pub fn mul(&self, other: &Transform) -> Transform {
        let r = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).fold(Poly::zero(), |acc, k| acc.add(&self.r[i][k].mul(&other.r[k][j]))))
        });
        let p =
            std::array::from_fn(|i| (0..3).fold(self.p[i].clone(), |acc, k| acc.add(&self.r[i][k].mul(&other.p[k]))));
        Transform { r, p }
    }

    /// The transform of the twelve entries of the 3×4 upper part, row-major (as
    /// [`Transform::entries`] gives them).
    ///
    /// # Panics
    /// When there are not twelve.
    pub fn from_entries(e: &[Poly]) -> Transform {
        assert_eq!(e.len(), 12, "a 3×4 transform has twelve entries");
        Transform {
            r: std::array::from_fn(|i| std::array::from_fn(|j| e[4 * i + j].clone())),
            p: std::array::from_fn(|i| e[4 * i + 3].clone()),
        }
    }

    /// The entry at row `i` (0..3), column `j` (0..4) of the 3×4 upper part.
    pub fn entry(&self, i: usize, j: usize) -> &Poly {
        if j < 3 { &self.r[i][j] } else { &self.p[i] }
    }

    /// The twelve entries of the 3×4 upper part, row-major.
    pub fn entries(&self) -> impl Iterator<Item = &Poly> {
        (0..3).flat_map(move |i| (0..4).map(move |j| self.entry(i, j)))
    }

    /// Applies `f` to every entry.
    pub fn map(&self, mut f: impl FnMut(&Poly) -> Poly) -> Transform {
        Transform {
            r: std::array::from_fn(|i| std::array::from_fn(|j| f(&self.r[i][j]))),
            p: std::array::from_fn(|i| f(&self.p[i])),
        }
    }

    /// The rigid inverse `[Rᵀ, -Rᵀ p]`, expanded (not simplified).
    pub fn inverse(&self) -> Transform {
        let r: [[Poly; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| self.r[j][i].clone()));
        let p = std::array::from_fn(|i| (0..3).fold(Poly::zero(), |acc, k| acc.sub(&r[i][k].mul(&self.p[k]))));
        Transform { r, p }
    }

    /// `R v + p` for a point `v`, expanded.
    pub fn apply(&self, v: &[Poly; 3]) -> [Poly; 3] {
        std::array::from_fn(|i| (0..3).fold(self.p[i].clone(), |acc, k| acc.add(&self.r[i][k].mul(&v[k]))))
    }

    /// The numeric 4×4 homogeneous matrix, row-major.
    pub fn eval(&self, ctx: &Ctx, env: &dyn Fn(Var) -> f64) -> [[f64; 4]; 4] {
        let mut m = [[0.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4], [0.0, 0.0, 0.0, 1.0]];
        for (i, row) in m.iter_mut().take(3).enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = ctx.eval(self.entry(i, j), env);
            }
        }
        m
    }
}

/// The forward kinematics of a robot, derived symbolically.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// The robot it was derived from.
    pub robot: Robot,
    /// The atoms of every expression below.
    pub ctx: Ctx,
    /// `T(i-1,i)` for `i = 1..=n` (index `i - 1`).
    pub links: Vec<Transform>,
    /// `T0i` for `i = 1..=n` (index `i - 1`), simplified.
    pub frames: Vec<Transform>,
    /// The fixed frames, in the robot file's order (the `[tool]` last).
    pub fixed: Vec<NamedFrame>,
    /// The pose of frame 0 in the world (`[base]`).
    pub base: Option<Transform>,
    /// The table's rows, as lowered for the `T(i-1,i)`.
    pub rows: Vec<DhRow>,
}

/// One row of the DH table, as the derivation read it: the joint variable is in `theta`
/// (revolute) or `d` (prismatic).
#[derive(Clone, Debug)]
pub struct DhRow {
    /// `a(i-1)` (modified) or `a(i)` (standard).
    pub a: Poly,
    /// `α(i-1)` or `α(i)`.
    pub alpha: Angle,
    /// `r(i)` or `d(i)`, with the joint variable for a prismatic joint.
    pub d: Poly,
    /// `θ(i)`, with the joint variable for a revolute joint.
    pub theta: Angle,
}

/// A fixed frame, derived.
#[derive(Clone, Debug)]
pub struct NamedFrame {
    /// Its name.
    pub name: String,
    /// The link it is (ultimately) fixed to.
    pub link: usize,
    /// Its pose in its parent frame, as the file gives it (`T2C`).
    pub local: Transform,
    /// Its pose in the base frame (`T0C`), simplified.
    pub t0: Transform,
}

impl Kinematics {
    /// Derives every `T(i-1,i)` and every simplified `T0i`, from the exact forms the loader
    /// read ([`Robot::exact`]).
    ///
    /// # Errors
    /// When an entry would exceed [`MAX_ENTRY_TERMS`] terms.
    pub fn derive(robot: &Robot) -> Result<Kinematics, Diagnostics> {
        let exact = robot.exact();
        let mut ctx = exact.ctx().clone();
        let fail = |d| robot.error(d);
        let mut links = Vec::with_capacity(robot.dof());
        let mut rows = Vec::with_capacity(robot.dof());
        for (i, (j, row)) in robot.joints.iter().zip(exact.rows()).enumerate() {
            let ExactRow { a, alpha, mut d, mut theta } = row.clone();
            match j.kind {
                JointKind::Revolute => theta = theta.add(&Angle::joint(i)),
                JointKind::Prismatic => d = d.add(&ctx.var(Var::Joint(i))),
            }
            links.push(dh_transform(&mut ctx, robot.convention, &a, &alpha, &d, &theta));
            rows.push(DhRow { a, alpha, d, theta });
        }
        let mut frames: Vec<Transform> = Vec::with_capacity(links.len());
        // The previous frame as the next product uses it: expanded, or named once it is large.
        let mut carried: Option<Transform> = None;
        for link in &links {
            let t = match &carried {
                Some(prev) => prev.mul(link),
                None => link.clone(),
            };
            // Checked before simplifying too: the simplifier's cost grows with the entry's size.
            let too_large = |t: &Transform, limit: usize, i: usize| {
                t.entries().find(|e| e.term_count() > limit).map(|e| {
                    fail(crate::diag::Diagnostic::unlocated(format!(
                        "T0{i} has an entry of {} terms once expanded (at most {MAX_ENTRY_TERMS}): this chain is too \
                         long for fully expanded kinematics",
                        e.term_count()
                    )))
                })
            };
            if let Some(e) = too_large(&t, 2 * MAX_ENTRY_TERMS, frames.len() + 1) {
                return Err(e);
            }
            let t = t.map(|e| ctx.simplify(e));
            if let Some(e) = too_large(&t, MAX_ENTRY_TERMS, frames.len() + 1) {
                return Err(e);
            }
            let large = t.entries().any(|e| e.term_count() > NAME_TERMS);
            carried = Some(if large { name_entries(&mut ctx, frames.len() + 1, &t) } else { t.clone() });
            frames.push(t);
        }
        let fixed = derive_fixed(&mut ctx, robot, &frames).map_err(fail)?;
        let base = exact.base().map(|pose| pose_transform(&mut ctx, pose));
        Ok(Kinematics { robot: robot.clone(), ctx, links, frames, fixed, base, rows })
    }

    /// What `fk` computes: `base · T0n · tool` (each factor when the file gives it), simplified.
    pub fn fk_end(&mut self) -> Transform {
        let end = self.robot.end_frame();
        let t = self.t0(&end).expect("the end frame exists");
        match self.base.clone() {
            Some(b) => self.simplify(&b.mul(&t)),
            None => t,
        }
    }

    /// The geometric Jacobian of the frame `fk` ends at (the tool, else the last link), in the
    /// base frame 0: one column a joint, `[vx, vy, vz, wx, wy, wz]`, simplified. Joint `i` moves
    /// about (or along) `z_i` in the modified convention, `z_{i-1}` in the standard one. The
    /// linear part is `∂p_e/∂q_i`, differentiated exactly (linear in the size of `p_e`, where the
    /// cross product `z × (p_e - O)` of two expanded vectors is quadratic); the angular part is
    /// the axis `z`, read off the simplified frames (zero for a prismatic joint).
    ///
    /// When the chain's frames are [named](NAME_TERMS), the linear part is `z × (p_e - O)` of the
    /// named entries instead (`z` for a prismatic joint): four products an entry, where the
    /// derivative would expand every definition.
    pub fn jacobian(&mut self) -> Vec<[Poly; 6]> {
        if self.is_named() {
            return self.jacobian_named();
        }
        let end = self.robot.end_frame();
        let pe = self.t0(&end).expect("the end frame exists").p;
        let link = self.from_link(&end).0;
        (0..self.dof())
            .map(|i| {
                if i >= link {
                    // A joint past the link the end frame is fixed to does not move it.
                    return std::array::from_fn(|_| Poly::zero());
                }
                let t = self.t0(&self.axis_frame(i)).expect("a link frame");
                let ctx = &mut self.ctx;
                let v = pe.clone().map(|e| {
                    let d = ctx.diff(&e, Var::Joint(i));
                    ctx.simplify(&d)
                });
                let w = match self.robot.joints[i].kind {
                    JointKind::Revolute => [t.r[0][2].clone(), t.r[1][2].clone(), t.r[2][2].clone()],
                    JointKind::Prismatic => [Poly::zero(), Poly::zero(), Poly::zero()],
                };
                let [v0, v1, v2] = v;
                let [w0, w1, w2] = w;
                [v0, v1, v2, w0, w1, w2]
            })
            .collect()
    }

    /// The Jacobian in the end frame `e`: the columns of [`Kinematics::jacobian`] expressed in `e`.
    /// Each is read off `T(a,e)`, the end frame seen from the joint's axis frame `a` (accumulated
    /// backwards from the end, so no product involves `T0e`): in `a` the joint turns `p = p(a,e)`
    /// about `z`, giving `z × p = (-p_y, p_x, 0)`, and `Rᵀ` takes it into `e`.
    ///
    /// When the chain's frames are [named](NAME_TERMS), each column is `R0eᵀ` times the base
    /// frame's, of the named entries (a backward product would swell as the forward one does).
    pub fn jacobian_in_end(&mut self) -> Vec<[Poly; 6]> {
        if self.is_named() {
            let end = self.robot.end_frame();
            let te = self.t0(&end).expect("the end frame exists");
            let r = self.name(&end, &te).r;
            let cols = self.jacobian_named();
            let ctx = &mut self.ctx;
            return cols
                .iter()
                .map(|c| {
                    std::array::from_fn(|k| {
                        let (base, j) = (3 * (k / 3), k % 3);
                        let v = (0..3).fold(Poly::zero(), |acc, m| acc.add(&r[m][j].mul(&c[base + m])));
                        ctx.simplify(&v)
                    })
                })
                .collect();
        }
        let end = self.robot.end_frame();
        let (link, tail) = self.from_link(&end);
        let n = self.dof();
        // to_end[k] = T(k, e) for k = 0..=link, built backwards from T(link, e).
        let mut to_end = vec![self.simplify(&tail)];
        for k in (0..link).rev() {
            let next = self.links[k].mul(to_end.last().expect("non-empty"));
            to_end.push(self.simplify(&next));
        }
        to_end.reverse();
        (0..n)
            .map(|i| {
                if i >= link {
                    // A joint past the link the end frame is fixed to does not move it.
                    return std::array::from_fn(|_| Poly::zero());
                }
                let a = match self.axis_frame(i) {
                    FrameRef::Link(a) => a,
                    FrameRef::Named(_) => unreachable!("axis frames are link frames"),
                };
                let t = &to_end[a];
                let r = &t.r;
                let ctx = &mut self.ctx;
                let row = |k: usize| r[2][k].clone();
                let col: [Poly; 6] = match self.robot.joints[i].kind {
                    JointKind::Revolute => std::array::from_fn(|k| {
                        if k < 3 {
                            let v = r[1][k].mul(&t.p[0]).sub(&r[0][k].mul(&t.p[1]));
                            ctx.simplify(&v)
                        } else {
                            row(k - 3)
                        }
                    }),
                    JointKind::Prismatic => std::array::from_fn(|k| if k < 3 { row(k) } else { Poly::zero() }),
                };
                col
            })
            .collect()
    }

    /// [`Kinematics::jacobian`] from the named entries: `z × (p_e - O)` and `z`.
    fn jacobian_named(&mut self) -> Vec<[Poly; 6]> {
        let end = self.robot.end_frame();
        let te = self.t0(&end).expect("the end frame exists");
        let pe = self.name(&end, &te).p;
        let link = self.from_link(&end).0;
        (0..self.dof())
            .map(|i| {
                if i >= link {
                    return std::array::from_fn(|_| Poly::zero());
                }
                let a = self.axis_frame(i);
                let ta = self.t0(&a).expect("a link frame");
                let ta = self.name(&a, &ta);
                let z = [ta.r[0][2].clone(), ta.r[1][2].clone(), ta.r[2][2].clone()];
                let ctx = &mut self.ctx;
                match self.robot.joints[i].kind {
                    JointKind::Revolute => {
                        let d: [Poly; 3] = std::array::from_fn(|k| pe[k].sub(&ta.p[k]));
                        let v: [Poly; 3] = std::array::from_fn(|k| {
                            let (b, c) = ((k + 1) % 3, (k + 2) % 3);
                            ctx.simplify(&z[b].mul(&d[c]).sub(&z[c].mul(&d[b])))
                        });
                        let [v0, v1, v2] = v;
                        let [w0, w1, w2] = z;
                        [v0, v1, v2, w0, w1, w2]
                    }
                    JointKind::Prismatic => {
                        let [z0, z1, z2] = z;
                        [z0, z1, z2, Poly::zero(), Poly::zero(), Poly::zero()]
                    }
                }
            })
            .collect()
    }

    /// Whether the chain's frames are named ([`NAME_TERMS`]): some frame was large enough that
    /// the later ones are products of named entries.
    pub fn is_named(&self) -> bool {
        !self.ctx.definitions().is_empty()
    }

    /// The link frames whose entries are named ([`NAME_TERMS`]), in order: each later frame is
    /// a product of the last one's named entries.
    pub fn named_frames(&self) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        for (v, _) in self.ctx.definitions() {
            if let Var::Of(Family::ENTRY, f, _) = v
                && *f >= 1
                && *f <= self.dof()
                && !out.contains(f)
            {
                out.push(*f);
            }
        }
        out.sort_unstable();
        out
    }

    /// The number of frame `f` in [`Family::ENTRY`] (as `Robot::frame_names`: links, then the
    /// fixed frames).
    pub fn frame_number(&self, f: &FrameRef) -> usize {
        match f {
            FrameRef::Link(k) => *k,
            FrameRef::Named(n) => {
                self.dof() + 1 + self.robot.frames.iter().position(|x| &x.name == n).expect("a known frame")
            }
        }
    }

    /// `t`, the pose of frame `f` in frame 0, with each entry of more than one term replaced by
    /// its named symbol (defined once, on first use).
    pub fn name(&mut self, f: &FrameRef, t: &Transform) -> Transform {
        let number = self.frame_number(f);
        name_entries(&mut self.ctx, number, t)
    }

    /// The frame whose `z` axis joint `i` (0-based) moves about or along.
    fn axis_frame(&self, i: usize) -> FrameRef {
        match self.robot.convention {
            Convention::Modified => FrameRef::Link(i + 1),
            Convention::Standard => FrameRef::Link(i),
        }
    }

    /// The link a frame is fixed to and its constant pose in that link's frame (`T(k,F)`).
    pub fn from_link(&self, f: &FrameRef) -> (usize, Transform) {
        match f {
            FrameRef::Link(k) => (*k, Transform::identity()),
            FrameRef::Named(name) => {
                let nf = self.fixed.iter().find(|x| &x.name == name).expect("a known frame");
                let parent = &self.robot.frames.iter().find(|x| &x.name == name).expect("a known frame").parent;
                let (link, up) = self.from_link(parent);
                (link, up.mul(&nf.local))
            }
        }
    }

    /// `T0F` of any frame: link frames `0..=n` and fixed frames.
    pub fn t0(&self, f: &FrameRef) -> Option<Transform> {
        match f {
            FrameRef::Link(0) => Some(Transform::identity()),
            FrameRef::Link(i) => self.frames.get(i - 1).cloned(),
            FrameRef::Named(n) => self.fixed.iter().find(|x| &x.name == n).map(|x| x.t0.clone()),
        }
    }

    /// Simplifies every entry of `t`.
    pub fn simplify(&mut self, t: &Transform) -> Transform {
        let ctx = &mut self.ctx;
        t.map(|e| ctx.simplify(e))
    }

    /// `T(a,b)`, the pose of frame `b` in frame `a`, simplified (`T40 · T0C = T4C`). It is
    /// multiplied along the chain between the two frames, `T(a,k)⁻¹ · T(k,l) · T(l,b)` with `k`
    /// and `l` the links they are fixed to, rather than as `T0a⁻¹ · T0b`, whose expanded product
    /// would have to cancel back down.
    pub fn between(&mut self, a: &FrameRef, b: &FrameRef) -> Option<Transform> {
        if !self.robot.has_frame(a) || !self.robot.has_frame(b) {
            return None;
        }
        if *a == FrameRef::Link(0) {
            return self.t0(b);
        }
        if self.is_named() {
            // A long chain: from the named entries, T0a⁻¹ · T0b (3 products an entry).
            let (ta, tb) = (self.t0(a)?, self.t0(b)?);
            let (ta, tb) = (self.name(a, &ta), self.name(b, &tb));
            return Some(self.simplify(&ta.inverse().mul(&tb)));
        }
        let (la, ta) = self.from_link(a);
        let (lb, tb) = self.from_link(b);
        let mut t = self.simplify(&ta.inverse());
        if la <= lb {
            for k in la..lb {
                t = self.simplify(&t.mul(&self.links[k]));
            }
        } else {
            // Down the chain, one link inverse at a time: T(k,k-1) = T(k-1,k)⁻¹.
            for k in (lb..la).rev() {
                let back = self.links[k].inverse();
                t = self.simplify(&t.mul(&back));
            }
        }
        Some(self.simplify(&t.mul(&tb)))
    }

    /// The position of the robot's point `name` in frame `f`, simplified; `None` when there is
    /// no such point or frame.
    pub fn point_in(&mut self, name: &str, f: &FrameRef) -> Option<[Poly; 3]> {
        let k = self.robot.points.iter().position(|p| p.name == name)?;
        let v = self.robot.exact().points()[k].clone();
        let of = self.robot.points[k].frame.clone();
        self.position_in(&v, &of, f)
    }

    /// The position `v`, given in frame `of`, in frame `f`, simplified.
    pub fn position_in(&mut self, v: &[Poly; 3], of: &FrameRef, f: &FrameRef) -> Option<[Poly; 3]> {
        let t = self.between(f, of)?;
        Some(self.simplify_vec(&t.apply(v)))
    }

    /// Simplifies each coordinate of a vector.
    pub fn simplify_vec(&mut self, v: &[Poly; 3]) -> [Poly; 3] {
        let ctx = &mut self.ctx;
        v.clone().map(|e| ctx.simplify(&e))
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// `T0n`, the end frame, simplified.
    pub fn end(&self) -> &Transform {
        self.frames.last().expect("a robot has at least one joint")
    }

    /// The plain product `T01 · T12 · ... · T(n-1,n)`, expanded but not simplified (what the seed
    /// prints before section 5).
    ///
    /// `None` when an entry would pass [`MAX_ENTRY_TERMS`] terms (a long chain).
    pub fn raw_product(&self) -> Option<Transform> {
        let mut acc = Transform::identity();
        for l in &self.links {
            acc = acc.mul(l);
            if acc.entries().any(|e| e.term_count() > MAX_ENTRY_TERMS) {
                return None;
            }
        }
        Some(acc)
    }

    /// The numeric value of the simplified `T0i` (`frame` = i, 1..=n; 0 is the base).
    ///
    /// Returns `None` when `frame > n`, `q` does not have one value per joint, or `params`
    /// one value per parameter.
    pub fn eval_frame(&self, frame: usize, q: &[f64], params: &[f64]) -> Option<[[f64; 4]; 4]> {
        if frame > self.dof() || q.len() != self.dof() || params.len() != self.robot.params.len() {
            return None;
        }
        if frame == 0 {
            return Some(Transform::identity().eval(&self.ctx, &|_| 0.0));
        }
        let env = crate::sym::values(q, params);
        Some(self.frames[frame - 1].eval(&self.ctx, &env))
    }

    /// `T0i` at a joint vector given as expressions (a command line's values), simplified:
    /// [`Kinematics::at_values`] once they are read in the robot's scope.
    ///
    /// # Errors
    /// When a value cannot be read exactly, or `values` does not have one value per joint.
    pub fn at(&mut self, frame: usize, values: &[Formula]) -> Result<Transform, Diagnostics> {
        let values = self.lower_values(values)?;
        self.at_values(frame, &values)
    }

    /// Joint values given as expressions, read exactly in the robot's scope: an angle for a
    /// revolute joint, a length for a prismatic one.
    ///
    /// # Errors
    /// When a value cannot be read exactly.
    pub fn lower_values(&mut self, values: &[Formula]) -> Result<Vec<JointValue>, Diagnostics> {
        let robot = self.robot.clone();
        let scope = robot.scope();
        values
            .iter()
            .zip(&robot.joints)
            .map(|(f, joint)| scope.joint_value(f, joint.kind, &mut self.ctx))
            .collect::<Result<_, _>>()
            .map_err(|d| robot.error(d))
    }

    /// `T0i` at a joint vector given exactly (a configuration), simplified: the parameters stay
    /// symbolic, so the seed's `a2 + a1` appears at `c1`.
    ///
    /// # Errors
    /// When `values` does not have one value per joint, or an entry grows too long.
    pub fn at_values(&mut self, frame: usize, values: &[JointValue]) -> Result<Transform, Diagnostics> {
        let fail = |d| self.robot.error(d);
        if values.len() != self.dof() || frame == 0 || frame > self.dof() {
            return Err(fail(crate::diag::Diagnostic::unlocated(format!(
                "expected {} joint values and a frame from 1 to {}",
                self.dof(),
                self.dof()
            ))));
        }
        let t = self.frames[frame - 1].clone();
        self.substitute(&t, values)
    }

    /// Any transform at joint values given exactly, simplified (parameters stay symbolic).
    ///
    /// # Errors
    /// When `values` does not have one value per joint, a revolute joint is given a length or a
    /// prismatic one an angle, or an entry grows too long.
    pub fn substitute(&mut self, t: &Transform, values: &[JointValue]) -> Result<Transform, Diagnostics> {
        let fail = |d| self.robot.error(d);
        if values.len() != self.dof() {
            return Err(fail(crate::diag::Diagnostic::unlocated(format!("expected {} joint values", self.dof()))));
        }
        // Each joint's value: a polynomial (prismatic) or an angle (revolute).
        let mut prismatic: HashMap<usize, Poly> = HashMap::new();
        let mut revolute: Vec<(Var, Angle)> = Vec::new();
        for (i, (v, joint)) in values.iter().zip(&self.robot.joints).enumerate() {
            match (joint.kind, v) {
                (JointKind::Revolute, JointValue::Angle(a)) => revolute.push((Var::Joint(i), a.clone())),
                (JointKind::Prismatic, JointValue::Length(p)) => {
                    prismatic.insert(i, p.clone());
                }
                (kind, _) => {
                    return Err(fail(crate::diag::Diagnostic::unlocated(format!(
                        "joint {} is {}: its value must be {}",
                        i + 1,
                        kind.name(),
                        if kind == JointKind::Revolute { "an angle" } else { "a length" }
                    ))));
                }
            }
        }
        // Simplified, and bounded: a long chain's entries may be too long at a configuration.
        let bounded = |ctx: &mut Ctx, p: &Poly| -> Result<Poly, Diagnostics> {
            let x = ctx.simplify(p);
            if x.term_count() > MAX_ENTRY_TERMS {
                return Err(fail(crate::diag::Diagnostic::unlocated(format!(
                    "an entry at these joint values has {} terms (at most {MAX_ENTRY_TERMS}): this chain is too long to \
                     expand at a configuration",
                    x.term_count()
                ))));
            }
            Ok(x)
        };
        // A named entry's value is its definition's, substituted and simplified.
        let mut failure: Option<Diagnostics> = None;
        let entries: Vec<&Poly> = t.entries().collect();
        let out = self.ctx.rewrite(&entries, &mut |ctx, id, value| {
            let image = match ctx.atom(id).clone() {
                Atom::Sym(Var::Joint(i)) => Ok(prismatic.get(&i).cloned().unwrap_or_else(|| value.clone())),
                Atom::Sym(v) if ctx.definition(v).is_some() => bounded(ctx, value),
                Atom::Cos(a) | Atom::Sin(a) => match prismatic.keys().find(|i| a.contains(Var::Joint(**i))) {
                    Some(&i) => Err(fail(crate::diag::Diagnostic::unlocated(format!(
                        "joint {} is prismatic but its variable occurs in an angle",
                        i + 1
                    )))),
                    None => {
                        let x = revolute.iter().fold(a.clone(), |x, (v, angle)| x.subst(*v, angle));
                        Ok(if matches!(ctx.atom(id), Atom::Cos(_)) { ctx.cos(&x) } else { ctx.sin(&x) })
                    }
                },
                Atom::Sym(_) | Atom::Sqrt(_) => Ok(value.clone()),
            };
            image.map_err(|d| failure = Some(d)).ok()
        });
        let Some(out) = out else {
            return Err(failure.expect("a rule failed"));
        };
        let out: Vec<Poly> = out.iter().map(|e| bounded(&mut self.ctx, e)).collect::<Result<_, _>>()?;
        Ok(Transform::from_entries(&out))
    }
}

/// `t`, the pose of frame number `f` in frame 0, with each entry of more than one term replaced
/// by the named symbol [`Family::ENTRY`]`(f, k)`, defined (once) as the entry.
fn name_entries(ctx: &mut Ctx, f: usize, t: &Transform) -> Transform {
    let mut k = 0;
    t.map(|e| {
        let v = Var::Of(Family::ENTRY, f, k);
        k += 1;
        if e.term_count() <= 1 {
            e.clone()
        } else if ctx.definition(v).is_some() {
            ctx.var(v)
        } else {
            ctx.define(v, e.clone())
        }
    })
}

/// `T_parent,F` of a pose written in a robot file.
fn pose_transform(ctx: &mut Ctx, pose: &ExactPose) -> Transform {
    match pose {
        ExactPose::Matrix(m) => {
            let mut t = Transform::identity();
            for (i, row) in m.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    if j < 3 { t.r[i][j] = e.clone() } else { t.p[i] = e.clone() }
                }
            }
            t
        }
        ExactPose::XyzRpy { xyz, rpy } => {
            let [roll, pitch, yaw] = &**rpy;
            let (cr, sr) = (ctx.cos(roll), ctx.sin(roll));
            let (cp, sp) = (ctx.cos(pitch), ctx.sin(pitch));
            let (cy, sy) = (ctx.cos(yaw), ctx.sin(yaw));
            let (o, z) = (Poly::one, Poly::zero);
            let rot = |r: [[Poly; 3]; 3]| Transform { r, p: std::array::from_fn(|_| Poly::zero()) };
            let rx = rot([[o(), z(), z()], [z(), cr.clone(), sr.neg()], [z(), sr, cr]]);
            let ry = rot([[cp.clone(), z(), sp.clone()], [z(), o(), z()], [sp.neg(), z(), cp]]);
            let rz = rot([[cy.clone(), sy.neg(), z()], [sy, cy, z()], [z(), z(), o()]]);
            let mut t = rz.mul(&ry).mul(&rx).map(|e| ctx.simplify(e));
            t.p = (**xyz).clone();
            t
        }
    }
}

/// Every fixed frame: its local pose and its simplified `T0F`, parents first.
fn derive_fixed(ctx: &mut Ctx, robot: &Robot, links: &[Transform]) -> Result<Vec<NamedFrame>, Diagnostic> {
    let mut done: Vec<Option<NamedFrame>> = vec![None; robot.frames.len()];
    // Each pass resolves the frames whose parent is resolved; the loader has ruled out cycles.
    for _ in 0..=robot.frames.len() {
        for (i, f) in robot.frames.iter().enumerate() {
            if done[i].is_some() {
                continue;
            }
            let (link, parent_t0) = match &f.parent {
                FrameRef::Link(0) => (0, Transform::identity()),
                FrameRef::Link(k) => match links.get(k - 1) {
                    Some(t) => (*k, t.clone()),
                    None => return Err(unknown_parent(f)),
                },
                FrameRef::Named(p) => match robot.frames.iter().position(|o| &o.name == p) {
                    Some(j) => match &done[j] {
                        Some(nf) => (nf.link, nf.t0.clone()),
                        None => continue,
                    },
                    None => return Err(unknown_parent(f)),
                },
            };
            let local = pose_transform(ctx, &robot.exact().frames()[i]);
            let t0 = parent_t0.mul(&local).map(|e| ctx.simplify(e));
            done[i] = Some(NamedFrame { name: f.name.clone(), link, local, t0 });
        }
    }
    done.into_iter()
        .zip(&robot.frames)
        .map(|(d, f)| {
            d.ok_or_else(|| Diagnostic::new(format!("frame `{}`: its parents form a cycle", f.name), f.span.clone()))
        })
        .collect()
}

fn unknown_parent(f: &FixedFrame) -> Diagnostic {
    Diagnostic::new(format!("frame `{}`: its parent `{}` does not exist", f.name, f.parent.name()), f.span.clone())
}

/// The elementary transform of one row of the table.
pub(crate) fn dh_transform(
    ctx: &mut Ctx,
    conv: Convention,
    a: &Poly,
    alpha: &Angle,
    d: &Poly,
    theta: &Angle,
) -> Transform {
    let (ct, st) = (ctx.cos(theta), ctx.sin(theta));
    let (ca, sa) = (ctx.cos(alpha), ctx.sin(alpha));
    let z = Poly::zero;
    match conv {
        // Rx(α) Tx(a) Rz(θ) Tz(r): the seed's dhmatrix.
        Convention::Modified => Transform {
            r: [
                [ct.clone(), st.neg(), z()],
                [st.mul(&ca), ct.mul(&ca), sa.neg()],
                [st.mul(&sa), ct.mul(&sa), ca.clone()],
            ],
            p: [a.clone(), d.mul(&sa).neg(), d.mul(&ca)],
        },
        // Rz(θ) Tz(d) Tx(a) Rx(α).
        Convention::Standard => Transform {
            r: [
                [ct.clone(), st.mul(&ca).neg(), st.mul(&sa)],
                [st.clone(), ct.mul(&ca), ct.mul(&sa).neg()],
                [z(), sa.clone(), ca.clone()],
            ],
            p: [a.mul(&ct), a.mul(&st), d.clone()],
        },
    }
}
