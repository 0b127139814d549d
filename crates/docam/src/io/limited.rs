//! Reading a whole file with a ceiling on its size, so that a huge file, or a device that never
//! ends (`/dev/zero`), is an error before it fills the memory.

use std::io::Read;
use std::path::Path;

/// The largest image file [`super::read_image`] reads: 1 GiB (a 100-megapixel RGBA PNG stored
/// uncompressed is 400 MB).
pub const MAX_IMAGE_FILE_BYTES: u64 = 1 << 30;

/// The largest text file (camera, corner, point and Zhang's files) docam reads: 256 MiB, some
/// millions of lines.
pub const MAX_TEXT_FILE_BYTES: u64 = 256 << 20;

/// The bytes of the file at `path`, refused when there are more than `max_bytes` (an
/// [`std::io::ErrorKind::FileTooLarge`] error naming the limit).
///
/// ```
/// let path = std::env::temp_dir().join(format!("docam-doc-limited-{}", std::process::id()));
/// std::fs::write(&path, b"12345")?;
/// assert_eq!(docam::io::read_limited(&path, 5)?, b"12345");
/// assert!(docam::io::read_limited(&path, 4).is_err());
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), std::io::Error>(())
/// ```
///
/// # Errors
/// Those of opening and reading the file, and the one above.
pub fn read_limited(path: impl AsRef<Path>, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let too_large = || {
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("larger than the limit of {} MiB", max_bytes >> 20),
        )
    };
    let declared = file.metadata()?.len();
    if declared > max_bytes {
        return Err(too_large());
    }
    let mut bytes = Vec::new();
    // A file that grows, or a device, may give more than its metadata said.
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large());
    }
    Ok(bytes)
}

/// The text of the file at `path` (UTF-8), at most [`MAX_TEXT_FILE_BYTES`].
///
/// # Errors
/// As [`read_limited`], and [`std::io::ErrorKind::InvalidData`] for text that is not UTF-8.
pub fn read_text(path: impl AsRef<Path>) -> std::io::Result<String> {
    String::from_utf8(read_limited(path, MAX_TEXT_FILE_BYTES)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}
