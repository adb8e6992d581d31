// Still-image files: PNG (8/16-bit gray, gray+alpha, RGB, RGBA; palette and low bit depths are
// expanded to 8-bit), PGM/PPM (binary P5/P6, 8/16-bit), PFM (float32 Pf/PF, unclipped) and JPEG
// (8-bit gray or RGB, through libturbojpeg; CMYK is refused; EXIF orientation is not applied).
// Samples keep their stored values (no gamma, no rescaling); images are interleaved.
//
// Errors (unreadable, truncated, unsupported, bad sizes) throw std::runtime_error naming the path
// and the reason. Writing goes through rt_resample/atomic_output.h: a temporary file renamed over
// the target at the end, so a failed write never leaves a partial file or destroys an existing
// one (the callers check with cli::check_outputs before any work whether they may replace it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "rt_resample/image.h"

namespace platform {

enum class SampleFormat { kU8, kU16, kF32 };
enum class FileFormat { kPng, kPnm, kPfm, kJpeg };

// The format of a path by its extension (.png, .pgm/.ppm/.pnm, .pfm, .jpg/.jpeg); throws for
// anything else.
FileFormat file_format_for(const std::string& path);

// An image read from a file: exactly the member of `format` holds the samples.
struct ImageFile {
  SampleFormat format = SampleFormat::kU8;
  rt_resample::Image<uint8_t> u8;
  rt_resample::Image<uint16_t> u16;
  rt_resample::Image<float> f32;
  int max_value = 255;  // PNM maxval / 255 / 65535; 0 for float

  int width() const;
  int height() const;
  int channels() const;
};

// The largest image a reader accepts by default, in pixels (width * height): 200 million, above
// the largest camera sensors (100-150 MP medium format; 12-50 MP is common) and below the
// 16384x16384 = 268M-pixel decompression bomb. What an image at the limit costs to hold decoded:
// 600 MB as 8-bit RGB, 1.2 GB as 16-bit RGB, 2.4 GB as float RGB (PFM); rt-warp also holds the
// output and the warp's maps. Tools raise or lower it with --max-pixels.
constexpr long long kDefaultMaxPixels = 200000000;

// Resource limits of read_image, all checked before the pixels are allocated.
struct ReadLimits {
  long long max_pixels = kDefaultMaxPixels;  // width * height
};

// Reads by content (PNG, JPEG, PNM or PFM signature), whatever the extension. Sizes declared by
// the header are checked against `limits` and against what the file can hold (its size for PNM,
// PFM and JPEG; zlib's 1032:1 ratio for PNG) before any allocation, so a header-only or
// truncated file is refused at once. PGM/PPM samples above the header's maxval are refused.
ImageFile read_image(const std::string& path, const ReadLimits& limits = {});
// read_image over `size` bytes in memory (the same readers, through a memory stream); `name`
// stands for the path in messages. For the fuzz targets (tests/fuzz/) and callers holding a file.
ImageFile read_image_memory(const void* data, std::size_t size, const std::string& name,
                            const ReadLimits& limits = {});

// Throws std::runtime_error("PATH: ... non-finite ...") when a float image (PFM) holds a NaN or an
// infinity, naming the first such sample; integer images always pass. The tools refuse these
// samples rather than guess what they should become.
void require_finite_samples(const ImageFile& image, const std::string& path);

// The width and height from a PNG or JPEG file's header, without decoding it (lets a caller
// prepare work for the size while the image decodes); false when the file is not one of those or
// its header is unreadable or the size is over `limits` (read_image then gives the reason).
bool read_image_size(const std::string& path, int* width, int* height, const ReadLimits& limits = {});

enum class JpegSubsampling { k420, k422, k444 };
const char* jpeg_subsampling_name(JpegSubsampling s);  // "420", "422", "444"

struct WriteOptions {
  // PNG: -1 (default) is OpenCV imwrite's fast setting: zlib level 1, the Sub filter on every row,
  // the Z_RLE strategy. 0..9: that zlib level with zlib's default strategy and libpng's adaptive
  // filter choice (what OpenCV does when IMWRITE_PNG_COMPRESSION is given).
  int png_level = -1;
  // JPEG (8-bit, 1 or 3 channels): quality 1..100 (default 95, as OpenCV) and chroma subsampling
  // of colour images (default 4:2:0, as OpenCV and libjpeg); gray images have no chroma.
  int jpeg_quality = 95;
  JpegSubsampling jpeg_subsampling = JpegSubsampling::k420;
};

// Writes by the path's extension. PNG and PNM take u8 or u16 samples (1 or 3 channels for PNM;
// 1..4 for PNG); JPEG takes u8 samples, 1 or 3 channels; PFM takes 1 or 3 channels of any type,
// stored as float32. Interleaved, tightly packed views are written without a copy. Throws
// std::invalid_argument for options out of range.
void write_image(const std::string& path, rt_resample::ImageView<const uint8_t> image,
                 const WriteOptions& options = {});
void write_image(const std::string& path, rt_resample::ImageView<const uint16_t> image,
                 const WriteOptions& options = {});
void write_image(const std::string& path, rt_resample::ImageView<const float> image,
                 const WriteOptions& options = {});

// Checks before any work that `path` can be written: a known extension and a folder where the
// temporary file can be created (cli::check_output_folder). Throws std::runtime_error naming the
// path and the reason (no such folder, permission denied, read-only file system).
void check_writable(const std::string& path);

// Largest width * height * channels write_image accepts (1 GiB of float samples).
constexpr long long kMaxImageSamples = 1LL << 28;

}  // namespace platform
