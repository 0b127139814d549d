"""bench/calibrate: `docam calibrate` side by side with OpenCV 5.1 (findChessboardCorners +
cornerSubPix + calibrateCamera) and mrcal (on OpenCV's corners) on the same data: the real webcam
chessboard set (left and right camera calibrated separately) and Zhang's data (his corner files;
his photographs where a detector finds them). Run through `bench/run calibrate`; see
bench/calibrate/README.md."""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np

BENCH = Path(__file__).resolve().parent.parent
OUT = BENCH / "out" / "calibrate"
DATA = BENCH.parent / "data"
PARAMS = ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"]

# cornerSubPix: winSize (5, 5) is an 11 × 11 px search window — the webcam squares are 20–40 px,
# so OpenCV's tutorial (11, 11), a 23 × 23 window, would reach over a whole square on the small ones.
SUBPIX_WIN = (5, 5)
SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 0.001)
FIND_FLAGS = cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE  # OpenCV's default


# docam's one use of threads here is jpeg-decoder's rayon pool; one thread, as OpenCV is given
# (cv2.setNumThreads(1)), so that neither is timed on both cores.
ONE_THREAD = {**os.environ, "RAYON_NUM_THREADS": "1"}


def run(cmd):
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, env=ONE_THREAD)


def interleaved_times(cases, runs):
    """Wall times (s) of each case, `runs` rounds with the cases interleaved (the machine's load
    changes hit all alike), after a warm-up round: {name: median}."""
    for fn in cases.values():
        fn()
    times = {name: [] for name in cases}
    for _ in range(runs):
        for name, fn in cases.items():
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
    return {name: statistics.median(t) for name, t in times.items()}


# ---------------------------------------------------------------- OpenCV


def opencv_detect(paths, size):
    """findChessboardCorners + cornerSubPix on each image (read as grey): the refined corners of each
    image, None where no board was found."""
    found = []
    for p in paths:
        grey = cv2.imread(str(p), cv2.IMREAD_GRAYSCALE)
        ok, corners = cv2.findChessboardCorners(grey, size, flags=FIND_FLAGS)
        if ok:
            corners = cv2.cornerSubPix(grey, corners, SUBPIX_WIN, (-1, -1), SUBPIX_CRITERIA)
        found.append(corners.reshape(-1, 2).astype(np.float64) if ok else None)
    return found


def opencv_calibrate(board, views, image_size, flags):
    """calibrateCameraExtended on the views (board points in the plane Z = 0, pixels): RMS, K, dist,
    σ of the intrinsics, per-view RMS."""
    obj = [np.c_[board, np.zeros(len(board))].astype(np.float32) for _ in views]
    img = [v.astype(np.float32).reshape(-1, 1, 2) for v in views]
    rms, k, dist, _, _, sd, _, per_view = cv2.calibrateCameraExtended(obj, img, image_size, None, None, flags=flags)
    d = dist.ravel()
    values = dict(zip(PARAMS, [k[0, 0], k[1, 1], k[0, 2], k[1, 2], *d[:5]]))
    sd = sd.ravel()
    sigma = dict(zip(PARAMS, sd[:9]))
    return {"rms_px": float(rms), "values": {n: float(v) for n, v in values.items()},
            "sigma": {n: float(v) for n, v in sigma.items()}, "per_view": [float(e) for e in per_view.ravel()]}


def chessboard_points(size):
    """The board's inner corners in OpenCV's order (row by row, `size` = (columns, rows)), square 1."""
    cols, rows = size
    return np.array([[x, y] for y in range(rows) for x in range(cols)], dtype=np.float64)


# ---------------------------------------------------------------- mrcal


def mrcal_run(args, name, paths, corners, size, image_size, focal):
    """mrcal-calibrate-cameras on OpenCV's corners (a corners cache), LENSMODEL_OPENCV5, plain least
    squares (no regularization, no outlier rejection, no board warp) — OpenCV's problem. Returns
    (result with the command to time, None) or (None, why)."""
    if not args.mrcal_python:
        return None, args.mrcal_missing or "no mrcal venv"
    py = Path(args.mrcal_python)
    tool = py.parent / "mrcal-calibrate-cameras"
    d = OUT / f"mrcal-{name}"
    d.mkdir(parents=True, exist_ok=True)
    cache = d / "corners.vnl"
    with cache.open("w") as f:
        f.write("# filename x y level\n")
        for p, c in zip(paths, corners):
            if c is None:
                f.write(f"{p.name} - - -\n")
            else:
                f.writelines(f"{p.name} {float(x)!r} {float(y)!r} 0\n" for x, y in c)
    glob = f"{paths[0].name[:-6]}*{paths[0].suffix}"  # left00.jpg -> left*.jpg
    cmd = [py, tool, "--corners-cache", cache, "--lensmodel", "LENSMODEL_OPENCV5", "--focal", f"{focal:.0f}",
           "--object-spacing", "1", "--object-width-n", size[0], "--object-height-n", size[1],
           "--imagersize", image_size[0], image_size[1], "--outdir", d,
           "--skip-regularization", "--skip-outlier-rejection", "--skip-calobject-warp-solve", glob]
    r = run(cmd)
    if r.returncode != 0:
        return None, "mrcal-calibrate-cameras failed: " + " ".join((r.stderr or r.stdout).strip().splitlines()[-1:])
    m = run([py, Path(__file__).resolve().parent / "mrcal_model.py", d / "camera-0.cameramodel"])
    if m.returncode != 0:
        return None, "reading mrcal's model failed: " + " ".join(m.stderr.strip().splitlines()[-1:])
    model = json.loads(m.stdout)
    return {"found": sum(c is not None for c in corners), "rms_px": model["rms_px"],
            "values": dict(zip(PARAMS, model["intrinsics"])), "cmd": cmd}, None


# ---------------------------------------------------------------- docam


def docam_run(args, name, cmd_args):
    """`docam calibrate ... --report` once: (result with the command to time, None) or (None, why)."""
    report = OUT / f"docam-{name}.json"
    cmd = [args.docam, "calibrate", *cmd_args, "--report", report]
    r = run(cmd)
    if r.returncode != 0:
        return None, f"docam calibrate exited {r.returncode}: {r.stderr.strip()[:300]}"
    (OUT / f"docam-{name}.txt").write_text(r.stdout)
    rep = json.loads(report.read_text())
    cam = rep["camera"]
    values = {n: cam[n] for n in PARAMS}
    values["skew"] = cam.get("skew", 0.0)
    return {"found": sum(1 for i in rep["images"] if i["found"]), "rms_px": rep["rms_px"], "values": values,
            "sigma": rep.get("std_dev", {}), "warnings": rep.get("warnings", []),
            "cross_validation_px": rep.get("cross_validation_px"), "timing_ms": rep.get("timing_ms", {}),
            "images": rep["images"], "cmd": cmd}, None


def corner_difference(ours, theirs, size):
    """RMS distance (px) between two detections of the same board's corners, over the grid's
    symmetries (the order of a board's corners is ambiguous up to them), and the mean offset."""
    cols, rows = size
    a = np.asarray(ours, float).reshape(rows, cols, 2)
    b = np.asarray(theirs, float).reshape(rows, cols, 2)
    best = None
    for k in range(4):
        for flip in (False, True):
            g = np.rot90(a, k)
            g = g[:, ::-1] if flip else g
            if g.shape != b.shape:
                continue
            d = (g - b).reshape(-1, 2)
            rms = float(np.sqrt(np.mean(np.sum(d**2, axis=1))))
            if best is None or rms < best[0]:
                best = (rms, d.mean(axis=0))
    return best


# ---------------------------------------------------------------- tables


def fmt(v, digits=4):
    if v is None:
        return "—"
    if abs(v) >= 100:
        return f"{v:.2f}"
    return f"{v:.{digits}g}" if abs(v) < 1e-3 and v != 0 else f"{v:.{digits}f}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


HEADER = ["set", "method", "boards", "RMS px", "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3", "time ms"]


def row(set_name, method, res, total):
    v = res["values"]
    return [set_name, method, f"{res['found']}/{total}", fmt(res["rms_px"]), *(fmt(v.get(n)) for n in PARAMS),
            f"{1000 * res['time_s']:.1f}" if res.get("time_s") is not None else "—"]


def ratio_row(set_name, label, res, ref):
    """docam (or mrcal) against OpenCV: RMS and time as ratios, intrinsics as relative differences."""
    rel = [f"{100 * (res['values'][n] / ref['values'][n] - 1):+.2f}%" for n in PARAMS[:4]]
    t = (f"{res['time_s'] / ref['time_s']:.2f}×" if res.get("time_s") and ref.get("time_s") else "—")
    return [set_name, label, "", f"{res['rms_px'] / ref['rms_px']:.4f}×", *rel, "", "", "", "", "", t]


# ---------------------------------------------------------------- sets


def webcam(args, camera, model, rows, notes, details):
    """One camera of the webcam set with one distortion model: k1k2p1p2k3 (OpenCV flags 0, mrcal
    LENSMODEL_OPENCV5) or k1k2 (OpenCV ZERO_TANGENT_DIST|FIX_K3; mrcal has no such model)."""
    paths = sorted((DATA / "webcam-7x7").glob(f"{camera}0*.jpg"))
    size = (7, 7)
    flags = 0 if model == "k1k2p1p2k3" else cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K3
    name = f"webcam-{camera} {model}"
    key = f"webcam-{camera}-{model}"
    image_size = cv2.imread(str(paths[0]), cv2.IMREAD_GRAYSCALE).shape[::-1]
    board = chessboard_points(size)

    def opencv_all():
        corners = opencv_detect(paths, size)
        views = [c for c in corners if c is not None]
        return corners, opencv_calibrate(board, views, image_size, flags) if len(views) >= 3 else None

    corners, cv = opencv_all()
    if cv is None:
        notes.append(f"{name}: OpenCV found {sum(c is not None for c in corners)} boards, too few to calibrate")
        return
    cv["found"] = sum(c is not None for c in corners)
    dc, why = docam_run(args, key, [*paths, "--board", "7x7", "--square", "1", "--model", model])
    if not dc:
        notes.append(f"{name}: docam: {why}")
    mr = None
    if model == "k1k2p1p2k3":
        mr, why = mrcal_run(args, key, paths, corners, size, image_size, cv["values"]["fx"])
        if not mr:
            notes.append(f"{name}: mrcal: {why}")
    # docam's calibration on OpenCV's corners: the calibrators compared without the detectors
    csv = OUT / f"opencv-corners-{key}.csv"
    with csv.open("w") as f:
        f.write("view,board_x,board_y,image_x,image_y\n")
        for p, c in zip(paths, corners):
            if c is not None:
                f.writelines(f"{p.name},{float(b[0])!r},{float(b[1])!r},{float(x)!r},{float(y)!r}\n" for b, (x, y) in zip(board, c))
    dp, why = docam_run(args, f"{key}-opencv-corners", ["--points", csv, "--image-size", f"{image_size[0]}x{image_size[1]}",
                                                       "--model", model])
    if not dp:
        notes.append(f"{name}: docam --points: {why}")

    views = [c for c in corners if c is not None]
    cases = {"opencv": opencv_all, "opencv-detect": lambda: opencv_detect(paths, size),
             "opencv-calibrate": lambda: opencv_calibrate(board, views, image_size, flags)}
    for key, res in (("docam", dc), ("mrcal", mr), ("docam-points", dp)):
        if res:
            cases[key] = lambda cmd=res["cmd"]: run(cmd)
    t = interleaved_times(cases, args.runs)
    cv["time_s"] = t["opencv"]
    rows.append(row(name, f"OpenCV 5.1 (flags {'0' if flags == 0 else 'ZERO_TANGENT_DIST|FIX_K3'})", cv, len(paths)))
    details.append((name, "OpenCV", cv))
    notes.append(f"{name}: OpenCV time = {1000 * t['opencv-detect']:.1f} ms imread + detection + subpix, "
                 f"{1000 * t['opencv-calibrate']:.1f} ms calibrateCameraExtended alone (in process)")
    if dc:
        dc["time_s"] = t["docam"]
        rows.append(row(name, "docam", dc, len(paths)))
        rows.append(ratio_row(name, "docam / OpenCV", dc, cv))
        details.append((name, "docam", dc))
    if dc:
        diffs = [corner_difference(i["corners"], c, size) for i, c in zip(dc["images"], corners)
                 if i["found"] and c is not None]
        diffs = [d for d in diffs if d is not None]
        if diffs:
            notes.append(f"{name}: docam's corners vs OpenCV's, per image (best of the board's symmetries): RMS distance "
                         + ", ".join(f"{d[0]:.3f}" for d in diffs) + " px; mean offsets "
                         + ", ".join(f"({d[1][0]:+.2f}, {d[1][1]:+.2f})" for d in diffs) + " px")
        ms = dc["timing_ms"]
        notes.append(f"{name}: docam's own timing_ms: read {ms['read']:.1f}, detect {ms['detect']:.1f}, "
                     f"calibrate {ms['calibrate']:.1f} (with the split-half cross-validation), total {ms['total']:.1f}")
    if dp:
        dp["time_s"] = t["docam-points"]
        rows.append(row(name, "docam --points (OpenCV's corners)", dp, len(paths)))
        cal = {**cv, "time_s": t["opencv-calibrate"]}
        rows.append(ratio_row(name, "docam --points / OpenCV calibrateCamera alone", dp, cal))
        details.append((name, "docam on OpenCV's corners", dp))
    if mr:
        mr["time_s"] = t["mrcal"]
        rows.append(row(name, "mrcal (OpenCV's corners)", mr, len(paths)))
        rows.append(ratio_row(name, "mrcal / OpenCV calibrateCamera alone", mr, {**cv, "time_s": t["opencv-calibrate"]}))


def read_zhang(path):
    """Zhang's format: 8 numbers a line (one square's four corners), see data/zhang/SOURCE.md."""
    return np.array([float(t) for t in path.read_text().split()]).reshape(-1, 2)


def zhang(args, rows, notes, details):
    d = DATA / "zhang"
    model = read_zhang(d / "Model.txt")
    data = [d / f"data{i}.txt" for i in range(1, 6)]
    views = [read_zhang(p) for p in data]
    flags = cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K3
    cv = opencv_calibrate(model, views, (640, 480), flags)
    cv["found"] = len(views)
    published = {"found": 5, "rms_px": 0.3364, "time_s": None,
                 "values": {"fx": 832.5, "fy": 832.53, "cx": 303.959, "cy": 206.585, "k1": -0.228601, "k2": 0.190353,
                            "p1": 0.0, "p2": 0.0, "k3": 0.0}}
    docam_rows = []
    images = sorted((d / "images").glob("CalibIm*.png"))
    for label, key, inputs in [("docam --model k1k2", "zhang", data),
                               ("docam --model k1k2 --skew", "zhang-skew", [*data, "--skew"]),
                               ("docam on his photos: --squares 8x8 --model k1k2 --skew", "zhang-photos",
                                [*images, "--squares", "8x8", "--skew"])]:
        dc, why = docam_run(args, key, ["--zhang", d / "Model.txt", *inputs, "--model", "k1k2"])
        if dc:
            docam_rows.append((label, dc))
        else:
            notes.append(f"zhang corners: {label}: {why}")
    cases = {"opencv": lambda: opencv_calibrate(model, views, (640, 480), flags)}
    cases.update({label: lambda cmd=dc["cmd"]: run(cmd) for label, dc in docam_rows})
    t = interleaved_times(cases, args.runs)
    cv["time_s"] = t["opencv"]
    rows.append(row("zhang corners", "OpenCV (ZERO_TANGENT_DIST|FIX_K3)", cv, 5))
    details.append(("zhang corners", "OpenCV", cv))
    rows.append(row("zhang corners", "Zhang's published (skew 0.204494)", published, 5))
    for label, dc in docam_rows:
        dc["time_s"] = t[label]
        set_name = "zhang photos" if "photos" in label else "zhang corners"
        rows.append(row(set_name, label, dc, 5))
        if set_name == "zhang corners":
            rows.append(ratio_row(set_name, f"{label} / OpenCV", dc, cv))
        details.append((set_name, label, dc))
    notes.append("zhang corners: mrcal not run: its chessboard object is a regular grid of corners and Zhang's "
                 "16 × 16 corners are not (0.5 in squares at a 0.888889 in pitch); nor has it a k1, k2-only model "
                 "(LENSMODEL_OPENCV4 adds p1, p2) or a skew term")

    tried = [(16, 16), (15, 15), (8, 8), (7, 7)]
    hits = {s: sum(c is not None for c in opencv_detect(images, s)) for s in tried}
    notes.append("zhang images: OpenCV findChessboardCorners finds " +
                 ", ".join(f"{n}/{len(images)} at {s[0]}×{s[1]}" for s, n in hits.items()) +
                 " — the photographs show a grid of separate black squares, not a chessboard. Where it "
                 "succeeds (7×7) it returns the crossings of the white gaps between the squares, not the "
                 "squares' corners that Zhang's model gives: no calibration is made from them")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--docam", required=True, help="the docam binary (release)")
    ap.add_argument("--runs", type=int, default=7, help="timed runs per case (median)")
    ap.add_argument("--mrcal-python", help="python of the mrcal venv")
    ap.add_argument("--mrcal-missing", help="why there is no mrcal venv (printed)")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    OUT.mkdir(parents=True, exist_ok=True)

    rows, notes, details = [], [], []
    for model in ("k1k2p1p2k3", "k1k2"):
        for camera in ("left", "right"):
            webcam(args, camera, model, rows, notes, details)
    zhang(args, rows, notes, details)

    out = [f"OpenCV {cv2.__version__}, cv2.setNumThreads(1); times are medians of {args.runs} interleaved rounds after a warm-up: "
           "OpenCV in process (imread + findChessboardCorners + cornerSubPix + calibrateCameraExtended), docam and "
           "mrcal as whole processes (docam: decode + detection + calibration + report; mrcal: Python start-up + solve "
           "on OpenCV's corners). RMS per point (sqrt of the mean squared pixel distance). Webcam, left and right camera "
           "separately: 5 coefficients (OpenCV flags 0, docam --model k1k2p1p2k3, mrcal LENSMODEL_OPENCV5) and k1, k2 "
           "(OpenCV ZERO_TANGENT_DIST|FIX_K3, docam --model k1k2); square = 1 board unit.", "",
           table(HEADER, rows), ""]
    sigma_rows = []
    for set_name, method, res in details:
        s = res.get("sigma") or {}
        if s:
            sigma_rows.append([set_name, method, *(fmt(s.get(n)) for n in PARAMS)])
    if sigma_rows:
        out += ["Standard deviations (σ) as each reports them:", "", table(["set", "method", *PARAMS], sigma_rows), ""]
    for set_name, method, res in details:
        if res.get("warnings") or res.get("cross_validation_px") is not None:
            cvx = res.get("cross_validation_px")
            out.append(f"- {set_name}, {method}: cross-validation {fmt(cvx) if cvx is not None else '—'} px; warnings: "
                       + ("; ".join(res.get("warnings", [])) or "none"))
    out += [f"- {n}" for n in notes]
    text = "\n".join(out)
    print(text)
    (BENCH / "out" / "calibrate.md").write_text(text + "\n")


if __name__ == "__main__":
    main()
