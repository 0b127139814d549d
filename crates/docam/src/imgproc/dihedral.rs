//! The eight turns and mirrorings of an image's pixel grid (the dihedral group of the square):
//! the pixel copy and the point maps, for EXIF orientation ([`crate::io::Orientation`]) and
//! quarter turns ([`crate::orient::Rotation`]).

use crate::image::{Image, ImageError};

/// A turn or mirroring of the pixel grid, named by what it does to the image it is applied to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Dihedral {
    /// Unchanged.
    Identity,
    /// Mirrored left–right.
    FlipHorizontal,
    /// Turned by 180°.
    Rotate180,
    /// Mirrored top–bottom.
    FlipVertical,
    /// Mirrored about the main diagonal.
    Transpose,
    /// Turned 90° clockwise.
    Rotate90,
    /// Mirrored about the anti-diagonal.
    Transverse,
    /// Turned 90° counter-clockwise (270° clockwise).
    Rotate270,
}

/// The affine pixel map output → input of one transform: input (x, y) = origin + x′ · `along_x`
/// + y′ · `along_y`, every entry in {−1, 0, 1} times an input side − 1.
struct OutputToInput {
    /// (x, y) of output pixel (0, 0), as (0 or 1, 0 or 1) multiples of (w − 1, h − 1).
    origin: (bool, bool),
    /// Input (dx, dy) per output step in x′.
    along_x: (i8, i8),
    /// Input (dx, dy) per output step in y′.
    along_y: (i8, i8),
}

impl Dihedral {
    /// Whether the output's width and height are the input's height and width.
    pub(crate) const fn swaps_axes(self) -> bool {
        matches!(
            self,
            Dihedral::Transpose | Dihedral::Rotate90 | Dihedral::Transverse | Dihedral::Rotate270
        )
    }

    /// The output (width, height) of a `width × height` input (pixels).
    pub(crate) const fn output_size(self, width: u32, height: u32) -> (u32, u32) {
        if self.swaps_axes() {
            (height, width)
        } else {
            (width, height)
        }
    }

    /// The output position of the input point (x, y) of a `width × height` input (pixels,
    /// CONVENTIONS.md; any real point, not only pixel centres).
    pub(crate) fn forward(self, x: f64, y: f64, width: u32, height: u32) -> (f64, f64) {
        let (w1, h1) = (f64::from(width) - 1.0, f64::from(height) - 1.0);
        match self {
            Dihedral::Identity => (x, y),
            Dihedral::FlipHorizontal => (w1 - x, y),
            Dihedral::Rotate180 => (w1 - x, h1 - y),
            Dihedral::FlipVertical => (x, h1 - y),
            Dihedral::Transpose => (y, x),
            Dihedral::Rotate90 => (h1 - y, x),
            Dihedral::Transverse => (h1 - y, w1 - x),
            Dihedral::Rotate270 => (y, w1 - x),
        }
    }

    /// The input position of the output point (x, y), for a `width × height` **input**; the
    /// inverse of [`Dihedral::forward`].
    pub(crate) fn backward(self, x: f64, y: f64, width: u32, height: u32) -> (f64, f64) {
        let m = self.map();
        let (w1, h1) = (f64::from(width) - 1.0, f64::from(height) - 1.0);
        let ox = if m.origin.0 { w1 } else { 0.0 };
        let oy = if m.origin.1 { h1 } else { 0.0 };
        (
            ox + x * f64::from(m.along_x.0) + y * f64::from(m.along_y.0),
            oy + x * f64::from(m.along_x.1) + y * f64::from(m.along_y.1),
        )
    }

    /// The output → input pixel map (the inverse of `forward`, read off it).
    const fn map(self) -> OutputToInput {
        let (origin, along_x, along_y) = match self {
            Dihedral::Identity => ((false, false), (1, 0), (0, 1)),
            Dihedral::FlipHorizontal => ((true, false), (-1, 0), (0, 1)),
            Dihedral::Rotate180 => ((true, true), (-1, 0), (0, -1)),
            Dihedral::FlipVertical => ((false, true), (1, 0), (0, -1)),
            Dihedral::Transpose => ((false, false), (0, 1), (1, 0)),
            Dihedral::Rotate90 => ((false, true), (0, -1), (1, 0)),
            Dihedral::Transverse => ((true, true), (0, -1), (-1, 0)),
            Dihedral::Rotate270 => ((true, false), (0, 1), (-1, 0)),
        };
        OutputToInput {
            origin,
            along_x,
            along_y,
        }
    }

    /// The image transformed: output pixel (x′, y′) is the input pixel that [`Dihedral::forward`]
    /// takes there. [`Dihedral::Identity`] returns `image` without copying; the flips and the
    /// half turn work in place.
    ///
    /// # Errors
    /// Only [`ImageError`] from building the output, which has the input's byte count and so
    /// cannot fail for a valid input.
    pub(crate) fn apply(self, image: Image) -> Result<Image, ImageError> {
        match self {
            Dihedral::Identity => return Ok(image),
            Dihedral::FlipHorizontal | Dihedral::Rotate180 | Dihedral::FlipVertical => {
                return Ok(self.flip_in_place(image));
            }
            _ => {}
        }
        let (w, h) = (image.width() as usize, image.height() as usize);
        let (dw, dh) = self.output_size(image.width(), image.height());
        let m = self.map();
        // Input pixel index of output (x′, y′) = start + x′ · step_x + y′ · step_y.
        let start = if m.origin.1 { (h - 1) * w } else { 0 } + if m.origin.0 { w - 1 } else { 0 };
        let w_i = w as isize;
        let walk = Walk {
            width: dw as usize,
            height: dh as usize,
            start: start as isize,
            step_x: isize::from(m.along_x.0) + isize::from(m.along_x.1) * w_i,
            step_y: isize::from(m.along_y.0) + isize::from(m.along_y.1) * w_i,
        };
        let src = image.data();
        let mut out = vec![0u8; src.len()];
        match image.channels() {
            1 => walk.copy::<1>(src, &mut out),
            3 => walk.copy::<3>(src, &mut out),
            _ => walk.copy::<4>(src, &mut out),
        }
        Image::from_vec(dw, dh, image.format(), out)
    }
}

impl Dihedral {
    /// The flips and the half turn, which keep the size, done in place without a second buffer.
    fn flip_in_place(self, mut image: Image) -> Image {
        let c = image.channels();
        let stride = image.stride();
        let data = image.data_mut();
        match self {
            Dihedral::FlipHorizontal => {
                for row in data.chunks_exact_mut(stride) {
                    reverse_pixels(row, c);
                }
            }
            Dihedral::Rotate180 => reverse_pixels(data, c),
            _ => {
                // FlipVertical (the only other caller): swap row y with row h − 1 − y.
                let rows = data.len() / stride;
                let (top, bottom) = data.split_at_mut(rows / 2 * stride);
                let bottom_rows = bottom.len() / stride;
                for (i, upper) in top.chunks_exact_mut(stride).enumerate() {
                    let j = bottom_rows - 1 - i; // row rows − 1 − i, counted within `bottom`
                    upper.swap_with_slice(&mut bottom[j * stride..(j + 1) * stride]);
                }
            }
        }
        image
    }
}

/// Reverses the order of the `c`-byte pixels of `data`, keeping each pixel's bytes in order.
fn reverse_pixels(data: &mut [u8], c: usize) {
    match c {
        1 => data.reverse(),
        3 => data.as_chunks_mut::<3>().0.reverse(),
        _ => data.as_chunks_mut::<4>().0.reverse(),
    }
}

/// A walk over the output pixels in the input image: output pixel (x′, y′) is input pixel `start + x′ · step_x + y′ · step_y` (indices in pixels, row-major).
struct Walk {
    /// Output width (pixels).
    width: usize,
    /// Output height (pixels).
    height: usize,
    start: isize,
    step_x: isize,
    step_y: isize,
}

/// The side of the square tiles the copy goes through, so that a turn (which reads the input by
/// columns) touches a cache-sized block at a time.
const TILE: usize = 32;

impl Walk {
    /// Copies every output pixel of `C` bytes from `src` (input) into `out` (output).
    fn copy<const C: usize>(&self, src: &[u8], out: &mut [u8]) {
        let (src, _) = src.as_chunks::<C>();
        let (out, _) = out.as_chunks_mut::<C>();
        for ty in (0..self.height).step_by(TILE) {
            for tx in (0..self.width).step_by(TILE) {
                let x_end = (tx + TILE).min(self.width);
                for y in ty..(ty + TILE).min(self.height) {
                    let row = y * self.width;
                    let mut p = self.start + y as isize * self.step_y + tx as isize * self.step_x;
                    for px in &mut out[row + tx..row + x_end] {
                        // 0 ≤ p < w · h by construction of the map: an input pixel.
                        *px = src[p as usize];
                        p += self.step_x;
                    }
                }
            }
        }
    }
}
