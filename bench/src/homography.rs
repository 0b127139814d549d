//! `docam-bench homography`: runs `docam::estimate::find_homography` on the point sets of each task
//! of a job, timing whole batches, and writes the estimates for bench/homography.py to score.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use docam::estimate::{
    Cost, Homography, HomographyOptions, Method, RobustOptions, find_homography,
};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::points::{self, PointSet, PointsError};

/// The job file: how often to run each batch, and the tasks.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Job {
    /// Untimed runs of each task's whole batch before the timed ones (default 0).
    #[serde(default)]
    warmup: usize,
    /// Timed runs of each task's whole batch (at least 1).
    repeats: usize,
    /// The tasks, run in order.
    tasks: Vec<Task>,
}

/// One docam configuration run on one point-set file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Task {
    /// Name copied to the results, to match them with the task.
    name: String,
    /// The point-set file (see [`points`]).
    points: String,
    /// The estimation method.
    method: MethodName,
    /// The cost of the final Levenberg-Marquardt refinement, or none.
    refine: Option<CostName>,
    /// Inlier threshold of the robust methods (pixels).
    threshold: f64,
    /// Probability that the robust search draws at least one outlier-free sample.
    confidence: f64,
    /// Most samples the robust methods may draw.
    max_iterations: usize,
    /// Seed of the robust methods' random sampling.
    seed: u64,
}

/// [`Method`] as written in the job file.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum MethodName {
    Dlt,
    Normalized,
    Ransac,
    Lmeds,
}

/// [`Cost`] as written in the job file.
#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum CostName {
    Reprojection,
    SymmetricTransfer,
}

impl Task {
    /// The options given to `find_homography` for this task.
    fn options(&self) -> HomographyOptions {
        HomographyOptions {
            method: match self.method {
                MethodName::Dlt => Method::Dlt,
                MethodName::Normalized => Method::Normalized,
                MethodName::Ransac => Method::Ransac,
                MethodName::Lmeds => Method::Lmeds,
            },
            robust: RobustOptions {
                threshold: self.threshold,
                confidence: self.confidence,
                max_iterations: self.max_iterations,
                seed: self.seed,
            },
            refine: self.refine.map(|c| match c {
                CostName::Reprojection => Cost::Reprojection,
                CostName::SymmetricTransfer => Cost::SymmetricTransfer,
            }),
        }
    }
}

/// Everything measured, written as the results JSON.
#[derive(Serialize)]
struct Results {
    tasks: Vec<TaskResult>,
}

/// What one task produced.
#[derive(Serialize)]
struct TaskResult {
    /// The task's name.
    name: String,
    /// Seconds for the whole batch, one entry per timed run.
    times_s: Vec<f64>,
    /// One entry per point set, in file order.
    sets: Vec<SetResult>,
}

/// docam's answer for one point set.
#[derive(Serialize)]
struct SetResult {
    /// G row by row, or null where docam returned an error.
    matrix: Option<[f64; 9]>,
    /// docam's inlier mask, or null where it returned an error.
    inliers: Option<Vec<bool>>,
    /// Whether docam flagged the fit as near-singular.
    near_singular: bool,
    /// The error docam returned, if any.
    error: Option<String>,
}

impl SetResult {
    fn new(fit: Result<Homography, impl std::fmt::Display>) -> Self {
        match fit {
            Ok(h) => {
                let m = h.matrix;
                Self {
                    matrix: Some([
                        m.m11, m.m12, m.m13, m.m21, m.m22, m.m23, m.m31, m.m32, m.m33,
                    ]),
                    inliers: Some(h.inliers),
                    near_singular: h.near_singular,
                    error: None,
                }
            }
            Err(err) => Self {
                matrix: None,
                inliers: None,
                near_singular: false,
                error: Some(err.to_string()),
            },
        }
    }
}

/// Why the homography benchmark could not run.
#[derive(Debug, Error)]
pub enum HomographyBenchError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The job file is not valid JSON of the expected shape.
    #[error("job file {path}: {source}")]
    Job {
        /// The file.
        path: String,
        /// The parse error.
        source: serde_json::Error,
    },
    /// The job asks for no timed run.
    #[error("job file {path}: repeats must be at least 1")]
    NoRepeats {
        /// The file.
        path: String,
    },
    /// A point-set file is unreadable.
    #[error(transparent)]
    Points(#[from] PointsError),
    /// The results could not be serialized.
    #[error("cannot serialize results: {0}")]
    Serialize(serde_json::Error),
}

/// Runs every task of the job file at `job` and writes the results JSON to `output`.
pub fn run(job: &Path, output: &Path) -> Result<(), HomographyBenchError> {
    let job_name = job.display().to_string();
    let text = std::fs::read_to_string(job).map_err(|source| HomographyBenchError::Io {
        path: job_name.clone(),
        source,
    })?;
    let job: Job = serde_json::from_str(&text).map_err(|source| HomographyBenchError::Job {
        path: job_name.clone(),
        source,
    })?;
    if job.repeats == 0 {
        return Err(HomographyBenchError::NoRepeats { path: job_name });
    }

    let mut loaded: HashMap<&str, Vec<PointSet>> = HashMap::new();
    let mut results = Vec::with_capacity(job.tasks.len());
    for task in &job.tasks {
        let sets = match loaded.entry(task.points.as_str()) {
            Entry::Occupied(entry) => entry.into_mut(),
            Entry::Vacant(entry) => entry.insert(points::read(Path::new(&task.points))?),
        };
        results.push(run_task(task, sets, job.warmup, job.repeats));
    }

    let json = serde_json::to_string(&Results { tasks: results })
        .map_err(HomographyBenchError::Serialize)?;
    std::fs::write(output, json).map_err(|source| HomographyBenchError::Io {
        path: output.display().to_string(),
        source,
    })
}

/// Runs the whole batch `warmup` times untimed, then times `repeats` runs of it, and keeps the
/// estimates of the last run.
fn run_task(task: &Task, sets: &[PointSet], warmup: usize, repeats: usize) -> TaskResult {
    let options = task.options();
    let batch = || -> Vec<_> {
        sets.iter()
            .map(|set| find_homography(black_box(&set.src), black_box(&set.dst), &options))
            .collect()
    };
    for _ in 0..warmup {
        black_box(batch());
    }
    let mut times_s = Vec::with_capacity(repeats);
    let mut fits = Vec::new();
    for _ in 0..repeats {
        let start = Instant::now();
        let run = batch();
        times_s.push(start.elapsed().as_secs_f64());
        fits = black_box(run);
    }
    TaskResult {
        name: task.name.clone(),
        times_s,
        sets: fits.into_iter().map(SetResult::new).collect(),
    }
}
