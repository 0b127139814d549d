"""The Ray example's throughput on 2 workers against 1 (bench/run python --ray).

40 photos from the scene generator (1600 × 1200, clean A4-and-other pages, seed 1000) are scanned
by examples/python/ray_batch.py's `run` into a fresh folder with 1 worker, then with 2, in one
local Ray session (3 CPUs: one per actor and one for the read tasks), --repeats times in turn;
the medians of the wall times (actors' start included, Ray's start not) and their ratio.
"""

import argparse
import importlib.util
import shutil
import statistics
import subprocess
import time
from pathlib import Path

import ray

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "bench" / "out" / "python-ray"
COUNT = 40


def example():
    spec = importlib.util.spec_from_file_location("ray_batch", ROOT / "examples/python/ray_batch.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def photos(scenes: str) -> Path:
    folder = OUT / "photos"
    if not (folder / "done").exists():
        shutil.rmtree(folder, ignore_errors=True)
        subprocess.run([scenes, "batch", "--out", str(folder), "--count", str(COUNT), "--seed", "1000",
                        "--size", "1600x1200", "--category", "clean"], check=True, stdout=subprocess.DEVNULL)
        (folder / "done").write_text("")
    return folder


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docam-scenes", required=True)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    batch = example()
    inputs = batch.list_inputs([str(photos(args.docam_scenes))])
    assert len(inputs) == COUNT, inputs
    ray.init(num_cpus=3, log_to_driver=False, include_dashboard=False)
    times = {1: [], 2: []}
    for _ in range(args.repeats):
        for workers in (1, 2):
            out = OUT / f"pages-{workers}"
            shutil.rmtree(out, ignore_errors=True)
            start = time.perf_counter()
            lines = batch.run(inputs, out, workers, {})
            times[workers].append(time.perf_counter() - start)
            failed = [line["input"] for line in lines if not line["ok"]]
            assert len(lines) == COUNT, f"{len(lines)} report lines for {COUNT} photos"
            if failed:
                print(f"  {workers} worker(s): failed {failed}")
    one, two = statistics.median(times[1]), statistics.median(times[2])
    print(f"{COUNT} photos: 1 worker {one:.1f} s ({COUNT / one:.2f} photos/s), 2 workers {two:.1f} s "
          f"({COUNT / two:.2f} photos/s), median of {args.repeats}; 2 / 1 workers throughput {one / two:.2f}x")


if __name__ == "__main__":
    main()
