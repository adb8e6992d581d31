# ROS camera_info for a 512x512 fisheye (equidistant) camera, with a new projection P.
image_width: 512
image_height: 512
camera_name: test_fisheye
camera_matrix:
  rows: 3
  cols: 3
  data: [300.0, 0.0, 255.5, 0.0, 300.0, 255.5, 0.0, 0.0, 1.0]
distortion_model: equidistant
distortion_coefficients:
  rows: 1
  cols: 4
  data: [0.05, -0.01, 0.004, -0.0008]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [250.0, 0.0, 255.5, 0.0, 0.0, 250.0, 255.5, 0.0, 0.0, 0.0, 1.0, 0.0]
