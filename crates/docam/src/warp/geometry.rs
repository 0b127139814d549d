//! The geometry of a warp: the normalized output → source map, its restriction to one output row,
//! the span of a row's columns that can land inside the source, and the local scale (Jacobian).

use nalgebra::Matrix3;

use super::WarpError;
use crate::camera::SINGULARITY_TOLERANCE;

/// Slack (source pixels) by which the span of a row is widened beyond the exact inside region, so
/// that rounding in solving the row's inequalities never drops a column that the per-pixel test
/// would keep. Columns in the slack are tested per pixel by the kernels.
const SPAN_SLACK: f64 = 1e-4;

/// The smallest denominator (after normalization, where it is 1 at the output centre) that a
/// column of the span may have. Columns below it lie on or beyond the vanishing line.
const MIN_DENOMINATOR: f64 = 1e-9;

/// Whether a (normalized) denominator is safely positive; false for NaN.
fn clears_vanishing_line(w: f64) -> bool {
    w > MIN_DENOMINATOR
}

/// The output → source map H, scaled so that its denominator h_31 u + h_32 v + h_33 is 1 at the
/// centre of the output image (or, when that is 0, by the inverse Frobenius norm).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Map {
    m: [[f64; 3]; 3],
}

impl Map {
    /// Validates and normalizes `h` (output → source) for an output of `width × height` pixels.
    pub(crate) fn new(h: &Matrix3<f64>, width: u32, height: u32) -> Result<Self, WarpError> {
        if !h.iter().all(|v| v.is_finite()) {
            return Err(WarpError::NonFiniteHomography);
        }
        let norms = h.column(0).norm() * h.column(1).norm() * h.column(2).norm();
        let ratio = h.determinant().abs() / norms;
        if !(ratio.is_finite() && ratio > SINGULARITY_TOLERANCE) {
            return Err(WarpError::SingularHomography);
        }
        let cu = (f64::from(width) - 1.0) / 2.0;
        let cv = (f64::from(height) - 1.0) / 2.0;
        let den = h[(2, 0)] * cu + h[(2, 1)] * cv + h[(2, 2)];
        let scale = if den != 0.0 {
            1.0 / den
        } else {
            1.0 / h.norm()
        };
        let mut m = [[0.0; 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (c, e) in row.iter_mut().enumerate() {
                *e = h[(r, c)] * scale;
            }
        }
        Ok(Self { m })
    }

    /// The map on the grid u = u0 + (i + ½)/ku − ½, v = v0 + (j + ½)/kv − ½ (i, j the fine grid's
    /// columns and rows): the map composed with the fine grid → output affine map.
    pub(crate) fn fine_grid(&self, u0: f64, v0: f64, ku: u32, kv: u32) -> Self {
        let su = 1.0 / f64::from(ku);
        let sv = 1.0 / f64::from(kv);
        let tu = u0 + 0.5 * su - 0.5;
        let tv = v0 + 0.5 * sv - 0.5;
        let mut m = self.m;
        for row in &mut m {
            row[2] += row[0] * tu + row[1] * tv;
            row[0] *= su;
            row[1] *= sv;
        }
        Self { m }
    }

    /// The map restricted to output row `v`, columns renumbered from `u0`: column i is u = u0 + i.
    pub(crate) fn row(&self, v: f64, u0: f64) -> RowMap {
        let line = |r: [f64; 3]| Linear {
            slope: r[0],
            at0: r[0] * u0 + r[1] * v + r[2],
        };
        RowMap {
            x: line(self.m[0]),
            y: line(self.m[1]),
            w: line(self.m[2]),
        }
    }

    /// The source point P_H[(u, v)] (source pixels), or `None` on or beyond the vanishing line.
    pub(crate) fn point(&self, u: f64, v: f64) -> Option<(f64, f64)> {
        let m = &self.m;
        let eval = |r: usize| m[r][0] * u + m[r][1] * v + m[r][2];
        let w = eval(2);
        clears_vanishing_line(w).then(|| (eval(0) / w, eval(1) / w))
    }

    /// The source-pixel steps of one output column and one output row at output pixel (u, v):
    /// (‖∂(x, y)/∂u‖, ‖∂(x, y)/∂v‖), in source pixels per output pixel. `None` where the
    /// denominator is not positive (on or beyond the vanishing line).
    pub(crate) fn local_scale(&self, u: f64, v: f64) -> Option<(f64, f64)> {
        let m = &self.m;
        let eval = |r: usize| m[r][0] * u + m[r][1] * v + m[r][2];
        let w = eval(2);
        if !clears_vanishing_line(w) {
            return None;
        }
        let x = eval(0) / w;
        let y = eval(1) / w;
        // ∂x/∂u = (h11 − x h31)/w, etc.
        let dxu = (m[0][0] - x * m[2][0]) / w;
        let dyu = (m[1][0] - y * m[2][0]) / w;
        let dxv = (m[0][1] - x * m[2][1]) / w;
        let dyv = (m[1][1] - y * m[2][1]) / w;
        Some((dxu.hypot(dyu), dxv.hypot(dyv)))
    }
}

/// An affine function of the column index: value(i) = at0 + slope · i.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Linear {
    /// The change per column.
    pub(crate) slope: f64,
    /// The value at column 0.
    pub(crate) at0: f64,
}

impl Linear {
    /// The value at column `i`.
    pub(crate) fn at(&self, i: f64) -> f64 {
        self.at0 + self.slope * i
    }
}

/// One output row: the homogeneous source point (x, y, w) of column i is affine in i, and the
/// source pixel is (x/w, y/w).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RowMap {
    /// The numerator of the source x.
    pub(crate) x: Linear,
    /// The numerator of the source y.
    pub(crate) y: Linear,
    /// The common denominator.
    pub(crate) w: Linear,
}

/// The source rectangle of samples taken as inside, in source pixels: x in [x_lo, x_hi], y in
/// [y_lo, y_hi]. For the outer half-pixel border this is [−½, width − ½] × [−½, height − ½].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub(crate) x_lo: f64,
    pub(crate) x_hi: f64,
    pub(crate) y_lo: f64,
    pub(crate) y_hi: f64,
}

impl Bounds {
    /// The rectangle of a `width × height` source out to the outer edge of its border pixels.
    pub(crate) fn of_source(width: usize, height: usize) -> Self {
        Self {
            x_lo: -0.5,
            x_hi: width as f64 - 0.5,
            y_lo: -0.5,
            y_hi: height as f64 - 0.5,
        }
    }

    /// Whether the source point (x, y) is inside (closed rectangle); false for NaN.
    pub(crate) fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x_lo && x <= self.x_hi && y >= self.y_lo && y <= self.y_hi
    }
}

/// The half-open range of columns [start, end) ⊂ [0, n) outside of which every column of `row`
/// maps outside `bounds` (or beyond the vanishing line). Every column in the range has a
/// denominator above [`MIN_DENOMINATOR`]; columns in it may still map (slightly) outside, and are
/// tested per pixel.
///
/// Inside the source means, with w > 0, x_lo·w ≤ x ≤ x_hi·w and y_lo·w ≤ y ≤ y_hi·w: five
/// inequalities α i + β ≥ 0 that are linear in i, each keeping a half-line of columns.
pub(crate) fn span(row: &RowMap, bounds: &Bounds, n: usize) -> (usize, usize) {
    let (x, y, w) = (row.x, row.y, row.w);
    let mut lo = 0.0_f64;
    let mut hi = n as f64 - 1.0;
    // α i + β ≥ 0.
    let mut keep = |alpha: f64, beta: f64| {
        if alpha > 0.0 {
            lo = lo.max((-beta / alpha).ceil());
        } else if alpha < 0.0 {
            hi = hi.min((-beta / alpha).floor());
        } else if beta.is_nan() || beta < 0.0 {
            hi = -1.0;
        }
    };
    keep(w.slope, w.at0 - MIN_DENOMINATOR);
    let (x_lo, x_hi) = (bounds.x_lo - SPAN_SLACK, bounds.x_hi + SPAN_SLACK);
    let (y_lo, y_hi) = (bounds.y_lo - SPAN_SLACK, bounds.y_hi + SPAN_SLACK);
    keep(x.slope - x_lo * w.slope, x.at0 - x_lo * w.at0);
    keep(x_hi * w.slope - x.slope, x_hi * w.at0 - x.at0);
    keep(y.slope - y_lo * w.slope, y.at0 - y_lo * w.at0);
    keep(y_hi * w.slope - y.slope, y_hi * w.at0 - y.at0);
    // (A NaN quotient leaves lo and hi unchanged: f64::max and f64::min ignore NaN.)
    if lo > hi {
        return (0, 0);
    }
    let mut start = lo as usize;
    let mut end = (hi as usize + 1).min(n);
    // The denominator is affine in i, so it is smallest at an end: shrink the ends until both
    // clear the minimum as evaluated (guards the rounding of the quotient above).
    while start < end && !clears_vanishing_line(w.at(start as f64)) {
        start += 1;
    }
    while start < end && !clears_vanishing_line(w.at((end - 1) as f64)) {
        end -= 1;
    }
    (start, end)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row_of(h: Matrix3<f64>, v: f64) -> RowMap {
        Map::new(&h, 100, 100).unwrap().row(v, 0.0)
    }

    #[test]
    fn the_span_of_a_translation_is_the_columns_landing_inside() {
        // x = u − 10.3: inside for −0.5 ≤ u − 10.3 ≤ 19.5, i.e. u in [9.8, 29.8] → 10..=29.
        let h = Matrix3::new(1.0, 0.0, -10.3, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        let b = Bounds::of_source(20, 20);
        assert_eq!(span(&row_of(h, 5.0), &b, 100), (10, 30));
        assert_eq!(span(&row_of(h, 19.5), &b, 100), (10, 30));
        assert_eq!(span(&row_of(h, 20.0), &b, 100), (0, 0));
    }

    #[test]
    fn the_span_stops_before_the_vanishing_line() {
        // w = 1 − u/50 (before normalization): positive for u < 50.
        let h = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -0.02, 0.0, 1.0);
        let b = Bounds {
            x_lo: -1e9,
            x_hi: 1e9,
            y_lo: -1e9,
            y_hi: 1e9,
        };
        let r = row_of(h, 0.0);
        let (s, e) = span(&r, &b, 100);
        assert_eq!(s, 0);
        assert!((49..=50).contains(&e), "end {e}");
        assert!(r.w.at((e - 1) as f64) > 0.0);
    }

    #[test]
    fn local_scale_of_a_uniform_shrink_is_its_factor() {
        let h = Matrix3::new(3.0, 0.0, 1.0, 0.0, 2.0, 5.0, 0.0, 0.0, 1.0);
        let (su, sv) = Map::new(&h, 10, 10).unwrap().local_scale(4.0, 7.0).unwrap();
        assert!((su - 3.0).abs() < 1e-12 && (sv - 2.0).abs() < 1e-12);
    }
}
