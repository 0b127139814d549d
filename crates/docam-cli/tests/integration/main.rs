//! The integration tests of `docam-cli`, one binary: a module per concern.

mod calibrate;
mod cli;
mod common;
mod enhance;
mod lens;
mod library;
mod limits;
mod ocr;
mod outputs;
mod scan;
