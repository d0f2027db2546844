#pragma once
/// @file
/// The rate limit of the loop's log (docs/robot_protocol.md, "Log"): a flood
/// of bad input (undecodable datagrams, refused frames) must not become a
/// flood of log lines. At most one line per kind of safety event per
/// `interval` of the monitor's clock; the events held back in between are
/// counted, and the next line of that kind carries the count (LoopEvent::
/// suppressed, printed as "[+N suppressed]"). At the end of the log,
/// closing() gives one line per kind with a count still pending.
///
/// Never limited: FSM transitions (the controller's own output, a few per
/// hop) and the entries into the latched safe state (watchdog, fall,
/// stopped: at most once each).
///
/// Runs in the loop's thread, before the queue (log_queue.h), so that the
/// queue holds only the lines that will be written. Allocates nothing.

#include <array>
#include <cstddef>
#include <cstdint>

#include "robot/robot_loop.h"

namespace hoptune::robot {

/// Whether lines of this safety event are rate limited.
bool isRateLimited(SafetyEvent event);

class LogRateLimit {
 public:
  /// `interval`: the shortest time between two lines of one kind [s]; 1 s
  /// is our choice (one line a second reads as "still happening").
  explicit LogRateLimit(double interval = 1.0);

  /// Whether `event` is to be logged. When it is, `event.suppressed` is set
  /// to the number of its kind held back since the last one logged.
  bool admit(LoopEvent& event);

  /// At the end: a kSuppressed event at `now` for each kind with events held
  /// back since its last line, into `out` (at most `capacity`); returns
  /// their number. The counts are then cleared.
  std::size_t closing(double now, LoopEvent* out, std::size_t capacity);

  /// Events held back so far, in all.
  std::uint64_t suppressed() const { return suppressed_; }

 private:
  struct Kind {
    bool logged = false;        ///< A line of this kind has been logged.
    double last = 0.0;          ///< `now` of that line [s].
    std::uint64_t pending = 0;  ///< Held back since.
  };
  double interval_;
  std::array<Kind, 256> kinds_{};  ///< Indexed by the SafetyEvent's code.
  std::uint64_t suppressed_ = 0;
};

}  // namespace hoptune::robot
