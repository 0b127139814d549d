"""Scoring geometry shared by the benches (bench/scan, bench/real): aspect errors, polygon areas and
clipping, the Jaccard index of a detected page (in the page's frame, ICDAR 2015 SmartDoc, or in the
image plane) and the corner error."""

import numpy as np


def shape(a):
    """Aspect ratio made orientation-free: long side / short side."""
    return max(a, 1.0 / a)


def aspect_error(measured, true):
    """Relative error of the page's shape, |measured / true - 1|, orientation-free."""
    return abs(shape(measured) / shape(true) - 1.0)


def poly_area(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def cross(u, v):
    """z component of the cross product of two 2-D vectors."""
    return u[0] * v[1] - u[1] * v[0]


def around_centroid(p):
    """The points ordered by angle around their centroid (a self-crossing quad by its hull order)."""
    p = np.asarray(p, float)
    c = p.mean(axis=0)
    return p[np.argsort(np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0]))]


def clip_convex(poly, window):
    """Sutherland-Hodgman clip of a polygon to a convex polygon `window` (either orientation)."""
    window = np.asarray(window, float)
    turn = np.sign(cross(window[1] - window[0], window[2] - window[1])) or 1.0
    pts = [np.asarray(p, float) for p in poly]
    for a0, b0 in zip(window, np.roll(window, -1, axis=0)):
        side = [turn * cross(b0 - a0, p - a0) for p in pts]  # >= 0: inside this edge
        out = []
        for i in range(len(pts)):
            a, b = pts[i - 1], pts[i]
            sa, sb = side[i - 1], side[i]
            if sb >= 0:
                if sa < 0:
                    out.append(a + (b - a) * sa / (sa - sb))
                out.append(b)
            elif sa >= 0:
                out.append(a + (b - a) * sa / (sa - sb))
        pts = out
        if not pts:
            return np.zeros((0, 2))
    return np.array(pts)


def clip(poly, w, h):
    """Clip of a polygon to the rectangle [0, w] x [0, h]."""
    return clip_convex(poly, [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])


def iou_convex(p, window):
    """Intersection over union of a simple polygon p and a convex polygon window."""
    inter = clip_convex(p, window)
    ai = poly_area(inter) if len(inter) >= 3 else 0.0
    union = poly_area(p) + poly_area(np.asarray(window, float)) - ai
    return ai / union if union > 0 else 0.0


def jaccard(quad, truth):
    """ICDAR 2015 SmartDoc Jaccard index: the detected quad mapped into the page's frame by the
    true homography G^-1, then its IoU with the page rectangle (0 when a corner maps beyond the
    horizon or the mapped quad is not simple)."""
    g_inv = np.linalg.inv(np.array(truth["homography"]))
    q = np.c_[np.asarray(quad, float), np.ones(4)] @ g_inv.T
    if np.any(q[:, 2] <= 0):
        return 0.0
    w, h = truth["page"]["width_mm"] / 1000.0, truth["page"]["height_mm"] / 1000.0
    return iou_convex(around_centroid(q[:, :2] / q[:, 2:3]), [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])


def jaccard_image(quad, corners):
    """Jaccard index of the detected quad and the true page quad (convex) in the image plane."""
    return iou_convex(around_centroid(quad), around_centroid(corners))


def corner_error(quad, truth):
    """Max distance (px) between detected and true corners, over the best of the 8 matchings
    that keep the quad's cyclic order."""
    q = np.asarray(quad, float)
    t = np.asarray(truth["corners"], float)
    best = np.inf
    for order in (q, q[::-1]):
        for k in range(4):
            best = min(best, np.max(np.linalg.norm(np.roll(order, k, axis=0) - t, axis=1)))
    return float(best)
