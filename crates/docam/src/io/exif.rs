//! What docam reads from EXIF: the orientation and the focal length in pixels.

use super::Orientation;
use crate::camera::equivalent_focal_to_pixels;

/// Which EXIF fields gave [`ExifInfo::focal_px`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ExifFocalRule {
    /// FocalLengthIn35mmFilm, by the diagonal rule (rule 1 of [`ExifInfo`]).
    Equivalent35mm,
    /// FocalLength with FocalPlaneXResolution and its unit (rule 2 of [`ExifInfo`]).
    FocalPlaneResolution,
    /// No usable focal length in the file.
    #[default]
    None,
}

/// The EXIF facts docam uses, with the focal length turned into pixels.
///
/// # The focal length rule
/// The pinhole camera of Sec. 5 needs the focal length in **pixels** of the image at hand (the f
/// of K, Eq. 78 with the usual pixel scaling). EXIF gives it in millimetres, in two ways; docam
/// takes the first that is present and valid:
///
/// 1. **FocalLengthIn35mmFilm** (tag 0xA405, f₃₅ in mm, 0 = unknown): Exif defines it as the
///    focal length of a 35 mm film camera with the same angle of view. The angle matched is the
///    **diagonal** one (the crop factor of a sensor is the ratio of the diagonals), and the
///    36 × 24 mm frame's diagonal is √(36² + 24²) = 43.27 mm. So
///    `f_px = f₃₅ · √(w² + h²) / 43.27 mm`, with w × h the image in pixels. The rule holds for
///    any aspect ratio and both orientations (the diagonal does not turn). The other rule one
///    meets, `f₃₅ / 36 mm · long side`, matches widths instead and agrees only for 3:2 images:
///    it gives 3.8 % less for a 4:3 photo and 4.8 % more for 16:9, so it is not used.
///    If the image was cropped after capture the field no longer describes it (nothing in the
///    file tells); resizing is harmless because the rule scales with the pixel diagonal.
/// 2. **FocalLength** (0x920A, mm) with the sensor's pixel pitch from **FocalPlaneXResolution**
///    (0xA20E, pixels per unit) and **FocalPlaneResolutionUnit** (0xA210: 2 = inch, 3 = cm, as
///    Exif defines, and the TIFF/EP extensions 4 = mm, 5 = µm; absent means inch, the Exif
///    default): `f_px = f_mm · FocalPlaneXResolution / unit_mm`. That resolution counts pixels
///    of the image as the camera recorded it, PixelXDimension (0xA002) wide; when that tag is
///    present and differs from the stored width, the pitch is scaled by stored width /
///    PixelXDimension (the file was resized, the tags not updated). Square pixels are assumed.
/// 3. Otherwise no focal length ([`ExifFocalRule::None`]); the scanner then falls back to other
///    sources (the page's vanishing points, a prior).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExifInfo {
    /// The Orientation tag; [`Orientation::Normal`] when absent or out of range.
    pub orientation: Orientation,
    /// The focal length in pixels of the image (the same for the stored and the displayed
    /// image: square pixels), by the rule above; `None` without one.
    pub focal_px: Option<f64>,
    /// Which fields gave `focal_px`.
    pub focal_rule: ExifFocalRule,
    /// FocalLength as written (mm), when present and positive.
    pub focal_length_mm: Option<f64>,
    /// FocalLengthIn35mmFilm as written (mm), when present and nonzero.
    pub focal_length_35mm: Option<f64>,
    /// Why EXIF data present in the file could not be read in full (then the fields above are
    /// what could be read); `None` when it was read or absent.
    pub warning: Option<String>,
}

/// The length of one FocalPlaneResolutionUnit in millimetres, for the values docam accepts.
fn resolution_unit_mm(unit: u32) -> Option<f64> {
    match unit {
        2 => Some(25.4),
        3 => Some(10.0),
        4 => Some(1.0),
        5 => Some(0.001),
        _ => None,
    }
}

/// The first value of a field as a positive finite number, from any numeric EXIF type.
fn positive(exif: &exif::Exif, tag: exif::Tag) -> Option<f64> {
    let field = exif.get_field(tag, exif::In::PRIMARY)?;
    let v = match &field.value {
        exif::Value::Rational(r) => r.first().map(exif::Rational::to_f64),
        exif::Value::SRational(r) => r.first().map(exif::SRational::to_f64),
        exif::Value::Float(f) => f.first().map(|&x| f64::from(x)),
        exif::Value::Double(d) => d.first().copied(),
        other => other.get_uint(0).map(f64::from),
    }?;
    (v.is_finite() && v > 0.0).then_some(v)
}

fn uint(exif: &exif::Exif, tag: exif::Tag) -> Option<u32> {
    exif.get_field(tag, exif::In::PRIMARY)?.value.get_uint(0)
}

impl ExifInfo {
    /// The EXIF facts of a TIFF-structured EXIF block (the APP1 payload after `Exif\0\0`, or a
    /// PNG eXIf chunk), for an image **stored** `width × height` pixels (before the orientation
    /// is applied).
    ///
    /// Unreadable data never fails: what could be read is kept and [`ExifInfo::warning`] says
    /// what went wrong.
    ///
    /// ```
    /// use docam::io::{ExifInfo, ExifFocalRule, Orientation};
    /// // A big-endian TIFF block with one IFD entry: Orientation (0x0112) = 6.
    /// let tiff = [
    ///     b'M', b'M', 0, 42, 0, 0, 0, 8, // header, IFD0 at offset 8
    ///     0, 1, // one entry
    ///     0x01, 0x12, 0, 3, 0, 0, 0, 1, 0, 6, 0, 0, // tag, SHORT, count 1, value 6
    ///     0, 0, 0, 0, // no next IFD
    /// ];
    /// let info = ExifInfo::from_tiff(&tiff, 4000, 3000);
    /// assert_eq!(info.orientation, Orientation::Rotate90);
    /// assert_eq!(info.focal_rule, ExifFocalRule::None);
    /// assert_eq!(info.warning, None);
    /// ```
    #[must_use]
    pub fn from_tiff(tiff: &[u8], width: u32, height: u32) -> Self {
        let mut reader = exif::Reader::new();
        reader.continue_on_error(true);
        let (exif, warning) = match reader.read_raw(tiff.to_vec()) {
            Ok(exif) => (exif, None),
            Err(exif::Error::PartialResult(partial)) => {
                let (exif, errors) = partial.into_inner();
                let what = errors
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join("; ");
                (exif, Some(format!("EXIF data partly unreadable: {what}")))
            }
            Err(e) => {
                return ExifInfo {
                    warning: Some(format!("EXIF data unreadable: {e}")),
                    ..ExifInfo::default()
                };
            }
        };
        let orientation = uint(&exif, exif::Tag::Orientation)
            .and_then(Orientation::from_exif)
            .unwrap_or_default();
        let focal_length_mm = positive(&exif, exif::Tag::FocalLength);
        let focal_length_35mm = positive(&exif, exif::Tag::FocalLengthIn35mmFilm);
        let (focal_px, focal_rule) = if let Some(f35) = focal_length_35mm {
            (
                Some(equivalent_focal_to_pixels(f35, width, height)),
                ExifFocalRule::Equivalent35mm,
            )
        } else if let Some(px_per_mm) = focal_plane_px_per_mm(&exif, width) {
            match focal_length_mm {
                Some(f) => (Some(f * px_per_mm), ExifFocalRule::FocalPlaneResolution),
                None => (None, ExifFocalRule::None),
            }
        } else {
            (None, ExifFocalRule::None)
        };
        let focal_px = focal_px.filter(|f| f.is_finite() && *f > 0.0);
        ExifInfo {
            orientation,
            focal_px,
            focal_rule: if focal_px.is_some() {
                focal_rule
            } else {
                ExifFocalRule::None
            },
            focal_length_mm,
            focal_length_35mm,
            warning,
        }
    }
}

/// Pixels of the stored image per millimetre of the focal plane, from FocalPlaneXResolution,
/// its unit and PixelXDimension (rule 2 of [`ExifInfo`]).
fn focal_plane_px_per_mm(exif: &exif::Exif, width: u32) -> Option<f64> {
    let resolution = positive(exif, exif::Tag::FocalPlaneXResolution)?;
    let unit = uint(exif, exif::Tag::FocalPlaneResolutionUnit).unwrap_or(2);
    let recorded = resolution / resolution_unit_mm(unit)?;
    let rescale = match uint(exif, exif::Tag::PixelXDimension) {
        Some(recorded_width) if recorded_width > 0 => f64::from(width) / f64::from(recorded_width),
        _ => 1.0,
    };
    Some(recorded * rescale)
}
