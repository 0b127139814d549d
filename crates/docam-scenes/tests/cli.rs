//! The `docam-scenes` binary: batches of scenes on disk, and the committed sample photo, which the
//! `sample` command regenerates exactly.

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

/// Width, height and RGB bytes of a PNG file.
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn batch_writes_an_image_and_a_ground_truth_per_scene() {
    let dir = scratch("batch");
    let out = bin()
        .args([
            "batch",
            "--count",
            "3",
            "--seed",
            "40",
            "--category",
            "mixed",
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
    for stem in ["clean-000040", "receipt-000041", "card-000042"] {
        let json = std::fs::read_to_string(dir.join(format!("{stem}.json"))).unwrap();
        let truth: GroundTruth = serde_json::from_str(&json).unwrap();
        let file = truth.file.as_ref().unwrap();
        assert_eq!(
            (file.name.as_str(), file.format.as_str()),
            (&*format!("{stem}.png"), "png")
        );
        let (w, h, pixels) = decode_png(&dir.join(&file.name));
        assert_eq!((w, h), (truth.image.width, truth.image.height));
        // The saved spec renders the saved pixels.
        assert_eq!(truth.scene.render().unwrap().data(), &pixels[..]);
        assert_eq!(truth, {
            let mut t = truth.scene.ground_truth().unwrap();
            t.file = truth.file.clone();
            t
        });
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_category_is_an_error_naming_it() {
    let dir = scratch("bad");
    let out = bin()
        .args(["batch", "--category", "glare", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("\"glare\""));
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
    assert_eq!(
        json(&dir),
        json(&committed),
        "regenerate with: docam-scenes sample --out examples"
    );
    let png = |d: &Path| decode_png(&d.join("sample-page.png"));
    assert!(
        png(&dir) == png(&committed),
        "regenerate with: docam-scenes sample --out examples"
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
    assert!(
        std::fs::metadata(committed.join("sample-page.png"))
            .unwrap()
            .len()
            < 400 * 1024
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
