//! `docam scan`: photos of pages in, flat pages at their true aspect ratio out (PNG, JPEG or PDF).

mod inputs;
mod report;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::ValueEnum;
use docam::detect::{self, DetectOptions};
use docam::enhance::Mode;
use docam::image::Image;
use docam::io::{self, JpegOptions, PageSize, PdfDocument, PngOptions, ReadOptions};
use docam::rectify::{self, JointFocalOptions, PageCorners, Paper};
use docam::scan::{self, FocalPolicy, OrientPolicy, PaperPolicy, ScanOptions};
use docam::warp::{self, Interpolation, UndistortOptions};
use nalgebra::Vector2;

use self::inputs::CornerTable;
use self::report::{CornersSource, Entry, PageReport, Timing};
use crate::Failure;
use crate::camera::CameraModel;
use crate::interpolation::InterpolationArg;
use crate::points::parse_points;

/// The sample photo `docam scan` scans when no input is given: an A4 page photographed by the
/// project's scene generator (see examples/README.md).
const SAMPLE_PHOTO: &[u8] = include_bytes!("../../../../examples/sample-page.jpg");
/// The name the sample is reported under.
const SAMPLE_NAME: &str = "sample-page.jpg";

/// Arguments of `docam scan`.
#[derive(clap::Args)]
pub struct Args {
    /// Photos of pages (JPEG or PNG). With none, the built-in sample photo is scanned.
    inputs: Vec<String>,
    /// Output file (one input, or --merge), or directory (several inputs). Default: INPUT-scan.EXT
    /// in the current directory.
    #[arg(short, long)]
    output: Option<PathBuf>,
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
    /// All photos are from one camera: fit one focal length to all pages jointly.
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
    #[arg(long, default_value_t = 0)]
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
}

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

/// A detection below this confidence is written all the same, with a warning to check its
/// corners. Of 867 detections on generated scenes (bench/scan's 204 and development sets,
/// 2026-12-12), 20 of the 34 below it were wrong (JI < 0.95), 11 of the 833 above it.
const LOW_CONFIDENCE: f64 = 0.5;

/// One photo to scan: its name as given and where its bytes come from.
struct Input {
    name: String,
    sample: bool,
}

impl Input {
    fn decode(&self) -> Result<io::Decoded, String> {
        let options = ReadOptions::default();
        let decoded = if self.sample {
            io::decode_image(SAMPLE_PHOTO, &options)
        } else {
            io::read_image(&self.name, &options)
        };
        decoded.map_err(|e| e.to_string())
    }
}

/// A decoded photo with its corners, ready to rectify.
struct Prepared {
    photo: Image,
    exif_focal_px: Option<f64>,
    corners: [Vector2<f64>; 4],
    source: CornersSource,
    timing: Timing,
}

/// The settings shared by every input of a run.
struct Plan {
    format: Format,
    options: ScanOptions,
    camera: Option<CameraModel>,
    corners: Option<[Vector2<f64>; 4]>,
    table: Option<CornerTable>,
    quality: u8,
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
    let plan = plan(args, inputs.len())?;
    let targets = targets(args, &inputs, plan.format)?;

    let progress = Progress::new(inputs.len());
    let same_camera_focal = if args.same_camera {
        Some(joint_focal(&inputs, &plan, &progress)?)
    } else {
        None
    };

    let mut entries = Vec::with_capacity(inputs.len());
    let mut merged = PdfDocument::new();
    let mut failures = 0;
    for (index, (input, target)) in inputs.iter().zip(&targets).enumerate() {
        progress.show(index, &input.name);
        let result = scan_one(
            input,
            &plan,
            same_camera_focal,
            target,
            args.merge.then_some(&mut merged),
        );
        match result {
            Ok(report) => {
                if let Some(confidence) = report
                    .detection_confidence()
                    .filter(|&c| c < LOW_CONFIDENCE)
                {
                    progress.clear();
                    eprintln!(
                        "warning: {}: the page was found with a low confidence ({confidence:.2}); check its corners (the report's \"corners\") or give them with --corners",
                        input.name
                    );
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
            merged
                .write(path)
                .map_err(|e| Failure::Compute(format!("{}: {e}", path.display())))?;
            println!("wrote {} ({} pages)", path.display(), merged.page_count());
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
    Ok(Plan {
        format,
        options,
        camera,
        corners,
        table,
        quality: args.quality,
    })
}

/// The output path of each input (with --merge, the PDF's path for all).
fn targets(args: &Args, inputs: &[Input], format: Format) -> Result<Vec<PathBuf>, Failure> {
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
        return Ok(vec![path; inputs.len()]);
    }
    match &args.output {
        Some(out) if inputs.len() == 1 && !out.is_dir() => Ok(vec![out.clone()]),
        Some(dir) => {
            std::fs::create_dir_all(dir)
                .map_err(|e| Failure::Usage(format!("-o {}: {e}", dir.display())))?;
            Ok(inputs.iter().map(|i| dir.join(default_name(i))).collect())
        }
        None => Ok(inputs.iter().map(default_name).collect()),
    }
}

/// The corners of a photo: given, from the table, or detected.
fn find_corners(
    input: &Input,
    photo: &Image,
    plan: &Plan,
) -> Result<([Vector2<f64>; 4], CornersSource), String> {
    if let Some(c) = plan.corners {
        return Ok((c, CornersSource::Given));
    }
    if let Some(table) = &plan.table {
        return table
            .get(&input.name)
            .map(|c| (c, CornersSource::Given))
            .ok_or_else(|| "no corners for this input in --corners-from".to_owned());
    }
    detect_page(photo, plan)
}

/// The page detector: the four corners (pixels of the photo as seen) and a confidence, or why no
/// page was found. With a camera file whose lens distorts, the page is found on the undistorted
/// photo — where its sides are straight lines, as the detector assumes — and its corners are
/// mapped back through the lens.
fn detect_page(photo: &Image, plan: &Plan) -> Result<([Vector2<f64>; 4], CornersSource), String> {
    let lens = match &plan.camera {
        Some(camera) => Some(camera.for_image(photo.width(), photo.height())?),
        None => None,
    };
    let options = DetectOptions {
        intrinsics: lens.map(|l| l.intrinsics),
        ..DetectOptions::default()
    };
    let not_found = |e: detect::DetectError| format!("{e} (give the corners with --corners)");
    match lens.filter(|l| !l.distortion.is_zero()) {
        None => {
            let found = detect::detect_page(photo, &options).map_err(not_found)?;
            Ok((found.corners, CornersSource::Detected(found.confidence)))
        }
        Some(lens) => {
            let straight = warp::undistort(photo, &lens, &UndistortOptions::default())
                .map_err(|e| e.to_string())?;
            let found = detect::detect_page(&straight, &options).map_err(not_found)?;
            let mut corners = found.corners;
            for corner in &mut corners {
                *corner = lens
                    .distort_pixel(corner)
                    .ok_or("the camera file's K is singular")?;
            }
            Ok((corners, CornersSource::Detected(found.confidence)))
        }
    }
}

/// Decodes a photo and finds its corners.
fn prepare(input: &Input, plan: &Plan) -> Result<Prepared, String> {
    let mut timing = Timing::default();
    let start = Instant::now();
    let decoded = input.decode()?;
    timing.decode = ms_since(start);
    let start = Instant::now();
    let (corners, source) = find_corners(input, &decoded.image, plan)?;
    timing.detect = ms_since(start);
    Ok(Prepared {
        photo: decoded.image,
        exif_focal_px: decoded.exif.focal_px,
        corners,
        source,
        timing,
    })
}

/// `--same-camera`: one focal length from all pages' vanishing points (robust to bad pages).
fn joint_focal(inputs: &[Input], plan: &Plan, progress: &Progress) -> Result<f64, Failure> {
    let mut constraints = Vec::new();
    for (index, input) in inputs.iter().enumerate() {
        progress.show(index, &input.name);
        let Ok(p) = prepare(input, plan) else {
            continue;
        }; // reported in the main pass
        let constraint = scan::order_corners(p.corners)
            .ok()
            .and_then(|c| PageCorners::from_report_order(c).ok())
            .and_then(|c| rectify::focal_constraint(&c, p.photo.width(), p.photo.height()).ok());
        constraints.extend(constraint);
    }
    progress.clear();
    rectify::focal_from_pages(&constraints, &JointFocalOptions::default())
        .map(|joint| joint.focal)
        .map_err(|e| {
            Failure::Compute(format!(
                "--same-camera: no focal length from these pages: {e}"
            ))
        })
}

/// Scans one input and writes its page (or adds it to the merged PDF).
fn scan_one(
    input: &Input,
    plan: &Plan,
    same_camera_focal: Option<f64>,
    target: &Path,
    merged: Option<&mut PdfDocument>,
) -> Result<PageReport, String> {
    let mut prepared = prepare(input, plan)?;
    let (width, height) = (prepared.photo.width(), prepared.photo.height());
    let start = Instant::now();
    let mut options = plan.options;
    if let Some(camera) = &plan.camera {
        options.focal = FocalPolicy::Lens(camera.for_image(width, height)?);
    } else if let Some(f) = same_camera_focal {
        options.focal = FocalPolicy::SameCamera(f);
    }
    let scan = scan::scan_page(
        &prepared.photo,
        prepared.corners,
        prepared.exif_focal_px,
        &options,
    )
    .map_err(|e| e.to_string())?;
    prepared.timing.rectify = ms_since(start);

    let start = Instant::now();
    let page_size = scan
        .paper
        .map_or(PageSize::Dpi(plan.options.dpi), |p| PageSize::Millimetres {
            width: p.width_mm,
            height: p.height_mm,
        });
    let jpeg = JpegOptions {
        quality: plan.quality,
        dpi: scan.dpi,
        ..JpegOptions::default()
    };
    let written = match (plan.format, merged) {
        (Format::Pdf, Some(doc)) => {
            let bytes = io::encode_jpeg(&scan.page, &jpeg).map_err(|e| e.to_string())?;
            doc.add_jpeg(bytes, page_size).map_err(|e| e.to_string())?;
            false
        }
        (Format::Pdf, None) => {
            let bytes = io::encode_jpeg(&scan.page, &jpeg).map_err(|e| e.to_string())?;
            let mut doc = PdfDocument::new();
            doc.add_jpeg(bytes, page_size).map_err(|e| e.to_string())?;
            doc.write(target).map_err(|e| e.to_string())?;
            true
        }
        (Format::Jpg, _) => io::write_jpeg(target, &scan.page, &jpeg)
            .map(|()| true)
            .map_err(|e| e.to_string())?,
        (Format::Png, _) => io::write_png(target, &scan.page, &PngOptions::default())
            .map(|()| true)
            .map_err(|e| e.to_string())?,
    };
    prepared.timing.encode = ms_since(start);
    if written {
        let paper = scan.paper.map_or_else(
            || "no standard size".to_owned(),
            |p| p.paper.name().to_owned(),
        );
        let lens = if scan.undistorted_corners.is_some() && plan.camera.is_some() {
            ", lens distortion corrected"
        } else {
            ""
        };
        let turned = match scan.orientation {
            Some(found) if found.rotation.is_some() => {
                format!(", turned {}° clockwise to upright", scan.rotation.degrees())
            }
            Some(_) => ", orientation unknown (kept as in the photo)".to_owned(),
            None => String::new(),
        };
        println!(
            "wrote {} ({}×{} px, {paper}, aspect {:.4}; focal {:.0} px from {}{lens}{turned})",
            target.display(),
            scan.page.width(),
            scan.page.height(),
            scan.paper.map_or(scan.measured_aspect, |p| p.aspect),
            scan.focal.px,
            scan.focal.source.name()
        );
    }
    let camera = plan.camera.as_ref().map(|c| (c.path(), options.focal));
    Ok(PageReport::new(
        &input.name,
        (width, height),
        &scan,
        (plan.options.mode, plan.options.orient),
        &prepared.source,
        camera,
        &target.to_string_lossy(),
        prepared.timing,
    ))
}

fn ms_since(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

/// A one-line progress display on stderr for batches, only when stderr is a terminal.
struct Progress {
    total: usize,
    active: bool,
}

impl Progress {
    fn new(total: usize) -> Self {
        Self {
            total,
            active: total > 1 && std::io::stderr().is_terminal(),
        }
    }

    fn show(&self, index: usize, name: &str) {
        if self.active {
            eprint!("\r\x1b[2K[{}/{}] {name}", index + 1, self.total);
        }
    }

    fn clear(&self) {
        if self.active {
            eprint!("\r\x1b[2K");
        }
    }
}
