//! The Python extension `docam._docam`: the library's scanner ([`docam::scan`]), page detection,
//! homography estimation, calibration, camera files, undistortion and the operators of [`hom`],
//! on numpy arrays. The package `docam` (python/docam) re-exports it; its API reference is the
//! stubs beside it.
//!
//! Bad arguments raise `ValueError`, failed computations `docam.DocamError`, both with the
//! library's message; every call that works on pixels runs without the GIL.

mod article;
mod calib;
mod convert;
mod errors;
mod estimate;
mod hom_ops;
mod scan;

use pyo3::prelude::*;

/// The compiled part of the package `docam`.
#[pymodule]
fn _docam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DocamError", py.get_type::<errors::DocamError>())?;
    scan::register(m)?;
    estimate::register(m)?;
    calib::register(m)?;
    article::register(m)?;
    hom_ops::register(m)?;
    Ok(())
}
