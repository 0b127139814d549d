//! Text recognition with the system's Tesseract (5.x, the `tesseract` command): the words of a
//! page with their boxes and confidences, for a PDF text layer
//! ([`crate::io::PdfDocument::add_text_layer`]) or a text file beside the page ([`OcrPage::text`]).
//!
//! The page goes to `tesseract stdin stdout -l LANG --dpi DPI tsv` as a PNM image on its standard
//! input; the words are read from the TSV it prints (one row per word: its block, paragraph and
//! line, its box in pixels and its confidence 0–100). [`check`] tells beforehand whether the
//! command and the languages are there, naming the Debian package to install when not, so that
//! a caller can refuse before it writes anything.
//!
//! ```no_run
//! use docam::ocr::{OcrOptions, check, recognize};
//! # let page = docam::image::Image::filled(8, 8, docam::image::PixelFormat::Gray, &[255])?;
//! let options = OcrOptions::default(); // `tesseract` on PATH, English
//! check(&options)?;
//! let words = recognize(&page, 300.0, &options)?;
//! println!("{} words, mean confidence {:.1}", words.words.len(), words.mean_confidence().unwrap_or(0.0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use crate::image::{Image, PixelFormat};

/// The language [`OcrOptions::default`] asks for.
pub const DEFAULT_LANGUAGE: &str = "eng";
/// The least contrast (grey levels between a box's darkest and lightest pixel) for which
/// [`OcrPage::fit_to_ink`] takes the box's ink for a word's.
pub const MIN_INK_CONTRAST: u8 = 64;
/// The Debian package of the `tesseract` command.
pub const TESSERACT_PACKAGE: &str = "tesseract-ocr";

/// How Tesseract is run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OcrOptions {
    /// The command: a path, or a name looked up on PATH. Default `tesseract`.
    pub tesseract: PathBuf,
    /// Tesseract's language codes joined by `+` (e.g. `eng`, `deu+eng`). Default [`DEFAULT_LANGUAGE`].
    pub languages: String,
}

impl Default for OcrOptions {
    fn default() -> Self {
        Self {
            tesseract: PathBuf::from("tesseract"),
            languages: DEFAULT_LANGUAGE.into(),
        }
    }
}

/// Why the text could not be recognised.
#[derive(Debug, thiserror::Error)]
pub enum OcrError {
    /// The Tesseract command is not there.
    #[error(
        "OCR needs Tesseract: `{}` was not found; install the Debian package {TESSERACT_PACKAGE} \
         (apt-get install {TESSERACT_PACKAGE})",
        binary.display()
    )]
    NotInstalled {
        /// The command looked for.
        binary: PathBuf,
    },
    /// Tesseract has no model for a language.
    #[error(
        "Tesseract has no language '{language}': install the Debian package {package} \
         (apt-get install {package})"
    )]
    MissingLanguage {
        /// The language code.
        language: String,
        /// The Debian package that holds it.
        package: String,
    },
    /// A language code that is not one (letters, digits and `_`, joined by `+`).
    #[error("invalid OCR language '{0}': Tesseract codes such as eng or deu+eng")]
    InvalidLanguage(String),
    /// Tesseract could not be started or fed.
    #[error("cannot run {}: {source}", binary.display())]
    Run {
        /// The command.
        binary: PathBuf,
        /// What the operating system reported.
        source: std::io::Error,
    },
    /// Tesseract ended with an error.
    #[error("tesseract failed ({status}): {stderr}")]
    Failed {
        /// Its exit status.
        status: String,
        /// The end of what it printed on stderr.
        stderr: String,
    },
    /// Tesseract's TSV is not what version 5 prints.
    #[error("unexpected tesseract output: {0}")]
    Output(String),
}

/// A recognised word: its text, its box in the pixels of the page it was read from, and
/// Tesseract's confidence.
#[derive(Debug, Clone, PartialEq)]
pub struct Word {
    /// The text (no whitespace).
    pub text: String,
    /// The box's left edge: the first column of the word's pixels (CONVENTIONS.md: pixel x
    /// covers [x − ½, x + ½]; the box covers [left − ½, left + width − ½]).
    pub left: u32,
    /// The box's top edge: the first row of the word's pixels.
    pub top: u32,
    /// The box's width (pixels).
    pub width: u32,
    /// The box's height (pixels).
    pub height: u32,
    /// Tesseract's confidence, 0–100.
    pub confidence: f64,
    /// The index of its text line on the page (0, 1, … in reading order).
    pub line: usize,
    /// The index of its paragraph on the page.
    pub paragraph: usize,
}

/// The words recognised on one page.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OcrPage {
    /// The words in Tesseract's reading order.
    pub words: Vec<Word>,
}

impl OcrPage {
    /// The mean confidence of the words (0–100); `None` without words.
    #[must_use]
    pub fn mean_confidence(&self) -> Option<f64> {
        let n = self.words.len();
        (n > 0).then(|| self.words.iter().map(|w| w.confidence).sum::<f64>() / n as f64)
    }

    /// Fits each word's box to its ink. Tesseract's boxes (from its LSTM's character positions)
    /// overshoot by several pixels, often over the gap to the next word and into it: the facing
    /// edges of two words of a line whose boxes touch or overlap are first moved to the widest
    /// blank gap between them, then each box shrinks to the ink in it. Ink is a pixel darker (in
    /// luma) than halfway between the darkest and the lightest of the box; a box of less contrast
    /// than [`MIN_INK_CONTRAST`] is kept as it is. The boxes must lie in `page`, the image the
    /// words were read from.
    pub fn fit_to_ink(&mut self, page: &Image) {
        let Ok(gray) = crate::enhance::to_gray(page) else {
            return;
        };
        for i in 1..self.words.len() {
            let (before, after) = self.words.split_at_mut(i);
            let (a, b) = (&mut before[i - 1], &mut after[0]);
            if a.line == b.line {
                part(&gray, a, b);
            }
        }
        for word in &mut self.words {
            if let Some((left, top, width, height)) = ink_box(&gray, word) {
                (word.left, word.top, word.width, word.height) = (left, top, width, height);
            }
        }
    }

    /// The plain text: a line's words joined by a space, lines by a newline, paragraphs by an
    /// empty line; a newline at the end unless there are no words.
    ///
    /// ```
    /// use docam::ocr::{OcrPage, Word};
    /// let word = |text: &str, line, paragraph| Word {
    ///     text: text.into(), left: 0, top: 0, width: 1, height: 1, confidence: 90.0, line, paragraph,
    /// };
    /// let page = OcrPage { words: vec![word("Dear", 0, 0), word("Sir,", 0, 0), word("Thanks.", 1, 1)] };
    /// assert_eq!(page.text(), "Dear Sir,\n\nThanks.\n");
    /// ```
    #[must_use]
    pub fn text(&self) -> String {
        let mut out = String::new();
        let mut previous: Option<&Word> = None;
        for word in &self.words {
            if let Some(p) = previous {
                out.push_str(match (p.paragraph != word.paragraph, p.line != word.line) {
                    (true, _) => "\n\n",
                    (false, true) => "\n",
                    (false, false) => " ",
                });
            }
            out.push_str(&word.text);
            previous = Some(word);
        }
        if !out.is_empty() {
            out.push('\n');
        }
        out
    }
}

/// The pixels of a box of a grey page, row by row.
struct Region<'a> {
    page: &'a Image,
    left: usize,
    top: usize,
    width: usize,
    height: usize,
}

impl<'a> Region<'a> {
    /// The box of `word`, `None` when it leaves the page or is empty.
    fn of(page: &'a Image, left: u32, top: u32, width: u32, height: u32) -> Option<Self> {
        let r = Region {
            page,
            left: left as usize,
            top: top as usize,
            width: width as usize,
            height: height as usize,
        };
        let inside =
            r.left + r.width <= page.width() as usize && r.top + r.height <= page.height() as usize;
        (inside && r.width > 0 && r.height > 0).then_some(r)
    }

    fn rows(&self) -> impl Iterator<Item = &'a [u8]> + '_ {
        let stride = self.page.width() as usize;
        (self.top..self.top + self.height)
            .map(move |y| &self.page.data()[y * stride + self.left..][..self.width])
    }

    /// The grey level below which a pixel is ink: halfway between the darkest and the lightest;
    /// `None` below [`MIN_INK_CONTRAST`].
    fn ink_threshold(&self) -> Option<u8> {
        let (lo, hi) = self
            .rows()
            .flatten()
            .fold((u8::MAX, 0), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        (hi.saturating_sub(lo) >= MIN_INK_CONTRAST).then(|| lo + (hi - lo) / 2)
    }

    /// Whether each column holds ink.
    fn ink_columns(&self, threshold: u8) -> Vec<bool> {
        let mut ink = vec![false; self.width];
        for row in self.rows() {
            for (c, &v) in ink.iter_mut().zip(row) {
                *c |= v < threshold;
            }
        }
        ink
    }
}

/// Moves the facing edges of two neighbouring words of a line whose boxes touch or overlap
/// to the widest blank gap between the two words' centres, if there is one.
fn part(page: &Image, a: &mut Word, b: &mut Word) {
    if a.left + a.width < b.left || b.left <= a.left {
        return;
    }
    let top = a.top.min(b.top);
    let bottom = (a.top + a.height).max(b.top + b.height);
    let right = (b.left + b.width).max(a.left + a.width);
    let Some(region) = Region::of(page, a.left, top, right - a.left, bottom - top) else {
        return;
    };
    let Some(threshold) = region.ink_threshold() else {
        return;
    };
    let ink = region.ink_columns(threshold);
    let (from, to) = (
        (a.width / 2) as usize,
        (b.left - a.left + b.width / 2) as usize,
    );
    let mut widest: Option<(usize, usize)> = None;
    let mut x = from;
    while x < to {
        if ink[x] {
            x += 1;
            continue;
        }
        let start = x;
        while x < to && !ink[x] {
            x += 1;
        }
        if widest.is_none_or(|(s, e)| x - start > e - s) {
            widest = Some((start, x));
        }
    }
    if let Some((start, end)) = widest {
        let (a_right, b_left) = (a.left + start as u32, a.left + end as u32);
        let b_right = b.left + b.width;
        a.width = a_right - a.left;
        (b.left, b.width) = (b_left, b_right - b_left);
    }
}

/// The box of the ink of `word` in the grey `page` (left, top, width, height), or `None` to keep
/// its box ([`OcrPage::fit_to_ink`]).
fn ink_box(page: &Image, word: &Word) -> Option<(u32, u32, u32, u32)> {
    let region = Region::of(page, word.left, word.top, word.width, word.height)?;
    let threshold = region.ink_threshold()?;
    let ink = region.ink_columns(threshold);
    let left = ink.iter().position(|&c| c)?;
    let right = ink.iter().rposition(|&c| c)? + 1;
    let ink_rows: Vec<usize> = region
        .rows()
        .enumerate()
        .filter(|(_, row)| row[left..right].iter().any(|&v| v < threshold))
        .map(|(y, _)| y)
        .collect();
    let (top, bottom) = (*ink_rows.first()?, *ink_rows.last()? + 1);
    Some((
        word.left + left as u32,
        word.top + top as u32,
        (right - left) as u32,
        (bottom - top) as u32,
    ))
}

/// The languages of `options`, each checked to be a Tesseract code.
fn languages(options: &OcrOptions) -> Result<Vec<&str>, OcrError> {
    let codes: Vec<&str> = options.languages.split('+').collect();
    let valid = |c: &str| {
        !c.is_empty()
            && c.chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '-')
    };
    if codes.iter().all(|c| valid(c)) {
        Ok(codes)
    } else {
        Err(OcrError::InvalidLanguage(options.languages.clone()))
    }
}

/// The Debian package of a Tesseract language (`chi_sim` → `tesseract-ocr-chi-sim`).
#[must_use]
pub fn language_package(language: &str) -> String {
    format!(
        "{TESSERACT_PACKAGE}-{}",
        language.to_ascii_lowercase().replace('_', "-")
    )
}

fn run_error(options: &OcrOptions, source: std::io::Error) -> OcrError {
    if source.kind() == std::io::ErrorKind::NotFound {
        OcrError::NotInstalled {
            binary: options.tesseract.clone(),
        }
    } else {
        OcrError::Run {
            binary: options.tesseract.clone(),
            source,
        }
    }
}

/// The last lines of a tool's stderr, for an error message.
fn stderr_tail(stderr: &[u8]) -> String {
    let text = String::from_utf8_lossy(stderr);
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    lines[lines.len().saturating_sub(3)..].join("; ")
}

/// Checks that Tesseract runs and has every language of `options` (`tesseract --list-langs`).
///
/// # Errors
/// [`OcrError::NotInstalled`], [`OcrError::MissingLanguage`] (naming the package),
/// [`OcrError::InvalidLanguage`], [`OcrError::Run`], [`OcrError::Failed`].
pub fn check(options: &OcrOptions) -> Result<(), OcrError> {
    let wanted = languages(options)?;
    let output = Command::new(&options.tesseract)
        .arg("--list-langs")
        .stdin(Stdio::null())
        .output()
        .map_err(|e| run_error(options, e))?;
    if !output.status.success() {
        return Err(OcrError::Failed {
            status: output.status.to_string(),
            stderr: stderr_tail(&output.stderr),
        });
    }
    // "List of available languages in "/usr/share/tesseract-ocr/5/tessdata/" (2):" then one per line.
    let listed = String::from_utf8_lossy(&output.stdout);
    let available: Vec<&str> = listed.lines().skip(1).map(str::trim).collect();
    match wanted.iter().find(|l| !available.contains(l)) {
        Some(missing) => Err(OcrError::MissingLanguage {
            language: (*missing).to_owned(),
            package: language_package(missing),
        }),
        None => Ok(()),
    }
}

/// The binary PNM (P5 grey or P6 RGB; RGBA loses its alpha) of an image.
fn pnm(image: &Image) -> Vec<u8> {
    let (w, h) = (image.width(), image.height());
    let (magic, channels) = match image.format() {
        PixelFormat::Gray => ("P5", 1),
        PixelFormat::Rgb | PixelFormat::Rgba => ("P6", 3),
    };
    let mut out = format!("{magic}\n{w} {h}\n255\n").into_bytes();
    match image.format() {
        PixelFormat::Rgba => {
            out.reserve(w as usize * h as usize * channels);
            for px in image.data().chunks_exact(4) {
                out.extend_from_slice(&px[..3]);
            }
        }
        _ => out.extend_from_slice(image.data()),
    }
    out
}

/// The words of Tesseract's TSV (level 5 rows with text), lines and paragraphs numbered on the
/// page in order of appearance.
///
/// # Errors
/// [`OcrError::Output`] for a header or row that is not Tesseract 5's.
pub fn parse_tsv(tsv: &str) -> Result<OcrPage, OcrError> {
    let mut rows = tsv.lines();
    let header = rows.next().unwrap_or_default();
    if !header.starts_with("level\tpage_num\tblock_num\tpar_num\tline_num\tword_num\tleft\ttop") {
        return Err(OcrError::Output(format!("TSV header {header:?}")));
    }
    let mut words = Vec::new();
    let mut line_key = None;
    let mut paragraph_key = None;
    let (mut line, mut paragraph) = (0, 0);
    for row in rows.filter(|r| !r.is_empty()) {
        let cells: Vec<&str> = row.splitn(12, '\t').collect();
        let bad = || OcrError::Output(format!("TSV row {row:?}"));
        if cells.len() < 11 {
            return Err(bad());
        }
        if cells[0] != "5" {
            continue;
        }
        let text = cells.get(11).map_or("", |t| t.trim());
        if text.is_empty() {
            continue;
        }
        let int = |i: usize| cells[i].parse::<u32>().map_err(|_| bad());
        let par = (int(1)?, int(2)?, int(3)?);
        let key = (par, int(4)?);
        if paragraph_key.is_some_and(|k| k != par) {
            paragraph += 1;
        }
        if line_key.is_some_and(|k| k != key) {
            line += 1;
        }
        paragraph_key = Some(par);
        line_key = Some(key);
        words.push(Word {
            text: text.to_owned(),
            left: int(6)?,
            top: int(7)?,
            width: int(8)?,
            height: int(9)?,
            confidence: cells[10].parse::<f64>().map_err(|_| bad())?,
            line,
            paragraph,
        });
    }
    Ok(OcrPage { words })
}

/// Recognises the words of `page` (printed at `dpi` dots per inch, which Tesseract uses to size
/// its text) with Tesseract, their boxes fitted to their ink ([`OcrPage::fit_to_ink`]).
///
/// # Errors
/// [`OcrError::InvalidLanguage`]; [`OcrError::NotInstalled`] when the command is not there;
/// [`OcrError::Run`] when it cannot be fed; [`OcrError::Failed`] when it fails (e.g. a missing
/// language: [`check`] names its package); [`OcrError::Output`] for output it cannot read.
pub fn recognize(page: &Image, dpi: f64, options: &OcrOptions) -> Result<OcrPage, OcrError> {
    languages(options)?;
    let mut child = Command::new(&options.tesseract)
        .args(["stdin", "stdout", "-l", &options.languages, "--dpi"])
        .arg(format!("{}", dpi.round().clamp(1.0, 2400.0)))
        .arg("tsv")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| run_error(options, e))?;
    let input = pnm(page);
    let mut stdin = child.stdin.take().ok_or_else(|| OcrError::Run {
        binary: options.tesseract.clone(),
        source: std::io::Error::other("no standard input"),
    })?;
    // Fed from a thread: Tesseract may print before it has read everything.
    let feeder = std::thread::spawn(move || stdin.write_all(&input));
    let output = child
        .wait_with_output()
        .map_err(|e| run_error(options, e))?;
    let fed = feeder
        .join()
        .unwrap_or_else(|_| Err(std::io::Error::other("feeder panicked")));
    if !output.status.success() {
        return Err(OcrError::Failed {
            status: output.status.to_string(),
            stderr: stderr_tail(&output.stderr),
        });
    }
    fed.map_err(|source| OcrError::Run {
        binary: options.tesseract.clone(),
        source,
    })?;
    let mut words = parse_tsv(&String::from_utf8_lossy(&output.stdout))?;
    words.fit_to_ink(page);
    Ok(words)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tsv_words_lines_and_paragraphs() {
        let tsv = "level\tpage_num\tblock_num\tpar_num\tline_num\tword_num\tleft\ttop\twidth\theight\tconf\ttext\n\
                   1\t1\t0\t0\t0\t0\t0\t0\t2480\t3508\t-1\t\n\
                   4\t1\t1\t1\t1\t0\t100\t200\t300\t40\t-1\t\n\
                   5\t1\t1\t1\t1\t1\t100\t200\t120\t40\t96.5\tHello\n\
                   5\t1\t1\t1\t1\t2\t240\t202\t160\t38\t91\tworld,\n\
                   5\t1\t1\t1\t2\t1\t100\t260\t90\t30\t88.25\tagain\n\
                   5\t1\t1\t1\t2\t2\t200\t260\t10\t30\t50\t \n\
                   5\t1\t2\t1\t1\t1\t100\t400\t90\t30\t70\tEnd.\n";
        let page = parse_tsv(tsv).unwrap();
        assert_eq!(page.words.len(), 4);
        assert_eq!(page.text(), "Hello world,\nagain\n\nEnd.\n");
        let w = &page.words[1];
        assert_eq!((w.left, w.top, w.width, w.height), (240, 202, 160, 38));
        assert_eq!((w.line, w.paragraph), (0, 0));
        assert_eq!((page.words[3].line, page.words[3].paragraph), (2, 1));
        let mean = page.mean_confidence().unwrap();
        assert!((mean - (96.5 + 91.0 + 88.25 + 70.0) / 4.0).abs() < 1e-12);
    }

    #[test]
    fn boxes_shrink_to_their_ink_without_a_neighbours_glyph() {
        // Paper 250; a word's ink (30) in columns 20..60 (blank between its letters), rows
        // 12..30; the next word's first stroke from column 75.
        let page = Image::from_fn(120, 50, PixelFormat::Gray, |x, y, p| {
            let word = (20..60).contains(&x) && (12..30).contains(&y) && x % 6 != 1;
            let next = (75..80).contains(&x) && (14..30).contains(&y);
            p[0] = if word || next { 30 } else { 250 };
        })
        .unwrap();
        let word = |left, top, width, height, line| Word {
            text: "word".into(),
            left,
            top,
            width,
            height,
            confidence: 90.0,
            line,
            paragraph: 0,
        };
        // The first box reaches into the next word's; the third is on another line.
        let mut ocr = OcrPage {
            words: vec![
                word(15, 8, 63, 26, 0),
                word(78, 9, 30, 24, 0),
                word(2, 2, 10, 10, 1),
            ],
        };
        ocr.fit_to_ink(&page);
        let boxes: Vec<_> = ocr
            .words
            .iter()
            .map(|w| (w.left, w.top, w.width, w.height))
            .collect();
        assert_eq!(boxes[0], (20, 12, 40, 18));
        assert_eq!(boxes[1], (75, 14, 5, 16));
        // A blank box has nothing to fit to.
        assert_eq!(boxes[2], (2, 2, 10, 10));
    }

    #[test]
    fn tsv_refuses_other_output() {
        assert!(matches!(
            parse_tsv("Hello world\n"),
            Err(OcrError::Output(_))
        ));
        let short = "level\tpage_num\tblock_num\tpar_num\tline_num\tword_num\tleft\ttop\twidth\theight\tconf\ttext\n5\t1\n";
        assert!(matches!(parse_tsv(short), Err(OcrError::Output(_))));
    }

    #[test]
    fn languages_are_checked_and_packaged() {
        let with = |l: &str| OcrOptions {
            languages: l.into(),
            ..OcrOptions::default()
        };
        assert_eq!(languages(&with("deu+eng")).unwrap(), ["deu", "eng"]);
        assert!(matches!(
            languages(&with("eng; rm")),
            Err(OcrError::InvalidLanguage(_))
        ));
        assert!(matches!(
            languages(&with("eng+")),
            Err(OcrError::InvalidLanguage(_))
        ));
        assert_eq!(language_package("chi_sim"), "tesseract-ocr-chi-sim");
    }

    #[test]
    fn a_missing_command_names_the_package() {
        let options = OcrOptions {
            tesseract: PathBuf::from("/nonexistent/tesseract"),
            ..OcrOptions::default()
        };
        let e = check(&options).unwrap_err();
        assert!(matches!(e, OcrError::NotInstalled { .. }));
        assert!(e.to_string().contains("tesseract-ocr"), "{e}");
        let page = Image::filled(4, 4, PixelFormat::Gray, &[255]).unwrap();
        assert!(matches!(
            recognize(&page, 300.0, &options),
            Err(OcrError::NotInstalled { .. })
        ));
    }
}
