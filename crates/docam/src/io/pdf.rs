//! PDF documents of scanned pages (pdf-writer): one image per page, filling the page.

use std::path::Path;

use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, TextStr};

use super::png::predicted_zlib;
use super::{ExifInfo, ImageFormat, IoError, Orientation, atomic, jpeg};
use crate::image::{Image, PixelFormat};
use crate::rectify::MM_PER_INCH;

/// PDF points per inch (ISO 32000-1 §8.3.2.3: the default user space unit is 1/72 inch).
pub const POINTS_PER_INCH: f64 = 72.0;

/// The smallest and largest page side a PDF viewer must support (ISO 32000-1, Annex C.2:
/// 3 to 14 400 units), in points.
pub const PAGE_SIDE_RANGE_PT: (f64, f64) = (3.0, 14_400.0);

/// How large a page is printed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PageSize {
    /// The page's physical width and height (millimetres), e.g. 210 × 297 for A4 portrait. The
    /// image is stretched to fill it, so its aspect should match.
    Millimetres {
        /// Width (mm).
        width: f64,
        /// Height (mm).
        height: f64,
    },
    /// The image's pixel size at this resolution (dots per inch): a page of
    /// (width / dpi) × (height / dpi) inches.
    Dpi(f64),
}

impl PageSize {
    /// The page's width and height in points for an image of `width × height` pixels.
    ///
    /// ```
    /// use docam::io::PageSize;
    /// let a4 = PageSize::Millimetres { width: 210.0, height: 297.0 };
    /// let (w, h) = a4.points(2480, 3508)?;
    /// assert!((w - 595.276).abs() < 1e-3 && (h - 841.890).abs() < 1e-3);
    /// assert_eq!(PageSize::Dpi(300.0).points(2480, 3508)?, (595.2, 841.92));
    /// # Ok::<(), docam::io::IoError>(())
    /// ```
    ///
    /// # Errors
    /// [`IoError::InvalidResolution`] for a resolution that is not finite and positive,
    /// [`IoError::InvalidPageSize`] for a size that is not, or a side outside
    /// [`PAGE_SIDE_RANGE_PT`].
    pub fn points(self, width: u32, height: u32) -> Result<(f64, f64), IoError> {
        let (w, h) = match self {
            PageSize::Millimetres { width, height } => (
                width / MM_PER_INCH * POINTS_PER_INCH,
                height / MM_PER_INCH * POINTS_PER_INCH,
            ),
            PageSize::Dpi(dpi) => {
                if !(dpi.is_finite() && dpi > 0.0) {
                    return Err(IoError::InvalidResolution(format!(
                        "the resolution must be a positive number of dpi, got {dpi}"
                    )));
                }
                (
                    f64::from(width) / dpi * POINTS_PER_INCH,
                    f64::from(height) / dpi * POINTS_PER_INCH,
                )
            }
        };
        let (lo, hi) = PAGE_SIDE_RANGE_PT;
        for side in [w, h] {
            if !(side.is_finite() && (lo..=hi).contains(&side)) {
                return Err(IoError::InvalidPageSize(format!(
                    "a page side of {side} pt is outside {lo}–{hi} pt ({:.1}–{:.0} mm)",
                    lo / POINTS_PER_INCH * MM_PER_INCH,
                    hi / POINTS_PER_INCH * MM_PER_INCH
                )));
            }
        }
        Ok((w, h))
    }
}

/// The image of one page, encoded as it will be stored.
#[derive(Debug, Clone)]
enum PageImage {
    /// A JPEG file, embedded verbatim (DCTDecode).
    Jpeg {
        data: Vec<u8>,
        width: u32,
        height: u32,
        gray: bool,
        /// Its EXIF orientation, applied by the placement on the page.
        orientation: Orientation,
    },
    /// PNG-predicted zlib streams (FlateDecode) of the colour and, if any, the alpha samples.
    Flate {
        data: Vec<u8>,
        width: u32,
        height: u32,
        gray: bool,
        alpha: Option<Vec<u8>>,
    },
}

#[derive(Debug, Clone)]
struct Page {
    /// The page's (width, height) in points.
    size_pt: (f64, f64),
    image: PageImage,
}

/// A multi-page PDF document, built page by page in order and written at once.
///
/// Each page shows one image filling the page. A page's size is its physical size when known
/// ([`PageSize::Millimetres`], converted at 72 pt per inch = 25.4 mm), else the image's pixel
/// size at a resolution ([`PageSize::Dpi`]). JPEG data is embedded as it is, with the DCTDecode
/// filter: the encoded bytes are the image stream, not re-encoded ([`PdfDocument::add_jpeg`]).
/// Other images are embedded losslessly with FlateDecode and PNG prediction; an alpha channel
/// becomes a soft mask (/SMask) ([`PdfDocument::add_image`]). The document is held in memory
/// until written: the pages' encoded data plus, while writing, the file.
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::io::{encode_jpeg, JpegOptions, PageSize, PdfDocument};
/// let page = Image::filled(200, 100, PixelFormat::Rgb, &[250, 250, 240])?;
/// let mut pdf = PdfDocument::new();
/// pdf.add_image(&page, PageSize::Dpi(100.0))?
///     .add_jpeg(encode_jpeg(&page, &JpegOptions::default())?, PageSize::Dpi(100.0))?;
/// assert_eq!(pdf.page_count(), 2);
/// let bytes = pdf.to_bytes()?;
/// assert!(bytes.starts_with(b"%PDF-"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct PdfDocument {
    pages: Vec<Page>,
}

/// The content-stream matrix [a b c d e f] that draws an image XObject (its unit square, row 0
/// at the top) on a `w × h` pt page so that it appears as `orientation` displays the stored
/// image. The unit-square point (p, q) lands at (a·p + c·q + e, b·p + d·q + f).
fn placement(orientation: Orientation, w: f32, h: f32) -> [f32; 6] {
    // With u = p (stored x, 0…1) and v = 1 − q (stored y down), the displayed point (s, t)
    // (right, down, 0…1) is `stored_to_displayed` on the unit square, and the page point is
    // (s · w, (1 − t) · h).
    match orientation {
        Orientation::Normal => [w, 0.0, 0.0, h, 0.0, 0.0],
        Orientation::FlipHorizontal => [-w, 0.0, 0.0, h, w, 0.0],
        Orientation::Rotate180 => [-w, 0.0, 0.0, -h, w, h],
        Orientation::FlipVertical => [w, 0.0, 0.0, -h, 0.0, h],
        Orientation::Transpose => [0.0, -h, -w, 0.0, w, h],
        Orientation::Rotate90 => [0.0, -h, w, 0.0, 0.0, h],
        Orientation::Transverse => [0.0, h, w, 0.0, 0.0, 0.0],
        Orientation::Rotate270 => [0.0, h, -w, 0.0, w, 0.0],
    }
}

impl PdfDocument {
    /// An empty document.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The number of pages added so far.
    #[must_use]
    pub fn page_count(&self) -> usize {
        self.pages.len()
    }

    /// Adds a page showing `image` losslessly (FlateDecode with PNG prediction; RGBA with a
    /// soft mask of its alpha), sized by `size` for the image's pixel size.
    ///
    /// # Errors
    /// [`IoError::InvalidResolution`] and [`IoError::InvalidPageSize`] from [`PageSize::points`];
    /// [`IoError::Encode`] if the compressor fails.
    pub fn add_image(&mut self, image: &Image, size: PageSize) -> Result<&mut Self, IoError> {
        let size_pt = size.points(image.width(), image.height())?;
        let (data, gray, alpha) = match image.format() {
            PixelFormat::Gray => (predicted_zlib(image)?, true, None),
            PixelFormat::Rgb => (predicted_zlib(image)?, false, None),
            PixelFormat::Rgba => {
                let (w, h) = (image.width(), image.height());
                let px = image.data().chunks_exact(4);
                let rgb: Vec<u8> = px.clone().flat_map(|p| [p[0], p[1], p[2]]).collect();
                let a: Vec<u8> = px.map(|p| p[3]).collect();
                let rgb = Image::from_vec(w, h, PixelFormat::Rgb, rgb)?;
                let a = Image::from_vec(w, h, PixelFormat::Gray, a)?;
                (predicted_zlib(&rgb)?, false, Some(predicted_zlib(&a)?))
            }
        };
        self.pages.push(Page {
            size_pt,
            image: PageImage::Flate {
                data,
                width: image.width(),
                height: image.height(),
                gray,
                alpha,
            },
        });
        Ok(self)
    }

    /// Adds a page showing the JPEG file `jpeg`, embedded byte for byte (DCTDecode, no
    /// re-encoding). Its EXIF orientation, if any, is honoured by the placement on the page, and
    /// `size` refers to the displayed image (width and height swapped for orientations 5–8).
    ///
    /// # Errors
    /// [`IoError::NotJpeg`] for other bytes; the decoding errors of the JPEG headers (corrupt,
    /// truncated before the frame header); [`IoError::UnsupportedFeature`] for CMYK or lossless
    /// JPEG (which PDF's DCTDecode does not read); the errors of [`PageSize::points`].
    pub fn add_jpeg(&mut self, jpeg: Vec<u8>, size: PageSize) -> Result<&mut Self, IoError> {
        match super::detect_format(&jpeg) {
            Ok(ImageFormat::Jpeg) => {}
            Ok(other) => {
                return Err(IoError::NotJpeg {
                    found: other.name(),
                });
            }
            Err(IoError::UnsupportedFormat { format }) => {
                return Err(IoError::NotJpeg { found: format });
            }
            Err(_) => return Err(IoError::NotJpeg { found: "no image" }),
        }
        let (header, exif) = jpeg::header(&jpeg)?;
        if !header.dct {
            return Err(IoError::UnsupportedFeature {
                format: "JPEG",
                feature: "lossless coding (PDF's DCTDecode reads DCT-coded JPEG only)".into(),
            });
        }
        let orientation = exif
            .map(|tiff| ExifInfo::from_tiff(&tiff, header.width, header.height).orientation)
            .unwrap_or_default();
        let (dw, dh) = orientation.displayed_size(header.width, header.height);
        let size_pt = size.points(dw, dh)?;
        self.pages.push(Page {
            size_pt,
            image: PageImage::Jpeg {
                data: jpeg,
                width: header.width,
                height: header.height,
                gray: header.format == PixelFormat::Gray,
                orientation,
            },
        });
        Ok(self)
    }

    /// The PDF file.
    ///
    /// # Errors
    /// [`IoError::EmptyDocument`] when no page was added.
    pub fn to_bytes(&self) -> Result<Vec<u8>, IoError> {
        if self.pages.is_empty() {
            return Err(IoError::EmptyDocument);
        }
        let mut pdf = Pdf::new();
        let catalog = Ref::new(1);
        let tree = Ref::new(2);
        let info = Ref::new(3);
        // Page i uses the ids 4 + 4i (page), +1 (content), +2 (image), +3 (soft mask).
        let ids = |i: usize, k: i32| Ref::new(4 + 4 * i as i32 + k);
        pdf.catalog(catalog).pages(tree);
        pdf.pages(tree)
            .kids((0..self.pages.len()).map(|i| ids(i, 0)))
            .count(self.pages.len() as i32);
        pdf.document_info(info).producer(TextStr("docam"));
        let image_name = Name(b"Im0");
        for (i, page) in self.pages.iter().enumerate() {
            let (w, h) = (page.size_pt.0 as f32, page.size_pt.1 as f32);
            let (page_id, content_id, image_id, mask_id) =
                (ids(i, 0), ids(i, 1), ids(i, 2), ids(i, 3));
            let mut p = pdf.page(page_id);
            p.parent(tree)
                .media_box(Rect::new(0.0, 0.0, w, h))
                .contents(content_id);
            p.resources().x_objects().pair(image_name, image_id);
            p.finish();

            let orientation = match &page.image {
                PageImage::Jpeg {
                    data,
                    width,
                    height,
                    gray,
                    orientation,
                } => {
                    let mut x = pdf.image_xobject(image_id, data);
                    x.filter(Filter::DctDecode);
                    x.width(*width as i32)
                        .height(*height as i32)
                        .bits_per_component(8);
                    if *gray {
                        x.color_space().device_gray();
                    } else {
                        x.color_space().device_rgb();
                    }
                    *orientation
                }
                PageImage::Flate {
                    data,
                    width,
                    height,
                    gray,
                    alpha,
                } => {
                    let mut x = pdf.image_xobject(image_id, data);
                    x.filter(Filter::FlateDecode);
                    x.width(*width as i32)
                        .height(*height as i32)
                        .bits_per_component(8);
                    x.decode_parms()
                        .predictor(pdf_writer::types::Predictor::PngOptimum)
                        .colors(if *gray { 1 } else { 3 })
                        .bits_per_component(8)
                        .columns(*width as i32);
                    if *gray {
                        x.color_space().device_gray();
                    } else {
                        x.color_space().device_rgb();
                    }
                    if alpha.is_some() {
                        x.s_mask(mask_id);
                    }
                    x.finish();
                    if let Some(alpha) = alpha {
                        let mut m = pdf.image_xobject(mask_id, alpha);
                        m.filter(Filter::FlateDecode);
                        m.width(*width as i32)
                            .height(*height as i32)
                            .bits_per_component(8);
                        m.decode_parms()
                            .predictor(pdf_writer::types::Predictor::PngOptimum)
                            .colors(1)
                            .bits_per_component(8)
                            .columns(*width as i32);
                        m.color_space().device_gray();
                    }
                    Orientation::Normal
                }
            };
            let mut content = Content::new();
            content
                .save_state()
                .transform(placement(orientation, w, h))
                .x_object(image_name)
                .restore_state();
            pdf.stream(content_id, &content.finish());
        }
        Ok(pdf.finish())
    }

    /// Writes the PDF file to `path` atomically (see [`super::write_atomic`]).
    ///
    /// # Errors
    /// As [`PdfDocument::to_bytes`], and [`IoError::Write`].
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), IoError> {
        let bytes = self.to_bytes()?;
        atomic::write_atomic(path, &bytes)
    }
}
