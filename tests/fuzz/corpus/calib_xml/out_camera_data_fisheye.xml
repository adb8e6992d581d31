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
<fisheye_model>1</fisheye_model>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    2.8512345670000002e+02 0. 3.1945678909999998e+02 0.
    2.8498765429999997e+02 2.4054321980000000e+02 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>4</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -1.2345678900000000e-02 4.5678901199999997e-02
    -2.3456789100000000e-02 4.3219876000000004e-03</data></distortion_coefficients>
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
