//! Reading a robot file (TOML) into a validated [`Robot`], with every error of the file at once.
//!
//! Two stages, one file each: [`decode`] reads each table of the TOML file into the model's
//! structures (reporting what is missing, mistyped or unknown), and [`validate`] checks what was
//! decoded (identifiers, joint names, the table's expressions, poses, frame parents). Both record
//! their located diagnostics in one [`Loader`], so that every error of a file is reported at once.

mod decode;
mod validate;

pub use validate::is_identifier;

use super::{Formula, FormulaKind, Robot};
use crate::diag::{self, Diagnostic, Diagnostics};
use crate::sym::num;
use std::ops::Range;
use toml::de::DeTable;

struct Loader<'s> {
    src: &'s str,
    /// What the checks lowered, kept for the robot ([`Robot::exact`]).
    exact: super::exact::Exact,
    errors: Vec<Diagnostic>,
    /// What is accepted but likely a mistake; kept in the robot ([`Robot::warnings`]).
    warnings: Vec<Diagnostic>,
    /// Whether angles rounded to the digits written are taken as exact ([`Loader::round_to_exact`]).
    round: bool,
}

impl Robot {
    /// Reads a robot file from its text; `path` names it in messages.
    ///
    /// What is accepted but likely a mistake (an angle in degrees, a parameter used nowhere) is
    /// kept in [`Robot::warnings`].
    ///
    /// # Errors
    /// Every error of the file, each located (file:line:col) with what was expected.
    pub fn from_toml(text: &str, path: &str) -> Result<Robot, Diagnostics> {
        Robot::load_toml(text, path, true)
    }

    /// [`Robot::from_toml`], with `round` false keeping every number as written (a URDF read
    /// with `snap` 0: its robot file's `1.5708` stays 1.5708).
    pub(crate) fn load_toml(text: &str, path: &str, round: bool) -> Result<Robot, Diagnostics> {
        let fail = |items: Vec<Diagnostic>| Diagnostics { path: path.to_string(), source: text.to_string(), items };
        if text.trim().is_empty() {
            return Err(fail(vec![Diagnostic::unlocated(
                "the robot file is empty: it needs at least `name`, `convention` and `[[joints]]`",
            )]));
        }
        let (table, syntax) = DeTable::parse_recoverable(text);
        if !syntax.is_empty() {
            let mut items: Vec<Diagnostic> = syntax
                .iter()
                .map(|e| {
                    let msg = format!("TOML syntax: {}", e.message().trim());
                    match e.span() {
                        Some(s) => Diagnostic::new(msg, s),
                        None => Diagnostic::unlocated(msg),
                    }
                })
                .collect();
            items.dedup();
            return Err(fail(items));
        }
        let mut loader =
            Loader { src: text, exact: super::exact::Exact::new(), errors: Vec::new(), warnings: Vec::new(), round };
        let robot = loader.robot(table.get_ref(), path);
        let mut errors = loader.errors;
        match robot {
            Some(mut robot) if errors.is_empty() => {
                let mut warnings = loader.warnings;
                warnings.extend(unused_parameters(&robot));
                warnings.sort_by_key(|d| d.span.as_ref().map_or(0, |s| s.start));
                warnings.dedup();
                robot.warnings = warnings;
                Ok(robot)
            }
            _ => {
                errors.sort_by_key(|d| d.span.as_ref().map_or(0, |s| s.start));
                errors.dedup();
                Err(fail(errors))
            }
        }
    }

    /// Reads a robot file from disk: a TOML robot file, or a URDF (`.urdf`, `.xml`) read with
    /// the default [`UrdfOptions`](crate::urdf::UrdfOptions).
    ///
    /// # Errors
    /// When the file cannot be read, is not UTF-8, or is not a valid robot file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Robot, crate::Error> {
        Robot::open(path, &crate::urdf::UrdfOptions::default())
    }

    /// Whether `path` names a URDF file (`.urdf`, `.xml`, `.xacro`) rather than a TOML robot
    /// file.
    pub fn is_urdf_path(path: impl AsRef<std::path::Path>) -> bool {
        let ext = path.as_ref().extension().map(|e| e.to_string_lossy().to_lowercase());
        matches!(ext.as_deref(), Some("urdf" | "xml" | "xacro"))
    }

    /// Reads a robot file from disk, a URDF with `urdf`'s chain, snapping and convention (a TOML
    /// robot file reads `snap` alone: 0 keeps its numbers as written).
    ///
    /// # Errors
    /// When the file cannot be read, is not UTF-8, or is not a valid robot file.
    pub fn open(path: impl AsRef<std::path::Path>, urdf: &crate::urdf::UrdfOptions) -> Result<Robot, crate::Error> {
        let path = path.as_ref();
        let shown = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| crate::Error::Io { path: shown.clone(), source })?;
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                let valid = String::from_utf8_lossy(&e.as_bytes()[..at]).into_owned();
                let (line, col) = diag::line_col(&valid, at);
                return Err(crate::Error::Input(Diagnostics {
                    path: shown,
                    source: valid,
                    items: vec![Diagnostic::unlocated(format!(
                        "the robot file is not UTF-8 text (invalid byte at line {line}, column {col})"
                    ))],
                }));
            }
        };
        Robot::from_text(&text, &shown, urdf).map_err(crate::Error::Input)
    }

    /// Reads a robot file from its text, as its path says: a URDF ([`Robot::is_urdf_path`]) with
    /// `urdf`'s options, else a TOML robot file (which reads `snap` alone: 0 keeps its numbers as
    /// written, `1.5708` not taken as π/2).
    ///
    /// # Errors
    /// Every error of the file, located.
    pub fn from_text(text: &str, path: &str, urdf: &crate::urdf::UrdfOptions) -> Result<Robot, Diagnostics> {
        if Robot::is_urdf_path(path) {
            Robot::from_urdf(text, path, urdf)
        } else {
            // `snap` 0 keeps a robot file's numbers as written, as a URDF's.
            Robot::load_toml(text, path, urdf.snap > 0.0)
        }
    }
}

/// A warning for each parameter that no expression of the robot uses.
fn unused_parameters(robot: &Robot) -> Vec<Diagnostic> {
    let mut used: Vec<&str> = Vec::new();
    robot.for_each_formula(&mut |f| used.extend(f.names().into_iter().map(|(n, _)| n)));
    robot
        .params
        .iter()
        .filter(|p| !used.contains(&p.name.as_str()))
        .map(|p| {
            let d = Diagnostic::new(format!("parameter `{}` is not used", p.name), p.span.clone());
            // `d4`, `a2`, `alpha3`, `theta1`: the name of a column, very likely left out of a joint.
            let column = ["alpha", "theta", "a", "d", "r"].into_iter().find(|c| {
                p.name.strip_prefix(c).is_some_and(|rest| !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit()))
            });
            match column {
                Some(c) => d.with_help(format!(
                    "a field left out of a joint is 0: did you forget `{c} = \"{}\"` in a joint? Else remove it",
                    p.name
                )),
                None => d.with_help("use it in an expression, or remove it"),
            }
        })
        .collect()
}

impl Loader<'_> {
    fn err(&mut self, message: impl Into<String>, span: Range<usize>) {
        self.errors.push(Diagnostic::new(message, span));
    }

    /// An angle written as a plain number that is a multiple of π/4, π/6 or π/12 rounded to the
    /// digits written, with 4 or more significant digits (`alpha = -1.5708`), becomes that
    /// exact multiple (as a URDF's `rpy`, [`crate::urdf::written_rounding`]); a warning lists it
    /// with its deviation. More digits keep a value of its own (`-1.570800000`).
    fn round_to_exact(&mut self, f: &mut Formula, what: &str) {
        if !self.round {
            return;
        }
        let (k, inner) = match &f.kind {
            FormulaKind::Num(k) => (k.clone(), f.span.clone()),
            FormulaKind::Neg(x) => match &x.kind {
                FormulaKind::Num(k) => (-k.clone(), x.span.clone()),
                _ => return,
            },
            _ => return,
        };
        let Some(text) = self.src.get(inner) else { return };
        let value = num::to_f64(&k);
        let Some((snapped, exact, _)) = crate::urdf::snap_written_angle(value, text, f64::MIN_POSITIVE) else {
            return;
        };
        if exact == "0" {
            return;
        }
        let twelfths = (snapped / std::f64::consts::PI * 12.0).round() as i64;
        let span = f.span.clone();
        let written = self.src.get(span.clone()).unwrap_or_default().to_string();
        f.kind = FormulaKind::Bin(
            super::formula::Op::Mul,
            Box::new(Formula::num(num::ratio(twelfths, 12), span.clone())),
            Box::new(Formula { kind: FormulaKind::Name("pi".into()), span: span.clone() }),
        );
        self.warnings.push(
            Diagnostic::new(
                format!(
                    "{what}: `{written}` is taken as {exact}, rounded to the digits written (deviation {:.1e})",
                    value - snapped
                ),
                span,
            )
            .with_help(format!("write \"{exact}\" to say so, or more digits for a value of its own")),
        );
    }

    /// A warning when the angle `f` is a whole number from 2 to 360 (in magnitude): radians
    /// that were very likely meant as degrees (`alpha = 90`).
    fn check_degrees(&mut self, f: &Formula, what: &str) {
        self.check_degrees_from(f, what, 2);
    }

    /// [`Loader::check_degrees`] for a joint's value (a limit, a configuration), which may be
    /// a few radians (`limits = [-3, 3]`, a wrist's ±172°): a whole number above one turn, 7 to
    /// 360 (`limits = [-170, 170]`).
    fn check_joint_degrees(&mut self, f: &Formula, what: &str) {
        self.check_degrees_from(f, what, 7);
    }

    fn check_degrees_from(&mut self, f: &Formula, what: &str, least: u32) {
        let k = match &f.kind {
            FormulaKind::Num(k) => k.clone(),
            FormulaKind::Neg(x) => match &x.kind {
                FormulaKind::Num(k) => -k.clone(),
                _ => return,
            },
            _ => return,
        };
        if !num::is_integer(&k) {
            return;
        }
        let whole = k.to_integer();
        let magnitude = whole.magnitude();
        if *magnitude < least.into() || *magnitude > 360u32.into() {
            return;
        }
        self.warnings.push(
            Diagnostic::new(format!("{what}: `{whole}` is read as {whole} radians"), f.span.clone())
                .with_help(format!("angles are in radians: did you mean \"{whole} deg\"?")),
        );
    }
}
