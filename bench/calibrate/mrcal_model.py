"""Runs inside the mrcal venv (bench/.venv-mrcal): reads a .cameramodel written by
mrcal-calibrate-cameras and prints, as JSON, its intrinsics and the reprojection RMS per point
(sqrt of the mean squared pixel distance, OpenCV's convention; mrcal itself prints the RMS per
residual coordinate, which is that over sqrt 2)."""

import json
import sys

import mrcal
import numpy as np


def main():
    model = mrcal.cameramodel(sys.argv[1])
    lensmodel, intrinsics = model.intrinsics()
    inputs = model.optimization_inputs()
    residuals = mrcal.residuals_board(inputs).reshape(-1, 2)
    rms = float(np.sqrt(np.mean(np.sum(residuals**2, axis=1))))
    print(json.dumps({"lensmodel": lensmodel, "intrinsics": [float(v) for v in intrinsics], "rms_px": rms,
                      "points": int(len(residuals))}))


if __name__ == "__main__":
    main()
