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

/// fuzz/homography: eight correspondences with coordinates from 1e-312 to 1e305. A RANSAC
/// sample's exact homography underflowed to the zero matrix and, drawn first, became the fit
/// (NaN once scaled).
#[test]
fn a_sample_whose_homography_overflows_is_no_model() {
    let values = [
        3.36587626958e-312,
        0.0,
        -3.3341381242276162e-161,
        1.4870939912253423e+85,
        -2.170539955102371e+136,
        -2.1482046286569577e+139,
        -2.1482046286569577e+139,
        -2.1482046286569577e+139,
        -2.1482046286569577e+139,
        1.857442194660103e+34,
        2.0450589703155387e+86,
        1.4870367051098777e+85,
        5.256633473081384e+83,
        1.5177100720513512e+82,
        5.256882123942396e+83,
        -3.402731498066825e-161,
        1.4724287465405056e+85,
        -3.4029898869747265e-161,
        5.209205043012101e+83,
        5.256633473788123e+83,
        5.419075884672519e+83,
        7.878403e-317,
        1.5177100755545047e+82,
        1.0900898776647285e-305,
        0.0,
        1.517827322856513e+82,
        5.256633473081384e+83,
        -3.361757463867684e-161,
        5.347933219624564e+83,
        -7.892570739033607e-84,
        -3.4030000619567615e-161,
        -3.4028684324012983e-161,
    ];
    let points: Vec<Vector2<f64>> = values
        .chunks_exact(2)
        .map(|c| Vector2::new(c[0], c[1]))
        .collect();
    let (src, dst) = points.split_at(8);
    let options = HomographyOptions {
        method: Method::Ransac,
        robust: RobustOptions {
            max_iterations: 50,
            seed: 14,
            ..RobustOptions::default()
        },
        refine: None,
    };
    if let Ok(h) = find_homography(src, dst, &options) {
        assert!(h.matrix.iter().all(|x| x.is_finite()), "{:?}", h.matrix);
    }
}
