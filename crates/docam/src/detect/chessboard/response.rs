//! The saddle response: for a Gaussian-blurred image L_σ, R = σ² √max(0, −det ∇²L_σ), the
//! scale-normalized Hessian determinant of a saddle. At an ideal x-corner of contrast C
//! (black C below white) R = C / π whatever σ, so the response is in grey levels; at an L-corner
//! (one dark quadrant) it is about half that, on an edge or in a flat area 0.

use crate::imgproc::Plane;
use crate::imgproc::lanes;
use nalgebra::Vector2;

/// A response map with its scale.
#[derive(Debug, Clone)]
pub(crate) struct Response {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

impl Response {
    /// The saddle response of `blurred`, a plane blurred at `sigma` (pixels); 0 on the border;
    /// in the buffer `into` (its contents replaced).
    pub fn saddle(blurred: &Plane, sigma: f32, into: Vec<f32>) -> Self {
        let mut data = into;
        data.clear();
        data.resize(blurred.width * blurred.height, 0.0);
        let mut response = Self {
            width: blurred.width,
            height: blurred.height,
            data,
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

    /// Where a search on the two-scale map — this one (the fine scale) raised by the response
    /// of `plane` blurred further by `extra` at scale `coarse` ([`Response::raise`]) — would
    /// have placed the corner that this map has at `p`: the local maximum of the two-scale map
    /// reached from p's pixel by steepest ascent (at most two steps), located by parabolas as
    /// candidates are. Computed on a patch round p only, with the whole-map operations (so the
    /// same values); `None` when the ascent does not settle or p is too near the border.
    pub fn two_scale_peak(
        &self,
        plane: &Plane,
        extra: f32,
        coarse: f32,
        p: &Vector2<f64>,
    ) -> Option<Vector2<f64>> {
        // The two-scale map on (2 HALF + 1)² pixels round p's pixel needs the blur one further.
        const HALF: isize = 4;
        let (w, h) = (self.width as isize, self.height as isize);
        let (px, py) = (p.x.round() as isize, p.y.round() as isize);
        if px - HALF < 1 || py - HALF < 1 || px + HALF >= w - 1 || py + HALF >= h - 1 {
            return None;
        }
        let (x0, y0) = ((px - HALF - 1) as usize, (py - HALF - 1) as usize);
        let side = (2 * HALF + 3) as usize;
        let l = plane.blur_patch(extra, (x0, x0 + side - 1), (y0, y0 + side - 1));
        if l.len() != side * side {
            return None;
        }
        let s2 = coarse * coarse;
        // The two-scale map at image pixel (x, y) of the patch's inner (2 HALF + 1)².
        let map = |x: isize, y: isize| -> f32 {
            let (i, j) = ((x - x0 as isize) as usize, (y - y0 as isize) as usize);
            let at = |di: usize, dj: usize| l[(j + dj - 1) * side + i + di - 1];
            let (u0, u1, u2) = (at(0, 0), at(1, 0), at(2, 0));
            let (m0, m1, m2) = (at(0, 1), at(1, 1), at(2, 1));
            let (d0, d1, d2) = (at(0, 2), at(1, 2), at(2, 2));
            let ixx = m2 - 2.0 * m1 + m0;
            let iyy = d1 - 2.0 * m1 + u1;
            let ixy = 0.25 * (d2 - u2 - d0 + u0);
            let neg_det = (ixy * ixy - ixx * iyy).max(0.0);
            self.at(x, y).max(s2 * neg_det.sqrt())
        };
        let inside = |x: isize, y: isize| (x - px).abs() <= HALF && (y - py).abs() <= HALF;
        let (mut x, mut y) = (px, py);
        for _ in 0..=2 {
            // The largest neighbour, ties to the earlier pixel (as `is_local_max`).
            let v = map(x, y);
            let mut best = (0, 0, v);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if (dx, dy) == (0, 0) || !inside(x + dx, y + dy) {
                        continue;
                    }
                    let n = map(x + dx, y + dy);
                    let earlier = (dy, dx) < (0, 0);
                    if n > best.2 || (earlier && n == v && best.2 == v) {
                        best = (dx, dy, n);
                    }
                }
            }
            if (best.0, best.1) == (0, 0) {
                if !(inside(x - 1, y) && inside(x + 1, y) && inside(x, y - 1) && inside(x, y + 1)) {
                    return None;
                }
                return Some(Vector2::new(
                    x as f64 + parabola_offset(map(x - 1, y), v, map(x + 1, y)),
                    y as f64 + parabola_offset(map(x, y - 1), v, map(x, y + 1)),
                ));
            }
            (x, y) = (x + best.0, y + best.1);
        }
        None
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
        let v = self.at(x, y);
        Vector2::new(
            x as f64 + parabola_offset(self.at(x - 1, y), v, self.at(x + 1, y)),
            y as f64 + parabola_offset(self.at(x, y - 1), v, self.at(x, y + 1)),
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
            let last = (cx + r)
                .min((centre.x + half).ceil() as isize + 1)
                .min(w - 1);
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

/// The offset in [−0.5, 0.5] of the vertex of the parabola through (−1, a), (0, b), (1, c) —
/// 0 unless it opens downward (b is then a peak to a fraction of a sample).
fn parabola_offset(a: f32, b: f32, c: f32) -> f64 {
    let d = a - 2.0 * b + c;
    if d < 0.0 {
        f64::from((0.5 * (a - c) / d).clamp(-0.5, 0.5))
    } else {
        0.0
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
        let r = Response::saddle(&x_corner().blur(1.5), 1.5, Vec::new());
        let c = r.candidates(5.0, 10);
        assert!(!c.is_empty());
        let (p, v) = c[0];
        assert!((p - Vector2::new(20.5, 20.5)).norm() < 0.6, "{p}");
        // C / π ≈ 31.8 for the continuous corner; the pixel grid changes it a little.
        assert!(v > 20.0 && v < 45.0, "{v}");
    }

    #[test]
    fn the_two_scale_peak_of_a_fine_scale_peak_is_the_two_scale_maps_candidate() {
        // A sheared, unevenly lit x-corner: the two scales peak at different places.
        let (w, h) = (41usize, 41usize);
        let data = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32 - 20.3, (i / w) as f32 - 19.6);
                let dark = (x + 0.4 * y > 0.0) == (y - 0.2 * x > 0.0);
                (if dark { 40.0 } else { 190.0 }) + 1.5 * x
            })
            .collect();
        let plane = Plane {
            width: w,
            height: h,
            data,
        }
        .blur(1.2);
        let fine = Response::saddle(&plane, 1.2, Vec::new());
        let extra = (2.4f32 * 2.4 - 1.2 * 1.2).sqrt();
        let mut both = fine.clone();
        both.raise(&plane.blur(extra), 2.4);
        let (p, _) = fine.candidates(5.0, 1)[0];
        let (want, _) = both.candidates(5.0, 1)[0];
        assert_ne!(p, want, "the scales agree: no test");
        assert_eq!(fine.two_scale_peak(&plane, extra, 2.4, &p), Some(want));
        assert!(
            fine.two_scale_peak(&plane, extra, 2.4, &Vector2::new(2.0, 20.0))
                .is_none()
        );
    }

    #[test]
    fn a_flat_plane_has_no_candidates() {
        let p = Plane {
            width: 30,
            height: 30,
            data: vec![90.0; 900],
        };
        let mut r = Response::saddle(&p.blur(1.0), 1.0, Vec::new());
        r.raise(&p.blur(2.0), 2.0);
        assert!(r.candidates(1.0, 10).is_empty());
    }
}
