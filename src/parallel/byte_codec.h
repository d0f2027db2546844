#pragma once
/// @file
/// Lossless byte encoding of the values a distributed batch sends between
/// ranks (cluster.h): every double as its 8 raw bytes (NaN payloads and
/// signed zeros included), integers as fixed-width little-endian words, a
/// string as its length and its bytes. The ranks of one run are copies of
/// one binary, so the layout only has to agree with itself.
///
/// A reader refuses a truncated or overlong message with ByteCodecError
/// instead of reading past its end: a malformed result becomes a failed
/// task with that reason, never a crash.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace hoptune::parallel {

/// A message that does not decode (too short, a length past its end, bytes
/// left over).
class ByteCodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Appends values to a byte string.
class ByteWriter {
 public:
  void u64(std::uint64_t v);
  void i32(std::int32_t v) { u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))); }
  void boolean(bool v) { u64(v ? 1 : 0); }
  /// The exact bits of `v`.
  void f64(double v);
  void str(const std::string& s);
  void f64s(const std::vector<double>& v);

  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads values back in the order they were written.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  std::uint64_t u64();
  std::int32_t i32();
  bool boolean();
  double f64();
  std::string str();
  std::vector<double> f64s();
  /// Throws ByteCodecError unless every byte was read.
  void finish() const;

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

}  // namespace hoptune::parallel
