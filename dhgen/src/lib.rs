pub mod sym;
