//! The LaTeX derivation report: the seed's document, regenerated for any robot file.
//!
//! A template lays out the document ([`TEMPLATE`], with `{{ name }}` slots that [`fill`]
//! replaces, once each: no template engine, whose own syntax, `{#` or `{%`, LaTeX would trip
//! on); every formula is rendered here, in Rust. User text (titles, names) is escaped. Long entries are broken over lines at their `+` and `-` signs, and a
//! matrix too wide for the page is listed entry by entry.
//!
//! The stages, one file each: `words` holds the prose of each language, `math` renders
//! expressions, transforms and identities into LaTeX mathematics (breaking long lines),
//! `sections` builds the sections that [`report`] assembles, and `picture` draws the arm.

mod math;
mod picture;
mod sections;
mod words;

pub use math::escape;

use crate::model::Model;
use crate::robot::{Convention, FrameRef, JointKind};
use crate::sym::{Family, Poly, Var};
use math::{LINE, angle, identity, legend, lines, math_name, numeric, pair, pair_label, transform, var, vector, width};
use picture::{picture, picture_configuration};
use sections::{WIDE_TABLE, dynamics, elementary, inverse_model, table};
use std::fmt::Write as _;
use words::{EN, FR};

/// The document's structure. Only `{{ name }}` slots ([`fill`]): every value is LaTeX already.
pub const TEMPLATE: &str = include_str!("report.tex");

/// `template` with each slot `{{ name }}` replaced by its value, in one pass (a value is never
/// read as a template).
///
/// # Panics
/// When a slot has no value, or a value no slot: the template and the report are written
/// together, so either is a bug (the tests fill [`TEMPLATE`]).
pub fn fill(template: &str, values: &[(&str, String)]) -> String {
    let mut out = String::with_capacity(template.len() + values.iter().map(|(_, v)| v.len()).sum::<usize>());
    let mut used = vec![false; values.len()];
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        let end = rest[start..].find("}}").map(|e| start + e).expect("a slot is closed by }}");
        let name = rest[start + 2..end].trim();
        let k = values.iter().position(|(n, _)| *n == name).unwrap_or_else(|| panic!("no value for {{{{ {name} }}}}"));
        used[k] = true;
        out.push_str(&rest[..start]);
        out.push_str(&values[k].1);
        rest = &rest[end + 2..];
    }
    out.push_str(rest);
    if let Some(k) = used.iter().position(|u| !u) {
        panic!("no slot for `{}`", values[k].0);
    }
    out
}

/// The language of the report's prose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Lang {
    /// English (the default).
    #[default]
    En,
    /// French, with the seed's vocabulary (MGD, MGI, matrice de passage).
    Fr,
}

/// The whole report, as LaTeX source.
pub fn report(model: &Model, lang: Lang) -> String {
    let w = if lang == Lang::Fr { &FR } else { &EN };
    let kin = model.kinematics();
    let robot = model.robot();
    let n = robot.dof();
    let mut ctx: Vec<(&str, String)> = Vec::new();
    ctx.push(("babel", w.lang.into()));
    ctx.push(("title", escape(&robot.title)));
    ctx.push(("source", escape(&format!("{} {}", w.generated_by, file_name(&robot.path)))));
    // 1. The robot.
    let types: Vec<&str> =
        robot.joints.iter().map(|j| if j.kind == JointKind::Revolute { w.revolute } else { w.prismatic }).collect();
    let mut intro = format!(
        "\\section{{{}}}\n{} ({} {}: {}), {}.\n\n",
        w.robot,
        escape(&robot.title),
        n,
        w.joints,
        types.join(", "),
        if robot.convention == Convention::Modified { w.convention_modified } else { w.convention_standard }
    );
    if let Some(u) = &robot.urdf {
        let _ = writeln!(
            intro,
            "{} \\texttt{{{}}}: {} $\\to$ {} ({} {}); {}\n",
            w.from_urdf,
            escape(&file_name(&u.path)),
            escape(&u.base),
            escape(&u.tip),
            u.joints.len(),
            w.joints,
            w.urdf_table
        );
        if !u.snaps.is_empty() {
            // A table of any length and any name: a `longtable` (broken over pages), in smaller
            // type, its element column wrapped, each value in its shortest form (a vendor's
            // `1.09937075168372E-32` written out in full is 47 digits wide).
            let [a, b, c, d] = w.snap_header;
            let _ = writeln!(
                intro,
                "{}:\n{{\\small\n\\begin{{longtable}}{{p{{0.42\\linewidth}}p{{0.22\\linewidth}}ll}}\n{a} & {b} & {c} & {d} \\\\\n\\hline\n\\endhead",
                w.taken_as_exact
            );
            for s in &u.snaps {
                let _ = writeln!(
                    intro,
                    "{} & {} & \\texttt{{{}}} & {:.1e} \\\\",
                    code_spans(&s.element),
                    written(s.value),
                    escape(&s.exact),
                    s.deviation
                );
            }
            intro.push_str("\\end{longtable}\n}\n\n");
        }
    }
    if robot.params.is_empty() {
        let _ = writeln!(intro, "{}\n", w.no_parameters);
    } else {
        let _ = writeln!(
            intro,
            "{}:\n\\begin{{center}}\n\\begin{{tabular}}{{cc}}\n{} & {} \\\\\n\\hline",
            w.parameters, w.parameter, w.default_value
        );
        for p in &robot.params {
            let _ = writeln!(intro, "${}$ & {} \\\\", math_name(&p.name), super::text::format_number(p.default));
        }
        intro.push_str("\\end{tabular}\n\\end{center}\n");
    }
    ctx.push(("intro", intro));
    // 2. The DH table.
    ctx.push(("table", format!("\\section{{{}}}\n{}", w.dh_table, table(model, w))));
    // 3. Elementary transforms.
    let mut links = format!(
        "\\section{{{}}}\n{}\n{}{}:\n",
        w.elementary,
        w.elementary_intro,
        elementary(robot.convention),
        w.transforms
    );
    for (i, t) in kin.links.iter().enumerate() {
        links.push_str(&transform(robot, &kin.ctx, &pair(&i.to_string(), &(i + 1).to_string()), t));
    }
    ctx.push(("links", links));
    // 4. The product.
    let end = pair("0", &n.to_string());
    let factors: Vec<String> = if n > WIDE_TABLE {
        let f = |i: usize| pair(&i.to_string(), &(i + 1).to_string());
        vec![f(0), f(1), "\\cdots".to_string(), f(n - 1)]
    } else {
        (0..n).map(|i| pair(&i.to_string(), &(i + 1).to_string())).collect()
    };
    let mut product = format!("\\section{{{} ${end} = {}$}}\n", w.product, factors.join("\\,"));
    match model.raw_product() {
        Some(raw) => {
            let _ = writeln!(product, "{}", w.as_multiplied);
            product.push_str(&transform(robot, &kin.ctx, &end, raw));
        }
        None => {
            let _ = writeln!(product, "{}\n", w.too_long.replace("{}", &crate::kinematics::NAME_TERMS.to_string()));
        }
    }
    let ids: Vec<String> = model.fk_identities().iter().map(|i| format!("\\[{}\\]", identity(robot, i))).collect();
    if ids.is_empty() {
        let _ = writeln!(product, "{}\n", w.no_identity);
    } else {
        let _ = writeln!(product, "{}\n{}", w.identities, ids.join("\n"));
    }
    let _ = writeln!(product, "\\subsection*{{{}}}", w.simplified);
    for f in kin.named_frames() {
        let (first, last) = (var(robot, Var::Of(Family::ENTRY, f, 0)), var(robot, Var::Of(Family::ENTRY, f, 11)));
        let frame = pair("0", &f.to_string());
        let _ = writeln!(product, "{} ${frame}$ {} ${first}, \\ldots, {last}$.\n", w.entries_of, w.named);
        product.push_str(&transform(robot, &kin.ctx, &frame, &kin.frames[f - 1]));
    }
    product.push_str(&transform(robot, &kin.ctx, &end, kin.end()));
    product.push_str(&legend(robot, &kin.ctx, &[kin.end()], w.legend_where));
    ctx.push(("product", product));
    // 5. Configurations.
    let mut configs = String::new();
    let params = robot.defaults();
    if !robot.configurations.is_empty() {
        let _ = writeln!(configs, "\\section{{{}}}\n{}\n", w.fk, w.fk_intro);
        for c in model.configurations() {
            let values: Vec<String> =
                c.angles.iter().map(|a| a.as_ref().map(|a| angle(robot, a)).unwrap_or_default()).collect();
            let _ = writeln!(
                configs,
                "\\subsection*{{{} \\texttt{{{}}}: $q = ({})$}}",
                w.configuration,
                escape(&c.name),
                values.join(",\\ ")
            );
            match &c.end {
                Some(t) => configs.push_str(&transform(robot, &kin.ctx, &end, t)),
                // A long chain's entries can be too long to expand at a configuration.
                None => {
                    let _ = writeln!(configs, "{}\n", w.symbolic_too_long);
                }
            }
            if let Some(m) = kin.eval_frame(n, &c.q, &params) {
                let _ = writeln!(configs, "{}:", w.numerically);
                configs.push_str(&numeric(&m));
            }
        }
    }
    ctx.push(("configurations", configs));
    // 6. Fixed frames and points.
    let mut frames = String::new();
    if !robot.frames.is_empty() || !robot.points.is_empty() {
        let _ = writeln!(frames, "\\section{{{}}}", w.frames);
        for f in &robot.frames {
            let nf = kin.fixed.iter().find(|x| x.name == f.name).expect("derived");
            let _ = writeln!(
                frames,
                "\\noindent ${}$ ({} {}):",
                pair_label(&f.name),
                w.frame_fixed,
                escape(&f.parent.name())
            );
            frames.push_str(&transform(robot, &kin.ctx, &pair(&f.parent.name(), &f.name), &nf.local));
            if f.parent != FrameRef::Link(0) {
                frames.push_str(&transform(robot, &kin.ctx, &pair("0", &f.name), &nf.t0));
            }
        }
        for p in model.points() {
            for (f, v) in &p.in_frames {
                let label = format!("\\texttt{{{}}} {} ${}$", escape(&p.name), w.point_in, pair_label(&f.name()));
                frames.push_str(&vector(robot, &kin.ctx, &label, v));
            }
        }
        for c in model.configurations() {
            let env = crate::sym::values(&c.q, &params);
            let mut cells = Vec::new();
            for p in model.points() {
                for (f, v) in &p.in_frames {
                    let nums: Vec<String> =
                        v.iter().map(|e| super::text::format_number(kin.ctx.eval(e, &env))).collect();
                    cells.push(format!(
                        "\\texttt{{{}}} {} ${}$: $({})$",
                        escape(&p.name),
                        w.point_in,
                        pair_label(&f.name()),
                        // A line may break between the coordinates.
                        nums.join(",\\allowbreak\\ ")
                    ));
                }
            }
            if !cells.is_empty() {
                let _ = writeln!(
                    frames,
                    "\\paragraph{{{} \\texttt{{{}}}}} {}.\n",
                    w.configuration,
                    escape(&c.name),
                    cells.join("; ")
                );
            }
        }
    }
    ctx.push(("frames", frames));
    // 7. The Jacobian.
    let cols = model.jacobian();
    let end_name = robot.end_frame().name();
    let mut jac =
        format!("\\section{{{}}}\n{} ${}$ {}.\n", w.jacobian, w.jacobian_intro, pair_label(&end_name), w.jacobian_in);
    let col_widths: Vec<usize> =
        cols.iter().map(|c| c.iter().map(|e| width(robot, &kin.ctx, e)).max().unwrap_or(1)).collect();
    let fits = col_widths.iter().sum::<usize>() + 3 * cols.len() <= LINE + 8;
    if fits {
        jac.push_str("\\[\nJ = \\begin{bmatrix}\n");
        for r in 0..6 {
            let cells: Vec<String> = cols.iter().map(|c| lines(robot, &kin.ctx, &c[r], 0).join(" ")).collect();
            let _ = writeln!(jac, "{} \\\\", cells.join(" & "));
        }
        jac.push_str("\\end{bmatrix}\n\\]\n");
    }
    for (i, c) in cols.iter().enumerate().filter(|_| !fits) {
        let rows: [Poly; 3] = [c[0].clone(), c[1].clone(), c[2].clone()];
        let ang: [Poly; 3] = [c[3].clone(), c[4].clone(), c[5].clone()];
        jac.push_str(&vector(robot, &kin.ctx, &format!("$v_{{{}}}$", i + 1), &rows));
        jac.push_str(&vector(robot, &kin.ctx, &format!("$\\omega_{{{}}}$", i + 1), &ang));
    }
    ctx.push(("jacobian", jac));
    // 8. The inverse model.
    // The frame's pose in frame 0, to identify with the target, when the target is given there.
    let ik = model.ik();
    let t0 = if ik.world && robot.base.is_some() { None } else { kin.t0(&ik.frame) };
    let mut inverse = inverse_model(robot, &kin.ctx, ik, t0.as_ref(), w);
    for task in model.task_iks() {
        inverse.push_str(&inverse_model(robot, &kin.ctx, task, None, w));
    }
    if model.tasks().contains(&crate::ik::Task::PositionYaw) {
        let rows: Vec<String> = model.yaw_home().iter().map(|r| r.map(written).join(" & ")).collect();
        inverse.push_str(&(w.ik_yaw)(&format!("\\begin{{pmatrix}} {} \\end{{pmatrix}}", rows.join(" \\\\ "))));
    }
    ctx.push(("ik", inverse));
    // 9. The dynamic model.
    ctx.push(("dynamics", model.dynamics().map_or_else(String::new, |dm| dynamics(robot, &kin.ctx, dm, w))));
    // 10. The picture.
    let (config_name, q) = picture_configuration(kin);
    ctx.push(("picture", format!("\\section{{{}}}\n{}", w.picture, picture(kin, &q, w, &config_name))));
    fill(TEMPLATE, &ctx)
}

/// `s` escaped, with its `` `name` `` spans set in `\texttt`.
fn code_spans(s: &str) -> String {
    s.split('`')
        .enumerate()
        .map(|(i, part)| if i % 2 == 1 { format!("\\texttt{{{}}}", escape(part)) } else { escape(part) })
        .collect()
}

/// A value as the shortest decimal that reads back as it, in scientific notation when that is
/// shorter by far (`-4.9303806576313e-32`, not 47 digits).
fn written(value: f64) -> String {
    let plain = value.to_string();
    if plain.len() > 20 { format!("{value:e}") } else { plain }
}

fn file_name(path: &str) -> String {
    std::path::Path::new(path).file_name().map_or_else(|| path.to_string(), |f| f.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    use super::fill;

    #[test]
    fn fill_replaces_each_slot_once_and_reads_no_value_as_a_template() {
        let out = fill("a {{ x }} b {{y}} c", &[("x", "{{ y }}".into()), ("y", "$\\{#\\}$".into())]);
        assert_eq!(out, "a {{ y }} b $\\{#\\}$ c");
    }

    #[test]
    #[should_panic(expected = "no value for {{ z }}")]
    fn a_slot_without_a_value_is_a_bug() {
        fill("{{ z }}", &[]);
    }

    #[test]
    #[should_panic(expected = "no slot for `x`")]
    fn a_value_without_a_slot_is_a_bug() {
        fill("text", &[("x", String::new())]);
    }
}
