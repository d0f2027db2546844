#include "parallel/rank_folder.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "parallel/byte_codec.h"
#include "parallel/cluster.h"

namespace hoptune::parallel {
namespace {

namespace fs = std::filesystem;

// What a scratch copy starts with: the files a command reads back from an
// output folder written before it started (a checkpoint to resume; the
// study.yaml, study_info.json, summary.json and best_params.yaml a
// --report-only reads), up to a size that keeps the start fast.
constexpr std::uintmax_t kMirrorMaxBytes = 64u << 20;

bool mirrored(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".json" || ext == ".yaml";
}

/// Rank 0: the folder's mirrored files, as (relative path, contents) pairs.
std::string bundle(const std::string& root) {
  ByteWriter w;
  std::vector<std::pair<std::string, std::string>> files;
  std::error_code ec;
  if (fs::is_directory(root, ec)) {
    for (auto it = fs::recursive_directory_iterator(root, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (!it->is_regular_file(ec) || !mirrored(it->path()) ||
          it->file_size(ec) > kMirrorMaxBytes)
        continue;
      std::ifstream in(it->path(), std::ios::binary);
      std::ostringstream s;
      s << in.rdbuf();
      files.emplace_back(fs::relative(it->path(), root, ec).string(), s.str());
    }
  }
  w.u64(files.size());
  for (const auto& [name, text] : files) {
    w.str(name);
    w.str(text);
  }
  return w.take();
}

/// Another rank: writes the bundle's files under `root`.
void unpack(const std::string& bytes, const fs::path& root) {
  ByteReader r(bytes);
  const std::uint64_t n = r.u64();
  for (std::uint64_t k = 0; k < n; ++k) {
    const fs::path name = r.str();
    const std::string text = r.str();
    if (name.is_absolute() || name.lexically_normal().string().rfind("..", 0) == 0)
      throw ByteCodecError("file " + name.string() + " outside the folder");
    fs::create_directories((root / name).parent_path());
    std::ofstream(root / name, std::ios::binary) << text;
  }
  r.finish();
}

}  // namespace

RankFolder::RankFolder(const std::string& path, bool is_file) : path_(path) {
  if (size() == 1) return;
  const fs::path real(path);
  const std::string sent = broadcastFromRoot(
      rank() == 0 ? bundle(is_file ? std::string() : path) : std::string());
  if (rank() == 0) return;
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/hoptune-rank" +
                      std::to_string(rank()) + "-XXXXXX";
  if (!::mkdtemp(templ.data()))
    throw std::runtime_error("rank " + std::to_string(rank()) + ": cannot make a scratch folder " +
                             templ);
  scratch_ = templ;
  const fs::path copy = fs::path(scratch_) / (real.filename().empty() ? "out" : real.filename());
  if (is_file) {
    path_ = copy.string();
    return;
  }
  fs::create_directories(copy);
  unpack(sent, copy);
  path_ = copy.string();
}

RankFolder::~RankFolder() {
  if (scratch_.empty()) return;
  std::error_code ec;
  fs::remove_all(scratch_, ec);
}

}  // namespace hoptune::parallel
