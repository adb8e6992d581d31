// meshfix-vol: Builds a tetrahedral mesh inside a self-intersecting triangle mesh, consistent with its overlaps.
// Placeholder until its issue lands: a real --help that says so, and exit status 2 otherwise.
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  static const char kHelp[] =
      "usage: meshfix-vol [options]\n"
      "\n"
      "Builds a tetrahedral mesh inside a self-intersecting triangle mesh, consistent with its overlaps.\n"
      "\n"
      "STATUS: NOT IMPLEMENTED YET in this build (it comes with the meshfix-vol issues); every request exits with status 2.\n"
      "  -h, --help   this text\n";
  if (argc == 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help"))) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  std::fputs("meshfix-vol: not implemented yet (see --help)\n", stderr);
  return 2;
}
