%YAML:1.0
---
# The gstreamer suite's calibration: platform/data/synthetic-1280x720.yml's camera scaled to
# 322x242 (small frames keep the suite fast; 322 makes GStreamer pad RGB/BGR/GRAY8 rows, so the
# element's strides are exercised), same 5-coefficient distortion.
image_width: 322
image_height: 242
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 188.7, 0., 160.5, 0., 188.7, 120.5, 0., 0., 1. ]
distortion_model: plumb_bob
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.21, 0.045, 0.0007, -0.0004, -0.003 ]
