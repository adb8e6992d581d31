// rt-bench: Speed of rt_resample's kernels against OpenCV remap, 1920x1080, one thread.
// Placeholder until its issue lands: a real --help that says so, and exit status 2 otherwise.
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  static const char kHelp[] =
      "usage: rt-bench [options]\n"
      "\n"
      "Speed of rt_resample's kernels against OpenCV remap, 1920x1080, one thread.\n"
      "\n"
      "STATUS: NOT IMPLEMENTED YET in this build (it comes with the real-time engine issue); every request exits with status 2.\n"
      "  -h, --help   this text\n";
  if (argc == 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help"))) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  std::fputs("rt-bench: not implemented yet (see --help)\n", stderr);
  return 2;
}
