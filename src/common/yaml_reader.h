#pragma once
/// @file
/// The one strict reader of hoptune's YAML inputs (model, FSM parameters,
/// scenario, study and hardware files), so that every kind follows the same
/// rules:
///
///  - size: a file over kMaxInputFileBytes, or anything that is not a
///    regular file (a FIFO, /dev/zero), is refused before it is parsed;
///  - one document: a second `---` document is refused, not ignored;
///  - keys: plain strings, each at most once in its map; a key the reader
///    did not ask for is refused by finish(), which lists the valid keys;
///  - numbers: one grammar, a plain (unquoted) scalar that parseExact()
///    reads whole (decimal, optional sign and exponent; "inf", ".inf",
///    "-inf", "-.inf"), so '0.1', 0x10, +-0.1 and 1,5 are refused;
///  - errors: InputError, whose message names the file, the key path, the
///    value and the valid range: `<file>: key '<a.b[2]>' = <value> is
///    outside the valid range [lo, hi]`.

#include <cstddef>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/field.h"

namespace hoptune::common {

/// The largest input file read whole [bytes]: 1 MiB, far above any real
/// model, parameter, scenario, study or hardware file (a few kB).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 20;

/// An input that cannot be used; what() names the file and the key.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole content of the file at `path`. Throws InputError when it cannot
/// be opened, is not a regular file, or holds more than `max_bytes`.
std::string readInputFile(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

/// Returns `f()`, an InputError from it rethrown as `Error` with the same
/// message: the error type that the callers of one file kind catch
/// (ModelParamError, ParamError, StudyError, ...).
template <class Error, class F>
auto rethrowAs(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw Error(e.what());
  }
}

/// Parses `text` as exactly one YAML document whose top level is a map;
/// `source` names it in errors. Throws InputError for text over
/// kMaxInputFileBytes, invalid YAML, more than one document, or a top level
/// that is not a map.
YAML::Node parseYamlMap(const std::string& text, const std::string& source);

/// True, with `value` set, when `node` is a plain scalar in the number
/// grammar above. Quoted scalars, tags and other text give false.
bool plainNumber(const YAML::Node& node, double& value);

/// The number YamlMap::number reads for "inf": the study files' "no bound".
inline constexpr double kNoBound = 1e300;

/// `v` as an input file writes it: formatExactG's shortest round-trip digits,
/// and ±kNoBound (or beyond) as ±inf.
std::string boundText(double v);

/// A closed range [lo, hi] as "[lo, hi]" with formatExactG's digits and
/// ±1e300 (the study files' "no bound") as ±inf.
std::string rangeText(double lo, double hi);

/// The number `node` holds, in the range of a field record: `range_text`
/// is that range as messages state it (common::rangeText(field, format),
/// unit included). Unlike readNumber, ±inf stay infinite, so an open end at
/// ±inf refuses them. `key` is the full key path in `source`.
double readFieldNumber(const YAML::Node& node, const std::string& source, const std::string& key,
                       double min, double max, Ends ends, const std::string& range_text);

/// Strict reader of one YAML map. Each accessor marks its key as known;
/// finish() then refuses the keys no accessor asked for.
class YamlMap {
 public:
  /// `node` is the map (an undefined node reads as an empty map); `source`
  /// names the file; `path` is this map's key path in it ("" for the top
  /// level). Refuses a node that is not a map, keys that are not plain
  /// strings, and keys given twice.
  YamlMap(YAML::Node node, std::string source, std::string path = "");

  /// Throws InputError "<source>: key '<key>' <what>".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// The key path of `key` in this map ("stability.accuracy").
  std::string full(const std::string& key) const;
  const std::string& source() const { return source_; }

  /// True if the map has `key`.
  bool has(const std::string& key);
  /// The node at `key` (undefined if absent), for lists and nested maps.
  YAML::Node child(const std::string& key);
  /// The nested map at `key` as a reader (empty if absent).
  YamlMap map(const std::string& key);
  /// Keys of the map in file order.
  std::vector<std::string> keys() const;

  /// The number at `key` in [lo, hi], or `fallback` when absent (unless
  /// `required`). "inf" reads as 1e300 (the study files' "no bound").
  double number(const std::string& key, double fallback, double lo, double hi,
                bool required = false);
  /// The number at `key`, required, in the range of the record `field`
  /// (readFieldNumber); `format` writes the range in messages.
  template <class Struct>
  double field(const Field<Struct>& field, NumberFormat format) {
    return fieldNumber(field.key, field.min, field.max, field.ends, rangeText(field, format));
  }
  /// field() of a record given by its parts.
  double fieldNumber(const std::string& key, double min, double max, Ends ends,
                     const std::string& range_text);
  /// A number at `key` that must be a whole number in [lo, hi].
  int integer(const std::string& key, int fallback, int lo, int hi, bool required = false);
  /// The scalar at `key` as text.
  std::string text(const std::string& key, const std::string& fallback, bool required = false);
  /// true or false.
  bool flag(const std::string& key, bool fallback);
  /// One of `valid`.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& valid);

  /// Refuses every key that no accessor asked for, listing the valid ones.
  void finish() const;

 private:
  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::set<std::string> known_;
};

/// The number `node` holds, for a list entry or a value read by hand;
/// `key` is its full key path in `source`. Throws InputError like
/// YamlMap::number.
double readNumber(const YAML::Node& node, const std::string& source, const std::string& key,
                  double lo, double hi);

}  // namespace hoptune::common
