<?xml version="1.0"?>
<opencv_storage>
<cameraMatrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    5.1912345670000002e+02 0. 3.2224680130000002e+02 0.
    5.1876543210000000e+02 2.3897531860000001e+02 0. 0. 1.</data></cameraMatrix>
<distCoeffs type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -2.7654321090000000e-01 8.7654320999999993e-02
    -9.8765430000000002e-04 4.5678899999999998e-04
    -9.8765432000000007e-03</data></distCoeffs>
</opencv_storage>
