//! Runs the real `docam` binary as a user would.

use std::process::{Command, Output};

fn docam(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_docam"))
        .args(args)
        .output()
        .expect("the docam binary runs")
}

fn stderr_of(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The Fig. 12 points of the paper (Eq. 128, 129) as command-line arguments.
const FIG12_SRC: &str = "1,1.2941 -1,1.2941 -1,-1.2941 1,-1.2941";
const FIG12_DST: &str = "-0.2858,0.5661 0.3826,-0.0938 -0.2884,-0.5403 -0.8479,-0.1135";

fn json_matrix(out: &Output) -> [[f64; 3]; 3] {
    assert!(out.status.success(), "{}", stderr_of(out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    std::array::from_fn(|r| std::array::from_fn(|c| v["matrix"][r][c].as_f64().expect("a number")))
}

#[test]
fn help_lists_the_subcommands() {
    let out = docam(&["--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("homography"));
}

#[test]
fn homography_of_the_fig12_points_is_proportional_to_eq130() {
    for method in ["dlt", "normalized"] {
        let g = json_matrix(&docam(&[
            "homography",
            "--src",
            FIG12_SRC,
            "--dst",
            FIG12_DST,
            "--method",
            method,
            "--json",
        ]));
        assert_eq!(g[2][2], 1.0, "scaled so that g33 = 1");
        let paper = docam::article::FIG12_HOMOGRAPHY;
        let norm = |m: &[[f64; 3]; 3]| {
            m.iter().flatten().map(|v| v * v).sum::<f64>().sqrt() * m[2][2].signum()
        };
        let (ng, np) = (norm(&g), norm(&paper));
        for r in 0..3 {
            for c in 0..3 {
                let d = (g[r][c] / ng - paper[r][c] / np).abs();
                assert!(d < 2e-3, "{method}: entry ({r},{c}) differs by {d}");
            }
        }
    }
}

#[test]
fn sample_flag_uses_the_fig12_points() {
    let sample = json_matrix(&docam(&["homography", "--sample", "--json"]));
    let given = json_matrix(&docam(&[
        "homography",
        "--src",
        FIG12_SRC,
        "--dst",
        FIG12_DST,
        "--json",
    ]));
    assert_eq!(sample, given);
    let text = docam(&["homography", "--sample"]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("Eq. 130"));
}

#[test]
fn refinement_and_robust_methods_run_from_the_cli() {
    for extra in [
        &["--refine"][..],
        &["--refine", "--cost", "symmetric"],
        &["--method", "ransac"],
        &["--method", "lmeds"],
    ] {
        let mut args = vec![
            "homography",
            "--src",
            FIG12_SRC,
            "--dst",
            FIG12_DST,
            "--json",
        ];
        args.extend_from_slice(extra);
        let g = json_matrix(&docam(&args));
        assert!(g.iter().flatten().all(|v| v.is_finite()), "{extra:?}");
    }
}

fn assert_usage_error(args: &[&str], needle: &str) {
    let out = docam(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = stderr_of(&out);
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one line on stderr, got: {err}"
    );
    assert!(err.contains(needle), "{err:?} should mention {needle:?}");
}

#[test]
fn bad_arguments_give_one_line_and_exit_code_2() {
    assert_usage_error(&["homography", "--src", FIG12_SRC], "--dst");
    assert_usage_error(
        &["homography", "--src", "1,2 3", "--dst", FIG12_DST],
        "point 1 (numbered from 0) '3'",
    );
    assert_usage_error(
        &["homography", "--src", FIG12_SRC, "--dst", "0,0 1,1 2,0"],
        "4 points but --dst has 3",
    );
    assert_usage_error(&["homography", "--sample", "--method", "best"], "best");
    assert_usage_error(&["frobnicate"], "frobnicate");
}

#[test]
fn degenerate_points_fail_with_exit_code_1() {
    let out = docam(&["homography", "--src", "0,0 1,0 2,0 0,1", "--dst", FIG12_DST]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr_of(&out).to_lowercase().contains("collinear"),
        "{}",
        stderr_of(&out)
    );
    let out = docam(&["homography", "--src", "0,0 1,0", "--dst", "0,0 1,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr_of(&out).contains('4'), "{}", stderr_of(&out));
}
