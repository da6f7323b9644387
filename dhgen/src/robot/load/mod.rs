//! Reading a robot file (TOML) into a validated [`Robot`], with every error of the file at once.
//!
//! Two stages, one file each: [`decode`] reads each table of the TOML file into the model's
//! structures (reporting what is missing, mistyped or unknown), and [`validate`] checks what was
//! decoded (identifiers, joint names, the table's expressions, poses, frame parents). Both record
//! their located diagnostics in one [`Loader`], so that every error of a file is reported at once.

mod decode;
mod validate;

pub use validate::is_identifier;

use super::Robot;
use crate::diag::{self, Diagnostic, Diagnostics};
use std::ops::Range;
use toml::de::DeTable;

struct Loader<'s> {
    src: &'s str,
    errors: Vec<Diagnostic>,
}

impl Robot {
    /// Reads a robot file from its text; `path` names it in messages.
    ///
    /// # Errors
    /// Every error of the file, each located (file:line:col) with what was expected.
    pub fn from_toml(text: &str, path: &str) -> Result<Robot, Diagnostics> {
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
        let mut loader = Loader { src: text, errors: Vec::new() };
        let robot = loader.robot(table.get_ref(), path);
        let mut errors = loader.errors;
        match robot {
            Some(robot) if errors.is_empty() => Ok(robot),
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
    /// robot file ignores them).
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
        if Robot::is_urdf_path(path) {
            return Robot::from_urdf(&text, &shown, urdf).map_err(crate::Error::Input);
        }
        Robot::from_toml(&text, &shown).map_err(crate::Error::Input)
    }
}

impl Loader<'_> {
    fn err(&mut self, message: impl Into<String>, span: Range<usize>) {
        self.errors.push(Diagnostic::new(message, span));
    }
}
