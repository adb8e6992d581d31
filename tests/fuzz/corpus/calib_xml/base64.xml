<?xml version="1.0"?>
<opencv_storage>
<calibration_time>"Thu Dec 17 10:00:00 2026"</calibration_time>
<nr_of_frames>25</nr_of_frames>
<image_width>640</image_width>
<image_height>480</image_height>
<board_width>9</board_width>
<board_height>6</board_height>
<square_size>50.</square_size>
<!-- flags: +fix_aspectRatio +fix_principal_point +zero_tangent_dist -->
<flags>14</flags>
<fisheye_model>0</fisheye_model>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data type_id="binary">
    MWQgICAgICAgICAgICAgICAgICAgICAgAWj/gKdbgEAAAAAAAAAAAPDMujU/7HNA
    AAAAAAAAAACWA0+35k+AQFpNMs0PK25AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAPA/
    </data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>5</rows>
  <cols>1</cols>
  <dt>f</dt>
  <data type_id="binary">
    MWYgICAgICAgICAgICAgICAgICAgICAgwBWQvhXcuz050aE6SvgxuohFSrw=
    </data></distortion_coefficients>
<avg_reprojection_error>3.4567890000000001e-01</avg_reprojection_error>
<per_view_reprojection_errors type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>f</dt>
  <data type_id="binary">
    MWYgICAgICAgICAgICAgICAgICAgICAgUriePuF6lD6F69E+
    </data></per_view_reprojection_errors>
<!-- a set of 6-tuples (rotation vector + translation vector) for each view -->
<extrinsic_parameters type_id="opencv-matrix">
  <rows>3</rows>
  <cols>6</cols>
  <dt>d</dt>
  <data type_id="binary">
    MWQgICAgICAgICAgICAgICAgICAgICAgAAAAAAAAAAAAAAAAAADAPwAAAAAAANA/
    AAAAAAAA2D8AAAAAAADgPwAAAAAAAOQ/AAAAAAAA6D8AAAAAAADsPwAAAAAAAPA/
    AAAAAAAA8j8AAAAAAAD0PwAAAAAAAPY/AAAAAAAA+D8AAAAAAAD6PwAAAAAAAPw/
    AAAAAAAA/j8AAAAAAAAAQAAAAAAAAAFA
    </data></extrinsic_parameters>
<image_points type_id="opencv-matrix">
  <rows>6</rows>
  <cols>1</cols>
  <dt>"2f"</dt>
  <data type_id="binary">
    MmYgICAgICAgICAgICAgICAgICAgICAgAAAAAAAAwD8AAEBAAACQQAAAwEAAAPBA
    AAAQQQAAKEEAAEBBAABYQQAAcEEAAIRB
    </data></image_points>
</opencv_storage>
