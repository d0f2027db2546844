#pragma once
/// @file
/// Writes a file atomically: the content goes to `path.tmp.<pid>` first and
/// is renamed over `path` only once complete, so a reader (or a crash) never
/// sees a partial file.

#include <string>
#include <utility>
#include <vector>

namespace hoptune::common {

/// Throws std::runtime_error naming the path if the write or rename fails.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Writes several files so that they appear together or not at all: every
/// content goes to a temporary beside its target first, and only when all
/// are complete, and no target is a directory, are they renamed into place.
/// On failure the temporaries are removed, the targets are left as they
/// were, and std::runtime_error names the file that failed.
void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& files);

/// Creates a directory and its parents; throws std::runtime_error on failure.
void makeDirectories(const std::string& path);

}  // namespace hoptune::common
