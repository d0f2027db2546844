// The regression driver of fuzz/: runs LLVMFuzzerTestOneInput() of the
// target it is linked with on every file named on the command line, a
// directory standing for the regular files under it (recursively, as
// libFuzzer reads a corpus) in name order. Built by the
// normal (gcc) build without libFuzzer, so CTest replays the committed
// corpus on every test run. A crash or a broken property aborts, and the
// last "replay:" line names the input.
//
// Like libFuzzer's -timeout and -rss_limit_mb, each input gets 10 s
// (SIGALRM ends the process) and, without ASan, the process 1 GiB of
// address space (an allocation beyond it throws std::bad_alloc), so that an
// input that makes a parser allocate without end fails the test quickly
// instead of taking the shared machine's memory.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::filesystem::path> inputsOf(const std::filesystem::path& arg) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(arg)) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(arg))
      if (entry.is_regular_file()) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(arg);
  }
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE|DIR...\n", argv[0]);
    return 2;
  }
#if !defined(__SANITIZE_ADDRESS__)
  const rlimit limit{rlim_t{1} << 30, rlim_t{1} << 30};
  setrlimit(RLIMIT_AS, &limit);
#endif
  std::size_t count = 0;
  for (int i = 1; i < argc; ++i) {
    for (const auto& path : inputsOf(argv[i])) {
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "replay: cannot read %s\n", path.c_str());
        return 1;
      }
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::printf("replay: %s (%zu bytes)\n", path.c_str(), bytes.size());
      std::fflush(stdout);
      alarm(10);
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      alarm(0);
      ++count;
    }
  }
  std::printf("replay: %zu inputs, no finding\n", count);
  return count > 0 ? 0 : 1;
}
