"""The OpenCV document-scanner tutorial recipe (the one most open-source scanners copy), as the
baseline of bench/scan: resize to 500 px high, grey, GaussianBlur 5x5, Canny 75/200, findContours,
the largest of the five largest contours whose approxPolyDP(0.02 * perimeter) has four points;
the output sized by the longer of each pair of opposite sides."""

import cv2
import numpy as np


def detect(image):
    """The page's four corners in full-resolution pixel coordinates (pixel centres at integers),
    ordered TL, TR, BR, BL by the tutorial's sum/difference rule, or None."""
    h, w = image.shape[:2]
    small_w = max(1, int(round(w * 500.0 / h)))
    small = cv2.resize(image, (small_w, 500), interpolation=cv2.INTER_AREA)
    gray = cv2.cvtColor(small, cv2.COLOR_BGR2GRAY) if small.ndim == 3 else small
    gray = cv2.GaussianBlur(gray, (5, 5), 0)
    edged = cv2.Canny(gray, 75, 200)
    contours, _ = cv2.findContours(edged, cv2.RETR_LIST, cv2.CHAIN_APPROX_SIMPLE)
    contours = sorted(contours, key=cv2.contourArea, reverse=True)[:5]
    for c in contours:
        peri = cv2.arcLength(c, True)
        approx = cv2.approxPolyDP(c, 0.02 * peri, True)
        if len(approx) == 4:
            pts = approx.reshape(4, 2).astype(np.float64)
            sx, sy = w / small_w, h / 500.0
            pts[:, 0] = (pts[:, 0] + 0.5) * sx - 0.5
            pts[:, 1] = (pts[:, 1] + 0.5) * sy - 0.5
            return order_points(pts)
    return None


def order_points(pts):
    """TL, TR, BR, BL: smallest x+y, smallest y-x, largest x+y, largest y-x."""
    s = pts.sum(axis=1)
    d = pts[:, 1] - pts[:, 0]
    return np.array([pts[np.argmin(s)], pts[np.argmin(d)], pts[np.argmax(s)], pts[np.argmax(d)]])


def output_size(quad):
    """(width, height) of the tutorial's output: the longer of each pair of opposite sides."""
    tl, tr, br, bl = quad
    width = max(np.linalg.norm(br - bl), np.linalg.norm(tr - tl))
    height = max(np.linalg.norm(tr - br), np.linalg.norm(tl - bl))
    return width, height
