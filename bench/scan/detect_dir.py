"""docam's detector on folders of generated scenes (a development check beside bench/run scan).

usage: bench/.venv/bin/python bench/scan/detect_dir.py BIN OUT_JSON SCENES_DIR... \\
           [--only substr,...] [--compare BASE_JSON] [--draws N]

Each SCENES_DIR holds docam-scenes output (photo + truth JSON), e.g. from
`docam-scenes batch --out DIR --seed 250000 --count 120 --category clutter,combined`.
Runs BIN (docam-bench-detect, one thread; two folders at a time) over every scene, writes one row
per scene to OUT_JSON and prints, per category, the mean JI, the scenes below 0.95 and below 0.6,
and the chance that a draw of 12 of its scenes (the bench's count per category) has a mean JI of
at least 0.95 (the issue's floor), by resampling the folder's scenes with replacement (--draws,
default 20000); then the chance that every category does, and the scenes below 0.95.
With --compare, a paired comparison against an earlier OUT_JSON on the scenes both hold: scenes
better or worse by more than 0.02, the mean difference and its standard error. JI as in scan.py
(score_detect)."""
import argparse, collections, concurrent.futures, glob, importlib.util, json, math, os, random, subprocess, sys

spec = importlib.util.spec_from_file_location("scan", os.path.join(os.path.dirname(os.path.abspath(__file__)), "scan.py"))
scan = importlib.util.module_from_spec(spec); spec.loader.exec_module(scan)
FLOOR, PER_CATEGORY = 0.95, 12


def run_dir(binary, sdir, only, out):
    truths = []
    for j in sorted(glob.glob(os.path.join(sdir, "*.json"))):
        t = json.load(open(j)); t["path"] = os.path.join(sdir, t["file"]["name"])
        if not only or any(o in t["file"]["name"] for o in only):
            truths.append(t)
    tag = f"{out}.{os.path.basename(os.path.normpath(sdir))}"
    open(tag + ".list", "w").write("".join(t["path"] + "\n" for t in truths))
    r = subprocess.run([binary, "--list", tag + ".list", "--output", tag + ".raw", "--repeat", "0"],
                       capture_output=True, text=True, env={**os.environ, "RAYON_NUM_THREADS": "1"})
    if r.returncode:
        sys.exit(f"{sdir}: {r.stderr}")
    entries = json.load(open(tag + ".raw"))
    os.remove(tag + ".list"); os.remove(tag + ".raw")
    rows = scan.score_detect(entries, truths)
    for row, t in zip(rows, truths):
        row["path"] = t["path"]
    return rows


def floor_chance(jis, draws, rng):
    hits = sum(sum(rng.choice(jis) for _ in range(PER_CATEGORY)) / PER_CATEGORY >= FLOOR for _ in range(draws))
    return hits / draws


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary"); ap.add_argument("out"); ap.add_argument("dirs", nargs="+")
    ap.add_argument("--only", type=lambda s: s.split(","))
    ap.add_argument("--compare"); ap.add_argument("--draws", type=int, default=20000)
    a = ap.parse_args()
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        rows = [r for rs in pool.map(lambda d: run_dir(a.binary, d, a.only, a.out), a.dirs) for r in rs]
    json.dump(rows, open(a.out, "w"), indent=1)
    by = collections.defaultdict(list)
    for x in rows:
        by[x["category"]].append(x["ji"])
    allji = [x["ji"] for x in rows]
    print(f"ALL {len(rows)} scenes: mean JI {sum(allji) / len(allji):.4f}, >= 0.95 {100 * sum(j >= FLOOR for j in allji) / len(allji):.1f}%")
    rng, every = random.Random(1), 1.0
    for c, js in sorted(by.items()):
        p = floor_chance(js, a.draws, rng); every *= p
        print(f"  {c:14s} n={len(js):4d} mean {sum(js) / len(js):.4f}  < 0.95: {sum(j < FLOOR for j in js):3d}"
              f"  < 0.6: {sum(j < 0.6 for j in js):3d}  P(mean of {PER_CATEGORY} >= {FLOOR}) {p:.3f}")
    print(f"  P(every category's mean of {PER_CATEGORY} >= {FLOOR}) {every:.3f}")
    for x in sorted(rows, key=lambda x: x["ji"]):
        if x["ji"] < FLOOR:
            print(f"  FAIL {x['path']:48s} JI {x['ji']:.3f} conf {x['confidence'] or 0:.2f} {','.join(x['conditions'])}")
    if a.compare:
        base = {r["path"]: r for r in json.load(open(a.compare))}
        pairs = [(base[r["path"]], r) for r in rows if r["path"] in base]
        d = [n["ji"] - o["ji"] for o, n in pairs]
        mean = sum(d) / len(d)
        se = math.sqrt(sum((x - mean) ** 2 for x in d) / max(len(d) - 1, 1) / len(d))
        fails = [sum(p[k]["ji"] < FLOOR for p in pairs) for k in (0, 1)]
        moved = [(n["ji"] - o["ji"], o, n) for o, n in pairs if abs(n["ji"] - o["ji"]) > 0.02]
        print(f"against {a.compare}: {len(pairs)} scenes, {sum(m[0] > 0 for m in moved)} better, "
              f"{sum(m[0] < 0 for m in moved)} worse, below 0.95 {fails[0]} -> {fails[1]}, "
              f"mean difference {mean:+.4f} (SE {se:.4f})")
        for diff, o, n in sorted(moved, key=lambda m: -m[0]):
            print(f"  {'+' if diff > 0 else '-'} {n['path']:48s} {o['ji']:.3f} -> {n['ji']:.3f}")


if __name__ == "__main__":
    main()
