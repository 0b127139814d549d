//! docam: the pinhole camera model, homography estimation and camera document scanning, built on
//! the operator algebra of [`hom`] (Juarez-Salazar & Diaz-Ramirez, Opt. Eng. 56(7) 070801, 2017).
//!
//! # Start here
//! - **Scan a photo of a page**: [`scan::scan`] takes a [`scan::Photo`] (a path, bytes or pixels)
//!   and gives the flat page at its true aspect ratio, a report and warnings; it is what
//!   `docam scan` does, with the same defaults. Its stages ([`scan::locate`],
//!   [`scan::scan_located`], [`scan::joint_focal`]) serve batches from one camera.
//! - **Calibrate a camera**: [`detect::chessboard::find_chessboard`] in each photo, then
//!   [`calib::calibrate`] (App. B, then Levenberg–Marquardt with lens distortion).
//! - **The paper's mathematics**: [`hom`] (the operators, Table 1), [`camera`] (Sec. 5),
//!   [`estimate`] (App. A), [`rectify`] (Sec. 6), [`article`] (its numerical examples).
//!
//! The conventions (pixel centres, corner order, the two forms of K, normalized units, the
//! units of report fields) are in the repository's CONVENTIONS.md.
//!
//! The library never prints and never exits the process; every failure a user can cause is an
//! error value of the module it comes from.
#![deny(missing_docs, clippy::print_stdout, clippy::print_stderr)]

pub mod article;
pub mod calib;
pub mod camera;
pub mod detect;
pub mod enhance;
pub mod estimate;
pub mod image;
mod imgproc;
pub mod io;
pub mod ocr;
pub mod orient;
pub mod rectify;
pub mod scan;
mod threads;
pub mod warp;
