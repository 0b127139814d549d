//! Where each page of `docam scan` goes. The rule (README, `docam scan --help`):
//! - A page's name is INPUT-scan.EXT (or `-o FILE`); when an earlier input of the run has that
//!   name (IMG_0001.jpg from two folders, compared ignoring case), the later one is numbered
//!   INPUT-scan-2.EXT, -3, … in input order.
//! - A file that exists is never replaced, unless `--overwrite`: the page takes the next free
//!   number instead, and stderr says so. The name is taken atomically ([`io::write_new`]), so two
//!   docam processes writing into one folder each get their own names.
//! - `--skip-existing` skips an input whose page exists: the page its entry in the earlier
//!   `--report` names, else its planned name. An interrupted batch run again with it resumes.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use docam::io::{self, IoError};

/// What to do with a page whose name is taken by a file that exists.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// Keep the file; write the page under the next free number (the default).
    Keep,
    /// Replace the file.
    Overwrite,
    /// Skip the input (its page exists).
    Skip,
}

/// The names of a run's pages.
pub struct Names {
    /// Every name planned or written in this run, in lower case.
    taken: HashSet<String>,
    /// The name each numbered planned name was numbered from.
    base: HashMap<PathBuf, PathBuf>,
}

/// `path` with `-n` before its extension: page.png → page-2.png.
fn numbered(path: &Path, n: u32) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(|| "page".into(), |s| s.to_string_lossy().into_owned());
    let name = match path.extension() {
        Some(ext) => format!("{stem}-{n}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{n}"),
    };
    path.with_file_name(name)
}

/// The key under which a name is taken: case folded, for file systems that ignore case.
fn key(path: &Path) -> String {
    path.to_string_lossy().to_lowercase()
}

impl Names {
    /// The names of the pages `wanted` (one per input, in input order): each wanted name, or,
    /// when an earlier input has it, the first free numbered one.
    pub fn plan(wanted: &[PathBuf]) -> (Self, Vec<PathBuf>) {
        let mut names = Self {
            taken: HashSet::new(),
            base: HashMap::new(),
        };
        let planned = wanted
            .iter()
            .map(|path| {
                let planned = names.first_free(path, |_| false);
                names.taken.insert(key(&planned));
                if planned != *path {
                    names.base.insert(planned.clone(), path.clone());
                }
                planned
            })
            .collect();
        (names, planned)
    }

    /// `path`, or its first numbered name that this run has not taken and `exists` says is free.
    fn first_free(&self, path: &Path, exists: impl Fn(&Path) -> bool) -> PathBuf {
        let free = |p: &Path| !self.taken.contains(&key(p)) && !exists(p);
        if free(path) {
            return path.to_path_buf();
        }
        (2..)
            .map(|n| numbered(path, n))
            .find(|p| free(p))
            .expect("some number is free")
    }

    /// Writes `bytes` as the planned page `path` by `existing`, and returns the path written:
    /// `path`, or with [`Existing::Keep`] (and [`Existing::Skip`], for a page that appeared since
    /// the run began) the next free number of the name it was planned from when `path` exists. The name is taken by the
    /// write itself, so a file made meanwhile by another process is never replaced.
    pub fn write(
        &mut self,
        path: &Path,
        bytes: &[u8],
        existing: Existing,
    ) -> Result<PathBuf, IoError> {
        if existing == Existing::Overwrite {
            io::write_atomic(path, bytes)?;
            return Ok(path.to_path_buf());
        }
        let base = self
            .base
            .get(path)
            .cloned()
            .unwrap_or_else(|| path.to_path_buf());
        let mut candidate = path.to_path_buf();
        loop {
            match io::write_new(&candidate, bytes) {
                Ok(()) => {
                    self.taken.insert(key(&candidate));
                    return Ok(candidate);
                }
                Err(IoError::Write { source, .. })
                    if source.kind() == std::io::ErrorKind::AlreadyExists =>
                {
                    self.taken.insert(key(&candidate));
                    candidate = self.first_free(&base, Path::exists);
                }
                Err(e) => return Err(e),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_names_are_numbered_in_input_order_ignoring_case() {
        let wanted: Vec<PathBuf> = [
            "out/p-scan.png",
            "out/q-scan.png",
            "out/P-scan.png",
            "out/p-scan.png",
        ]
        .iter()
        .map(PathBuf::from)
        .collect();
        let (_, planned) = Names::plan(&wanted);
        let planned: Vec<&str> = planned.iter().map(|p| p.to_str().unwrap()).collect();
        assert_eq!(
            planned,
            [
                "out/p-scan.png",
                "out/q-scan.png",
                "out/P-scan-2.png",
                "out/p-scan-3.png"
            ]
        );
    }

    #[test]
    fn a_taken_name_moves_to_the_next_free_number_of_its_series_and_nothing_is_replaced() {
        let dir = std::env::temp_dir().join(format!("docam-cli-output-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let wanted = [dir.join("p-scan.png"), dir.join("p-scan.png")];
        for earlier in ["p-scan.png", "p-scan-2.png", "p-scan-3.png"] {
            std::fs::write(dir.join(earlier), earlier).unwrap();
        }
        let (mut names, planned) = Names::plan(&wanted);
        let first = names.write(&planned[0], b"a", Existing::Keep).unwrap();
        let second = names.write(&planned[1], b"b", Existing::Keep).unwrap();
        assert_eq!(
            (first, second),
            (dir.join("p-scan-4.png"), dir.join("p-scan-5.png"))
        );
        assert_eq!(
            std::fs::read(dir.join("p-scan-2.png")).unwrap(),
            b"p-scan-2.png"
        );
        let replaced = names.write(&planned[0], b"c", Existing::Overwrite).unwrap();
        assert_eq!(std::fs::read(replaced).unwrap(), b"c");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_name_without_extension_is_numbered_at_its_end() {
        assert_eq!(numbered(Path::new("a/scan"), 4), PathBuf::from("a/scan-4"));
    }
}
