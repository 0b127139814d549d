//! The homography estimators on arbitrary floats (every bit pattern: NaN, infinities,
//! subnormals): DLT, normalized DLT, RANSAC, LMedS and the refinement give an error or a finite G.
#![no_main]

use docam::estimate::{Cost, HomographyOptions, Method, RobustOptions, find_homography};
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector2;

/// At most this many point pairs (RANSAC and LMedS draw samples; more points only slow it).
const MAX_PAIRS: usize = 12;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, data)) = data.split_first() else {
        return;
    };
    let values: Vec<f64> = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let points: Vec<Vector2<f64>> = values
        .chunks_exact(2)
        .map(|c| Vector2::new(c[0], c[1]))
        .collect();
    let n = (points.len() / 2).min(MAX_PAIRS);
    let (src, dst) = (&points[..n], &points[n..2 * n]);
    let method = [
        Method::Dlt,
        Method::Normalized,
        Method::Ransac,
        Method::Lmeds,
    ][usize::from(selector % 4)];
    let refine = [
        None,
        Some(Cost::Reprojection),
        Some(Cost::SymmetricTransfer),
    ][usize::from(selector / 4 % 3)];
    let options = HomographyOptions {
        method,
        robust: RobustOptions {
            max_iterations: 50,
            seed: u64::from(selector),
            ..RobustOptions::default()
        },
        refine,
    };
    if let Ok(h) = find_homography(src, dst, &options) {
        assert!(h.matrix.iter().all(|v| v.is_finite()), "{:?}", h.matrix);
        assert_eq!(h.inliers.len(), n);
    }
});
