//! A minimal owned 8-bit image: interleaved channels (gray, RGB or RGBA), rows stored top to
//! bottom without padding (stride = width · channels bytes).
//!
//! Pixel coordinates follow CONVENTIONS.md: x right, y down, (0, 0) at the centre of the top-left pixel,
//! so pixel (x, y) covers [x − ½, x + ½] × [y − ½, y + ½]. Decoding and encoding files belong to a
//! later module; here images are made in code.
//!
//! ```
//! use docam::image::{Image, PixelFormat};
//! let mut img = Image::new(4, 2, PixelFormat::Rgb)?;
//! img.pixel_mut(3, 1).unwrap().copy_from_slice(&[10, 20, 30]);
//! assert_eq!(img.stride(), 12);
//! assert_eq!(img.pixel(3, 1), Some(&[10u8, 20, 30][..]));
//! assert_eq!(img.pixel(4, 1), None);
//! # Ok::<(), docam::image::ImageError>(())
//! ```

/// The layout of one pixel: the number and meaning of its interleaved 8-bit channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PixelFormat {
    /// One channel: luminance.
    Gray,
    /// Three channels: red, green, blue.
    Rgb,
    /// Four channels: red, green, blue, alpha (straight, not premultiplied).
    Rgba,
}

impl PixelFormat {
    /// The number of 8-bit channels of a pixel: 1, 3 or 4.
    ///
    /// ```
    /// assert_eq!(docam::image::PixelFormat::Rgb.channels(), 3);
    /// ```
    #[must_use]
    pub const fn channels(self) -> usize {
        match self {
            PixelFormat::Gray => 1,
            PixelFormat::Rgb => 3,
            PixelFormat::Rgba => 4,
        }
    }
}

/// What can go wrong when building an [`Image`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ImageError {
    /// A width or height of zero pixels.
    #[error("image size must be at least 1×1 pixel, got {width}×{height}")]
    EmptySize {
        /// The width (pixels).
        width: u32,
        /// The height (pixels).
        height: u32,
    },
    /// A size whose byte count width · height · channels does not fit in memory addresses.
    #[error("an image of {width}×{height} pixels with {channels} channels is too large to address")]
    TooLarge {
        /// The width (pixels).
        width: u32,
        /// The height (pixels).
        height: u32,
        /// Channels per pixel.
        channels: usize,
    },
    /// Pixel data whose length is not width · height · channels bytes.
    #[error("pixel data has {actual} bytes, but the size and format need {expected}")]
    DataLength {
        /// The number of bytes the size and format need.
        expected: usize,
        /// The number of bytes given.
        actual: usize,
    },
    /// A fill value whose length is not the number of channels.
    #[error("a pixel value has {actual} channels, but the format has {expected}")]
    PixelLength {
        /// The number of channels of the format.
        expected: usize,
        /// The number of values given.
        actual: usize,
    },
}

/// An owned 8-bit image with interleaved channels and rows stored top to bottom without padding.
///
/// The byte of channel `c` of pixel (x, y) is at `y · stride + x · channels + c`, with
/// `stride = width · channels`. Width and height are at least 1.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    width: u32,
    height: u32,
    format: PixelFormat,
    data: Vec<u8>,
}

/// The byte count of a `width × height` image of `format`, or the error that forbids it.
fn byte_len(width: u32, height: u32, format: PixelFormat) -> Result<usize, ImageError> {
    if width == 0 || height == 0 {
        return Err(ImageError::EmptySize { width, height });
    }
    let channels = format.channels();
    (width as usize)
        .checked_mul(height as usize)
        .and_then(|n| n.checked_mul(channels))
        .filter(|&n| n <= isize::MAX as usize)
        .ok_or(ImageError::TooLarge {
            width,
            height,
            channels,
        })
}

impl Image {
    /// A black (all channels 0) image of `width × height` pixels.
    ///
    /// # Errors
    /// [`ImageError::EmptySize`] for a zero width or height, [`ImageError::TooLarge`] when the
    /// byte count overflows.
    pub fn new(width: u32, height: u32, format: PixelFormat) -> Result<Self, ImageError> {
        let len = byte_len(width, height, format)?;
        Ok(Self {
            width,
            height,
            format,
            data: vec![0; len],
        })
    }

    /// An image of `width × height` pixels, every pixel equal to `value` (one byte per channel).
    ///
    /// ```
    /// use docam::image::{Image, PixelFormat};
    /// let img = Image::filled(2, 2, PixelFormat::Rgba, &[1, 2, 3, 255])?;
    /// assert_eq!(img.pixel(1, 1), Some(&[1u8, 2, 3, 255][..]));
    /// # Ok::<(), docam::image::ImageError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Image::new`], and [`ImageError::PixelLength`] when `value` does not have one entry per
    /// channel.
    pub fn filled(
        width: u32,
        height: u32,
        format: PixelFormat,
        value: &[u8],
    ) -> Result<Self, ImageError> {
        let channels = format.channels();
        if value.len() != channels {
            return Err(ImageError::PixelLength {
                expected: channels,
                actual: value.len(),
            });
        }
        let len = byte_len(width, height, format)?;
        let data = value.iter().copied().cycle().take(len).collect();
        Ok(Self {
            width,
            height,
            format,
            data,
        })
    }

    /// An image that takes ownership of `data`: `width · height · channels` bytes, rows top to
    /// bottom, channels interleaved.
    ///
    /// ```
    /// use docam::image::{Image, ImageError, PixelFormat};
    /// let img = Image::from_vec(3, 1, PixelFormat::Gray, vec![7, 8, 9])?;
    /// assert_eq!(img.pixel(2, 0), Some(&[9u8][..]));
    /// assert!(matches!(
    ///     Image::from_vec(3, 1, PixelFormat::Rgb, vec![7, 8, 9]),
    ///     Err(ImageError::DataLength { expected: 9, actual: 3 })
    /// ));
    /// # Ok::<(), ImageError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Image::new`], and [`ImageError::DataLength`] when `data` has the wrong length.
    pub fn from_vec(
        width: u32,
        height: u32,
        format: PixelFormat,
        data: Vec<u8>,
    ) -> Result<Self, ImageError> {
        let expected = byte_len(width, height, format)?;
        if data.len() != expected {
            return Err(ImageError::DataLength {
                expected,
                actual: data.len(),
            });
        }
        Ok(Self {
            width,
            height,
            format,
            data,
        })
    }

    /// An image whose pixel (x, y) is set by `f(x, y, pixel)`, called once per pixel in row order
    /// with the pixel's channels (initially 0) to write.
    ///
    /// ```
    /// use docam::image::{Image, PixelFormat};
    /// let ramp = Image::from_fn(256, 1, PixelFormat::Gray, |x, _, p| p[0] = x as u8)?;
    /// assert_eq!(ramp.pixel(200, 0), Some(&[200u8][..]));
    /// # Ok::<(), docam::image::ImageError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Image::new`].
    pub fn from_fn(
        width: u32,
        height: u32,
        format: PixelFormat,
        mut f: impl FnMut(u32, u32, &mut [u8]),
    ) -> Result<Self, ImageError> {
        let mut img = Self::new(width, height, format)?;
        let channels = format.channels();
        let stride = img.stride();
        for (y, row) in (0..height).zip(img.data.chunks_exact_mut(stride)) {
            for (x, px) in (0..width).zip(row.chunks_exact_mut(channels)) {
                f(x, y, px);
            }
        }
        Ok(img)
    }

    /// The width (pixels).
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// The height (pixels).
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixel layout.
    #[must_use]
    pub fn format(&self) -> PixelFormat {
        self.format
    }

    /// The number of channels per pixel: 1, 3 or 4.
    #[must_use]
    pub fn channels(&self) -> usize {
        self.format.channels()
    }

    /// The number of bytes from one row to the next: width · channels.
    #[must_use]
    pub fn stride(&self) -> usize {
        self.width as usize * self.channels()
    }

    /// All pixel bytes, rows top to bottom.
    #[must_use]
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// All pixel bytes, rows top to bottom, to write.
    #[must_use]
    pub fn data_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// The pixel bytes, giving up the image.
    #[must_use]
    pub fn into_vec(self) -> Vec<u8> {
        self.data
    }

    /// Row `y` (stride bytes), or `None` when `y ≥ height`.
    #[must_use]
    pub fn row(&self, y: u32) -> Option<&[u8]> {
        let stride = self.stride();
        let start = (y as usize).checked_mul(stride)?;
        self.data.get(start..start.checked_add(stride)?)
    }

    /// Row `y` (stride bytes) to write, or `None` when `y ≥ height`.
    #[must_use]
    pub fn row_mut(&mut self, y: u32) -> Option<&mut [u8]> {
        let stride = self.stride();
        let start = (y as usize).checked_mul(stride)?;
        self.data.get_mut(start..start.checked_add(stride)?)
    }

    /// The channels of pixel (x, y), or `None` outside the image.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> Option<&[u8]> {
        if x >= self.width {
            return None;
        }
        let c = self.channels();
        let start = x as usize * c;
        self.row(y)?.get(start..start + c)
    }

    /// The channels of pixel (x, y) to write, or `None` outside the image.
    #[must_use]
    pub fn pixel_mut(&mut self, x: u32, y: u32) -> Option<&mut [u8]> {
        if x >= self.width {
            return None;
        }
        let c = self.channels();
        let start = x as usize * c;
        self.row_mut(y)?.get_mut(start..start + c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_zero_width_or_height_is_refused() {
        assert_eq!(
            Image::new(0, 5, PixelFormat::Gray),
            Err(ImageError::EmptySize {
                width: 0,
                height: 5
            })
        );
        assert!(matches!(
            Image::from_vec(5, 0, PixelFormat::Rgb, vec![]),
            Err(ImageError::EmptySize { .. })
        ));
    }

    #[test]
    fn a_byte_count_that_overflows_is_refused_before_allocating() {
        if usize::BITS == 64 {
            // 4e9 · 4e9 · 4 bytes overflows 64 bits.
            assert!(matches!(
                Image::new(u32::MAX, u32::MAX, PixelFormat::Rgba),
                Err(ImageError::TooLarge { channels: 4, .. })
            ));
        }
    }

    #[test]
    fn a_fill_value_needs_one_byte_per_channel() {
        assert_eq!(
            Image::filled(2, 2, PixelFormat::Rgb, &[1, 2]),
            Err(ImageError::PixelLength {
                expected: 3,
                actual: 2
            })
        );
    }

    #[test]
    fn bytes_are_interleaved_in_row_order() {
        let img = Image::from_fn(3, 2, PixelFormat::Rgb, |x, y, p| {
            p.copy_from_slice(&[x as u8, y as u8, 9]);
        })
        .unwrap();
        assert_eq!(
            img.data(),
            &[0, 0, 9, 1, 0, 9, 2, 0, 9, 0, 1, 9, 1, 1, 9, 2, 1, 9]
        );
        assert_eq!(img.row(1), Some(&img.data()[9..18]));
        assert_eq!(img.row(2), None);
        assert_eq!(img.pixel(2, 1), Some(&[2u8, 1, 9][..]));
        assert_eq!(img.pixel(3, 0), None);
    }
}
