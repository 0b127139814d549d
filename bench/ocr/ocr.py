"""bench/run ocr: the character error rate of Tesseract on docam's output, on the OpenCV
tutorial recipe's output, and on the clean page, plus PSNR / SSIM of the outputs against the clean
page. See bench/ocr/README.md.

    python ocr.py --docam BIN --bench-ocr BIN [--count N] [--seed S] [--psm N] [--keep]
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scan"))
import recipe  # noqa: E402

VARIANTS = [
    ("clean", "the clean flat page (render_flat, 300 dpi)"),
    ("docam", "docam scan (default: detection, --mode color)"),
    ("docam-bw", "docam scan --mode bw"),
    ("recipe", "OpenCV recipe: detect, warpPerspective at the tutorial's size"),
    ("recipe-thresh", "OpenCV recipe + adaptiveThreshold (Gaussian, 11, 2)"),
]


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def rot_to_upright(img, k):
    """The output whose top-left corner is the printed corner k (0 TL, 1 TR, 2 BR, 3 BL, the
    corners following clockwise), turned upright."""
    return np.ascontiguousarray(np.rot90(img, (4 - k) % 4))


def nearest_corner(point, corners):
    d = [np.hypot(point[0] - c[0], point[1] - c[1]) for c in corners]
    return int(np.argmin(d)), float(min(d))


def luma(img):
    return img if img.ndim == 2 else cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)


def inner(img):
    """Without a border of 2 % of each side (the warp blends the desk into the outermost pixels)."""
    h, w = img.shape[:2]
    my, mx = h // 50, w // 50
    return img[my:h - my, mx:w - mx]


def psnr(a, b):
    a, b = inner(a).astype(np.float64), inner(b).astype(np.float64)
    mse = np.mean((a - b) ** 2)
    return float(10 * np.log10(255.0 ** 2 / max(mse, 1e-12)))


def ssim(a, b):
    """SSIM (Wang et al. 2004) on the luma: Gaussian window sigma 1.5 (11 x 11), K1 0.01, K2 0.03."""
    a, b = inner(luma(a)).astype(np.float64), inner(luma(b)).astype(np.float64)
    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    blur = lambda x: cv2.GaussianBlur(x, (11, 11), 1.5)  # noqa: E731
    ma, mb = blur(a), blur(b)
    va, vb, cov = blur(a * a) - ma * ma, blur(b * b) - mb * mb, blur(a * b) - ma * mb
    s = ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2))
    return float(s.mean())


def same_size(img, ref):
    h, w = ref.shape[:2]
    if img.shape[:2] == (h, w):
        return img
    return cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA)


def tesseract(path, psm):
    out = run(["tesseract", path, "stdout", "--psm", str(psm), "-l", "eng"])
    return out.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--docam", required=True)
    ap.add_argument("--bench-ocr", required=True)
    ap.add_argument("--count", type=int, default=8)
    ap.add_argument("--seed", type=int, default=4000)
    ap.add_argument("--psm", type=int, default=4, help="Tesseract page segmentation mode (4: one column of lines)")
    ap.add_argument("--work", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "out", "ocr"))
    ap.add_argument("--keep", action="store_true", help="reuse scenes already in the work folder")
    a = ap.parse_args()

    work = os.path.abspath(a.work)
    if not a.keep and os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work, exist_ok=True)
    t0 = time.time()
    if not a.keep or not any(f.endswith(".flat.png") for f in os.listdir(work)):
        print(f"generating {a.count} scenes (4000x3000, shading and a shadow) ...", flush=True)
        print(run([a.bench_ocr, "scenes", "--out", work, "--count", str(a.count), "--seed", str(a.seed)]).stdout, end="")
    stems = sorted(f[: -len(".flat.png")] for f in os.listdir(work) if f.endswith(".flat.png"))

    rows = []
    for stem in stems:
        with open(os.path.join(work, stem + ".json")) as f:
            truth = json.load(f)
        photo = os.path.join(work, truth["file"]["name"])
        corners = truth["corners"]
        diag = np.hypot(truth["image"]["width"], truth["image"]["height"])
        flat = cv2.imread(os.path.join(work, stem + ".flat.png"), cv2.IMREAD_COLOR)
        outputs = {"clean": (flat, True)}
        upright = {}

        for name, mode in (("docam", "color"), ("docam-bw", "bw")):
            out_png = os.path.join(work, f"{stem}.{name}.png")
            report = os.path.join(work, f"{stem}.{name}.report.json")
            try:
                run([a.docam, "scan", photo, "-o", out_png, "--mode", mode, "--report", report, "--overwrite"])
                with open(report) as f:
                    rep = json.load(f)[0]
                # The output's top-left corner (the page may have been turned upright: --orient).
                top_left = rep["corners"][rep["output"].get("top_left_corner", 0)]
                k, dist = nearest_corner(top_left, corners)
                img = cv2.imread(out_png, cv2.IMREAD_UNCHANGED)
                outputs[name] = (rot_to_upright(img, k), dist < 0.02 * diag)
                upright[name] = k == 0
            except subprocess.CalledProcessError as e:
                print(f"{stem}: docam --mode {mode} failed: {e.stderr.strip()}", flush=True)
                outputs[name] = (None, False)

        image = cv2.imread(photo, cv2.IMREAD_COLOR)
        quad = recipe.detect(image)
        if quad is None:
            outputs["recipe"] = outputs["recipe-thresh"] = (None, False)
        else:
            w, h = recipe.output_size(quad)
            ow, oh = int(round(w)), int(round(h))
            dst = np.array([[0, 0], [ow - 1, 0], [ow - 1, oh - 1], [0, oh - 1]], dtype=np.float32)
            m = cv2.getPerspectiveTransform(quad.astype(np.float32), dst)
            warped = cv2.warpPerspective(image, m, (ow, oh), flags=cv2.INTER_LINEAR)
            k, dist = nearest_corner(quad[0], corners)
            ok = dist < 0.02 * diag
            warped = rot_to_upright(warped, k)
            thresh = cv2.adaptiveThreshold(luma(warped), 255, cv2.ADAPTIVE_THRESH_GAUSSIAN_C, cv2.THRESH_BINARY, 11, 2)
            outputs["recipe"] = (warped, ok)
            outputs["recipe-thresh"] = (thresh, ok)

        truth_txt = os.path.join(work, stem + ".txt")
        row = {"scene": stem, "page": truth["page"]["kind"]}
        for name, _ in VARIANTS:
            img, ok = outputs[name]
            entry = {"found": bool(ok and img is not None)}
            if name in upright:
                entry["upright_as_written"] = upright[name]
            if img is not None:
                path = os.path.join(work, f"{stem}.{name}.upright.png")
                cv2.imwrite(path, img)
                text = tesseract(path, a.psm)
                ocr_txt = os.path.join(work, f"{stem}.{name}.ocr.txt")
                with open(ocr_txt, "w") as f:
                    f.write(text)
                c = json.loads(run([a.bench_ocr, "cer", truth_txt, ocr_txt]).stdout)
                entry["cer"] = c["distance"] / max(c["length"], 1)
                if name != "clean" and ok:
                    ref = flat if img.ndim == 3 else luma(flat)
                    sized = same_size(img, ref)
                    entry["psnr"] = psnr(sized, ref)
                    entry["ssim"] = ssim(sized, ref)
            else:
                entry["cer"] = 1.0
            row[name] = entry
        rows.append(row)
        print(f"{stem} ({row['page']}): " + ", ".join(
            f"{n} CER {row[n]['cer']:.3f}" + (f" PSNR {row[n]['psnr']:.1f} SSIM {row[n]['ssim']:.3f}" if "psnr" in row[n] else "")
            for n, _ in VARIANTS), flush=True)

    lines = [f"# bench/run ocr: {len(rows)} scenes (seeds from {a.seed}), tesseract --psm {a.psm}", "",
             "| output | mean CER | median CER | pages found | mean PSNR (dB) | mean SSIM |", "|---|---|---|---|---|---|"]
    for name, desc in VARIANTS:
        cers = [r[name]["cer"] for r in rows]
        found = sum(r[name]["found"] for r in rows) if name != "clean" else len(rows)
        ps = [r[name]["psnr"] for r in rows if "psnr" in r[name]]
        ss = [r[name]["ssim"] for r in rows if "ssim" in r[name]]
        fmt = lambda v, f: (f.format(np.mean(v)) if v else "–")  # noqa: E731
        lines.append(f"| {name}: {desc} | {np.mean(cers):.4f} | {np.median(cers):.4f} | {found}/{len(rows)} | "
                     f"{fmt(ps, '{:.2f}')} | {fmt(ss, '{:.4f}')} |")
    lines += ["", f"CER: Levenshtein distance / ground-truth length, whitespace runs made one space; a page not"
              " produced counts 1. PSNR over all channels (luma for bw outputs), SSIM on the luma, both"
              " against the clean page without a 2 % border; only pages whose detected corners lie within"
              f" 2 % of the image diagonal of the truth. docam's outputs already upright as written (--orient"
              f" auto): {sum(r['docam'].get('upright_as_written', False) for r in rows)}/{len(rows)} (color),"
              f" {sum(r['docam-bw'].get('upright_as_written', False) for r in rows)}/{len(rows)} (bw)."
              f" {time.time() - t0:.0f} s."]
    table = "\n".join(lines)
    print()
    print(table)
    with open(os.path.join(work, "..", "ocr.md"), "w") as f:
        f.write(table + "\n")
    with open(os.path.join(work, "results.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
