// rt-quality: the thesis's resampling-quality experiments (§3.5) for every kernel of the generated
// header, on natural images (default: Debian python3-skimage's astronaut and camera). Writes a
// Markdown table, a CSV and an SVG plot of the Figure 3.12 protocol. The double reference path is
// used throughout, unclipped and unquantized between steps.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "platform/image_file.h"
#include "quality_experiments.h"
#include "rt_resample/atomic_output.h"
#include "rt_resample/cli.h"
#include "rt_resample/image_convert.h"
#include "rt_resample/kernels.h"
#include "rt_resample/quality.h"

namespace {

using namespace rt_resample;

const char kAbout[] =
    "Experiments per kernel and image (PSNR over the central disc of radius 0.4 min(W,H), MSE pooled\n"
    "over channels, peak 255, unclipped float result; SSIM over the same disc):\n"
    "  rot30x12   30 compounded 12-degree rotations about the centre\n"
    "  trans40    40 compounded random translations (components in [-1,1], summing to zero)\n"
    "  fig3.12    90 random translations in groups of 3 returning to the start (final value; the\n"
    "             curve after every group is in the plot and CSV)\n"
    "  half4      4 compounded translations by exactly (0.5, 0.5) (Fig. 3.13 stress case)\n"
    "Writes DIR/quality.md, DIR/quality.csv, DIR/fig3_12_<image>.svg.\n"
    "Every warp extends the image half-symmetrically (the thesis's border; --border is rt-warp's).";

const char kDefaultImages[] =
    "/usr/lib/python3/dist-packages/skimage/data/astronaut.png,"
    "/usr/lib/python3/dist-packages/skimage/data/camera.png";

std::string base_name(const std::string& p) {
  std::string b = p.substr(p.rfind('/') == std::string::npos ? 0 : p.rfind('/') + 1);
  return b.substr(0, b.rfind('.'));
}

Image<double> load(const std::string& path) {
  const platform::ImageFile f = platform::read_image(path);
  if (f.format == platform::SampleFormat::kU8) return convert_image<double>(f.u8.view());
  if (f.format == platform::SampleFormat::kU16) return convert_image<double>(f.u16.view());
  return convert_image<double>(f.f32.view());
}

struct Row {
  std::string kernel, image;
  quality::Score rot, trans, fig, half;
  std::vector<quality::Score> curve;
};

// The Fig. 3.12 curves of `image` as SVG ("" when no row has a curve: --fast).
std::string svg_text(const std::vector<Row>& rows, const std::string& image) {
  const double W = 760, H = 460, L = 60, R = 220, T = 30, B = 50;
  double lo = 1e9, hi = -1e9;
  int n = 0;
  for (const Row& r : rows) {
    if (r.image != image) continue;
    for (const auto& s : r.curve) {
      if (std::isfinite(s.psnr)) lo = std::fmin(lo, s.psnr), hi = std::fmax(hi, s.psnr);
    }
    n = std::max<int>(n, int(r.curve.size()));
  }
  if (n == 0) return "";
  lo = std::floor(lo / 2) * 2;
  hi = std::ceil(hi / 2) * 2;
  if (hi <= lo) hi = lo + 2;
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' font-size='11'>\n";
  o << "<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='" << L << "' y='18' font-size='13'>Fig. 3.12 protocol on " << image
    << ": PSNR (dB, central disc) after every 3 translations</text>\n";
  auto X = [&](double i) { return L + (W - L - R) * i / n; };
  auto Y = [&](double p) { return T + (H - T - B) * (1 - (p - lo) / (hi - lo)); };
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B << "' fill='none' stroke='black'/>\n";
  for (double p = lo; p <= hi + 1e-9; p += 2)
    o << "<text x='" << L - 8 << "' y='" << Y(p) + 4 << "' text-anchor='end'>" << p << "</text><line x1='" << L << "' x2='"
      << W - R << "' y1='" << Y(p) << "' y2='" << Y(p) << "' stroke='#ddd'/>\n";
  for (int i = 0; i <= n; i += 5)
    o << "<text x='" << X(i) << "' y='" << H - B + 16 << "' text-anchor='middle'>" << 3 * i << "</text>\n";
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>translations</text>\n";
  static const char* colors[] = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00", "#a65628",
                                 "#f781bf", "#999999", "#000000", "#66c2a5", "#fc8d62", "#8da0cb",
                                 "#e78ac3", "#a6d854", "#b3b300", "#1b9e77"};
  int ci = 0;
  for (const Row& r : rows) {
    if (r.image != image || r.curve.empty()) continue;
    const char* col = colors[ci % 16];
    o << "<polyline fill='none' stroke='" << col << "' stroke-width='1.5' points='";
    for (std::size_t i = 0; i < r.curve.size(); ++i)
      if (std::isfinite(r.curve[i].psnr)) o << X(i + 1) << "," << Y(std::fmax(lo, r.curve[i].psnr)) << " ";
    o << "'/>\n<text x='" << W - R + 8 << "' y='" << T + 12 + 14 * ci << "' fill='" << col << "'>" << r.kernel << "</text>\n";
    ++ci;
  }
  o << "</svg>\n";
  return o.str();
}

int run(int argc, char** argv) {
  namespace cli = rt_resample::cli;
  std::string images = kDefaultImages, kernels = "all", out_dir = "quality-results";
  bool fast = false, compare = false, overwrite = false;
  std::vector<std::string> compared;
  cli::Parser p("rt-quality",
                "rt-quality [--images A.png,B.png] [--kernels all|k1,k2] [--out DIR] [--fast]\n"
                "rt-quality --compare REFERENCE IMAGE   (prints PSNR and SSIM of IMAGE over the disc)",
                kAbout);
  p.text("--images", "A.png,B.png", "input images (default: python3-skimage's astronaut and camera)",
         [&](const std::string& v) { images = v; })
      .text("--kernels,--kernel", "all|k1,k2", "kernels by name (rt-warp --list-kernels)", &kernels)
      .text("--out", "DIR", "output folder (created)", &out_dir)
      .flag("--fast", "run only rot30x12 and half4", &fast)
      .flag("--overwrite", cli::kOverwriteHelp, &overwrite)
      .flag("--compare", "instead of the experiments: PSNR and SSIM of IMAGE against REFERENCE", &compare)
      .positional("REFERENCE IMAGE", "the two images of --compare",
                  [&](const std::string& v) { compared.push_back(v); }, true);
  if (auto rc = p.parse(argc, argv)) return *rc;
  if (!compare && !compared.empty()) return p.usage_error("unexpected argument '" + compared.front() + "'");
  if (compare) {
    if (compared.size() != 2) return p.usage_error("--compare needs REFERENCE and IMAGE");
    const std::string &ref = compared[0], &img = compared[1];
    const Image<double> r = load(ref), t = load(img);
    if (r.width() != t.width() || r.height() != t.height() || r.channels() != t.channels())
      throw std::runtime_error("--compare: " + ref + " and " + img + " differ in size or channels");
    std::printf("psnr_db %.6f\nssim %.6f\n", psnr_disc(r.view(), t.view()), ssim_disc(r.view(), t.view()));
    return 0;
  }
  std::vector<const KernelDef*> ks;
  if (kernels == "all") {
    for (const KernelDef& k : all_kernels()) ks.push_back(&k);
  } else {
    for (const auto& n : cli::split_list(kernels)) {
      const KernelDef* k = find_kernel(n);
      if (!k) return p.usage_error("--kernels: unknown kernel '" + n + "' (have: all, " + kernel_names() + ")");
      ks.push_back(k);
    }
  }
  if (ks.empty()) throw std::invalid_argument("no kernels in this build");
  // Before any work: the outputs are no input and, without --overwrite, do not exist; the folder
  // (created with std::filesystem, not a shell) takes files.
  const std::vector<std::string> image_paths = cli::split_list(images);
  std::vector<std::string> outputs{out_dir + "/quality.csv", out_dir + "/quality.md"};
  if (!fast)
    for (const auto& path : image_paths) outputs.push_back(out_dir + "/fig3_12_" + base_name(path) + ".svg");
  try {
    cli::check_outputs(outputs, image_paths, overwrite);
  } catch (const cli::UsageError& e) {
    return p.usage_error(e.what());
  }
  std::vector<std::pair<std::string, Image<double>>> imgs;  // a bad image fails before the folder is made
  for (const auto& path : image_paths) imgs.emplace_back(base_name(path), load(path));
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("cannot create " + out_dir + ": " + ec.message());
  cli::check_output_folder(outputs.front());
  cli::install_interrupt_cleanup();

  std::vector<Row> rows;
  const auto t_all = std::chrono::steady_clock::now();
  for (const KernelDef* k : ks) {
    for (const auto& [name, img] : imgs) {
      const auto t0 = std::chrono::steady_clock::now();
      Row r{k->name, name, {}, {}, {}, {}, {}};
      r.rot = quality::compounded_rotations(img, *k);
      r.half = quality::half_pixel_translations(img, *k);
      if (!fast) {
        r.trans = quality::compounded_translations(img, *k);
        r.curve = quality::roundtrip_translations(img, *k);
        r.fig = r.curve.back();
      }
      rows.push_back(r);
      std::fprintf(stderr, "rt-quality: %-26s %-10s rot30x12 %6.2f dB  half4 %6.2f dB%s (%.1f s)\n", k->name,
                   name.c_str(), r.rot.psnr, r.half.psnr,
                   fast ? "" : ("  trans40 " + std::to_string(r.trans.psnr).substr(0, 5) + " dB  fig3.12 " +
                                std::to_string(r.fig.psnr).substr(0, 5) + " dB").c_str(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }

  std::ostringstream csv, md;
  csv << "kernel,image,experiment,step,psnr_db,ssim\n";
  md << "# Resampling quality (double reference path)\n\n"
        "PSNR in dB over the central disc of radius 0.4 min(W,H) (MSE pooled over channels, peak 255, "
        "unclipped float result), SSIM over the same disc.\n\n"
        "| kernel | image | rot 30x12 PSNR | SSIM | trans 40 PSNR | SSIM | Fig 3.12 (90) PSNR | SSIM | half-pixel x4 PSNR | SSIM |\n"
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  char buf[512];
  for (const Row& r : rows) {
    auto cell = [&](const quality::Score& s, bool have) {
      if (!have) return std::string("| - | - ");
      std::snprintf(buf, sizeof buf, "| %.2f | %.4f ", s.psnr, s.ssim);
      return std::string(buf);
    };
    md << "| " << r.kernel << " | " << r.image << " " << cell(r.rot, true) << cell(r.trans, !fast)
       << cell(r.fig, !fast) << cell(r.half, true) << "|\n";
    auto line = [&](const char* e, int step, const quality::Score& s) {
      std::snprintf(buf, sizeof buf, "%s,%s,%s,%d,%.6f,%.6f\n", r.kernel.c_str(), r.image.c_str(), e, step, s.psnr, s.ssim);
      csv << buf;
    };
    line("rot30x12", 30, r.rot);
    line("half4", 4, r.half);
    if (!fast) {
      line("trans40", 40, r.trans);
      for (std::size_t i = 0; i < r.curve.size(); ++i) line("fig3.12", int(3 * (i + 1)), r.curve[i]);
    }
  }
  // All files or none (rt_resample/atomic_output.h).
  std::vector<std::pair<std::string, std::string>> files{{outputs[0], csv.str()}, {outputs[1], md.str()}};
  for (const auto& [name, img] : imgs) {
    std::string svg = svg_text(rows, name);
    if (!svg.empty()) files.emplace_back(out_dir + "/fig3_12_" + name + ".svg", std::move(svg));
  }
  cli::write_files_atomically(files);
  std::fprintf(stderr, "rt-quality: wrote %s/quality.md, quality.csv%s (%.1f s)\n", out_dir.c_str(),
               fast ? "" : ", fig3_12_*.svg",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rt-quality: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt-quality: error: %s\n", e.what());
    return 1;
  }
}
