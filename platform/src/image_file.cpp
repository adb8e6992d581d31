#include "platform/image_file.h"

#include <fcntl.h>
#include <png.h>
#include <signal.h>
#include <sys/stat.h>
#include <turbojpeg.h>
#include <unistd.h>
#include <zlib.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "rt_resample/atomic_output.h"

namespace platform {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

std::string lower_extension(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void check_size(const std::string& path, long long w, long long h, long long c) {
  if (w <= 0 || h <= 0 || c <= 0) fail(path, "image size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
  if (w > (1 << 24) || h > (1 << 24) || w * h * c > kMaxImageSamples)
    fail(path, "image size " + std::to_string(w) + "x" + std::to_string(h) + " is too large");
}

// A declared size against the reader's limits, before anything is allocated.
void check_read_size(const std::string& path, long long w, long long h, const ReadLimits& limits) {
  if (w <= 0 || h <= 0) fail(path, "image size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
  if (w > (1 << 24) || h > (1 << 24) || w * h > limits.max_pixels)
    fail(path, "image size " + std::to_string(w) + "x" + std::to_string(h) + " is too large: over the limit of " +
                   std::to_string(limits.max_pixels) + " pixels (rt-warp and rt-camera: --max-pixels raises it)");
}

// The bytes from the current position to the end of a regular file or a memory stream
// (read_image_memory's fmemopen, which has no descriptor); -1 for pipes and devices.
long long bytes_left(std::FILE* f) {
  const long here = std::ftell(f);
  if (here < 0) return -1;
  if (::fileno(f) < 0) {
    if (std::fseek(f, 0, SEEK_END) != 0) return -1;
    const long end = std::ftell(f);
    if (std::fseek(f, here, SEEK_SET) != 0) return -1;
    return end < 0 ? -1 : (long long)end - here;
  }
  struct stat st {};
  if (::fstat(::fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) return -1;
  return (long long)st.st_size - here;
}

void check_data_size(const std::string& path, std::FILE* f, long long w, long long h, int channels, int bytes) {
  const long long need = w * h * channels * bytes, have = bytes_left(f);
  if (have >= 0 && have < need)
    fail(path, "truncated pixel data: the header declares " + std::to_string(w) + "x" + std::to_string(h) + "x" +
                   std::to_string(channels) + " samples (" + std::to_string(need) + " bytes), the file holds " +
                   std::to_string(have) + " after the header");
}

struct File {
  std::FILE* f = nullptr;
  File(const std::string& path, const char* mode) : f(std::fopen(path.c_str(), mode)) {}
  ~File() {
    if (f) std::fclose(f);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
};

bool host_little_endian() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// ---- PNG (classic libpng API; errors longjmp back into the function that set the jump) ----

struct PngErr {
  std::jmp_buf jump;
  char message[256] = "";
};

void png_error_fn(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngErr*>(png_get_error_ptr(png));
  // libpng says "Read Error" when the file ends early.
  std::snprintf(e->message, sizeof e->message, "%s%s", msg,
                std::strcmp(msg, "Read Error") == 0 ? " (file truncated?)" : "");
  std::longjmp(e->jump, 1);
}
void png_warning_fn(png_structp, png_const_charp) {}

ImageFile read_png(const std::string& path, std::FILE* f, const ReadLimits& limits) {
  const long long file_bytes = bytes_left(f);
  PngErr err;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, png_error_fn, png_warning_fn);
  if (!png) fail(path, "out of memory");
  png_infop info = png_create_info_struct(png);
  // Everything the jump can skip over lives outside this frame's C++ objects' lifetimes.
  ImageFile out;
  std::vector<png_bytep> rows;
  if (setjmp(err.jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    fail(path, std::string("bad PNG: ") + err.message);
  }
  png_init_io(png, f);
  png_set_user_limits(png, 1u << 24, 1u << 24);
  png_set_chunk_malloc_max(png, 16u << 20);  // metadata chunks (text, ICC profiles)
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int depth = 0, color = 0, interlace = 0;
  png_get_IHDR(png, info, &w, &h, &depth, &color, &interlace, nullptr, nullptr);
  // Before any transform or allocation: the pixel limit, and whether the file can hold the image
  // at all. zlib inflates at most 1032:1, so a file smaller than its filtered rows / 1032 is
  // truncated (a header alone declaring 100000x100000 fails here at once).
  if (w > (1u << 24) || h > (1u << 24) || (long long)w * h > limits.max_pixels) {
    png_destroy_read_struct(&png, &info, nullptr);
    check_read_size(path, w, h, limits);
  }
  // The filtered rows zlib must produce: a filter byte and the padded bytes per row; an
  // interlaced (Adam7) image holds every pixel once too, in 7 passes of shorter rows, so its
  // pixels' bytes are a lower bound of its stream (an interlaced bomb fails here as well).
  const long long row_bits = (long long)w * depth * png_get_channels(png, info);
  const long long stream_bytes =
      interlace == PNG_INTERLACE_NONE ? (long long)h * ((row_bits + 7) / 8 + 1) : (long long)h * (row_bits / 8);
  if (file_bytes >= 0 && stream_bytes > 1032 * file_bytes + 4096) {
    png_destroy_read_struct(&png, &info, nullptr);
    fail(path, "truncated: a " + std::to_string(w) + "x" + std::to_string(h) + " PNG cannot be held in " +
                   std::to_string(file_bytes) + " bytes");
  }
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (depth == 16 && host_little_endian()) png_set_swap(png);  // PNG is big-endian
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  const int out_depth = png_get_bit_depth(png, info);
  rows.resize(h);
  if (out_depth == 16) {
    out.format = SampleFormat::kU16;
    out.max_value = 65535;
    out.u16 = rt_resample::Image<uint16_t>(int(w), int(h), channels);
    for (png_uint_32 y = 0; y < h; ++y)
      rows[y] = reinterpret_cast<png_bytep>(out.u16.samples().data() + std::size_t(y) * w * channels);
  } else {
    out.format = SampleFormat::kU8;
    out.u8 = rt_resample::Image<uint8_t>(int(w), int(h), channels);
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = out.u8.samples().data() + std::size_t(y) * w * channels;
  }
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

void write_png(const std::string& path, std::FILE* f, const void* samples, int w, int h, int c,
               int depth, int level) {
  PngErr err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, png_error_fn, png_warning_fn);
  if (!png) fail(path, "out of memory");
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(h);
  if (setjmp(err.jump)) {
    png_destroy_write_struct(&png, &info);
    fail(path, std::string("PNG write failed: ") + err.message);
  }
  static const int kColor[] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                               PNG_COLOR_TYPE_RGB_ALPHA};
  png_init_io(png, f);
  if (level < 0) {
    // OpenCV imwrite's default: fast (zlib level 1, the Sub filter only, run-length matches).
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(png, Z_BEST_SPEED);
    png_set_compression_strategy(png, Z_RLE);
  } else {
    png_set_compression_level(png, level);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  }
  png_set_IHDR(png, info, w, h, depth, kColor[c], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (depth == 16 && host_little_endian()) png_set_swap(png);
  const std::size_t row_bytes = std::size_t(w) * c * (depth / 8);
  for (int y = 0; y < h; ++y)
    rows[y] = const_cast<png_bytep>(static_cast<const png_byte*>(samples) + y * row_bytes);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

// ---- JPEG (libturbojpeg) ----

struct TjHandle {
  tjhandle h;
  explicit TjHandle(tjhandle handle) : h(handle) {}
  ~TjHandle() {
    if (h) tjDestroy(h);
  }
  TjHandle(const TjHandle&) = delete;
  TjHandle& operator=(const TjHandle&) = delete;
};

ImageFile read_jpeg(const std::string& path, std::FILE* f, const ReadLimits& limits) {
  if (std::fseek(f, 0, SEEK_END) != 0) fail(path, "cannot seek");
  const long size = std::ftell(f);
  if (size <= 0) fail(path, "file is empty");
  // Compressed data is smaller than the pixels; what is beyond that and 64 MB of metadata is not
  // a photo (and would be read into memory whole).
  if (size > (64LL << 20) + 3 * limits.max_pixels)
    fail(path, "a " + std::to_string(size) + "-byte JPEG file is larger than any image within the limit of " +
                   std::to_string(limits.max_pixels) + " pixels (rt-warp and rt-camera: --max-pixels raises it)");
  std::rewind(f);
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  if (std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size()) fail(path, "read failed");
  TjHandle tj(tjInitDecompress());
  if (!tj.h) fail(path, "cannot initialize libturbojpeg");
  int w = 0, h = 0, sub = 0, cs = 0;
  if (tjDecompressHeader3(tj.h, bytes.data(), static_cast<unsigned long>(bytes.size()), &w, &h, &sub, &cs) != 0)
    fail(path, std::string("bad JPEG: ") + tjGetErrorStr2(tj.h));
  if (cs == TJCS_CMYK || cs == TJCS_YCCK) fail(path, "CMYK JPEG files are not supported (gray or colour only)");
  const int channels = cs == TJCS_GRAY ? 1 : 3;
  check_read_size(path, w, h, limits);
  ImageFile out;
  out.format = SampleFormat::kU8;
  out.u8 = rt_resample::Image<uint8_t>(w, h, channels);
  // Straight into the interleaved image; a warning (truncated or corrupt data, which libjpeg
  // would fill with gray) is an error too: the file's pixels are not all there.
  if (tjDecompress2(tj.h, bytes.data(), static_cast<unsigned long>(bytes.size()), out.u8.samples().data(), w,
                    w * channels, h, channels == 1 ? TJPF_GRAY : TJPF_RGB, TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS) != 0)
    fail(path, std::string("bad JPEG: ") + tjGetErrorStr2(tj.h));
  return out;
}

void write_jpeg(const std::string& path, std::FILE* f, const uint8_t* samples, int w, int h, int c,
                const WriteOptions& o) {
  TjHandle tj(tjInitCompress());
  if (!tj.h) fail(path, "cannot initialize libturbojpeg");
  const int sub = c == 1 ? TJSAMP_GRAY
                  : o.jpeg_subsampling == JpegSubsampling::k444 ? TJSAMP_444
                  : o.jpeg_subsampling == JpegSubsampling::k422 ? TJSAMP_422
                                                                : TJSAMP_420;
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  const int rc = tjCompress2(tj.h, samples, w, w * c, h, c == 1 ? TJPF_GRAY : TJPF_RGB, &buf, &size, sub,
                             o.jpeg_quality, 0);
  std::unique_ptr<unsigned char, void (*)(unsigned char*)> owned(buf, [](unsigned char* p) { tjFree(p); });
  if (rc != 0) fail(path, std::string("JPEG encoding failed: ") + tjGetErrorStr2(tj.h));
  if (std::fwrite(buf, 1, size, f) != size) fail(path, "write failed");
}

// ---- PNM / PFM headers ----

// Reads the next whitespace-separated header token, skipping # comments.
bool header_token(std::FILE* f, std::string* tok) {
  tok->clear();
  int ch;
  for (;;) {
    ch = std::fgetc(f);
    if (ch == '#') {
      while (ch != EOF && ch != '\n') ch = std::fgetc(f);
      continue;
    }
    if (ch == EOF) return false;
    if (!std::isspace(ch)) break;
  }
  while (ch != EOF && !std::isspace(ch)) {
    *tok += char(ch);
    if (tok->size() > 64) return false;
    ch = std::fgetc(f);
  }
  return true;  // the single whitespace after the token is consumed
}

long long header_int(const std::string& path, std::FILE* f, const char* what) {
  std::string t;
  if (!header_token(f, &t)) fail(path, std::string("truncated header (no ") + what + ")");
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (*end || t.empty() || errno) fail(path, std::string("bad ") + what + " '" + t + "'");
  return v;
}

ImageFile read_pnm(const std::string& path, std::FILE* f, int channels, const ReadLimits& limits) {
  const long long w = header_int(path, f, "width"), h = header_int(path, f, "height");
  const long long maxval = header_int(path, f, "maxval");
  check_read_size(path, w, h, limits);
  if (maxval < 1 || maxval > 65535) fail(path, "maxval " + std::to_string(maxval) + " out of 1..65535");
  check_data_size(path, f, w, h, channels, maxval < 256 ? 1 : 2);
  ImageFile out;
  out.max_value = int(maxval);
  const std::size_t n = std::size_t(w) * h * channels;
  auto over_maxval = [&](std::size_t i, long long v) {
    fail(path, "sample " + std::to_string(v) + " at pixel " + std::to_string(i / channels % w) + "," +
                   std::to_string(i / channels / w) + " is above maxval " + std::to_string(maxval));
  };
  if (maxval < 256) {
    out.format = SampleFormat::kU8;
    out.u8 = rt_resample::Image<uint8_t>(int(w), int(h), channels);
    if (std::fread(out.u8.samples().data(), 1, n, f) != n) fail(path, "truncated pixel data");
    if (maxval < 255)
      for (std::size_t i = 0; i < n; ++i)
        if (out.u8.samples()[i] > maxval) over_maxval(i, out.u8.samples()[i]);
  } else {
    out.format = SampleFormat::kU16;
    out.u16 = rt_resample::Image<uint16_t>(int(w), int(h), channels);
    std::vector<unsigned char> raw(2 * std::size_t(w) * channels);  // one row at a time
    std::size_t i = 0;
    for (long long y = 0; y < h; ++y) {
      if (std::fread(raw.data(), 1, raw.size(), f) != raw.size()) fail(path, "truncated pixel data");
      for (std::size_t k = 0; k < raw.size() / 2; ++k, ++i) {
        const uint16_t v = uint16_t(raw[2 * k] << 8 | raw[2 * k + 1]);
        if (v > maxval) over_maxval(i, v);
        out.u16.samples()[i] = v;
      }
    }
  }
  return out;
}

ImageFile read_pfm(const std::string& path, std::FILE* f, int channels, const ReadLimits& limits) {
  const long long w = header_int(path, f, "width"), h = header_int(path, f, "height");
  std::string t;
  if (!header_token(f, &t)) fail(path, "truncated header (no scale)");
  char* end = nullptr;
  const double scale = std::strtod(t.c_str(), &end);
  if (*end || scale == 0 || !std::isfinite(scale)) fail(path, "bad PFM scale '" + t + "'");
  check_read_size(path, w, h, limits);
  check_data_size(path, f, w, h, channels, 4);
  const bool file_le = scale < 0;
  ImageFile out;
  out.format = SampleFormat::kF32;
  out.max_value = 0;
  out.f32 = rt_resample::Image<float>(int(w), int(h), channels);
  const std::size_t row = std::size_t(w) * channels;
  std::vector<unsigned char> raw(row * 4);
  for (long long y = h - 1; y >= 0; --y) {  // PFM stores the bottom row first
    if (std::fread(raw.data(), 1, raw.size(), f) != raw.size()) fail(path, "truncated pixel data");
    if (file_le != host_little_endian()) {
      for (std::size_t i = 0; i < row; ++i) std::swap(raw[4 * i], raw[4 * i + 3]), std::swap(raw[4 * i + 1], raw[4 * i + 2]);
    }
    std::memcpy(out.f32.samples().data() + std::size_t(y) * row, raw.data(), raw.size());
  }
  return out;
}

// Through rt_resample/atomic_output.h: a temporary file beside `path`, flushed and renamed over
// it once complete; removed on any failure (and, with install_interrupt_cleanup, on a signal).
template <typename Fn>
void write_atomically(const std::string& path, Fn&& write_body) {
  rt_resample::cli::AtomicFile file(path);  // "PATH: cannot create (REASON)"
  write_body(file.stream());
  file.commit();
}

// The samples of a view, interleaved and tightly packed: the view's own memory when it already is,
// else a copy in `store`.
template <typename T>
const T* packed(rt_resample::ImageView<const T> v, std::vector<T>* store) {
  if (v.channel_stride == 1 && v.pixel_stride == v.channels && v.row_stride == std::ptrdiff_t(v.width) * v.channels)
    return v.data;
  std::vector<T>& out = *store;
  out.resize(std::size_t(v.width) * v.height * v.channels);
  std::size_t i = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x)
      for (int c = 0; c < v.channels; ++c) out[i++] = v.at(x, y, c);
  return out.data();
}

void check_options(const WriteOptions& o) {
  if (o.png_level < -1 || o.png_level > 9)
    throw std::invalid_argument("PNG compression level " + std::to_string(o.png_level) + " is not 0..9");
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100)
    throw std::invalid_argument("JPEG quality " + std::to_string(o.jpeg_quality) + " is not 1..100");
}

template <typename T>
void write_pfm(const std::string& path, rt_resample::ImageView<const T> v) {
  if (v.channels != 1 && v.channels != 3) fail(path, "PFM holds 1 or 3 channels, not " + std::to_string(v.channels));
  write_atomically(path, [&](std::FILE* f) {
    std::fprintf(f, "%s\n%d %d\n%s\n", v.channels == 3 ? "PF" : "Pf", v.width, v.height,
                 host_little_endian() ? "-1.0" : "1.0");
    std::vector<float> row(std::size_t(v.width) * v.channels);
    for (int y = v.height - 1; y >= 0; --y) {
      std::size_t i = 0;
      for (int x = 0; x < v.width; ++x)
        for (int c = 0; c < v.channels; ++c) row[i++] = static_cast<float>(v.at(x, y, c));
      if (std::fwrite(row.data(), sizeof(float), row.size(), f) != row.size()) fail(path, "write failed");
    }
  });
}

template <typename T>
void write_integer(const std::string& path, rt_resample::ImageView<const T> v, const WriteOptions& o) {
  check_options(o);
  if (v.empty()) fail(path, "nothing to write: empty image");
  check_size(path, v.width, v.height, v.channels);
  const int depth = sizeof(T) * 8;
  std::vector<T> store;
  switch (file_format_for(path)) {
    case FileFormat::kPfm:
      write_pfm(path, v);
      return;
    case FileFormat::kPng: {
      if (v.channels < 1 || v.channels > 4) fail(path, "PNG holds 1 to 4 channels");
      const T* s = packed(v, &store);
      write_atomically(path, [&](std::FILE* f) { write_png(path, f, s, v.width, v.height, v.channels, depth, o.png_level); });
      return;
    }
    case FileFormat::kJpeg: {
      if (depth != 8) fail(path, "JPEG holds 8-bit samples only (write 8-bit samples, e.g. rt-warp --depth 8)");
      if (v.channels != 1 && v.channels != 3)
        fail(path, "JPEG holds 1 (gray) or 3 (RGB) channels, not " + std::to_string(v.channels));
      const T* s = packed(v, &store);
      write_atomically(path, [&](std::FILE* f) {
        write_jpeg(path, f, reinterpret_cast<const uint8_t*>(s), v.width, v.height, v.channels, o);
      });
      return;
    }
    case FileFormat::kPnm: {
      if (v.channels != 1 && v.channels != 3) fail(path, "PGM/PPM hold 1 or 3 channels");
      const std::string e = lower_extension(path);
      if ((e == "pgm" && v.channels != 1) || (e == "ppm" && v.channels != 3))
        fail(path, "." + e + " cannot hold " + std::to_string(v.channels) + " channels (use ." +
                       (v.channels == 1 ? "pgm" : "ppm") + ")");
      const T* s = packed(v, &store);
      const std::size_t n = std::size_t(v.width) * v.height * v.channels;
      write_atomically(path, [&](std::FILE* f) {
        std::fprintf(f, "P%c\n%d %d\n%d\n", v.channels == 1 ? '5' : '6', v.width, v.height, depth == 8 ? 255 : 65535);
        if (depth == 8) {
          if (std::fwrite(s, 1, n, f) != n) fail(path, "write failed");
          return;
        }
        std::vector<unsigned char> raw(std::size_t(v.width) * v.channels * 2);  // one big-endian row at a time
        for (int y = 0; y < v.height; ++y) {
          const T* row = s + std::size_t(y) * v.width * v.channels;
          for (std::size_t i = 0; i < raw.size() / 2; ++i)
            raw[2 * i] = static_cast<unsigned char>(row[i] >> 8), raw[2 * i + 1] = static_cast<unsigned char>(row[i] & 255);
          if (std::fwrite(raw.data(), 1, raw.size(), f) != raw.size()) fail(path, "write failed");
        }
      });
      return;
    }
  }
}

}  // namespace

void check_writable(const std::string& path) {
  (void)file_format_for(path);
  rt_resample::cli::check_output_folder(path);
}

FileFormat file_format_for(const std::string& path) {
  const std::string e = lower_extension(path);
  if (e == "png") return FileFormat::kPng;
  if (e == "pgm" || e == "ppm" || e == "pnm") return FileFormat::kPnm;
  if (e == "pfm") return FileFormat::kPfm;
  if (e == "jpg" || e == "jpeg") return FileFormat::kJpeg;
  fail(path, "unknown image format '." + e + "' (use .png, .jpg, .pgm, .ppm or .pfm)");
}

const char* jpeg_subsampling_name(JpegSubsampling s) {
  switch (s) {
    case JpegSubsampling::k420: return "420";
    case JpegSubsampling::k422: return "422";
    case JpegSubsampling::k444: return "444";
  }
  return "?";
}

int ImageFile::width() const {
  return format == SampleFormat::kU8 ? u8.width() : format == SampleFormat::kU16 ? u16.width() : f32.width();
}
int ImageFile::height() const {
  return format == SampleFormat::kU8 ? u8.height() : format == SampleFormat::kU16 ? u16.height() : f32.height();
}
int ImageFile::channels() const {
  return format == SampleFormat::kU8 ? u8.channels() : format == SampleFormat::kU16 ? u16.channels() : f32.channels();
}

void require_finite_samples(const ImageFile& image, const std::string& path) {
  if (image.format != SampleFormat::kF32) return;
  const auto& s = image.f32.samples();
  const std::size_t c = std::size_t(image.channels()), w = std::size_t(image.width());
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!std::isfinite(s[i]))
      fail(path, "contains non-finite samples (" + std::string(std::isnan(s[i]) ? "NaN" : "infinity") + " at pixel " +
                     std::to_string(i / c % w) + "," + std::to_string(i / c / w) + ")");
}

namespace {

// read_image's reader by content, from the start of an open stream.
ImageFile read_image_stream(const std::string& path, std::FILE* f, const ReadLimits& limits) {
  unsigned char magic[8] = {};
  const std::size_t got = std::fread(magic, 1, 8, f);
  if (got >= 8 && !png_sig_cmp(magic, 0, 8)) {
    std::rewind(f);
    return read_png(path, f, limits);
  }
  if (got >= 3 && magic[0] == 0xFF && magic[1] == 0xD8 && magic[2] == 0xFF) return read_jpeg(path, f, limits);
  if (got >= 2 && magic[0] == 'P') {
    std::fseek(f, 2, SEEK_SET);
    switch (magic[1]) {
      case '5': return read_pnm(path, f, 1, limits);
      case '6': return read_pnm(path, f, 3, limits);
      case 'f': return read_pfm(path, f, 1, limits);
      case 'F': return read_pfm(path, f, 3, limits);
      default: break;
    }
  }
  if (got == 0) fail(path, "file is empty");
  fail(path, "not a PNG, JPEG, binary PGM/PPM (P5/P6) or PFM file");
}

}  // namespace

ImageFile read_image(const std::string& path, const ReadLimits& limits) {
  File f(path, "rb");
  if (!f.f) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  return read_image_stream(path, f.f, limits);
}

ImageFile read_image_memory(const void* data, std::size_t size, const std::string& name, const ReadLimits& limits) {
  if (size == 0) fail(name, "file is empty");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(::fmemopen(const_cast<void*>(data), size, "rb"), std::fclose);
  if (!f) fail(name, std::string("cannot open (") + std::strerror(errno) + ")");
  return read_image_stream(name, f.get(), limits);
}

bool read_image_size(const std::string& path, int* width, int* height, const ReadLimits& limits) {
  File f(path, "rb");
  if (!f.f) return false;
  unsigned char head[24] = {};
  const std::size_t got = std::fread(head, 1, sizeof head, f.f);
  if (got == sizeof head && !png_sig_cmp(head, 0, 8) && std::memcmp(head + 12, "IHDR", 4) == 0) {
    auto be32 = [&](int o) { return (uint32_t(head[o]) << 24) | (uint32_t(head[o + 1]) << 16) | (uint32_t(head[o + 2]) << 8) | head[o + 3]; };
    const uint32_t w = be32(16), h = be32(20);
    if (w == 0 || h == 0 || w > (1u << 24) || h > (1u << 24) || (long long)w * h > limits.max_pixels) return false;
    *width = int(w), *height = int(h);
    return true;
  }
  if (got >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF) {
    // The header up to the frame marker: the first 1 MB holds it unless the metadata is huge.
    std::rewind(f.f);
    std::vector<unsigned char> bytes(std::size_t(1) << 20);
    bytes.resize(std::fread(bytes.data(), 1, bytes.size(), f.f));
    TjHandle tj(tjInitDecompress());
    int w = 0, h = 0, sub = 0, cs = 0;
    if (!tj.h || tjDecompressHeader3(tj.h, bytes.data(), static_cast<unsigned long>(bytes.size()), &w, &h, &sub, &cs) != 0)
      return false;
    if (w <= 0 || h <= 0 || (long long)w * h > limits.max_pixels) return false;
    *width = w, *height = h;
    return true;
  }
  return false;
}

void write_image(const std::string& path, rt_resample::ImageView<const uint8_t> image, const WriteOptions& options) {
  write_integer(path, image, options);
}
void write_image(const std::string& path, rt_resample::ImageView<const uint16_t> image, const WriteOptions& options) {
  write_integer(path, image, options);
}
void write_image(const std::string& path, rt_resample::ImageView<const float> image, const WriteOptions& options) {
  check_options(options);
  if (image.empty()) fail(path, "nothing to write: empty image");
  check_size(path, image.width, image.height, image.channels);
  if (file_format_for(path) != FileFormat::kPfm)
    fail(path, "float samples can only be written as .pfm (convert to u8/u16 for PNG/PNM/JPEG)");
  write_pfm(path, image);
}

}  // namespace platform
