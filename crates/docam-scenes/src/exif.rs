//! The EXIF a scene's photo would carry: an orientation tag and a 35 mm-equivalent focal length on
//! some scenes. Scenes are rendered in displayed pixels (what a viewer shows after applying the
//! orientation); [`stored_image`] gives the pixel layout a camera would have written under the tag.
//!
//! [`tiff_block`] encodes the tags as the TIFF structure of an EXIF block (what a JPEG's APP1
//! segment holds); scenes saved as JPEG carry it, with their pixels stored as [`stored_image`]
//! gives them. Scenes saved as PNG carry no EXIF (and are drawn without tags).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use docam::camera::FULL_FRAME_DIAGONAL_MM;
use docam::image::Image;

use crate::SceneError;

/// The EXIF Orientation tag (0x0112) values a phone writes: how the stored pixels are turned for
/// display.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "u16", into = "u16")]
pub enum Orientation {
    /// 1: stored as displayed.
    Normal,
    /// 3: stored upside down; displayed after a 180° turn.
    Rotate180,
    /// 6: the stored rows are the displayed columns from the right (the stored top is the
    /// displayed right side); displayed after turning the stored image 90° clockwise.
    Rotate90Cw,
    /// 8: the stored top is the displayed left side; displayed after turning the stored image
    /// 90° counter-clockwise.
    Rotate90Ccw,
}

impl From<Orientation> for u16 {
    fn from(o: Orientation) -> u16 {
        match o {
            Orientation::Normal => 1,
            Orientation::Rotate180 => 3,
            Orientation::Rotate90Cw => 6,
            Orientation::Rotate90Ccw => 8,
        }
    }
}

impl TryFrom<u16> for Orientation {
    type Error = SceneError;

    fn try_from(v: u16) -> Result<Self, SceneError> {
        match v {
            1 => Ok(Orientation::Normal),
            3 => Ok(Orientation::Rotate180),
            6 => Ok(Orientation::Rotate90Cw),
            8 => Ok(Orientation::Rotate90Ccw),
            _ => Err(SceneError::UnsupportedOrientation(v)),
        }
    }
}

impl From<Orientation> for docam::io::Orientation {
    fn from(o: Orientation) -> Self {
        match o {
            Orientation::Normal => docam::io::Orientation::Normal,
            Orientation::Rotate180 => docam::io::Orientation::Rotate180,
            Orientation::Rotate90Cw => docam::io::Orientation::Rotate90,
            Orientation::Rotate90Ccw => docam::io::Orientation::Rotate270,
        }
    }
}

impl Orientation {
    /// Whether stored width and height are the displayed height and width.
    #[must_use]
    pub fn swaps_axes(self) -> bool {
        matches!(self, Orientation::Rotate90Cw | Orientation::Rotate90Ccw)
    }

    /// The stored-pixel position of the displayed point `p` (pixels, (0, 0) at the centre of the
    /// top-left pixel) in a displayed image of `width × height` pixels. Exact for any real point,
    /// so it maps corners as well as pixel centres.
    ///
    /// ```
    /// use docam_scenes::Orientation;
    /// use nalgebra::Vector2;
    /// // Orientation 6: the displayed top-right pixel is the stored top-left one.
    /// let p = Orientation::Rotate90Cw.stored_point(&Vector2::new(599.0, 0.0), 600, 800);
    /// assert_eq!(p, Vector2::new(0.0, 0.0));
    /// ```
    #[must_use]
    pub fn stored_point(self, p: &Vector2<f64>, width: u32, height: u32) -> Vector2<f64> {
        let (w1, h1) = (f64::from(width) - 1.0, f64::from(height) - 1.0);
        match self {
            Orientation::Normal => *p,
            Orientation::Rotate180 => Vector2::new(w1 - p.x, h1 - p.y),
            // Stored row y_s is displayed column w1 − y_s; stored column x_s is displayed row x_s.
            Orientation::Rotate90Cw => Vector2::new(p.y, w1 - p.x),
            // Stored row y_s is displayed column y_s; stored column x_s is displayed row h1 − x_s.
            Orientation::Rotate90Ccw => Vector2::new(h1 - p.y, p.x),
        }
    }
}

/// The rule turning a focal length in pixels into the 35 mm-equivalent focal length of EXIF tag
/// FocalLengthIn35mmFilm (0xA405): by the diagonal, f₃₅ = f_px · 43.2666 / √(w² + h²), 43.2666 mm
/// being the diagonal of the 36 × 24 mm frame. The tag holds f₃₅ rounded to whole millimetres.
pub const FOCAL_35MM_RULE: &str = "diagonal: f35 = f_px * 43.2666 / hypot(width, height)";

/// The EXIF tags a scene's photo would carry.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Exif {
    /// The Orientation tag, when the photo has one.
    pub orientation: Option<Orientation>,
    /// FocalLengthIn35mmFilm (mm, whole), when the photo has it; from the true focal length by
    /// [`FOCAL_35MM_RULE`].
    pub focal_length_35mm: Option<u16>,
    /// FocalLength and the sensor's FocalPlaneX/YResolution, when the photo has them.
    pub sensor: Option<SensorFocal>,
}

/// FocalLength (0x920A) with FocalPlaneXResolution and FocalPlaneYResolution (0xA20E, 0xA20F) in
/// pixels per centimetre (FocalPlaneResolutionUnit 0xA210 = 3): the focal length in pixels is
/// `focal_length_mm · pixels_per_cm / 10`. Both values are exactly what the file's rationals hold
/// (the focal length in millionths of a millimetre, the resolution in thousandths), so a reader
/// recovers f in pixels to about 1e-6 relative.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorFocal {
    /// The focal length (mm), a multiple of 1e-6.
    pub focal_length_mm: f64,
    /// Pixels per centimetre on the sensor (square pixels), a multiple of 0.001.
    pub pixels_per_cm: f64,
}

impl SensorFocal {
    /// The tags of a lens of `focal_px` pixels on a sensor of `pitch_um` micrometre pixels,
    /// rounded to the rationals the file holds.
    ///
    /// ```
    /// use docam_scenes::exif::SensorFocal;
    /// let s = SensorFocal::from_pitch(3000.0, 1.4);
    /// assert_eq!(s.focal_length_mm, 4.2);
    /// assert!((s.focal_px() / 3000.0 - 1.0).abs() < 1e-6);
    /// ```
    #[must_use]
    pub fn from_pitch(focal_px: f64, pitch_um: f64) -> Self {
        Self {
            focal_length_mm: (focal_px * pitch_um / 1000.0 * MICRO).round() / MICRO,
            pixels_per_cm: (1e4 / pitch_um * MILLI).round() / MILLI,
        }
    }

    /// The focal length in pixels the tags give: `focal_length_mm · pixels_per_cm / 10`.
    #[must_use]
    pub fn focal_px(&self) -> f64 {
        self.focal_length_mm * self.pixels_per_cm / 10.0
    }
}

/// TIFF field types used here.
const SHORT: u16 = 3;
const LONG: u16 = 4;
const RATIONAL: u16 = 5;
const UNDEFINED: u16 = 7;

/// One IFD entry before layout: tag, type, count and the value bytes (big-endian).
struct Entry {
    tag: u16,
    kind: u16,
    count: u32,
    value: Vec<u8>,
}

fn short(tag: u16, v: u16) -> Entry {
    Entry {
        tag,
        kind: SHORT,
        count: 1,
        value: v.to_be_bytes().to_vec(),
    }
}

/// The denominators of the focal length and of the resolution rationals.
const MICRO: f64 = 1e6;
const MILLI: f64 = 1e3;

/// The rational `round(v · den) / den`.
fn rational(tag: u16, v: f64, den: f64) -> Entry {
    let num = (v * den).round().clamp(0.0, f64::from(u32::MAX)) as u32;
    let mut value = num.to_be_bytes().to_vec();
    value.extend_from_slice(&(den as u32).to_be_bytes());
    Entry {
        tag,
        kind: RATIONAL,
        count: 1,
        value,
    }
}

/// Appends an IFD at the end of `out` (its offset is `out.len()`): the entries, a zero link to
/// the next IFD, then the values longer than 4 bytes. `pointer`, if given, is the index of a LONG
/// entry whose value is patched later with the offset of the following IFD.
fn write_ifd(out: &mut Vec<u8>, entries: &[Entry]) {
    let start = out.len();
    let mut data_at = start + 2 + 12 * entries.len() + 4;
    let mut data = Vec::new();
    out.extend_from_slice(&(entries.len() as u16).to_be_bytes());
    for e in entries {
        out.extend_from_slice(&e.tag.to_be_bytes());
        out.extend_from_slice(&e.kind.to_be_bytes());
        out.extend_from_slice(&e.count.to_be_bytes());
        if e.value.len() <= 4 {
            let mut v = e.value.clone();
            v.resize(4, 0);
            out.extend_from_slice(&v);
        } else {
            out.extend_from_slice(&(data_at as u32).to_be_bytes());
            data_at += e.value.len();
            data.extend_from_slice(&e.value);
        }
    }
    out.extend_from_slice(&0u32.to_be_bytes());
    out.extend_from_slice(&data);
}

/// The TIFF structure of an EXIF block holding `exif` (big-endian; without the `Exif\0\0`
/// prefix of a JPEG APP1 segment): IFD0 with Orientation (0x0112) and a pointer (0x8769) to an
/// Exif IFD with ExifVersion 0232, FocalLength, FocalPlaneX/YResolution, FocalPlaneResolutionUnit
/// and FocalLengthIn35mmFilm, each only when present. `None` when there is no tag to write.
///
/// ```
/// use docam_scenes::{Exif, Orientation, exif::tiff_block};
/// let exif = Exif { orientation: Some(Orientation::Rotate90Cw), ..Exif::default() };
/// let tiff = tiff_block(&exif).unwrap();
/// assert_eq!(&tiff[..8], b"MM\0\x2a\0\0\0\x08");
/// assert!(tiff_block(&Exif::default()).is_none());
/// ```
#[must_use]
pub fn tiff_block(exif: &Exif) -> Option<Vec<u8>> {
    let mut sub = Vec::new();
    if exif.sensor.is_some() || exif.focal_length_35mm.is_some() {
        sub.push(Entry {
            tag: 0x9000,
            kind: UNDEFINED,
            count: 4,
            value: b"0232".to_vec(),
        });
    }
    if let Some(s) = exif.sensor {
        sub.push(rational(0x920A, s.focal_length_mm, MICRO));
        sub.push(rational(0xA20E, s.pixels_per_cm, MILLI));
        sub.push(rational(0xA20F, s.pixels_per_cm, MILLI));
        sub.push(short(0xA210, 3));
    }
    if let Some(f) = exif.focal_length_35mm {
        sub.push(short(0xA405, f));
    }
    let mut ifd0 = Vec::new();
    if let Some(o) = exif.orientation {
        ifd0.push(short(0x0112, o.into()));
    }
    if !sub.is_empty() {
        // IFD0 starts at 8 and holds only inline values, so the Exif IFD follows it directly.
        let exif_at = 8 + 2 + 12 * (ifd0.len() + 1) + 4;
        ifd0.push(Entry {
            tag: 0x8769,
            kind: LONG,
            count: 1,
            value: (exif_at as u32).to_be_bytes().to_vec(),
        });
    }
    if ifd0.is_empty() {
        return None;
    }
    let mut out = b"MM\0\x2a\0\0\0\x08".to_vec();
    write_ifd(&mut out, &ifd0);
    if !sub.is_empty() {
        write_ifd(&mut out, &sub);
    }
    Some(out)
}

/// The 35 mm-equivalent focal length (mm, unrounded) of a focal length of `focal_px` pixels in an
/// image of `width × height` pixels, by [`FOCAL_35MM_RULE`]: the inverse of
/// `docam::camera::equivalent_focal_to_pixels`, the rule docam reads EXIF with.
///
/// ```
/// use docam_scenes::exif::focal_35mm;
/// // A 4000 × 3000 photo with f = 3000 px: 3000 · 43.27 / 5000 ≈ 26 mm.
/// assert!((focal_35mm(3000.0, 4000, 3000) - 25.96).abs() < 0.01);
/// let back = docam::camera::equivalent_focal_to_pixels(focal_35mm(3000.0, 4000, 3000), 4000, 3000);
/// assert!((back - 3000.0).abs() < 1e-9);
/// ```
#[must_use]
pub fn focal_35mm(focal_px: f64, width: u32, height: u32) -> f64 {
    focal_px * FULL_FRAME_DIAGONAL_MM / f64::from(width).hypot(f64::from(height))
}

/// The pixels a camera would store for the `displayed` image under orientation `o`: viewing the
/// result with the tag applied gives `displayed` back. Pixel (x, y) of `displayed` lands at
/// [`Orientation::stored_point`] of (x, y).
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam_scenes::{Orientation, exif::stored_image};
/// let shown = Image::from_fn(3, 2, PixelFormat::Gray, |x, y, p| p[0] = (10 * y + x) as u8)?;
/// let stored = stored_image(&shown, Orientation::Rotate90Cw)?;
/// assert_eq!((stored.width(), stored.height()), (2, 3));
/// assert_eq!(stored.pixel(0, 0), shown.pixel(2, 0));
/// # Ok::<(), docam_scenes::SceneError>(())
/// ```
///
/// Errors: none for a valid image ([`SceneError::Image`] cannot occur for a size that already
/// exists, but is passed on rather than hidden).
pub fn stored_image(displayed: &Image, o: Orientation) -> Result<Image, SceneError> {
    let (w, h) = (displayed.width(), displayed.height());
    let (sw, sh) = if o.swaps_axes() { (h, w) } else { (w, h) };
    let c = displayed.channels();
    let src = displayed.data();
    let (wu, hu) = (w as usize, h as usize);
    let image = Image::from_fn(sw, sh, displayed.format(), |xs, ys, px| {
        let (xs, ys) = (xs as usize, ys as usize);
        // The displayed pixel shown at stored (xs, ys): the inverse of `stored_point`.
        let (xd, yd) = match o {
            Orientation::Normal => (xs, ys),
            Orientation::Rotate180 => (wu - 1 - xs, hu - 1 - ys),
            Orientation::Rotate90Cw => (wu - 1 - ys, xs),
            Orientation::Rotate90Ccw => (ys, hu - 1 - xs),
        };
        let at = (yd * wu + xd) * c;
        if let Some(s) = src.get(at..at + c) {
            px.copy_from_slice(s);
        }
    })?;
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use docam::image::PixelFormat;

    #[test]
    fn every_displayed_pixel_lands_where_stored_point_says() {
        let shown = Image::from_fn(5, 3, PixelFormat::Rgb, |x, y, p| {
            p.copy_from_slice(&[x as u8, y as u8, 7])
        })
        .unwrap();
        for o in [
            Orientation::Normal,
            Orientation::Rotate180,
            Orientation::Rotate90Cw,
            Orientation::Rotate90Ccw,
        ] {
            let stored = stored_image(&shown, o).unwrap();
            for y in 0..3 {
                for x in 0..5 {
                    let s = o.stored_point(&Vector2::new(f64::from(x), f64::from(y)), 5, 3);
                    assert_eq!(
                        stored.pixel(s.x as u32, s.y as u32),
                        shown.pixel(x, y),
                        "{o:?}"
                    );
                }
            }
        }
    }

    /// The entries of the IFD at `at`: (tag, type, count, value or offset).
    fn read_ifd(t: &[u8], at: usize) -> Vec<(u16, u16, u32, u32)> {
        let be16 = |i: usize| u16::from_be_bytes([t[i], t[i + 1]]);
        let be32 = |i: usize| u32::from_be_bytes([t[i], t[i + 1], t[i + 2], t[i + 3]]);
        let n = usize::from(be16(at));
        let entries = (0..n)
            .map(|k| {
                let e = at + 2 + 12 * k;
                (be16(e), be16(e + 2), be32(e + 4), be32(e + 8))
            })
            .collect();
        assert_eq!(be32(at + 2 + 12 * n), 0, "a single IFD in each chain");
        entries
    }

    #[test]
    fn tiff_block_holds_every_tag_at_the_offsets_it_declares() {
        let exif = Exif {
            orientation: Some(Orientation::Rotate90Ccw),
            focal_length_35mm: Some(26),
            sensor: Some(SensorFocal::from_pitch(3100.0, 1.22)),
        };
        let t = tiff_block(&exif).unwrap();
        assert_eq!(&t[..8], b"MM\0\x2a\0\0\0\x08");
        let ifd0 = read_ifd(&t, 8);
        assert_eq!(ifd0[0], (0x0112, SHORT, 1, 8 << 16));
        let (tag, kind, count, exif_at) = ifd0[1];
        assert_eq!((tag, kind, count), (0x8769, LONG, 1));
        let sub = read_ifd(&t, exif_at as usize);
        let tags: Vec<u16> = sub.iter().map(|e| e.0).collect();
        assert_eq!(tags, [0x9000, 0x920A, 0xA20E, 0xA20F, 0xA210, 0xA405]);
        assert_eq!(sub[0].3.to_be_bytes(), *b"0232");
        assert_eq!(sub[4], (0xA210, SHORT, 1, 3 << 16));
        assert_eq!(sub[5], (0xA405, SHORT, 1, 26 << 16));
        let rational_at = |off: u32| {
            let o = off as usize;
            let num = u32::from_be_bytes([t[o], t[o + 1], t[o + 2], t[o + 3]]);
            let den = u32::from_be_bytes([t[o + 4], t[o + 5], t[o + 6], t[o + 7]]);
            f64::from(num) / f64::from(den)
        };
        let s = exif.sensor.unwrap();
        assert_eq!(rational_at(sub[1].3), s.focal_length_mm);
        assert_eq!(rational_at(sub[2].3), s.pixels_per_cm);
        assert_eq!(rational_at(sub[3].3), s.pixels_per_cm);
        // The last rational ends the block.
        assert_eq!(sub[3].3 as usize + 8, t.len());
    }

    #[test]
    fn orientation_tags_round_trip_and_others_are_refused() {
        for v in [1u16, 3, 6, 8] {
            assert_eq!(u16::from(Orientation::try_from(v).unwrap()), v);
        }
        assert_eq!(
            Orientation::try_from(2),
            Err(SceneError::UnsupportedOrientation(2))
        );
    }
}
