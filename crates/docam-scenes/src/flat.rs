//! The clean, flat rendering of a scene's page: the page as printed, seen head-on under even,
//! white light, at a chosen output size — what a perfect scanner would give. It is the reference
//! for the enhancement's PSNR / SSIM and for OCR.
//!
//! Output pixel (u, v) of a `width × height` rendering covers the page's rectangle
//! [u, u + 1] · W / width × [v, v + 1] · H / height (mm, W × H the page's size, with the page
//! turned by [`FlatOptions::top_corner`]): the output's pixel edges −½ and width − ½ are the
//! page's edges, as in `docam::scan`. Pixels that may show ink average `samples`² points in
//! linear light; bare paper is one lookup. No lighting, blur, noise or compression.
//!
//! ```
//! use docam_scenes::{render_flat, Category, FlatOptions, GenerateOptions, SceneSpec};
//! let options = GenerateOptions { size: Some((320, 240)), ..GenerateOptions::default() };
//! let spec = SceneSpec::generate(Category::Clean, 1, &options)?;
//! let flat = render_flat(&spec.page, 210, 297, &FlatOptions::default())?;
//! assert_eq!((flat.width(), flat.height()), (210, 297));
//! // White-balanced: bare paper is pure white.
//! assert_eq!(flat.pixel(1, 1), Some(&[255u8, 255, 255][..]));
//! # Ok::<(), docam_scenes::SceneError>(())
//! ```

use rayon::prelude::*;

use docam::image::{Image, PixelFormat};

use crate::SceneError;
use crate::color::Encoder;
use crate::page::{Page, PageRaster};
use crate::render::{MAX_PIXELS, MAX_SAMPLES};

/// The settings of [`render_flat`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FlatOptions {
    /// n for n × n samples in pixels that may show ink (1..=[`MAX_SAMPLES`]). Default: 4.
    pub samples: u32,
    /// Divide every colour by the paper's colour (per channel, in linear light), so that the paper
    /// is pure white and inks keep their colour relative to it: the ideal output of a white
    /// balance. Default: true. With false the paper keeps its own colour.
    pub white_balance: bool,
    /// The printed corner shown at the output's top-left: 0 TL, 1 TR, 2 BR, 3 BL as printed
    /// (values are taken modulo 4). The page is turned so that the printed corners follow
    /// clockwise from it, as `docam::scan` orders a page's corners from the photo: 1 and 3 turn
    /// the page a quarter (the output's width is then the page's height). Default: 0.
    pub top_corner: usize,
}

impl Default for FlatOptions {
    fn default() -> Self {
        Self {
            samples: 4,
            white_balance: true,
            top_corner: 0,
        }
    }
}

/// The page rendered flat at `width × height` pixels, 8-bit sRGB (see the module docs).
///
/// # Errors
/// [`SceneError::InvalidOptions`] for `samples` outside 1..=[`MAX_SAMPLES`] or an image over
/// [`MAX_PIXELS`]; [`SceneError::Image`] for a zero size; the page's errors
/// ([`SceneError::InvalidPage`], [`SceneError::UnsupportedChar`]).
pub fn render_flat(
    page: &Page,
    width: u32,
    height: u32,
    options: &FlatOptions,
) -> Result<Image, SceneError> {
    if !(1..=MAX_SAMPLES).contains(&options.samples) {
        return Err(SceneError::InvalidOptions(
            "samples per pixel side must be in 1..=16",
        ));
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(SceneError::InvalidOptions(
            "the image may have at most MAX_PIXELS (100 megapixels)",
        ));
    }
    let mut image = Image::new(width, height, PixelFormat::Rgb)?;
    let raster = PageRaster::new(page)?;
    let (wmm, hmm) = raster.size_mm();
    // The page's corners TL, TR, BR, BL (mm); the output's TL, TR and BL are corners k, k+1, k+3.
    let corners = [(0.0, 0.0), (wmm, 0.0), (wmm, hmm), (0.0, hmm)];
    let k = options.top_corner % 4;
    let origin = corners[k];
    let along = |j: usize| {
        let c = corners[(k + j) % 4];
        (c.0 - origin.0, c.1 - origin.1)
    };
    // Page point of output position (s, t) ∈ [0, 1]²: origin + s · ex + t · ey.
    let (ex, ey) = (along(1), along(3));
    let (inv_w, inv_h) = (1.0 / f64::from(width), 1.0 / f64::from(height));
    let to_page = |s: f64, t: f64| {
        (
            origin.0 + s * ex.0 + t * ey.0,
            origin.1 + s * ex.1 + t * ey.1,
        )
    };

    let paper = raster.paper();
    let scale = if options.white_balance {
        paper.map(|p| if p > 0.0 { 1.0 / p } else { 1.0 })
    } else {
        [1.0; 3]
    };
    let encoder = Encoder::new();
    let encode = |lin: [f32; 3]| -> [u8; 3] {
        [0, 1, 2].map(|c| (encoder.encode(lin[c] * scale[c]) + 0.5) as u8)
    };
    let paper_bytes = encode(paper);
    let n = options.samples;
    let nf = f64::from(n);
    let inv_n2 = 1.0 / (n * n) as f32;
    let stride = image.stride();
    image
        .data_mut()
        .par_chunks_mut(stride)
        .enumerate()
        .for_each(|(v, row)| {
            let t0 = v as f64 * inv_h;
            for (u, px) in row.chunks_exact_mut(3).enumerate() {
                let s0 = u as f64 * inv_w;
                let (xa, ya) = to_page(s0, t0);
                let (xb, yb) = to_page(s0 + inv_w, t0 + inv_h);
                if !raster.may_ink(xa.min(xb), ya.min(yb), xa.max(xb), ya.max(yb)) {
                    px.copy_from_slice(&paper_bytes);
                    continue;
                }
                let mut acc = [0.0f32; 3];
                for j in 0..n {
                    let t = t0 + (f64::from(j) + 0.5) / nf * inv_h;
                    for i in 0..n {
                        let s = s0 + (f64::from(i) + 0.5) / nf * inv_w;
                        let (x, y) = to_page(s, t);
                        let c = raster.sample(x, y);
                        for (a, c) in acc.iter_mut().zip(c) {
                            *a += c;
                        }
                    }
                }
                px.copy_from_slice(&encode(acc.map(|a| a * inv_n2)));
            }
        });
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb8;
    use crate::page::{Block, BlockRole, Mark, PageKind};

    fn page_with_block() -> Page {
        Page {
            kind: PageKind::A5,
            paper: Rgb8([240, 236, 230]),
            marks: vec![Mark::Block(Block {
                x_mm: 0.0,
                y_mm: 0.0,
                width_mm: 74.0,
                height_mm: 105.0,
                color: Rgb8([120, 118, 115]),
                role: BlockRole::Logo,
            })],
        }
    }

    #[test]
    fn a_block_over_the_top_left_quarter_fills_that_quarter_exactly() {
        let page = page_with_block();
        let opts = FlatOptions {
            white_balance: false,
            ..FlatOptions::default()
        };
        let img = render_flat(&page, 148, 210, &opts).unwrap();
        assert_eq!(img.pixel(10, 10), Some(&[120u8, 118, 115][..]));
        assert_eq!(img.pixel(73, 104), Some(&[120u8, 118, 115][..]));
        assert_eq!(img.pixel(74, 104), Some(&[240u8, 236, 230][..]));
        assert_eq!(img.pixel(73, 105), Some(&[240u8, 236, 230][..]));
    }

    #[test]
    fn white_balance_makes_paper_white_and_scales_ink_by_the_paper() {
        let page = page_with_block();
        let img = render_flat(&page, 148, 210, &FlatOptions::default()).unwrap();
        assert_eq!(img.pixel(100, 150), Some(&[255u8, 255, 255][..]));
        let ink = img.pixel(10, 10).unwrap();
        // Linear ratio ink / paper, re-encoded: brighter than the ink itself, grey kept grey-ish.
        assert!(ink[0] > 120 && ink[0] < 135, "{ink:?}");
        assert!(ink[2] > 115 && ink[2] < 135, "{ink:?}");
    }

    #[test]
    fn top_corner_turns_the_page_clockwise_order_preserved() {
        let page = page_with_block();
        let opts = |k| FlatOptions {
            white_balance: false,
            top_corner: k,
            ..FlatOptions::default()
        };
        let ink = Some(&[120u8, 118, 115][..]);
        // Corner 1 (TR) at the top-left: printed TL, and the block, come to the bottom-left.
        let turned = render_flat(&page, 210, 148, &opts(1)).unwrap();
        assert_eq!(turned.pixel(5, 140), ink);
        assert_ne!(turned.pixel(200, 5), ink);
        // Corner 2 (BR): the block is at the bottom-right.
        let upside = render_flat(&page, 148, 210, &opts(2)).unwrap();
        assert_eq!(upside.pixel(140, 200), ink);
        assert_ne!(upside.pixel(5, 5), ink);
        // Corner 3 (BL): printed TL comes to the top-right.
        let left = render_flat(&page, 210, 148, &opts(3)).unwrap();
        assert_eq!(left.pixel(200, 5), ink);
        assert_ne!(left.pixel(5, 140), ink);
    }

    #[test]
    fn sample_counts_outside_the_range_are_refused() {
        let page = page_with_block();
        for samples in [0, MAX_SAMPLES + 1] {
            let opts = FlatOptions {
                samples,
                ..FlatOptions::default()
            };
            assert!(matches!(
                render_flat(&page, 10, 10, &opts),
                Err(SceneError::InvalidOptions(_))
            ));
        }
    }
}
