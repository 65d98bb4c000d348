#pragma once
/// A checked reader over one TOML table: every typed read registers the key as known, records
/// where its value was written, and turns a wrong type or an out-of-range value into an
/// InputError that names the file:line:col, the key path, the value and the allowed range.
/// After reading, RejectUnknownKeys() reports any key that no read asked for, with a
/// did-you-mean suggestion among the table's known keys.

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <toml++/toml.h>

#include "common/error.h"
#include "engine/scene_spec.h"

namespace shoal::engine::internal {

/// A closed or half-open interval for numeric checks; infinite ends are fine.
struct Range {
  double lo = -1e308;
  double hi = 1e308;
  bool lo_open = false;  ///< lo itself is not allowed
  bool hi_open = false;  ///< hi itself is not allowed

  bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "0.005 to 5", "> 0", ">= 0 and < 1" (with the unit after each bound when given).
  std::string Describe(std::string_view unit) const;
};

/// Shortest decimal text that reads back to exactly `v` ("0.1", "1e-05", "3").
std::string FormatNumber(double v);

/// Levenshtein edit distance (insert, delete, substitute each cost 1).
int EditDistance(std::string_view a, std::string_view b);

/// The closest candidate to `word` if it is plausibly a typo (distance <= max(2, |word|/3)),
/// else empty.
std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates);

/// Reader over one table. Cheap to copy; refers to the parsed document, which must outlive it.
class TomlTable {
 public:
  /// `file`: the source name for messages; `path`: the key path of this table for messages
  /// ("" at top level, "tank", "device 'D1'.oscillator"); `loc` receives key locations.
  TomlTable(const toml::table& table,
            std::shared_ptr<const std::string> file,
            std::string path,
            KeyLocations* loc);

  /// Location of the table itself.
  SourceLocation Where() const;
  /// Location of the value of `key` (the table's when absent).
  SourceLocation Where(std::string_view key) const;
  /// The key path used in messages, e.g. "tank.size".
  std::string KeyPath(std::string_view key) const;
  /// An InputError at `key`'s value: "<file:line:col>: <path.key>: <message>".
  InputError Error(std::string_view key, const std::string& message) const;
  /// An InputError at the table.
  InputError TableError(const std::string& message) const;

  /// True when `key` is written (registers it as known).
  bool Has(std::string_view key);

  double Number(std::string_view key, double fallback, const Range& range, std::string_view unit);
  double RequiredNumber(std::string_view key, const Range& range, std::string_view unit);
  /// A number or the string "auto" (-> nullopt).
  std::optional<double> NumberOrAuto(std::string_view key,
                                     std::optional<double> fallback,
                                     const Range& range,
                                     std::string_view unit);
  /// A TOML integer (a float such as 3.0 is rejected) within [lo, hi].
  long long Integer(std::string_view key, long long fallback, long long lo, long long hi);
  bool Bool(std::string_view key, bool fallback);
  std::string String(std::string_view key, const std::string& fallback);
  std::string RequiredString(std::string_view key);
  /// A string naming an enumerator of E; unknown names get a did-you-mean and the full list.
  template <class E>
  E Enum(std::string_view key, E fallback);
  /// A string that is either "insulating" (-> nullopt) or a number (conductivity).
  std::optional<double> NumberOrWord(std::string_view key,
                                     std::string_view word,
                                     std::optional<double> fallback,
                                     const Range& range,
                                     std::string_view unit);

  /// [x, y, z], each component within `range`.
  Eigen::Vector3d Vec3(std::string_view key,
                       const Eigen::Vector3d& fallback,
                       const Range& range,
                       std::string_view unit);
  std::optional<Eigen::Vector3d> OptionalVec3(std::string_view key,
                                              const Range& range,
                                              std::string_view unit);
  /// [x, y, z] or the string "auto"; both "auto" and absence give nullopt.
  std::optional<Eigen::Vector3d> Vec3OrAuto(std::string_view key,
                                            const Range& range,
                                            std::string_view unit);
  /// [a, b, ...] of numbers; absent -> empty.
  std::vector<double> NumberList(std::string_view key, const Range& range, std::string_view unit);
  /// [[x, y, z], ...]; absent -> empty.
  std::vector<Eigen::Vector3d> Vec3List(std::string_view key,
                                        const Range& range,
                                        std::string_view unit);
  /// [ "a", "b" ]; absent -> empty.
  std::vector<std::string> StringList(std::string_view key);

  /// A sub-table (standard `[a.b]` or inline `{...}`); absent -> nullopt and `loc->table` set
  /// to this table's location so defaults cite the parent.
  std::optional<TomlTable> Table(std::string_view key, std::string path, KeyLocations* loc);
  /// The raw tables of an array of tables `[[key]]` (or an inline array of tables).
  std::vector<const toml::table*> TableArray(std::string_view key);
  /// A reader for one element returned by TableArray.
  TomlTable Child(const toml::table& table, std::string path, KeyLocations* loc) const;

  /// Throws for the first key (in file order) that no read registered.
  void RejectUnknownKeys() const;

 private:
  const toml::node* Find(std::string_view key);
  [[noreturn]] void ThrowType(std::string_view key,
                              const toml::node& node,
                              std::string_view expected) const;
  double CheckedNumber(std::string_view key,
                       const toml::node& node,
                       const Range& range,
                       std::string_view unit) const;
  void CheckRange(std::string_view key,
                  double v,
                  const Range& range,
                  std::string_view unit) const;
  SourceLocation At(const toml::source_region& region) const;
  void Record(std::string_view key, const toml::node& node);

  const toml::table* table_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  KeyLocations* loc_;
  std::shared_ptr<std::set<std::string, std::less<>>> known_;
};

/// "a string", "an integer", ... for type-mismatch messages.
std::string_view DescribeType(const toml::node& node);

template <class E>
E TomlTable::Enum(std::string_view key, E fallback) {
  const toml::node* node = Find(key);
  if (node == nullptr) return fallback;
  if (!node->is_string()) ThrowType(key, *node, "a string");
  const std::string& text = node->as_string()->get();
  if (auto v = ParseEnum<E>(text)) {
    Record(key, *node);
    return *v;
  }
  std::vector<std::string> names;
  std::string list;
  for (std::string_view n : EnumNames<E>()) {
    names.emplace_back(n);
    list += (list.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  }
  std::string message = "unknown value \"" + text + "\"";
  if (std::string best = ClosestMatch(text, names); !best.empty())
    message += "; did you mean \"" + best + "\"?";
  message += " Allowed: " + list + ".";
  throw Error(key, message);
}

}  // namespace shoal::engine::internal
