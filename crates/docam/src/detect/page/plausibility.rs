//! Can a quadrilateral be the image of a rectangle? The check asks [`crate::rectify`]: with the
//! intrinsics K, Sec. 6 recovers the plane from the two vanishing points, and the directions
//! K^-1 μ_a and K^-1 μ_b of the page's two axes must be perpendicular for a rectangle
//! ([`crate::rectify::Sec6Pose::orthogonality`] is |cos| of their angle). With K unknown, the
//! best over a range of focal lengths is used (principal point at the image centre, square
//! pixels), the range of issue 3's focal-from-the-page guard: 0.3 to 3 times the long side.
//!
//! The rectangle must also be one the scanner is for: pages, receipts up to about 1:4 (issue 4)
//! and cards. One more elongated than 1:4.5 under the camera — a card's coloured band (1:5 to
//! 1:8), a strip of a page between a rule and its edge — counts as less plausible, down to
//! [`MIN_ELONGATION_FACTOR`]: still reported when it is all there is (a long receipt), but it no
//! longer outscores the card or the page it is part of.

use nalgebra::{Matrix3, Vector2};

use crate::camera::Intrinsics;
use crate::rectify::{PageCorners, estimate_pose};

use crate::detect::geometry::falling_ramp;

/// |cos| up to this counts as a perfect rectangle (coarse corners are a pixel or two off).
const ORTHOGONALITY_OK: f64 = 0.1;
/// |cos| from this on counts as no rectangle.
const ORTHOGONALITY_BAD: f64 = 0.35;
/// The rectangle's elongation (long side over short) up to which it counts as a document, and
/// the one at which its factor would reach 0; the factor falls linearly between them but stays
/// at least [`MIN_ELONGATION_FACTOR`].
const ELONGATION_OK: f64 = 4.5;
const ELONGATION_BAD: f64 = 6.0;
const MIN_ELONGATION_FACTOR: f64 = 0.4;
/// Focal lengths tried when K is unknown, log-spaced over [0.3, 3] × the long side.
const FOCAL_STEPS: usize = 12;
const FOCAL_MIN: f64 = 0.3;
const FOCAL_MAX: f64 = 3.0;

/// The plausibility in [0, 1] that `corners` (full-resolution pixels, clockwise, any starting
/// corner) is a document's rectangle seen by the camera: for a camera, 1 when |cos| is at most
/// [`ORTHOGONALITY_OK`], falling linearly to 0 at [`ORTHOGONALITY_BAD`], times the
/// [`elongation_factor`] of the rectangle's aspect; with K unknown, the best over the focal
/// lengths tried. 0 when Sec. 6 has no answer (the quadrilateral is seen edge-on or
/// degenerate).
pub(crate) fn plausibility(
    corners: &[Vector2<f64>; 4],
    width: usize,
    height: usize,
    intrinsics: Option<&Intrinsics>,
) -> f64 {
    let Ok(page) = PageCorners::from_report_order(*corners) else {
        return 0.0;
    };
    let under = |k: &Matrix3<f64>| {
        let Ok(p) = estimate_pose(&page, k) else {
            return 0.0;
        };
        let o = p.orthogonality;
        if !o.is_finite() {
            return 0.0;
        }
        falling_ramp(o, ORTHOGONALITY_OK, ORTHOGONALITY_BAD) * elongation_factor(p.pose.aspect)
    };
    match intrinsics {
        Some(k) => under(&k.matrix()),
        None => {
            let long = width.max(height) as f64;
            let (cx, cy) = ((width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0);
            (0..FOCAL_STEPS)
                .map(|j| {
                    let f = long
                        * FOCAL_MIN
                        * (FOCAL_MAX / FOCAL_MIN).powf(j as f64 / (FOCAL_STEPS - 1) as f64);
                    under(&Matrix3::new(f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0))
                })
                .fold(0.0, f64::max)
        }
    }
}

/// The factor for a rectangle of aspect `aspect` (height / width): 1 up to an elongation
/// (long side over short) of [`ELONGATION_OK`], falling linearly towards 0 at
/// [`ELONGATION_BAD`], at least [`MIN_ELONGATION_FACTOR`].
fn elongation_factor(aspect: f64) -> f64 {
    if !(aspect.is_finite() && aspect > 0.0) {
        return MIN_ELONGATION_FACTOR;
    }
    let elongation = aspect.max(1.0 / aspect);
    falling_ramp(elongation, ELONGATION_OK, ELONGATION_BAD).max(MIN_ELONGATION_FACTOR)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::EulerZyz;
    use nalgebra::Vector3;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    /// A 4000 × 3000 camera of f = 3000 px and the clockwise image of the page rectangle
    /// w × h (metres, centred on the plane's origin) 2.5 m away, tilted by `tilt_deg`.
    fn photographed(tilt_deg: f64, w: f64, h: f64) -> (Intrinsics, [Vector2<f64>; 4]) {
        let k = Intrinsics {
            fx: 3000.0,
            fy: 3000.0,
            skew: 0.0,
            cx: 1999.5,
            cy: 1499.5,
        };
        let q = EulerZyz {
            phi: 0.4,
            theta: tilt_deg.to_radians(),
            gamma: 0.3,
        }
        .rotation();
        let g = k.matrix() * hom::reference_plane(&q, &Vector3::new(0.0, 0.0, 2.5));
        let rect = [(-w, -h), (w, -h), (w, h), (-w, h)].map(|(x, y)| v(x / 2.0, y / 2.0));
        let mu = rect.map(|r| hom::project(&g, &r).unwrap());
        (k, crate::detect::geometry::clockwise(mu))
    }

    #[test]
    fn a_tilted_photographed_rectangle_is_plausible_with_or_without_k() {
        let (k, mu) = photographed(45.0, 1.0, 1.4);
        assert_eq!(plausibility(&mu, 4000, 3000, Some(&k)), 1.0);
        assert_eq!(plausibility(&mu, 4000, 3000, None), 1.0);
    }

    #[test]
    fn a_rectangle_more_elongated_than_a_receipt_is_less_plausible() {
        // A receipt of 80 × 320 mm, a card's band of 86 × 13 mm.
        let (k, receipt) = photographed(30.0, 0.08, 0.32);
        let (_, band) = photographed(30.0, 0.086, 0.013);
        assert_eq!(plausibility(&receipt, 4000, 3000, Some(&k)), 1.0);
        assert_eq!(
            plausibility(&band, 4000, 3000, Some(&k)),
            MIN_ELONGATION_FACTOR
        );
        assert_eq!(plausibility(&receipt, 4000, 3000, None), 1.0);
        let unknown = plausibility(&band, 4000, 3000, None);
        assert!(unknown < 0.8, "{unknown}");
        assert!((elongation_factor(1.0 / 5.25) - 0.5).abs() < 1e-12);
        assert_eq!(elongation_factor(4.0), 1.0);
    }

    #[test]
    fn a_kite_that_no_camera_sees_as_a_rectangle_is_implausible() {
        // Both vanishing points on the same side of the centre: f² < 0 for any camera.
        let kite = [
            v(1000.0, 400.0),
            v(3400.0, 1500.0),
            v(1000.0, 2600.0),
            v(600.0, 1500.0),
        ];
        let kite = crate::detect::geometry::clockwise(kite);
        assert_eq!(plausibility(&kite, 4000, 3000, None), 0.0);
    }
}
