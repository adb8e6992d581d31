// The atomic-output facility every tool writes through (rt_resample/atomic_output.h, issue #17):
// temporary file beside the target and a rename, nothing left after a failure or a signal, the
// input refused as an output (also through a symlink or a hard link), existing outputs kept unless
// --overwrite.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rt_resample/atomic_output.h"
#include "rt_resample/cli.h"

namespace fs = std::filesystem;
using namespace rt_resample::cli;

namespace {

struct Dir {
  fs::path path = fs::temp_directory_path() / ("qiwarp_atomic_" + std::to_string(::getpid()));
  Dir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& e : fs::directory_iterator(path)) n.push_back(e.path().filename().string());
    std::sort(n.begin(), n.end());
    return n;
  }
};

std::string content(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void put(const std::string& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

}  // namespace

TEST_CASE("write_file_atomically: replaces the target whole, leaves no temporary file") {
  Dir d;
  write_file_atomically(d / "a.txt", "first");
  write_file_atomically(d / "a.txt", "second");
  CHECK(content(d / "a.txt") == "second");
  CHECK(d.names() == std::vector<std::string>{"a.txt"});
  // A folder that does not exist: an OutputError naming the target, nothing left.
  CHECK_THROWS_WITH_AS(write_file_atomically(d / "missing/b.txt", "x"),
                       doctest::Contains("missing/b.txt: cannot open for writing (No such file or directory)"),
                       OutputError);
  CHECK(d.names() == std::vector<std::string>{"a.txt"});
}

TEST_CASE("make_temp_path: hidden, in the target's folder, keeps the extension") {
  Dir d;
  const std::string t = make_temp_path(d / "out.mesh");
  CHECK(fs::path(t).parent_path() == d.path);
  CHECK(fs::path(t).filename().string().rfind(".out.tmp-" + std::to_string(::getpid()) + "-", 0) == 0);
  CHECK(fs::path(t).extension() == ".mesh");
  CHECK(make_temp_path(d / "out.mesh") != t);  // fresh each time
  remove_temp(t);
}

TEST_CASE("write_files_atomically: all or nothing") {
  Dir d;
  put(d / "keep.txt", "old");
  CHECK_THROWS_AS(write_files_atomically({{d / "keep.txt", "new"}, {d / "missing/x.txt", "x"}}), OutputError);
  CHECK(content(d / "keep.txt") == "old");  // the first file was not replaced either
  CHECK(d.names() == std::vector<std::string>{"keep.txt"});
  write_files_atomically({{d / "keep.txt", "new"}, {d / "y.txt", "y"}});
  CHECK(content(d / "keep.txt") == "new");
  CHECK(content(d / "y.txt") == "y");
}

TEST_CASE("AtomicFile: the target appears only at commit(); uncommitted, nothing is left") {
  Dir d;
  put(d / "img.png", "earlier");
  {
    AtomicFile f(d / "img.png");
    std::fputs("partial", f.stream());
    CHECK(content(d / "img.png") == "earlier");  // untouched while the write is in progress
  }  // destroyed uncommitted: as after an exception
  CHECK(content(d / "img.png") == "earlier");
  CHECK(d.names() == std::vector<std::string>{"img.png"});
  {
    AtomicFile f(d / "img.png");
    std::fputs("complete", f.stream());
    f.commit();
  }
  CHECK(content(d / "img.png") == "complete");
  CHECK(d.names() == std::vector<std::string>{"img.png"});
  CHECK_THROWS_WITH_AS(AtomicFile(d / "nope/img.png"), doctest::Contains("nope/img.png: cannot create ("), OutputError);
}

TEST_CASE("check_outputs: the input refused (also through links), existing outputs kept unless overwrite") {
  Dir d;
  put(d / "in.png", "input");
  fs::create_symlink(d / "in.png", d / "sym.png");
  fs::create_hard_link(d / "in.png", d / "hard.png");
  put(d / "old.png", "old");
  CHECK_THROWS_WITH_AS(check_outputs({d / "in.png"}, {d / "in.png"}, true),
                       (d / "in.png" + " is the input file; refusing to overwrite it").c_str(), UsageError);
  CHECK_THROWS_WITH_AS(check_outputs({d / "sym.png"}, {d / "in.png"}, true),
                       doctest::Contains(("sym.png is the input file " + d / "in.png").c_str()), UsageError);
  CHECK_THROWS_WITH_AS(check_outputs({d / "hard.png"}, {d / "in.png"}, true),
                       doctest::Contains("hard.png is the input file"), UsageError);
  // The input given through the link is caught the same way.
  CHECK_THROWS_AS(check_outputs({d / "in.png"}, {d / "sym.png"}, true), UsageError);
  CHECK_THROWS_WITH_AS(check_outputs({d / "new.png", d / "old.png"}, {d / "in.png"}, false),
                       (d / "old.png" + " exists; pass --overwrite to replace it").c_str(), UsageError);
  CHECK_NOTHROW(check_outputs({d / "new.png", d / "old.png", "-", ""}, {d / "in.png"}, true));
  CHECK_NOTHROW(check_outputs({d / "new.png", "-"}, {d / "in.png", "-"}, false));
  // Streams are no files to replace: a FIFO, a device, /dev/stdout.
  REQUIRE(::mkfifo((d / "fifo.y4m").c_str(), 0644) == 0);
  CHECK_NOTHROW(check_outputs({d / "fifo.y4m", "/dev/null", "/dev/stdout"}, {d / "in.png"}, false));
  CHECK(content(d / "in.png") == "input");
  CHECK(same_file(d / "hard.png", d / "sym.png"));
  CHECK_FALSE(same_file(d / "old.png", d / "in.png"));
  CHECK_FALSE(same_file(d / "new.png", d / "new.png"));  // a path that does not exist is no file
}

TEST_CASE("check_output_folder: probes the folder and leaves nothing") {
  Dir d;
  CHECK_NOTHROW(check_output_folder(d / "out.png"));
  CHECK(d.names().empty());
  CHECK_THROWS_WITH_AS(check_output_folder(d / "no-such-folder/out.png"),
                       doctest::Contains("no-such-folder/out.png: cannot create (No such file or directory)"),
                       OutputError);
  if (::geteuid() != 0) {  // root writes anywhere
    fs::create_directory(d / "ro");
    ::chmod((d / "ro").c_str(), 0555);
    CHECK_THROWS_WITH_AS(check_output_folder(d / "ro/out.png"), doctest::Contains("Permission denied"), OutputError);
    ::chmod((d / "ro").c_str(), 0755);
  }
}

TEST_CASE("install_interrupt_cleanup: SIGTERM removes the temporary files, then the process dies of it") {
  Dir d;
  put(d / "a.obj", "complete");
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    CAPTURE(sig);
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::close(fds[0]);
      install_interrupt_cleanup();
      AtomicFile f(d / "a.obj");
      std::fputs("partial", f.stream());
      std::fflush(f.stream());
      const std::string line = f.temp_path() + "\n";
      if (::write(fds[1], line.data(), line.size()) != static_cast<ssize_t>(line.size())) _exit(3);
      ::raise(sig);
      _exit(4);  // not reached
    }
    ::close(fds[1]);
    std::string got;
    char buf[256];
    for (ssize_t r; (r = ::read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<size_t>(r));
    ::close(fds[0]);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    REQUIRE(!got.empty());
    got.pop_back();
    CHECK(fs::path(got).extension() == ".obj");
    CHECK_FALSE(fs::exists(got));
    CHECK(d.names() == std::vector<std::string>{"a.obj"});
    CHECK(content(d / "a.obj") == "complete");  // the earlier complete file is untouched
  }
}
