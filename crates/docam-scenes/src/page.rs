//! Printed pages: their kind and physical size, and what is printed on them (text lines in the
//! project's [`crate::font`], rules, logo blocks), in millimetres on the page as printed: origin at
//! the top-left corner, x along the top edge to the right, y down the left edge.

use serde::{Deserialize, Serialize};

use crate::SceneError;
use crate::color::{Linear, Rgb8};
use crate::font::{ADVANCE, GLYPH_ROWS, GLYPH_WIDTH, glyph_byte};

/// The kind of a page, which fixes its physical size. Every size is width × height of the page as
/// printed (text runs along the width).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PageKind {
    /// ISO 216 A4, 210 × 297 mm.
    A4,
    /// US Letter, 8.5 × 11 in (215.9 × 279.4 mm).
    Letter,
    /// US Legal, 8.5 × 14 in (215.9 × 355.6 mm).
    Legal,
    /// ISO 216 A5, 148 × 210 mm.
    A5,
    /// A till receipt: thermal paper about 80 mm wide, cut to a length.
    Receipt {
        /// The paper width (mm).
        width_mm: f64,
        /// The cut length (mm).
        length_mm: f64,
    },
    /// An ISO/IEC 7810 ID-1 card (bank or ID card), 85.60 × 53.98 mm, landscape.
    Card,
}

impl PageKind {
    /// Width and height of the page as printed (mm).
    ///
    /// ```
    /// use docam_scenes::PageKind;
    /// assert_eq!(PageKind::Letter.size_mm(), (215.9, 279.4));
    /// ```
    #[must_use]
    pub fn size_mm(&self) -> (f64, f64) {
        match *self {
            PageKind::A4 => (210.0, 297.0),
            PageKind::Letter => (215.9, 279.4),
            PageKind::Legal => (215.9, 355.6),
            PageKind::A5 => (148.0, 210.0),
            PageKind::Receipt {
                width_mm,
                length_mm,
            } => (width_mm, length_mm),
            PageKind::Card => (85.6, 53.98),
        }
    }

    /// The aspect ratio height / width of the page as printed (CONVENTIONS.md's `aspect`).
    ///
    /// ```
    /// use docam_scenes::PageKind;
    /// assert!((PageKind::A4.aspect() - 297.0 / 210.0).abs() < 1e-15);
    /// assert!(PageKind::Card.aspect() < 1.0);
    /// ```
    #[must_use]
    pub fn aspect(&self) -> f64 {
        let (w, h) = self.size_mm();
        h / w
    }

    /// A short lower-case name: `a4`, `letter`, `legal`, `a5`, `receipt`, `card` (the names of
    /// `docam scan --paper`).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            PageKind::A4 => "a4",
            PageKind::Letter => "letter",
            PageKind::Legal => "legal",
            PageKind::A5 => "a5",
            PageKind::Receipt { .. } => "receipt",
            PageKind::Card => "card",
        }
    }
}

/// What a line of text is on its page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TextRole {
    /// A title in a larger size.
    Heading,
    /// Running text.
    Body,
    /// A row of a table (columns separated by spaces).
    Table,
    /// A page number or similar line at the foot of the page.
    Footer,
}

/// One line of printed text, in the project's font: glyph cells of `cell_mm` millimetres, so a
/// capital is 7 cells high and each character advances 6 cells.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TextLine {
    /// The text, every character drawable by [`crate::font`].
    pub text: String,
    /// The left edge of the first glyph (mm from the page's left edge).
    pub x_mm: f64,
    /// The top of the glyph cells (mm from the page's top edge); capitals span
    /// `y_mm .. y_mm + 7 · cell_mm`, descenders reach `y_mm + 8 · cell_mm`.
    pub y_mm: f64,
    /// The side of one glyph cell (mm).
    pub cell_mm: f64,
    /// The ink colour (sRGB).
    pub color: Rgb8,
    /// What the line is.
    pub role: TextRole,
}

impl TextLine {
    /// The width of the printed line (mm): from the left edge of the first glyph to the right edge
    /// of the last.
    #[must_use]
    pub fn width_mm(&self) -> f64 {
        let n = self.text.chars().count();
        if n == 0 {
            0.0
        } else {
            (n * ADVANCE - 1) as f64 * self.cell_mm
        }
    }

    /// The height of the line's glyph cells including the descender row (mm).
    #[must_use]
    pub fn height_mm(&self) -> f64 {
        GLYPH_ROWS as f64 * self.cell_mm
    }
}

/// What a filled rectangle is on its page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BlockRole {
    /// A thin horizontal or vertical rule (under a heading, between table rows).
    Rule,
    /// A solid logo block.
    Logo,
    /// A coloured band across a card.
    Band,
    /// A card's contact chip.
    Chip,
}

/// A filled axis-aligned rectangle printed on the page (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Block {
    /// The left edge (mm).
    pub x_mm: f64,
    /// The top edge (mm).
    pub y_mm: f64,
    /// The width (mm).
    pub width_mm: f64,
    /// The height (mm).
    pub height_mm: f64,
    /// The ink colour (sRGB).
    pub color: Rgb8,
    /// What the block is.
    pub role: BlockRole,
}

/// One printed element, painted in list order (later ones on top).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Mark {
    /// A line of text.
    Text(TextLine),
    /// A filled rectangle.
    Block(Block),
}

/// A page: its kind (and so its size), the paper colour and what is printed on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Page {
    /// The kind and size.
    pub kind: PageKind,
    /// The paper colour (sRGB).
    pub paper: Rgb8,
    /// The printed elements, in painting order.
    pub marks: Vec<Mark>,
}

impl Page {
    /// The printed text lines, in painting order.
    pub fn text_lines(&self) -> impl Iterator<Item = &TextLine> {
        self.marks.iter().filter_map(|m| match m {
            Mark::Text(t) => Some(t),
            Mark::Block(_) => None,
        })
    }
}

/// A text line prepared for sampling: glyph bitmaps per character.
#[derive(Debug, Clone)]
struct TextRaster {
    x0: f64,
    y0: f64,
    inv_cell: f64,
    glyphs: Vec<[u8; GLYPH_ROWS]>,
}

/// A mark prepared for sampling, with its bounding box (mm) and linear colour.
#[derive(Debug, Clone)]
struct MarkRaster {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    color: Linear,
    text: Option<TextRaster>,
}

impl MarkRaster {
    /// Whether the mark puts ink at (x, y) (mm).
    #[inline]
    fn inks(&self, x: f64, y: f64) -> bool {
        if x < self.x0 || x >= self.x1 || y < self.y0 || y >= self.y1 {
            return false;
        }
        let Some(t) = &self.text else {
            return true;
        };
        // Inside the box, so both cell coordinates are non-negative.
        let col = ((x - t.x0) * t.inv_cell) as usize;
        let row = ((y - t.y0) * t.inv_cell) as usize;
        let (ch, c) = (col / ADVANCE, col % ADVANCE);
        if c >= GLYPH_WIDTH || row >= GLYPH_ROWS {
            return false;
        }
        t.glyphs
            .get(ch)
            .is_some_and(|g| (g[row] >> (GLYPH_WIDTH - 1 - c)) & 1 == 1)
    }
}

/// The height of a bin of the page's row index (mm).
const BIN_MM: f64 = 1.0;

/// A page prepared for point sampling: what colour the printed page has at a point, and whether a
/// region may hold ink (so the renderer knows where to supersample).
#[derive(Debug, Clone)]
pub(crate) struct PageRaster {
    width_mm: f64,
    height_mm: f64,
    paper: Linear,
    marks: Vec<MarkRaster>,
    /// For each horizontal band of `BIN_MM`, the marks that reach into it, in painting order.
    bins: Vec<Vec<u32>>,
}

impl PageRaster {
    /// Prepares `page` for sampling.
    ///
    /// Errors: [`SceneError::UnsupportedChar`] for text the font cannot draw;
    /// [`SceneError::InvalidPage`] for a non-positive or non-finite size, cell or block.
    pub(crate) fn new(page: &Page) -> Result<Self, SceneError> {
        let (width_mm, height_mm) = page.kind.size_mm();
        if !(width_mm.is_finite() && height_mm.is_finite() && width_mm > 0.0 && height_mm > 0.0) {
            return Err(SceneError::InvalidPage(
                "page size must be positive and finite",
            ));
        }
        let mut marks = Vec::with_capacity(page.marks.len());
        for mark in &page.marks {
            marks.push(match mark {
                Mark::Text(t) => text_raster(t)?,
                Mark::Block(b) => block_raster(b)?,
            });
        }
        let n_bins = (height_mm / BIN_MM).ceil() as usize + 1;
        let mut bins = vec![Vec::new(); n_bins];
        for (i, m) in marks.iter().enumerate() {
            let first = bin_of(m.y0, n_bins);
            let last = bin_of(m.y1, n_bins);
            for bin in &mut bins[first..=last] {
                bin.push(i as u32);
            }
        }
        Ok(Self {
            width_mm,
            height_mm,
            paper: page.paper.to_linear(),
            marks,
            bins,
        })
    }

    /// Width and height (mm).
    pub(crate) fn size_mm(&self) -> (f64, f64) {
        (self.width_mm, self.height_mm)
    }

    /// Whether (x, y) (mm) is on the page, edges included.
    #[inline]
    pub(crate) fn contains(&self, x: f64, y: f64) -> bool {
        x >= 0.0 && x <= self.width_mm && y >= 0.0 && y <= self.height_mm
    }

    /// The paper colour (linear).
    #[inline]
    pub(crate) fn paper(&self) -> Linear {
        self.paper
    }

    /// The printed colour at (x, y) (mm, on the page), before lighting: the topmost mark that
    /// inks the point, else the paper.
    #[inline]
    pub(crate) fn sample(&self, x: f64, y: f64) -> Linear {
        let bin = bin_of(y, self.bins.len());
        if let Some(list) = self.bins.get(bin) {
            for &i in list.iter().rev() {
                if let Some(m) = self.marks.get(i as usize)
                    && m.inks(x, y)
                {
                    return m.color;
                }
            }
        }
        self.paper
    }

    /// Whether any mark's bounding box meets the box [x0, x1] × [y0, y1] (mm): false means the
    /// whole box is bare paper.
    pub(crate) fn may_ink(&self, x0: f64, y0: f64, x1: f64, y1: f64) -> bool {
        let n = self.bins.len();
        let (first, last) = (bin_of(y0, n), bin_of(y1, n));
        let Some(bins) = self.bins.get(first.min(last)..=first.max(last)) else {
            return true;
        };
        bins.iter().any(|list| {
            list.iter().any(|&i| {
                self.marks
                    .get(i as usize)
                    .is_some_and(|m| m.x0 <= x1 && m.x1 >= x0 && m.y0 <= y1 && m.y1 >= y0)
            })
        })
    }
}

/// The bin of the row index holding y (mm), clamped to the index.
#[inline]
fn bin_of(y: f64, n_bins: usize) -> usize {
    // `as` saturates: negative and NaN give 0.
    ((y / BIN_MM) as usize).min(n_bins - 1)
}

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

fn text_raster(t: &TextLine) -> Result<MarkRaster, SceneError> {
    if !(positive(t.cell_mm) && t.x_mm.is_finite() && t.y_mm.is_finite()) {
        return Err(SceneError::InvalidPage(
            "a text line needs a finite position and a positive cell",
        ));
    }
    let glyphs = t
        .text
        .chars()
        .map(|c| {
            u8::try_from(c)
                .ok()
                .and_then(glyph_byte)
                .ok_or(SceneError::UnsupportedChar(c))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(MarkRaster {
        x0: t.x_mm,
        y0: t.y_mm,
        x1: t.x_mm + t.width_mm(),
        y1: t.y_mm + t.height_mm(),
        color: t.color.to_linear(),
        text: Some(TextRaster {
            x0: t.x_mm,
            y0: t.y_mm,
            inv_cell: 1.0 / t.cell_mm,
            glyphs,
        }),
    })
}

fn block_raster(b: &Block) -> Result<MarkRaster, SceneError> {
    if !(positive(b.width_mm) && positive(b.height_mm) && b.x_mm.is_finite() && b.y_mm.is_finite())
    {
        return Err(SceneError::InvalidPage(
            "a block needs a finite position and a positive size",
        ));
    }
    Ok(MarkRaster {
        x0: b.x_mm,
        y0: b.y_mm,
        x1: b.x_mm + b.width_mm,
        y1: b.y_mm + b.height_mm,
        color: b.color.to_linear(),
        text: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn page_with(marks: Vec<Mark>) -> Page {
        Page {
            kind: PageKind::A5,
            paper: Rgb8([250, 250, 250]),
            marks,
        }
    }

    #[test]
    fn a_glyph_cell_is_inked_exactly_where_its_bitmap_says() {
        let line = TextLine {
            text: "AT".into(),
            x_mm: 10.0,
            y_mm: 20.0,
            cell_mm: 0.5,
            color: Rgb8([0, 0, 0]),
            role: TextRole::Body,
        };
        let raster = PageRaster::new(&page_with(vec![Mark::Text(line)])).unwrap();
        let ink = Rgb8([0, 0, 0]).to_linear();
        // 'A' row 0 is .###.: cell (0, 0) paper, cell (1, 0) ink.
        assert_eq!(raster.sample(10.25, 20.25), raster.paper());
        assert_eq!(raster.sample(10.75, 20.25), ink);
        // The blank sixth column between glyphs, then 'T' row 0 (#####).
        assert_eq!(raster.sample(10.0 + 5.5 * 0.5, 20.25), raster.paper());
        assert_eq!(raster.sample(10.0 + 6.5 * 0.5, 20.25), ink);
        // 'T' row 3 is ..#..
        assert_eq!(
            raster.sample(10.0 + 6.5 * 0.5, 20.0 + 3.5 * 0.5),
            raster.paper()
        );
        assert_eq!(raster.sample(10.0 + 8.5 * 0.5, 20.0 + 3.5 * 0.5), ink);
    }

    #[test]
    fn later_marks_paint_over_earlier_ones() {
        let red = Rgb8([200, 0, 0]);
        let blue = Rgb8([0, 0, 200]);
        let block = |x: f64, color| {
            Mark::Block(Block {
                x_mm: x,
                y_mm: 5.0,
                width_mm: 10.0,
                height_mm: 10.0,
                color,
                role: BlockRole::Logo,
            })
        };
        let raster = PageRaster::new(&page_with(vec![block(0.0, red), block(5.0, blue)])).unwrap();
        assert_eq!(raster.sample(2.0, 6.0), red.to_linear());
        assert_eq!(raster.sample(7.0, 6.0), blue.to_linear());
        assert_eq!(raster.sample(17.0, 6.0), raster.paper());
    }

    #[test]
    fn ink_query_is_false_only_for_bare_paper() {
        let raster = PageRaster::new(&page_with(vec![Mark::Block(Block {
            x_mm: 30.0,
            y_mm: 40.0,
            width_mm: 2.0,
            height_mm: 0.4,
            color: Rgb8([0, 0, 0]),
            role: BlockRole::Rule,
        })]))
        .unwrap();
        assert!(raster.may_ink(31.0, 39.0, 31.1, 40.1));
        assert!(!raster.may_ink(31.0, 40.5, 31.1, 41.5));
        assert!(!raster.may_ink(10.0, 39.0, 29.9, 41.0));
    }

    #[test]
    fn text_the_font_cannot_draw_is_refused() {
        let line = TextLine {
            text: "naïve".into(),
            x_mm: 0.0,
            y_mm: 0.0,
            cell_mm: 0.3,
            color: Rgb8([0, 0, 0]),
            role: TextRole::Body,
        };
        assert_eq!(
            PageRaster::new(&page_with(vec![Mark::Text(line)])).unwrap_err(),
            SceneError::UnsupportedChar('ï')
        );
    }
}
