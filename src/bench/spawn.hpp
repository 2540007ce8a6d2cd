#pragma once
// Private to the bench module: running the plotting script without a shell.
#include <string>
#include <vector>

namespace uneven::bench {

/// Runs a program with an argument vector (posix_spawn, no shell) and waits for it. Returns its
/// exit status, 127 when it cannot be started, 128 + N when signal N ended it.
int run_program(const std::vector<std::string>& args);

}  // namespace uneven::bench
