//! PDF documents of scanned pages (pdf-writer): one image per page, filling the page.

use std::path::Path;

use std::time::SystemTime;

use pdf_writer::types::TextRenderingMode;
use pdf_writer::types::{FontFlags, SystemInfo, UnicodeCmap};
use pdf_writer::{Content, Date, Filter, Finish, Name, Pdf, Rect, Ref, Str, TextStr};

use super::png::predicted_zlib;
use super::{ExifInfo, ImageFormat, IoError, Orientation, atomic, jpeg};
use crate::image::{Image, PixelFormat};
use crate::ocr::Word;
use crate::rectify::MM_PER_INCH;

/// The producer written in the information dictionary.
const PRODUCER: &str = concat!("docam ", env!("CARGO_PKG_VERSION"));
/// Grey levels below this are black on a bilevel page ([`PdfDocument::add_bilevel`]).
pub const BILEVEL_THRESHOLD: u8 = 128;
/// The zlib level of the content stream of a page with a text layer (an image-only page's
/// content, a few operators, is left uncompressed).
const TEXT_COMPRESSION: u8 = 6;
/// What separates the words of a line in the text layer.
const WORD_SPACE: char = ' ';
/// The character codes of one simple font (one byte each).
const CODES_PER_FONT: usize = 256;
/// The text layer's glyph space units per em (its font matrix maps them to one text space unit).
const UNITS_PER_EM: f32 = 1000.0;
/// The advance of every glyph of the text layer's font (glyph units): half an em, the width
/// Poppler assumes for a Type 3 font without an `m`, so that it keeps the font size as set.
const GLYPH_ADVANCE: f32 = 500.0;
/// The text layer font's ascent and descent (glyph units): a word's box spans
/// [baseline − 0.8 em, baseline + 0.2 em], its font size the box's height.
const ASCENT: f32 = 800.0;
const DESCENT: f32 = -200.0;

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
    /// One bit per pixel, CCITT Group 4 (CCITTFaxDecode, /K −1), 0 black.
    Bilevel {
        data: Vec<u8>,
        width: u32,
        height: u32,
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
    /// The image's displayed (width, height) in pixels.
    size_px: (u32, u32),
    image: PageImage,
    /// The invisible words over the image.
    words: Vec<Word>,
}

/// What the document's information dictionary says besides its producer (`docam` and its
/// version, always written).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PdfInfo {
    /// The document's title.
    pub title: Option<String>,
    /// When the document was made (written as UTC).
    pub created: Option<SystemTime>,
}

/// A multi-page PDF document, built page by page in order and written at once.
///
/// Each page shows one image filling the page. A page's size is its physical size when known
/// ([`PageSize::Millimetres`], converted at 72 pt per inch = 25.4 mm), else the image's pixel
/// size at a resolution ([`PageSize::Dpi`]). JPEG data is embedded as it is, with the DCTDecode
/// filter: the encoded bytes are the image stream, not re-encoded ([`PdfDocument::add_jpeg`]).
/// Other images are embedded losslessly with FlateDecode and PNG prediction; an alpha channel
/// becomes a soft mask (/SMask) ([`PdfDocument::add_image`]). Black and white pages take one bit
/// per pixel in CCITT Group 4 ([`PdfDocument::add_bilevel`]). A page can carry recognised words
/// as invisible text ([`PdfDocument::add_text_layer`]). The information dictionary names docam as
/// the producer, and the title and creation date when set ([`PdfDocument::set_info`]). The
/// document is held in memory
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
    info: PdfInfo,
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
            size_px: (image.width(), image.height()),
            words: Vec::new(),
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
            size_px: (dw, dh),
            words: Vec::new(),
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

    /// Adds a page showing the grey `image` in one bit per pixel (CCITT Group 4,
    /// [`super::encode_ccitt_g4`]: black below [`BILEVEL_THRESHOLD`]), sized by `size`: for
    /// pages that are black and white already, such as [`crate::enhance::Mode::Bw`]'s.
    ///
    /// # Errors
    /// [`IoError::NotGray`] for a colour image; the errors of [`PageSize::points`].
    pub fn add_bilevel(&mut self, image: &Image, size: PageSize) -> Result<&mut Self, IoError> {
        let size_pt = size.points(image.width(), image.height())?;
        let data = super::encode_ccitt_g4(image)?;
        self.pages.push(Page {
            size_pt,
            size_px: (image.width(), image.height()),
            words: Vec::new(),
            image: PageImage::Bilevel {
                data,
                width: image.width(),
                height: image.height(),
            },
        });
        Ok(self)
    }

    /// Lays `words` over the last page added as invisible text (rendering mode 3, ISO 32000-1
    /// §9.3.6), each word on its box: its font size the box's height, the font's ascent
    /// (0.8 em) above its baseline and its descent (0.2 em) below spanning the box from top to
    /// bottom, and its horizontal scaling such that it spans the box's width, so that text
    /// extraction, search and selection find it where it is printed. The boxes are in the
    /// pixels of the page's image as displayed (as [`crate::ocr::recognize`] gives them).
    ///
    /// # Errors
    /// [`IoError::EmptyDocument`] before any page; [`IoError::InvalidPageSize`] for a box that
    /// is empty or reaches outside the image.
    pub fn add_text_layer(&mut self, words: &[Word]) -> Result<&mut Self, IoError> {
        let page = self.pages.last_mut().ok_or(IoError::EmptyDocument)?;
        let (w, h) = page.size_px;
        if let Some(bad) = words.iter().find(|x| {
            x.width == 0
                || x.height == 0
                || u64::from(x.left) + u64::from(x.width) > u64::from(w)
                || u64::from(x.top) + u64::from(x.height) > u64::from(h)
        }) {
            return Err(IoError::InvalidPageSize(format!(
                "the box of the word {:?} ({}×{} px at {}, {}) is empty or outside the {w}×{h} image",
                bad.text, bad.width, bad.height, bad.left, bad.top
            )));
        }
        page.words
            .extend(words.iter().filter(|x| !x.text.is_empty()).cloned());
        Ok(self)
    }

    /// Sets the information dictionary's title and creation date.
    pub fn set_info(&mut self, info: PdfInfo) -> &mut Self {
        self.info = info;
        self
    }

    /// The PDF file.
    ///
    /// # Errors
    /// [`IoError::EmptyDocument`] when no page was added.
    pub fn to_bytes(&self) -> Result<Vec<u8>, IoError> {
        if self.pages.is_empty() {
            return Err(IoError::EmptyDocument);
        }
        let mut next_id = 0;
        let mut alloc = || {
            next_id += 1;
            Ref::new(next_id)
        };
        let mut pdf = Pdf::new();
        let (catalog, tree, info) = (alloc(), alloc(), alloc());
        let page_ids: Vec<Ref> = self.pages.iter().map(|_| alloc()).collect();
        let font = TextFont::new(&self.pages);
        let font_ids: Vec<[Ref; 3]> = (0..font.count())
            .map(|_| [alloc(), alloc(), alloc()])
            .collect();
        let glyph_id = alloc();
        pdf.catalog(catalog).pages(tree);
        pdf.pages(tree)
            .kids(page_ids.iter().copied())
            .count(self.pages.len() as i32);
        let mut doc_info = pdf.document_info(info);
        doc_info.producer(TextStr(PRODUCER));
        if let Some(title) = &self.info.title {
            doc_info.title(TextStr(title));
        }
        if let Some(created) = self.info.created {
            doc_info.creation_date(pdf_date(created));
        }
        doc_info.finish();
        font.write(&mut pdf, &font_ids, glyph_id);

        let image_name = Name(b"Im0");
        for (page, &page_id) in self.pages.iter().zip(&page_ids) {
            let (w, h) = (page.size_pt.0 as f32, page.size_pt.1 as f32);
            let (content_id, image_id, mask_id) = (alloc(), alloc(), alloc());
            let mut p = pdf.page(page_id);
            p.parent(tree)
                .media_box(Rect::new(0.0, 0.0, w, h))
                .contents(content_id);
            let mut resources = p.resources();
            resources.x_objects().pair(image_name, image_id);
            if !page.words.is_empty() {
                let mut fonts = resources.fonts();
                for (k, [id, ..]) in font_ids.iter().enumerate() {
                    fonts.pair(Name(font_name(k).as_bytes()), *id);
                }
            }
            resources.finish();
            p.finish();
            let orientation = write_image(&mut pdf, &page.image, image_id, mask_id);
            let mut content = Content::new();
            content
                .save_state()
                .transform(placement(orientation, w, h))
                .x_object(image_name)
                .restore_state();
            let content = if page.words.is_empty() {
                content.finish().into_vec()
            } else {
                font.show_words(&mut content, page);
                miniz_oxide::deflate::compress_to_vec_zlib(&content.finish(), TEXT_COMPRESSION)
            };
            let mut stream = pdf.stream(content_id, &content);
            if !page.words.is_empty() {
                stream.filter(Filter::FlateDecode);
            }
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

/// Writes a page's image XObject (and its soft mask, if any); returns the orientation in which
/// it is to be placed.
fn write_image(pdf: &mut Pdf, image: &PageImage, image_id: Ref, mask_id: Ref) -> Orientation {
    match image {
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
        PageImage::Bilevel {
            data,
            width,
            height,
        } => {
            let mut x = pdf.image_xobject(image_id, data);
            x.filter(Filter::CcittFaxDecode);
            x.width(*width as i32)
                .height(*height as i32)
                .bits_per_component(1);
            x.decode_parms()
                .k(-1)
                .columns(*width as i32)
                .rows(*height as i32);
            x.color_space().device_gray();
            Orientation::Normal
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
    }
}

/// The resource name of the text layer's font `k`.
fn font_name(k: usize) -> String {
    format!("T{k}")
}

/// The text layer's fonts: Type 3 fonts (ISO 32000-1 §9.6.5) whose every code shows one empty
/// glyph of advance 1 em, with a ToUnicode map giving each code its character; the characters
/// of the document's words in order of first appearance, 256 to a font.
struct TextFont {
    chars: Vec<char>,
    index: std::collections::HashMap<char, usize>,
}

impl TextFont {
    fn new(pages: &[Page]) -> Self {
        let mut font = TextFont {
            chars: Vec::new(),
            index: std::collections::HashMap::new(),
        };
        let words = pages.iter().flat_map(|p| &p.words);
        for c in words.flat_map(|w| w.text.chars()).chain([WORD_SPACE]) {
            font.index.entry(c).or_insert_with(|| {
                font.chars.push(c);
                font.chars.len() - 1
            });
        }
        font
    }

    fn count(&self) -> usize {
        self.chars.len().div_ceil(CODES_PER_FONT)
    }

    /// Writes each font (its dictionary, ToUnicode map and descriptor at `ids[k]`) and the
    /// empty glyph.
    fn write(&self, pdf: &mut Pdf, ids: &[[Ref; 3]], glyph_id: Ref) {
        if ids.is_empty() {
            return;
        }
        let mut glyph = Content::new();
        glyph.start_color_glyph(GLYPH_ADVANCE);
        pdf.stream(glyph_id, &glyph.finish());
        let glyph_name = Name(b"g");
        let bbox = Rect::new(0.0, DESCENT, GLYPH_ADVANCE, ASCENT);
        for (k, (chars, &[font_id, cmap_id, descriptor_id])) in
            self.chars.chunks(CODES_PER_FONT).zip(ids).enumerate()
        {
            let last = (chars.len() - 1) as u8;
            let mut font = pdf.type3_font(font_id);
            font.bbox(bbox)
                .matrix([1.0 / UNITS_PER_EM, 0.0, 0.0, 1.0 / UNITS_PER_EM, 0.0, 0.0])
                .first_char(0)
                .last_char(last)
                .widths(chars.iter().map(|_| GLYPH_ADVANCE))
                .to_unicode(cmap_id)
                .font_descriptor(descriptor_id);
            font.char_procs().pair(glyph_name, glyph_id);
            font.encoding_custom()
                .differences()
                .consecutive(0, chars.iter().map(|_| glyph_name));
            font.resources();
            font.finish();
            let font_name = format!("DocamText{k}");
            pdf.font_descriptor(descriptor_id)
                .name(Name(font_name.as_bytes()))
                .flags(FontFlags::NON_SYMBOLIC)
                .bbox(bbox)
                .italic_angle(0.0)
                .ascent(ASCENT)
                .descent(DESCENT)
                .cap_height(ASCENT)
                .stem_v(0.0);
            let mut cmap = UnicodeCmap::<u8>::new(
                Name(b"docam-text"),
                SystemInfo {
                    registry: Str(b"Adobe"),
                    ordering: Str(b"Identity"),
                    supplement: 0,
                },
            );
            for (code, &c) in chars.iter().enumerate() {
                cmap.pair(code as u8, c);
            }
            pdf.cmap(cmap_id, &cmap.finish());
        }
    }

    /// The content that shows the page's words, invisible, each on its box.
    fn show_words(&self, content: &mut Content, page: &Page) {
        let sx = page.size_pt.0 / f64::from(page.size_px.0);
        let sy = page.size_pt.1 / f64::from(page.size_px.1);
        content
            .begin_text()
            .set_text_rendering_mode(TextRenderingMode::Invisible);
        for (i, word) in page.words.iter().enumerate() {
            let size = f64::from(word.height) * sy;
            let width = f64::from(word.width) * sx;
            let n = word.text.chars().count() as f64;
            let x = f64::from(word.left) * sx;
            let ascent = f64::from(ASCENT / UNITS_PER_EM);
            let baseline = page.size_pt.1 - (f64::from(word.top) * sy + ascent * size);
            let advance = f64::from(GLYPH_ADVANCE / UNITS_PER_EM) * size;
            content
                .set_horizontal_scaling((100.0 * width / (n * advance)) as f32)
                .set_text_matrix([1.0, 0.0, 0.0, 1.0, x as f32, baseline as f32]);
            // A space after each word but a line's last, so that extraction breaks words whose
            // boxes touch; it falls beyond the box, where it shows nothing.
            let line_goes_on = page
                .words
                .get(i + 1)
                .is_some_and(|next| next.line == word.line);
            let space = line_goes_on.then_some(WORD_SPACE);
            let codes: Vec<usize> = word
                .text
                .chars()
                .chain(space)
                .map(|c| self.index[&c])
                .collect();
            for run in codes.chunk_by(|a, b| a / CODES_PER_FONT == b / CODES_PER_FONT) {
                let bytes: Vec<u8> = run.iter().map(|i| (i % CODES_PER_FONT) as u8).collect();
                content
                    .set_font(
                        Name(font_name(run[0] / CODES_PER_FONT).as_bytes()),
                        size as f32,
                    )
                    .show(Str(&bytes));
            }
        }
        content.end_text();
    }
}

/// The PDF date of a time, in UTC (the civil date from days since 1970-01-01: H. Hinnant's
/// `civil_from_days`).
fn pdf_date(time: SystemTime) -> Date {
    let secs = time
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    Date::new(year.clamp(0, 9999) as u16)
        .month(month as u8)
        .day(day as u8)
        .hour((rem / 3600) as u8)
        .minute((rem % 3600 / 60) as u8)
        .second((rem % 60) as u8)
        .utc_offset_hour(0)
        .utc_offset_minute(0)
}
