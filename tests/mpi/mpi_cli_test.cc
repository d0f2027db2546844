// `mpirun -np N hoptune ...` against one process (issue 20): the same study,
// check and Poincaré analysis give the same files byte for byte; a rank
// killed mid-study ends the run with a message naming the rank and its
// candidate, and `--resume` without MPI reaches the uninterrupted result.
//
// mpirun is started through common/process.h (no shell), oversubscribed on
// the 2 cores of CI and allowed to run as root (Open MPI refuses root
// otherwise), with one OpenMP thread per rank. The ranks of a run and the
// one-process run use the same --threads: stability.json records the
// threads of its last parallel loop, the one thread-dependent number of the
// report (run_info.json, which is not compared, holds the others).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/process.h"

namespace hoptune {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = std::string(HOPTUNE_SOURCE_DIR) + "/tests/mpi/mpi_test_study.yaml";

std::string scratch(const std::string& name) {
  const std::string p =
      ::testing::TempDir() + "hoptune_mpi_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Open MPI's settings for a CI container: root allowed, more ranks than cores.
void setMpiEnvironment() {
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
}

struct Outcome {
  int exit_code = -1;
  std::string err;
};

/// Runs `args` in `dir` (no shell), stderr kept.
Outcome run(const std::vector<std::string>& args, const std::string& dir) {
  const std::string err = dir + "/stderr.txt";
  Outcome r;
  r.exit_code = common::runProgram({args, dir, err, ""});
  r.err = readFile(err);
  fs::remove(err);
  return r;
}

std::vector<std::string> underMpirun(int ranks, std::vector<std::string> args) {
  std::vector<std::string> a = {"mpirun", "-np", std::to_string(ranks), "--oversubscribe"};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

/// Every file under `root` but run_info.json (threads and wall times), by
/// relative path.
std::map<std::string, std::string> filesOf(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().filename() != "run_info.json")
      files[fs::relative(e.path(), root).string()] = readFile(e.path());
  return files;
}

/// Expects the two folders to hold the same files with the same bytes.
void expectSameFiles(const std::string& a, const std::string& b) {
  const auto fa = filesOf(a), fb = filesOf(b);
  ASSERT_FALSE(fa.empty()) << a;
  std::string only_a, only_b, differ;
  for (const auto& [name, bytes] : fa) {
    auto it = fb.find(name);
    if (it == fb.end())
      only_a += " " + name;
    else if (it->second != bytes)
      differ += " " + name;
  }
  for (const auto& [name, bytes] : fb)
    if (!fa.count(name)) only_b += " " + name;
  EXPECT_EQ(only_a, "") << "files only in " << a;
  EXPECT_EQ(only_b, "") << "files only in " << b;
  EXPECT_EQ(differ, "") << "files that differ between " << a << " and " << b;
}

/// The ranks HOPTUNE_MPI_TRACE's lines say ran tasks ("... ran on rank R").
std::set<int> ranksThatRan(const std::string& err) {
  std::set<int> ranks;
  const std::string key = " ran on rank ";
  for (std::size_t at = err.find(key); at != std::string::npos; at = err.find(key, at + 1))
    ranks.insert(std::atoi(err.c_str() + at + key.size()));
  return ranks;
}

#define SKIP_WITHOUT_MPIRUN()                                                           \
  if (!common::programOnPath("mpirun"))                                                 \
    GTEST_SKIP() << "mpirun is not on PATH (Debian: apt-get install openmpi-bin); the " \
                    "MPI tests need it"

TEST(mpi_cli, AStudyOnThreeRanksWritesTheFilesOfOneProcessByteForByte) {
  SKIP_WITHOUT_MPIRUN();
  setMpiEnvironment();
  const std::string one = scratch("study_one"), three = scratch("study_three");
  const std::vector<std::string> study = {HOPTUNE_BINARY, "study", kStudy, "--out", "out",
                                          "--threads", "1"};
  const Outcome a = run(study, one);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ::setenv("HOPTUNE_MPI_TRACE", "1", 1);
  const Outcome b = run(underMpirun(3, study), three);
  ::unsetenv("HOPTUNE_MPI_TRACE");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.err.find("1 thread(s) on each of 3 MPI ranks"), std::string::npos) << b.err;
  // The batches really were shared: tasks ran on more than one rank, both
  // evaluations and map-pool tasks of the stability report.
  EXPECT_GE(ranksThatRan(b.err).size(), 2u) << b.err;
  EXPECT_NE(b.err.find("evaluations: candidate"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("ran on rank"), std::string::npos) << b.err;
  expectSameFiles(one + "/out", three + "/out");
  EXPECT_TRUE(fs::exists(three + "/out/stability/stability.json"));
  // run_info.json says which rank ran how many tasks: the ones the trace named.
  const auto info = nlohmann::json::parse(readFile(three + "/out/run_info.json"));
  ASSERT_EQ(info.at("mpi_ranks").get<int>(), 3);
  const auto per_rank = info.at("mpi_tasks_per_rank").get<std::vector<long>>();
  ASSERT_EQ(per_rank.size(), 3u);
  std::size_t busy = 0;
  for (long n : per_rank) busy += n > 0;
  EXPECT_EQ(busy, ranksThatRan(b.err).size());
}

/// The pid of rank `rank` of the hoptune job running in folder `dir`.
pid_t findRank(int rank, const std::string& dir) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = readFile(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    std::error_code ec;
    if (cmd.find(HOPTUNE_BINARY) != 0 ||
        !fs::equivalent(fs::read_symlink(e.path() / "cwd", ec), dir, ec))
      continue;
    std::string env = readFile(e.path() / "environ");
    if (env.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
        std::string::npos)
      return static_cast<pid_t>(std::stoi(name));
  }
  return -1;
}

/// Evaluations in a checkpoint file (0 while it does not exist or is being replaced).
int checkpointed(const std::string& path) {
  try {
    const auto j = nlohmann::json::parse(readFile(path));
    int n = 0;
    for (const auto& [_, list] : j.at("speeds").items()) n += static_cast<int>(list.size());
    return n;
  } catch (const std::exception&) {
    return 0;
  }
}

TEST(mpi_cli, ARankKilledMidStudyEndsTheRunNamingItAndResumeWithoutMpiReachesTheSameResult) {
  SKIP_WITHOUT_MPIRUN();
  setMpiEnvironment();
  const std::string one = scratch("kill_one"), killed = scratch("kill_three");
  const std::vector<std::string> study = {HOPTUNE_BINARY, "study", kStudy, "--out", "out",
                                          "--threads", "1"};
  const Outcome a = run(study, one);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  // Open MPI would end the whole job as soon as the rank dies, before rank
  // 0 can name it: keep the job, and notice the silence after 5 s (heartbeats
  // come every 0.5 s: a loaded CI machine does not delay one that long).
  ::setenv("OMPI_MCA_orte_abort_on_non_zero_status", "0", 1);
  ::setenv("HOPTUNE_RANK_TIMEOUT", "5", 1);
  Outcome b;
  std::thread job([&] { b = run(underMpirun(3, study), killed); });
  // Mid-study: the first candidate is checkpointed, the first generation
  // (12 pairs on 3 ranks) still runs.
  const std::string checkpoint = killed + "/out/checkpoint.json";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (checkpointed(checkpoint) < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const pid_t victim = findRank(2, killed);
  const int before = checkpointed(checkpoint);
  if (victim > 0) ::kill(victim, SIGKILL);
  job.join();
  ::unsetenv("OMPI_MCA_orte_abort_on_non_zero_status");
  ::unsetenv("HOPTUNE_RANK_TIMEOUT");
  ASSERT_GT(victim, 0) << "rank 2 not found; " << b.err;
  ASSERT_GE(before, 1);
  EXPECT_NE(b.exit_code, 0) << b.err;
  EXPECT_NE(b.err.find("rank 2 stopped answering"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("holding candidate"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("checkpoint.json"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("--resume"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(killed + "/out/summary.json"));  // the run did not finish
  const int kept = checkpointed(checkpoint);
  EXPECT_GE(kept, before);
  // Resumed in one process, without MPI: the uninterrupted run's files.
  std::vector<std::string> resume = study;
  resume.push_back("--resume");
  const Outcome c = run(resume, killed);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.err.find("resuming with " + std::to_string(kept) + " checkpointed evaluations"),
            std::string::npos)
      << c.err;
  expectSameFiles(one + "/out", killed + "/out");
}

TEST(mpi_cli, AMalformedResultFromARankIsScoredFailedWithItsReasonOnEveryRank) {
  SKIP_WITHOUT_MPIRUN();
  setMpiEnvironment();
  const std::string dir = scratch("malformed");
  // Rank 1 returns every result one byte short (the test's fault injection).
  ::setenv("HOPTUNE_MPI_TRUNCATE_RESULTS_OF_RANK", "1", 1);
  ::setenv("HOPTUNE_MPI_TRACE", "1", 1);
  const Outcome r = run(underMpirun(2, {HOPTUNE_BINARY, "study", kStudy, "--out", "out",
                                        "--threads", "1", "--no-stability"}),
                        dir);
  ::unsetenv("HOPTUNE_MPI_TRUNCATE_RESULTS_OF_RANK");
  ::unsetenv("HOPTUNE_MPI_TRACE");
  // The run ends normally: every rank scored the damaged pairs alike.
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(ranksThatRan(r.err).count(1)) << r.err;  // rank 1 did evaluate
  const std::string history = readFile(dir + "/out/history.csv");
  EXPECT_NE(history.find("the result from rank 1 is malformed (message truncated"),
            std::string::npos)
      << history;
  const auto summary = nlohmann::json::parse(readFile(dir + "/out/summary.json"));
  EXPECT_GT(summary.at("failed_evaluations").get<int>(), 0) << summary.dump(2);
}

TEST(mpi_cli, ACommandThatIsNotSharedOutIsRefusedUnderMpirunBeforeItWritesAnything) {
  SKIP_WITHOUT_MPIRUN();
  setMpiEnvironment();
  const std::string dir = scratch("refused");
  const Outcome r = run(underMpirun(2, {HOPTUNE_BINARY, "simulate", "--duration", "0.1", "--out",
                                        "sim"}),
                        dir);
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("'simulate' does not run under mpirun (2 ranks): only study, check and "
                       "poincare do"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/sim"));
}

TEST(mpi_cli, AReportOnlyOnTwoRanksReadsRankZerosFolderAndRewritesTheSameReports) {
  SKIP_WITHOUT_MPIRUN();
  setMpiEnvironment();
  const std::string dir = scratch("report_only");
  const std::vector<std::string> study = {HOPTUNE_BINARY, "study", kStudy, "--out", "out",
                                          "--threads", "1"};
  const Outcome a = run(study, dir);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  fs::copy(dir + "/out", dir + "/one", fs::copy_options::recursive);
  fs::copy(dir + "/out", dir + "/two", fs::copy_options::recursive);
  // Rank 1 sees the folder only through what rank 0 sends it (its scratch
  // copy): without study.yaml and summary.json it would refuse the re-report.
  auto reReport = [&](const std::string& folder) {
    return std::vector<std::string>{HOPTUNE_BINARY, "study", kStudy,  "--out", folder,
                                    "--threads",    "1",     "--report-only"};
  };
  const Outcome one = run(reReport("one"), dir);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const Outcome two = run(underMpirun(2, reReport("two")), dir);
  ASSERT_EQ(two.exit_code, 0) << two.err;
  expectSameFiles(dir + "/one", dir + "/two");
}

TEST(mpi_cli, CheckOnTwoRanksGivesTheTableOfOneProcess) {
  SKIP_WITHOUT_MPIRUN();
  setMpiEnvironment();
  const std::string dir = scratch("check");
  const Outcome s = run({HOPTUNE_BINARY, "study", kStudy, "--out", "out", "--threads", "2"}, dir);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const Outcome a = run({HOPTUNE_BINARY, "check", "out", "--report", "one.md"}, dir);
  const Outcome b = run(underMpirun(2, {HOPTUNE_BINARY, "check", "out", "--report", "two.md"}), dir);
  EXPECT_TRUE(a.exit_code == 0 || a.exit_code == 1) << a.err;  // pass, or a check failed
  EXPECT_EQ(b.exit_code, a.exit_code) << b.err;
  const std::string one = readFile(dir + "/one.md"), two = readFile(dir + "/two.md");
  ASSERT_NE(one.find("| "), std::string::npos) << one;
  EXPECT_EQ(two, one);
  EXPECT_NE(one.find("spectral radius"), std::string::npos) << one;  // the stability rows ran
  EXPECT_NE(one.find("| ok | mpi_test | 1.00 | reproduces: mean_speed"), std::string::npos) << one;
}

TEST(mpi_cli, PoincareOnThreeRanksWritesTheReportOfOneProcess) {
  SKIP_WITHOUT_MPIRUN();
  setMpiEnvironment();
  const std::string one = scratch("poincare_one"), three = scratch("poincare_three");
  // The regression analysis: its clouds and ladders are map-pool batches.
  const std::vector<std::string> poincare = {
      HOPTUNE_BINARY, "poincare", "--params",
      std::string(HOPTUNE_SOURCE_DIR) + "/studies/tuning/starts/period_one_1ms.yaml", "--speed",
      "1.0", "--settle", "6", "--orbit", "2", "--method", "regression", "--regression-pairs", "6",
      "--regression-strides", "1", "--accuracy", "1e-6", "--regression-amplitude", "0.2",
      "--regression-pairs-undecided", "0", "--threads", "1", "--out", "out"};
  const Outcome a = run(poincare, one);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const Outcome b = run(underMpirun(3, poincare), three);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  expectSameFiles(one + "/out", three + "/out");
}

}  // namespace
}  // namespace hoptune
