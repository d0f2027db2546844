#include "common/progress.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <utility>

namespace hoptune::common {
namespace {

std::atomic<int> g_stop{0};       // 0: none; -1: requestStop(0); else the signal
std::atomic<bool> g_installed{false};

extern "C" void onStopSignal(int sig) {
  int expected = 0;
  if (!g_stop.compare_exchange_strong(expected, sig)) {
    // The second request: the default action now (ends the process).
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  static const char kMsg[] =
      "\nhoptune: stopping after the running tasks, writing what is done "
      "(press Ctrl-C again to quit at once)\n";
  const ssize_t ignored = ::write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
  (void)ignored;
}

}  // namespace

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  char b[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ldh%02ldm%02lds", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}

double etaSeconds(double elapsed, int done, int total) {
  if (done >= total) return 0.0;
  if (done <= 0) return NAN;
  return elapsed / done * (total - done);
}

ProgressLine::ProgressLine(std::string label, bool on, int tty, std::FILE* out)
    : label_(std::move(label)),
      on_(on),
      tty_(tty < 0 ? isatty(fileno(stderr)) != 0 : tty != 0),
      out_(out ? out : stderr),
      phase_start_(Clock::now()),
      run_start_(phase_start_) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::emit(const std::string& text, bool rewrite) {
  last_ = text;
  if (!on_) return;
  if (tty_ && rewrite) {
    std::fprintf(out_, "\r%s   ", text.c_str());
    open_line_ = true;
  } else {
    if (open_line_) std::fprintf(out_, "\n");
    std::fprintf(out_, "%s\n", text.c_str());
    open_line_ = false;
  }
  std::fflush(out_);
}

void ProgressLine::update(const std::string& phase, int done, int total,
                          const std::string& detail) {
  const Clock::time_point now = Clock::now();
  if (phase != phase_) {
    phase_ = phase;
    phase_start_ = now;
    last_tenth_ = -1;
  }
  const int tenth = total > 0 ? static_cast<int>(10.0 * done / total) : 10;
  // In a log: the first unit, each new tenth and the end.
  if (!tty_ && done != 1 && tenth == last_tenth_ && done != total) return;
  last_tenth_ = tenth;
  const double phase_elapsed = std::chrono::duration<double>(now - phase_start_).count();
  const double run_elapsed = std::chrono::duration<double>(now - run_start_).count();
  std::string text = label_ + ": " + phase + " " + std::to_string(done) + "/" +
                     std::to_string(total);
  if (!detail.empty()) text += " | " + detail;
  text += " | " + hms(run_elapsed) + " elapsed, phase ETA " +
          hms(etaSeconds(phase_elapsed, done, total));
  emit(text, true);
}

void ProgressLine::note(const std::string& text) { emit(label_ + ": " + text, false); }

void ProgressLine::finish() {
  if (on_ && open_line_) {
    std::fprintf(out_, "\n");
    std::fflush(out_);
  }
  open_line_ = false;
}

void installStopHandler() {
  if (g_installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

bool stopRequested() { return g_stop.load(std::memory_order_relaxed) != 0; }

int stopSignal() {
  const int s = g_stop.load();
  return s > 0 ? s : 0;
}

void requestStop(int signal) {
  int expected = 0;
  g_stop.compare_exchange_strong(expected, signal > 0 ? signal : -1);
}

void clearStop() { g_stop.store(0); }

int stopExitCode() { return 128 + (stopSignal() > 0 ? stopSignal() : SIGINT); }

}  // namespace hoptune::common
