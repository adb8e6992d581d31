image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [523.45678899999996, 0, 318.76543199999998, 0, 521.98765400000002, 241.34567899999999, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.281416, 0.09172799999999999, 0.001235, -0.00067899999999999992, -0.012345999999999999]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [471.11111, 0, 286.88888900000001, 0, 0, 469.78888899999998, 217.21111099999999, 0, 0, 0, 1, 0]