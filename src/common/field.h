#pragma once
/// @file
/// The field record: everything the program says about one number of a
/// parameter struct, namely its file key, SI unit, valid range and doc text,
/// with a member pointer to it. Each parameter struct has one table of
/// records in file order (a `std::array<Field<Struct>, N>`), and its reader,
/// writer, range checks, error messages and the reference docs/parameters.md
/// (`hoptune params --markdown`) all come from that table. A range or a unit
/// is therefore written once. Drake's named vectors carry `doc_units` and
/// `min_value` the same way.
///
/// The tables: kFsmParamFields (controller/fsm_params.h), the section tables
/// of the model file (sim/model_params.h) and kHardwareLimitFields
/// (robot/hardware_limits.h).

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace hoptune::common {

/// Which ends belong to a valid range; written [a, b], (a, b], [a, b) and
/// (a, b) in messages and docs.
enum class Ends { kClosed, kOpenMin, kOpenMax, kOpen };

/// The end of a range that is not bounded on that side: −kInfinity as min
/// or kInfinity as max, with that end open.
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// One double field of the parameter struct `Struct`.
template <class Struct>
struct Field {
  const char* key;         ///< Key in the file, e.g. "k_p"; unique in its table.
  const char* unit;        ///< SI unit as files and docs write it, e.g. "A/rad".
  double min;              ///< Lower end of the valid range, in `unit`; may be −∞.
  double max;              ///< Upper end of the valid range, in `unit`; may be +∞.
  double Struct::*member;  ///< The field itself.
  /// What the field means, in a sentence or a paragraph, with the paper's
  /// equation number or the source of the value; docs/parameters.md prints
  /// it. Constraints that involve other fields are stated here too.
  const char* doc;
  Ends ends = Ends::kClosed;  ///< Which of min and max are valid values.
};

/// A record of a field that may take any finite value: (−∞, ∞).
template <class Struct>
constexpr Field<Struct> anyFinite(const char* key, const char* unit, double Struct::*member,
                                  const char* doc) {
  return {key, unit, -kInfinity, kInfinity, member, doc, Ends::kOpen};
}

/// A record of a field that may take any positive finite value: (0, ∞).
template <class Struct>
constexpr Field<Struct> positive(const char* key, const char* unit, double Struct::*member,
                                 const char* doc) {
  return {key, unit, 0.0, kInfinity, member, doc, Ends::kOpen};
}

/// How a table writes a number in its messages, files and docs, for
/// example formatExact or formatExactPlain (exact_number.h).
using NumberFormat = std::string (*)(double);

/// The range text "[a, b]", "(a, b]", "[a, b)" or "(a, b)", both ends
/// through `format`.
std::string intervalText(double min, double max, Ends ends, NumberFormat format);

/// True if `value` lies in the range; NaN never does.
bool inInterval(double value, double min, double max, Ends ends);

/// The refused values nearest to the range, below and above it: an open end
/// itself, the next double beyond a closed one (so ±∞ at an unbounded end).
/// A test that sets a field to them checks that its range is enforced
/// exactly as its record states.
std::array<double, 2> nearestOutside(double min, double max, Ends ends);

/// The range text of `field` followed by its unit, e.g. "[0, 1] A/rad": the
/// form in which every error message states a field's valid range.
template <class Struct>
std::string rangeText(const Field<Struct>& field, NumberFormat format) {
  return intervalText(field.min, field.max, field.ends, format) + " " + field.unit;
}

/// True if `value` is a valid value of `field`.
template <class Struct>
bool inRange(const Field<Struct>& field, double value) {
  return inInterval(value, field.min, field.max, field.ends);
}

/// nearestOutside() of the range of `field`.
template <class Struct>
std::array<double, 2> nearestOutside(const Field<Struct>& field) {
  return nearestOutside(field.min, field.max, field.ends);
}

/// The record of `fields` with this key, or nullptr.
template <class Struct, std::size_t N>
const Field<Struct>* findField(const std::array<Field<Struct>, N>& fields, std::string_view key) {
  for (const Field<Struct>& field : fields) {
    if (key == field.key) return &field;
  }
  return nullptr;
}

/// The first record of `fields` whose value in `values` is outside its
/// range, or nullptr if every value is valid.
template <class Struct, std::size_t N>
const Field<Struct>* firstOutOfRange(const std::array<Field<Struct>, N>& fields,
                                     const Struct& values) {
  for (const Field<Struct>& field : fields) {
    if (!inRange(field, values.*(field.member))) return &field;
  }
  return nullptr;
}

/// What is wrong with a table, one line per problem, empty for a sound
/// table: an empty key, unit or doc; a key or a member given twice; an end
/// that is NaN, a min above its max, or an open end at min = max (an empty
/// range); a value of `defaults` outside its range. The tests of each table
/// call it with the struct's defaults (or, for values that another file
/// fills in, with a filled-in struct).
template <class Struct, std::size_t N>
std::vector<std::string> fieldTableProblems(const std::array<Field<Struct>, N>& fields,
                                            const Struct& defaults, NumberFormat format);

/// One row of the parameter reference: strings ready to print.
struct ReferenceRow {
  std::string key;            ///< Full key, e.g. "hydraulics.bulk_modulus".
  std::string unit;           ///< SI unit.
  std::string range;          ///< Valid values, e.g. "(0, 1]".
  std::string default_value;  ///< "–" where another file supplies it.
  std::string doc;            ///< Meaning.
};

/// Appends one row per record of `fields`: key `key_prefix` + key, the
/// range and the value in `defaults` through `format`, and the doc. A NaN
/// default, a value that another file fills in, shows as "–".
template <class Struct, std::size_t N>
void appendReferenceRows(std::vector<ReferenceRow>& rows,
                         const std::array<Field<Struct>, N>& fields, const Struct& defaults,
                         std::string_view key_prefix, NumberFormat format);

/// A Markdown table of `rows` with the columns key, unit, valid range,
/// default and meaning; a `|` inside a cell is escaped.
std::string markdownReference(const std::vector<ReferenceRow>& rows);

// Implementation of the templates above. The non-template helpers they call
// take a field's parts, so that field.cc needs no Struct.
namespace internal {

/// The problems of one record, apart from repeated keys and members.
void appendRecordProblems(std::vector<std::string>& problems, const char* key, const char* unit,
                          double min, double max, Ends ends, const char* doc, double default_value,
                          NumberFormat format);

/// The default's text in a reference row: "–" for NaN, else `format`.
std::string defaultText(double value, NumberFormat format);

}  // namespace internal

template <class Struct, std::size_t N>
std::vector<std::string> fieldTableProblems(const std::array<Field<Struct>, N>& fields,
                                            const Struct& defaults, NumberFormat format) {
  std::vector<std::string> problems;
  for (std::size_t i = 0; i < N; ++i) {
    const Field<Struct>& field = fields[i];
    internal::appendRecordProblems(problems, field.key, field.unit, field.min, field.max,
                                   field.ends, field.doc, defaults.*(field.member), format);
    for (std::size_t j = 0; j < i; ++j) {
      if (std::string_view(fields[j].key) == field.key) {
        problems.push_back(std::string(field.key) + ": key given twice");
      }
      if (fields[j].member == field.member) {
        problems.push_back(std::string(field.key) + ": same member as " + fields[j].key);
      }
    }
  }
  return problems;
}

template <class Struct, std::size_t N>
void appendReferenceRows(std::vector<ReferenceRow>& rows,
                         const std::array<Field<Struct>, N>& fields, const Struct& defaults,
                         std::string_view key_prefix, NumberFormat format) {
  for (const Field<Struct>& field : fields) {
    rows.push_back({std::string(key_prefix) + field.key, field.unit,
                    intervalText(field.min, field.max, field.ends, format),
                    internal::defaultText(defaults.*(field.member), format), field.doc});
  }
}

}  // namespace hoptune::common
