#include "common/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hoptune::common {

namespace {

// A temporary name beside `path`, unique per process and per call, so that
// threads never share one.
std::string temporaryFor(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

// Writes `content` to `tmp` whole, or removes it and throws naming `path`.
void writeTemporary(const std::string& tmp, const std::string& path, const std::string& content) {
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
}

}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = temporaryFor(path);
  writeTemporary(tmp, path, content);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries;
  const auto removeTemporaries = [&] {
    for (const auto& tmp : temporaries) std::remove(tmp.c_str());
  };
  try {
    for (const auto& [path, content] : files) {
      if (std::filesystem::is_directory(path))
        throw std::runtime_error(path + ": is a directory, not a file that can be replaced");
      temporaries.push_back(temporaryFor(path));
      writeTemporary(temporaries.back(), path, content);
    }
  } catch (...) {
    removeTemporaries();
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (std::rename(temporaries[i].c_str(), files[i].first.c_str()) != 0) {
      for (std::size_t k = i; k < files.size(); ++k) std::remove(temporaries[k].c_str());
      throw std::runtime_error(files[i].first + ": cannot rename the temporary file into place");
    }
  }
}

void makeDirectories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot create directory: " + ec.message());
}

}  // namespace hoptune::common
