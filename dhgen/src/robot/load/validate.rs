//! Validation: checks of what was decoded (identifiers, joint names, the DH table's expressions,
//! poses, frame parents and cycles), each producing a located diagnostic.

use super::Loader;
use crate::diag::{self, Diagnostic};
use crate::robot::{FixedFrame, FrameRef, Joint, Param, Pose, Scope};
use crate::sym::Ctx;
use std::ops::Range;

/// Rust's keywords (strict, reserved and weak ones that cannot name a module or a field).
const KEYWORDS: &[&str] = &[
    "as",
    "async",
    "await",
    "break",
    "const",
    "continue",
    "crate",
    "dyn",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "Self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "gen",
    "macro",
    "override",
    "priv",
    "try",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "union",
    "macro_rules",
    "raw",
    "safe",
];

/// Whether `s` is a Rust identifier that is not a keyword.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && s != "_"
        && !KEYWORDS.contains(&s)
}

impl Loader<'_> {
    pub(super) fn check_names(&mut self, params: &[Param], joints: &[Joint]) {
        for (i, j) in joints.iter().enumerate() {
            if let Some(p) = params.iter().find(|p| p.name == j.name) {
                self.errors.push(
                    Diagnostic::new(
                        format!("parameter `{}` has the name of the variable of joint {}", p.name, i + 1),
                        p.span.clone(),
                    )
                    .with_help("rename the parameter, or give the joint another `name`"),
                );
            }
            if j.name == "pi" {
                self.err(format!("joint {}: `pi` is reserved for π", i + 1), j.span.clone());
            }
            if let Some(k) = joints[..i].iter().position(|o| o.name == j.name) {
                self.err(
                    format!("joint {}: the name `{}` is already used by joint {}", i + 1, j.name, k + 1),
                    j.span.clone(),
                );
            }
        }
    }

    /// Lowers every cell of the table, to report unknown names, non-linear angles, divisions
    /// by zero and values that overflow.
    pub(super) fn check_table(&mut self, params: &[Param], joints: &[Joint]) {
        let scope = Scope::new(params, joints);
        let defaults: Vec<f64> = params.iter().map(|p| p.default).collect();
        let mut ctx = Ctx::new();
        for (i, j) in joints.iter().enumerate() {
            let what = |k: &str| format!("joint {}: `{k}`", i + 1);
            for (field, f, angle) in
                [("a", &j.a, false), ("alpha", &j.alpha, true), ("d", &j.d, false), ("theta", &j.theta, true)]
            {
                let lowered = if angle { scope.angle(f).map(|_| ()) } else { scope.poly(f, &mut ctx).map(|_| ()) };
                let result = lowered.and_then(|()| scope.value(f, &defaults).map(|_| ()));
                if let Err(d) = result {
                    self.errors.push(d.context(&what(field)));
                } else if angle {
                    self.check_degrees(f, &what(field));
                }
            }
        }
    }

    /// Every inertial expression lowers and, at the default parameters, describes a body: a
    /// mass, motor inertia and friction that are not negative, and an inertia tensor that is
    /// positive semi-definite with principal moments that satisfy the triangle inequality.
    pub(super) fn check_inertia(&mut self, params: &[Param], joints: &[Joint]) {
        let scope = Scope::new(params, joints);
        let defaults: Vec<f64> = params.iter().map(|p| p.default).collect();
        let mut ctx = Ctx::new();
        for (i, j) in joints.iter().enumerate() {
            let Some(b) = &j.inertial else { continue };
            let ctx_name = format!("joint {}", i + 1);
            let mut value = |f: &crate::robot::Formula, what: &str, errors: &mut Vec<Diagnostic>| match scope
                .poly(f, &mut ctx)
                .and_then(|_| scope.value(f, &defaults))
            {
                Ok(x) => Some(x),
                Err(d) => {
                    errors.push(d.context(&format!("{ctx_name}: `{what}`")));
                    None
                }
            };
            let mut errors = Vec::new();
            let mass = value(&b.mass, "mass", &mut errors);
            for f in &b.com {
                value(f, "com", &mut errors);
            }
            let inertia: Vec<Option<f64>> = b.inertia.iter().map(|f| value(f, "inertia", &mut errors)).collect();
            let motor = b.motor_inertia.as_ref().map(|f| (f, value(f, "motor_inertia", &mut errors)));
            let friction = b.friction.as_ref().map(|fr| {
                [
                    (&fr.viscous, value(&fr.viscous, "friction.viscous", &mut errors), "viscous friction"),
                    (&fr.coulomb, value(&fr.coulomb, "friction.coulomb", &mut errors), "Coulomb friction"),
                ]
            });
            self.errors.extend(errors);
            let negative = |x: Option<f64>| x.is_some_and(|x| x < 0.0);
            if negative(mass) {
                self.err(
                    format!("{ctx_name}: the mass is negative ({})", mass.unwrap_or_default()),
                    b.mass.span.clone(),
                );
            }
            if let Some((f, x)) = motor
                && negative(x)
            {
                self.err(format!("{ctx_name}: the motor inertia is negative"), f.span.clone());
            }
            for (f, x, what) in friction.into_iter().flatten() {
                if negative(x) {
                    self.err(format!("{ctx_name}: the {what} is negative"), f.span.clone());
                }
            }
            let inertia: Option<Vec<f64>> = inertia.into_iter().collect();
            if let Some(i) = inertia {
                let span = b.inertia[0].span.start..b.inertia[5].span.end;
                if let Some(message) = inertia_problem([i[0], i[1], i[2], i[3], i[4], i[5]]) {
                    self.errors
                        .push(Diagnostic::new(format!("{ctx_name}: the inertia {message}"), span).with_help(
                            "[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]: the tensor's entries about the centre of mass",
                        ));
                }
            }
        }
    }

    /// The frames' parents exist and no frame is its own ancestor; every pose is checked.
    pub(super) fn check_frames(
        &mut self,
        frames: &[FixedFrame],
        parents: &[Range<usize>],
        params: &[Param],
        joints: &[Joint],
    ) {
        let scope = Scope::new(params, joints);
        let defaults: Vec<f64> = params.iter().map(|p| p.default).collect();
        for (f, pspan) in frames.iter().zip(parents) {
            if let FrameRef::Link(k) = &f.parent
                && *k > joints.len()
            {
                self.errors.push(
                    Diagnostic::new(format!("frame `{}`: its parent, link {k}, does not exist", f.name), pspan.clone())
                        .with_help(format!("links are 0 (base) to {}", joints.len())),
                );
            }
            if let FrameRef::Named(p) = &f.parent
                && !frames.iter().any(|o| &o.name == p)
            {
                let names: Vec<&str> = frames.iter().map(|o| o.name.as_str()).collect();
                let d = Diagnostic::new(format!("frame `{}`: its parent `{p}` is not a frame", f.name), pspan.clone());
                self.errors.push(match diag::suggest(p, names.iter().copied()) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => {
                        d.with_help(format!("a link index 0..{} or the name of another [[frames]] table", joints.len()))
                    }
                });
            }
            self.check_pose(&f.pose, &format!("frame `{}`", f.name), &scope, &defaults);
        }
        // Cycles: follow parents from each frame.
        for (i, f) in frames.iter().enumerate() {
            let mut seen = vec![i];
            let mut cur = &f.parent;
            while let FrameRef::Named(p) = cur {
                let Some(k) = frames.iter().position(|o| &o.name == p) else {
                    break;
                };
                if seen.contains(&k) {
                    if k == i {
                        let chain: Vec<&str> = seen.iter().map(|&s| frames[s].name.as_str()).collect();
                        self.errors.push(
                            Diagnostic::new(
                                format!("frame `{}` is its own ancestor: {} -> {}", f.name, chain.join(" -> "), f.name),
                                parents[i].clone(),
                            )
                            .with_help("every chain of parents must end at a link"),
                        );
                    }
                    break;
                }
                seen.push(k);
                cur = &frames[k].parent;
            }
        }
    }

    pub(super) fn check_pose(&mut self, pose: &Pose, what: &str, scope: &Scope<'_>, defaults: &[f64]) {
        let mut ctx = Ctx::new();
        match pose {
            Pose::Matrix(m) => {
                let mut values = [[0.0; 4]; 3];
                let mut ok = true;
                for (i, row) in m.iter().enumerate() {
                    for (j, f) in row.iter().enumerate() {
                        match scope.poly(f, &mut ctx).and_then(|_| scope.value(f, defaults)) {
                            Ok(x) => values[i][j] = x,
                            Err(d) => {
                                self.errors.push(d.context(what));
                                ok = false;
                            }
                        }
                    }
                }
                if ok {
                    let r = |i: usize, j: usize| values[i][j];
                    let mut worst: f64 = 0.0;
                    for a in 0..3 {
                        for b in 0..3 {
                            let dot: f64 = (0..3).map(|k| r(a, k) * r(b, k)).sum();
                            worst = worst.max((dot - if a == b { 1.0 } else { 0.0 }).abs());
                        }
                    }
                    let det = r(0, 0) * (r(1, 1) * r(2, 2) - r(1, 2) * r(2, 1))
                        - r(0, 1) * (r(1, 0) * r(2, 2) - r(1, 2) * r(2, 0))
                        + r(0, 2) * (r(1, 0) * r(2, 1) - r(1, 1) * r(2, 0));
                    let span = m[0][0].span.start..m[2][3].span.end;
                    if worst > 1e-9 {
                        self.errors.push(
                            Diagnostic::new(
                                format!("{what}: the rotation is not orthonormal (R·Rᵀ differs from I by {worst:.3e})"),
                                span,
                            )
                            .with_help("the first three columns must be orthonormal, within 1e-9"),
                        );
                    } else if det < 0.0 {
                        self.errors.push(
                            Diagnostic::new(
                                format!("{what}: the rotation is a reflection (determinant {det:.3})"),
                                span,
                            )
                            .with_help("a frame must be right-handed: z = x × y"),
                        );
                    }
                }
            }
            Pose::XyzRpy { xyz, rpy } => {
                for f in xyz.iter() {
                    if let Err(d) = scope.poly(f, &mut ctx).and_then(|_| scope.value(f, defaults)) {
                        self.errors.push(d.context(what));
                    }
                }
                for f in rpy.iter() {
                    match scope.angle(f).and_then(|_| scope.value(f, defaults)) {
                        Ok(_) => self.check_degrees(f, &format!("{what}: `rpy`")),
                        Err(d) => self.errors.push(d.context(what)),
                    }
                }
            }
        }
    }
}

/// Why `[ixx, iyy, izz, ixy, ixz, iyz]` is not the inertia tensor of a body, if it is not: its
/// eigenvalues (the principal moments) must be non-negative and each at most the sum of the
/// other two, within a relative 1e-9.
pub(crate) fn inertia_problem(i: [f64; 6]) -> Option<String> {
    let m = crate::robot::LinkInertia::tensor(i);
    let tol = 1e-9 * m.abs().max().max(f64::MIN_POSITIVE);
    let mut l: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    l.sort_by(f64::total_cmp);
    if l[0] < -tol {
        return Some(format!("is not positive semi-definite (a principal moment is {:.4e})", l[0]));
    }
    if l[0] + l[1] < l[2] - tol {
        return Some(format!(
            "breaks the triangle inequality: its principal moments {:.4e}, {:.4e}, {:.4e} (the largest exceeds the sum of the others)",
            l[0], l[1], l[2]
        ));
    }
    None
}

#[cfg(test)]
mod inertia_tests {
    use super::inertia_problem;

    #[test]
    fn bodies_and_not_bodies() {
        assert_eq!(inertia_problem([0.13, 0.524, 0.539, 0.0, 0.0, 0.0]), None);
        assert_eq!(inertia_problem([0.0; 6]), None, "a point mass");
        assert_eq!(inertia_problem([1.0, 1.0, 0.0, 0.0, 0.0, 0.0]), None, "a thin disc about its axis: 1 + 0 >= 1");
        assert!(inertia_problem([1.0, 1.0, 3.0, 0.0, 0.0, 0.0]).unwrap().contains("triangle"));
        assert!(inertia_problem([1.0, 1.0, 1.0, 2.0, 0.0, 0.0]).unwrap().contains("semi-definite"));
        assert!(inertia_problem([-1.0, 1.0, 1.0, 0.0, 0.0, 0.0]).unwrap().contains("semi-definite"));
    }
}
