//! The saddle response: for a Gaussian-blurred image L_σ, R = σ² √max(0, −det ∇²L_σ), the
//! scale-normalized Hessian determinant of a saddle. At an ideal x-corner of contrast C
//! (black C below white) R = C / π whatever σ, so the response is in grey levels; at an L-corner
//! (one dark quadrant) it is about half that, on an edge or in a flat area 0.

use super::lanes;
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
        for y in 1..h - 1 {
            let row = |r: usize| &l[r * w..(r + 1) * w];
            let out = &mut self.data[y * w + 1..(y + 1) * w - 1];
            lanes::saddle_row(out, row(y - 1), row(y), row(y + 1), s2);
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
        let n = w - 4;
        let mut marks = vec![false; n];
        for y in 2..h - 2 {
            // x = 2 .. w − 3: at least `min` and the 3 × 3 maximum, ties to the earlier pixel
            // as `is_local_max` (earlier neighbours strictly smaller, later ones not larger):
            // one pass over equal-length slices (it vectorizes), then the rare marked pixels.
            let row = |r: usize| &d[r * w + 1..(r + 1) * w - 1];
            lanes::max_marks(&mut marks, row(y - 1), row(y), row(y + 1), min);
            for (k, _) in marks.iter().enumerate().filter(|(_, m)| **m) {
                let x = k + 2;
                let v = d[y * w + x];
                // No larger value on the ring of the 5 × 5.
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
        let (w, h) = (self.width as isize, self.height as isize);
        let mut best: Option<(isize, isize, f32)> = None;
        // Row by row, over the disc's span inside the map (widened by a pixel; the test below
        // decides), in the order of a scan of the whole square: ties go to the first.
        for y in (cy - r).max(0)..=(cy + r).min(h - 1) {
            let dy = y as f64 - centre.y;
            let half = (radius * radius - dy * dy).max(0.0).sqrt();
            let first = (cx - r).max((centre.x - half).floor() as isize - 1).max(0);
            let last = (cx + r).min((centre.x + half).ceil() as isize + 1).min(w - 1);
            if first > last {
                continue;
            }
            let row = &self.data[(y * w) as usize..((y + 1) * w) as usize];
            for (x, &v) in (first..=last).zip(&row[first as usize..=last as usize]) {
                let dx = x as f64 - centre.x;
                if dx * dx + dy * dy > radius * radius {
                    continue;
                }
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
