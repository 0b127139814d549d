//! Lines and quadrilaterals of the image plane (f64, pixels; x right, y down).

use nalgebra::Vector2;

/// The line n · p = c with a unit normal n (pixels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Line {
    /// Unit normal.
    pub n: Vector2<f64>,
    /// Offset: n · p for every point p of the line (pixels).
    pub c: f64,
}

impl Line {
    /// The line with normal angle `theta` (radians) at offset `c`.
    #[cfg(test)]
    pub fn from_angle(theta: f64, c: f64) -> Self {
        Self {
            n: Vector2::new(theta.cos(), theta.sin()),
            c,
        }
    }

    /// The line through two points; `None` when they coincide.
    pub fn through(a: &Vector2<f64>, b: &Vector2<f64>) -> Option<Self> {
        let d = b - a;
        let len = d.norm();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let n = Vector2::new(-d.y, d.x) / len;
        Some(Self { n, c: n.dot(a) })
    }

    /// The unit direction (−n_y, n_x): the normal turned by +90° (clockwise on the screen).
    pub fn direction(&self) -> Vector2<f64> {
        Vector2::new(-self.n.y, self.n.x)
    }

    /// Signed distance of `p` from the line, positive on the side the normal points to (pixels).
    pub fn distance(&self, p: &Vector2<f64>) -> f64 {
        self.n.dot(p) - self.c
    }

    /// The coordinate of `p`'s foot along [`Line::direction`], from the foot of the origin.
    pub fn abscissa(&self, p: &Vector2<f64>) -> f64 {
        self.direction().dot(p)
    }

    /// The point of the line at abscissa `t`.
    pub fn point_at(&self, t: f64) -> Vector2<f64> {
        self.n * self.c + self.direction() * t
    }

    /// The same line with the normal flipped.
    pub fn flipped(&self) -> Self {
        Self {
            n: -self.n,
            c: -self.c,
        }
    }

    /// Where two lines meet; `None` when the sine of the angle between them is below 1e-9
    /// (parallel, or numerically so).
    pub fn meet(&self, other: &Line) -> Option<Vector2<f64>> {
        let det = self.n.perp(&other.n);
        if det.abs() < 1e-9 {
            return None;
        }
        let x = (self.c * other.n.y - other.c * self.n.y) / det;
        let y = (self.n.x * other.c - other.n.x * self.c) / det;
        Some(Vector2::new(x, y))
    }

    /// The total-least-squares line of weighted points: through their weighted centroid, along
    /// the principal axis of their scatter. `None` for fewer than two points of positive weight
    /// or points that do not spread along any direction.
    pub fn fit(points: &[Vector2<f64>], weights: &[f64]) -> Option<Self> {
        let mut sw = 0.0;
        let mut m = Vector2::zeros();
        let mut used = 0usize;
        for (p, &w) in points.iter().zip(weights) {
            if w > 0.0 {
                sw += w;
                m += p * w;
                used += 1;
            }
        }
        if used < 2 || sw <= 0.0 {
            return None;
        }
        m /= sw;
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for (p, &w) in points.iter().zip(weights) {
            if w > 0.0 {
                let d = p - m;
                sxx += w * d.x * d.x;
                sxy += w * d.x * d.y;
                syy += w * d.y * d.y;
            }
        }
        if (sxx + syy).is_nan() || sxx + syy <= 1e-12 * sw {
            return None;
        }
        // Direction of the largest eigenvalue of the scatter matrix.
        let phi = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        let n = Vector2::new(-phi.sin(), phi.cos());
        let line = Self { n, c: n.dot(&m) };
        (line.c.is_finite() && n.x.is_finite()).then_some(line)
    }
}

/// 1 for `x` up to `full_until`, falling linearly to 0 at `zero_at` (> `full_until`) and 0
/// beyond: the shape of the detector's evidence factors (a rectangle's |cos|, a side's
/// line-ness, a rectangle's elongation).
pub(crate) fn falling_ramp(x: f64, full_until: f64, zero_at: f64) -> f64 {
    ((zero_at - x) / (zero_at - full_until)).clamp(0.0, 1.0)
}

/// Half the shoelace sum of a polygon: its area, positive when the vertices run clockwise on
/// the screen (x right, y down), negative when counter-clockwise (pixels²).
pub(crate) fn signed_area(poly: &[Vector2<f64>]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| poly[i].perp(&poly[(i + 1) % n]))
        .sum::<f64>()
        / 2.0
}

/// Whether four points, in this order, make a strictly convex quadrilateral (either
/// orientation). Four turns of one sign cannot wind twice, so the quadrilateral is also simple.
pub(crate) fn is_convex(q: &[Vector2<f64>; 4]) -> bool {
    let turns =
        [0, 1, 2, 3].map(|i| (q[(i + 1) % 4] - q[i]).perp(&(q[(i + 2) % 4] - q[(i + 1) % 4])));
    turns.iter().all(|t| *t > 0.0) || turns.iter().all(|t| *t < 0.0)
}

/// The quadrilateral with its corners running clockwise on the screen: `q` itself, or `q`
/// reversed (keeping the first corner) when it runs counter-clockwise.
#[cfg(test)]
pub(crate) fn clockwise(q: [Vector2<f64>; 4]) -> [Vector2<f64>; 4] {
    if signed_area(&q) < 0.0 {
        [q[0], q[3], q[2], q[1]]
    } else {
        q
    }
}

/// The Jaccard index (intersection over union) of two convex polygons, by clipping one with the
/// other (Sutherland & Hodgman, "Reentrant polygon clipping", CACM 17(1), 1974) and the shoelace
/// areas. The vertices may run either way round. This is the measure of the ICDAR 2015
/// SmartDoc competition when both quadrilaterals are given in the same frame.
///
/// Returns a value in [0, 1]: 1 for identical polygons, 0 for disjoint ones, and 0 when both
/// have zero area. For a non-convex `clip` the result is not the Jaccard index.
///
/// ```
/// use docam::detect::convex_iou;
/// use nalgebra::Vector2;
/// let square = |x0: f64, y0: f64| {
///     [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)].map(|(x, y)| Vector2::new(x + x0, y + y0))
/// };
/// // Two 2×2 squares overlapping in a 1×2 strip: 2 / (4 + 4 − 2).
/// assert!((convex_iou(&square(0.0, 0.0), &square(1.0, 0.0)) - 1.0 / 3.0).abs() < 1e-12);
/// assert_eq!(convex_iou(&square(0.0, 0.0), &square(5.0, 0.0)), 0.0);
/// ```
#[must_use]
pub fn convex_iou(subject: &[Vector2<f64>], clip: &[Vector2<f64>]) -> f64 {
    let a = signed_area(subject).abs();
    let b = signed_area(clip).abs();
    let inter = signed_area(&clip_polygon(subject, clip)).abs();
    let union = a + b - inter;
    if union > 0.0 && union.is_finite() {
        (inter / union).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Sutherland–Hodgman: the part of `subject` inside the convex polygon `clip`.
fn clip_polygon(subject: &[Vector2<f64>], clip: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let orientation = signed_area(clip).signum();
    let mut output: Vec<Vector2<f64>> = subject.to_vec();
    let n = clip.len();
    for i in 0..n {
        if output.is_empty() {
            break;
        }
        let (a, b) = (clip[i], clip[(i + 1) % n]);
        let edge = b - a;
        // Inside: on the same side of edge a→b as the clip polygon's interior.
        let side = |p: &Vector2<f64>| orientation * edge.perp(&(p - a));
        let input = std::mem::take(&mut output);
        let m = input.len();
        for j in 0..m {
            let (p, q) = (input[j], input[(j + 1) % m]);
            let (sp, sq) = (side(&p), side(&q));
            if sp >= 0.0 {
                output.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                output.push(p + (q - p) * t);
            }
        }
    }
    output
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    #[test]
    fn lines_meet_where_both_equations_hold() {
        let a = Line::from_angle(0.3, 5.0);
        let b = Line::from_angle(1.7, -2.0);
        let p = a.meet(&b).unwrap();
        assert!(a.distance(&p).abs() < 1e-12 && b.distance(&p).abs() < 1e-12);
        assert!(a.meet(&a.flipped()).is_none());
    }

    #[test]
    fn total_least_squares_recovers_a_line_from_exact_points() {
        let truth = Line::from_angle(2.2, 13.0);
        let pts: Vec<_> = (0..10)
            .map(|i| truth.point_at(f64::from(i) * 3.0 - 7.0))
            .collect();
        let fit = Line::fit(&pts, &[1.0; 10]).unwrap();
        let fit = if fit.n.dot(&truth.n) < 0.0 {
            fit.flipped()
        } else {
            fit
        };
        assert!((fit.n - truth.n).norm() < 1e-12 && (fit.c - truth.c).abs() < 1e-9);
        assert!(Line::fit(&pts[..1], &[1.0]).is_none());
        assert!(Line::fit(&[pts[0], pts[0]], &[1.0, 1.0]).is_none());
    }

    #[test]
    fn convexity_rejects_a_bowtie_and_a_dart() {
        assert!(is_convex(&[
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(1.0, 1.0),
            v(0.0, 1.0)
        ]));
        assert!(!is_convex(&[
            v(0.0, 0.0),
            v(1.0, 1.0),
            v(1.0, 0.0),
            v(0.0, 1.0)
        ]));
        assert!(!is_convex(&[
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(0.5, 0.5),
            v(0.0, 2.0)
        ]));
    }

    #[test]
    fn iou_of_a_polygon_with_itself_is_one_and_is_symmetric() {
        let a = [v(0.0, 0.0), v(4.0, 1.0), v(5.0, 5.0), v(-1.0, 3.0)];
        let b = [v(1.0, -1.0), v(6.0, 2.0), v(3.0, 6.0), v(0.0, 2.0)];
        assert!((convex_iou(&a, &a) - 1.0).abs() < 1e-12);
        let ab = convex_iou(&a, &b);
        assert!((ab - convex_iou(&b, &a)).abs() < 1e-12);
        let reversed = [b[3], b[2], b[1], b[0]];
        assert!((ab - convex_iou(&a, &reversed)).abs() < 1e-12);
        assert!(ab > 0.0 && ab < 1.0);
    }

    #[test]
    fn iou_of_a_square_and_its_inscribed_diamond_is_one_half() {
        let square = [v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)];
        let diamond = [v(1.0, 0.0), v(2.0, 1.0), v(1.0, 2.0), v(0.0, 1.0)];
        assert!((convex_iou(&square, &diamond) - 0.5).abs() < 1e-12);
    }
}
