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
  <data>
    5.2345678901229996e+02 0. 3.1876543210000000e+02 0.
    5.2198765432100004e+02 2.4134567890000000e+02 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>5</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -2.8141592650000002e-01 9.1728364500000006e-02
    1.2345678000000001e-03 -6.7890120000000005e-04
    -1.2345678900000000e-02</data></distortion_coefficients>
<avg_reprojection_error>3.4567890000000001e-01</avg_reprojection_error>
<per_view_reprojection_errors type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>f</dt>
  <data>
    3.10000002e-01 2.89999992e-01 4.09999996e-01</data></per_view_reprojection_errors>
<!-- a set of 6-tuples (rotation vector + translation vector) for each view -->
<extrinsic_parameters type_id="opencv-matrix">
  <rows>3</rows>
  <cols>6</cols>
  <dt>d</dt>
  <data>
    0. 1.2500000000000000e-01 2.5000000000000000e-01
    3.7500000000000000e-01 5.0000000000000000e-01 6.2500000000000000e-01
    7.5000000000000000e-01 8.7500000000000000e-01 1.
    1.1250000000000000e+00 1.2500000000000000e+00 1.3750000000000000e+00
    1.5000000000000000e+00 1.6250000000000000e+00 1.7500000000000000e+00
    1.8750000000000000e+00 2. 2.1250000000000000e+00</data></extrinsic_parameters>
<image_points type_id="opencv-matrix">
  <rows>6</rows>
  <cols>1</cols>
  <dt>"2f"</dt>
  <data>
    0. 1.50000000e+00 3. 4.50000000e+00 6. 7.50000000e+00 9.
    1.05000000e+01 12. 1.35000000e+01 15. 1.65000000e+01</data></image_points>
</opencv_storage>
