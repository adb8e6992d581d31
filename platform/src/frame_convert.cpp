#include "platform/frame_convert.h"

#include <libyuv/convert.h>
#include <libyuv/convert_argb.h>
#include <libyuv/convert_from.h>
#include <libyuv/convert_from_argb.h>
#include <libyuv/planar_functions.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace platform {

namespace {
using rt_resample::engine::ConstFrameView;
using rt_resample::engine::FrameView;
using EPF = rt_resample::engine::PixelFormat;

bool convertible(EPF f) {
  switch (f) {
    case EPF::kGray8:
    case EPF::kRgb24:
    case EPF::kBgr24:
    case EPF::kYuyv:
    case EPF::kNv12:
    case EPF::kI420: return true;
    default: return false;
  }
}
int S(std::ptrdiff_t stride) { return int(stride); }

// Bytes of one row of plane p of a frame of format f and width w.
int row_bytes(EPF f, int p, int w) {
  switch (f) {
    case EPF::kRgb24:
    case EPF::kBgr24: return 3 * w;
    case EPF::kYuyv: return 2 * w;
    case EPF::kNv12: return w;  // Y, and w/2 U,V pairs
    case EPF::kI420: return p == 0 ? w : w / 2;
    case EPF::kGray16: return 2 * w;
    default: return w;
  }
}

void copy_frame(const ConstFrameView& in, const FrameView& out) {
  for (int p = 0; p < rt_resample::engine::plane_count(in.format); ++p) {
    const int rows = p == 0 ? in.height : in.height / 2;
    libyuv::CopyPlane(in.plane[p], S(in.stride[p]), out.plane[p], S(out.stride[p]), row_bytes(in.format, p, in.width),
                      rows);
  }
}

const libyuv::YuvConstants* yuv_constants(YuvRange range, bool rgb_order) {
  // libyuv's "RGB24" is B,G,R in memory and "RAW" R,G,B: R,G,B comes from the mirrored matrix
  // with U and V swapped (what libyuv's own I420ToRAW does).
  if (range == YuvRange::kFull) return rgb_order ? &libyuv::kYvuJPEGConstants : &libyuv::kYuvJPEGConstants;
  return rgb_order ? &libyuv::kYvuI601Constants : &libyuv::kYuvI601Constants;
}
}  // namespace

bool FrameConverter::can_convert(EPF from, EPF to) {
  if (from == EPF::kGray16) return to == EPF::kGray16 || to == EPF::kGray8;
  return convertible(from) && convertible(to);
}

void FrameConverter::prepare(const FrameFormat& input, EPF output) {
  if (!can_convert(input.format, output))
    throw std::invalid_argument(std::string("no conversion from ") + rt_resample::engine::pixel_format_name(input.format) +
                                " to " + rt_resample::engine::pixel_format_name(output));
  for (EPF f : {input.format, output})
    if (const char* why = rt_resample::engine::frame_size_problem(f, input.width, input.height); *why)
      throw std::invalid_argument(std::string("conversion to ") + rt_resample::engine::pixel_format_name(output) + ": " + why);
  in_ = input;
  out_ = output;
  // An I420 or I422 frame of the input size for the two-step paths (both fit in w * h * 2).
  scratch_.assign(size_t(input.width) * input.height * 2, 0);
}

void FrameConverter::to_i420(const ConstFrameView& in, const FrameView& o) {
  const int w = in.width, h = in.height;
  const bool full = in_.range == YuvRange::kFull;
  uint8_t *y = o.plane[0], *u = o.plane[1], *v = o.plane[2];
  const int ys = S(o.stride[0]), us = S(o.stride[1]), vs = S(o.stride[2]);
  switch (in.format) {
    case EPF::kI420:
      libyuv::I420Copy(in.plane[0], S(in.stride[0]), in.plane[1], S(in.stride[1]), in.plane[2], S(in.stride[2]), y, ys,
                       u, us, v, vs, w, h);
      break;
    case EPF::kNv12:
      libyuv::NV12ToI420(in.plane[0], S(in.stride[0]), in.plane[1], S(in.stride[1]), y, ys, u, us, v, vs, w, h);
      break;
    case EPF::kYuyv: libyuv::YUY2ToI420(in.plane[0], S(in.stride[0]), y, ys, u, us, v, vs, w, h); break;
    case EPF::kRgb24:
      (full ? libyuv::RAWToJ420 : libyuv::RAWToI420)(in.plane[0], S(in.stride[0]), y, ys, u, us, v, vs, w, h);
      break;
    case EPF::kBgr24:
      (full ? libyuv::RGB24ToJ420 : libyuv::RGB24ToI420)(in.plane[0], S(in.stride[0]), y, ys, u, us, v, vs, w, h);
      break;
    case EPF::kGray8: libyuv::I400ToI420(in.plane[0], S(in.stride[0]), y, ys, u, us, v, vs, w, h); break;
    default: break;
  }
}

void FrameConverter::convert(const ConstFrameView& in, const FrameView& out) {
  if (in.format != in_.format || in.width != in_.width || in.height != in_.height || out.format != out_ ||
      out.width != in_.width || out.height != in_.height)
    throw std::invalid_argument("FrameConverter::convert: frames do not match the prepared formats");
  const int w = in.width, h = in.height;
  if (in.format == out_) return copy_frame(in, out);
  // The scratch frame as I420 (for NV12 / YUYV targets) or I422 (YUYV -> RGB).
  FrameView tmp = rt_resample::engine::packed_frame(EPF::kI420, w, h, scratch_.data());
  const ConstFrameView tmpc = rt_resample::engine::as_const(tmp);
  switch (out_) {
    case EPF::kI420: to_i420(in, out); break;
    case EPF::kNv12:
    case EPF::kYuyv: {
      ConstFrameView src = in;
      if (in.format != EPF::kI420) {
        to_i420(in, tmp);
        src = tmpc;
      }
      if (out_ == EPF::kNv12)
        libyuv::I420ToNV12(src.plane[0], S(src.stride[0]), src.plane[1], S(src.stride[1]), src.plane[2],
                           S(src.stride[2]), out.plane[0], S(out.stride[0]), out.plane[1], S(out.stride[1]), w, h);
      else
        libyuv::I420ToYUY2(src.plane[0], S(src.stride[0]), src.plane[1], S(src.stride[1]), src.plane[2],
                           S(src.stride[2]), out.plane[0], S(out.stride[0]), w, h);
      break;
    }
    case EPF::kRgb24:
    case EPF::kBgr24: {
      const bool rgb = out_ == EPF::kRgb24;
      const auto* k = yuv_constants(in_.range, rgb);
      uint8_t* d = out.plane[0];
      const int ds = S(out.stride[0]);
      switch (in.format) {
        case EPF::kRgb24:
        case EPF::kBgr24: libyuv::RAWToRGB24(in.plane[0], S(in.stride[0]), d, ds, w, h); break;  // swaps R and B
        case EPF::kI420:
          libyuv::I420ToRGB24Matrix(in.plane[0], S(in.stride[0]), in.plane[rgb ? 2 : 1], S(in.stride[rgb ? 2 : 1]),
                                    in.plane[rgb ? 1 : 2], S(in.stride[rgb ? 1 : 2]), d, ds, k, w, h);
          break;
        case EPF::kNv12:
          (rgb ? libyuv::NV21ToRGB24Matrix : libyuv::NV12ToRGB24Matrix)(in.plane[0], S(in.stride[0]), in.plane[1],
                                                                        S(in.stride[1]), d, ds, k, w, h);
          break;
        case EPF::kYuyv: {
          // To planar 4:2:2 in the scratch frame, then 4:2:2 -> RGB.
          uint8_t* py = scratch_.data();
          uint8_t* pu = py + size_t(w) * h;
          uint8_t* pv = pu + size_t(w / 2) * h;
          libyuv::YUY2ToI422(in.plane[0], S(in.stride[0]), py, w, pu, w / 2, pv, w / 2, w, h);
          libyuv::I422ToRGB24Matrix(py, w, rgb ? pv : pu, w / 2, rgb ? pu : pv, w / 2, d, ds, k, w, h);
          break;
        }
        case EPF::kGray8:
          for (int r = 0; r < h; ++r) {
            const uint8_t* s = in.plane[0] + std::ptrdiff_t(r) * in.stride[0];
            uint8_t* o = d + std::ptrdiff_t(r) * ds;
            for (int x = 0; x < w; ++x) o[3 * x] = o[3 * x + 1] = o[3 * x + 2] = s[x];
          }
          break;
        default: break;
      }
      break;
    }
    case EPF::kGray8:
      switch (in.format) {
        case EPF::kGray16:  // the high byte, as libyuv scales 16 -> 8 bits (scale 256: v >> 8)
          libyuv::Convert16To8Plane(reinterpret_cast<const uint16_t*>(in.plane[0]), S(in.stride[0] / 2), out.plane[0],
                                    S(out.stride[0]), 256, w, h);
          break;
        case EPF::kYuyv: libyuv::YUY2ToY(in.plane[0], S(in.stride[0]), out.plane[0], S(out.stride[0]), w, h); break;
        case EPF::kRgb24: libyuv::RAWToJ400(in.plane[0], S(in.stride[0]), out.plane[0], S(out.stride[0]), w, h); break;
        case EPF::kBgr24: libyuv::RGB24ToJ400(in.plane[0], S(in.stride[0]), out.plane[0], S(out.stride[0]), w, h); break;
        default: libyuv::CopyPlane(in.plane[0], S(in.stride[0]), out.plane[0], S(out.stride[0]), w, h); break;
      }
      break;
    default: break;
  }
}

void yuyv_to_i422(const ConstFrameView& in, uint8_t* dst) {
  const int w = in.width, h = in.height;
  uint8_t* pu = dst + size_t(w) * h;
  uint8_t* pv = pu + size_t(w / 2) * h;
  libyuv::YUY2ToI422(in.plane[0], S(in.stride[0]), dst, w, pu, w / 2, pv, w / 2, w, h);
}

}  // namespace platform
