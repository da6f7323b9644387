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
    let (s1, c1) = ((w * x - r * y) / rho2, (r * x + w * y) / rho2);
    let (s2, c2) = ((w * x + r * y) / rho2, (w * y - r * x) / rho2);
    let u1 = ik_atan2(s1, c1);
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
    let (s, c) = ((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det);
    let n = ik_sqrt(s * s + c * c);
    if n == 0.0 {
        return None;
    }
    let weak = det < IK_COND * trace * trace || ik_abs(n - 1.0) > IK_WEAK;
    Some(((ik_atan2(s, c), s / n, c / n), weak))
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
    let tau = 2.0 * IK_PI;
    for k in 0..q.len() {
        let (lo, hi) = bounds[k];
        if !q[k].is_finite() {
            return false;
        }
        if revolute[k] {
            if lo == IkFloat::NEG_INFINITY {
                q[k] = ik_wrap(q[k]);
                continue;
            }
            while q[k] < lo {
                q[k] += tau;
            }
            while q[k] - tau >= lo {
                q[k] -= tau;
            }
        }
        if q[k] < lo || q[k] > hi {
            return false;
        }
    }
    true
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
    let mut m = fk(q);
    let mut e = ik_twist(&m, target, scale);
    let mut cost: IkFloat = e.iter().map(|x| x * x).sum();
    let mut lambda: IkFloat = 1e-3;
    for _ in 0..iterations {
        if ik_pose_error(&m, target, scale) <= converged {
            return true;
        }
        jacobian_end(q, j);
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

/// The numeric solver's search, the same in `dhgen ik` and the generated modules: `solve` (one
/// run from a seed, for some iterations; `true` once it gave a solution) from `q0` itself with
/// `first` iterations, then from seeds `1..=restarts` of [`ik_seed`] with `iterations` each,
/// until one succeeds. `seed` is scratch of one value a joint.
pub fn ik_search(
    q0: &[IkFloat],
    (limits, revolute, scale): (&[(IkFloat, IkFloat)], &[bool], IkFloat),
    (restarts, first, iterations): (usize, usize, usize),
    seed: &mut [IkFloat],
    mut solve: impl FnMut(&[IkFloat], usize) -> bool,
) {
    for k in 0..=restarts {
        ik_seed(k, q0, limits, revolute, scale, seed);
        if solve(seed, if k == 0 { first } else { iterations }) {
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

#[cfg(test)]
mod tests {
    /// The second root of `x sin u + y cos u = w` where `x`, `y` or `w` is 0 (taken from the
    /// first) is `atan2` of its sine and cosine, within rounding.
    #[test]
    fn mirrored_roots_are_their_own_atan2() {
        use super::ik_sincos_roots;
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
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
}
