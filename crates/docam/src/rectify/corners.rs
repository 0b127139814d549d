//! The four imaged corners of a page, validated, in the paper's Sec. 6.2 numbering.

use nalgebra::{Matrix3, Vector2};

use super::RectifyError;

/// Three corners count as collinear when the sine of the angle they make at one of them is at
/// most this (dimensionless). Any page a camera can see makes far larger angles; the tolerance
/// only keeps the arithmetic of Sec. 6 away from exact degeneracy.
pub const COLLINEAR_TOLERANCE: f64 = 1e-9;

/// The four image corners μ_1, …, μ_4 of a rectangular page (pixels, or any image unit; Eq. 93),
/// numbered as in Sec. 6.2 (Fig. 10, CONVENTIONS.md): the page corners ρ_k satisfy ρ_2 = T ρ_1 and
/// ρ_4 = T ρ_3 (Eq. 91), so μ_1–μ_3 and μ_2–μ_4 are the diagonals, μ_3–μ_4 and μ_1–μ_2 the two
/// sides along the page's x-axis (their lines meet at μ_a), μ_4–μ_1 and μ_2–μ_3 the two sides
/// along its y-axis (meeting at μ_b).
///
/// In the page frame of this module (ρ_x to the right and ρ_y downward as the page is displayed,
/// the raster convention of CONVENTIONS.md), ρ_1 = (a, b) is the bottom-right corner, ρ_2 = (−a, b)
/// bottom-left, ρ_3 = (−a, −b) top-left and ρ_4 = (a, −b) top-right. So in the report order
/// TL, TR, BR, BL the corners are μ_3, μ_4, μ_1, μ_2 ([`PageCorners::from_report_order`]).
///
/// Construction checks that every coordinate is finite, that no three corners are collinear
/// ([`COLLINEAR_TOLERANCE`]) and that μ_1 μ_2 μ_3 μ_4 is a convex quadrilateral in that order (either
/// orientation). The numbering may run either way round the quadrilateral; see
/// [`super::estimate_pose`] for what the other orientation changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageCorners {
    mu: [Vector2<f64>; 4],
}

impl PageCorners {
    /// The corners μ_1, μ_2, μ_3, μ_4 in the Sec. 6.2 numbering.
    ///
    /// Errors: [`RectifyError::NonFiniteCorner`], [`RectifyError::CollinearCorners`],
    /// [`RectifyError::NotConvex`].
    ///
    /// ```
    /// use docam::rectify::{PageCorners, RectifyError};
    /// use nalgebra::Vector2;
    /// let v = Vector2::new;
    /// // BR, BL, TL, TR of a page in the image
    /// let corners = PageCorners::new([v(900.0, 700.0), v(120.0, 680.0), v(200.0, 90.0), v(850.0, 60.0)])?;
    /// assert_eq!(corners.sec6()[2], v(200.0, 90.0));
    /// // μ_2 and μ_3 swapped: the quadrilateral crosses itself
    /// let bowtie = PageCorners::new([v(900.0, 700.0), v(200.0, 90.0), v(120.0, 680.0), v(850.0, 60.0)]);
    /// assert_eq!(bowtie, Err(RectifyError::NotConvex));
    /// # Ok::<(), RectifyError>(())
    /// ```
    pub fn new(mu: [Vector2<f64>; 4]) -> Result<Self, RectifyError> {
        if let Some(i) = mu
            .iter()
            .position(|m| !(m.x.is_finite() && m.y.is_finite()))
        {
            return Err(RectifyError::NonFiniteCorner { index: i + 1 });
        }
        for [i, j, k] in [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]] {
            let (a, b) = (mu[j] - mu[i], mu[k] - mu[i]);
            if a.perp(&b).abs() <= COLLINEAR_TOLERANCE * a.norm() * b.norm() {
                return Err(RectifyError::CollinearCorners {
                    corners: [i + 1, j + 1, k + 1],
                });
            }
        }
        // Convex (and simple) in the order 1-2-3-4 iff the four turns have the same sign.
        let turns = [0, 1, 2, 3].map(|i| {
            let (a, b, c) = (mu[i], mu[(i + 1) % 4], mu[(i + 2) % 4]);
            (b - a).perp(&(c - b))
        });
        if !(turns.iter().all(|t| *t > 0.0) || turns.iter().all(|t| *t < 0.0)) {
            return Err(RectifyError::NotConvex);
        }
        Ok(Self { mu })
    }

    /// The corners in the report order of CONVENTIONS.md — top-left, top-right, bottom-right,
    /// bottom-left of the page as it is to appear in the output, going clockwise in the image —
    /// mapped to the Sec. 6.2 numbering as μ_1 = BR, μ_2 = BL, μ_3 = TL, μ_4 = TR. The page's
    /// width is then along TL–TR and BL–BR, its height along TR–BR and TL–BL, and the aspect of
    /// [`super::PagePose::aspect`] is height / width in that sense. Errors use the Sec. 6.2
    /// indices.
    ///
    /// Errors: as [`PageCorners::new`].
    ///
    /// ```
    /// use docam::rectify::PageCorners;
    /// use nalgebra::Vector2;
    /// let v = Vector2::new;
    /// let [tl, tr, br, bl] = [v(200.0, 90.0), v(850.0, 60.0), v(900.0, 700.0), v(120.0, 680.0)];
    /// let corners = PageCorners::from_report_order([tl, tr, br, bl])?;
    /// assert_eq!(*corners.sec6(), [br, bl, tl, tr]);
    /// assert_eq!(corners.report_order(), [tl, tr, br, bl]);
    /// # Ok::<(), docam::rectify::RectifyError>(())
    /// ```
    pub fn from_report_order(tl_tr_br_bl: [Vector2<f64>; 4]) -> Result<Self, RectifyError> {
        let [tl, tr, br, bl] = tl_tr_br_bl;
        Self::new([br, bl, tl, tr])
    }

    /// Four corners given in any order, put in the report order (CONVENTIONS.md): clockwise on
    /// the screen about their centroid, starting at the left end of the side nearest the top of
    /// the image ([`start_at_topmost_side`]), then validated as by [`PageCorners::new`].
    ///
    /// Errors: as [`PageCorners::new`]; a non-finite coordinate names its place in `points`
    /// (1 to 4).
    ///
    /// ```
    /// use docam::rectify::PageCorners;
    /// use nalgebra::Vector2;
    /// let v = Vector2::new;
    /// // a page rotated a little, corners given in a scrambled order
    /// let corners = PageCorners::from_points([v(95.0, 210.0), v(10.0, 20.0), v(205.0, 190.0), v(110.0, 5.0)])?;
    /// assert_eq!(corners.report_order(), [v(10.0, 20.0), v(110.0, 5.0), v(205.0, 190.0), v(95.0, 210.0)]);
    /// # Ok::<(), docam::rectify::RectifyError>(())
    /// ```
    pub fn from_points(points: [Vector2<f64>; 4]) -> Result<Self, RectifyError> {
        if let Some(i) = points
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(RectifyError::NonFiniteCorner { index: i + 1 });
        }
        let centre = points.iter().sum::<Vector2<f64>>() / 4.0;
        let mut clockwise = points;
        // With y down, increasing atan2 runs clockwise on the screen.
        clockwise.sort_by(|a, b| {
            let angle = |p: &Vector2<f64>| (p.y - centre.y).atan2(p.x - centre.x);
            angle(a).total_cmp(&angle(b))
        });
        Self::from_report_order(start_at_topmost_side(clockwise).0)
    }

    /// μ_1, …, μ_4 in the Sec. 6.2 numbering (image units).
    #[must_use]
    pub fn sec6(&self) -> &[Vector2<f64>; 4] {
        &self.mu
    }

    /// The corners in the report order TL, TR, BR, BL, i.e. μ_3, μ_4, μ_1, μ_2.
    #[must_use]
    pub fn report_order(&self) -> [Vector2<f64>; 4] {
        let [m1, m2, m3, m4] = self.mu;
        [m3, m4, m1, m2]
    }

    /// The similarity N = [[1/ℓ, 0, −c_x/ℓ], [0, 1/ℓ, −c_y/ℓ], [0, 0, 1]] taking the corners to
    /// a frame centred on their centroid c, with ℓ their RMS distance from it (> 0 for valid
    /// corners). Used only to condition the arithmetic: with μ' = P_N\[μ\] and K' = N K the rays
    /// K'^-1 H\[μ'\] = K^-1 H\[μ\] (Eq. 96) are unchanged.
    pub(crate) fn conditioning(&self) -> Matrix3<f64> {
        let c = self.mu.iter().sum::<Vector2<f64>>() / 4.0;
        let l = (self.mu.iter().map(|m| (m - c).norm_squared()).sum::<f64>() / 4.0).sqrt();
        Matrix3::new(
            1.0 / l,
            0.0,
            -c.x / l,
            0.0,
            1.0 / l,
            -c.y / l,
            0.0,
            0.0,
            1.0,
        )
    }
}

/// A quadrilateral whose corners run clockwise on the screen, rotated to start at the left end
/// of its topmost side: the side whose two corners have the smallest mean y (the first on a tie).
/// Also returns by how many places it was rotated: output corner k is input corner
/// (k + shift) mod 4. This is the rule of the report order (CONVENTIONS.md).
#[must_use]
pub fn start_at_topmost_side(q: [Vector2<f64>; 4]) -> ([Vector2<f64>; 4], usize) {
    let mut top = 0;
    let mut top_y = f64::INFINITY;
    for k in 0..4 {
        let y = q[k].y + q[(k + 1) % 4].y;
        if y < top_y {
            top_y = y;
            top = k;
        }
    }
    (std::array::from_fn(|i| q[(i + top) % 4]), top)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_order_starts_at_the_top_left_of_the_topmost_side() {
        // A square turned by 30° clockwise on the screen.
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let rot = |x: f64, y: f64| Vector2::new(c * x - s * y, s * x + c * y);
        let ordered = [
            rot(-1.0, -1.0),
            rot(1.0, -1.0),
            rot(1.0, 1.0),
            rot(-1.0, 1.0),
        ];
        for start in 0..4 {
            let q: [Vector2<f64>; 4] = std::array::from_fn(|i| ordered[(i + start) % 4]);
            assert_eq!(start_at_topmost_side(q), (ordered, (4 - start) % 4));
            let reversed = [q[3], q[2], q[1], q[0]];
            let corners = PageCorners::from_points(reversed).unwrap();
            assert_eq!(corners.report_order(), ordered);
        }
    }
}
