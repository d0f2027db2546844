#include "robot/event_log.h"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

namespace hoptune::robot {
namespace {

using Clock = std::chrono::steady_clock;

// The longest wait of one poll(2) for room in the log [ms]: the logger looks
// at the stop deadline at least this often.
constexpr int kWaitSliceMs = 1;

// A description of our own for fd (a pipe, FIFO or terminal), opened
// O_NONBLOCK through /proc, so that the flag does not change the file of
// whoever shares fd; -1 for a regular file (written as it is) or when it
// cannot be had.
int ownNonblockingDescription(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISREG(st.st_mode)) return -1;
  char path[32];
  std::snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
  return ::open(path, O_WRONLY | O_NONBLOCK | O_CLOEXEC);
}

// Blocks every signal in the calling thread while it lives, so that a
// thread started meanwhile takes none; the old mask comes back after.
class AllSignalsBlocked {
 public:
  AllSignalsBlocked() {
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &previous_);
  }
  AllSignalsBlocked(const AllSignalsBlocked&) = delete;
  AllSignalsBlocked& operator=(const AllSignalsBlocked&) = delete;
  ~AllSignalsBlocked() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }

 private:
  sigset_t previous_;
};

}  // namespace

EventLog::EventLog(const std::string& path, std::string header, LogOverflow overflow,
                   double rate_interval)
    : header_(std::move(header)),
      overflow_(overflow),
      limit_(rate_interval),
      queue_(std::make_unique<LogQueue>()) {
  if (path.empty()) {
    fd_ = ownNonblockingDescription(STDERR_FILENO);
    owned_ = nonblocking_ = fd_ >= 0;
    if (fd_ < 0) fd_ = STDERR_FILENO;
  } else {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NONBLOCK, 0644);
    if (fd_ < 0) {
      throw std::runtime_error(path + ": cannot open the log: " + std::strerror(errno));
    }
    owned_ = nonblocking_ = true;
  }
  try {
    const AllSignalsBlocked blocked;  // the logger thread inherits the mask
    thread_ = std::thread([this] { run(); });
  } catch (...) {
    if (owned_) ::close(fd_);
    throw;
  }
}

EventLog::~EventLog() {
  stop(last_now_);
  if (owned_) ::close(fd_);
}

void EventLog::enqueue(const LoopEvent& event) {
  if (!thread_.joinable()) {  // stopped: nobody would write it
    ++dropped_full_;
    return;
  }
  while (!queue_->push(event)) {
    if (overflow_ == LogOverflow::kDrop) {
      ++dropped_full_;
      return;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

void EventLog::post(const LoopEvents& events) {
  for (std::size_t i = 0; i < events.size; ++i) {
    LoopEvent event = events.items[i];
    last_now_ = event.now;
    if (limit_.admit(event)) enqueue(event);
  }
}

LogStats EventLog::stop(double now) {
  if (thread_.joinable()) endLogger(now);
  LogStats stats;
  stats.written = written_.load();
  stats.suppressed = limit_.suppressed();
  stats.dropped = dropped_full_ + dropped_writing_.load();
  return stats;
}

void EventLog::endLogger(double now) {
  LoopEvent closing[16];
  const std::size_t n = limit_.closing(now, closing, sizeof closing / sizeof closing[0]);
  for (std::size_t i = 0; i < n; ++i) enqueue(closing[i]);
  const Clock::rep deadline =
      overflow_ == LogOverflow::kDrop
          ? (Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(kStopDrain)))
                .time_since_epoch()
                .count()
          : std::numeric_limits<Clock::rep>::max();
  deadline_.store(deadline, std::memory_order_relaxed);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
  thread_.join();
}

bool EventLog::pastDeadline() const {
  return stopping_.load(std::memory_order_acquire) &&
         Clock::now().time_since_epoch().count() > deadline_.load(std::memory_order_relaxed);
}

void EventLog::run() {
  if (writeLine(header_.data(), header_.size()) && writeLine("\n", 1)) {
    ++written_;
  } else {
    ++dropped_writing_;
  }
  while (true) {
    drain();
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_.load(std::memory_order_acquire)) break;
    wake_.wait_for(lock, std::chrono::duration<double>(kPollPeriod),
                   [this] { return stopping_.load(std::memory_order_acquire); });
  }
  drain();  // what came before the stop
}

// Every queued line is written that the log takes at once; after the stop
// deadline writeLine() no longer waits for room, so a stuck log costs the
// lines still queued, not the time.
void EventLog::drain() {
  LoopEvent event;
  char line[320];
  while (queue_->pop(event)) {
    std::size_t n = formatEvent(event, line, sizeof line - 1);
    line[n++] = '\n';
    if (writeLine(line, n)) {
      ++written_;
    } else {
      ++dropped_writing_;
    }
  }
}

bool EventLog::writeLine(const char* data, std::size_t size) {
  while (size > 0) {
    if (!nonblocking_) {
      // A description we could not make our own: wait for room first, so
      // that a short line then goes in without blocking (pipes, terminals).
      pollfd pfd{fd_, POLLOUT, 0};
      const int ready = ::poll(&pfd, 1, kWaitSliceMs);
      if (ready == 0 || (ready < 0 && errno == EINTR)) {
        if (pastDeadline()) return false;
        continue;
      }
    }
    const ssize_t n = ::write(fd_, data, size);
    if (n > 0) {
      data += n;
      size -= static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (pastDeadline()) return false;
      pollfd pfd{fd_, POLLOUT, 0};
      ::poll(&pfd, 1, kWaitSliceMs);
      continue;
    }
    return false;  // EPIPE, ENOSPC, EIO: the line is lost, the loop goes on
  }
  return true;
}

}  // namespace hoptune::robot
