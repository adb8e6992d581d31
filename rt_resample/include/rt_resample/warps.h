// Geometric warps as "output pixel -> input position" maps (CoordMap), pixel centres at integers.
//
// Projective warps (translation, rotation, affine, homography) are given as the FORWARD transform
// from input to output coordinates, a row-major 3x3 matrix; the map applies its inverse.
// - translation(dx, dy): out(x) = in(x - d), the content moves by (+dx, +dy).
// - rotation(deg, cx, cy): the content turns by deg counter-clockwise ON SCREEN (y points down)
//   about (cx, cy); rt-warp uses the image centre ((W-1)/2, (H-1)/2).
// - affine(a..f): [x'; y'] = [a b; d e] [x; y] + [c; f].
// - homography(h): [x' y' w']^T = H [x y 1]^T, x'/w', y'/w'.
// Output pixels with no preimage (beyond a homography's horizon, behind a camera) get the position
// kOutsideCoordinate, far outside every image: the border rule decides what they show (use
// Border::kConstant to fill them).
#pragma once

#include <array>
#include <functional>

#include "rt_resample/coord_map.h"

namespace rt_resample {

constexpr double kOutsideCoordinate = -1e7;

struct Point2 {
  double x, y;
};

// A forward projective transform, row-major 3x3.
struct Projective {
  std::array<double, 9> h{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

Projective translation(double dx, double dy);
Projective rotation(double degrees, double cx, double cy);
Projective affine(double a, double b, double c, double d, double e, double f);
Projective homography(const std::array<double, 9>& h);
// then(first, second): the transform applying `first`, then `second`.
Projective then(const Projective& first, const Projective& second);
// The inverse; throws std::invalid_argument when the matrix is singular or not finite.
Projective inverse(const Projective& t);

// An output -> input point function, for composing warps of different kinds.
using PointMap = std::function<Point2(Point2)>;

// The output -> input function of a forward projective transform. `input_width/height` fix which
// side of the horizon is the image's: output pixels whose preimage lies on the other side map to
// kOutsideCoordinate. Throws when the transform is singular.
PointMap projective_map(const Projective& forward, int input_width, int input_height);

// Resize: output pixel i covers the input span [i*s, (i+1)*s) - 0.5, s = in/out, so its centre maps
// to (i + 0.5) * s - 0.5 (pixel areas aligned, as OpenCV's resize).
PointMap resize_map(int in_width, int in_height, int out_width, int out_height);

// Samples `f` at every output pixel. Throws std::invalid_argument for sizes <= 0 or beyond
// kMaxMapPixels, or when f yields a non-finite coordinate.
constexpr long long kMaxMapPixels = 1LL << 28;
CoordMap sample_map(int out_width, int out_height, const PointMap& f);

// Throws std::invalid_argument naming the first output pixel with a non-finite coordinate, or a
// size mismatch: what rt-warp and the engines check before using a user-supplied map.
void validate_map(const CoordMap& map);

}  // namespace rt_resample
