#pragma once
/// @file
/// Running gnuplot on a script, without a shell and without any data on its
/// command line: the program is started as plain `gnuplot`, with the script
/// file as its standard input. The plots of runs,
/// Poincaré reports and studies all go through runGnuplot(); the strings
/// they paste into a script go through gnuplotQuoted() (common/text.h).

#include <string>

namespace hoptune::common {

/// Runs `gnuplot < <script>` (no shell: stdin opened on the file) with
/// `dir` as its working directory ("" for the current one; a relative
/// `script` is taken in `dir`), gnuplot's messages going to `<script>.log` in that
/// directory. Returns "" on success (the log is removed), otherwise why it
/// failed: gnuplot not installed, or its exit status with the log's path
/// (the log is kept).
std::string runGnuplot(const std::string& script, const std::string& dir = "");

/// Writes `script` (atomically) to `script_path` and runs gnuplot on it from
/// the current directory; on success removes the script and its log. Returns
/// false with the reason in `error` (if given) when the script cannot be
/// written or gnuplot is missing or fails.
bool runGnuplotScript(const std::string& script, const std::string& script_path,
                      std::string* error);

}  // namespace hoptune::common
