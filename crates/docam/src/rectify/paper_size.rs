//! Snapping a measured aspect ratio to a standard paper size.

use std::cmp::Ordering;
use std::fmt;
use std::str::FromStr;

/// Millimetres per inch (exact by definition of the international inch).
pub const MM_PER_INCH: f64 = 25.4;

/// The default relative tolerance of [`snap`]: 2 %. A4 and Letter are 9 % apart, Legal and the
/// ID-1 card 4 %, the ID-1 card and Tabloid 2.6 %, so a 2 % window (nearest size wins where two
/// windows overlap) keeps them apart, while catching pages measured with the accuracy that
/// `docam scan` aims at (aspect error p90 ≤ 1.5 % with K from EXIF).
pub const DEFAULT_SNAP_TOLERANCE: f64 = 0.02;

/// The smallest long / short ratio [`snap`] takes for a receipt when no fixed size matches: 2.5,
/// well beyond every fixed size here (the longest is the business card, 1.75).
pub const RECEIPT_MIN_ASPECT: f64 = 2.5;

/// A standard paper size. Fixed sizes have both sides; a receipt is a strip of roll paper of a
/// standard width and any length, so it fixes the physical size but not the aspect ratio.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Paper {
    /// ISO 216 A4, 210 × 297 mm (aspect √2).
    A4,
    /// ISO 216 A5, 148 × 210 mm. Every A size has the aspect √2 (A5 is 0.3 % off A4), so an
    /// aspect cannot tell A5 from A4: [`snap`] never picks A5; ask for it by name.
    A5,
    /// US Letter, 8.5 × 11 in = 215.9 × 279.4 mm (aspect 1.2941).
    Letter,
    /// US Legal, 8.5 × 14 in = 215.9 × 355.6 mm (aspect 1.6471).
    Legal,
    /// US Tabloid / Ledger, 11 × 17 in = 279.4 × 431.8 mm (aspect 1.5455).
    Tabloid,
    /// An ISO/IEC 7810 ID-1 card (bank cards, identity cards, driving licences),
    /// 53.98 × 85.60 mm (aspect 1.5858).
    IdCard,
    /// A US business card, 2 × 3.5 in = 50.8 × 88.9 mm (aspect 1.75).
    BusinessCard,
    /// A till receipt on 80 mm thermal roll paper (the common point-of-sale width): 80 mm wide,
    /// any length.
    Receipt,
    /// A receipt on 58 mm roll paper (card terminals, mobile printers): 58 mm wide, any length.
    Receipt58,
}

/// The sizes [`snap`] chooses among (A5 is left out: see [`Paper::A5`]; receipts are taken
/// separately, see [`RECEIPT_MIN_ASPECT`]).
const AUTO: [Paper; 6] = [
    Paper::A4,
    Paper::Letter,
    Paper::Legal,
    Paper::Tabloid,
    Paper::IdCard,
    Paper::BusinessCard,
];

impl Paper {
    /// Every paper size, in declaration order.
    pub const ALL: [Paper; 9] = [
        Paper::A4,
        Paper::A5,
        Paper::Letter,
        Paper::Legal,
        Paper::Tabloid,
        Paper::IdCard,
        Paper::BusinessCard,
        Paper::Receipt,
        Paper::Receipt58,
    ];

    /// The short side (mm) and, for a fixed size, the long side (mm).
    fn sides_mm(self) -> (f64, Option<f64>) {
        match self {
            Paper::A4 => (210.0, Some(297.0)),
            Paper::A5 => (148.0, Some(210.0)),
            Paper::Letter => (215.9, Some(279.4)),
            Paper::Legal => (215.9, Some(355.6)),
            Paper::Tabloid => (279.4, Some(431.8)),
            Paper::IdCard => (53.98, Some(85.6)),
            Paper::BusinessCard => (50.8, Some(88.9)),
            Paper::Receipt => (80.0, None),
            Paper::Receipt58 => (58.0, None),
        }
    }

    /// The (short, long) sides in millimetres of a fixed size; `None` for a receipt.
    ///
    /// ```
    /// use docam::rectify::Paper;
    /// assert_eq!(Paper::A4.size_mm(), Some((210.0, 297.0)));
    /// assert_eq!(Paper::Receipt.size_mm(), None);
    /// ```
    #[must_use]
    pub fn size_mm(self) -> Option<(f64, f64)> {
        let (short, long) = self.sides_mm();
        long.map(|long| (short, long))
    }

    /// The short side in millimetres: the width of a fixed size held upright, or of a
    /// receipt's roll.
    ///
    /// ```
    /// use docam::rectify::Paper;
    /// assert_eq!((Paper::Letter.short_side_mm(), Paper::Receipt58.short_side_mm()), (215.9, 58.0));
    /// ```
    #[must_use]
    pub fn short_side_mm(self) -> f64 {
        self.sides_mm().0
    }

    /// long / short of a fixed size (≥ 1); `None` for a receipt.
    #[must_use]
    pub fn aspect(self) -> Option<f64> {
        self.size_mm().map(|(short, long)| long / short)
    }

    /// The name used on the command line and in reports: `a4`, `a5`, `letter`, `legal`,
    /// `tabloid`, `id-card`, `business-card`, `receipt`, `receipt58`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Paper::A4 => "a4",
            Paper::A5 => "a5",
            Paper::Letter => "letter",
            Paper::Legal => "legal",
            Paper::Tabloid => "tabloid",
            Paper::IdCard => "id-card",
            Paper::BusinessCard => "business-card",
            Paper::Receipt => "receipt",
            Paper::Receipt58 => "receipt58",
        }
    }

    /// This paper for a page of measured `aspect` (height / width, > 0; below 1 for a page in
    /// landscape), if it fits: a fixed size when long / short is within `tolerance` (relative)
    /// of the paper's; a receipt always (its length is free). The physical size follows the
    /// measured orientation.
    ///
    /// ```
    /// use docam::rectify::Paper;
    /// let fit = Paper::Letter.fit(1.0 / 1.30, 0.02).unwrap(); // a Letter page in landscape
    /// assert_eq!((fit.width_mm, fit.height_mm), (279.4, 215.9));
    /// assert!((fit.aspect - 215.9 / 279.4).abs() < 1e-12 && fit.measured_aspect == 1.0 / 1.30);
    /// assert!(Paper::A4.fit(1.30, 0.02).is_none());
    /// let receipt = Paper::Receipt.fit(3.7, 0.02).unwrap();
    /// assert_eq!(receipt.width_mm, 80.0);
    /// assert!((receipt.height_mm - 296.0).abs() < 1e-9 && receipt.aspect == 3.7);
    /// ```
    #[must_use]
    pub fn fit(self, aspect: f64, tolerance: f64) -> Option<PaperFit> {
        if !(aspect.is_finite() && aspect > 0.0) {
            return None;
        }
        let portrait = aspect >= 1.0;
        let ratio = if portrait { aspect } else { 1.0 / aspect };
        let (short, long) = match self.sides_mm() {
            (short, Some(long)) => {
                let miss = (ratio * short / long - 1.0).abs();
                if !matches!(
                    miss.partial_cmp(&tolerance),
                    Some(Ordering::Less | Ordering::Equal)
                ) {
                    return None;
                }
                (short, long)
            }
            (short, None) => (short, short * ratio),
        };
        let (width_mm, height_mm) = if portrait {
            (short, long)
        } else {
            (long, short)
        };
        Some(PaperFit {
            paper: self,
            measured_aspect: aspect,
            aspect: height_mm / width_mm,
            width_mm,
            height_mm,
        })
    }
}

impl fmt::Display for Paper {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a paper size (see [`Paper::name`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown paper size {0:?} (known: a4, a5, letter, legal, tabloid, id-card, business-card, receipt, receipt58)"
)]
pub struct UnknownPaper(pub String);

impl FromStr for Paper {
    type Err = UnknownPaper;

    /// Parses a [`Paper::name`], ignoring ASCII case.
    ///
    /// ```
    /// use docam::rectify::Paper;
    /// assert_eq!("A4".parse::<Paper>(), Ok(Paper::A4));
    /// assert!("a3".parse::<Paper>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Paper::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownPaper(s.to_owned()))
    }
}

/// A measured page matched to a paper size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperFit {
    /// The paper.
    pub paper: Paper,
    /// The aspect ratio as measured, height / width.
    pub measured_aspect: f64,
    /// The snapped aspect ratio, height / width of the paper in the measured orientation (for a
    /// receipt, the measured one).
    pub aspect: f64,
    /// The page's physical width (mm), as the page is displayed.
    pub width_mm: f64,
    /// The page's physical height (mm).
    pub height_mm: f64,
}

/// `--paper auto`: the standard size nearest to the measured `aspect` (height / width, either
/// orientation) within the relative `tolerance` ([`DEFAULT_SNAP_TOLERANCE`] is 2 %), among A4,
/// Letter, Legal, Tabloid, the ID-1 card and the business card; failing those, a
/// [`Paper::Receipt`] when long / short ≥ [`RECEIPT_MIN_ASPECT`]; otherwise `None` (keep the
/// measured aspect, no physical size).
///
/// ```
/// use docam::rectify::{snap, Paper, DEFAULT_SNAP_TOLERANCE};
/// let a4 = snap(1.4205, DEFAULT_SNAP_TOLERANCE).unwrap();
/// assert_eq!(a4.paper, Paper::A4);
/// assert_eq!((a4.width_mm, a4.height_mm), (210.0, 297.0));
/// assert_eq!(a4.measured_aspect, 1.4205);
/// assert_eq!(snap(1.0, DEFAULT_SNAP_TOLERANCE), None); // a square: no standard size
/// assert_eq!(snap(4.0, DEFAULT_SNAP_TOLERANCE).unwrap().paper, Paper::Receipt);
/// ```
#[must_use]
pub fn snap(aspect: f64, tolerance: f64) -> Option<PaperFit> {
    let nearest = AUTO
        .iter()
        .filter_map(|p| p.fit(aspect, tolerance))
        .min_by(|a, b| {
            let miss = |f: &PaperFit| (f.measured_aspect / f.aspect).ln().abs();
            miss(a).total_cmp(&miss(b))
        });
    nearest.or_else(|| {
        let ratio = if aspect >= 1.0 { aspect } else { 1.0 / aspect };
        (ratio >= RECEIPT_MIN_ASPECT)
            .then(|| Paper::Receipt.fit(aspect, tolerance))
            .flatten()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_or_negative_tolerance_fits_no_fixed_size() {
        assert_eq!(Paper::A4.fit(2f64.sqrt(), f64::NAN), None);
        assert_eq!(Paper::A4.fit(2f64.sqrt(), -0.01), None);
        assert_eq!(snap(2f64.sqrt(), f64::NAN), None);
        assert!(Paper::A4.fit(297.0 / 210.0, 0.0).is_some());
    }

    #[test]
    fn the_tolerance_is_relative_to_the_papers_long_over_short() {
        let letter = 279.4 / 215.9;
        assert!(Paper::Letter.fit(letter * 1.0199, 0.02).is_some());
        assert!(Paper::Letter.fit(letter * 1.0201, 0.02).is_none());
        assert!(Paper::Letter.fit(1.0 / (letter * 0.9801), 0.02).is_some());
    }

    #[test]
    fn every_fixed_size_is_given_short_side_first() {
        for paper in Paper::ALL {
            if let Some((short, long)) = paper.size_mm() {
                assert!(short < long && paper.aspect() == Some(long / short));
            }
        }
    }
}
