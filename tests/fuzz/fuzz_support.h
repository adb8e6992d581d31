// Helpers shared by the fuzz harnesses (tests/fuzz/*_fuzz.cpp; docs/fuzzing.md).
//
// A harness passes its input to one parser and catches only the errors that parser documents
// (std::runtime_error for bad data, cli::UsageError / std::invalid_argument for bad usage); any
// other exception (std::bad_alloc, std::length_error, ...) escapes and is a crash, as are aborts,
// hangs and sanitizer reports. FUZZ_CHECK states what a successful parse guarantees.
#pragma once

#include <cstdio>
#include <cstdlib>

// Aborts (a crash libFuzzer and the replay report) when a parse that succeeded broke its contract.
#define FUZZ_CHECK(cond)                                                                   \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #cond);   \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)

namespace qiwarp_fuzz {

// The pixel limit the image harnesses read with: 4M pixels (48 MB as float RGB) keeps every
// input far below -rss_limit_mb=2048 and the runs fast; the readers' checks are the same at any
// limit.
constexpr long long kFuzzMaxPixels = 4000000;

}  // namespace qiwarp_fuzz

#include <unistd.h>

#include <cstdint>
#include <string>

namespace qiwarp_fuzz {

// For readers that only take a path (the fallback when a reader has no in-memory entry): writes
// `size` bytes to NAME in a folder of this process (under /dev/shm when it exists, so no disk
// I/O; removed at exit) and returns its path. The same NAME is rewritten for every input.
inline std::string write_temp_file(const std::string& name, const uint8_t* data, size_t size) {
  struct Folder {
    std::string path;
    Folder() {
      const char* base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
      std::string templ = std::string(base) + "/qiwarp-fuzz-XXXXXX";
      if (!::mkdtemp(templ.data())) {
        std::perror("mkdtemp");
        std::abort();
      }
      path = templ;
    }
    ~Folder() {
      // Only the files this process wrote: their names are the harness's own.
      for (const char* n : kNames) ::unlink((path + "/" + n).c_str());
      ::rmdir(path.c_str());
    }
    const char* kNames[1] = {"input.y4m"};
  };
  static Folder folder;
  const std::string p = folder.path + "/" + name;
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(p.c_str());
    std::abort();
  }
  return p;
}

}  // namespace qiwarp_fuzz
