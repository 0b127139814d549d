//! JPEG and PNG bytes through the decoder, the EXIF reader and the orientation: an error or an
//! image, never a panic.
#![no_main]

use docam::io::{ReadOptions, decode_image};
use libfuzzer_sys::fuzz_target;

/// Headers may declare up to this many pixels: enough for every decoder path, small enough to
/// keep executions fast (the scanner's limit is `docam::io::DEFAULT_MAX_PIXELS`).
const MAX_PIXELS: u64 = 4_000_000;

fuzz_target!(|data: &[u8]| {
    let options = ReadOptions {
        max_pixels: MAX_PIXELS,
        ..ReadOptions::default()
    };
    if let Ok(decoded) = decode_image(data, &options) {
        let image = decoded.image;
        assert!(u64::from(image.width()) * u64::from(image.height()) <= MAX_PIXELS);
        assert!(
            decoded
                .exif
                .focal_px
                .is_none_or(|f| f.is_finite() && f > 0.0)
        );
    }
});
