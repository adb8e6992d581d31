// Image-quality measures used by the quality bench and the tests (double, unclipped inputs).
#pragma once

#include "rt_resample/image.h"

namespace rt_resample {

// Pixels counted: those whose centre lies in the disc of radius `radius_fraction * min(W, H)` about
// ((W-1)/2, (H-1)/2) (the thesis's experiments exclude the borders this way).
struct DiscRegion {
  double radius_fraction = 0.4;
};

// Mean squared error over the disc, pooled over all channels. a and b must have the same shape.
double mse_disc(ImageView<const double> a, ImageView<const double> b, DiscRegion region = {});

// 10 log10(peak^2 / MSE) with the MSE above; +infinity when the images agree in the disc.
double psnr_disc(ImageView<const double> a, ImageView<const double> b, double peak = 255.0,
                 DiscRegion region = {});

// Mean SSIM (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 = 0.01, K2 = 0.03, dynamic
// range `peak`) over the window centres in the disc, averaged over channels.
double ssim_disc(ImageView<const double> a, ImageView<const double> b, double peak = 255.0,
                 DiscRegion region = {});

}  // namespace rt_resample
