//! `docam undistort`: photos taken through a calibrated lens in, the distortion-free images out.

use std::path::{Path, PathBuf};

use clap::ValueEnum;
use docam::camera::{Distortion, LensCamera};
use docam::image::Image;
use docam::io::{self, CameraFileFormat, ImageFormat, JpegOptions, PngOptions, ReadOptions};
use docam::warp::{self, Interpolation, NewCamera, UndistortOptions, WarpOptions};

use crate::Failure;
use crate::camera::CameraModel;
use crate::interpolation::InterpolationArg;

/// Arguments of `docam undistort`.
#[derive(clap::Args)]
pub struct Args {
    /// Photos taken with the calibrated camera (JPEG or PNG; the displayed image, EXIF
    /// orientation applied). A photo resized from the calibrated size (same aspect) is fine.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// The camera file: docam JSON, OpenCV FileStorage YAML or ROS camera_info YAML.
    #[arg(long)]
    camera: PathBuf,
    /// The output file (one input only; its extension, .png or .jpg, sets the format).
    #[arg(short, long, conflicts_with = "out_dir")]
    output: Option<PathBuf>,
    /// The directory to write INPUT-undistorted.EXT into (created if missing; default: the
    /// current directory). EXT is the input's format unless --format says otherwise.
    #[arg(long)]
    out_dir: Option<PathBuf>,
    /// Output format (default: from -o's extension, else the input's).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// The undistorted camera: omit to keep K (straight lines straight, same scale); 0 to crop to
    /// the pixels every part of which the photo sees (no border); 1 to keep every pixel of the
    /// photo (black border); in between, a blend (OpenCV's getOptimalNewCameraMatrix alpha).
    #[arg(long)]
    alpha: Option<f64>,
    /// Write the camera of the undistorted images (K', no distortion, output size) to this file
    /// (.json, or .yml/.yaml for OpenCV YAML; K' of the first input).
    #[arg(long)]
    write_camera: Option<PathBuf>,
    /// How the photo is resampled.
    #[arg(long, value_enum, default_value_t = InterpolationArg::Bilinear)]
    interpolation: InterpolationArg,
    /// JPEG quality, 1-100.
    #[arg(long, default_value_t = 95, value_parser = clap::value_parser!(u8).range(1..=100))]
    quality: u8,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0, value_parser = crate::threads::parse)]
    threads: usize,
}

/// An output format.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Png,
    Jpg,
}

impl Format {
    fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Jpg => "jpg",
        }
    }

    fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "png" => Some(Format::Png),
            "jpg" | "jpeg" => Some(Format::Jpg),
            _ => None,
        }
    }
}

/// Runs `docam undistort`.
pub fn run(args: &Args) -> Result<(), Failure> {
    let usage = Failure::Usage;
    if args.output.is_some() && args.inputs.len() > 1 {
        return Err(usage(
            "-o names the output of one input; use --out-dir for several".into(),
        ));
    }
    if let Some(out) = &args.output
        && args.format.is_none()
        && Format::from_path(out).is_none()
    {
        return Err(usage(format!(
            "-o {}: the name must end in .png, .jpg or .jpeg (or give --format)",
            out.display()
        )));
    }
    let new_camera = match args.alpha {
        None => NewCamera::Same,
        Some(a) if (0.0..=1.0).contains(&a) => NewCamera::Alpha(a),
        Some(a) => return Err(usage(format!("--alpha must be between 0 and 1, got {a}"))),
    };
    let write_camera_format = match &args.write_camera {
        Some(path) => Some(CameraFileFormat::from_path(path).ok_or_else(|| {
            usage(format!(
                "--write-camera {}: the name must end in .json, .yml or .yaml",
                path.display()
            ))
        })?),
        None => None,
    };
    let camera = CameraModel::read(&args.camera).map_err(|e| usage(format!("--camera: {e}")))?;
    if let Some(dir) = &args.out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| usage(format!("--out-dir {}: {e}", dir.display())))?;
    }
    let interpolation = Interpolation::from(args.interpolation);
    let options = UndistortOptions {
        camera: new_camera,
        size: None,
        warp: WarpOptions {
            interpolation,
            threads: args.threads,
            ..WarpOptions::default()
        },
    };

    let mut failures = 0;
    let mut first_camera = None;
    for input in &args.inputs {
        match undistort_one(input, args, &camera, &options) {
            Ok(undistorted) => {
                first_camera.get_or_insert(undistorted);
            }
            Err(e) => {
                eprintln!("error: {}: {e}", input.display());
                failures += 1;
            }
        }
    }
    if let (Some(path), Some(format), Some(undistorted)) =
        (&args.write_camera, write_camera_format, first_camera)
    {
        io::write_camera_file(path, &undistorted, format)
            .map_err(|e| Failure::Compute(format!("{}: {e}", path.display())))?;
        println!(
            "wrote {} (the camera of the undistorted images)",
            path.display()
        );
    }
    match failures {
        0 => Ok(()),
        n => Err(Failure::Compute(format!(
            "{n} of {} inputs failed",
            args.inputs.len()
        ))),
    }
}

/// Undistorts one photo and writes it; returns the camera of the undistorted image.
fn undistort_one(
    input: &Path,
    args: &Args,
    camera: &CameraModel,
    options: &UndistortOptions,
) -> Result<LensCamera, String> {
    let decoded = io::read_image(input, &ReadOptions::default()).map_err(|e| e.to_string())?;
    let photo: &Image = &decoded.image;
    let lens = camera.for_image(photo.width(), photo.height())?;
    let format = args.format.unwrap_or(match (&args.output, decoded.format) {
        (Some(out), _) => Format::from_path(out).unwrap_or(Format::Png),
        (None, ImageFormat::Jpeg) => Format::Jpg,
        (None, ImageFormat::Png) => Format::Png,
    });
    let target = match &args.output {
        Some(out) => out.clone(),
        None => {
            let stem = input
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("image");
            let name = format!("{stem}-undistorted.{}", format.extension());
            args.out_dir
                .as_deref()
                .map_or_else(|| PathBuf::from(&name), |dir| dir.join(&name))
        }
    };
    if same_file(input, &target) {
        return Err(format!(
            "the output {} is the input: not overwritten",
            target.display()
        ));
    }
    let flat = warp::undistort(photo, &lens, options).map_err(|e| e.to_string())?;
    match format {
        Format::Jpg => {
            let jpeg = JpegOptions {
                quality: args.quality,
                ..JpegOptions::default()
            };
            io::write_jpeg(&target, &flat, &jpeg)
        }
        Format::Png => io::write_png(&target, &flat, &PngOptions::default()),
    }
    .map_err(|e| e.to_string())?;
    println!(
        "wrote {} ({}×{} px)",
        target.display(),
        flat.width(),
        flat.height()
    );
    let k = warp::undistorted_intrinsics(&lens, &options.camera, flat.width(), flat.height())
        .map_err(|e| e.to_string())?;
    Ok(LensCamera {
        intrinsics: k,
        distortion: Distortion::default(),
        width: flat.width(),
        height: flat.height(),
    })
}

/// Whether two paths name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}
