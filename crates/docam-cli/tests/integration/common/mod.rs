//! Helpers shared by the CLI tests: a fresh directory per test and the real `docam` binary run
//! in it. (Each test file uses the part it needs.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh directory for one test of the suite `suite`.
pub fn workdir(suite: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("docam-cli-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `docam ARGS...` in `dir`.
pub fn docam(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_docam"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the docam binary runs")
}

/// What a run printed on stderr.
pub fn stderr_of(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}
