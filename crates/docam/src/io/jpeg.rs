//! JPEG decoding (jpeg-decoder) and encoding (jpeg-encoder).

use super::{IoError, check_pixel_limit};
use crate::image::{Image, PixelFormat};

const JPEG: &str = "JPEG";

/// The largest JPEG side in pixels: the frame header stores 16-bit sizes.
pub(crate) const MAX_SIDE: u32 = 65_535;

fn decode_error(e: jpeg_decoder::Error) -> IoError {
    match e {
        jpeg_decoder::Error::Io(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            IoError::Truncated { format: JPEG }
        }
        jpeg_decoder::Error::Io(io) => IoError::Corrupt {
            format: JPEG,
            detail: io.to_string(),
        },
        jpeg_decoder::Error::Format(detail) => IoError::Corrupt {
            format: JPEG,
            detail,
        },
        jpeg_decoder::Error::Unsupported(feature) => IoError::UnsupportedFeature {
            format: JPEG,
            feature: format!("{feature:?}"),
        },
        jpeg_decoder::Error::Internal(e) => IoError::Corrupt {
            format: JPEG,
            detail: e.to_string(),
        },
    }
}

/// What the headers of a JPEG file say, up to and including its frame header.
pub(crate) struct Header {
    /// Width (pixels).
    pub width: u32,
    /// Height (pixels).
    pub height: u32,
    /// The decoded pixel layout: 1 component → gray, 3 → RGB.
    pub format: PixelFormat,
    /// Whether the frame is DCT-coded (baseline, extended or progressive), as PDF's DCTDecode
    /// requires, rather than lossless.
    pub dct: bool,
}

/// Reads the headers up to the frame header, and refuses what docam does not decode.
fn read_header(decoder: &mut jpeg_decoder::Decoder<&[u8]>) -> Result<Header, IoError> {
    decoder.read_info().map_err(decode_error)?;
    let info = decoder.info().ok_or_else(|| IoError::Corrupt {
        format: JPEG,
        detail: "no frame header".into(),
    })?;
    let format = match info.pixel_format {
        jpeg_decoder::PixelFormat::L8 => PixelFormat::Gray,
        jpeg_decoder::PixelFormat::RGB24 => PixelFormat::Rgb,
        jpeg_decoder::PixelFormat::L16 => {
            return Err(IoError::UnsupportedFeature {
                format: JPEG,
                feature: "lossless coding with more than 8 bits per sample".into(),
            });
        }
        jpeg_decoder::PixelFormat::CMYK32 => {
            return Err(IoError::UnsupportedFeature {
                format: JPEG,
                feature: "CMYK colour".into(),
            });
        }
    };
    Ok(Header {
        width: u32::from(info.width),
        height: u32::from(info.height),
        format,
        dct: info.coding_process != jpeg_decoder::CodingProcess::Lossless,
    })
}

/// The headers of a JPEG file and its EXIF block (TIFF structure) when that comes before the
/// frame header, as Exif requires; the entropy-coded data is not read.
pub(crate) fn header(bytes: &[u8]) -> Result<(Header, Option<Vec<u8>>), IoError> {
    let mut decoder = jpeg_decoder::Decoder::new(bytes);
    let header = read_header(&mut decoder)?;
    Ok((header, decoder.exif_data().map(<[u8]>::to_vec)))
}

/// The stored pixels of a JPEG file and its EXIF block (TIFF structure), if any. The size is
/// checked against `max_pixels` from the frame header, before the pixels are allocated.
pub(crate) fn decode(bytes: &[u8], max_pixels: u64) -> Result<(Image, Option<Vec<u8>>), IoError> {
    let mut decoder = jpeg_decoder::Decoder::new(bytes);
    let Header {
        width,
        height,
        format,
        ..
    } = read_header(&mut decoder)?;
    check_pixel_limit(width, height, max_pixels)?;
    let pixels = decoder.decode().map_err(decode_error)?;
    let expected = width as usize * height as usize * format.channels();
    if pixels.len() != expected {
        // jpeg-decoder returns 16-bit samples for lossless colour images above 8 bits.
        return Err(IoError::UnsupportedFeature {
            format: JPEG,
            feature: "samples of more than 8 bits".into(),
        });
    }
    let exif = decoder.exif_data().map(<[u8]>::to_vec);
    Ok((Image::from_vec(width, height, format, pixels)?, exif))
}

/// The resolution of the colour (chroma) channels of a colour JPEG.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ChromaSubsampling {
    /// 4:2:0: one chroma sample per 2 × 2 pixels, box-averaged (libjpeg's and OpenCV's default;
    /// the usual choice for photographs and scans, about 1.5× faster to encode than `Full`).
    #[default]
    Half,
    /// 4:4:4: chroma at full resolution, for sharp coloured detail (coloured text, thin lines).
    Full,
}

/// How [`super::encode_jpeg`] writes a JPEG.
#[derive(Debug, Clone, PartialEq)]
pub struct JpegOptions {
    /// The quality 1–100 (the IJG scale of libjpeg). Default 90.
    pub quality: u8,
    /// The chroma resolution of colour images (default [`ChromaSubsampling::Half`]); gray images
    /// have none.
    pub chroma: ChromaSubsampling,
    /// The resolution written in the JFIF header (dots per inch, rounded to an integer,
    /// 1–65 535), so that viewers and printers know the physical size; `None` writes no unit.
    pub dpi: Option<f64>,
    /// An EXIF block (TIFF structure, without the `Exif\0\0` prefix) to embed as an APP1
    /// segment, at most 65 527 bytes; `None` writes none.
    pub exif: Option<Vec<u8>>,
}

impl Default for JpegOptions {
    fn default() -> Self {
        Self {
            quality: 90,
            chroma: ChromaSubsampling::Half,
            dpi: None,
            exif: None,
        }
    }
}

/// The JFIF density for a resolution in dots per inch.
fn density(dpi: f64) -> Result<jpeg_encoder::PixelDensity, IoError> {
    if !(dpi.is_finite() && (0.5..65_535.5).contains(&dpi)) {
        return Err(IoError::InvalidResolution(format!(
            "a JPEG's resolution must be 1 to 65535 dpi, got {dpi}"
        )));
    }
    Ok(jpeg_encoder::PixelDensity::dpi(dpi.round() as u16))
}

fn encode_error(e: jpeg_encoder::EncodingError) -> IoError {
    IoError::Encode {
        format: JPEG,
        detail: e.to_string(),
    }
}

/// The JPEG encoding of `image` (baseline, standard Huffman tables). An RGBA image is written as
/// RGB: JPEG has no alpha, and the alpha channel is dropped.
pub(crate) fn encode(image: &Image, options: &JpegOptions) -> Result<Vec<u8>, IoError> {
    if !(1..=100).contains(&options.quality) {
        return Err(IoError::InvalidQuality(options.quality));
    }
    let (width, height) = (image.width(), image.height());
    let (Ok(w16), Ok(h16)) = (u16::try_from(width), u16::try_from(height)) else {
        return Err(IoError::TooLargeForFormat {
            width,
            height,
            format: JPEG,
            max_side: MAX_SIDE,
        });
    };
    let mut out = Vec::with_capacity(image.data().len() / 8);
    let mut encoder = jpeg_encoder::Encoder::new(&mut out, options.quality);
    encoder.set_sampling_factor(match options.chroma {
        ChromaSubsampling::Half => jpeg_encoder::SamplingFactor::F_2_2,
        ChromaSubsampling::Full => jpeg_encoder::SamplingFactor::F_1_1,
    });
    encoder.set_chroma_subsampling_method(jpeg_encoder::ChromaSubsamplingMethod::Average);
    if let Some(dpi) = options.dpi {
        encoder.set_density(density(dpi)?);
    }
    if let Some(exif) = &options.exif {
        encoder.add_exif_metadata(exif).map_err(encode_error)?;
    }
    let color = match image.format() {
        PixelFormat::Gray => jpeg_encoder::ColorType::Luma,
        PixelFormat::Rgb => jpeg_encoder::ColorType::Rgb,
        PixelFormat::Rgba => jpeg_encoder::ColorType::Rgba,
    };
    encoder
        .encode(image.data(), w16, h16, color)
        .map_err(encode_error)?;
    Ok(out)
}
