%YAML:1.0
---
# The calibration rt-camera uses by default (and for the synthetic source): a 1280x720 pinhole
# camera, 81 degree horizontal field of view, with OpenCV's 5-coefficient distortion
# k1 k2 p1 p2 k3 (moderate barrel distortion, slight decentring), in OpenCV FileStorage form.
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 750., 0., 639.5, 0., 750., 359.5, 0., 0., 1. ]
distortion_model: plumb_bob
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.21, 0.045, 0.0007, -0.0004, -0.003 ]
