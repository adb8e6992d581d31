// _qiwarp: the C++ half of the Python package `qiwarp` (rt_resample/python/qiwarp/__init__.py is
// the public face and documents the API; docs/python.md has the rules). numpy arrays in and out,
// every resampling through the real-time engine (engine::Resampler), the GIL released while it runs.
//
// How an image reaches the engine (docs/python.md, "Strides and copies"):
// - uint8 with 1, 3 or 4 channels, and one-channel uint16 / float32, go to the engine's own
//   formats (gray8, rgb24, rgba32, gray16, grayf32). A view whose pixels are contiguous within a
//   row (any positive row stride, aligned) is read in place; any other view is first copied into a
//   contiguous scratch buffer owned by the Resampler (allocated on first need, then kept).
// - uint16 / float32 with 3 or 4 channels: the engine has one-channel formats for these, so each
//   channel is copied (from any strides) into a plane, resampled by the same one-channel engine
//   Resampler, and interleaved into the output. Planes are allocated at construction.
// Outputs are C-contiguous arrays (new, or the caller's `out`).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt_resample/border.h"
#include "rt_resample/calibration.h"
#include "rt_resample/camera_model.h"
#include "rt_resample/coord_map.h"
#include "rt_resample/engine/resampler.h"
#include "rt_resample/engine/static_map.h"
#include "rt_resample/image.h"
#include "rt_resample/kernels.h"
#include "rt_resample/reference.h"
#include "rt_resample/simd_targets.h"
#include "rt_resample/warps.h"

namespace py = pybind11;
namespace rr = rt_resample;
namespace re = rt_resample::engine;

namespace {

// Raised as TypeError (wrong dtype or object kind); std::invalid_argument becomes ValueError.
struct WrongType : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// str(h) of a Python object.
std::string text(const py::handle& h) { return py::str(h).cast<std::string>(); }

enum class Dtype { kU8, kU16, kF32 };

const char* dtype_name(Dtype d) {
  switch (d) {
    case Dtype::kU8: return "uint8";
    case Dtype::kU16: return "uint16";
    case Dtype::kF32: return "float32";
  }
  return "?";
}
int dtype_bytes(Dtype d) { return d == Dtype::kU8 ? 1 : d == Dtype::kU16 ? 2 : 4; }
py::dtype numpy_dtype(Dtype d) {
  switch (d) {
    case Dtype::kU8: return py::dtype::of<uint8_t>();
    case Dtype::kU16: return py::dtype::of<uint16_t>();
    case Dtype::kF32: return py::dtype::of<float>();
  }
  return py::dtype::of<uint8_t>();
}

// uint8, uint16 or float32 in native byte order; TypeError naming `what` otherwise.
Dtype parse_dtype(const py::dtype& dt, const char* what) {
  const char kind = dt.kind();
  const auto size = dt.itemsize();
  const bool native = dt.attr("isnative").cast<bool>();
  if (native && kind == 'u' && size == 1) return Dtype::kU8;
  if (native && kind == 'u' && size == 2) return Dtype::kU16;
  if (native && kind == 'f' && size == 4) return Dtype::kF32;
  throw WrongType(std::string(what) + " must be uint8, uint16 or float32 (native byte order), not " +
                  text(dt));
}

bool is_dtype(const py::dtype& dt, Dtype want) {
  try {
    return parse_dtype(dt, "") == want;
  } catch (const WrongType&) {
    return false;
  }
}

py::array as_array(const py::handle& h, const char* what) {
  if (!py::isinstance<py::array>(h))
    throw WrongType(std::string(what) + " must be a numpy array, not " +
                    py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>());
  return py::reinterpret_borrow<py::array>(h);
}

// An image's geometry: H x W or H x W x C.
struct Shape {
  int height = 0, width = 0, channels = 1;
  bool channel_axis = false;  // H x W x C (also C == 1) rather than H x W
  bool operator==(const Shape& o) const {
    return height == o.height && width == o.width && channels == o.channels && channel_axis == o.channel_axis;
  }
  std::string str() const {
    std::string s = "(" + std::to_string(height) + ", " + std::to_string(width);
    if (channel_axis) s += ", " + std::to_string(channels);
    return s + ")";
  }
};

Shape shape_from_dims(const std::vector<py::ssize_t>& dims, const char* what) {
  if (dims.size() != 2 && dims.size() != 3)
    throw std::invalid_argument(std::string(what) + " must have shape (H, W) or (H, W, C), not " +
                                std::to_string(dims.size()) + " dimension(s)");
  Shape s;
  if (dims[0] < 1 || dims[1] < 1 || dims[0] > 32767 || dims[1] > 32767)
    throw std::invalid_argument(std::string(what) + ": height and width must be 1..32767");
  s.height = int(dims[0]);
  s.width = int(dims[1]);
  if (dims.size() == 3) {
    s.channel_axis = true;
    if (dims[2] != 1 && dims[2] != 3 && dims[2] != 4)
      throw std::invalid_argument(std::string(what) + " must have 1, 3 or 4 channels, not " + std::to_string(dims[2]));
    s.channels = int(dims[2]);
  }
  return s;
}

Shape array_shape(const py::array& a, const char* what) {
  std::vector<py::ssize_t> dims(a.shape(), a.shape() + a.ndim());
  return shape_from_dims(dims, what);
}

// Byte strides of an H x W [x C] array (channel stride 0 when there is no channel axis).
struct Strides {
  py::ssize_t row = 0, pixel = 0, channel = 0;
};
Strides array_strides(const py::array& a) {
  Strides s;
  s.row = a.strides(0);
  s.pixel = a.strides(1);
  s.channel = a.ndim() == 3 ? a.strides(2) : 0;
  return s;
}

// The engine format of an image, or none (multi-channel uint16 / float32: planes of gray16 /
// grayf32 instead).
bool native_format(Dtype d, int channels, re::PixelFormat* f) {
  if (d == Dtype::kU8) {
    *f = channels == 1 ? re::PixelFormat::kGray8 : channels == 3 ? re::PixelFormat::kRgb24 : re::PixelFormat::kRgba32;
    return true;
  }
  *f = d == Dtype::kU16 ? re::PixelFormat::kGray16 : re::PixelFormat::kGrayF32;
  return channels == 1;
}

// True when the engine can read the array in place: pixels contiguous within a row, a positive row
// stride, element-aligned. Strides of size-1 axes do not matter (numpy leaves them arbitrary).
bool engine_readable(const py::array& a, const Shape& s, int bytes) {
  const Strides st = array_strides(a);
  const py::ssize_t pixel = py::ssize_t(s.channels) * bytes;
  if (s.channels > 1 && st.channel != bytes) return false;
  if (s.width > 1 && st.pixel != pixel) return false;
  if (s.height > 1 && (st.row < pixel * s.width)) return false;  // also rejects 0 and negative
  const auto addr = reinterpret_cast<uintptr_t>(a.data());
  if (addr % uintptr_t(bytes) != 0) return false;
  if (s.height > 1 && st.row % bytes != 0) return false;
  return true;
}

// Copies channel c (or all channels, c < 0, interleaved) of a strided array into a dense buffer.
void copy_dense(const py::array& a, const Shape& s, int bytes, int c, uint8_t* dst) {
  const Strides st = array_strides(a);
  const auto* base = static_cast<const uint8_t*>(a.data());
  const int c0 = c < 0 ? 0 : c, c1 = c < 0 ? s.channels : c + 1;
  for (int y = 0; y < s.height; ++y) {
    const uint8_t* row = base + py::ssize_t(y) * st.row;
    for (int x = 0; x < s.width; ++x) {
      const uint8_t* px = row + py::ssize_t(x) * st.pixel;
      for (int k = c0; k < c1; ++k, dst += bytes) std::memcpy(dst, px + py::ssize_t(k) * st.channel, std::size_t(bytes));
    }
  }
}

// Byte range [lo, hi) an array's elements occupy (for the overlap check).
void byte_extent(const py::array& a, uintptr_t* lo, uintptr_t* hi) {
  auto l = reinterpret_cast<intptr_t>(a.data()), h = l;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    const intptr_t span = intptr_t(a.strides(d)) * intptr_t(a.shape(d) - 1);
    if (span < 0) l += span;
    else h += span;
  }
  *lo = uintptr_t(l);
  *hi = uintptr_t(h + a.itemsize());
}

// map_x, map_y: float32 or float64 (H, W), same shape, finite -> a CoordMap.
rr::CoordMap coord_map(const py::handle& hx, const py::handle& hy) {
  const py::array ax = as_array(hx, "map_x"), ay = as_array(hy, "map_y");
  for (const auto& [a, name] : {std::pair{&ax, "map_x"}, std::pair{&ay, "map_y"}}) {
    const char kind = a->dtype().kind();
    const auto size = a->dtype().itemsize();
    if (kind != 'f' || (size != 4 && size != 8) || !a->dtype().attr("isnative").cast<bool>())
      throw WrongType(std::string(name) + " must be float32 or float64, not " + text(a->dtype()));
    if (a->ndim() != 2)
      throw std::invalid_argument(std::string(name) + " must have shape (H, W), not " + std::to_string(a->ndim()) +
                                  " dimension(s)");
  }
  if (ax.shape(0) != ay.shape(0) || ax.shape(1) != ay.shape(1))
    throw std::invalid_argument("map_x and map_y must have the same shape");
  if (ax.shape(0) < 1 || ax.shape(1) < 1 || ax.shape(0) > 32767 || ax.shape(1) > 32767)
    throw std::invalid_argument("the maps' height and width must be 1..32767");
  rr::CoordMap m;
  m.height = int(ax.shape(0));
  m.width = int(ax.shape(1));
  const std::size_t n = std::size_t(m.width) * m.height;
  m.x.resize(n);
  m.y.resize(n);
  for (const auto& [a, dst, name] : {std::tuple{&ax, &m.x, "map_x"}, std::tuple{&ay, &m.y, "map_y"}}) {
    const auto* base = static_cast<const uint8_t*>(a->data());
    const bool f64 = a->dtype().itemsize() == 8;
    for (int j = 0; j < m.height; ++j)
      for (int i = 0; i < m.width; ++i) {
        const uint8_t* p = base + py::ssize_t(j) * a->strides(0) + py::ssize_t(i) * a->strides(1);
        double v;
        if (f64) {
          std::memcpy(&v, p, 8);
        } else {
          float f;
          std::memcpy(&f, p, 4);
          v = f;
        }
        if (!std::isfinite(v))
          throw std::invalid_argument(std::string(name) + "[" + std::to_string(j) + ", " + std::to_string(i) +
                                      "] is not finite (" + std::to_string(v) + ")");
        (*dst)[std::size_t(j) * m.width + i] = v;
      }
  }
  return m;
}

const rr::KernelDef& kernel_by_name(const std::string& name) {
  const rr::KernelDef* k = rr::find_kernel(name);
  if (!k) throw std::invalid_argument("unknown kernel '" + name + "'; kernels: " + rr::kernel_names());
  return *k;
}

rr::BorderSpec border_spec(const std::string& name, double fill) {
  rr::BorderSpec b;
  if (!rr::parse_border(name.c_str(), &b.mode))
    throw std::invalid_argument("unknown border '" + name + "'; borders: " + rr::border_names_help());
  if (!std::isfinite(fill)) throw std::invalid_argument("fill must be finite");
  b.fill = fill;
  return b;
}

re::Arithmetic parse_arithmetic(const std::string& s) {
  if (s == "auto") return re::Arithmetic::kAuto;
  if (s == "float") return re::Arithmetic::kFloat;
  if (s == "fixed") return re::Arithmetic::kFixed;
  throw std::invalid_argument("unknown arithmetic '" + s + "'; use auto, float or fixed");
}

// The Python Resampler: one engine Resampler for the image's format (or for one channel of it).
class PyResampler {
 public:
  PyResampler(const std::string& kernel, const Shape& in_shape, Dtype dtype, const rr::CoordMap& map,
              const rr::BorderSpec& border, int threads, const std::string& arithmetic)
      : in_(in_shape), dtype_(dtype), border_(border) {
    out_.height = map.height;
    out_.width = map.width;
    out_.channels = in_.channels;
    out_.channel_axis = in_.channel_axis;
    native_ = native_format(dtype, in_.channels, &format_);
    re::ResamplerOptions o;
    o.border = border;
    o.threads = threads;
    o.arithmetic = parse_arithmetic(arithmetic);
    const rr::KernelDef& k = kernel_by_name(kernel);
    {
      // Compiling the static map is engine work too (a full pass over the map): no GIL needed.
      py::gil_scoped_release nogil;
      engine_ = std::make_unique<re::Resampler>(k, format_, in_.width, in_.height, map, o);
    }
    if (!native_) {
      const std::size_t b = std::size_t(dtype_bytes(dtype));
      in_plane_.resize(b * std::size_t(in_.width) * in_.height);
      out_plane_.resize(b * std::size_t(out_.width) * out_.height);
    }
  }

  const Shape& in_shape() const { return in_; }
  const Shape& out_shape() const { return out_; }
  Dtype dtype() const { return dtype_; }
  const re::Resampler& engine() const { return *engine_; }
  const rr::BorderSpec& border() const { return border_; }

  py::array process(const py::handle& src_h, const py::handle& out_h) {
    const py::array src = as_array(src_h, "src");
    if (!is_dtype(src.dtype(), dtype_))
      throw WrongType(std::string("src is ") + text(src.dtype()) + ", this Resampler was made for " +
                      dtype_name(dtype_));
    const Shape s = array_shape(src, "src");
    if (!(s == in_))
      throw std::invalid_argument("src has shape " + s.str() + ", this Resampler was made for " + in_.str());
    py::array out;
    if (out_h.is_none()) {
      std::vector<py::ssize_t> dims{out_.height, out_.width};
      if (out_.channel_axis) dims.push_back(out_.channels);
      out = py::array(numpy_dtype(dtype_), dims);
    } else {
      out = as_array(out_h, "out");
      if (!is_dtype(out.dtype(), dtype_))
        throw WrongType(std::string("out must be ") + dtype_name(dtype_) + ", not " + text(out.dtype()));
      const Shape os = array_shape(out, "out");
      if (!(os == out_)) throw std::invalid_argument("out must have shape " + out_.str() + ", not " + os.str());
      if (!(out.flags() & py::array::c_style)) throw std::invalid_argument("out must be C-contiguous");
      if (!out.writeable()) throw std::invalid_argument("out must be writeable");
      uintptr_t a0, a1, b0, b1;
      byte_extent(src, &a0, &a1);
      byte_extent(out, &b0, &b1);
      if (a0 < b1 && b0 < a1) throw std::invalid_argument("out must not overlap src");
    }
    run(src, out);
    return out;
  }

 private:
  void run(const py::array& src, const py::array& out) {
    const int bytes = dtype_bytes(dtype_);
    const bool in_place = native_ && engine_readable(src, in_, bytes);
    auto* out_data = static_cast<uint8_t*>(const_cast<void*>(out.data()));
    const auto* src_data = static_cast<const uint8_t*>(src.data());
    const Strides st = array_strides(src);
    // No Python object is touched below: the arrays stay alive through src/out, the lock keeps a
    // second Python thread from sharing this Resampler's scratch.
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    re::ConstFrameView in;
    in.format = format_;
    in.width = in_.width;
    in.height = in_.height;
    re::FrameView o;
    o.format = format_;
    o.width = out_.width;
    o.height = out_.height;
    if (native_) {
      const std::ptrdiff_t row_bytes = std::ptrdiff_t(in_.width) * in_.channels * bytes;
      if (in_place) {
        in.plane[0] = src_data;
        in.stride[0] = in_.height > 1 ? st.row : row_bytes;
      } else {
        copy_.resize(std::size_t(row_bytes) * in_.height);  // first call only: then kept
        copy_dense(src, in_, bytes, -1, copy_.data());
        in.plane[0] = copy_.data();
        in.stride[0] = row_bytes;
      }
      o.plane[0] = out_data;
      o.stride[0] = std::ptrdiff_t(out_.width) * out_.channels * bytes;
      engine_->process(in, o);
      return;
    }
    // One channel at a time through the one-channel engine format.
    in.plane[0] = in_plane_.data();
    in.stride[0] = std::ptrdiff_t(in_.width) * bytes;
    o.plane[0] = out_plane_.data();
    o.stride[0] = std::ptrdiff_t(out_.width) * bytes;
    const std::size_t n = std::size_t(out_.width) * out_.height;
    const int C = out_.channels;
    for (int c = 0; c < C; ++c) {
      copy_dense(src, in_, bytes, c, in_plane_.data());
      engine_->process(in, o);
      const uint8_t* p = out_plane_.data();
      uint8_t* d = out_data + std::size_t(c) * bytes;
      for (std::size_t i = 0; i < n; ++i) std::memcpy(d + i * std::size_t(C) * bytes, p + i * bytes, std::size_t(bytes));
    }
  }

  Shape in_, out_;
  Dtype dtype_;
  rr::BorderSpec border_;
  bool native_ = true;
  re::PixelFormat format_ = re::PixelFormat::kGray8;
  std::unique_ptr<re::Resampler> engine_;
  std::vector<uint8_t> copy_;                 // contiguous copy of a view the engine cannot read
  std::vector<uint8_t> in_plane_, out_plane_; // one channel (multi-channel uint16 / float32)
  std::mutex mutex_;
};

// An int (or numpy integer: anything with __index__); TypeError otherwise (512.0 included).
py::ssize_t integer(const py::handle& v, const char* what) {
  if (!PyIndex_Check(v.ptr())) throw WrongType(std::string(what) + " must hold integers");
  const py::ssize_t r = PyNumber_AsSsize_t(v.ptr(), PyExc_OverflowError);
  if (r == -1 && PyErr_Occurred()) throw py::error_already_set();
  return r;
}

Shape shape_from_tuple(const py::handle& h) {
  if (!py::isinstance<py::sequence>(h) || py::isinstance<py::str>(h))
    throw WrongType("src_shape must be a tuple (H, W) or (H, W, C)");
  std::vector<py::ssize_t> dims;
  for (const py::handle& v : py::reinterpret_borrow<py::sequence>(h)) dims.push_back(integer(v, "src_shape"));
  return shape_from_dims(dims, "src_shape");
}

Dtype dtype_from_object(const py::handle& h) {
  py::dtype dt;
  try {
    dt = py::dtype::from_args(py::reinterpret_borrow<py::object>(h));
  } catch (const py::error_already_set&) {
    throw WrongType("dtype: not a numpy dtype: " + py::repr(h).cast<std::string>());
  }
  return parse_dtype(dt, "dtype");
}

py::array remap(const py::handle& src_h, const py::handle& mx, const py::handle& my, const std::string& kernel,
                const std::string& border, double fill) {
  const py::array src = as_array(src_h, "src");
  const Dtype d = parse_dtype(src.dtype(), "src");
  const Shape s = array_shape(src, "src");
  const rr::CoordMap map = coord_map(mx, my);
  PyResampler r(kernel, s, d, map, border_spec(border, fill), 1, "auto");
  return r.process(src, py::none());
}

// The double reference path (prefilter + tensor-product reconstruction), float64 out, at the map's
// positions or (quantize) at the positions the engine's static map actually samples: what the
// engine must reproduce to float rounding. For tests.
py::array reference_remap(const py::handle& src_h, const py::handle& mx, const py::handle& my,
                          const std::string& kernel, const std::string& border, double fill, bool quantize) {
  const py::array src = as_array(src_h, "src");
  const Dtype d = parse_dtype(src.dtype(), "src");
  const Shape s = array_shape(src, "src");
  const rr::CoordMap map = coord_map(mx, my);
  const rr::KernelDef& k = kernel_by_name(kernel);
  const rr::BorderSpec b = border_spec(border, fill);
  const int bytes = dtype_bytes(d);
  std::vector<uint8_t> dense(std::size_t(s.width) * s.height * s.channels * bytes);
  copy_dense(src, s, bytes, -1, dense.data());
  std::vector<double> img(std::size_t(s.width) * s.height * s.channels);
  for (std::size_t i = 0; i < img.size(); ++i) {
    if (d == Dtype::kU8) {
      img[i] = dense[i];
    } else if (d == Dtype::kU16) {
      uint16_t v;
      std::memcpy(&v, &dense[2 * i], 2);
      img[i] = v;
    } else {
      float v;
      std::memcpy(&v, &dense[4 * i], 4);
      img[i] = v;
    }
  }
  std::vector<py::ssize_t> dims{map.height, map.width};
  if (s.channel_axis) dims.push_back(s.channels);
  py::array_t<double> out(dims);
  {
    py::gil_scoped_release nogil;
    rr::CoordMap at = map;
    if (quantize) {
      const re::PlaneLayout L = re::plane_layout_for(s.width, s.height, k.support, &map);
      at = re::StaticMap(map, k.support, L, b).quantized_positions();
    }
    const rr::Image<double> r =
        rr::reference::warp(rr::interleaved_view<const double>(img.data(), s.width, s.height, s.channels), at, k, b);
    std::memcpy(out.mutable_data(), r.samples().data(), r.samples().size() * sizeof(double));
  }
  return out;
}

// 3x3 float64 from an array-like; ValueError naming it otherwise.
std::array<double, 9> matrix3(const py::handle& h, const char* what, bool allow_3x4 = false) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw WrongType(std::string(what) + " must be a 3x3 array of numbers");
  const bool ok = a.ndim() == 2 && a.shape(0) == 3 && (a.shape(1) == 3 || (allow_3x4 && a.shape(1) == 4));
  if (!ok)
    throw std::invalid_argument(std::string(what) + (allow_3x4 ? " must be 3x3 or 3x4" : " must be 3x3"));
  std::array<double, 9> m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[std::size_t(r * 3 + c)] = a.at(r, c);
  return m;
}

std::vector<double> coefficients(const py::handle& h) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw WrongType("D must be an array of numbers");
  // cv2 accepts (n,), (1, n) and (n, 1): any shape with one non-trivial axis.
  py::ssize_t big = 0;
  for (py::ssize_t d = 0; d < a.ndim(); ++d)
    if (a.shape(d) != 1) ++big;
  if (big > 1) throw std::invalid_argument("D must be a vector of coefficients (shape (n,), (1, n) or (n, 1))");
  return std::vector<double>(a.data(), a.data() + a.size());
}

std::pair<int, int> image_size(const py::handle& h) {
  if (!py::isinstance<py::sequence>(h) || py::len(h) != 2) throw WrongType("size must be (width, height)");
  const auto seq = py::reinterpret_borrow<py::sequence>(h);
  const long w = long(integer(seq[0], "size")), ht = long(integer(seq[1], "size"));
  if (w < 1 || ht < 1 || w > 32767 || ht > 32767)
    throw std::invalid_argument("size (width, height) must be 1..32767 each");
  return {int(w), int(ht)};
}

rr::LensModel lens_model(const std::string& s) {
  if (s == "pinhole") return rr::LensModel::kPinhole;
  if (s == "fisheye") return rr::LensModel::kFisheye;
  throw std::invalid_argument("unknown model '" + s + "'; use pinhole or fisheye");
}

rr::CameraModel camera(const py::handle& K, const py::handle& D, const py::handle& size, const py::handle& R,
                       const py::handle& P, const std::string& model) {
  rr::CameraModel c;
  c.model = lens_model(model);
  c.K = matrix3(K, "K");
  c.distortion = coefficients(D);
  if (!R.is_none()) c.R = matrix3(R, "R");
  if (!P.is_none()) c.P = matrix3(P, "P", true);
  const auto [w, h] = image_size(size);
  c.width = w;
  c.height = h;
  const std::string why = rr::validate_camera(c);
  if (!why.empty()) throw std::invalid_argument(why);
  return c;
}

py::array_t<double> matrix_array(const std::array<double, 9>& m) {
  py::array_t<double> a({3, 3});
  std::memcpy(a.mutable_data(), m.data(), sizeof(m));
  return a;
}

py::tuple undistort_rectify_map(const py::handle& K, const py::handle& D, const py::handle& size, const py::handle& R,
                                const py::handle& P, const std::string& model) {
  const rr::CameraModel c = camera(K, D, size, R, P, model);
  py::array_t<float> mx({c.height, c.width}), my({c.height, c.width});
  float* px = mx.mutable_data();
  float* py_ = my.mutable_data();
  {
    py::gil_scoped_release nogil;
    const rr::CoordMap m = rr::sample_map(c.width, c.height, rr::undistort_rectify_map(c));
    for (std::size_t i = 0; i < m.x.size(); ++i) px[i] = float(m.x[i]), py_[i] = float(m.y[i]);
  }
  return py::make_tuple(mx, my);
}

py::array_t<double> optimal_new_camera_matrix(const py::handle& K, const py::handle& D, const py::handle& size,
                                              double alpha, const std::string& model) {
  const rr::CameraModel c = camera(K, D, size, py::none(), py::none(), model);
  return matrix_array(rr::optimal_new_camera_matrix(c, alpha));
}

py::dict read_calibration(const std::string& path, const std::string& side, const std::string& model) {
  rr::CalibrationRequest req;
  if (side == "left") req.side = rr::StereoSide::kLeft;
  else if (side == "right") req.side = rr::StereoSide::kRight;
  else if (!side.empty()) throw std::invalid_argument("side must be None, 'left' or 'right'");
  if (!model.empty()) req.model = lens_model(model);
  rr::Calibration cal;
  try {
    cal = rr::read_calibration(path, req);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());  // malformed or unreadable: ValueError with the reason
  }
  const rr::CameraModel& c = cal.camera;
  py::dict d;
  d["K"] = matrix_array(c.K);
  py::array_t<double> D(py::ssize_t(c.distortion.size()));
  if (!c.distortion.empty()) std::memcpy(D.mutable_data(), c.distortion.data(), c.distortion.size() * sizeof(double));
  d["D"] = D;
  d["R"] = matrix_array(c.R);
  const bool has_p = std::any_of(c.P.begin(), c.P.end(), [](double v) { return v != 0; });
  d["P"] = matrix_array(has_p ? c.P : c.K);
  d["model"] = rr::lens_model_name(c.model);
  d["size"] = c.width > 0 && c.height > 0 ? py::object(py::make_tuple(c.width, c.height)) : py::object(py::none());
  d["notes"] = cal.notes;
  return d;
}

std::vector<std::string> kernels() {
  std::vector<std::string> names;
  for (const rr::KernelDef& k : rr::all_kernels()) names.emplace_back(k.name);
  return names;
}

}  // namespace

PYBIND11_MODULE(_qiwarp, m) {
  m.doc() = "C++ part of qiwarp (see qiwarp/__init__.py and docs/python.md)";
  // TypeError here is qiwarp's wrong-type error: raised as Python's own TypeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const WrongType& e) {
      PyErr_SetString(PyExc_TypeError, e.what());
    }
  });

  m.def("remap", &remap, py::arg("src"), py::arg("map_x"), py::arg("map_y"), py::arg("kernel"), py::arg("border"),
        py::arg("fill"));
  m.def("_reference_remap", &reference_remap, py::arg("src"), py::arg("map_x"), py::arg("map_y"), py::arg("kernel"),
        py::arg("border"), py::arg("fill"), py::arg("quantize"));
  m.def("undistort_rectify_map", &undistort_rectify_map, py::arg("K"), py::arg("D"), py::arg("size"), py::arg("R"),
        py::arg("P"), py::arg("model"));
  m.def("optimal_new_camera_matrix", &optimal_new_camera_matrix, py::arg("K"), py::arg("D"), py::arg("size"),
        py::arg("alpha"), py::arg("model"));
  m.def("read_calibration", &read_calibration, py::arg("path"), py::arg("side"), py::arg("model"));
  m.def("kernels", &kernels);
  m.def("default_kernel", [] {
    const rr::KernelDef* k = rr::default_kernel();
    return k ? std::string(k->name) : std::string();
  });
  m.def("simd_target", [] { return rr::active_simd_target(); });

  py::class_<PyResampler>(m, "Resampler")
      .def(py::init([](const std::string& kernel, const py::handle& src_shape, const py::handle& dtype,
                       const py::handle& mx, const py::handle& my, const std::string& border, double fill, int threads,
                       const std::string& arithmetic) {
             const Shape s = shape_from_tuple(src_shape);
             const Dtype d = dtype_from_object(dtype);
             const rr::CoordMap map = coord_map(mx, my);
             return std::make_unique<PyResampler>(kernel, s, d, map, border_spec(border, fill), threads, arithmetic);
           }),
           py::arg("kernel"), py::arg("src_shape"), py::arg("dtype"), py::arg("map_x"), py::arg("map_y"),
           py::arg("border"), py::arg("fill"), py::arg("threads"), py::arg("arithmetic"))
      .def("process", &PyResampler::process, py::arg("src"), py::arg("out") = py::none())
      .def_property_readonly("src_shape", [](const PyResampler& r) {
        const Shape& s = r.in_shape();
        return s.channel_axis ? py::make_tuple(s.height, s.width, s.channels) : py::make_tuple(s.height, s.width);
      })
      .def_property_readonly("out_shape", [](const PyResampler& r) {
        const Shape& s = r.out_shape();
        return s.channel_axis ? py::make_tuple(s.height, s.width, s.channels) : py::make_tuple(s.height, s.width);
      })
      .def_property_readonly("dtype", [](const PyResampler& r) { return numpy_dtype(r.dtype()); })
      .def_property_readonly("kernel", [](const PyResampler& r) { return std::string(r.engine().kernel().name); })
      .def_property_readonly("border", [](const PyResampler& r) { return std::string(rr::border_name(r.border().mode)); })
      .def_property_readonly("fill", [](const PyResampler& r) { return r.border().fill; })
      .def_property_readonly("threads", [](const PyResampler& r) { return r.engine().threads(); })
      .def_property_readonly("arithmetic",
                             [](const PyResampler& r) { return std::string(re::arithmetic_name(r.engine().arithmetic())); })
      .def("describe", [](const PyResampler& r) { return r.engine().describe(); });
}
