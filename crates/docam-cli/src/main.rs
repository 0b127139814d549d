//! `docam`: the command-line front end of the docam library.
//!
//! Exit codes: 0 success; 1 the input was read but the computation failed (e.g. a degenerate
//! point configuration); 2 bad arguments.

mod calibrate;
mod camera;
mod homography;
mod interpolation;
mod points;
mod progress;
mod scan;
mod threads;
mod undistort;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// docam: camera document scanning and camera calibration on operator-based homogeneous coordinates.
#[derive(Parser)]
#[command(name = "docam", version, about, long_about = None)]
#[command(
    after_help = "Exit codes: 0 success, 1 computation failed (e.g. degenerate points), 2 bad arguments."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Scan photos of pages into flat pages at their true aspect ratio (PNG, JPEG or PDF).
    Scan(scan::Args),
    /// Calibrate a camera (intrinsics, lens distortion) from photos of a chessboard, Zhang's data
    /// (--zhang) or a corner file (--points).
    Calibrate(calibrate::Args),
    /// Estimate the homography G that maps --src points to --dst points (dst = P_G(src)).
    Homography(homography::Args),
    /// Remove the lens distortion from photos taken with a calibrated camera (--camera FILE).
    Undistort(undistort::Args),
}

/// A failure of a subcommand: a one-line message and the exit code it maps to.
pub enum Failure {
    /// Bad arguments (exit code 2).
    Usage(String),
    /// The computation failed on valid arguments (exit code 1).
    Compute(String),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) if !err.use_stderr() => {
            // --help and --version
            let _ = err.print();
            return ExitCode::SUCCESS;
        }
        Err(err) => {
            eprintln!("{}", one_line(&err.to_string()));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Scan(args) => scan::run(&args),
        Command::Homography(args) => homography::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Undistort(args) => undistort::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Compute(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}

/// clap's message on one line: its sentences without the usage block and the tips.
fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:"))
        .filter(|l| {
            !l.is_empty() && !l.starts_with("tip:") && !l.starts_with("For more information")
        })
        .collect::<Vec<_>>()
        .join(" ")
}
