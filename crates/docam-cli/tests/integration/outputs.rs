//! No page of `docam scan` is lost: inputs of one name get two outputs, files that exist are
//! kept, a batch killed with SIGKILL leaves only complete files and resumes with
//! `--skip-existing`, and two processes writing into one folder each keep every page.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common;
use crate::common::{docam, stderr_of};

/// Fast settings: the geometry only, at a low resolution.
const FAST: [&str; 6] = ["--mode", "photo", "--orient", "none", "--dpi", "100"];

fn workdir(name: &str) -> PathBuf {
    common::workdir("outputs", name)
}

/// Copies of the sample photo as `dir/NAME` for each name.
fn photos(dir: &Path, names: &[String]) {
    std::fs::create_dir_all(dir).unwrap();
    let sample = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/sample-page.jpg"
    );
    for name in names {
        std::fs::copy(sample, dir.join(name)).unwrap();
    }
}

/// The visible files of `dir` (the hidden ones are temporary files of a write).
fn visible(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect()
}

/// Every visible file of `dir` is a complete PNG.
fn assert_complete(dir: &Path) {
    for name in visible(dir) {
        let read = docam::io::read_image(dir.join(&name), &Default::default());
        assert!(read.is_ok(), "{name}: {read:?}");
    }
}

/// (input, output path) of each entry of a report.
fn report_outputs(path: &Path) -> Vec<(String, String)> {
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    report
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["input"].as_str().unwrap().to_owned(),
                e["output"]["path"].as_str().unwrap().to_owned(),
            )
        })
        .collect()
}

fn args<'a>(inputs: &'a [String], extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["scan"];
    args.extend(inputs.iter().map(String::as_str));
    args.extend(FAST);
    args.extend(extra);
    args
}

#[test]
fn two_inputs_of_one_name_give_two_outputs_and_a_rerun_replaces_nothing() {
    let dir = workdir("same-name");
    photos(&dir.join("a"), &["p.jpg".into()]);
    photos(&dir.join("b"), &["p.jpg".into()]);
    let inputs = ["a/p.jpg".to_owned(), "b/p.jpg".to_owned()];
    let out = docam(&dir, &args(&inputs, &["-o", "out", "--report", "r.json"]));
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert_eq!(
        visible(&dir.join("out")),
        ["p-scan-2.png", "p-scan.png"].map(String::from).into()
    );
    assert_eq!(
        report_outputs(&dir.join("r.json")),
        [
            ("a/p.jpg", "out/p-scan.png"),
            ("b/p.jpg", "out/p-scan-2.png")
        ]
        .map(|(i, o)| (i.to_owned(), o.to_owned()))
    );
    let first = std::fs::read(dir.join("out/p-scan.png")).unwrap();

    // Again: the pages of the first run are kept; the new ones are numbered on.
    let out = docam(&dir, &args(&inputs, &["-o", "out", "--report", "r.json"]));
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(
        stderr_of(&out).contains("out/p-scan.png exists"),
        "{}",
        stderr_of(&out)
    );
    assert_eq!(visible(&dir.join("out")).len(), 4);
    assert_eq!(
        report_outputs(&dir.join("r.json")),
        [
            ("a/p.jpg", "out/p-scan-3.png"),
            ("b/p.jpg", "out/p-scan-4.png")
        ]
        .map(|(i, o)| (i.to_owned(), o.to_owned()))
    );
    assert_eq!(std::fs::read(dir.join("out/p-scan.png")).unwrap(), first);

    // --overwrite replaces them; two inputs of one name still get two outputs.
    let out = docam(
        &dir,
        &args(&inputs, &["-o", "out", "--overwrite", "--report", "r.json"]),
    );
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert_eq!(visible(&dir.join("out")).len(), 4);
    assert_eq!(report_outputs(&dir.join("r.json"))[1].1, "out/p-scan-2.png");
}

#[test]
fn a_batch_killed_midway_leaves_complete_files_and_resumes_with_skip_existing() {
    let dir = workdir("kill");
    let names: Vec<String> = (0..12).map(|k| format!("IMG_{k:04}.jpg")).collect();
    photos(&dir.join("photos"), &names);
    let inputs: Vec<String> = names.iter().map(|n| format!("photos/{n}")).collect();
    let command = args(
        &inputs,
        &["-o", "out", "--report", "r.json", "--threads", "1"],
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_docam"))
        .current_dir(&dir)
        .args(&command)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let out = dir.join("out");
    let start = Instant::now();
    while !out.exists() || visible(&out).len() < 3 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no pages written"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the batch ended before the kill"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let written = visible(&out);
    assert!(written.len() < names.len(), "{written:?}");
    assert_complete(&out);
    assert!(!dir.join("r.json").exists());

    let mut resume = command.clone();
    resume.push("--skip-existing");
    let run = docam(&dir, &resume);
    assert!(run.status.success(), "{}", stderr_of(&run));
    let expected: BTreeSet<String> = names
        .iter()
        .map(|n| n.replace(".jpg", "-scan.png"))
        .collect();
    assert_eq!(visible(&out), expected);
    assert_complete(&out);
    let report = report_outputs(&dir.join("r.json"));
    assert_eq!(report.len(), names.len());
    let paths: BTreeSet<&str> = report.iter().map(|(_, o)| o.as_str()).collect();
    assert_eq!(paths.len(), names.len());

    // Once more: everything is there, nothing is scanned again, the report is kept whole.
    let run = docam(&dir, &resume);
    assert!(run.status.success(), "{}", stderr_of(&run));
    assert!(String::from_utf8_lossy(&run.stdout).is_empty());
    assert_eq!(visible(&out), expected);
    assert_eq!(report_outputs(&dir.join("r.json")), report);
}

#[test]
fn two_processes_writing_one_folder_keep_every_page() {
    let dir = workdir("concurrent");
    let names: Vec<String> = (0..6).map(|k| format!("IMG_{k:04}.jpg")).collect();
    photos(&dir.join("a"), &names);
    photos(&dir.join("b"), &names);
    let spawn = |folder: &str| {
        let inputs: Vec<String> = names.iter().map(|n| format!("{folder}/{n}")).collect();
        let report = format!("{folder}.json");
        Command::new(env!("CARGO_BIN_EXE_docam"))
            .current_dir(&dir)
            .args(args(
                &inputs,
                &["-o", "out", "--report", &report, "--threads", "1"],
            ))
            .output()
    };
    let (a, b) = std::thread::scope(|scope| {
        let a = scope.spawn(|| spawn("a"));
        let b = scope.spawn(|| spawn("b"));
        (a.join().unwrap().unwrap(), b.join().unwrap().unwrap())
    });
    assert!(a.status.success(), "{}", stderr_of(&a));
    assert!(b.status.success(), "{}", stderr_of(&b));
    let out = dir.join("out");
    assert_eq!(visible(&out).len(), 2 * names.len());
    assert_complete(&out);
    let reported: BTreeSet<String> = ["a.json", "b.json"]
        .iter()
        .flat_map(|r| report_outputs(&dir.join(r)))
        .map(|(_, o)| o.trim_start_matches("out/").to_owned())
        .collect();
    assert_eq!(reported, visible(&out));
}

/// A PNG header declaring 20000 × 20000 pixels (above the 100 Mpx photo limit).
fn too_large_png() -> Vec<u8> {
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(20000u32.to_be_bytes());
    ihdr.extend(20000u32.to_be_bytes());
    ihdr.extend([8, 2, 0, 0, 0]);
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc32(&ihdr).to_be_bytes());
    png
}

/// The CRC-32 of PNG chunks (ISO 3309).
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                0xEDB8_8320 ^ (crc >> 1)
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn a_mixed_batch_accounts_for_every_input_and_resumes_to_the_same_report() {
    let dir = workdir("mixed");
    let good: Vec<String> = (0..6).map(|k| format!("IMG_{k:04}.jpg")).collect();
    photos(&dir.join("photos"), &good);
    let sample = std::fs::read(dir.join("photos/IMG_0000.jpg")).unwrap();
    std::fs::write(dir.join("photos/cut.jpg"), &sample[..sample.len() / 3]).unwrap();
    std::fs::write(dir.join("photos/text.jpg"), b"not a photo").unwrap();
    std::fs::write(dir.join("photos/huge.png"), too_large_png()).unwrap();
    let mut inputs: Vec<String> = good.iter().map(|n| format!("photos/{n}")).collect();
    inputs.insert(2, "photos/cut.jpg".into());
    inputs.insert(4, "photos/huge.png".into());
    inputs.push("photos/text.jpg".into());
    let command = args(&inputs, &["-o", "out", "--report", "r.json"]);
    let run = docam(&dir, &command);
    assert_eq!(run.status.code(), Some(1), "{}", stderr_of(&run));
    assert!(stderr_of(&run).contains("3 of 9 inputs failed"));
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    let entries = report.as_array().unwrap();
    assert_eq!(entries.len(), inputs.len());
    for (entry, input) in entries.iter().zip(&inputs) {
        assert_eq!(entry["input"], input.as_str());
        let bad = ["cut", "huge", "text"].iter().any(|b| input.contains(b));
        assert_eq!(entry["error"].is_string(), bad, "{entry}");
        assert_eq!(entry["output"]["path"].is_string(), !bad, "{entry}");
    }
    assert!(
        entries[4]["error"].as_str().unwrap().contains("too large"),
        "{}",
        entries[4]
    );
    assert_eq!(visible(&dir.join("out")).len(), good.len());

    // Resumed: the pages are kept, the bad inputs fail again, the report is the same.
    let mut resume = command.clone();
    resume.push("--skip-existing");
    let again = docam(&dir, &resume);
    assert_eq!(again.status.code(), Some(1));
    let resumed: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("r.json")).unwrap()).unwrap();
    assert_eq!(resumed, report);
    assert_eq!(visible(&dir.join("out")).len(), good.len());
}
