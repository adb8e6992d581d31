// qi-design's command line: bad input is refused with exit status 2 and a message, a run writes
// both files only on success, and a failed write leaves what was there untouched.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

struct Run {
  int status;
  std::string err;
};

Run run(const std::string& args) {
  const fs::path errf = fs::temp_directory_path() / ("qi_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(QI_DESIGN_EXE) + " " + args + " >/dev/null 2>" + errf.string();
  const int raw = std::system(cmd.c_str());
  std::ifstream f(errf);
  std::stringstream s;
  s << f.rdbuf();
  fs::remove(errf);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, s.str()};
}

}  // namespace

TEST_CASE("bad command lines exit 2 with a message") {
  const char* bad[] = {"--bogus", "--d 0.7", "--d abc", "--starts 0", "--degrees 1,1", "--degrees 6",
                       "--degrees 1,2 --stable-degrees 3", "--stable-degrees 2,2", "--stable-degrees 0",
                       "--regenerate --stable-degrees none", "--stable-objective G", "--regenerate --stable-objective F",
                       "--ifir-taps 4", "--out-dir /nonexistent/dir", "--regenerate --fast",
                       "--regenerate --starts 3", "--regenerate --out-dir /tmp", "--starts",
                       "--regenerate --training-crop 64", "--training-crop 8", "--training-images a.png,,b.png",
                       "--stable-objective F --training-images a.png", "--stable-objective compounding --training-crop 64"};
  for (const char* a : bad) {
    CAPTURE(a);
    const Run r = run(a);
    CHECK(r.status == 2);
    CHECK(r.err.find("qi-design:") != std::string::npos);
  }
}

TEST_CASE("--help exits 0") { CHECK(run("--help").status == 0); }

#if QI_DESIGN_HAVE_MEASURED
TEST_CASE("stage 3 needs an IFIR to put its FIR part in front of") {
  const Run r = run("--ifir-taps 0 --fir-taps 5 --degrees 2");
  CHECK(r.status == 2);
  CHECK(r.err.find("needs an IFIR") != std::string::npos);
}

TEST_CASE("a missing training image fails before any search, names the file and writes nothing") {
  const fs::path dir = fs::temp_directory_path() / ("qi_cli_train_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Run r = run("--degrees 2 --out-dir " + dir.string() + " --training-images " + (dir / "missing.png").string());
  CHECK(r.status == 1);
  CHECK(r.err.find("missing.png") != std::string::npos);
  CHECK(r.err.find("derived") == std::string::npos);  // refused before the kernels were even derived
  CHECK(fs::is_empty(dir));
  fs::remove_all(dir);
}
#endif

TEST_CASE("--degrees alone implies the stable twins of just those degrees") {
  // The default --stable-degrees 1,2,3 is cut to --degrees; only an explicit list is checked.
  const Run r = run("--no-optimize --degrees 4 --quiet");
  CHECK(r.status == 0);
}

TEST_CASE("a baseline-only run writes both files; a failing write keeps the old ones") {
  const fs::path dir = fs::temp_directory_path() / ("qi_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  REQUIRE(run("--no-optimize --quiet --out-dir " + dir.string()).status == 0);
  CHECK(fs::file_size(dir / "qi_kernels.h") > 1000);
  CHECK(fs::file_size(dir / "qi_kernels.json") > 1000);
  // make the JSON destination unreplaceable (a non-empty directory): the run must fail and the
  // header written before must be left as it was
  const auto before = fs::last_write_time(dir / "qi_kernels.h");
  std::ifstream h0(dir / "qi_kernels.h");
  std::stringstream s0;
  s0 << h0.rdbuf();
  // A rerun keeps the existing files unless --overwrite (exit 2, nothing touched).
  const Run again = run("--no-optimize --quiet --out-dir " + dir.string());
  CHECK(again.status == 2);
  CHECK(again.err.find("qi_kernels.h exists; pass --overwrite to replace it") != std::string::npos);
  CHECK(fs::last_write_time(dir / "qi_kernels.h") == before);
  fs::remove(dir / "qi_kernels.json");
  fs::create_directories(dir / "qi_kernels.json" / "x");
  const Run r = run("--no-optimize --quiet --overwrite --out-dir " + dir.string());
  CHECK(r.status == 1);
  CHECK(r.err.find("cannot") != std::string::npos);
  std::ifstream h1(dir / "qi_kernels.h");
  std::stringstream s1;
  s1 << h1.rdbuf();
  CHECK(s0.str() == s1.str());
  CHECK(fs::last_write_time(dir / "qi_kernels.h") == before);
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  // With --overwrite a rerun replaces both.
  fs::remove_all(dir / "qi_kernels.json");
  REQUIRE(run("--no-optimize --quiet --overwrite --out-dir " + dir.string()).status == 0);
  CHECK(fs::file_size(dir / "qi_kernels.json") > 1000);
  fs::remove_all(dir);
}

TEST_CASE("--plots keeps the rt-quality block of the kernels.md it replaces, byte for byte") {
  const fs::path dir = fs::temp_directory_path() / ("qi_cli_md_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto read = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  // No previous file: a placeholder block between the markers.
  REQUIRE(run("--no-optimize --quiet --plots " + dir.string()).status == 0);
  const std::string first = read(dir / "kernels.md");
  CHECK(first.find("<!-- rt-quality:begin -->\n(not measured yet") != std::string::npos);
  CHECK(first.find("<!-- rt-quality:end -->") != std::string::npos);
  // A measured block survives regeneration unchanged; the text outside it is qi-design's.
  const std::string block = "<!-- rt-quality:begin -->\n| measured | 1.5 |\nkeep me\n<!-- rt-quality:end -->\n";
  {
    std::ofstream f(dir / "kernels.md");
    f << "# an old header line\n\n" << block;
  }
  REQUIRE(run("--no-optimize --quiet --overwrite --plots " + dir.string()).status == 0);
  const std::string second = read(dir / "kernels.md");
  CHECK(second.find(block) != std::string::npos);
  CHECK(second.find("an old header line") == std::string::npos);
  CHECK(second.find("# Kernels emitted by qi-design") == 0);
  fs::remove_all(dir);
}
