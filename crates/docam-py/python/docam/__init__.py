"""docam: camera document scanning and camera calibration on operator-based homogeneous
coordinates (Juarez-Salazar & Diaz-Ramirez, Opt. Eng. 56(7) 070801, 2017).

Images are numpy uint8 arrays, HxW (grey) or HxWx3 (RGB); points are float64 arrays of shape
(N, 2). Bad arguments raise ValueError, failed computations docam.DocamError, unreadable files
OSError (FileNotFoundError for a missing one). Every call that works on pixels releases the GIL.

    >>> import docam
    >>> scanned = docam.scan("examples/sample-page.jpg")
    >>> scanned.page.shape, scanned.report["paper"]["name"]
    ((3508, 2480, 3), 'a4')
"""

import sys as _sys

from ._docam import (
    Camera,
    Detection,
    DocamError,
    Scan,
    __version__,
    article,
    calibrate,
    closed_form,
    detect,
    find_homography,
    focal_from_k,
    hom,
    intrinsics_from_w,
    read_image,
    rotation_zyz,
    scan,
    scan_batch,
    undistort,
)

# The extension's submodules, importable as `docam.hom` and `docam.article`.
_sys.modules[__name__ + ".hom"] = hom
_sys.modules[__name__ + ".article"] = article

__all__ = [
    "Camera",
    "Detection",
    "DocamError",
    "Scan",
    "__version__",
    "article",
    "calibrate",
    "closed_form",
    "detect",
    "find_homography",
    "focal_from_k",
    "hom",
    "intrinsics_from_w",
    "read_image",
    "rotation_zyz",
    "scan",
    "scan_batch",
    "undistort",
]
