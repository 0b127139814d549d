//! `docam calibrate`: a camera's intrinsics and lens distortion from views of a planar target —
//! photos of a chessboard, Zhang's data files (`--zhang`), or a plain corner file (`--points`).
//!
//! Images where no board is found (or that cannot be read, or differ in size from the first) are
//! reported and skipped; the calibration goes on with the rest, and fails (exit 1) only when too
//! few views remain. A readable summary goes to stdout, a progress bar to stderr on a terminal,
//! the camera to `-o` (JSON, OpenCV YAML or ROS YAML, written atomically) and the figures to
//! `--report` (see [`report`]).

mod report;
mod summary;

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::ValueEnum;
use docam::calib::{self, CalibrationOptions, DistortionModel, PlanarView};
use docam::detect::chessboard::{self, BoardSize, ChessboardBuffers, ChessboardOptions};
use docam::io::camera_file::{self, CameraFileFormat, CameraMetadata};
use docam::io::{self, ReadOptions};
use docam::scan::ms_since;
use nalgebra::Vector2;

use self::report::{Board, Report, Timing};
use self::summary::Setup;
use crate::Failure;
use crate::progress::Progress;

/// The image size of Zhang's data (his PULNiX camera, data/zhang/SOURCE.md), used with
/// `--zhang` unless `--image-size` says otherwise.
const ZHANG_IMAGE_SIZE: (u32, u32) = (640, 480);

/// Arguments of `docam calibrate`.
#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  docam calibrate left*.jpg --board 9x6 --square 0.025 -o camera.json\n  \
    docam calibrate --zhang Model.txt data1.txt data2.txt data3.txt data4.txt data5.txt --skew\n  \
    docam calibrate --zhang Model.txt images/CalibIm*.png --squares 8x8 --skew\n  \
    docam calibrate --points corners.csv --image-size 1280x720 --model k1k2p1p2k3"
)]
pub struct Args {
    /// Photos of the chessboard (JPEG or PNG), one view each; with --zhang, Zhang's data files
    /// (data1.txt …) or, with --squares, photos of his grid of squares.
    inputs: Vec<PathBuf>,
    /// The chessboard's inner corners, COLUMNSxROWS (e.g. 9x6). Required with photos.
    #[arg(long, value_parser = parse_board)]
    board: Option<BoardSize>,
    /// The side of a chessboard square, in the length unit the poses are wanted in (e.g. 0.025
    /// for 25 mm in metres).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    square: f64,
    /// Distortion terms to estimate: none, k1, k1k2 (Zhang's model), k1k2p1p2, k1k2p1p2k3
    /// (OpenCV's five).
    #[arg(long, default_value = "k1k2", value_parser = parse_model)]
    model: DistortionModel,
    /// Estimate the skew (default: zero skew).
    #[arg(long)]
    skew: bool,
    /// Hold the principal point at the image centre.
    #[arg(long)]
    fix_principal_point: bool,
    /// Hold fy = fx (square pixels).
    #[arg(long)]
    fix_aspect_ratio: bool,
    /// Write the camera to this file (atomically).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// The camera file's format (default: from -o's extension, .yaml/.yml = opencv, else json).
    #[arg(long, value_enum)]
    format: Option<FormatArg>,
    /// Write a JSON report (inputs, camera, σ, RMS, cross-validation, warnings, timing).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Calibrate from Zhang's data: his model-plane file (Model.txt); the inputs are his data
    /// files.
    #[arg(long, value_name = "MODEL.txt", conflicts_with_all = ["board", "points"])]
    zhang: Option<PathBuf>,
    /// With --zhang: the inputs that are photos (PNG, JPEG) show a grid of separate squares,
    /// COLUMNSxROWS of them (8x8 for Zhang's), found and measured in each.
    #[arg(long, value_name = "COLUMNSxROWS", value_parser = parse_board, requires = "zhang")]
    squares: Option<BoardSize>,
    /// Calibrate from a plain corner file (CSV view,board_x,board_y,image_x,image_y or JSON
    /// [{"board": [[x, y], …], "image": [[x, y], …]}, …]); needs --image-size.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["board", "zhang"])]
    points: Option<PathBuf>,
    /// The image size, WIDTHxHEIGHT pixels, for --points and --zhang (default for --zhang: 640x480,
    /// Zhang's camera). With photos: the size they must have (default: the first photo's).
    #[arg(long, value_name = "WxH", value_parser = parse_image_size)]
    image_size: Option<(u32, u32)>,
    /// Maximum Levenberg–Marquardt iterations.
    #[arg(long, default_value_t = 100)]
    max_iterations: usize,
}

/// A camera file format on the command line.
#[derive(Clone, Copy, ValueEnum)]
enum FormatArg {
    /// docam's JSON.
    Json,
    /// OpenCV FileStorage YAML.
    Opencv,
    /// ROS camera_info YAML.
    Ros,
}

impl From<FormatArg> for CameraFileFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Json => CameraFileFormat::Json,
            FormatArg::Opencv => CameraFileFormat::OpenCvYaml,
            FormatArg::Ros => CameraFileFormat::RosYaml,
        }
    }
}

fn parse_board(text: &str) -> Result<BoardSize, String> {
    text.parse::<BoardSize>().map_err(|e| e.to_string())
}

fn parse_model(text: &str) -> Result<DistortionModel, String> {
    text.parse::<DistortionModel>()
}

fn parse_image_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{text}` is not WIDTHxHEIGHT in pixels (e.g. 640x480)");
    let (w, h) = text.trim().split_once(['x', 'X', '×']).ok_or_else(bad)?;
    match (w.trim().parse::<u32>(), h.trim().parse::<u32>()) {
        (Ok(w), Ok(h)) if w > 0 && h > 0 => Ok((w, h)),
        _ => Err(bad()),
    }
}

/// One input as the summary and the report describe it.
pub struct Input {
    /// The path (or "view N" for a view of a corner file).
    name: String,
    /// Its corners in pixels ([] when none were found).
    corners: Vec<Vector2<f64>>,
    /// Why it was skipped.
    error: Option<String>,
    /// Its index among the calibration's views, when it is one.
    view: Option<usize>,
}

impl Input {
    fn skipped(name: String, error: String) -> Self {
        Self {
            name,
            corners: Vec::new(),
            error: Some(error),
            view: None,
        }
    }
}

/// The views gathered from the inputs, ready to calibrate.
struct Gathered {
    inputs: Vec<Input>,
    views: Vec<PlanarView>,
    size: (u32, u32),
    target: String,
    board: Option<Board>,
    timing: Timing,
}

/// Runs `docam calibrate`.
pub fn run(args: &Args) -> Result<(), Failure> {
    let start = Instant::now();
    let format = args
        .format
        .map(CameraFileFormat::from)
        .or_else(|| args.output.as_deref().and_then(CameraFileFormat::from_path));
    let format = format.unwrap_or(CameraFileFormat::Json);
    let mut gathered = if let Some(model) = &args.zhang {
        gather_zhang(args, model)?
    } else if let Some(points) = &args.points {
        gather_points(args, points)?
    } else {
        // On a worker of rayon's pool: the JPEG decoder's tasks (its only use of rayon here) then
        // run on this thread when the pool has no other (RAYON_NUM_THREADS=1), instead of waking
        // a worker and waiting for it, image after image.
        rayon::scope(|_| gather_images(args))?
    };

    let options = CalibrationOptions {
        model: args.model,
        skew: args.skew,
        fix_principal_point: args.fix_principal_point,
        fix_aspect_ratio: args.fix_aspect_ratio,
        max_iterations: args.max_iterations,
        ..CalibrationOptions::default()
    };
    let (width, height) = gathered.size;
    let calibrate_start = Instant::now();
    let calibration = calib::calibrate(&gathered.views, width, height, &options).map_err(|e| {
        Failure::Compute(format!(
            "{} of {} inputs give a view; {e}",
            gathered.views.len(),
            gathered.inputs.len()
        ))
    })?;
    gathered.timing.calibrate = ms_since(calibrate_start);

    let setup = Setup {
        target: &gathered.target,
        model: args.model,
        skew: args.skew,
        fix_aspect_ratio: args.fix_aspect_ratio,
    };
    print!(
        "{}",
        summary::summary(&gathered.inputs, &setup, &calibration)
    );
    if let Some(path) = &args.output {
        let metadata = CameraMetadata {
            model: Some(args.model.name().to_owned()),
            rms_px: Some(calibration.rms_px),
            views: u32::try_from(gathered.views.len()).ok(),
            ..CameraMetadata::default()
        };
        camera_file::write_camera_file_with(path, &calibration.camera, &metadata, format)
            .map_err(|e| Failure::Compute(format!("{}: {e}", path.display())))?;
        println!("wrote {} ({format})", path.display());
    }
    if let Some(path) = &args.report {
        gathered.timing.total = ms_since(start);
        let report = Report::new(
            &gathered.inputs,
            gathered.board,
            args.model,
            args.skew,
            &calibration,
            gathered.timing,
        );
        let json =
            serde_json::to_vec_pretty(&report).map_err(|e| Failure::Compute(e.to_string()))?;
        io::write_atomic(path, &json)
            .map_err(|e| Failure::Compute(format!("{}: {e}", path.display())))?;
    }
    Ok(())
}

/// Photos of a chessboard: each decoded, its board found; failures reported and skipped.
fn gather_images(args: &Args) -> Result<Gathered, Failure> {
    let Some(size) = args.board else {
        return Err(Failure::Usage(if args.inputs.is_empty() {
            "give photos of a chessboard with --board COLUMNSxROWS (or --zhang MODEL.txt DATA..., or --points FILE)".into()
        } else {
            "--board COLUMNSxROWS (the inner corners, e.g. 9x6) is required with photos".into()
        }));
    };
    if args.inputs.is_empty() {
        return Err(Failure::Usage("give the photos of the chessboard".into()));
    }
    if !(args.square.is_finite() && args.square > 0.0) {
        return Err(Failure::Usage(format!(
            "--square must be a positive length, got {}",
            args.square
        )));
    }
    let board_points = chessboard::board_points(size, args.square);
    let options = ChessboardOptions::default();
    // The detector's planes, reused from one photo to the next.
    let mut buffers = ChessboardBuffers::default();
    let progress = Progress::new(args.inputs.len());
    let mut timing = Timing::default();
    let mut image_size = args.image_size;
    let mut inputs = Vec::with_capacity(args.inputs.len());
    let mut views = Vec::new();
    for (index, path) in args.inputs.iter().enumerate() {
        let name = path.display().to_string();
        progress.show(index, &name);
        let start = Instant::now();
        let decoded = io::read_image(path, &ReadOptions::default());
        timing.read += ms_since(start);
        let photo = match decoded {
            Ok(d) => d.image,
            Err(io::IoError::Read { source, .. }) => {
                inputs.push(skip(&progress, name, format!("cannot read: {source}")));
                continue;
            }
            Err(e) => {
                inputs.push(skip(&progress, name, e.to_string()));
                continue;
            }
        };
        let this = (photo.width(), photo.height());
        match image_size {
            Some((w, h)) if (w, h) != this => {
                let why = format!("the image is {}×{} px, the others {w}×{h}", this.0, this.1);
                inputs.push(skip(&progress, name, why));
                continue;
            }
            Some(_) => {}
            None => image_size = Some(this),
        }
        let start = Instant::now();
        let found = chessboard::find_chessboard_with(&photo, size, &options, &mut buffers);
        timing.detect += ms_since(start);
        match found {
            Ok(board) => {
                inputs.push(Input {
                    name,
                    corners: board.corners.clone(),
                    error: None,
                    view: Some(views.len()),
                });
                views.push(PlanarView {
                    board: board_points.clone(),
                    image: board.corners,
                });
            }
            Err(e) => inputs.push(skip(&progress, name, e.to_string())),
        }
    }
    progress.clear();
    let size_px = image_size.ok_or_else(|| Failure::Compute("no image could be read".into()))?;
    Ok(Gathered {
        inputs,
        views,
        size: size_px,
        target: format!(
            "a {}×{} chessboard (square {})",
            size.columns, size.rows, args.square
        ),
        board: Some(Board {
            columns: size.columns,
            rows: size.rows,
            square: args.square,
        }),
        timing,
    })
}

/// Reports a skipped input on stderr (the summary lists it too).
fn skip(progress: &Progress, name: String, why: String) -> Input {
    progress.clear();
    eprintln!("warning: {name}: {why}; skipped");
    Input::skipped(name, why)
}

/// Zhang's model-plane file and, per view, a data file of his or a photo of the grid of squares
/// (with `--squares`).
fn gather_zhang(args: &Args, model_path: &Path) -> Result<Gathered, Failure> {
    if args.inputs.is_empty() {
        return Err(Failure::Usage(
            "--zhang MODEL.txt needs Zhang's data files (data1.txt …) or photos as inputs".into(),
        ));
    }
    let photos = args.inputs.iter().any(|p| is_photo(p));
    if photos && args.squares.is_none() {
        return Err(Failure::Usage("photos with --zhang need --squares COLUMNSxROWS (the grid of squares, 8x8 for Zhang's)".into()));
    }
    let what = |e: String| Failure::Compute(format!("{}: {e}", model_path.display()));
    let start = Instant::now();
    let text = docam::io::read_text(model_path).map_err(|e| what(e.to_string()))?;
    let board = calib::zhang::read_model(&text).map_err(|e| what(e.to_string()))?;
    let mut timing = Timing {
        read: ms_since(start),
        ..Timing::default()
    };
    let progress = Progress::new(args.inputs.len());
    let mut image_size = args.image_size;
    let mut inputs = Vec::with_capacity(args.inputs.len());
    let mut views = Vec::new();
    for (index, path) in args.inputs.iter().enumerate() {
        let name = path.display().to_string();
        progress.show(index, &name);
        let points = match args.squares {
            Some(squares) if is_photo(path) => {
                square_corners(path, squares, &mut image_size, &mut timing)
            }
            _ => {
                let start = Instant::now();
                let data = docam::io::read_text(path).map_err(|e| format!("cannot read: {e}"));
                timing.read += ms_since(start);
                data.and_then(|t| calib::zhang::read_data(&t).map_err(|e| e.to_string()))
            }
        };
        match points {
            Ok(image) if image.len() == board.len() => {
                inputs.push(Input {
                    name,
                    corners: image.clone(),
                    error: None,
                    view: Some(views.len()),
                });
                views.push(PlanarView {
                    board: board.clone(),
                    image,
                });
            }
            Ok(image) => {
                let why = format!("{} points, the model has {}", image.len(), board.len());
                inputs.push(skip(&progress, name, why));
            }
            Err(e) => inputs.push(skip(&progress, name, e)),
        }
    }
    progress.clear();
    let squares = args.squares.filter(|_| photos).map_or(String::new(), |s| {
        format!(", found in photos as {}×{} squares", s.columns, s.rows)
    });
    Ok(Gathered {
        inputs,
        views,
        size: image_size.unwrap_or(ZHANG_IMAGE_SIZE),
        target: format!("Zhang's model plane ({} points{squares})", board.len()),
        board: None,
        timing,
    })
}

/// Whether an input is a photo (by its extension) rather than a data file.
fn is_photo(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["png", "jpg", "jpeg"].contains(&e.to_ascii_lowercase().as_str()))
}

/// The corners of a grid of squares found in a photo (Zhang's order), checking the photo's size
/// against the others'.
fn square_corners(
    path: &Path,
    squares: BoardSize,
    image_size: &mut Option<(u32, u32)>,
    timing: &mut Timing,
) -> Result<Vec<Vector2<f64>>, String> {
    let start = Instant::now();
    let decoded = io::read_image(path, &ReadOptions::default());
    timing.read += ms_since(start);
    let photo = match decoded {
        Ok(d) => d.image,
        Err(io::IoError::Read { source, .. }) => return Err(format!("cannot read: {source}")),
        Err(e) => return Err(e.to_string()),
    };
    let this = (photo.width(), photo.height());
    match *image_size {
        Some((w, h)) if (w, h) != this => {
            return Err(format!(
                "the image is {}×{} px, the others {w}×{h}",
                this.0, this.1
            ));
        }
        Some(_) => {}
        None => *image_size = Some(this),
    }
    let start = Instant::now();
    let grid = chessboard::find_square_grid(&photo, squares).map_err(|e| e.to_string());
    timing.detect += ms_since(start);
    Ok(grid?.corners)
}

/// A plain corner file: every view's board and image points.
fn gather_points(args: &Args, path: &Path) -> Result<Gathered, Failure> {
    if !args.inputs.is_empty() {
        return Err(Failure::Usage(
            "--points FILE takes no other inputs (every view is in the file)".into(),
        ));
    }
    let Some(size) = args.image_size else {
        return Err(Failure::Usage(
            "--points needs --image-size WIDTHxHEIGHT (the images' size in pixels)".into(),
        ));
    };
    let start = Instant::now();
    let what = |e: String| Failure::Compute(format!("{}: {e}", path.display()));
    let text = docam::io::read_text(path).map_err(|e| what(e.to_string()))?;
    let views = calib::points_file::read_views(&text).map_err(|e| what(e.to_string()))?;
    let inputs = views
        .iter()
        .enumerate()
        .map(|(v, view)| Input {
            name: format!("view {}", v + 1),
            corners: view.image.clone(),
            error: None,
            view: Some(v),
        })
        .collect();
    Ok(Gathered {
        inputs,
        views,
        size,
        target: format!("the corners of {}", path.display()),
        board: None,
        timing: Timing {
            read: ms_since(start),
            ..Timing::default()
        },
    })
}
