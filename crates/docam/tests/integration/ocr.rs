//! Searchable PDFs: Tesseract's words laid over a scanned page, read back by Poppler's
//! `pdftotext`, against the text the scene generator printed; bilevel pages in CCITT G4.
//!
//! The tests that run Tesseract or Poppler need `tesseract` (Debian tesseract-ocr,
//! tesseract-ocr-eng) and `pdftotext` / `pdfimages` (poppler-utils), which `.ci/run` installs.
//! Without them they say so and pass, unless `CI` is set: there they fail.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use docam::enhance::{EnhanceOptions, Mode, enhance};
use docam::image::{Image, PixelFormat};
use docam::io::{self, PageSize, PdfDocument, ReadOptions};
use docam::ocr::{self, OcrOptions};
use docam::rectify::Paper;
use docam::scan::{FocalPolicy, OrientPolicy, PaperPolicy, Photo, ScanOptions, scan};
use docam_scenes::font::{self, ADVANCE};
use docam_scenes::{
    Category, FlatOptions, GenerateOptions, PageKind, SceneSpec, TextLine, render_flat,
};
use nalgebra::Vector2;

/// The output resolution: A4 at 300 dpi is 2480 × 3508.
const DPI: f64 = 300.0;

/// Whether the tools a test needs are installed; when not, a test outside CI is skipped.
fn tools_present(tools: &[&str]) -> bool {
    let missing: Vec<&str> = tools
        .iter()
        .copied()
        .filter(|t| Command::new(t).arg("-v").output().is_err())
        .collect();
    if missing.is_empty() {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{missing:?} not installed (CI installs tesseract-ocr, tesseract-ocr-eng, poppler-utils)"
    );
    eprintln!("skipped: {missing:?} not installed");
    false
}

fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("docam-ocr-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().expect("the tool runs");
    assert!(
        out.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The share of the words of `truth` found in `text`, each word counted as often as it occurs
/// (words split at whitespace, compared exactly).
fn word_recall(truth: &[String], text: &str) -> f64 {
    let mut found: HashMap<&str, usize> = HashMap::new();
    for w in text.split_whitespace() {
        *found.entry(w).or_default() += 1;
    }
    let hits = truth
        .iter()
        .filter(|w| {
            found.get_mut(w.as_str()).is_some_and(|n| {
                *n > 0 && {
                    *n -= 1;
                    true
                }
            })
        })
        .count();
    hits as f64 / truth.len() as f64
}

/// A printed word and the box of its ink on the page (pixel edges at `px_per_mm`: left, top,
/// right, bottom), from the glyphs of the generator's font.
struct TrueWord {
    text: String,
    ink: [f64; 4],
}

fn true_words(lines: &[TextLine], px_per_mm: (f64, f64)) -> Vec<TrueWord> {
    let mut words = Vec::new();
    for line in lines {
        let chars: Vec<char> = line.text.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            if chars[i] == ' ' {
                i += 1;
                continue;
            }
            let start = i;
            while i < chars.len() && chars[i] != ' ' {
                i += 1;
            }
            // Ink columns and rows of the word's glyphs, in cells from the line's origin.
            let (mut left, mut right, mut top, mut bottom) =
                (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for (k, &c) in chars[start..i].iter().enumerate() {
                let glyph = font::glyph(c).unwrap();
                for (row, bits) in glyph.iter().enumerate() {
                    for col in 0..font::GLYPH_WIDTH {
                        if bits >> (font::GLYPH_WIDTH - 1 - col) & 1 == 1 {
                            let x = ((start + k) * ADVANCE + col) as f64;
                            left = left.min(x);
                            right = right.max(x + 1.0);
                            top = top.min(row as f64);
                            bottom = bottom.max(row as f64 + 1.0);
                        }
                    }
                }
            }
            let (sx, sy) = px_per_mm;
            let mm = |cells: f64, origin: f64| origin + cells * line.cell_mm;
            words.push(TrueWord {
                text: chars[start..i].iter().collect(),
                ink: [
                    mm(left, line.x_mm) * sx,
                    mm(top, line.y_mm) * sy,
                    mm(right, line.x_mm) * sx,
                    mm(bottom, line.y_mm) * sy,
                ],
            });
        }
    }
    words
}

/// The words of `pdftotext -bbox` with their boxes in pixels of a `px_per_pt` page.
fn layer_words(pdf: &Path, px_per_pt: f64) -> Vec<(String, [f64; 4])> {
    let xhtml = run(Command::new("pdftotext").arg("-bbox").arg(pdf).arg("-"));
    let attr = |line: &str, name: &str| -> f64 {
        let from = line.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        line[from..from + line[from..].find('"').unwrap()]
            .parse()
            .unwrap()
    };
    xhtml
        .lines()
        .filter(|l| l.trim_start().starts_with("<word "))
        .map(|l| {
            let text = &l[l.find('>').unwrap() + 1..l.rfind("</word>").unwrap()];
            let text = text
                .replace("&amp;", "&")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"");
            let b = ["xMin", "yMin", "xMax", "yMax"].map(|n| attr(l, n) * px_per_pt);
            (text, b)
        })
        .collect()
}

/// A 12 MP photo of an A4 page printed by the generator, with its ground truth.
fn a4_photo(seed: u64) -> (Image, SceneSpec, [Vector2<f64>; 4]) {
    let options = GenerateOptions {
        size: Some((4000, 3000)),
        page: Some(PageKind::A4),
        fill: (0.6, 0.8),
        max_tilt_deg: 25.0,
        ..GenerateOptions::default()
    };
    let spec = SceneSpec::generate(Category::Clean, seed, &options).unwrap();
    let photo = spec.render().unwrap();
    let truth = spec.ground_truth().unwrap();
    let corners = truth.corners.map(|[x, y]| Vector2::new(x, y));
    (photo, spec, corners)
}

#[test]
fn the_text_layer_reads_as_tesseract_does_and_lies_on_the_printed_words() {
    if !tools_present(&["tesseract", "pdftotext"]) {
        return;
    }
    let dir = workdir("layer");
    let (photo, spec, corners) = a4_photo(4101);
    // The true corners and K: the page then is the flat page to a fraction of a pixel, so the
    // layer's boxes can be checked against the print.
    let options = ScanOptions {
        focal: FocalPolicy::Camera(spec.camera.intrinsics()),
        paper: PaperPolicy::Fixed(Paper::A4),
        dpi: DPI,
        orient: OrientPolicy::Auto,
        ..ScanOptions::default()
    };
    let scanned = scan(&Photo::from(photo), Some(corners), &options).unwrap();
    let page = &scanned.page;
    assert_eq!((page.width(), page.height()), (2480, 3508));
    // Turned upright: the output's top-left corner is the printed page's (the truth's first).
    let report = &scanned.report;
    let top_left = report.corners.report_order()[report.orientation.rotation.top_left_corner()];
    assert!(
        (top_left - corners[0]).norm() < 1e-6,
        "{top_left} against {}",
        corners[0]
    );
    let words = ocr::recognize(scanned.ocr_page(), DPI, &OcrOptions::default()).unwrap();
    let mut pdf = PdfDocument::new();
    pdf.add_jpeg(
        io::encode_jpeg(page, &Default::default()).unwrap(),
        PageSize::Dpi(DPI),
    )
    .unwrap()
    .add_text_layer(&words.words)
    .unwrap();
    let pdf_path = dir.join("page.pdf");
    pdf.write(&pdf_path).unwrap();
    let png_path = dir.join("page.png");
    io::write_png(
        &png_path,
        page,
        &io::PngOptions {
            dpi: Some(DPI),
            ..Default::default()
        },
    )
    .unwrap();

    let lines: Vec<TextLine> = spec.page.text_lines().cloned().collect();
    let truth: Vec<String> = lines
        .iter()
        .flat_map(|l| {
            l.text
                .split_whitespace()
                .map(str::to_owned)
                .collect::<Vec<_>>()
        })
        .collect();
    let layer_text = run(Command::new("pdftotext").arg(&pdf_path).arg("-"));
    let direct = run(Command::new("tesseract").arg(&png_path).arg("stdout"));
    let (layer, tesseract) = (
        word_recall(&truth, &layer_text),
        word_recall(&truth, &direct),
    );
    eprintln!(
        "{} true words; recall: text layer {layer:.4}, tesseract on the PNG {tesseract:.4}; {} words, mean confidence {:.1}",
        truth.len(),
        words.words.len(),
        words.mean_confidence().unwrap()
    );
    assert!(
        layer >= tesseract - 0.01,
        "layer {layer} against tesseract {tesseract}"
    );
    assert!(layer >= 0.85, "recall {layer}");

    // Every layer word that is a printed word lies on it: all four edges within 2 px.
    let (pw, ph) = (210.0, 297.0);
    let px_per_mm = (2480.0 / pw, 3508.0 / ph);
    let printed = true_words(&lines, px_per_mm);
    let px_per_pt = DPI / 72.0;
    let mut errors = Vec::new();
    for (text, b) in layer_words(&pdf_path, px_per_pt) {
        let centre = |r: &[f64; 4]| ((r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0);
        let (cx, cy) = centre(&b);
        let nearest = printed.iter().filter(|w| w.text == text).min_by(|a, c| {
            let d = |w: &TrueWord| {
                let (x, y) = centre(&w.ink);
                (x - cx).hypot(y - cy)
            };
            d(a).total_cmp(&d(c))
        });
        if let Some(w) = nearest {
            let error = (0..4).map(|i| (w.ink[i] - b[i]).abs()).fold(0.0, f64::max);
            errors.push((error, text));
        }
    }
    errors.sort_by(|a, b| a.0.total_cmp(&b.0));
    let within = errors.iter().filter(|e| e.0 <= 2.0).count();
    let share = within as f64 / errors.len() as f64;
    eprintln!(
        "{} layer words matched; {within} within 2 px; median {:.2} px, worst {:?}",
        errors.len(),
        errors[errors.len() / 2].0,
        errors.last()
    );
    assert!(errors.len() as f64 >= 0.8 * truth.len() as f64);
    assert!(share >= 0.95, "{share} of the words within 2 px");
}

#[test]
fn a_bilevel_a4_page_round_trips_bit_exactly_in_ccitt_g4_within_100_kb() {
    // The black and white of a printed A4 page at 300 dpi.
    let options = GenerateOptions {
        size: Some((400, 300)),
        page: Some(PageKind::A4),
        ..GenerateOptions::default()
    };
    let spec = SceneSpec::generate(Category::Clean, 4102, &options).unwrap();
    let flat = render_flat(&spec.page, 2480, 3508, &FlatOptions::default()).unwrap();
    let bw = enhance(
        &flat,
        &EnhanceOptions {
            mode: Mode::Bw,
            ..EnhanceOptions::default()
        },
    )
    .unwrap();
    let g4 = io::encode_ccitt_g4(&bw).unwrap();
    let (w, h) = (bw.width(), bw.height());
    let mut decoded = Vec::with_capacity(bw.data().len());
    let mut rows = 0;
    fax::decoder::decode_g4(g4.iter().copied(), w, Some(h), |transitions| {
        decoded.extend(
            fax::decoder::pels(transitions, w)
                .map(|c| if c == fax::Color::Black { 0 } else { 255 }),
        );
        rows += 1;
    })
    .unwrap();
    assert_eq!(rows, h);
    let ink = bw.data().iter().filter(|&&v| v == 0).count();
    assert!(ink > 100_000, "{ink} black pixels: a page with text");
    assert!(
        decoded == bw.data(),
        "the decoded page differs from the page"
    );

    let mut pdf = PdfDocument::new();
    pdf.add_bilevel(&bw, PageSize::Dpi(DPI)).unwrap();
    let bytes = pdf.to_bytes().unwrap();
    eprintln!("G4 {} bytes, PDF {} bytes", g4.len(), bytes.len());
    assert!(bytes.len() <= 100_000, "{} bytes", bytes.len());

    // Poppler reads the page's image back as it was (its own CCITT decoder).
    if !tools_present(&["pdfimages"]) {
        return;
    }
    let dir = workdir("g4");
    std::fs::write(dir.join("bw.pdf"), &bytes).unwrap();
    run(Command::new("pdfimages")
        .arg("-png")
        .arg(dir.join("bw.pdf"))
        .arg(dir.join("img")));
    let back = io::read_image(dir.join("img-000.png"), &ReadOptions::default())
        .unwrap()
        .image;
    assert_eq!(back.format(), PixelFormat::Gray);
    assert!(back == bw, "Poppler's decoding differs from the page");
    let grey_page = Image::filled(100, 100, PixelFormat::Rgb, &[9, 9, 9]).unwrap();
    assert!(matches!(
        PdfDocument::new().add_bilevel(&grey_page, PageSize::Dpi(DPI)),
        Err(io::IoError::NotGray)
    ));
}
