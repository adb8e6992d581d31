// qi-design: Optimizes quasi-interpolators (generator phi + IFIR prefilter) and writes rt_resample/generated/qi_kernels.{h,json}.
// Placeholder until its issue lands: a real --help that says so, and exit status 2 otherwise.
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  static const char kHelp[] =
      "usage: qi-design [options]\n"
      "\n"
      "Optimizes quasi-interpolators (generator phi + IFIR prefilter) and writes rt_resample/generated/qi_kernels.{h,json}.\n"
      "\n"
      "STATUS: NOT IMPLEMENTED YET in this build (it comes with the qi-design issue); every request exits with status 2.\n"
      "  -h, --help   this text\n";
  if (argc == 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help"))) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  std::fputs("qi-design: not implemented yet (see --help)\n", stderr);
  return 2;
}
