"""The long batch of issue 22 (see run): RSS flat over a 1000-photo `docam scan`, every input
accounted for, and a SIGKILL at a random point resumed by --skip-existing with every page once."""

import argparse
import json
import os
import random
import shutil
import struct
import subprocess
import threading
import time
import zlib
from pathlib import Path

# One photo in ten is corrupt (truncated or with bytes flipped), one in ten declares more pixels
# than docam reads (a 20000 x 20000 PNG header): the rest are copies of the sample page.
CORRUPT, TOO_LARGE = 3, 7
# Fast enough for 1000 photos: JPEG pages at 150 dpi (A4: 1240 x 1754 px).
SCAN_ARGS = ["--dpi", "150", "--format", "jpg", "--threads", "1"]


def too_large_png():
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", 20000, 20000, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"\0" * 64))


def make_photos(folder, count, sample, rng):
    """The photos and their kinds: good, corrupt, too_large."""
    folder.mkdir(parents=True)
    data = sample.read_bytes()
    kinds = []
    for k in range(count):
        kind = {CORRUPT: "corrupt", TOO_LARGE: "too_large"}.get(k % 10, "good")
        if kind == "good":
            path = folder / f"IMG_{k:04d}.jpg"
            os.link(sample, path)
        elif kind == "corrupt":
            path = folder / f"IMG_{k:04d}.jpg"
            if k % 20 == CORRUPT:
                path.write_bytes(data[: len(data) // 3])
            else:
                flipped = bytearray(data)
                for _ in range(200):
                    flipped[rng.randrange(600, len(flipped))] ^= 0xFF
                path.write_bytes(bytes(flipped))
        else:
            path = folder / f"IMG_{k:04d}.png"
            path.write_bytes(too_large_png())
        kinds.append((path.name, kind))
    return kinds


def status(pid):
    fields = {}
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            key, _, value = line.partition(":")
            if key in ("VmRSS", "VmHWM"):
                fields[key] = int(value.split()[0]) / 1024
    except FileNotFoundError:
        pass
    return fields


def run(docam, cwd, inputs, out, report, extra=(), kill_after=None):
    """Runs one batch; returns (exit code, {inputs done: (VmRSS, VmHWM) MiB}, seconds)."""
    cmd = [docam, "scan", *inputs, "-o", out, "--report", report, *SCAN_ARGS, *extra]
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    done = [0]
    memory = {}
    lock = threading.Lock()

    def count(stream, prefix):
        for line in stream:
            if not line.startswith(prefix):
                continue
            with lock:
                done[0] += 1
                s = status(proc.pid)
                if s:
                    memory[done[0]] = (s.get("VmRSS"), s.get("VmHWM"))
                if kill_after is not None and done[0] >= kill_after:
                    proc.kill()

    start = time.time()
    threads = [
        threading.Thread(target=count, args=(proc.stdout, "wrote ")),
        threading.Thread(target=count, args=(proc.stderr, "error: photos/")),
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return proc.wait(), memory, time.time() - start


def check(work, out, report, kinds):
    """Every input accounted for: a page per good photo, an error per bad one, nothing twice."""
    entries = json.loads((work / report).read_text())
    by_input = {Path(e["input"]).name: e for e in entries}
    problems = []
    if len(entries) != len(kinds) or len(by_input) != len(kinds):
        problems.append(f"{len(entries)} report entries for {len(kinds)} inputs")
    pages = sorted(p.name for p in (work / out).iterdir() if not p.name.startswith("."))
    hidden = [p.name for p in (work / out).iterdir() if p.name.startswith(".")]
    good = [name for name, kind in kinds if kind == "good"]
    expected = sorted(Path(name).stem + "-scan.jpg" for name in good)
    if pages != expected:
        problems.append(f"{len(pages)} pages, expected {len(expected)}; extra {sorted(set(pages) - set(expected))[:5]}")
    for name, kind in kinds:
        entry = by_input.get(name, {})
        if kind == "good" and "output" not in entry:
            problems.append(f"{name}: no page in the report: {entry}")
        if kind != "good" and "error" not in entry:
            problems.append(f"{name} ({kind}): no error in the report")
    for page in pages:
        data = (work / out / page).read_bytes()
        if not (data.startswith(b"\xff\xd8") and data.rstrip(b"\0").endswith(b"\xff\xd9")):
            problems.append(f"{page}: not a complete JPEG")
    errors = {}
    for name, kind in kinds:
        if kind != "good" and "error" in by_input.get(name, {}):
            errors.setdefault(kind, set()).add(by_input[name]["error"].split(":")[0][:60])
    return problems, len(pages), hidden, errors


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--docam", required=True)
    parser.add_argument("--sample", required=True, type=Path)
    parser.add_argument("--count", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=22)
    parser.add_argument("--work", type=Path, default=Path("/tmp/docam-bench-batch"))
    args = parser.parse_args()
    rng = random.Random(args.seed)
    shutil.rmtree(args.work, ignore_errors=True)
    kinds = make_photos(args.work / "photos", args.count, args.sample, rng)
    inputs = [f"photos/{name}" for name, _ in kinds]
    counts = {k: sum(1 for _, kind in kinds if kind == k) for k in ("good", "corrupt", "too_large")}
    print(f"{args.count} photos: {counts}")

    code, memory, seconds = run(args.docam, args.work, inputs, "out", "report.json")
    problems, pages, hidden, errors = check(args.work, "out", "report.json", kinds)
    marks = [n for n in (100, args.count // 2, args.count) if n in memory] or sorted(memory)[-1:]
    print(f"batch: exit {code}, {seconds:.0f} s, {pages} pages, hidden files {len(hidden)}")
    for n in marks:
        rss, hwm = memory[n]
        print(f"  after input {n}: RSS {rss:.1f} MiB, peak RSS {hwm:.1f} MiB")
    if 100 in memory and args.count in memory:
        print(f"  peak RSS {args.count} / 100: {memory[args.count][1] / memory[100][1]:.3f}")
    for kind, messages in errors.items():
        print(f"  {kind}: {sorted(messages)}")
    print("  all accounted for" if not problems else "  PROBLEMS:\n    " + "\n    ".join(problems[:20]))

    kill_at = rng.randrange(args.count // 5, args.count * 4 // 5)
    code, _, _ = run(args.docam, args.work, inputs, "out2", "report2.json", kill_after=kill_at)
    partial = sorted(p.name for p in (args.work / "out2").iterdir())
    print(f"killed (SIGKILL) after input {kill_at}: exit {code}, {len(partial)} files in out2, "
          f"report written: {(args.work / 'report2.json').exists()}")
    code, _, seconds = run(args.docam, args.work, inputs, "out2", "report2.json", extra=["--skip-existing"])
    problems, pages, hidden, _ = check(args.work, "out2", "report2.json", kinds)
    print(f"resumed with --skip-existing: exit {code}, {seconds:.0f} s, {pages} pages, hidden files {hidden}")
    print("  every page once, all accounted for" if not problems else "  PROBLEMS:\n    " + "\n    ".join(problems[:20]))


if __name__ == "__main__":
    main()
