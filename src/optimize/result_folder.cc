#include "optimize/result_folder.h"

#include <filesystem>
#include <stdexcept>

namespace hoptune::optimize {

std::string resultStudyFile(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path path(dir);
  fs::path study_file = path / "study.yaml";
  if (!fs::exists(study_file)) study_file = path.parent_path() / "study.yaml";
  if (!fs::exists(study_file))
    throw std::runtime_error(dir + ": no study.yaml here or one level up (is this a study "
                             "results folder, or a speed folder of one?)");
  return study_file.string();
}

std::string resultBestParams(const std::string& dir, const std::string& speed_folder) {
  const std::filesystem::path best = std::filesystem::path(dir) / "best_params.yaml";
  if (!std::filesystem::exists(best))
    throw std::runtime_error(best.string() + ": missing; a study over several speeds keeps "
                             "one per speed folder: give " + speed_folder);
  return best.string();
}

}  // namespace hoptune::optimize
