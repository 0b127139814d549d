//! Inputs the fuzz targets (fuzz/) found to break a promise, kept as tests.

use docam::estimate::{HomographyOptions, Method, RobustOptions, find_homography};
use nalgebra::Vector2;

/// fuzz/homography: four correspondences with coordinates near 1e85 (one source point near
/// 1e-161). find_homography with RANSAC returned a G of NaNs as a success (its
/// scaling to unit norm overflowed).
#[test]
fn huge_coordinates_give_an_error_or_a_finite_homography() {
    let v = Vector2::new;
    let src = [
        v(-3.403000059948254e-161, 5.348291257824877e+83),
        v(5.347934612748054e+83, 5.25663348276481e+83),
        v(2.397723010358255e+85, -3.403000064156218e-161),
        v(4618565.270606665, -3.3696730919472584e-161),
    ];
    let dst = [
        v(1.4870939912253423e+85, 1.4724858088786618e+85),
        v(5.25726808610046e+83, -1.0173742939759824e-112),
        v(5.256633478523273e+83, 5.257268013730405e+83),
        v(5.256633654006524e+83, 5.256633473081384e+83),
    ];
    let robust = RobustOptions {
        max_iterations: 50,
        seed: 14,
        ..RobustOptions::default()
    };
    let finite = |g: &nalgebra::Matrix3<f64>| g.iter().all(|x| x.is_finite());
    for method in [
        Method::Dlt,
        Method::Normalized,
        Method::Ransac,
        Method::Lmeds,
    ] {
        let options = HomographyOptions {
            method,
            robust,
            refine: None,
        };
        if let Ok(h) = find_homography(&src, &dst, &options) {
            assert!(finite(&h.matrix), "{method:?}: {:?}", h.matrix);
        }
    }
}
