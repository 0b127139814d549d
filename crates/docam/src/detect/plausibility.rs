//! Can a quadrilateral be the image of a rectangle? The check asks [`crate::rectify`]: with the
//! intrinsics K, Sec. 6 recovers the plane from the two vanishing points, and the directions
//! K^-1 μ_a and K^-1 μ_b of the page's two axes must be perpendicular for a rectangle
//! ([`crate::rectify::Sec6Pose::orthogonality`] is |cos| of their angle). With K unknown, the
//! best |cos| over a range of focal lengths is used (principal point at the image centre, square
//! pixels), the range of issue 3's focal-from-the-page guard: 0.3 to 3 times the long side.

use nalgebra::{Matrix3, Vector2};

use crate::camera::Intrinsics;
use crate::rectify::{PageCorners, estimate_pose};

/// |cos| up to this counts as a perfect rectangle (coarse corners are a pixel or two off).
const ORTHOGONALITY_OK: f64 = 0.1;
/// |cos| from this on counts as no rectangle.
const ORTHOGONALITY_BAD: f64 = 0.35;
/// Focal lengths tried when K is unknown, log-spaced over [0.3, 3] × the long side.
const FOCAL_STEPS: usize = 12;
const FOCAL_MIN: f64 = 0.3;
const FOCAL_MAX: f64 = 3.0;

/// The plausibility in [0, 1] that `corners` (full-resolution pixels, clockwise, any starting
/// corner) is a rectangle seen by the camera: 1 when the best |cos| is at most
/// [`ORTHOGONALITY_OK`], falling linearly to 0 at [`ORTHOGONALITY_BAD`]; 0 when Sec. 6 has no
/// answer (the quadrilateral is seen edge-on or degenerate).
pub(crate) fn plausibility(
    corners: &[Vector2<f64>; 4],
    width: usize,
    height: usize,
    intrinsics: Option<&Intrinsics>,
) -> f64 {
    let Ok(page) = PageCorners::from_report_order(*corners) else {
        return 0.0;
    };
    let orthogonality = |k: &Matrix3<f64>| estimate_pose(&page, k).ok().map(|p| p.orthogonality);
    let best = match intrinsics {
        Some(k) => orthogonality(&k.matrix()),
        None => {
            let long = width.max(height) as f64;
            let (cx, cy) = ((width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0);
            (0..FOCAL_STEPS)
                .filter_map(|j| {
                    let f = long
                        * FOCAL_MIN
                        * (FOCAL_MAX / FOCAL_MIN).powf(j as f64 / (FOCAL_STEPS - 1) as f64);
                    orthogonality(&Matrix3::new(f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0))
                })
                .reduce(f64::min)
        }
    };
    match best {
        Some(o) if o.is_finite() => {
            ((ORTHOGONALITY_BAD - o) / (ORTHOGONALITY_BAD - ORTHOGONALITY_OK)).clamp(0.0, 1.0)
        }
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::EulerZyz;
    use nalgebra::Vector3;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn a_tilted_photographed_rectangle_is_plausible_with_or_without_k() {
        let k = Intrinsics {
            fx: 3000.0,
            fy: 3000.0,
            skew: 0.0,
            cx: 1999.5,
            cy: 1499.5,
        };
        let q = EulerZyz {
            phi: 0.4,
            theta: 45f64.to_radians(),
            gamma: 0.3,
        }
        .rotation();
        let g = k.matrix() * hom::reference_plane(&q, &Vector3::new(0.0, 0.0, 2.5));
        let rect = [(-0.5, -0.7), (0.5, -0.7), (0.5, 0.7), (-0.5, 0.7)].map(|(x, y)| v(x, y));
        let mu = rect.map(|r| hom::project(&g, &r).unwrap());
        let mu = super::super::geometry::clockwise(mu);
        assert_eq!(plausibility(&mu, 4000, 3000, Some(&k)), 1.0);
        assert_eq!(plausibility(&mu, 4000, 3000, None), 1.0);
    }

    #[test]
    fn a_kite_that_no_camera_sees_as_a_rectangle_is_implausible() {
        // Both vanishing points on the same side of the centre: f² < 0 for any camera.
        let kite = [v(1000.0, 400.0), v(3400.0, 1500.0), v(1000.0, 2600.0), v(600.0, 1500.0)];
        let kite = super::super::geometry::clockwise(kite);
        assert_eq!(plausibility(&kite, 4000, 3000, None), 0.0);
    }
}
