# Suites of the double reference path, warps, camera maps, calibration, rt-warp.
