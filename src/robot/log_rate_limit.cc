#include "robot/log_rate_limit.h"

namespace hoptune::robot {

bool isRateLimited(SafetyEvent event) {
  switch (event) {
    case SafetyEvent::kWatchdog:
    case SafetyEvent::kFall:
    case SafetyEvent::kStopped: return false;
    default: return true;
  }
}

LogRateLimit::LogRateLimit(double interval) : interval_(interval) {}

bool LogRateLimit::admit(LoopEvent& event) {
  if (event.kind != LoopEvent::Kind::kSafety || !isRateLimited(event.safety)) return true;
  Kind& kind = kinds_[static_cast<std::uint8_t>(event.safety)];
  // A clock that went back (it should not) opens a new interval too.
  if (kind.logged && event.now >= kind.last && event.now - kind.last < interval_) {
    ++kind.pending;
    ++suppressed_;
    return false;
  }
  event.suppressed = kind.pending;
  kind.logged = true;
  kind.last = event.now;
  kind.pending = 0;
  return true;
}

std::size_t LogRateLimit::closing(double now, LoopEvent* out, std::size_t capacity) {
  std::size_t n = 0;
  for (std::size_t code = 0; code < kinds_.size() && n < capacity; ++code) {
    Kind& kind = kinds_[code];
    if (kind.pending == 0) continue;
    LoopEvent& e = out[n++];
    e = LoopEvent{};
    e.kind = LoopEvent::Kind::kSuppressed;
    e.now = now;
    e.safety = static_cast<SafetyEvent>(code);
    e.suppressed = kind.pending;
    kind.pending = 0;
  }
  return n;
}

}  // namespace hoptune::robot
