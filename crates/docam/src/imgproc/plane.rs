//! One-channel f32 images: luma, an area-average downscale, the Gaussian blur of
//! [`super::gaussian`] and bilinear sampling (pixel centres at integer coordinates,
//! CONVENTIONS.md).

use super::gaussian;
use super::luma::luma_row;
use crate::image::Image;
use nalgebra::Vector2;

/// A single-channel f32 image, rows top to bottom.
#[derive(Debug, Clone)]
pub(crate) struct Plane {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

impl Plane {
    /// Luma (BT.601) of grey, RGB or RGBA pixels, in grey levels 0–255.
    pub fn luma(image: &Image) -> Self {
        let (width, height) = (image.width() as usize, image.height() as usize);
        let mut data = vec![0f32; width * height];
        if width > 0 {
            for (y, row) in data.chunks_exact_mut(width).enumerate() {
                luma_row(image, y, row);
            }
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// The luma of `image` ([`Plane::luma`]) blurred ([`Plane::blur_with`]), converted a row at
    /// a time, in the buffer `into` (its contents replaced).
    pub fn luma_blurred(image: &Image, sigma: f32, scratch: &mut Vec<f32>, into: Vec<f32>) -> Self {
        let (width, height) = (image.width() as usize, image.height() as usize);
        let data = gaussian::blur_rows(width, height, sigma, scratch, into, |y, row| {
            luma_row(image, y, row)
        });
        Self {
            width,
            height,
            data,
        }
    }

    /// The value at integer pixel (x, y), 0 outside.
    #[inline]
    pub fn at(&self, x: usize, y: usize) -> f32 {
        if x < self.width && y < self.height {
            self.data[y * self.width + x]
        } else {
            0.0
        }
    }

    /// Bilinear value at p, `None` outside [0, w − 1] × [0, h − 1].
    pub fn sample(&self, p: &Vector2<f64>) -> Option<f32> {
        let (x, y) = (p.x, p.y);
        if !(x >= 0.0 && y >= 0.0 && x <= (self.width - 1) as f64 && y <= (self.height - 1) as f64)
        {
            return None;
        }
        let (x0, y0) = (x.floor() as usize, y.floor() as usize);
        let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
        let (x1, y1) = ((x0 + 1).min(self.width - 1), (y0 + 1).min(self.height - 1));
        let top = self.at(x0, y0) * (1.0 - fx) + self.at(x1, y0) * fx;
        let bottom = self.at(x0, y1) * (1.0 - fx) + self.at(x1, y1) * fx;
        Some(top * (1.0 - fy) + bottom * fy)
    }

    /// The area-average downscale by an integer factor (the last partial blocks dropped); pixel
    /// (x, y) of the result is centred on (f x + (f − 1)/2, f y + (f − 1)/2) of the original.
    pub fn downscale(&self, f: usize) -> Self {
        if f <= 1 {
            return self.clone();
        }
        let (width, height) = ((self.width / f).max(1), (self.height / f).max(1));
        let mut data = vec![0f32; width * height];
        let norm = 1.0 / (f * f) as f32;
        for (y, row) in data.chunks_exact_mut(width).enumerate() {
            for (x, v) in row.iter_mut().enumerate() {
                let mut s = 0.0;
                for yy in y * f..(y * f + f).min(self.height) {
                    let line = &self.data[yy * self.width..(yy + 1) * self.width];
                    s += line[x * f..(x * f + f).min(self.width)].iter().sum::<f32>();
                }
                *v = s * norm;
            }
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// A separable Gaussian blur of standard deviation `sigma` (pixels), edges clamped.
    pub fn blur(&self, sigma: f32) -> Self {
        self.blur_with(sigma, &mut Vec::new())
    }

    /// [`Plane::blur`] with its working rows in `scratch` (resized as needed), so that
    /// successive blurs of one image reuse one buffer.
    pub fn blur_with(&self, sigma: f32, scratch: &mut Vec<f32>) -> Self {
        let w = self.width;
        let data = gaussian::blur_rows(w, self.height, sigma, scratch, Vec::new(), |y, row| {
            row.copy_from_slice(&self.data[y * w..(y + 1) * w]);
        });
        Self {
            width: w,
            height: self.height,
            data,
        }
    }
}

impl Plane {
    /// The values of [`Plane::blur`]`(sigma)` at the pixels x0 ..= x1, y0 ..= y1 (inside the
    /// plane), row-major, computed from the neighbourhood only, with the same operations in the
    /// same order as the whole-plane blur (so the same values).
    pub fn blur_patch(
        &self,
        sigma: f32,
        (x0, x1): (usize, usize),
        (y0, y1): (usize, usize),
    ) -> Vec<f32> {
        let (w, h) = (self.width, self.height);
        let kernel = gaussian::kernel(sigma);
        let r = kernel.len() / 2;
        let (x1, y1) = (x1.min(w.saturating_sub(1)), y1.min(h.saturating_sub(1)));
        if w == 0 || h == 0 || x0 > x1 || y0 > y1 {
            return Vec::new();
        }
        // The horizontal pass at columns x0 ..= x1 of rows y0 − r ..= y1 + r (clamped).
        let horizontal = |yy: usize, x: usize| {
            let line = &self.data[yy * w..(yy + 1) * w];
            if w > 2 * r && (r..w - r).contains(&x) {
                let mut o = kernel[r] * line[x];
                for (j, &kj) in kernel[r + 1..].iter().enumerate() {
                    let d = j + 1;
                    o += kj * (line[x - d] + line[x + d]);
                }
                o
            } else {
                kernel
                    .iter()
                    .enumerate()
                    .map(|(k, kv)| kv * line[(x + k).saturating_sub(r).min(w - 1)])
                    .sum::<f32>()
            }
        };
        let top = y0.saturating_sub(r);
        let bottom = (y1 + r).min(h - 1);
        let cols = x1 - x0 + 1;
        let rows: Vec<f32> = (top..=bottom)
            .flat_map(|yy| (x0..=x1).map(move |x| (yy, x)))
            .map(|(yy, x)| horizontal(yy, x))
            .collect();
        let row = |yy: usize| &rows[(yy - top) * cols..(yy - top + 1) * cols];
        let mut out = Vec::with_capacity(cols * (y1 - y0 + 1));
        for y in y0..=y1 {
            for c in 0..cols {
                let mut o = kernel[r] * row(y)[c];
                for (j, &kj) in kernel[r + 1..].iter().enumerate() {
                    let d = j + 1;
                    o += kj * (row(y.saturating_sub(d))[c] + row((y + d).min(h - 1))[c]);
                }
                out.push(o);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_sampling_interpolates_and_refuses_outside() {
        let p = Plane {
            width: 2,
            height: 2,
            data: vec![0.0, 10.0, 20.0, 30.0],
        };
        assert_eq!(p.sample(&Vector2::new(0.5, 0.5)), Some(15.0));
        assert_eq!(p.sample(&Vector2::new(1.0, 1.0)), Some(30.0));
        assert_eq!(p.sample(&Vector2::new(1.01, 0.0)), None);
    }

    #[test]
    fn blur_equals_the_clamped_two_dimensional_convolution() {
        // Taller and shorter than the kernel (σ = 1.5: 11 taps), so that the ring of rows
        // wraps and the clamped edges overlap.
        for (w, h) in [(13usize, 40usize), (9, 7), (3, 2)] {
            let p = Plane {
                width: w,
                height: h,
                data: (0..w * h)
                    .map(|i| ((i * 37 + i / w * 11) % 23) as f32)
                    .collect(),
            };
            let k = gaussian::kernel(1.5);
            let r = (k.len() / 2) as isize;
            let clamp = |v: isize, n: usize| v.clamp(0, n as isize - 1) as usize;
            let blurred = p.blur(1.5);
            for y in 0..h {
                for x in 0..w {
                    let mut want = 0.0;
                    for (i, ky) in k.iter().enumerate() {
                        for (j, kx) in k.iter().enumerate() {
                            let yy = clamp(y as isize + i as isize - r, h);
                            let xx = clamp(x as isize + j as isize - r, w);
                            want += ky * kx * p.data[yy * w + xx];
                        }
                    }
                    let got = blurred.data[y * w + x];
                    assert!(
                        (got - want).abs() < 1e-4,
                        "{w}×{h} at ({x}, {y}): {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_blurred_patch_has_the_values_of_the_whole_blur() {
        let (w, h) = (23usize, 19usize);
        let p = Plane {
            width: w,
            height: h,
            data: (0..w * h)
                .map(|i| ((i * 53 + i / w * 7) % 31) as f32)
                .collect(),
        };
        let whole = p.blur(2.08);
        // Inside, and over the clamped edges (radius 7).
        for ((x0, x1), (y0, y1)) in [((5, 12), (6, 11)), ((0, 3), (0, 4)), ((19, 22), (14, 18))] {
            let patch = p.blur_patch(2.08, (x0, x1), (y0, y1));
            let want: Vec<f32> = (y0..=y1)
                .flat_map(|y| (x0..=x1).map(move |x| (x, y)))
                .map(|(x, y)| whole.data[y * w + x])
                .collect();
            assert_eq!(patch, want);
        }
    }

    #[test]
    fn luma_of_rgb_is_the_bt601_weighting_and_its_blur_the_blur_of_the_luma() {
        use crate::image::PixelFormat;
        let image = Image::from_fn(11, 6, PixelFormat::Rgb, |x, y, p| {
            p.copy_from_slice(&[(x * 20) as u8, (y * 40) as u8, ((x + y) * 9) as u8]);
        })
        .unwrap();
        let luma = Plane::luma(&image);
        let want = 0.299 * 60.0 + 0.587 * 80.0 + 0.114 * 45.0;
        assert!((luma.data[2 * 11 + 3] - want).abs() < 1e-4);
        let direct = Plane::luma_blurred(&image, 1.2, &mut Vec::new(), vec![7.0; 3]);
        assert_eq!(direct.data, luma.blur(1.2).data);
    }

    #[test]
    fn blur_keeps_a_constant_plane_constant() {
        let p = Plane {
            width: 7,
            height: 5,
            data: vec![3.0; 35],
        };
        assert!(p.blur(1.5).data.iter().all(|v| (v - 3.0).abs() < 1e-5));
        assert_eq!(p.downscale(2).width, 3);
    }
}
