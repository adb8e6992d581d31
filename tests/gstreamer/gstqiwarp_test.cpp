// The GStreamer element qiwarp, loaded from the build tree's plugin folder and run in-process.
//
// The expectation is always the engine called directly: the same settings through
// platform::resolve / build_warp_map and rt_resample::engine::Resampler on the same bytes. Same
// engine, same map: the element's frames must be bit-identical. Frames are compared in the
// engine's tightly packed layout, copied out of GStreamer's (padded) rows by this file's own code,
// so a stride or plane mistake in the element shows up as a difference.
//
// GST_PLUGIN_PATH points at the built plugin and GST_REGISTRY at a file in the build tree, so the
// user's registry is neither read nor written.
#include <doctest/doctest.h>

#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "platform/warp_settings.h"
#include "rt_resample/engine/pixel_format.h"
#include "rt_resample/engine/resampler.h"

using rt_resample::engine::PixelFormat;

namespace {

const std::string kCalib = std::string(QIWARP_GST_TEST_DATA) + "/cam-322x242.yml";  // 322x242
constexpr int kW = 322, kH = 242;
constexpr GstClockTime kPull = 30 * GST_SECOND;  // only bounds a hang; nothing waits for it

void init_gst() {
  static const bool done = [] {
    g_setenv("GST_PLUGIN_PATH", QIWARP_GST_PLUGIN_DIR, TRUE);
    g_setenv("GST_REGISTRY", QIWARP_GST_TEST_REGISTRY, TRUE);
    gst_init(nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// The formats the element takes and the engine layout each is (4-byte RGB orders: 4 channels
// warped alike).
struct TestFormat {
  const char* gst;
  PixelFormat engine;
};
const TestFormat kFormats[] = {
    {"GRAY8", PixelFormat::kGray8}, {"GRAY16_LE", PixelFormat::kGray16}, {"RGB", PixelFormat::kRgb24},
    {"BGR", PixelFormat::kBgr24},   {"RGBA", PixelFormat::kRgba32},      {"BGRA", PixelFormat::kRgba32},
    {"ARGB", PixelFormat::kRgba32}, {"ABGR", PixelFormat::kRgba32},      {"RGBx", PixelFormat::kRgba32},
    {"BGRx", PixelFormat::kRgba32}, {"xRGB", PixelFormat::kRgba32},      {"xBGR", PixelFormat::kRgba32},
    {"YUY2", PixelFormat::kYuyv},   {"NV12", PixelFormat::kNv12},        {"NV21", PixelFormat::kNv12},
    {"I420", PixelFormat::kI420},   {"YV12", PixelFormat::kI420},
};
static_assert(G_BYTE_ORDER == G_LITTLE_ENDIAN, "GRAY16_LE is the engine's native kGray16 on this host only");

PixelFormat engine_format(const std::string& gst) {
  for (const auto& f : kFormats)
    if (gst == f.gst) return f.engine;
  FAIL("no engine format for " << gst);
  return PixelFormat::kGray8;
}

// A frame in the engine's tightly packed layout.
struct Frame {
  PixelFormat format = PixelFormat::kGray8;
  int width = 0, height = 0;
  std::vector<uint8_t> bytes;
  Frame() = default;
  Frame(PixelFormat f, int w, int h) : format(f), width(w), height(h), bytes(rt_resample::engine::packed_frame_bytes(f, w, h)) {}
  rt_resample::engine::ConstFrameView view() const {
    return rt_resample::engine::packed_frame(format, width, height, bytes.data());
  }
  rt_resample::engine::FrameView view() { return rt_resample::engine::packed_frame(format, width, height, bytes.data()); }
};

int planes(PixelFormat f) { return rt_resample::engine::plane_count(f); }
// The chroma planes of the 4:2:0 formats (NV12, I420) have half the rows.
int plane_rows(int plane, int height) { return plane == 0 ? height : height / 2; }

// Copies between GStreamer's frame (its strides and plane offsets) and the packed layout.
void copy_rows(GstVideoFrame* gf, Frame& f, bool to_gst) {
  const rt_resample::engine::FrameView packed = f.view();
  for (int p = 0; p < planes(f.format); ++p) {
    REQUIRE(int(GST_VIDEO_FRAME_N_PLANES(gf)) > p);
    auto* g = static_cast<uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(gf, p));
    const int gstride = GST_VIDEO_FRAME_PLANE_STRIDE(gf, p);
    const auto row = std::size_t(packed.stride[p]);  // packed: stride == bytes of one row
    REQUIRE(std::size_t(gstride) >= row);
    for (int y = 0; y < plane_rows(p, f.height); ++y) {
      uint8_t* a = g + std::ptrdiff_t(y) * gstride;
      uint8_t* b = packed.plane[p] + std::ptrdiff_t(y) * packed.stride[p];
      if (to_gst) std::memcpy(a, b, row);
      else std::memcpy(b, a, row);
    }
  }
}

Frame from_sample(GstSample* sample) {
  GstVideoInfo info;
  REQUIRE(gst_video_info_from_caps(&info, gst_sample_get_caps(sample)));
  Frame f(engine_format(GST_VIDEO_INFO_NAME(&info)), GST_VIDEO_INFO_WIDTH(&info), GST_VIDEO_INFO_HEIGHT(&info));
  GstVideoFrame gf;
  REQUIRE(gst_video_frame_map(&gf, &info, gst_sample_get_buffer(sample), GST_MAP_READ));
  copy_rows(&gf, f, false);
  gst_video_frame_unmap(&gf);
  return f;
}

GstBuffer* to_buffer(Frame f, const char* gst_format, int index) {
  GstVideoInfo info;
  REQUIRE(gst_video_info_set_format(&info, gst_video_format_from_string(gst_format), f.width, f.height));
  GstBuffer* buf = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
  GstVideoFrame gf;
  REQUIRE(gst_video_frame_map(&gf, &info, buf, GST_MAP_WRITE));
  copy_rows(&gf, f, true);
  gst_video_frame_unmap(&gf);
  GST_BUFFER_PTS(buf) = GstClockTime(index) * GST_SECOND / 30;
  GST_BUFFER_DURATION(buf) = GST_SECOND / 30;
  return buf;
}

// Structure at every scale: gradients, a disc edge and hashed noise.
Frame test_frame(PixelFormat format, int w, int h, uint32_t seed) {
  Frame f(format, w, h);
  uint32_t s = seed * 2654435761u + 1;
  for (std::size_t i = 0; i < f.bytes.size(); ++i) {
    s ^= s << 13, s ^= s >> 17, s ^= s << 5;
    const std::size_t x = i % 997, y = i / 997;
    const bool disc = (x - 400.0) * (x - 400.0) + (y % 300 - 150.0) * (y % 300 - 150.0) < 90.0 * 90.0;
    f.bytes[i] = uint8_t((disc ? 200 : 0) + ((x + 3 * y) & 63) + (s & 15));
  }
  return f;
}

using Props = std::vector<std::pair<std::string, std::string>>;

std::string props_text(const Props& props) {
  std::string s;
  for (const auto& [k, v] : props) s += " " + k + "=" + v;
  return s;
}

// The expectation: the engine called directly with the settings the element was given.
Frame engine_warp(const Frame& in, const Props& props) {
  platform::WarpSettings s;
  for (const auto& [k, v] : props) platform::set_warp_setting(s, k, v);
  const platform::ResolvedWarp r = platform::resolve(s);
  std::string description;
  const rt_resample::CoordMap map = platform::build_warp_map(r, {in.width, in.height}, &description);
  rt_resample::engine::ResamplerOptions opt;
  opt.border = r.border;
  opt.arithmetic = r.arithmetic;
  opt.threads = r.threads;
  rt_resample::engine::Resampler resampler(*r.kernel, in.format, in.width, in.height, map, opt);
  Frame out(in.format, map.width, map.height);
  resampler.process(in.view(), out.view());
  return out;
}

std::size_t differing_bytes(const Frame& a, const Frame& b) {
  if (a.bytes.size() != b.bytes.size()) return std::max(a.bytes.size(), b.bytes.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.bytes.size(); ++i) n += a.bytes[i] != b.bytes[i];
  return n;
}

void check_same(const Frame& got, const Frame& want) {
  REQUIRE(got.width == want.width);
  REQUIRE(got.height == want.height);
  CHECK(differing_bytes(got, want) == 0);
}

// What the bus said: errors and warnings as "SOURCE: message".
struct BusLog {
  std::vector<std::string> errors, warnings;
  bool eos = false;
  std::string text() const {
    std::string s;
    for (const auto& e : errors) s += "ERROR " + e + "\n";
    for (const auto& w : warnings) s += "WARNING " + w + "\n";
    return s;
  }
  bool has(const std::vector<std::string>& list, const std::string& source, const std::string& needle) const {
    for (const auto& e : list)
      if (e.rfind(source + ": ", 0) == 0 && e.find(needle) != std::string::npos) return true;
    return false;
  }
};

class Pipeline {
 public:
  explicit Pipeline(const std::string& description) {
    init_gst();
    GError* err = nullptr;
    pipeline_ = gst_parse_launch(description.c_str(), &err);
    if (err) {
      const std::string message = err->message;
      g_error_free(err);
      FAIL("gst_parse_launch(" << description << "): " << message);
    }
    REQUIRE(pipeline_);
  }
  ~Pipeline() {
    gst_element_set_state(pipeline_, GST_STATE_NULL);
    gst_object_unref(pipeline_);
  }
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  GstStateChangeReturn play() { return gst_element_set_state(pipeline_, GST_STATE_PLAYING); }
  GstElement* get(const char* name) {
    GstElement* e = gst_bin_get_by_name(GST_BIN(pipeline_), name);
    REQUIRE(e);
    gst_object_unref(e);  // the pipeline keeps it alive
    return e;
  }
  // nullptr on EOS, error or a hang (the log says which).
  std::unique_ptr<GstSample, decltype(&gst_sample_unref)> pull(const char* sink) {
    return {gst_app_sink_try_pull_sample(GST_APP_SINK(get(sink)), kPull), &gst_sample_unref};
  }
  // Reads the bus until EOS or an error (or, with stop_at_error false, only what is pending).
  const BusLog& drain(bool wait = true) {
    GstBus* bus = gst_element_get_bus(pipeline_);
    for (;;) {
      GstMessage* m = gst_bus_timed_pop_filtered(
          bus, wait ? kPull : 0, GstMessageType(GST_MESSAGE_ERROR | GST_MESSAGE_WARNING | GST_MESSAGE_EOS));
      if (!m) break;
      const GstMessageType type = GST_MESSAGE_TYPE(m);
      if (type == GST_MESSAGE_EOS) {
        log_.eos = true;
        gst_message_unref(m);
        break;
      }
      GError* err = nullptr;
      gchar* debug = nullptr;
      if (type == GST_MESSAGE_ERROR) gst_message_parse_error(m, &err, &debug);
      else gst_message_parse_warning(m, &err, &debug);
      const std::string line = std::string(GST_OBJECT_NAME(GST_MESSAGE_SRC(m))) + ": " + err->message;
      (type == GST_MESSAGE_ERROR ? log_.errors : log_.warnings).push_back(line);
      g_error_free(err);
      g_free(debug);
      gst_message_unref(m);
      if (type == GST_MESSAGE_ERROR) break;
    }
    gst_object_unref(bus);
    return log_;
  }

 private:
  GstElement* pipeline_ = nullptr;
  BusLog log_;
};

std::string caps_text(const char* format, int w, int h) {
  return std::string("video/x-raw,format=") + format + ",width=" + std::to_string(w) + ",height=" + std::to_string(h) +
         ",framerate=30/1";
}

// videotestsrc's frames, teed before qiwarp: each output frame against the engine on the same input.
void check_videotestsrc(const std::string& format, const Props& props, int w = kW, int h = kH) {
  CAPTURE(format);
  const std::string settings = props_text(props);
  CAPTURE(settings);
  Pipeline p("videotestsrc num-buffers=2 pattern=snow ! " + caps_text(format.c_str(), w, h) +
             " ! tee name=t ! queue ! appsink name=raw sync=false t. ! queue ! qiwarp" + settings +
             " ! appsink name=out sync=false");
  REQUIRE(p.play() != GST_STATE_CHANGE_FAILURE);
  for (int i = 0; i < 2; ++i) {
    auto raw = p.pull("raw");
    auto out = p.pull("out");
    if (!raw || !out) FAIL("no frame " << i << ":\n" << p.drain(false).text());
    const Frame in = from_sample(raw.get());
    const Frame got = from_sample(out.get());
    const Frame want = engine_warp(in, props);
    check_same(got, want);
    // Not a passthrough: the warp moved something.
    if (got.bytes.size() == in.bytes.size()) CHECK(differing_bytes(got, in) > got.bytes.size() / 10);
  }
  const BusLog& log = p.drain();
  CHECK_MESSAGE(log.errors.empty(), log.text());
  CHECK(log.eos);
}

}  // namespace

TEST_CASE("qiwarp's properties are the warp settings table: names, types, bounds, defaults, help") {
  init_gst();
  GstElement* e = gst_element_factory_make("qiwarp", nullptr);
  REQUIRE_MESSAGE(e, "qiwarp not found in " QIWARP_GST_PLUGIN_DIR);
  GObjectClass* klass = G_OBJECT_GET_CLASS(e);
  for (const auto& row : platform::warp_setting_table()) {
    CAPTURE(row.name);
    GParamSpec* spec = g_object_class_find_property(klass, row.name);
    REQUIRE(spec);
    CHECK(std::string(g_param_spec_get_blurb(spec)) == row.help);
    CHECK((spec->flags & GST_PARAM_MUTABLE_PLAYING) != 0);
    const std::string def = platform::warp_setting_default(row.name);
    GValue v = G_VALUE_INIT;
    g_value_init(&v, spec->value_type);
    g_object_get_property(G_OBJECT(e), row.name, &v);
    switch (row.type) {
      case platform::WarpSettingInfo::Type::kString:
        REQUIRE(G_IS_PARAM_SPEC_STRING(spec));
        CHECK(std::string(G_PARAM_SPEC_STRING(spec)->default_value) == def);
        CHECK(std::string(g_value_get_string(&v)) == def);
        break;
      case platform::WarpSettingInfo::Type::kDouble:
        REQUIRE(G_IS_PARAM_SPEC_DOUBLE(spec));
        CHECK(G_PARAM_SPEC_DOUBLE(spec)->minimum == row.min);
        CHECK(G_PARAM_SPEC_DOUBLE(spec)->maximum == row.max);
        CHECK(G_PARAM_SPEC_DOUBLE(spec)->default_value == std::stod(def));
        CHECK(g_value_get_double(&v) == std::stod(def));
        break;
      case platform::WarpSettingInfo::Type::kInt:
        REQUIRE(G_IS_PARAM_SPEC_INT(spec));
        CHECK(G_PARAM_SPEC_INT(spec)->minimum == int(row.min));
        CHECK(G_PARAM_SPEC_INT(spec)->maximum == int(row.max));
        CHECK(G_PARAM_SPEC_INT(spec)->default_value == std::stoi(def));
        CHECK(g_value_get_int(&v) == std::stoi(def));
        break;
    }
    g_value_unset(&v);
  }

  // Values are the tools' syntax; a number keeps its full precision.
  g_object_set(e, "kernel", "sacht-cubic", "warp", "rotate:12.5", "fill", 0.123456789, "threads", 3, nullptr);
  gchar* kernel = nullptr;
  gchar* warp = nullptr;
  double fill = 0;
  int threads = 0;
  g_object_get(e, "kernel", &kernel, "warp", &warp, "fill", &fill, "threads", &threads, nullptr);
  CHECK(std::string(kernel) == "sacht-cubic");
  CHECK(std::string(warp) == "rotate:12.5");
  CHECK(fill == 0.123456789);
  CHECK(threads == 3);
  g_free(kernel);
  g_free(warp);

  // A rejected value leaves the previous one (the g_warning on stderr is expected).
  g_object_set(e, "kernel", "no-such-kernel", "warp", "rotate:abc", nullptr);
  g_object_get(e, "kernel", &kernel, "warp", &warp, nullptr);
  CHECK(std::string(kernel) == "sacht-cubic");
  CHECK(std::string(warp) == "rotate:12.5");
  g_free(kernel);
  g_free(warp);
  gst_object_unref(e);
}

TEST_CASE("docs/gstreamer.md has a row for every property of the table") {
  std::ifstream in(QIWARP_GST_DOCS);
  REQUIRE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& row : platform::warp_setting_table()) {
    CAPTURE(row.name);
    CHECK(doc.find(std::string("| `") + row.name + "` |") != std::string::npos);
  }
}

TEST_CASE("every format from videotestsrc: the element's frames equal the engine's on the same input") {
  for (const auto& f : kFormats) check_videotestsrc(f.gst, {{"calib", kCalib}});
}

TEST_CASE("settings reach the engine: kernel, border, fill, warp, threads, arithmetic, alpha") {
  check_videotestsrc("RGB", {{"warp", "rotate:5"}, {"kernel", "sacht-cubic"}, {"border", "half-symmetric"}, {"threads", "2"}});
  check_videotestsrc("NV12", {{"warp", "rotate:-7"}, {"border", "constant"}, {"fill", "40"}});
  check_videotestsrc("YUY2", {{"warp", "homography:1.02,0.03,-4,0.01,0.98,3,0.00002,0.00001,1"}, {"kernel", "omoms3"}});
  check_videotestsrc("GRAY8", {{"calib", kCalib}, {"arithmetic", "fixed"}, {"kernel", "keys"}});
  check_videotestsrc("BGRx", {{"calib", kCalib}, {"alpha", "0.5"}});
  // A stereo file: each side rectified with its own R and the common P (640x480).
  const std::string stereo = std::string(QIWARP_TEST_DATA) + "/calib/formats/ost_stereo.txt";
  check_videotestsrc("NV12", {{"calib", stereo + ":left"}}, 640, 480);
  check_videotestsrc("RGB", {{"calib", stereo + ":right"}}, 640, 480);
  // No calib: the bundled 1280x720 calibration.
  check_videotestsrc("RGB", {}, 1280, 720);
}

TEST_CASE("a resize warp sets the output caps to its size") {
  for (const std::string format : {"RGB", "NV12", "GRAY16_LE"}) {
    CAPTURE(format);
    Pipeline p("videotestsrc num-buffers=1 pattern=snow ! " + caps_text(format.c_str(), kW, kH) +
               " ! tee name=t ! queue ! appsink name=raw sync=false t. ! queue ! qiwarp warp=resize:160x120"
               " ! appsink name=out sync=false");
    REQUIRE(p.play() != GST_STATE_CHANGE_FAILURE);
    auto raw = p.pull("raw");
    auto out = p.pull("out");
    if (!raw || !out) FAIL(p.drain(false).text());
    const GstStructure* st = gst_caps_get_structure(gst_sample_get_caps(out.get()), 0);
    int w = 0, h = 0;
    REQUIRE(gst_structure_get_int(st, "width", &w));
    REQUIRE(gst_structure_get_int(st, "height", &h));
    CHECK(w == 160);
    CHECK(h == 120);
    CHECK(std::string(gst_structure_get_string(st, "format")) == format);
    check_same(from_sample(out.get()), engine_warp(from_sample(raw.get()), {{"warp", "resize:160x120"}}));
  }
}

TEST_CASE("property changes while PLAYING apply to the next frame, a size change renegotiates") {
  Pipeline p("appsrc name=src format=time caps=" + caps_text("RGB", kW, kH) + " ! qiwarp name=w calib=" + kCalib +
             " ! appsink name=out sync=false");
  GstElement* src = p.get("src");
  GstElement* w = p.get("w");
  REQUIRE(p.play() != GST_STATE_CHANGE_FAILURE);
  Props props = {{"calib", kCalib}};
  int index = 0;
  // Pushes a new frame and requires the element's output to equal the engine with `props`.
  auto step = [&](const char* what) {
    CAPTURE(what);
    const Frame in = test_frame(PixelFormat::kRgb24, kW, kH, uint32_t(index));
    REQUIRE(gst_app_src_push_buffer(GST_APP_SRC(src), to_buffer(in, "RGB", index++)) == GST_FLOW_OK);
    auto out = p.pull("out");
    if (!out) FAIL(p.drain(false).text());
    check_same(from_sample(out.get()), engine_warp(in, props));
  };
  step("defaults");
  g_object_set(w, "kernel", "sacht-cubic", nullptr);
  props.push_back({"kernel", "sacht-cubic"});
  step("kernel=sacht-cubic");
  g_object_set(w, "warp", "rotate:5", nullptr);
  props.push_back({"warp", "rotate:5"});
  step("warp=rotate:5");
  g_object_set(w, "warp", "resize:200x100", "threads", 2, nullptr);
  props.push_back({"warp", "resize:200x100"});
  props.push_back({"threads", "2"});
  step("warp=resize:200x100 threads=2");
  // A bad value while PLAYING: a warning, the stream goes on with the previous settings.
  g_object_set(w, "kernel", "no-such-kernel", nullptr);
  step("kernel=no-such-kernel (rejected)");
  g_object_set(w, "warp", "rotate:-3", nullptr);
  props.push_back({"warp", "rotate:-3"});
  step("back to the input size: warp=rotate:-3");

  REQUIRE(gst_app_src_end_of_stream(GST_APP_SRC(src)) == GST_FLOW_OK);
  const BusLog& log = p.drain();
  CHECK_MESSAGE(log.errors.empty(), log.text());
  CHECK(log.eos);
  CHECK_MESSAGE(log.has(log.warnings, "w", "no-such-kernel"), log.text());
}

TEST_CASE("a calibration that cannot be read: an element error naming the file, no crash") {
  Pipeline p("videotestsrc num-buffers=1 ! " + caps_text("RGB", kW, kH) +
             " ! qiwarp name=w calib=/nonexistent/qiwarp-cam.yml ! fakesink");
  p.play();
  const BusLog& log = p.drain();
  CHECK_MESSAGE(log.has(log.errors, "w", "/nonexistent/qiwarp-cam.yml"), log.text());
}

TEST_CASE("a calibration that cannot be read, set while PLAYING: an element error at the next frame, no crash") {
  Pipeline p("appsrc name=src format=time caps=" + caps_text("GRAY8", kW, kH) + " ! qiwarp name=w calib=" + kCalib +
             " ! appsink name=out sync=false");
  GstElement* src = p.get("src");
  REQUIRE(p.play() != GST_STATE_CHANGE_FAILURE);
  const Frame in = test_frame(PixelFormat::kGray8, kW, kH, 7);
  REQUIRE(gst_app_src_push_buffer(GST_APP_SRC(src), to_buffer(in, "GRAY8", 0)) == GST_FLOW_OK);
  auto first = p.pull("out");
  REQUIRE(first);
  check_same(from_sample(first.get()), engine_warp(in, {{"calib", kCalib}}));
  g_object_set(p.get("w"), "calib", "/nonexistent/qiwarp-live.yml", nullptr);
  gst_app_src_push_buffer(GST_APP_SRC(src), to_buffer(in, "GRAY8", 1));
  const BusLog& log = p.drain();
  CHECK_MESSAGE(log.has(log.errors, "w", "/nonexistent/qiwarp-live.yml"), log.text());
}

TEST_CASE("caps of another size than the calibration are refused with a message naming both sizes") {
  Pipeline p("videotestsrc num-buffers=1 ! " + caps_text("RGB", 320, 240) + " ! qiwarp name=w calib=" + kCalib +
             " ! fakesink");
  p.play();
  const BusLog& log = p.drain();
  REQUIRE_MESSAGE(log.errors.size() == 1, log.text());
  CHECK_MESSAGE(log.has(log.errors, "w", "322x242"), log.text());
  CHECK_MESSAGE(log.has(log.errors, "w", "320x240"), log.text());
}

TEST_CASE("an unsupported format is refused at negotiation with a message naming it") {
  SUBCASE("appsrc pushing UYVY caps") {
    Pipeline p("appsrc name=src format=time caps=" + caps_text("UYVY", kW, kH) +
               " ! qiwarp name=w ! fakesink");
    REQUIRE(p.play() != GST_STATE_CHANGE_FAILURE);
    GstBuffer* buf = gst_buffer_new_allocate(nullptr, kW * kH * 2, nullptr);
    gst_buffer_memset(buf, 0, 0x80, kW * kH * 2);
    gst_app_src_push_buffer(GST_APP_SRC(p.get("src")), buf);
    const BusLog& log = p.drain();
    CHECK_MESSAGE(!log.errors.empty(), log.text());
    CHECK_MESSAGE(log.has(log.warnings, "w", "cannot process UYVY frames"), log.text());
    CHECK_MESSAGE(log.has(log.warnings, "w", "videoconvert"), log.text());
  }
  SUBCASE("a capsfilter asking for UYVY") {
    // The caps are set after parsing: gst_parse_launch would refuse the link itself.
    Pipeline p("videotestsrc num-buffers=1 ! capsfilter name=f ! qiwarp name=w ! fakesink");
    GstCaps* caps = gst_caps_from_string(caps_text("UYVY", kW, kH).c_str());
    g_object_set(p.get("f"), "caps", caps, nullptr);
    gst_caps_unref(caps);
    p.play();
    const BusLog& log = p.drain();
    CHECK_MESSAGE(!log.errors.empty(), log.text());
    CHECK_MESSAGE(log.has(log.warnings, "w", "cannot process UYVY frames"), log.text());
  }
}

TEST_CASE("a bad property value given before the start fails the start with an element error") {
  // The g_warning on stderr at parse time is expected.
  Pipeline p("videotestsrc num-buffers=1 ! " + caps_text("RGB", kW, kH) + " ! qiwarp name=w calib=" + kCalib +
             " kernel=no-such-kernel ! fakesink");
  CHECK(p.play() == GST_STATE_CHANGE_FAILURE);
  const BusLog& log = p.drain();
  CHECK_MESSAGE(log.has(log.errors, "w", "no-such-kernel"), log.text());
}
