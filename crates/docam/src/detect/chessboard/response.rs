//! The saddle response: for a Gaussian-blurred image L_σ, R = σ² √max(0, −det ∇²L_σ), the
//! scale-normalized Hessian determinant of a saddle. At an ideal x-corner of contrast C
//! (black C below white) R = C / π whatever σ, so the response is in grey levels; at an L-corner
//! (one dark quadrant) it is about half that, on an edge or in a flat area 0.

use super::plane::Plane;
use nalgebra::Vector2;

/// A response map with its scale.
#[derive(Debug, Clone)]
pub(crate) struct Response {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

impl Response {
    /// The saddle response of `blurred`, a plane blurred at `sigma` (pixels); 0 on the border.
    pub fn saddle(blurred: &Plane, sigma: f32) -> Self {
        let mut response = Self {
            width: blurred.width,
            height: blurred.height,
            data: vec![0f32; blurred.width * blurred.height],
        };
        response.raise(blurred, sigma);
        response
    }

    /// Raises the response to that of `blurred` (the same size, blurred at `sigma` pixels)
    /// wherever that is larger.
    pub fn raise(&mut self, blurred: &Plane, sigma: f32) {
        let (w, h) = (self.width, self.height);
        if w < 3 || h < 3 || blurred.width != w || blurred.height != h {
            return;
        }
        let s2 = sigma * sigma;
        let l = &blurred.data;
        let n = w - 2;
        for y in 1..h - 1 {
            // Rows above, at and below y from x − 1, x and x + 1 (x = 1 .. w − 2), as slices
            // of one length so that the loop vectorizes.
            let at = |row: usize, dx: usize| &l[row * w + dx..row * w + dx + n];
            let (u0, u1, u2) = (at(y - 1, 0), at(y - 1, 1), at(y - 1, 2));
            let (m0, m1, m2) = (at(y, 0), at(y, 1), at(y, 2));
            let (d0, d1, d2) = (at(y + 1, 0), at(y + 1, 1), at(y + 1, 2));
            let out = &mut self.data[y * w + 1..y * w + 1 + n];
            for x in 0..n {
                let ixx = m2[x] - 2.0 * m1[x] + m0[x];
                let iyy = d1[x] - 2.0 * m1[x] + u1[x];
                let ixy = 0.25 * (d2[x] - u2[x] - d0[x] + u0[x]);
                let neg_det = (ixy * ixy - ixx * iyy).max(0.0);
                out[x] = out[x].max(s2 * neg_det.sqrt());
            }
        }
    }

    /// The value at (x, y), 0 outside.
    #[inline]
    pub fn at(&self, x: isize, y: isize) -> f32 {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.data[y as usize * self.width + x as usize]
        } else {
            0.0
        }
    }

    /// Whether (x, y) is a maximum of its 3 × 3 neighbourhood (ties broken by position).
    fn is_local_max(&self, x: isize, y: isize) -> bool {
        let v = self.at(x, y);
        for dy in -1..=1 {
            for dx in -1..=1 {
                if (dx, dy) == (0, 0) {
                    continue;
                }
                let n = self.at(x + dx, y + dy);
                let earlier = (dy, dx) < (0, 0);
                if n > v || (earlier && n == v) {
                    return false;
                }
            }
        }
        true
    }

    /// The peak at integer (x, y) located to a fraction of a pixel by a parabola through the
    /// three values along each axis.
    fn peak(&self, x: isize, y: isize) -> Vector2<f64> {
        let offset = |a: f32, b: f32, c: f32| {
            let d = a - 2.0 * b + c;
            if d < 0.0 {
                f64::from((0.5 * (a - c) / d).clamp(-0.5, 0.5))
            } else {
                0.0
            }
        };
        let v = self.at(x, y);
        Vector2::new(
            x as f64 + offset(self.at(x - 1, y), v, self.at(x + 1, y)),
            y as f64 + offset(self.at(x, y - 1), v, self.at(x, y + 1)),
        )
    }

    /// Local maxima of at least `min` with a 5 × 5 suppression, strongest first, at most `cap`:
    /// (position, response).
    pub fn candidates(&self, min: f32, cap: usize) -> Vec<(Vector2<f64>, f32)> {
        let (w, h) = (self.width, self.height);
        let mut out = Vec::new();
        if w < 5 || h < 5 {
            return out;
        }
        let d = &self.data;
        for y in 2..h - 2 {
            for x in 2..w - 2 {
                let i = y * w + x;
                let v = d[i];
                if v < min {
                    continue;
                }
                // The 3 × 3 maximum (ties to the earlier pixel, as `is_local_max`), then no
                // larger value on the ring of the 5 × 5; all inside the map here.
                let (above, row, below) = (&d[i - w - 1..i - w + 2], &d[i - 1..i + 2], &d[i + w - 1..i + w + 2]);
                let earlier_ok = above.iter().chain(&row[..1]).all(|&n| n < v);
                let later_ok = below.iter().chain(&row[2..]).all(|&n| n <= v);
                if !(earlier_ok && later_ok) {
                    continue;
                }
                let ring_row = |yy: usize| d[yy * w + x - 2..yy * w + x + 3].iter().any(|&n| n > v);
                let ring_side = |yy: usize| d[yy * w + x - 2] > v || d[yy * w + x + 2] > v;
                let dominated = ring_row(y - 2)
                    || ring_row(y + 2)
                    || ring_side(y - 1)
                    || ring_side(y)
                    || ring_side(y + 1);
                if !dominated {
                    out.push((self.peak(x as isize, y as isize), v));
                }
            }
        }
        out.sort_by(|a, b| b.1.total_cmp(&a.1));
        out.truncate(cap);
        out
    }

    /// The strongest local maximum (3 × 3) within `radius` of `centre`, with its response.
    pub fn best_near(&self, centre: &Vector2<f64>, radius: f64) -> Option<(Vector2<f64>, f32)> {
        let r = radius.ceil() as isize;
        let (cx, cy) = (centre.x.round() as isize, centre.y.round() as isize);
        let mut best: Option<(isize, isize, f32)> = None;
        for y in cy - r..=cy + r {
            for x in cx - r..=cx + r {
                let (dx, dy) = (x as f64 - centre.x, y as f64 - centre.y);
                if dx * dx + dy * dy > radius * radius {
                    continue;
                }
                let v = self.at(x, y);
                if v > 0.0 && best.is_none_or(|b| v > b.2) {
                    best = Some((x, y, v));
                }
            }
        }
        let (x, y, v) = best?;
        self.is_local_max(x, y).then(|| (self.peak(x, y), v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An ideal x-corner of contrast 100 at (20.5, 20.5).
    fn x_corner() -> Plane {
        let (w, h) = (41, 41);
        let data = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32 - 20.5, (i / w) as f32 - 20.5);
                if (x > 0.0) == (y > 0.0) { 150.0 } else { 50.0 }
            })
            .collect();
        Plane {
            width: w,
            height: h,
            data,
        }
    }

    #[test]
    fn an_x_corner_responds_with_about_its_contrast_over_pi_at_its_centre() {
        let r = Response::saddle(&x_corner().blur(1.5), 1.5);
        let c = r.candidates(5.0, 10);
        assert!(!c.is_empty());
        let (p, v) = c[0];
        assert!((p - Vector2::new(20.5, 20.5)).norm() < 0.6, "{p}");
        // C / π ≈ 31.8 for the continuous corner; the pixel grid changes it a little.
        assert!(v > 20.0 && v < 45.0, "{v}");
    }

    #[test]
    fn a_flat_plane_has_no_candidates() {
        let p = Plane {
            width: 30,
            height: 30,
            data: vec![90.0; 900],
        };
        let mut r = Response::saddle(&p.blur(1.0), 1.0);
        r.raise(&p.blur(2.0), 2.0);
        assert!(r.candidates(1.0, 10).is_empty());
    }
}
