//! `docam-bench-orient`: the accuracy and time of `docam::orient::detect_orientation` on
//! generated pages turned by each of the four quarter turns (`bench/run orient`).
//!
//! ```text
//! docam-bench-orient [--count N] [--seed S] [--source flat|photo] [--dpi D] [--size WxH] [--json FILE]
//! ```
//!
//! For each kind (documents: the `clean` category, A4 / Letter / Legal / A5; receipts; ID-1
//! cards) `--count` pages from seeds `--seed`…, each made upright and then turned by 0, 90, 180
//! and 270° clockwise; the detector must answer the turn back. The upright page is
//! - `flat`: `docam_scenes::render_flat` of the page at its size and `--dpi` (the page as printed,
//!   no light, blur or noise);
//! - `photo`: the scene photographed (`SceneSpec::render` at `--size`: light gradient, vignetting,
//!   blur, noise) and scanned by `docam::scan::scan` on the true corners with every default but
//!   `orient` (none: K from the page, paper snapped, 300 dpi, `--mode color`), turned upright by
//!   the truth.
//!
//! Prints a table per kind and true turn: right, wrong, unknown; the median detection time.
#![deny(missing_docs)]

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, ValueEnum};
use docam::image::Image;
use docam::orient::{OrientOptions, PageOrientation, Rotation, detect_orientation};
use docam::scan::{OrientPolicy, Photo, ScanOptions, scan};
use docam_scenes::{Category, FlatOptions, GenerateOptions, SceneSpec, render_flat};
use nalgebra::Vector2;
use serde::Serialize;

/// Command line of `docam-bench-orient`.
#[derive(Parser)]
#[command(about = "Accuracy and time of docam::orient on generated pages turned four ways")]
struct Cli {
    /// Pages per kind.
    #[arg(long, default_value_t = 100)]
    count: u64,
    /// The seed of the first page.
    #[arg(long, default_value_t = 7000)]
    seed: u64,
    /// Where the upright page comes from.
    #[arg(long, value_enum, default_value_t = Source::Flat)]
    source: Source,
    /// The resolution of flat pages (dots per inch).
    #[arg(long, default_value_t = 300.0)]
    dpi: f64,
    /// The photo size of `--source photo`, WIDTHxHEIGHT.
    #[arg(long, default_value = "3000x2250")]
    size: String,
    /// Write every case as JSON to this file.
    #[arg(long)]
    json: Option<PathBuf>,
}

/// Where the upright page comes from.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Source {
    /// The page as printed (render_flat).
    Flat,
    /// The photographed scene scanned on its true corners.
    Photo,
}

/// One detection.
#[derive(Serialize)]
struct Case {
    kind: &'static str,
    page: String,
    seed: u64,
    width: u32,
    height: u32,
    turn: u32,
    found: Option<u32>,
    confidence: f64,
    line_ratio: f64,
    upright_score: f64,
    stem_score: f64,
    text_lines: usize,
    ms: f64,
}

fn upright_page(category: Category, seed: u64, cli: &Cli) -> Result<(Image, String), String> {
    let (w, h) = parse_size(&cli.size)?;
    let options = GenerateOptions {
        size: Some((w, h)),
        ..GenerateOptions::default()
    };
    let spec = SceneSpec::generate(category, seed, &options).map_err(|e| e.to_string())?;
    let name = spec.page.kind.name().to_owned();
    match cli.source {
        Source::Flat => {
            let (wmm, hmm) = spec.page.kind.size_mm();
            let px = |mm: f64| (mm / 25.4 * cli.dpi).round().max(1.0) as u32;
            let flat = render_flat(
                &spec.page,
                px(wmm),
                px(hmm),
                &FlatOptions {
                    samples: 2,
                    ..FlatOptions::default()
                },
            )
            .map_err(|e| e.to_string())?;
            Ok((flat, name))
        }
        Source::Photo => {
            let photo = spec.render().map_err(|e| e.to_string())?;
            let truth = spec.ground_truth().map_err(|e| e.to_string())?;
            let corners = truth.corners.map(|[x, y]| Vector2::new(x, y));
            let as_it_lay = ScanOptions {
                orient: OrientPolicy::None,
                ..ScanOptions::default()
            };
            let scanned = scan(&Photo::from(photo.clone()), Some(corners), &as_it_lay)
                .map_err(|e| e.to_string())?;
            // The output's top-left corner is the printed corner nearest to its first corner; the
            // printed corners follow clockwise, so a turn by that many quarters makes it upright.
            let first = scanned.report.corners.report_order()[0];
            let k = (0..4)
                .min_by(|&a, &b| {
                    (corners[a] - first)
                        .norm()
                        .total_cmp(&(corners[b] - first).norm())
                })
                .unwrap_or(0);
            let turn = Rotation::from_degrees(90 * k as u32).unwrap_or_default();
            Ok((turn.apply(scanned.page).map_err(|e| e.to_string())?, name))
        }
    }
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once('x')
        .ok_or_else(|| format!("--size {text}: expected WIDTHxHEIGHT"))?;
    let parse = |s: &str| s.parse::<u32>().map_err(|e| format!("--size {text}: {e}"));
    Ok((parse(w)?, parse(h)?))
}

fn run(cli: &Cli) -> Result<(), String> {
    let kinds = [
        ("document", Category::Clean),
        ("receipt", Category::Receipt),
        ("card", Category::Card),
    ];
    let options = OrientOptions::default();
    let mut cases = Vec::new();
    for (kind, category) in kinds {
        for seed in cli.seed..cli.seed + cli.count {
            let (page, name) = upright_page(category, seed, cli)?;
            for turn in Rotation::ALL {
                let turned = turn.apply(page.clone()).map_err(|e| e.to_string())?;
                let start = Instant::now();
                let found: PageOrientation = detect_orientation(&turned, &options);
                let ms = start.elapsed().as_secs_f64() * 1e3;
                cases.push(Case {
                    kind,
                    page: name.clone(),
                    seed,
                    width: turned.width(),
                    height: turned.height(),
                    turn: turn.degrees(),
                    found: found.rotation.map(|r| r.inverse().degrees()),
                    confidence: found.confidence,
                    line_ratio: found.line_ratio,
                    upright_score: found.upright_score,
                    stem_score: found.stem_score,
                    text_lines: found.text_lines,
                    ms,
                });
            }
        }
        eprintln!("{kind}: {} pages done", cli.count);
    }
    print_table(&cases, cli);
    if let Some(path) = &cli.json {
        let json = serde_json::to_vec_pretty(&cases).map_err(|e| e.to_string())?;
        std::fs::write(path, json).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

fn print_table(cases: &[Case], cli: &Cli) {
    let source = match cli.source {
        Source::Flat => format!("flat pages at {} dpi", cli.dpi),
        Source::Photo => format!("{} photos scanned on their true corners", cli.size),
    };
    println!(
        "# docam::orient: {} pages per kind from seed {}, {source}, each turned 0/90/180/270°",
        cli.count, cli.seed
    );
    println!();
    println!("| kind | true turn | right | wrong | unknown | accuracy when answered |");
    println!("|---|---|---|---|---|---|");
    for kind in ["document", "receipt", "card"] {
        for turn in [0, 90, 180, 270] {
            let of: Vec<&Case> = cases
                .iter()
                .filter(|c| c.kind == kind && c.turn == turn)
                .collect();
            let right = of.iter().filter(|c| c.found == Some(turn)).count();
            let unknown = of.iter().filter(|c| c.found.is_none()).count();
            let wrong = of.len() - right - unknown;
            let answered = right + wrong;
            let acc = if answered > 0 {
                format!("{:.1} %", 100.0 * right as f64 / answered as f64)
            } else {
                "–".into()
            };
            println!("| {kind} | {turn}° | {right} | {wrong} | {unknown} | {acc} |");
        }
    }
    println!();
    for kind in ["document", "receipt", "card"] {
        let mut ms: Vec<f64> = cases
            .iter()
            .filter(|c| c.kind == kind)
            .map(|c| c.ms)
            .collect();
        ms.sort_by(f64::total_cmp);
        let (w, h) = cases
            .iter()
            .find(|c| c.kind == kind)
            .map_or((0, 0), |c| (c.width.min(c.height), c.width.max(c.height)));
        if let Some(median) = ms.get(ms.len() / 2) {
            println!("{kind}: median detection time {median:.2} ms (e.g. {w} × {h} px)");
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
