//! The integration tests of `docam-scenes`, one binary: a module per concern.

mod cli;
mod files;
mod ground_truth;
mod hard;
mod rectify_cross_check;
mod render;
