// The `tabor` program as a function, so that tests can run it in a forked child without starting
// a new executable (tests/cli/test_mutation.cpp runs hundreds of inputs through it).
#pragma once

namespace tabor::cli {

/// Everything `tabor` does, from its command line to its exit code (README: 0, 1, 2, 3).
int tabor_main(int argc, char** argv);

}  // namespace tabor::cli
