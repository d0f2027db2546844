#pragma once
/// @file
/// Small helpers shared by the fuzz targets of fuzz/: the input as text, a
/// per-process scratch file for the parsers that only read paths, and the
/// one way a target reports a broken property (abort, so that libFuzzer and
/// the replay driver both stop with the input that did it).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace hoptune::fuzz {

/// The fuzzer's bytes as a std::string (NULs and invalid UTF-8 kept).
inline std::string asText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A property of the parser failed on an accepted input: print it and abort.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "hoptune fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// One scratch file per process in $TMPDIR (default /tmp), created once
/// with mkstemp and rewritten for each input; removed at exit.
class ScratchFile {
 public:
  explicit ScratchFile(const char* suffix) {
    const char* dir = std::getenv("TMPDIR");
    std::string templ = std::string(dir && *dir ? dir : "/tmp") + "/hoptune-fuzz-XXXXXX" + suffix;
    const int fd = ::mkstemps(templ.data(), static_cast<int>(std::string(suffix).size()));
    if (fd < 0) finding("cannot create a scratch file in $TMPDIR");
    ::close(fd);
    path_ = templ;
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  ~ScratchFile() { ::unlink(path_.c_str()); }

  /// Replaces the file's content with `size` bytes at `data`.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) finding("cannot write the scratch file " + path_);
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace hoptune::fuzz
