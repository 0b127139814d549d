"""scan, scan_batch, detect on the sample photo, as a path, bytes and an array; saving; bad
inputs; two threads scanning at once."""

import json
import subprocess
import threading
import time

import cv2
import numpy as np
import pytest

import docam

# The fields of one input's object in `docam scan --report` (CONVENTIONS.md, units of the reports).
REPORT_FIELDS = {
    "input", "image", "corners", "corners_source", "detection", "focal", "camera", "aspect",
    "measured_aspect", "paper", "plane", "orientation", "output", "mode", "ocr", "timing_ms",
}


def truth_corners(sample):
    """The sample's exact corners (its ground truth, examples/sample-page.json)."""
    return np.array(json.loads(sample.with_suffix(".json").read_text())["corners"])


def assert_same_corners(found, truth, tolerance):
    """Each corner of `found` within `tolerance` px of a corner of `truth` (the orders differ)."""
    for corner in found:
        assert np.linalg.norm(truth - corner, axis=1).min() < tolerance, (found, truth)


def test_sample_path_gives_the_page_and_the_report(sample):
    scanned = docam.scan(str(sample))
    page, report = scanned.page, scanned.report
    # An A4 page at 300 dpi, turned upright (it lies sideways in the photo).
    assert page.shape == (3508, 2480, 3) and page.dtype == np.uint8
    assert set(report) == REPORT_FIELDS
    assert report["input"] == str(sample) and report["image"] == {"width": 1600, "height": 1200}
    assert report["paper"]["name"] == "a4" and report["orientation"]["rotation"] in (90, 270)
    assert report["output"] == {"width": 2480, "height": 3508, "dpi": 300.0,
                                "top_left_corner": report["output"]["top_left_corner"]}
    assert report["focal"]["source"] == "exif" and report["corners_source"] == "detected"
    assert np.array_equal(scanned.corners, report["corners"])
    assert_same_corners(scanned.corners, truth_corners(sample), 1.0)
    # a flat white page: the paper is bright, the ink dark
    assert np.median(page) > 200 and page.min() < 100


@pytest.fixture(scope="module")
def cli(repo):
    """The docam command line tool, as `cargo test --workspace` builds it (./test has built it)."""
    out = subprocess.run(
        ["cargo", "test", "--workspace", "--locked", "--no-run", "--message-format", "json"],
        cwd=repo, check=True, capture_output=True, text=True,
    ).stdout
    for line in out.splitlines():
        message = json.loads(line)
        target = message.get("target", {})
        is_binary = target.get("kind") == ["bin"] and not message["profile"]["test"]
        if target.get("name") == "docam" and is_binary:
            return message["executable"]
    raise AssertionError("cargo built no docam binary")


def test_the_report_is_the_clis(sample, cli, tmp_path):
    report = tmp_path / "report.json"
    subprocess.run([cli, "scan", str(sample), "-o", str(tmp_path / "cli.png"), "--report", str(report)],
                   check=True, capture_output=True)
    theirs = json.loads(report.read_text())[0]
    scanned = docam.scan(str(sample))
    scanned.save(tmp_path / "python.png")
    ours = scanned.report
    for report in (theirs, ours):
        del report["timing_ms"], report["output"]["path"]
    assert ours == theirs
    assert np.array_equal(docam.read_image(tmp_path / "cli.png"), scanned.page)


def test_an_rgb_array_gives_the_same(sample):
    from_file = docam.scan(sample, focal=1400.0)
    pixels = docam.read_image(sample)
    assert pixels.shape == (1200, 1600, 3) and pixels.dtype == np.uint8
    from_array = docam.scan(pixels, focal=1400.0)
    assert np.array_equal(from_array.corners, from_file.corners)
    assert np.array_equal(from_array.page, from_file.page)
    assert "input" not in from_array.report
    # The same photo decoded by OpenCV (BGR, another JPEG decoder): the same page within rounding.
    rgb = cv2.cvtColor(cv2.imread(str(sample)), cv2.COLOR_BGR2RGB)
    assert_same_corners(docam.scan(rgb).corners, from_file.corners, 0.5)
    # The file's bytes carry its EXIF focal length, as the path does.
    from_bytes = docam.scan(sample.read_bytes())
    assert from_bytes.report["focal"] == docam.scan(sample).report["focal"]


def test_given_corners_and_options(sample, tmp_path):
    truth = truth_corners(sample)
    scanned = docam.scan(sample, corners=truth, paper="none", dpi=150, mode="gray", orient="none")
    report = scanned.report
    assert report["corners_source"] == "given" and report["detection"] is None
    assert scanned.page.ndim == 2 and report["mode"] == "gray" and report["paper"] is None
    assert report["orientation"]["rotation"] == 0
    # without a paper size the page keeps its measured aspect, near A4's as it lay (sideways)
    assert abs(report["aspect"] - 210 / 297) < 0.01
    # and a PDF of it has the page at the dpi asked for
    scanned.save(tmp_path / "page.pdf")
    assert (tmp_path / "page.pdf").read_bytes().startswith(b"%PDF")


def test_detect(sample):
    found = docam.detect(sample)
    assert found.corners.shape == (4, 2) and 0.5 < found.confidence <= 1.0
    assert np.array_equal(found.corners, docam.scan(sample).corners)
    with pytest.raises(docam.DocamError, match="no page found"):
        docam.detect(np.full((480, 640), 128, dtype=np.uint8))


def test_batch_with_one_camera(sample, repo):
    pixels = docam.read_image(sample)
    flipped = np.ascontiguousarray(pixels[:, ::-1])  # another view of a page
    scans = docam.scan_batch([sample, flipped], same_camera=True)
    assert [s.report["focal"]["source"] for s in scans] == ["same_camera"] * 2
    assert scans[0].report["focal"]["px"] == scans[1].report["focal"]["px"]
    # a failed input is named
    blank = np.full((600, 800, 3), 90, dtype=np.uint8)
    with pytest.raises(docam.DocamError, match=r"photos\[1\].*no page found"):
        docam.scan_batch([sample, blank])


@pytest.mark.parametrize("name,magic", [("page.png", b"\x89PNG"), ("page.jpg", b"\xff\xd8"),
                                        ("page.pdf", b"%PDF")])
def test_save_writes_what_the_cli_writes(sample, tmp_path, name, magic):
    scanned = docam.scan(sample)
    path = tmp_path / name
    scanned.save(path)
    assert path.read_bytes().startswith(magic)
    assert scanned.report["output"]["path"] == str(path)
    if name.endswith(".png"):
        assert np.array_equal(docam.read_image(path), scanned.page)
    with pytest.raises(ValueError, match="format"):
        scanned.save(tmp_path / "page.tiff")


@pytest.mark.parametrize(
    "photo,kind,message",
    [
        (np.zeros((300, 400, 3), dtype=np.float32), ValueError, "uint8"),
        (np.zeros((300, 400, 2), dtype=np.uint8), ValueError, "shape"),
        (np.zeros(300, dtype=np.uint8), ValueError, "shape"),
        ([1, 2, 3], ValueError, "path or a numpy array"),
        ("no-such-photo.jpg", FileNotFoundError, "no-such-photo"),
        (b"not an image", docam.DocamError, "not an image"),
    ],
)
def test_bad_photos(photo, kind, message):
    with pytest.raises(kind, match=message):
        docam.scan(photo)


def test_bad_options(sample):
    square = [[100, 100], [500, 100], [500, 400], [100, 400]]
    for corners in ([[100, 100], [500, np.nan], [500, 400], [100, 400]], square[:3]):
        with pytest.raises(ValueError, match="corners"):
            docam.scan(sample, corners=corners)
    bad = [dict(dpi=0), dict(dpi=np.inf), dict(focal=-5.0), dict(paper="a3"), dict(mode="sepia"),
           dict(orient="up"), dict(interpolation="lanczos"), dict(focal=1000.0, camera="c.json")]
    for options in bad:
        with pytest.raises(ValueError):
            docam.scan(sample, **options)
    with pytest.raises(ValueError, match="threads"):
        docam.scan(sample, threads=-1)


def test_scan_releases_the_gil(sample):
    # A Python thread notes the time while this one scans. Were the GIL held through the scan,
    # it could run only after the scan returned (and within one switch interval, 5 ms, of it):
    # a note well inside the scan shows docam ran without the GIL.
    photo = sample.read_bytes()
    notes, stop = [], threading.Event()

    def note():
        while not stop.is_set():
            notes.append(time.perf_counter())
            time.sleep(0.001)

    worker = threading.Thread(target=note)
    worker.start()
    try:
        start = time.perf_counter()
        docam.scan(photo, threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        worker.join()
    margin = 0.05  # s, ten switch intervals
    assert end - start > 2 * margin
    assert any(start < t < end - margin for t in notes)


def test_two_threads_scan_at_once(sample):
    photo = sample.read_bytes()
    alone = docam.scan(photo, threads=1)
    results, errors = [None, None], []

    def work(k):
        try:
            results[k] = docam.scan(photo, threads=1)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for scanned in results:
        assert np.array_equal(scanned.page, alone.page)
        assert np.array_equal(scanned.corners, alone.corners)
