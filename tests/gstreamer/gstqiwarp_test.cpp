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

#include <algorithm>
#include <cstdint>
#include <cstdio>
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

// The expectation: the engine called directly with the settings the element was given, prepared
// once for frames of one format and size.
class Reference {
 public:
  Reference(const Props& props, PixelFormat format, int w, int h) : props_(props_text(props)) {
    platform::WarpSettings s;
    for (const auto& [k, v] : props) platform::set_warp_setting(s, k, v);
    const platform::ResolvedWarp r = platform::resolve(s);
    std::string description;
    const rt_resample::CoordMap map = platform::build_warp_map(r, {w, h}, &description);
    rt_resample::engine::ResamplerOptions opt;
    opt.border = r.border;
    opt.arithmetic = r.arithmetic;
    opt.threads = r.threads;
    resampler_ = std::make_unique<rt_resample::engine::Resampler>(*r.kernel, format, w, h, map, opt);
  }
  Frame warp(const Frame& in) const {
    Frame out(in.format, resampler_->out_width(), resampler_->out_height());
    resampler_->process(in.view(), out.view());
    return out;
  }
  const std::string& props() const { return props_; }

 private:
  std::string props_;
  std::unique_ptr<rt_resample::engine::Resampler> resampler_;
};

Frame engine_warp(const Frame& in, const Props& props) {
  return Reference(props, in.format, in.width, in.height).warp(in);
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
  // The next sample, or nullptr once an error is on the bus (the log has it) or after kPull.
  std::unique_ptr<GstSample, decltype(&gst_sample_unref)> pull_or_error(const char* sink) {
    const gint64 end = g_get_monotonic_time() + gint64(kPull / GST_USECOND);
    while (g_get_monotonic_time() < end) {
      if (GstSample* s = gst_app_sink_try_pull_sample(GST_APP_SINK(get(sink)), 20 * GST_MSECOND))
        return {s, &gst_sample_unref};
      drain(false);
      if (!log_.errors.empty()) break;
    }
    return {nullptr, &gst_sample_unref};
  }
  GstElement* element() { return pipeline_; }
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

// appsrc ! qiwarp name=w ! appsink: frames pushed one at a time, each output pulled before the next.
class Live {
 public:
  Live(const char* gst_format, int w, int h, const Props& props)
      : p_("appsrc name=src format=time caps=" + caps_text(gst_format, w, h) + " ! qiwarp name=w" +
           props_text(props) + " ! appsink name=out sync=false"),
        gst_format_(gst_format),
        format_(engine_format(gst_format)),
        w_(w),
        h_(h) {}
  Pipeline& pipeline() { return p_; }
  GstElement* qiwarp() { return p_.get("w"); }
  // A new input frame (another one each call).
  Frame input() { return test_frame(format_, w_, h_, uint32_t(index_ * 7919 + 1)); }
  // Pushes `in` and returns qiwarp's frame for it; false once an error is on the bus.
  bool process(const Frame& in, Frame* out) {
    if (gst_app_src_push_buffer(GST_APP_SRC(p_.get("src")), to_buffer(in, gst_format_, index_++)) != GST_FLOW_OK)
      return false;
    auto sample = p_.pull_or_error("out");
    if (!sample) return false;
    *out = from_sample(sample.get());
    return true;
  }
  Frame process(const Frame& in) {
    Frame out;
    if (!process(in, &out)) FAIL("no output frame:\n" << p_.drain(false).text());
    return out;
  }
  Reference reference(const Props& props) const { return Reference(props, format_, w_, h_); }
  // PLAYING with one frame through (equal to `first`'s engine), and the state change complete: a
  // property set after this is a change while PLAYING (before it, qiwarp may still be PAUSED
  // waiting for the sink's preroll, and changes made then apply synchronously).
  void play_and_prime(const Reference& first) {
    REQUIRE(p_.play() != GST_STATE_CHANGE_FAILURE);
    const Frame in = input();
    check_same(process(in), first.warp(in));
    GstState state = GST_STATE_VOID_PENDING;
    REQUIRE(gst_element_get_state(p_.element(), &state, nullptr, kPull) == GST_STATE_CHANGE_SUCCESS);
    REQUIRE(state == GST_STATE_PLAYING);
  }
  void finish() {
    REQUIRE(gst_app_src_end_of_stream(GST_APP_SRC(p_.get("src"))) == GST_FLOW_OK);
    const BusLog& log = p_.drain();
    CHECK_MESSAGE(log.errors.empty(), log.text());
    CHECK(log.eos);
  }

 private:
  Pipeline p_;
  const char* gst_format_;
  PixelFormat format_;
  int w_, h_;
  int index_ = 0;
};

// Frames through live changes, checked against the settings they went through: states[0] is
// what the element ran before the first change, states[k] the settings after the k-th. Every frame
// must equal bit for bit the engine of one state, and the state never goes back: no frame mixes
// settings, none returns to older ones (a change made while another is being prepared may skip
// the intermediate state).
class Sequence {
 public:
  Sequence(Live& live, const Props& props) : live_(live) { add(props); }
  // The settings after one more change.
  void add(const Props& props) { states_.push_back(std::make_unique<Reference>(live_.reference(props))); }
  const Reference& state(std::size_t k) const { return *states_[k]; }
  // One frame; returns the state it came from.
  std::size_t step() {
    const Frame in = live_.input();
    const Frame got = live_.process(in);
    std::size_t match = states_.size();
    // The current state first, then the later ones: a frame equal to several counts as the
    // earliest possible, so a switch is never claimed before it is seen.
    for (std::size_t k = state_; k < states_.size() && match == states_.size(); ++k)
      if (differing_bytes(got, states_[k]->warp(in)) == 0) match = k;
    if (match == states_.size()) {
      for (std::size_t k = 0; k < state_; ++k)
        if (differing_bytes(got, states_[k]->warp(in)) == 0)
          FAIL("frame " << frames_ << " went back from" << states_[state_]->props() << " to" << states_[k]->props());
      std::string diffs;
      for (const auto& st : states_) diffs += " " + std::to_string(differing_bytes(got, st->warp(in)));
      FAIL("frame " << frames_ << " equals the engine of no state (it was on" << states_[state_]->props()
                    << "; differing bytes from each state:" << diffs << ")");
    }
    if (match != state_) ++switches_;
    state_ = match;
    ++frames_;
    return state_;
  }
  // Frames until `settle` in a row come from the last state; fails after `cap` frames (a frame
  // count, not a time: the preparation runs on a background thread at the machine's pace).
  // Returns how many frames came before the first one of the last state.
  int settle(int cap = 2000, int settle = 8) {
    const int start = frames_;
    int before_last = -1, in_last = 0;
    while (in_last < settle) {
      if (frames_ - start >= cap)
        FAIL("still on" << states_[state_]->props() << " after " << cap << " frames, not on" << states_.back()->props());
      const int index = frames_ - start;
      if (step() + 1 == states_.size()) {
        if (before_last < 0) before_last = index;
        ++in_last;
      } else {
        REQUIRE_MESSAGE(before_last < 0, "a frame of an older state after the last state's first");
      }
    }
    return before_last;
  }
  int switches() const { return switches_; }

 private:
  Live& live_;
  std::vector<std::unique_ptr<Reference>> states_;
  std::size_t state_ = 0;
  int frames_ = 0, switches_ = 0;
};

bool is_finalized(const GWeakRef& ref) {
  auto* o = static_cast<GObject*>(g_weak_ref_get(const_cast<GWeakRef*>(&ref)));
  if (o) g_object_unref(o);
  return o == nullptr;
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

TEST_CASE("property changes while PLAYING: the same size switches between two frames, a new size renegotiates") {
  Props props = {{"calib", kCalib}};
  Live live("RGB", kW, kH, props);
  GstElement* w = live.qiwarp();
  Sequence seq(live, props);
  live.play_and_prime(seq.state(0));
  // Sizes kept: prepared in the background, old frames until it is ready, then new ones.
  auto change = [&](const char* name, const char* value) {
    CAPTURE(name);
    CAPTURE(value);
    g_object_set(w, name, value, nullptr);
    props.push_back({name, value});
    seq.add(props);
    const int frames = seq.settle();
    MESSAGE(std::string(name) << "=" << std::string(value) << ": " << frames << " frame(s) on the old settings");
  };
  change("kernel", "sacht-cubic");
  change("warp", "rotate:5");
  // A new size: renegotiated before the next buffer, prepared synchronously (set_info), so the
  // very next frame has it.
  g_object_set(w, "warp", "resize:200x100", "threads", 2, nullptr);
  props.push_back({"warp", "resize:200x100"});
  props.push_back({"threads", "2"});
  {
    const Frame in = live.input();
    check_same(live.process(in), engine_warp(in, props));
  }
  // A bad value while PLAYING: a warning, the stream goes on with the previous settings.
  g_object_set(w, "kernel", "no-such-kernel", nullptr);
  {
    const Frame in = live.input();
    check_same(live.process(in), engine_warp(in, props));
  }
  g_object_set(w, "warp", "rotate:-3", nullptr);
  props.push_back({"warp", "rotate:-3"});
  {
    const Frame in = live.input();
    check_same(live.process(in), engine_warp(in, props));
  }
  live.finish();
  const BusLog& log = live.pipeline().drain(false);
  CHECK_MESSAGE(log.has(log.warnings, "w", "no-such-kernel"), log.text());
}

TEST_CASE("a kernel change while PLAYING: every frame entirely old or entirely new, one switch, never back") {
  for (const char* format : {"RGB", "NV12", "GRAY8"}) {
    CAPTURE(format);
    Props props = {{"calib", kCalib}};
    Live live(format, kW, kH, props);
    Sequence seq(live, props);
    live.play_and_prime(seq.state(0));
    g_object_set(live.qiwarp(), "kernel", "sacht-cubic", nullptr);
    props.push_back({"kernel", "sacht-cubic"});
    seq.add(props);
    {
      // The two settings differ on these frames, or the test would prove nothing.
      const Frame in = live.input();
      CHECK(differing_bytes(seq.state(0).warp(in), seq.state(1).warp(in)) > 0);
    }
    const int old_frames = seq.settle(2000, 20);
    MESSAGE(std::string(format) << ": " << old_frames << " frame(s) on the old kernel after the change");
    CHECK(seq.switches() == 1);
    live.finish();
  }
}

TEST_CASE("rapid changes while PLAYING: frames step forward through them and end on the last settings") {
  Props props = {{"calib", kCalib}};
  Live live("RGB", kW, kH, props);
  GstElement* w = live.qiwarp();
  Sequence seq(live, props);
  live.play_and_prime(seq.state(0));
  auto set = [&](const char* name, const char* value) {
    gst_util_set_object_arg(G_OBJECT(w), name, value);  // the text parsed as the property's type
    props.push_back({name, value});
    seq.add(props);
  };
  // Changes with no frame between them, one frame between, and again while a preparation may run.
  set("kernel", "sacht-cubic");
  set("border", "half-symmetric");
  seq.step();
  set("kernel", "keys");
  seq.step();
  set("border", "constant");
  set("fill", "40");
  set("kernel", "omoms3");
  seq.step();
  set("warp", "rotate:4");
  set("threads", "2");
  set("kernel", "sacht-quadratic");
  seq.settle(2000, 20);
  live.finish();
}

TEST_CASE("a calibration that cannot be read: an element error naming the file, no crash") {
  Pipeline p("videotestsrc num-buffers=1 ! " + caps_text("RGB", kW, kH) +
             " ! qiwarp name=w calib=/nonexistent/qiwarp-cam.yml ! fakesink");
  p.play();
  const BusLog& log = p.drain();
  CHECK_MESSAGE(log.has(log.errors, "w", "/nonexistent/qiwarp-cam.yml"), log.text());
}

TEST_CASE("a preparation that fails while PLAYING: old frames until then, an element error naming the problem, no crash") {
  const std::string stereo = std::string(QIWARP_TEST_DATA) + "/calib/formats/ost_stereo.txt";  // 640x480
  struct Case {
    const char* calib;
    std::string needle;
  };
  for (const Case& c : {Case{"/nonexistent/qiwarp-live.yml", "/nonexistent/qiwarp-live.yml"},
                        Case{nullptr, "640x480"}}) {
    const std::string calib = c.calib ? c.calib : stereo + ":left";
    CAPTURE(calib);
    Live live("GRAY8", kW, kH, {{"calib", kCalib}});
    const Reference old = live.reference({{"calib", kCalib}});
    live.play_and_prime(old);
    g_object_set(live.qiwarp(), "calib", calib.c_str(), nullptr);
    // Frames go on with the old settings until the failure is known; then the stream stops.
    bool failed = false;
    for (int frame = 0; frame < 2000 && !failed; ++frame) {
      const Frame in = live.input();
      Frame got;
      if (!live.process(in, &got)) failed = true;
      else check_same(got, old.warp(in));
    }
    CHECK(failed);
    const BusLog& log = live.pipeline().drain(false);
    CHECK_MESSAGE(log.has(log.errors, "w", c.needle), log.text());
  }
}

TEST_CASE("set to NULL right after a change, while a preparation may run: clean, the element is finalized") {
  // 1280x720 with the bundled calibration: a preparation of tens of milliseconds.
  for (int run = 0; run < 6; ++run) {
    CAPTURE(run);
    GWeakRef ref;
    {
      Live live("RGB", 1280, 720, {});
      g_weak_ref_init(&ref, live.qiwarp());
      live.play_and_prime(live.reference({}));
      g_object_set(live.qiwarp(), "kernel", run % 2 ? "sacht-cubic" : "keys", "threads", 1 + run % 3, nullptr);
      if (run % 3 >= 1) live.process(live.input());  // the frame that starts the preparation
      if (run % 3 == 2)                                // and one more in flight, not pulled
        REQUIRE(gst_app_src_push_buffer(GST_APP_SRC(live.pipeline().get("src")), to_buffer(live.input(), "RGB", 99)) ==
                GST_FLOW_OK);
      CHECK(gst_element_set_state(live.pipeline().element(), GST_STATE_NULL) == GST_STATE_CHANGE_SUCCESS);
      if (run == 5) {
        // And back to PLAYING after that: a fresh start.
        live.play_and_prime(live.reference({{"kernel", "sacht-cubic"}, {"threads", "3"}}));
      }
    }
    CHECK(is_finalized(ref));
    g_weak_ref_clear(&ref);
  }
}

TEST_CASE("changes made before the first frame or while not PLAYING apply to the very next frame") {
  Props props = {{"calib", kCalib}};
  Live live("RGB", kW, kH, props);
  GstElement* w = live.qiwarp();
  REQUIRE(live.pipeline().play() != GST_STATE_CHANGE_FAILURE);
  g_object_set(w, "kernel", "sacht-cubic", nullptr);
  props.push_back({"kernel", "sacht-cubic"});
  for (int i = 0; i < 3; ++i) {
    const Frame in = live.input();
    check_same(live.process(in), engine_warp(in, props));
  }
  REQUIRE(gst_element_get_state(live.pipeline().element(), nullptr, nullptr, kPull) == GST_STATE_CHANGE_SUCCESS);
  gst_element_set_state(live.pipeline().element(), GST_STATE_PAUSED);
  g_object_set(w, "kernel", "keys", "border", "half-symmetric", nullptr);
  props.push_back({"kernel", "keys"});
  props.push_back({"border", "half-symmetric"});
  REQUIRE(live.pipeline().play() != GST_STATE_CHANGE_FAILURE);
  for (int i = 0; i < 3; ++i) {
    const Frame in = live.input();
    check_same(live.process(in), engine_warp(in, props));
  }
  live.finish();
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

// Not a test: a measurement, run by hand (skipped by default):
//   build/<dir>/bin/gstreamer_tests --no-skip -tc='measure*'
// A 1920x1080 RGB stream pushed as fast as qiwarp takes it (one input frame, so the output
// changes exactly when the engine does); the kernel changes after `kBefore` frames. It prints the
// gaps between qiwarp's output buffers (a pad probe on its src pad, so each gap is one
// transform_frame plus the base class's bookkeeping) and where the new engine took over.
TEST_CASE("measure: the longest gap between qiwarp's frames around a live change at 1920x1080 RGB" *
          doctest::skip()) {
  constexpr int kW1080 = 1920, kH1080 = 1080, kBefore = 40, kTotal = 120;
  const std::size_t frame_bytes = std::size_t(kW1080) * kH1080 * 3;
  Pipeline p("appsrc name=src format=time block=true max-bytes=" + std::to_string(2 * frame_bytes) +
             " caps=" + caps_text("RGB", kW1080, kH1080) + " ! qiwarp name=w warp=rotate:5" +
             " ! appsink name=out sync=false max-buffers=2 drop=true");
  struct Probe {
    GMutex lock;
    std::vector<gint64> times;
    std::vector<uint64_t> sums;  // a sample of the output's bytes
  } probe;
  g_mutex_init(&probe.lock);
  probe.times.reserve(kTotal);
  probe.sums.reserve(kTotal);
  GstPad* pad = gst_element_get_static_pad(p.get("w"), "src");
  gst_pad_add_probe(
      pad, GST_PAD_PROBE_TYPE_BUFFER,
      [](GstPad*, GstPadProbeInfo* info, gpointer data) -> GstPadProbeReturn {
        auto* pr = static_cast<Probe*>(data);
        const gint64 t = g_get_monotonic_time();
        GstMapInfo map;
        uint64_t sum = 0;
        if (gst_buffer_map(GST_PAD_PROBE_INFO_BUFFER(info), &map, GST_MAP_READ)) {
          for (std::size_t i = 0; i < map.size; i += 4099) sum = sum * 1099511628211ull + map.data[i];
          gst_buffer_unmap(GST_PAD_PROBE_INFO_BUFFER(info), &map);
        }
        g_mutex_lock(&pr->lock);
        pr->times.push_back(t);
        pr->sums.push_back(sum);
        g_mutex_unlock(&pr->lock);
        return GST_PAD_PROBE_OK;
      },
      &probe, nullptr);
  gst_object_unref(pad);
  auto outputs = [&] {
    g_mutex_lock(&probe.lock);
    const std::size_t n = probe.times.size();
    g_mutex_unlock(&probe.lock);
    return int(n);
  };
  REQUIRE(p.play() != GST_STATE_CHANGE_FAILURE);
  GstBuffer* frame = to_buffer(test_frame(PixelFormat::kRgb24, kW1080, kH1080, 3), "RGB", 0);
  int change_at = -1;
  gint64 change_time = 0;
  for (int i = 0; i < kTotal; ++i) {
    GstBuffer* b = gst_buffer_copy(frame);  // shares the memory: no 6 MB copy per frame
    GST_BUFFER_PTS(b) = GstClockTime(i) * GST_SECOND / 30;
    REQUIRE(gst_app_src_push_buffer(GST_APP_SRC(p.get("src")), b) == GST_FLOW_OK);
    if (change_at < 0 && outputs() >= kBefore) {
      change_at = outputs();
      change_time = g_get_monotonic_time();
      g_object_set(p.get("w"), "kernel", "sacht-cubic", nullptr);
    }
  }
  gst_buffer_unref(frame);
  REQUIRE(gst_app_src_end_of_stream(GST_APP_SRC(p.get("src"))) == GST_FLOW_OK);
  const BusLog& log = p.drain();
  CHECK_MESSAGE(log.errors.empty(), log.text());
  REQUIRE(int(probe.times.size()) == kTotal);
  REQUIRE(change_at > 5);
  // Gap i: from output i-1 to output i.
  std::vector<double> gaps(kTotal, 0.0);
  for (int i = 1; i < kTotal; ++i) gaps[i] = (probe.times[i] - probe.times[i - 1]) / 1000.0;
  int switch_at = -1;
  for (int i = change_at; i < kTotal && switch_at < 0; ++i)
    if (probe.sums[i] != probe.sums[i - 1]) switch_at = i;
  std::vector<double> steady(gaps.begin() + 5, gaps.begin() + change_at);
  std::sort(steady.begin(), steady.end());
  const double median = steady[steady.size() / 2];
  const double max_before = steady.back();
  int worst = change_at;
  for (int i = change_at; i < kTotal; ++i)
    if (gaps[i] > gaps[worst]) worst = i;
  std::printf("[measure] 1920x1080 RGB rotate:5, kernel sacht-quadratic -> sacht-cubic after output %d\n", change_at);
  std::printf("[measure] gaps before the change: median %.1f ms, max %.1f ms (outputs 5..%d)\n", median, max_before,
              change_at - 1);
  std::printf("[measure] longest gap from the change on: %.1f ms (output %d)\n", gaps[worst], worst);
  if (switch_at >= 0)
    std::printf("[measure] first new-kernel output: %d (%d frame(s) after the change, %.1f ms after the set)\n",
                switch_at, switch_at - change_at, (probe.times[switch_at] - change_time) / 1000.0);
  else
    std::printf("[measure] the output never changed after the change\n");
  std::printf("[measure] gaps around it (ms):");
  for (int i = std::max(1, change_at - 3); i < std::min(kTotal, std::max(switch_at, change_at) + 4); ++i)
    std::printf(" %d:%.1f", i, gaps[i]);
  std::printf("\n");
  g_mutex_clear(&probe.lock);
  CHECK(switch_at >= 0);
}
