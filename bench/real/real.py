"""bench/real: docam's page detection on real photos with annotated corners (the development set
../shared/data/real-docs beside the repository, and any held-out folder given with --data) against
the OpenCV tutorial recipe of bench/scan. Run through `bench/run real`; see bench/real/README.md."""

import argparse
import csv
import hashlib
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np

BENCH = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(BENCH))
sys.path.insert(0, str(BENCH / "scan"))
import recipe  # noqa: E402
from geometry import aspect_error, jaccard, jaccard_image  # noqa: E402
from scan import pct, table  # noqa: E402  (bench/scan/scan.py's markdown table and percentile)

ROOT = BENCH.parent
DEFAULT_DATA = ROOT.parent / "shared" / "data" / "real-docs"
SPLIT = Path(__file__).resolve().parent / "split.json"
OUT = BENCH / "out" / "real"
SOURCES = {"sd15": "SmartDoc 2015 ch1 frames", "txl": "tony-xlh phone photos", "adc": "OpenCV-Document-Scanner samples",
           "scanic": "scanic test images", "midv500": "MIDV-500 frame"}
# True shape (long / short side) of the paper sizes the aspect error is measured on.
PAPER_ASPECT = {"a4": 297.0 / 210.0, "letter": 11.0 / 8.5}
CONFIDENCE_BINS = [0.0, 0.3, 0.5, 0.7, 0.9, 1.0001]


def source(name):
    return name.split("_", 1)[0]


def sources_of(rows):
    """The sources of the rows, in the order of SOURCES, then any others by name."""
    order = list(SOURCES)
    return sorted({r["source"] for r in rows}, key=lambda s: (order.index(s) if s in order else len(order), s))


# ---------------------------------------------------------------- data and split


def load_set(folder):
    """The annotated photos of a folder: its top level, then hard/ (corners not all visible)."""
    photos = []
    for sub, hard in [(folder, False), (folder / "hard", True)]:
        for j in sorted(sub.glob("*.json")):
            t = json.loads(j.read_text())
            if not isinstance(t, dict) or "corners" not in t or "image" not in t:
                continue  # manifest.json and other files
            photos.append({"name": j.stem, "path": sub / t["image"], "truth": t, "hard": hard,
                           "source": source(j.stem)})
    if not photos:
        hint = (" (the development set lives beside the repository, not in it; give --data DIR, "
                "e.g. --data data/real-docs for the two frames the repository holds)"
                if not folder.is_dir() else "")
        sys.exit(f"{folder}: no annotated photos (NAME.json with image and corners){hint}")
    return photos


def stratum(name):
    """Split stratum: the source, and for SmartDoc frames also the background."""
    parts = name.split("_")
    return "_".join(parts[:2]) if parts[0] == "sd15" else parts[0]


def make_split(photos):
    """check: per stratum the round(n / 3) top-level photos first in the order of the SHA-256 of
    their name; dev: the others."""
    strata = {}
    for p in photos:
        if not p["hard"]:
            strata.setdefault(stratum(p["name"]), []).append(p["name"])
    check = []
    for names in strata.values():
        names.sort(key=lambda n: hashlib.sha256(n.encode()).hexdigest())
        check += names[: round(len(names) / 3)]
    dev = [p["name"] for p in photos if not p["hard"] and p["name"] not in check]
    return {"data": DEFAULT_DATA.name,
            "rule": "per stratum (the source; SmartDoc frames per background) the round(n/3) top-level photos "
                    "first when sorted by the SHA-256 hex digest of their name are 'check', the rest 'dev'; "
                    "hard/ is in neither",
            "check": sorted(check), "dev": sorted(dev)}


def assign_split(photos, folder):
    """Tag each photo dev / check (the development set's split.json), hard, or '' (other sets)."""
    split = json.loads(SPLIT.read_text()) if SPLIT.exists() else None
    own = split is not None and folder.name == split["data"]
    for p in photos:
        if p["hard"]:
            p["split"] = "hard"
        elif own:
            p["split"] = "check" if p["name"] in split["check"] else "dev" if p["name"] in split["dev"] else "unsplit"
        else:
            p["split"] = ""


# ---------------------------------------------------------------- running both tools


def run_docam(args, photos, out):
    """`docam scan PHOTO... --report r.json` with default options, --batch photos per process; the
    report entry of each photo (one process per photo for a batch whose report is incomplete)."""
    pages = out / "pages"
    shutil.rmtree(pages, ignore_errors=True)
    pages.mkdir(parents=True)
    entries = []
    t0 = time.time()
    for i in range(0, len(photos), args.batch):
        batch = photos[i:i + args.batch]
        got = docam_report(args, [p["path"] for p in batch], pages, out / f"report-{i}.json")
        if got is None or len(got) != len(batch):
            got = [(docam_report(args, [p["path"]], pages, out / f"report-{i}-{k}.json") or
                    [{"error": "no report (docam crashed?)"}])[0] for k, p in enumerate(batch)]
        entries += got
    print(f"  docam scan: {len(photos)} photos, {time.time() - t0:.0f} s", flush=True)
    for e, p in zip(entries, photos):
        size = p["truth"].get("image_size")
        if "image" in e and size and [e["image"]["width"], e["image"]["height"]] != size:
            sys.exit(f"{p['path']}: docam's image size {e['image']} differs from the annotation's {size}")
    return entries


def docam_report(args, paths, pages, report):
    report.unlink(missing_ok=True)
    r = subprocess.run([str(args.docam), "scan", *map(str, paths), "-o", str(pages), "--report", str(report)],
                       capture_output=True, text=True)
    if r.returncode not in (0, 1):
        print(f"  docam exited {r.returncode} on {len(paths)} photos: {r.stderr.strip()[-300:]}", flush=True)
    return json.loads(report.read_text()) if report.exists() else None


def run_detect_timing(args, photos, out):
    """docam-bench-detect on each photo: docam's detect_page alone (default options, one thread,
    decoding excluded), --runs timed runs after one untimed run; the median thread CPU time and
    wall time per photo (milliseconds), and its size (megapixels)."""
    listing = out / "timing-list.txt"
    listing.write_text("".join(f"{p['path']}\n" for p in photos))
    result = out / "timing.json"
    r = subprocess.run([str(args.detect), "--list", str(listing), "--output", str(result), "--repeat",
                        str(args.runs)], capture_output=True, text=True, env={**os.environ, "RAYON_NUM_THREADS": "1"})
    if r.returncode != 0:
        sys.exit(f"docam-bench-detect failed: {r.stderr.strip()[-300:]}")
    return [(statistics.median(e["cpu_ms"]), statistics.median(e["times_ms"]), e["width"] * e["height"] / 1e6)
            for e in json.loads(result.read_text())]


def run_recipe(args, photos):
    """The tutorial recipe on each photo (cv2.setNumThreads(1)): corners, and the median thread CPU
    time of --runs runs after one untimed run (decoding excluded)."""
    cv2.setNumThreads(1)
    results = []
    t0 = time.time()
    for p in photos:
        img = cv2.imread(str(p["path"]), cv2.IMREAD_COLOR)
        quad = recipe.detect(img)
        times = []
        for _ in range(args.runs):
            s = time.thread_time()
            recipe.detect(img)
            times.append(1000 * (time.thread_time() - s))
        results.append((quad, statistics.median(times)))
    print(f"  OpenCV recipe: {len(photos)} photos, {time.time() - t0:.0f} s", flush=True)
    return results


def page_frame_ji(quad, corners):
    """SmartDoc's own JI: in the page's frame (the true corners mapped to a unit square)."""
    g = cv2.getPerspectiveTransform(np.float32([[0, 0], [1, 0], [1, 1], [0, 1]]), np.float32(corners))
    return jaccard(quad, {"homography": g, "page": {"width_mm": 1000.0, "height_mm": 1000.0}})


def score(photos, entries, timings, recipe_results):
    rows = []
    for p, e, (cpu_ms, wall_ms, megapixels), (quad, cv_ms) in zip(photos, entries, timings, recipe_results):
        t = p["truth"]
        paper = t.get("paper")
        r = {"name": p["name"], "split": p["split"], "source": p["source"], "paper": paper,
             "docam_found": "corners" in e, "docam_ji": 0.0, "docam_ji_page": 0.0, "confidence": 0.0,
             "docam_detect_ms": cpu_ms, "docam_detect_wall_ms": wall_ms,
             "megapixels": megapixels,
             "aspect_err": None, "measured_aspect_err": None,
             "docam_corners": e.get("corners"), "docam_error": e.get("error"),
             "recipe_found": quad is not None, "recipe_ji": 0.0, "recipe_ji_page": 0.0, "recipe_ms": cv_ms,
             "recipe_corners": None if quad is None else quad.tolist()}
        if r["docam_found"]:
            r.update(docam_ji=jaccard_image(e["corners"], t["corners"]),
                     docam_ji_page=page_frame_ji(e["corners"], t["corners"]),
                     confidence=(e.get("detection") or {}).get("confidence") or 0.0)
            if paper in PAPER_ASPECT:
                r.update(aspect_err=aspect_error(e["aspect"], PAPER_ASPECT[paper]),
                         measured_aspect_err=aspect_error(e["measured_aspect"], PAPER_ASPECT[paper]))
        if quad is not None:
            r.update(recipe_ji=jaccard_image(quad, t["corners"]), recipe_ji_page=page_frame_ji(quad, t["corners"]))
        rows.append(r)
    return rows


# ---------------------------------------------------------------- tables


def share(xs, floor):
    return f"{100 * sum(x >= floor for x in xs) / len(xs):.0f} %" if xs else "—"


def groups(rows):
    """(label, rows) of the groups to report: all top-level photos, dev and check where split, hard."""
    top = [r for r in rows if r["split"] != "hard"]
    out = [("all", top)]
    for s in ("dev", "check", "unsplit"):
        sub = [r for r in top if r["split"] == s]
        if sub:
            out.append((s, sub))
    hard = [r for r in rows if r["split"] == "hard"]
    if hard:
        out.append(("hard (not in the headline)", hard))
    return out


def source_table(rows):
    lines = []
    for label, rs in groups(rows):
        for src in sources_of(rs) + ["all"]:
            sub = [r for r in rs if src == "all" or r["source"] == src]
            d = [r["docam_ji"] for r in sub]
            c = [r["recipe_ji"] for r in sub]
            d_ms = [r["docam_detect_ms"] for r in sub]
            c_ms = [r["recipe_ms"] for r in sub]
            ratio = f"{statistics.median(d_ms) / statistics.median(c_ms):.2f}"
            lines.append([label, f"**{src}**" if src == "all" else src, len(sub),
                          f"{sum(r['docam_found'] for r in sub)}", f"{np.mean(d):.3f}", share(d, 0.95),
                          f"{sum(r['recipe_found'] for r in sub)}", f"{np.mean(c):.3f}", share(c, 0.95),
                          f"{statistics.median(d_ms):.1f}", f"{statistics.median(c_ms):.1f}", ratio])
    return table(["photos", "source", "n", "docam found", "docam JI mean", "docam JI ≥ 0.95", "recipe found",
                  "recipe JI mean", "recipe JI ≥ 0.95", "docam detect CPU ms (median)", "recipe CPU ms (median)",
                  "docam / recipe"], lines)


def time_table(rows):
    """Detection time by photo size: docam's CPU and wall time, the recipe's CPU time."""
    lines = []
    sizes = [("12 MP and more", lambda mp: mp >= 12), ("2–12 MP", lambda mp: 2 <= mp < 12),
             ("under 2 MP", lambda mp: mp < 2)]
    for label, within in sizes:
        sub = [r for r in rows if within(r["megapixels"])]
        if not sub:
            continue
        d = [r["docam_detect_ms"] for r in sub]
        w = [r["docam_detect_wall_ms"] for r in sub]
        c = [r["recipe_ms"] for r in sub]
        lines.append([label, len(sub), f"{statistics.median(d):.1f}", f"{max(d):.1f}", f"{statistics.median(w):.1f}",
                      f"{statistics.median(c):.1f}", f"{statistics.median(d) / statistics.median(c):.2f}"])
    return table(["photos (hard/ included)", "n", "docam CPU ms (median)", "docam CPU ms (max)",
                  "docam wall ms (median)", "recipe CPU ms (median)", "docam / recipe (CPU)"], lines)


def confidence_table(rows):
    lines = []
    for label, rs in groups(rows):
        if label.startswith("hard"):
            continue
        for lo, hi in zip(CONFIDENCE_BINS, CONFIDENCE_BINS[1:]):
            sub = [r["docam_ji"] for r in rs if r["docam_found"] and lo <= r["confidence"] < hi]
            lines.append([label, f"[{lo:g}, {min(hi, 1):g}{']' if hi > 1 else ')'}", len(sub),
                          f"{np.mean(sub):.3f}" if sub else "—", share(sub, 0.9), share(sub, 0.95)])
        miss = [r for r in rs if not r["docam_found"]]
        lines.append([label, "no page found", len(miss), "0" if miss else "—", "0 %" if miss else "—",
                      "0 %" if miss else "—"])
    return table(["photos", "docam confidence", "n", "JI mean", "JI ≥ 0.9", "JI ≥ 0.95"], lines)


def confidence_target(rows):
    lines = []
    for label, rs in groups(rows):
        sure = [r["docam_ji"] for r in rs if r["docam_found"] and r["confidence"] >= 0.5]
        ok = sum(j >= 0.9 for j in sure)
        lines.append(f"- {label}: confidence ≥ 0.5 on {len(sure)} of {len(rs)} photos, of them JI ≥ 0.9: {ok}"
                     + (f" ({100 * ok / len(sure):.0f} %; the issue's target ≥ 95 %)" if sure else ""))
    return "\n".join(lines)


def aspect_table(rows):
    def pair(xs):
        return f"{100 * pct(xs, 50):.2f} / {100 * pct(xs, 90):.2f}" if xs else "—"

    lines = []
    for label, rs in groups(rows):
        known = [r for r in rs if r["paper"] in PAPER_ASPECT and r["docam_found"]]
        good = [r for r in known if r["docam_ji"] >= 0.95]
        lines.append([label, sum(r["paper"] in PAPER_ASPECT for r in rs), len(known),
                      pair([r["aspect_err"] for r in known]), pair([r["measured_aspect_err"] for r in known]),
                      len(good), pair([r["aspect_err"] for r in good]), pair([r["measured_aspect_err"] for r in good])])
    return table(["photos", "a4 / letter pages", "found", "aspect err % (med / p90)",
                  "measured aspect err % (med / p90)", "of them JI ≥ 0.95", "aspect err % (med / p90)",
                  "measured aspect err % (med / p90)"], lines)


def worst_table(rows, n=10):
    top = sorted([r for r in rows if r["split"] != "hard"], key=lambda r: (r["docam_ji"], r["name"]))[:n]
    return table(["photo", "split", "docam JI", "docam confidence", "recipe JI", "docam said"],
                 [[r["name"], r["split"] or "—", f"{r['docam_ji']:.3f}", f"{r['confidence']:.2f}",
                   f"{r['recipe_ji']:.3f}", r["docam_error"] or "page found"] for r in top])


def page_frame_line(rows):
    top = [r for r in rows if r["split"] != "hard"]
    parts = []
    for src in sources_of(top):
        sub = [r for r in top if r["source"] == src]
        parts.append(f"{src} {np.mean([r['docam_ji_page'] for r in sub]):.3f} / "
                     f"{np.mean([r['recipe_ji_page'] for r in sub]):.3f}")
    d, c = [r["docam_ji_page"] for r in top], [r["recipe_ji_page"] for r in top]
    parts.append(f"all {np.mean(d):.3f} ({share(d, 0.95)} ≥ 0.95) / {np.mean(c):.3f} ({share(c, 0.95)})")
    return ("JI in the page's frame (SmartDoc 2015's own measure: the true corners mapped to a square), "
            "mean, docam / recipe: " + ", ".join(parts))


def draw(photos, rows, folder):
    """Each photo as PNG with the true quad (green), docam's (red) and the recipe's (blue), a dot on
    each quad's first corner, at most 1200 px."""
    folder.mkdir(parents=True, exist_ok=True)
    for p, r in zip(photos, rows):
        img = cv2.imread(str(p["path"]), cv2.IMREAD_COLOR)
        s = min(1.0, 1200.0 / max(img.shape[:2]))
        img = cv2.resize(img, None, fx=s, fy=s, interpolation=cv2.INTER_AREA) if s < 1 else img
        thick = max(2, round(max(img.shape[:2]) / 500))
        for quad, colour in [(p["truth"]["corners"], (0, 200, 0)), (r["recipe_corners"], (255, 80, 0)),
                             (r["docam_corners"], (0, 0, 255))]:
            if quad is not None:
                q = np.round((np.asarray(quad, float) + 0.5) * s - 0.5).astype(np.int32)
                cv2.polylines(img, [q], True, colour, thick)
                cv2.circle(img, tuple(int(v) for v in q[0]), 3 * thick, colour, -1)  # TL
        label = f"docam JI {r['docam_ji']:.3f} conf {r['confidence']:.2f}  recipe JI {r['recipe_ji']:.3f}"
        cv2.putText(img, label, (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (0, 0, 0), 4)
        cv2.putText(img, label, (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (255, 255, 255), 2)
        cv2.imwrite(str(folder / f"{p['name']}.png"), img)


def write_rows(rows, path):
    keys = ["name", "split", "source", "paper", "docam_found", "docam_ji", "confidence", "recipe_found",
            "recipe_ji", "docam_ji_page", "recipe_ji_page", "docam_detect_ms", "docam_detect_wall_ms", "recipe_ms", "megapixels", "aspect_err",
            "measured_aspect_err", "docam_error"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in rows:
            w.writerow([f"{r[k]:.4f}" if isinstance(r[k], float) else "" if r[k] is None else r[k] for k in keys])
    path.with_suffix(".json").write_text(json.dumps(rows, indent=1))


def environment(args):
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return (f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, commit {commit}{' (modified)' if dirty else ''}; "
            f"docam scan with default options, {args.batch} photos per process; detection timed alone, "
            f"docam-bench-detect (one thread) and the recipe with cv2.setNumThreads(1), median of {args.runs} runs; OpenCV {cv2.__version__}, numpy {np.__version__}, "
            f"Python {platform.python_version()}, {os.cpu_count()} logical CPUs, load average {os.getloadavg()[0]:.1f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--docam", type=Path, required=True, help="the docam binary")
    ap.add_argument("--data", type=Path, action="append",
                    help=f"a folder of annotated photos (repeatable; default {DEFAULT_DATA})")
    ap.add_argument("--batch", type=int, default=8, help="photos per docam process (default 8)")
    ap.add_argument("--detect", type=Path, required=True, help="the docam-bench-detect binary")
    ap.add_argument("--runs", type=int, default=3,
                    help="timed runs of each detector per photo, after one untimed run (default 3)")
    ap.add_argument("--draw", action="store_true",
                    help="write each photo with the three quads to bench/out/real/SET/draw/")
    ap.add_argument("--write-split", action="store_true", help=f"draw the dev/check split of {DEFAULT_DATA.name} "
                    f"anew into {SPLIT.relative_to(ROOT)} and stop")
    args = ap.parse_args()
    if args.write_split:
        SPLIT.write_text(json.dumps(make_split(load_set(DEFAULT_DATA)), indent=1) + "\n")
        print(f"wrote {SPLIT}")
        return
    folders = [d.resolve() for d in (args.data or [DEFAULT_DATA])]
    report = [f"# bench/run real\n\n{environment(args)}\n"]
    for k, folder in enumerate(folders):
        name = folder.name if [f.name for f in folders].count(folder.name) == 1 else f"{folder.name}-{k}"
        out = OUT / name
        out.mkdir(parents=True, exist_ok=True)
        photos = load_set(folder)
        assign_split(photos, folder)
        print(f"{folder}: {len(photos)} photos ({sum(p['hard'] for p in photos)} in hard/)", flush=True)
        entries = run_docam(args, photos, out)
        rows = score(photos, entries, run_detect_timing(args, photos, out), run_recipe(args, photos))
        write_rows(rows, out / "photos.csv")
        if args.draw:
            draw(photos, rows, out / "draw")
        top = [r for r in rows if r["split"] != "hard"]
        d, c = [r["docam_ji"] for r in top], [r["recipe_ji"] for r in top]
        headline = (f"{len(top)} photos with all corners visible: docam mean JI {np.mean(d):.3f}, "
                    f"{share(d, 0.95)} at JI ≥ 0.95; recipe {np.mean(c):.3f}, {share(c, 0.95)}")
        report += [f"## {name} ({folder})\n", headline + "\n",
                   "### Per source: docam against the OpenCV recipe\n", source_table(rows) + "\n",
                   "- JI: Jaccard index of the detected and the true quadrilateral in the image plane; a photo "
                   "where the tool finds no page counts as 0.",
                   "- time: the detection alone, decoded image to corners, in the thread's CPU time (what a shared "
                   "machine's load changes least), median over the photos: docam's detect_page (docam-bench-detect) "
                   "and the recipe's; decoding excluded.",
                   "- " + page_frame_line(rows) + "\n",
                   "### Detection time on one thread\n", time_table(rows) + "\n",
                   "### docam: JI against confidence\n", confidence_table(rows) + "\n", confidence_target(rows) + "\n",
                   "### docam: aspect error on a4 / letter pages\n", aspect_table(rows) + "\n",
                   "- aspect: the report's `aspect` (as written, snapped to a paper size within 2 %); measured: "
                   "its `measured_aspect` (before snapping); both against the paper's true shape, orientation-free.\n",
                   "### The 10 worst photos (docam JI)\n", worst_table(rows) + "\n",
                   f"Per-photo rows: {(out / 'photos.csv').relative_to(ROOT)} (and .json with the corners)"
                   + (f"; drawings: {(out / 'draw').relative_to(ROOT)}/" if args.draw else "") + "\n"]
    text = "\n".join(report)
    print("\n" + text)
    (OUT / "real.md").write_text(text)


if __name__ == "__main__":
    main()
