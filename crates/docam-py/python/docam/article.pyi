"""The numbers the paper publishes (4 decimals; normalized image units of App. B, Eq. 157)."""

import numpy as np
import numpy.typing as npt

_FloatArray = npt.NDArray[np.float64]

FIG12_PAGE_CORNERS: _FloatArray
FIG12_IMAGE_CORNERS: _FloatArray
FIG12_HOMOGRAPHY: _FloatArray
SEC63_TRANSLATION: _FloatArray
SEC63_EULER: _FloatArray
SEC63_PLANE: _FloatArray
SEC63_HOMOGRAPHY: _FloatArray
APPB_W: _FloatArray
APPB_K: _FloatArray
APPB_FOCAL_MM: float
