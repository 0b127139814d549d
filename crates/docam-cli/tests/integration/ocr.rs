//! `docam scan --ocr`: a searchable PDF, or the text beside the page, and a clear refusal when
//! Tesseract or its language is missing. The runs that need Tesseract and Poppler say so and
//! pass without them, unless `CI` is set (`.ci/run` installs them).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

use crate::common;
use crate::common::stderr_of;

fn workdir(name: &str) -> PathBuf {
    common::workdir("ocr", name)
}

/// Runs `docam ARGS...` in `dir` with DOCAM_TESSERACT set to `tesseract`, if given.
fn docam(dir: &Path, tesseract: Option<&str>, args: &[&str]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_docam"));
    cmd.current_dir(dir).args(args);
    if let Some(t) = tesseract {
        cmd.env("DOCAM_TESSERACT", t);
    }
    cmd.output().expect("the docam binary runs")
}

fn tools_present(tools: &[&str]) -> bool {
    let missing: Vec<&str> = tools
        .iter()
        .copied()
        .filter(|t| Command::new(t).arg("-v").output().is_err())
        .collect();
    if missing.is_empty() {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{missing:?} not installed"
    );
    eprintln!("skipped: {missing:?} not installed");
    false
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn without_tesseract_ocr_is_refused_with_exit_2_naming_the_package_and_nothing_written() {
    let dir = workdir("missing");
    for args in [
        &["scan", "--ocr", "-o", "page.pdf", "--report", "r.json"][..],
        &["scan", "--ocr=deu", "-o", "out", "--format", "png"][..],
    ] {
        let out = docam(&dir, Some("/nonexistent/tesseract"), args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = stderr_of(&out);
        assert!(
            err.contains("tesseract-ocr") && err.contains("/nonexistent/tesseract"),
            "{err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    }
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

#[test]
fn a_missing_language_is_refused_naming_its_package() {
    if !tools_present(&["tesseract"]) {
        return;
    }
    let dir = workdir("language");
    let out = docam(&dir, None, &["scan", "--ocr=qqq_zz", "-o", "page.pdf"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr_of(&out);
    assert!(err.contains("tesseract-ocr-qqq-zz"), "{err}");
    let out = docam(&dir, None, &["scan", "--ocr=eng;x", "-o", "page.pdf"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr_of(&out));
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

#[test]
fn a_black_and_white_a4_page_is_a_pdf_under_100_kb() {
    let dir = workdir("bw");
    let out = docam(&dir, None, &["scan", "--mode", "bw", "-o", "page.pdf"]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let pdf = std::fs::read(dir.join("page.pdf")).unwrap();
    assert!(pdf.len() <= 100_000, "{} bytes", pdf.len());
    let text = String::from_utf8_lossy(&pdf);
    assert!(text.contains("/CCITTFaxDecode") && text.contains("/BitsPerComponent 1"));
}

/// The words `pdftotext` finds on page `page` (from 1) of `pdf`.
fn extracted_words(pdf: &Path, page: usize) -> usize {
    let n = page.to_string();
    let out = Command::new("pdftotext")
        .args(["-f", &n, "-l", &n])
        .arg(pdf)
        .arg("-")
        .output()
        .unwrap();
    assert!(out.status.success());
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .count()
}

#[test]
fn a_merged_pdf_has_a_text_layer_per_page() {
    if !tools_present(&["tesseract", "pdftotext", "pdfinfo"]) {
        return;
    }
    let dir = workdir("merged");
    let sample = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/sample-page.jpg"
    );
    let args = [
        "scan",
        sample,
        sample,
        "--merge",
        "--ocr",
        "--mode",
        "gray",
        "-o",
        "pages.pdf",
        "--report",
        "r.json",
    ];
    let out = docam(&dir, None, &args);
    assert!(out.status.success(), "{}", stderr_of(&out));
    let pdf = dir.join("pages.pdf");
    let report: Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    for (i, page) in report.as_array().unwrap().iter().enumerate() {
        let words = page["ocr"]["words"].as_u64().unwrap() as usize;
        assert_eq!(page["ocr"]["languages"], "eng");
        assert!(words > 100, "{words} words");
        let confidence = page["ocr"]["mean_confidence"].as_f64().unwrap();
        assert!((0.0..=100.0).contains(&confidence));
        assert!(page["timing_ms"]["ocr"].as_f64().unwrap() > 0.0);
        // The layer holds the page's words (pdftotext may join or split a few).
        let found = extracted_words(&pdf, i + 1);
        assert!(
            found.abs_diff(words) <= words / 20,
            "{found} words extracted of {words}"
        );
    }
    let info = Command::new("pdfinfo").arg(&pdf).output().unwrap();
    let info = String::from_utf8_lossy(&info.stdout);
    assert!(
        info.contains("Producer:        docam") && info.contains("Title:           pages"),
        "{info}"
    );
}

#[test]
fn ocr_beside_a_png_page_writes_its_text() {
    if !tools_present(&["tesseract"]) {
        return;
    }
    let dir = workdir("png");
    let out = docam(&dir, None, &["scan", "--ocr", "-o", "page.png"]);
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert_eq!(files_in(&dir), ["page.png", "page.txt"]);
    let text = std::fs::read_to_string(dir.join("page.txt")).unwrap();
    assert!(text.split_whitespace().count() > 100, "{text}");
}
