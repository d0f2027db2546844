#pragma once
/// @file
/// One run on several processes (MPI ranks), bit-identical to one process.
///
/// Model (SPMD): `mpirun -np N hoptune ...` starts N copies of the same
/// program on the same inputs. Every rank runs the whole command: the
/// search, its serial steps and the reports. Only the parallel batches are
/// shared out: a CMA-ES generation's (candidate, scenario) pairs in the
/// candidate evaluator, and the tasks of a Poincaré map pool (Jacobian
/// columns, regression clouds, basin starts). At a batch, rank 0 hands out
/// task indices on request (dynamic load balancing: a fall ends a task
/// early), each rank runs the tasks it got on its own OpenMP threads and
/// returns each result as bytes (byte_codec.h, doubles as raw bits), and
/// when every task is done rank 0 sends all results, in index order, to
/// every rank. Every rank then continues from identical state, so the run
/// is the one-process run whatever N and the thread counts. Only rank 0
/// prints and writes the results (the commands give the other ranks a
/// private scratch folder).
///
/// Faults: every rank sends a heartbeat every half second. A rank that dies
/// or is silent longer than the rank timeout (HOPTUNE_RANK_TIMEOUT, seconds)
/// while a batch waits for it ends the run: rank 0 names the rank, the
/// tasks it held (as the batch's caller describes them) and the fault note
/// (where the checkpoint is), and aborts the job with kFaultExitCode. By
/// default Open MPI's mpirun kills the whole job as soon as one process
/// dies, before rank 0 can say anything; run with
/// `--mca orte_abort_on_non_zero_status 0` to get the message
/// (docs/cluster.md).
///
/// Without MPI (the HOPTUNE_MPI build option off), or a program not started
/// by mpirun, size() is 1, distributed() is false and the callers run their
/// in-process code paths unchanged.

#include <functional>
#include <string>
#include <vector>

namespace hoptune::parallel {

/// The exit code of a run ended by a dead or silent rank.
inline constexpr int kFaultExitCode = 3;

/// Starts MPI if this process was started by an MPI launcher (mpirun,
/// srun), with MPI_THREAD_SERIALIZED: all MPI calls of a rank are made one
/// at a time under one lock. On ranks other than 0, stdout and stderr go to
/// /dev/null (errors still reach the original stderr through abortRun).
/// Reads HOPTUNE_RANK_TIMEOUT. Throws std::runtime_error for a bad
/// timeout value or an MPI library without the thread level.
void start(int* argc, char*** argv);
/// Ends MPI after every rank got here (a no-op when start() did not start it).
void finish();
/// Prints "hoptune: error: <message>" (rank 0) or "hoptune: rank R: error:
/// <message>" (another rank) on the original stderr and ends every rank of
/// the job with `exit_code` (MPI_Abort); without MPI, exits with it.
[[noreturn]] void abortRun(const std::string& message, int exit_code);

/// This process's rank (0 without MPI) and the number of ranks (1 without MPI).
int rank();
int size();
/// Whether a batch started now is shared among several ranks: size() > 1,
/// not inside a task of a distributed batch (a task runs on one rank) and
/// not inside an OpenMP parallel region (which every rank meets alike,
/// whatever its thread count).
bool distributed();
/// Whether this build has MPI support (the HOPTUNE_MPI option).
bool builtWithMpi();
/// The rank timeout [s]: HOPTUNE_RANK_TIMEOUT, default 60.
double rankTimeout();

/// What a fault message adds after naming the rank, e.g. where the
/// checkpoint is and how to resume. Set by the command on every rank.
void setFaultNote(std::string note);

/// Sends `bytes` of rank 0 to every rank; returns them on every rank (the
/// argument is ignored on the others).
std::string broadcastFromRoot(const std::string& bytes);

/// A batch of independent tasks 0 … count−1.
struct Batch {
  /// Runs task i and returns its result as bytes. Called on the rank that
  /// got the task, on one of its OpenMP threads, possibly concurrently; it
  /// must not throw (an exception ends the run naming the task).
  std::function<std::string(int)> run;
  /// Rank 0 only: called once per task as its result arrives, with the
  /// rank that ran it, one call at a time (e.g. to checkpoint a finished
  /// candidate). May be empty.
  std::function<void(int, const std::string&, int)> arrived;
  /// Names task i in a fault message ("candidate 3, scenario v=1.00 m2").
  std::function<std::string(int)> describe;
  /// Names the batch in messages ("evaluations", "Jacobian columns").
  std::string what;
};

/// Every task's result (index order) and the rank that ran it.
struct BatchResult {
  std::vector<std::string> results;
  std::vector<int> ranks;
};

/// How many tasks of the distributed batches so far each rank ran (one
/// entry per rank; the same on every rank). run_info.json records it.
std::vector<long> tasksByRank();

/// Runs `batch` over every rank and returns the same results on every rank.
/// Every rank must call it at the same point of the program with the same
/// `count`. When !distributed() the tasks run on this process's threads.
BatchResult runBatch(int count, const Batch& batch);

}  // namespace hoptune::parallel
