// Still-image files: PNG (8/16-bit gray, gray+alpha, RGB, RGBA; palette and low bit depths are
// expanded to 8-bit), PGM/PPM (binary P5/P6, 8/16-bit) and PFM (float32 Pf/PF, unclipped).
// Samples keep their stored values (no gamma, no rescaling); images are interleaved.
//
// Errors (unreadable, truncated, unsupported, bad sizes) throw std::runtime_error naming the path
// and the reason. Writing goes to a temporary file renamed over the target at the end, so a failed
// write never leaves a partial file or destroys an existing one.
#pragma once

#include <cstdint>
#include <string>

#include "rt_resample/image.h"

namespace platform {

enum class SampleFormat { kU8, kU16, kF32 };
enum class FileFormat { kPng, kPnm, kPfm };

// The format of a path by its extension (.png, .pgm/.ppm/.pnm, .pfm); throws for anything else.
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

ImageFile read_image(const std::string& path);

// Writes by the path's extension. PNG and PNM take u8 or u16 samples (1 or 3 channels for PNM;
// 1..4 for PNG); PFM takes 1 or 3 channels of any type, stored as float32.
void write_image(const std::string& path, rt_resample::ImageView<const uint8_t> image);
void write_image(const std::string& path, rt_resample::ImageView<const uint16_t> image);
void write_image(const std::string& path, rt_resample::ImageView<const float> image);

// Largest accepted width * height * channels (1 GiB of float samples).
constexpr long long kMaxImageSamples = 1LL << 28;

}  // namespace platform
