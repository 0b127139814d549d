//! Black and white: Sauvola's local threshold over integral images, and the window from the text.

use rayon::prelude::*;

use super::{EnhanceError, IntegralImage};
use crate::image::{Image, PixelFormat};

/// Sauvola's dynamic range of the standard deviation, R (grey levels).
const SAUVOLA_R: f64 = 128.0;
/// The largest window side: its area stays below the integral image's exactness bound.
const MAX_WINDOW: u32 = 4095;
/// The window side in strokes: 8 stroke widths, a little more than the height of a glyph 7 strokes
/// high, so a window holds a character's strokes and the paper between them.
const WINDOW_STROKES: u32 = 8;
/// The window side bounds chosen by [`text_window`] (pixels).
const TEXT_WINDOW_RANGE: (u32, u32) = (15, 255);
/// The longest dark run counted as a stroke (pixels): longer runs are rules and blocks.
const MAX_STROKE: usize = 64;
/// The fewest runs from which a stroke width is estimated.
const MIN_RUNS: usize = 50;

/// Sauvola's binarization of a grey image: pixel v is black (0) when
/// v ≤ m (1 + k (s / R − 1)), with m and s the mean and standard deviation over the square
/// window of side `window` centred on the pixel (clipped to the image) and R = 128; else
/// white (255). The window sums come from an [`IntegralImage`], so the cost per pixel does not
/// depend on the window. An even `window` is made odd (+1); it is capped at 4095.
///
/// ```
/// use docam::enhance::sauvola;
/// use docam::image::{Image, PixelFormat};
/// // Grey paper (200) with a dark stroke (60) in columns 10..13.
/// let page = Image::from_fn(30, 20, PixelFormat::Gray, |x, _, p| p[0] = if (10..13).contains(&x) { 60 } else { 200 })?;
/// let bw = sauvola(&page, 15, 0.4)?;
/// assert_eq!(bw.pixel(11, 10), Some(&[0u8][..]));
/// assert_eq!(bw.pixel(25, 10), Some(&[255u8][..]));
/// # Ok::<(), docam::enhance::EnhanceError>(())
/// ```
///
/// # Errors
/// [`EnhanceError::NotGray`] for a colour image; [`EnhanceError::InvalidOption`] for k outside
/// (0, 1) or a window of 0.
pub fn sauvola(gray: &Image, window: u32, k: f64) -> Result<Image, EnhanceError> {
    if !(k.is_finite() && k > 0.0 && k < 1.0) {
        return Err(EnhanceError::InvalidOption {
            name: "sauvola k",
            expected: "in (0, 1)",
            value: k,
        });
    }
    if window == 0 {
        return Err(EnhanceError::InvalidOption {
            name: "the window",
            expected: "at least 1 pixel",
            value: 0.0,
        });
    }
    let ii = IntegralImage::new(gray)?;
    let r = (window.min(MAX_WINDOW) / 2) as usize;
    let w = gray.width() as usize;
    let mut out = Image::new(gray.width(), gray.height(), PixelFormat::Gray)?;
    out.data_mut()
        .par_chunks_mut(w)
        .zip(gray.data().par_chunks(w))
        .enumerate()
        .for_each(|(y, (dst, src))| {
            let (y0, y1) = (y.saturating_sub(r), y + r + 1);
            for (x, (d, &v)) in dst.iter_mut().zip(src).enumerate() {
                let s = ii.window(x.saturating_sub(r), y0, x + r + 1, y1);
                let n = f64::from(s.count);
                let mean = f64::from(s.sum) / n;
                let var = (s.sum_sq as f64 / n - mean * mean).max(0.0);
                let threshold = mean * (1.0 + k * (var.sqrt() / SAUVOLA_R - 1.0));
                *d = if f64::from(v) <= threshold { 0 } else { 255 };
            }
        });
    Ok(out)
}

/// The Sauvola window side for a flattened grey page (pixels, odd): 8 × the text's stroke
/// width, within 15..=255. The stroke width is the median length of the horizontal runs of dark
/// pixels (below 128, the paper being white after [`super::flatten`]) of at most 64 pixels —
/// vertical stems dominate text, so the median is their width. A page with fewer than 50 such
/// runs (no text) gets 1/50 of its short side, within the same bounds. Channels past the first
/// are ignored.
///
/// ```
/// use docam::enhance::text_window;
/// use docam::image::{Image, PixelFormat};
/// // Vertical strokes 4 px wide every 20 px.
/// let page = Image::from_fn(400, 100, PixelFormat::Gray, |x, _, p| p[0] = if x % 20 < 4 { 0 } else { 255 })?;
/// assert_eq!(text_window(&page), 33);
/// # Ok::<(), docam::image::ImageError>(())
/// ```
#[must_use]
pub fn text_window(flat: &Image) -> u32 {
    let c = flat.channels();
    let stride = flat.stride();
    let mut histogram = [0usize; MAX_STROKE + 1];
    for row in flat.data().chunks_exact(stride) {
        let mut run = 0usize;
        for px in row.chunks_exact(c) {
            if px[0] < 128 {
                run += 1;
            } else {
                if (1..=MAX_STROKE).contains(&run) {
                    histogram[run] += 1;
                }
                run = 0;
            }
        }
        if (1..=MAX_STROKE).contains(&run) {
            histogram[run] += 1;
        }
    }
    let runs: usize = histogram.iter().sum();
    let side = if runs < MIN_RUNS {
        flat.width().min(flat.height()) / 50
    } else {
        let mut seen = 0;
        let median = histogram
            .iter()
            .position(|&count| {
                seen += count;
                2 * seen >= runs
            })
            .unwrap_or(1);
        WINDOW_STROKES * median as u32
    };
    side.clamp(TEXT_WINDOW_RANGE.0, TEXT_WINDOW_RANGE.1) | 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_blank_page_gets_a_fiftieth_of_its_short_side() {
        let page = Image::filled(2000, 1500, PixelFormat::Gray, &[255]).unwrap();
        assert_eq!(text_window(&page), 31);
        let tiny = Image::filled(100, 100, PixelFormat::Gray, &[255]).unwrap();
        assert_eq!(text_window(&tiny), 15);
    }

    #[test]
    fn sauvola_gives_only_black_and_white_and_keeps_uniform_paper_white() {
        let page = Image::from_fn(64, 48, PixelFormat::Gray, |x, y, p| {
            p[0] = (150 + (x * 3 + y) % 60) as u8
        })
        .unwrap();
        let bw = sauvola(&page, 31, 0.3).unwrap();
        assert!(bw.data().iter().all(|&v| v == 0 || v == 255));
        let paper = Image::filled(64, 48, PixelFormat::Gray, &[240]).unwrap();
        assert!(
            sauvola(&paper, 31, 0.3)
                .unwrap()
                .data()
                .iter()
                .all(|&v| v == 255)
        );
    }
}
