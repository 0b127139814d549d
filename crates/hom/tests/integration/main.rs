//! The integration tests of `hom`, one binary: a module per concern.

#[macro_use]
mod common;
mod geometry;
mod operators;
mod table1;
