//! Integration tests of `docam::io`: decoding JPEG and PNG layouts, format detection and errors,
//! the pixel limit, EXIF orientation and focal length (from EXIF blocks written by hand here),
//! encoding, atomic writes and PDF documents (parsed back for their facts).
//!
//! Every test file is made in the test: PNG and JPEG through the `png` and `jpeg-encoder` crates
//! directly (not through docam's encoders) where the decoder is under test, EXIF blocks by the
//! small TIFF writer below, written from the TIFF 6.0 / Exif 2.32 layout.

use std::path::PathBuf;

use crate::common::noise;
use docam::image::{Image, PixelFormat};
use docam::io::{
    ChromaSubsampling, Decoded, ExifFocalRule, ImageFormat, IoError, JpegOptions, Orientation,
    PageSize, PdfDocument, PngOptions, ReadOptions, decode_image, encode_jpeg, encode_png,
    read_image, write_jpeg, write_png,
};

// ------------------------------------------------------------------------------------------
// Helpers: images, files, CRC-32, PNG chunks, a TIFF/EXIF writer, JPEG segments.
// ------------------------------------------------------------------------------------------

/// A smooth image with a distinct, asymmetric pattern: JPEG keeps it well.
fn smooth(width: u32, height: u32, format: PixelFormat) -> Image {
    Image::from_fn(width, height, format, |x, y, p| {
        let v = [
            (x * 255 / width) as u8,
            (y * 255 / height) as u8,
            ((x + 2 * y) * 255 / (width + 2 * height)) as u8,
            200,
        ];
        let n = p.len();
        p.copy_from_slice(&v[..n]);
    })
    .unwrap()
}

fn psnr(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mse = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2))
        .sum::<f64>()
        / a.len() as f64;
    10.0 * (255.0f64 * 255.0 / mse).log10()
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("docam-io-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn decode(bytes: &[u8]) -> Result<Decoded, IoError> {
    decode_image(bytes, &ReadOptions::default())
}

/// CRC-32 (ISO 3309 / ITU-T V.42, as PNG uses), bit by bit.
fn crc32(parts: &[&[u8]]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for part in parts {
        for &b in *part {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
    }
    !crc
}

/// A PNG chunk: length, type, data, CRC of type and data.
fn png_chunk(kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let mut out = (data.len() as u32).to_be_bytes().to_vec();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    out.extend_from_slice(&crc32(&[kind, data]).to_be_bytes());
    out
}

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];

/// `png` with `chunk` inserted right after IHDR (signature 8 bytes + IHDR 25 bytes).
fn insert_after_ihdr(png: &[u8], chunk: &[u8]) -> Vec<u8> {
    let mut out = png[..33].to_vec();
    out.extend_from_slice(chunk);
    out.extend_from_slice(&png[33..]);
    out
}

/// A PNG written by the `png` crate directly.
fn png_file(
    width: u32,
    height: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
    setup: impl FnOnce(&mut png::Encoder<'_, &mut Vec<u8>>),
) -> Vec<u8> {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, width, height);
    e.set_color(color);
    e.set_depth(depth);
    setup(&mut e);
    let mut w = e.write_header().unwrap();
    w.write_image_data(data).unwrap();
    w.finish().unwrap();
    out
}

/// A JPEG written by the `jpeg-encoder` crate directly (4:4:4 at quality ≥ 90).
fn jpeg_file(image: &Image, quality: u8) -> Vec<u8> {
    let mut out = Vec::new();
    let e = jpeg_encoder::Encoder::new(&mut out, quality);
    let color = match image.format() {
        PixelFormat::Gray => jpeg_encoder::ColorType::Luma,
        PixelFormat::Rgb => jpeg_encoder::ColorType::Rgb,
        PixelFormat::Rgba => jpeg_encoder::ColorType::Rgba,
    };
    e.encode(
        image.data(),
        image.width() as u16,
        image.height() as u16,
        color,
    )
    .unwrap();
    out
}

/// `jpeg` with an APP1 Exif segment holding `tiff` inserted right after SOI.
fn with_app1(jpeg: &[u8], tiff: &[u8]) -> Vec<u8> {
    let mut out = vec![0xFF, 0xD8, 0xFF, 0xE1];
    out.extend_from_slice(&((tiff.len() + 8) as u16).to_be_bytes());
    out.extend_from_slice(b"Exif\0\0");
    out.extend_from_slice(tiff);
    out.extend_from_slice(&jpeg[2..]);
    out
}

/// One TIFF field value.
#[derive(Clone, Copy)]
enum V {
    Short(u16),
    Long(u32),
    Rational(u32, u32),
}

/// A TIFF structure (TIFF 6.0 §2) with IFD0 entries and, if any, an Exif sub-IFD (pointer tag
/// 0x8769) with its own entries; `little` picks the byte order (II or MM). Entries are sorted
/// by tag as TIFF requires; rationals are stored after the IFDs.
fn tiff(little: bool, ifd0: &[(u16, V)], exif_ifd: &[(u16, V)]) -> Vec<u8> {
    let u16b = |v: u16| {
        if little {
            v.to_le_bytes()
        } else {
            v.to_be_bytes()
        }
    };
    let u32b = |v: u32| {
        if little {
            v.to_le_bytes()
        } else {
            v.to_be_bytes()
        }
    };
    let mut ifd0: Vec<(u16, V)> = ifd0.to_vec();
    if !exif_ifd.is_empty() {
        ifd0.push((0x8769, V::Long(0))); // offset patched below
    }
    ifd0.sort_by_key(|e| e.0);
    let mut exif_ifd = exif_ifd.to_vec();
    exif_ifd.sort_by_key(|e| e.0);
    let ifd_len = |n: usize| 2 + 12 * n + 4;
    let ifd0_at = 8usize;
    let exif_at = ifd0_at + ifd_len(ifd0.len());
    let mut data_at = exif_at
        + if exif_ifd.is_empty() {
            0
        } else {
            ifd_len(exif_ifd.len())
        };
    let mut out = Vec::new();
    out.extend_from_slice(if little { b"II" } else { b"MM" });
    out.extend_from_slice(&u16b(42));
    out.extend_from_slice(&u32b(ifd0_at as u32));
    let mut extra = Vec::new();
    let mut write_ifd = |out: &mut Vec<u8>, entries: &[(u16, V)]| {
        out.extend_from_slice(&u16b(entries.len() as u16));
        for &(tag, v) in entries {
            out.extend_from_slice(&u16b(tag));
            match v {
                V::Short(s) => {
                    out.extend_from_slice(&u16b(3));
                    out.extend_from_slice(&u32b(1));
                    out.extend_from_slice(&u16b(s));
                    out.extend_from_slice(&[0, 0]);
                }
                V::Long(l) => {
                    let l = if tag == 0x8769 { exif_at as u32 } else { l };
                    out.extend_from_slice(&u16b(4));
                    out.extend_from_slice(&u32b(1));
                    out.extend_from_slice(&u32b(l));
                }
                V::Rational(n, d) => {
                    out.extend_from_slice(&u16b(5));
                    out.extend_from_slice(&u32b(1));
                    out.extend_from_slice(&u32b(data_at as u32));
                    extra.extend_from_slice(&u32b(n));
                    extra.extend_from_slice(&u32b(d));
                    data_at += 8;
                }
            }
        }
        out.extend_from_slice(&u32b(0)); // no next IFD
    };
    write_ifd(&mut out, &ifd0);
    assert_eq!(out.len(), exif_at);
    if !exif_ifd.is_empty() {
        write_ifd(&mut out, &exif_ifd);
    }
    out.extend_from_slice(&extra);
    out
}

const ORIENTATION: u16 = 0x0112;
const FOCAL_LENGTH: u16 = 0x920A;
const FOCAL_35: u16 = 0xA405;
const FOCAL_PLANE_X_RES: u16 = 0xA20E;
const FOCAL_PLANE_UNIT: u16 = 0xA210;
const PIXEL_X_DIMENSION: u16 = 0xA002;

const ALL_ORIENTATIONS: [u16; 8] = [1, 2, 3, 4, 5, 6, 7, 8];

/// The stored image that displays as `shown` under EXIF orientation `value`, built from the
/// TIFF 6.0 definition of the tag: where the stored 0th row and 0th column are in the displayed
/// image (1: top/left, 2: top/right, 3: bottom/right, 4: bottom/left, 5: left/top,
/// 6: right/top, 7: right/bottom, 8: left/bottom).
fn stored_for(shown: &Image, value: u16) -> Image {
    let (row0, col0) = match value {
        1 => ("top", "left"),
        2 => ("top", "right"),
        3 => ("bottom", "right"),
        4 => ("bottom", "left"),
        5 => ("left", "top"),
        6 => ("right", "top"),
        7 => ("right", "bottom"),
        8 => ("left", "bottom"),
        _ => unreachable!(),
    };
    let (w, h) = (shown.width(), shown.height());
    // Stored rows run along the displayed rows when row 0 is at the top or bottom, else along the
    // displayed columns.
    let rows_are_rows = row0 == "top" || row0 == "bottom";
    let (sw, sh) = if rows_are_rows { (w, h) } else { (h, w) };
    Image::from_fn(sw, sh, shown.format(), |c, r, p| {
        let (x, y) = if rows_are_rows {
            let y = if row0 == "top" { r } else { h - 1 - r };
            let x = if col0 == "left" { c } else { w - 1 - c };
            (x, y)
        } else {
            let x = if row0 == "left" { r } else { w - 1 - r };
            let y = if col0 == "top" { c } else { h - 1 - c };
            (x, y)
        };
        p.copy_from_slice(shown.pixel(x, y).unwrap());
    })
    .unwrap()
}

// ------------------------------------------------------------------------------------------
// Decoding layouts.
// ------------------------------------------------------------------------------------------

#[test]
fn png_gray_rgb_and_rgba_decode_to_the_same_pixels() {
    for (format, color) in [
        (PixelFormat::Gray, png::ColorType::Grayscale),
        (PixelFormat::Rgb, png::ColorType::Rgb),
        (PixelFormat::Rgba, png::ColorType::Rgba),
    ] {
        let img = noise(37, 23, format, 1);
        let file = png_file(37, 23, color, png::BitDepth::Eight, img.data(), |_| {});
        let d = decode(&file).unwrap();
        assert_eq!(d.format, ImageFormat::Png);
        assert_eq!(d.image, img, "{format:?}");
        assert_eq!(d.exif, Default::default());
    }
}

/// A zlib stream (RFC 1950) of stored, uncompressed DEFLATE blocks (RFC 1951 §3.2.4).
fn zlib_stored(data: &[u8]) -> Vec<u8> {
    let mut out = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = data.chunks(65_535).collect();
    for (i, block) in blocks.iter().enumerate() {
        out.push(u8::from(i + 1 == blocks.len())); // BFINAL, BTYPE = 00
        let len = block.len() as u16;
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(&(!len).to_le_bytes());
        out.extend_from_slice(block);
    }
    let (mut a, mut b) = (1u32, 0u32);
    for &x in data {
        a = (a + u32::from(x)) % 65_521;
        b = (b + a) % 65_521;
    }
    out.extend_from_slice(&((b << 16) | a).to_be_bytes());
    out
}

#[test]
fn interlaced_png_decodes_like_the_plain_one() {
    // The `png` crate's encoder does not interlace, so the Adam7 passes (PNG §8.2: start x,
    // start y, step x, step y) are laid out here, each row with filter type 0.
    let (w, h) = (9u32, 7u32);
    let img = noise(w, h, PixelFormat::Rgb, 2);
    let passes = [
        (0, 0, 8, 8),
        (4, 0, 8, 8),
        (0, 4, 4, 8),
        (2, 0, 4, 4),
        (0, 2, 2, 4),
        (1, 0, 2, 2),
        (0, 1, 1, 2),
    ];
    let mut raw = Vec::new();
    for (x0, y0, dx, dy) in passes {
        let xs: Vec<u32> = (x0..w).step_by(dx).collect();
        if xs.is_empty() {
            continue;
        }
        for y in (y0..h).step_by(dy) {
            raw.push(0);
            for &x in &xs {
                raw.extend_from_slice(img.pixel(x, y).unwrap());
            }
        }
    }
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&w.to_be_bytes());
    ihdr.extend_from_slice(&h.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 1]); // 8-bit RGB, deflate, filter method 0, Adam7
    let file = [
        &PNG_SIGNATURE[..],
        &png_chunk(b"IHDR", &ihdr),
        &png_chunk(b"IDAT", &zlib_stored(&raw)),
        &png_chunk(b"IEND", &[]),
    ]
    .concat();
    assert_eq!(decode(&file).unwrap().image, img);
}

#[test]
fn sixteen_bit_png_samples_round_to_the_nearest_8_bit_value() {
    let values: [u16; 8] = [0, 128, 129, 385, 386, 32_896, 65_407, 65_535];
    let be: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    let file = png_file(
        8,
        1,
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        &be,
        |_| {},
    );
    let d = decode(&file).unwrap();
    assert_eq!(d.image.format(), PixelFormat::Gray);
    let expected: Vec<u8> = values
        .iter()
        .map(|&v| (f64::from(v) * 255.0 / 65_535.0).round() as u8)
        .collect();
    assert_eq!(d.image.data(), &expected[..]);

    // 16-bit RGBA: every channel reduced the same way.
    let rgba: [u16; 4] = [65_535, 257 * 17, 128, 257 * 200 + 129];
    let be: Vec<u8> = rgba.iter().flat_map(|v| v.to_be_bytes()).collect();
    let file = png_file(
        1,
        1,
        png::ColorType::Rgba,
        png::BitDepth::Sixteen,
        &be,
        |_| {},
    );
    let expected: Vec<u8> = rgba
        .iter()
        .map(|&v| (f64::from(v) / 257.0).round() as u8)
        .collect();
    assert_eq!(expected, [255, 17, 0, 201]);
    assert_eq!(decode(&file).unwrap().image.data(), &expected[..]);
}

#[test]
fn palette_png_expands_to_rgb_and_with_transparency_to_rgba() {
    let palette = [10, 20, 30, 200, 100, 50, 0, 255, 0];
    let indices = [0u8, 1, 2, 1, 0, 2];
    let file = png_file(
        3,
        2,
        png::ColorType::Indexed,
        png::BitDepth::Eight,
        &indices,
        |e| {
            e.set_palette(palette.to_vec());
        },
    );
    let d = decode(&file).unwrap();
    assert_eq!(d.image.format(), PixelFormat::Rgb);
    let expected: Vec<u8> = indices
        .iter()
        .flat_map(|&i| palette[3 * i as usize..3 * i as usize + 3].to_vec())
        .collect();
    assert_eq!(d.image.data(), &expected[..]);

    let alphas = [255u8, 128, 0];
    let file = png_file(
        3,
        2,
        png::ColorType::Indexed,
        png::BitDepth::Eight,
        &indices,
        |e| {
            e.set_palette(palette.to_vec());
            e.set_trns(alphas.to_vec());
        },
    );
    let d = decode(&file).unwrap();
    assert_eq!(d.image.format(), PixelFormat::Rgba);
    let expected: Vec<u8> = indices
        .iter()
        .flat_map(|&i| {
            let i = i as usize;
            [
                palette[3 * i],
                palette[3 * i + 1],
                palette[3 * i + 2],
                alphas[i],
            ]
        })
        .collect();
    assert_eq!(d.image.data(), &expected[..]);
}

#[test]
fn gray_alpha_png_expands_to_rgba_with_the_gray_in_each_colour() {
    let ga = [0u8, 255, 100, 50, 255, 0, 7, 7];
    let file = png_file(
        2,
        2,
        png::ColorType::GrayscaleAlpha,
        png::BitDepth::Eight,
        &ga,
        |_| {},
    );
    let d = decode(&file).unwrap();
    assert_eq!(d.image.format(), PixelFormat::Rgba);
    assert_eq!(
        d.image.data(),
        &[
            0, 0, 0, 255, 100, 100, 100, 50, 255, 255, 255, 0, 7, 7, 7, 7
        ]
    );
    // 16-bit gray + alpha: reduced, then expanded.
    let ga16: Vec<u8> = [65_535u16, 0, 257 * 9, 257 * 3]
        .iter()
        .flat_map(|v| v.to_be_bytes())
        .collect();
    let file = png_file(
        2,
        1,
        png::ColorType::GrayscaleAlpha,
        png::BitDepth::Sixteen,
        &ga16,
        |_| {},
    );
    assert_eq!(
        decode(&file).unwrap().image.data(),
        &[255, 255, 255, 0, 9, 9, 9, 3]
    );
}

#[test]
fn low_bit_depth_gray_png_scales_to_the_full_8_bit_range() {
    // 1-bit: 0 → 0, 1 → 255. Four pixels 1, 0, 1, 1 in the high bits of one byte.
    let file = png_file(
        4,
        1,
        png::ColorType::Grayscale,
        png::BitDepth::One,
        &[0b1011_0000],
        |_| {},
    );
    assert_eq!(decode(&file).unwrap().image.data(), &[255, 0, 255, 255]);
    // 4-bit: v → 17 v.
    let file = png_file(
        2,
        1,
        png::ColorType::Grayscale,
        png::BitDepth::Four,
        &[0x5F],
        |_| {},
    );
    assert_eq!(decode(&file).unwrap().image.data(), &[85, 255]);
}

#[test]
fn jpeg_gray_and_rgb_decode_close_to_the_encoded_image() {
    for format in [PixelFormat::Gray, PixelFormat::Rgb] {
        let img = smooth(120, 80, format);
        let d = decode(&jpeg_file(&img, 95)).unwrap();
        assert_eq!(d.format, ImageFormat::Jpeg);
        assert_eq!(d.image.format(), format);
        assert_eq!((d.image.width(), d.image.height()), (120, 80));
        let p = psnr(img.data(), d.image.data());
        assert!(p > 38.0, "{format:?}: PSNR {p:.1} dB");
    }
}

#[test]
fn progressive_and_subsampled_jpeg_decode() {
    let img = smooth(97, 61, PixelFormat::Rgb);
    for (progressive, sampling) in [
        (false, jpeg_encoder::SamplingFactor::F_2_2),
        (true, jpeg_encoder::SamplingFactor::F_2_1),
        (true, jpeg_encoder::SamplingFactor::F_1_1),
    ] {
        let mut file = Vec::new();
        let mut e = jpeg_encoder::Encoder::new(&mut file, 92);
        e.set_progressive(progressive);
        e.set_sampling_factor(sampling);
        e.encode(img.data(), 97, 61, jpeg_encoder::ColorType::Rgb)
            .unwrap();
        let d = decode(&file).unwrap();
        let p = psnr(img.data(), d.image.data());
        assert!(
            p > 33.0,
            "progressive {progressive}, {sampling:?}: PSNR {p:.1} dB"
        );
    }
}

// ------------------------------------------------------------------------------------------
// Format detection and errors.
// ------------------------------------------------------------------------------------------

#[test]
fn the_format_comes_from_the_signature_not_the_file_name() {
    let dir = scratch_dir("signature");
    let img = noise(5, 4, PixelFormat::Rgb, 3);
    let png_named_jpg = dir.join("photo.jpg");
    std::fs::write(
        &png_named_jpg,
        encode_png(&img, &PngOptions::default()).unwrap(),
    )
    .unwrap();
    let d = read_image(&png_named_jpg, &ReadOptions::default()).unwrap();
    assert_eq!(d.format, ImageFormat::Png);
    assert_eq!(d.image, img);

    let jpeg_named_png = dir.join("scan.png");
    std::fs::write(
        &jpeg_named_png,
        jpeg_file(&smooth(16, 16, PixelFormat::Gray), 90),
    )
    .unwrap();
    assert_eq!(
        read_image(&jpeg_named_png, &ReadOptions::default())
            .unwrap()
            .format,
        ImageFormat::Jpeg
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn text_is_not_an_image_and_other_formats_are_named_as_unsupported() {
    assert!(matches!(decode(b"hello, world"), Err(IoError::NotAnImage)));
    assert!(matches!(decode(&[]), Err(IoError::NotAnImage)));
    for (bytes, name) in [
        (&b"GIF89a\x10\x00\x10\x00"[..], "GIF"),
        (&b"RIFF\x24\x00\x00\x00WEBPVP8 "[..], "WebP"),
        (&b"II*\x00\x08\x00\x00\x00"[..], "TIFF"),
        (&b"%PDF-1.7\n"[..], "PDF"),
    ] {
        match decode(bytes) {
            Err(IoError::UnsupportedFormat { format }) => assert_eq!(format, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let message = decode(b"GIF89a\x10\x00").unwrap_err().to_string();
    assert!(message.contains("GIF"), "{message}");
}

#[test]
fn truncated_files_are_reported_as_truncated() {
    let img = smooth(64, 48, PixelFormat::Rgb);
    let png = encode_png(&noise(64, 48, PixelFormat::Rgb, 4), &PngOptions::default()).unwrap();
    let jpeg = jpeg_file(&img, 90);
    for (name, file) in [("PNG", &png), ("JPEG", &jpeg)] {
        for frac in [0.5, 0.9] {
            let cut = &file[..(file.len() as f64 * frac) as usize];
            match decode(cut) {
                Err(IoError::Truncated { format }) => assert_eq!(format, name),
                other => panic!("{name} cut at {frac}: {other:?}"),
            }
        }
    }
}

#[test]
fn damaged_png_data_is_reported_as_corrupt() {
    let mut png = encode_png(&noise(32, 32, PixelFormat::Gray, 5), &PngOptions::default()).unwrap();
    let mid = png.len() / 2;
    png[mid] ^= 0xFF; // inside IDAT: its CRC no longer matches
    assert!(matches!(
        decode(&png),
        Err(IoError::Corrupt { format: "PNG", .. })
    ));
}

#[test]
fn a_missing_file_is_a_read_error_naming_it() {
    let path = std::env::temp_dir().join("docam-no-such-file-4711.jpg");
    match read_image(&path, &ReadOptions::default()) {
        Err(IoError::Read { path: p, source }) => {
            assert_eq!(p, path);
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("{other:?}"),
    }
}

// ------------------------------------------------------------------------------------------
// The pixel limit.
// ------------------------------------------------------------------------------------------

#[test]
fn a_huge_png_header_is_refused_before_any_pixel_is_allocated() {
    // IHDR of 60 000 × 60 000 RGBA (14.4 GB decoded) and no image data: the limit must speak
    // before the decoder wants the data (it would report truncation) or the buffer.
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&60_000u32.to_be_bytes());
    ihdr.extend_from_slice(&60_000u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    let file = [&PNG_SIGNATURE[..], &png_chunk(b"IHDR", &ihdr)].concat();
    match decode(&file) {
        Err(IoError::TooLarge {
            width: 60_000,
            height: 60_000,
            max_pixels,
        }) => assert_eq!(max_pixels, docam::io::DEFAULT_MAX_PIXELS),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_huge_jpeg_header_is_refused_before_any_pixel_is_allocated() {
    // SOI, then a baseline frame header (SOF0) of 65 000 × 65 000 RGB and nothing else.
    let mut file = vec![0xFF, 0xD8, 0xFF, 0xC0, 0, 17, 8];
    file.extend_from_slice(&65_000u16.to_be_bytes()); // height
    file.extend_from_slice(&65_000u16.to_be_bytes()); // width
    file.extend_from_slice(&[3, 1, 0x11, 0, 2, 0x11, 0, 3, 0x11, 0]);
    assert!(matches!(
        decode(&file),
        Err(IoError::TooLarge {
            width: 65_000,
            height: 65_000,
            ..
        })
    ));
}

#[test]
fn the_pixel_limit_is_an_option_and_inclusive() {
    let img = noise(10, 10, PixelFormat::Gray, 6);
    let png = encode_png(&img, &PngOptions::default()).unwrap();
    let jpeg = jpeg_file(&img, 90);
    for file in [&png, &jpeg] {
        let at = ReadOptions {
            max_pixels: 100,
            ..ReadOptions::default()
        };
        assert!(decode_image(file, &at).is_ok());
        let below = ReadOptions {
            max_pixels: 99,
            ..ReadOptions::default()
        };
        assert!(matches!(
            decode_image(file, &below),
            Err(IoError::TooLarge {
                width: 10,
                height: 10,
                max_pixels: 99
            })
        ));
    }
}

// ------------------------------------------------------------------------------------------
// EXIF orientation.
// ------------------------------------------------------------------------------------------

#[test]
fn all_eight_png_exif_orientations_display_the_intended_image_exactly() {
    // An asymmetric 5×3 image: every pixel distinct, so any wrong turn or flip shows.
    let shown = Image::from_fn(5, 3, PixelFormat::Rgb, |x, y, p| {
        p.copy_from_slice(&[x as u8 * 40, y as u8 * 90, 7]);
    })
    .unwrap();
    for value in ALL_ORIENTATIONS {
        let stored = stored_for(&shown, value);
        for little in [false, true] {
            let exif = tiff(little, &[(ORIENTATION, V::Short(value))], &[]);
            let file = insert_after_ihdr(
                &encode_png(&stored, &PngOptions::default()).unwrap(),
                &png_chunk(b"eXIf", &exif),
            );
            let d = decode(&file).unwrap();
            assert_eq!(d.exif.orientation.exif_value() as u16, value);
            assert_eq!(
                d.image, shown,
                "orientation {value}, little-endian {little}"
            );
            // Without applying, the stored pixels come back.
            let raw = decode_image(
                &file,
                &ReadOptions {
                    apply_orientation: false,
                    ..ReadOptions::default()
                },
            )
            .unwrap();
            assert_eq!(raw.image, stored, "orientation {value}");
        }
    }
}

#[test]
fn all_eight_jpeg_exif_orientations_turn_the_decoded_pixels() {
    let shown = smooth(48, 32, PixelFormat::Rgb);
    for value in ALL_ORIENTATIONS {
        let stored = stored_for(&shown, value);
        let exif = tiff(false, &[(ORIENTATION, V::Short(value))], &[]);
        let file = with_app1(&jpeg_file(&stored, 95), &exif);
        let d = decode(&file).unwrap();
        assert_eq!(
            d.exif.orientation,
            Orientation::from_exif(u32::from(value)).unwrap()
        );
        assert_eq!(
            (d.image.width(), d.image.height()),
            (48, 32),
            "orientation {value}"
        );
        // Exactly the decoded stored pixels, moved by the TIFF definition of the tag.
        let raw = decode_image(
            &file,
            &ReadOptions {
                apply_orientation: false,
                ..ReadOptions::default()
            },
        )
        .unwrap();
        assert_eq!(
            stored_for(&d.image, value),
            raw.image,
            "orientation {value}"
        );
        let p = psnr(shown.data(), d.image.data());
        assert!(p > 38.0, "orientation {value}: PSNR {p:.1} dB");
    }
}

#[test]
fn an_orientation_outside_1_to_8_or_absent_means_as_stored() {
    let img = noise(4, 3, PixelFormat::Gray, 7);
    let png = encode_png(&img, &PngOptions::default()).unwrap();
    for exif in [
        tiff(false, &[(ORIENTATION, V::Short(0))], &[]),
        tiff(false, &[(ORIENTATION, V::Short(9))], &[]),
        tiff(true, &[(0x010F, V::Short(1))], &[]), // another tag only
    ] {
        let d = decode(&insert_after_ihdr(&png, &png_chunk(b"eXIf", &exif))).unwrap();
        assert_eq!(d.exif.orientation, Orientation::Normal);
        assert_eq!(d.image, img);
    }
}

#[test]
fn unreadable_exif_is_a_warning_not_an_error() {
    let img = smooth(16, 16, PixelFormat::Rgb);
    let file = with_app1(&jpeg_file(&img, 90), b"MM\0*\xFF\xFF\xFF\xFF garbage");
    let d = decode(&file).unwrap();
    assert_eq!(d.exif.orientation, Orientation::Normal);
    assert_eq!(d.exif.focal_px, None);
    assert!(d.exif.warning.is_some());
    assert_eq!((d.image.width(), d.image.height()), (16, 16));
}

// ------------------------------------------------------------------------------------------
// EXIF focal length.
// ------------------------------------------------------------------------------------------

/// The decoded EXIF facts of a `width × height` JPEG carrying `exif`.
fn exif_of(width: u32, height: u32, exif: &[u8]) -> docam::io::ExifInfo {
    let img = Image::filled(width, height, PixelFormat::Gray, &[128]).unwrap();
    decode(&with_app1(&jpeg_file(&img, 50), exif)).unwrap().exif
}

#[test]
fn the_35mm_equivalent_focal_length_scales_with_the_image_diagonal() {
    // 28 mm equivalent on a 400 × 300 image: f = 28 · 500 / 43.2666 px.
    let exif = tiff(
        false,
        &[],
        &[
            (FOCAL_35, V::Short(28)),
            (FOCAL_LENGTH, V::Rational(425, 100)),
        ],
    );
    let info = exif_of(400, 300, &exif);
    assert_eq!(info.focal_rule, ExifFocalRule::Equivalent35mm);
    assert_eq!(info.focal_length_35mm, Some(28.0));
    assert_eq!(info.focal_length_mm, Some(4.25));
    let expected = 28.0 * 500.0 / (36.0f64.hypot(24.0));
    assert!((info.focal_px.unwrap() - expected).abs() < 1e-9 * expected);
    assert!((docam::camera::FULL_FRAME_DIAGONAL_MM - 36.0f64.hypot(24.0)).abs() < 1e-12);
}

#[test]
fn the_35mm_rule_gives_the_same_pixels_in_both_orientations() {
    // A portrait photo stored sideways (orientation 6) and the same photo stored upright.
    let a = exif_of(
        400,
        300,
        &tiff(
            true,
            &[(ORIENTATION, V::Short(6))],
            &[(FOCAL_35, V::Short(26))],
        ),
    );
    let b = exif_of(300, 400, &tiff(true, &[], &[(FOCAL_35, V::Short(26))]));
    assert_eq!(a.focal_px, b.focal_px);
    assert!(a.focal_px.is_some());
}

#[test]
fn without_a_35mm_value_the_focal_plane_resolution_gives_the_pixel_pitch() {
    // 4.25 mm lens, 1000 px per cm on the focal plane → 100 px/mm → 425 px.
    let exif = tiff(
        false,
        &[],
        &[
            (FOCAL_LENGTH, V::Rational(425, 100)),
            (FOCAL_PLANE_X_RES, V::Rational(1000, 1)),
            (FOCAL_PLANE_UNIT, V::Short(3)),
        ],
    );
    let info = exif_of(400, 300, &exif);
    assert_eq!(info.focal_rule, ExifFocalRule::FocalPlaneResolution);
    assert!((info.focal_px.unwrap() - 425.0).abs() < 1e-9);

    // The default unit is the inch: 2540 px/inch = 100 px/mm.
    let exif = tiff(
        true,
        &[],
        &[
            (FOCAL_LENGTH, V::Rational(5, 1)),
            (FOCAL_PLANE_X_RES, V::Rational(2540, 1)),
        ],
    );
    assert!((exif_of(400, 300, &exif).focal_px.unwrap() - 500.0).abs() < 1e-9);

    // Recorded 800 px wide, the file is 400 px wide: the pitch halves.
    let exif = tiff(
        false,
        &[],
        &[
            (FOCAL_LENGTH, V::Rational(425, 100)),
            (FOCAL_PLANE_X_RES, V::Rational(1000, 1)),
            (FOCAL_PLANE_UNIT, V::Short(3)),
            (PIXEL_X_DIMENSION, V::Long(800)),
        ],
    );
    assert!((exif_of(400, 300, &exif).focal_px.unwrap() - 212.5).abs() < 1e-9);
}

#[test]
fn a_35mm_value_of_zero_means_unknown_and_falls_back() {
    let exif = tiff(
        false,
        &[],
        &[
            (FOCAL_35, V::Short(0)),
            (FOCAL_LENGTH, V::Rational(4, 1)),
            (FOCAL_PLANE_X_RES, V::Rational(100, 1)),
            (FOCAL_PLANE_UNIT, V::Short(4)),
        ],
    );
    let info = exif_of(400, 300, &exif);
    assert_eq!(info.focal_length_35mm, None);
    assert_eq!(info.focal_rule, ExifFocalRule::FocalPlaneResolution);
    assert!((info.focal_px.unwrap() - 400.0).abs() < 1e-9);
}

#[test]
fn a_focal_length_without_sensor_size_gives_no_pixels() {
    for exif in [
        tiff(false, &[], &[(FOCAL_LENGTH, V::Rational(425, 100))]),
        // A unit docam does not know.
        tiff(
            false,
            &[],
            &[
                (FOCAL_LENGTH, V::Rational(425, 100)),
                (FOCAL_PLANE_X_RES, V::Rational(1000, 1)),
                (FOCAL_PLANE_UNIT, V::Short(1)),
            ],
        ),
        // A zero denominator.
        tiff(
            false,
            &[],
            &[
                (FOCAL_LENGTH, V::Rational(4, 0)),
                (FOCAL_PLANE_X_RES, V::Rational(1000, 1)),
            ],
        ),
    ] {
        let info = exif_of(400, 300, &exif);
        assert_eq!(info.focal_px, None);
        assert_eq!(info.focal_rule, ExifFocalRule::None);
    }
}

// ------------------------------------------------------------------------------------------
// Encoding.
// ------------------------------------------------------------------------------------------

#[test]
fn png_encoding_round_trips_every_format_exactly() {
    for format in [PixelFormat::Gray, PixelFormat::Rgb, PixelFormat::Rgba] {
        let img = noise(33, 17, format, 8);
        for compression in [
            docam::io::PngCompression::Fast,
            docam::io::PngCompression::Balanced,
            docam::io::PngCompression::High,
        ] {
            let png = encode_png(
                &img,
                &PngOptions {
                    compression,
                    dpi: None,
                },
            )
            .unwrap();
            assert_eq!(
                decode(&png).unwrap().image,
                img,
                "{format:?} {compression:?}"
            );
        }
    }
}

#[test]
fn jpeg_quality_trades_size_for_fidelity_and_must_be_1_to_100() {
    let img = smooth(160, 120, PixelFormat::Rgb);
    let mut last: Option<(usize, f64)> = None;
    for quality in [30, 60, 90, 100] {
        let jpeg = encode_jpeg(
            &img,
            &JpegOptions {
                quality,
                ..JpegOptions::default()
            },
        )
        .unwrap();
        let p = psnr(img.data(), decode(&jpeg).unwrap().image.data());
        if let Some((size, prev)) = last {
            assert!(
                jpeg.len() > size,
                "quality {quality}: {} ≤ {size} bytes",
                jpeg.len()
            );
            assert!(p > prev, "quality {quality}: {p:.2} ≤ {prev:.2} dB");
        }
        last = Some((jpeg.len(), p));
    }
    for quality in [0, 101] {
        let o = JpegOptions {
            quality,
            ..JpegOptions::default()
        };
        assert!(matches!(encode_jpeg(&img, &o), Err(IoError::InvalidQuality(q)) if q == quality));
    }
}

#[test]
fn jpeg_of_gray_stays_gray_and_rgba_drops_its_alpha() {
    let gray = smooth(40, 30, PixelFormat::Gray);
    let d = decode(&encode_jpeg(&gray, &JpegOptions::default()).unwrap()).unwrap();
    assert_eq!(d.image.format(), PixelFormat::Gray);

    let rgba = smooth(40, 30, PixelFormat::Rgba);
    let d = decode(&encode_jpeg(&rgba, &JpegOptions::default()).unwrap()).unwrap();
    assert_eq!(d.image.format(), PixelFormat::Rgb);
    let rgb: Vec<u8> = rgba
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    assert!(psnr(&rgb, d.image.data()) > 38.0);
}

/// The (H, V) sampling factors of each component in the JPEG's frame header (SOF0).
fn sampling_factors(jpeg: &[u8]) -> Vec<(u8, u8)> {
    let sof = find(jpeg, &[0xFF, 0xC0]).expect("a baseline frame header");
    let n = jpeg[sof + 9] as usize;
    (0..n)
        .map(|i| {
            let hv = jpeg[sof + 10 + 3 * i + 1];
            (hv >> 4, hv & 0x0F)
        })
        .collect()
}

#[test]
fn chroma_is_halved_by_default_and_kept_whole_on_request() {
    // Fine coloured detail: a red/blue checkerboard of 1-pixel squares on equal luminance is
    // lost at half chroma resolution and kept at full.
    let img = Image::from_fn(64, 64, PixelFormat::Rgb, |x, y, p| {
        p.copy_from_slice(if (x + y) % 2 == 0 {
            &[200, 40, 40]
        } else {
            &[40, 40, 255]
        });
    })
    .unwrap();
    let half = encode_jpeg(&img, &JpegOptions::default()).unwrap();
    let full = encode_jpeg(
        &img,
        &JpegOptions {
            chroma: ChromaSubsampling::Full,
            ..JpegOptions::default()
        },
    )
    .unwrap();
    assert_eq!(sampling_factors(&half), [(2, 2), (1, 1), (1, 1)]);
    assert_eq!(sampling_factors(&full), [(1, 1), (1, 1), (1, 1)]);
    let p_half = psnr(img.data(), decode(&half).unwrap().image.data());
    let p_full = psnr(img.data(), decode(&full).unwrap().image.data());
    assert!(
        p_full > p_half + 6.0,
        "full {p_full:.1} dB, half {p_half:.1} dB"
    );
    // A gray image has one component whatever the option.
    let gray = smooth(16, 16, PixelFormat::Gray);
    assert_eq!(
        sampling_factors(&encode_jpeg(&gray, &JpegOptions::default()).unwrap()),
        [(1, 1)]
    );
}

#[test]
fn a_jpeg_side_above_65535_pixels_is_refused() {
    let wide = Image::new(65_536, 1, PixelFormat::Gray).unwrap();
    assert!(matches!(
        encode_jpeg(&wide, &JpegOptions::default()),
        Err(IoError::TooLargeForFormat {
            width: 65_536,
            max_side: 65_535,
            ..
        })
    ));
}

#[test]
fn the_resolution_is_written_in_the_jfif_and_phys_headers() {
    let img = smooth(20, 10, PixelFormat::Rgb);
    let jpeg = encode_jpeg(
        &img,
        &JpegOptions {
            dpi: Some(300.0),
            ..JpegOptions::default()
        },
    )
    .unwrap();
    // APP0 JFIF: FF E0, length, "JFIF\0", version (2 bytes), units (1 = dpi), X and Y density.
    let app0 = jpeg
        .windows(5)
        .position(|w| w == b"JFIF\0")
        .expect("a JFIF header");
    assert_eq!(jpeg[app0 + 7], 1);
    assert_eq!(&jpeg[app0 + 8..app0 + 12], &[1, 44, 1, 44]); // 300, 300

    let png = encode_png(
        &img,
        &PngOptions {
            dpi: Some(300.0),
            ..PngOptions::default()
        },
    )
    .unwrap();
    // pHYs: pixels per metre in x and y, unit 1 (metre). 300 / 0.0254 = 11811.02.
    let phys = png
        .windows(4)
        .position(|w| w == b"pHYs")
        .expect("a pHYs chunk");
    assert_eq!(&png[phys + 4..phys + 8], &11_811u32.to_be_bytes());
    assert_eq!(&png[phys + 8..phys + 12], &11_811u32.to_be_bytes());
    assert_eq!(png[phys + 12], 1);

    for dpi in [0.0, -1.0, f64::NAN, 70_000.0] {
        let j = JpegOptions {
            dpi: Some(dpi),
            ..JpegOptions::default()
        };
        assert!(
            matches!(encode_jpeg(&img, &j), Err(IoError::InvalidResolution(_))),
            "{dpi}"
        );
    }
    for dpi in [0.0, -1.0, f64::INFINITY] {
        let p = PngOptions {
            dpi: Some(dpi),
            ..PngOptions::default()
        };
        assert!(
            matches!(encode_png(&img, &p), Err(IoError::InvalidResolution(_))),
            "{dpi}"
        );
    }
}

#[test]
fn an_exif_block_given_to_the_jpeg_encoder_is_read_back() {
    let exif = tiff(
        false,
        &[(ORIENTATION, V::Short(8))],
        &[(FOCAL_35, V::Short(50))],
    );
    let stored = smooth(30, 20, PixelFormat::Rgb);
    let jpeg = encode_jpeg(
        &stored,
        &JpegOptions {
            exif: Some(exif),
            ..JpegOptions::default()
        },
    )
    .unwrap();
    let d = decode(&jpeg).unwrap();
    assert_eq!(d.exif.orientation, Orientation::Rotate270);
    assert_eq!(d.exif.focal_rule, ExifFocalRule::Equivalent35mm);
    assert_eq!((d.image.width(), d.image.height()), (20, 30));
}

// ------------------------------------------------------------------------------------------
// Atomic writes.
// ------------------------------------------------------------------------------------------

#[test]
fn a_failing_write_leaves_the_existing_output_intact() {
    let dir = scratch_dir("atomic");
    let path = dir.join("page.jpg");
    let old = jpeg_file(&smooth(8, 8, PixelFormat::Rgb), 90);
    std::fs::write(&path, &old).unwrap();

    // The encoder refuses: nothing replaces the old file.
    let img = smooth(8, 8, PixelFormat::Rgb);
    let bad = JpegOptions {
        quality: 0,
        ..JpegOptions::default()
    };
    assert!(write_jpeg(&path, &img, &bad).is_err());
    assert!(
        write_jpeg(
            &path,
            &Image::new(70_000, 1, PixelFormat::Gray).unwrap(),
            &JpegOptions::default()
        )
        .is_err()
    );
    assert!(PdfDocument::new().write(&path).is_err());
    assert_eq!(std::fs::read(&path).unwrap(), old);

    // A directory in the way of the rename: the write fails, nothing is left behind.
    let blocked = dir.join("blocked.png");
    std::fs::create_dir(&blocked).unwrap();
    std::fs::write(blocked.join("inside"), b"keep").unwrap();
    assert!(matches!(
        write_png(&blocked, &img, &PngOptions::default()),
        Err(IoError::Write { .. })
    ));
    assert_eq!(std::fs::read(blocked.join("inside")).unwrap(), b"keep");

    // A good write replaces the file, and only the two entries remain.
    write_png(&path, &img, &PngOptions::default()).unwrap();
    assert_eq!(
        read_image(&path, &ReadOptions::default()).unwrap().image,
        img
    );
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["blocked.png", "page.jpg"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

// ------------------------------------------------------------------------------------------
// PDF, parsed back for minimal facts.
// ------------------------------------------------------------------------------------------

/// The numbers of every `/MediaBox [...]` in file order.
fn media_boxes(pdf: &[u8]) -> Vec<[f64; 4]> {
    let text = String::from_utf8_lossy(pdf);
    text.match_indices("/MediaBox [")
        .map(|(i, m)| {
            let rest = &text[i + m.len()..];
            let inner = &rest[..rest.find(']').unwrap()];
            let v: Vec<f64> = inner
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

/// The number of page objects (`/Type /Page`, not `/Pages`).
fn page_objects(pdf: &[u8]) -> usize {
    let text = String::from_utf8_lossy(pdf);
    text.match_indices("/Type /Page")
        .filter(|(i, m)| !text[i + m.len()..].starts_with('s'))
        .count()
}

/// The `/Count` of the page tree.
fn page_tree_count(pdf: &[u8]) -> usize {
    let text = String::from_utf8_lossy(pdf);
    let i = text.find("/Count ").unwrap();
    text[i + 7..]
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// The dictionaries and data of every image XObject stream, in file order.
fn image_streams(pdf: &[u8]) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(i) = find(&pdf[at..], b"/Subtype /Image") {
        let start = at + i;
        let dict_start = rfind(&pdf[..start], b"<<").unwrap();
        let stream_kw = start + find(&pdf[start..], b"stream\n").unwrap();
        let dict = String::from_utf8_lossy(&pdf[dict_start..stream_kw]).into_owned();
        let li = dict.find("/Length ").unwrap();
        let len: usize = dict[li + 8..]
            .split(|c: char| !c.is_ascii_digit())
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let data_start = stream_kw + b"stream\n".len();
        out.push((dict, pdf[data_start..data_start + len].to_vec()));
        at = data_start + len;
    }
    out
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn rfind(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).rposition(|w| w == needle)
}

/// The six numbers before each ` cm` operator in the file.
fn cm_matrices(pdf: &[u8]) -> Vec<[f64; 6]> {
    let text = String::from_utf8_lossy(pdf);
    text.lines()
        .filter_map(|l| l.strip_suffix(" cm"))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 0.01
}

#[test]
fn a_pdf_has_one_page_per_image_in_order_with_its_physical_size() {
    let a4 = PageSize::Millimetres {
        width: 210.0,
        height: 297.0,
    };
    let mut pdf = PdfDocument::new();
    pdf.add_image(&smooth(210, 297, PixelFormat::Gray), a4)
        .unwrap()
        .add_jpeg(
            jpeg_file(&smooth(300, 150, PixelFormat::Rgb), 80),
            PageSize::Dpi(150.0),
        )
        .unwrap()
        .add_image(&smooth(72, 144, PixelFormat::Rgb), PageSize::Dpi(72.0))
        .unwrap();
    assert_eq!(pdf.page_count(), 3);
    let bytes = pdf.to_bytes().unwrap();
    assert!(bytes.starts_with(b"%PDF-"));
    assert!(bytes.ends_with(b"%%EOF") || bytes.ends_with(b"%%EOF\n"));
    assert_eq!(page_objects(&bytes), 3);
    assert_eq!(page_tree_count(&bytes), 3);
    let boxes = media_boxes(&bytes);
    assert_eq!(boxes.len(), 3);
    // 210 × 297 mm = 595.28 × 841.89 pt; 300 × 150 px at 150 dpi = 2 × 1 in; 72 × 144 px at
    // 72 dpi = 1 × 2 in.
    let expected = [[595.2756, 841.8898], [144.0, 72.0], [72.0, 144.0]];
    for (b, e) in boxes.iter().zip(expected) {
        assert!(
            b[0] == 0.0 && b[1] == 0.0 && close(b[2], e[0]) && close(b[3], e[1]),
            "{b:?}"
        );
    }
}

#[test]
fn jpeg_bytes_are_embedded_verbatim_with_dctdecode() {
    let img = smooth(64, 40, PixelFormat::Rgb);
    let jpeg = jpeg_file(&img, 85);
    let gray = jpeg_file(&smooth(20, 20, PixelFormat::Gray), 85);
    let mut pdf = PdfDocument::new();
    pdf.add_jpeg(jpeg.clone(), PageSize::Dpi(300.0))
        .unwrap()
        .add_jpeg(gray.clone(), PageSize::Dpi(300.0))
        .unwrap();
    let bytes = pdf.to_bytes().unwrap();
    let streams = image_streams(&bytes);
    assert_eq!(streams.len(), 2);
    for ((dict, data), (file, space, w, h)) in streams.iter().zip([
        (&jpeg, "/DeviceRGB", 64, 40),
        (&gray, "/DeviceGray", 20, 20),
    ]) {
        assert_eq!(data, file, "the stream is the JPEG file");
        assert!(dict.contains("/Filter /DCTDecode"), "{dict}");
        assert!(dict.contains(space), "{dict}");
        assert!(dict.contains(&format!("/Width {w}")) && dict.contains(&format!("/Height {h}")));
    }
    assert!(find(&bytes, &jpeg).is_some());
}

/// A PNG file around a PDF FlateDecode + PNG-predictor stream of 8-bit samples: the stream is
/// exactly the IDAT data of such a PNG (same zlib format, same per-row filter bytes).
fn png_around(stream: &[u8], width: u32, height: u32, color_type: u8) -> Vec<u8> {
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&width.to_be_bytes());
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[8, color_type, 0, 0, 0]);
    [
        &PNG_SIGNATURE[..],
        &png_chunk(b"IHDR", &ihdr),
        &png_chunk(b"IDAT", stream),
        &png_chunk(b"IEND", &[]),
    ]
    .concat()
}

#[test]
fn flate_pages_decode_back_to_the_exact_pixels_and_alpha() {
    let gray = noise(31, 17, PixelFormat::Gray, 9);
    let rgba = noise(23, 11, PixelFormat::Rgba, 10);
    let mut pdf = PdfDocument::new();
    pdf.add_image(&gray, PageSize::Dpi(10.0))
        .unwrap()
        .add_image(&rgba, PageSize::Dpi(10.0))
        .unwrap();
    let bytes = pdf.to_bytes().unwrap();
    let streams = image_streams(&bytes);
    assert_eq!(streams.len(), 3, "gray, RGB and its soft mask");
    for (dict, _) in &streams {
        assert!(dict.contains("/Filter /FlateDecode"), "{dict}");
        assert!(dict.contains("/Predictor 15"), "{dict}");
    }
    let (g_dict, g) = &streams[0];
    assert!(g_dict.contains("/DeviceGray") && g_dict.contains("/Colors 1"));
    assert_eq!(decode(&png_around(g, 31, 17, 0)).unwrap().image, gray);

    let (rgb_dict, rgb) = &streams[1];
    assert!(rgb_dict.contains("/DeviceRGB") && rgb_dict.contains("/SMask"));
    let (mask_dict, mask) = &streams[2];
    assert!(mask_dict.contains("/DeviceGray"));
    let rgb = decode(&png_around(rgb, 23, 11, 2)).unwrap().image;
    let alpha = decode(&png_around(mask, 23, 11, 0)).unwrap().image;
    let joined: Vec<u8> = rgb
        .data()
        .chunks_exact(3)
        .zip(alpha.data())
        .flat_map(|(c, &a)| [c[0], c[1], c[2], a])
        .collect();
    assert_eq!(joined, rgba.data());
}

#[test]
fn a_jpeg_page_with_an_exif_orientation_is_placed_as_displayed() {
    // Stored 40 × 20 px; orientations 5–8 display 20 × 40, so the page is 20 × 40 pt at 72 dpi.
    let stored = smooth(40, 20, PixelFormat::Rgb);
    for value in ALL_ORIENTATIONS {
        let o = Orientation::from_exif(u32::from(value)).unwrap();
        let file = with_app1(
            &jpeg_file(&stored, 80),
            &tiff(value % 2 == 0, &[(ORIENTATION, V::Short(value))], &[]),
        );
        let mut pdf = PdfDocument::new();
        pdf.add_jpeg(file.clone(), PageSize::Dpi(72.0)).unwrap();
        let bytes = pdf.to_bytes().unwrap();
        let (pw, ph) = if o.swaps_axes() {
            (20.0, 40.0)
        } else {
            (40.0, 20.0)
        };
        let b = media_boxes(&bytes)[0];
        assert!(
            close(b[2], pw) && close(b[3], ph),
            "orientation {value}: {b:?}"
        );
        assert_eq!(image_streams(&bytes)[0].1, file, "still verbatim");
        // The image's unit square point of stored pixel centre (x, y) is
        // ((x + ½) / w, 1 − (y + ½) / h); the page shows it where the displayed pixel is.
        let [a, bb, c, d, e, f] = cm_matrices(&bytes)[0];
        for (x, y) in [(0.0, 0.0), (39.0, 0.0), (12.0, 17.0)] {
            let (p, q) = ((x + 0.5) / 40.0, 1.0 - (y + 0.5) / 20.0);
            let (px, py) = (a * p + c * q + e, bb * p + d * q + f);
            let (xd, yd) = o.stored_to_displayed(x, y, 40, 20);
            // Displayed pixel centre (xd, yd) at 1 pt per pixel, y up from the page bottom.
            assert!(
                close(px, xd + 0.5) && close(py, ph - (yd + 0.5)),
                "orientation {value}, stored ({x}, {y}): page ({px}, {py})"
            );
        }
    }
}

#[test]
fn page_sizes_must_be_finite_positive_and_within_pdf_limits() {
    let img = smooth(100, 100, PixelFormat::Gray);
    let mut pdf = PdfDocument::new();
    for dpi in [0.0, f64::NAN, -300.0] {
        assert!(
            matches!(
                pdf.add_image(&img, PageSize::Dpi(dpi)),
                Err(IoError::InvalidResolution(_))
            ),
            "{dpi} dpi"
        );
    }
    for size in [
        PageSize::Dpi(0.4),    // 100 px at 0.4 dpi = 250 in, beyond 200 in
        PageSize::Dpi(2500.0), // 100 px at 2500 dpi = 2.9 pt, below 3 pt
        PageSize::Millimetres {
            width: 0.0,
            height: 297.0,
        },
        PageSize::Millimetres {
            width: 210.0,
            height: f64::INFINITY,
        },
        PageSize::Millimetres {
            width: -210.0,
            height: 297.0,
        },
    ] {
        assert!(
            matches!(pdf.add_image(&img, size), Err(IoError::InvalidPageSize(_))),
            "{size:?}"
        );
    }
    // The limits themselves are allowed: 100 px at 0.5 dpi = 200 in = 14 400 pt.
    assert!(pdf.add_image(&img, PageSize::Dpi(0.5)).is_ok());
    assert_eq!(pdf.page_count(), 1);
    assert!(matches!(
        PdfDocument::new().to_bytes(),
        Err(IoError::EmptyDocument)
    ));
}

#[test]
fn only_jpeg_bytes_are_accepted_as_a_jpeg_page() {
    let png = encode_png(&smooth(8, 8, PixelFormat::Rgb), &PngOptions::default()).unwrap();
    let mut pdf = PdfDocument::new();
    assert!(matches!(
        pdf.add_jpeg(png, PageSize::Dpi(72.0)),
        Err(IoError::NotJpeg { found: "PNG" })
    ));
    assert!(matches!(
        pdf.add_jpeg(b"GIF89a\x01\x00".to_vec(), PageSize::Dpi(72.0)),
        Err(IoError::NotJpeg { found: "GIF" })
    ));
    assert!(matches!(
        pdf.add_jpeg(b"text".to_vec(), PageSize::Dpi(72.0)),
        Err(IoError::NotJpeg { found: "no image" })
    ));
    let jpeg = jpeg_file(&smooth(8, 8, PixelFormat::Rgb), 80);
    assert!(matches!(
        pdf.add_jpeg(jpeg[..6].to_vec(), PageSize::Dpi(72.0)),
        Err(IoError::Truncated { .. } | IoError::Corrupt { .. })
    ));
    assert_eq!(pdf.page_count(), 0);
}

#[test]
fn a_pdf_is_written_to_a_file() {
    let dir = scratch_dir("pdf");
    let path = dir.join("scan.pdf");
    let mut pdf = PdfDocument::new();
    pdf.add_image(&smooth(50, 70, PixelFormat::Rgb), PageSize::Dpi(100.0))
        .unwrap();
    pdf.write(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(bytes, pdf.to_bytes().unwrap());
    assert_eq!(page_objects(&bytes), 1);
    std::fs::remove_dir_all(&dir).unwrap();
}
