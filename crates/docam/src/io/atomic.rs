//! Writing a file atomically: the bytes go to a new temporary file in the destination's
//! directory, which is flushed to disk and then renamed over the destination. A reader sees the
//! old file or the complete new one, never a part; a failure at any step removes the temporary
//! file and leaves an existing destination untouched.

use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::IoError;

/// Distinguishes the temporary files of one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// How many names to try when a temporary name is taken (by a stale file of another run).
const NAME_ATTEMPTS: u32 = 16;

/// A new temporary file beside `path`, created exclusively, and its path.
fn create_temp(path: &Path) -> Result<(File, PathBuf), IoError> {
    let write_error = |source| IoError::Write {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| {
        write_error(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path names no file",
        ))
    })?;
    let mut last = None;
    for _ in 0..NAME_ATTEMPTS {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(".{}.{n}.tmp", std::process::id()));
        let temp = dir.join(temp_name);
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(file) => return Ok((file, temp)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(write_error(e)),
        }
    }
    Err(write_error(last.unwrap_or_else(|| {
        std::io::Error::other("no free temporary file name")
    })))
}

/// Writes the file `path` atomically with what `write` puts into the writer it is given.
///
/// The writer is buffered; `write`'s error (an encoder's, or an [`IoError::Write`] made from a
/// failed write) is returned as it is, after the temporary file is removed. On success the file
/// is synced to disk before the rename, so a crash leaves the old or the new file. The new file
/// has the default permissions of a new file; a symbolic link at `path` is replaced by the file,
/// not followed.
///
/// ```
/// use std::io::Write;
/// let dir = std::env::temp_dir().join(format!("docam-doc-atomic-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let path = dir.join("out.txt");
/// docam::io::write_atomic_with(&path, |w| {
///     w.write_all(b"hello").map_err(|source| docam::io::IoError::Write {
///         path: path.clone(),
///         source,
///     })
/// })?;
/// assert_eq!(std::fs::read(&path)?, b"hello");
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`IoError::Write`] when the temporary file cannot be created, written, synced or renamed
/// (e.g. a missing directory, no permission, a full disk), or whatever `write` returns.
pub fn write_atomic_with<F>(path: impl AsRef<Path>, write: F) -> Result<(), IoError>
where
    F: FnOnce(&mut dyn Write) -> Result<(), IoError>,
{
    let path = path.as_ref();
    let (file, temp) = create_temp(path)?;
    let write_error = |source| IoError::Write {
        path: path.to_path_buf(),
        source,
    };
    let result = (|| {
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| write_error(e.into_error()))?;
        file.sync_all().map_err(write_error)?;
        drop(file);
        fs::rename(&temp, path).map_err(write_error)
    })();
    if result.is_err() {
        // Best effort: the temporary file may already be gone; the error that matters is the
        // one being returned.
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Writes `bytes` to the file `path` atomically (see [`write_atomic_with`]).
///
/// ```
/// let path = std::env::temp_dir().join(format!("docam-doc-{}.json", std::process::id()));
/// docam::io::write_atomic(&path, b"{}")?;
/// assert_eq!(std::fs::read(&path)?, b"{}");
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`IoError::Write`] as for [`write_atomic_with`].
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), IoError> {
    let path = path.as_ref();
    write_atomic_with(path, |w| {
        w.write_all(bytes).map_err(|source| IoError::Write {
            path: path.to_path_buf(),
            source,
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "docam-atomic-{name}-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_write_that_fails_midway_leaves_the_old_file_and_no_temporary() {
        let dir = scratch("fail");
        let path = dir.join("page.png");
        fs::write(&path, b"old contents").unwrap();
        let result = write_atomic_with(&path, |w| {
            w.write_all(&[7u8; 100_000]).unwrap();
            Err(IoError::Encode {
                format: "PNG",
                detail: "stopped on purpose".into(),
            })
        });
        assert!(matches!(result, Err(IoError::Encode { .. })));
        assert_eq!(fs::read(&path).unwrap(), b"old contents");
        assert_eq!(entries(&dir), ["page.png"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_successful_write_replaces_the_old_file_and_leaves_no_temporary() {
        let dir = scratch("ok");
        let path = dir.join("page.png");
        fs::write(&path, b"old").unwrap();
        write_atomic(&path, b"new contents").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new contents");
        assert_eq!(entries(&dir), ["page.png"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_directory_is_a_write_error_naming_the_destination() {
        let dir = scratch("missing");
        let path = dir.join("no").join("such").join("page.png");
        match write_atomic(&path, b"x") {
            Err(IoError::Write { path: p, source }) => {
                assert_eq!(p, path);
                assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
            }
            other => panic!("expected a write error, got {other:?}"),
        }
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_path_that_is_a_directory_is_refused_and_kept() {
        let dir = scratch("isdir");
        let target = dir.join("out");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("keep"), b"k").unwrap();
        assert!(matches!(
            write_atomic(&target, b"x"),
            Err(IoError::Write { .. })
        ));
        assert_eq!(fs::read(target.join("keep")).unwrap(), b"k");
        assert_eq!(entries(&dir), ["out"]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
