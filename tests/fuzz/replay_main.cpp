// Corpus replay for the default (non-libFuzzer) build: runs a fuzz harness's
// LLVMFuzzerTestOneInput once over every file of the given files and folders (recursively, in
// name order) and prints how many. CTest registers it as fuzz.<parser> (cmake/QiwarpFuzz.cmake).
//
//   fuzz_<parser> PATH... [--optional PATH]...
//
// A PATH that does not exist is an error (exit 2); an --optional one (e.g. a Debian test-data
// package that is not installed) is skipped with a note. A harness reports a bug by crashing
// (an uncaught exception, an abort, a signal): the input being replayed is named on stderr
// before the process dies of it. Exit 0 when every input passed.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

// The input in progress, for the crash handlers (async-signal-safe: a fixed buffer and write()).
char g_current[4096] = "";

void say_current() {
  static const char kPrefix[] = "fuzz replay: crashed on input ";
  (void)!::write(2, kPrefix, sizeof kPrefix - 1);
  (void)!::write(2, g_current, std::strlen(g_current));
  (void)!::write(2, "\n", 1);
}

void on_signal(int sig) {
  say_current();
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void on_terminate() {
  say_current();
  if (auto e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      std::fprintf(stderr, "fuzz replay: uncaught %s\n", x.what());
    } catch (...) {
      std::fprintf(stderr, "fuzz replay: uncaught exception of unknown type\n");
    }
  }
  ::signal(SIGABRT, SIG_DFL);
  std::abort();
}

// Every regular file under `path` (or `path` itself), sorted.
void collect(const std::filesystem::path& path, std::vector<std::filesystem::path>* out) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) {
    std::vector<fs::path> found;
    for (const auto& e : fs::recursive_directory_iterator(path, fs::directory_options::skip_permission_denied))
      if (e.is_regular_file()) found.push_back(e.path());
    std::sort(found.begin(), found.end());
    out->insert(out->end(), found.begin(), found.end());
  } else {
    out->push_back(path);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  std::vector<std::filesystem::path> inputs;
  int roots = 0;
  for (int i = 1; i < argc; ++i) {
    const bool optional = std::strcmp(argv[i], "--optional") == 0;
    if (optional && ++i == argc) {
      std::fprintf(stderr, "usage: %s PATH... [--optional PATH]...\n", argv[0]);
      return 2;
    }
    std::error_code ec;
    if (!std::filesystem::exists(argv[i], ec)) {
      if (optional) {
        std::printf("note: %s does not exist (not installed?): skipped\n", argv[i]);
        continue;
      }
      std::fprintf(stderr, "%s: no such file or folder\n", argv[i]);
      return 2;
    }
    collect(argv[i], &inputs);
    ++roots;
  }
  if (roots == 0) {
    std::fprintf(stderr, "usage: %s PATH... [--optional PATH]...\n", argv[0]);
    return 2;
  }
  std::set_terminate(on_terminate);
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, on_signal);
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "%s: cannot read\n", p.c_str());
      return 1;
    }
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::snprintf(g_current, sizeof g_current, "%s", p.c_str());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replayed %zu inputs\n", inputs.size());
  return 0;
}
