"""bench/run pdf: docam's searchable PDFs against OCRmyPDF's on the same rectified pages: word
recall through pdftotext against the printed text, size per page, time per page. See
bench/pdf/README.md.

    python pdf.py --docam BIN --bench-ocr BIN --ocrmypdf BIN [--count N] [--seed S] [--keep]
"""

import argparse
import collections
import json
import os
import shutil
import subprocess
import time

MODES = ("color", "gray", "bw")
DPI = 300


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True)


def timed(cmd):
    t0 = time.perf_counter()
    run(cmd)
    return time.perf_counter() - t0


def recall(truth, text):
    """The share of the truth's words found in the text, each as often as it occurs."""
    t, o = collections.Counter(truth.split()), collections.Counter(text.split())
    return sum((t & o).values()) / sum(t.values())


def pdftotext(path):
    return run(["pdftotext", path, "-"]).stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--docam", required=True)
    ap.add_argument("--bench-ocr", required=True)
    ap.add_argument("--ocrmypdf", required=True)
    ap.add_argument("--count", type=int, default=2)
    ap.add_argument("--seed", type=int, default=4000)
    ap.add_argument("--max-page-kb", type=int, default=600, help="the colour page's size target")
    ap.add_argument("--work", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "out", "pdf"))
    ap.add_argument("--keep", action="store_true", help="reuse the scenes in the work folder")
    a = ap.parse_args()

    work = os.path.abspath(a.work)
    if not a.keep and os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work, exist_ok=True)
    if not any(f.endswith(".flat.png") for f in os.listdir(work)):
        print(f"generating {a.count} scenes (4000x3000) ...", flush=True)
        run([a.bench_ocr, "scenes", "--out", work, "--count", str(a.count), "--seed", str(a.seed)])
    stems = sorted(f[: -len(".flat.png")] for f in os.listdir(work) if f.endswith(".flat.png"))

    rows = collections.defaultdict(list)
    for stem in stems:
        truth = open(os.path.join(work, stem + ".txt")).read()
        photo = os.path.join(work, json.load(open(os.path.join(work, stem + ".json")))["file"]["name"])
        for mode in MODES:
            base = os.path.join(work, f"{stem}.{mode}")
            png = base + ".png"
            # The rectified page both tools start from.
            run([a.docam, "scan", photo, "-o", png, "--mode", mode])
            t_tess = timed(["tesseract", png, base + ".tess", "--dpi", str(DPI), "-l", "eng"])
            r_tess = recall(truth, open(base + ".tess.txt").read())
            t_plain = timed([a.docam, "scan", photo, "-o", base + ".plain.pdf", "--mode", mode])
            variants = [("docam", [])]
            if mode != "bw":
                variants.append((f"docam --max-page-kb {a.max_page_kb}", ["--max-page-kb", str(a.max_page_kb)]))
            for name, extra in variants:
                out = base + (".docam.pdf" if not extra else ".docam-kb.pdf")
                t = timed([a.docam, "scan", photo, "-o", out, "--mode", mode, "--ocr", *extra])
                rows[(mode, name)].append({
                    "scene": stem, "kb": os.path.getsize(out) / 1000, "s": t,
                    "recall": recall(truth, pdftotext(out)), "tesseract_recall": r_tess,
                    "ocr_added_s": t - t_plain, "tesseract_s": t_tess,
                })
            out = base + ".ocrmypdf.pdf"
            t = timed([a.ocrmypdf, "-q", "--image-dpi", str(DPI), png, out])
            rows[(mode, "ocrmypdf")].append({
                "scene": stem, "kb": os.path.getsize(out) / 1000, "s": t,
                "recall": recall(truth, pdftotext(out)), "tesseract_recall": r_tess,
            })
            print(f"{stem} {mode}: done", flush=True)

    mean = lambda rs, k: sum(r[k] for r in rs) / len(rs)  # noqa: E731
    lines = [
        f"{len(stems)} scenes ({', '.join(stems)}); recall: printed words found by pdftotext; "
        "time: docam from the photo (detection, rectification, OCR, PDF), OCRmyPDF from docam's PNG of the page",
        "",
        "| mode | writer | KB / page | s / page | recall | Tesseract on the PNG | size vs OCRmyPDF | time vs OCRmyPDF |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for mode in MODES:
        ref = rows[(mode, "ocrmypdf")]
        for (m, name), rs in rows.items():
            if m != mode:
                continue
            lines.append(
                f"| {mode} | {name} | {mean(rs, 'kb'):.0f} | {mean(rs, 's'):.1f} | {mean(rs, 'recall'):.4f} | "
                f"{mean(rs, 'tesseract_recall'):.4f} | {mean(rs, 'kb') / mean(ref, 'kb'):.3f} | "
                f"{mean(rs, 's') / mean(ref, 's'):.3f} |"
            )
    lines += ["", "| mode | docam's added time with --ocr / Tesseract's own time on the PNG |", "|---|---|"]
    for mode in MODES:
        rs = rows[(mode, "docam")]
        lines.append(f"| {mode} | {mean(rs, 'ocr_added_s') / mean(rs, 'tesseract_s'):.3f} |")
    table = "\n".join(lines)
    print(table)
    with open(os.path.join(work, "..", "pdf.md"), "w") as f:
        f.write(table + "\n")
    with open(os.path.join(work, "results.json"), "w") as f:
        json.dump({f"{m}/{n}": rs for (m, n), rs in rows.items()}, f, indent=1)


if __name__ == "__main__":
    main()
