"""The Python binding against the library it wraps, in one run (bench/run python).

1. Overhead: a 12 MP JPEG (4000 × 3000, an A4 page, from the scene generator with the seeds of
   bench/scan's end-to-end case) scanned with the default options by docam-bench-scan (the
   library: decode + docam::scan::scan, timed in its process) and by docam.scan(path) (timed in
   this process), alternately, --repeats times --rounds scans each; the medians and their ratio.
2. Threads: the same photo scanned twice with threads=1, one scan after the other and on two
   Python threads at once; the medians over --repeats and the speedup.
"""

import argparse
import json
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import docam

OUT = Path(__file__).resolve().parents[1] / "out" / "python"


def photo_12mp(scenes: str) -> Path:
    done = OUT / "done"
    if not done.exists():
        subprocess.run([scenes, "batch", "--out", str(OUT), "--count", "8", "--seed", "900",
                        "--size", "4000x3000", "--category", "clean"], check=True,
                       stdout=subprocess.DEVNULL)
        done.write_text("")
    for truth in sorted(OUT.glob("*.json")):
        t = json.loads(truth.read_text())
        if t["file"]["format"] == "jpeg" and t["page"]["kind"].lower() == "a4":
            return OUT / t["file"]["name"]
    sys.exit("no 12 MP A4 JPEG among the scenes")


def library_ms(binary: str, photo: Path, rounds: int, threads: int) -> list[float]:
    out = subprocess.run([binary, str(photo), "--rounds", str(rounds), "--threads", str(threads)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["ms"]


def python_ms(photo: Path, rounds: int, threads: int) -> list[float]:
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        docam.scan(str(photo), threads=threads)
        times.append((time.perf_counter() - start) * 1e3)
    return times


def overhead(binary: str, photo: Path, rounds: int, repeats: int, threads: int) -> None:
    library_ms(binary, photo, 1, threads)  # warm-up: page cache, pools
    python_ms(photo, 1, threads)
    lib, py = [], []
    for _ in range(repeats):
        lib += library_ms(binary, photo, rounds, threads)
        py += python_ms(photo, rounds, threads)
    lib_median, py_median = statistics.median(lib), statistics.median(py)
    print(f"threads={threads}: library {lib_median:.1f} ms, docam.scan {py_median:.1f} ms "
          f"(median of {len(lib)} each); binding / library = {py_median / lib_median:.3f} "
          f"(overhead {100 * (py_median / lib_median - 1):+.1f} %)")


def two_threads(photo: Path, repeats: int) -> None:
    data = photo.read_bytes()

    def one():
        docam.scan(data, threads=1)

    one()
    sequential, concurrent = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        one()
        one()
        sequential.append(time.perf_counter() - start)
        workers = [threading.Thread(target=one) for _ in range(2)]
        start = time.perf_counter()
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        concurrent.append(time.perf_counter() - start)
    s, c = statistics.median(sequential), statistics.median(concurrent)
    print(f"two scans with threads=1: one after the other {s:.2f} s, on two Python threads "
          f"{c:.2f} s (median of {repeats}); speedup {s / c:.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--library", required=True, help="docam-bench-scan")
    parser.add_argument("--docam-scenes", required=True, help="the scene generator")
    parser.add_argument("--rounds", type=int, default=3, help="scans per alternation")
    parser.add_argument("--repeats", type=int, default=3, help="alternations")
    args = parser.parse_args()
    photo = photo_12mp(args.docam_scenes)
    print(f"photo: {photo.name} (4000 × 3000)")
    for threads in (0, 1):
        overhead(args.library, photo, args.rounds, args.repeats, threads)
    two_threads(photo, args.repeats)


if __name__ == "__main__":
    main()
