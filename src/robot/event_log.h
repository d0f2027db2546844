#pragma once
/// @file
/// The loop's log (docs/robot_protocol.md, "Log"): one line per FSM
/// transition and safety event, to a file or stderr, written so that the log
/// can never hold up the 2 kHz loop, however slow or stuck its reader is.
///
///   loop thread:   LoopEvents ─rate limit─▶ LogQueue (fixed capacity:
///                  full → the event is dropped and counted)
///   logger thread: LogQueue ─formatEvent()─▶ write(2)
///
/// Why a thread rather than non-blocking writes drained by the loop between
/// frames: O_NONBLOCK is a flag of the open file description, which stderr
/// shares with whoever started us (a shell's terminal, a supervisor's pipe),
/// so setting it on fd 2 changes their file too; a regular file ignores
/// O_NONBLOCK, so a slow disk would still stall the loop; and the loop would
/// pay for formatting doubles. With the thread, the loop's whole cost is a
/// copy into the queue (log_queue.h): no system call, no lock, no
/// allocation.
///
/// The logger thread itself never sleeps inside write(2) when the log is a
/// pipe, FIFO or terminal: it writes through a description of its own,
/// opened O_NONBLOCK (`--log FILE` directly; stderr through
/// /proc/self/fd/2), and waits for room with poll(2). So stop() ends it on
/// time even when the reader never reads. (A regular file is written as it
/// is: its writes go to the page cache.) It takes no signals: a stop signal
/// always reaches the loop's thread, and a reader that went away costs the
/// lines (EPIPE) instead of killing the program (SIGPIPE).
///
/// The logger wakes every kPollPeriod to drain the queue instead of being
/// woken by each post(), which would put a system call (a futex wake) into
/// the loop.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "robot/log_queue.h"
#include "robot/log_rate_limit.h"
#include "robot/robot_loop.h"

namespace hoptune::robot {

/// What post() does when the queue is full.
enum class LogOverflow {
  kDrop,  ///< Drop the event and count it: the robot's loop.
  kWait,  ///< Wait for room: an offline replay, whose log must be complete.
};

struct LogStats {
  std::uint64_t written = 0;     ///< Lines written, the header included.
  std::uint64_t suppressed = 0;  ///< Held back by the rate limit (log_rate_limit.h).
  std::uint64_t dropped = 0;     ///< Lost: the queue was full, a write failed, or
                                 ///< still queued at the stop deadline.
};

class EventLog {
 public:
  /// How often the logger thread drains the queue [s]; chosen: a line is
  /// written within 5 ms, and the thread wakes 200 times a second.
  static constexpr double kPollPeriod = 0.005;
  /// How long stop() lets the logger wait for room in the log in kDrop
  /// mode [s]; chosen to keep the stop of the robot's loop within 10 ms
  /// (measured on a 2-core machine: 2-4 ms from the signal to the exit when
  /// the log takes its lines, 5-9 ms when it takes none).
  static constexpr double kStopDrain = 0.002;

  /// Opens `path` for writing (truncated; empty: stderr) and starts the
  /// logger thread, which writes `header` as the first line. Throws
  /// std::runtime_error when the file cannot be opened (a FIFO without a
  /// reader cannot: the program would wait at the start).
  EventLog(const std::string& path, std::string header, LogOverflow overflow = LogOverflow::kDrop,
           double rate_interval = 1.0);
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;
  /// stop() at the monitor time of the last event.
  ~EventLog();

  /// The events of one loop pass: rate-limited, then queued for the logger.
  /// Loop thread only. Never allocates; in kDrop mode never waits.
  void post(const LoopEvents& events);

  /// Ends the log at monitor time `now`: the closing counts of the rate
  /// limit are queued, the logger writes what is queued and is joined.
  /// Lines the log takes at once are always written; waiting for room ends
  /// kStopDrain after the call in kDrop mode (never in kWait mode), and the
  /// lines that did not fit by then are dropped. Returns the final counts.
  /// Idempotent; an event posted after it is dropped.
  LogStats stop(double now);

 private:
  void endLogger(double now);
  void run();
  void drain();
  bool writeLine(const char* data, std::size_t size);
  bool pastDeadline() const;
  void enqueue(const LoopEvent& event);

  int fd_ = -1;
  bool owned_ = false;        ///< fd_ is ours to close.
  bool nonblocking_ = false;  ///< fd_ is our own O_NONBLOCK description.
  std::string header_;
  LogOverflow overflow_;
  LogRateLimit limit_;
  std::unique_ptr<LogQueue> queue_;
  double last_now_ = 0.0;             ///< Loop thread: `now` of the last event posted.
  std::uint64_t dropped_full_ = 0;    ///< Loop thread: events the full queue refused.
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> dropped_writing_{0};  ///< Logger thread.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::chrono::steady_clock::rep> deadline_{0};  ///< steady_clock ticks.
  std::thread thread_;
};

}  // namespace hoptune::robot
