// The thesis's resampling-quality experiments (§3.5) on the double reference path, shared by the
// rt-quality bench and the tests that check the published numbers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rt_resample/image.h"
#include "rt_resample/kernel_def.h"

namespace quality {

// Where Debian's python3-skimage keeps its sample images (the bench's astronaut, camera, chelsea;
// qi-design's training images are others of the same folder).
inline constexpr const char* kSkimageData = "/usr/lib/python3/dist-packages/skimage/data/";

// The central crop_w x crop_h of an image file (the whole image when a crop size is 0 or larger),
// samples as doubles on the file's scale (0..255 for 8-bit files). Throws on unreadable files.
rt_resample::Image<double> load_image(const std::string& path, int crop_w, int crop_h);

struct Score {
  double psnr = 0;  // dB over the central disc (radius 0.4 min(W, H)), peak 255, unclipped
  double ssim = 0;  // mean SSIM over the same disc
};

// 30 compounded rotations by 12 degrees about the centre (a full turn), compared with the input.
Score compounded_rotations(const rt_resample::Image<double>& image, const rt_resample::KernelDef& k,
                           int steps = 30, double degrees = 12.0);

// The compounding curve's point n: n compounded rotations by 360/n degrees about the centre (a full
// turn), compared with the input. full_turn_rotations(image, k, 30) is rot30x12 exactly (360.0 / 30
// is 12.0 in double, the same code path).
Score full_turn_rotations(const rt_resample::Image<double>& image, const rt_resample::KernelDef& k, int n);

// `steps` compounded random translations (components uniform in [-1, 1]) whose sum is zero (the last
// one brings the image back), compared with the input.
Score compounded_translations(const rt_resample::Image<double>& image, const rt_resample::KernelDef& k,
                              int steps = 40, uint32_t seed = 1);

// Figure 3.12: `groups` groups of 3 random translations that return to the start; the score after
// every group (size `groups`).
std::vector<Score> roundtrip_translations(const rt_resample::Image<double>& image,
                                          const rt_resample::KernelDef& k, int groups = 30,
                                          uint32_t seed = 2);

// Figure 3.13: `steps` compounded translations by exactly (0.5, 0.5), compared with the input moved
// by the integer (steps/2, steps/2) (steps even).
Score half_pixel_translations(const rt_resample::Image<double>& image, const rt_resample::KernelDef& k,
                              int steps = 4);

}  // namespace quality
