//! `docam-bench-warp`: the docam half of the warp benchmark (`bench/run warp`). It reads a raw
//! source image and a homography written by `bench/warp/warp.py`, warps with
//! `docam::warp::warp_into` into a preallocated output, times each warp with `Instant` (file I/O
//! excluded), writes the last output as raw bytes and prints the timings as JSON on stdout.
#![deny(missing_docs)]

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, ValueEnum};
use docam::image::{Image, PixelFormat};
use docam::warp::{Interpolation, WarpOptions, warp_into};
use nalgebra::Matrix3;

/// Command line of `docam-bench-warp`.
#[derive(Parser)]
#[command(
    version,
    about = "docam's half of the warp benchmark (driven by bench/run warp)"
)]
struct Cli {
    /// The source: width · height · channels bytes, rows top to bottom, channels interleaved.
    #[arg(long)]
    source: PathBuf,
    /// Source width (pixels).
    #[arg(long)]
    width: u32,
    /// Source height (pixels).
    #[arg(long)]
    height: u32,
    /// Channels per pixel: 1, 3 or 4.
    #[arg(long, default_value_t = 3)]
    channels: usize,
    /// The output → source homography, 9 comma-separated numbers row by row.
    #[arg(long, allow_hyphen_values = true)]
    matrix: String,
    /// Output width (pixels).
    #[arg(long)]
    out_width: u32,
    /// Output height (pixels).
    #[arg(long)]
    out_height: u32,
    /// Thread counts to time (docam's `WarpOptions::threads`: 0 = all cores); repeatable.
    #[arg(long, required = true)]
    threads: Vec<usize>,
    /// Interpolation.
    #[arg(long, value_enum, default_value_t = Interp::Bilinear)]
    interpolation: Interp,
    /// Turn the antialiasing prefilter off.
    #[arg(long)]
    no_antialias: bool,
    /// Use the portable kernels instead of AVX2 (`WarpOptions::simd = false`).
    #[arg(long)]
    no_simd: bool,
    /// Untimed warps per thread count before timing.
    #[arg(long, default_value_t = 1)]
    warmup: usize,
    /// Timed warps per thread count (interleaved over the thread counts).
    #[arg(long, default_value_t = 1)]
    repeats: usize,
    /// Where to write the output of the last warp (raw bytes like the source).
    #[arg(long)]
    output: Option<PathBuf>,
}

/// The interpolation, as named on the command line.
#[derive(Clone, Copy, ValueEnum)]
enum Interp {
    /// `Interpolation::Bilinear`.
    Bilinear,
    /// `Interpolation::Bicubic`.
    Bicubic,
}

fn run(cli: &Cli) -> Result<String, Box<dyn std::error::Error>> {
    let format = match cli.channels {
        1 => PixelFormat::Gray,
        3 => PixelFormat::Rgb,
        4 => PixelFormat::Rgba,
        c => return Err(format!("--channels must be 1, 3 or 4, got {c}").into()),
    };
    let bytes = std::fs::read(&cli.source)?;
    let src = Image::from_vec(cli.width, cli.height, format, bytes)?;
    let m: Vec<f64> = cli
        .matrix
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()?;
    if m.len() != 9 {
        return Err(format!("--matrix needs 9 numbers, got {}", m.len()).into());
    }
    let h = Matrix3::from_row_slice(&m);
    let mut dst = Image::new(cli.out_width, cli.out_height, format)?;
    let options = |threads| WarpOptions {
        interpolation: match cli.interpolation {
            Interp::Bilinear => Interpolation::Bilinear,
            Interp::Bicubic => Interpolation::Bicubic,
        },
        antialias: !cli.no_antialias,
        simd: !cli.no_simd,
        threads,
        ..WarpOptions::default()
    };
    for &t in &cli.threads {
        for _ in 0..cli.warmup {
            warp_into(&src, &h, &mut dst, &options(t))?;
        }
    }
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); cli.threads.len()];
    for _ in 0..cli.repeats {
        for (&t, times) in cli.threads.iter().zip(&mut times) {
            let start = Instant::now();
            warp_into(&src, &h, &mut dst, &options(t))?;
            times.push(start.elapsed().as_secs_f64());
        }
    }
    if let Some(path) = &cli.output {
        std::fs::write(path, dst.data())?;
    }
    let runs: Vec<serde_json::Value> = cli
        .threads
        .iter()
        .zip(times)
        .map(|(&t, times_s)| serde_json::json!({ "threads": t, "times_s": times_s }))
        .collect();
    Ok(serde_json::json!({ "runs": runs }).to_string())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(err) => {
            eprintln!("docam-bench-warp: {err}");
            ExitCode::FAILURE
        }
    }
}
