// rt-camera: Live capture -> rectify/warp -> sink, from V4L2, libcamera, files or a synthetic source.
// Placeholder until its issue lands: a real --help that says so, and exit status 2 otherwise.
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  static const char kHelp[] =
      "usage: rt-camera [options]\n"
      "\n"
      "Live capture -> rectify/warp -> sink, from V4L2, libcamera, files or a synthetic source.\n"
      "\n"
      "STATUS: NOT IMPLEMENTED YET in this build (it comes with the platform issue); every request exits with status 2.\n"
      "  -h, --help   this text\n";
  if (argc == 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help"))) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  std::fputs("rt-camera: not implemented yet (see --help)\n", stderr);
  return 2;
}
