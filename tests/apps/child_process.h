#pragma once
/// @file
/// Runs the project's programs from the tests: a finished run with its exit
/// code and output, or a running child (hoptune-controller serving UDP)
/// whose stdout lines can be read and which is stopped with SIGTERM. Every
/// child is killed and reaped by the destructor at the latest, so a failing
/// test never leaves a process behind.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

extern char** environ;

namespace hoptune::apps::test {

/// A scratch path unique to this process.
inline std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "hoptune_apps_test_" + std::to_string(::getpid()) + "_" + name;
}

#ifdef HOPTUNE_SOURCE_DIR
/// A file of the source tree, e.g. inTree("studies/fsm_baseline.yaml").
inline std::string inTree(const std::string& relative) {
  return std::string(HOPTUNE_SOURCE_DIR) + "/" + relative;
}
#endif

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<char*> argvOf(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

// Waits for `pid` at most `timeout_s`, then kills it; returns the exit code
// (128 + signal for a killed child).
inline int waitFor(pid_t pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0) return -1;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `args` to completion (killed after `timeout_s`).
inline ProcessResult runProcess(const std::vector<std::string>& args, double timeout_s = 60.0) {
  const std::string out_path = tempPath("run.out"), err_path = tempPath("run.err");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv = argvOf(args);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0]);
  ProcessResult result;
  result.exit_code = waitFor(pid, timeout_s);
  result.out = readFile(out_path);
  result.err = readFile(err_path);
  std::remove(out_path.c_str());
  std::remove(err_path.c_str());
  return result;
}

/// Where a running child's stderr goes.
enum class StderrTo {
  kFile,        ///< A file, read by errors().
  kUnreadPipe,  ///< A one-page (4 KiB) pipe that nobody reads: it fills up.
  kFullPipe,    ///< The same pipe, already full before the child starts.
  kClosedPipe,  ///< A pipe whose read end is closed: writes fail (EPIPE).
};

/// A running child with its stdout on a pipe and its stderr in a file (or
/// on a pipe, see StderrTo).
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& args, StderrTo stderr_to = StderrTo::kFile)
      : err_path_(tempPath("child.err")) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    int err_fd = -1;
    if (stderr_to != StderrTo::kFile) err_fd = stderrPipe(stderr_to);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    if (err_fd >= 0) {
      posix_spawn_file_actions_adddup2(&actions, err_fd, STDERR_FILENO);
      posix_spawn_file_actions_addclose(&actions, err_fd);
    } else {
      posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path_.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    std::vector<char*> argv = argvOf(args);
    const int rc = ::posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (err_fd >= 0) ::close(err_fd);
    out_fd_ = fds[0];
    if (rc != 0) {
      ::close(out_fd_);
      throw std::runtime_error("cannot start " + args[0]);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_fd_ >= 0) ::close(out_fd_);
    if (unread_fd_ >= 0) ::close(unread_fd_);
    std::remove(err_path_.c_str());
  }

  /// The next stdout line (without the newline), or "" after `timeout_s`
  /// or at the end of the output.
  std::string readLine(double timeout_s) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      const std::size_t nl = pending_.find('\n');
      if (nl != std::string::npos) {
        std::string line = pending_.substr(0, nl);
        pending_.erase(0, nl + 1);
        output_ += line + "\n";
        return line;
      }
      const double left =
          std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0 || !readSome(static_cast<int>(left * 1000) + 1)) return "";
    }
  }

  /// Sends `signal` to the running child.
  void signal(int signal) {
    if (pid_ > 0) ::kill(pid_, signal);
  }

  /// Waits for the child to end (killing it after `timeout_s`) and collects
  /// the rest of stdout. Returns the exit code.
  int wait(double timeout_s) {
    if (pid_ <= 0) return exit_code_;
    exit_code_ = waitFor(pid_, timeout_s);
    pid_ = -1;
    while (readSome(0)) {
    }
    output_ += pending_;
    pending_.clear();
    return exit_code_;
  }

  /// Sends SIGTERM, waits (killing after `timeout_s`) and collects the rest
  /// of stdout. Returns the exit code.
  int stop(double timeout_s = 10.0) {
    signal(SIGTERM);
    return wait(timeout_s);
  }

  /// Everything read from stdout so far (all of it after stop()).
  const std::string& output() const { return output_; }
  std::string errors() const { return readFile(err_path_); }

 private:
  bool readSome(int timeout_ms) {
    pollfd pfd{out_fd_, POLLIN, 0};
    if (::poll(&pfd, 1, timeout_ms) <= 0) return false;
    char buffer[4096];
    const ssize_t n = ::read(out_fd_, buffer, sizeof buffer);
    if (n <= 0) return false;
    pending_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  // The write end of a pipe for the child's stderr. The read end stays open
  // here, unread (unread_fd_), except for kClosedPipe.
  int stderrPipe(StderrTo mode) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    ::fcntl(fds[1], F_SETPIPE_SZ, 4096);  // the smallest pipe: one page
    if (mode == StderrTo::kFullPipe) {
      // Filled through a non-blocking description of our own, so that the
      // child's stderr is an ordinary blocking pipe.
      const std::string self = "/proc/self/fd/" + std::to_string(fds[1]);
      const int fill = ::open(self.c_str(), O_WRONLY | O_NONBLOCK);
      if (fill < 0) throw std::runtime_error("cannot reopen the pipe");
      const char page[4096] = {};
      while (::write(fill, page, sizeof page) > 0) {
      }
      ::close(fill);
    }
    if (mode == StderrTo::kClosedPipe) {
      ::close(fds[0]);
    } else {
      unread_fd_ = fds[0];
    }
    return fds[1];
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int unread_fd_ = -1;
  int exit_code_ = -1;
  std::string err_path_;
  std::string pending_;
  std::string output_;
};

}  // namespace hoptune::apps::test
