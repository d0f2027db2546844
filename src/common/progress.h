#pragma once
/// @file
/// Live progress of long phases on stderr, with an ETA, and the stop
/// request of Ctrl-C that long runs answer by writing what they have.
///
/// A ProgressLine rewrites one line on a terminal and, in a log (CI, a
/// pipe), prints a line at each tenth of a phase, so a log stays short and a
/// terminal stays live. The ETA of a phase is its elapsed time over the work
/// done times the work left: phases are uniform work (strides, candidates)
/// on a fixed number of threads.
///
/// Stop requests: installStopHandler() makes the first SIGINT or SIGTERM set
/// a flag that stopRequested() reads; long loops check it between tasks and
/// end with the results they have (a partial report, the checkpoint). The
/// second signal restores the default action and re-raises it, so a user
/// who presses Ctrl-C twice ends the process at once.

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace hoptune::common {

/// `seconds` as "1h02m03s" or "2m03s"; "--" when negative or not finite.
std::string hms(double seconds);

/// The ETA of a phase: `elapsed` × (total − done) / done; NaN before the
/// first unit of work is done, 0 when the phase is complete.
double etaSeconds(double elapsed, int done, int total);

class ProgressLine {
 public:
  /// `label` starts every line ("poincare v=1.00"). `on` false: prints
  /// nothing. `tty`: rewrite one line (default: whether stderr is a
  /// terminal). Lines go to `out` (default stderr).
  explicit ProgressLine(std::string label, bool on = true, int tty = -1,
                        std::FILE* out = nullptr);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `done` of `total` units of `phase` ("Jacobian columns") are complete.
  /// A new phase name restarts the phase clock. `detail` is appended
  /// ("best 0.36"). In a log, prints at the first unit, at each tenth and
  /// at the end of a phase.
  void update(const std::string& phase, int done, int total, const std::string& detail = "");
  /// A one-off line ("settling 20 apexes"): ends a rewritten line first.
  void note(const std::string& text);
  /// Ends a rewritten line.
  void finish();

  /// The text of the last line (for tests), without '\r' or '\n'.
  const std::string& lastLine() const { return last_; }

 private:
  using Clock = std::chrono::steady_clock;
  void emit(const std::string& text, bool rewrite);

  std::string label_;
  bool on_;
  bool tty_;
  std::FILE* out_;
  std::string phase_;
  Clock::time_point phase_start_;
  Clock::time_point run_start_;
  int last_tenth_ = -1;
  bool open_line_ = false;
  std::string last_;
};

/// Thrown by a long run that ends on a stop request after writing what it
/// had; the message says what was kept and how to continue. The programs
/// exit with stopExitCode() on it.
class StopRequested : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs the SIGINT/SIGTERM handlers described above (idempotent).
void installStopHandler();
/// Whether a stop was requested (by a signal or requestStop()).
bool stopRequested();
/// The signal that requested the stop (SIGINT, SIGTERM), 0 for none or
/// for requestStop().
int stopSignal();
/// Requests a stop as a first signal would (tests; a program's own limit).
void requestStop(int signal = 0);
/// Forgets a request (tests).
void clearStop();

/// What a run stopped by a request says and exits with: 128 + the signal
/// (130 for SIGINT), or 130 when none is known.
int stopExitCode();

}  // namespace hoptune::common
