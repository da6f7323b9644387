//! The sections that [`report`](super::report) assembles: the DH table and its definitions,
//! the elementary transform of the convention, and the inverse model with its equations.

use super::math::{LINE, angle, escape, identification, lines, math_name, pair, pair_label, width};
use super::words::Words;
use crate::model::Model;
use crate::robot::{Convention, Robot};
use crate::sym::{Ctx, Poly};
use std::fmt::Write as _;

/// The elementary matrix of the convention, as the seed's `dhmatrix`.
pub(super) fn elementary(c: Convention) -> &'static str {
    match c {
        Convention::Modified => {
            "\\[\nT_{i-1,i} = R_x(\\alpha_{i-1})\\,T_x(a_{i-1})\\,R_z(\\theta_i)\\,T_z(r_i) = \\begin{bmatrix}\n\
             \\cos\\theta_i & -\\sin\\theta_i & 0 & a_{i-1} \\\\\n\
             \\sin\\theta_i\\cos\\alpha_{i-1} & \\cos\\theta_i\\cos\\alpha_{i-1} & -\\sin\\alpha_{i-1} & -r_i\\sin\\alpha_{i-1} \\\\\n\
             \\sin\\theta_i\\sin\\alpha_{i-1} & \\cos\\theta_i\\sin\\alpha_{i-1} & \\cos\\alpha_{i-1} & r_i\\cos\\alpha_{i-1} \\\\\n\
             0 & 0 & 0 & 1\n\\end{bmatrix}\n\\]\n"
        }
        Convention::Standard => {
            "\\[\nA_i = R_z(\\theta_i)\\,T_z(d_i)\\,T_x(a_i)\\,R_x(\\alpha_i) = \\begin{bmatrix}\n\
             \\cos\\theta_i & -\\sin\\theta_i\\cos\\alpha_i & \\sin\\theta_i\\sin\\alpha_i & a_i\\cos\\theta_i \\\\\n\
             \\sin\\theta_i & \\cos\\theta_i\\cos\\alpha_i & -\\cos\\theta_i\\sin\\alpha_i & a_i\\sin\\theta_i \\\\\n\
             0 & \\sin\\alpha_i & \\cos\\alpha_i & d_i \\\\\n\
             0 & 0 & 0 & 1\n\\end{bmatrix}\n\\]\n"
        }
    }
}

fn definitions(c: Convention, w: &Words) -> String {
    let rows = match c {
        Convention::Modified => [
            "a_{i-1} = \\overrightarrow{O_{i-1}O_i} \\cdot \\vec{x}_{i-1}",
            "\\alpha_{i-1} = (\\vec{z}_{i-1}, \\vec{z}_i) \\text{ about } \\vec{x}_{i-1}",
            "r_i = \\overrightarrow{O_{i-1}O_i} \\cdot \\vec{z}_i",
            "\\theta_i = (\\vec{x}_{i-1}, \\vec{x}_i) \\text{ about } \\vec{z}_i",
        ],
        Convention::Standard => [
            "a_i = \\text{distance from } \\vec{z}_{i-1} \\text{ to } \\vec{z}_i \\text{ along } \\vec{x}_i",
            "\\alpha_i = (\\vec{z}_{i-1}, \\vec{z}_i) \\text{ about } \\vec{x}_i",
            "d_i = \\text{offset along } \\vec{z}_{i-1}",
            "\\theta_i = (\\vec{x}_{i-1}, \\vec{x}_i) \\text{ about } \\vec{z}_{i-1}",
        ],
    };
    let rows = if w.lang == "french" {
        rows.map(|r| {
            r.replace("\\text{ about }", "\\text{ autour de }").replace("\\text{ along }", "\\text{ le long de }")
        })
    } else {
        rows.map(str::to_string)
    };
    format!("{} {}, \\begin{{align*}}\n{}\n\\end{{align*}}\n", w.with, w.sigma_def, rows.join(" \\\\\n"))
}

/// Past this many joints, the DH table has one row a joint (the seed's layout, one column a
/// joint, would overflow the page), and the product is written with an ellipsis.
pub(super) const WIDE_TABLE: usize = 8;

pub(super) fn table(model: &Model, w: &Words) -> String {
    let robot = model.robot();
    let ctx = &model.kinematics().ctx;
    let (ha, hal, hd) = match robot.convention {
        Convention::Modified => ("a_{i-1}", "\\alpha_{i-1}", "r_i"),
        Convention::Standard => ("a_i", "\\alpha_i", "d_i"),
    };
    let n = robot.dof();
    let mut rows: Vec<Vec<String>> = vec![vec![], vec![], vec![], vec![], vec![]];
    for (j, row) in robot.joints.iter().zip(model.table()) {
        rows[0].push(j.kind.sigma().to_string());
        rows[1].push(lines(robot, ctx, &row.a, 0).join(" "));
        rows[2].push(angle(robot, &row.alpha));
        rows[3].push(lines(robot, ctx, &row.d, 0).join(" "));
        rows[4].push(angle(robot, &row.theta));
    }
    let mut heads = vec!["\\sigma_i", ha, hal, hd, "\\theta_i"];
    // The joint limits, two rows (or columns) when any joint has them.
    let limits = robot.joints.iter().any(|j| j.limits.is_some());
    if limits {
        heads.extend(["q_i^{\\min}", "q_i^{\\max}"]);
        for k in 0..2 {
            rows.push(
                robot
                    .joints
                    .iter()
                    .map(|j| match crate::emit::names::limits_text(j) {
                        Some((both, true)) => format!("{}^\\circ", both[k]),
                        Some((both, false)) => both[k].clone(),
                        None => "\\text{--}".into(),
                    })
                    .collect(),
            );
        }
    }
    // One column a joint when the page is wide enough for the widest cell of each (in characters
    // of the plain-text form, a vendor's joint names included), else one row a joint.
    let text_widths: Vec<usize> = robot
        .joints
        .iter()
        .zip(model.table())
        .map(|(_, row)| {
            [width(robot, ctx, &row.a), width(robot, ctx, &row.d)]
                .into_iter()
                .chain([&row.alpha, &row.theta].map(|x| crate::emit::names::angle_text(robot, x).chars().count()))
                .max()
                .unwrap_or(1)
        })
        .collect();
    // About 88 characters fit on the line; the head column and the separators take some.
    let seed_fits = text_widths.iter().map(|w| (*w).max(2) + 4).sum::<usize>() <= LINE + 16;
    let mut out;
    if n > WIDE_TABLE || !seed_fits {
        // A long chain: one row a joint, as the page is not wide enough for one column each.
        out = format!("\\begin{{center}}\n\\begin{{tabular}}{{c|{}}}\n$i$", "c".repeat(heads.len()));
        for h in &heads {
            let _ = write!(out, " & ${h}$");
        }
        out.push_str(" \\\\\n\\hline\n");
        for i in 0..n {
            let cells: Vec<String> = rows.iter().map(|r| format!("${}$", r[i])).collect();
            let _ = writeln!(out, "{} & {} \\\\", i + 1, cells.join(" & "));
        }
    } else {
        // The seed's layout: one column a joint.
        out = format!("\\begin{{center}}\n\\begin{{tabular}}{{c|{}}}\n$i$", "c".repeat(n));
        for i in 1..=n {
            let _ = write!(out, " & {i}");
        }
        out.push_str(" \\\\\n\\hline\n");
        for (head, row) in heads.iter().zip(rows) {
            let cells: Vec<String> = row.iter().map(|c| format!("${c}$")).collect();
            let _ = writeln!(out, "${head}$ & {} \\\\", cells.join(" & "));
        }
    }
    out.push_str("\\end{tabular}\n\\end{center}\n");
    out.push_str(&definitions(robot.convention, w));
    if limits {
        out.push_str(w.limits_def);
        out.push('\n');
    }
    out
}

/// An equation `lhs = rhs` of the inverse model as rows of an `align*`, long sides broken.
fn equation(robot: &Robot, ctx: &Ctx, label: &str, lhs: &Poly, rhs: &Poly) -> String {
    let (l, r) = (lines(robot, ctx, lhs, 12), lines(robot, ctx, rhs, 12));
    let mut rows = vec![format!("&{label}: & {}", l[0])];
    rows.extend(l[1..].iter().map(|x| format!("&& \\quad {x}")));
    let short = l.len() == 1 && r.len() == 1 && width(robot, ctx, lhs) + width(robot, ctx, rhs) < LINE - 8;
    if short {
        let last = rows.last_mut().expect("a row");
        let _ = write!(last, " = {}", r[0]);
    } else {
        rows.push(format!("&& = {}", r[0]));
        rows.extend(r[1..].iter().map(|x| format!("&& \\quad {x}")));
    }
    rows.join(" \\\\\n")
}

/// Where an equation comes from, in math: `(T_{13})_{24}`, `|O_0O_3|^2`.
fn source(src: &crate::ik::Source) -> String {
    match src {
        crate::ik::Source::Entry { j, k, row, col } => format!("(T_{{{j}{k}}})_{{{}{}}}", row + 1, col + 1),
        crate::ik::Source::Distance { j, k } => format!("|O_{{{j}}}O_{{{k}}}|^2"),
    }
}

/// The inverse model section: each step's equations, type, coefficients and root formula.
///
/// `t0`, the frame's pose in frame 0 when the target is given there, is identified with the
/// target first, as the seed does.
pub(super) fn inverse_model(
    robot: &Robot,
    ctx: &Ctx,
    ik: &crate::ik::Ik,
    t0: Option<&crate::kinematics::Transform>,
    w: &Words,
) -> String {
    use crate::ik::{JointValue, Method, Solve, Textbook};
    if let (Some(c), Method::Analytic(a), crate::ik::Task::PositionDirection(axis)) =
        (&ik.completion, &ik.method, ik.task)
    {
        let task = format!("\\texttt{{{}}}", escape(ik.task.name()));
        return (w.ik_completed)(&task, axis.name(), &math_name(&robot.joints[c.joint].name), a.max_solutions());
    }
    let mut out = match ik.task.known() {
        None => format!("\\section{{{}}}\n", w.ik),
        Some(known) => {
            const NAMES: [&str; 12] = [
                "r_{11}", "r_{12}", "r_{13}", "p_x", "r_{21}", "r_{22}", "r_{23}", "p_y", "r_{31}", "r_{32}", "r_{33}",
                "p_z",
            ];
            let entries: Vec<&str> = (0..12).filter(|&k| known[k]).map(|k| NAMES[k]).collect();
            (w.ik_task)(&format!("\\texttt{{{}}}", escape(ik.task.name())), &entries.join(", "))
        }
    };
    // The sub-millimetre lengths of a vendor file that keep a closed form away, and the
    // `--snap-length` that takes them as 0.
    let near_misses = || -> String {
        let mut text = String::new();
        for m in robot.urdf.iter().flat_map(|u| &u.near_misses) {
            let lengths: Vec<String> =
                m.lengths.iter().map(|(n, v)| format!("${} = {}$", math_name(n), super::written(*v))).collect();
            let [i, j, k] = m.axes;
            let _ = writeln!(
                text,
                "\n{}",
                (w.ik_near_miss)(&lengths.join(", "), m.lengths.len(), [i, j, k], &format!("{:e}", m.snap_length))
            );
        }
        text
    };
    let a = match &ik.method {
        Method::Numeric(why) if ik.elimination.is_some() => {
            let _ = writeln!(out, "{} ({}).\n\n{}", w.ik_elimination[0], escape(&(w.ik_why)(why)), w.ik_elimination[1]);
            out.push_str(&near_misses());
            return out;
        }
        Method::Numeric(why) => {
            let _ = writeln!(out, "{} {}.", w.ik_numeric, escape(&(w.ik_why)(why)));
            out.push_str(&near_misses());
            return out;
        }
        Method::Analytic(a) => a,
    };
    let _ = writeln!(
        out,
        "{} ${}${} ({} {} {}).\n",
        if ik.task.known().is_none() { w.ik_intro } else { w.ik_task_frame },
        pair_label(&ik.frame.name()),
        match (&robot.urdf, robot.frame_title(&ik.frame) != ik.frame.name()) {
            (Some(u), true) => format!(" (URDF: \\texttt{{{}}})", super::math::escape(&u.tip)),
            _ => String::new(),
        },
        w.ik_at_most,
        a.max_solutions(),
        w.ik_solutions
    );
    if let Some(shown) = t0.and_then(|t| identification(robot, ctx, &pair("0", &ik.frame.name()), t)) {
        let _ = writeln!(out, "{}\n{shown}", w.ik_identify);
    }
    if !a.free.is_empty() {
        let names: Vec<String> = a.free.iter().map(|&i| format!("${}$", math_name(&robot.joints[i].name))).collect();
        let text = match ik.task.known() {
            Some(_) => (w.ik_task_free_joints)(&names.join(", ")),
            None => (w.ik_free_joints)(&names.join(", "), a.chosen),
        };
        let _ = writeln!(out, "{text}\n");
    }
    for s in &a.steps {
        let u = format!("u_{{{}}}", s.unknown + 1);
        let _ = writeln!(out, "\\paragraph{{${u} = {}$}}", angle(robot, &s.form));
        out.push_str("\\begin{align*}\n");
        let rows: Vec<String> = s
            .solve
            .shown_equations()
            .into_iter()
            .map(|e| {
                let eq = &a.equations[e];
                equation(robot, ctx, &source(&eq.source), &eq.lhs, &eq.rhs)
            })
            .collect();
        out.push_str(&rows.join(" \\\\\n"));
        out.push_str("\n\\end{align*}\n");
        // The coefficients, one a row (long ones broken), then the root formula.
        let coefficients = |names: &[&str], polys: &[&Poly]| -> String {
            let rows: Vec<String> = names
                .iter()
                .zip(polys)
                .map(|(n, p)| {
                    let ls = lines(robot, ctx, p, 8);
                    let mut row = format!("{n} &= {}", ls[0]);
                    for l in &ls[1..] {
                        let _ = write!(row, " \\\\\n  &\\quad {l}");
                    }
                    row
                })
                .collect();
            format!("\\begin{{align*}}\n{}\n\\end{{align*}}\n", rows.join(" \\\\\n"))
        };
        match &s.solve {
            Solve::SinCos { x, y, w: rhs, .. } => {
                let _ = writeln!(out, "$X \\sin {u} + Y \\cos {u} = W$ {}", w.ik_with);
                out.push_str(&coefficients(&["X", "Y", "W"], &[x, y, rhs]));
                let _ = match s.solve.textbook() {
                    Some(Textbook::Cos { num, den }) => writeln!(
                        out,
                        "\\[ X = 0: \\quad \\cos {u} = \\frac{{W}}{{Y}}{}, \\qquad {u} = \\pm\\arccos \\frac{{W}}{{Y}} \\quad \\text{{({})}} \\]\n",
                        fraction(robot, ctx, &num, &den),
                        w.ik_two_roots
                    ),
                    Some(Textbook::Sin { num, den }) => writeln!(
                        out,
                        "\\[ Y = 0: \\quad \\sin {u} = \\frac{{W}}{{X}}{}, \\qquad {u} = \\arcsin \\frac{{W}}{{X}} \\ \\text{{or}}\\ \\pi - \\arcsin \\frac{{W}}{{X}} \\quad \\text{{({})}} \\]\n",
                        fraction(robot, ctx, &num, &den),
                        w.ik_two_roots
                    ),
                    _ => writeln!(
                        out,
                        "\\[ {u} = \\operatorname{{atan2}}\\big(W, \\pm\\sqrt{{X^2 + Y^2 - W^2}}\\big) - \\operatorname{{atan2}}(Y, X) \\quad \\text{{({})}} \\]\n",
                        w.ik_two_roots
                    ),
                };
            }
            Solve::SinCosSystem { eqs } => {
                let _ = writeln!(out, "$X_i \\sin {u} + Y_i \\cos {u} = W_i$ {}", w.ik_with);
                let (e1, e2) = (&eqs[0], &eqs[1]);
                out.push_str(&coefficients(
                    &["X_1", "Y_1", "W_1", "X_2", "Y_2", "W_2"],
                    &[&e1.x, &e1.y, &e1.w, &e2.x, &e2.y, &e2.w],
                ));
                let _ = match s.solve.textbook() {
                    // Constant X and Y: sin u and cos u solved out.
                    Some(Textbook::Atan2 { s, c }) => writeln!(
                        out,
                        "\\[ {u} = \\operatorname{{atan2}}(W_1 Y_2 - W_2 Y_1,\\ X_1 W_2 - X_2 W_1){} \\quad \\text{{({})}} \\]\n",
                        atan2(robot, ctx, &s, &c),
                        w.ik_one_root
                    ),
                    _ => writeln!(
                        out,
                        "\\[ {u} = \\operatorname{{atan2}}(W_1 Y_2 - W_2 Y_1,\\ X_1 W_2 - X_2 W_1) \\quad \\text{{({})}} \\]\n",
                        w.ik_one_root
                    ),
                };
                if eqs.len() > 2 {
                    let more: Vec<String> =
                        eqs[2..].iter().map(|e| format!("${}$", source(&a.equations[e.eq].source))).collect();
                    let _ = writeln!(out, "{}\n", (w.ik_more_equations)(more.len(), &u, &more.join(", ")));
                }
            }
            Solve::Linear { x, w: rhs, .. } => {
                let _ = writeln!(out, "$X {u} = W$ {}", w.ik_with);
                out.push_str(&coefficients(&["X", "W"], &[x, rhs]));
                let value = match s.solve.textbook() {
                    Some(Textbook::Value { num, den }) => fraction(robot, ctx, &num, &den),
                    None | Some(_) => String::new(),
                };
                let _ = writeln!(out, "\\[ {u} = W / X{value} \\quad \\text{{({})}} \\]\n", w.ik_one_root);
            }
            Solve::Quadratic { a: qa, b, c, .. } => {
                let _ = writeln!(out, "$A {u}^2 + B {u} + C = 0$ {}", w.ik_with);
                out.push_str(&coefficients(&["A", "B", "C"], &[qa, b, c]));
                let _ = writeln!(
                    out,
                    "\\[ {u} = \\frac{{-B \\pm \\sqrt{{B^2 - 4AC}}}}{{2A}} \\quad \\text{{({})}} \\]\n",
                    w.ik_two_roots
                );
            }
        }
    }
    let joints: Vec<String> = a
        .joints
        .iter()
        .zip(&robot.joints)
        .map(|(v, j)| match v {
            JointValue::Angle(x) => format!("${} = {}$", math_name(&j.name), angle(robot, x)),
            JointValue::Prismatic(mm) => format!("${} = u_{{{}}}$", math_name(&j.name), mm + 1),
            JointValue::Free => format!("${}$ {}", math_name(&j.name), w.ik_free),
            JointValue::Given => format!("${}$ {}", math_name(&j.name), w.ik_given),
        })
        .collect();
    if let Some(m) = &a.mirror {
        let prime = |(u, image): &(usize, crate::sym::Angle)| format!("u_{{{}}}' = {}", u + 1, angle(robot, image));
        let (root, rest) = m.images.split_first().expect("a mirror has its step's root");
        let rest: Vec<String> = rest.iter().map(prime).collect();
        let _ = writeln!(out, "{}\n", (w.ik_mirror)(&prime(root), &rest.join(",\\ ")));
    }
    let _ = writeln!(out, "\\paragraph{{{}}} {}.\n", w.ik_joints, joints.join(", "));
    out
}

/// The dynamic model's section: the recursion in words, then `M`, `c` and `g` written out when
/// they are short.
pub(super) fn dynamics(robot: &Robot, ctx: &Ctx, dm: &crate::dynamics::DynamicModel, w: &Words) -> String {
    let mut out =
        format!("\\section{{{}}}\n{}: {} {}.\n\n", w.dynamics, w.dynamics_intro, dm.steps.len(), w.dynamics_named);
    let Some(e) = &dm.expanded else {
        out.push_str(w.dynamics_too_long);
        out.push('\n');
        out.push_str(&forward(dm, w));
        out.push_str(&base_parameters(robot, ctx, dm, w));
        return out;
    };
    let _ = writeln!(out, "{}\n\\begin{{align*}}", w.dynamics_written);
    let n = e.gravity.len();
    let mut rows = Vec::new();
    let mut row = |label: String, p: &Poly| {
        let ls = lines(robot, ctx, p, 12);
        let mut r = format!("{label} &= {}", ls[0]);
        for l in &ls[1..] {
            let _ = write!(r, " \\\\\n  &\\quad {l}");
        }
        rows.push(r);
    };
    for i in 0..n {
        for j in i..n {
            row(format!("M_{{{}{}}}", i + 1, j + 1), &e.mass[i][j]);
        }
    }
    for (i, c) in e.coriolis.iter().enumerate() {
        row(format!("c_{{{}}}", i + 1), c);
    }
    for (i, g) in e.gravity.iter().enumerate() {
        row(format!("g_{{{}}}", i + 1), g);
    }
    out.push_str(&rows.join(" \\\\\n"));
    out.push_str("\n\\end{align*}\n");
    out.push_str(&forward(dm, w));
    out.push_str(&base_parameters(robot, ctx, dm, w));
    out
}

/// The forward dynamics: how they are solved, and the structure of `M` and `L` that the
/// factorization uses.
fn forward(dm: &crate::dynamics::DynamicModel, w: &Words) -> String {
    let n = dm.mass.len();
    let lower = dm.factor_structure();
    let matrix = |cell: &dyn Fn(usize, usize) -> &'static str| {
        let rows: Vec<String> = (0..n).map(|i| (0..n).map(|k| cell(i, k)).collect::<Vec<_>>().join(" & ")).collect();
        format!("\\begin{{pmatrix}} {} \\end{{pmatrix}}", rows.join(" \\\\ "))
    };
    let m = matrix(&|i, k| if dm.mass[i][k].is_zero() { "0" } else { "\\times" });
    let l = matrix(&|i, k| match k.cmp(&i) {
        std::cmp::Ordering::Less if lower[i][k] => "\\times",
        std::cmp::Ordering::Less => "0",
        std::cmp::Ordering::Equal => "1",
        std::cmp::Ordering::Greater => "",
    });
    let zeros = dm.factor_zeros();
    let skipped = if zeros == 0 {
        w.forward_none.to_string()
    } else {
        format!("{zeros} {} {} {}", w.forward_of, n * (n - 1) / 2, w.forward_skipped)
    };
    format!(
        "\\paragraph{{{}}} {}\n\\[ M: {m} \\qquad L: {l} \\]\n{skipped} {}\n\n",
        w.forward, w.forward_text, w.forward_derivatives
    )
}

/// The base inertial parameters: how many, and each that regroups others, in the lengths.
fn base_parameters(robot: &Robot, ctx: &Ctx, dm: &crate::dynamics::DynamicModel, w: &Words) -> String {
    use crate::dynamics::newton_euler::standard_name;
    let b = &dm.base;
    // `ZZ1R` as Khalil writes it, `ZZ_{1R}`; a standard name as the formulas write it.
    let label = |k: usize, regrouped: bool| {
        let name = standard_name(k);
        let split = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        let (stem, link) = name.split_at(split);
        let stem = if stem.len() > 1 { format!("\\mathit{{{stem}}}") } else { stem.to_string() };
        format!("{stem}_{{{link}{}}}", if regrouped { "R" } else { "" })
    };
    let mut out = format!(
        "\n\\paragraph{{{}}} {} {} {} {} {} {}\n",
        w.base_title,
        w.base_count[0],
        dm.standard_values.len(),
        w.base_count[1],
        b.columns.len(),
        w.base_count[2],
        w.base_how[usize::from(!b.by_rules)]
    );
    let rows: Vec<String> = b
        .columns
        .iter()
        .zip(&b.absorbed)
        .zip(&b.symbolic)
        .filter(|((_, a), _)| !a.is_empty())
        .filter_map(|((&k, _), p)| {
            let ls = lines(robot, ctx, p.as_ref()?, 12);
            let mut r = format!("{} &= {}", label(k, true), ls[0]);
            for l in &ls[1..] {
                let _ = write!(r, " \\\\\n  &\\quad {l}");
            }
            Some(r)
        })
        .collect();
    if !rows.is_empty() {
        let _ = writeln!(out, "\\begin{{align*}}\n{}\n\\end{{align*}}", rows.join(" \\\\\n"));
    }
    let plain: Vec<String> = b
        .columns
        .iter()
        .zip(&b.absorbed)
        .filter(|(_, a)| a.is_empty())
        .map(|(&k, _)| format!("${}$", label(k, false)))
        .collect();
    if !plain.is_empty() {
        let _ = writeln!(out, "{} {}.", w.base_plain, plain.join(", "));
    }
    out
}

/// A polynomial on one line of LaTeX.
fn inline(robot: &Robot, ctx: &Ctx, p: &Poly) -> String {
    lines(robot, ctx, p, 0).join(" ")
}

/// ` = num / den` in LaTeX (`num` alone when `den` is 1, else `\frac{num}{den}`), or nothing
/// when it would not fit on a line beside the formula (its coefficients are printed above it).
fn fraction(robot: &Robot, ctx: &Ctx, num: &Poly, den: &Poly) -> String {
    if width(robot, ctx, num).max(width(robot, ctx, den)) > LINE / 2 {
        return String::new();
    }
    if den.as_constant().is_some_and(|k| num_traits::One::is_one(&k)) {
        return format!(" = {}", inline(robot, ctx, num));
    }
    format!(" = \\frac{{{}}}{{{}}}", inline(robot, ctx, num), inline(robot, ctx, den))
}

/// ` = \operatorname{atan2}(s, c)` in LaTeX, or nothing when it would not fit on a line.
fn atan2(robot: &Robot, ctx: &Ctx, s: &Poly, c: &Poly) -> String {
    if width(robot, ctx, s) + width(robot, ctx, c) > LINE / 2 {
        return String::new();
    }
    format!(" = \\operatorname{{atan2}}\\big({},\\ {}\\big)", inline(robot, ctx, s), inline(robot, ctx, c))
}
