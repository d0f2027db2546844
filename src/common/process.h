#pragma once
/// @file
/// Starting another program without a shell: the arguments go to the
/// program as they are (posix_spawnp), so no value from a file, a datagram
/// or the command line is ever parsed by a shell. Used for gnuplot and git.

#include <optional>
#include <string>
#include <vector>

namespace hoptune::common {

struct ProgramRun {
  std::vector<std::string> argv;  ///< argv[0] is looked up on PATH.
  std::string directory;          ///< Working directory of the child; empty: ours.
  std::string stderr_file;        ///< Where the child's stderr goes; empty: /dev/null.
  std::string stdin_file;         ///< What the child reads on stdin; empty: /dev/null.
};

/// True if `name` is an executable file in a directory of PATH.
bool programOnPath(const std::string& name);

/// Runs the program to its end with stdout on /dev/null; returns
/// its exit status, 128 + the signal's number if a signal ended it (as a
/// shell reports it: 139 for a segmentation fault), or −1 if it could not
/// be started or waited for.
int runProgram(const ProgramRun& run);

/// Runs the program and returns its standard output, or nothing if it
/// could not be started or exited non-zero.
std::optional<std::string> captureProgram(const ProgramRun& run);

}  // namespace hoptune::common
