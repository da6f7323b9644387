//! The notation of atoms, shared by every emitter.
//!
//! | atom                        | written   | Rust identifier |
//! |-----------------------------|-----------|-----------------|
//! | cos(q1)                     | `c1`      | `c1`            |
//! | sin(q1 + q2 + q4)           | `s124`    | `s124`          |
//! | cos(q1 - q2)                | `c(1-2)`  | `c1m2`          |
//! | cos(q1 + q10)               | `c(1+10)` | `c1_10`         |
//! | anything else, e.g. cos(q2 + 0.1), cos(2 q1), cos(alpha) | `cos(q2 + 0.1)` | `c_1`, `s_1`, ... numbered |
//!
//! Parameters keep their names; prismatic joint variables are written with the joint's name
//! (`q3`). The number `√2` (of `cos(pi/4)`) is written `sqrt(2)`, beside its coefficient:
//! `sqrt(2)/2` when the coefficient is `1/n`, else `0.3*sqrt(2)`.

use crate::robot::Robot;
use crate::sym::num::{self, Decimal};
use crate::sym::{Angle, AngleTerm, Atom, AtomId, Ctx, Expr, Family, Identity, Var};
use num_traits::{One, Signed};

/// How an angle of unit joint coefficients is named: `Some((written, ident))`.
fn unit_angle(a: &Angle) -> Option<(String, String)> {
    let joints = a.unit_joint_combination()?;
    let wide = joints.iter().any(|(i, _)| *i >= 9);
    let simple = !wide && joints.iter().all(|(_, plus)| *plus);
    let mut written = String::new();
    let mut ident = String::new();
    for (n, (i, plus)) in joints.iter().enumerate() {
        let idx = (i + 1).to_string();
        if n > 0 {
            if !simple {
                written.push(if *plus { '+' } else { '-' });
            }
            if wide {
                ident.push('_');
            }
        }
        if !plus {
            ident.push('m');
        }
        written.push_str(&idx);
        ident.push_str(&idx);
    }
    if simple { Some((written, ident)) } else { Some((format!("({written})"), ident)) }
}

/// Writes a variable.
pub fn var_name(robot: &Robot, v: Var) -> String {
    match v {
        Var::Joint(i) => robot.joints.get(i).map_or_else(|| format!("q{}", i + 1), |j| j.name.clone()),
        Var::Param(k) => robot.params.get(k).map_or_else(|| format!("p{k}"), |p| p.name.clone()),
        Var::Of(Family::POSE, k, 0) => POSE_NAMES.get(k).map_or_else(|| format!("pose{k}"), |n| (*n).to_string()),
        Var::Of(Family::SOLVED, m, 0) => format!("u{}", m + 1),
        Var::Of(Family::ENTRY, f, k) => {
            let (col, row) = entry_letters(k);
            let frame = frame_label(robot, f);
            if frame.starts_with(|c: char| c.is_ascii_digit()) {
                format!("{col}{row}{frame}")
            } else {
                format!("{col}{row}_{frame}")
            }
        }
        Var::Of(Family::VELOCITY, i, 0) => format!("qd{}", i + 1),
        Var::Of(Family::ACCELERATION, i, 0) => format!("qdd{}", i + 1),
        Var::Of(Family::DIRECTION, i, 0) => format!("sign(qd{})", i + 1),
        Var::Of(Family::TEMP, k, 0) => format!("T{}", k + 1),
        Var::Of(Family::STANDARD, k, 0) => crate::dynamics::newton_euler::standard_name(k),
        // No derivation makes another.
        Var::Of(f, a, b) => format!("sym{}_{a}_{b}", f.rank()),
    }
}

/// Khalil's letters for entry `k` (row-major, `0..12`) of a frame `[s n a P]`: the column's
/// (`s`, `n`, `a`, `P`) and the row's (`x`, `y`, `z`).
pub fn entry_letters(k: usize) -> (char, char) {
    (['s', 'n', 'a', 'P'][k % 4], ['x', 'y', 'z'][(k / 4).min(2)])
}

/// The name of frame `f` as `Robot::frame_names` numbers them.
pub fn frame_label(robot: &Robot, f: usize) -> String {
    robot.frame_names().get(f).cloned().unwrap_or_else(|| f.to_string())
}

/// The names of the entries of a target pose, row-major (`Var::Of(Family::POSE, k, 0)`).
pub const POSE_NAMES: [&str; 12] = ["r11", "r12", "r13", "px", "r21", "r22", "r23", "py", "r31", "r32", "r33", "pz"];

/// Writes an angle in full: `q1 + q2 - pi/2`, `2*q1`, `alpha + 0.1`.
pub fn angle_text(robot: &Robot, a: &Angle) -> String {
    if a.is_zero() {
        return "0".into();
    }
    let mut out = String::new();
    for (n, (t, k)) in a.terms().iter().enumerate() {
        let negative = k.is_negative();
        let mag = k.abs();
        if n == 0 {
            if negative {
                out.push('-');
            }
        } else {
            out.push_str(if negative { " - " } else { " + " });
        }
        match t {
            AngleTerm::One => out.push_str(&Decimal(&mag).to_string()),
            AngleTerm::Var(v) => {
                if !mag.is_one() {
                    out.push_str(&format!("{}*", Decimal(&mag)));
                }
                out.push_str(&var_name(robot, *v));
            }
            AngleTerm::Pi => {
                let (n, d) = (mag.numer(), mag.denom());
                if !n.is_one() {
                    out.push_str(&format!("{n}*"));
                }
                out.push_str("pi");
                if !d.is_one() {
                    out.push_str(&format!("/{d}"));
                }
            }
        }
    }
    out
}

/// Writes `cos` (`f = 'c'`) or `sin` (`f = 's'`) of an angle: `c124`, `s(1-2)`, `cos(q2 + 0.1)`.
pub fn trig_text(robot: &Robot, f: char, a: &Angle) -> String {
    match unit_angle(a) {
        Some((w, _)) => format!("{f}{w}"),
        None => format!("{}({})", if f == 'c' { "cos" } else { "sin" }, angle_text(robot, a)),
    }
}

/// Writes an atom: `a1`, `q3`, `c124`, `c(1-2)`, `cos(q2 + 0.1)`.
pub fn atom_text(robot: &Robot, ctx: &Ctx, id: AtomId) -> String {
    match ctx.atom(id) {
        Atom::Sym(v) => var_name(robot, *v),
        Atom::Cos(a) => trig_text(robot, 'c', a),
        Atom::Sin(a) => trig_text(robot, 's', a),
        Atom::Sqrt(n) => format!("sqrt({n})"),
    }
}

/// The roots (`√2`, `√3`) a product's factors start with, as the one root `√n` they multiply
/// to (`n` is 1 without them), and the factors after them. The roots are written first (see
/// [`AtomKey`](crate::sym::AtomKey)), with the coefficient.
pub fn leading_root(factors: &[Expr]) -> (u32, &[Expr]) {
    let k = factors.iter().take_while(|f| matches!(f, Expr::Pow(id, 1) if id.is_root())).count();
    let n = factors[..k]
        .iter()
        .map(|f| match f {
            Expr::Pow(id, _) => id.square(),
            _ => 1,
        })
        .product();
    (n, &factors[k..])
}

/// Writes `k √n` for `k > 0`: `sqrt(2)`, `sqrt(3)/2`, `0.3*sqrt(2)`.
pub fn root_text(k: &num::Rat, n: u32) -> String {
    if k.is_one() {
        format!("sqrt({n})")
    } else if k.numer().is_one() {
        format!("sqrt({n})/{}", k.denom())
    } else {
        format!("{}*sqrt({n})", number_text(k))
    }
}

/// Writes an identity the simplifier applied: `c1·c2 - s1·s2 = c12`.
pub fn identity_text(robot: &Robot, identity: &Identity) -> String {
    let t = |f: char, a: &Angle| trig_text(robot, f, a);
    // The result angle as the engine stores it: leading sign positive.
    let result = |f: char, c: &Angle| {
        if c.leads_negative() {
            let flipped = c.neg();
            if f == 'c' { t('c', &flipped) } else { format!("-{}", t('s', &flipped)) }
        } else {
            t(f, c)
        }
    };
    match identity {
        Identity::Cos(a, b, c) => {
            let op = if *c == a.add(b) { '-' } else { '+' };
            format!("{}·{} {op} {}·{} = {}", t('c', a), t('c', b), t('s', a), t('s', b), result('c', c))
        }
        Identity::Sin(a, b, c) => {
            let op = if *c == a.add(b) { '+' } else { '-' };
            format!("{}·{} {op} {}·{} = {}", t('s', a), t('c', b), t('c', a), t('s', b), result('s', c))
        }
        Identity::Pythagoras(a) => format!("{}² + {}² = 1", t('s', a), t('c', a)),
    }
}

/// The Rust identifier of a trigonometric atom of unit joint coefficients (`c124`, `s1m2`);
/// `None` for other atoms, which emitters number.
pub fn trig_ident(ctx: &Ctx, id: AtomId) -> Option<String> {
    match ctx.atom(id) {
        Atom::Cos(a) => unit_angle(a).map(|(_, i)| format!("c{i}")),
        Atom::Sin(a) => unit_angle(a).map(|(_, i)| format!("s{i}")),
        Atom::Sym(_) | Atom::Sqrt(_) => None,
    }
}

/// The definitions of the trigonometric atoms used, as `c12 = cos(q1 + q2)` lines.
pub fn legend(robot: &Robot, ctx: &Ctx, ids: &[AtomId]) -> Vec<String> {
    let mut ids: Vec<AtomId> = ids.iter().copied().filter(|id| ctx.atom(*id).angle().is_some()).collect();
    ids.sort_by_key(|id| ctx.key(*id));
    ids.dedup();
    ids.iter()
        .filter_map(|id| {
            let written = atom_text(robot, ctx, *id);
            let (f, a) = match ctx.atom(*id) {
                Atom::Cos(a) => ("cos", a),
                Atom::Sin(a) => ("sin", a),
                Atom::Sym(_) | Atom::Sqrt(_) => return None,
            };
            let full = format!("{f}({})", angle_text(robot, a));
            (written != full).then(|| format!("{written} = {full}"))
        })
        .collect()
}

/// A rational written for people: `0.4318`, `1/3`.
pub fn number_text(k: &num::Rat) -> String {
    Decimal(k).to_string()
}

/// A joint's limits for people, `lo` and `hi` without their unit, and whether they are degrees:
/// a revolute joint's in degrees (rounded to 0.01°, the way a data sheet gives them), a
/// prismatic joint's as lengths. `None` without limits. The text and LaTeX tables add the unit.
pub fn limits_text(joint: &crate::robot::Joint) -> Option<([String; 2], bool)> {
    let [lo, hi] = joint.limits?;
    let degrees = joint.kind == crate::robot::JointKind::Revolute;
    let show = |x: f64| {
        if degrees {
            let s = format!("{:.2}", x.to_degrees());
            let s = s.trim_end_matches('0').trim_end_matches('.');
            if s == "-0" { "0".to_string() } else { s.to_string() }
        } else {
            super::text::format_number(x)
        }
    };
    Some(([show(lo), show(hi)], degrees))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_notation() {
        let a = Angle::joint(0).add(&Angle::joint(1)).add(&Angle::joint(3));
        assert_eq!(unit_angle(&a), Some(("124".into(), "124".into())));
        let d = Angle::joint(0).sub(&Angle::joint(1));
        assert_eq!(unit_angle(&d), Some(("(1-2)".into(), "1m2".into())));
        let w = Angle::joint(0).add(&Angle::joint(9));
        assert_eq!(unit_angle(&w), Some(("(1+10)".into(), "1_10".into())));
        assert_eq!(unit_angle(&Angle::joint(0).scale(&num::int(2))), None);
    }
}
