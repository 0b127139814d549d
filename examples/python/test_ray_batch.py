"""ray_batch.py on a local Ray with 2 workers and 40 photos: every input scanned or named as
failed, none lost, and a second run resumes past what is done. Opt-in (`./test --ray`), since it
installs Ray."""

import importlib.util
import json
from pathlib import Path

import cv2
import numpy as np
import pytest
import ray

import docam

HERE = Path(__file__).resolve().parent
SAMPLE = HERE.parents[1] / "examples" / "sample-page.jpg"
BAD = {"photo37.jpg": "truncated", "photo38.jpg": "not an image", "photo39.png": "no page found"}


def load_example():
    spec = importlib.util.spec_from_file_location("ray_batch", HERE / "ray_batch.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def make_photos(folder: Path) -> None:
    """37 views of the sample page (turned, mirrored, re-encoded) and three bad inputs."""
    bgr = cv2.cvtColor(docam.read_image(SAMPLE), cv2.COLOR_RGB2BGR)
    views = [bgr, bgr[::-1, ::-1], cv2.flip(bgr, 1), cv2.flip(bgr, 0)]
    for k in range(37):
        view = np.ascontiguousarray(views[k % 4])
        cv2.imwrite(str(folder / f"photo{k:02d}.jpg"), view, [cv2.IMWRITE_JPEG_QUALITY, 85 + k % 10])
    (folder / "photo37.jpg").write_bytes((folder / "photo00.jpg").read_bytes()[:5000])
    (folder / "photo38.jpg").write_text("not a photo")
    cv2.imwrite(str(folder / "photo39.png"), np.full((600, 800, 3), 90, np.uint8))


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=3, log_to_driver=False, include_dashboard=False)
    yield
    ray.shutdown()


def test_forty_photos_on_two_workers_then_resume(tmp_path, local_ray):
    example = load_example()
    photos, out = tmp_path / "in", tmp_path / "out"
    photos.mkdir()
    make_photos(photos)
    inputs = example.list_inputs([str(photos)])
    assert len(inputs) == 40

    lines = example.run(inputs, out, workers=2, options={"dpi": 100.0})
    assert sorted(line["input"] for line in lines) == inputs  # none lost, none twice
    failed = {Path(line["input"]).name: line["error"] for line in lines if not line["ok"]}
    assert failed.keys() == BAD.keys()
    for name, why in BAD.items():
        assert why in failed[name]
    scanned = [line for line in lines if line["ok"]]
    for line in scanned:
        assert Path(line["page"]).is_file() and line["report"]["input"] == line["input"]
        assert line["report"]["paper"]["name"] == "a4"
    assert len({line["page"] for line in scanned}) == 37
    report = [json.loads(t) for t in (out / "report.jsonl").read_text().splitlines()]
    assert len(report) == 40

    # A second run tries the failed inputs again, and only them.
    again = example.run(inputs, out, workers=2, options={"dpi": 100.0})
    assert sorted(Path(line["input"]).name for line in again) == sorted(BAD)
    assert len((out / "report.jsonl").read_text().splitlines()) == 43
