"""bench/scan: docam's scanner against the OpenCV tutorial recipe on generated scenes with exact
ground truth (accuracy), and a 12 MP JPEG -> one-page PDF end to end (speed, peak RSS).
Run through `bench/run scan`; see bench/scan/README.md."""

import argparse
import concurrent.futures
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import recipe  # noqa: E402
from geometry import aspect_error, corner_error, jaccard  # noqa: E402

BENCH = Path(__file__).resolve().parent.parent
OUT = BENCH / "out" / "scan"
# docam_scenes::Category::ALL, in its order: `docam-scenes batch --category mixed` cycles through it.
CATEGORIES = ["clean", "receipt", "card", "light_desk", "wood", "cloth", "clutter", "shadow", "gradient",
              "glare", "blur", "jpeg", "occluded", "out_of_frame", "small", "large", "combined"]
BASIC = CATEGORIES[:3]


def run(cmd, check=True):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if check and r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(map(str, cmd))}\n{r.stderr}")
    return r


# ---------------------------------------------------------------- scenes


def generate(args, with_batches=True):
    scenes = OUT / "scenes"
    stems = [f"{CATEGORIES[i % len(CATEGORIES)]}-{args.seed + i:06d}" for i in range(args.count)]
    # `--category mixed` cycles from each batch's first seed, so a batch is one cycle of the
    # categories; those with a scene missing run side by side, one per core.
    step = len(CATEGORIES)
    todo = [(start, min(step, args.count - start)) for start in range(0, args.count, step)
            if not all((scenes / f"{s}.json").exists() for s in stems[start:start + step])]
    if todo:
        print(f"generating {sum(n for _, n in todo)} scenes into {scenes} ({len(todo)} batches) ...",
              flush=True)
        t0 = time.time()
        with concurrent.futures.ThreadPoolExecutor(os.cpu_count() or 1) as pool:
            list(pool.map(lambda b: run([args.docam_scenes, "batch", "--out", scenes, "--count", b[1],
                                         "--seed", args.seed + b[0], "--category", "mixed"]), todo))
        print(f"  {time.time() - t0:.0f} s", flush=True)
    truths = [json.loads((scenes / f"{s}.json").read_text()) for s in stems]
    for s, t in zip(stems, truths):
        t["path"] = scenes / t["file"]["name"]
        if not s.startswith(category(t) + "-"):
            sys.exit(f"{s}: the ground truth says category {category(t)} (CATEGORIES out of step with "
                     "docam_scenes::Category::ALL?)")
    if not with_batches:
        return truths, []
    same = OUT / "same-camera"
    marker = f"{args.batches} {args.pages}"
    if not (same / "done").exists() or (same / "done").read_text() != marker:
        print(f"generating shared-camera batches into {same} ...", flush=True)
        shutil.rmtree(same, ignore_errors=True)
        run([args.bench_scenes, "--out", same, "--batches", args.batches, "--pages", args.pages])
        (same / "done").write_text(marker)
    batches = []
    for d in sorted(same.glob("cam*")):
        b = []
        for j in sorted(d.glob("*.json")):
            t = json.loads(j.read_text())
            t["path"] = d / t["file"]["name"]
            b.append(t)
        batches.append(b)
    return truths, batches


def no_exif_copies(truths):
    """PNG copies of the displayed pixels (no EXIF, no orientation) of the JPEG scenes; PNG scenes
    as they are."""
    d = OUT / "no-exif"
    d.mkdir(parents=True, exist_ok=True)
    paths = []
    for t in truths:
        if t["file"]["format"] == "png":
            paths.append(t["path"])
            continue
        p = d / (Path(t["file"]["name"]).stem + ".png")
        if not p.exists():
            img = cv2.imread(str(t["path"]), cv2.IMREAD_COLOR)  # EXIF orientation applied
            if img.shape[1] != t["image"]["width"] or img.shape[0] != t["image"]["height"]:
                sys.exit(f"{t['path']}: cv2 displayed size differs from the ground truth")
            cv2.imwrite(str(p), img, [cv2.IMWRITE_PNG_COMPRESSION, 1])
        paths.append(p)
    return paths


# ---------------------------------------------------------------- docam runs


def exif_focal_px(t):
    """The focal length in pixels that the scene's EXIF gives by docam::io's rule: the 35 mm
    equivalent over the full-frame diagonal (43.2666 mm) first, else FocalLength x
    FocalPlaneResolution."""
    e, w, h = t["exif"], t["image"]["width"], t["image"]["height"]
    if e.get("focal_length_35mm"):
        return e["focal_length_35mm"] * float(np.hypot(w, h)) / 43.2666
    return e["sensor"]["focal_length_mm"] * e["sensor"]["pixels_per_cm"] / 10.0


def camera_file(t, d):
    p = d / (Path(t["file"]["name"]).stem + "-camera.json")
    p.write_text(json.dumps({"camera_matrix": t["camera"]["k"], "image_width": t["image"]["width"],
                             "image_height": t["image"]["height"]}))
    return p


def docam_batch(args, name, paths, extra=()):
    """One `docam scan` process over all paths; the report entries in input order."""
    d = OUT / "runs" / name
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    rep = d / "report.json"
    t0 = time.time()
    run([args.docam, "scan", *paths, "-o", d, "--format", "jpg", "--quality", "75", "--dpi", "100",
         "--report", rep, *extra], check=False)
    print(f"  docam {name}: {len(paths)} inputs, {time.time() - t0:.0f} s", flush=True)
    entries = json.loads(rep.read_text())
    if len(entries) != len(paths):
        sys.exit(f"{name}: {len(entries)} report entries for {len(paths)} inputs")
    return entries


def docam_each(args, name, truths, per_scene):
    """One `docam scan` process per scene, with the options per_scene(t, dir) gives."""
    d = OUT / "runs" / name
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    entries = []
    t0 = time.time()
    for i, t in enumerate(truths):
        rep = d / f"report-{i}.json"
        run([args.docam, "scan", t["path"], "-o", d / f"page-{i}.jpg", "--quality", "75", "--dpi", "100",
             "--report", rep, *per_scene(t, d)], check=False)
        entries.append(json.loads(rep.read_text())[0] if rep.exists() else {"error": "no report"})
    print(f"  docam {name}: {len(truths)} processes, {time.time() - t0:.0f} s", flush=True)
    return entries


def orientation_ok(e, truth):
    """Whether docam kept the page's orientation in the photo: its corners TL, TR, BR, BL start at
    the left end of the side nearest the top of the photo (smallest mean y; the true corners are
    clockwise in the image, y down), and the output is portrait exactly when that orientation of
    the true page is. A near tie of two sides (mean y within 2 px) counts as kept either way."""
    t = np.asarray(truth["corners"], float)
    mean_y = [(t[k, 1] + t[(k + 1) % 4, 1]) / 2 for k in range(4)]
    order = np.argsort(mean_y)
    starts = [order[0]] + ([order[1]] if mean_y[order[1]] - mean_y[order[0]] < 2.0 else [])
    q = np.asarray(e["corners"], float)
    for k in starts:
        expected = np.roll(t, -k, axis=0)
        aspect = truth["page"]["aspect"] if k % 2 == 0 else 1.0 / truth["page"]["aspect"]
        portrait = e["output"]["height"] > e["output"]["width"]
        if np.max(np.linalg.norm(q - expected, axis=1)) < 20.0 and portrait == (aspect > 1.0):
            return True
    return False


def score_docam(entries, truths):
    rows = []
    for e, t in zip(entries, truths):
        r = {"scene": t["file"]["name"], "category": category(t), "tilt": t["pose"]["tilt_deg"], "true_aspect": t["page"]["aspect"]}
        if "error" in e:
            r.update(found=False, error=e["error"])
        else:
            q = e["corners"]
            r.update(found=True, ji=jaccard(q, t), corner_px=corner_error(q, t),
                     aspect_err=aspect_error(e["measured_aspect"], t["page"]["aspect"]),
                     snapped_err=aspect_error(e["aspect"], t["page"]["aspect"]),
                     paper=(e.get("paper") or {}).get("name"),
                     confidence=(e.get("detection") or {}).get("confidence"),
                     focal_source=e["focal"]["source"], orientation_ok=orientation_ok(e, t),
                     focal_err=abs(e["focal"]["px"] / t["camera"]["fx"] - 1.0))
        rows.append(r)
    return rows


def score_opencv(truths):
    rows = []
    t0 = time.time()
    for t in truths:
        r = {"scene": t["file"]["name"], "category": category(t), "tilt": t["pose"]["tilt_deg"]}
        img = cv2.imread(str(t["path"]), cv2.IMREAD_COLOR)
        q = recipe.detect(img)
        if q is None:
            r.update(found=False)
        else:
            w, h = recipe.output_size(q)
            r.update(found=True, ji=jaccard(q, t), corner_px=corner_error(q, t),
                     aspect_err=aspect_error(h / w, t["page"]["aspect"]), snapped_err=None)
        rows.append(r)
    print(f"  OpenCV recipe: {len(truths)} scenes, {time.time() - t0:.0f} s", flush=True)
    return rows


def category(t):
    return str(t["scene"]["category"]).lower()


# ---------------------------------------------------------------- tables


def pct(xs, q):
    return float(np.percentile(xs, q)) if xs else float("nan")


def fmt_pair(xs, scale=1.0, digits=2):
    if not xs:
        return "—"
    return f"{scale * pct(xs, 50):.{digits}f} / {scale * pct(xs, 90):.{digits}f}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def summary_row(label, cat, rows):
    n = len(rows)
    found = [r for r in rows if r["found"]]
    ji_all = [r["ji"] if r["found"] else 0.0 for r in rows]
    ji = [r["ji"] for r in found]
    snapped = [r["snapped_err"] for r in found if r.get("snapped_err") is not None]
    sources = {}
    for r in found:
        if r.get("focal_source"):
            sources[r["focal_source"]] = sources.get(r["focal_source"], 0) + 1
    return [label, cat, n, f"{100 * len(found) / n:.0f}%" if n else "—",
            f"{np.mean(ji_all):.4f}" if n else "—", f"{pct(ji, 50):.4f}" if ji else "—",
            f"{min(ji):.3f}" if ji else "—",
            fmt_pair([r["corner_px"] for r in found], 1, 1),
            fmt_pair([r["aspect_err"] for r in found], 100),
            f"{100 * max(r['aspect_err'] for r in found):.2f}" if found else "—",
            fmt_pair(snapped, 100) if snapped else "—",
            fmt_pair([r["focal_err"] for r in found if "focal_err" in r], 100, 1) if sources else "—",
            f"{sum(r['orientation_ok'] for r in found)}/{len(found)}" if sources else "—",
            " ".join(f"{k}:{v}" for k, v in sorted(sources.items())) or "—"]


HEADER = ["method", "category", "scenes", "found", "JI mean (miss = 0)", "JI median", "JI min",
          "max corner err px (med / p90)", "aspect err % (med / p90)", "aspect err % max",
          "snapped aspect err % (med / p90)", "focal err % (med / p90)", "orientation kept", "K source"]


def accuracy_tables(results):
    rows = []
    for label, rs in results:
        for cat in BASIC + ["basic", "hard", "all"]:
            sub = [r for r in rs if in_group(r["category"], cat)]
            if sub:
                rows.append(summary_row(label, cat, sub))
    return table(HEADER, rows)


def in_group(cat, group):
    """Whether a scene of category `cat` belongs to the table row `group` (a category, basic, hard
    or all)."""
    return {"all": True, "basic": cat in BASIC, "hard": cat not in BASIC}.get(group, cat == group)


# ---------------------------------------------------------------- detection


def docam_detect(args, truths, name, repeat=1, ppm_dir=None):
    """docam-bench-detect over the scenes' files (one process, one thread): corners, confidence,
    error and times per scene, in order."""
    d = OUT / "runs" / name
    d.mkdir(parents=True, exist_ok=True)
    lst = d / "list.txt"
    lst.write_text("".join(f"{t['path']}\n" for t in truths))
    out = d / "detect.json"
    cmd = [args.bench_detect, "--list", lst, "--output", out, "--repeat", repeat]
    if ppm_dir is not None:
        ppm_dir.mkdir(parents=True, exist_ok=True)
        cmd += ["--ppm-dir", ppm_dir]
    t0 = time.time()
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True,
                       env={**os.environ, "RAYON_NUM_THREADS": "1"})
    if r.returncode != 0:
        sys.exit(f"docam-bench-detect failed: {r.stderr}")
    print(f"  docam detect {name}: {len(truths)} photos, {time.time() - t0:.0f} s", flush=True)
    entries = json.loads(out.read_text())
    for e, t in zip(entries, truths):
        if (e["width"], e["height"]) != (t["image"]["width"], t["image"]["height"]):
            sys.exit(f"{t['path']}: docam's displayed size differs from the ground truth")
    return entries


def score_detect(entries, truths):
    rows = []
    for e, t in zip(entries, truths):
        r = {"scene": t["file"]["name"], "category": category(t), "confidence": e.get("confidence"),
             "conditions": t.get("conditions", [])}
        if e.get("corners") is None:
            r.update(found=False, ji=0.0, error=e.get("error"))
        else:
            r.update(found=True, ji=jaccard(e["corners"], t), corner_px=corner_error(e["corners"], t))
        rows.append(r)
    return rows


def detection_table(det, cv):
    """Per category: docam's detector and the OpenCV recipe side by side."""
    rows = []
    for cat in CATEGORIES + ["basic", "hard", "all"]:
        d = [r for r in det if in_group(r["category"], cat)]
        o = [r for r in cv if in_group(r["category"], cat)]
        if not d:
            continue

        def figs(rs):
            ji = [r["ji"] if r["found"] else 0.0 for r in rs]
            return [f"{100 * sum(r['found'] for r in rs) / len(rs):.0f}%", f"{np.mean(ji):.4f}",
                    f"{100 * sum(j >= 0.95 for j in ji) / len(rs):.0f}%"]

        corner = [r["corner_px"] for r in d if r["found"]]
        rows.append([f"**{cat}**" if cat in ("basic", "hard", "all") else cat, len(d), *figs(d),
                     f"{pct(corner, 50):.1f}" if corner else "—", *figs(o)])
    return table(["category", "scenes", "docam found", "docam JI mean (miss = 0)", "docam JI ≥ 0.95",
                  "docam max corner err px (med)", "OpenCV found", "OpenCV JI mean (miss = 0)",
                  "OpenCV JI ≥ 0.95"], rows)


def targets_table(det):
    """The issue's accuracy targets against docam's detector."""
    ji = [r["ji"] for r in det]
    per_cat = {c: np.mean([r["ji"] for r in det if r["category"] == c]) for c in CATEGORIES
               if any(r["category"] == c for r in det)}
    worst = min(per_cat, key=per_cat.get)
    good = sum(j >= 0.95 for j in ji) / len(ji)
    rows = [["mean JI", "≥ 0.98", f"{np.mean(ji):.4f}", "met" if np.mean(ji) >= 0.98 else "not met"],
            ["scenes with JI ≥ 0.95", "≥ 95 %", f"{100 * good:.1f} %", "met" if good >= 0.95 else "not met"],
            ["every category's mean JI", "≥ 0.95", f"lowest: {worst} {per_cat[worst]:.4f}",
             "met" if per_cat[worst] >= 0.95 else "not met"]]
    return table(["check", "target", "docam", ""], rows)


def detect_confidence_table(det):
    """JI against docam's confidence: bins, then how well the confidence ranks failures."""
    bins = [0.0, 0.25, 0.5, 0.7, 0.9, 0.95, 0.98, 0.99, 1.0001]
    rows = []
    rated = [r for r in det if r.get("confidence") is not None]
    for lo, hi in zip(bins, bins[1:]):
        sub = [r for r in rated if lo <= r["confidence"] < hi]
        ji = [r["ji"] for r in sub]
        rows.append([f"[{lo:g}, {min(hi, 1):g}{']' if hi > 1 else ')'}", len(sub),
                     sum(not r["found"] for r in sub),
                     f"{np.mean(ji):.4f}" if ji else "—",
                     f"{100 * sum(j >= 0.95 for j in ji) / len(ji):.0f}%" if ji else "—"])
    unrated = [r for r in det if r.get("confidence") is None]
    rows.append(["no candidate", len(unrated), len(unrated), "0" if unrated else "—", "0%" if unrated else "—"])
    bins_md = table(["docam confidence", "scenes", "of them no page reported", "JI mean (miss = 0)",
                     "JI ≥ 0.95"], rows)
    # Ranking: a failure is JI < 0.95 (a miss counts, with its best candidate's confidence, or 0).
    conf = [r["confidence"] if r.get("confidence") is not None else 0.0 for r in det]
    ok = [r["ji"] >= 0.95 for r in det]
    pos = [c for c, k in zip(conf, ok) if k]
    neg = [c for c, k in zip(conf, ok) if not k]
    if pos and neg:
        wins = sum((p > n) + 0.5 * (p == n) for p in pos for n in neg)
        auc = f"{wins / (len(pos) * len(neg)):.3f}"
    else:
        auc = "— (no failures)" if pos else "— (no successes)"
    thr_rows = []
    for t in [0.25, 0.5, 0.7, 0.9, 0.95]:
        acc = [k for c, k in zip(conf, ok) if c >= t]
        rej = [k for c, k in zip(conf, ok) if c < t]
        thr_rows.append([f"{t:g}", len(acc), sum(not k for k in acc), len(rej), sum(rej)])
    thr_md = table(["accept when confidence ≥", "accepted", "accepted with JI < 0.95", "rejected",
                    "rejected with JI ≥ 0.95"], thr_rows)
    return bins_md, auc, len(neg), thr_md


def timing(args, truths):
    """Detection time per 12 MP photo on one core: docam-bench-detect (detect_page on the decoded
    image, median of --detect-runs) and the OpenCV recipe on the same decoded pixels (PPM written
    by docam-bench-detect, cv2.setNumThreads(1))."""
    big = [t for t in truths if t["image"]["width"] * t["image"]["height"] >= 12_000_000]
    big = big[: args.timing_count]
    if not big:
        return None, "no 12 MP scenes among the benchmark's scenes"
    ppm = OUT / "ppm"
    entries = docam_detect(args, big, "timing", repeat=args.detect_runs, ppm_dir=ppm)
    cv2.setNumThreads(1)
    docam_ms, cv_ms = [], []
    for e, t in zip(entries, big):
        img = cv2.imread(str(ppm / (Path(t["file"]["name"]).stem + ".ppm")), cv2.IMREAD_COLOR)
        recipe.detect(img)  # warm-up
        times = []
        for _ in range(args.detect_runs):
            t0 = time.perf_counter()
            recipe.detect(img)
            times.append(1000 * (time.perf_counter() - t0))
        cv_ms.append(statistics.median(times))
        docam_ms.append(statistics.median(e["times_ms"]))
    ratio = [d / c for d, c in zip(docam_ms, cv_ms)]
    rows = [["docam detect_page (RAYON_NUM_THREADS=1)", f"{pct(docam_ms, 50):.1f}", f"{pct(docam_ms, 90):.1f}",
             f"{max(docam_ms):.1f}", f"{statistics.median(docam_ms) / statistics.median(cv_ms):.2f}"],
            ["OpenCV recipe (cv2.setNumThreads(1))", f"{pct(cv_ms, 50):.1f}", f"{pct(cv_ms, 90):.1f}",
             f"{max(cv_ms):.1f}", "1.00"]]
    info = (f"{len(big)} photos of 12 MP (4000×3000, either way up) among the scenes, categories "
            f"{', '.join(sorted({category(t) for t in big}))}; per photo the median of {args.detect_runs} "
            f"timed runs after one untimed run, decoding excluded, both on the same decoded pixels; "
            f"per-photo ratio docam / OpenCV: median {statistics.median(ratio):.2f}, max {max(ratio):.2f}; "
            f"load average {os.getloadavg()[0]:.1f}")
    md = table(["detector (one thread)", "ms per photo, median over photos", "p90", "max",
                "median / OpenCV median"], rows)
    return md, info


def confidence_table(rs):
    bins = [0.0, 0.5, 0.9, 0.98, 0.99, 0.999, 1.0001]
    rows = []
    found = [r for r in rs if r["found"] and r.get("confidence") is not None]
    for lo, hi in zip(bins, bins[1:]):
        sub = [r for r in found if lo <= r["confidence"] < hi]
        ji = [r["ji"] for r in sub]
        rows.append([f"[{lo:g}, {min(hi, 1):g}{']' if hi > 1 else ')'}", len(sub),
                     f"{np.mean(ji):.4f}" if ji else "—", f"{pct(ji, 50):.4f}" if ji else "—",
                     f"{min(ji):.3f}" if ji else "—", sum(1 for j in ji if j < 0.9)])
    return table(["docam confidence", "pages", "JI mean", "JI median", "JI min", "JI < 0.9"], rows)


def tilt_table(rs):
    rows = []
    for lo, hi in [(0, 20), (20, 40), (40, 50), (50, 60.01)]:
        sub = [r for r in rs if r["found"] and lo <= r["tilt"] < hi]
        e = [r["aspect_err"] for r in sub]
        rows.append([f"{lo}–{min(hi, 60):.0f}°", len(sub), fmt_pair(e, 100, 3),
                     f"{100 * max(e):.3f}" if e else "—", sum(1 for x in e if x > 0.001)])
    return table(["tilt", "pages", "aspect err % (med / p90)", "max %", "> 0.1 %"], rows)


# ---------------------------------------------------------------- end to end


def timed(cmd):
    """Wall time (s) and peak RSS (MB) of one process, through /usr/bin/time -v."""
    t0 = time.perf_counter()
    r = subprocess.run(["/usr/bin/time", "-v", *map(str, cmd)], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{r.stderr}")
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr).group(1)) / 1024
    return wall, rss


def end_to_end(args):
    d = OUT / "e2e"
    if not (d / "done").exists():
        shutil.rmtree(d, ignore_errors=True)
        run([args.docam_scenes, "batch", "--out", d, "--count", 8, "--seed", 900, "--size", "4000x3000",
             "--category", "clean"])
        (d / "done").write_text("")
    photo = None
    for j in sorted(d.glob("*.json")):
        t = json.loads(j.read_text())
        if t["file"]["format"] == "jpeg" and t["page"]["kind"].lower() == "a4":
            photo, truth = d / t["file"]["name"], t
            break
    if photo is None:
        sys.exit("no 12 MP A4 JPEG scene among the end-to-end seeds")
    py = sys.executable
    script = Path(__file__).resolve().parent / "opencv_pdf.py"
    cases = [
        ("docam scan (all threads)", [args.docam, "scan", photo, "-o", d / "docam.pdf", "--overwrite"]),
        ("OpenCV pipeline (all threads)", [py, script, photo, d / "opencv.pdf"]),
        ("docam scan --threads 1", [args.docam, "scan", photo, "-o", d / "docam1.pdf", "--threads", "1",
                                     "--overwrite"]),
        ("OpenCV pipeline, cv2.setNumThreads(1)", [py, script, photo, d / "opencv1.pdf", "--threads", "1"]),
    ]
    for _, cmd in cases:  # warm-up: page cache, first-run costs
        timed(cmd)
    times = {n: [] for n, _ in cases}
    rss = {n: [] for n, _ in cases}
    for _ in range(args.runs):
        for n, cmd in cases:
            w, m = timed(cmd)
            times[n].append(w)
            rss[n].append(m)
    cv_all = statistics.median(times[cases[1][0]])
    cv_one = statistics.median(times[cases[3][0]])
    rows = []
    for i, (n, _) in enumerate(cases):
        med = statistics.median(times[n])
        ref = cv_all if i < 2 else cv_one
        rows.append([n, f"{1000 * med:.0f}", f"{1000 * min(times[n]):.0f}", f"{1000 * max(times[n]):.0f}",
                     f"{med / ref:.2f}", f"{max(rss[n]):.0f}"])
    sizes = {n: (d / f).stat().st_size // 1024 for n, f in
             [("docam", "docam.pdf"), ("OpenCV", "opencv.pdf")]}
    info = (f"input: {photo.name}, {truth['image']['width']}×{truth['image']['height']}, "
            f"{photo.stat().st_size // 1024} KB JPEG, A4 page, tilt {truth['pose']['tilt_deg']:.1f}°; "
            f"outputs: docam.pdf {sizes['docam']} KB, opencv.pdf {sizes['OpenCV']} KB; "
            f"{args.runs} timed rounds after one warm-up, cases interleaved")
    return table(["pipeline (whole process)", "wall ms median", "min", "max", "time / OpenCV (same threads)",
                  "peak RSS MB (max)"], rows), info


# ---------------------------------------------------------------- main


def detection_section(args, truths, raw):
    """The detection tables: per category (docam vs OpenCV), the issue's targets, JI against
    confidence, and the 12 MP timing."""
    cv = score_opencv(truths)
    det = score_detect(docam_detect(args, truths, "detect"), truths)
    raw["detect"] = det
    raw["opencv"] = cv
    bins_md, auc, n_fail, thr_md = detect_confidence_table(det)
    md = ["## Detection: generated scenes", "",
          f"{len(truths)} scenes from `docam-scenes batch --count {args.count} --seed {args.seed} "
          f"--category mixed` (the {len(CATEGORIES)} categories in turn, sizes drawn from 1600×1200 to "
          "4000×3000, tilt 0–60°, 70 % JPEG). docam: `docam::detect::detect_page` with default "
          "options on the photo decoded by `docam::io` (docam-bench-detect); OpenCV: `recipe.py` "
          "on `cv2.imread`'s image. JI: ICDAR 2015 SmartDoc Jaccard index in the page's frame, a "
          "miss counts 0.", "", detection_table(det, cv), "",
          "### Against the issue's targets", "", targets_table(det), "",
          "### JI against docam's confidence", "",
          "A miss (no page reported) is listed under its best rejected candidate's confidence.", "",
          bins_md, "",
          f"How well the confidence ranks failures (JI < 0.95, misses included; {n_fail} of "
          f"{len(det)} scenes): ROC AUC of the confidence for success vs failure = {auc} (1 = every "
          "success above every failure, 0.5 = no better than chance).", "", thr_md, ""]
    if not args.skip_timing:
        tmd, tinfo = timing(args, truths)
        md += ["## Detection time per 12 MP photo, one core", "", tinfo, ""]
        if tmd:
            md += [tmd, ""]
    return md, cv


def scan_section(args, truths, batches, cv, raw):
    """The scanner's tables (docam scan: JI, corners, aspect, focal, orientation per K source) and
    the --same-camera batches."""
    rng = np.random.default_rng(12345)
    noise = {t["file"]["name"]: rng.uniform(-0.5, 0.5, (4, 2)) for t in truths}

    def true_corners(t, d):
        c = np.asarray(t["corners"]) + noise[t["file"]["name"]]
        return ["--corners", " ".join(f"{x:.4f},{y:.4f}" for x, y in c), "--camera", camera_file(t, d)]

    def exact_corners(t, d):
        c = np.asarray(t["corners"])
        return ["--corners", " ".join(f"{x:.6f},{y:.6f}" for x, y in c), "--camera", camera_file(t, d)]

    md = []
    auto = score_docam(docam_batch(args, "auto", [t["path"] for t in truths]), truths)
    has_exif = [bool(t["exif"].get("focal_length_35mm") or t["exif"].get("sensor")) for t in truths]
    exif_truths = [t for t, e in zip(truths, has_exif) if e]
    exif_k = score_docam(docam_each(args, "exif-focal", exif_truths,
                                    lambda t, d: ["--focal", f"{exif_focal_px(t):.6f}"]), exif_truths)
    true_k = score_docam(docam_each(args, "true-k", truths, lambda t, d: ["--camera", camera_file(t, d)]),
                         truths)
    nox = score_docam(docam_batch(args, "no-exif", no_exif_copies(truths)), truths)
    corners = score_docam(docam_each(args, "true-corners", truths, true_corners), truths)
    exact = score_docam(docam_each(args, "exact-corners", truths, exact_corners), truths)
    results = [
        ("docam, auto K (file as generated)", auto),
        ("docam, auto K, scenes with EXIF focal", [r for r, e in zip(auto, has_exif) if e]),
        ("docam, --focal = EXIF focal (docam's rule), scenes with it", exif_k),
        ("docam, true K (--camera)", true_k),
        ("docam, no EXIF (PNG of displayed pixels)", nox),
        ("OpenCV tutorial recipe", cv),
        ("docam, true corners ±0.5 px + true K", corners),
        ("docam, true corners exact + true K", exact),
    ]
    raw["accuracy"] = {label: rs for label, rs in results}
    md += ["## Accuracy: generated scenes", "",
           f"{len(truths)} scenes from `docam-scenes batch --count {args.count} --seed {args.seed} "
           "--category mixed` (sizes drawn from 1600×1200 to 4000×3000, tilt 0–60°, 70 % JPEG, "
           "EXIF focal on some JPEGs); rows per basic category, then the basic and hard groups.", "",
           accuracy_tables(results), "",
           "### JI against docam's confidence (auto K run)", "", confidence_table(auto), "",
           "### Given the true corners (uniform ±0.5 px noise per coordinate) and the true K", "",
           tilt_table(corners), ""]
    same_rows = []
    for b, batch in enumerate(batches):
        paths = [t["path"] for t in batch]
        per = score_docam(docam_batch(args, f"cam{b}-per-page", paths), batch)
        joint = score_docam(docam_batch(args, f"cam{b}-same-camera", paths, ["--same-camera"]), batch)
        raw[f"cam{b}"] = {"per-page": per, "same-camera": joint}
        size = f"{batch[0]['image']['width']}×{batch[0]['image']['height']}"
        f = batch[0]["camera"]["fx"]
        for label, rs in [("per page (auto K, no EXIF)", per), ("--same-camera", joint)]:
            found = [r for r in rs if r["found"]]
            same_rows.append([f"cam{b}: {size}, f {f:.0f} px", label, len(rs), len(found),
                              fmt_pair([r["aspect_err"] for r in found], 100),
                              f"{100 * max(r['aspect_err'] for r in found):.2f}" if found else "—",
                              fmt_pair([r["focal_err"] for r in found], 100, 1)])
    md += ["## `--same-camera` on batches from one camera", "",
           "Generated by `docam-bench-scenes` (bench/scan/scenes.rs): PNG, no EXIF, one K per batch.", "",
           table(["batch", "K", "pages", "found", "aspect err % (med / p90)", "max %",
                  "focal err % (med / p90)"], same_rows), ""]
    return md


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--docam", required=True)
    ap.add_argument("--docam-scenes", required=True)
    ap.add_argument("--bench-scenes", required=True)
    ap.add_argument("--bench-detect", required=True)
    ap.add_argument("--count", type=int, default=408)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--batches", type=int, default=3)
    ap.add_argument("--pages", type=int, default=10)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--detect-runs", type=int, default=5, help="timed detections per 12 MP photo")
    ap.add_argument("--timing-count", type=int, default=20, help="at most this many 12 MP photos timed")
    ap.add_argument("--skip-accuracy", action="store_true")
    ap.add_argument("--skip-scan", action="store_true", help="detection tables only, no docam scan rows")
    ap.add_argument("--skip-timing", action="store_true")
    ap.add_argument("--skip-e2e", action="store_true")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    md = ["# bench/scan results", ""]
    md.append(f"Machine: {platform.machine()}, {os.cpu_count()} logical CPUs (shared), "
              f"load average at start {os.getloadavg()[0]:.1f}; OpenCV {cv2.__version__}, "
              f"numpy {np.__version__}, Python {platform.python_version()}.")
    md.append("")
    raw = {}
    if not args.skip_accuracy:
        truths, batches = generate(args, with_batches=not args.skip_scan)
        detection, cv = detection_section(args, truths, raw)
        md += detection
        if not args.skip_scan:
            md += scan_section(args, truths, batches, cv, raw)
    if not args.skip_e2e:
        t, info = end_to_end(args)
        md += ["## End to end: 12 MP JPEG → one-page PDF", "", info, "", t, ""]
    text = "\n".join(md)
    print("\n" + text)
    (BENCH / "out" / "scan.md").write_text(text)
    (OUT / "results.json").write_text(json.dumps(raw, indent=1, default=str))
    print(f"written to {BENCH / 'out' / 'scan.md'}")


if __name__ == "__main__":
    main()
