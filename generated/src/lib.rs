//! The modules that `dhgen generate` writes for every robot of `robots/`, committed and compiled
//! here so that tests and benchmarks use exactly what users get.
//!
//! Regenerate with
//! `cargo run -- generate robots/*.toml --out generated/src --index generated/src/index.rs --reports generated`.
//! The files are formatted by dhgen (prettyplease), so rustfmt leaves them alone.

#[rustfmt::skip]
mod index;

pub use index::*;
