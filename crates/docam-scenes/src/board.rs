//! Synthetic chessboard photos with exact ground-truth corners, for the chessboard detector's
//! tests.
//!
//! A board of (columns + 1) × (rows + 1) squares of side 1 (board units) has its inner corner
//! (row r, column c) at board point (c, r) — the order and frame of
//! `docam::detect::chessboard::board_points` with square = 1. Square (i, j) (i = ⌊x⌋ + 1,
//! j = ⌊y⌋ + 1, from 0) is black when i + j is even, so the corner squares at board (−1, −1)
//! and the cell between the first four inner corners are black. Round the squares lies a white
//! margin, round that the background. [`BoardRender::homography`] maps board points to
//! undistorted image pixels; an optional radial distortion (the division model about the image
//! centre) bends them. The renderer supersamples each pixel (edges antialiased), multiplies by a
//! linear light gradient, blurs with a Gaussian and adds Gaussian noise, in that order.
//!
//! ```
//! use docam_scenes::board::BoardRender;
//! let board = BoardRender::looking_at(9, 6, 320, 240, 20.0, 30.0, 40.0, 10.0)?;
//! let image = board.render()?;
//! let corners = board.corners()?;
//! assert_eq!(corners.len(), 54);
//! assert_eq!((image.width(), image.height()), (320, 240));
//! # Ok::<(), docam_scenes::SceneError>(())
//! ```

use crate::SceneError;
use crate::random::Draw;
use docam::image::{Image, PixelFormat};
use nalgebra::{Matrix3, Rotation3, Unit, Vector2, Vector3};

/// A chessboard photo to render (all fields public; [`BoardRender::new`] and
/// [`BoardRender::looking_at`] fill in the defaults documented per field).
#[derive(Debug, Clone, PartialEq)]
pub struct BoardRender {
    /// Inner corners along a row.
    pub columns: u32,
    /// Rows of inner corners.
    pub rows: u32,
    /// Image width (pixels).
    pub width: u32,
    /// Image height (pixels).
    pub height: u32,
    /// Board units (square = 1) to undistorted image pixels (CONVENTIONS.md pixel convention).
    pub homography: Matrix3<f64>,
    /// Width of the white margin round the squares (squares; default 0.7).
    pub margin: f64,
    /// Grey of black squares, white squares and margin, and the background beyond (0–255;
    /// defaults 30, 220, 90).
    pub black: f64,
    /// See [`BoardRender::black`].
    pub white: f64,
    /// See [`BoardRender::black`].
    pub background: f64,
    /// Light falls linearly across the image: grey × (1 + gradient · (x / width − ½)) (default
    /// 0, in [−1.5, 1.5]).
    pub light_gradient: f64,
    /// Gaussian blur after sampling (pixels; default 0 = none).
    pub blur_sigma: f64,
    /// Standard deviation of additive Gaussian noise (grey levels; default 0).
    pub noise_sigma: f64,
    /// Division-model distortion k: an image point p_d shows the undistorted point
    /// c + (p_d − c) / (1 + k |p_d − c|² / R²), c the image centre, R half its diagonal
    /// (default 0; negative for barrel distortion; |k| ≤ 0.5).
    pub distortion: f64,
    /// Samples per pixel along each axis (default 4, 1 to 16).
    pub supersample: u32,
    /// The noise seed (default 1).
    pub seed: u64,
}

impl BoardRender {
    /// A board seen through `homography`, with the defaults.
    #[must_use]
    pub fn new(columns: u32, rows: u32, width: u32, height: u32, homography: Matrix3<f64>) -> Self {
        Self {
            columns,
            rows,
            width,
            height,
            homography,
            margin: 0.7,
            black: 30.0,
            white: 220.0,
            background: 90.0,
            light_gradient: 0.0,
            blur_sigma: 0.0,
            noise_sigma: 0.0,
            distortion: 0.0,
            supersample: 4,
            seed: 1,
        }
    }

    /// A board centred in the image, seen by a pinhole camera of focal length = image width
    /// (pixels) and principal point at the centre: its centre square `square_px` pixels wide
    /// when not tilted, turned in its plane by `roll_deg` (clockwise on the screen), then tilted
    /// by `tilt_deg` about the in-plane axis at `tilt_axis_deg` from the image x axis.
    ///
    /// # Errors
    /// [`SceneError::InvalidOptions`] for a non-positive size or square, or a tilt of 85° or more.
    #[allow(clippy::too_many_arguments)]
    pub fn looking_at(
        columns: u32,
        rows: u32,
        width: u32,
        height: u32,
        square_px: f64,
        roll_deg: f64,
        tilt_deg: f64,
        tilt_axis_deg: f64,
    ) -> Result<Self, SceneError> {
        if columns == 0
            || rows == 0
            || width == 0
            || height == 0
            || !square_px.is_finite()
            || square_px <= 0.0
        {
            return Err(SceneError::InvalidOptions(
                "board sizes and square must be positive",
            ));
        }
        if !tilt_deg.is_finite() || tilt_deg.abs() >= 85.0 {
            return Err(SceneError::InvalidOptions("tilt must be under 85°"));
        }
        let f = f64::from(width);
        let (cx, cy) = (
            (f64::from(width) - 1.0) / 2.0,
            (f64::from(height) - 1.0) / 2.0,
        );
        let k = Matrix3::new(f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0);
        let a = tilt_axis_deg.to_radians();
        let axis = Unit::new_normalize(Vector3::new(a.cos(), a.sin(), 0.0));
        let r = Rotation3::from_axis_angle(&axis, tilt_deg.to_radians())
            * Rotation3::from_axis_angle(&Vector3::z_axis(), roll_deg.to_radians());
        let m = r.matrix();
        let d = f / square_px;
        let rt = Matrix3::from_columns(&[
            m.column(0).into(),
            m.column(1).into(),
            Vector3::new(0.0, 0.0, d),
        ]);
        let centre = Matrix3::new(
            1.0,
            0.0,
            -(f64::from(columns) - 1.0) / 2.0,
            0.0,
            1.0,
            -(f64::from(rows) - 1.0) / 2.0,
            0.0,
            0.0,
            1.0,
        );
        Ok(Self::new(columns, rows, width, height, k * rt * centre))
    }

    fn centre_and_radius(&self) -> (Vector2<f64>, f64) {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let c = Vector2::new((w - 1.0) / 2.0, (h - 1.0) / 2.0);
        (c, 0.5 * (w * w + h * h).sqrt())
    }

    /// The undistorted position shown at image point `p` (division model).
    fn undistort(&self, p: Vector2<f64>) -> Vector2<f64> {
        let (c, r) = self.centre_and_radius();
        let d = p - c;
        c + d / (1.0 + self.distortion * d.norm_squared() / (r * r))
    }

    /// The exact inner corners in image pixels, row-major: corner (r, c) at index
    /// r · columns + c.
    ///
    /// # Errors
    /// [`SceneError::PageNotInView`] when a corner is behind the camera or the distortion
    /// cannot be inverted there.
    pub fn corners(&self) -> Result<Vec<Vector2<f64>>, SceneError> {
        let (c, radius) = self.centre_and_radius();
        let mut out = Vec::with_capacity(self.columns as usize * self.rows as usize);
        for r in 0..self.rows {
            for col in 0..self.columns {
                let q = self.homography * Vector3::new(f64::from(col), f64::from(r), 1.0);
                if q.z.is_nan() || q.z <= 0.0 {
                    return Err(SceneError::PageNotInView);
                }
                let u = Vector2::new(q.x / q.z, q.y / q.z);
                let du = (u - c).norm() / radius;
                // Solve ρ_d / (1 + k ρ_d²) = ρ_u for ρ_d by Newton from ρ_u.
                let mut rd = du;
                for _ in 0..50 {
                    let g = rd / (1.0 + self.distortion * rd * rd) - du;
                    let dg = (1.0 - self.distortion * rd * rd)
                        / (1.0 + self.distortion * rd * rd).powi(2);
                    if dg.abs() < 1e-12 {
                        return Err(SceneError::PageNotInView);
                    }
                    rd -= g / dg;
                }
                let p = if du > 0.0 { c + (u - c) * (rd / du) } else { u };
                out.push(p);
            }
        }
        Ok(out)
    }

    /// The grey at board point b.
    fn board_grey(&self, b: Vector2<f64>) -> f64 {
        let (cols, rows) = (f64::from(self.columns), f64::from(self.rows));
        let inside =
            |lo: f64, hi: f64| b.x >= lo && b.x < cols + hi && b.y >= lo && b.y < rows + hi;
        if inside(-1.0, 0.0) {
            let (i, j) = (b.x.floor() as i64 + 1, b.y.floor() as i64 + 1);
            if (i + j) % 2 == 0 {
                self.black
            } else {
                self.white
            }
        } else if inside(-1.0 - self.margin, self.margin) {
            self.white
        } else {
            self.background
        }
    }

    /// The photo, 8-bit grey.
    ///
    /// # Errors
    /// [`SceneError::InvalidOptions`] for parameters outside their ranges or a homography
    /// without inverse; [`SceneError::Image`] for an impossible size.
    pub fn render(&self) -> Result<Image, SceneError> {
        let bad = SceneError::InvalidOptions;
        if !(1..=16).contains(&self.supersample) {
            return Err(bad("supersample must be 1 to 16"));
        }
        if u64::from(self.width) * u64::from(self.height) > crate::MAX_PIXELS {
            return Err(bad(
                "the image may have at most MAX_PIXELS (100 megapixels)",
            ));
        }
        let finite = [
            self.black,
            self.white,
            self.background,
            self.margin,
            self.blur_sigma,
            self.noise_sigma,
        ];
        if finite.iter().any(|v| !v.is_finite())
            || self.margin < 0.0
            || self.blur_sigma < 0.0
            || self.noise_sigma < 0.0
        {
            return Err(bad(
                "board greys, margin, blur and noise must be finite and not negative",
            ));
        }
        let (lg, k) = (self.light_gradient, self.distortion);
        if !lg.is_finite() || lg.abs() > 1.5 || !k.is_finite() || k.abs() > 0.5 {
            return Err(bad(
                "light gradient in [-1.5, 1.5], distortion in [-0.5, 0.5]",
            ));
        }
        let inv = self
            .homography
            .try_inverse()
            .ok_or(bad("the homography has no inverse"))?;
        let (w, h) = (self.width as usize, self.height as usize);
        let n = self.supersample;
        let mut plane = vec![0f64; w * h];
        for (y, row) in plane.chunks_exact_mut(w).enumerate() {
            for (x, v) in row.iter_mut().enumerate() {
                let mut s = 0.0;
                for a in 0..n {
                    for b in 0..n {
                        let p = Vector2::new(
                            x as f64 - 0.5 + (f64::from(b) + 0.5) / f64::from(n),
                            y as f64 - 0.5 + (f64::from(a) + 0.5) / f64::from(n),
                        );
                        let u = self.undistort(p);
                        let q = inv * Vector3::new(u.x, u.y, 1.0);
                        s += if q.z > 0.0 {
                            self.board_grey(Vector2::new(q.x / q.z, q.y / q.z))
                        } else {
                            self.background
                        };
                    }
                }
                let light = 1.0 + self.light_gradient * (x as f64 / w as f64 - 0.5);
                *v = s / f64::from(n * n) * light;
            }
        }
        if self.blur_sigma > 0.0 {
            blur(&mut plane, w, h, self.blur_sigma);
        }
        let mut draw = Draw::new(self.seed);
        let data = plane
            .iter()
            .map(|v| {
                let noise = if self.noise_sigma > 0.0 {
                    // Box–Muller.
                    let u1 = draw.uniform(f64::MIN_POSITIVE, 1.0);
                    let u2 = draw.uniform(0.0, 1.0);
                    self.noise_sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
                } else {
                    0.0
                };
                (v + noise).round().clamp(0.0, 255.0) as u8
            })
            .collect();
        Ok(Image::from_vec(
            self.width,
            self.height,
            PixelFormat::Gray,
            data,
        )?)
    }
}

/// A separable Gaussian blur of `sigma` pixels, edges clamped.
fn blur(plane: &mut [f64], w: usize, h: usize, sigma: f64) {
    let r = (3.0 * sigma).ceil() as isize;
    let mut k: Vec<f64> = (-r..=r)
        .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let s: f64 = k.iter().sum();
    k.iter_mut().for_each(|v| *v /= s);
    let clamp = |i: isize, n: usize| i.clamp(0, n as isize - 1) as usize;
    let mut tmp = vec![0f64; w * h];
    for y in 0..h {
        for x in 0..w {
            tmp[y * w + x] = (-r..=r)
                .zip(&k)
                .map(|(d, kv)| kv * plane[y * w + clamp(x as isize + d, w)])
                .sum();
        }
    }
    for y in 0..h {
        for x in 0..w {
            plane[y * w + x] = (-r..=r)
                .zip(&k)
                .map(|(d, kv)| kv * tmp[clamp(y as isize + d, h) * w + x])
                .sum();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distorted_corners_map_back_through_the_division_model_to_the_homography() {
        let mut b = BoardRender::looking_at(9, 6, 640, 480, 40.0, 20.0, 30.0, 10.0).unwrap();
        b.distortion = -0.2;
        for (k, p) in b.corners().unwrap().iter().enumerate() {
            let (r, c) = ((k / 9) as f64, (k % 9) as f64);
            let q = b.homography * Vector3::new(c, r, 1.0);
            let want = Vector2::new(q.x / q.z, q.y / q.z);
            assert!((b.undistort(*p) - want).norm() < 1e-9, "corner {k}");
        }
    }

    #[test]
    fn the_first_cell_is_black_and_its_neighbours_white() {
        let b = BoardRender::looking_at(9, 6, 640, 480, 40.0, 0.0, 0.0, 0.0).unwrap();
        let img = b.render().unwrap();
        let c = b.corners().unwrap();
        let grey = |k: [usize; 4]| {
            let m = k.iter().map(|&i| c[i]).sum::<Vector2<f64>>() / 4.0;
            img.pixel(m.x.round() as u32, m.y.round() as u32).unwrap()[0]
        };
        assert_eq!(grey([0, 1, 9, 10]), 30);
        assert_eq!(grey([1, 2, 10, 11]), 220);
        assert_eq!(grey([9, 10, 18, 19]), 220);
    }
}
