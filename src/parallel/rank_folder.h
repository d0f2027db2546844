#pragma once
/// @file
/// Where a rank writes (cluster.h): rank 0 writes the command's real output
/// folder; every other rank runs the same command into a private scratch
/// copy of it, so that the ranks never write the same file. The copy starts
/// with the folder's JSON and YAML files (checkpoint.json, study.yaml,
/// summary.json, best_params.yaml, ...) as rank 0 sees them, sent from rank
/// 0, so that a resumed or re-reported run takes the same decisions on
/// every rank even when the folder is not on a shared file system. The
/// scratch copy is removed when the object goes (a run aborted by a fault
/// leaves it in $TMPDIR).

#include <string>

namespace hoptune::parallel {

class RankFolder {
 public:
  /// For `path` (a folder, or a file when `is_file`): on rank 0 (or
  /// without MPI) `path` itself; on another rank a scratch copy. Every rank
  /// must construct it at the same point. Throws std::runtime_error when
  /// the scratch folder cannot be made.
  explicit RankFolder(const std::string& path, bool is_file = false);
  ~RankFolder();
  RankFolder(const RankFolder&) = delete;
  RankFolder& operator=(const RankFolder&) = delete;

  /// The path this rank writes.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string scratch_;  ///< Removed by the destructor; empty on rank 0.
};

}  // namespace hoptune::parallel
