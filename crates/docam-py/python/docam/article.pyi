"""The numbers the paper publishes (4 decimals; normalized image units of App. B, Eq. 157)."""

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

FIG12_PAGE_CORNERS: FloatArray
FIG12_IMAGE_CORNERS: FloatArray
FIG12_HOMOGRAPHY: FloatArray
SEC63_TRANSLATION: FloatArray
SEC63_EULER: FloatArray
SEC63_PLANE: FloatArray
SEC63_HOMOGRAPHY: FloatArray
APPB_W: FloatArray
APPB_K: FloatArray
APPB_FOCAL_MM: float
