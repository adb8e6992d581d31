%YAML:1.0
---
# A 640x480 pinhole calibration with 5-coefficient distortion for the vivid virtual camera (the vm
# test undistorts vivid's test pattern with it). OpenCV FileStorage form.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 520., 0., 319.5, 0., 520., 239.5, 0., 0., 1. ]
distortion_model: plumb_bob
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.18, 0.03, 0.0005, 0.0003, -0.002 ]
