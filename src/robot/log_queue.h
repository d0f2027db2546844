#pragma once
/// @file
/// The bounded queue between the 2 kHz loop, which produces log events, and
/// the logger thread, which formats and writes them (event_log.h). One
/// producer, one consumer, a fixed capacity, no lock and no allocation: a
/// push onto a full queue fails at once (the caller counts the lost event),
/// so the loop never waits for the log.
///
/// A ring of kCapacity slots with two ever-increasing indices: `head_`
/// (next slot to write) belongs to the producer, `tail_` (next slot to read)
/// to the consumer; each publishes its index with a release store that the
/// other reads with an acquire load, which orders the slot's contents.

#include <array>
#include <atomic>
#include <cstddef>

#include "robot/robot_loop.h"

namespace hoptune::robot {

class LogQueue {
 public:
  /// Slots. Chosen: after the rate limit (log_rate_limit.h) a hopping robot
  /// logs about ten lines per second, so 1024 slots hold well over a minute
  /// of its log while the writer is stalled, in about 100 KiB.
  static constexpr std::size_t kCapacity = 1024;

  LogQueue() = default;
  LogQueue(const LogQueue&) = delete;
  LogQueue& operator=(const LogQueue&) = delete;

  /// Producer only. False (and nothing queued) when the queue is full.
  bool push(const LoopEvent& event);
  /// Consumer only. False when the queue is empty.
  bool pop(LoopEvent& event);
  /// Events queued now (exact for either side when the other is idle).
  std::size_t size() const;

 private:
  // Each index on its own cache line: the two threads never write the same
  // line.
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::array<LoopEvent, kCapacity> items_{};
};

}  // namespace hoptune::robot
