//! `docam-bench-ocr`: the docam half of `bench/run ocr`.
//!
//! ```text
//! docam-bench-ocr scenes --out DIR [--count N] [--seed S]   photos with shading and a shadow,
//!                                                            their ground truth, clean pages, text
//! docam-bench-ocr time [--rounds N]                          enhance on an A4 page at 300 dpi
//! docam-bench-ocr cer TRUTH.txt OCR.txt                      Levenshtein distance of the texts
//! ```
//!
//! Scenes: documents (A4, Letter, Legal, A5) in 4000 × 3000 photos, the page filling 55–85 % of
//! the frame, tilted up to 30°, so the body text's glyphs are 20–35 px tall in the photo and at
//! 300 dpi. The light has the generator's gradient raised to 0.2–0.4 and vignetting 0.15, and a
//! shadow: for even seed offsets the generator's shadow category (a hand's, an arm's or a
//! phone's), for odd ones a clean scene with a soft half-plane shadow (at a seed-drawn angle and
//! offset, taking 40–60 % of the light over an 80–200 px penumbra) laid over the rendered photo in
//! linear light before the JPEG or PNG encoding. Files: DIR/CATEGORY-SEED.{jpg,png} and .json (as
//! docam-scenes writes them), DIR/CATEGORY-SEED.flat.png (the page as printed, white-balanced, at
//! its paper size and 300 dpi, upright) and DIR/CATEGORY-SEED.txt (the printed text, one line per
//! text row, left to right).
#![deny(missing_docs)]

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use docam::enhance::{EnhanceOptions, Mode, enhance};
use docam::image::Image;
use docam::io::{PngCompression, PngOptions, write_png};
use docam_scenes::{
    Category, FlatOptions, GenerateOptions, Page, PageKind, SceneSpec, render_flat, write_scene,
};

/// Command line of `docam-bench-ocr`.
#[derive(Parser)]
#[command(about = "The docam half of bench/run ocr")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write the scenes (see the crate docs).
    Scenes {
        /// The folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// How many scenes.
        #[arg(long, default_value_t = 8)]
        count: u64,
        /// The seed of the first scene.
        #[arg(long, default_value_t = 4000)]
        seed: u64,
    },
    /// Time docam::enhance per mode on a shaded A4 page at 300 dpi (2480 × 3508), one thread and
    /// all threads: wall time and CPU time (the latter not counting waits for a shared CPU);
    /// prints one JSON object.
    Time {
        /// Timing rounds per case (the median is printed).
        #[arg(long, default_value_t = 7)]
        rounds: usize,
    },
    /// The Levenshtein distance between two texts (whitespace runs made one space, ends trimmed),
    /// as JSON {"distance", "length"} with the first text's length in characters.
    Cer {
        /// The reference text.
        truth: PathBuf,
        /// The recognised text.
        ocr: PathBuf,
    },
}

/// 300 dpi in pixels per millimetre.
const PX_PER_MM: f64 = 300.0 / 25.4;

fn srgb_to_linear(v: f64) -> f64 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(v: f64) -> f64 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// The image with each pixel's light multiplied by `light(x, y)`, in linear light.
fn relight(image: &mut Image, light: impl Fn(f64, f64) -> f64) {
    let decode: Vec<f64> = (0..=255)
        .map(|c| srgb_to_linear(f64::from(c) / 255.0))
        .collect();
    let (w, c) = (image.width() as usize, image.channels());
    for (y, row) in image.data_mut().chunks_exact_mut(w * c).enumerate() {
        for (x, px) in row.chunks_exact_mut(c).enumerate() {
            let l = light(x as f64, y as f64);
            for v in px.iter_mut().take(3) {
                let lin = (decode[usize::from(*v)] * l).clamp(0.0, 1.0);
                *v = (255.0 * linear_to_srgb(lin) + 0.5) as u8;
            }
        }
    }
}

/// A soft half-plane shadow: the light falls to 1 − depth beyond the line at distance `offset`
/// (pixels) from (cx, cy) with normal angle `angle`, over a smoothstep penumbra `soft` px wide.
fn shadow(
    cx: f64,
    cy: f64,
    angle: f64,
    offset: f64,
    depth: f64,
    soft: f64,
) -> impl Fn(f64, f64) -> f64 {
    let (nx, ny) = (angle.cos(), angle.sin());
    move |x, y| {
        let d = ((x - cx) * nx + (y - cy) * ny - offset) / soft;
        let t = (d + 0.5).clamp(0.0, 1.0);
        1.0 - depth * t * t * (3.0 - 2.0 * t)
    }
}

/// A number in [0, 1) from the seed and a salt (SplitMix64), for the bench's own draws.
fn unit(seed: u64, salt: u64) -> f64 {
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(salt.wrapping_mul(0xBF58_476D_1CE4_E5B9));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// The printed text, one line per row of text lines (lines whose tops are within 0.01 mm),
/// each row's lines left to right joined by a space.
fn page_text(page: &Page) -> String {
    let mut lines: Vec<(f64, f64, &str)> = page
        .text_lines()
        .map(|t| (t.y_mm, t.x_mm, t.text.as_str()))
        .collect();
    lines.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut out = String::new();
    let mut last_y = f64::NEG_INFINITY;
    for (y, _, text) in lines {
        if !out.is_empty() {
            out.push(if (y - last_y).abs() < 0.01 { ' ' } else { '\n' });
        }
        out.push_str(text);
        last_y = y;
    }
    out.push('\n');
    out
}

fn scenes(out: &Path, count: u64, first_seed: u64) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let options = GenerateOptions {
        size: Some((4000, 3000)),
        fill: (0.55, 0.85),
        max_tilt_deg: 30.0,
        ..GenerateOptions::default()
    };
    for seed in first_seed..first_seed + count {
        // Even offsets: the generator's shadow category (a hand's, an arm's or a phone's shadow),
        // on a document; odd: a clean scene with the bench's half-plane shadow.
        let generator_shadow = (seed - first_seed).is_multiple_of(2);
        let (category, page) = if generator_shadow {
            let kinds = [PageKind::A4, PageKind::Letter, PageKind::A4, PageKind::A5];
            (Category::Shadow, Some(kinds[(seed % 4) as usize]))
        } else {
            (Category::Clean, None)
        };
        let options = GenerateOptions {
            page,
            ..options.clone()
        };
        let mut spec = SceneSpec::generate(category, seed, &options)
            .map_err(|e| format!("seed {seed}: {e}"))?;
        let gradient = 0.2 + 0.2 * unit(seed, 1);
        spec.photometric.gradient = gradient;
        spec.photometric.exposure = 0.92 / (1.0 + gradient);
        spec.photometric.vignette = 0.15;
        let mut photo = spec.render().map_err(|e| e.to_string())?;
        let (w, h) = (f64::from(photo.width()), f64::from(photo.height()));
        let angle = std::f64::consts::TAU * unit(seed, 2);
        let offset = (unit(seed, 3) - 0.5) * 0.5 * w.min(h);
        let depth = 0.4 + 0.2 * unit(seed, 4);
        let soft = 80.0 + 120.0 * unit(seed, 5);
        if !generator_shadow {
            relight(
                &mut photo,
                shadow(w / 2.0, h / 2.0, angle, offset, depth, soft),
            );
        }
        let stem = format!("{}-{seed:06}", category.name());
        write_scene(&spec, &photo, out, &stem, PngCompression::Fast).map_err(|e| e.to_string())?;

        let (wmm, hmm) = spec.page.kind.size_mm();
        let (fw, fh) = (
            (wmm * PX_PER_MM).round() as u32,
            (hmm * PX_PER_MM).round() as u32,
        );
        let flat =
            render_flat(&spec.page, fw, fh, &FlatOptions::default()).map_err(|e| e.to_string())?;
        write_png(
            out.join(format!("{stem}.flat.png")),
            &flat,
            &PngOptions::default(),
        )
        .map_err(|e| e.to_string())?;
        std::fs::write(out.join(format!("{stem}.txt")), page_text(&spec.page))
            .map_err(|e| e.to_string())?;
        let light = if generator_shadow {
            "the generator's shadow".to_owned()
        } else {
            format!("half-plane shadow depth {depth:.2} soft {soft:.0} px")
        };
        println!(
            "{stem}: {} {wmm}x{hmm} mm, gradient {gradient:.2}, {light}",
            spec.page.kind.name()
        );
    }
    Ok(())
}

/// The CPU time the process has used (ns): the sum over its threads of
/// /proc/self/task/*/schedstat's first field (time on a CPU), so that waiting for a busy CPU is
/// not counted; `None` where /proc does not have it.
fn cpu_ns() -> Option<u64> {
    let mut total = 0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time(rounds: usize) -> Result<(), String> {
    let options = GenerateOptions {
        page: Some(PageKind::A4),
        ..GenerateOptions::default()
    };
    let spec = SceneSpec::generate(Category::Clean, 1, &options).map_err(|e| e.to_string())?;
    let mut page =
        render_flat(&spec.page, 2480, 3508, &FlatOptions::default()).map_err(|e| e.to_string())?;
    relight(&mut page, shadow(1240.0, 1754.0, 0.7, 200.0, 0.5, 150.0));
    let mut cases = Vec::new();
    for mode in [Mode::Color, Mode::Gray, Mode::Bw] {
        for threads in [1usize, 0] {
            // One pool for all rounds, so its threads' CPU time is still there to read.
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| e.to_string())?;
            let opts = EnhanceOptions {
                mode,
                ..EnhanceOptions::default()
            };
            let (mut wall, mut cpu) = (Vec::with_capacity(rounds), Vec::with_capacity(rounds));
            for _ in 0..rounds.max(1) {
                let (start, cpu_start) = (Instant::now(), cpu_ns());
                let out = pool
                    .install(|| enhance(&page, &opts))
                    .map_err(|e| e.to_string())?;
                wall.push(start.elapsed().as_secs_f64() * 1e3);
                if let (Some(a), Some(b)) = (cpu_start, cpu_ns()) {
                    cpu.push(b.saturating_sub(a) as f64 / 1e6);
                }
                std::hint::black_box(out);
            }
            let cpu_ms = if cpu.is_empty() {
                "null".to_owned()
            } else {
                format!("{:.2}", median(cpu))
            };
            cases.push(format!(
                "{{\"mode\": \"{}\", \"threads\": {threads}, \"wall_median_ms\": {:.2}, \"wall_min_ms\": {:.2}, \"cpu_median_ms\": {cpu_ms}}}",
                mode.name(),
                median(wall.clone()),
                wall.iter().copied().fold(f64::INFINITY, f64::min)
            ));
        }
    }
    println!(
        "{{\"width\": 2480, \"height\": 3508, \"rounds\": {rounds}, \"cases\": [{}]}}",
        cases.join(", ")
    );
    Ok(())
}

fn normalized(text: &str) -> Vec<char> {
    text.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .chars()
        .collect()
}

/// The Levenshtein distance (insertions, deletions, substitutions of one character, each 1).
fn levenshtein(a: &[char], b: &[char]) -> usize {
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

fn cer(truth: &Path, ocr: &Path) -> Result<(), String> {
    let read = |p: &Path| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    let (t, o) = (normalized(&read(truth)?), normalized(&read(ocr)?));
    println!(
        "{{\"distance\": {}, \"length\": {}}}",
        levenshtein(&t, &o),
        t.len()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Scenes { out, count, seed } => scenes(out, *count, *seed),
        Command::Time { rounds } => time(*rounds),
        Command::Cer { truth, ocr } => cer(truth, ocr),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("docam-bench-ocr: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levenshtein_counts_single_character_edits() {
        let c = |s: &str| s.chars().collect::<Vec<_>>();
        assert_eq!(levenshtein(&c("kitten"), &c("sitting")), 3);
        assert_eq!(levenshtein(&c(""), &c("abc")), 3);
        assert_eq!(levenshtein(&c("same"), &c("same")), 0);
        assert_eq!(normalized("  a \n\n b\tc "), c("a b c"));
    }
}
