//! Growing a grid of x-corners from a seed (see the module documentation of
//! [`super`], steps 3–4).

use super::response::Response;
use crate::estimate::dlt_normalized;
use crate::imgproc::Plane;
use nalgebra::{Matrix3, Vector2};

/// A rectangular grid of corners found so far, row-major, with the colour of its cells: cell
/// (i, j) lies between corner rows i, i + 1 and columns j, j + 1 (i, j = −1 or rows − 1 /
/// cols − 1 for the ring of squares round the inner corners).
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub rows: usize,
    pub cols: usize,
    pub pts: Vec<Vector2<f64>>,
    /// Whether cell (0, 0) is white (lighter than its neighbours).
    pub white00: bool,
}

impl Grid {
    pub fn get(&self, i: usize, j: usize) -> Vector2<f64> {
        self.pts[i * self.cols + j]
    }

    /// Whether cell (i, j) is white.
    pub fn cell_white(&self, i: isize, j: isize) -> bool {
        ((i + j).rem_euclid(2) == 0) == self.white00
    }

    pub fn transpose(&self) -> Grid {
        let mut pts = Vec::with_capacity(self.pts.len());
        for j in 0..self.cols {
            for i in 0..self.rows {
                pts.push(self.get(i, j));
            }
        }
        Grid {
            rows: self.cols,
            cols: self.rows,
            pts,
            white00: self.white00,
        }
    }

    pub fn flip_rows(&self) -> Grid {
        let mut pts = Vec::with_capacity(self.pts.len());
        for i in (0..self.rows).rev() {
            for j in 0..self.cols {
                pts.push(self.get(i, j));
            }
        }
        Grid {
            rows: self.rows,
            cols: self.cols,
            pts,
            white00: self.cell_white(self.rows as isize - 2, 0),
        }
    }

    /// The homography from grid indices (column j, row i) to the image, fitted to the corners
    /// within two rows and columns of (i, j) clamped into the grid.
    fn local_h(&self, i: isize, j: isize) -> Option<Matrix3<f64>> {
        let ci = i.clamp(0, self.rows as isize - 1);
        let cj = j.clamp(0, self.cols as isize - 1);
        let (mut src, mut dst) = (Vec::with_capacity(25), Vec::with_capacity(25));
        for r in (ci - 2).max(0)..=(ci + 2).min(self.rows as isize - 1) {
            for c in (cj - 2).max(0)..=(cj + 2).min(self.cols as isize - 1) {
                src.push(Vector2::new(c as f64, r as f64));
                dst.push(self.get(r as usize, c as usize));
            }
        }
        dlt_normalized(&src, &dst).ok()
    }
}

/// The image position of grid index (column x, row y) under `h`.
fn at(h: &Matrix3<f64>, x: f64, y: f64) -> Option<Vector2<f64>> {
    hom::project(h, &Vector2::new(x, y))
}

/// The searches of steps 3–4 on one working image.
pub(crate) struct Finder<'a> {
    /// The blurred working plane the colours of cells are read from.
    pub plane: &'a Plane,
    pub response: &'a Response,
    /// The smallest white − black difference of a corner's cells (grey levels).
    pub min_contrast: f32,
    /// The smallest saddle response of a corner (grey levels).
    pub min_response: f32,
}

/// A neighbour is searched within this fraction of the grid step of its predicted position.
const SNAP: f64 = 0.3;
/// The seed's neighbours are taken among candidates of at least this fraction of its response.
const NEIGHBOUR_RESPONSE: f32 = 0.25;
/// Each of a corner's white cells must be lighter than each of its black cells by this fraction
/// of the corner's contrast.
const SEPARATION: f32 = 0.3;

impl Finder<'_> {
    /// The mean grey of the quadrant (di, dj) ∈ {−1, 1}² of corner (i, j): three points of the
    /// cell there, within 0.4 of a square of the corner (grid offsets (0.3, 0.3), (0.4, 0.25),
    /// (0.25, 0.4)), so a square of the ring partly out of view still counts; `None` when a
    /// sample is outside the image.
    fn quadrant(&self, h: &Matrix3<f64>, i: isize, j: isize, di: f64, dj: f64) -> Option<f32> {
        let mut s = 0.0;
        for (a, b) in [(0.3, 0.3), (0.4, 0.25), (0.25, 0.4)] {
            s += self
                .plane
                .sample(&at(h, j as f64 + dj * a, i as f64 + di * b)?)?;
        }
        Some(s / 3.0)
    }

    /// The contrast of corner (i, j) if its four cells alternate as a checkerboard's with
    /// cell (i, j) white when `white` (each white cell lighter than each black one by
    /// [`SEPARATION`] of the mean difference, the mean difference at least `min_contrast`).
    fn x_test(&self, h: &Matrix3<f64>, i: isize, j: isize, white: bool) -> Option<f32> {
        // Cells (i − 1, j − 1) and (i, j) on one diagonal, (i − 1, j) and (i, j − 1) on the other.
        let diag = [
            self.quadrant(h, i, j, -1.0, -1.0)?,
            self.quadrant(h, i, j, 1.0, 1.0)?,
        ];
        let anti = [
            self.quadrant(h, i, j, -1.0, 1.0)?,
            self.quadrant(h, i, j, 1.0, -1.0)?,
        ];
        let (w, b) = if white { (diag, anti) } else { (anti, diag) };
        let contrast = 0.5 * (w[0] + w[1] - b[0] - b[1]);
        let ok = contrast >= self.min_contrast
            && w[0].min(w[1]) - b[0].max(b[1]) >= SEPARATION * contrast;
        ok.then_some(contrast)
    }

    /// A 3 × 3 grid centred on the candidate `s` (of response `rs`), its steps taken from the
    /// nearest candidates.
    pub fn seed(
        &self,
        (s, rs): (Vector2<f64>, f32),
        candidates: &[(Vector2<f64>, f32)],
    ) -> Option<Grid> {
        let mut near: Vec<(f64, Vector2<f64>)> = candidates
            .iter()
            .filter_map(|&(p, r)| {
                let d = (p - s).norm();
                (d > 3.0 && r >= NEIGHBOUR_RESPONSE * rs).then_some((d, p))
            })
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        near.truncate(10);
        for (ai, &(lu, a)) in near.iter().enumerate().take(4) {
            let u = a - s;
            for (bi, &(lv, b)) in near.iter().enumerate() {
                let v = b - s;
                if bi == ai || lv < 0.5 * lu || lv > 2.0 * lu || (u.dot(&v) / (lu * lv)).abs() > 0.6
                {
                    continue;
                }
                if let Some(g) = self.try_seed(s, u, v) {
                    return Some(g);
                }
            }
        }
        None
    }

    fn try_seed(&self, s: Vector2<f64>, u: Vector2<f64>, v: Vector2<f64>) -> Option<Grid> {
        let radius = SNAP * u.norm().min(v.norm());
        let mut pts = Vec::with_capacity(9);
        for r in -1..=1 {
            for c in -1..=1 {
                let pred = s + f64::from(c) * u + f64::from(r) * v;
                let (p, resp) = self.response.best_near(&pred, radius)?;
                if resp < self.min_response {
                    return None;
                }
                pts.push(p);
            }
        }
        let mut grid = Grid {
            rows: 3,
            cols: 3,
            pts,
            white00: true,
        };
        let h = grid.local_h(1, 1)?;
        for i in 0..3 {
            for j in 0..3 {
                let fit = at(&h, j as f64, i as f64)?;
                if (fit - grid.get(i, j)).norm() > 0.5 * radius {
                    return None;
                }
            }
        }
        grid.white00 = if self.x_test(&h, 1, 1, true).is_some() {
            true
        } else if self.x_test(&h, 1, 1, false).is_some() {
            false
        } else {
            return None;
        };
        for i in 0..3 {
            for j in 0..3 {
                self.x_test(&h, i, j, grid.cell_white(i, j))?;
            }
        }
        Some(grid)
    }

    /// The grid with one more row at the bottom, if every corner of it is found.
    fn extend_bottom(&self, g: &Grid, min_response: f32) -> Option<Grid> {
        let i = g.rows as isize;
        let mut row = Vec::with_capacity(g.cols);
        for j in 0..g.cols {
            let h = g.local_h(i, j as isize)?;
            let pred = at(&h, j as f64, i as f64)?;
            let step = (pred - g.get(g.rows - 1, j)).norm();
            if step < 3.0 {
                return None;
            }
            let (q, resp) = self.response.best_near(&pred, SNAP * step)?;
            if resp < min_response {
                return None;
            }
            let white = g.cell_white(i, j as isize);
            self.x_test(&h, i, j as isize, white)?;
            row.push(q);
        }
        let mut pts = g.pts.clone();
        pts.extend(row);
        Some(Grid {
            rows: g.rows + 1,
            cols: g.cols,
            pts,
            white00: g.white00,
        })
    }

    /// Grows the grid a row or a column at a time on any side while every new corner is found,
    /// until neither dimension can grow or one exceeds `cap`.
    pub fn grow(&self, mut g: Grid, cap: usize) -> Grid {
        let mut responses: Vec<f32> = g
            .pts
            .iter()
            .map(|p| self.response.at(p.x.round() as isize, p.y.round() as isize))
            .collect();
        responses.sort_by(f32::total_cmp);
        let median = responses.get(responses.len() / 2).copied().unwrap_or(0.0);
        let min_response = self.min_response.max(0.15 * median);
        loop {
            let mut grew = false;
            for side in 0..4 {
                if g.rows > cap || g.cols > cap {
                    return g;
                }
                let t = match side {
                    0 => Some(g.clone()),
                    1 => Some(g.flip_rows()),
                    2 => Some(g.transpose()),
                    _ => Some(g.transpose().flip_rows()),
                };
                let Some(ext) = t.and_then(|t| self.extend_bottom(&t, min_response)) else {
                    continue;
                };
                g = match side {
                    0 => ext,
                    1 => ext.flip_rows(),
                    2 => ext.transpose(),
                    _ => ext.flip_rows().transpose(),
                };
                grew = true;
            }
            if !grew {
                return g;
            }
        }
    }
}
