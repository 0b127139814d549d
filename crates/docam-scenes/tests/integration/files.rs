//! Scene files read back through `docam::io` as the scanner reads them: the displayed image the
//! ground truth describes, and the EXIF focal length and orientation the scene carries.

use docam::io::{ReadOptions, decode_image};
use docam_scenes::exif::stored_image;
use docam_scenes::{Category, GenerateOptions, Orientation, SceneSpec, encode_scene};

fn psnr(a: &[u8], b: &[u8]) -> f64 {
    let mse = a
        .iter()
        .zip(b)
        .map(|(x, y)| (f64::from(*x) - f64::from(*y)).powi(2))
        .sum::<f64>()
        / a.len() as f64;
    10.0 * (255.0f64.powi(2) / mse.max(1e-12)).log10()
}

#[test]
fn a_photo_file_decodes_to_the_displayed_image_with_the_scenes_exif() {
    let options = GenerateOptions {
        size: Some((320, 240)),
        ..GenerateOptions::default()
    };
    let (mut jpegs, mut turned, mut focal_35, mut focal_sensor) = (0, 0, 0, 0);
    for category in Category::ALL {
        for seed in 0..12 {
            let spec = SceneSpec::generate(category, seed, &options).unwrap();
            let image = spec.render().unwrap();
            let encoded = encode_scene(&spec, &image, "x", Default::default()).unwrap();
            let photo = decode_image(&encoded.bytes, &ReadOptions::default()).unwrap();
            let file = &encoded.file;
            assert_eq!(
                (photo.image.width(), photo.image.height()),
                (spec.width, spec.height)
            );
            match spec.photometric.jpeg_quality {
                None => {
                    assert_eq!(file.format, "png");
                    assert_eq!(photo.image, image);
                    assert_eq!(spec.exif, Default::default(), "PNG scenes carry no EXIF");
                }
                Some(q) => {
                    jpegs += 1;
                    assert_eq!(
                        (file.format.as_str(), file.name.as_str()),
                        ("jpeg", "x.jpg")
                    );
                    let p = psnr(photo.image.data(), image.data());
                    // Heavy compression (the `jpeg` category, quality 20–50) loses more.
                    let least = if q >= 60 { 30.0 } else { 22.0 };
                    assert!(p > least, "quality {q}: PSNR {p:.1} dB");
                }
            }
            let o = spec.exif.orientation.unwrap_or(Orientation::Normal);
            assert_eq!(photo.exif.orientation, o.into());
            assert_eq!(file.displayed_pixels, o == Orientation::Normal);
            if o != Orientation::Normal {
                turned += 1;
            }
            // io takes FocalLengthIn35mmFilm first, else FocalLength with the sensor resolution.
            let f = spec.camera.fx;
            match (spec.exif.focal_length_35mm, spec.exif.sensor) {
                (Some(f35), _) => {
                    focal_35 += 1;
                    // Whole millimetres: within half a millimetre of the exact equivalent, which
                    // is at least f35 − 0.5.
                    let tol = 0.5 / (f64::from(f35) - 0.5) + 1e-9;
                    let got = photo.exif.focal_px.unwrap();
                    assert!((got / f - 1.0).abs() <= tol, "{got} vs {f}");
                }
                (None, Some(s)) => {
                    focal_sensor += 1;
                    let got = photo.exif.focal_px.unwrap();
                    // The rationals round the focal length to 1e-6 mm and the resolution to
                    // 1e-3 px/cm (tiny on these small images' focal lengths).
                    let tol = 0.5e-6 / s.focal_length_mm + 0.5e-3 / s.pixels_per_cm + 1e-9;
                    assert!((got / f - 1.0).abs() <= tol, "{got} vs {f}");
                }
                (None, None) => assert_eq!(photo.exif.focal_px, None),
            }
        }
    }
    assert!(jpegs > 5 && turned > 2 && focal_35 > 2 && focal_sensor > 0);
}

#[test]
fn stored_pixels_turned_by_io_give_the_displayed_image_back() {
    let spec = SceneSpec::generate(
        Category::Card,
        3,
        &GenerateOptions {
            size: Some((64, 48)),
            ..GenerateOptions::default()
        },
    )
    .unwrap();
    let shown = spec.render().unwrap();
    for o in [
        Orientation::Normal,
        Orientation::Rotate180,
        Orientation::Rotate90Cw,
        Orientation::Rotate90Ccw,
    ] {
        let stored = stored_image(&shown, o).unwrap();
        let io: docam::io::Orientation = o.into();
        assert_eq!(io.apply(stored).unwrap(), shown, "{o:?}");
    }
}
