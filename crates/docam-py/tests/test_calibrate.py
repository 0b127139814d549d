"""calibrate against OpenCV's calibrateCamera on the same data (Zhang's corners, data/zhang),
camera files, undistort."""

import cv2
import numpy as np
import pytest

import docam

ZHANG_SIZE = (640, 480)  # his PULNiX camera (data/zhang/SOURCE.md)


def zhang_views(repo):
    """Zhang's model points (Model.txt) and his five views' corners (data1..5.txt), in the
    same order: four corners of a square a line."""
    folder = repo / "data" / "zhang"
    model = np.loadtxt(folder / "Model.txt").reshape(-1, 2)
    views = [np.loadtxt(folder / f"data{k}.txt").reshape(-1, 2) for k in range(1, 6)]
    return model, views


def opencv_calibration(model, views, size):
    """OpenCV with docam's k1k2 model: no tangential terms, no k3, zero skew."""
    objects = [np.column_stack([model, np.zeros(len(model))]).astype(np.float32)] * len(views)
    images = [v.astype(np.float32) for v in views]
    flags = cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K3
    criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 200, 1e-12)
    rms, k, dist, _, _ = cv2.calibrateCamera(objects, images, size, None, None, flags=flags, criteria=criteria)
    return rms, k, dist.ravel()


def test_zhang_corners_agree_with_opencv(repo):
    model, views = zhang_views(repo)
    camera = docam.calibrate(image_points=views, object_points=model, image_size=ZHANG_SIZE)
    rms, k, dist = opencv_calibration(model, views, ZHANG_SIZE)
    ours = camera.K
    assert camera.image_size == ZHANG_SIZE
    assert abs(ours[0, 0] / k[0, 0] - 1) < 1e-4 and abs(ours[1, 1] / k[1, 1] - 1) < 1e-4
    assert abs(ours[0, 2] - k[0, 2]) < 0.05 and abs(ours[1, 2] - k[1, 2]) < 0.05
    assert ours[0, 1] == 0.0
    assert np.abs(camera.distortion[:2] - dist[:2]).max() < 1e-3
    assert np.array_equal(camera.distortion[2:], [0.0, 0.0, 0.0])
    assert abs(camera.rms_px - rms) < 1e-4
    assert len(camera.views) == 5 and all(v["rms_px"] < 1.0 for v in camera.views)
    sigma = camera.std_dev
    assert sigma["fx"] > 0 and sigma["skew"] is None and sigma["k3"] is None


def test_per_view_object_points_in_3d_as_opencv_takes_them(repo):
    model, views = zhang_views(repo)
    board = np.column_stack([model, np.zeros(len(model))])
    shared = docam.calibrate(image_points=views, object_points=model, image_size=ZHANG_SIZE)
    per_view = docam.calibrate(
        image_points=[v.reshape(-1, 1, 2) for v in views],
        object_points=[board] * 5,
        image_size=ZHANG_SIZE,
    )
    assert np.array_equal(shared.K, per_view.K)
    with pytest.raises(ValueError, match="z = 0"):
        docam.calibrate(image_points=views, object_points=board + 1.0, image_size=ZHANG_SIZE)


def test_calibration_errors(repo):
    model, views = zhang_views(repo)
    with pytest.raises(ValueError, match="views"):
        docam.calibrate(image_points=views[:1], object_points=model, image_size=ZHANG_SIZE)
    with pytest.raises(ValueError, match="image_size"):
        docam.calibrate(image_points=views, object_points=model)
    with pytest.raises(ValueError, match="model"):
        docam.calibrate(image_points=views, object_points=model, image_size=ZHANG_SIZE, model="k4")
    # a view whose corners lie on a line gives no homography: a failed computation
    on_a_line = views[0].copy()
    on_a_line[:, 1] = 240.0
    with pytest.raises(docam.DocamError, match="view 2"):
        docam.calibrate(image_points=views[:2] + [on_a_line], object_points=model, image_size=ZHANG_SIZE)


def test_chessboard_photos(repo):
    # The webcam set (data/webcam-7x7/SOURCE.md): nearly frontal views that cannot pin the
    # camera down, which docam must say.
    photos = sorted(str(p) for p in (repo / "data" / "webcam-7x7").glob("left*.jpg"))
    camera = docam.calibrate(photos, board="7x7", square=0.03, model="k1")
    assert [v["input"] for v in camera.views] == photos and camera.skipped == []
    assert camera.image_size == (640, 480) and camera.rms_px < 1.0
    assert camera.warnings
    with pytest.raises(ValueError, match="board"):
        docam.calibrate(photos)
    with pytest.raises(FileNotFoundError):
        docam.calibrate([str(repo / "no-such-photo.jpg")], board="7x7")


@pytest.mark.parametrize("name,fmt", [("cam.json", None), ("cam.yml", None), ("cam.yaml", "ros")])
def test_camera_files_round_trip(tmp_path, repo, name, fmt):
    model, views = zhang_views(repo)
    camera = docam.calibrate(image_points=views, object_points=model, image_size=ZHANG_SIZE)
    path = tmp_path / name
    camera.save(path, format=fmt)
    back = docam.Camera.load(path)
    assert np.allclose(back.K, camera.K, rtol=1e-12) and back.image_size == ZHANG_SIZE
    assert np.allclose(back.distortion, camera.distortion, rtol=1e-12, atol=1e-15)


def test_camera_of_numbers_and_bad_ones():
    k = np.array([[800.0, 0.0, 319.5], [0.0, 800.0, 239.5], [0.0, 0.0, 1.0]])
    camera = docam.Camera(k, (640, 480), [-0.2, 0.05])
    assert np.array_equal(camera.distortion, [-0.2, 0.05, 0.0, 0.0, 0.0])
    half = camera.for_image(320, 240)
    assert half.K[0, 0] == 400.0 and half.K[0, 2] == 159.5  # pixel edges scale (CONVENTIONS.md)
    with pytest.raises(ValueError):
        docam.Camera(np.zeros((3, 3)), (640, 480))
    with pytest.raises(ValueError, match="shape"):
        docam.Camera(np.eye(2), (640, 480))
    with pytest.raises(FileNotFoundError):
        docam.Camera.load("no-such-camera.json")


def test_undistort_agrees_with_opencv():
    k = np.array([[300.0, 0.0, 159.5], [0.0, 300.0, 119.5], [0.0, 0.0, 1.0]])
    dist = np.array([-0.25, 0.08, 0.0, 0.0, 0.0])
    rng = np.random.default_rng(5)
    photo = cv2.GaussianBlur(rng.integers(0, 256, size=(240, 320, 3), dtype=np.uint8), (0, 0), 3)
    flat, undistorted = docam.undistort(photo, docam.Camera(k, (320, 240), dist))
    theirs = cv2.undistort(photo, k, dist)
    assert flat.shape == photo.shape and flat.dtype == np.uint8
    assert np.array_equal(undistorted.K, k) and not undistorted.distortion.any()
    # Both resample bilinearly; away from the border they agree to rounding.
    inner = (slice(20, -20), slice(20, -20))
    diff = np.abs(flat[inner].astype(int) - theirs[inner].astype(int))
    assert diff.mean() < 0.5 and diff.max() <= 3
    with pytest.raises(ValueError, match="alpha"):
        docam.undistort(photo, docam.Camera(k, (320, 240), dist), alpha=2.0)
