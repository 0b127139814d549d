"""The compiled part of docam; see the package's docstring."""

import os
from typing import Literal, Optional, Sequence, Union, final

import numpy as np
import numpy.typing as npt

from . import article as article
from . import hom as hom

__version__: str

_PathLike = Union[str, "os.PathLike[str]"]
_ImageArray = npt.NDArray[np.uint8]
_FloatArray = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike
_Photo = Union[_PathLike, bytes, _ImageArray]
_Mode = Literal["color", "gray", "bw", "photo"]
_Orient = Literal["auto", "none"]
_Interpolation = Literal["bilinear", "bicubic"]

class DocamError(Exception):
    """A computation of docam failed (no page found, degenerate points, views that do not
    determine the camera, ...); the message is the library's."""

@final
class Scan:
    """A scanned page: the flat page, the report `docam scan --report` writes, and warnings."""

    @property
    def page(self) -> _ImageArray:
        """The flat page: HxWx3 uint8 RGB (HxW for mode 'gray' and 'bw')."""
    @property
    def report(self) -> dict:
        """The report `docam scan --report` writes for this input (CONVENTIONS.md)."""
    @property
    def corners(self) -> _FloatArray:
        """The page's corners in the photo, TL, TR, BR, BL of the page as it lay: (4, 2)."""
    @property
    def warnings(self) -> list[str]:
        """What to check (e.g. a page found with a low confidence)."""
    def save(
        self,
        path: _PathLike,
        *,
        format: Optional[Literal["png", "jpg", "jpeg", "pdf"]] = None,
        quality: int = 90,
    ) -> None:
        """Writes the page as `docam scan` does (PNG, JPEG with the dpi, or a one-page PDF at the
        paper's size), atomically; the format from `format` or the extension."""

@final
class Detection:
    """A page found by the detector."""

    @property
    def corners(self) -> _FloatArray:
        """The corners TL, TR, BR, BL: (4, 2), pixels."""
    @property
    def confidence(self) -> float:
        """The detector's confidence in [0, 1]."""

@final
class Camera:
    """A calibrated camera: K (pixels), distortion [k1, k2, p1, p2, k3] (OpenCV's model and
    order) and the image size it is for; from `calibrate`, a camera file, or its numbers."""

    def __new__(
        cls,
        K: _ArrayLike,
        image_size: tuple[int, int],
        distortion: Optional[_ArrayLike] = None,
    ) -> "Camera": ...
    @staticmethod
    def load(path: _PathLike) -> "Camera":
        """Reads docam JSON, OpenCV FileStorage YAML or ROS camera_info YAML."""
    def save(
        self, path: _PathLike, *, format: Optional[Literal["json", "opencv", "ros"]] = None
    ) -> None:
        """Writes the camera file atomically (format from the extension by default)."""
    def for_image(self, width: int, height: int) -> "Camera":
        """The same camera for images of another size of the same aspect (K scaled)."""
    @property
    def K(self) -> _FloatArray:
        """The 3×3 pixel camera matrix."""
    @property
    def distortion(self) -> _FloatArray:
        """[k1, k2, p1, p2, k3]."""
    @property
    def image_size(self) -> tuple[int, int]:
        """(width, height) of the images K is for."""
    @property
    def std_dev(self) -> Optional[dict[str, Optional[float]]]:
        """1σ of each parameter (None when fixed); None when not calibrated here."""
    @property
    def rms_px(self) -> Optional[float]:
        """RMS reprojection error over all points (pixels)."""
    @property
    def views(self) -> list[dict]:
        """Per view: {input, rms_px, tilt_deg, outlier}."""
    @property
    def skipped(self) -> list[tuple[str, str]]:
        """Photos left out, (input, why)."""
    @property
    def cross_validation_px(self) -> Optional[float]:
        """The split-half cross-validation figure (pixels)."""
    @property
    def warnings(self) -> list[str]:
        """What the views leave uncertain, in plain words."""

def scan(
    photo: _Photo,
    *,
    corners: Optional[_ArrayLike] = None,
    focal: Optional[float] = None,
    camera: Optional[Union[Camera, _PathLike]] = None,
    paper: str = "auto",
    dpi: float = 300.0,
    mode: _Mode = "color",
    orient: _Orient = "auto",
    interpolation: _Interpolation = "bilinear",
    threads: int = 0,
) -> Scan:
    """Scans the page in a photo (a path, a JPEG/PNG file's bytes, or an HxWx3 / HxW uint8 RGB
    array): `docam scan` for one input, keywords named as its flags."""

def scan_batch(
    photos: Sequence[_Photo],
    *,
    corners: Optional[Sequence[Optional[_ArrayLike]]] = None,
    same_camera: bool = False,
    focal: Optional[float] = None,
    camera: Optional[Union[Camera, _PathLike]] = None,
    paper: str = "auto",
    dpi: float = 300.0,
    mode: _Mode = "color",
    orient: _Orient = "auto",
    interpolation: _Interpolation = "bilinear",
    threads: int = 0,
) -> list[Scan]:
    """Scans photos with the same options; `same_camera` fits one camera to all pages
    (`docam scan --same-camera`). The first input that fails raises, naming it."""

def read_image(path: _PathLike) -> _ImageArray:
    """Reads a JPEG or PNG file as `docam scan` does (EXIF orientation applied): HxWx3 RGB
    (HxW grey, HxWx4 with alpha)."""

def detect(image: _Photo) -> Detection:
    """Finds the page in a photo: its corners TL, TR, BR, BL and a confidence."""

def find_homography(
    src: _ArrayLike,
    dst: _ArrayLike,
    method: Literal["dlt", "normalized", "ransac", "lmeds"] = "normalized",
    ransac_threshold: Optional[float] = None,
    *,
    refine: Optional[Literal["reprojection", "symmetric"]] = None,
    seed: int = 0,
) -> tuple[_FloatArray, npt.NDArray[np.uint8]]:
    """G with dst ≈ P_G[src] (Eq. 85), g33 = 1, and the (N, 1) uint8 inlier mask, as
    cv2.findHomography returns them."""

def calibrate(
    photos: Optional[Sequence[Union[_PathLike, _ImageArray]]] = None,
    *,
    board: Optional[Union[str, tuple[int, int]]] = None,
    square: float = 1.0,
    image_points: Optional[Sequence[_ArrayLike]] = None,
    object_points: Optional[Union[_ArrayLike, Sequence[_ArrayLike]]] = None,
    image_size: Optional[tuple[int, int]] = None,
    model: Literal["none", "k1", "k1k2", "k1k2p1p2", "k1k2p1p2k3"] = "k1k2",
    skew: bool = False,
    fix_principal_point: bool = False,
    fix_aspect_ratio: bool = False,
    max_iterations: int = 100,
) -> Camera:
    """Calibrates a camera (App. B, then Levenberg–Marquardt with lens distortion) from photos
    of a chessboard (`board` inner corners, `square` side) or from corner arrays
    (`image_points` per view; `object_points` (N, 2) or (N, 3) with z = 0, one for all views or
    one per view; `image_size`)."""

def undistort(
    image: Union[_PathLike, _ImageArray],
    camera: Union[Camera, _PathLike],
    *,
    alpha: Optional[float] = None,
    interpolation: _Interpolation = "bilinear",
    threads: int = 0,
) -> tuple[_ImageArray, Camera]:
    """Removes the lens distortion; returns the image and its (distortion-free) camera."""

def rotation_zyz(phi: float, theta: float, gamma: float) -> _FloatArray:
    """Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107)."""

def intrinsics_from_w(W: _ArrayLike) -> _FloatArray:
    """K from W̃ (Eq. 147), the sign of W̃ normalized first."""

def closed_form(homographies: Sequence[_ArrayLike], *, zero_skew: bool = False) -> _FloatArray:
    """K by the closed form of App. B (Eq. 138–147) from the views' homographies."""

def focal_from_k(K: _ArrayLike, sx: float, sy: float, sigma: float = 0.0) -> float:
    """f by Eq. 148 from K and the pixel size (in the unit of f)."""
