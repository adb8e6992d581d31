// Per-pixel map files (output pixel -> input position, OpenCV remap's map1 / map2), read without
// numpy or OpenCV:
// - "MAP.npy": a numpy array of shape (H, W, 2), dtype '<f4' (little-endian float32), C order: x
//   then y per pixel (what cv2.initUndistortRectifyMap(..., cv2.CV_32FC2) returns, or
//   numpy.dstack((map_x, map_y)).astype(numpy.float32)); .npy format versions 1.0, 2.0 and 3.0;
// - "MAP.pfm": a 3-channel PFM holding x, y and a third channel that must be all zero. cv2.imwrite
//   writes arrays in BGR order, so a PFM written by cv2.imwrite(path, numpy.dstack((x, y, 0))) holds
//   (0, y, x): refused with that explanation (write numpy.dstack((0, y, x)) with cv2);
// - "X,Y": two single-channel files of one size, each a (H, W) '<f4' .npy or a 1-channel PFM
//   (cv2.initUndistortRectifyMap(..., cv2.CV_32FC1)'s two maps).
// Anything else (other dtypes, Fortran order, other shapes, truncated data, more than kMaxMapPixels
// pixels) is refused before any large allocation, with the file and the reason.
#pragma once

#include <map>
#include <string>

#include "rt_resample/coord_map.h"

namespace rt_resample {

// Throws std::runtime_error("FILE: reason"). The coordinates are not checked (see validate_map).
CoordMap read_map_file(const std::string& arg);

// The files of a map argument held in memory: path -> bytes.
using MapFileBytes = std::map<std::string, std::string>;
// read_map_file with the files `arg` names taken from `files` instead of the file system (the
// same readers, over memory streams; a path not in `files` does not exist). For the fuzz target.
CoordMap read_map_memory(const std::string& arg, const MapFileBytes& files);

}  // namespace rt_resample
