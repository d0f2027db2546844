// The log queue between the loop and the logger thread: first in, first
// out, a fixed capacity whose overflow fails at once instead of waiting,
// and every event intact across two threads.
#include "robot/log_queue.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <thread>

namespace hoptune::robot {
namespace {

LoopEvent numbered(std::uint64_t seq) {
  LoopEvent e;
  e.seq = seq;
  e.count = ~seq;  // a second field, to see torn copies
  return e;
}

TEST(robot_log_queue, FirstInFirstOutUpToItsCapacity) {
  auto queue = std::make_unique<LogQueue>();
  LoopEvent out;
  EXPECT_FALSE(queue->pop(out));
  for (std::uint64_t k = 0; k < LogQueue::kCapacity; ++k) ASSERT_TRUE(queue->push(numbered(k)));
  EXPECT_EQ(queue->size(), LogQueue::kCapacity);
  EXPECT_FALSE(queue->push(numbered(99999)));  // full: refused, not waited for
  for (std::uint64_t k = 0; k < 10; ++k) {
    ASSERT_TRUE(queue->pop(out));
    EXPECT_EQ(out.seq, k);
  }
  // Room again, and the order survives the wrap-around.
  for (std::uint64_t k = 0; k < 10; ++k) ASSERT_TRUE(queue->push(numbered(LogQueue::kCapacity + k)));
  EXPECT_FALSE(queue->push(numbered(99999)));
  for (std::uint64_t k = 10; k < LogQueue::kCapacity + 10; ++k) {
    ASSERT_TRUE(queue->pop(out));
    ASSERT_EQ(out.seq, k);
  }
  EXPECT_FALSE(queue->pop(out));
  EXPECT_EQ(queue->size(), 0u);
}

// One producer, one consumer: what is popped is what was pushed, in order,
// whole, and nothing is lost but what push() said it refused.
TEST(robot_log_queue, OneProducerOneConsumerLoseNothingTheyDoNotCount) {
  auto queue = std::make_unique<LogQueue>();
  constexpr std::uint64_t kEvents = 200000;
  std::uint64_t refused = 0;
  std::thread producer([&] {
    for (std::uint64_t k = 0; k < kEvents; ++k) {
      if (!queue->push(numbered(k))) ++refused;
    }
    LoopEvent end = numbered(kEvents);
    while (!queue->push(end)) std::this_thread::yield();
  });
  std::uint64_t received = 0, last = 0;
  bool first = true, in_order = true, whole = true;
  LoopEvent e;
  while (true) {
    if (!queue->pop(e)) {
      std::this_thread::yield();
      continue;
    }
    if (e.seq == kEvents) break;
    whole = whole && e.count == ~e.seq;
    in_order = in_order && (first || e.seq > last);
    first = false;
    last = e.seq;
    ++received;
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_TRUE(whole);
  EXPECT_EQ(received + refused, kEvents);
}

}  // namespace
}  // namespace hoptune::robot
