"""docam's detector on any folder of generated scenes (a development check beside bench/run scan).

usage: bench/.venv/bin/python bench/scan/detect_dir.py target/release/docam-bench-detect \
           SCENES_DIR OUT_JSON [--only substr,...]
SCENES_DIR holds docam-scenes output (photo + truth JSON), e.g. from
`docam-scenes batch --out DIR --seed 7000 --count 140 --category hard --size 1600x1200`.
Runs docam-bench-detect (one thread) over every scene and prints the mean JI, the share with
JI >= 0.95 per category, and the scenes below 0.95. JI as in scan.py (score_detect)."""
import json, os, subprocess, sys, glob, importlib.util, collections
spec = importlib.util.spec_from_file_location("scan", os.path.join(os.path.dirname(os.path.abspath(__file__)), "scan.py"))
scan = importlib.util.module_from_spec(spec); spec.loader.exec_module(scan)
binary, sdir, out = sys.argv[1:4]
only = sys.argv[5].split(",") if len(sys.argv) > 5 and sys.argv[4] == "--only" else None
truths = []
for j in sorted(glob.glob(os.path.join(sdir, "*.json"))):
    t = json.load(open(j)); t["path"] = os.path.join(sdir, t["file"]["name"])
    if only and not any(o in t["file"]["name"] for o in only): continue
    truths.append(t)
lst = out + ".list"; open(lst, "w").write("".join(t["path"] + "\n" for t in truths))
r = subprocess.run([binary, "--list", lst, "--output", out], capture_output=True, text=True,
                   env={**os.environ, "RAYON_NUM_THREADS": "1"})
if r.returncode: sys.exit(r.stderr)
entries = json.load(open(out))
rows = scan.score_detect(entries, truths)
by = collections.defaultdict(list)
for x in rows: by[x["category"]].append(x)
allji = [x["ji"] for x in rows]
print(f"ALL {len(rows)} scenes: mean JI {sum(allji)/len(allji):.4f}, >=0.95 {100*sum(j>=0.95 for j in allji)/len(allji):.1f}%")
for c, xs in sorted(by.items()):
    js = [x["ji"] for x in xs]
    print(f"  {c:14s} n={len(xs):3d} mean {sum(js)/len(js):.4f}  >=0.95 {sum(j>=0.95 for j in js)}/{len(js)}")
for x in rows:
    if x["ji"] < 0.95:
        print(f"  FAIL {x['scene']:28s} JI {x['ji']:.3f} conf {x['confidence'] or 0:.2f} {x['conditions']}")
