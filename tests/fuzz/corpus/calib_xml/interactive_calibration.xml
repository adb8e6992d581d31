<?xml version="1.0"?>
<opencv_storage>
<calibrationDate>"Thu Dec 17 10:00:00 2026"</calibrationDate>
<framesCount>12</framesCount>
<cameraResolution>
  640 480</cameraResolution>
<cameraMatrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.1912345670000002e+02 0. 3.2224680130000002e+02 0.
    5.1876543210000000e+02 2.3897531860000001e+02 0. 0. 1.</data></cameraMatrix>
<cameraMatrix_std_dev type_id="opencv-matrix">
  <rows>4</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    5.0000000000000000e-01 5.0000000000000000e-01 2.5000000000000000e-01
    2.5000000000000000e-01</data></cameraMatrix_std_dev>
<dist_coeffs type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -2.7654321090000000e-01 8.7654320999999993e-02
    -9.8765430000000002e-04 4.5678899999999998e-04
    -9.8765432000000007e-03</data></dist_coeffs>
<dist_coeffs_std_dev type_id="opencv-matrix">
  <rows>5</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    1.0000000000000000e-03 2.0000000000000000e-03 1.0000000000000000e-04
    1.0000000000000000e-04 3.0000000000000001e-03</data></dist_coeffs_std_dev>
<avg_reprojection_error>2.5000000000000000e-01</avg_reprojection_error>
</opencv_storage>
