#pragma once
/// @file
/// Where the files of a study's results folder are: the folder itself
/// (study_runner.h's layout), or one speed folder `v_<speed>` of a gait
/// library, whose study.yaml is one level up. `hoptune poincare --study`
/// and the Python module's load_study() and stability() find them here.

#include <string>

namespace hoptune::optimize {

/// The study.yaml of the results folder `dir`: its own, or the one a level
/// up. Throws std::runtime_error naming `dir` when there is neither.
std::string resultStudyFile(const std::string& dir);

/// `dir`/best_params.yaml. Throws std::runtime_error when it is missing (a
/// study over several speeds keeps one per speed folder); the message ends
/// "give <speed_folder>", e.g. "--study DIR/v_<speed>" for a command line.
std::string resultBestParams(const std::string& dir,
                             const std::string& speed_folder = "DIR/v_<speed>");

}  // namespace hoptune::optimize
