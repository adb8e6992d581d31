// Sample-type conversion between images: any type to the double working type and back.
// Integer results are rounded half to even and clamped to the type's range; float results are
// unclipped. Output images are interleaved.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "rt_resample/image.h"

namespace rt_resample {

template <typename D, typename S>
Image<D> convert_image(ImageView<const S> in) {
  Image<D> out(in.width, in.height, in.channels);
  ImageView<D> o = out.view();
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < in.channels; ++c) {
        const S v = in.at(x, y, c);
        if constexpr (std::is_integral_v<D>) {
          const double lo = static_cast<double>(std::numeric_limits<D>::min());
          const double hi = static_cast<double>(std::numeric_limits<D>::max());
          double r = std::nearbyint(static_cast<double>(v));  // default rounding: half to even
          if (!(r >= lo)) r = lo;  // also maps NaN to the minimum
          if (r > hi) r = hi;
          o.at(x, y, c) = static_cast<D>(r);
        } else {
          o.at(x, y, c) = static_cast<D>(v);
        }
      }
  return out;
}

// The same from a mutable view.
template <typename D, typename S>
Image<D> convert_image(ImageView<S> in) {
  return convert_image<D>(ImageView<const S>(in));
}

}  // namespace rt_resample
