//! Text orientation of a flattened page: the quarter turn that makes its text upright.
//!
//! Not part of the paper (which ends at the rectified page, Sec. 6): the page comes out of the
//! warp in the orientation it had in the photo ([`crate::rectify::PageCorners::from_points`]),
//! and a page photographed sideways or upside down has to be turned. [`detect_orientation`]
//! finds the turn from the print:
//!
//! 1. **Ink.** The page's luma is reduced by an integer box factor (about 1000 px on the short
//!    side, so a 300 dpi page is read at 150 dpi), and a pixel is ink when it is darker than
//!    [`INK_FRACTION`] of the local paper level (the brightest value around it, from 16 px blocks
//!    widened to 48 px), so shading and a grey page do not matter.
//! 2. **Line direction.** The page is cut into strips at least 128 px wide (a fourteenth of the
//!    long side): vertical strips give a row profile each (ink per row), horizontal strips a
//!    column profile. Lines of text across a strip are separated by blank rows, so a strip's row
//!    profile breaks into one run per text line, while its column profile, summed over several
//!    lines, hardly breaks at all (the profiles are first widened by half a stroke either side,
//!    which closes the gaps between glyphs, lined up from line to line in fixed-pitch print). The
//!    line-sized runs of all row profiles against those of all column profiles (the
//!    `line_ratio`) decide horizontal (0 / 180°) from vertical (90 / 270°) text. On a blurred
//!    page, whose lines touch, the runs do not decide; then the line-scale energy of the profiles
//!    (squared differences from a local mean over a quarter strip) does, rows against columns.
//! 3. **Up or down.** Each run along the text's direction is one text line: its profile across the
//!    line has a dense core, the x-height band (the rows with at least half the line's peak ink),
//!    with the ascenders and capitals above it and the descenders below. Latin text puts more ink
//!    above the band than below (b d f h k l t, capitals and digits rise above the x-height; only
//!    g j p q y and the comma go below the baseline), so the ink above against the ink below,
//!    summed over all lines (the `upright_score`, (above − below) / (above + below)), tells up from
//!    down. A line of capitals and digits only has no band edge to tell by and votes nothing.
//! 4. **Stems.** Where most lines have no band (capitals and digits: receipts, cards), the glyphs
//!    decide: a line's ink summed across it breaks into one run per glyph, and Latin capitals lean
//!    left — B D E F K L P R (and b h k) have their stem at the left, few a stem at the right — so
//!    the ink-weighted offset of each glyph's ink from its middle, in glyph widths (the
//!    `stem_score`), is negative along the reading direction on an upright page (the score is
//!    reported with its sign turned, positive when upright). The lean is small (−0.04 of a glyph
//!    for the capitals of the project's font) but consistent, so it needs many glyphs.
//!
//! Pages without enough text — a photo, a blank page — give `rotation: None` (unknown), and
//! [`crate::scan`] then keeps the page as it lay. The reduced copy is read once; the cost is the
//! reduction's (tens of ms on a 2480 × 3508 page, bench/orient).
//!
//! ```
//! use docam::image::{Image, PixelFormat};
//! use docam::orient::{detect_orientation, OrientOptions, Rotation};
//! // A blank page has no text: unknown, nothing to turn.
//! let blank = Image::filled(600, 800, PixelFormat::Gray, &[250])?;
//! let found = detect_orientation(&blank, &OrientOptions::default());
//! assert_eq!(found.rotation, None);
//! assert_eq!(found.confidence, 0.0);
//! // A quarter turn clockwise swaps width and height.
//! let turned = Rotation::Cw90.apply(Image::filled(3, 2, PixelFormat::Gray, &[1])?)?;
//! assert_eq!((turned.width(), turned.height()), (2, 3));
//! # Ok::<(), docam::image::ImageError>(())
//! ```

use crate::image::{Image, ImageError};
use crate::imgproc::{Dihedral, luma_means};

/// A pixel is ink when darker than this fraction of the local paper level.
pub const INK_FRACTION: f64 = 0.75;
/// The short side the page is reduced towards before it is read (pixels).
const WORK_SHORT_SIDE: u32 = 1000;
/// The side of the blocks of the paper level (reduced pixels).
const BLOCK: usize = 16;
/// A paper level darker than this (0–255) holds no readable print.
const MIN_PAPER: u16 = 40;
/// The least width of the strips the profiles are taken over (reduced pixels; a fourteenth of
/// the long side when that is more).
const STRIP: usize = 128;
/// The tallest run of a profile that is still a text line, as a fraction of the strip width.
const MAX_LINE_FRACTION: f64 = 0.5;
/// The shortest run that is a text line (reduced pixels: below this no band can be told apart).
const MIN_LINE: usize = 4;

/// A clockwise quarter turn of an image (x right, y down, as displayed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Rotation {
    /// No turn.
    #[default]
    None,
    /// 90° clockwise: the left side becomes the top.
    Cw90,
    /// 180°.
    Cw180,
    /// 270° clockwise (90° counter-clockwise): the right side becomes the top.
    Cw270,
}

impl Rotation {
    /// The four turns, by increasing angle.
    pub const ALL: [Rotation; 4] = [
        Rotation::None,
        Rotation::Cw90,
        Rotation::Cw180,
        Rotation::Cw270,
    ];

    /// The clockwise angle (degrees): 0, 90, 180 or 270.
    ///
    /// ```
    /// assert_eq!(docam::orient::Rotation::Cw270.degrees(), 270);
    /// ```
    #[must_use]
    pub const fn degrees(self) -> u32 {
        self.quarters() * 90
    }

    /// The turn of a clockwise angle of 0, 90, 180 or 270 degrees; `None` for any other.
    ///
    /// ```
    /// use docam::orient::Rotation;
    /// assert_eq!(Rotation::from_degrees(90), Some(Rotation::Cw90));
    /// assert_eq!(Rotation::from_degrees(45), None);
    /// ```
    #[must_use]
    pub const fn from_degrees(degrees: u32) -> Option<Self> {
        match degrees {
            0 => Some(Rotation::None),
            90 => Some(Rotation::Cw90),
            180 => Some(Rotation::Cw180),
            270 => Some(Rotation::Cw270),
            _ => None,
        }
    }

    /// The turn that undoes this one.
    ///
    /// ```
    /// use docam::orient::Rotation;
    /// assert_eq!(Rotation::Cw90.inverse(), Rotation::Cw270);
    /// assert_eq!(Rotation::Cw180.inverse(), Rotation::Cw180);
    /// ```
    #[must_use]
    pub const fn inverse(self) -> Self {
        Self::from_quarters(4 - self.quarters())
    }

    /// Whether the turn swaps width and height (90° and 270°).
    #[must_use]
    pub const fn swaps_axes(self) -> bool {
        self.quarters() % 2 == 1
    }

    /// Which corner of the unturned image (0 TL, 1 TR, 2 BR, 3 BL, clockwise) is the top-left
    /// corner of the turned one: (4 − quarters) mod 4. With the corners of a page in the report
    /// order TL, TR, BR, BL ([`crate::rectify::PageCorners::from_points`]), the turned page's corners are
    /// `corners[(k + i) % 4]` for i = 0..4, k this index.
    ///
    /// ```
    /// use docam::orient::Rotation;
    /// assert_eq!(Rotation::Cw90.top_left_corner(), 3); // the bottom-left corner comes to the top left
    /// assert_eq!(Rotation::None.top_left_corner(), 0);
    /// ```
    #[must_use]
    pub const fn top_left_corner(self) -> usize {
        ((4 - self.quarters()) % 4) as usize
    }

    /// The image turned clockwise by this rotation (a lossless copy of the pixels; `None` returns
    /// the image as it is). The turned pixel of (x, y) of a `w × h` image is, for 90°, (h − 1 − y, x).
    ///
    /// ```
    /// use docam::image::{Image, PixelFormat};
    /// use docam::orient::Rotation;
    /// let row = Image::from_vec(3, 1, PixelFormat::Gray, vec![1, 2, 3])?;
    /// let column = Rotation::Cw90.apply(row)?;
    /// assert_eq!((column.width(), column.height()), (1, 3));
    /// assert_eq!(column.data(), &[1, 2, 3]);
    /// # Ok::<(), docam::image::ImageError>(())
    /// ```
    ///
    /// # Errors
    /// Only [`ImageError`] from building the output, which has the input's byte count and so
    /// cannot fail for a valid input.
    pub fn apply(self, image: Image) -> Result<Image, ImageError> {
        match self {
            Rotation::None => Dihedral::Identity,
            Rotation::Cw90 => Dihedral::Rotate90,
            Rotation::Cw180 => Dihedral::Rotate180,
            Rotation::Cw270 => Dihedral::Rotate270,
        }
        .apply(image)
    }

    const fn quarters(self) -> u32 {
        match self {
            Rotation::None => 0,
            Rotation::Cw90 => 1,
            Rotation::Cw180 => 2,
            Rotation::Cw270 => 3,
        }
    }

    const fn from_quarters(q: u32) -> Self {
        match q % 4 {
            0 => Rotation::None,
            1 => Rotation::Cw90,
            2 => Rotation::Cw180,
            _ => Rotation::Cw270,
        }
    }
}

/// The thresholds of [`detect_orientation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientOptions {
    /// The least ratio of line runs along the text's direction to those across it (≥ 1) that
    /// decides the direction. Default: 1.5.
    pub min_line_ratio: f64,
    /// The least ratio of the profiles' line-scale energy along the text's direction to that
    /// across it that decides the direction when the runs do not (a blurred page, whose lines
    /// touch). Default: 2.
    pub min_energy_ratio: f64,
    /// The least |upright_score| (ink above the x-height band against ink below, in [0, 1]) that
    /// decides up from down. Default: 0.1.
    pub min_asymmetry: f64,
    /// The least |stem_score| that decides up from down when the x-height band does not. Default:
    /// 0.005.
    pub min_stem_asymmetry: f64,
    /// The fewest text lines with an x-height band (line runs, summed over strips). Default: 6.
    pub min_lines: usize,
    /// The fewest glyphs for the stem score. Default: 30.
    pub min_glyphs: usize,
}

impl Default for OrientOptions {
    fn default() -> Self {
        Self {
            min_line_ratio: 1.5,
            min_energy_ratio: 2.0,
            min_asymmetry: 0.1,
            min_stem_asymmetry: 0.005,
            min_lines: 6,
            min_glyphs: 30,
        }
    }
}

/// What [`detect_orientation`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageOrientation {
    /// The clockwise turn that makes the text upright, or `None` when the page has not enough text
    /// to tell (a photo, a blank page, a few short lines of capitals): then nothing is to be
    /// turned.
    pub rotation: Option<Rotation>,
    /// In [0, 1], 0 when unknown: (1 − 1 / line_ratio) · min(1, |upright_score| / 0.3) when the
    /// x-height band decided, (1 − 1 / line_ratio) · min(1, |stem_score| / 0.06) / 2 (at most ½)
    /// when the stems did. A monotone score, not a probability (bench/orient: band-decided
    /// generated pages 0.67–1, all right; stem-decided 0.02–0.15, all right).
    pub confidence: f64,
    /// The evidence of the direction (≥ 1; 1 without any ink, or when the two measures disagree):
    /// the line runs along the text's direction over those across it, or, when those do not
    /// decide, the ratio of the profiles' energies (module docs).
    pub line_ratio: f64,
    /// (ink above the x-height band − ink below) / (the sum), over the text lines read in the
    /// found direction with the text's top first; in [−1, 1], 0 without lines.
    pub upright_score: f64,
    /// The lean of the glyphs along the reading direction, read in the found direction with the
    /// text's top first: positive when their ink lies left of their middles, as upright Latin
    /// capitals' does (mean offset of a glyph's ink from its middle, in glyph widths, weighted by
    /// ink); 0 without glyphs. Decides up from down when the x-height band cannot (capitals only).
    pub stem_score: f64,
    /// The text lines the deciding score is summed over (one per line run per strip; the lines with
    /// an x-height band when unknown).
    pub text_lines: usize,
}

/// The turn that makes the text of a flattened page upright (module docs), or unknown.
///
/// `page` is a flat page (the output of [`crate::scan::scan`] or any scan), gray, RGB or
/// RGBA; its pixels are read, never changed.
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::orient::{detect_orientation, OrientOptions, Rotation};
/// // Lines of "text": a row of tall strokes (ascenders) above a dense x-height band.
/// let page = Image::from_fn(800, 1000, PixelFormat::Gray, |x, y, p| {
///     let line = y / 24;
///     let (row, col, glyph) = (y % 24, (x + 5 * line) % 9, (x + 5 * line) / 9); // lines not aligned
///     let ascender = row < 4 && col == 1 && glyph % 3 == 0;
///     let band = (4..12).contains(&row) && col < 5;
///     let ink = (2..38).contains(&line) && (60..740).contains(&x) && (ascender || band);
///     p[0] = if ink { 20 } else { 245 };
/// })?;
/// let upright = detect_orientation(&page, &OrientOptions::default());
/// assert_eq!(upright.rotation, Some(Rotation::None));
/// let sideways = Rotation::Cw90.apply(page)?;
/// let found = detect_orientation(&sideways, &OrientOptions::default());
/// assert_eq!(found.rotation, Some(Rotation::Cw270));
/// # Ok::<(), docam::image::ImageError>(())
/// ```
#[must_use]
pub fn detect_orientation(page: &Image, options: &OrientOptions) -> PageOrientation {
    let ink = InkMap::of(page);
    let profiles = Profiles::of(&ink);
    let reach = stroke_width(&ink).div_ceil(2);
    let (run_rows, run_cols) = (
        profiles.runs(&profiles.rows, reach),
        profiles.runs(&profiles.cols, reach),
    );
    let (energy_rows, energy_cols) = (
        profiles.energy(&profiles.rows),
        profiles.energy(&profiles.cols),
    );
    let ratio = |a: f64, b: f64| {
        if a >= b {
            (a + 1.0) / (b + 1.0)
        } else {
            (b + 1.0) / (a + 1.0)
        }
    };
    let by_runs = (
        run_rows >= run_cols,
        ratio(run_rows as f64, run_cols as f64),
    );
    let by_energy = (energy_rows >= energy_cols, ratio(energy_rows, energy_cols));
    let runs_decide = by_runs.1 >= options.min_line_ratio;
    let energy_decides = by_energy.1 >= options.min_energy_ratio;
    let direction = match (runs_decide, energy_decides) {
        (true, true) if by_runs.0 != by_energy.0 => Err(1.0), // they disagree
        (true, _) => Ok(by_runs),
        (false, true) => Ok(by_energy),
        (false, false) => Err(by_runs.1.max(by_energy.1)),
    };
    let (horizontal, line_ratio) = match direction {
        Ok(found) => found,
        Err(line_ratio) => {
            let (upright_score, stem_score, text_lines) = (0.0, 0.0, 0);
            return PageOrientation {
                rotation: None,
                confidence: 0.0,
                line_ratio,
                upright_score,
                stem_score,
                text_lines,
            };
        }
    };
    // Horizontal text: a row profile's low index is the text's top when upright. Vertical text:
    // a column profile's low index (the left) is the text's top when the page lies turned 90°
    // counter-clockwise, which a clockwise quarter turn undoes.
    let lines = profiles.line_ink(&ink, horizontal);
    let total = lines.above + lines.below;
    let upright_score = if total > 0.0 {
        (lines.above - lines.below) / total
    } else {
        0.0
    };
    // A glyph's ink lies left of its middle (B D E F K L P R b h k: the stem at the left): along
    // the reading direction, which is +x for horizontal text and, for vertical text read with its
    // top at the left, −y.
    let lean = if lines.glyph_ink > 0.0 {
        lines.glyph_lean / lines.glyph_ink
    } else {
        0.0
    };
    let stem_score = if horizontal { -lean } else { lean };
    // The band decides only where most lines have one (mixed case); in capitals and digits the
    // few lines with a band edge are noise.
    let banded = lines.count >= options.min_lines && 10 * lines.count >= 3 * lines.glyph_lines;
    let by_band = banded && upright_score.abs() >= options.min_asymmetry;
    let by_stems =
        lines.glyphs >= options.min_glyphs && stem_score.abs() >= options.min_stem_asymmetry;
    let result = |rotation, confidence, text_lines| PageOrientation {
        rotation,
        confidence,
        line_ratio,
        upright_score,
        stem_score,
        text_lines,
    };
    let (up, strength, text_lines) = if by_band {
        (
            upright_score > 0.0,
            (upright_score.abs() / 0.3).min(1.0),
            lines.count,
        )
    } else if by_stems {
        (
            stem_score > 0.0,
            (stem_score.abs() / 0.06).min(1.0) / 2.0,
            lines.glyph_lines,
        )
    } else {
        return result(None, 0.0, lines.count);
    };
    let rotation = match (horizontal, up) {
        (true, true) => Rotation::None,
        (true, false) => Rotation::Cw180,
        (false, true) => Rotation::Cw90,
        (false, false) => Rotation::Cw270,
    };
    result(
        Some(rotation),
        (1.0 - 1.0 / line_ratio) * strength,
        text_lines,
    )
}

/// The ink of the reduced page: 1 ink, 0 paper, row-major.
struct InkMap {
    width: usize,
    height: usize,
    ink: Vec<u8>,
}

impl InkMap {
    /// Reduces `page` by the integer factor that brings its short side nearest to
    /// [`WORK_SHORT_SIDE`] (at least 1) and marks its ink against the local paper level.
    fn of(page: &Image) -> Self {
        let short = page.width().min(page.height());
        let factor = ((short + WORK_SHORT_SIDE / 2) / WORK_SHORT_SIDE).max(1) as usize;
        let luma = luma_means(page, factor);
        let (width, height) = (
            page.width() as usize / factor,
            page.height() as usize / factor,
        );
        let paper = paper_level(&luma, width, height);
        let gw = width.div_ceil(BLOCK);
        let mut ink = vec![0u8; luma.len()];
        for (y, (out, row)) in ink
            .chunks_exact_mut(width.max(1))
            .zip(luma.chunks_exact(width.max(1)))
            .enumerate()
        {
            // Ink below the block's threshold; none where the paper is too dark to hold print.
            let thresholds = paper[(y / BLOCK) * gw..][..gw].iter().map(|&level| {
                if level >= MIN_PAPER {
                    (INK_FRACTION * f64::from(level)).ceil() as u16
                } else {
                    0
                }
            });
            for ((marks, values), threshold) in
                out.chunks_mut(BLOCK).zip(row.chunks(BLOCK)).zip(thresholds)
            {
                for (o, &v) in marks.iter_mut().zip(values) {
                    *o = u8::from(v < threshold);
                }
            }
        }
        Self { width, height, ink }
    }
}

/// The paper level of each [`BLOCK`]-square block: the brightest luma in it and its eight
/// neighbours (so a block inside a patch of print still sees paper), row-major by block.
fn paper_level(luma: &[u16], width: usize, height: usize) -> Vec<u16> {
    let (gw, gh) = (width.div_ceil(BLOCK), height.div_ceil(BLOCK));
    let mut block_max = vec![0u16; gw * gh];
    for (y, row) in luma.chunks_exact(width.max(1)).enumerate() {
        let maxima = &mut block_max[(y / BLOCK) * gw..][..gw];
        for (m, block) in maxima.iter_mut().zip(row.chunks(BLOCK)) {
            *m = block.iter().fold(*m, |a, &b| a.max(b));
        }
    }
    let mut level = vec![0u16; gw * gh];
    for by in 0..gh {
        for bx in 0..gw {
            let mut m = 0;
            for ny in by.saturating_sub(1)..(by + 2).min(gh) {
                for nx in bx.saturating_sub(1)..(bx + 2).min(gw) {
                    m = m.max(block_max[ny * gw + nx]);
                }
            }
            level[by * gw + bx] = m;
        }
    }
    level
}

/// The commonest length of the horizontal runs of ink (reduced pixels, 1 to 32; 1 without ink):
/// the width of a stroke of the print.
fn stroke_width(map: &InkMap) -> usize {
    let mut counts = [0usize; 33];
    for row in map.ink.chunks_exact(map.width.max(1)) {
        let mut run = 0;
        for &v in row.iter().chain(std::iter::once(&0)) {
            if v != 0 {
                run += 1;
            } else if run > 0 {
                counts[run.min(32)] += 1;
                run = 0;
            }
        }
    }
    (1..=32)
        .max_by_key(|&k| (counts[k], usize::MAX - k))
        .unwrap_or(1)
}

/// The lean of the glyphs of a line's profile along it (`across`: ink per entry): Σ over runs of
/// inked entries from 2 to `max_len` long of ink · (centroid − middle) / length, Σ ink, and the
/// number of runs.
fn glyph_lean(across: &[u32], max_len: usize) -> (f64, f64, usize) {
    let (mut lean, mut mass, mut glyphs) = (0.0, 0.0, 0);
    let mut i = 0;
    while i < across.len() {
        while i < across.len() && across[i] == 0 {
            i += 1;
        }
        let start = i;
        let (mut m, mut moment) = (0u64, 0u64);
        while i < across.len() && across[i] != 0 {
            m += u64::from(across[i]);
            moment += u64::from(across[i]) * (i - start) as u64;
            i += 1;
        }
        let len = i - start;
        if (2..=max_len).contains(&len) {
            let (m, centre) = (m as f64, (len - 1) as f64 / 2.0);
            lean += (moment as f64 - m * centre) / len as f64;
            mass += m;
            glyphs += 1;
        }
    }
    (lean, mass, glyphs)
}

/// The ink profiles of the strips: for each vertical strip its ink per row, for each horizontal
/// strip its ink per column.
struct Profiles {
    /// One row profile per vertical strip (each `height` long).
    rows: Vec<Vec<u32>>,
    /// One column profile per horizontal strip (each `width` long).
    cols: Vec<Vec<u32>>,
    /// The columns [start, end) of each vertical strip.
    row_strips: Vec<(usize, usize)>,
    /// The rows [start, end) of each horizontal strip.
    col_strips: Vec<(usize, usize)>,
    /// The strips' width (reduced pixels).
    strip: usize,
}

/// The ink of the text lines of a set of profiles: above and below their x-height bands, and the
/// lean of their glyphs.
struct LineInk {
    above: f64,
    below: f64,
    /// Lines with ink above or below their band.
    count: usize,
    /// Σ over glyphs of ink · (centroid − middle) / width, along increasing x or y.
    glyph_lean: f64,
    /// Σ over glyphs of ink.
    glyph_ink: f64,
    /// Lines with glyphs.
    glyph_lines: usize,
    /// Glyphs.
    glyphs: usize,
}

impl Profiles {
    fn of(map: &InkMap) -> Self {
        // A long page (a receipt) has its lines far apart for its width: wider strips keep
        // several lines in each.
        let strip = STRIP
            .max(map.width.max(map.height) / 14)
            .min(map.width.min(map.height))
            .max(1);
        let (nv, nh) = ((map.width / strip).max(1), (map.height / strip).max(1));
        // Strip k covers [k · width / n, (k + 1) · width / n).
        let strip_of = |i: usize, len: usize, n: usize| (i * n / len.max(1)).min(n - 1);
        let column_strip: Vec<usize> = (0..map.width).map(|x| strip_of(x, map.width, nv)).collect();
        let mut rows = vec![vec![0u32; map.height]; nv];
        let mut cols = vec![vec![0u32; map.width]; nh];
        for (y, line) in map.ink.chunks_exact(map.width.max(1)).enumerate() {
            let across = &mut cols[strip_of(y, map.height, nh)];
            for ((x, &v), c) in line.iter().enumerate().zip(across.iter_mut()) {
                if v != 0 {
                    *c += 1;
                    rows[column_strip[x]][y] += 1;
                }
            }
        }
        let extents = |len: usize, n: usize| -> Vec<(usize, usize)> {
            (0..n)
                .map(|k| ((k * len).div_ceil(n), ((k + 1) * len).div_ceil(n)))
                .collect()
        };
        Self {
            rows,
            cols,
            row_strips: extents(map.width, nv),
            col_strips: extents(map.height, nh),
            strip,
        }
    }

    /// The structure of `profiles` at the scale of text lines: the sum of the squared differences
    /// of each entry from the mean of the entries within a quarter strip of it (a high pass that
    /// drops the page's layout: margins, paragraphs, columns). Unlike the runs it needs no blank
    /// gap between lines, so it still sees the lines of a blurred page.
    fn energy(&self, profiles: &[Vec<u32>]) -> f64 {
        let half = (self.strip / 4).max(1);
        let mut energy = 0.0;
        let mut prefix = Vec::new();
        for p in profiles {
            prefix.clear();
            prefix.push(0u64);
            let mut sum = 0u64;
            for &v in p {
                sum += u64::from(v);
                prefix.push(sum);
            }
            for (i, &v) in p.iter().enumerate() {
                let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(p.len()));
                let mean = (prefix[hi] - prefix[lo]) as f64 / (hi - lo) as f64;
                energy += (f64::from(v) - mean).powi(2);
            }
        }
        energy
    }

    /// The number of runs of inked entries over all `profiles` that are as long as a text line can
    /// be ([`Profiles::line_runs`]), each profile first widened by a maximum over `reach` entries
    /// either side: that closes the gaps between the glyphs of a line (a stroke wide, and lined up
    /// from line to line in a fixed-pitch print such as a receipt's), so that a strip across one
    /// line of text does not count its glyphs as runs, and leaves the wider gaps between lines.
    fn runs(&self, profiles: &[Vec<u32>], reach: usize) -> usize {
        let mut widened = Vec::new();
        profiles
            .iter()
            .map(|raw| {
                widened.clear();
                widened.extend((0..raw.len()).map(|i| {
                    raw[i.saturating_sub(reach)..(i + reach + 1).min(raw.len())]
                        .iter()
                        .copied()
                        .max()
                        .unwrap_or(0)
                }));
                self.line_runs(&widened).count()
            })
            .sum()
    }

    /// The runs [start, end) of inked entries of `profile` no longer than a text line.
    fn line_runs<'a>(&self, profile: &'a [u32]) -> impl Iterator<Item = (usize, usize)> + 'a {
        let max_len = (self.strip as f64 * MAX_LINE_FRACTION) as usize;
        let mut i = 0;
        std::iter::from_fn(move || {
            while i < profile.len() {
                while i < profile.len() && profile[i] == 0 {
                    i += 1;
                }
                let start = i;
                while i < profile.len() && profile[i] != 0 {
                    i += 1;
                }
                if i > start && i - start <= max_len {
                    return Some((start, i));
                }
            }
            None
        })
        .filter(|&(s, e)| e - s >= 2)
    }

    /// The ink above (lower indices) and below (higher indices) the x-height band of each text
    /// line of `profiles`: runs of at least [`MIN_LINE`] entries whose band (entries with at least
    /// half the run's peak) does not fill the run.
    ///
    /// The glyphs of a line are the runs of its ink summed across the line (`horizontal`: a run
    /// of rows of a vertical strip, summed per column), no longer than the line is tall.
    fn line_ink(&self, map: &InkMap, horizontal: bool) -> LineInk {
        let mut ink = LineInk {
            above: 0.0,
            below: 0.0,
            count: 0,
            glyph_lean: 0.0,
            glyph_ink: 0.0,
            glyph_lines: 0,
            glyphs: 0,
        };
        let (profiles, extents) = if horizontal {
            (&self.rows, &self.row_strips)
        } else {
            (&self.cols, &self.col_strips)
        };
        let mut across = Vec::new();
        for (profile, &(from, to)) in profiles.iter().zip(extents) {
            for (start, end) in self.line_runs(profile).filter(|&(s, e)| e - s >= MIN_LINE) {
                across.clear();
                if horizontal {
                    // Rows start..end of the strip's columns, summed per column.
                    across.resize(to - from, 0);
                    for row in map
                        .ink
                        .chunks_exact(map.width)
                        .skip(start)
                        .take(end - start)
                    {
                        for (a, &v) in across.iter_mut().zip(&row[from..to]) {
                            *a += u32::from(v);
                        }
                    }
                } else {
                    // Columns start..end of the strip's rows, summed per row.
                    let rows = map.ink.chunks_exact(map.width).skip(from).take(to - from);
                    across.extend(
                        rows.map(|row| row[start..end].iter().map(|&v| u32::from(v)).sum::<u32>()),
                    );
                }
                let (lean, mass, glyphs) = glyph_lean(&across, end - start);
                if glyphs > 0 {
                    ink.glyph_lean += lean;
                    ink.glyph_ink += mass;
                    ink.glyph_lines += 1;
                    ink.glyphs += glyphs;
                }
                let run = &profile[start..end];
                let peak = run.iter().copied().max().unwrap_or(0);
                let in_band = |v: &u32| 2 * *v >= peak;
                let (Some(top), Some(bottom)) =
                    (run.iter().position(in_band), run.iter().rposition(in_band))
                else {
                    continue;
                };
                // A zone of one or two partly inked entries at a line's edge is the antialiasing
                // of a line of capitals, not an ascender or a descender.
                let zone = 2.max(run.len() / 8);
                let above: u32 = if top >= zone {
                    run[..top].iter().sum()
                } else {
                    0
                };
                let below: u32 = if run.len() - 1 - bottom >= zone {
                    run[bottom + 1..].iter().sum()
                } else {
                    0
                };
                if above + below > 0 {
                    ink.above += f64::from(above);
                    ink.below += f64::from(below);
                    ink.count += 1;
                }
            }
        }
        ink
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::PixelFormat;

    /// A page of synthetic lines: each line an x-height band of `band` rows with strokes rising
    /// `rise` rows above it and `drop` rows below (every third glyph), lines `pitch` apart.
    fn lines_page(rise: u32, drop: u32) -> Image {
        let (band, pitch) = (8, 26);
        Image::from_fn(900, 1200, PixelFormat::Rgb, |x, y, p| {
            let line = y / pitch;
            // The glyphs of successive lines do not line up, as in print.
            let (row, col, glyph) = (y % pitch, (x + 5 * line) % 9, (x + 5 * line) / 9);
            let top = 4;
            let in_band = (top..top + band).contains(&row) && col < 5;
            let rises = row + rise >= top && row < top && col == 1 && glyph % 3 == 0;
            let drops = row >= top + band && row < top + band + drop && col == 3 && glyph % 3 == 1;
            let ink =
                (2..44).contains(&line) && (80..820).contains(&x) && (in_band || rises || drops);
            let v = if ink { 30 } else { 240 };
            p.copy_from_slice(&[v, v, v]);
        })
        .unwrap()
    }

    #[test]
    fn each_quarter_turn_of_a_page_of_lines_is_undone() {
        let page = lines_page(4, 2);
        for turn in Rotation::ALL {
            let found = detect_orientation(
                &turn.apply(page.clone()).unwrap(),
                &OrientOptions::default(),
            );
            assert_eq!(found.rotation, Some(turn.inverse()), "{turn:?}: {found:?}");
            assert!(found.confidence > 0.5, "{found:?}");
        }
    }

    #[test]
    fn lines_without_ascenders_or_descenders_cannot_tell_up_from_down() {
        let found = detect_orientation(&lines_page(0, 0), &OrientOptions::default());
        assert_eq!(found.rotation, None);
        assert!(
            found.line_ratio > 2.0,
            "the direction is still seen: {found:?}"
        );
    }

    #[test]
    fn a_blank_page_and_a_checkerboard_are_unknown() {
        let blank = Image::filled(1240, 1754, PixelFormat::Rgb, &[250, 250, 248]).unwrap();
        assert_eq!(
            detect_orientation(&blank, &OrientOptions::default()).rotation,
            None
        );
        let board = Image::from_fn(1240, 1754, PixelFormat::Gray, |x, y, p| {
            p[0] = if (x / 88 + y / 88) % 2 == 0 { 30 } else { 230 };
        })
        .unwrap();
        let found = detect_orientation(&board, &OrientOptions::default());
        assert_eq!(found.rotation, None, "{found:?}");
    }

    #[test]
    fn a_photo_without_text_is_unknown() {
        // Smooth shapes of light and dark, as a photograph has: no lines, no glyphs.
        let photo = Image::from_fn(1200, 900, PixelFormat::Rgb, |x, y, p| {
            let (x, y) = (f64::from(x), f64::from(y));
            let v = 128.0
                + 60.0 * (0.031 * x + 0.017 * y).sin()
                + 50.0 * (0.023 * x - 0.041 * y).sin()
                + 15.0 * (0.11 * x + 0.07 * y).sin();
            let v = v.clamp(0.0, 255.0) as u8;
            p.copy_from_slice(&[v, v / 2 + 60, 255 - v]);
        })
        .unwrap();
        for turn in Rotation::ALL {
            let found = detect_orientation(
                &turn.apply(photo.clone()).unwrap(),
                &OrientOptions::default(),
            );
            assert_eq!(found.rotation, None, "{turn:?}: {found:?}");
        }
    }

    #[test]
    fn a_tiny_page_is_unknown_and_does_not_panic() {
        for (w, h) in [(1, 1), (3, 700), (700, 2)] {
            let img = Image::filled(w, h, PixelFormat::Gray, &[0]).unwrap();
            assert_eq!(
                detect_orientation(&img, &OrientOptions::default()).rotation,
                None
            );
        }
    }

    #[test]
    fn turns_compose_and_name_the_corner_that_comes_to_the_top_left() {
        let img =
            Image::from_fn(3, 2, PixelFormat::Gray, |x, y, p| p[0] = (y * 3 + x) as u8).unwrap();
        for turn in Rotation::ALL {
            let turned = turn.apply(img.clone()).unwrap();
            assert_eq!(
                (turned.width(), turned.height()) == (2, 3),
                turn.swaps_axes()
            );
            assert_eq!(turn.inverse().apply(turned.clone()).unwrap(), img);
            // The unturned corners TL, TR, BR, BL hold 0, 2, 5, 3.
            let corner_value = [0u8, 2, 5, 3][turn.top_left_corner()];
            assert_eq!(turned.pixel(0, 0), Some(&[corner_value][..]), "{turn:?}");
            assert_eq!(Rotation::from_degrees(turn.degrees()), Some(turn));
        }
    }
}
