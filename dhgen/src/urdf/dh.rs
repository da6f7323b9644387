//! From the joint axes of a URDF chain to a DH table, by common normals.
//!
//! At the zero configuration, each moving joint `i` has an axis line `Lᵢ` (a point and a unit
//! direction, in the base link). The DH frames are placed on the common normals of consecutive
//! axes, the same for both conventions:
//!
//! - the common normal of `Lᵢ` and `Lᵢ₊₁` runs from its foot `cᵢ` on `Lᵢ` to its foot `eᵢ` on
//!   `Lᵢ₊₁`, along `xᵢ`;
//! - **intersecting axes**: `cᵢ = eᵢ` is the intersection and `xᵢ = ±(zᵢ × zᵢ₊₁)`, the sign that
//!   keeps `xᵢ` nearest the previous `x` (the smaller θ offset; `+` on a tie);
//! - **parallel axes**: the normal starts where the previous one ended (`cᵢ = eᵢ₋₁`, so that
//!   `d = 0`); when the lines coincide, `xᵢ` is the previous `x`;
//! - frame 0 has `z₀ = z₁`, its origin at the foot of the base link's origin on `L₁`, and `x₀`
//!   the base link's `x` (or `y`, when `x` is along `z₁`) made normal to `z₁`;
//! - the last frame is on `Lₙ` where the last normal ends, with the last normal's `x` (so the
//!   last row has no offset beyond the joint's own);
//! - a prismatic joint's line goes through its joint frame's origin.
//!
//! Modified DH puts frame `i` at `cᵢ` on `Lᵢ`; standard DH puts it at `eᵢ` on `Lᵢ₊₁`. The DH
//! numbers of each row are then read off the transform between consecutive frames, and checked.

use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::robot::Convention;

/// A moving joint's axis line at zero, in the base link.
#[derive(Clone, Copy, Debug)]
pub struct Axis {
    /// A point of the line.
    pub point: Vector3<f64>,
    /// Its unit direction (the positive sense of the joint).
    pub dir: Vector3<f64>,
    /// Whether the joint slides along it.
    pub prismatic: bool,
}

/// One DH row, numerically: the joint's own variable is added to `theta` (revolute) or `d`
/// (prismatic).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// `a` (standard: aᵢ; modified: aᵢ₋₁).
    pub a: f64,
    /// `alpha`.
    pub alpha: f64,
    /// `d`, its constant part.
    pub d: f64,
    /// `theta`, its constant part.
    pub theta: f64,
}

/// The DH frames at zero (`0..=n`, in the base link) and the rows between them.
#[derive(Clone, Debug)]
pub struct Frames {
    /// Frame `i` in the base link at the zero configuration.
    pub frames: Vec<Matrix4<f64>>,
    /// The DH rows `1..=n`.
    pub rows: Vec<Row>,
}

fn frame(origin: Vector3<f64>, z: Vector3<f64>, x: Vector3<f64>) -> Matrix4<f64> {
    let y = z.cross(&x);
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::from_columns(&[x, y, z]));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&origin);
    m
}

/// `x` made normal to the unit `z`, or `None` when it is (nearly) along it.
fn normal_to(x: Vector3<f64>, z: Vector3<f64>) -> Option<Vector3<f64>> {
    let v = x - z * x.dot(&z);
    (v.norm() > 1e-9).then(|| v.normalize())
}

fn project(p: Vector3<f64>, line: &Axis) -> Vector3<f64> {
    line.point + line.dir * (p - line.point).dot(&line.dir)
}

/// Places the frames and reads the rows; `scale` (the chain's size) sets the length tolerance.
pub fn frames(axes: &[Axis], convention: Convention, scale: f64) -> Frames {
    let eps = 1e-9 * scale.max(1.0);
    let l1 = &axes[0];
    let o0 = project(Vector3::zeros(), l1);
    let x0 = normal_to(Vector3::x(), l1.dir)
        .or_else(|| normal_to(Vector3::y(), l1.dir))
        .expect("a unit axis is normal to x or to y");
    // The common normals: (c on Lᵢ, e on Lᵢ₊₁, x).
    let mut normals = Vec::with_capacity(axes.len());
    let (mut prev_e, mut prev_x) = (o0, x0);
    for w in axes.windows(2) {
        let (li, lj) = (&w[0], &w[1]);
        let cross = li.dir.cross(&lj.dir);
        let (c, e, x) = if cross.norm() > 1e-9 {
            let r = lj.point - li.point;
            let w2 = cross.norm_squared();
            let s = r.cross(&lj.dir).dot(&cross) / w2;
            let t = r.cross(&li.dir).dot(&cross) / w2;
            let (c, e) = (li.point + li.dir * s, lj.point + lj.dir * t);
            let d = e - c;
            if d.norm() > eps {
                (c, e, d.normalize())
            } else {
                let n = cross.normalize();
                let x = if n.dot(&prev_x) < -1e-9 { -n } else { n };
                (c, c, x)
            }
        } else {
            let c = project(prev_e, li);
            let e = project(c, lj);
            let d = e - c;
            let x = if d.norm() > eps { d.normalize() } else { normal_to(prev_x, li.dir).unwrap_or(prev_x) };
            (c, e, x)
        };
        normals.push((c, e, x));
        (prev_e, prev_x) = (e, x);
    }
    let n = axes.len();
    let mut out = vec![frame(o0, l1.dir, x0)];
    for i in 1..n {
        let (c, e, x) = normals[i - 1];
        out.push(match convention {
            Convention::Modified => frame(c, axes[i - 1].dir, x),
            Convention::Standard => frame(e, axes[i].dir, x),
        });
    }
    let (last_e, last_x) = normals.last().map_or((o0, x0), |&(_, e, x)| (e, x));
    out.push(frame(last_e, axes[n - 1].dir, last_x));
    let rows = (1..=n)
        .map(|i| {
            let m = rigid_inverse(&out[i - 1]) * out[i];
            row(&m, convention)
        })
        .collect();
    Frames { frames: out, rows }
}

/// Reads `a`, `alpha`, `d`, `theta` off a transform of DH form.
fn row(m: &Matrix4<f64>, convention: Convention) -> Row {
    let (x, z, p) = (m.fixed_view::<3, 1>(0, 0), m.fixed_view::<3, 1>(0, 2), m.fixed_view::<3, 1>(0, 3));
    match convention {
        Convention::Standard => {
            // Rz(θ) Tz(d) Tx(a) Rx(α): x = (cθ, sθ, 0), p = (a cθ, a sθ, d), z = (sθ sα, -cθ sα, cα).
            let theta = x[1].atan2(x[0]);
            let (s, c) = theta.sin_cos();
            let alpha = (z[0] * s - z[1] * c).atan2(z[2]);
            Row { a: p[0] * c + p[1] * s, alpha, d: p[2], theta }
        }
        Convention::Modified => {
            // Rx(α) Tx(a) Rz(θ) Tz(d): z = (0, -sα, cα), p = (a, -d sα, d cα),
            // x = (cθ, sθ cα, sθ sα).
            let alpha = (-z[1]).atan2(z[2]);
            let (s, c) = alpha.sin_cos();
            let theta = (x[1] * c + x[2] * s).atan2(x[0]);
            Row { a: p[0], alpha, d: -p[1] * s + p[2] * c, theta }
        }
    }
}

/// The inverse of a rigid transform: `[Rᵀ, -Rᵀp]`.
pub fn rigid_inverse(m: &Matrix4<f64>) -> Matrix4<f64> {
    let r = m.fixed_view::<3, 3>(0, 0).transpose();
    let p = -(r * m.fixed_view::<3, 1>(0, 3));
    let mut out = Matrix4::identity();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    out.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
    out
}

/// Roll, pitch and yaw of a rotation (`Rz(y) Ry(p) Rx(r)`); at gimbal lock, roll is 0.
pub fn rpy_of(m: &Matrix4<f64>) -> [f64; 3] {
    let r = |i: usize, j: usize| m[(i, j)];
    let cp = r(0, 0).hypot(r(1, 0));
    if cp > 1e-12 {
        [r(2, 1).atan2(r(2, 2)), (-r(2, 0)).atan2(cp), r(1, 0).atan2(r(0, 0))]
    } else {
        [0.0, (-r(2, 0)).atan2(cp), (-r(0, 1)).atan2(r(1, 1))]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::{dh_matrix, xyz_rpy};

    #[test]
    fn rows_rebuild_the_frames() {
        // Axes: z, then y through (0, 0, 0.5), then y through (0.4, 0, 0.5), then a skew one.
        let ax = |p: [f64; 3], d: [f64; 3], prismatic| Axis {
            point: Vector3::from(p),
            dir: Vector3::from(d).normalize(),
            prismatic,
        };
        let axes = [
            ax([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], false),
            ax([0.0, 0.1, 0.5], [0.0, 1.0, 0.0], false),
            ax([0.4, 0.1, 0.5], [0.0, 1.0, 0.0], false),
            ax([0.4, 0.3, 0.2], [1.0, 0.0, 1.0], true),
            ax([0.4, 0.3, 0.2], [0.0, 0.0, -1.0], false),
        ];
        for conv in [Convention::Standard, Convention::Modified] {
            let f = frames(&axes, conv, 1.0);
            for (i, r) in f.rows.iter().enumerate() {
                let m = f.frames[i] * dh_matrix(conv, r.a, r.alpha, r.d, r.theta);
                assert!((m - f.frames[i + 1]).abs().max() < 1e-12, "{conv:?} row {}", i + 1);
            }
            // Parallel axes 2 and 3 give α = 0 between them.
            let k = if conv == Convention::Standard { 1 } else { 2 };
            assert!(f.rows[k].alpha.abs() < 1e-12, "{conv:?}: {:?}", f.rows[k]);
        }
    }

    #[test]
    fn rpy_round_trips() {
        for rpy in [[0.1, -0.4, 2.0], [0.0, std::f64::consts::FRAC_PI_2, 0.3], [3.0, 0.2, -1.0]] {
            let m = xyz_rpy([0.0; 3], rpy);
            let back = xyz_rpy([0.0; 3], rpy_of(&m));
            assert!((m - back).abs().max() < 1e-12, "{rpy:?}");
        }
    }
}
