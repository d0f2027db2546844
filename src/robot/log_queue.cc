#include "robot/log_queue.h"

namespace hoptune::robot {

bool LogQueue::push(const LoopEvent& event) {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) == kCapacity) return false;
  items_[head % kCapacity] = event;
  head_.store(head + 1, std::memory_order_release);
  return true;
}

bool LogQueue::pop(LoopEvent& event) {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  event = items_[tail % kCapacity];
  tail_.store(tail + 1, std::memory_order_release);
  return true;
}

std::size_t LogQueue::size() const {
  return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
}

}  // namespace hoptune::robot
