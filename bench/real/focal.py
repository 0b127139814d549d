"""bench/real/focal.py: the focal length and the page's aspect from the true corners of real photos.
Per source, the median and p90 aspect error of `docam scan`'s `measured_aspect` when the annotated
corners are given (--corners-from), so that only K and the geometry are measured: with K from the
EXIF focal length where the photo has one (default options), per page with no K (the EXIF removed:
the page's vanishing points and the prior), and --same-camera over the batches of one camera.
Standard library only. See bench/real/README.md, "Focal length and aspect from true corners"."""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
DEFAULT_DATA = ROOT.parent / "shared" / "data" / "real-docs"
DEFAULT_DOCAM = ROOT / "target" / "release" / "docam"
# The true shape (long side / short side) of the papers measured, as bench/real/real.py's PAPER_ASPECT.
PAPER_ASPECT = {"a4": 297.0 / 210.0, "letter": 11.0 / 8.5}


def aspect_error(measured, true):
    """|shape(measured) / shape(true) - 1|, shape = long / short side (bench/geometry.py's aspect_error)."""
    shape = lambda a: max(a, 1.0 / a)  # noqa: E731
    return abs(shape(measured) / shape(true) - 1.0)


def pct(values, p):
    """The p-quantile by the nearest rank, as the Rust benches' percentile."""
    v = sorted(values)
    return v[round((len(v) - 1) * p)]


def strip_exif(src, dst):
    """A copy of a JPEG without its APP1 (EXIF/XMP) segments; other files are copied as they are."""
    data = src.read_bytes()
    if data[:2] != b"\xff\xd8":
        dst.write_bytes(data)
        return
    out, i = bytearray(data[:2]), 2
    while i + 4 <= len(data) and data[i] == 0xFF:
        marker, length = data[i + 1], int.from_bytes(data[i + 2:i + 4], "big")
        if marker == 0xDA:  # start of scan: the rest is entropy-coded data
            break
        if marker != 0xE1:
            out += data[i:i + 2 + length]
        i += 2 + length
    out += data[i:]
    dst.write_bytes(bytes(out))


def scan(docam, photos, table, extra, work):
    """Runs docam scan on the photos with the corners of `table`; returns {photo path: report entry}."""
    corners = work / f"corners-{len(list(work.iterdir()))}.json"
    corners.write_text(json.dumps({str(p): c for p, c in table.items()}))
    report = work / "report.json"
    cmd = [str(docam), "scan", *map(str, photos), "--corners-from", str(corners), "-o", str(work / "pages"),
           "--mode", "photo", "--orient", "none", "--report", str(report), *extra]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if not report.exists():
        sys.exit(f"docam scan failed: {r.stderr}")
    return {e["input"]: e for e in json.loads(report.read_text())}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--data", type=Path, default=DEFAULT_DATA)
    ap.add_argument("--docam", type=Path, default=DEFAULT_DOCAM)
    ap.add_argument("--flat", action="store_true", help="only pages whose flatness class is flat")
    args = ap.parse_args()
    if not args.data.is_dir():
        sys.exit(f"{args.data}: no such folder (the development set lives beside the repository, "
                 "not in it; give --data DIR, e.g. --data data/real-docs)")

    photos = []
    for j in sorted(args.data.glob("*.json")):
        t = json.loads(j.read_text())
        if not isinstance(t, dict) or t.get("paper") not in PAPER_ASPECT:
            continue
        if args.flat and t.get("flatness", {}).get("class") != "flat":
            continue
        photos.append({"name": j.stem, "path": args.data / t["image"], "truth": t})

    rows = {}  # (source, method) -> errors
    focal = {}  # (source, method) -> focal lengths reported
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        bare = work / "no-exif"
        bare.mkdir()
        by_source = {}
        for p in photos:
            by_source.setdefault(p["name"].split("_", 1)[0], []).append(p)
        for src, group in by_source.items():
            truth = {p["path"]: PAPER_ASPECT[p["truth"]["paper"]] for p in group}
            table = {p["path"]: p["truth"]["corners"] for p in group}
            # batches of one camera: SmartDoc 2015 ch1 is one tablet (all frames), and per background
            batches = {}
            if src == "sd15":
                batches["same camera, all"] = [[p["path"] for p in group]]
                per_bg = {}
                for p in group:
                    per_bg.setdefault(p["name"].split("_")[1], []).append(p["path"])
                batches["same camera, per background"] = list(per_bg.values())
            methods = {"exif or page": [[p["path"] for p in group]]}
            for label, runs in [("exif or page", methods["exif or page"])]:
                for run in runs:
                    for path, e in scan(args.docam, run, table, [], work).items():
                        rows.setdefault((src, label), []).append(aspect_error(e["measured_aspect"], truth[Path(path)]))
                        focal.setdefault((src, label), []).append(e["focal"]["source"])
            # per page with no K: the EXIF removed
            stripped = {}
            for p in group:
                dst = bare / p["path"].name
                strip_exif(p["path"], dst)
                stripped[dst] = p["path"]
            bare_table = {d: table[s] for d, s in stripped.items()}
            for path, e in scan(args.docam, list(stripped), bare_table, [], work).items():
                rows.setdefault((src, "no K, per page"), []).append(
                    aspect_error(e["measured_aspect"], truth[stripped[Path(path)]]))
                focal.setdefault((src, "no K, per page"), []).append(e["focal"]["source"])
            for label, runs in batches.items():
                for run in runs:
                    for path, e in scan(args.docam, run, table, ["--same-camera"], work).items():
                        rows.setdefault((src, label), []).append(aspect_error(e["measured_aspect"], truth[Path(path)]))
                        focal.setdefault((src, label), []).append(f"{e['focal']['px']:.0f}")

    pooled = {}
    for (src, label), errors in rows.items():
        if not label.startswith("same camera"):
            pooled.setdefault(("all", label), []).extend(errors)
            focal.setdefault(("all", label), []).extend(focal[(src, label)])
    rows.update(pooled)

    print(f"docam {args.docam}; data {args.data}{' (flat pages only)' if args.flat else ''}")
    print("| source | K | pages | aspect error median | p90 | focal sources / px |")
    print("|---|---|---|---|---|---|")
    for (src, label), errors in rows.items():
        counts = {}
        for s in focal[(src, label)]:
            counts[s] = counts.get(s, 0) + 1
        fs = ", ".join(f"{k} ×{v}" if v > 1 else k for k, v in sorted(counts.items()))
        print(f"| {src} | {label} | {len(errors)} | {100 * statistics.median(errors):.2f} % | "
              f"{100 * pct(errors, 0.9):.2f} % | {fs} |")


if __name__ == "__main__":
    main()
