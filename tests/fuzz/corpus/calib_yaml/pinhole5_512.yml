%YAML:1.0
---
# A barrel-distorted 512x512 camera (OpenCV FileStorage format), for rt-warp --undistort demos and tests.
image_width: 512
image_height: 512
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 430., 0., 255.5, 0., 430., 255.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.30, 0.12, 0.0005, -0.0008, -0.02 ]
