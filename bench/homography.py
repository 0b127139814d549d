#!/usr/bin/env python3
"""docam's homography estimation side by side with OpenCV's `cv2.findHomography`.

One run does everything:

1. generates, with a fixed seed, the point sets of every case (src on a page, dst in a
   1920x1080 image under random plausible camera homographies, plus noise and outliers);
2. writes them to `bench/out/homography/` and runs the `docam-bench` binary on them, which times
   docam inside Rust and writes its estimated G's back;
3. runs OpenCV on the very same arrays in this process, timed the same way (whole batch, median of
   several runs, one thread);
4. scores both tools' G's with the same function and prints a table (also written to
   `bench/out/homography.md`).

Usually started through `bench/run homography`, which makes the venv and builds the binary.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import struct
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

BENCH_DIR = Path(__file__).resolve().parent
OUT_DIR = BENCH_DIR / "out"
WORK_DIR = OUT_DIR / "homography"

SEED = 20170707
IMAGE_W, IMAGE_H = 1920.0, 1080.0  # pixels
PAGE_W, PAGE_H = 210.0, 297.0  # millimetres (A4)
THRESHOLD = 3.0  # pixels, inlier threshold of both tools' robust methods
CONFIDENCE = 0.995  # OpenCV's default, given to both tools
MAX_ITERATIONS = 2000  # OpenCV's default, given to both tools
OUTLIER_MIN_DISTANCE = 20.0  # pixels: a gross outlier lies at least this far from its true position
BROKEN_RMS = 10.0  # pixels: a fit whose RMS against the true positions exceeds this is broken
POINTS_MAGIC = b"DOCAMPT1"


# ---------------------------------------------------------------------------------------------
# Cases and the rows of the table
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    """One kind of point set."""

    name: str
    points: int
    sigma: float  # pixels, Gaussian noise added to each coordinate of dst
    outliers: float  # fraction of points whose dst is replaced by a gross outlier


CASES = [
    Case("4 exact", 4, 0.0, 0.0),
    Case("4 σ=0.5", 4, 0.5, 0.0),
    Case("100 exact", 100, 0.0, 0.0),
    Case("100 σ=0.5", 100, 0.5, 0.0),
    Case("100 σ=0.5 +30% out", 100, 0.5, 0.3),
]


@dataclass(frozen=True)
class Row:
    """One line of the table: a docam configuration and the OpenCV method it is compared with."""

    case: Case
    docam_method: str  # "dlt" | "normalized" | "ransac" | "lmeds"
    docam_refine: str | None  # None | "reprojection" | "symmetric_transfer"
    cv_method: int

    @property
    def docam_label(self) -> str:
        refine = {None: "", "reprojection": " + LM reproj", "symmetric_transfer": " + LM sym"}
        return self.docam_method.capitalize() + refine[self.docam_refine]

    @property
    def cv_label(self) -> str:
        return {0: "0 (LSQ+LM)", cv2.RANSAC: "RANSAC", cv2.LMEDS: "LMEDS"}[self.cv_method]

    @property
    def task_name(self) -> str:
        return f"{self.case.name} | {self.docam_label}"


def table_rows() -> list[Row]:
    rows = []
    for case in CASES:
        if case.outliers > 0:
            for method, cv_method in (("ransac", cv2.RANSAC), ("lmeds", cv2.LMEDS)):
                rows.append(Row(case, method, None, cv_method))
                rows.append(Row(case, method, "reprojection", cv_method))
        else:
            rows.append(Row(case, "dlt", None, 0))
            rows.append(Row(case, "normalized", None, 0))
            rows.append(Row(case, "normalized", "reprojection", 0))
    return rows


# ---------------------------------------------------------------------------------------------
# Synthetic data
# ---------------------------------------------------------------------------------------------


def apply_homography(g: np.ndarray, points: np.ndarray) -> np.ndarray:
    """dst = P_G[src] for an (n, 2) array; rows mapped to infinity come out as inf/nan."""
    h = points @ g[:, :2].T + g[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        return h[:, :2] / h[:, 2:3]


def random_camera_homography(rng: np.random.Generator) -> np.ndarray:
    """G = K [r1 r2 t] of a plausible photo of the page: the whole page inside the image.

    The page lies in the world plane z = 0 (millimetres, x right, y down); the camera looks at a
    point near the page centre, its optical axis tilted up to 50° from the page normal in a random
    direction, rolled by any angle about that axis, at a distance at which the page spans 35–90%
    of the image height; focal length 1000–2400 px (about 77° to 44° horizontal field of view).
    """
    corners = np.array([[0, 0], [PAGE_W, 0], [PAGE_W, PAGE_H], [0, PAGE_H]])
    while True:
        focal = rng.uniform(1000.0, 2400.0)
        principal = np.array([IMAGE_W / 2, IMAGE_H / 2]) + rng.uniform(-20.0, 20.0, 2)
        k = np.array([[focal, 0, principal[0]], [0, focal, principal[1]], [0, 0, 1]])

        tilt = rng.uniform(0.0, math.radians(50.0))
        azimuth = rng.uniform(-math.pi, math.pi)
        roll = rng.uniform(-math.pi, math.pi)
        fill = rng.uniform(0.35, 0.9)
        distance = focal * PAGE_H / (fill * IMAGE_H)
        target = np.array([PAGE_W / 2, PAGE_H / 2, 0.0])
        target[:2] += rng.uniform(-0.15, 0.15, 2) * [PAGE_W, PAGE_H]

        # Camera axes in world coordinates: z along the optical axis (into the page), x and y
        # completing a right-handed frame, then rolled about z.
        axis_z = np.array([
            math.sin(tilt) * math.cos(azimuth),
            math.sin(tilt) * math.sin(azimuth),
            math.cos(tilt),
        ])
        axis_x = np.array([1.0, 0.0, 0.0]) - axis_z[0] * axis_z
        axis_x /= np.linalg.norm(axis_x)
        axis_y = np.cross(axis_z, axis_x)
        c, s = math.cos(roll), math.sin(roll)
        axis_x, axis_y = c * axis_x + s * axis_y, -s * axis_x + c * axis_y
        rotation = np.stack([axis_x, axis_y, axis_z])  # world -> camera

        centre = target - distance * axis_z
        translation = -rotation @ centre
        g = k @ np.column_stack([rotation[:, 0], rotation[:, 1], translation])
        g /= g[2, 2]

        image_corners = apply_homography(g, corners)
        inside = (image_corners >= 0).all() and (image_corners <= [IMAGE_W - 1, IMAGE_H - 1]).all()
        if inside:
            return g


def random_page_points(rng: np.random.Generator, n: int) -> np.ndarray:
    """n points on the page (mm). Four points: one in each corner region (30% of the page
    on each side), so no three are nearly collinear; more points: uniform over the page."""
    if n == 4:
        low = np.array([[0.0, 0.0], [0.7, 0.0], [0.7, 0.7], [0.0, 0.7]])
        unit = low + rng.uniform(0.0, 0.3, (4, 2))
    else:
        unit = rng.uniform(0.0, 1.0, (n, 2))
    return unit * [PAGE_W, PAGE_H]


@dataclass
class PointSets:
    """The sets of one case, arrays of shape (sets, points, 2) and (sets, points)."""

    src: np.ndarray  # page, mm
    dst_true: np.ndarray  # image, px, noise-free P_G[src]
    dst_obs: np.ndarray  # image, px, what the tools are given
    inlier: np.ndarray  # bool: not replaced by an outlier


def generate_case(case: Case, sets: int, seed: np.random.SeedSequence) -> PointSets:
    rng = np.random.default_rng(seed)
    n = case.points
    src = np.empty((sets, n, 2))
    dst_true = np.empty((sets, n, 2))
    dst_obs = np.empty((sets, n, 2))
    inlier = np.ones((sets, n), dtype=bool)
    n_out = round(case.outliers * n)
    for i in range(sets):
        g = random_camera_homography(rng)
        src[i] = random_page_points(rng, n)
        dst_true[i] = apply_homography(g, src[i])
        dst_obs[i] = dst_true[i] + rng.normal(0.0, case.sigma, (n, 2)) if case.sigma > 0 else dst_true[i]
        if n_out:
            idx = rng.choice(n, n_out, replace=False)
            inlier[i, idx] = False
            for j in idx:
                while True:
                    p = rng.uniform([0, 0], [IMAGE_W - 1, IMAGE_H - 1])
                    if np.linalg.norm(p - dst_true[i, j]) >= OUTLIER_MIN_DISTANCE:
                        dst_obs[i, j] = p
                        break
    return PointSets(src, dst_true, dst_obs, inlier)


def write_points(path: Path, data: PointSets) -> None:
    """Binary file read by docam-bench: magic, u64 sets, u64 points, then per set and point the
    little-endian f64 quadruple (src x, src y, dst x, dst y)."""
    sets, n, _ = data.src.shape
    body = np.concatenate([data.src, data.dst_obs], axis=2).astype("<f8")
    with path.open("wb") as f:
        f.write(POINTS_MAGIC + struct.pack("<QQ", sets, n))
        f.write(body.tobytes())


# ---------------------------------------------------------------------------------------------
# Running the tools
# ---------------------------------------------------------------------------------------------


@dataclass
class Estimates:
    """What one tool returned for every set of a case: G (nan where it failed) and inlier masks."""

    matrices: np.ndarray  # (sets, 3, 3)
    inliers: np.ndarray  # (sets, points) bool
    times_s: list[float]  # seconds for the whole batch, one entry per run
    failures: int
    near_singular: int = 0  # docam only: fits it flagged as near-singular


def run_opencv(data: PointSets, method: int) -> Estimates:
    """One timed batch of cv2.findHomography over every set."""
    sets, n, _ = data.src.shape
    pairs = [(np.ascontiguousarray(data.src[i]), np.ascontiguousarray(data.dst_obs[i])) for i in range(sets)]
    start = time.perf_counter()
    results = [
        cv2.findHomography(s, d, method, THRESHOLD, maxIters=MAX_ITERATIONS, confidence=CONFIDENCE)
        for s, d in pairs
    ]
    times = [time.perf_counter() - start]
    matrices = np.full((sets, 3, 3), np.nan)
    inliers = np.zeros((sets, n), dtype=bool)
    failures = 0
    for i, (g, mask) in enumerate(results):
        if g is None or g.shape != (3, 3) or not np.isfinite(g).all():
            failures += 1
            continue
        matrices[i] = g
        inliers[i] = mask.ravel() != 0 if mask is not None else True
    return Estimates(matrices, inliers, times, failures)


def python_call_overhead(data: PointSets, rounds: int) -> float:
    """Seconds per call that the Python loop and OpenCV's binding cost: timed with `cv2.absdiff`
    on the same two arrays, a call that converts them like findHomography's but computes ~nothing."""
    pairs = [(data.src[i], data.dst_obs[i]) for i in range(data.src.shape[0])]
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        _ = [cv2.absdiff(s, d) for s, d in pairs]
        times.append(time.perf_counter() - start)
    return float(np.median(times)) / len(pairs)


def run_docam(binary: Path, rows: list[Row], points_files: dict[str, Path]) -> dict[str, Estimates]:
    """One docam-bench process: per row, one untimed warm-up batch, then one timed batch."""
    tasks = [
        {
            "name": row.task_name,
            "points": str(points_files[row.case.name]),
            "method": row.docam_method,
            "refine": row.docam_refine,
            "threshold": THRESHOLD,
            "confidence": CONFIDENCE,
            "max_iterations": MAX_ITERATIONS,
            "seed": SEED,
        }
        for row in rows
    ]
    job = WORK_DIR / "job.json"
    results_path = WORK_DIR / "docam-results.json"
    job.write_text(json.dumps({"warmup": 1, "repeats": 1, "tasks": tasks}, indent=1))
    subprocess.run([str(binary), "homography", "--job", str(job), "--output", str(results_path)], check=True)
    results = json.loads(results_path.read_text())

    out = {}
    for task in results["tasks"]:
        sets = len(task["sets"])
        n = max((len(s["inliers"]) for s in task["sets"] if s["inliers"] is not None), default=0)
        matrices = np.full((sets, 3, 3), np.nan)
        inliers = np.zeros((sets, n), dtype=bool)
        failures = near_singular = 0
        for i, s in enumerate(task["sets"]):
            if s["matrix"] is None:
                failures += 1
                continue
            g = np.array(s["matrix"], dtype=float).reshape(3, 3)
            if not np.isfinite(g).all():
                failures += 1
                continue
            matrices[i] = g
            inliers[i] = s["inliers"]
            near_singular += bool(s["near_singular"])
        out[task["name"]] = Estimates(matrices, inliers, task["times_s"], failures, near_singular)
    return out


# ---------------------------------------------------------------------------------------------
# Scoring: the same code for both tools
# ---------------------------------------------------------------------------------------------


def rms(a: np.ndarray, b: np.ndarray) -> float:
    """Root mean square of the Euclidean distances between matching rows (pixels)."""
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


@dataclass
class Score:
    rms_noisy: np.ndarray  # per successful set: RMS vs the observations over the true inliers
    rms_true: np.ndarray  # per successful set: RMS vs the noise-free positions over the true inliers
    recall: float  # mean over successful sets
    precision: float
    failures: int
    broken: int  # successful fits with rms_true > BROKEN_RMS
    near_singular: int
    median_time_s: float


def score(est: Estimates, data: PointSets) -> Score:
    noisy, true, recall, precision = [], [], [], []
    for i in range(data.src.shape[0]):
        g = est.matrices[i]
        if not np.isfinite(g).all():
            continue
        keep = data.inlier[i]
        projected = apply_homography(g, data.src[i][keep])
        noisy.append(rms(projected, data.dst_obs[i][keep]))
        true.append(rms(projected, data.dst_true[i][keep]))
        found = est.inliers[i]
        hits = np.count_nonzero(found & keep)
        recall.append(hits / np.count_nonzero(keep))
        precision.append(hits / np.count_nonzero(found) if found.any() else 0.0)
    noisy_a = np.nan_to_num(np.array(noisy), nan=np.inf)
    true_a = np.nan_to_num(np.array(true), nan=np.inf)
    return Score(
        noisy_a,
        true_a,
        float(np.mean(recall)) if recall else math.nan,
        float(np.mean(precision)) if precision else math.nan,
        est.failures,
        int(np.count_nonzero(~(true_a <= BROKEN_RMS))),
        est.near_singular,
        float(np.median(est.times_s)),
    )


# ---------------------------------------------------------------------------------------------
# The table
# ---------------------------------------------------------------------------------------------


def fmt_px(x: float) -> str:
    if not math.isfinite(x):
        return "inf"
    if x == 0.0:
        return "0"
    if x < 1e-3 or x >= 1e4:
        return f"{x:.1e}"
    return f"{x:.3f}"


def fmt_stats(values: np.ndarray) -> str:
    if values.size == 0:
        return "—"
    return f"{fmt_px(float(np.median(values)))} / {fmt_px(float(np.percentile(values, 95)))}"


def fmt_ms(seconds: float) -> str:
    return f"{seconds * 1e3:.1f}"


def build_table(lines: list[tuple[Row, Score, Score]], sets: int, rounds: int, overhead_s: float) -> str:
    header = [
        "case",
        "docam method",
        "OpenCV method",
        "docam RMS noisy (med / p95)",
        "docam RMS true (med / p95)",
        "OpenCV RMS noisy (med / p95)",
        "OpenCV RMS true (med / p95)",
        "fail d / cv",
        "broken d / cv",
        "docam near-singular",
        "recall d / cv",
        "precision d / cv",
        "time docam ms",
        "time OpenCV ms",
        "docam/OpenCV",
    ]
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row, d, c in lines:
        robust = row.case.outliers > 0
        out.append("| " + " | ".join([
            row.case.name,
            row.docam_label,
            row.cv_label,
            fmt_stats(d.rms_noisy),
            fmt_stats(d.rms_true),
            fmt_stats(c.rms_noisy),
            fmt_stats(c.rms_true),
            f"{d.failures} / {c.failures}",
            f"{d.broken} / {c.broken}",
            str(d.near_singular),
            f"{d.recall:.4f} / {c.recall:.4f}" if robust else "—",
            f"{d.precision:.4f} / {c.precision:.4f}" if robust else "—",
            fmt_ms(d.median_time_s),
            fmt_ms(c.median_time_s),
            f"{d.median_time_s / c.median_time_s:.2f}",
        ]) + " |")
    notes = [
        "",
        f"- {sets} point sets per case, the same sets for both tools.",
        "- RMS in pixels over the true inliers, median / 95th percentile over the sets that did not fail: "
        "'noisy' against the observations given to the tools, 'true' against the noise-free P_G[src].",
        f"- fail: the tool returned no G; broken: a G whose 'true' RMS exceeds {BROKEN_RMS:g} px; "
        "docam near-singular: fits docam flagged itself (Homography::near_singular).",
        "- recall / precision: of the returned inlier mask against the true inliers, mean over the sets.",
        f"- time: the whole batch of {sets} fits in ms (= µs per fit for 1000 sets), median of {rounds} rounds, "
        "one thread; each round times every docam row, then every OpenCV method, so load drifts hit both. "
        "docam timed inside Rust after a warm-up batch; OpenCV from a Python loop, whose loop and binding overhead "
        f"(≈ {overhead_s * 1e6:.2f} µs per call, timed with cv2.absdiff on the same arrays) is included.",
        f"- threshold {THRESHOLD:g} px, confidence {CONFIDENCE}, at most {MAX_ITERATIONS} samples for both "
        f"tools' robust methods. OpenCV {cv2.__version__}, numpy {np.__version__}, "
        f"Python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} logical CPUs.",
    ]
    return "\n".join(out + notes) + "\n"


# ---------------------------------------------------------------------------------------------


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--docam-bench", type=Path, required=True, help="path to the docam-bench binary")
    parser.add_argument("--sets", type=int, default=1000, help="point sets per case (default 1000)")
    parser.add_argument("--rounds", type=int, default=7, help="timing rounds, each timing every batch once (default 7)")
    args = parser.parse_args()
    if args.sets < 1 or args.rounds < 1:
        parser.error("--sets and --rounds must be at least 1")

    cv2.setNumThreads(1)
    WORK_DIR.mkdir(parents=True, exist_ok=True)

    seeds = np.random.SeedSequence(SEED).spawn(len(CASES))
    data, files = {}, {}
    for case, seed in zip(CASES, seeds):
        data[case.name] = generate_case(case, args.sets, seed)
        files[case.name] = WORK_DIR / f"points-{len(files)}.bin"
        write_points(files[case.name], data[case.name])

    rows = table_rows()
    cv_keys = list(dict.fromkeys((row.case.name, row.cv_method) for row in rows))
    docam: dict[str, Estimates] = {}
    opencv: dict[tuple[str, int], Estimates] = {}
    for _ in range(args.rounds):
        # The estimates of the last round are scored; the times of all rounds are kept.
        for name, est in run_docam(args.docam_bench, rows, files).items():
            est.times_s = (docam[name].times_s if name in docam else []) + est.times_s
            docam[name] = est
        for key in cv_keys:
            est = run_opencv(data[key[0]], key[1])
            est.times_s = (opencv[key].times_s if key in opencv else []) + est.times_s
            opencv[key] = est
    overhead = python_call_overhead(data[CASES[-1].name], args.rounds)

    lines = []
    for row in rows:
        d = docam[row.task_name]
        c = opencv[(row.case.name, row.cv_method)]
        lines.append((row, score(d, data[row.case.name]), score(c, data[row.case.name])))

    table = build_table(lines, args.sets, args.rounds, overhead)
    print(table)
    (OUT_DIR / "homography.md").write_text(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
