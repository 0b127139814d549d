"""find_homography against OpenCV's findHomography on the same points."""

import cv2
import numpy as np
import pytest

import docam


def normalized(g):
    """G up to scale: unit Frobenius norm, g33 > 0."""
    g = np.asarray(g, dtype=np.float64) / np.linalg.norm(g)
    return -g if g[2, 2] < 0 else g


def scene(seed, n, noise, outliers=0):
    rng = np.random.default_rng(seed)
    truth = np.array([[1.1, 0.15, 320.0], [-0.08, 0.95, 240.0], [3e-4, -2e-4, 1.0]])
    src = rng.uniform(-200, 200, size=(n, 2))
    dst = docam.hom.P(truth, src) + rng.normal(0.0, noise, size=(n, 2))
    dst[:outliers] += rng.uniform(40, 80, size=(outliers, 2))
    return src, dst


@pytest.mark.parametrize("seed", range(5))
def test_least_squares_agrees_with_opencv(seed):
    src, dst = scene(seed, 30, 0.5)
    ours, mask = docam.find_homography(src, dst)
    theirs, _ = cv2.findHomography(src, dst, 0)
    assert ours[2, 2] == 1.0 and mask.shape == (30, 1) and mask.all()
    assert np.abs(normalized(ours) - normalized(theirs)).max() < 1e-3


def test_arrays_come_in_as_opencv_takes_them():
    src, dst = scene(7, 12, 0.0)
    # N×1×2 float32, as cv2 wants them, and plain lists
    ours, _ = docam.find_homography(src.astype(np.float32).reshape(-1, 1, 2), dst.tolist())
    theirs, _ = cv2.findHomography(src.astype(np.float32), dst.astype(np.float32), 0)
    assert np.abs(normalized(ours) - normalized(theirs)).max() < 1e-3


def test_ransac_finds_the_outliers_and_agrees_with_opencv():
    src, dst = scene(11, 60, 0.3, outliers=12)
    ours, mask = docam.find_homography(src, dst, "ransac", 3.0)
    theirs, their_mask = cv2.findHomography(src, dst, cv2.RANSAC, 3.0)
    assert mask.dtype == np.uint8 and mask.shape == (60, 1)
    assert mask[:12].sum() == 0 and mask[12:].all()
    assert np.array_equal(mask.ravel(), their_mask.ravel())
    assert np.abs(normalized(ours) - normalized(theirs)).max() < 1e-3


def test_lmeds_and_refinement():
    src, dst = scene(3, 40, 0.3, outliers=8)
    g, mask = docam.find_homography(src, dst, "lmeds")
    assert mask[:8].sum() == 0 and mask[8:].all()
    refined, _ = docam.find_homography(src[8:], dst[8:], refine="reprojection")
    assert np.abs(normalized(g) - normalized(refined)).max() < 1e-3


def test_bad_points():
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    with pytest.raises(ValueError, match="at least 4"):
        docam.find_homography(square[:3], square[:3])
    with pytest.raises(ValueError, match="shape"):
        docam.find_homography([[0, 0, 0]] * 4, square)
    with pytest.raises(ValueError, match="non-finite"):
        docam.find_homography([[0, 0], [1, 0], [1, np.nan], [0, 1]], square)
    with pytest.raises(ValueError, match="method"):
        docam.find_homography(square, square, "magsac")
    with pytest.raises(ValueError, match="ransac_threshold"):
        docam.find_homography(square, square, "normalized", 3.0)
    # three of four points on a line: a failed computation, with the library's message
    with pytest.raises(docam.DocamError, match="line|collinear"):
        docam.find_homography([[0, 0], [1, 0], [2, 0], [0, 1]], square)
