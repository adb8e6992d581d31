%YAML:1.0
---
# The GStreamer benchmark's calibration: platform/data/synthetic-1280x720.yml's camera scaled to
# 1920x1080 (focal length and principal point x1.5 about the pixel-centre convention:
# c' = (c + 0.5) * 1.5 - 0.5), same 5-coefficient distortion.
image_width: 1920
image_height: 1080
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1125., 0., 959.5, 0., 1125., 539.5, 0., 0., 1. ]
distortion_model: plumb_bob
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.21, 0.045, 0.0007, -0.0004, -0.003 ]
