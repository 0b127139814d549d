//! Subpixel refinement of an x-corner by the gradient-orthogonality criterion (Förstner 1987;
//! the criterion of OpenCV's `cornerSubPix`): at every pixel q near the corner p the image
//! gradient g(q) is orthogonal to q − p (on an edge through p g is normal to the edge; in a flat
//! area g = 0), so p minimizes Σ w(q) (g(q)ᵀ (q − p))², solved by
//! p = (Σ w g gᵀ)⁻¹ Σ w g gᵀ q and iterated with the window recentred on the new p.
//!
//! The window is an ellipse: the points p + A x with |x| < 1 for a 2 × 2 matrix A (for a
//! board, A's columns are the fraction of the local grid steps of
//! [`SubpixelWindow::Relative`](super::SubpixelWindow::Relative), so that the window follows
//! the board's perspective and never reaches the next row or column of corners, whose edges do
//! not pass through p). The weight is the biweight w = (1 − |A⁻¹ (q − p)|²)² (so the sum changes
//! smoothly as the window moves). A blurred x-corner is point-symmetric about p, its
//! gradient odd, so the fixed point is exactly p for a window centred on p: the blur does not
//! bias it.

use crate::imgproc::Plane;
use crate::imgproc::lanes;
use nalgebra::{Matrix2, Vector2};

/// The refinement works on the image blurred by this σ (pixels): the gradient of a sharp edge
/// sampled by pixels is centred on the edge only on average over many pixels; a little blur
/// spreads it over a few pixels either side and keeps the point symmetry that makes the
/// criterion unbiased.
pub(crate) const REFINE_BLUR: f32 = 1.2;

/// The iteration stops when p moves less than this (pixels).
const CONVERGED: f64 = 1e-3;
const MAX_ITERATIONS: usize = 40;

/// The refined corner near `p` with the window p + A x, |x| < 1 (pixels), or `None` when the
/// window leaves the image, the system is singular or the corner wanders out of the window
/// about `p` or more than `margin` pixels (along x or y) from it.
pub(crate) fn refine(
    plane: &Plane,
    p: Vector2<f64>,
    window: &Matrix2<f64>,
    margin: isize,
) -> Option<Vector2<f64>> {
    let inv = window.try_inverse()?;
    // Half the extent of the ellipse along x and y.
    let extent = window.row(0).norm().max(window.row(1).norm());
    let reach = extent.ceil() as isize + 1;
    // The gradients are computed once, within `margin` of the windows about p; a corner that
    // moves further is given up.
    let (px, py) = (p.x.round() as isize, p.y.round() as isize);
    let r = reach + margin;
    let (w, h) = (plane.width as isize, plane.height as isize);
    if px - r < 1 || py - r < 1 || px + r >= w - 1 || py + r >= h - 1 {
        return None;
    }
    let side = (2 * r + 1) as usize;
    // Per pixel the products gx², gx gy, gy² of the gradient — all an iteration needs —
    // computed when a window first reaches the pixel.
    let mut products = vec![[0.0; 3]; side * side];
    // Rows of the plane (all within the bounds checked above, as are x ± 1).
    let rows = |y: isize| &plane.data[y as usize * plane.width..(y as usize + 1) * plane.width];
    let mut done = vec![false; side * side];
    // |A⁻¹ d|² = dᵀ Q d.
    let q = inv.transpose() * inv;
    let (q00, q01, q11) = (q[(0, 0)], q[(0, 1)], q[(1, 1)]);
    let mut c = p;
    for _ in 0..MAX_ITERATIONS {
        let (cx, cy) = (c.x.round() as isize, c.y.round() as isize);
        if (cx - px).abs() > margin || (cy - py).abs() > margin {
            return None;
        }
        // Σ w g gᵀ and Σ w g gᵀ (q − (cx, cy)), the offsets from the window's centre pixel.
        let mut sums = [0.0; 5];
        for oy in -reach..=reach {
            let dy = (cy + oy) as f64 - c.y;
            // The row's pixels inside the window: q00 dx² + 2 q01 dy dx + q11 dy² < 1 between
            // the roots in dx (widened by a pixel; the weight below is 0 outside).
            let disc = (q01 * dy).powi(2) - q00 * (q11 * dy * dy - 1.0);
            if disc.is_nan() || disc <= 0.0 {
                continue;
            }
            let (lo, hi) = (
                (-q01 * dy - disc.sqrt()) / q00,
                (-q01 * dy + disc.sqrt()) / q00,
            );
            let shift = c.x - cx as f64;
            let first = ((lo + shift).floor() as isize - 1).max(-reach);
            let last = ((hi + shift).ceil() as isize + 1).min(reach);
            if first > last {
                continue;
            }
            let y = cy + oy;
            let start = ((y - py + r) as usize) * side + (cx + first - px + r) as usize;
            let len = (last - first + 1) as usize;
            let span = start..start + len;
            let (up, mid, down) = (rows(y - 1), rows(y), rows(y + 1));
            for ((x, g), ok) in (cx + first..)
                .zip(&mut products[span.clone()])
                .zip(&mut done[span.clone()])
            {
                if !*ok {
                    let x = x as usize;
                    let (gx, gy) = sobel(up, mid, down, x);
                    *g = [gx * gx, gx * gy, gy * gy];
                    *ok = true;
                }
            }
            // Outside the window the weight is 0 and adds nothing.
            let (dx0, ex0) = ((cx + first) as f64 - c.x, first as f64);
            let coef = [q00, 2.0 * q01 * dy, q11 * dy * dy, oy as f64];
            lanes::window_row(&products[span], dx0, ex0, coef, &mut sums);
        }
        let [sxx, sxy, syy, bx, by] = sums;
        let step = Matrix2::new(sxx, sxy, sxy, syy).try_inverse()? * Vector2::new(bx, by);
        let next = Vector2::new(cx as f64, cy as f64) + step;
        if !next.x.is_finite() || !next.y.is_finite() || (inv * (next - p)).norm() > 1.0 {
            return None;
        }
        let moved = (next - c).norm();
        c = next;
        if moved < CONVERGED {
            break;
        }
    }
    Some(c)
}

/// The Sobel gradient (grey levels per pixel) at pixel x of row `mid`, between rows `up` and
/// `down`; x − 1 and x + 1 within the rows.
#[inline]
fn sobel(up: &[f32], mid: &[f32], down: &[f32], x: usize) -> (f64, f64) {
    let v = |row: &[f32], x: usize| f64::from(row[x]);
    let gx = (v(up, x + 1) + 2.0 * v(mid, x + 1) + v(down, x + 1)
        - v(up, x - 1)
        - 2.0 * v(mid, x - 1)
        - v(down, x - 1))
        / 8.0;
    let gy = (v(down, x - 1) + 2.0 * v(down, x) + v(down, x + 1)
        - v(up, x - 1)
        - 2.0 * v(up, x)
        - v(up, x + 1))
        / 8.0;
    (gx, gy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sheared_blurred_x_corner_off_the_pixel_grid_is_found_to_three_hundredths_of_a_pixel() {
        // Edges through (30.3, 29.6) along (1, 0.3) and (−0.2, 1), 16 × 16 supersampled.
        let (w, h) = (61usize, 61usize);
        let c = Vector2::new(30.3, 29.6);
        let (n1, n2) = (Vector2::new(-0.3, 1.0), Vector2::new(1.0, 0.2));
        let mut data = vec![0f32; w * h];
        for (i, v) in data.iter_mut().enumerate() {
            let mut s = 0.0;
            for k in 0..256 {
                let q = Vector2::new(
                    (i % w) as f64 + ((k % 16) as f64 + 0.5) / 16.0 - 0.5,
                    (i / w) as f64 + ((k / 16) as f64 + 0.5) / 16.0 - 0.5,
                ) - c;
                s += if (q.dot(&n1) > 0.0) == (q.dot(&n2) > 0.0) {
                    200.0
                } else {
                    40.0
                };
            }
            *v = s / 256.0;
        }
        let plane = Plane {
            width: w,
            height: h,
            data,
        };
        // A lens blur of σ = 1 px, then the refinement's own. (A few hundredths of a pixel of
        // bias remain on such an ideal corner off the pixel grid, falling as the window grows;
        // OpenCV's cornerSubPix is off by 0.04–0.05 px on the same unblurred render.)
        let found = refine(
            &plane.blur(1.0).blur(REFINE_BLUR),
            Vector2::new(31.0, 29.0),
            &(Matrix2::identity() * 10.0),
            4,
        )
        .unwrap();
        assert!((found - c).norm() < 0.03, "{found}");
    }
}
