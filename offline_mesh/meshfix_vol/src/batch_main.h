// meshfix-vol --batch IN_DIR -o OUT_DIR: every mesh file of a folder through meshfix-vol, each in
// a child process of its own, with a summary (docs/meshfix_vol.md, "Batch").
#pragma once

namespace meshfix_vol {

// The whole `meshfix-vol --batch ...` command line (argv as main() got it). Returns the exit
// status: 0 every file succeeded, 1 some did not (or no mesh file was found), 2 a usage error;
// interrupted (SIGINT, SIGTERM, SIGHUP) it stops the running children, removes what they had not
// finished and dies by the signal.
int batch_main(int argc, char** argv);

}  // namespace meshfix_vol
