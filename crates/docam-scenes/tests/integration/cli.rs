//! The `docam-scenes` binary: batches of scenes on disk, and the committed sample photo, which the
//! `sample` command regenerates byte for byte.

use std::path::{Path, PathBuf};
use std::process::Command;

use docam_scenes::GroundTruth;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_docam-scenes"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("docam-scenes-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The displayed image of a photo file, as the scanner reads it (EXIF orientation applied), and
/// what its EXIF says.
fn read(path: &Path) -> docam::io::Decoded {
    docam::io::read_image(path, &docam::io::ReadOptions::default()).unwrap()
}

#[test]
fn batch_writes_a_photo_and_a_ground_truth_per_scene() {
    let dir = scratch("batch");
    let out = bin()
        .args([
            "batch",
            "--count",
            "6",
            "--seed",
            "40",
            "--category",
            "basic",
        ])
        .args(["--size", "320x240", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut formats = Vec::new();
    for (i, category) in ["clean", "receipt", "card", "clean", "receipt", "card"]
        .iter()
        .enumerate()
    {
        let stem = format!("{category}-{:06}", 40 + i);
        let json = std::fs::read_to_string(dir.join(format!("{stem}.json"))).unwrap();
        let truth: GroundTruth = serde_json::from_str(&json).unwrap();
        let file = truth.file.clone().unwrap();
        assert!(file.name.starts_with(&stem));
        let photo = read(&dir.join(&file.name));
        assert_eq!(
            (photo.image.width(), photo.image.height()),
            (truth.image.width, truth.image.height)
        );
        // The saved spec renders the saved pixels (exactly for PNG).
        let rendered = truth.scene.render().unwrap();
        if file.format == "png" {
            assert_eq!(photo.image, rendered);
        }
        let mut again = truth.scene.ground_truth().unwrap();
        again.file = truth.file.clone();
        assert_eq!(truth, again);
        formats.push(file.format);
    }
    assert!(formats.iter().any(|f| f == "jpeg") && formats.iter().any(|f| f == "png"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_category_is_an_error_naming_it() {
    let dir = scratch("bad");
    let out = bin()
        .args(["batch", "--category", "clean,bright", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("\"bright\""));
}

#[test]
fn batch_takes_hard_categories_by_name_and_their_ground_truth_names_the_conditions() {
    let dir = scratch("hard");
    let out = bin()
        .args([
            "batch",
            "--count",
            "2",
            "--seed",
            "7",
            "--category",
            "occluded,out_of_frame",
            "--size",
            "320x240",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read_truth = |stem: &str| -> GroundTruth {
        serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{stem}.json"))).unwrap())
            .unwrap()
    };
    let occluded = read_truth("occluded-000007");
    assert!(occluded.conditions.iter().any(|c| c == "occluded_corner"));
    assert_eq!(occluded.corners_occluded.iter().filter(|&&o| o).count(), 1);
    let out_of_frame = read_truth("out_of_frame-000008");
    assert!(
        out_of_frame
            .conditions
            .iter()
            .any(|c| c == "corner_out_of_frame")
    );
    assert_eq!(
        out_of_frame
            .corners_out_of_frame
            .iter()
            .filter(|&&o| o)
            .count(),
        1
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_committed_sample_is_what_the_sample_command_writes() {
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let dir = scratch("sample");
    let out = bin().args(["sample", "--out"]).arg(&dir).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = |d: &Path| std::fs::read_to_string(d.join("sample-page.json")).unwrap();
    // Not assert_eq: the files are long.
    assert!(
        json(&dir) == json(&committed),
        "the ground truth differs; regenerate with: docam-scenes sample --out examples"
    );
    let jpeg = |d: &Path| std::fs::read(d.join("sample-page.jpg")).unwrap();
    assert!(
        jpeg(&dir) == jpeg(&committed),
        "the photo differs; regenerate with: docam-scenes sample --out examples"
    );
    let truth: GroundTruth = serde_json::from_str(&json(&committed)).unwrap();
    assert_eq!(
        (
            truth.image.width,
            truth.image.height,
            truth.page.kind.as_str()
        ),
        (1600, 1200, "a4")
    );
    assert!(jpeg(&committed).len() < 400 * 1024);
    // The photo is what the scanner will read: the displayed size and the EXIF focal length.
    let photo = read(&committed.join("sample-page.jpg"));
    assert_eq!((photo.image.width(), photo.image.height()), (1600, 1200));
    let focal = photo.exif.focal_px.unwrap();
    assert!(
        (focal / truth.camera.fx - 1.0).abs() < 0.02,
        "{focal} vs {}",
        truth.camera.fx
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
