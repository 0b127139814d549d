//! `docam-scenes`: writes synthetic photos of pages (JPEG with EXIF, or PNG) with their ground
//! truth (JSON).
//!
//! ```text
//! docam-scenes batch --out DIR [--count N] [--seed S] [--category NAME[,NAME…]|basic|hard|mixed]
//!                    [--size WxH] [--max-tilt DEG]
//! docam-scenes sample [--out examples]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use docam::io::PngCompression;
use docam_scenes::exif::focal_35mm;
use docam_scenes::{Category, Exif, GenerateOptions, PageKind, SceneSpec, WriteError, write_scene};

/// The seed of the sample photo that `docam scan` scans when given no input.
const SAMPLE_SEED: u64 = 20_260_328;

#[derive(Parser)]
#[command(
    name = "docam-scenes",
    about = "Write synthetic photos of pages with exact ground truth"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write COUNT scenes, seeds SEED, SEED+1, …, as DIR/CATEGORY-SEED.jpg (or .png) and .json.
    Batch {
        /// The folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// How many scenes.
        #[arg(long, default_value_t = 10)]
        count: u64,
        /// The seed of the first scene.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// A category name (clean, receipt, card, light_desk, wood, cloth, clutter, shadow,
        /// gradient, glare, blur, jpeg, occluded, out_of_frame, small, large, combined), a
        /// comma-separated list of them, basic (clean, receipt, card), hard (the others) or
        /// mixed (all); scenes cycle through the list.
        #[arg(long, default_value = "clean")]
        category: String,
        /// A fixed stored image size WxH (pixels); default: drawn per scene up to 4000x3000.
        #[arg(long)]
        size: Option<String>,
        /// The largest tilt (degrees).
        #[arg(long, default_value_t = 60.0)]
        max_tilt: f64,
    },
    /// Write the README's sample photo: a 1600x1200 clean scene of an A4 page,
    /// OUT/sample-page.jpg (with its 35 mm-equivalent focal length in EXIF) and
    /// OUT/sample-page.json, the same bytes every time.
    Sample {
        /// The folder to write into.
        #[arg(long, default_value = "examples")]
        out: PathBuf,
    },
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("size {s:?} is not WxH"))?;
    let w = w
        .trim()
        .parse()
        .map_err(|_| format!("bad width in {s:?}"))?;
    let h = h
        .trim()
        .parse()
        .map_err(|_| format!("bad height in {s:?}"))?;
    Ok((w, h))
}

/// The options of the sample photo: an A4 page, 1600x1200, a moderate view, mild blur and noise.
fn sample_options() -> GenerateOptions {
    GenerateOptions {
        size: Some((1600, 1200)),
        page: Some(PageKind::A4),
        max_tilt_deg: 35.0,
        fill: (0.35, 0.6),
        corner_margin: 0.05,
        exif: false,
        noise: true,
        blur: true,
        jpeg: false,
    }
}

/// The sample scene: drawn with [`sample_options`], then saved as JPEG at quality 90 with the
/// EXIF a phone writes (FocalLengthIn35mmFilm, no orientation turn).
fn sample_spec() -> Result<SceneSpec, String> {
    let mut spec = SceneSpec::generate(Category::Clean, SAMPLE_SEED, &sample_options())
        .map_err(|e| e.to_string())?;
    spec.photometric.jpeg_quality = Some(90);
    let f35 = focal_35mm(spec.camera.fx, spec.width, spec.height).round();
    spec.exif = Exif {
        orientation: None,
        focal_length_35mm: Some(f35 as u16),
        sensor: None,
    };
    Ok(spec)
}

fn run(cli: Cli) -> Result<(), String> {
    let err = |e: WriteError| e.to_string();
    match cli.command {
        Command::Batch {
            out,
            count,
            seed,
            category,
            size,
            max_tilt,
        } => {
            let categories: Vec<Category> = match category.as_str() {
                "mixed" => Category::ALL.to_vec(),
                "basic" => Category::BASIC.to_vec(),
                "hard" => Category::HARD.to_vec(),
                _ => category
                    .split(',')
                    .map(|name| {
                        Category::from_name(name.trim()).ok_or_else(|| {
                            format!(
                                "unknown category {name:?} (expected {}, basic, hard or mixed)",
                                Category::ALL.map(Category::name).join(", ")
                            )
                        })
                    })
                    .collect::<Result<_, _>>()?,
            };
            let options = GenerateOptions {
                size: size.as_deref().map(parse_size).transpose()?,
                max_tilt_deg: max_tilt,
                ..GenerateOptions::default()
            };
            std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {out:?}: {e}"))?;
            for i in 0..count {
                let s = seed.wrapping_add(i);
                let Some(&c) = categories.get((i % categories.len() as u64) as usize) else {
                    continue;
                };
                let spec = SceneSpec::generate(c, s, &options).map_err(|e| e.to_string())?;
                let stem = format!("{}-{s:06}", c.name());
                let start = Instant::now();
                let image = spec.render().map_err(|e| e.to_string())?;
                let rendered = start.elapsed().as_secs_f64();
                let (truth, bytes) =
                    write_scene(&spec, &image, &out, &stem, PngCompression::Fast).map_err(err)?;
                println!(
                    "{stem}: {}x{} {} tilt {:.1} deg, page {:.0}%, {} KB, render {:.2} s, total {:.2} s",
                    truth.image.width,
                    truth.image.height,
                    truth.page.kind,
                    truth.pose.tilt_deg,
                    100.0 * truth.page_fraction,
                    bytes / 1024,
                    rendered,
                    start.elapsed().as_secs_f64()
                );
            }
        }
        Command::Sample { out } => {
            std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {out:?}: {e}"))?;
            let spec = sample_spec()?;
            let image = spec.render().map_err(|e| e.to_string())?;
            let (truth, bytes) =
                write_scene(&spec, &image, &out, "sample-page", PngCompression::High)
                    .map_err(err)?;
            let name = truth.file.as_ref().map_or("", |f| f.name.as_str());
            println!(
                "{}: {}x{} A4, tilt {:.1} deg, page {:.0}%, {} KB",
                out.join(name).display(),
                truth.image.width,
                truth.image.height,
                truth.pose.tilt_deg,
                100.0 * truth.page_fraction,
                bytes / 1024
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("docam-scenes: {e}");
            ExitCode::FAILURE
        }
    }
}
