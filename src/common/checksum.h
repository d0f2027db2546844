#pragma once
/// @file
/// The two small hashes of the robot-side files and frames, written here
/// from their published definitions (no third-party code):
///
///  - FNV-1a, 64 bit (Fowler, Noll and Vo; offset basis 14695981039346656037,
///    prime 1099511628211): the checksum of a hardware parameter file. It
///    detects accidental edits and corruption; it is not a signature, anyone
///    can recompute it.
///  - CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, initial value and
///    final XOR 0xFFFFFFFF; check value CRC("123456789") = 0xCBF43926): the
///    integrity check of each UDP frame. It detects every error burst of up
///    to 32 bits, in particular every corrupted byte.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hoptune::common {

/// FNV-1a 64 of `size` bytes at `data`.
std::uint64_t fnv1a64(const void* data, std::size_t size);
/// FNV-1a 64 of the bytes of `text`.
std::uint64_t fnv1a64(std::string_view text);

/// CRC-32 (IEEE 802.3) of `size` bytes at `data`. Never allocates.
std::uint32_t crc32(const void* data, std::size_t size);

/// `value` as 16 lowercase hexadecimal digits.
std::string toHex64(std::uint64_t value);

}  // namespace hoptune::common
