//! Files that dhgen writes, written only when their contents change.

use crate::Error;
use crate::model::Model;
use std::path::{Path, PathBuf};

/// A file to write, with its whole contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutputFile {
    /// Where it goes.
    pub path: PathBuf,
    /// What it holds.
    pub contents: String,
}

impl OutputFile {
    /// The generated module of a robot, `DIR/<name>.rs`.
    pub fn module(model: &Model, dir: &Path) -> OutputFile {
        OutputFile { path: dir.join(format!("{}.rs", model.robot().name)), contents: crate::emit::rust::module(model) }
    }

    /// The index (`lib.rs`) of a crate of generated modules.
    pub fn index(models: &[&Model], path: &Path) -> OutputFile {
        OutputFile { path: path.to_path_buf(), contents: crate::emit::rust::index(models) }
    }

    /// The LaTeX report of a robot, `DIR/<name>.tex` (in English).
    pub fn report(model: &Model, dir: &Path) -> OutputFile {
        let contents = crate::emit::latex::report(model, crate::emit::latex::Lang::En);
        OutputFile { path: dir.join(format!("{}.tex", model.robot().name)), contents }
    }

    /// Whether the file on disk already holds exactly these contents.
    pub fn is_fresh(&self) -> bool {
        std::fs::read(&self.path).is_ok_and(|old| old == self.contents.as_bytes())
    }

    /// Writes the file unless it is fresh; returns whether it wrote. Creates the parent
    /// directories.
    ///
    /// # Errors
    /// When the directory cannot be created or the file cannot be written.
    pub fn write_if_changed(&self) -> Result<bool, Error> {
        if self.is_fresh() {
            return Ok(false);
        }
        let io = |source| Error::Io { path: self.path.display().to_string(), source };
        if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        std::fs::write(&self.path, &self.contents).map_err(io)?;
        Ok(true)
    }
}
