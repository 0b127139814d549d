//! docam: the pinhole camera model, homography estimation and camera document scanning, built on
//! the operator algebra of [`hom`] (Juarez-Salazar & Diaz-Ramirez, Opt. Eng. 56(7) 070801, 2017).
//!
//! The library never prints and never exits the process; every failure a user can cause is an
//! error value of the module it comes from.
#![deny(missing_docs)]

pub mod calib;
pub mod camera;
pub mod detect;
pub mod enhance;
pub mod estimate;
pub mod image;
mod imgproc;
pub mod io;
pub mod orient;
pub mod paper;
pub mod rectify;
pub mod scan;
mod threads;
pub mod warp;
