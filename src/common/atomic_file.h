#pragma once
/// @file
/// Writes a file atomically: the content goes to `path.tmp.<pid>` first and
/// is renamed over `path` only once complete, so a reader (or a crash) never
/// sees a partial file.

#include <string>

namespace hoptune::common {

/// Throws std::runtime_error naming the path if the write or rename fails.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Creates a directory and its parents; throws std::runtime_error on failure.
void makeDirectories(const std::string& path);

}  // namespace hoptune::common
