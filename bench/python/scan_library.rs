//! `docam-bench-scan`: the library's half of the Python binding's benchmark (`bench/run python`).
//! It scans one photo `--rounds` times in this process, as `docam.scan(path)` does (decode, then
//! `docam::scan::scan` with the default options and `--threads`), and prints each round's time
//! in milliseconds as JSON on stdout.
#![deny(missing_docs)]

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use docam::scan::{Photo, ScanOptions, ms_since, scan};

/// Command line of `docam-bench-scan`.
#[derive(Parser)]
#[command(
    version,
    about = "the library's half of the Python binding's benchmark (driven by bench/run python)"
)]
struct Cli {
    /// The photo (JPEG or PNG).
    photo: PathBuf,
    /// Timed scans.
    #[arg(long, default_value_t = 3)]
    rounds: usize,
    /// Worker threads of the scan (0 = all cores).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let options = ScanOptions {
        threads: cli.threads,
        ..ScanOptions::default()
    };
    let mut times = Vec::with_capacity(cli.rounds);
    for _ in 0..cli.rounds {
        let start = Instant::now();
        let scanned = Photo::open(&cli.photo)
            .map_err(|e| e.to_string())
            .and_then(|photo| scan(&photo, None, &options).map_err(|e| e.to_string()));
        if let Err(e) = scanned {
            eprintln!("error: {}: {e}", cli.photo.display());
            return ExitCode::FAILURE;
        }
        times.push(ms_since(start));
    }
    println!("{}", serde_json::json!({ "ms": times }));
    ExitCode::SUCCESS
}
