//! The integration tests of `docam`, one binary: a module per concern.

mod calib;
mod camera;
mod camera_file;
mod chessboard;
mod common;
mod detect;
mod detect_regression;
mod enhance;
mod estimate;
mod fuzz_regressions;
mod io;
mod limits;
mod ocr;
mod orient;
mod real_photos;
mod rectify;
mod scan;
mod scan_lens;
mod warp;
mod warp_lens;
