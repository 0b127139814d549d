//! `docam-bench-scenes`: batches of generated scenes that share one camera, for the
//! `--same-camera` rows of `bench/run scan`. Each scene is drawn by `docam_scenes::SceneSpec::
//! generate` (PNG, no EXIF, the batch's fixed image size), then given the batch's camera K in
//! place of its own drawn one; the pose stays. A scene whose page would then leave the frame
//! (a corner closer than 2 % of the short side to the border) or shrink below the generator's
//! least share of the frame (15 %) is skipped and the next seed drawn,
//! so the ground truth (written by `write_scene`) is exact for the shared K.
#![deny(missing_docs)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use docam::io::PngCompression;
use docam_scenes::{Category, GenerateOptions, Pinhole, SceneSpec, write_scene};

/// Command line of `docam-bench-scenes`.
#[derive(Parser)]
#[command(about = "Batches of scenes sharing one camera (driven by bench/run scan)")]
struct Cli {
    /// The folder to write into; batch B goes to OUT/camB/.
    #[arg(long)]
    out: PathBuf,
    /// How many batches (cameras).
    #[arg(long, default_value_t = 3)]
    batches: u32,
    /// Pages per batch.
    #[arg(long, default_value_t = 10)]
    pages: u32,
    /// The first seed tried.
    #[arg(long, default_value_t = 10_000)]
    seed: u64,
}

/// The cameras of the batches, cycled: stored size and focal length as a multiple of the long side.
const CAMERAS: [((u32, u32), f64); 3] = [
    ((3264, 2448), 0.9),
    ((2592, 1944), 1.2),
    ((4000, 3000), 0.8),
];

fn run(cli: &Cli) -> Result<(), String> {
    let mut seed = cli.seed;
    for b in 0..cli.batches {
        let ((w, h), f_rel) = CAMERAS[b as usize % CAMERAS.len()];
        let f = f_rel * f64::from(w.max(h));
        let camera = Pinhole {
            fx: f,
            fy: f,
            cx: (f64::from(w) - 1.0) / 2.0 + 0.004 * f64::from(w),
            cy: (f64::from(h) - 1.0) / 2.0 - 0.003 * f64::from(h),
            skew: 0.0,
        };
        let options = GenerateOptions {
            size: Some((w, h)),
            exif: false,
            jpeg: false,
            ..GenerateOptions::default()
        };
        let dir = cli.out.join(format!("cam{b}"));
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let mut written = 0;
        let mut tried = 0;
        while written < cli.pages {
            tried += 1;
            if tried > 100 * cli.pages {
                return Err(format!("batch {b}: too few scenes fit the shared camera"));
            }
            let category = Category::BASIC[(seed % Category::BASIC.len() as u64) as usize];
            let mut spec =
                SceneSpec::generate(category, seed, &options).map_err(|e| e.to_string())?;
            seed += 1;
            spec.camera = camera;
            let truth = spec.ground_truth().map_err(|e| e.to_string())?;
            let margin = 0.02 * f64::from(w.min(h));
            let inside = truth.corners.iter().all(|&[x, y]| {
                x >= margin
                    && y >= margin
                    && x <= f64::from(w) - 1.0 - margin
                    && y <= f64::from(h) - 1.0 - margin
            });
            if !inside || truth.page_fraction < 0.15 {
                continue;
            }
            let image = spec.render().map_err(|e| e.to_string())?;
            let stem = format!("{}-{:06}", category.name(), spec.seed);
            write_scene(&spec, &image, &dir, &stem, PngCompression::Fast)
                .map_err(|e| e.to_string())?;
            println!(
                "cam{b}/{stem}: {w}x{h} f {f:.0} px, tilt {:.1} deg",
                truth.pose.tilt_deg
            );
            written += 1;
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(&Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("docam-bench-scenes: {e}");
            ExitCode::FAILURE
        }
    }
}
