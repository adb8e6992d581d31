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
   data: !!binary |
      MWQgICAgICAgICAgICAgICAgICAgICAgAWj/gKdbgEAAAAAAAAAAAPDMujU/7HNA
      AAAAAAAAAACWA0+35k+AQFpNMs0PK25AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAPA/
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: f
   data: !!binary |
      MWYgICAgICAgICAgICAgICAgICAgICAgwBWQvhXcuz050aE6SvgxuohFSrw=
avg_reprojection_error: 3.4567890000000001e-01
per_view_reprojection_errors: !!opencv-matrix
   rows: 3
   cols: 1
   dt: f
   data: !!binary |
      MWYgICAgICAgICAgICAgICAgICAgICAgUriePuF6lD6F69E+
# a set of 6-tuples (rotation vector + translation vector) for each view
extrinsic_parameters: !!opencv-matrix
   rows: 3
   cols: 6
   dt: d
   data: !!binary |
      MWQgICAgICAgICAgICAgICAgICAgICAgAAAAAAAAAAAAAAAAAADAPwAAAAAAANA/
      AAAAAAAA2D8AAAAAAADgPwAAAAAAAOQ/AAAAAAAA6D8AAAAAAADsPwAAAAAAAPA/
      AAAAAAAA8j8AAAAAAAD0PwAAAAAAAPY/AAAAAAAA+D8AAAAAAAD6PwAAAAAAAPw/
      AAAAAAAA/j8AAAAAAAAAQAAAAAAAAAFA
image_points: !!opencv-matrix
   rows: 6
   cols: 1
   dt: "2f"
   data: !!binary |
      MmYgICAgICAgICAgICAgICAgICAgICAgAAAAAAAAwD8AAEBAAACQQAAAwEAAAPBA
      AAAQQQAAKEEAAEBBAABYQQAAcEEAAIRB
