//! PNG decoding and encoding (the `png` crate).

use std::io::Cursor;

use super::format::PNG_SIGNATURE;
use super::{IoError, check_pixel_limit};
use crate::image::{Image, PixelFormat};

const PNG: &str = "PNG";

fn decode_error(e: png::DecodingError) -> IoError {
    match e {
        png::DecodingError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            IoError::Truncated { format: PNG }
        }
        png::DecodingError::LimitsExceeded => IoError::UnsupportedFeature {
            format: PNG,
            feature: "metadata chunks larger than the decoder's memory limit".into(),
        },
        other => IoError::Corrupt {
            format: PNG,
            detail: other.to_string(),
        },
    }
}

/// `round(v / 257)`: the 8-bit value nearest to the 16-bit sample `v` (65 535 = 255 · 257).
fn reduce_16(v: u16) -> u8 {
    // floor((v + 128) / 257) rounds to nearest for integers (257 is odd, so no ties); ≤ 255.
    ((u32::from(v) + 128) / 257) as u8
}

/// The stored pixels of a PNG file and its eXIf block (TIFF structure), if any.
///
/// Palette images become RGB (RGBA with a tRNS chunk), gray below 8 bits is scaled to 8 bits,
/// gray + alpha (or gray with tRNS) becomes RGBA with the gray in R, G and B, and 16-bit samples
/// are rounded to the nearest 8-bit value. The size is checked against `max_pixels` from the
/// IHDR chunk before the pixels are allocated; the one buffer allocated is the larger of the
/// decoded and the final image.
pub(crate) fn decode(bytes: &[u8], max_pixels: u64) -> Result<(Image, Option<Vec<u8>>), IoError> {
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    let ihdr = decoder.read_header_info().map_err(decode_error)?;
    let (width, height) = (ihdr.width, ihdr.height);
    check_pixel_limit(width, height, max_pixels)?;
    let mut reader = decoder.read_info().map_err(decode_error)?;
    let (color, depth) = reader.output_color_type();
    let (format, decoded_channels) = match color {
        png::ColorType::Grayscale => (PixelFormat::Gray, 1),
        png::ColorType::GrayscaleAlpha => (PixelFormat::Rgba, 2),
        png::ColorType::Rgb => (PixelFormat::Rgb, 3),
        png::ColorType::Rgba => (PixelFormat::Rgba, 4),
        png::ColorType::Indexed => {
            return Err(IoError::UnsupportedFeature {
                format: PNG,
                feature: "a palette the decoder did not expand".into(),
            });
        }
    };
    let sixteen = depth == png::BitDepth::Sixteen;
    let pixels = width as usize * height as usize;
    let decoded_len = reader.output_buffer_size().ok_or(IoError::TooLarge {
        width,
        height,
        max_pixels,
    })?;
    let samples = pixels * decoded_channels;
    if decoded_len != samples * if sixteen { 2 } else { 1 } {
        return Err(IoError::UnsupportedFeature {
            format: PNG,
            feature: format!(
                "an expanded layout of {decoded_len} bytes for {width}×{height} pixels"
            ),
        });
    }
    let final_len = pixels * format.channels();
    let mut buf = vec![0u8; decoded_len.max(final_len)];
    reader
        .next_frame(buf.get_mut(..decoded_len).unwrap_or_default())
        .map_err(decode_error)?;
    if sixteen {
        // Big-endian 16-bit samples reduced in place; sample i is written at i ≤ 2i, after its
        // two bytes were read.
        for i in 0..samples {
            let v = u16::from_be_bytes([buf[2 * i], buf[2 * i + 1]]);
            buf[i] = reduce_16(v);
        }
    }
    if decoded_channels == 2 {
        // Gray + alpha expanded to RGBA in place, from the last pixel back: pixel p is read at
        // 2p, 2p + 1 and written at 4p…4p + 3, which lies beyond every unread pixel q < p.
        for p in (0..pixels).rev() {
            let (g, a) = (buf[2 * p], buf[2 * p + 1]);
            buf[4 * p..4 * p + 4].copy_from_slice(&[g, g, g, a]);
        }
    }
    buf.truncate(final_len);
    let exif = reader.info().exif_metadata.as_ref().map(|c| c.to_vec());
    Ok((Image::from_vec(width, height, format, buf)?, exif))
}

/// How much effort the PNG encoder spends on compression (DEFLATE levels of the `png` crate).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum PngCompression {
    /// The `png` crate's fast encoder (fdeflate): several times faster than `Balanced`, files
    /// somewhat larger.
    #[default]
    Fast,
    /// zlib level 6 class compression.
    Balanced,
    /// Slowest, a few percent smaller than `Balanced`.
    High,
}

/// How [`super::encode_png`] writes a PNG.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PngOptions {
    /// The compression effort (default [`PngCompression::Fast`]). Rows are filtered adaptively.
    pub compression: PngCompression,
    /// The resolution written in the pHYs chunk (dots per inch, stored as pixels per metre);
    /// `None` writes no pHYs.
    pub dpi: Option<f64>,
}

fn encode_error(e: png::EncodingError) -> IoError {
    IoError::Encode {
        format: PNG,
        detail: e.to_string(),
    }
}

/// The PNG encoding (8 bits per sample, not interlaced) of `image`.
pub(crate) fn encode(image: &Image, options: &PngOptions) -> Result<Vec<u8>, IoError> {
    let mut out = Vec::with_capacity(image.data().len() / 4);
    let mut encoder = png::Encoder::new(&mut out, image.width(), image.height());
    encoder.set_color(match image.format() {
        PixelFormat::Gray => png::ColorType::Grayscale,
        PixelFormat::Rgb => png::ColorType::Rgb,
        PixelFormat::Rgba => png::ColorType::Rgba,
    });
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(match options.compression {
        PngCompression::Fast => png::Compression::Fast,
        PngCompression::Balanced => png::Compression::Balanced,
        PngCompression::High => png::Compression::High,
    });
    encoder.set_filter(png::Filter::Adaptive);
    if let Some(dpi) = options.dpi {
        let ppm = dpi / 0.0254;
        if !(ppm.is_finite() && ppm >= 0.5 && ppm < f64::from(u32::MAX)) {
            return Err(IoError::InvalidResolution(format!(
                "a PNG's resolution must be a positive number of dpi, got {dpi}"
            )));
        }
        let ppm = ppm.round() as u32;
        encoder.set_pixel_dims(Some(png::PixelDimensions {
            xppu: ppm,
            yppu: ppm,
            unit: png::Unit::Meter,
        }));
    }
    let mut writer = encoder.write_header().map_err(encode_error)?;
    writer
        .write_image_data(image.data())
        .map_err(encode_error)?;
    writer.finish().map_err(encode_error)?;
    Ok(out)
}

/// The zlib stream of the rows of `image`, each row preceded by its PNG filter-type byte: what a
/// PDF FlateDecode filter with `/Predictor 15` (PNG prediction, ISO 32000-1 §7.4.4.4) decodes
/// to the samples. It is the concatenated IDAT data of the PNG encoding, so the PNG encoder's
/// adaptive filtering and fast compressor ([`PngCompression::Fast`]) serve the PDF image too.
pub(crate) fn predicted_zlib(image: &Image) -> Result<Vec<u8>, IoError> {
    let png = encode(image, &PngOptions::default())?;
    let mut idat = Vec::with_capacity(png.len());
    let mut rest = png.get(PNG_SIGNATURE.len()..).unwrap_or_default();
    // Chunks: 4-byte big-endian length, 4-byte type, data, 4-byte CRC.
    while let Some((head, tail)) = rest.split_first_chunk::<8>() {
        let len = u32::from_be_bytes([head[0], head[1], head[2], head[3]]) as usize;
        let (Some(data), Some(after)) = (tail.get(..len), tail.get(len + 4..)) else {
            break;
        };
        if &head[4..] == b"IDAT" {
            idat.extend_from_slice(data);
        }
        rest = after;
    }
    if idat.is_empty() {
        return Err(IoError::Encode {
            format: PNG,
            detail: "the encoder wrote no image data".into(),
        });
    }
    Ok(idat)
}
