// Hostile and malformed inputs (issue #17): calibration files nested 50,000 levels deep or read
// from /dev/zero, image headers declaring more pixels than the file holds or than the pixel
// limit, a PNG decompression bomb, a map file declaring 8000x8000 in 100 bytes, Y4M streams that
// end inside a frame, PGM samples above maxval, NaN in a PFM. Every case is refused with its
// reason; the tools run under `ulimit -v` set here, so a large allocation before the refusal
// would end in std::bad_alloc instead of the expected message, and leave no output file behind.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "platform/image_file.h"
#include "rt_resample/calibration.h"
#include "rt_resample/warps.h"

namespace {

const std::string kDir = "/tmp/qiwarp_hostile_" + std::to_string(::getpid());
// Address space for a tool under test: a 300 MB allocation on top of the binary fails.
const char* const kLimit = "ulimit -v 400000; exec ";

struct Dir {
  Dir() { REQUIRE(std::system(("rm -rf " + kDir + " && mkdir -p " + kDir).c_str()) == 0); }
  ~Dir() { (void)std::system(("rm -rf " + kDir).c_str()); }
};

struct Run {
  int status;
  std::string err;
};

Run run_limited(const std::string& exe, const std::string& args) {
  const std::string err = kDir + "/stderr.txt";
  const int rc = std::system((kLimit + exe + " " + args + " >/dev/null 2>" + err).c_str());
  std::ifstream f(err);
  std::stringstream ss;
  ss << f.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0), ss.str()};
}

void write_raw(const std::string& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
}

bool exists(const std::string& p) { return ::access(p.c_str(), F_OK) == 0; }

// No OUT and no temporary file (.OUT.tmp-PID-N) beside it.
bool nothing_written(const std::string& out) {
  const size_t slash = out.rfind('/');
  const std::string dir = out.substr(0, slash + 1), name = out.substr(slash + 1);
  const std::string stem = name.substr(0, name.rfind('.'));
  const std::string cmd = "ls " + out + " " + dir + "." + stem + ".tmp-* >/dev/null 2>&1";
  return std::system(cmd.c_str()) != 0;
}

std::string error_of(const std::string& text) {
  try {
    rt_resample::parse_calibration(text, "hostile", {});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string read_error(const std::string& path, long long max_pixels = platform::kDefaultMaxPixels) {
  try {
    platform::ReadLimits l;
    l.max_pixels = max_pixels;
    platform::read_image(path, l);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

void be32(std::string* s, uint32_t v) {
  for (int k = 3; k >= 0; --k) *s += char((v >> (8 * k)) & 255);
}
void png_chunk(std::string* s, const char* type, const std::string& data) {
  be32(s, uint32_t(data.size()));
  const std::string td = std::string(type, 4) + data;
  *s += td;
  be32(s, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(td.data()), uInt(td.size()))));
}
// A PNG of w x h 8-bit gray whose IDAT holds `idat` (a zlib stream).
std::string png_file(uint32_t w, uint32_t h, const std::string& idat, bool interlaced = false) {
  std::string s = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  be32(&ihdr, w);
  be32(&ihdr, h);
  ihdr += std::string("\x08\x00\x00\x00", 4);  // depth 8, gray, deflate, filter 0
  ihdr += interlaced ? '\x01' : '\x00';             // Adam7 or none
  png_chunk(&s, "IHDR", ihdr);
  png_chunk(&s, "IDAT", idat);
  png_chunk(&s, "IEND", "");
  return s;
}
// The zlib stream of h all-zero rows of w gray pixels (filter byte 0 each): a valid image that
// inflates about 1000:1.
std::string zero_rows_zlib(uint32_t w, uint32_t h) {
  z_stream z{};
  REQUIRE(deflateInit(&z, 9) == Z_OK);
  std::vector<unsigned char> row(w + 1, 0), out(1 << 20);
  std::string s;
  for (uint32_t y = 0; y < h; ++y) {
    z.next_in = row.data();
    z.avail_in = uInt(row.size());
    const int flush = y + 1 == h ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = out.data();
      z.avail_out = uInt(out.size());
      deflate(&z, flush);
      s.append(reinterpret_cast<char*>(out.data()), out.size() - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  return s;
}

}  // namespace

TEST_CASE("calibration: nesting deeper than 64 levels is refused in every syntax, not a stack overflow") {
  const int n = 50000;
  const std::string yaml_flow = "%YAML:1.0\na: " + std::string(n, '[') + std::string(n, ']') + "\n";
  const std::string json = "{\"a\": " + std::string(n, '[') + std::string(n, ']') + "}";
  std::string xml = "<?xml version=\"1.0\"?>\n<opencv_storage>";
  for (int i = 0; i < n; ++i) xml += "<a>";
  for (int i = 0; i < n; ++i) xml += "</a>";
  xml += "</opencv_storage>\n";
  std::string yaml_block = "%YAML:1.0\n";  // block mappings by indentation, 100 levels
  for (int i = 0; i < 100; ++i) yaml_block += std::string(i, ' ') + "k" + std::to_string(i) + ":\n";
  yaml_block += std::string(100, ' ') + "v: 1\n";
  const std::string tags = "%YAML:1.0\na: [" + [] {
    std::string t;
    for (int i = 0; i < n; ++i) t += "!t ";
    return t;
  }() + "1]\n";  // tags alone do not nest, and must not recurse either
  for (const std::string* text : std::vector<const std::string*>{&yaml_flow, &json, &xml, &yaml_block}) {
    const std::string e = error_of(*text);
    CAPTURE(e);
    CHECK(e.find("nested deeper than 64 levels") != std::string::npos);
  }
  // Within the cap: 60 levels of flow sequences parse (and then miss the camera matrix).
  const std::string ok = "{\"a\": " + std::string(60, '[') + std::string(60, ']') + "}";
  CHECK(error_of(ok).find("nested") == std::string::npos);
  CHECK(error_of(tags).find("nested") == std::string::npos);
}

TEST_CASE("calibration: files beyond 16 MB are refused, /dev/zero after a bounded read") {
  Dir d;
  try {
    rt_resample::read_calibration("/dev/zero", {});
    FAIL("accepted /dev/zero");
  } catch (const std::exception& e) {
    CHECK(std::string(e.what()).find("larger than 16 MB") != std::string::npos);
  }
  const std::string big = kDir + "/big.yml";  // sparse: refused by its size, never read
  REQUIRE(std::system(("truncate -s 17M " + big).c_str()) == 0);
  try {
    rt_resample::read_calibration(big, {});
    FAIL("accepted a 17 MB file");
  } catch (const std::exception& e) {
    CHECK(std::string(e.what()).find("larger than 16 MB") != std::string::npos);
  }
}

TEST_CASE("image headers: sizes checked against the file and the pixel limit before allocating") {
  Dir d;
  // Header only, within the default limit (14000^2 = 196M pixels): truncated, at once.
  write_raw(kDir + "/h.pgm", "P5\n14000 14000\n255\n");
  write_raw(kDir + "/h16.pgm", "P5\n14000 14000\n65535\n");
  write_raw(kDir + "/h.pfm", "Pf\n14000 14000\n-1.0\n");
  write_raw(kDir + "/h.ppm", "P6\n8000 8000\n255\n" + std::string(1000, '\0'));
  for (const char* f : {"/h.pgm", "/h16.pgm", "/h.pfm", "/h.ppm"}) {
    const std::string e = read_error(kDir + f);
    CAPTURE(e);
    CHECK(e.find("truncated pixel data: the header declares") != std::string::npos);
  }
  // Over the limit: 16384x16384 by default, anything over a lowered limit.
  write_raw(kDir + "/big.pgm", "P5\n16384 16384\n255\n");
  CHECK(read_error(kDir + "/big.pgm").find("is too large: over the limit of 200000000 pixels") != std::string::npos);
  CHECK(read_error(kDir + "/h.ppm", 1000000).find("over the limit of 1000000 pixels") != std::string::npos);
  // A PNG header declaring 100000x100000, and 10000x10000 in a few bytes (beyond zlib's ratio).
  write_raw(kDir + "/huge.png", png_file(100000, 100000, zero_rows_zlib(4, 1)));
  CHECK(read_error(kDir + "/huge.png").find("over the limit") != std::string::npos);
  write_raw(kDir + "/short.png", png_file(10000, 10000, zero_rows_zlib(4, 1)));
  CHECK(read_error(kDir + "/short.png").find("truncated: a 10000x10000 PNG cannot be held in") != std::string::npos);
  // The same interlaced (Adam7): its 7 passes hold every pixel once, so the bound holds too.
  write_raw(kDir + "/short_adam7.png", png_file(10000, 10000, zero_rows_zlib(4, 1), true));
  CHECK(read_error(kDir + "/short_adam7.png").find("truncated: a 10000x10000 PNG cannot be held in") != std::string::npos);
  // A JPEG whose frame header is patched to 60000x60000.
  rt_resample::Image<uint8_t> small(16, 16, 1);
  platform::write_image(kDir + "/small.jpg", small.view());
  std::ifstream jf(kDir + "/small.jpg", std::ios::binary);
  std::string jpeg((std::istreambuf_iterator<char>(jf)), std::istreambuf_iterator<char>());
  const std::size_t sof = jpeg.find("\xFF\xC0");
  REQUIRE(sof != std::string::npos);
  jpeg[sof + 5] = char(0xEA), jpeg[sof + 6] = char(0x60), jpeg[sof + 7] = char(0xEA), jpeg[sof + 8] = char(0x60);
  write_raw(kDir + "/huge.jpg", jpeg);
  CHECK(read_error(kDir + "/huge.jpg").find("60000x60000 is too large: over the limit") != std::string::npos);
}

TEST_CASE("image samples: PGM above maxval refused; NaN in a PFM found by the shared check") {
  Dir d;
  write_raw(kDir + "/m.pgm", std::string("P5\n2 2\n100\n") + char(10) + char(20) + char(101) + char(0));
  CHECK(read_error(kDir + "/m.pgm").find("sample 101 at pixel 0,1 is above maxval 100") != std::string::npos);
  write_raw(kDir + "/m16.pgm", std::string("P5\n1 1\n1000\n") + char(0x03) + char(0xE9));
  CHECK(read_error(kDir + "/m16.pgm").find("sample 1001 at pixel 0,0 is above maxval 1000") != std::string::npos);
  write_raw(kDir + "/ok.pgm", std::string("P5\n1 1\n1000\n") + char(0x03) + char(0xE8));
  CHECK(read_error(kDir + "/ok.pgm") == "(accepted)");
  rt_resample::Image<float> f(3, 2, 1);
  f.view().at(2, 1) = NAN;
  platform::write_image(kDir + "/nan.pfm", f.view());
  const platform::ImageFile img = platform::read_image(kDir + "/nan.pfm");
  try {
    platform::require_finite_samples(img, "nan.pfm");
    FAIL("NaN accepted");
  } catch (const std::exception& e) {
    CHECK(std::string(e.what()) == "nan.pfm: contains non-finite samples (NaN at pixel 2,1)");
  }
}

TEST_CASE("outputs: check_writable probes the folder before any work and leaves nothing") {
  Dir d;
  CHECK_THROWS_WITH_AS(platform::check_writable(kDir + "/no-such-folder/out.png"),
                       doctest::Contains("cannot create (No such file or directory)"), std::runtime_error);
  CHECK_THROWS_WITH_AS(platform::check_writable(kDir + "/out.tiff"), doctest::Contains("unknown image format"),
                       std::runtime_error);
  CHECK_NOTHROW(platform::check_writable(kDir + "/out.png"));
  CHECK(nothing_written(kDir + "/out.png"));
}

TEST_CASE("projective warps: singularity is relative to the rows, not to the largest entry") {
  CHECK_NOTHROW(rt_resample::inverse(rt_resample::translation(10001, 0)));
  CHECK_NOTHROW(rt_resample::inverse(rt_resample::translation(1e9, -1e9)));
  const auto inv = rt_resample::inverse(rt_resample::translation(10001, 0));
  CHECK(inv.h[2] == doctest::Approx(-10001));
  rt_resample::Projective sing;
  sing.h = {1, 2, 0, 2, 4, 0, 0, 0, 1};
  CHECK_THROWS_WITH_AS(rt_resample::inverse(sing), doctest::Contains("singular"), std::invalid_argument);
  sing.h = {1e-9, 0, 0, 0, 1e-9, 0, 0, 0, 1};  // a scale by 1e-9 is invertible
  CHECK_NOTHROW(rt_resample::inverse(sing));
}

TEST_CASE("rt-warp under ulimit -v 400000: hostile files fail fast with their reason, nothing written") {
  Dir d;
  const std::string in = kDir + "/in.pgm", out = kDir + "/out.png";
  write_raw(in, "P5\n8 8\n255\n" + std::string(64, '\x40'));
  write_raw(kDir + "/h.pgm", "P5\n14000 14000\n255\n");
  write_raw(kDir + "/h.pfm", "PF\n14000 14000\n-1.0\n");
  write_raw(kDir + "/huge.png", png_file(100000, 100000, zero_rows_zlib(4, 1)));
  write_raw(kDir + "/short.png", png_file(12000, 12000, zero_rows_zlib(4, 1)));
  const std::string bomb = zero_rows_zlib(16384, 16384);  // the 268M-pixel decompression bomb
  CHECK(bomb.size() < 300000);
  write_raw(kDir + "/bomb.png", png_file(16384, 16384, bomb));
  write_raw(kDir + "/map.pfm", "PF\n8000 8000\n-1.0\n" + std::string(80, '\0'));  // 100 bytes
  write_raw(kDir + "/maxval.pgm", std::string("P5\n1 1\n7\n") + char(8));
  write_raw(kDir + "/deep.yml", "%YAML:1.0\na: " + std::string(50000, '[') + std::string(50000, ']') + "\n");
  write_raw(kDir + "/deep.json", "{\"a\": " + std::string(50000, '[') + std::string(50000, ']') + "}\n");
  std::string xml = "<?xml version=\"1.0\"?>\n<opencv_storage>";
  for (int i = 0; i < 50000; ++i) xml += "<a>";
  write_raw(kDir + "/deep.xml", xml);
  struct Case {
    std::string args;
    const char* says;
  } cases[] = {
      {kDir + "/h.pgm " + out, "truncated pixel data: the header declares 14000x14000x1 samples"},
      {kDir + "/h.pfm " + out, "truncated pixel data: the header declares 14000x14000x3 samples"},
      {kDir + "/huge.png " + out, "100000x100000 is too large: over the limit of 200000000 pixels"},
      {kDir + "/short.png " + out, "truncated: a 12000x12000 PNG cannot be held"},
      {kDir + "/bomb.png " + out, "16384x16384 is too large: over the limit"},
      {kDir + "/maxval.pgm " + out, "above maxval 7"},
      {"--remap " + kDir + "/map.pfm " + in + " " + out, "truncated"},
      {"--undistort /dev/zero " + in + " " + out, "larger than 16 MB"},
      {"--undistort " + kDir + "/deep.yml " + in + " " + out, "nested deeper than 64 levels"},
      {"--undistort " + kDir + "/deep.json " + in + " " + out, "nested deeper than 64 levels"},
      {"--undistort " + kDir + "/deep.xml " + in + " " + out, "nested deeper than 64 levels"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Run r = run_limited(RT_WARP_EXE, c.args);
    CAPTURE(r.err);
    CHECK((r.status == 1 || r.status == 2));
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK(nothing_written(out));
  }
  // A translation far beyond the image is not singular.
  const Run t = run_limited(RT_WARP_EXE, "--quiet --translate 10001,0 " + in + " " + out);
  CAPTURE(t.err);
  CHECK(t.status == 0);
  CHECK(exists(out));
}

TEST_CASE("rt-camera under ulimit -v 400000: hostile sources and calibrations fail with their reason") {
  Dir d;
  // Y4M: two whole 4x2 mono frames then half of a third; a header declaring 8000x8000 alone.
  const std::string frame = "FRAME\n" + std::string(8, '\x10');
  write_raw(kDir + "/trunc.y4m", "YUV4MPEG2 W4 H2 F30:1 Ip Cmono\n" + frame + frame + "FRAME\n" + std::string(4, '\x10'));
  write_raw(kDir + "/whole.y4m", "YUV4MPEG2 W4 H2 F30:1 Ip Cmono\n" + frame + frame);
  write_raw(kDir + "/header.y4m", "YUV4MPEG2 W8000 H8000 F30:1 Ip C444\n");
  write_raw(kDir + "/huge.y4m", "YUV4MPEG2 W16384 H16384 F30:1 Ip C444\n");
  write_raw(kDir + "/h.pgm", "P5\n14000 14000\n255\n");
  rt_resample::Image<float> f(4, 4, 1);
  f.view().at(1, 2) = NAN;
  platform::write_image(kDir + "/nan.pfm", f.view());
  write_raw(kDir + "/deep.yml", "%YAML:1.0\na: " + std::string(50000, '[') + std::string(50000, ']') + "\n");
  const std::string common = " --warp rotate:1 --sink null --quiet";
  struct Case {
    std::string args;
    const char* says;
  } cases[] = {
      {"--source file:" + kDir + "/trunc.y4m" + common, "frame 3 is truncated (4 of 8 bytes after 2 whole frames)"},
      {"--source file:" + kDir + "/header.y4m" + common, "truncated: the file holds 0 bytes after the header"},
      {"--source file:" + kDir + "/huge.y4m" + common, "over the limit of 200000000 pixels"},
      {"--source file:" + kDir + "/h.pgm" + common, "truncated pixel data"},
      {"--source file:" + kDir + "/nan.pfm" + common, "contains non-finite samples (NaN at pixel 1,2)"},
      {"--source synthetic --frames 1 --calib /dev/zero --sink null", "larger than 16 MB"},
      {"--source synthetic --frames 1 --calib " + kDir + "/deep.yml --sink null", "nested deeper than 64 levels"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Run r = run_limited(RT_CAMERA_EXE, c.args);
    CAPTURE(r.err);
    CHECK((r.status == 1 || r.status == 2));
    CHECK(r.err.find(c.says) != std::string::npos);
  }
  // The stream's end exactly at a frame boundary is a clean end.
  const Run whole = run_limited(RT_CAMERA_EXE, "--source file:" + kDir + "/whole.y4m" + common);
  CAPTURE(whole.err);
  CHECK(whole.status == 0);
  CHECK(whole.err.find("2 frames") != std::string::npos);
}

TEST_CASE("rt-warp: --max-pixels, the output folder checked before the warp, no temp file after SIGTERM") {
  Dir d;
  const std::string in = kDir + "/in.pgm", out = kDir + "/out.png";
  write_raw(in, "P5\n8 8\n255\n" + std::string(64, '\x40'));
  const Run small = run_limited(RT_WARP_EXE, "--max-pixels 63 " + in + " " + out);
  CHECK(small.status == 1);
  CHECK(small.err.find("8x8 is too large: over the limit of 63 pixels") != std::string::npos);
  CHECK(nothing_written(out));
  CHECK(run_limited(RT_WARP_EXE, "--max-pixels 64 --quiet " + in + " " + out).status == 0);
  CHECK(run_limited(RT_WARP_EXE, "--max-pixels 0 " + in + " " + kDir + "/o2.png").status == 2);
  // The bomb within a raised limit: still a message and exit 1 when memory runs out, no output.
  write_raw(kDir + "/bomb.png", png_file(16384, 16384, zero_rows_zlib(16384, 16384)));
  const Run bomb = run_limited(RT_WARP_EXE, "--max-pixels 300000000 " + kDir + "/bomb.png " + kDir + "/b.png");
  CAPTURE(bomb.err);
  CHECK(bomb.status == 1);
  CHECK(bomb.err.find("rt-warp: error:") != std::string::npos);
  CHECK(nothing_written(kDir + "/b.png"));
  // An output folder that does not exist: refused before the input is even read.
  const Run folder = run_limited(RT_WARP_EXE, in + " " + kDir + "/no-such-folder/out.png");
  CAPTURE(folder.err);
  CHECK(folder.status == 1);
  CHECK(folder.err.find("cannot create (No such file or directory)") != std::string::npos);
  CHECK(folder.err.find("rt-warp: read") == std::string::npos);
  // SIGTERM mid-run, sent once rt-warp's progress shows it is warping (a progress line, not a
  // sleep; 100000 reference steps cannot end first): it dies of the signal and leaves no OUT and
  // no temporary file (the handler's removal of a temporary file in the middle of a write is
  // tests/cli/atomic_output_test.cpp's).
  const std::string sig_in = kDir + "/sig.pgm", sig_out = kDir + "/f.png", sig_err = kDir + "/sig_err";
  write_raw(sig_in, "P5\n256 256\n255\n" + std::string(256 * 256, '\x40'));
  const std::string script = "(" + std::string(RT_WARP_EXE) + " --reference --rotate 1 --repeat 100000 " + sig_in + " " +
                             sig_out + " 2>" + sig_err + " & pid=$!; until grep -q 'rt-warp: step 1/' " + sig_err + " || ! kill -0 $pid 2>/dev/null" +
                             "; do sleep 0.05; done; kill -TERM $pid; wait $pid; echo $? > " + kDir +
                             "/status; ls -a " + kDir + " > " + kDir + "/listing)";
  REQUIRE(std::system(script.c_str()) == 0);
  std::ifstream st(kDir + "/status"), ls(kDir + "/listing");
  std::string status, listing((std::istreambuf_iterator<char>(ls)), std::istreambuf_iterator<char>());
  st >> status;
  CAPTURE(listing);
  CHECK(status == "143");  // died of SIGTERM
  CHECK(listing.find("f.png") == std::string::npos);
  CHECK(listing.find(".f.tmp-") == std::string::npos);
}

TEST_CASE("rt-camera: --max-pixels bounds file sources") {
  Dir d;
  write_raw(kDir + "/in.pgm", "P5\n8 8\n255\n" + std::string(64, '\x40'));
  write_raw(kDir + "/a.y4m", "YUV4MPEG2 W4 H2 F30:1 Ip Cmono\nFRAME\n" + std::string(8, '\x10'));
  const std::string common = " --warp rotate:1 --sink null --quiet --frames 1";
  const Run still = run_limited(RT_CAMERA_EXE, "--max-pixels 63 --source file:" + kDir + "/in.pgm" + common);
  CHECK(still.status == 1);
  CHECK(still.err.find("8x8 is too large: over the limit of 63 pixels") != std::string::npos);
  const Run y4m = run_limited(RT_CAMERA_EXE, "--max-pixels 7 --source file:" + kDir + "/a.y4m" + common);
  CHECK(y4m.status == 1);
  CHECK(y4m.err.find("4x2 frames are over the limit of 7 pixels") != std::string::npos);
  CHECK(run_limited(RT_CAMERA_EXE, "--max-pixels 64 --source file:" + kDir + "/in.pgm" + common).status == 0);
}
