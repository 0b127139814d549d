//! Integral images (summed-area tables) of a grey image: the sum and the sum of squares over any
//! axis-aligned rectangle in four lookups (F. Crow, SIGGRAPH 1984; Viola & Jones 2001).
//!
//! The tables hold the running sums modulo 2³² (values) and 2⁶⁴ (squares), with wrapping
//! arithmetic. A rectangle's sum is the difference of four entries, and modular differences are
//! exact whenever the true result fits the modulus: the sum of a window of n pixels is at most
//! 255 n, exact for every window of fewer than 2³² / 255 = 16 843 009 pixels; the sum of squares
//! for fewer than 2⁶⁴ / 255² pixels (every image). So the tables cost 12 bytes a pixel and any
//! page size works.

use super::EnhanceError;
use crate::image::Image;

/// The sums over one window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WindowSums {
    /// The number of pixels in the window.
    pub count: u32,
    /// Σ v over the window.
    pub sum: u32,
    /// Σ v² over the window.
    pub sum_sq: u64,
}

/// The summed-area tables of a grey image (see the module docs).
///
/// ```
/// use docam::enhance::IntegralImage;
/// use docam::image::{Image, PixelFormat};
/// let img = Image::from_vec(3, 2, PixelFormat::Gray, vec![1, 2, 3, 4, 5, 6])?;
/// let ii = IntegralImage::new(&img)?;
/// let s = ii.window(1, 0, 3, 2); // columns 1..3, rows 0..2: 2, 3, 5, 6
/// assert_eq!((s.count, s.sum, s.sum_sq), (4, 16, 74));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct IntegralImage {
    width: usize,
    height: usize,
    /// (width + 1) × (height + 1) entries; entry (x, y) is the sum over [0, x) × [0, y).
    sum: Vec<u32>,
    sum_sq: Vec<u64>,
}

impl IntegralImage {
    /// The tables of a grey image.
    ///
    /// # Errors
    /// [`EnhanceError::NotGray`] for an image with more than one channel.
    pub fn new(image: &Image) -> Result<Self, EnhanceError> {
        if image.channels() != 1 {
            return Err(EnhanceError::NotGray(image.format()));
        }
        let (w, h) = (image.width() as usize, image.height() as usize);
        let stride = w + 1;
        let mut sum = vec![0u32; stride * (h + 1)];
        let mut sum_sq = vec![0u64; stride * (h + 1)];
        for (y, row) in image.data().chunks_exact(w).enumerate() {
            let (above, below) = sum.split_at_mut((y + 1) * stride);
            let (above_sq, below_sq) = sum_sq.split_at_mut((y + 1) * stride);
            let prev = &above[y * stride..];
            let prev_sq = &above_sq[y * stride..];
            let (mut run, mut run_sq) = (0u32, 0u64);
            for (x, &v) in row.iter().enumerate() {
                run = run.wrapping_add(u32::from(v));
                run_sq = run_sq.wrapping_add(u64::from(v) * u64::from(v));
                below[x + 1] = prev[x + 1].wrapping_add(run);
                below_sq[x + 1] = prev_sq[x + 1].wrapping_add(run_sq);
            }
        }
        Ok(Self {
            width: w,
            height: h,
            sum,
            sum_sq,
        })
    }

    /// The image's width (pixels).
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// The image's height (pixels).
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The sums over columns [x0, x1) and rows [y0, y1), clipped to the image (an empty window
    /// gives zeros). Exact for windows of fewer than 16 843 009 pixels (module docs).
    #[must_use]
    pub fn window(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> WindowSums {
        let (x1, y1) = (x1.min(self.width), y1.min(self.height));
        let (x0, y0) = (x0.min(x1), y0.min(y1));
        let s = self.width + 1;
        let (a, b, c, d) = (y0 * s + x0, y0 * s + x1, y1 * s + x0, y1 * s + x1);
        let sum = self.sum[d]
            .wrapping_sub(self.sum[b])
            .wrapping_sub(self.sum[c])
            .wrapping_add(self.sum[a]);
        let sum_sq = self.sum_sq[d]
            .wrapping_sub(self.sum_sq[b])
            .wrapping_sub(self.sum_sq[c])
            .wrapping_add(self.sum_sq[a]);
        WindowSums {
            count: ((x1 - x0) * (y1 - y0)) as u32,
            sum,
            sum_sq,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::PixelFormat;

    #[test]
    fn window_sums_equal_the_brute_force_sums_everywhere() {
        let (w, h) = (23u32, 17u32);
        let img = Image::from_fn(w, h, PixelFormat::Gray, |x, y, p| {
            p[0] = ((x * 97 + y * 31 + x * y * 7) % 256) as u8
        })
        .unwrap();
        let ii = IntegralImage::new(&img).unwrap();
        for (x0, y0, x1, y1) in [
            (0, 0, 23, 17),
            (3, 4, 9, 15),
            (22, 16, 23, 17),
            (5, 5, 5, 9),
            (10, 2, 40, 40),
        ] {
            let (mut sum, mut sq, mut n) = (0u64, 0u64, 0u32);
            for y in y0..y1.min(h) {
                for x in x0..x1.min(w) {
                    let v = u64::from(img.pixel(x, y).unwrap()[0]);
                    sum += v;
                    sq += v * v;
                    n += 1;
                }
            }
            let got = ii.window(x0 as usize, y0 as usize, x1 as usize, y1 as usize);
            assert_eq!(
                (got.count, u64::from(got.sum), got.sum_sq),
                (n, sum, sq),
                "{x0},{y0}..{x1},{y1}"
            );
        }
    }

    #[test]
    fn sums_stay_exact_after_the_running_total_wraps_around() {
        // 5000 × 4000 pixels of 255: the table's total, 5.1e9, exceeds 2^32.
        let img = Image::filled(5000, 4000, PixelFormat::Gray, &[255]).unwrap();
        let ii = IntegralImage::new(&img).unwrap();
        let corner = ii.window(4900, 3900, 5000, 4000);
        assert_eq!(
            (corner.count, corner.sum, corner.sum_sq),
            (10_000, 2_550_000, 650_250_000)
        );
        let big = ii.window(0, 0, 4000, 4000);
        assert_eq!(big.sum_sq, 16_000_000 * 65_025);
    }

    #[test]
    fn colour_images_are_refused() {
        let img = Image::new(2, 2, PixelFormat::Rgb).unwrap();
        assert!(matches!(
            IntegralImage::new(&img),
            Err(EnhanceError::NotGray(PixelFormat::Rgb))
        ));
    }
}
