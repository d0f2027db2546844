#include "parallel/byte_codec.h"

#include <cstring>
#include <limits>

namespace hoptune::parallel {

void ByteWriter::u64(std::uint64_t v) {
  char b[8];
  for (int k = 0; k < 8; ++k) b[k] = static_cast<char>((v >> (8 * k)) & 0xff);
  bytes_.append(b, 8);
}

void ByteWriter::f64(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}

void ByteWriter::str(const std::string& s) {
  u64(s.size());
  bytes_ += s;
}

void ByteWriter::f64s(const std::vector<double>& v) {
  u64(v.size());
  for (double x : v) f64(x);
}

std::uint64_t ByteReader::u64() {
  if (bytes_.size() - at_ < 8)
    throw ByteCodecError("message truncated at byte " + std::to_string(at_) + " of " +
                         std::to_string(bytes_.size()));
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[at_ + k])) << (8 * k);
  at_ += 8;
  return v;
}

std::int32_t ByteReader::i32() {
  const auto v = static_cast<std::int64_t>(u64());
  if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
    throw ByteCodecError("integer " + std::to_string(v) + " out of range");
  return static_cast<std::int32_t>(v);
}

bool ByteReader::boolean() {
  const std::uint64_t v = u64();
  if (v > 1) throw ByteCodecError("boolean " + std::to_string(v) + " is neither 0 nor 1");
  return v == 1;
}

double ByteReader::f64() {
  const std::uint64_t bits = u64();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

std::string ByteReader::str() {
  const std::uint64_t n = u64();
  if (n > bytes_.size() - at_)
    throw ByteCodecError("string of " + std::to_string(n) + " bytes past the end of the message");
  std::string s = bytes_.substr(at_, n);
  at_ += n;
  return s;
}

std::vector<double> ByteReader::f64s() {
  const std::uint64_t n = u64();
  if (n > (bytes_.size() - at_) / 8)
    throw ByteCodecError("array of " + std::to_string(n) + " numbers past the end of the message");
  std::vector<double> v(n);
  for (double& x : v) x = f64();
  return v;
}

void ByteReader::finish() const {
  if (at_ != bytes_.size())
    throw ByteCodecError(std::to_string(bytes_.size() - at_) + " unexpected bytes after the message");
}

}  // namespace hoptune::parallel
