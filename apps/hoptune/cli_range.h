#pragma once
/// @file
/// The range checks of hoptune's numeric command-line options. CLI11's own
/// CLI::Range lets NaN through (every comparison with NaN is false), and its
/// message has no unit; these refuse NaN and name the unit:
///
///   --duration: nan is not a number in [0, 3600] s
///
/// so that no value can make a run hang or abort (issue 18, finding 6).
/// usageHint() names an unknown command or option and the closest valid one.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace hoptune::app {

/// A real number in [lo, hi] `unit` (unit may be "" for a pure number).
/// The text must be one plain decimal number (exact_number.h's grammar):
/// "nan", "inf" and trailing characters are refused.
CLI::Validator realIn(double lo, double hi, const std::string& unit);

/// A whole number in [lo, hi] `unit`.
CLI::Validator wholeIn(long long lo, long long hi, const std::string& unit = "");

/// The desired forward speed, in the range of the FSM parameter xdot_d it
/// overrides (kFsmParamFields), the same for every subcommand.
CLI::Validator desiredSpeed();

/// After a usage error: for each word of `args` (argv without argv[0]) that
/// is neither a subcommand of `app` (first word) nor an option of the chosen
/// subcommand, a line "hoptune: unknown command 'simulat'; did you mean
/// 'simulate'?" (the suggestion only when one is within 3 edits). Empty when
/// every word is known.
std::string usageHint(CLI::App& app, const std::vector<std::string>& args);

}  // namespace hoptune::app
