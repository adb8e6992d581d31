#include "training_rotations.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <thread>

#include "qi_design/spectral_factorization.h"
#include "quality_experiments.h"
#include "rt_resample/kernel_def.h"

namespace qi_design_tool {

namespace {

// A KernelDef view of a QuasiInterpolator for the reference path, owning its arrays. Only the
// fields the reference path reads are meaningful (no fixed-point table: it is not used there).
struct OwnedKernelDef {
  std::vector<double> pieces, ifir, fir, causal;
  rt_resample::KernelDef def{};
  explicit OwnedKernelDef(const qi_design::QuasiInterpolator& k)
      : pieces(k.pieces.data(), k.pieces.data() + k.pieces.size()),
        ifir(k.ifir.data(), k.ifir.data() + k.ifir.size()),
        fir(k.fir.data(), k.fir.data() + k.fir.size()) {
    def.name = "stage-3 candidate";
    def.degree = k.degree;
    def.support = k.support;
    def.pieces = pieces.data();
    def.ifir_taps = static_cast<int>(ifir.size());
    def.ifir = ifir.empty() ? nullptr : ifir.data();
    def.fir_taps = static_cast<int>(fir.size());
    def.fir = fir.data();
    def.order = 1;
    def.d = k.d;
    def.admissible = true;
    def.shift_gain = 1;
    def.ifir_gain = 1;
    if (!ifir.empty()) {
      const qi_design::SpectralFactor f = qi_design::spectral_factorization(k.ifir);
      causal.assign(f.causal.data(), f.causal.data() + f.causal.size());
      def.ifir_causal = causal.data();
      def.ifir_gain = f.gain;
    }
  }
};

}  // namespace

std::vector<std::string> default_training_images() {
  std::vector<std::string> v;
  for (const char* n : {"coffee.png", "motorcycle_left.png", "coins.png", "moon.png", "brick.png", "ihc.png"})
    v.push_back(std::string(quality::kSkimageData) + n);
  return v;
}

TrainingRotations::TrainingRotations(const std::vector<std::string>& paths, int crop, int threads)
    : threads_(std::max(1, threads)) {
  if (paths.empty()) throw std::runtime_error("no training images");
  for (const std::string& p : paths) {
    try {
      images_.push_back(quality::load_image(p, crop, crop));
    } catch (const std::exception& e) {
      throw std::runtime_error("training image '" + p + "': " + e.what() +
                               (p.rfind(quality::kSkimageData, 0) == 0
                                    ? " (the default training images come with Debian's python3-skimage: "
                                      "scripts/install-deps.sh installs it; or pass --training-images)"
                                    : ""));
    }
  }
}

double TrainingRotations::mean_psnr(const qi_design::QuasiInterpolator& k) const {
  const OwnedKernelDef d(k);
  std::vector<double> psnr(images_.size());
  const int n = std::min<int>(threads_, static_cast<int>(images_.size()));
  std::vector<std::exception_ptr> failed(n);
  auto work = [&](int t) {
    try {
      for (std::size_t i = t; i < images_.size(); i += n) psnr[i] = quality::compounded_rotations(images_[i], d.def).psnr;
    } catch (...) {
      failed[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < n; ++t) pool.emplace_back(work, t);
  } catch (...) {  // no thread could be started: the rest runs here
    for (int t = static_cast<int>(pool.size()) + 1; t < n; ++t) work(t);
  }
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  double sum = 0;
  for (double v : psnr) sum += v;
  return sum / static_cast<double>(psnr.size());
}

}  // namespace qi_design_tool
