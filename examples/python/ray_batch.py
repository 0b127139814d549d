"""Scan a folder of photos (or a list of URIs pyarrow can read) with Ray Data.

    python examples/python/ray_batch.py PHOTOS... --out DIR [--workers N] [--paper a4] ...

Each input is a photo file, a folder (its .jpg/.jpeg/.png files) or a URI pyarrow.fs reads
(s3://, gs://, hdfs://, file://). `ray.data.read_binary_files` reads them; `map_batches` runs
`Scanner`, a class that holds the scan options, on `--workers` actors of one CPU each, every scan
on one docam thread (`threads=1`), so that the actors, not docam's threads, fill the cores.

Out: the flat pages, `DIR/NAME-scan.png` (NAME the input's file name without its extension,
then a short digest of the input when two inputs share a name), and `DIR/report.jsonl`, one JSON
object per input: {"input", "ok", "page", "report"} for a scanned page ("report" is what
`docam scan --report` writes for it) or {"input", "ok": false, "error"}. A run appended to an
existing report skips the inputs it lists as scanned and tries the failed ones again. At the end
the failed inputs are named on stderr and the exit status is 1 if there were any.

The same work without Ray: `scan_one(path, data, out_dir, options)` is a plain function of one
input's path and bytes. With Dask, `dask.bag.from_sequence(pairs).starmap(scan_one,
out_dir=..., options=...)`; with Spark, `spark.read.format("binaryFile").load(folder)` and
`mapInPandas` over a function that calls `scan_one(row.path, row.content, ...)` per row (the
output folder then on storage every executor reaches).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import docam

PHOTO_SUFFIXES = (".jpg", ".jpeg", ".png")
REPORT = "report.jsonl"


def page_name(path: str, taken: set[str]) -> str:
    """The output name of an input: its stem, plus a digest of the whole path when the stem is
    already taken (photos of the same name in two folders)."""
    stem = Path(path.rstrip("/")).stem or "page"
    name = f"{stem}-scan.png"
    if name in taken:
        name = f"{stem}-{hashlib.sha1(path.encode()).hexdigest()[:8]}-scan.png"
    taken.add(name)
    return name


def scan_one(path: str, data: bytes, out_dir: str, page: str, options: dict[str, Any]) -> dict[str, Any]:
    """Scans one photo's bytes and writes its page to out_dir/page; the report line of it. Never
    raises for a bad photo: its error is the line."""
    try:
        scanned = docam.scan(data, threads=1, **options)
        target = Path(out_dir) / page
        scanned.save(target)
        report = scanned.report
        report["input"] = path
        return {"input": path, "ok": True, "page": str(target), "report": report}
    except (docam.DocamError, ValueError, OSError) as e:
        return {"input": path, "ok": False, "error": f"{type(e).__name__}: {e}"}


class Scanner:
    """The map_batches class: one per Ray actor, holding the output folder and the options."""

    def __init__(self, out_dir: str, options: dict[str, Any]):
        self.out_dir = out_dir
        self.options = options

    def __call__(self, batch: dict[str, Any]) -> dict[str, list]:
        lines = [
            scan_one(name, bytes(data), self.out_dir, page, self.options)
            for name, data, page in zip(batch["input"], batch["bytes"], batch["page"])
        ]
        return {"line": [json.dumps(line) for line in lines]}


def key(path: str) -> str:
    """A path without its URI scheme, as read_binary_files reports it."""
    return path.split("://", 1)[-1]


def list_inputs(items: list[str]) -> list[str]:
    """The photos of files, folders and URIs, in order, each once; local ones absolute."""
    import pyarrow.fs as pafs

    found: list[str] = []
    for item in items:
        if "://" in item:
            fs, root = pafs.FileSystem.from_uri(item)
            scheme = item.split("://", 1)[0] + "://"
        else:
            fs, root, scheme = pafs.LocalFileSystem(), str(Path(item).resolve()), ""
        info = fs.get_file_info(root)
        if info.type == pafs.FileType.Directory:
            entries = fs.get_file_info(pafs.FileSelector(root))
            found += sorted(scheme + e.path for e in entries if e.path.lower().endswith(PHOTO_SUFFIXES))
        elif info.type == pafs.FileType.File:
            found.append(scheme + root)
        else:
            raise SystemExit(f"error: {item}: no such file or folder")
    return list(dict.fromkeys(found))


def done_inputs(report: Path) -> tuple[set[str], set[str]]:
    """The inputs a previous report lists as scanned, and the page names it used."""
    done, pages = set(), set()
    if report.exists():
        for text in report.read_text().splitlines():
            line = json.loads(text)
            if line.get("ok"):
                done.add(line["input"])
                pages.add(Path(line["page"]).name)
    return done, pages


def run(inputs: list[str], out_dir: Path, workers: int, options: dict[str, Any], batch_size: int = 2) -> list[dict]:
    """Scans `inputs` not yet done into `out_dir` on `workers` Ray actors; the new report lines
    (also appended to out_dir/report.jsonl as they come)."""
    import ray

    out_dir.mkdir(parents=True, exist_ok=True)
    report = out_dir / REPORT
    done, taken = done_inputs(report)
    todo = [p for p in inputs if p not in done]
    if not todo:
        return []
    names = {key(p): p for p in todo}
    pages = {p: page_name(p, taken) for p in todo}

    def label(batch):
        batch["input"] = [names[key(p)] for p in batch["path"]]
        batch["page"] = [pages[p] for p in batch["input"]]
        return batch

    ds = ray.data.read_binary_files(todo, include_paths=True).map_batches(label)
    ds = ds.map_batches(
        Scanner,
        fn_constructor_kwargs={"out_dir": str(out_dir), "options": options},
        batch_size=batch_size,
        num_cpus=1,
        concurrency=workers,
    )
    lines = []
    with report.open("a") as out:
        for row in ds.iter_rows():
            out.write(row["line"] + "\n")
            out.flush()
            lines.append(json.loads(row["line"]))
    missing = set(todo) - {line["input"] for line in lines}
    if missing:
        raise RuntimeError(f"inputs with no report line: {sorted(missing)}")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("inputs", nargs="+", help="photos, folders of photos, or URIs")
    parser.add_argument("--out", required=True, type=Path, help="folder of the pages and report.jsonl")
    parser.add_argument("--workers", type=int, default=2, help="Ray actors (one CPU each)")
    parser.add_argument("--paper", default="auto")
    parser.add_argument("--dpi", type=float, default=300.0)
    parser.add_argument("--mode", default="color", choices=["color", "gray", "bw", "photo"])
    parser.add_argument("--orient", default="auto", choices=["auto", "none"])
    parser.add_argument("--address", help="a Ray cluster's address (default: a local Ray)")
    args = parser.parse_args()
    options = {"paper": args.paper, "dpi": args.dpi, "mode": args.mode, "orient": args.orient}

    import ray

    # A local Ray: a CPU for each actor and one for the tasks that read the files.
    ray.init(address=args.address, num_cpus=None if args.address else args.workers + 1, log_to_driver=False)
    lines = run(list_inputs(args.inputs), args.out, args.workers, options)
    failed = [line for line in lines if not line["ok"]]
    print(f"scanned {len(lines) - len(failed)} of {len(lines)} inputs into {args.out}")
    for line in failed:
        print(f"error: {line['input']}: {line['error']}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
