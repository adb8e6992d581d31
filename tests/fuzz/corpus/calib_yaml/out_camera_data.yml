%YAML:1.0
---
calibration_time: "Thu Dec 17 10:00:00 2026"
nr_of_frames: 25
image_width: 640
image_height: 480
board_width: 9
board_height: 6
square_size: 50.
# flags: +fix_aspectRatio +fix_principal_point +zero_tangent_dist
flags: 14
fisheye_model: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.2345678901229996e+02, 0., 3.1876543210000000e+02, 0.,
       5.2198765432100004e+02, 2.4134567890000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -2.8141592650000002e-01, 9.1728364500000006e-02,
       1.2345678000000001e-03, -6.7890120000000005e-04,
       -1.2345678900000000e-02 ]
avg_reprojection_error: 3.4567890000000001e-01
per_view_reprojection_errors: !!opencv-matrix
   rows: 3
   cols: 1
   dt: f
   data: [ 3.10000002e-01, 2.89999992e-01, 4.09999996e-01 ]
# a set of 6-tuples (rotation vector + translation vector) for each view
extrinsic_parameters: !!opencv-matrix
   rows: 3
   cols: 6
   dt: d
   data: [ 0., 1.2500000000000000e-01, 2.5000000000000000e-01,
       3.7500000000000000e-01, 5.0000000000000000e-01,
       6.2500000000000000e-01, 7.5000000000000000e-01,
       8.7500000000000000e-01, 1., 1.1250000000000000e+00,
       1.2500000000000000e+00, 1.3750000000000000e+00,
       1.5000000000000000e+00, 1.6250000000000000e+00,
       1.7500000000000000e+00, 1.8750000000000000e+00, 2.,
       2.1250000000000000e+00 ]
image_points: !!opencv-matrix
   rows: 6
   cols: 1
   dt: "2f"
   data: [ 0., 1.50000000e+00, 3., 4.50000000e+00, 6., 7.50000000e+00,
       9., 1.05000000e+01, 12., 1.35000000e+01, 15., 1.65000000e+01 ]
