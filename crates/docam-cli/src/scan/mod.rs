//! `docam scan`: photos of pages in, flat pages at their true aspect ratio out (PNG, JPEG or PDF).

mod inputs;
mod output;

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::ValueEnum;
use docam::enhance::Mode;
use docam::io::{self, JpegOptions, PageSize, PdfDocument, PdfInfo, PngOptions};
use docam::ocr::{self, OcrOptions, OcrPage};
use docam::rectify::Paper;
use docam::scan::{
    self, FocalPolicy, Located, OcrReport, OrientPolicy, PaperPolicy, Photo, ScanError,
    ScanOptions, ScanReport, ScanWarning, ms_since,
};
use docam::warp::Interpolation;
use nalgebra::Vector2;
use serde::Serialize;

use self::inputs::CornerTable;
use self::output::{Existing, Names};
use crate::Failure;
use crate::camera::CameraModel;
use crate::interpolation::InterpolationArg;
use crate::points::parse_points;
use crate::progress::Progress;

/// The sample photo `docam scan` scans when no input is given: an A4 page photographed by the
/// project's scene generator (see examples/README.md).
const SAMPLE_PHOTO: &[u8] = include_bytes!("../../../../examples/sample-page.jpg");
/// The name the sample is reported under.
const SAMPLE_NAME: &str = "sample-page.jpg";
/// The most pages `--merge` puts into one PDF: the document is held in memory until written
/// (the sample page at 300 dpi is 0.5 MB).
const MAX_MERGED_PAGES: usize = 5000;

/// Arguments of `docam scan`.
#[derive(clap::Args)]
pub struct Args {
    /// Photos of pages (JPEG or PNG). With none, the built-in sample photo is scanned.
    inputs: Vec<String>,
    /// Output file (one input, or --merge), or directory (several inputs). Default: INPUT-scan.EXT
    /// in the current directory. Inputs of one name (a/p.jpg b/p.jpg) give p-scan.png,
    /// p-scan-2.png, ... in input order; a file that exists is kept and the page numbered the same
    /// way (the report says which input went where).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Replace files that exist instead of numbering the new pages.
    #[arg(long, conflicts_with = "skip_existing")]
    overwrite: bool,
    /// Skip inputs whose page exists (the page the --report file names, else INPUT-scan.EXT), so
    /// that an interrupted batch run again resumes.
    #[arg(long, conflicts_with = "merge")]
    skip_existing: bool,
    /// The page's corners in the photo, "x,y x,y x,y x,y" (pixels of the displayed image, any
    /// order); skips detection. One input only.
    #[arg(long, allow_hyphen_values = true)]
    corners: Option<String>,
    /// A JSON ({"input": [[x, y] x 4]}) or CSV (input,x1,y1,...,x4,y4) file with the corners of
    /// each input.
    #[arg(long, conflicts_with = "corners")]
    corners_from: Option<PathBuf>,
    /// The focal length in pixels (principal point at the image centre).
    #[arg(long, conflicts_with = "camera", allow_negative_numbers = true)]
    focal: Option<f64>,
    /// A camera file: docam JSON, OpenCV FileStorage YAML or ROS camera_info YAML (K, lens
    /// distortion, image size). The corners are undistorted before the geometry and the page is
    /// resampled through the lens.
    #[arg(long)]
    camera: Option<PathBuf>,
    /// All photos are from one camera: fit one focal length (and the principal point, when the
    /// pages determine it) to all pages jointly.
    #[arg(long, conflicts_with_all = ["focal", "camera"])]
    same_camera: bool,
    /// Snap the aspect ratio to a paper size: auto, none, or a size (a4, a5, letter, legal,
    /// tabloid, id-card, business-card, receipt, receipt58).
    #[arg(long, default_value = "auto")]
    paper: String,
    /// Output resolution when the page's physical size is known, dots per inch.
    #[arg(long, default_value_t = 300.0, allow_negative_numbers = true)]
    dpi: f64,
    /// Output format (default: from the output's extension, else png).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// JPEG quality, 1-100 (jpg and pdf output).
    #[arg(long, default_value_t = 90, value_parser = clap::value_parser!(u8).range(1..=100))]
    quality: u8,
    /// Write all pages into one PDF, in input order.
    #[arg(long)]
    merge: bool,
    /// Write a JSON report (an array, one object per input) to this file.
    #[arg(long)]
    report: Option<PathBuf>,
    /// How the photo is resampled.
    #[arg(long, value_enum, default_value_t = InterpolationArg::Bilinear)]
    interpolation: InterpolationArg,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0, value_parser = crate::threads::parse)]
    threads: usize,
    /// The look of the page: color (white paper, flattened light, ink colours kept), gray, bw
    /// (black and white), photo (geometry only).
    #[arg(long, value_enum, default_value_t = ModeArg::Color)]
    mode: ModeArg,
    /// Turn the page so that its text is upright (auto), or keep it as it lay in the photo, its
    /// top the side nearest the top of the photo (none). A page without enough text to tell is
    /// kept as it lay.
    #[arg(long, value_enum, default_value_t = OrientArg::Auto)]
    orient: OrientArg,
    /// Recognise the text with Tesseract (LANG: its language codes, e.g. deu+eng; default eng):
    /// laid invisibly over each PDF page, searchable and selectable, or written beside a PNG or
    /// JPEG page, its name ending in .txt. The environment variable DOCAM_TESSERACT names the
    /// command (default: tesseract on PATH).
    #[arg(long, value_name = "LANG", num_args = 0..=1, require_equals = true,
          default_missing_value = ocr::DEFAULT_LANGUAGE)]
    ocr: Option<String>,
    /// Colour and grey pages of jpg and pdf output: the highest JPEG quality, at most --quality,
    /// whose image takes at most this many kilobytes (1000 bytes; a PDF page adds its text
    /// layer and a few hundred bytes).
    #[arg(long, value_name = "KB", value_parser = clap::value_parser!(u32).range(1..))]
    max_page_kb: Option<u32>,
}

/// The environment variable that names the Tesseract command.
const TESSERACT_VARIABLE: &str = "DOCAM_TESSERACT";
/// Bytes per kilobyte of --max-page-kb.
const BYTES_PER_KB: usize = 1000;

/// The page's orientation (docam::scan::OrientPolicy).
#[derive(Clone, Copy, ValueEnum)]
enum OrientArg {
    /// Turn the page by a quarter turn so that its text is upright (the default).
    Auto,
    /// Keep the page as it lay in the photo.
    None,
}

impl OrientArg {
    fn policy(self) -> OrientPolicy {
        match self {
            OrientArg::Auto => OrientPolicy::Auto,
            OrientArg::None => OrientPolicy::None,
        }
    }
}

/// The enhancement (docam::enhance::Mode).
#[derive(Clone, Copy, ValueEnum)]
enum ModeArg {
    /// White paper, flattened illumination, ink colours kept (the default).
    Color,
    /// As color, in grey.
    Gray,
    /// Black and white (Sauvola's threshold on the flattened page).
    Bw,
    /// Geometry only: the warped photo as it is.
    Photo,
}

impl ModeArg {
    fn mode(self) -> Mode {
        match self {
            ModeArg::Color => Mode::Color,
            ModeArg::Gray => Mode::Gray,
            ModeArg::Bw => Mode::Bw,
            ModeArg::Photo => Mode::Photo,
        }
    }
}

/// An output format.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Png,
    Jpg,
    Pdf,
}

impl Format {
    fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Jpg => "jpg",
            Format::Pdf => "pdf",
        }
    }

    fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "png" => Some(Format::Png),
            "jpg" | "jpeg" => Some(Format::Jpg),
            "pdf" => Some(Format::Pdf),
            _ => None,
        }
    }
}

/// One photo to scan: its name as given and where its bytes come from.
struct Input {
    name: String,
    sample: bool,
}

impl Input {
    fn open(&self) -> Result<Photo, String> {
        if self.sample {
            let photo = Photo::decode(SAMPLE_PHOTO).map_err(|e| e.to_string())?;
            Ok(Photo {
                name: Some(SAMPLE_NAME.into()),
                ..photo
            })
        } else {
            Photo::open(&self.name).map_err(|e| e.to_string())
        }
    }
}

/// One input's entry in the report.
#[derive(Serialize)]
#[serde(untagged)]
enum Entry {
    Scanned(Box<ScanReport>),
    Failed {
        input: String,
        error: String,
    },
    /// `--skip-existing`: the entry of the earlier report, as it was.
    Kept(serde_json::Value),
    /// `--skip-existing` without an earlier entry: where the page is.
    Skipped {
        input: String,
        skipped: &'static str,
        output: SkippedOutput,
    },
}

/// The `output` of a skipped input's entry.
#[derive(Serialize)]
struct SkippedOutput {
    path: String,
}

/// The settings shared by every input of a run.
struct Plan {
    format: Format,
    options: ScanOptions,
    camera: Option<CameraModel>,
    corners: Option<[Vector2<f64>; 4]>,
    table: Option<CornerTable>,
    quality: u8,
    existing: Existing,
    ocr: Option<OcrOptions>,
    max_page_bytes: Option<usize>,
}

/// Runs `docam scan`.
pub fn run(args: &Args) -> Result<(), Failure> {
    let inputs: Vec<Input> = if args.inputs.is_empty() {
        vec![Input {
            name: SAMPLE_NAME.into(),
            sample: true,
        }]
    } else {
        args.inputs
            .iter()
            .map(|name| Input {
                name: name.clone(),
                sample: false,
            })
            .collect()
    };
    let mut plan = plan(args, inputs.len())?;
    let (mut names, targets) = targets(args, &inputs, plan.format)?;
    let earlier = match (&args.report, args.skip_existing) {
        (Some(path), true) => earlier_report(path)?,
        _ => Vec::new(),
    };
    let progress = Progress::new(inputs.len());

    // With --same-camera every photo is decoded and located first, once, and kept for the scan.
    let mut first_pass: Vec<Result<(Photo, Located), String>> = Vec::new();
    if args.same_camera {
        for (index, input) in inputs.iter().enumerate() {
            progress.show(index, &input.name);
            first_pass.push(locate(input, &plan));
        }
        progress.clear();
        let pages = first_pass.iter().flatten().map(|(_, l)| l);
        let camera = scan::joint_focal(pages)
            .map_err(|e| Failure::Compute(format!("--same-camera: {e}")))?;
        plan.options.focal = FocalPolicy::SameCamera(camera);
    }

    let mut entries = Vec::with_capacity(inputs.len());
    let mut merged = PdfDocument::new();
    merged.set_info(pdf_info(&targets[0]));
    let mut failures = 0;
    let mut located_first = first_pass.into_iter();
    for (index, (input, target)) in inputs.iter().zip(&targets).enumerate() {
        progress.show(index, &input.name);
        let first = located_first.next();
        if args.skip_existing
            && let Some(entry) = existing_page(&input.name, target, &earlier)
        {
            entries.push(entry);
            continue;
        }
        let located = first.unwrap_or_else(|| locate(input, &plan));
        let merge = args.merge.then_some(&mut merged);
        let mut out = Out {
            names: &mut names,
            existing: plan.existing,
            input: &input.name,
        };
        match located.and_then(|(photo, l)| scan_one(&photo, &l, &plan, target, merge, &mut out)) {
            Ok((report, warnings)) => {
                for warning in warnings {
                    let hint = match warning {
                        ScanWarning::LowConfidence { .. } => {
                            " (the report's \"corners\") or give them with --corners"
                        }
                    };
                    progress.clear();
                    eprintln!("warning: {}: {warning}{hint}", input.name);
                }
                entries.push(Entry::Scanned(Box::new(report)));
            }
            Err(error) => {
                progress.clear();
                eprintln!("error: {}: {error}", input.name);
                failures += 1;
                entries.push(Entry::Failed {
                    input: input.name.clone(),
                    error,
                });
            }
        }
    }
    progress.clear();
    if args.merge {
        let path = &targets[0];
        if merged.page_count() == 0 {
            eprintln!("error: no page was scanned; {} not written", path.display());
        } else {
            let fail = |e: io::IoError| Failure::Compute(format!("{}: {e}", path.display()));
            let bytes = merged.to_bytes().map_err(fail)?;
            let mut out = Out {
                names: &mut names,
                existing: plan.existing,
                input: "the merged pages",
            };
            let written = out.write(path, &bytes).map_err(fail)?;
            println!(
                "wrote {} ({} pages)",
                written.display(),
                merged.page_count()
            );
        }
    }
    if let Some(path) = &args.report {
        let json =
            serde_json::to_vec_pretty(&entries).map_err(|e| Failure::Compute(e.to_string()))?;
        io::write_atomic(path, &json)
            .map_err(|e| Failure::Compute(format!("{}: {e}", path.display())))?;
    }
    match failures {
        0 => Ok(()),
        n => Err(Failure::Compute(format!(
            "{n} of {} inputs failed",
            inputs.len()
        ))),
    }
}

/// Checks the arguments and gathers what every input shares.
fn plan(args: &Args, count: usize) -> Result<Plan, Failure> {
    let usage = |m: String| Failure::Usage(m);
    let format = match (
        args.format,
        args.output.as_deref().and_then(Format::from_path),
    ) {
        (Some(f), _) => f,
        (None, Some(f)) => f,
        (None, None) if args.merge => Format::Pdf,
        (None, None) => Format::Png,
    };
    if args.merge && count > MAX_MERGED_PAGES {
        return Err(usage(format!(
            "--merge puts at most {MAX_MERGED_PAGES} pages into one PDF, got {count} inputs: \
             split the batch"
        )));
    }
    if args.merge && format != Format::Pdf {
        return Err(usage(
            "--merge writes one PDF: use --format pdf (or an output ending in .pdf)".into(),
        ));
    }
    let corners = match &args.corners {
        None => None,
        Some(_) if count > 1 => {
            return Err(usage(
                "--corners gives the corners of one input; use --corners-from for a batch".into(),
            ));
        }
        Some(text) => {
            let points = parse_points(text).map_err(|e| usage(format!("--corners: {e}")))?;
            let corners: [Vector2<f64>; 4] = points
                .try_into()
                .map_err(|p: Vec<_>| usage(format!("--corners needs 4 points, got {}", p.len())))?;
            Some(corners)
        }
    };
    let table = match &args.corners_from {
        Some(path) => {
            Some(CornerTable::read(path).map_err(|e| usage(format!("--corners-from: {e}")))?)
        }
        None => None,
    };
    let camera = match &args.camera {
        Some(path) => Some(CameraModel::read(path).map_err(|e| usage(format!("--camera: {e}")))?),
        None => None,
    };
    let paper = match args.paper.to_ascii_lowercase().as_str() {
        "auto" => PaperPolicy::Auto,
        "none" => PaperPolicy::None,
        name => PaperPolicy::Fixed(
            name.parse::<Paper>()
                .map_err(|e| usage(format!("--paper: {e}; or auto, none")))?,
        ),
    };
    if !(args.dpi.is_finite() && args.dpi > 0.0) {
        return Err(usage(format!(
            "--dpi must be a positive number, got {}",
            args.dpi
        )));
    }
    let focal = match args.focal {
        Some(f) if !(f.is_finite() && f > 0.0) => {
            return Err(usage(format!(
                "--focal must be a positive number of pixels, got {f}"
            )));
        }
        Some(f) => FocalPolicy::Given(f),
        None => FocalPolicy::Auto,
    };
    let interpolation = Interpolation::from(args.interpolation);
    let focal = match &camera {
        Some(camera) => FocalPolicy::Lens(camera.camera()),
        None => focal,
    };
    let options = ScanOptions {
        focal,
        paper,
        dpi: args.dpi,
        interpolation,
        threads: args.threads,
        mode: args.mode.mode(),
        orient: args.orient.policy(),
        ..ScanOptions::default()
    };
    let ocr = match &args.ocr {
        None => None,
        Some(languages) => {
            let options = OcrOptions {
                tesseract: std::env::var_os(TESSERACT_VARIABLE)
                    .map_or_else(|| OcrOptions::default().tesseract, PathBuf::from),
                languages: languages.clone(),
            };
            ocr::check(&options).map_err(|e| usage(format!("--ocr: {e}")))?;
            Some(options)
        }
    };
    Ok(Plan {
        format,
        options,
        camera,
        corners,
        table,
        quality: args.quality,
        existing: if args.overwrite {
            Existing::Overwrite
        } else if args.skip_existing {
            Existing::Skip
        } else {
            Existing::Keep
        },
        ocr,
        max_page_bytes: args.max_page_kb.map(|kb| kb as usize * BYTES_PER_KB),
    })
}

/// The output path of each input (with --merge, the PDF's path for all), numbered where inputs
/// share a name ([`Names::plan`]).
fn targets(
    args: &Args,
    inputs: &[Input],
    format: Format,
) -> Result<(Names, Vec<PathBuf>), Failure> {
    let default_name = |input: &Input| {
        let stem = Path::new(&input.name)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("page");
        PathBuf::from(format!("{stem}-scan.{}", format.extension()))
    };
    if args.merge {
        let path = args
            .output
            .clone()
            .unwrap_or_else(|| PathBuf::from("scan.pdf"));
        let (names, _) = Names::plan(std::slice::from_ref(&path));
        return Ok((names, vec![path; inputs.len()]));
    }
    let wanted = match &args.output {
        Some(out) if inputs.len() == 1 && !out.is_dir() => vec![out.clone()],
        Some(dir) => {
            std::fs::create_dir_all(dir)
                .map_err(|e| Failure::Usage(format!("-o {}: {e}", dir.display())))?;
            inputs.iter().map(|i| dir.join(default_name(i))).collect()
        }
        None => inputs.iter().map(default_name).collect(),
    };
    Ok(Names::plan(&wanted))
}

/// The entries of the `--report` file of an earlier run (none when it does not exist).
fn earlier_report(path: &Path) -> Result<Vec<serde_json::Value>, Failure> {
    let text = match io::read_text(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Failure::Usage(format!("--report {}: {e}", path.display()))),
    };
    serde_json::from_str(&text).map_err(|e| {
        Failure::Usage(format!(
            "--report {}: not a docam scan report ({e}); --skip-existing reads it",
            path.display()
        ))
    })
}

/// `--skip-existing`: the entry of `input` when its page exists: the earlier report's entry
/// when that names a page that exists, else a skipped entry when `target` exists.
fn existing_page(input: &str, target: &Path, earlier: &[serde_json::Value]) -> Option<Entry> {
    let reported = earlier.iter().find(|e| {
        e["input"] == input
            && e["output"]["path"]
                .as_str()
                .is_some_and(|p| Path::new(p).exists())
    });
    match reported {
        Some(entry) => Some(Entry::Kept(entry.clone())),
        None if target.exists() => Some(Entry::Skipped {
            input: input.to_owned(),
            skipped: "the output exists",
            output: SkippedOutput {
                path: target.to_string_lossy().into_owned(),
            },
        }),
        None => None,
    }
}

/// Where a page is written: the run's names, the policy for files that exist, and the input it
/// comes from (named when its page does not get the planned name).
struct Out<'a> {
    names: &'a mut Names,
    existing: Existing,
    input: &'a str,
}

impl Out<'_> {
    /// Writes `bytes` as `target` ([`Names::write`]) and says on stderr when the name was taken.
    fn write(&mut self, target: &Path, bytes: &[u8]) -> Result<PathBuf, io::IoError> {
        let written = self.names.write(target, bytes, self.existing)?;
        if written != target {
            eprintln!(
                "note: {} exists; {} went to {} (--overwrite replaces, --skip-existing skips)",
                target.display(),
                self.input,
                written.display()
            );
        }
        Ok(written)
    }
}

/// Decodes a photo and finds its page: the corners given, from the table, or detected.
fn locate(input: &Input, plan: &Plan) -> Result<(Photo, Located), String> {
    let photo = input.open()?;
    let corners = match (&plan.corners, &plan.table) {
        (Some(corners), _) => Some(*corners),
        (None, Some(table)) => Some(
            table
                .get(&input.name)
                .ok_or("no corners for this input in --corners-from")?,
        ),
        (None, None) => None,
    };
    let located = scan::locate(&photo, corners, &plan.options).map_err(|e| match e {
        ScanError::Detect(e) => format!("{e} (give the corners with --corners)"),
        e => e.to_string(),
    })?;
    Ok((photo, located))
}

/// Scans one located page and writes it (or adds it to the merged PDF).
fn scan_one(
    photo: &Photo,
    located: &Located,
    plan: &Plan,
    target: &Path,
    merged: Option<&mut PdfDocument>,
    out: &mut Out,
) -> Result<(ScanReport, Vec<ScanWarning>), String> {
    let scanned = scan::scan_located(photo, located, &plan.options).map_err(|e| e.to_string())?;
    let mut report = scanned.report.clone();
    let page = &scanned.page;
    let words = match &plan.ocr {
        Some(options) => {
            let start = Instant::now();
            let dpi = report.output.dpi.unwrap_or(plan.options.dpi);
            let words =
                ocr::recognize(scanned.ocr_page(), dpi, options).map_err(|e| e.to_string())?;
            report.timing_ms.ocr = ms_since(start);
            report.ocr = Some(OcrReport::of(&options.languages, &words));
            Some(words)
        }
        None => None,
    };
    let start = Instant::now();
    let page_size =
        report
            .paper
            .map_or(PageSize::Dpi(plan.options.dpi), |p| PageSize::Millimetres {
                width: p.width_mm,
                height: p.height_mm,
            });
    let jpeg = JpegOptions {
        quality: plan.quality,
        dpi: report.output.dpi,
        ..JpegOptions::default()
    };
    let err = |e: io::IoError| e.to_string();
    let bytes = match (plan.format, merged) {
        (Format::Pdf, Some(doc)) => {
            add_pdf_page(doc, page, plan, page_size, &jpeg, words.as_ref()).map_err(err)?;
            None
        }
        (Format::Pdf, None) => {
            let mut doc = PdfDocument::new();
            doc.set_info(pdf_info(target));
            add_pdf_page(&mut doc, page, plan, page_size, &jpeg, words.as_ref()).map_err(err)?;
            Some(doc.to_bytes().map_err(err)?)
        }
        (Format::Jpg, _) => Some(encode_jpeg(page, &jpeg, plan.max_page_bytes).map_err(err)?),
        (Format::Png, _) => Some(io::encode_png(page, &PngOptions::default()).map_err(err)?),
    };
    let written = match bytes {
        Some(bytes) => Some(out.write(target, &bytes).map_err(err)?),
        None => None,
    };
    // The text beside the page, under the page's own (perhaps numbered) name.
    if let (Some(words), Some(path), Format::Png | Format::Jpg) = (&words, &written, plan.format) {
        io::write_atomic(path.with_extension("txt"), words.text().as_bytes()).map_err(err)?;
    }
    report.timing_ms.encode = ms_since(start);
    report.output.path = Some(
        written
            .as_deref()
            .unwrap_or(target)
            .to_string_lossy()
            .into_owned(),
    );
    if let (Some(camera), Some(used)) = (&plan.camera, &mut report.camera) {
        used.file = Some(camera.path().to_owned());
    }
    if let Some(written) = written {
        println!("wrote {}", summary(&written, &report));
    }
    Ok((report, scanned.warnings))
}

/// A page's JPEG: at --quality, or the highest quality within --max-page-kb.
fn encode_jpeg(
    page: &docam::image::Image,
    jpeg: &JpegOptions,
    max_bytes: Option<usize>,
) -> Result<Vec<u8>, io::IoError> {
    match max_bytes {
        Some(max) => io::encode_jpeg_within(page, jpeg, max).map(|(bytes, _)| bytes),
        None => io::encode_jpeg(page, jpeg),
    }
}

/// Adds a scanned page to a PDF: one bit per pixel (CCITT G4) in bw mode, else a JPEG; its
/// recognised words as an invisible text layer.
fn add_pdf_page(
    doc: &mut PdfDocument,
    page: &docam::image::Image,
    plan: &Plan,
    page_size: PageSize,
    jpeg: &JpegOptions,
    words: Option<&OcrPage>,
) -> Result<(), io::IoError> {
    if plan.options.mode == Mode::Bw {
        doc.add_bilevel(page, page_size)?;
    } else {
        doc.add_jpeg(encode_jpeg(page, jpeg, plan.max_page_bytes)?, page_size)?;
    }
    if let Some(words) = words {
        doc.add_text_layer(&words.words)?;
    }
    Ok(())
}

/// A PDF's title (its file name without the extension) and creation date (now).
fn pdf_info(path: &Path) -> PdfInfo {
    PdfInfo {
        title: path.file_stem().map(|s| s.to_string_lossy().into_owned()),
        created: Some(std::time::SystemTime::now()),
    }
}

/// The line `docam scan` prints for a written page.
fn summary(target: &Path, report: &ScanReport) -> String {
    let paper = report.paper.map_or_else(
        || "no standard size".to_owned(),
        |p| p.paper.name().to_owned(),
    );
    let lens = if report.camera.is_some() {
        ", lens distortion corrected"
    } else {
        ""
    };
    let orientation = &report.orientation;
    let turned = match orientation.detected {
        Some(found) if found.rotation.is_some() => match orientation.rotation.degrees() {
            0 => ", upright as it lay".to_owned(),
            degrees => format!(", turned {degrees}° clockwise to upright"),
        },
        Some(_) => ", orientation unknown (kept as in the photo)".to_owned(),
        None => String::new(),
    };
    format!(
        "{} ({}×{} px, {paper}, aspect {:.4}; focal {:.0} px from {}{lens}{turned})",
        target.display(),
        report.output.width,
        report.output.height,
        report.aspect,
        report.focal.px,
        report.focal.source.name()
    )
}
