#pragma once
/// @file
/// Reading a gait library from disk: a results folder of `hoptune study`
/// with several speeds holds one tuned set per desired speed in
/// DIR/v_<speed>/best_params.yaml (the speed with two decimals, as the study
/// names the folders), and study_info.json with the hash of the model it
/// was tuned on. `hoptune sweep --library` runs one of its sets per speed;
/// `hoptune simulate --library` schedules them over a speed profile
/// (controller/gait_schedule.h).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "controller/gait_schedule.h"
#include "sim/model_params.h"

namespace hoptune::sim {

/// Maps a path as given to where the file is (e.g. the source tree).
using PathResolver = std::function<std::string(const std::string&)>;

/// A library as read from its folder.
struct GaitLibraryFiles {
  std::string dir;                  ///< The folder as given.
  std::vector<std::string> files;   ///< Each set's best_params.yaml as given, by speed.
  controller::GaitLibrary library;  ///< Speeds, sets and labels ("v_1.00").
  std::string model_file;           ///< From study_info.json, or empty without one.
  std::string model_hash;           ///< From study_info.json, or empty without one.
};

/// The sub-folder name of a tuned speed: "v_1.00".
std::string libraryFolderName(double speed);

/// The parameter file of the set tuned for exactly `speed` in library `dir`
/// (as given; `resolve` locates it). Throws std::runtime_error, naming
/// `flag` and the folders the library has, if it has none for the speed.
std::string libraryParamsFile(const std::string& dir, double speed, const std::string& flag,
                              const PathResolver& resolve);

/// Reads every v_<speed>/best_params.yaml of `dir` (each set validated, its
/// xdot_d equal to its folder's speed), sorted by speed, then
/// validateGaitLibrary(). Throws std::runtime_error (controller::ParamError
/// for a bad set) naming `flag`, the folder and the file.
GaitLibraryFiles loadGaitLibrary(const std::string& dir, const std::string& flag,
                                 const PathResolver& resolve);

/// A warning when the library's study_info.json (in `dir`) records another
/// model hash than `model`'s, naming both; empty when they agree or there is
/// no study_info.json. `model_file` is the model as given.
std::string libraryModelWarning(const std::string& dir, const ModelParams& model,
                                const std::string& model_file, const PathResolver& resolve);

}  // namespace hoptune::sim
