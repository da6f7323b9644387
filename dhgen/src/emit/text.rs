//! Plain-text output: what `dhgen show` and the main job print, in the seed's notation.

use super::names;
use crate::kinematics::Transform;
use crate::model::Model;
use crate::robot::{Convention, FrameRef, JointKind, Robot};
use crate::sym::{Ctx, Expr, Family, Poly, Var};
use num_traits::{One, Signed};
use std::fmt::Write as _;

/// Writes a factored expression: `a1*c1 + a2*c12`, `c1*(a2*c2 + a3*c23) - d3*s1`.
pub fn expr_text(robot: &Robot, ctx: &Ctx, e: &Expr) -> String {
    let mut out = String::new();
    write_expr(robot, ctx, e, &mut out);
    out
}

/// `num / den` as text: `num` alone when `den` is 1, parentheses around a sum and around a
/// denominator that is not a number.
fn fraction(p: &dyn Fn(&Poly) -> String, num: &Poly, den: &Poly) -> String {
    let group = |q: &Poly| if q.terms().count() > 1 { format!("({})", p(q)) } else { p(q) };
    if den.as_constant().is_some_and(|k| k.is_one()) {
        return p(num);
    }
    // A product in the denominator too: `/ (2*a1*a2)`, not `/ 2*a1*a2`.
    let den_text = if den.as_constant().is_some() { p(den) } else { format!("({})", p(den)) };
    format!("{} / {den_text}", group(num))
}

/// Writes a polynomial, factored.
pub fn poly_text(robot: &Robot, ctx: &Ctx, p: &Poly) -> String {
    expr_text(robot, ctx, &ctx.factor(p))
}

fn write_expr(robot: &Robot, ctx: &Ctx, e: &Expr, out: &mut String) {
    match e {
        Expr::Num(k) => out.push_str(&names::number_text(k)),
        Expr::Pow(id, n) => {
            out.push_str(&names::atom_text(robot, ctx, *id));
            if *n > 1 {
                let _ = write!(out, "^{n}");
            }
        }
        Expr::Mul(k, factors) => {
            if k.is_negative() {
                out.push('-');
            }
            let mag = k.abs();
            let mut first = true;
            // The roots are written first (see `AtomKey`), with the coefficient: `sqrt(2)/2*c1`.
            let factors = match names::leading_root(factors) {
                (n, rest) if n > 1 => {
                    out.push_str(&names::root_text(&mag, n));
                    first = false;
                    rest
                }
                _ => {
                    if !mag.is_one() {
                        out.push_str(&names::number_text(&mag));
                        first = false;
                    }
                    &factors[..]
                }
            };
            for f in factors {
                if !first {
                    out.push('*');
                }
                first = false;
                if matches!(f, Expr::Add(_)) {
                    out.push('(');
                    write_expr(robot, ctx, f, out);
                    out.push(')');
                } else {
                    write_expr(robot, ctx, f, out);
                }
            }
        }
        Expr::Add(terms) => {
            for (n, t) in terms.iter().enumerate() {
                if n > 0 {
                    if t.is_negative() {
                        out.push_str(" - ");
                        write_expr(robot, ctx, &-t.clone(), out);
                    } else {
                        out.push_str(" + ");
                        write_expr(robot, ctx, t, out);
                    }
                } else {
                    write_expr(robot, ctx, t, out);
                }
            }
        }
    }
}

/// Widest matrix (in characters) printed as a grid; wider ones are listed entry by entry.
const GRID_WIDTH: usize = 100;

/// Writes a transform as an aligned 4×4 grid, or entry by entry when it is too wide.
pub fn transform_text(robot: &Robot, ctx: &Ctx, t: &Transform, indent: &str) -> String {
    let mut cells: Vec<Vec<String>> =
        (0..3).map(|i| (0..4).map(|j| poly_text(robot, ctx, t.entry(i, j))).collect()).collect();
    cells.push(vec!["0".into(), "0".into(), "0".into(), "1".into()]);
    let widths: Vec<usize> = (0..4).map(|j| cells.iter().map(|r| r[j].chars().count()).max().unwrap_or(1)).collect();
    let total: usize = widths.iter().sum::<usize>() + 3 * 3 + 4 + indent.len();
    let mut out = String::new();
    if total <= GRID_WIDTH {
        for row in &cells {
            let padded: Vec<String> = row.iter().zip(&widths).map(|(c, w)| format!("{c:<w$}")).collect();
            let _ = writeln!(out, "{indent}[ {} ]", padded.join("   "));
        }
    } else {
        const LABELS: [[&str; 4]; 3] =
            [["r11", "r12", "r13", "px"], ["r21", "r22", "r23", "py"], ["r31", "r32", "r33", "pz"]];
        for (i, labels) in LABELS.iter().enumerate() {
            for (j, label) in labels.iter().enumerate() {
                let _ = writeln!(out, "{indent}{label:<3} = {}", cells[i][j]);
            }
        }
    }
    out
}

/// Writes a transform of numbers as a grid.
pub fn numeric_text(m: &[[f64; 4]; 4], indent: &str) -> String {
    let cells: Vec<Vec<String>> = m.iter().map(|row| row.iter().map(|x| format_number(*x)).collect()).collect();
    let widths: Vec<usize> = (0..4).map(|j| cells.iter().map(|r| r[j].len()).max().unwrap_or(1)).collect();
    let mut out = String::new();
    for row in &cells {
        let padded: Vec<String> = row.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect();
        let _ = writeln!(out, "{indent}[ {} ]", padded.join("  "));
    }
    out
}

/// A number rounded to 12 significant digits for people (`-0` written `0`).
pub fn format_number(x: f64) -> String {
    if x == 0.0 || x.abs() < 1e-15 {
        return "0".into();
    }
    let s = format!("{:.12}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

fn convention_text(c: Convention) -> &'static str {
    match c {
        Convention::Modified => "modified DH (Khalil-Kleinfinger / Craig)",
        Convention::Standard => "standard DH (distal)",
    }
}

/// The robot, its parameters and its DH table.
pub fn table_text(model: &Model) -> String {
    let robot = model.robot();
    let ctx = &model.kinematics().ctx;
    let mut out = String::new();
    let types: String = robot.joints.iter().map(|j| if j.kind == JointKind::Revolute { 'R' } else { 'P' }).collect();
    let _ = writeln!(out, "{} ({}, {} joints: {types})", robot.title, convention_text(robot.convention), robot.dof());
    if robot.params.is_empty() {
        let _ = writeln!(out, "Parameters: none");
    } else {
        let list: Vec<String> =
            robot.params.iter().map(|p| format!("{} = {}", p.name, format_number(p.default))).collect();
        let _ = writeln!(out, "Parameters (defaults): {}", list.join(", "));
    }
    let (a_head, alpha_head, d_head) = match robot.convention {
        Convention::Modified => ("a(i-1)", "alpha(i-1)", "r(i)"),
        Convention::Standard => ("a(i)", "alpha(i)", "d(i)"),
    };
    let mut rows =
        vec![vec!["i".to_string(), "sigma".into(), a_head.into(), alpha_head.into(), d_head.into(), "theta(i)".into()]];
    // The joint limits, a column when any joint has them.
    let limits = robot.joints.iter().any(|j| j.limits.is_some());
    if limits {
        rows[0].push("limits".into());
    }
    for (i, (j, row)) in robot.joints.iter().zip(model.table()).enumerate() {
        rows.push(vec![
            (i + 1).to_string(),
            j.kind.sigma().to_string(),
            poly_text(robot, ctx, &row.a),
            names::angle_text(robot, &row.alpha),
            poly_text(robot, ctx, &row.d),
            names::angle_text(robot, &row.theta),
        ]);
        if limits {
            let cell = match names::limits_text(j) {
                Some(([lo, hi], true)) => format!("[{lo}°, {hi}°]"),
                Some(([lo, hi], false)) => format!("[{lo}, {hi}]"),
                None => "-".into(),
            };
            rows.last_mut().expect("a row").push(cell);
        }
    }
    let widths: Vec<usize> =
        (0..rows[0].len()).map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(1)).collect();
    let _ = writeln!(out, "\nDH table:");
    for r in &rows {
        let padded: Vec<String> = r.iter().zip(&widths).map(|(c, w)| format!("{c:<w$}")).collect();
        let _ = writeln!(out, "  {}", padded.join("  ").trim_end());
    }
    out
}

/// The notation lines for every trigonometric atom in these transforms.
pub fn legend_text(robot: &Robot, ctx: &Ctx, ts: &[&Transform]) -> String {
    let ids: Vec<_> = ts.iter().flat_map(|t| t.entries().flat_map(Poly::atoms)).collect();
    let lines = names::legend(robot, ctx, &ids);
    if lines.is_empty() {
        return String::new();
    }
    let mut out = String::from("where");
    let mut width = out.len();
    for (i, l) in lines.iter().enumerate() {
        let sep = if i + 1 < lines.len() { "," } else { "" };
        if width + l.len() + 2 > GRID_WIDTH {
            out.push_str("\n     ");
            width = 5;
        }
        out.push(' ');
        out.push_str(l);
        out.push_str(sep);
        width += l.len() + 2;
    }
    out.push('\n');
    out
}

/// Where a robot read from a URDF came from: the chain, and every value taken as exact.
fn urdf_text(model: &Model) -> String {
    let mut out = String::new();
    let Some(u) = &model.robot().urdf else { return out };
    let moving = u.joints.iter().filter(|(_, k)| k.moves()).count();
    let _ = writeln!(
        out,
        "From the URDF {}: the chain {} -> {} ({} joints, {moving} moving), its DH table on the common normals.",
        u.path,
        u.base,
        u.tip,
        u.joints.len()
    );
    if u.tip_by_default {
        let _ = writeln!(out, "The tip is `{}` by default, one of several leaves (--tip LINK for another).", u.tip);
    }
    if u.snaps.is_empty() {
        let _ = writeln!(out, "No value was taken as exact.");
    } else {
        let _ = writeln!(out, "Taken as exact:");
        for s in &u.snaps {
            let _ = writeln!(out, "  {} = {} -> {} (deviation {:.1e})", s.element, s.value, s.exact, s.deviation);
        }
    }
    for m in &u.near_misses {
        let _ = writeln!(out, "{m}.");
    }
    if let Some(r) = u.rounding() {
        let _ = writeln!(
            out,
            "FK against the file as written differs by its rounding only (angles and axes within {r:.1e}); --snap 0 keeps every value as written."
        );
    }
    out.push('\n');
    out
}

/// The inertial data of the joints that carry some, at the default parameters, and gravity.
fn inertia_text(model: &Model) -> String {
    let robot = model.robot();
    let mut out = String::new();
    if robot.joints.iter().all(|j| j.inertial.is_none()) {
        return out;
    }
    let scope = robot.scope();
    let defaults = robot.defaults();
    let v = |f: &crate::robot::Formula| scope.value(f, &defaults).map_or_else(|_| "?".into(), format_number);
    let list = |fs: &[crate::robot::Formula]| fs.iter().map(v).collect::<Vec<_>>().join(", ");
    let g: Vec<crate::robot::Formula> = robot.gravity.to_vec();
    let _ = writeln!(out, "\nInertial data (in each link's frame, at the defaults); gravity = [{}]:", list(&g));
    for (i, j) in robot.joints.iter().enumerate() {
        let Some(b) = &j.inertial else { continue };
        let _ = write!(
            out,
            "  {}  mass = {}, com = [{}], inertia = [{}]",
            i + 1,
            v(&b.mass),
            list(&b.com),
            list(&b.inertia)
        );
        if let Some(m) = &b.motor_inertia {
            let _ = write!(out, ", motor_inertia = {}", v(m));
        }
        if let Some(f) = &b.friction {
            let _ = write!(out, ", friction = {{ viscous = {}, coulomb = {} }}", v(&f.viscous), v(&f.coulomb));
        }
        out.push('\n');
    }
    out
}

/// The dynamic model, for a robot with inertial data: `M(q)`, `c(q, q̇)` and `g(q)` written out
/// when they are short, else what the recursion computes.
pub fn dynamics_text(model: &Model) -> String {
    let Some(dm) = model.dynamics() else { return String::new() };
    let robot = model.robot();
    let ctx = &model.kinematics().ctx;
    let mut out = format!(
        "\nDynamic model (Newton-Euler, customized in the link frames): tau = M(q) qdd + c(q, qd) + g(q), \
         through {} named quantities.\n",
        dm.steps.len()
    );
    out.push_str(&base_text(robot, ctx, dm));
    out.push_str(&forward_text(dm));
    let Some(e) = &dm.expanded else {
        let _ = writeln!(
            out,
            "  M, c and g are too long to write out (an entry passes {} terms); `dhgen generate` computes them \
             through the named quantities.",
            crate::dynamics::newton_euler::EXPANDED_TERMS
        );
        return out;
    };
    let n = model.dof();
    out.push_str("M(q), symmetric:\n");
    for i in 0..n {
        for j in i..n {
            let _ = writeln!(out, "  M{}{} = {}", i + 1, j + 1, poly_text(robot, ctx, &e.mass[i][j]));
        }
    }
    out.push_str("c(q, qd), Coriolis, centrifugal and friction:\n");
    for (i, c) in e.coriolis.iter().enumerate() {
        let _ = writeln!(out, "  c{} = {}", i + 1, poly_text(robot, ctx, c));
    }
    out.push_str("g(q), gravity:\n");
    for (i, g) in e.gravity.iter().enumerate() {
        let _ = writeln!(out, "  g{} = {}", i + 1, poly_text(robot, ctx, g));
    }
    out
}

/// The forward dynamics and the structure of `M` that its factorization uses: which entries are
/// zero whatever `q`, and which entries of `L` are therefore skipped.
pub fn forward_text(dm: &crate::dynamics::DynamicModel) -> String {
    let n = dm.mass.len();
    let lower = dm.factor_structure();
    let mut out = String::from(
        "Forward dynamics: qdd = M(q)^-1 (tau - c(q, qd) - g(q)), M factored as L D L^T.\n  \
         The structure of M and of L below its diagonal (x: depends on q or not zero; 0: zero whatever q):\n",
    );
    for (i, (row, below)) in dm.mass.iter().zip(&lower).enumerate() {
        let m: Vec<&str> = row.iter().map(|x| if x.is_zero() { "0" } else { "x" }).collect();
        let l: Vec<&str> = below[..i].iter().map(|&x| if x { "x" } else { "0" }).collect();
        let _ =
            writeln!(out, "    M: {}    L: {}", m.join(" "), if l.is_empty() { "-".to_string() } else { l.join(" ") });
    }
    let zeros = dm.factor_zeros();
    if zeros == 0 {
        out.push_str("  No entry of L below its diagonal is zero whatever q: L is computed whole.\n");
    } else {
        let _ = writeln!(
            out,
            "  {zeros} of the {} entries of L below its diagonal are zero whatever q: neither computed nor read.",
            n * (n - 1) / 2
        );
    }
    out
}

/// How the base parameters were regrouped: by Khalil's rules alone, or then numerically too.
pub(crate) fn regrouped(b: &crate::dynamics::newton_euler::BaseParameters) -> &'static str {
    if b.by_rules {
        "by Khalil's rules"
    } else {
        "by Khalil's rules, then numerically at the default parameters where they do not reach"
    }
}

/// The base inertial parameters: how many, and what each regroups.
pub fn base_text(robot: &Robot, ctx: &Ctx, dm: &crate::dynamics::DynamicModel) -> String {
    use crate::dynamics::newton_euler::{is_friction, standard_name};
    let b = &dm.base;
    let total = dm.standard_values.len();
    let friction = b.columns.iter().filter(|&&k| is_friction(k)).count();
    let how = regrouped(b);
    let mut out = format!(
        "Base inertial parameters: {} of the {} standard ones ({} of {} without the friction), regrouped {how}:\n",
        b.columns.len(),
        total,
        b.columns.len() - friction,
        (0..total).filter(|&k| !is_friction(k)).count()
    );
    for ((((name, absorbed), value), &k), symbolic) in
        b.names.iter().zip(&b.absorbed).zip(&b.values).zip(&b.columns).zip(&b.symbolic)
    {
        if absorbed.is_empty() {
            continue;
        }
        if let Some(p) = symbolic {
            let _ = writeln!(out, "  {name} = {}   (= {})", poly_text(robot, ctx, p), format_number(*value));
            continue;
        }
        let terms: Vec<String> = absorbed
            .iter()
            .map(|(d, c)| {
                let (sign, mag) = if *c < 0.0 { ("-", -c) } else { ("+", *c) };
                if mag == 1.0 {
                    format!("{sign} {}", standard_name(*d))
                } else {
                    format!("{sign} {}*{}", format_number(mag), standard_name(*d))
                }
            })
            .collect();
        let _ = writeln!(out, "  {name} = {} {}   (= {})", standard_name(k), terms.join(" "), format_number(*value));
    }
    let plain: Vec<&str> =
        b.names.iter().zip(&b.absorbed).filter(|(_, a)| a.is_empty()).map(|(n, _)| n.as_str()).collect();
    let _ = writeln!(out, "  and, as they are: {}", plain.join(", "));
    out
}

/// What `dhgen show` prints: for a URDF, the chain and its snaps; then the table, every
/// `T(i-1,i)` and every simplified `T0i`.
pub fn show(model: &Model) -> String {
    let mut out = urdf_text(model);
    out.push_str(&table_text(model));
    out.push_str(&inertia_text(model));
    let kin = model.kinematics();
    let named = kin.named_frames();
    let robot = &kin.robot;
    let n = kin.dof();
    for (i, t) in kin.links.iter().enumerate() {
        let _ = writeln!(out, "\nT{}{} =", i, i + 1);
        out.push_str(&transform_text(robot, &kin.ctx, t, "  "));
    }
    for (i, t) in kin.frames.iter().enumerate().skip(1) {
        let product: Vec<String> = (0..=i).map(|k| format!("T{}{}", k, k + 1)).collect();
        let _ = writeln!(out, "\nT0{} = {} =", i + 1, product.join("·"));
        out.push_str(&transform_text(robot, &kin.ctx, t, "  "));
        if named.contains(&(i + 1)) {
            let (first, last) = (
                names::var_name(robot, Var::Of(Family::ENTRY, i + 1, 0)),
                names::var_name(robot, Var::Of(Family::ENTRY, i + 1, 11)),
            );
            let _ = writeln!(out, "  (its entries are computed once and named {first} ... {last})");
        }
    }
    let mut all: Vec<Transform> = kin.links.iter().chain(&kin.frames).cloned().collect();
    all.extend(fixed_text(model, &mut out));
    let all: Vec<&Transform> = all.iter().collect();
    out.push('\n');
    out.push_str(&legend_text(robot, &kin.ctx, &all));
    if n == 1 {
        out.push_str("(one joint: T01 is the whole model)\n");
    }
    // Which inverse kinematics each frame gets, and why not a closed form.
    let end = model.ik();
    let _ = writeln!(
        out,
        "\nInverse kinematics of frame {} (what fk returns): {}",
        end.frame.name(),
        ik_summary(end, robot)
    );
    for (name, f) in model.frame_iks() {
        let how = match f {
            crate::ik::FrameIk::End(_) => {
                format!("through frame {}'s (it is fixed to the last link)", end.frame.name())
            }
            crate::ik::FrameIk::Own(ik) => ik_summary(ik, robot),
        };
        let _ = writeln!(out, "Inverse kinematics of frame {name}: {how}");
    }
    for task in model.tasks() {
        let how = match model.task_iks().iter().find(|t| t.task == *task) {
            Some(ik) => ik_summary(ik, robot),
            None => format!("solved as a pose, by frame {}'s", end.frame.name()),
        };
        let _ =
            writeln!(out, "Inverse kinematics of the {} task ([ik] tasks): {how}", task.name().replace('_', " and "));
    }
    out.push_str(&dynamics_text(model));
    out
}

/// How a frame's inverse kinematics is solved, in a line: the method, its free joints and why
/// not a closed form (the reason, and the offset or axis that rules it out where the geometry
/// says it).
pub fn ik_summary(ik: &crate::ik::Ik, robot: &Robot) -> String {
    use crate::ik::Method;
    let why = |why: &crate::ik::NoClosedForm| match &ik.obstacle {
        Some(o) => format!("no closed form: {why}; {o}"),
        None => format!("no closed form: {why}"),
    };
    match (&ik.method, &ik.elimination) {
        (Method::Analytic(a), _) => match free_text(ik, robot) {
            Some(line) => line,
            None => {
                let n = a.max_solutions();
                format!("closed form (Paul's method), at most {n} solution{}", if n == 1 { "" } else { "s" })
            }
        },
        (Method::Numeric(w), Some(e)) if !e.free.is_empty() => {
            let names: Vec<&str> = e.free.iter().map(|&i| robot.joints[i].name.as_str()).collect();
            let chosen = if e.chosen {
                "chosen by dhgen: the elimination of the fewest misses at random poses"
            } else {
                "from the file's [ik] free"
            };
            format!(
                "redundant, every real solution by the general 6R elimination with the free joint {} given ({chosen}), searched when not given; {}",
                names.join(", "),
                why(w)
            )
        }
        (Method::Numeric(w), Some(_)) => format!("every real solution by the general 6R elimination; {}", why(w)),
        (Method::Numeric(w), None) => format!("numeric (Levenberg-Marquardt from --q0 and spread seeds); {}", why(w)),
    }
}

/// A redundant arm's free joints, in a line: `closed form in the free joint q7 (chosen by
/// dhgen: ...)`; `None` without free joints.
pub fn free_text(ik: &crate::ik::Ik, robot: &Robot) -> Option<String> {
    let crate::ik::Method::Analytic(a) = &ik.method else { return None };
    if let Some(c) = &ik.completion {
        let names: Vec<&str> = c.free.iter().map(|&i| robot.joints[i].name.as_str()).collect();
        return Some(format!(
            "the pose's closed form at the direction completed to a rotation ({} turns the frame about the axis), \
             the joints the task leaves free ({}) searched outward from q0, at most {} solutions",
            robot.joints[c.joint].name,
            names.join(", "),
            a.max_solutions()
        ));
    }
    if a.free.is_empty() {
        return None;
    }
    let names: Vec<&str> = a.free.iter().map(|&i| robot.joints[i].name.as_str()).collect();
    if ik.task.known().is_some() {
        return Some(format!(
            "closed form with the joints the task leaves free ({}) searched outward from q0, at most {} solutions",
            names.join(", "),
            a.max_solutions()
        ));
    }
    let why = if a.chosen {
        "chosen by dhgen: the first, from the tip, whose other joints have a closed form"
    } else {
        "from the file's [ik] free"
    };
    let s = if names.len() == 1 { "" } else { "s" };
    Some(format!(
        "redundant, closed form with the free joint{s} {} given ({why}), at most {} solutions",
        names.join(", "),
        a.max_solutions()
    ))
}

/// The elementary matrix of the convention, as the seed writes its `dhmatrix`.
pub fn elementary_text(c: Convention) -> String {
    match c {
        Convention::Modified => "T(i-1,i) = Rx(alpha(i-1)) Tx(a(i-1)) Rz(theta(i)) Tz(r(i)) =\n  \
             [ cos(theta)             -sin(theta)             0            a(i-1)             ]\n  \
             [ sin(theta)*cos(alpha)  cos(theta)*cos(alpha)  -sin(alpha)  -r(i)*sin(alpha)  ]\n  \
             [ sin(theta)*sin(alpha)  cos(theta)*sin(alpha)  cos(alpha)   r(i)*cos(alpha)   ]\n  \
             [ 0                      0                      0            1                  ]\n  \
             with alpha = alpha(i-1), theta = theta(i)\n"
            .to_string(),
        Convention::Standard => "A(i) = Rz(theta(i)) Tz(d(i)) Tx(a(i)) Rx(alpha(i)) =\n  \
             [ cos(theta)  -sin(theta)*cos(alpha)  sin(theta)*sin(alpha)   a(i)*cos(theta) ]\n  \
             [ sin(theta)  cos(theta)*cos(alpha)   -cos(theta)*sin(alpha)  a(i)*sin(theta) ]\n  \
             [ 0           sin(alpha)              cos(alpha)              d(i)            ]\n  \
             [ 0           0                       0                       1               ]\n"
            .to_string(),
    }
}

/// `T04`, or `T(0,12)` when an index has two digits.
pub fn frame_pair(a: usize, b: usize) -> String {
    pair_name(&FrameRef::Link(a), &FrameRef::Link(b))
}

/// The main job: the seed's sections 1, 2 and 5 for any robot, derived.
pub fn main_job(model: &Model) -> String {
    let kin = model.kinematics();
    let robot = model.robot();
    let n = kin.dof();
    let end = frame_pair(0, n);
    let mut out = format!("dhgen: exact forward kinematics of the {}\n\n", robot.title);
    out.push_str(&table_text(model));
    out.push_str("\nElementary matrix of the convention:\n");
    out.push_str(&elementary_text(robot.convention));
    for (i, t) in kin.links.iter().enumerate() {
        let _ = writeln!(out, "\n{} =", frame_pair(i, i + 1));
        out.push_str(&transform_text(robot, &kin.ctx, t, "  "));
    }
    let product: Vec<String> = (0..n).map(|k| frame_pair(k, k + 1)).collect();
    match model.raw_product() {
        Some(raw) => {
            let _ = writeln!(out, "\n{end} = {}, as multiplied:", product.join("·"));
            out.push_str(&transform_text(robot, &kin.ctx, raw, "  "));
        }
        None => {
            let _ = writeln!(
                out,
                "\n{end} = {}: too long to expand in full (an entry passed {} terms).",
                product.join("·"),
                crate::kinematics::NAME_TERMS
            );
        }
    }
    let identities: Vec<String> = model.fk_identities().iter().map(|i| names::identity_text(robot, i)).collect();
    if identities.is_empty() {
        let _ = writeln!(out, "\nNo trigonometric identity applies: {end} is already in its simplest form.");
    } else {
        let _ = writeln!(out, "\nSimplified with the identities:");
        for line in identities {
            let _ = writeln!(out, "  {line}");
        }
    }
    for f in kin.named_frames() {
        let (first, last) = (
            names::var_name(robot, Var::Of(Family::ENTRY, f, 0)),
            names::var_name(robot, Var::Of(Family::ENTRY, f, 11)),
        );
        let _ = writeln!(out, "\n{} =   (its entries named {first} ... {last}, computed once)", frame_pair(0, f));
        out.push_str(&transform_text(robot, &kin.ctx, &kin.frames[f - 1], "  "));
    }
    let _ = writeln!(out, "\n{end} =");
    out.push_str(&transform_text(robot, &kin.ctx, kin.end(), "  "));
    out.push_str(&legend_text(robot, &kin.ctx, &[kin.end()]));
    if !robot.configurations.is_empty() {
        let defaults: Vec<String> =
            robot.params.iter().map(|p| format!("{} = {}", p.name, format_number(p.default))).collect();
        let _ = writeln!(
            out,
            "\nForward model at the {} configurations (symbolic, then with {}):",
            robot.configurations.len(),
            if defaults.is_empty() { "no parameters".to_string() } else { defaults.join(", ") }
        );
        let params = robot.defaults();
        for c in model.configurations() {
            let values: Vec<String> = c
                .angles
                .iter()
                .map(|a| a.as_ref().map_or_else(|| "?".to_string(), |a| names::angle_text(robot, a)))
                .collect();
            let _ = writeln!(out, "\n{}: q = [{}]", c.name, values.join(", "));
            match &c.end {
                Some(t) => out.push_str(&transform_text(robot, &kin.ctx, t, "  ")),
                None => out.push_str(TOO_LONG),
            }
            if let Some(m) = kin.eval_frame(n, &c.q, &params) {
                out.push_str("  =\n");
                out.push_str(&numeric_text(&m, "  "));
            }
        }
    }
    vision_stage(model, &mut out);
    out.push('\n');
    out.push_str(&ik_text(robot, &kin.ctx, model.ik()));
    for task in model.task_iks() {
        out.push('\n');
        out.push_str(&ik_text(robot, &kin.ctx, task));
    }
    if model.tasks().contains(&crate::ik::Task::PositionYaw) {
        let rows: Vec<String> = model
            .yaw_home()
            .iter()
            .map(|r| r.iter().map(|x| format_number(*x)).collect::<Vec<_>>().join(", "))
            .collect();
        let _ = writeln!(
            out,
            "\nInverse model of the position and yaw task of frame {}: the pose with origin p and rotation Rz(yaw) R0, \
             R0 = [{}] the frame's rotation at q = 0, solved by the inverse model above, every branch.",
            robot.frame_title(&model.ik().frame),
            rows.join("; ")
        );
    }
    grasp(model, &mut out);
    out.push_str(&dynamics_text(model));
    out
}

/// In place of an expression too long to expand at a configuration (a long chain's).
const TOO_LONG: &str = "  (too long to expand symbolically)\n";

/// Where an equation of the inverse model comes from, in words.
pub fn source_text(src: &crate::ik::Source) -> String {
    match src {
        crate::ik::Source::Entry { j, k, row, col } => {
            format!("{}[{},{}]", frame_pair(*j, *k), row + 1, col + 1)
        }
        crate::ik::Source::Distance { j, k } => format!("|O{j}O{k}|^2"),
    }
}

/// The inverse model, step by step: each unknown, the equation(s) it comes from, their type and
/// coefficients, then each joint from the unknowns.
pub fn ik_text(robot: &Robot, ctx: &Ctx, ik: &crate::ik::Ik) -> String {
    use crate::ik::{JointValue, Method, Solve, Textbook};
    let mut out = String::new();
    let given = if ik.world { "in the world" } else { "in frame 0" };
    let frame = robot.frame_title(&ik.frame);
    if let (Some(c), Method::Analytic(a), crate::ik::Task::PositionDirection(axis)) =
        (&ik.completion, &ik.method, ik.task)
    {
        let joint = &robot.joints[c.joint].name;
        let _ = writeln!(
            out,
            "Inverse model of the {} task of frame {frame} (its origin and {} axis given {given}): {joint} turns the \
             frame about that axis without moving its origin, so the direction completed to any rotation is a pose the \
             arm reaches whenever it reaches the task; the pose's closed form above gives every branch there, at most {} \
             solutions, and {joint} then takes its value from q0 (searched outward from it where that gives none within \
             the limits).",
            ik.task.name().replace('_', " and "),
            axis.name(),
            a.max_solutions()
        );
        return out;
    }
    match &ik.method {
        Method::Numeric(why) if ik.elimination.is_some() => {
            let _ = writeln!(
                out,
                "Inverse model of frame {frame} (pose given {given}): every real solution (up to 16) by Raghavan and \
                 Roth's elimination, no closed form ({why}).\n  T06 = B0 Rz(q1) B1 Rz(q2) ... Rz(q6) B6: the point and \
                 axis of joint 6 give 14 equations, linear in the products of sines and cosines of q4, q5 and of q1, \
                 q2. Eliminating the 8 products of q1, q2 leaves 6 equations; with x = tan(q/2), multiplied by x4, \
                 12 equations in 12 monomials x4^i x5^j: a matrix A x3^2 + B x3 + C, singular at the solutions. \
                 The real eigenvalues of its 24 x 24 companion are the x3; each gives q4, q5 (the null vector), \
                 q1, q2 (the eliminated products) and q6 (the pose), checked against the forward model."
            );
            if let Some(e) = ik.elimination.as_ref().filter(|e| !e.free.is_empty()) {
                let names =
                    |set: &[usize]| set.iter().map(|&i| robot.joints[i].name.as_str()).collect::<Vec<_>>().join(", ");
                let _ = writeln!(
                    out,
                    "  The free joint {} is given (its turn folded into the factors on either side of it); q1 ... q6 above \
                     are the six others: {}.",
                    names(&e.free),
                    names(&e.joints)
                );
            }
            if let Some(o) = &ik.obstacle {
                let _ = writeln!(out, "  Not a closed form: {o}.");
            }
        }
        Method::Numeric(why) => {
            let _ = writeln!(
                out,
                "Inverse model of frame {frame} (pose given {given}): numeric, Levenberg-Marquardt from a seed \
                 ({why})."
            );
            if let Some(o) = &ik.obstacle {
                let _ = writeln!(out, "  Not a closed form: {o}.");
            }
        }
        Method::Analytic(a) => {
            let what = match ik.task.known() {
                None => format!("Inverse model of frame {frame} (pose given {given}: r11 ... pz)"),
                Some(known) => {
                    let entries: Vec<&str> = (0..12).filter(|&k| known[k]).map(|k| names::POSE_NAMES[k]).collect();
                    format!(
                        "Inverse model of the {} task of frame {frame} (only {} given {given})",
                        ik.task.name().replace('_', " and "),
                        entries.join(", ")
                    )
                }
            };
            let _ = writeln!(
                out,
                "{what}, by Paul's method: {} steps, at most {} solutions.",
                a.steps.len(),
                a.max_solutions()
            );
            if let Some(line) = free_text(ik, robot) {
                let _ = writeln!(out, "  {line}; the coefficients below are functions of the free joints.");
            }
            let p = |x: &Poly| poly_text(robot, ctx, x);
            for s in &a.steps {
                let u = format!("u{}", s.unknown + 1);
                let _ = writeln!(out, "\n  {u} = {}:", names::angle_text(robot, &s.form));
                for e in s.solve.shown_equations() {
                    let eq = &a.equations[e];
                    let _ = writeln!(out, "    {}: {} = {}", source_text(&eq.source), p(&eq.lhs), p(&eq.rhs));
                }
                match &s.solve {
                    Solve::SinCos { x, y, w, .. } => {
                        let _ = writeln!(
                            out,
                            "    X sin {u} + Y cos {u} = W with X = {}, Y = {}, W = {}",
                            p(x),
                            p(y),
                            p(w)
                        );
                        let _ = match s.solve.textbook() {
                            Some(Textbook::Cos { num, den }) => writeln!(
                                out,
                                "    X = 0: cos {u} = W / Y = {}, {u} = ±acos(W / Y)  (two roots)",
                                fraction(&p, &num, &den)
                            ),
                            Some(Textbook::Sin { num, den }) => writeln!(
                                out,
                                "    Y = 0: sin {u} = W / X = {}, {u} = asin(W / X) or pi - asin(W / X)  (two roots)",
                                fraction(&p, &num, &den)
                            ),
                            _ => writeln!(out, "    {u} = atan2(W, ±sqrt(X^2 + Y^2 - W^2)) - atan2(Y, X)  (two roots)"),
                        };
                    }
                    Solve::SinCosSystem { eqs } => {
                        for (i, e) in eqs.iter().take(2).enumerate() {
                            let _ = writeln!(
                                out,
                                "    X{n} sin {u} + Y{n} cos {u} = W{n} with X{n} = {}, Y{n} = {}, W{n} = {}",
                                p(&e.x),
                                p(&e.y),
                                p(&e.w),
                                n = i + 1
                            );
                        }
                        let _ = match s.solve.textbook() {
                            // Constant X and Y: sin u and cos u solved out.
                            Some(Textbook::Atan2 { s, c }) => writeln!(
                                out,
                                "    {u} = atan2(W1 Y2 - W2 Y1, X1 W2 - X2 W1) = atan2({}, {})  (one root)",
                                p(&s),
                                p(&c)
                            ),
                            _ => writeln!(out, "    {u} = atan2(W1 Y2 - W2 Y1, X1 W2 - X2 W1)  (one root)"),
                        };
                        if eqs.len() > 2 {
                            let more: Vec<String> =
                                eqs[2..].iter().map(|e| source_text(&a.equations[e.eq].source)).collect();
                            let _ = writeln!(
                                out,
                                "    with {} more equations of {u}, all solved together for sin {u} and cos {u} in least\n      \
                                 squares, so that a pose where the pair degenerates keeps its root:\n      {}",
                                more.len(),
                                more.join(", ")
                            );
                        }
                    }
                    Solve::Linear { x, w, .. } => {
                        let value = match s.solve.textbook() {
                            Some(Textbook::Value { num, den }) => format!(" = {}", fraction(&p, &num, &den)),
                            _ => String::new(),
                        };
                        let _ = writeln!(out, "    X {u} = W with X = {}, W = {}: {u} = W / X{value}", p(x), p(w));
                    }
                    Solve::Quadratic { a: qa, b, c, .. } => {
                        let _ = writeln!(
                            out,
                            "    A {u}^2 + B {u} + C = 0 with A = {}, B = {}, C = {}  (two roots)",
                            p(qa),
                            p(b),
                            p(c)
                        );
                    }
                }
            }
            let joints: Vec<String> = a
                .joints
                .iter()
                .zip(&robot.joints)
                .map(|(v, j)| match v {
                    JointValue::Angle(x) => format!("{} = {}", j.name, names::angle_text(robot, x)),
                    JointValue::Prismatic(m) => format!("{} = u{}", j.name, m + 1),
                    JointValue::Free => format!("{} free", j.name),
                    JointValue::Given => format!("{} given (free joint)", j.name),
                })
                .collect();
            if let Some(m) = &a.mirror {
                let prime = |(u, image): &(usize, crate::sym::Angle)| {
                    format!("u{}' = {}", u + 1, names::angle_text(robot, image))
                };
                let (root, rest) = m.images.split_first().expect("a mirror has its step's root");
                let rest: Vec<String> = rest.iter().map(prime).collect();
                let _ = writeln!(
                    out,
                    "\n  The second root {} carries the steps after it: their equations hold again with {},\n  \
                     so that branch is written from the first, not solved again.",
                    prime(root),
                    rest.join(", ")
                );
            }
            let _ = writeln!(out, "\n  {}", joints.join(", "));
        }
    }
    out
}

/// The seed's end: at every configuration, each point of the file (the object the camera sees)
/// is reached by the end frame, keeping its orientation at that configuration.
fn grasp(model: &Model, out: &mut String) {
    let (kin, ik) = (model.kinematics(), model.ik());
    let robot = &kin.robot;
    if robot.points.is_empty() || robot.configurations.is_empty() {
        return;
    }
    let params = robot.defaults();
    let Ok(chain) = crate::numeric::Chain::new(robot, &params) else { return };
    let scope = robot.scope();
    let end = ik.frame.name();
    for p in &robot.points {
        let _ = writeln!(
            out,
            "\nGrasping {}: frame {end} brought onto it at each configuration, keeping its orientation:",
            p.name
        );
        for c in &robot.configurations {
            let q: Vec<f64> = c.values.iter().map(|f| scope.value(f, &params).unwrap_or(f64::NAN)).collect();
            let Some(pos) = chain.point(&q, &p.name, &FrameRef::Link(0)) else { continue };
            let mut target = ik.pose_of(&chain, &q);
            let world = match (ik.world, chain.base()) {
                (true, Some(b)) => b * nalgebra::Vector4::new(pos[0], pos[1], pos[2], 1.0),
                _ => nalgebra::Vector4::new(pos[0], pos[1], pos[2], 1.0),
            };
            for i in 0..3 {
                target[(i, 3)] = world[i];
            }
            let found = ik.solve(kin, &target, &params, &q);
            let at: Vec<String> = (0..3).map(|i| format_number(world[i])).collect();
            let _ = writeln!(out, "  {}: {} at [{}]:", c.name, p.name, at.join(", "));
            if found.solutions.is_empty() {
                let _ = writeln!(out, "    out of reach (or beyond the joint limits)");
            }
            for s in &found.solutions {
                let qs: Vec<String> = s.q.iter().map(|x| format_number(*x)).collect();
                let reached = ik.pose_of(&chain, &s.q);
                let err = (0..3).map(|i| (reached[(i, 3)] - world[i]).abs()).fold(0.0, f64::max);
                let _ = writeln!(
                    out,
                    "    q = [{}]  ({}; position error {:.1e})",
                    qs.join(", "),
                    ik.branch_label(robot, s.branch),
                    err
                );
            }
        }
    }
}

/// The seed's sections 3 and 4 for any robot: each fixed frame and each point in general, then
/// at every configuration.
fn vision_stage(model: &Model, out: &mut String) {
    let kin = model.kinematics();
    let robot = model.robot();
    if robot.frames.is_empty() && robot.points.is_empty() && robot.base.is_none() {
        return;
    }
    let _ = writeln!(out, "\nFixed frames and points, in general:");
    let written = fixed_text(model, out);
    let refs: Vec<&Transform> = written.iter().collect();
    out.push_str(&legend_text(robot, &kin.ctx, &refs));
    let params = robot.defaults();
    for c in model.configurations() {
        let env = crate::sym::values(&c.q, &params);
        let _ = writeln!(out, "\nAt {}:", c.name);
        for (f, exact) in robot.frames.iter().zip(&c.fixed) {
            let me = FrameRef::Named(f.name.clone());
            let _ = writeln!(out, "  {} =", pair_name(&FrameRef::Link(0), &me));
            match exact {
                Some(t) => out.push_str(&transform_text(robot, &kin.ctx, t, "    ")),
                None => out.push_str(TOO_LONG),
            }
        }
        for (p, at) in model.points().iter().zip(&c.points) {
            for ((f, v), exact) in p.in_frames.iter().zip(at) {
                let cells: Vec<String> = match exact {
                    Some(e) => e.iter().map(|e| poly_text(robot, &kin.ctx, e)).collect(),
                    None => vec!["...".to_string()],
                };
                let nums: Vec<String> = v.iter().map(|e| format_number(kin.ctx.eval(e, &env))).collect();
                let _ = writeln!(
                    out,
                    "  {} in frame {} = [{}] = [{}]",
                    p.name,
                    f.name(),
                    cells.join(", "),
                    nums.join(", ")
                );
            }
        }
    }
}

/// Writes a 3-vector, one entry a line.
pub fn vector_text(robot: &Robot, ctx: &Ctx, v: &[Poly; 3], indent: &str) -> String {
    let mut out = String::new();
    for (label, e) in ["x", "y", "z"].iter().zip(v) {
        let _ = writeln!(out, "{indent}{label} = {}", poly_text(robot, ctx, e));
    }
    out
}

/// The name of a transform between two frames: `T2C`, `T0C`, `T4C`, `T(C,0)`.
pub fn pair_name(a: &FrameRef, b: &FrameRef) -> String {
    let (a, b) = (a.name(), b.name());
    if a.chars().count() == 1 && b.chars().count() == 1 { format!("T{a}{b}") } else { format!("T({a},{b})") }
}

/// The fixed frames and points: each frame's local pose and `T0F`, each point in the frames it
/// asks for. Returns the transforms written (for the legend).
fn fixed_text(model: &Model, out: &mut String) -> Vec<Transform> {
    let kin = model.kinematics();
    let robot = model.robot();
    let mut written = Vec::new();
    if let Some(b) = &kin.base {
        let _ = writeln!(out, "\nbase (the pose of frame 0 in the world) =");
        out.push_str(&transform_text(robot, &kin.ctx, b, "  "));
        written.push(b.clone());
        let end = model.fk().clone();
        let _ = writeln!(out, "\nfk = {} =", if robot.frame("tool").is_some() { "base·T(0,tool)" } else { "base·T0n" });
        out.push_str(&transform_text(robot, &kin.ctx, &end, "  "));
        written.push(end);
    }
    for (f, nf) in robot.frames.iter().zip(kin.fixed.clone()) {
        let me = FrameRef::Named(f.name.clone());
        let _ =
            writeln!(out, "\n{} (frame {} fixed to {}) =", pair_name(&f.parent, &me), f.name, parent_text(&f.parent));
        out.push_str(&transform_text(robot, &kin.ctx, &nf.local, "  "));
        if f.parent != FrameRef::Link(0) {
            let _ = writeln!(out, "\n{} =", pair_name(&FrameRef::Link(0), &me));
            out.push_str(&transform_text(robot, &kin.ctx, &nf.t0, "  "));
        }
        written.push(nf.local);
        written.push(nf.t0);
    }
    for (p, pm) in robot.points.iter().zip(model.points()) {
        let local: Vec<String> = pm.local.iter().map(|e| poly_text(robot, &kin.ctx, e)).collect();
        let _ = writeln!(out, "\npoint {} = [{}] in frame {}", p.name, local.join(", "), p.frame.name());
        for (f, v) in &pm.in_frames {
            let _ = writeln!(out, "  in frame {}:", f.name());
            out.push_str(&vector_text(robot, &kin.ctx, v, "    "));
            written.push(Transform { r: std::array::from_fn(|_| std::array::from_fn(|_| Poly::zero())), p: v.clone() });
        }
    }
    written
}

fn parent_text(p: &FrameRef) -> String {
    match p {
        FrameRef::Link(0) => "the base".to_string(),
        FrameRef::Link(i) => format!("link {i}"),
        FrameRef::Named(n) => format!("frame {n}"),
    }
}
