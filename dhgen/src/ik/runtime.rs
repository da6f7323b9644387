//! The root solvers of the closed-form inverse kinematics, written once. The interpreter
//! behind `dhgen ik` calls them from here, and every generated module carries the items below
//! the marker `// Emitted:` verbatim (made private), after a prelude that sets the scalar
//! [`IkFloat`], the thresholds for it, and `ik_abs`, `ik_sqrt` and `ik_atan2` (through `libm`
//! under `no_std`; `ik_atan2` is the module's own branch-free kernel with the default
//! trigonometry, as `sin_cos` is, within 2 units in the last place of the library's). So the two
//! can never drift apart.
//!
//! A root comes with its sine and cosine ([`IkRoot`]): later steps read them instead of calling
//! `sin_cos` again. Each solver also returns a flag that says the root was taken where rounding
//! is amplified (a nearly double root, an ill-conditioned or inconsistent system): the caller
//! then checks the candidate against the forward model.

/// The scalar: `f64` here; a generated module sets its own (`f64` or `f32`).
pub type IkFloat = f64;

/// `x sin u + y cos u = w` with `x² + y²` under this says nothing of `u`.
pub const IK_TINY: IkFloat = 1e-24;
/// How far below zero (relative) a discriminant may be and still count as zero.
pub const IK_REL: IkFloat = 1e-10;
/// How close to a double root (relative) a root is flagged: rounding there is amplified (1e-6
/// let a UR5 wrist at `q5 = 1e-3` through 1.7e-8 off its pose).
pub const IK_NEAR: IkFloat = 1e-2;
/// How far off the unit circle a system's solution, or how close to zero a quadratic's
/// discriminant (relative), may be before it is flagged.
pub const IK_WEAK: IkFloat = 1e-6;
/// A system whose normal matrix has `det / trace²` under this is singular (its rows parallel).
pub const IK_SINGULAR: IkFloat = 1e-24;
/// A system whose normal matrix has `det / trace²` under this is flagged: its smallest singular
/// value is under 0.5% of its largest.
pub const IK_COND: IkFloat = 2.5e-5;

/// How close to the real axis (relative to `1 + x²`) an eigenvalue `x` of the general 6R
/// elimination must be to give a candidate: a double root that rounding splits into a complex
/// pair is within about the square root of the precision (1e-8), a genuine pair further.
pub const IK_REAL: IkFloat = 1e-5;
/// The general 6R elimination's leading matrix is singular (its smallest LU pivot over its
/// largest under this): another offset, or another joint order, is tried.
pub const IK_LEAD: IkFloat = 1e-10;

/// How far past a joint limit a value may be and still be inside it, relative to the limit's
/// size (`1 + |limit|`): rounding.
pub const IK_SLACK: IkFloat = 1e-9;
/// Two solutions closer than this in every joint (a prismatic one relative to the arm's size)
/// are one.
pub const IK_SAME: IkFloat = 1e-6;

/// π.
pub const IK_PI: IkFloat = core::f64::consts::PI;

/// `|x|`.
pub fn ik_abs(x: IkFloat) -> IkFloat {
    x.abs()
}

/// `√x`.
pub fn ik_sqrt(x: IkFloat) -> IkFloat {
    x.sqrt()
}

/// `atan2(y, x)`.
pub fn ik_atan2(y: IkFloat, x: IkFloat) -> IkFloat {
    y.atan2(x)
}

// Emitted:

/// A root with its sine and cosine: `(u, sin u, cos u)`.
pub type IkRoot = (IkFloat, IkFloat, IkFloat);

/// The two roots `(u, sin u, cos u)` of `x sin u + y cos u = w`, or `None` beyond reach (or when
/// `x` and `y` vanish): with `x = ρ cos β`, `y = ρ sin β`, `sin(u + β) = w / ρ` and
/// `cos(u + β) = ±√(ρ² - w²) / ρ`. The flag says the roots are nearly double (a stretched arm),
/// where rounding matters.
pub fn ik_sincos_roots(x: IkFloat, y: IkFloat, w: IkFloat) -> Option<([IkRoot; 2], bool)> {
    let rho2 = x * x + y * y;
    if rho2 <= IK_TINY {
        return None;
    }
    let d = rho2 - w * w;
    if d < -IK_REL * rho2 {
        return None;
    }
    let r = ik_sqrt(d.max(0.0));
    // `atan2` of the numerators (`ρ²` is positive), one division for the four quotients.
    let (sn1, cn1) = (w * x - r * y, r * x + w * y);
    let inv = 1.0 / rho2;
    let (s1, c1) = (sn1 * inv, cn1 * inv);
    let (s2, c2) = ((w * x + r * y) * inv, (w * y - r * x) * inv);
    let u1 = ik_atan2(sn1, cn1);
    // Where `x`, `y` or `w` is 0 the second root mirrors the first (`s2 = -s1, c2 = c1`,
    // `s2 = s1, c2 = -c1`, or both opposite), exactly as computed above: one `atan2` instead of
    // two, and no test where the generated code has the 0 as a constant.
    let u2 = if x == 0.0 {
        -u1
    } else if y == 0.0 {
        if s1.is_sign_negative() { -IK_PI - u1 } else { IK_PI - u1 }
    } else if w == 0.0 {
        if s1.is_sign_negative() { u1 + IK_PI } else { u1 - IK_PI }
    } else {
        ik_atan2(s2, c2)
    };
    Some(([(u1, s1, c1), (u2, s2, c2)], d < IK_NEAR * rho2))
}

/// Whether `x sin u + y cos u = w` says nothing of `u` (all three vanish: `0 = 0`, a pose
/// where the unknown is free, as a wrist's first axis when the tool points along it): the
/// unknown then takes its value in `q0`, as where a system degenerates.
pub fn ik_says_nothing(x: IkFloat, y: IkFloat, w: IkFloat) -> bool {
    x * x + y * y <= IK_TINY && w * w <= IK_TINY
}

/// The root `(u, sin u, cos u)` of the equations `x_i sin u + y_i cos u = w_i` (rows
/// `[x_i, y_i, w_i]`, of length dimension `dims[i]`, divided by the arm's size `scale` to that
/// power so that every row weighs alike), in least squares for `(sin u, cos u)`; `None` when
/// the rows are all parallel (or empty). The flag says the system is ill-conditioned (its
/// smallest singular value small beside its largest: nearly parallel rows, or one nearly empty
/// beside the others) or inconsistent (the solution off the unit circle): then the root is
/// checked.
pub fn ik_sincos_system(rows: &[[IkFloat; 3]], dims: &[u8], scale: IkFloat) -> Option<(IkRoot, bool)> {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (row, dim) in rows.iter().zip(dims) {
        let k = match dim {
            0 => 1.0,
            1 => 1.0 / scale,
            _ => 1.0 / (scale * scale),
        };
        let (x, y, w) = (k * row[0], k * row[1], k * row[2]);
        a11 += x * x;
        a12 += x * y;
        a22 += y * y;
        b1 += x * w;
        b2 += y * w;
    }
    let trace = a11 + a22;
    let det = a11 * a22 - a12 * a12;
    if det.is_nan() || det <= IK_SINGULAR * trace * trace {
        return None;
    }
    // `(sin u, cos u)` times `det` (positive): their `atan2`, and the quotients by their
    // length, without dividing by `det` first.
    let (s, c) = (a22 * b1 - a12 * b2, a11 * b2 - a12 * b1);
    let n = ik_sqrt(s * s + c * c);
    if n == 0.0 {
        return None;
    }
    let weak = det < IK_COND * trace * trace || ik_abs(n - det) > IK_WEAK * det;
    let inv = 1.0 / n;
    Some(((ik_atan2(s, c), s * inv, c * inv), weak))
}

/// The real roots of `a u² + b u + c = 0` (one root twice when `a` vanishes), or `None`; the
/// flag says they are nearly double.
pub fn ik_quadratic_roots(a: IkFloat, b: IkFloat, c: IkFloat) -> Option<([IkFloat; 2], bool)> {
    let size = ik_abs(a) + ik_abs(b) + ik_abs(c);
    if ik_abs(a) <= 1e-12 * size {
        return if ik_abs(b) > 1e-12 * size { Some(([-c / b, -c / b], true)) } else { None };
    }
    let d = b * b - 4.0 * a * c;
    if d < -IK_REL * (b * b + ik_abs(4.0 * a * c)) {
        return None;
    }
    let weak = d < IK_WEAK * (b * b + ik_abs(4.0 * a * c));
    let r = ik_sqrt(d.max(0.0));
    // The numerically stable pair of roots.
    let t = -0.5 * (b + if b < 0.0 { -r } else { r });
    if t == 0.0 {
        return Some(([0.0, 0.0], weak));
    }
    Some(([t / a, c / t], weak))
}

/// `x` in `(-π, π]`, by whole turns (sums of roots span a few); not finite, as it is.
pub fn ik_wrap(x: IkFloat) -> IkFloat {
    if !x.is_finite() {
        return x;
    }
    let pi = IK_PI;
    let mut y = x;
    while y > pi {
        y -= 2.0 * pi;
    }
    while y <= -pi {
        y += 2.0 * pi;
    }
    y
}

/// Whether `a` and `b` are one configuration: every joint within [`IK_SAME`] (a prismatic one
/// relative to the arm's size `scale`), a revolute one modulo one or two whole turns (the
/// solvers' values are within two turns of each other: roots in `(-π, π]`, limits a few turns
/// wide).
pub fn ik_same(a: &[IkFloat], b: &[IkFloat], revolute: &[bool], scale: IkFloat) -> bool {
    let tau = 2.0 * IK_PI;
    for k in 0..a.len() {
        let d = ik_abs(a[k] - b[k]);
        let same = if revolute[k] {
            d < IK_SAME || ik_abs(d - tau) < IK_SAME || ik_abs(d - 2.0 * tau) < IK_SAME
        } else {
            d < IK_SAME * scale
        };
        if !same {
            return false;
        }
    }
    true
}

/// A joint's limits `(lo, hi)` as [`ik_into_limits`] and `ik_next_turn` test them: widened by
/// the slack [`IK_SLACK`], relative to their size, so that a value rounded just past a limit
/// stays inside; `(-∞, ∞)` for a joint without limits. Computed once a robot, not a candidate
/// (the generated modules' `IK_BOUNDS` is [`ik_bounds`] of their limits, computed by the
/// compiler).
pub const fn ik_bound(limit: (IkFloat, IkFloat)) -> (IkFloat, IkFloat) {
    let (lo, hi) = limit;
    if !(hi - lo).is_finite() {
        return (IkFloat::NEG_INFINITY, IkFloat::INFINITY);
    }
    let size = if lo.abs() > hi.abs() { lo.abs() } else { hi.abs() };
    let slack = IK_SLACK * (1.0 + size);
    (lo - slack, hi + slack)
}

/// [`ik_bound`] of every joint's limits.
pub const fn ik_bounds<const N: usize>(limits: [(IkFloat, IkFloat); N]) -> [(IkFloat, IkFloat); N] {
    let mut out = limits;
    let mut k = 0;
    while k < N {
        out[k] = ik_bound(limits[k]);
        k += 1;
    }
    out
}

/// Moves `q` into the joint `bounds` (each [`ik_bound`] of the joint's limits) by whole turns of
/// its revolute joints: each to its lowest turn inside them, or into `(-π, π]` without limits.
/// `false` when some joint fits no turn (or is not finite). `ik_next_turn` then gives the other
/// turns that fit.
pub fn ik_into_limits(q: &mut [IkFloat], bounds: &[(IkFloat, IkFloat)], revolute: &[bool]) -> bool {
    (0..q.len()).all(|k| ik_into_bound(&mut q[k], bounds[k], revolute[k]))
}

/// Whether one joint's value fits its `bound` (an [`ik_bound`]) at some whole turn, as
/// [`ik_into_limits`] asks of each joint: a closed form asks it of a joint as soon as a step
/// solves it, and solves no branch under a value that fits no turn.
pub fn ik_fits(x: IkFloat, bound: (IkFloat, IkFloat), revolute: bool) -> bool {
    let mut x = x;
    ik_into_bound(&mut x, bound, revolute)
}

/// [`ik_into_limits`] of one joint.
fn ik_into_bound(x: &mut IkFloat, bound: (IkFloat, IkFloat), revolute: bool) -> bool {
    let tau = 2.0 * IK_PI;
    let (lo, hi) = bound;
    if !x.is_finite() {
        return false;
    }
    if revolute {
        if lo == IkFloat::NEG_INFINITY {
            *x = ik_wrap(*x);
            return true;
        }
        while *x < lo {
            *x += tau;
        }
        while *x - tau >= lo {
            *x -= tau;
        }
    }
    *x >= lo && *x <= hi
}

/// The next copy of `q` (from [`ik_into_limits`]) by whole turns inside the `bounds`, counting
/// like an odometer over the revolute joints whose bounds span more than a turn: the first
/// that can turn once more does, the ones before it go back to their lowest turn. `false` after
/// the last copy (`q` is then back at the first).
pub fn ik_next_turn(q: &mut [IkFloat], bounds: &[(IkFloat, IkFloat)], revolute: &[bool]) -> bool {
    let tau = 2.0 * IK_PI;
    for k in 0..q.len() {
        let (lo, hi) = bounds[k];
        if !revolute[k] || !(hi - lo).is_finite() || hi - lo < tau {
            continue;
        }
        if q[k] + tau <= hi {
            q[k] += tau;
            return true;
        }
        while q[k] - tau >= lo {
            q[k] -= tau;
        }
    }
    false
}

/// The pose error of `m` against `t`: the largest difference of a rotation entry, or of a
/// position coordinate over the arm's size `scale`.
pub fn ik_pose_error(m: &[[IkFloat; 4]; 4], t: &[[IkFloat; 4]; 4], scale: IkFloat) -> IkFloat {
    let mut e: IkFloat = 0.0;
    for (mr, tr) in m.iter().zip(t).take(3) {
        for j in 0..3 {
            e = e.max(ik_abs(mr[j] - tr[j]));
        }
        e = e.max(ik_abs(mr[3] - tr[3]) / scale);
    }
    e
}

/// The error from `m` to `t` in the frame of `m`: the position over the arm's size `scale`, then
/// the small-angle rotation vector `½ Σ m_k × t_k`.
pub fn ik_twist(m: &[[IkFloat; 4]; 4], t: &[[IkFloat; 4]; 4], scale: IkFloat) -> [IkFloat; 6] {
    let mut w = [0.0; 3];
    for k in 0..3 {
        let (a, b) = ([m[0][k], m[1][k], m[2][k]], [t[0][k], t[1][k], t[2][k]]);
        w[0] += 0.5 * (a[1] * b[2] - a[2] * b[1]);
        w[1] += 0.5 * (a[2] * b[0] - a[0] * b[2]);
        w[2] += 0.5 * (a[0] * b[1] - a[1] * b[0]);
    }
    let mut e = [0.0; 6];
    for i in 0..3 {
        for r in 0..3 {
            e[i] += m[r][i] * (t[r][3] - m[r][3]) / scale;
            e[i + 3] += m[r][i] * w[r];
        }
    }
    e
}

/// Solves `a x = b` in place (`a` row-major, `n × n` for `n = b.len()`), by Gaussian
/// elimination with partial pivoting; `false` when `a` is singular.
pub fn ik_solve(a: &mut [IkFloat], b: &mut [IkFloat]) -> bool {
    let n = b.len();
    for c in 0..n {
        let mut p = c;
        for r in c + 1..n {
            if ik_abs(a[r * n + c]) > ik_abs(a[p * n + c]) {
                p = r;
            }
        }
        if ik_abs(a[p * n + c]) < 1e-300 {
            return false;
        }
        for k in 0..n {
            a.swap(c * n + k, p * n + k);
        }
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r * n + c] / a[c * n + c];
            for k in c..n {
                a[r * n + k] -= f * a[c * n + k];
            }
            b[r] -= f * b[c];
        }
    }
    for c in (0..n).rev() {
        let mut s = b[c];
        for k in c + 1..n {
            s -= a[c * n + k] * b[k];
        }
        b[c] = s / a[c * n + c];
    }
    true
}

/// The length of the scratch space [`ik_levenberg_marquardt`] needs for `n` joints.
pub const fn ik_work(n: usize) -> usize {
    6 * n + 2 * n * n + 3 * n
}

/// Levenberg-Marquardt from the seed in `q` towards `target`: `fk` gives a joint vector's pose,
/// `jacobian_end` writes its geometric Jacobian in the end frame (6 rows `vx vy vz wx wy wz`,
/// row-major, one column a joint); each step is kept within `limits`. `true` once the pose error
/// ([`ik_pose_error`]) is at most `converged`, with the solution in `q`; `false` if it does not
/// get there within `iterations`. `work` is scratch of [`ik_work`]`(q.len())` values at least,
/// so that the generated modules do not allocate.
#[allow(clippy::too_many_arguments)]
pub fn ik_levenberg_marquardt(
    target: &[[IkFloat; 4]; 4],
    q: &mut [IkFloat],
    fk: impl Fn(&[IkFloat]) -> [[IkFloat; 4]; 4],
    jacobian_end: impl Fn(&[IkFloat], &mut [IkFloat]),
    limits: &[(IkFloat, IkFloat)],
    (scale, converged, iterations): (IkFloat, IkFloat, usize),
    work: &mut [IkFloat],
) -> bool {
    let n = q.len();
    let (j, rest) = work.split_at_mut(6 * n);
    let (jtj, rest) = rest.split_at_mut(n * n);
    let (a, rest) = rest.split_at_mut(n * n);
    let (g, rest) = rest.split_at_mut(n);
    let (dq, trial) = rest.split_at_mut(n);
    let trial = &mut trial[..n];
    ik_hold(q, limits);
    let mut m = fk(q);
    let mut e = ik_twist(&m, target, scale);
    let mut cost: IkFloat = e.iter().map(|x| x * x).sum();
    let mut lambda: IkFloat = 1e-3;
    for _ in 0..iterations {
        if ik_pose_error(&m, target, scale) <= converged {
            return true;
        }
        jacobian_end(q, j);
        ik_hold_columns(j, limits);
        jtj.fill(0.0);
        g.fill(0.0);
        for r in 0..6 {
            let wr = if r < 3 { 1.0 / scale } else { 1.0 };
            for c in 0..n {
                let jc = j[r * n + c] * wr;
                g[c] += jc * e[r];
                for d in 0..n {
                    jtj[c * n + d] += jc * j[r * n + d] * wr;
                }
            }
        }
        let mut improved = false;
        for _ in 0..12 {
            a.copy_from_slice(jtj);
            dq.copy_from_slice(g);
            for k in 0..n {
                a[k * n + k] += lambda * (1.0 + jtj[k * n + k]);
            }
            if !ik_solve(a, dq) {
                lambda *= 10.0;
                continue;
            }
            for k in 0..n {
                trial[k] = (q[k] + dq[k]).clamp(limits[k].0, limits[k].1);
            }
            let mt = fk(trial);
            let et = ik_twist(&mt, target, scale);
            let ct: IkFloat = et.iter().map(|x| x * x).sum();
            if ct < cost {
                q.copy_from_slice(trial);
                m = mt;
                e = et;
                cost = ct;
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
    ik_pose_error(&m, target, scale) <= converged
}

/// The joints whose limits are one value (held: a joint given to a numeric solver) set to it.
pub fn ik_hold(q: &mut [IkFloat], limits: &[(IkFloat, IkFloat)]) {
    for (x, &(lo, hi)) in q.iter_mut().zip(limits) {
        if lo == hi {
            *x = lo;
        }
    }
}

/// The Jacobian's columns (`j`: rows of `limits.len()` entries) of the held joints zeroed: the
/// steps leave them where they are, and the other joints move as the goal needs without them.
pub fn ik_hold_columns(j: &mut [IkFloat], limits: &[(IkFloat, IkFloat)]) {
    let n = limits.len();
    for (c, &(lo, hi)) in limits.iter().enumerate() {
        if lo == hi {
            for row in j.chunks_exact_mut(n) {
                row[c] = 0.0;
            }
        }
    }
}

/// How far the pose `m` is from `t`: the distance between their origins (in the pose's unit)
/// and the angle of the rotation between them (radians, in `[0, π]`).
pub fn ik_residual(m: &[[IkFloat; 4]; 4], t: &[[IkFloat; 4]; 4]) -> (IkFloat, IkFloat) {
    let (mut d, mut w, mut tr) = (0.0, [0.0; 3], 0.0);
    for r in 0..3 {
        d += (m[r][3] - t[r][3]) * (m[r][3] - t[r][3]);
    }
    for k in 0..3 {
        let (a, b) = ([m[0][k], m[1][k], m[2][k]], [t[0][k], t[1][k], t[2][k]]);
        tr += a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        w[0] += 0.5 * (a[1] * b[2] - a[2] * b[1]);
        w[1] += 0.5 * (a[2] * b[0] - a[0] * b[2]);
        w[2] += 0.5 * (a[0] * b[1] - a[1] * b[0]);
    }
    let s = ik_sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    (ik_sqrt(d), ik_atan2(s, 0.5 * (tr - 1.0)))
}

/// Projects the rotation part of `t` onto the nearest rotation (the orthogonal factor of its
/// polar decomposition, by Newton's iteration `R ← (R + R⁻ᵀ) / 2`) when it is off orthonormal
/// by more than rounding and at most `within`; returns how far it was off (the largest entry
/// of `RᵀR - I`), or infinity for a matrix that is no rotation (a negative determinant, or
/// off by more than `within`, left as it is).
pub fn ik_orthonormalize(t: &mut [[IkFloat; 4]; 4], within: IkFloat) -> IkFloat {
    let off = |t: &[[IkFloat; 4]; 4]| {
        let mut e: IkFloat = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let d = t[0][i] * t[0][j] + t[1][i] * t[1][j] + t[2][i] * t[2][j];
                e = e.max(ik_abs(d - if i == j { 1.0 } else { 0.0 }));
            }
        }
        e
    };
    let first = off(t);
    if first <= 8.0 * IkFloat::EPSILON {
        return first;
    }
    let det = t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1]) - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0])
        + t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0]);
    if first > within || det <= 0.0 {
        return IkFloat::INFINITY;
    }
    for _ in 0..8 {
        // R⁻ᵀ is the cofactor matrix over the determinant.
        let r = [[t[0][0], t[0][1], t[0][2]], [t[1][0], t[1][1], t[1][2]], [t[2][0], t[2][1], t[2][2]]];
        let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
            + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
        for i in 0..3 {
            for j in 0..3 {
                let (i1, i2, j1, j2) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
                let cof = r[i1][j1] * r[i2][j2] - r[i1][j2] * r[i2][j1];
                t[i][j] = 0.5 * (r[i][j] + cof / det);
            }
        }
        if off(t) <= 8.0 * IkFloat::EPSILON {
            break;
        }
    }
    first
}

/// The length of the scratch space [`ik_closest`] needs for `n` joints.
pub const fn ik_closest_work(n: usize) -> usize {
    6 * n + (n + 3) * (n + 3) + (n + 3)
}

/// The joints nearest `q` that put the frame's origin on `target`'s and turn the frame as
/// close to `target`'s rotation as the joints left free by the position allow: Gauss-Newton
/// steps of the constrained least squares `min |J_o dq - e_o|² subject to J_p dq = e_p`
/// (the position rows of the end-frame Jacobian `jacobian_end` over the arm's size `scale`,
/// the rotation rows, and the error [`ik_twist`]), each solved through its KKT system. The
/// rotation error's stationary points there are the closest rotation's (its gradient is `cos θ`
/// times the one these steps null). For arms with fewer than six joints, whose pose equations
/// are overdetermined. `true` once the position error (over `scale`) is at most `converged`
/// and the steps have come to rest (or `iterations` are spent with the position reached);
/// `work` is scratch of [`ik_closest_work`]`(q.len())` values.
pub fn ik_closest(
    target: &[[IkFloat; 4]; 4],
    q: &mut [IkFloat],
    fk: impl Fn(&[IkFloat]) -> [[IkFloat; 4]; 4],
    jacobian_end: impl Fn(&[IkFloat], &mut [IkFloat]),
    (scale, converged, iterations): (IkFloat, IkFloat, usize),
    work: &mut [IkFloat],
) -> bool {
    let n = q.len();
    let k = n + 3;
    let (j, rest) = work.split_at_mut(6 * n);
    let (a, rest) = rest.split_at_mut(k * k);
    let b = &mut rest[..k];
    let mut e = ik_twist(&fk(q), target, scale);
    let position = |e: &[IkFloat; 6]| ik_abs(e[0]).max(ik_abs(e[1])).max(ik_abs(e[2]));
    for _ in 0..iterations {
        jacobian_end(q, j);
        a.fill(0.0);
        b.fill(0.0);
        for c in 0..n {
            for d in 0..n {
                let mut s = 0.0;
                for r in 3..6 {
                    s += j[r * n + c] * j[r * n + d];
                }
                a[c * k + d] = s;
            }
            // A little damping keeps the joints the position and the rotation both leave free
            // where they are.
            a[c * k + c] += 1e-9 * (1.0 + a[c * k + c]);
            for r in 3..6 {
                b[c] += j[r * n + c] * e[r];
            }
            for r in 0..3 {
                let jp = j[r * n + c] / scale;
                a[c * k + n + r] = jp;
                a[(n + r) * k + c] = jp;
            }
        }
        for r in 0..3 {
            // A tiny regularisation where the position rows are dependent (a planar arm); it
            // leaves the position short by itself times the multiplier, far under `converged`.
            a[(n + r) * k + n + r] = -0.01 * IkFloat::EPSILON;
            b[n + r] = e[r];
        }
        if !ik_solve(a, b) {
            return false;
        }
        let mut step: IkFloat = 0.0;
        for c in 0..n {
            // At most half a radian (or half the arm's size) a step.
            let d = b[c].clamp(-0.5, 0.5);
            q[c] += d;
            step = step.max(ik_abs(d));
        }
        e = ik_twist(&fk(q), target, scale);
        if !position(&e).is_finite() {
            return false;
        }
        if position(&e) <= converged && step <= converged {
            return true;
        }
    }
    position(&e) <= converged
}

/// A task that gives less than a pose: the frame's origin at a point (`.0`), one of its axes
/// (0: `x`, 1: `y`, 2: `z`) along a unit direction (`.1`), or both.
pub type IkGoal = (Option<[IkFloat; 3]>, Option<(usize, [IkFloat; 3])>);

/// A pose with its origin at `p` and its axis `axis` (0: `x`, 1: `y`, 2: `z`) along the unit
/// direction `d`, the two other axes completing it to a rotation (the next axis from the base
/// axis least aligned with `d`, taken perpendicular). The completion of a position and a
/// direction where a joint turns the frame about that axis alone: any rotation about it is
/// reached, that joint absorbing the choice.
pub fn ik_complete_pose(p: &[IkFloat; 3], axis: usize, d: &[IkFloat; 3]) -> [[IkFloat; 4]; 4] {
    let (a0, a1, a2) = (ik_abs(d[0]), ik_abs(d[1]), ik_abs(d[2]));
    let k = if a0 <= a1 && a0 <= a2 {
        0
    } else if a1 <= a2 {
        1
    } else {
        2
    };
    // u = e_k - (e_k . d) d, made a unit vector; v = d x u.
    let mut u = [0.0; 3];
    for r in 0..3 {
        u[r] = -d[k] * d[r];
    }
    u[k] += 1.0;
    let n = ik_sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for x in u.iter_mut() {
        *x /= n;
    }
    let v = [d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]];
    let mut m = [[0.0; 4]; 4];
    for r in 0..3 {
        m[r][axis] = d[r];
        m[r][(axis + 1) % 3] = u[r];
        m[r][(axis + 2) % 3] = v[r];
        m[r][3] = p[r];
    }
    m[3][3] = 1.0;
    m
}

/// How far the pose `m` is from the goal `g`: the distance between the origins (0 when `g`
/// gives none) and the angle between the axis and the direction (radians; 0 when `g` gives none).
pub fn ik_task_residual(g: &IkGoal, m: &[[IkFloat; 4]; 4]) -> (IkFloat, IkFloat) {
    let mut position = 0.0;
    if let Some(p) = g.0 {
        let mut d2 = 0.0;
        for r in 0..3 {
            d2 += (m[r][3] - p[r]) * (m[r][3] - p[r]);
        }
        position = ik_sqrt(d2);
    }
    let mut orientation = 0.0;
    if let Some((a, d)) = g.1 {
        // The angle from its sine and cosine, well conditioned at both ends.
        let (mut dot, mut cross) = (0.0, [0.0; 3]);
        for r in 0..3 {
            dot += m[r][a] * d[r];
            let (i, j) = ((r + 1) % 3, (r + 2) % 3);
            cross[r] = m[i][a] * d[j] - m[j][a] * d[i];
        }
        let s = ik_sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]);
        orientation = ik_atan2(s, dot);
    }
    (position, orientation)
}

/// The goal's error as [`ik_pose_error`] measures a pose's: the largest of the position's
/// difference over the arm's size `scale` and the direction's entries' differences.
pub fn ik_task_error(g: &IkGoal, m: &[[IkFloat; 4]; 4], scale: IkFloat) -> IkFloat {
    let mut e: IkFloat = 0.0;
    for r in 0..3 {
        if let Some(p) = g.0 {
            e = e.max(ik_abs(m[r][3] - p[r]) / scale);
        }
        if let Some((a, d)) = g.1 {
            e = e.max(ik_abs(m[r][a] - d[r]));
        }
    }
    e
}

/// The length of the scratch space [`ik_task_lm`] needs for `n` joints.
pub const fn ik_task_work(n: usize) -> usize {
    6 * n + 6 * n + 2 * n * n + 3 * n
}

/// Levenberg-Marquardt on a goal's equations from the seed in `q`: the origin's three (over the
/// arm's size `scale`) and the axis's three, with the geometric Jacobian `jacobian_end` in the
/// end frame (as [`ik_levenberg_marquardt`] reads it) taken into the pose's frame; each step is
/// kept within `limits` (a joint held at a value has both limits at it). The joints the goal
/// leaves free move least (the damping keeps them). `true` once [`ik_task_error`] is at most
/// `converged`, with the solution in `q`. `work` is scratch of [`ik_task_work`]`(q.len())`.
#[allow(clippy::too_many_arguments)]
pub fn ik_task_lm(
    g: &IkGoal,
    q: &mut [IkFloat],
    fk: impl Fn(&[IkFloat]) -> [[IkFloat; 4]; 4],
    jacobian_end: impl Fn(&[IkFloat], &mut [IkFloat]),
    limits: &[(IkFloat, IkFloat)],
    (scale, converged, iterations): (IkFloat, IkFloat, usize),
    work: &mut [IkFloat],
) -> bool {
    let n = q.len();
    let (je, rest) = work.split_at_mut(6 * n);
    let (j, rest) = rest.split_at_mut(6 * n);
    let (jtj, rest) = rest.split_at_mut(n * n);
    let (a, rest) = rest.split_at_mut(n * n);
    let (grad, rest) = rest.split_at_mut(n);
    let (dq, trial) = rest.split_at_mut(n);
    let trial = &mut trial[..n];
    // The residual rows: `(p - o) / scale`, `d - axis`.
    let residual = |m: &[[IkFloat; 4]; 4]| -> [IkFloat; 6] {
        let mut e = [0.0; 6];
        for r in 0..3 {
            if let Some(p) = g.0 {
                e[r] = (p[r] - m[r][3]) / scale;
            }
            if let Some((ax, d)) = g.1 {
                e[3 + r] = d[r] - m[r][ax];
            }
        }
        e
    };
    ik_hold(q, limits);
    let mut m = fk(q);
    let mut e = residual(&m);
    let mut cost: IkFloat = e.iter().map(|x| x * x).sum();
    let mut lambda: IkFloat = 1e-3;
    for _ in 0..iterations {
        if ik_task_error(g, &m, scale) <= converged {
            return true;
        }
        jacobian_end(q, je);
        // Into the pose's frame: v = R v_end, w = R w_end; then the axis's rows w × axis.
        for c in 0..n {
            let mut v = [0.0; 3];
            let mut w = [0.0; 3];
            for r in 0..3 {
                for k in 0..3 {
                    v[r] += m[r][k] * je[k * n + c];
                    w[r] += m[r][k] * je[(k + 3) * n + c];
                }
            }
            for r in 0..3 {
                j[r * n + c] = if g.0.is_some() { v[r] / scale } else { 0.0 };
                j[(r + 3) * n + c] = match g.1 {
                    Some((ax, _)) => {
                        let (i, k) = ((r + 1) % 3, (r + 2) % 3);
                        w[i] * m[k][ax] - w[k] * m[i][ax]
                    }
                    None => 0.0,
                };
            }
        }
        ik_hold_columns(j, limits);
        jtj.fill(0.0);
        grad.fill(0.0);
        for r in 0..6 {
            for c in 0..n {
                grad[c] += j[r * n + c] * e[r];
                for d in 0..n {
                    jtj[c * n + d] += j[r * n + c] * j[r * n + d];
                }
            }
        }
        let mut improved = false;
        for _ in 0..12 {
            a.copy_from_slice(jtj);
            dq.copy_from_slice(grad);
            for k in 0..n {
                a[k * n + k] += lambda * (1.0 + jtj[k * n + k]);
            }
            if !ik_solve(a, dq) {
                lambda *= 10.0;
                continue;
            }
            for k in 0..n {
                trial[k] = (q[k] + dq[k]).clamp(limits[k].0, limits[k].1);
            }
            let mt = fk(trial);
            let et = residual(&mt);
            let ct: IkFloat = et.iter().map(|x| x * x).sum();
            if ct < cost {
                q.copy_from_slice(trial);
                m = mt;
                e = et;
                cost = ct;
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
    ik_task_error(g, &m, scale) <= converged
}

/// The `k`-th prime (`k = 0` gives 2), by trial division: the bases of [`ik_seed`]'s Halton
/// sequence, one a joint.
pub fn ik_prime(k: usize) -> u32 {
    let mut found = 0;
    let mut p: u32 = 1;
    while found <= k {
        p += 1;
        let mut d = 2;
        while d * d <= p && !p.is_multiple_of(d) {
            d += 1;
        }
        if d * d > p {
            found += 1;
        }
    }
    p
}

/// The radical inverse of `i` in `base`, in `[0, 1)`: the Halton sequence's `i`-th term.
pub fn ik_halton(i: usize, base: u32) -> IkFloat {
    let b = base as usize;
    let (mut i, mut f, mut r): (usize, IkFloat, IkFloat) = (i, 1.0, 0.0);
    while i > 0 {
        f /= base as IkFloat;
        r += f * (i % b) as IkFloat;
        i /= b;
    }
    r
}

/// Seed `k` of the numeric solver's restarts, into `out`: `q0` itself for `k = 0`, then the
/// `k`-th point of a Halton sequence (a prime base a joint) spread over the limits (a revolute
/// joint without limits over `[-π, π)`, a prismatic one over `[-scale, scale)`). Deterministic,
/// and it fills the joint space evenly, so that a reachable pose is found from one of them.
pub fn ik_seed(
    k: usize,
    q0: &[IkFloat],
    limits: &[(IkFloat, IkFloat)],
    revolute: &[bool],
    scale: IkFloat,
    out: &mut [IkFloat],
) {
    for j in 0..out.len() {
        out[j] = if k == 0 {
            q0[j]
        } else {
            let h = ik_halton(k, ik_prime(j));
            let (lo, hi) = limits[j];
            if lo > IkFloat::NEG_INFINITY && hi < IkFloat::INFINITY {
                lo + h * (hi - lo)
            } else if revolute[j] {
                (2.0 * h - 1.0) * IK_PI
            } else {
                (2.0 * h - 1.0) * scale
            }
        };
    }
}

/// The seeds of one pass of [`ik_search`], `q0`'s included: the search ends after the first
/// pass that found a solution.
pub const IK_PASS: usize = 12;

/// The numeric solver's search, the same in `dhgen ik` and the generated modules: `solve` (one
/// run from a seed, for some iterations; it returns how many solutions are kept so far) from
/// `q0` itself with `first` iterations, then from seeds `1..=restarts` of [`ik_seed`] with
/// `iterations` each, in passes of [`IK_PASS`] seeds. It ends as soon as `max` solutions are
/// kept, or at the end of the first pass that kept one: a reachable pose costs one pass (`q0`
/// and 11 seeds), not the whole budget, and an unreachable one the whole budget. `seed` is
/// scratch of one value a joint.
pub fn ik_search(
    q0: &[IkFloat],
    (limits, revolute, scale): (&[(IkFloat, IkFloat)], &[bool], IkFloat),
    (restarts, first, iterations, max): (usize, usize, usize, usize),
    seed: &mut [IkFloat],
    mut solve: impl FnMut(&[IkFloat], usize) -> usize,
) {
    for k in 0..=restarts {
        ik_seed(k, q0, limits, revolute, scale, seed);
        let kept = solve(seed, if k == 0 { first } else { iterations });
        if kept >= max || (kept > 0 && (k + 1) % IK_PASS == 0) {
            return;
        }
    }
}

/// The free joints' search of a redundant arm's closed form, the same in `dhgen ik` and the
/// generated modules: at step `k = 0, 1, 2, ...` each free joint `free[i]` takes
/// `c + o_k h` (`o_k = 0, 1, -1, 2, -2, ...`), outward from its value `c` in `q0` (moved into
/// its limits), where `h` is its limits' span divided by `sweep` (2π for a revolute joint
/// without limits, twice the arm's size `scale` for a prismatic one). A value past a limit is
/// skipped; the search ends when `solve` (the closed form at those values, into `values`: one a
/// free joint) returns `true`, or after `2 sweep + 1` steps.
pub fn ik_free_search(
    q0: &[IkFloat],
    free: &[usize],
    (limits, revolute, scale): (&[(IkFloat, IkFloat)], &[bool], IkFloat),
    sweep: usize,
    values: &mut [IkFloat],
    mut solve: impl FnMut(&[IkFloat]) -> bool,
) {
    for k in 0..=2 * sweep {
        let o = if k % 2 == 1 { (k / 2 + 1) as IkFloat } else { -((k / 2) as IkFloat) };
        let mut inside = true;
        for (i, &j) in free.iter().enumerate() {
            let (lo, hi) = limits[j];
            let bounded = lo > IkFloat::NEG_INFINITY && hi < IkFloat::INFINITY;
            let span = if bounded {
                hi - lo
            } else if revolute[j] {
                2.0 * IK_PI
            } else {
                2.0 * scale
            };
            let c = if q0[j] < lo {
                lo
            } else if q0[j] > hi {
                hi
            } else {
                q0[j]
            };
            let v = c + o * span / sweep as IkFloat;
            inside &= !bounded || (lo..=hi).contains(&v);
            values[i] = v;
        }
        if inside && solve(values) {
            return;
        }
    }
}

/// A rigid transform, row-major, as the general 6R elimination reads and writes it.
pub type IkPose = [[IkFloat; 4]; 4];

/// The identity transform.
pub const IK_IDENTITY: IkPose =
    [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];

/// `a · b` of two rigid transforms (the bottom row `0 0 0 1` is taken as read).
pub fn ik_pose_mul(a: &IkPose, b: &IkPose) -> IkPose {
    let mut m = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..4 {
            m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
        m[i][3] += a[i][3];
    }
    m[3][3] = 1.0;
    m
}

/// The inverse of a rigid transform: `[Rᵀ, -Rᵀ p]`.
pub fn ik_pose_inverse(a: &IkPose) -> IkPose {
    let mut m = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[j][i];
        }
        m[i][3] = -(a[0][i] * a[0][3] + a[1][i] * a[1][3] + a[2][i] * a[2][3]);
    }
    m[3][3] = 1.0;
    m
}

/// `a · Rz(u)`, with `sin u` and `cos u` given.
pub fn ik_pose_rz(a: &IkPose, s: IkFloat, c: IkFloat) -> IkPose {
    let mut m = *a;
    for row in m.iter_mut().take(3) {
        let (x, y) = (row[0], row[1]);
        row[0] = c * x + s * y;
        row[1] = c * y - s * x;
    }
    m
}

/// The fourteen quantities of Raghavan and Roth for a transform whose last joint's axis is the
/// `z` axis of its end: the point `p` (its origin) and the direction `l` (its `z`), then
/// `p·p`, `p·l`, `p × l` and `(p·p) l - 2 (p·l) p`. They do not change when the last joint
/// turns.
pub fn ik_rr_quantities(w: &IkPose) -> [IkFloat; 14] {
    let p = [w[0][3], w[1][3], w[2][3]];
    let l = [w[0][2], w[1][2], w[2][2]];
    let pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    let pl = p[0] * l[0] + p[1] * l[1] + p[2] * l[2];
    let x = [p[1] * l[2] - p[2] * l[1], p[2] * l[0] - p[0] * l[2], p[0] * l[1] - p[1] * l[0]];
    let mut e = [0.0; 14];
    for k in 0..3 {
        e[k] = p[k];
        e[3 + k] = l[k];
        e[8 + k] = x[k];
        e[11 + k] = pp * l[k] - 2.0 * pl * p[k];
    }
    e[6] = pp;
    e[7] = pl;
    e
}

/// The coefficients, in the basis `g_a(u) g_b(v)` (`g = 1, sin, cos`, index `3a + b`), of the
/// fourteen quantities ([`ik_rr_quantities`]) of `x0 · Rz(σu) · x1 · Rz(σv) · x2`, which lie in
/// that span: from the samples at `u, v ∈ {0, 2π/3, 4π/3}`.
pub fn ik_rr_coefficients(x: [&IkPose; 3], sign: IkFloat) -> [[IkFloat; 14]; 9] {
    // The sines and cosines of 0, 2π/3 and 4π/3: a function in the span of 1, sin u, cos u has
    // its three coefficients from its values there, exactly.
    let h = 0.5 * ik_sqrt(3.0);
    let thirds = [(0.0, 1.0), (h, -0.5), (-h, -0.5)];
    let mut samples = [[[0.0; 14]; 3]; 3];
    for (i, &(su, cu)) in thirds.iter().enumerate() {
        let a = ik_pose_mul(&ik_pose_rz(x[0], sign * su, cu), x[1]);
        for (j, &(sv, cv)) in thirds.iter().enumerate() {
            samples[i][j] = ik_rr_quantities(&ik_pose_mul(&ik_pose_rz(&a, sign * sv, cv), x[2]));
        }
    }
    // The coefficients of 1, sin, cos from samples f0, f1, f2.
    let fit =
        |f: [IkFloat; 3]| [(f[0] + f[1] + f[2]) / 3.0, (f[1] - f[2]) / (2.0 * h), (2.0 * f[0] - f[1] - f[2]) / 3.0];
    let mut out = [[0.0; 14]; 9];
    for r in 0..14 {
        let mut by_u = [[0.0; 3]; 3];
        for (j, column) in by_u.iter_mut().enumerate() {
            *column = fit([samples[0][j][r], samples[1][j][r], samples[2][j][r]]);
        }
        for a in 0..3 {
            let b = fit([by_u[0][a], by_u[1][a], by_u[2][a]]);
            for (k, v) in b.iter().enumerate() {
                out[3 * a + k][r] = *v;
            }
        }
    }
    out
}

/// `(1 + x²) g(φ + t)` for `g = 1, sin, cos` and `x = tan(t / 2)`, as coefficients of `1, x, x²`,
/// with `(sin φ, cos φ)` given.
fn ik_half_angle(s: IkFloat, c: IkFloat) -> [[IkFloat; 3]; 3] {
    [[1.0, 0.0, 1.0], [s, 2.0 * c, -s], [c, -2.0 * s, -c]]
}

/// The offsets `(sin φ, cos φ)` of the half-angle variables `x = tan((q - φ) / 2)` of joints 3
/// (three, tried in turn when the leading matrix is singular), 4 and 5: a solution at `q = φ + π`
/// would be at `x = ∞`. Pythagorean triples, so their sines and cosines are exact.
pub const IK_OFFSETS: [(IkFloat, IkFloat); 5] = [
    (3.0 / 5.0, 4.0 / 5.0),
    (-7.0 / 25.0, 24.0 / 25.0),
    (21.0 / 29.0, -20.0 / 29.0),
    (5.0 / 13.0, 12.0 / 13.0),
    (8.0 / 17.0, 15.0 / 17.0),
];

/// The eigenvalues `(re, im)` of the real `n × n` matrix `a` (destroyed), `n ≤ 24`: balanced,
/// reduced to Hessenberg form by elimination, then Francis' double-shift QR. `false` when it does
/// not converge.
#[allow(clippy::needless_range_loop)] // matrix code, read by index
pub fn ik_eigenvalues(a: &mut [[IkFloat; 24]; 24], n: usize, out: &mut [(IkFloat, IkFloat); 24]) -> bool {
    // Balance: scale rows and columns by powers of 2 until their norms are alike.
    let mut done = false;
    while !done {
        done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += ik_abs(a[j][i]);
                    r += ik_abs(a[i][j]);
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / 2.0;
            while c < g {
                f *= 2.0;
                c *= 4.0;
            }
            g = r * 2.0;
            while c > g {
                f /= 2.0;
                c /= 4.0;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                for j in 0..n {
                    a[i][j] /= f;
                    a[j][i] *= f;
                }
            }
        }
    }
    // Hessenberg form by Gaussian elimination with pivoting.
    for m in 1..n.saturating_sub(1) {
        let mut x: IkFloat = 0.0;
        let mut p = m;
        for j in m..n {
            if ik_abs(a[j][m - 1]) > ik_abs(x) {
                x = a[j][m - 1];
                p = j;
            }
        }
        if p != m {
            a.swap(p, m);
            for row in a.iter_mut().take(n) {
                row.swap(p, m);
            }
        }
        if x != 0.0 {
            for i in m + 1..n {
                let y = a[i][m - 1] / x;
                a[i][m - 1] = 0.0;
                if y != 0.0 {
                    for j in m..n {
                        a[i][j] -= y * a[m][j];
                    }
                    for row in a.iter_mut().take(n) {
                        row[m] += y * row[i];
                    }
                }
            }
        }
    }
    let mut norm: IkFloat = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            norm += ik_abs(a[i][j]);
        }
    }
    let eps = IkFloat::EPSILON;
    let mut nn = n as isize - 1;
    let mut shift: IkFloat = 0.0;
    while nn >= 0 {
        let mut its = 0;
        loop {
            let e = nn as usize;
            // A negligible subdiagonal entry splits the matrix at l.
            let mut l = e;
            while l >= 1 {
                let mut s = ik_abs(a[l - 1][l - 1]) + ik_abs(a[l][l]);
                if s == 0.0 {
                    s = norm;
                }
                if ik_abs(a[l][l - 1]) <= eps * s {
                    a[l][l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = a[e][e];
            if l == e {
                out[e] = (x + shift, 0.0);
                nn -= 1;
                break;
            }
            let mut y = a[e - 1][e - 1];
            let mut w = a[e][e - 1] * a[e - 1][e];
            if l == e - 1 {
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = ik_sqrt(ik_abs(q));
                x += shift;
                if q >= 0.0 {
                    let z = p + if p < 0.0 { -z } else { z };
                    let second = if z != 0.0 { x - w / z } else { x + z };
                    out[e - 1] = (x + z, 0.0);
                    out[e] = (second, 0.0);
                } else {
                    out[e - 1] = (x + p, z);
                    out[e] = (x + p, -z);
                }
                nn -= 2;
                break;
            }
            if its == 60 {
                return false;
            }
            if its % 10 == 0 && its > 0 {
                // An exceptional shift.
                shift += x;
                for (i, row) in a.iter_mut().enumerate().take(e + 1) {
                    row[i] -= x;
                }
                let s = ik_abs(a[e][e - 1]) + ik_abs(a[e - 1][e - 2]);
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Two consecutive small subdiagonal entries: the double shift starts at m.
            let mut m = e - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = a[m][m];
                let (rr, ss) = (x - z, y - z);
                p = (rr * ss - w) / a[m + 1][m] + a[m][m + 1];
                q = a[m + 1][m + 1] - z - rr - ss;
                r = a[m + 2][m + 1];
                let s = ik_abs(p) + ik_abs(q) + ik_abs(r);
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = ik_abs(a[m][m - 1]) * (ik_abs(q) + ik_abs(r));
                let v = ik_abs(p) * (ik_abs(a[m - 1][m - 1]) + ik_abs(z) + ik_abs(a[m + 1][m + 1]));
                if u <= eps * v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=e {
                a[i][i - 2] = 0.0;
                if i != m + 2 {
                    a[i][i - 3] = 0.0;
                }
            }
            let mut xk: IkFloat = 0.0;
            for k in m..e {
                if k != m {
                    p = a[k][k - 1];
                    q = a[k + 1][k - 1];
                    r = if k != e - 1 { a[k + 2][k - 1] } else { 0.0 };
                    xk = ik_abs(p) + ik_abs(q) + ik_abs(r);
                    if xk != 0.0 {
                        p /= xk;
                        q /= xk;
                        r /= xk;
                    }
                }
                let norm3 = ik_sqrt(p * p + q * q + r * r);
                let s = if p < 0.0 { -norm3 } else { norm3 };
                if s == 0.0 {
                    continue;
                }
                if k == m {
                    if l != m {
                        a[k][k - 1] = -a[k][k - 1];
                    }
                } else {
                    a[k][k - 1] = -s * xk;
                }
                p += s;
                let (x1, y1, z1) = (p / s, q / s, r / s);
                q /= p;
                r /= p;
                for j in k..=e {
                    let mut t = a[k][j] + q * a[k + 1][j];
                    if k != e - 1 {
                        t += r * a[k + 2][j];
                        a[k + 2][j] -= t * z1;
                    }
                    a[k + 1][j] -= t * y1;
                    a[k][j] -= t * x1;
                }
                let last = if e < k + 3 { e } else { k + 3 };
                for row in a.iter_mut().take(last + 1).skip(l) {
                    let mut t = x1 * row[k] + y1 * row[k + 1];
                    if k != e - 1 {
                        t += z1 * row[k + 2];
                        row[k + 2] -= t * r;
                    }
                    row[k + 1] -= t * q;
                    row[k] -= t;
                }
            }
        }
    }
    true
}

/// LU factors of the `12 × 12` matrix `a` in place, with partial pivoting (`perm[k]`: the row
/// swapped into place `k`); the smallest pivot over the largest, in magnitude.
#[allow(clippy::needless_range_loop)] // matrix code, read by index
fn ik_lu12(a: &mut [[IkFloat; 12]; 12], perm: &mut [usize; 12]) -> IkFloat {
    let (mut small, mut large): (IkFloat, IkFloat) = (IkFloat::INFINITY, 0.0);
    for k in 0..12 {
        let mut p = k;
        for r in k + 1..12 {
            if ik_abs(a[r][k]) > ik_abs(a[p][k]) {
                p = r;
            }
        }
        perm[k] = p;
        a.swap(k, p);
        let pivot = a[k][k];
        small = small.min(ik_abs(pivot));
        large = large.max(ik_abs(pivot));
        if pivot == 0.0 {
            return 0.0;
        }
        for r in k + 1..12 {
            let f = a[r][k] / pivot;
            a[r][k] = f;
            for c in k + 1..12 {
                a[r][c] -= f * a[k][c];
            }
        }
    }
    if large == 0.0 { 0.0 } else { small / large }
}

/// Solves `a x = b` in place from [`ik_lu12`]'s factors.
#[allow(clippy::needless_range_loop)] // matrix code, read by index
fn ik_lu12_solve(lu: &[[IkFloat; 12]; 12], perm: &[usize; 12], b: &mut [IkFloat; 12]) {
    // The rows were swapped whole (the multipliers with them): every swap first.
    for k in 0..12 {
        b.swap(k, perm[k]);
    }
    for k in 0..12 {
        for r in k + 1..12 {
            b[r] -= lu[r][k] * b[k];
        }
    }
    for k in (0..12).rev() {
        let mut s = b[k];
        for c in k + 1..12 {
            s -= lu[k][c] * b[c];
        }
        b[k] = s / lu[k][k];
    }
}

/// A vector `v` with `a v ≈ 0` for the nearly singular `12 × 12` matrix `a` (destroyed): Gaussian
/// elimination with complete pivoting, the last unknown set to 1; scaled to a largest entry of 1.
#[allow(clippy::needless_range_loop)] // matrix code, read by index
fn ik_null_vector(a: &mut [[IkFloat; 12]; 12]) -> [IkFloat; 12] {
    let mut cols: [usize; 12] = core::array::from_fn(|k| k);
    for k in 0..11 {
        let (mut pr, mut pc) = (k, k);
        for r in k..12 {
            for c in k..12 {
                if ik_abs(a[r][c]) > ik_abs(a[pr][pc]) {
                    (pr, pc) = (r, c);
                }
            }
        }
        a.swap(k, pr);
        for row in a.iter_mut() {
            row.swap(k, pc);
        }
        cols.swap(k, pc);
        let pivot = a[k][k];
        if pivot == 0.0 {
            continue;
        }
        for r in k + 1..12 {
            let f = a[r][k] / pivot;
            for c in k..12 {
                a[r][c] -= f * a[k][c];
            }
        }
    }
    let mut y = [0.0; 12];
    y[11] = 1.0;
    for k in (0..11).rev() {
        let mut s = 0.0;
        for c in k + 1..12 {
            s -= a[k][c] * y[c];
        }
        y[k] = if a[k][k] != 0.0 { s / a[k][k] } else { 0.0 };
    }
    let big = y.iter().fold(0.0, |m: IkFloat, v| m.max(ik_abs(*v)));
    let mut v = [0.0; 12];
    for k in 0..12 {
        v[cols[k]] = y[k] / big;
    }
    v
}

/// `(sin(φ + t), cos(φ + t))` for `t = 2 atan2(num, den)`, `den ≥ 0`, with `(sin φ, cos φ)`
/// given: no trigonometry.
fn ik_offset_half_angle((s, c): (IkFloat, IkFloat), num: IkFloat, den: IkFloat) -> (IkFloat, IkFloat) {
    let n2 = num * num + den * den;
    let (st, ct) = (2.0 * num * den / n2, (den * den - num * num) / n2);
    (s * ct + c * st, c * ct - s * st)
}

/// `(sin, cos)` of the direction `(s, c)`, normalized (`(0, 1)` for a zero vector).
fn ik_unit(s: IkFloat, c: IkFloat) -> (IkFloat, IkFloat) {
    let r = ik_sqrt(s * s + c * c);
    if r == 0.0 { (0.0, 1.0) } else { (s / r, c / r) }
}

/// The general 6R inverse kinematics by Raghavan and Roth's elimination, the same in `dhgen ik`
/// and the generated modules: for an arm `T = B0 Rz(q1) B1 Rz(q2) ... Rz(q6) B6` (the factors
/// `b`, the arm's size `scale`) and the pose `target`, every real solution as a candidate into
/// `out`, unpolished (each is then checked against the forward model, and polished by Newton's
/// method where rounding left it short); how many, or `None` when the elimination degenerates
/// for this arm and pose (its leading matrix singular at every offset tried, with the joints
/// taken in each cyclic order).
///
/// `Rz(q3) B3 Rz(q4) B4 Rz(q5) B5 = B2⁻¹ Rz(-q2) B1⁻¹ Rz(-q1) B0⁻¹ T B6⁻¹ Rz(-q6)`: the point and
/// axis of joint 6 on both sides give fourteen equations ([`ik_rr_quantities`]), linear in the
/// products of `1, sin, cos` of `q4`, `q5` on the left (coefficients in `sin q3`, `cos q3`) and of
/// `q1`, `q2` on the right. Eliminating the eight products of `q1`, `q2` leaves six equations in
/// `q3`, `q4`, `q5`; with `x = tan((q - φ) / 2)` for each and the six multiplied by `x4`, twelve
/// equations in twelve monomials `x4^i x5^j`, a matrix `A x3² + B x3 + C` singular at the
/// solutions: the eigenvalues of its `24 × 24` companion are the `x3` (16 of them, and 8 at `±i`).
/// Each real one (or nearly: a double root splits into a close complex pair) gives `q4`, `q5`
/// from the null vector, `q1`, `q2` from the eliminated products, and `q6` from the pose.
///
/// Where the elimination degenerates (an arm whose axes make the twelve equations dependent,
/// as the Jaco's parallel second and third axes do), the loop `T⁻¹ B0 Rz(q1) ... B6 = I` is
/// taken from the next joint on: `B1 Rz(q2) ... Rz(q6) (B6 T⁻¹ B0) Rz(q1) = I`, and so on.
/// `order` is the joint to start from (0: joint 1), the one the arm's derivation found to work
/// (so that the Jaco does not degenerate first at every pose); with the number of candidates
/// comes the order that gave them.
pub fn ik_general_6r(
    b: &[IkPose; 7],
    target: &IkPose,
    scale: IkFloat,
    order: usize,
    out: &mut [[IkFloat; 6]; 24],
) -> Option<(usize, usize)> {
    for k in 0..6 {
        let shift = (order + k) % 6;
        let (factors, pose) = if shift == 0 {
            (*b, *target)
        } else {
            // B_s, ..., B5, B6 T⁻¹ B0, B1, ..., B_(s-1), I: joints s+1, ..., 6, 1, ..., s.
            let closing = ik_pose_mul(&ik_pose_mul(&b[6], &ik_pose_inverse(target)), &b[0]);
            let f: [IkPose; 7] = core::array::from_fn(|i| match shift + i {
                k if k < 6 => b[k],
                6 => closing,
                k if i < 6 => b[k - 6],
                _ => IK_IDENTITY,
            });
            (f, IK_IDENTITY)
        };
        if let Some(n) = ik_rr_eliminate(&factors, &pose, scale, out) {
            for c in out.iter_mut().take(n) {
                let shifted = *c;
                for (i, v) in shifted.iter().enumerate() {
                    c[(shift + i) % 6] = *v;
                }
            }
            return Some((n, shift));
        }
    }
    None
}

/// [`ik_general_6r`] with the joints in the given order: `None` where it degenerates.
#[allow(clippy::needless_range_loop)] // matrix code, read by index
fn ik_rr_eliminate(b: &[IkPose; 7], target: &IkPose, scale: IkFloat, out: &mut [[IkFloat; 6]; 24]) -> Option<usize> {
    let unit = |m: &IkPose| {
        let mut m = *m;
        for row in m.iter_mut().take(3) {
            row[3] /= scale;
        }
        m
    };
    let bs: [IkPose; 7] = core::array::from_fn(|i| unit(&b[i]));
    let y = ik_pose_mul(&ik_pose_mul(&ik_pose_inverse(&bs[0]), &unit(target)), &ik_pose_inverse(&bs[6]));
    let left = ik_rr_coefficients([&bs[3], &bs[4], &bs[5]], 1.0);
    let (b2i, b1i) = (ik_pose_inverse(&bs[2]), ik_pose_inverse(&bs[1]));
    let right = ik_rr_coefficients([&b2i, &b1i, &y], -1.0);
    // The left side's coefficients P_c (rows: the equations; c: 1, sin q3, cos q3), `Rz(q3)`
    // turning the vectors; the right side's constant moved over.
    let mut p = [[[0.0; 9]; 14]; 3];
    for (k, v) in left.iter().enumerate() {
        for r in 0..14 {
            let g = match r {
                0..=2 => 0,
                3..=5 => 3,
                8..=10 => 8,
                11..=13 => 11,
                _ => {
                    p[0][r][k] = v[r];
                    continue;
                }
            };
            match r - g {
                0 => {
                    p[1][r][k] = -v[g + 1];
                    p[2][r][k] = v[g];
                }
                1 => {
                    p[1][r][k] = v[g];
                    p[2][r][k] = v[g + 1];
                }
                _ => p[0][r][k] = v[r],
            }
        }
    }
    for r in 0..14 {
        p[0][r][0] -= right[0][r];
    }
    // Householder QR of the right side's 14 × 8 products: the last six rows of Qᵀ annihilate it.
    let mut q = [[0.0; 8]; 14];
    for r in 0..14 {
        for j in 0..8 {
            q[r][j] = right[j + 1][r];
        }
    }
    let mut reflect = [([0.0; 14], 0.0); 8];
    for k in 0..8 {
        let norm = ik_sqrt((k..14).map(|r| q[r][k] * q[r][k]).sum::<IkFloat>());
        let alpha = if q[k][k] > 0.0 { -norm } else { norm };
        let mut v = [0.0; 14];
        for r in k..14 {
            v[r] = q[r][k];
        }
        v[k] -= alpha;
        let vv: IkFloat = v.iter().map(|x| x * x).sum();
        let beta = if vv > 0.0 { 2.0 / vv } else { 0.0 };
        for j in k..8 {
            let d: IkFloat = (k..14).map(|r| v[r] * q[r][j]).sum();
            for r in k..14 {
                q[r][j] -= beta * d * v[r];
            }
        }
        reflect[k] = (v, beta);
    }
    let apply = |x: &mut [IkFloat; 14]| {
        for (v, beta) in &reflect {
            let d: IkFloat = v.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
            for r in 0..14 {
                x[r] -= beta * d * v[r];
            }
        }
    };
    // The six equations in q3, q4, q5, each over x4, x5 (monomial 3i + j: x4^i x5^j), then
    // multiplied by x4: M_c, 12 × 12.
    let (h4, h5) = (ik_half_angle(IK_OFFSETS[3].0, IK_OFFSETS[3].1), ik_half_angle(IK_OFFSETS[4].0, IK_OFFSETS[4].1));
    let mut m = [[[0.0; 12]; 12]; 3];
    for c in 0..3 {
        for k in 0..9 {
            let mut col: [IkFloat; 14] = core::array::from_fn(|r| p[c][r][k]);
            apply(&mut col);
            let (a4, a5) = (k / 3, k % 3);
            for i in 0..6 {
                let s = col[8 + i];
                for e4 in 0..3 {
                    for e5 in 0..3 {
                        let t = s * h4[a4][e4] * h5[a5][e5];
                        m[c][i][3 * e4 + e5] += t;
                        m[c][i + 6][3 * (e4 + 1) + e5] += t;
                    }
                }
            }
        }
    }
    let r_max = (0..8).fold(0.0, |x: IkFloat, k| x.max(ik_abs(q[k][k])));
    for &(sf, cf) in IK_OFFSETS.iter().take(3) {
        let h3 = ik_half_angle(sf, cf);
        let coef = |d: usize| -> [[IkFloat; 12]; 12] {
            core::array::from_fn(|i| {
                core::array::from_fn(|j| h3[0][d] * m[0][i][j] + h3[1][d] * m[1][i][j] + h3[2][d] * m[2][i][j])
            })
        };
        let mut lead = coef(2);
        let mut perm = [0; 12];
        if ik_lu12(&mut lead, &mut perm) < IK_LEAD {
            continue;
        }
        let (mid, low) = (coef(1), coef(0));
        let mut k = [[0.0; 24]; 24];
        for j in 0..12 {
            k[j][12 + j] = 1.0;
            let mut bc: [IkFloat; 12] = core::array::from_fn(|i| low[i][j]);
            let mut bb: [IkFloat; 12] = core::array::from_fn(|i| mid[i][j]);
            ik_lu12_solve(&lead, &perm, &mut bc);
            ik_lu12_solve(&lead, &perm, &mut bb);
            for i in 0..12 {
                k[12 + i][j] = -bc[i];
                k[12 + i][12 + j] = -bb[i];
            }
        }
        let mut roots = [(0.0, 0.0); 24];
        if !ik_eigenvalues(&mut k, 24, &mut roots) {
            return None;
        }
        let mut count = 0;
        for &(x3, im) in &roots {
            // The angle's imaginary part is about 2 im / (1 + x3²) (IK_REAL).
            if !x3.is_finite() || ik_abs(im) > IK_REAL * (1.0 + x3 * x3) || im < 0.0 {
                continue;
            }
            let (s3, c3) = ik_offset_half_angle((sf, cf), x3, 1.0);
            let mut mq: [[IkFloat; 12]; 12] =
                core::array::from_fn(|i| core::array::from_fn(|j| m[0][i][j] + s3 * m[1][i][j] + c3 * m[2][i][j]));
            let v = ik_null_vector(&mut mq);
            let (mut n4, mut d4, mut n5, mut d5) = (0.0, 0.0, 0.0, 0.0);
            for e4 in 0..4 {
                for e5 in 0..3 {
                    let x = v[3 * e4 + e5];
                    if e4 < 3 {
                        n4 += v[3 * (e4 + 1) + e5] * x;
                        d4 += x * x;
                    }
                    if e5 < 2 {
                        n5 += v[3 * e4 + e5 + 1] * x;
                        d5 += x * x;
                    }
                }
            }
            let (s4, c4) = ik_offset_half_angle(IK_OFFSETS[3], n4, d4);
            let (s5, c5) = ik_offset_half_angle(IK_OFFSETS[4], n5, d5);
            // The eliminated products of q1, q2, in least squares.
            let w345 = ik_pose_mul(&ik_pose_rz(&ik_pose_mul(&ik_pose_rz(&bs[3], s4, c4), &bs[4]), s5, c5), &bs[5]);
            let w = ik_pose_mul(&ik_pose_rz(&IK_IDENTITY, s3, c3), &w345);
            let e = ik_rr_quantities(&w);
            let mut rhs: [IkFloat; 14] = core::array::from_fn(|r| e[r] - right[0][r]);
            apply(&mut rhs);
            let mut n = [0.0; 8];
            for j in (0..8).rev() {
                let mut s = rhs[j];
                for c in j + 1..8 {
                    s -= q[j][c] * n[c];
                }
                n[j] = if ik_abs(q[j][j]) > 1e-10 * r_max { s / q[j][j] } else { 0.0 };
            }
            // n: g_a(q2) g_b(q1) at 3a + b - 1.
            let (s1e, c1e) = ik_unit(n[0], n[1]);
            let (s2e, c2e) = ik_unit(n[2], n[5]);
            let (s1, c1) = ik_unit(n[0] + s2e * n[3] + c2e * n[6], n[1] + s2e * n[4] + c2e * n[7]);
            let (s2, c2) = ik_unit(n[2] + s1e * n[3] + c1e * n[4], n[5] + s1e * n[6] + c1e * n[7]);
            let g = ik_pose_mul(&ik_pose_rz(&ik_pose_mul(&ik_pose_rz(&IK_IDENTITY, s1, c1), &bs[1]), s2, c2), &bs[2]);
            let z = ik_pose_mul(&ik_pose_inverse(&ik_pose_mul(&g, &w)), &y);
            out[count] = [
                ik_atan2(s1, c1),
                ik_atan2(s2, c2),
                ik_atan2(s3, c3),
                ik_atan2(s4, c4),
                ik_atan2(s5, c5),
                ik_atan2(z[1][0], z[0][0]),
            ];
            count += 1;
        }
        return Some(count);
    }
    None
}

#[cfg(test)]
mod tests {
    /// A deterministic draw (xorshift) uniform in `[-h, h)`.
    fn uniform(seed: u64, h: f64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * h
        }
    }

    /// The second root of `x sin u + y cos u = w` where `x`, `y` or `w` is 0 (taken from the
    /// first) is `atan2` of its sine and cosine, within rounding.
    #[test]
    fn mirrored_roots_are_their_own_atan2() {
        use super::ik_sincos_roots;
        let mut next = uniform(0x9e37_79b9_7f4a_7c15, 2.0);
        let mut checked = [0; 3];
        for i in 0..30_000 {
            let (mut x, mut y, mut w) = (next(), next(), next());
            match i % 3 {
                0 => x = 0.0,
                1 => y = 0.0,
                _ => w = 0.0,
            }
            if i % 7 == 0 {
                w = 0.0;
            }
            let Some((roots, _)) = ik_sincos_roots(x, y, w) else { continue };
            checked[i % 3] += 1;
            for (u, s, c) in roots {
                let d = (u - s.atan2(c)).abs();
                assert!(
                    d < 1e-15 || (d - std::f64::consts::TAU).abs() < 1e-15,
                    "{x} {y} {w}: {u} against {}",
                    s.atan2(c)
                );
                assert!(u.abs() <= std::f64::consts::PI, "{x} {y} {w}: {u}");
                assert!((u.sin() - s).abs() < 1e-15 && (u.cos() - c).abs() < 1e-15, "{x} {y} {w}: {u} {s} {c}");
            }
        }
        assert!(checked.iter().all(|&n| n > 1000), "{checked:?}");
    }

    /// Every turn of a joint inside wide limits, and none for a joint outside them.
    #[test]
    fn every_turn_within_wide_limits() {
        use super::{ik_bounds, ik_into_limits, ik_next_turn, ik_same};
        let tau = std::f64::consts::TAU;
        let limits = [(-6.3, 6.3), (0.5, 2.0), (0.0, 1.0)];
        let revolute = [true, true, false];
        let turns = |q: [f64; 3], limits: &[(f64, f64); 3]| {
            let bounds = ik_bounds(*limits);
            let mut q = q;
            let mut out = Vec::new();
            if ik_into_limits(&mut q, &bounds, &revolute) {
                out.push(q);
                while ik_next_turn(&mut q, &bounds, &revolute) {
                    out.push(q);
                }
            }
            out
        };
        // q1 = 1 fits at 1 - 2π and 1; q2 = 1 + 2π only at 1.
        let t = turns([1.0, 1.0 + tau, 0.5], &limits);
        assert_eq!(t.len(), 2);
        assert!((t[0][0] - (1.0 - tau)).abs() < 1e-12 && (t[1][0] - 1.0).abs() < 1e-12, "{t:?}");
        assert!(t.iter().all(|q| (q[1] - 1.0).abs() < 1e-12 && q[2] == 0.5));
        // Outside: q2 = 3 has no turn in [0.5, 2]; the stroke 1.5 none in [0, 1].
        assert!(turns([1.0, 3.0, 0.5], &limits).is_empty());
        assert!(turns([1.0, 1.0, 1.5], &limits).is_empty());
        // Just past a limit by rounding: inside.
        assert_eq!(turns([1.0, 2.0 + 1e-12, 1.0 + 1e-12], &limits).len(), 2);
        // No limits: revolute joints wrapped into (-π, π].
        let free = [(f64::NEG_INFINITY, f64::INFINITY); 3];
        let t = turns([1.0 + tau, 3.0, 7.0], &free);
        assert_eq!(t.len(), 1);
        assert!((t[0][0] - 1.0).abs() < 1e-12 && (t[0][1] - 3.0).abs() < 1e-12 && t[0][2] == 7.0);
        // Two wide joints: every combination, 2 × 2.
        let wide = [(-6.3, 6.3), (-6.3, 6.3), (0.0, 1.0)];
        assert_eq!(turns([1.0, -1.0, 0.5], &wide).len(), 4);
        assert!(turns([f64::NAN, 0.0, 0.5], &wide).is_empty());
        // Modulo turns for revolute joints; a stroke relative to the arm's size.
        assert!(ik_same(&[1.0, 1.0 + tau, 0.5], &[1.0 + 1e-9, 1.0, 0.5 + 1e-7], &revolute, 1.0));
        assert!(!ik_same(&[1.0, 1.0, 0.5], &[1.0, 1.0, 0.5 + 1e-5], &revolute, 1.0));
    }

    #[test]
    fn the_free_search_goes_outward_within_the_limits() {
        let mut seen = Vec::new();
        let mut values = [0.0];
        super::ik_free_search(
            &[0.0, 0.8],
            &[1],
            (&[(-1.0, 1.0), (-1.0, 1.0)], &[true, true], 1.0),
            4,
            &mut values,
            |v| {
                seen.push(v[0]);
                false
            },
        );
        // 0.8, then 0.8 ± 0.5 k where inside [-1, 1].
        assert_eq!(seen, [0.8, 0.30000000000000004, -0.19999999999999996, -0.7]);
        let mut n = 0;
        super::ik_free_search(&[0.0], &[0], (&[(-1.0, 1.0)], &[true], 1.0), 4, &mut values, |_| {
            n += 1;
            n == 3
        });
        assert_eq!(n, 3);
    }

    #[test]
    fn restart_seeds_fill_the_limits() {
        assert_eq!((0..6).map(super::ik_prime).collect::<Vec<_>>(), [2, 3, 5, 7, 11, 13]);
        assert_eq!(super::ik_halton(1, 2), 0.5);
        assert_eq!(super::ik_halton(3, 2), 0.75);
        assert!((super::ik_halton(2, 3) - 2.0 / 3.0).abs() < 1e-15);
        let q0 = [0.1, 0.2];
        let limits = [(-1.0, 1.0), (f64::NEG_INFINITY, f64::INFINITY)];
        let mut out = [0.0; 2];
        super::ik_seed(0, &q0, &limits, &[true, true], 1.0, &mut out);
        assert_eq!(out, q0);
        for k in 1..100 {
            super::ik_seed(k, &q0, &limits, &[true, true], 1.0, &mut out);
            assert!((-1.0..1.0).contains(&out[0]) && (-super::IK_PI..super::IK_PI).contains(&out[1]), "{out:?}");
        }
    }

    use super::*;

    #[test]
    fn levenberg_marquardt_reaches_a_planar_2r_pose() {
        // Links of 1 and 0.5: fk and its Jacobian in the end frame, by hand.
        let fk = |q: &[f64]| {
            let (s1, c1) = q[0].sin_cos();
            let (s12, c12) = (q[0] + q[1]).sin_cos();
            [
                [c12, -s12, 0.0, c1 + 0.5 * c12],
                [s12, c12, 0.0, s1 + 0.5 * s12],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ]
        };
        let jac = |q: &[f64], j: &mut [f64]| {
            let (s2, c2) = q[1].sin_cos();
            // Joint 1 moves the end by z × p (p: the end from the base, in the end frame).
            let rows = [[s2, 0.0], [c2 + 0.5, 0.5], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [1.0, 1.0]];
            for (r, row) in rows.iter().enumerate() {
                j[2 * r..2 * r + 2].copy_from_slice(row);
            }
        };
        let target = fk(&[0.4, 1.1]);
        let mut q = [0.0, 0.5];
        let mut work = [0.0; ik_work(2)];
        let limits = [(f64::NEG_INFINITY, f64::INFINITY); 2];
        assert!(ik_levenberg_marquardt(&target, &mut q, fk, jac, &limits, (1.5, 1e-12, 100), &mut work));
        assert!(ik_pose_error(&fk(&q), &target, 1.5) <= 1e-12, "{q:?}");
        // Out of reach: no convergence.
        let mut far = target;
        far[0][3] = 3.0;
        let mut q = [0.0, 0.5];
        assert!(!ik_levenberg_marquardt(&far, &mut q, fk, jac, &limits, (1.5, 1e-12, 100), &mut work));
    }

    fn system(rows: &[[f64; 3]]) -> Option<(f64, bool)> {
        ik_sincos_system(rows, &vec![0; rows.len()], 1.0).map(|(r, weak)| (r.0, weak))
    }

    #[test]
    fn a_system_keeps_its_root_where_its_pair_degenerates() {
        // The pair alone (the PUMA's q6 with the tool pointing down: both rows vanish) says
        // nothing; a third row determines the root.
        let u: f64 = 0.7;
        let (s, c) = u.sin_cos();
        assert!(system(&[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]).is_none());
        let (r, weak) = system(&[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [c, -s, 0.0], [s, c, 1.0]]).expect("a root");
        assert!((r - u).abs() < 1e-15 && !weak);
        // Nearly parallel rows, or a row tiny beside the other: weak.
        assert!(system(&[[1.0, 0.0, c], [1.0, 1e-4, c + 1e-4 * s]]).expect("a root").1);
        assert!(system(&[[1.0, 0.0, s], [0.0, 1e-4, 1e-4 * c]]).expect("a root").1);
        // Inconsistent rows (no angle satisfies both): weak.
        assert!(system(&[[1.0, 0.0, 0.9], [0.0, 1.0, 0.9]]).expect("a root").1);
        // The dimensions weigh the rows: a position row of a 1000-unit arm beside a rotation
        // row is not lopsided once divided by the arm's size.
        let (_, weak) =
            ik_sincos_system(&[[1000.0 * c, -1000.0 * s, 0.0], [s, c, 1.0]], &[1, 0], 1000.0).expect("a root");
        assert!(!weak);
        let (_, weak) =
            ik_sincos_system(&[[1000.0 * c, -1000.0 * s, 0.0], [s, c, 1.0]], &[0, 0], 1000.0).expect("a root");
        assert!(weak);
    }

    #[test]
    fn roots_of_the_equation_types() {
        // 2 sin u + 0 cos u = 1 → u = π/6, 5π/6, with their sines and cosines.
        let ([a, b], near) = ik_sincos_roots(2.0, 0.0, 1.0).unwrap();
        assert!((a.0 - std::f64::consts::FRAC_PI_6).abs() < 1e-12 && !near);
        assert!((b.0 - 5.0 * std::f64::consts::FRAC_PI_6).abs() < 1e-12);
        assert!((a.1 - 0.5).abs() < 1e-15 && (b.2 + 0.75f64.sqrt()).abs() < 1e-15);
        assert!(ik_sincos_roots(1.0, 1.0, 2.0).is_none());
        assert!(ik_sincos_roots(0.0, 0.0, 0.0).is_none());
        // A stretched arm: the roots nearly double, flagged.
        assert!(ik_sincos_roots(1.0, 0.0, 0.999).unwrap().1);
        let u = 0.7f64;
        let (x1, y1, x2, y2) = (1.5, -0.3, 0.2, 2.0);
        let w1 = x1 * u.sin() + y1 * u.cos();
        let w2 = x2 * u.sin() + y2 * u.cos();
        assert!((system(&[[x1, y1, w1], [x2, y2, w2]]).unwrap().0 - u).abs() < 1e-12);
        let ([r1, r2], _) = ik_quadratic_roots(1.0, -3.0, 2.0).unwrap();
        assert!((r1 - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
        assert!(ik_quadratic_roots(1.0, 0.0, 1.0).is_none());
        assert!((ik_wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!(ik_wrap(f64::INFINITY).is_infinite());
    }

    /// Raghavan and Roth's elimination finds the joint values of random poses of random general
    /// 6R arms among its candidates, before any polishing.
    #[test]
    fn the_elimination_finds_every_pose_s_joint_values() {
        use super::{IkPose, ik_general_6r, ik_pose_mul};
        let mut next = uniform(0x2545_f491_4f6c_dd1d, 1.0);
        let dh = |a: f64, alpha: f64, d: f64| -> IkPose {
            let (sa, ca) = alpha.sin_cos();
            [[1.0, 0.0, 0.0, a], [0.0, ca, -sa, 0.0], [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]]
        };
        let rz = |q: f64| -> IkPose {
            let (s, c) = q.sin_cos();
            [[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
        };
        let (mut worst, mut total, mut max_count) = (0.0_f64, 0, 0);
        for _arm in 0..20 {
            let mut b = [[[0.0; 4]; 4]; 7];
            b[0] = dh(0.0, 0.0, 0.0);
            for f in b.iter_mut().skip(1) {
                *f = dh(next() * 0.5 + 0.6, next() * 3.0, next() * 0.4);
            }
            for _pose in 0..10 {
                let q: [f64; 6] = core::array::from_fn(|_| next() * 3.1);
                let mut t = b[0];
                for k in 0..6 {
                    t = ik_pose_mul(&ik_pose_mul(&t, &rz(q[k])), &b[k + 1]);
                }
                let mut out = [[0.0; 6]; 24];
                let (n, _) = ik_general_6r(&b, &t, 3.0, 0, &mut out).expect("not degenerate");
                max_count = max_count.max(n);
                let d = out[..n]
                    .iter()
                    .map(|c| {
                        c.iter()
                            .zip(&q)
                            .map(|(x, y)| {
                                let d = (x - y).rem_euclid(std::f64::consts::TAU);
                                d.min(std::f64::consts::TAU - d)
                            })
                            .fold(0.0, f64::max)
                    })
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
                total += 1;
            }
        }
        eprintln!("{total} poses, worst {worst:e}, most candidates {max_count}");
        assert!(worst < 1e-6, "{worst}");
    }
}
