//! Area-average downscales by an integer factor, of interleaved 8-bit pixels to f32 planes and
//! of an image's 8-bit luma.

use super::luma::luma_x256;
use crate::image::{Image, PixelFormat};

/// A borrowed interleaved 8-bit image: `channels` bytes per pixel, rows `stride` bytes apart.
#[derive(Debug, Clone, Copy)]
pub(crate) struct View<'a> {
    pub data: &'a [u8],
    pub width: usize,
    pub height: usize,
    pub stride: usize,
    pub channels: usize,
}

impl<'a> View<'a> {
    /// The pixels of `image`.
    pub fn of(image: &'a crate::image::Image) -> Self {
        View {
            data: image.data(),
            width: image.width() as usize,
            height: image.height() as usize,
            stride: image.stride(),
            channels: image.channels(),
        }
    }

    /// Whether the buffer holds `height` rows of `width` pixels of `channels` (1 to 4) bytes.
    pub fn is_consistent(&self) -> bool {
        (1..=4).contains(&self.channels)
            && self.width > 0
            && self.height > 0
            && self
                .width
                .checked_mul(self.channels)
                .is_some_and(|row| row <= self.stride)
            && (self.height - 1)
                .checked_mul(self.stride)
                .and_then(|n| n.checked_add(self.width * self.channels))
                .is_some_and(|n| n <= self.data.len())
    }
}

/// Planes of f32 samples (grey levels 0–255), `width × height`, row-major without padding.
#[derive(Debug, Clone)]
pub(crate) struct Planes {
    pub width: usize,
    pub height: usize,
    /// One plane (grey) or three (red, green, blue).
    pub planes: Vec<Vec<f32>>,
}

/// Area-average downscale by an integer `factor` ≥ 1: output pixel (i, j) is the mean of the
/// `factor × factor` input pixels [i·f, i·f + f) × [j·f, j·f + f), so its centre is the input
/// point (i·f + (f − 1)/2, j·f + (f − 1)/2). Input columns and rows beyond the last full block
/// are dropped. Grey input gives one plane; RGB and RGBA give three (alpha is ignored).
///
/// Rows are summed first, into 16-bit accumulators while f · 255 fits (f ≤ 257), then the
/// blocks of each summed row. The caller guarantees a consistent view, `factor ≥ 1`, at least
/// one output pixel, and factor² · 255 < 2³² (factor ≤ 4096).
pub(crate) fn downscale(view: &View<'_>, factor: usize) -> Planes {
    if factor <= 257 {
        downscale_with::<u16>(view, factor)
    } else {
        downscale_with::<u32>(view, factor)
    }
}

fn downscale_with<A>(view: &View<'_>, factor: usize) -> Planes
where
    A: Copy + Default + From<u8> + Into<u32> + std::ops::AddAssign,
{
    let (w, h) = (view.width / factor, view.height / factor);
    let c = view.channels;
    let nplanes = if c >= 3 { 3 } else { 1 };
    let mut planes = vec![vec![0f32; w * h]; nplanes];
    let row_len = w * factor * c;
    let mut acc = vec![A::default(); row_len];
    let scale = 1.0 / (factor * factor) as f32;
    for by in 0..h {
        acc.fill(A::default());
        for r in 0..factor {
            let start = (by * factor + r) * view.stride;
            let row = &view.data[start..start + row_len];
            for (a, &v) in acc.iter_mut().zip(row) {
                *a += A::from(v);
            }
        }
        let out = by * w;
        if nplanes == 1 {
            // Grey, or grey + alpha: the first byte of each pixel.
            for (o, block) in planes[0][out..out + w]
                .iter_mut()
                .zip(acc.chunks_exact(factor * c))
            {
                let s: u32 = block.iter().step_by(c).map(|&v| v.into()).sum();
                *o = s as f32 * scale;
            }
        } else {
            let (p0, rest) = planes.split_at_mut(1);
            let (p1, p2) = rest.split_at_mut(1);
            let rows = p0[0][out..out + w]
                .iter_mut()
                .zip(&mut p1[0][out..out + w])
                .zip(&mut p2[0][out..out + w]);
            for (((o0, o1), o2), block) in rows.zip(acc.chunks_exact(factor * c)) {
                let (mut r, mut g, mut b) = (0u32, 0u32, 0u32);
                for px in block.chunks_exact(c) {
                    r += px[0].into();
                    g += px[1].into();
                    b += px[2].into();
                }
                *o0 = r as f32 * scale;
                *o1 = g as f32 * scale;
                *o2 = b as f32 * scale;
            }
        }
    }
    Planes {
        width: w,
        height: h,
        planes,
    }
}

/// The mean luma (0–255) of each `factor × factor` block of `page`, row-major, the partial blocks
/// at the right and bottom dropped (the page is at least `factor` pixels on each side).
pub(crate) fn luma_means(page: &Image, factor: usize) -> Vec<u16> {
    let (w, h) = (page.width() as usize, page.height() as usize);
    let (rw, rh) = (w / factor, h / factor);
    let channels = page.channels();
    let mut sums = vec![0u32; rw];
    let mut out = Vec::with_capacity(rw * rh);
    let area = (factor * factor) as u32;
    for ry in 0..rh {
        sums.fill(0);
        for row in page
            .data()
            .chunks_exact(w * channels)
            .skip(ry * factor)
            .take(factor)
        {
            match page.format() {
                PixelFormat::Gray => {
                    add_blocks(&mut sums, row, factor, |p: &[u8; 1]| u32::from(p[0]))
                }
                PixelFormat::Rgb => add_blocks(&mut sums, row, factor, luma_of::<3>),
                PixelFormat::Rgba => add_blocks(&mut sums, row, factor, luma_of::<4>),
            }
        }
        out.extend(sums.iter().map(|&s| (s / area) as u16));
    }
    out
}

/// Adds the luma of each pixel of `row` to the sum of its block of `factor` columns.
fn add_blocks<const C: usize>(
    sums: &mut [u32],
    row: &[u8],
    factor: usize,
    luma: impl Fn(&[u8; C]) -> u32,
) {
    let (pixels, _) = row.as_chunks::<C>();
    for (sum, block) in sums.iter_mut().zip(pixels.chunks_exact(factor)) {
        *sum += block.iter().map(&luma).sum::<u32>();
    }
}

/// The luma of an sRGB pixel, 0–255, truncated.
fn luma_of<const C: usize>(p: &[u8; C]) -> u32 {
    luma_x256(p[0], p[1], p[2]) >> 8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downscale_with_wide_accumulators_agrees_with_narrow_ones() {
        let data: Vec<u8> = (0..7 * 5 * 4).map(|i| (i * 37 % 256) as u8).collect();
        let view = View {
            data: &data,
            width: 7,
            height: 5,
            stride: 28,
            channels: 4,
        };
        let (a, b) = (
            downscale_with::<u16>(&view, 2),
            downscale_with::<u32>(&view, 2),
        );
        assert_eq!(a.planes, b.planes);
        assert_eq!((a.width, a.height), (3, 2));
    }

    #[test]
    fn downscale_averages_blocks_and_drops_the_partial_ones() {
        // 5 × 3 RGB, factor 2 → 2 × 1.
        let data: Vec<u8> = (0..45).map(|i| i as u8).collect();
        let view = View {
            data: &data,
            width: 5,
            height: 3,
            stride: 15,
            channels: 3,
        };
        let p = downscale(&view, 2);
        assert_eq!((p.width, p.height, p.planes.len()), (2, 1, 3));
        // Red of block (0, 0): pixels (0,0), (1,0), (0,1), (1,1) → bytes 0, 3, 15, 18.
        assert_eq!(p.planes[0][0], (3 + 15 + 18) as f32 / 4.0); // bytes 0, 3, 15, 18
        // Blue of block (1, 0): pixels (2,0), (3,0), (2,1), (3,1) → bytes 8, 11, 23, 26.
        assert_eq!(p.planes[2][1], (8 + 11 + 23 + 26) as f32 / 4.0);
    }
}
