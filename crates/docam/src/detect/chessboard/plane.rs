//! The grey planes the detector works on: luma in f32, an area-average downscale, a separable
//! Gaussian blur and bilinear sampling (pixel centres at integer coordinates, DESIGN.md).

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
        let c = image.channels();
        let data = image
            .data()
            .chunks_exact(c)
            .map(|p| match p {
                [g] => f32::from(*g),
                [r, g, b, ..] => {
                    0.299 * f32::from(*r) + 0.587 * f32::from(*g) + 0.114 * f32::from(*b)
                }
                _ => 0.0,
            })
            .collect();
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
        let kernel = gaussian_kernel(sigma);
        let r = kernel.len() / 2;
        let (w, h) = (self.width, self.height);
        let mut tmp = vec![0f32; w * h];
        for (line, out) in self.data.chunks_exact(w).zip(tmp.chunks_exact_mut(w)) {
            let clamped = |x: usize| {
                kernel
                    .iter()
                    .enumerate()
                    .map(|(k, kv)| kv * line[(x + k).saturating_sub(r).min(w - 1)])
                    .sum::<f32>()
            };
            if w > 2 * r {
                for x in (0..r).chain(w - r..w) {
                    out[x] = clamped(x);
                }
                // Tap by tap over the whole row (vectorizes, unlike a dot product per pixel).
                let inner = &mut out[r..w - r];
                inner.fill(0.0);
                for (k, kv) in kernel.iter().enumerate() {
                    for (o, v) in inner.iter_mut().zip(&line[k..k + w - 2 * r]) {
                        *o += kv * v;
                    }
                }
            } else {
                for (x, o) in out.iter_mut().enumerate() {
                    *o = clamped(x);
                }
            }
        }
        let mut data = vec![0f32; w * h];
        for y in 0..h {
            for (k, kv) in kernel.iter().enumerate() {
                let yy = (y + k).saturating_sub(r).min(h - 1);
                let src = &tmp[yy * w..(yy + 1) * w];
                for (d, s) in data[y * w..(y + 1) * w].iter_mut().zip(src) {
                    *d += kv * s;
                }
            }
        }
        Self {
            width: w,
            height: h,
            data,
        }
    }
}

/// A normalized Gaussian kernel of radius ⌈3σ⌉.
fn gaussian_kernel(sigma: f32) -> Vec<f32> {
    let r = (3.0 * sigma).ceil().max(1.0) as i32;
    let mut k: Vec<f32> = (-r..=r)
        .map(|i| (-(i * i) as f32 / (2.0 * sigma * sigma)).exp())
        .collect();
    let s: f32 = k.iter().sum();
    k.iter_mut().for_each(|v| *v /= s);
    k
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
