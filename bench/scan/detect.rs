//! `docam-bench-detect`: docam's page detector on a list of photos, for `bench/run scan`'s
//! detection table and its detection timing. Each photo is decoded once by `docam::io`
//! (EXIF orientation applied: the displayed image); then `docam::detect::detect_page` with the
//! default options runs once untimed and `--repeat` times timed, in wall time (`Instant`) and in
//! the thread's CPU time (decoding, file I/O and the warm-up excluded). The CPU time is what a
//! shared, loaded machine changes least. With `--ppm-dir` the decoded pixels are also written as binary
//! PPM (P6), so the OpenCV recipe can be timed on exactly the same pixels.
//!
//! On main the detector runs on one thread (no rayon in `docam::detect`); the driver sets
//! `RAYON_NUM_THREADS=1` all the same, so a later parallel detector is still timed on one core.
#![deny(missing_docs)]

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use docam::detect::{DetectError, DetectOptions, detect_page};
use docam::io::{ReadOptions, read_image};
use serde::Serialize;

/// Command line of `docam-bench-detect`.
#[derive(Parser)]
#[command(
    about = "docam's page detector on photos: corners, confidence, time (driven by bench/run scan)"
)]
struct Cli {
    /// A text file with one photo path per line.
    #[arg(long)]
    list: PathBuf,
    /// Where to write the results (JSON, one entry per photo in list order).
    #[arg(long)]
    output: PathBuf,
    /// Timed runs per photo after one untimed run.
    #[arg(long, default_value_t = 1)]
    repeat: u32,
    /// Write each decoded photo as DIR/STEM.ppm.
    #[arg(long)]
    ppm_dir: Option<PathBuf>,
}

/// One photo's result.
#[derive(Serialize)]
struct Entry {
    /// The photo's path as listed.
    path: String,
    /// Displayed width and height (pixels).
    width: u32,
    height: u32,
    /// TL, TR, BR, BL (pixels), when a page was found.
    corners: Option<[[f64; 2]; 4]>,
    /// The detection's confidence, or the best rejected candidate's when none was found.
    confidence: Option<f64>,
    /// The detector's error, when it found no page.
    error: Option<String>,
    /// Wall time of each timed run (milliseconds).
    times_ms: Vec<f64>,
    /// The thread's CPU time of each timed run (milliseconds).
    cpu_ms: Vec<f64>,
}

/// The calling thread's CPU time (milliseconds; `CLOCK_THREAD_CPUTIME_ID`).
fn thread_cpu_ms() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid, writable timespec; the clock id is a constant Linux defines.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    if status != 0 {
        return f64::NAN;
    }
    t.tv_sec as f64 * 1e3 + t.tv_nsec as f64 / 1e6
}

/// Binary PPM (P6) of an 8-bit RGB image.
fn write_ppm(path: &std::path::Path, image: &docam::image::Image) -> Result<(), String> {
    let (w, h) = (image.width() as usize, image.height() as usize);
    let mut out = Vec::with_capacity(w * h * 3 + 32);
    write!(out, "P6\n{w} {h}\n255\n").map_err(|e| e.to_string())?;
    for y in 0..h {
        let row = image
            .data()
            .get(y * image.stride()..y * image.stride() + w * 3)
            .ok_or("image rows shorter than their stride")?;
        out.extend_from_slice(row);
    }
    std::fs::write(path, out).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn run(cli: &Cli) -> Result<(), String> {
    let list = std::fs::read_to_string(&cli.list)
        .map_err(|e| format!("cannot read {}: {e}", cli.list.display()))?;
    let options = DetectOptions::default();
    let mut entries = Vec::new();
    for path in list.lines().map(str::trim).filter(|l| !l.is_empty()) {
        let decoded =
            read_image(path, &ReadOptions::default()).map_err(|e| format!("{path}: {e}"))?;
        let image = decoded.image;
        if image.channels() != 3 {
            return Err(format!("{path}: expected an RGB photo"));
        }
        if let Some(dir) = &cli.ppm_dir {
            let stem = std::path::Path::new(path)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            write_ppm(&dir.join(format!("{stem}.ppm")), &image)?;
        }
        let first = detect_page(&image, &options);
        let (mut times_ms, mut cpu_ms) = (Vec::new(), Vec::new());
        for _ in 0..cli.repeat {
            let (start, cpu_start) = (Instant::now(), thread_cpu_ms());
            let again = detect_page(&image, &options);
            times_ms.push(start.elapsed().as_secs_f64() * 1e3);
            cpu_ms.push(thread_cpu_ms() - cpu_start);
            if again != first {
                return Err(format!(
                    "{path}: detect_page gave a different answer on a rerun"
                ));
            }
        }
        let (corners, confidence, error) = match first {
            Ok(d) => (
                Some(d.corners.map(|c| [c.x, c.y])),
                Some(d.confidence),
                None,
            ),
            Err(e) => {
                let best = match e {
                    DetectError::NoPageFound { best_confidence } => best_confidence,
                    _ => None,
                };
                (None, best, Some(e.to_string()))
            }
        };
        entries.push(Entry {
            path: path.to_string(),
            width: image.width(),
            height: image.height(),
            corners,
            confidence,
            error,
            times_ms,
            cpu_ms,
        });
    }
    let json = serde_json::to_string_pretty(&entries).map_err(|e| e.to_string())?;
    std::fs::write(&cli.output, json)
        .map_err(|e| format!("cannot write {}: {e}", cli.output.display()))
}

fn main() -> ExitCode {
    match run(&Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("docam-bench-detect: {e}");
            ExitCode::FAILURE
        }
    }
}
