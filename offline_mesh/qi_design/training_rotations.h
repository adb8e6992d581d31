// qi-design's measured objective for stage 3 of the "-stable" kernels (optimize_stable_measured.h):
// the mean PSNR of 30 compounded 12-degree rotations (the quality bench's rot30x12,
// quality::compounded_rotations, the same code) over central crops of training images.
//
// The default training images are six of python3-skimage's sample images that the quality bench
// does not use (coffee, motorcycle_left, coins, moon, brick, ihc: photographs, a texture and a
// micrograph, colour and grey), so the bench's astronaut, camera and chelsea stay held out: the
// PSNRs docs/kernels/kernels.md reports for the stable kernels are not the numbers they were fitted
// to. 192 x 192 crops keep one evaluation of a cubic near half a second on two threads.
#pragma once

#include <string>
#include <vector>

#include "qi_design/quasi_interpolator.h"
#include "rt_resample/image.h"

namespace qi_design_tool {

// The default list, as paths.
std::vector<std::string> default_training_images();

class TrainingRotations {
 public:
  // Loads every image (throws std::runtime_error naming the file, and python3-skimage for the
  // default ones, when one cannot be read) and keeps its central crop x crop.
  TrainingRotations(const std::vector<std::string>& paths, int crop, int threads);
  // Mean over the images of the PSNR (dB, central disc) after 30 compounded 12-degree rotations
  // of k on rt_resample's double reference path. Independent of the thread count.
  double mean_psnr(const qi_design::QuasiInterpolator& k) const;
  std::size_t size() const { return images_.size(); }

 private:
  std::vector<rt_resample::Image<double>> images_;
  int threads_;
};

}  // namespace qi_design_tool
