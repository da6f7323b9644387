//! Emitters: what dhgen writes from a derived model. They know nothing of parsing.

pub mod latex;
pub mod names;
pub mod rust;
pub mod stats;
pub mod text;
