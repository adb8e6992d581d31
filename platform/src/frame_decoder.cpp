#include "platform/frame_decoder.h"

#include <libyuv/convert_argb.h>
#include <libyuv/convert.h>
#include <libyuv/planar_functions.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace platform {

namespace {
inline uint8_t clamp8(int v) { return uint8_t(v < 0 ? 0 : v > 255 ? 255 : v); }
// Every MJPEG decode: the fast DCT, and at most 500 progressive scans (TJFLAG_LIMITSCANS, as
// read_image does): a frame of thousands of scans would take seconds per frame, not be a camera's.
constexpr int kTjDecodeFlags = TJFLAG_FASTDCT | TJFLAG_LIMITSCANS;
}  // namespace

// BT.601 in 16.16 fixed point, rounded: the coefficients are round(65536 * the matrix entries
// (limited range: scaled by 255/219 for luma and 255/224 for chroma)).
void yuv_to_rgb(int y, int u, int v, YuvRange range, uint8_t rgb[3]) {
  const int d = u - 128, e = v - 128;
  int r, g, b;
  if (range == YuvRange::kLimited) {
    const int c = 76284 * (y - 16);
    r = c + 104595 * e;
    g = c - 25624 * d - 53281 * e;
    b = c + 132252 * d;
  } else {
    const int c = y << 16;
    r = c + 91881 * e;
    g = c - 22554 * d - 46802 * e;
    b = c + 116130 * d;
  }
  rgb[0] = clamp8((r + 32768) >> 16);
  rgb[1] = clamp8((g + 32768) >> 16);
  rgb[2] = clamp8((b + 32768) >> 16);
}

void rgb_to_yuv(int r, int g, int b, YuvRange range, uint8_t yuv[3]) {
  int y, u, v;
  if (range == YuvRange::kLimited) {
    y = 16829 * r + 33039 * g + 6416 * b + (16 << 16);
    u = -9714 * r - 19071 * g + 28784 * b + (128 << 16);
    v = 28784 * r - 24103 * g - 4681 * b + (128 << 16);
  } else {
    y = 19595 * r + 38470 * g + 7471 * b;
    u = -11059 * r - 21709 * g + 32768 * b + (128 << 16);
    v = 32768 * r - 27439 * g - 5329 * b + (128 << 16);
  }
  yuv[0] = clamp8((y + 32768) >> 16);
  yuv[1] = clamp8((u + 32768) >> 16);
  yuv[2] = clamp8((v + 32768) >> 16);
}

struct FrameDecoder::Jpeg {
  tjhandle handle = nullptr;
  Jpeg() : handle(tjInitDecompress()) {
    if (!handle) throw std::runtime_error("libturbojpeg: cannot create a decompressor");
  }
  ~Jpeg() { tjDestroy(handle); }
};

FrameDecoder::FrameDecoder() = default;
FrameDecoder::~FrameDecoder() = default;

namespace {
// Chroma sample pair and weight (in quarters) of the second for each luma coordinate, for chroma
// subsampled by 2 with samples either co-sited with even luma samples or centred between pairs.
void upsampling_table(int luma, int chroma, bool centred, std::vector<int>& c0,
                      std::vector<int>& c1, std::vector<int>& w) {
  c0.resize(luma);
  c1.resize(luma);
  w.resize(luma);
  for (int x = 0; x < luma; ++x) {
    const int i = x / 2;
    int a, b, wt;
    if (centred) {  // position i - 1/4 (even x) or i + 1/4 (odd x)
      if (x % 2 == 0) { a = i - 1; b = i; wt = 3; } else { a = i; b = i + 1; wt = 1; }
    } else {        // position i (even x) or i + 1/2 (odd x)
      if (x % 2 == 0) { a = i; b = i; wt = 0; } else { a = i; b = i + 1; wt = 2; }
    }
    c0[x] = std::clamp(a, 0, chroma - 1);
    c1[x] = std::clamp(b, 0, chroma - 1);
    w[x] = wt;
  }
}
}  // namespace

inline void FrameDecoder::put_rgb(int y, int u, int v, uint8_t* rgb) const {
  const int c = ty_[y];
  rgb[0] = clamp8((c + trv_[v]) >> 16);
  rgb[1] = clamp8((c + tgu_[u] + tgv_[v]) >> 16);
  rgb[2] = clamp8((c + tbu_[u]) >> 16);
}

void FrameDecoder::prepare(PixelFormat format, Size size, YuvOptions options) {
  if (size.width <= 0 || size.height <= 0)
    throw std::invalid_argument("frame size " + to_string(size) + " is empty");
  const bool limited = options.range == YuvRange::kLimited;
  for (int i = 0; i < 256; ++i) {  // the coefficients of yuv_to_rgb
    const int d = i - 128;
    ty_[i] = (limited ? 76284 * (i - 16) : i << 16) + 32768;
    trv_[i] = (limited ? 104595 : 91881) * d;
    tgu_[i] = -(limited ? 25624 : 22554) * d;
    tgv_[i] = -(limited ? 53281 : 46802) * d;
    tbu_[i] = (limited ? 132252 : 116130) * d;
  }
  format_ = format;
  size_ = size;
  options_ = options;
  out_ = {size.width, size.height, working_channels(format)};
  const int cw = (size.width + 1) / 2, ch = (size.height + 1) / 2;
  const bool h_centred = options.siting == ChromaSiting::kCenter;
  const bool v_centred = options.siting != ChromaSiting::kTopLeft;
  switch (format) {
    case PixelFormat::kYUYV:
      if (size.width % 2) throw std::invalid_argument("YUYV needs an even width");
      upsampling_table(size.width, cw, false, col0_, col1_, colw_);  // 4:2:2 is co-sited
      break;
    case PixelFormat::kNV12:
    case PixelFormat::kI420:
      upsampling_table(size.width, cw, h_centred, col0_, col1_, colw_);
      upsampling_table(size.height, ch, v_centred, row0_, row1_, roww_);
      chroma_row_.assign(size_t(2) * cw, 0);
      break;
    case PixelFormat::kMJPEG:
      if (!jpeg_) jpeg_ = std::make_unique<Jpeg>();
      break;
    default: break;
  }
}

void FrameDecoder::decode_420(const uint8_t* y, size_t y_stride, const uint8_t* u, const uint8_t* v,
                              size_t c_stride, int c_step, rt_resample::ImageView<uint8_t> out) {
  for (int r = 0; r < size_.height; ++r) {
    const uint8_t* yr = y + r * y_stride;
    const uint8_t* u0 = u + row0_[r] * c_stride;
    const uint8_t* u1 = u + row1_[r] * c_stride;
    const uint8_t* v0 = v + row0_[r] * c_stride;
    const uint8_t* v1 = v + row1_[r] * c_stride;
    const int wy = roww_[r];
    // Vertical first, once per chroma sample (the bilinear weights factor: the sum is the same).
    const int cw = int(chroma_row_.size() / 2);
    int* cu = chroma_row_.data();
    int* cv = cu + cw;
    for (int i = 0; i < cw; ++i) {
      cu[i] = (4 - wy) * u0[i * c_step] + wy * u1[i * c_step];
      cv[i] = (4 - wy) * v0[i * c_step] + wy * v1[i * c_step];
    }
    uint8_t* o = &out.at(0, r);
    for (int x = 0; x < size_.width; ++x) {
      const int a = col0_[x], b = col1_[x], wx = colw_[x];
      const int uu = ((4 - wx) * cu[a] + wx * cu[b] + 8) >> 4;
      const int vv = ((4 - wx) * cv[a] + wx * cv[b] + 8) >> 4;
      put_rgb(yr[x], uu, vv, o + x * out.pixel_stride);
    }
  }
}

void FrameDecoder::decode(const Frame& f, rt_resample::ImageView<uint8_t> out) {
  const int w = size_.width, h = size_.height;
  if (f.width != w || f.height != h || f.format != format_)
    throw std::invalid_argument("frame does not match the prepared format");
  if (out.width != w || out.height != h || out.channels != out_.channels || out.channel_stride != 1)
    throw std::invalid_argument("decode target does not match the working format");
  switch (format_) {
    case PixelFormat::kRGB24:
    case PixelFormat::kGREY:
      for (int r = 0; r < h; ++r)
        std::memcpy(&out.at(0, r), f.plane[0] + r * f.stride[0], size_t(w) * out_.channels);
      break;
    case PixelFormat::kGREY16:
      for (int r = 0; r < h; ++r) {
        const uint8_t* s = f.plane[0] + r * f.stride[0];
        uint8_t* o = &out.at(0, r);
        for (int x = 0; x < w; ++x) {
          uint16_t v;
          std::memcpy(&v, s + 2 * x, 2);
          o[x] = uint8_t((uint32_t(v) * 255 + 32767) / 65535);  // v * 255 / 65535, rounded
        }
      }
      break;
    case PixelFormat::kBGR24:
      for (int r = 0; r < h; ++r) {
        const uint8_t* s = f.plane[0] + r * f.stride[0];
        uint8_t* o = &out.at(0, r);
        for (int x = 0; x < w; ++x) {
          o[3 * x] = s[3 * x + 2];
          o[3 * x + 1] = s[3 * x + 1];
          o[3 * x + 2] = s[3 * x];
        }
      }
      break;
    case PixelFormat::kYUYV:
      // Pairs Y0 U Y1 V: the even pixel has its own chroma, the odd one the mean of its pair's and
      // the next pair's (co-sited 4:2:2; the last pair repeats its own).
      for (int r = 0; r < h; ++r) {
        const uint8_t* s = f.plane[0] + r * f.stride[0];
        uint8_t* o = &out.at(0, r);
        const int pairs = w / 2;
        for (int i = 0; i < pairs; ++i, s += 4, o += 6) {
          const int u = s[1], v = s[3];
          const int un = i + 1 < pairs ? s[5] : u, vn = i + 1 < pairs ? s[7] : v;
          put_rgb(s[0], u, v, o);
          put_rgb(s[2], (u + un + 1) >> 1, (v + vn + 1) >> 1, o + 3);
        }
      }
      break;
    case PixelFormat::kNV12:
      decode_420(f.plane[0], f.stride[0], f.plane[1], f.plane[1] + 1, f.stride[1], 2, out);
      break;
    case PixelFormat::kI420:
      decode_420(f.plane[0], f.stride[0], f.plane[1], f.plane[2], f.stride[1], 1, out);
      break;
    case PixelFormat::kYUV444:
      for (int r = 0; r < h; ++r) {
        uint8_t* o = &out.at(0, r);
        for (int x = 0; x < w; ++x)
          put_rgb(f.plane[0][r * f.stride[0] + x], f.plane[1][r * f.stride[1] + x],
                  f.plane[2][r * f.stride[2] + x], o + 3 * x);
      }
      break;
    case PixelFormat::kMJPEG: {
      auto* src = const_cast<unsigned char*>(f.plane[0]);
      (void)mjpeg_subsampling(f);
      if (tjDecompress2(jpeg_->handle, src, f.bytes_used, &out.at(0, 0), w,
                        int(out.row_stride), h, TJPF_RGB, kTjDecodeFlags) != 0 &&
          tjGetErrorCode(jpeg_->handle) == TJERR_FATAL)
        throw std::runtime_error(std::string("corrupt MJPEG frame: ") + tjGetErrorStr2(jpeg_->handle));
      break;
    }
  }
}

int FrameDecoder::mjpeg_subsampling(const Frame& f) {
  int jw = 0, jh = 0, sub = 0, cs = 0;
  if (tjDecompressHeader3(jpeg_->handle, const_cast<unsigned char*>(f.plane[0]), f.bytes_used, &jw, &jh, &sub, &cs) != 0)
    throw std::runtime_error(std::string("corrupt MJPEG frame: ") + tjGetErrorStr2(jpeg_->handle));
  if (jw != size_.width || jh != size_.height)
    throw std::runtime_error("MJPEG frame is " + std::to_string(jw) + "x" + std::to_string(jh) +
                             ", the stream was negotiated at " + to_string(size_));
  return sub;
}

void FrameDecoder::prepare_working(PixelFormat format, Size size, YuvOptions options) {
  using EPF = rt_resample::engine::PixelFormat;
  prepare(format, size, options);  // size checks; the MJPEG decompressor
  passthrough_ = false;
  work_ = {EPF::kRgb24, size.width, size.height, options.range};
  if (const auto native = engine_format(format)) {
    work_.format = *native;
    passthrough_ = true;
  } else if (format == PixelFormat::kMJPEG && size.width % 2 == 0 && size.height % 2 == 0) {
    work_.format = EPF::kI420;
    work_.range = YuvRange::kFull;  // JFIF
    // Chroma of a 4:2:2 or 4:4:4 JPEG (two planes at up to full size), or the RGB of the others.
    jpeg_scratch_.assign(size_t(size.width) * size.height * 3, 0);
  } else if (format == PixelFormat::kMJPEG) {
    work_.range = YuvRange::kFull;
  }
  if (const char* why = rt_resample::engine::frame_size_problem(work_.format, size.width, size.height); *why)
    throw std::invalid_argument(std::string(pixel_format_name(format)) + " " + to_string(size) + ": " + why);
}

rt_resample::engine::ConstFrameView FrameDecoder::view(const Frame& f) {
  rt_resample::engine::ConstFrameView v;
  const auto native = engine_format(f.format);
  if (!native) throw std::invalid_argument(std::string(pixel_format_name(f.format)) + " frames need a decode");
  v.format = *native;
  v.width = f.width;
  v.height = f.height;
  for (int p = 0; p < 3; ++p) {
    v.plane[p] = f.plane[p];
    v.stride[p] = std::ptrdiff_t(f.stride[p]);
  }
  return v;
}

void FrameDecoder::decode(const Frame& f, const rt_resample::engine::FrameView& out) {
  using EPF = rt_resample::engine::PixelFormat;
  const int w = size_.width, h = size_.height;
  if (f.width != w || f.height != h || f.format != format_)
    throw std::invalid_argument("frame does not match the prepared format");
  if (out.format != work_.format || out.width != w || out.height != h)
    throw std::invalid_argument("decode target does not match the working format");
  if (format_ == PixelFormat::kYUV444) {
    // libyuv's R,G,B order ("RAW") is its mirrored matrix with U and V swapped.
    const auto* k = options_.range == YuvRange::kFull ? &libyuv::kYvuJPEGConstants : &libyuv::kYvuI601Constants;
    libyuv::I444ToRGB24Matrix(f.plane[0], int(f.stride[0]), f.plane[2], int(f.stride[2]), f.plane[1], int(f.stride[1]),
                              out.plane[0], int(out.stride[0]), k, w, h);
    return;
  }
  if (format_ != PixelFormat::kMJPEG) throw std::invalid_argument("passthrough frames are not decoded");
  auto* src = const_cast<unsigned char*>(f.plane[0]);
  const int sub = mjpeg_subsampling(f);
  auto failed = [&](int rc) {
    // Warnings (a truncated but decodable frame) keep the picture, as tjDecompress2 did before.
    if (rc != 0 && tjGetErrorCode(jpeg_->handle) == TJERR_FATAL)
      throw std::runtime_error(std::string("corrupt MJPEG frame: ") + tjGetErrorStr2(jpeg_->handle));
  };
  if (out.format == EPF::kRgb24) {  // odd sizes
    failed(tjDecompress2(jpeg_->handle, src, f.bytes_used, out.plane[0], w, int(out.stride[0]), h, TJPF_RGB,
                         kTjDecodeFlags));
    return;
  }
  const int cw = w / 2, ch = h / 2;
  unsigned char* planes[3] = {out.plane[0], out.plane[1], out.plane[2]};
  int strides[3] = {int(out.stride[0]), int(out.stride[1]), int(out.stride[2])};
  uint8_t* su = jpeg_scratch_.data();
  switch (sub) {
    case TJSAMP_420:
      failed(tjDecompressToYUVPlanes(jpeg_->handle, src, f.bytes_used, planes, w, strides, h, kTjDecodeFlags));
      break;
    case TJSAMP_GRAY:
      failed(tjDecompressToYUVPlanes(jpeg_->handle, src, f.bytes_used, planes, w, strides, h, kTjDecodeFlags));
      libyuv::SetPlane(out.plane[1], strides[1], cw, ch, 128);
      libyuv::SetPlane(out.plane[2], strides[2], cw, ch, 128);
      break;
    case TJSAMP_422:
    case TJSAMP_444: {
      const int pw = sub == TJSAMP_422 ? cw : w;  // chroma plane width as decoded
      uint8_t* sv = su + size_t(pw) * h;
      planes[1] = su;
      planes[2] = sv;
      strides[1] = strides[2] = pw;
      failed(tjDecompressToYUVPlanes(jpeg_->handle, src, f.bytes_used, planes, w, strides, h, kTjDecodeFlags));
      for (int c = 0; c < 2; ++c) {
        const uint8_t* p = c == 0 ? su : sv;
        uint8_t* o = out.plane[1 + c];
        const int os = int(out.stride[1 + c]);
        if (sub == TJSAMP_422) {
          // Rows 2j and 2j+1 averaged: the 4:2:0 sample centred between them (vectorized).
          libyuv::InterpolatePlane(p, 2 * pw, p + pw, 2 * pw, o, os, cw, ch, 128);
        } else {
          for (int j = 0; j < ch; ++j) {
            const uint8_t* __restrict a = p + size_t(2 * j) * pw;
            const uint8_t* __restrict b = a + pw;
            uint8_t* __restrict d = o + std::ptrdiff_t(j) * os;
            for (int i = 0; i < cw; ++i) d[i] = uint8_t((a[2 * i] + a[2 * i + 1] + b[2 * i] + b[2 * i + 1] + 2) >> 2);
          }
        }
      }
      break;
    }
    default:  // 4:4:0, 4:1:1: through RGB
      failed(tjDecompress2(jpeg_->handle, src, f.bytes_used, su, w, 3 * w, h, TJPF_RGB, kTjDecodeFlags));
      libyuv::RAWToJ420(su, 3 * w, out.plane[0], strides[0], out.plane[1], strides[1], out.plane[2], strides[2], w, h);
      break;
  }
}

void FrameEncoder::prepare(const ImageFormat& input, PixelFormat format, YuvOptions options) {
  if (format == PixelFormat::kMJPEG)
    throw std::invalid_argument(std::string("cannot write ") + pixel_format_name(format));
  if (format == PixelFormat::kYUYV && input.width % 2)
    throw std::invalid_argument(std::string(pixel_format_name(format)) + " needs an even width");
  if ((format == PixelFormat::kI420 || format == PixelFormat::kNV12) && (input.width % 2 || input.height % 2))
    throw std::invalid_argument(std::string(pixel_format_name(format)) + " needs an even size");
  in_ = input;
  format_ = format;
  options_ = options;
  bytes_ = packed_frame_bytes(format, input.width, input.height);
}

void FrameEncoder::encode(rt_resample::ImageView<const uint8_t> in, uint8_t* dst) const {
  const int w = in_.width, h = in_.height;
  const bool grey = in_.channels == 1;
  const YuvRange range = options_.range;
  // Pixel (x, y) as R, G, B whatever the working image holds.
  auto rgb = [&](int x, int y, int c) { return int(in.at(x, y, grey ? 0 : c)); };
  auto yuv = [&](int x, int y, uint8_t out[3]) {
    if (grey) {
      const int v = in.at(x, y);
      out[0] = range == YuvRange::kFull ? uint8_t(v) : uint8_t((v * 219 + 127) / 255 + 16);
      out[1] = out[2] = 128;
    } else {
      rgb_to_yuv(rgb(x, y, 0), rgb(x, y, 1), rgb(x, y, 2), range, out);
    }
  };
  switch (format_) {
    case PixelFormat::kRGB24:
    case PixelFormat::kBGR24:
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int c = 0; c < 3; ++c)
            *dst++ = uint8_t(rgb(x, y, format_ == PixelFormat::kRGB24 ? c : 2 - c));
      break;
    case PixelFormat::kGREY:
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          if (grey) { *dst++ = in.at(x, y); continue; }
          uint8_t p[3];
          rgb_to_yuv(rgb(x, y, 0), rgb(x, y, 1), rgb(x, y, 2), YuvRange::kFull, p);
          *dst++ = p[0];
        }
      break;
    case PixelFormat::kYUV444: {
      uint8_t* py = dst;
      uint8_t* pu = dst + size_t(w) * h;
      uint8_t* pv = pu + size_t(w) * h;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          uint8_t p[3];
          yuv(x, y, p);
          *py++ = p[0];
          *pu++ = p[1];
          *pv++ = p[2];
        }
      break;
    }
    case PixelFormat::kYUYV:
      // Chroma co-sited with even pixels: a [1 2 1]/4 filter centred on them.
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; x += 2) {
          uint8_t l[3], c[3], r[3];
          yuv(std::max(x - 1, 0), y, l);
          yuv(x, y, c);
          yuv(x + 1, y, r);
          *dst++ = c[0];
          *dst++ = uint8_t((l[1] + 2 * c[1] + r[1] + 2) >> 2);
          *dst++ = r[0];
          *dst++ = uint8_t((l[2] + 2 * c[2] + r[2] + 2) >> 2);
        }
      break;
    case PixelFormat::kNV12:
    case PixelFormat::kI420: {
      const bool nv12 = format_ == PixelFormat::kNV12;
      const int step = nv12 ? 2 : 1;
      uint8_t* py = dst;
      uint8_t* pu = dst + size_t(w) * h;
      uint8_t* pv = nv12 ? pu + 1 : pu + size_t(w / 2) * (h / 2);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          uint8_t p[3];
          yuv(x, y, p);
          *py++ = p[0];
        }
      // Siting: MPEG-2 (co-sited horizontally: [1 2 1] on even columns; centred vertically: the
      // mean of the two rows) or centred (2x2 mean).
      const bool h_centred = options_.siting == ChromaSiting::kCenter;
      for (int y = 0; y < h; y += 2)
        for (int x = 0; x < w; x += 2) {
          int su = 0, sv = 0, n = 0;
          for (int dy = 0; dy < 2; ++dy) {
            const int taps = h_centred ? 2 : 3;
            for (int t = 0; t < taps; ++t) {
              const int xx = h_centred ? x + t : std::clamp(x - 1 + t, 0, w - 1);
              const int wt = h_centred ? 1 : (t == 1 ? 2 : 1);
              uint8_t p[3];
              yuv(xx, y + dy, p);
              su += wt * p[1];
              sv += wt * p[2];
              n += wt;
            }
          }
          *pu = uint8_t((su + n / 2) / n);
          *pv = uint8_t((sv + n / 2) / n);
          pu += step;
          pv += step;
        }
      break;
    }
    default: break;
  }
}

}  // namespace platform
