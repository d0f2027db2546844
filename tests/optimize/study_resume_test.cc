// End-to-end test of `hoptune study` checkpoint and resume: a run of the real
// binary is killed with SIGKILL once its checkpoint holds a few evaluations,
// and resumed with --resume; the resumed results must be byte-identical to
// an uninterrupted run in another folder, the resumed run must simulate only
// what the checkpoint did not hold, and a rerun without --resume must refuse
// to touch the checkpoint. `hoptune check` then passes on the results.
//
// HOPTUNE_BINARY is the path of the hoptune executable (CMake passes
// $<TARGET_FILE:hoptune>). The children run in a scratch folder, so that
// SimTK's CMA-ES files (actparcmaes.par, errcmaes.err) stay out of the
// source tree; the binary finds the model and start set through its
// HOPTUNE_SOURCE_DIR fallback.
//
// Simulated time: about 21 s of Kenken (7 candidates of 1.2 s and two
// 1 s acceptance runs per complete run; the killed run does 2-3 of the 7).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study_test_support.h"

#ifndef HOPTUNE_BINARY
#error "HOPTUNE_BINARY must name the hoptune executable"
#endif

namespace hoptune::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::readFile;
using testing::ScratchDir;

// CMA-ES, λ = 3, two generations; 7 candidates are simulated (the 6 of the
// search and the start set, which CMA-ES does not propose).
const char kResumeStudy[] =
    "name: resume-probe\n"
    "parameters:\n"
    "  k_f: {lower: 0.03, upper: 0.12}\n"
    "  theta_b: {lower: 0.1, upper: 0.3}\n"
    "scenario: {duration: 1.2, window: 2}\n"
    "algorithm: {name: cmaes, population: 3, max_evaluations: 6, seed: 2}\n"
    "acceptance: {duration: 1}\n";

// The kill lands once this many evaluations are checkpointed: mid first
// generation, so that the resumed run answers part of a batch from the
// checkpoint and simulates the rest.
constexpr int kKillAfter = 2;

struct Child {
  pid_t pid = -1;
  std::string out, err;  ///< Files holding its stdout and stderr.
};

/// Starts hoptune with `args` in `cwd`, stdout and stderr to files there.
Child spawn(const std::vector<std::string>& args, const std::string& cwd, const std::string& tag) {
  Child c;
  c.out = cwd + "/" + tag + ".stdout";
  c.err = cwd + "/" + tag + ".stderr";
  std::vector<std::string> all = {HOPTUNE_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {  // child: async-signal-safe calls only
    if (chdir(cwd.c_str()) != 0) _exit(126);
    const int o = open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  c.pid = pid;
  return c;
}

int waitFor(const Child& c) {
  int status = 0;
  while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

struct Finished {
  int exit_code = -1;  ///< -1 if it did not exit normally.
  std::string out, err;
};

Finished run(const std::vector<std::string>& args, const std::string& cwd, const std::string& tag) {
  const Child c = spawn(args, cwd, tag);
  const int status = waitFor(c);
  Finished f;
  f.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  f.out = readFile(c.out);
  f.err = readFile(c.err);
  return f;
}

/// Evaluations in a checkpoint file, or -1 if it is missing or unreadable.
int checkpointed(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return -1;
  try {
    const json j = json::parse(readFile(path));
    int n = 0;
    for (const auto& [speed, list] : j.at("speeds").items()) n += static_cast<int>(list.size());
    return n;
  } catch (const std::exception&) {
    return -1;
  }
}

int simulatedEvaluations(const std::string& dir) {
  const json j = json::parse(readFile(dir + "/run_info.json"));
  return j.at("speeds").at(0).at("simulated_evaluations").get<int>();
}

/// Runs hoptune with `args` in `cwd` and kills it with SIGKILL once its
/// checkpoint `cp` holds `evaluations`. (The poll's deadline only turns a
/// run that never checkpoints into a failure instead of a hang.)
void killOnceCheckpointed(const std::vector<std::string>& args, const std::string& cwd,
                          const std::string& tag, const std::string& cp, int evaluations) {
  const Child victim = spawn(args, cwd, tag);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  bool exited_early = false;
  while (checkpointed(cp) < evaluations) {
    int status = 0;
    if (waitpid(victim.pid, &status, WNOHANG) == victim.pid) {
      exited_early = true;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!exited_early) {
    ASSERT_EQ(kill(victim.pid, SIGKILL), 0);
    const int status = waitFor(victim);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the run ended before the kill landed:\n" << readFile(victim.err);
  }
  ASSERT_FALSE(exited_early) << "the run exited before it was killed:\n" << readFile(victim.err);
}

TEST(StudyResumeTest, AKilledRunResumesToTheResultsOfAnUninterruptedRun) {
  ASSERT_TRUE(fs::exists(HOPTUNE_BINARY)) << HOPTUNE_BINARY;
  ScratchDir dir("study-resume");
  const std::string study = dir / "resume.yaml";
  testing::writeFile(study, kResumeStudy);
  // Each results folder sits in a root of its own, which `hoptune check`
  // searches (it does not accept a results folder itself; reported).
  const std::string ref = dir / "uninterrupted/resume-probe", res = dir / "resumed/resume-probe";
  auto studyArgs = [&](const std::string& out) {
    return std::vector<std::string>{"study", study, "--out", out, "--no-stability",
                                    "--threads", "2", "--quiet"};
  };

  // 1. The uninterrupted run.
  const Finished whole = run(studyArgs(ref), dir.path(), "uninterrupted");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const int full = simulatedEvaluations(ref);
  ASSERT_EQ(full, 7) << "6 search candidates and the start set";

  // 2. The same study in another folder, killed with SIGKILL once the
  //    checkpoint holds kKillAfter evaluations.
  const std::string cp = res + "/checkpoint.json";
  ASSERT_NO_FATAL_FAILURE(killOnceCheckpointed(studyArgs(res), dir.path(), "killed", cp, kKillAfter));
  // The checkpoint is whole (written atomically) and holds part of the run;
  // the results were never written.
  const int kept = checkpointed(cp);
  ASSERT_GE(kept, kKillAfter) << readFile(dir / "killed.stderr");
  ASSERT_LT(kept, full) << "the kill came too late to test a resume";
  EXPECT_FALSE(fs::exists(res + "/summary.json"));
  EXPECT_FALSE(fs::exists(res + "/history.csv"));
  const std::string checkpoint_at_kill = readFile(cp);

  // 3. Without --resume (or --fresh), the checkpoint is refused, untouched.
  const Finished refused = run(studyArgs(res), dir.path(), "refused");
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("--resume"), std::string::npos) << refused.err;
  EXPECT_EQ(readFile(cp), checkpoint_at_kill) << "a refused run changed the checkpoint";

  // 4. With --resume: the checkpointed evaluations are answered from the
  //    checkpoint, the rest is simulated, and the results are those of the
  //    uninterrupted run, byte for byte.
  std::vector<std::string> resume_args = studyArgs(res);
  resume_args.push_back("--resume");
  const Finished resumed = run(resume_args, dir.path(), "resumed");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming with " + std::to_string(kept) + " checkpointed evaluations"),
            std::string::npos)
      << resumed.err;
  for (const char* f : {"history.csv", "best_params.yaml", "summary.json", "checkpoint.json",
                        "study.yaml", "study_info.json", "comparison.md", "convergence.dat"}) {
    ASSERT_TRUE(fs::exists(res + "/" + f)) << f;
    EXPECT_EQ(readFile(res + "/" + f), readFile(ref + "/" + f)) << f << " differs after the resume";
  }
  EXPECT_EQ(simulatedEvaluations(res), full - kept)
      << "the resumed run must simulate exactly what the checkpoint lacked";
  EXPECT_LT(simulatedEvaluations(res), full);

  // 5. `hoptune check` passes on the resumed results (acceptance: no fall
  //    in 1 s, and the recorded numbers reproduce).
  const Finished checked = run({"check", dir / "resumed", "--no-stability"}, dir.path(), "check");
  EXPECT_EQ(checked.exit_code, 0) << checked.out << checked.err;
  EXPECT_NE(checked.out.find("check: 1 study folder(s), "), std::string::npos) << checked.out;
  EXPECT_NE(checked.out.find(", 0 failed"), std::string::npos) << checked.out;
}

// Issue 18, finding 7: the study's hash names its model file, not the
// file's contents, so a resume after the model was edited reused the
// evaluations of the old model and recorded the new model's hash.
TEST(StudyResumeTest, AResumeRefusesACheckpointOfAModelThatChangedSince) {
  ASSERT_TRUE(fs::exists(HOPTUNE_BINARY)) << HOPTUNE_BINARY;
  ScratchDir dir("study-resume-model");
  const std::string model = dir / "model.yaml";
  const std::string original = readFile(testing::resolveInSource("studies/models/kenken.yaml"));
  testing::writeFile(model, original);
  const std::string study = dir / "resume.yaml";
  testing::writeFile(study, std::string(kResumeStudy) + "model: " + model + "\n");
  const std::string res = dir / "out/resume-probe", cp = res + "/checkpoint.json";
  const std::vector<std::string> args = {"study", study, "--out", res, "--no-stability",
                                         "--threads", "2", "--quiet"};
  ASSERT_NO_FATAL_FAILURE(killOnceCheckpointed(args, dir.path(), "killed", cp, 1));
  ASSERT_GE(checkpointed(cp), 1);
  const std::string checkpoint_at_kill = readFile(cp);

  // The same path, other contents: the body is 10 g heavier.
  const std::string from = "  mass: 9.66 ", to = "  mass: 9.67 ";
  ASSERT_NE(original.find(from), std::string::npos);
  std::string edited = original;
  edited.replace(edited.find(from), from.size(), to);
  testing::writeFile(model, edited);

  std::vector<std::string> resume = args;
  resume.push_back("--resume");
  const Finished refused = run(resume, dir.path(), "resumed");
  EXPECT_NE(refused.exit_code, 0) << refused.err;
  EXPECT_NE(refused.err.find(cp + ": the model " + model + " changed since the checkpoint"),
            std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("run with --fresh"), std::string::npos) << refused.err;
  EXPECT_EQ(readFile(cp), checkpoint_at_kill) << "a refused resume changed the checkpoint";
  EXPECT_FALSE(fs::exists(res + "/summary.json"));
}

TEST(StudyResumeTest, TheBinaryReportsAStudyFileErrorAndExitsNonZero) {
  // No simulation: the study is refused while loading.
  ScratchDir dir("study-cli-error");
  const std::string study = dir / "bad.yaml";
  testing::writeFile(study, std::string(kResumeStudy) + "colour: red\n");
  const Finished f = run({"study", study, "--out", dir / "out", "--quiet"}, dir.path(), "bad");
  EXPECT_NE(f.exit_code, 0);
  EXPECT_NE(f.err.find(study + ": key 'colour' is unknown"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(dir / "out/checkpoint.json"));
}

}  // namespace
}  // namespace hoptune::optimize
