//! Writing a file atomically: the bytes go to a new temporary file in the destination's
//! directory, which is flushed to disk and then renamed over the destination ([`write_atomic`])
//! or linked to a destination that must not exist yet ([`write_new`]). A reader sees the old
//! file or the complete new one, never a part; a failure at any step removes the temporary file
//! and leaves an existing destination untouched.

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

/// How the finished temporary file becomes the destination.
#[derive(Clone, Copy)]
enum Commit {
    /// Renamed over the destination, replacing it.
    Replace,
    /// Linked to the destination, which must not exist.
    New,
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
    write_committed(path.as_ref(), write, Commit::Replace)
}

/// [`write_atomic_with`] committed as `commit` says.
fn write_committed<F>(path: &Path, write: F, commit: Commit) -> Result<(), IoError>
where
    F: FnOnce(&mut dyn Write) -> Result<(), IoError>,
{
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
        match commit {
            Commit::Replace => fs::rename(&temp, path).map_err(write_error),
            Commit::New => link_new(&temp, path).map_err(write_error),
        }
    })();
    if result.is_err() || matches!(commit, Commit::New) {
        // The temporary name is an extra link after `link_new`, and junk after a failure. Best
        // effort: it may be gone (renamed); the error that matters is the one being returned.
        let _ = fs::remove_file(&temp);
    }
    result
}

/// Makes the complete file `temp` appear as `path`, failing with
/// [`std::io::ErrorKind::AlreadyExists`] if `path` exists: a hard link, which the file system
/// refuses atomically when the name is taken; where links are not supported (e.g. FAT), the
/// name is taken by creating it exclusively and `temp` is renamed over it.
fn link_new(temp: &Path, path: &Path) -> std::io::Result<()> {
    match fs::hard_link(temp, path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(e),
        Err(_) => {
            OpenOptions::new().write(true).create_new(true).open(path)?;
            fs::rename(temp, path)
        }
    }
}

/// Writes `bytes` to the new file `path` atomically, as [`write_atomic`] does, but never
/// replaces a file: when `path` exists (made by anyone, up to the moment of writing) the result
/// is [`IoError::Write`] with [`std::io::ErrorKind::AlreadyExists`] and nothing is changed. Two
/// processes writing one name: one wins, the other is told.
///
/// ```
/// let path = std::env::temp_dir().join(format!("docam-doc-new-{}.txt", std::process::id()));
/// docam::io::write_new(&path, b"first")?;
/// let Err(docam::io::IoError::Write { source, .. }) = docam::io::write_new(&path, b"second") else {
///     panic!("the name is taken");
/// };
/// assert_eq!(source.kind(), std::io::ErrorKind::AlreadyExists);
/// assert_eq!(std::fs::read(&path)?, b"first");
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`IoError::Write`] as above, and as for [`write_atomic`].
pub fn write_new(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), IoError> {
    let path = path.as_ref();
    write_committed(
        path,
        |w| {
            w.write_all(bytes).map_err(|source| IoError::Write {
                path: path.to_path_buf(),
                source,
            })
        },
        Commit::New,
    )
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
    fn of_threads_racing_for_one_new_name_one_writes_it_whole_and_the_others_are_told() {
        let dir = scratch("race");
        let path = dir.join("page.png");
        let contents: Vec<Vec<u8>> = (0..8u8).map(|k| vec![k; 200_000]).collect();
        let results: Vec<Result<(), IoError>> = std::thread::scope(|scope| {
            let handles: Vec<_> = contents
                .iter()
                .map(|bytes| scope.spawn(|| write_new(&path, bytes)))
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        let winners: Vec<usize> = (0..results.len()).filter(|&k| results[k].is_ok()).collect();
        assert_eq!(winners.len(), 1);
        for result in &results {
            match result {
                Ok(()) => {}
                Err(IoError::Write { source, .. }) => {
                    assert_eq!(source.kind(), std::io::ErrorKind::AlreadyExists);
                }
                Err(e) => panic!("{e}"),
            }
        }
        assert_eq!(fs::read(&path).unwrap(), contents[winners[0]]);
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
