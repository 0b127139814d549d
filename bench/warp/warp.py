#!/usr/bin/env python3
"""docam's perspective warp side by side with OpenCV's `cv2.warpPerspective`.

One run does everything:

1. makes, with a fixed seed, a synthetic 4000x3000 RGB photo of an A4 page (text-like strokes,
   shading, noise, on a textured table) and the page's output -> photo homography H for a
   2480x3508 output (A4 at 300 dpi), with the page's corners where a phone photo puts them;
2. writes the photo to `bench/out/warp/` and, in each of several interleaved rounds, runs the
   `docam-bench-warp` binary on it (one untimed warm-up warp, then one timed warp per thread
   count, timed in Rust) and then times `cv2.warpPerspective(src, H, (2480, 3508), dst=out,
   flags=INTER_LINEAR | WARP_INVERSE_MAP)` on the same array, once per thread count
   (`cv2.setNumThreads`); both write into a preallocated output;
3. does the same for bicubic (`INTER_CUBIC`), and prints a table (median of the rounds, Mpix/s
   of output, docam / OpenCV speed ratio) and the pixel difference between the two tools'
   outputs, also written to `bench/out/warp.md`.

Usually started through `bench/run warp`, which makes the venv and builds the binary.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np

BENCH_DIR = Path(__file__).resolve().parent.parent
OUT_DIR = BENCH_DIR / "out"
WORK_DIR = OUT_DIR / "warp"

SEED = 20170707
SRC_W, SRC_H = 4000, 3000  # pixels, the photo
OUT_W, OUT_H = 2480, 3508  # pixels, A4 at 300 dpi
# The page's corners TL, TR, BR, BL in the photo (pixels): a portrait page filling most of the
# height of a landscape photo, seen from slightly below-left and rotated by a few degrees.
CORNERS = np.array([[1130.0, 210.0], [2890.0, 330.0], [3050.0, 2830.0], [930.0, 2740.0]])


def page_homography() -> np.ndarray:
    """H mapping output pixels (0,0)..(OUT_W-1, OUT_H-1) to the photo's page corners."""
    out = np.array([[0, 0], [OUT_W - 1, 0], [OUT_W - 1, OUT_H - 1], [0, OUT_H - 1]], np.float64)
    return cv2.getPerspectiveTransform(out.astype(np.float32), CORNERS.astype(np.float32)).astype(
        np.float64
    )


def max_local_scale(h: np.ndarray) -> float:
    """The largest source step (pixels) of one output pixel along u or v, over a grid of the output."""
    u, v = np.meshgrid(np.linspace(0, OUT_W - 1, 64), np.linspace(0, OUT_H - 1, 64))
    w = h[2, 0] * u + h[2, 1] * v + h[2, 2]
    x = (h[0, 0] * u + h[0, 1] * v + h[0, 2]) / w
    y = (h[1, 0] * u + h[1, 1] * v + h[1, 2]) / w
    su = np.hypot((h[0, 0] - x * h[2, 0]) / w, (h[1, 0] - y * h[2, 0]) / w)
    sv = np.hypot((h[0, 1] - x * h[2, 1]) / w, (h[1, 1] - y * h[2, 1]) / w)
    return float(max(su.max(), sv.max()))


def synthetic_photo(rng: np.random.Generator, h: np.ndarray) -> np.ndarray:
    """A 4000x3000 RGB photo of a text page on a textured table, uint8, C-contiguous."""
    # The table: smooth coloured noise.
    low = rng.normal(0.0, 1.0, (SRC_H // 40, SRC_W // 40, 3)).astype(np.float32)
    table = cv2.resize(low, (SRC_W, SRC_H), interpolation=cv2.INTER_CUBIC)
    table = np.clip(np.array([90, 110, 140], np.float32) + 25.0 * table, 0, 255)
    # The page at output resolution: white paper with lines of dark "words" made of strokes.
    page = np.full((OUT_H, OUT_W), 238, np.uint8)
    for top in range(220, OUT_H - 220, 64):
        x = 200
        while x < OUT_W - 300:
            word = int(rng.integers(60, 260))
            for sx in range(x, min(x + word, OUT_W - 200), int(rng.integers(9, 15))):
                sw, sh = int(rng.integers(3, 7)), int(rng.integers(22, 34))
                page[top : top + sh, sx : sx + sw] = int(rng.integers(15, 50))
            x += word + int(rng.integers(30, 60))
    page = cv2.GaussianBlur(page, (0, 0), 0.7)
    page_rgb = np.dstack([page, page, (page.astype(np.int16) - 6).clip(0, 255).astype(np.uint8)])
    # Photograph it: page -> photo is H^-1's inverse, i.e. H itself maps output to photo, so warp
    # the page into the photo with H as the forward map.
    shot = cv2.warpPerspective(page_rgb, h, (SRC_W, SRC_H), flags=cv2.INTER_LINEAR)
    mask = cv2.warpPerspective(np.full((OUT_H, OUT_W), 255, np.uint8), h, (SRC_W, SRC_H)) / 255.0
    photo = table * (1.0 - mask[..., None]) + shot.astype(np.float32) * mask[..., None]
    # Shading from one side and sensor noise.
    yy, xx = np.mgrid[0:SRC_H, 0:SRC_W].astype(np.float32)
    photo *= (0.8 + 0.2 * (xx / SRC_W) * (1.0 - 0.3 * yy / SRC_H))[..., None]
    photo += rng.normal(0.0, 2.5, photo.shape).astype(np.float32)
    return np.ascontiguousarray(np.clip(photo, 0, 255).astype(np.uint8))


INTERPOLATIONS = {"bilinear": cv2.INTER_LINEAR, "bicubic": cv2.INTER_CUBIC}


def run_docam(
    binary: Path, src_path: Path, h: np.ndarray, interp: str, threads: list[int], out_path: Path
) -> dict[int, float]:
    cmd = [
        str(binary),
        "--source", str(src_path),
        "--width", str(SRC_W),
        "--height", str(SRC_H),
        "--channels", "3",
        "--matrix", ",".join(repr(float(v)) for v in h.ravel()),
        "--out-width", str(OUT_W),
        "--out-height", str(OUT_H),
        "--warmup", "1",
        "--repeats", "1",
        "--output", str(out_path),
        "--interpolation", interp,
    ]
    for t in threads:
        cmd += ["--threads", str(t)]
    result = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return {run["threads"]: run["times_s"][0] for run in result["runs"]}


def time_opencv(src: np.ndarray, h: np.ndarray, interp: str, threads: int, out: np.ndarray) -> float:
    cv2.setNumThreads(threads)
    flags = INTERPOLATIONS[interp] | cv2.WARP_INVERSE_MAP
    start = time.perf_counter()
    cv2.warpPerspective(src, h, (OUT_W, OUT_H), dst=out, flags=flags)
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docam-bench-warp", type=Path, required=True, help="the docam-bench-warp binary")
    parser.add_argument("--rounds", type=int, default=9, help="timing rounds (median reported; at least 7)")
    args = parser.parse_args()

    WORK_DIR.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(SEED)
    h = page_homography()
    src = synthetic_photo(rng, h)
    src_path = WORK_DIR / "photo-4000x3000.rgb"
    src.tofile(src_path)

    cores = os.cpu_count() or 1
    # (label, docam threads option, OpenCV thread count)
    settings = [("1 thread", 1, 1), (f"all threads ({cores})", 0, cores)]
    docam_out_path = {i: WORK_DIR / f"docam-{i}-2480x3508.rgb" for i in INTERPOLATIONS}
    cv_out = {i: np.empty((OUT_H, OUT_W, 3), np.uint8) for i in INTERPOLATIONS}
    for interp in INTERPOLATIONS:  # warm-up, untimed
        for _, _, t in settings:
            time_opencv(src, h, interp, t, cv_out[interp])
    docam_times = {(i, label): [] for i in INTERPOLATIONS for label, _, _ in settings}
    cv_times = {(i, label): [] for i in INTERPOLATIONS for label, _, _ in settings}
    for _ in range(args.rounds):
        for interp in INTERPOLATIONS:
            threads = [t for _, t, _ in settings]
            d = run_docam(args.docam_bench_warp, src_path, h, interp, threads, docam_out_path[interp])
            for label, dt, ct in settings:
                docam_times[interp, label].append(d[dt])
                cv_times[interp, label].append(time_opencv(src, h, interp, ct, cv_out[interp]))

    mpix = OUT_W * OUT_H / 1e6
    lines = [
        f"# warp: {SRC_W}x{SRC_H} RGB -> {OUT_W}x{OUT_H}, page homography",
        "",
        "| interpolation | threads | docam ms | docam Mpix/s | OpenCV ms | OpenCV Mpix/s | docam / OpenCV speed |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for interp in INTERPOLATIONS:
        for label, _, _ in settings:
            dm = float(np.median(docam_times[interp, label]))
            cm = float(np.median(cv_times[interp, label]))
            lines.append(
                f"| {interp} | {label} | {dm * 1e3:.1f} | {mpix / dm:.0f} | {cm * 1e3:.1f} | "
                f"{mpix / cm:.0f} | {cm / dm:.2f}x |"
            )
    lines += [
        "",
        f"Median of {args.rounds} interleaved rounds; Mpix/s of output ({mpix:.2f} Mpix). docam: "
        "`warp_into` with default options but the interpolation (antialias on, which does not "
        f"trigger here: the largest local scale is {max_local_scale(h):.2f} source px per output px, "
        "below 1.5), timed in Rust; OpenCV "
        f"{cv2.__version__}: `cv2.warpPerspective(..., dst=out, flags=INTER_LINEAR | WARP_INVERSE_MAP)` "
        "(INTER_CUBIC for bicubic), timed in Python around the call. Both write into a preallocated "
        "output.",
        "",
        "Pixel difference docam vs OpenCV, over all "
        f"{OUT_W * OUT_H * 3} channel values of the output:",
        "",
    ]
    for interp in INTERPOLATIONS:
        docam_out = np.fromfile(docam_out_path[interp], np.uint8).reshape(OUT_H, OUT_W, 3)
        diff = np.abs(docam_out.astype(np.int16) - cv_out[interp].astype(np.int16))
        lines.append(
            f"- {interp}: mean abs {diff.mean():.4f}, max {int(diff.max())}, share that differ "
            f"{np.mean(diff > 0) * 100:.3f} %, share that differ by more than 1 "
            f"{np.mean(diff > 1) * 100:.4f} %"
        )
    lines += [
        "",
        "(OpenCV's bicubic uses a = -0.75, docam's Keys' a = -0.5, so their bicubic outputs differ "
        "by design.)",
        "",
        f"Python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}, "
        f"{cores} logical CPUs.",
    ]
    table = "\n".join(lines)
    print(table)
    (OUT_DIR / "warp.md").write_text(table + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
