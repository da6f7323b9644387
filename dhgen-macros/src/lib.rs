//! The `dh_robot!` procedural macro of dhgen.
//!
//! This crate is a placeholder until the macro lands: the macro will call the same
//! library functions as the `dhgen` CLI and the `build.rs` builder.
