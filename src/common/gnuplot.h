#pragma once
/// @file
/// Running gnuplot on a script, without a shell and without any data on its
/// command line: the program is started as plain `gnuplot`, with the script
/// file as its standard input. The plots of runs, Poincaré reports and
/// studies all go through writeFigure() (which calls runGnuplot()); the
/// strings they paste into a script go through gnuplotQuoted()
/// (common/text.h).

#include <string>
#include <vector>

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

/// One figure of a report, independent of the output format. Its files sit
/// side by side in one folder: `<stem>.gp` (the script, kept), `<stem>.dat`
/// (its data, when `data` is not empty), `<stem>.png` (pngcairo) and
/// `<stem>.svg` (svg, for papers). The script names every file by its name
/// alone, so `gnuplot <stem>.gp` run in that folder re-makes both pictures.
struct Figure {
  std::string stem;  ///< File name without extension (no '/').
  /// gnuplot commands that draw the figure once a terminal and an output are
  /// set: `set`, `plot`, `set multiplot` … `unset multiplot`. Strings from
  /// outside go through gnuplotQuoted(); files are named without a folder.
  std::string body;
  std::string data;  ///< Written to `<stem>.dat` when not empty.
  int width = 800;   ///< Picture size, pixels (PNG) and user units (SVG).
  int height = 480;
  int font_size = 10;  ///< Points, Sans.
};

/// The file extensions of a figure, in the order writeFigure() writes them.
const std::vector<std::string>& figureExtensions();

/// The text of `<stem>.gp`: a first pass with the pngcairo terminal into
/// `<stem>.png`, then, after `reset`, the same body again with the svg
/// terminal into `<stem>.svg` (the script loads itself once more with
/// `hoptune_svg = 1`, so multiplot bodies work unchanged in both passes).
std::string figureScript(const Figure& figure);

/// Writes `<dir>/<stem>.dat` (when there is data) and `<dir>/<stem>.gp`
/// (atomically; `dir` is created) and runs gnuplot on the script in `dir`.
/// Returns "" when both pictures were written and are not empty, else why
/// not (gnuplot missing or failing, a file that cannot be written). The
/// script and data are kept either way; a picture from an earlier run is
/// removed first, so a failure leaves none.
std::string writeFigure(const Figure& figure, const std::string& dir);

/// Removes every file of the figure `stem` from `dir` (those that exist).
void removeFigure(const std::string& dir, const std::string& stem);

/// Whether the positive finite numbers in `values` span more than `decades`
/// powers of ten (max/min > 10^decades): a plot of them then wants a log
/// axis. False when there are fewer than two, or any finite value is ≤ 0
/// (a log axis could not show it).
bool spansDecades(const std::vector<double>& values, double decades = 2.0);

}  // namespace hoptune::common
