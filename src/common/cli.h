// The command-line tools' error convention (docs/architecture.md, Conventions).
#pragma once

#include <functional>
#include <string_view>

namespace pointing {

/// Runs a tool's `run(argc, argv)` and returns its exit code. An exception escaping it becomes one
/// line on stderr, "<tool>: <what>" (with " (see --help)" for a Boost.Program_options usage
/// error), and exit code 2.
int RunCli(std::string_view tool, int argc, char** argv,
           const std::function<int(int, char**)>& run);

}  // namespace pointing
