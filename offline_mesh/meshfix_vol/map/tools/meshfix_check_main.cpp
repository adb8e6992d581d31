// meshfix-check: the independent validator of meshfix-vol's output as a standalone tool
// (the same code answers `meshfix-vol --check OUT --against IN`).
#include "meshfix_vol_map/run_check.h"

int main(int argc, char** argv) { return meshfix_vol_map::check_main(argc, argv); }
