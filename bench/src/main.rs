//! `docam-bench`: the docam half of the benchmarks in `bench/`. A Python script generates the
//! inputs, runs OpenCV on them, starts this binary on the same inputs, and scores both tools'
//! outputs with the same code. Timing loops run here, in Rust, and exclude file I/O.
#![deny(missing_docs)]

mod homography;
mod points;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Command line of `docam-bench`.
#[derive(Parser)]
#[command(
    version,
    about = "docam's half of the docam-vs-OpenCV benchmarks (driven by bench/run)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// One benchmark per subcommand.
#[derive(Subcommand)]
enum Command {
    /// Estimate homographies for every task of a job file (written by bench/homography.py) and
    /// write the estimated G's, inlier masks and batch timings as JSON.
    Homography {
        /// The job: JSON with `repeats` and `tasks` (see bench/README.md).
        #[arg(long)]
        job: PathBuf,
        /// Where to write the results JSON.
        #[arg(long)]
        output: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Homography { job, output } => homography::run(&job, &output),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("docam-bench: {err}");
            ExitCode::FAILURE
        }
    }
}
