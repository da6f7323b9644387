//! Generating modules from `build.rs`, in the shape of `prost-build`.
//!
//! ```no_run
//! // build.rs of a user crate, with dhgen as a build-dependency, in `fn main`:
//! dhgen::Builder::new().robot("robots/rh5ah55.toml").compile().unwrap();
//! ```
//! ```ignore
//! // src/main.rs
//! mod rh5ah55 {
//!     include!(concat!(env!("OUT_DIR"), "/rh5ah55.rs"));
//! }
//! ```

use crate::emit::rust::{RustOptions, Scalar, Trig};
use crate::output::OutputFile;
use crate::{Error, Kinematics, Robot};
use std::path::{Path, PathBuf};

/// Settings for generating robot modules, then [`Builder::generate`] (pure) or
/// [`Builder::compile`] (writes the files).
#[derive(Clone, Debug, Default)]
pub struct Builder {
    robots: Vec<PathBuf>,
    out_dir: Option<PathBuf>,
    options: RustOptions,
}

impl Builder {
    /// A builder with the default options: `f64`, symbolic `Params`, `std`, every function.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a robot file (relative paths are relative to the current directory, which Cargo
    /// sets to the crate's root for build scripts).
    pub fn robot(&mut self, path: impl AsRef<Path>) -> &mut Self {
        self.robots.push(path.as_ref().to_path_buf());
        self
    }

    /// Where [`Builder::compile`] writes (default: `$OUT_DIR`).
    pub fn out_dir(&mut self, dir: impl AsRef<Path>) -> &mut Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// `f32` instead of `f64`.
    pub fn f32(&mut self, yes: bool) -> &mut Self {
        self.options.scalar = if yes { Scalar::F32 } else { Scalar::F64 };
        self
    }

    /// Fold the parameters to the robot file's values: functions take only `q`.
    pub fn fold_params(&mut self, yes: bool) -> &mut Self {
        self.options.fold_params = yes;
        self
    }

    /// `no_std` output: trigonometry through the `libm` crate (add it to your dependencies).
    pub fn no_std(&mut self, yes: bool) -> &mut Self {
        self.options.no_std = yes;
        self
    }

    /// How the generated functions compute sines and cosines: [`Trig::Inline`], the module's
    /// own vectorizable `sin_cos` (the default, for `f64`), or [`Trig::Library`], one call of
    /// the standard library (or `libm`) an angle.
    pub fn trig(&mut self, trig: Trig) -> &mut Self {
        self.options.trig = trig;
        self
    }

    /// Also emit `fk_matrix`, returning a `nalgebra::Matrix4` (add nalgebra to your
    /// dependencies).
    pub fn nalgebra(&mut self, yes: bool) -> &mut Self {
        self.options.nalgebra = yes;
        self
    }

    /// Emit `fk_all` (default: yes).
    pub fn fk_all(&mut self, yes: bool) -> &mut Self {
        self.options.fk_all = yes;
        self
    }

    /// Emit the functions of fixed frames and points (default: yes).
    pub fn frames(&mut self, yes: bool) -> &mut Self {
        self.options.frames = yes;
        self
    }

    /// Emit `jacobian` and `jacobian_end` (default: yes).
    pub fn jacobian(&mut self, yes: bool) -> &mut Self {
        self.options.jacobian = yes;
        self
    }

    /// Emit `ik` and `ik_numeric` (default: yes): closed-form inverse kinematics where dhgen
    /// derives one, numeric otherwise. They need `jacobian_end`, which is emitted with them.
    pub fn ik(&mut self, yes: bool) -> &mut Self {
        self.options.ik = yes;
        self
    }

    /// Replaces every option at once.
    pub fn options(&mut self, options: RustOptions) -> &mut Self {
        self.options = options;
        self
    }

    /// The options in force.
    pub fn current_options(&self) -> &RustOptions {
        &self.options
    }

    /// Reads every robot file and returns the modules it would write, `<dir>/<name>.rs`, where
    /// `<dir>` is the output directory (or `.` when none is set). Writes nothing.
    ///
    /// # Errors
    /// The first robot file that cannot be read or is invalid (with every error of that file),
    /// or two robots with the same name.
    pub fn generate(&self) -> Result<Vec<OutputFile>, Error> {
        let dir = self.out_dir.clone().unwrap_or_else(|| PathBuf::from("."));
        let mut out: Vec<OutputFile> = Vec::new();
        let mut names: Vec<(String, &Path)> = Vec::new();
        for path in &self.robots {
            let robot = Robot::from_file(path)?;
            if let Some((_, other)) = names.iter().find(|(n, _)| *n == robot.name) {
                return Err(Error::Io {
                    path: path.display().to_string(),
                    source: std::io::Error::other(format!(
                        "the robot `{}` is also defined by {}: the modules would overwrite each other",
                        robot.name,
                        other.display()
                    )),
                });
            }
            names.push((robot.name.clone(), path));
            let kin = Kinematics::derive(&robot)?;
            out.push(OutputFile {
                path: dir.join(format!("{}.rs", robot.name)),
                contents: crate::emit::rust::module_with(&kin, &self.options),
            });
        }
        Ok(out)
    }

    /// Generates every module and writes those that changed into the output directory
    /// (default: `$OUT_DIR`), printing `cargo:rerun-if-changed` for each robot file.
    ///
    /// # Errors
    /// As [`Builder::generate`], when no output directory is set and `OUT_DIR` is not, or when a
    /// file cannot be written.
    pub fn compile(&self) -> Result<(), Error> {
        let dir = match (&self.out_dir, std::env::var_os("OUT_DIR")) {
            (Some(d), _) => d.clone(),
            (None, Some(d)) => PathBuf::from(d),
            (None, None) => {
                return Err(Error::Io {
                    path: "OUT_DIR".into(),
                    source: std::io::Error::other("not set: call out_dir(), or run from a build script"),
                });
            }
        };
        for path in &self.robots {
            println!("cargo:rerun-if-changed={}", path.display());
        }
        let mut with_dir = self.clone();
        with_dir.out_dir = Some(dir);
        for file in with_dir.generate()? {
            file.write_if_changed()?;
        }
        Ok(())
    }
}
