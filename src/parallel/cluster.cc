#include "parallel/cluster.h"

#include <fcntl.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <list>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#ifdef HOPTUNE_WITH_MPI
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

#include "parallel/byte_codec.h"

namespace hoptune::parallel {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDefaultTimeout = 60.0;     // [s] silence that ends a run
constexpr double kTimeoutMin = 1.0;          // [s] below the heartbeat's jitter on a loaded node
constexpr double kTimeoutMax = 86400.0;      // [s] a day
constexpr auto kHeartbeatPeriod = std::chrono::milliseconds(500);
// Polling interval of every wait: short against a task (seconds), long
// enough that a waiting rank costs well under 1 % of a core (Open MPI's
// blocking calls spin, which would steal the core of an oversubscribed
// rank still computing).
constexpr auto kPollInterval = std::chrono::microseconds(500);

/// Process-wide state of the run.
struct Cluster {
  bool started = false;  ///< MPI_Init_thread was called by start().
  int rank = 0;
  int size = 1;
  double timeout = kDefaultTimeout;
  std::string note;
  int error_fd = STDERR_FILENO;  ///< The stderr the user sees.
  std::atomic<bool> in_batch{false};
  int batch_id = 0;
  std::vector<long> tasks_by_rank;  ///< Of the distributed batches.
};

Cluster& cluster() {
  static Cluster c;
  return c;
}

/// Reads HOPTUNE_RANK_TIMEOUT [s]; throws for a value that is not a number
/// in [kTimeoutMin, kTimeoutMax].
double readTimeout() {
  const char* v = std::getenv("HOPTUNE_RANK_TIMEOUT");
  if (!v || !*v) return kDefaultTimeout;
  char* end = nullptr;
  const double t = std::strtod(v, &end);
  if (end == v || *end != '\0' || !(t >= kTimeoutMin && t <= kTimeoutMax))
    throw std::runtime_error("HOPTUNE_RANK_TIMEOUT=" + std::string(v) +
                             ": not a timeout in seconds; valid range [1, 86400]");
  return t;
}

void writeError(const std::string& text) {
  const std::string line = text + "\n";
  ssize_t left = static_cast<ssize_t>(line.size());
  const char* p = line.data();
  while (left > 0) {
    const ssize_t n = ::write(cluster().error_fd, p, static_cast<size_t>(left));
    if (n <= 0) break;
    p += n;
    left -= n;
  }
}

/// The local batch: the tasks on this process's threads, `arrived` under a lock.
BatchResult localBatch(int count, const Batch& batch) {
  BatchResult out;
  out.results.resize(static_cast<std::size_t>(std::max(count, 0)));
  out.ranks.assign(out.results.size(), cluster().rank);
  std::mutex m;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < count; ++i) {
    std::string r = batch.run(i);
    std::lock_guard<std::mutex> lock(m);
    out.results[static_cast<std::size_t>(i)] = std::move(r);
    if (batch.arrived) batch.arrived(i, out.results[static_cast<std::size_t>(i)], cluster().rank);
  }
  return out;
}

#ifdef HOPTUNE_WITH_MPI

// Message tags. A worker's requests carry the batch number, so that a rank
// that took another path through the program is caught, not answered.
constexpr int kTagHeartbeat = 1;
constexpr int kTagAsk = 2;       // worker → 0: [batch, slot, finished index or −1, its result]
constexpr int kTagDone = 3;      // worker → 0: [batch]: every slot of the worker is idle
constexpr int kTagResults = 4;   // 0 → worker: [batch, count, (rank, result) × count]
constexpr int kTagBytes = 5;     // 0 → worker: broadcastFromRoot
constexpr int kTagBye = 6;       // both ways: finish()
constexpr int kTagGive = 100;    // 0 → worker, + slot: [batch, index or −1]

/// Every MPI call of a rank is made under this lock (MPI_THREAD_SERIALIZED).
std::mutex& mpiLock() {
  static std::mutex m;
  return m;
}

/// When each rank was last heard from (under mpiLock).
std::vector<Clock::time_point>& lastHeard() {
  static std::vector<Clock::time_point> t;
  return t;
}

void checkMpi(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  abortRun(std::string("MPI error in ") + call + ": " + std::string(text, len), kFaultExitCode);
}

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// How long rank `r` has been silent in a wait that began at `began`
/// (under mpiLock): the time this rank was not listening does not count,
/// since what `r` sent then is only read now.
double silence(int r, Clock::time_point began) {
  return secondsSince(std::max(lastHeard()[static_cast<std::size_t>(r)], began));
}

/// Sends in flight, kept with their buffers until MPI says they are done
/// (under mpiLock).
struct Outbox {
  struct Pending {
    MPI_Request request;
    std::string bytes;
  };
  std::list<Pending> pending;

  /// Posts `bytes` to `dest` (under mpiLock).
  void post(int dest, int tag, std::string bytes) {
    pending.push_back({MPI_REQUEST_NULL, std::move(bytes)});
    Pending& p = pending.back();
    checkMpi(MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, dest, tag,
                       MPI_COMM_WORLD, &p.request),
             "MPI_Isend");
  }
  /// Forgets the completed sends (under mpiLock).
  void sweep() {
    for (auto it = pending.begin(); it != pending.end();) {
      int done = 0;
      checkMpi(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      it = done ? pending.erase(it) : std::next(it);
    }
  }
};

Outbox& outbox() {
  static Outbox o;
  return o;
}

/// Receives the message `status` announced (under mpiLock) and notes its sender.
std::string receive(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Status st;
  checkMpi(MPI_Recv(bytes.data(), n, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
                    &st),
           "MPI_Recv");
  lastHeard()[static_cast<std::size_t>(probed.MPI_SOURCE)] = Clock::now();
  return bytes;
}

/// Receives every heartbeat that has arrived (under mpiLock).
void drainHeartbeats() {
  while (true) {
    int flag = 0;
    MPI_Status st;
    checkMpi(MPI_Iprobe(MPI_ANY_SOURCE, kTagHeartbeat, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (!flag) return;
    receive(st);
  }
}

/// The fault message of a rank silent for `silent` seconds.
std::string silentRank(int r, double silent, const std::string& during) {
  char b[160];
  std::snprintf(b, sizeof b, "rank %d stopped answering (nothing heard for %.1f s; the rank timeout "
                "HOPTUNE_RANK_TIMEOUT is %.0f s)", r, silent, cluster().timeout);
  std::string m = std::string(b) + " " + during;
  if (!cluster().note.empty()) m += "; " + cluster().note;
  return m;
}

/// Sends `bytes` to `dest` and waits until it is sent, watching `dest`.
void sendAndWait(int dest, int tag, const std::string& bytes, const std::string& during) {
  const Clock::time_point began = Clock::now();
  MPI_Request request = MPI_REQUEST_NULL;
  {
    std::lock_guard<std::mutex> lock(mpiLock());
    checkMpi(MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag,
                       MPI_COMM_WORLD, &request),
             "MPI_Isend");
  }
  while (true) {
    double silent = 0;
    {
      std::lock_guard<std::mutex> lock(mpiLock());
      int done = 0;
      checkMpi(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      if (done) return;
      drainHeartbeats();
      silent = silence(dest, began);
    }
    if (silent > cluster().timeout) abortRun(silentRank(dest, silent, during), kFaultExitCode);
    std::this_thread::sleep_for(kPollInterval);
  }
}

/// Waits for the message with `tag` from rank 0 (a rank other than 0).
std::string awaitFromRoot(int tag, const std::string& during) {
  const Clock::time_point began = Clock::now();
  while (true) {
    double silent = 0;
    {
      std::lock_guard<std::mutex> lock(mpiLock());
      drainHeartbeats();
      int flag = 0;
      MPI_Status st;
      checkMpi(MPI_Iprobe(0, tag, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
      if (flag) return receive(st);
      silent = silence(0, began);
    }
    if (silent > cluster().timeout) abortRun(silentRank(0, silent, during), kFaultExitCode);
    std::this_thread::sleep_for(kPollInterval);
  }
}

/// The heartbeat of this rank: rank 0 to every other rank, the others to
/// rank 0, every kHeartbeatPeriod.
class Heartbeat {
 public:
  void start() { thread_ = std::thread([this] { loop(); }); }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void loop() {
    const Cluster& c = cluster();
    std::unique_lock<std::mutex> lock(m_);
    while (!stop_) {
      {
        std::lock_guard<std::mutex> mpi(mpiLock());
        outbox().sweep();
        if (c.rank == 0)
          for (int r = 1; r < c.size; ++r) outbox().post(r, kTagHeartbeat, "h");
        else
          outbox().post(0, kTagHeartbeat, "h");
      }
      cv_.wait_for(lock, kHeartbeatPeriod, [this] { return stop_; });
    }
  }

  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
};

Heartbeat& heartbeat() {
  static Heartbeat h;
  return h;
}

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

/// Rank 0's side of one batch: its own threads take tasks from the same
/// queue the other ranks draw from; a dispatcher thread answers them.
class RootBatch {
 public:
  RootBatch(int count, const Batch& batch, int id)
      : count_(count), batch_(batch), id_(id), have_(static_cast<std::size_t>(count), false),
        held_(static_cast<std::size_t>(cluster().size)) {
    out_.results.resize(static_cast<std::size_t>(count));
    out_.ranks.assign(static_cast<std::size_t>(count), -1);
    trace_ = std::getenv("HOPTUNE_MPI_TRACE") != nullptr;
  }

  BatchResult run() {
    {
      std::lock_guard<std::mutex> lock(mpiLock());
      // Nobody listened between batches: count silence from now on.
      for (auto& t : lastHeard()) t = Clock::now();
    }
    std::thread dispatcher([this] { dispatch(); });
#pragma omp parallel
    {
      for (int i = take(); i >= 0; i = take()) store(i, runTask(batch_, i), 0);
    }
    dispatcher.join();
    ByteWriter w;
    w.i32(id_);
    w.i32(count_);
    for (int i = 0; i < count_; ++i) {
      w.i32(out_.ranks[static_cast<std::size_t>(i)]);
      w.str(out_.results[static_cast<std::size_t>(i)]);
    }
    const std::string all = w.take();
    for (int r = 1; r < cluster().size; ++r)
      sendAndWait(r, kTagResults, all, "while it was sent the results of the " + batch_.what);
    return std::move(out_);
  }

  static std::string runTask(const Batch& batch, int i) {
    try {
      return batch.run(i);
    } catch (const std::exception& e) {
      abortRun("rank " + std::to_string(cluster().rank) + ": " + batch.what + ": " +
                   batch.describe(i) + " threw: " + e.what(),
               kFaultExitCode);
    }
  }

 private:
  int take() {
    std::lock_guard<std::mutex> lock(m_);
    return next_ < count_ ? next_++ : -1;
  }

  void store(int i, std::string result, int from) {
    std::lock_guard<std::mutex> lock(m_);
    const auto k = static_cast<std::size_t>(i);
    if (i < 0 || i >= count_ || have_[k])
      abortRun("rank " + std::to_string(from) + " returned task " + std::to_string(i) + " of the " +
                   batch_.what + ", which it did not hold (the ranks took different paths "
                   "through the program)",
               kFaultExitCode);
    have_[k] = true;
    ++received_;
    out_.results[k] = std::move(result);
    out_.ranks[k] = from;
    if (trace_)
      std::fprintf(stderr, "hoptune: %s: %s ran on rank %d\n", batch_.what.c_str(),
                   batch_.describe(i).c_str(), from);
    if (!batch_.arrived) return;
    try {
      batch_.arrived(i, out_.results[k], from);
    } catch (const std::exception& e) {
      abortRun(e.what(), 2);
    }
  }

  /// Answers the other ranks until every task is back and every rank idle.
  void dispatch() {
    const int n = cluster().size;
    while (true) {
      bool any = false;
      MPI_Status st;
      std::string msg;
      {
        std::lock_guard<std::mutex> lock(mpiLock());
        outbox().sweep();
        int flag = 0;
        checkMpi(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
        if (flag) {
          any = true;
          msg = receive(st);
        }
      }
      if (any) handle(st.MPI_SOURCE, st.MPI_TAG, msg);
      if (finished()) return;
      checkSilence(n);
      if (!any) std::this_thread::sleep_for(kPollInterval);
    }
  }

  void handle(int from, int tag, const std::string& msg) {
    if (tag == kTagHeartbeat) return;
    try {
      ByteReader r(msg);
      if (r.i32() != id_ || (tag != kTagAsk && tag != kTagDone)) throw ByteCodecError("");
      if (tag == kTagDone) {
        r.finish();
        std::lock_guard<std::mutex> lock(m_);
        idle_.insert(from);
        return;
      }
      const int slot = r.i32();
      const int finished = r.i32();
      std::string result = r.str();
      r.finish();
      if (finished >= 0) {
        {
          std::lock_guard<std::mutex> lock(m_);
          held_[static_cast<std::size_t>(from)].erase(finished);
        }
        store(finished, std::move(result), from);
      }
      const int next = take();
      if (next >= 0) {
        std::lock_guard<std::mutex> lock(m_);
        held_[static_cast<std::size_t>(from)].insert(next);
      }
      ByteWriter w;
      w.i32(id_);
      w.i32(next);
      std::lock_guard<std::mutex> lock(mpiLock());
      outbox().post(from, kTagGive + slot, w.take());
    } catch (const ByteCodecError&) {
      abortRun("rank " + std::to_string(from) + " sent message " + std::to_string(tag) +
                   " that is not part of batch " + std::to_string(id_) + " (the " + batch_.what +
                   "): the ranks took different paths through the program",
               kFaultExitCode);
    }
  }

  bool finished() {
    std::lock_guard<std::mutex> lock(m_);
    return received_ == count_ && static_cast<int>(idle_.size()) == cluster().size - 1;
  }

  void checkSilence(int n) {
    for (int r = 1; r < n; ++r) {
      double silent = 0;
      {
        std::lock_guard<std::mutex> lock(mpiLock());
        silent = secondsSince(lastHeard()[static_cast<std::size_t>(r)]);
      }
      if (silent <= cluster().timeout) continue;
      std::unique_lock<std::mutex> lock(m_);  // no `arrived` (a checkpoint write) in progress
      if (idle_.count(r)) continue;
      std::string held;
      for (int i : held_[static_cast<std::size_t>(r)])
        held += (held.empty() ? "" : "; ") + batch_.describe(i);
      abortRun(silentRank(r, silent,
                          "during the " + batch_.what +
                              (held.empty() ? ", holding no task" : ", holding " + held)),
               kFaultExitCode);
    }
  }

  const int count_;
  const Batch& batch_;
  const int id_;
  bool trace_ = false;
  std::mutex m_;  // the queue, the results, who holds what
  int next_ = 0;
  int received_ = 0;
  std::vector<bool> have_;
  std::vector<std::set<int>> held_;
  std::set<int> idle_;
  BatchResult out_;
};

/// A worker rank's side of one batch: each OpenMP thread asks rank 0 for a
/// task, runs it and returns its result with the next request.
BatchResult workerBatch(int count, const Batch& batch, int id) {
  const std::string during = "during the " + batch.what;
  // Fault injection for the tests (docs/cluster.md): this rank returns every
  // result one byte short, as a damaged message would arrive.
  const char* inject = std::getenv("HOPTUNE_MPI_TRUNCATE_RESULTS_OF_RANK");
  const bool truncates = inject && std::atoi(inject) == cluster().rank;
#pragma omp parallel
  {
    const int slot = omp_get_thread_num();
    int finished = -1;
    std::string result;
    while (true) {
      ByteWriter ask;
      ask.i32(id);
      ask.i32(slot);
      ask.i32(finished);
      ask.str(result);
      sendAndWait(0, kTagAsk, ask.take(), during);
      const std::string give = awaitFromRoot(kTagGive + slot, during);
      int next = -1;
      try {
        ByteReader r(give);
        if (r.i32() != id) throw ByteCodecError("another batch");
        next = r.i32();
        r.finish();
      } catch (const ByteCodecError& e) {
        abortRun("rank 0 answered with a message not of batch " + std::to_string(id) + " (" +
                     e.what() + ")",
                 kFaultExitCode);
      }
      if (next < 0 || next >= count) break;
      finished = next;
      result = RootBatch::runTask(batch, next);
      if (truncates && !result.empty()) result.pop_back();
    }
  }
  ByteWriter done;
  done.i32(id);
  sendAndWait(0, kTagDone, done.take(), during);
  const std::string all = awaitFromRoot(kTagResults, during);
  BatchResult out;
  try {
    ByteReader r(all);
    if (r.i32() != id || r.i32() != count) throw ByteCodecError("another batch");
    for (int i = 0; i < count; ++i) {
      out.ranks.push_back(r.i32());
      out.results.push_back(r.str());
    }
    r.finish();
  } catch (const ByteCodecError& e) {
    abortRun("the results of the " + batch.what + " from rank 0 do not decode (" + e.what() + ")",
             kFaultExitCode);
  }
  return out;
}

#endif  // HOPTUNE_WITH_MPI

}  // namespace

void start(int* argc, char*** argv) {
  Cluster& c = cluster();
  c.timeout = readTimeout();
#ifdef HOPTUNE_WITH_MPI
  if (!launchedByMpi()) return;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init_thread failed");
  c.started = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size);
  if (provided < MPI_THREAD_SERIALIZED)
    abortRun("the MPI library offers thread level " + std::to_string(provided) +
                 "; hoptune needs MPI_THREAD_SERIALIZED",
             kFaultExitCode);
  lastHeard().assign(static_cast<std::size_t>(c.size), Clock::now());
  // The programs a rank starts (git, gnuplot, the hoptune runs `check`
  // repeats) are single processes, not ranks of this job.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) ::unsetenv(v);
  if (c.rank != 0) {
    c.error_fd = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
  }
  if (c.size > 1) heartbeat().start();
#else
  (void)argc;
  (void)argv;
#endif
}

void finish() {
#ifdef HOPTUNE_WITH_MPI
  Cluster& c = cluster();
  if (!c.started) return;
  if (c.size > 1) {
    const std::string during = "while the ranks finished the run";
    if (c.rank == 0) {
      const Clock::time_point began = Clock::now();
      std::set<int> done;
      while (static_cast<int>(done.size()) < c.size - 1) {
        bool any = false;
        MPI_Status st;
        {
          std::lock_guard<std::mutex> lock(mpiLock());
          drainHeartbeats();
          int flag = 0;
          checkMpi(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
          if (flag) {
            receive(st);
            if (st.MPI_TAG == kTagBye) done.insert(st.MPI_SOURCE);
            any = true;
          }
        }
        // A rank still in a batch while this one finished: they took
        // different paths, and neither would ever answer the other.
        if (any && st.MPI_TAG != kTagBye && st.MPI_TAG != kTagHeartbeat)
          abortRun("rank " + std::to_string(st.MPI_SOURCE) + " asked for a task after rank 0 "
                   "finished the run (the ranks took different paths through the program)",
                   kFaultExitCode);
        for (int r = 1; r < c.size && !any; ++r) {
          double silent = 0;
          {
            std::lock_guard<std::mutex> lock(mpiLock());
            silent = silence(r, began);
          }
          if (!done.count(r) && silent > c.timeout)
            abortRun(silentRank(r, silent, during), kFaultExitCode);
        }
        if (!any) std::this_thread::sleep_for(kPollInterval);
      }
      for (int r = 1; r < c.size; ++r) sendAndWait(r, kTagBye, "b", during);
    } else {
      sendAndWait(0, kTagBye, "b", during);
      awaitFromRoot(kTagBye, during);
    }
    heartbeat().stop();
    std::lock_guard<std::mutex> lock(mpiLock());
    drainHeartbeats();
    for (auto& p : outbox().pending) MPI_Cancel(&p.request);
    outbox().pending.clear();
  }
  MPI_Finalize();
  c.started = false;
#endif
}

void abortRun(const std::string& message, int exit_code) {
  const Cluster& c = cluster();
  writeError(c.rank == 0 ? "hoptune: error: " + message
                         : "hoptune: rank " + std::to_string(c.rank) + ": error: " + message);
#ifdef HOPTUNE_WITH_MPI
  if (c.started) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::_Exit(exit_code);
}

int rank() { return cluster().rank; }
int size() { return cluster().size; }
bool distributed() {
  // Outside every OpenMP region, active or not: a test that every rank
  // answers alike whatever its thread count.
  return cluster().size > 1 && !cluster().in_batch.load() && omp_get_level() == 0;
}
double rankTimeout() { return cluster().timeout; }
void setFaultNote(std::string note) { cluster().note = std::move(note); }

std::vector<long> tasksByRank() {
  std::vector<long> t = cluster().tasks_by_rank;
  t.resize(static_cast<std::size_t>(cluster().size));
  return t;
}

bool builtWithMpi() {
#ifdef HOPTUNE_WITH_MPI
  return true;
#else
  return false;
#endif
}

std::string broadcastFromRoot(const std::string& bytes) {
#ifdef HOPTUNE_WITH_MPI
  const Cluster& c = cluster();
  if (c.size == 1) return bytes;
  const std::string during = "while the command's inputs were sent to every rank";
  if (c.rank == 0) {
    for (int r = 1; r < c.size; ++r) sendAndWait(r, kTagBytes, bytes, during);
    return bytes;
  }
  return awaitFromRoot(kTagBytes, during);
#else
  return bytes;
#endif
}

BatchResult runBatch(int count, const Batch& batch) {
  if (!distributed()) return localBatch(count, batch);
#ifdef HOPTUNE_WITH_MPI
  Cluster& c = cluster();
  const int id = ++c.batch_id;
  c.in_batch = true;
  BatchResult out = c.rank == 0 ? RootBatch(count, batch, id).run() : workerBatch(count, batch, id);
  c.in_batch = false;
  c.tasks_by_rank.resize(static_cast<std::size_t>(c.size));
  for (int r : out.ranks)
    if (r >= 0 && r < c.size) ++c.tasks_by_rank[static_cast<std::size_t>(r)];
  return out;
#else
  return localBatch(count, batch);
#endif
}

}  // namespace hoptune::parallel
